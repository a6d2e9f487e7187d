//! Refinement of converged Ritz vectors whose true residual fails: one step of the shifted
//! inverse operator, deflation, and a Rayleigh–Ritz projection on the pencil itself.
//!
//! A Ritz pair can converge by its Lanczos estimate (‖B_J s_J‖ ≤ tol·|θ|) and still fail the
//! true residual ‖Kx − λMx‖/‖Kx‖: in a tight cluster next to modes already locked, A = (K −
//! σM)⁻¹M amplifies the locked directions by 1/(λ_l − σ), and deflating them out of every new
//! block leaves round-off of that size, which lands on every mode of the pencil, the stiff ones
//! included, where ‖K‖ magnifies it (measured: the 30 m paper-mesh track's reduced model, a
//! cluster of 45 sleeper modes within 0.04 Hz at 86.6 Hz, its last Ritz vector at 1e−8 to 6e−8
//! on five shifts, round-off floor of the residual 1e−15). One application of A damps the stiff
//! components by (λ − σ)/(λ_j − σ) (Ericsson & Ruhe 1980, *Math. Comp.* 35, the purification
//! of Ritz vectors in the spectral transformation); re-deflating and projecting K on the
//! M-orthonormalised block (Rayleigh–Ritz, Parlett, *The Symmetric Eigenvalue Problem*, §11.3)
//! gives the best pairs that subspace holds. A vector that collapses in the deflation was a
//! copy of a mode already found and is dropped.

use faer::Mat;

use super::super::dense_ops::{
    column, dot_columns, symmetric_eigen, tall_times_add, tall_transpose_times,
};
use super::super::factor::ShiftedFactor;
use super::super::sparse_ops::symmetric_matmat;
use super::lanczos::{cholesky_qr2, LanczosRun, MBasis, RunLimits};
use crate::fe::SystemMatrices;

/// Fraction of its M-norm a refined vector must keep when the modes found are deflated out;
/// below it, the vector was (a copy of) one of them.
const KEPT_FRACTION: f64 = 0.1;

/// Refines the Ritz vectors `x` (n × r, M-normalised, converged but failing the residual) and
/// appends to `run` those that now pass, with their Rayleigh quotients as eigenvalues.
pub(super) fn refine_rejected(
    system: &SystemMatrices,
    factor: &ShiftedFactor<'_>,
    locked: &MBasis,
    run: &mut LanczosRun,
    x: Mat<f64>,
    limits: &RunLimits,
) {
    let n = system.size();
    let mut y = symmetric_matmat(&system.mass, x.as_ref());
    factor.solve_in_place(y.as_mut());
    let before = m_norms(&y, &symmetric_matmat(&system.mass, y.as_ref()));
    for _pass in 0..2 {
        locked.orthogonalise(y.as_mut());
        let c = tall_transpose_times(run.mass_vectors.as_ref(), y.as_ref());
        tall_times_add(y.as_mut(), run.vectors.as_ref(), c.as_ref(), -1.0);
    }
    let my = symmetric_matmat(&system.mass, y.as_ref());
    let after = m_norms(&y, &my);
    let kept: Vec<usize> = (0..y.ncols())
        .filter(|&c| after[c] > KEPT_FRACTION * before[c])
        .collect();
    if kept.is_empty() {
        return;
    }
    let kept_columns = |a: &Mat<f64>| Mat::from_fn(n, kept.len(), |i, c| a[(i, kept[c])]);
    let Some((q, mq, _)) = cholesky_qr2(kept_columns(&y).as_ref(), kept_columns(&my).as_ref())
    else {
        return;
    };
    let kq = symmetric_matmat(&system.stiffness, q.as_ref());
    let g = tall_transpose_times(q.as_ref(), kq.as_ref());
    let r = g.nrows();
    let (values, s) = symmetric_eigen(nalgebra::DMatrix::from_fn(r, r, |i, j| {
        0.5 * (g[(i, j)] + g[(j, i)])
    }));
    let s = Mat::<f64>::from_fn(r, r, |i, j| s[(i, j)]);
    let times_s = |a: &Mat<f64>| {
        let mut b = Mat::<f64>::zeros(n, r);
        tall_times_add(b.as_mut(), a.as_ref(), s.as_ref(), 1.0);
        b
    };
    let (v, kv, mv) = (times_s(&q), times_s(&kq), times_s(&mq));
    let mut passed = Vec::new();
    for (c, &value) in values.iter().enumerate() {
        if !(value >= limits.lower && value < limits.upper) {
            continue;
        }
        let (scale, residual) = super::relative_residual(
            column(&v, c),
            column(&mv, c),
            column(&kv, c),
            value,
            limits.lower.abs(),
        );
        if residual <= limits.residual_tolerance {
            passed.push((c, scale));
            run.values.push(value);
            run.residuals.push(residual);
        }
    }
    let scaled =
        |a: &Mat<f64>| Mat::from_fn(n, passed.len(), |i, k| passed[k].1 * a[(i, passed[k].0)]);
    run.vectors = faer::concat![[run.vectors, scaled(&v)]];
    run.mass_vectors = faer::concat![[run.mass_vectors, scaled(&mv)]];
}

