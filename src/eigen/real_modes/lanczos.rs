//! One block shift-invert Lanczos run (Grimes, Lewis & Simon 1994, §3–4): the block Krylov
//! space of A = (K − σM)⁻¹M in the M inner product, fully reorthogonalised against the
//! locked modes and the basis (the local recurrence step, one full classical Gram–Schmidt
//! pass, and a second one where the first cancelled: [`reorthogonalise`]), with the
//! block-tridiagonal projection T whose Ritz pairs give the eigenvalues nearest σ.
//!
//! With blocks Q_j of p M-orthonormal vectors, A Q_j = Q_{j−1} B_{j−1}ᵀ + Q_j A_j + Q_{j+1} B_j
//! (B_j upper triangular, from the M-orthonormalisation of the new block), so the Ritz pair
//! (θ, Q s) has the residual ‖A x − θ x‖_M = ‖B_J s_J‖ with s_J the last p entries of s
//! (the block analogue of Parlett §13.2). p right-hand sides share one pass over the LDLᵀ
//! factor, which is what the block buys: the solve reads the factor once for p vectors.
//! A column that collapses in the M-orthonormalisation (a deflated direction or an invariant
//! subspace) gets B_j column entries of zero on the diagonal and is replaced by a fresh random
//! vector, orthogonal to everything; T stays exact because A is self-adjoint.

use std::time::Instant;

use faer::{Mat, MatMut, MatRef};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::super::dense_ops::{column, dot_columns, symmetric_eigen, tall_times_add};
use super::super::factor::ShiftedFactor;
use super::super::sparse_ops::{symmetric_matmat, symmetric_matmat_pair};
use super::super::EigenError;
use super::m_basis::{cholesky_qr2, MBasis, OrthonormalBlock};
use super::refinement::refine_rejected;
use crate::fe::SystemMatrices;

/// The reorthogonalisation of a new block W = A Q_j (Q_j = columns `j..` of `basis`, the
/// block before it from column `recent`), returning W, MW and the coefficients A_j = Q_jᵀ M W.
///
/// First the local step of the block three-term recurrence, W ← W − Q_j A_j − Q_{j−1} C
/// (one classical Gram–Schmidt pass against the last two blocks), then one full pass against
/// the locked modes and the whole basis, which removes what round-off has left along the
/// earlier vectors. A second full pass follows only for the columns where the first one removed
/// as much as it left, ‖c_k‖ > ‖w'_k‖_M (the Daniel–Gragg–Kaufman–Stewart criterion with
/// η = 1/√2: ‖w'_k‖ < η ‖w_k‖; Daniel et al., *Math. Comp.* 30 (1976); Parlett, *The
/// Symmetric Eigenvalue Problem*, §6.9 for "twice is enough"). Because the basis and the
/// locked modes are M-orthonormal, ‖c_k‖₂ is the M-norm of what the pass removed.
fn reorthogonalise(
    system: &SystemMatrices,
    locked: &MBasis,
    basis: &MBasis,
    mut w: Mat<f64>,
    recent: usize,
    j: usize,
) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let p = w.ncols();
    let local = basis.orthogonalise_tail(w.as_mut(), recent);
    let mut a = local.subrows(j - recent, p).to_owned();
    let mut pass = 0;
    loop {
        pass += 1;
        let c_locked = locked.orthogonalise(w.as_mut());
        let c = basis.orthogonalise(w.as_mut());
        a += c.subrows(j, p);
        let mw = symmetric_matmat(&system.mass, w.as_ref());
        if pass == 2 {
            return (w, mw, a);
        }
        let again = (0..p).any(|col| {
            let removed: f64 = c_locked
                .col(col)
                .iter()
                .chain(c.col(col).iter())
                .map(|x| x * x)
                .sum();
            let left = dot_columns(w.as_ref(), col, mw.as_ref(), col).max(0.0);
            removed > left
        });
        if !again {
            return (w, mw, a);
        }
    }
}

/// Modes accepted by one run: eigenvalues, M-normalised vectors, their mass products and
/// true residuals; and the estimates of the eigenvalues still to find.
pub(super) struct LanczosRun {
    pub values: Vec<f64>,
    pub vectors: Mat<f64>,
    pub mass_vectors: Mat<f64>,
    pub residuals: Vec<f64>,
    pub steps: usize,
    /// Eigenvalues of the Ritz pairs in the interval that had not converged (estimates of the
    /// eigenvalues still to find).
    pub pending: Vec<f64>,
}

/// Limits and tolerances of a run.
pub(super) struct RunLimits {
    pub want: usize,
    pub max_steps: usize,
    pub block_size: usize,
    pub ritz_tolerance: f64,
    pub residual_tolerance: f64,
    pub lower: f64,
    pub upper: f64,
    /// When the extraction started and the seconds it may take
    /// (`[solver.lanczos] max_solve_seconds`): a run still going then stops with an error.
    pub deadline: (Instant, f64),
}

/// One block Lanczos run at the shift of `factor`, deflated against `locked`. Returns the
/// converged modes in [lower, upper) whose true residual passes.
pub(super) fn lanczos_run(
    system: &SystemMatrices,
    factor: &ShiftedFactor<'_>,
    locked: &MBasis,
    limits: &RunLimits,
    rng: &mut ChaCha8Rng,
) -> Result<LanczosRun, EigenError> {
    let n = system.size();
    let room = n - locked.len();
    // Whole blocks only, so that the last block's B_J covers the whole residual; when the
    // basis may fill the whole space left (small models), the block size divides that space.
    let p = if room <= limits.max_steps {
        (1..=limits.block_size.min(room).max(1))
            .rev()
            .find(|&d| room.is_multiple_of(d))
            .unwrap_or(1)
    } else {
        limits.block_size.clamp(1, limits.max_steps)
    };
    let max_steps = (limits.max_steps.min(room) / p).max(1) * p;
    let mut basis = MBasis::with_capacity(n, max_steps);
    // T's diagonal blocks A_j and subdiagonal blocks B_j.
    let mut diagonal: Vec<Mat<f64>> = Vec::new();
    let mut below: Vec<Mat<f64>> = Vec::new();
    let start = Mat::<f64>::from_fn(n, p, |_, _| rng.random_range(-1.0..1.0));
    let mut w = apply(system, factor, start.as_ref());
    orthogonalise_twice(locked, &basis, w.as_mut());
    let (mut q, mut mq, _) =
        m_orthonormalise(system, w, None, Some((factor, locked, &basis, rng)))?;
    let mut last_check = 0;
    let mut previous_width = 0;
    // Ritz checks every 10 vectors, but at most every second block (the dense eigen-solve
    // of T costs O(m³)).
    let check_every = 10.max(2 * p);
    loop {
        let (start, limit) = limits.deadline;
        if start.elapsed().as_secs_f64() > limit {
            return Err(EigenError::NotConverged {
                detail: format!(
                    "the real-mode extraction stopped after {:.0} s at its time limit \
                     ([solver.lanczos] max_solve_seconds = {limit}), {} Lanczos vectors into a \
                     shift: raise the limit or make the model smaller",
                    start.elapsed().as_secs_f64(),
                    basis.len()
                ),
            });
        }
        let p = q.ncols();
        basis.push(q.as_ref(), mq.as_ref());
        let mut w = mq.clone();
        factor.solve_in_place(w.as_mut());
        let j = basis.len() - p;
        let recent = j.saturating_sub(previous_width);
        let (w, mw, a) = reorthogonalise(system, locked, &basis, w, recent, j);
        previous_width = p;
        diagonal.push(Mat::from_fn(p, p, |r, s| 0.5 * (a[(r, s)] + a[(s, r)])));
        let steps = basis.len();
        let last = steps + p > max_steps;
        // After the last block only its residual coefficients B_J are needed.
        let replace = (!last).then_some((factor, locked, &basis, &mut *rng));
        let (next_q, next_mq, b) = m_orthonormalise(system, w, Some(mw), replace)?;
        let check = last || steps / check_every > last_check / check_every;
        if check {
            last_check = steps;
            let pairs = ritz_pairs(&diagonal, &below, &b, factor.shift, limits.ritz_tolerance);
            let in_range = |pair: &&RitzPair| {
                pair.eigenvalue >= limits.lower && pair.eigenvalue < limits.upper
            };
            let inside: Vec<&RitzPair> = pairs
                .iter()
                .filter(|pair| pair.converged)
                .filter(in_range)
                .collect();
            if inside.len() >= limits.want || last {
                let mut r = accept(system, factor, locked, &basis, &inside, steps, limits);
                r.pending = pairs
                    .iter()
                    .filter(|pair| !pair.converged)
                    .filter(in_range)
                    .map(|pair| pair.eigenvalue)
                    .collect();
                return Ok(r);
            }
        }
        below.push(b);
        q = next_q;
        mq = next_mq;
    }
}