/// The M-norm of each column of `y`, from `my` = M y.
fn m_norms(y: &Mat<f64>, my: &Mat<f64>) -> Vec<f64> {
    (0..y.ncols())
        .map(|c| dot_columns(y.as_ref(), c, my.as_ref(), c).max(0.0).sqrt())
        .collect()
}

#[cfg(test)]
mod tests {
    use faer::sparse::{SparseColMat, Triplet};
    use faer::Mat;

    use super::*;
    use crate::eigen::craig_bampton::pseudo_dofs;
    use crate::eigen::factor::PencilAnalysis;

    /// K = diag(λ_i), M = I: a cluster of three eigenvalues near 1 among stiff ones up to 1e8.
    fn diagonal_pencil() -> (SystemMatrices, Vec<f64>) {
        let values = vec![0.5, 1.0, 1.0 + 1e-9, 1.0 + 2e-9, 10.0, 1e4, 1e6, 1e8];
        let n = values.len();
        let diagonal = |d: &[f64]| {
            let t: Vec<_> = (0..n).map(|i| Triplet::new(i, i, d[i])).collect();
            SparseColMat::try_new_from_triplets(n, n, &t).expect("diagonal")
        };
        let system = SystemMatrices {
            stiffness: diagonal(&values),
            mass: diagonal(&vec![1.0; n]),
            damping: diagonal(&vec![0.0; n]),
            friction_stiffness: diagonal(&vec![0.0; n]),
            dofs: pseudo_dofs(n),
        };
        (system, values)
    }

    fn unit(n: usize, i: usize) -> Mat<f64> {
        Mat::from_fn(n, 1, |r, _| if r == i { 1.0 } else { 0.0 })
    }

    #[test]
    fn a_stiff_contamination_is_removed_and_a_copy_of_a_locked_mode_dropped() {
        let (system, values) = diagonal_pencil();
        let n = values.len();
        let analysis = PencilAnalysis::new(&system.stiffness, &system.mass).expect("pattern");
        let factor = analysis.factor(1.0 + 5e-9).expect("regular shift");
        let mut locked = MBasis::with_capacity(n, 1);
        locked.push(unit(n, 1).as_ref(), unit(n, 1).as_ref());
        let limits = RunLimits {
            want: 2,
            max_steps: 10,
            block_size: 2,
            ritz_tolerance: 1e-11,
            residual_tolerance: 1e-8,
            lower: -0.01,
            upper: 100.0,
            deadline: (std::time::Instant::now(), f64::INFINITY),
        };
        // Mode 2 with 1e-6 of the 1e8 mode (residual ≈ 1e2): it must come back clean. A copy
        // of locked mode 1 must not come back at all.
        let mut x = Mat::<f64>::zeros(n, 2);
        x[(2, 0)] = 1.0;
        x[(7, 0)] = 1e-6;
        x[(1, 1)] = 1.0;
        x[(6, 1)] = 1e-9;
        let mut run = LanczosRun {
            values: Vec::new(),
            vectors: Mat::zeros(n, 0),
            mass_vectors: Mat::zeros(n, 0),
            residuals: Vec::new(),
            steps: 0,
            pending: Vec::new(),
        };
        refine_rejected(&system, &factor, &locked, &mut run, x, &limits);
        assert_eq!(run.values.len(), 1, "{:?}", run.values);
        assert!(
            (run.values[0] - values[2]).abs() < 1e-12,
            "{}",
            run.values[0]
        );
        assert!(run.residuals[0] <= 1e-8, "{}", run.residuals[0]);
        assert!((run.vectors[(2, 0)].abs() - 1.0).abs() < 1e-12);
        assert!(run.vectors[(1, 0)].abs() < 1e-12 && run.vectors[(7, 0)].abs() < 1e-12);
    }
}