/// A Y = (K − σM)⁻¹ M Y.
fn apply(system: &SystemMatrices, factor: &ShiftedFactor<'_>, y: MatRef<'_, f64>) -> Mat<f64> {
    let mut w = symmetric_matmat(&system.mass, y);
    factor.solve_in_place(w.as_mut());
    w
}

fn orthogonalise_twice(locked: &MBasis, basis: &MBasis, mut w: MatMut<'_, f64>) {
    for _pass in 0..2 {
        locked.orthogonalise(w.as_mut());
        basis.orthogonalise(w.as_mut());
    }
}

/// What a collapsed column is replaced with: the operator's factor, and the vectors the
/// replacement must be M-orthogonal to.
type Replacement<'r, 'f> = (
    &'r ShiftedFactor<'f>,
    &'r MBasis,
    &'r MBasis,
    &'r mut ChaCha8Rng,
);

/// M-orthonormalises the columns of `w` (already M-orthogonal to the locked modes and the
/// basis) by modified Gram–Schmidt, twice: W = Q B with B upper triangular; returns Q, MQ, B.
/// A column whose M-norm collapses below 1e−12 of the block's largest (a deflated direction)
/// gets a zero diagonal entry in B; with `replace` it is replaced by a random vector passed
/// through the operator and M-orthogonalised against everything, without it (the last block,
/// where only B is needed) it is left as is.
fn m_orthonormalise(
    system: &SystemMatrices,
    w: Mat<f64>,
    mw: Option<Mat<f64>>,
    mut replace: Option<Replacement<'_, '_>>,
) -> Result<OrthonormalBlock, EigenError> {
    let n = w.nrows();
    let p = w.ncols();
    let mw = mw.unwrap_or_else(|| symmetric_matmat(&system.mass, w.as_ref()));
    if let Some(qr) = cholesky_qr2(w.as_ref(), mw.as_ref()) {
        return Ok(qr);
    }
    let (mut w, mut mw) = (w, mw);
    let scale = (0..p)
        .map(|i| dot_columns(w.as_ref(), i, mw.as_ref(), i).max(0.0).sqrt())
        .fold(0.0, f64::max);
    let mut b = Mat::<f64>::zeros(p, p);
    for i in 0..p {
        for _pass in 0..2 {
            for k in 0..i {
                let r = dot_columns(mw.as_ref(), k, w.as_ref(), i);
                b[(k, i)] += r;
                subtract_column(w.as_mut(), i, k, r);
                subtract_column(mw.as_mut(), i, k, r);
            }
        }
        let mut norm = dot_columns(w.as_ref(), i, mw.as_ref(), i).max(0.0).sqrt();
        b[(i, i)] = norm;
        if norm > 1e-12 * scale && norm > 0.0 {
            scale_column(w.as_mut(), i, 1.0 / norm);
            scale_column(mw.as_mut(), i, 1.0 / norm);
            continue;
        }
        b[(i, i)] = 0.0;
        let Some((factor, locked, basis, rng)) = replace.as_mut() else {
            continue;
        };
        let previous = MBasis {
            n,
            vectors: w
                .as_ref()
                .subcols(0, i)
                .col_iter()
                .flat_map(|c| c.iter().copied())
                .collect(),
            mass_vectors: mw
                .as_ref()
                .subcols(0, i)
                .col_iter()
                .flat_map(|c| c.iter().copied())
                .collect(),
        };
        let mut attempts = 0;
        loop {
            attempts += 1;
            if attempts > 5 {
                return Err(EigenError::NotConverged {
                    detail: "could not find a start vector M-orthogonal to the modes already found"
                        .into(),
                });
            }
            let random = Mat::<f64>::from_fn(n, 1, |_, _| rng.random_range(-1.0..1.0));
            let mut v = apply(system, factor, random.as_ref());
            let before = m_norm(system, v.as_ref());
            for _pass in 0..2 {
                locked.orthogonalise(v.as_mut());
                basis.orthogonalise(v.as_mut());
                previous.orthogonalise(v.as_mut());
            }
            let mv = symmetric_matmat(&system.mass, v.as_ref());
            norm = dot_columns(v.as_ref(), 0, mv.as_ref(), 0).max(0.0).sqrt();
            if norm > 1e-10 * before && norm > 0.0 {
                w.col_mut(i).copy_from(v.col(0));
                mw.col_mut(i).copy_from(mv.col(0));
                break;
            }
        }
        scale_column(w.as_mut(), i, 1.0 / norm);
        scale_column(mw.as_mut(), i, 1.0 / norm);
    }
    Ok((w, mw, b))
}

fn m_norm(system: &SystemMatrices, v: MatRef<'_, f64>) -> f64 {
    let mv = symmetric_matmat(&system.mass, v);
    dot_columns(v, 0, mv.as_ref(), 0).max(0.0).sqrt()
}

/// Column i of `a` −= r · column k of `a`.
fn subtract_column(mut a: MatMut<'_, f64>, i: usize, k: usize, r: f64) {
    let n = a.nrows();
    for row in 0..n {
        let x = a[(row, k)];
        a[(row, i)] -= r * x;
    }
}

fn scale_column(a: MatMut<'_, f64>, i: usize, s: f64) {
    a.col_mut(i).iter_mut().for_each(|x| *x *= s);
}

struct RitzPair {
    eigenvalue: f64,
    converged: bool,
    coefficients: Vec<f64>,
}

/// The Ritz pairs of the block-tridiagonal T (diagonal blocks, subdiagonal blocks) whose next
/// block has the coefficients `last` (p × p), flagged converged when ‖B_J s_J‖ ≤ tolerance·|θ|.
fn ritz_pairs(
    diagonal: &[Mat<f64>],
    below: &[Mat<f64>],
    last: &Mat<f64>,
    shift: f64,
    tolerance: f64,
) -> Vec<RitzPair> {
    let offsets: Vec<usize> = diagonal
        .iter()
        .scan(0, |o, d| {
            let at = *o;
            *o += d.nrows();
            Some(at)
        })
        .collect();
    let m: usize = diagonal.iter().map(|d| d.nrows()).sum();
    let mut t = nalgebra::DMatrix::<f64>::zeros(m, m);
    for (j, d) in diagonal.iter().enumerate() {
        let o = offsets[j];
        for r in 0..d.nrows() {
            for s in 0..d.ncols() {
                t[(o + r, o + s)] = d[(r, s)];
            }
        }
        if let Some(b) = below.get(j) {
            let o1 = offsets[j + 1];
            for r in 0..b.nrows() {
                for s in 0..b.ncols() {
                    t[(o1 + r, o + s)] = b[(r, s)];
                    t[(o + s, o1 + r)] = b[(r, s)];
                }
            }
        }
    }
    let last_offset = *offsets.last().unwrap_or(&0);
    let p = m - last_offset;
    let (s, u) = symmetric_eigen(t);
    let scale = s.iter().map(|x| x.abs()).fold(0.0, f64::max);
    (0..m)
        .filter_map(|i| {
            let theta = s[i];
            let estimate = (0..last.nrows())
                .map(|r| {
                    (0..p)
                        .filter(|&c| c >= r)
                        .map(|c| last[(r, c)] * u[(last_offset + c, i)])
                        .sum::<f64>()
                        .powi(2)
                })
                .sum::<f64>()
                .sqrt();
            (theta.abs() > 1e-14 * scale).then(|| RitzPair {
                eigenvalue: shift + 1.0 / theta,
                converged: estimate <= tolerance * theta.abs(),
                coefficients: (0..m).map(|k| u[(k, i)]).collect(),
            })
        })
        .collect()
}

/// Forms the Ritz vectors Q S of the pairs in one product, M-normalises them and keeps those
/// whose true residual passes; the others go through [`refine_rejected`].
fn accept(
    system: &SystemMatrices,
    factor: &ShiftedFactor<'_>,
    locked: &MBasis,
    basis: &MBasis,
    pairs: &[&RitzPair],
    steps: usize,
    limits: &RunLimits,
) -> LanczosRun {
    let n = system.size();
    let m = basis.len();
    let s = Mat::<f64>::from_fn(m, pairs.len(), |r, c| pairs[c].coefficients[r]);
    let mut x = Mat::<f64>::zeros(n, pairs.len());
    tall_times_add(x.as_mut(), basis.matrix(), s.as_ref(), 1.0);
    let (kx, mx) = symmetric_matmat_pair(&system.stiffness, &system.mass, x.as_ref());
    let mut keep = Vec::new();
    let mut rejected = Vec::new();
    let mut residuals = Vec::new();
    for (c, pair) in pairs.iter().enumerate() {
        let residual = super::relative_residual(
            column(&x, c),
            column(&mx, c),
            column(&kx, c),
            pair.eigenvalue,
            limits.lower.abs(),
        );
        if residual.1 <= limits.residual_tolerance {
            keep.push((c, residual.0));
            residuals.push(residual.1);
        } else {
            rejected.push((c, residual.0));
        }
    }
    let scaled = |a: &Mat<f64>, columns: &[(usize, f64)]| {
        Mat::from_fn(n, columns.len(), |i, k| columns[k].1 * a[(i, columns[k].0)])
    };
    let mut run = LanczosRun {
        values: keep.iter().map(|&(c, _)| pairs[c].eigenvalue).collect(),
        vectors: scaled(&x, &keep),
        mass_vectors: scaled(&mx, &keep),
        residuals,
        steps,
        pending: Vec::new(),
    };
    if !rejected.is_empty() {
        let refined = refine_rejected(
            system,
            factor,
            locked,
            [run.vectors.as_ref(), run.mass_vectors.as_ref()],
            scaled(&x, &rejected),
            [limits.lower, limits.upper, limits.residual_tolerance],
        );
        run.values.extend(refined.values);
        run.residuals.extend(refined.residuals);
        run.vectors = faer::concat![[run.vectors, refined.vectors]];
        run.mass_vectors = faer::concat![[run.mass_vectors, refined.mass_vectors]];
    }
    run
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::craig_bampton::pseudo_dofs;
    use crate::eigen::factor::PencilAnalysis;
    use faer::sparse::{SparseColMat, Triplet};
    use rand::SeedableRng;

    #[test]
    fn a_run_past_its_time_limit_stops_with_an_error_naming_the_setting() {
        let n = 40;
        let diagonal = |d: &dyn Fn(usize) -> f64| {
            let t: Vec<_> = (0..n).map(|i| Triplet::new(i, i, d(i))).collect();
            SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
        };
        let system = SystemMatrices {
            stiffness: diagonal(&|i| 1.0 + i as f64),
            mass: diagonal(&|_| 1.0),
            damping: diagonal(&|_| 0.0),
            friction_stiffness: diagonal(&|_| 0.0),
            dofs: pseudo_dofs(n),
        };
        let analysis = PencilAnalysis::new(&system.stiffness, &system.mass).unwrap();
        let (factor, locked) = (analysis.factor(-0.5).unwrap(), MBasis::with_capacity(n, 0));
        let mut limits = RunLimits {
            want: 5,
            max_steps: 20,
            block_size: 2,
            ritz_tolerance: 1e-11,
            residual_tolerance: 1e-8,
            lower: -1.0,
            upper: 10.5,
            deadline: (Instant::now(), f64::INFINITY),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let run = lanczos_run(&system, &factor, &locked, &limits, &mut rng).expect("no limit");
        assert!(!run.values.is_empty(), "the unlimited run finds modes");
        limits.deadline = (Instant::now(), -1.0);
        let run = lanczos_run(&system, &factor, &locked, &limits, &mut rng);
        let message = run
            .err()
            .expect("a run past its time limit stops")
            .to_string();
        assert!(message.contains("max_solve_seconds"), "{message}");
        assert_eq!(message.lines().count(), 1, "{message}");
    }
}
