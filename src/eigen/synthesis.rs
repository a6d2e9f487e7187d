//! Component mode synthesis: the real modes of a system made of components joined by a few
//! springs, from the modes of each component.
//!
//! Each component i (its equations E_i, no stiffness or mass coupling to the others) brings a
//! basis Ψ_i = [Φ_i, R_i]: its free-interface modes Φ_i up to a cutoff above the band of
//! interest, and residual (static) vectors R_i = (K_i − σ M_i)⁻¹ F_i for the unit loads F_i at
//! the joints, M-orthogonalised against Φ_i. The residual vectors restore the joints' static
//! flexibility that the truncated modes miss (MacNeal 1971, *Comput. Struct.* 1; Rubin 1975,
//! *AIAA J.* 13; Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., §18.4).
//! The coupled system (with its joint springs) is then solved by Rayleigh–Ritz on
//! Ψ = blockdiag(Ψ_i): Ψᵀ K Ψ y = λ Ψᵀ M Ψ y.
//!
//! Checks: by the Courant–Fischer theorem the k-th Ritz value is never below the k-th
//! eigenvalue, so fewer Ritz values than eigenvalues can lie below ω_max²; the inertia of the
//! coupled K − ω_max² M (one sparse LDLᵀ) gives the true count, and every synthesised mode's
//! true residual ‖Kφ − λMφ‖ / max(‖Kφ‖, max(|λ|, 0.01 ω_max²)‖Mφ‖) is measured on the full
//! matrices (the floor keeps rigid-body modes, where Kφ ≈ 0, relative to the interval).

use std::time::Instant;

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::Mat;

use super::dense_ops::symmetric_eigen;
use super::factor::PencilAnalysis;
use super::real_modes::{RealModes, SturmCheck};
use super::residual_modes::{ResidualLoad, ResidualModes};
use super::sparse_ops::{matmat, matvec, norm};
use super::EigenError;
use crate::fe::SystemMatrices;

/// A component's Ritz basis, in its own (local) equation numbering.
#[derive(Debug, Clone)]
pub struct ComponentBasis {
    /// Global equation of each local row, ascending.
    pub equations: Vec<usize>,
    /// Basis vectors (local equations × vectors), M-orthonormal.
    pub vectors: Mat<f64>,
}

/// The equations of `system` flagged in `keep`, as a system of their own (every other DOF
/// fixed; the rows and columns of K, M, C and K_f restricted to them).
pub fn sub_system(system: &SystemMatrices, keep: &[bool]) -> SystemMatrices {
    let dofs = system.dofs.restricted(keep);
    let mut local = vec![None; keep.len()];
    let mut count = 0;
    for (eq, &k) in keep.iter().enumerate() {
        if k {
            local[eq] = Some(count);
            count += 1;
        }
    }
    SystemMatrices {
        mass: restrict(&system.mass, &local, count),
        damping: restrict(&system.damping, &local, count),
        stiffness: restrict(&system.stiffness, &local, count),
        friction_stiffness: restrict(&system.friction_stiffness, &local, count),
        dofs,
    }
}

/// The first stored nonzero of `matrices` that joins two different parts, as (row, column),
/// where `part(e)` is the part of equation e; equations of no part (`None`: an interface)
/// may join anything.
pub fn coupling_across(
    matrices: &[&SparseColMat<usize, f64>],
    part: impl Fn(usize) -> Option<usize>,
) -> Option<(usize, usize)> {
    for a in matrices {
        let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        for j in 0..a.ncols() {
            let Some(pj) = part(j) else { continue };
            for p in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[p];
                if values[p] != 0.0 && part(i).is_some_and(|pi| pi != pj) {
                    return Some((i, j));
                }
            }
        }
    }
    None
}

/// Rows and columns of `a` with a local number; the map is monotone, so row indices stay
/// sorted and two matrices of one pattern keep one pattern.
pub(super) fn restrict(
    a: &SparseColMat<usize, f64>,
    local: &[Option<usize>],
    count: usize,
) -> SparseColMat<usize, f64> {
    let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let mut new_ptr = Vec::with_capacity(count + 1);
    let (mut new_rows, mut new_values) = (Vec::new(), Vec::new());
    new_ptr.push(0);
    for (j, lj) in local.iter().enumerate() {
        if lj.is_none() {
            continue;
        }
        for p in col_ptr[j]..col_ptr[j + 1] {
            if let Some(li) = local[row_idx[p]] {
                new_rows.push(li);
                new_values.push(values[p]);
            }
        }
        new_ptr.push(new_rows.len());
    }
    let symbolic = SymbolicSparseColMat::new_checked(count, count, new_ptr, None, new_rows);
    SparseColMat::new(symbolic, new_values)
}

/// The modes of the coupled `system` with f ≤ `max_frequency_hz`, by Rayleigh–Ritz on the
/// block-diagonal basis of `components` (which must cover every equation exactly once).
pub fn synthesize(
    system: &SystemMatrices,
    components: &[ComponentBasis],
    max_frequency_hz: f64,
) -> Result<RealModes, EigenError> {
    synthesize_with_residual_modes(system, components, max_frequency_hz, &[])
        .map(|(modes, _)| modes)
}

/// [`synthesize`], and the residual modes of the Ritz vectors above `max_frequency_hz` for the
/// `loads`, each to its depth ([`ResidualModes::from_truncated`]).
pub fn synthesize_with_residual_modes(
    system: &SystemMatrices,
    components: &[ComponentBasis],
    max_frequency_hz: f64,
    loads: &[ResidualLoad],
) -> Result<(RealModes, ResidualModes), EigenError> {
    let start = Instant::now();
    let n = system.size();
    let mut covered = vec![false; n];
    for c in components {
        for &eq in &c.equations {
            if eq >= n || covered[eq] {
                return Err(EigenError::Input(format!(
                    "component bases must cover each equation once (equation {eq})"
                )));
            }
            covered[eq] = true;
        }
        if c.vectors.nrows() != c.equations.len() {
            return Err(EigenError::Input(
                "a component basis has the wrong number of rows".into(),
            ));
        }
    }
    if covered.iter().any(|&c| !c) {
        return Err(EigenError::Input(
            "component bases leave equations uncovered".into(),
        ));
    }
    let m: usize = components.iter().map(|c| c.vectors.ncols()).sum();
    let mut psi = Mat::<f64>::zeros(n, m);
    let mut col = 0;
    for c in components {
        for k in 0..c.vectors.ncols() {
            for (i, &eq) in c.equations.iter().enumerate() {
                psi[(eq, col)] = c.vectors[(i, k)];
            }
            col += 1;
        }
    }
    let k_r = psi.transpose() * matmat(&system.stiffness, &psi);
    let m_r = psi.transpose() * matmat(&system.mass, &psi);
    let departure = (0..m)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .map(|(i, j)| (m_r[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    if departure > 1e-8 {
        return Err(EigenError::Input(format!(
            "the component bases are not M-orthonormal (|ΨᵀMΨ − I| = {departure:.1e}): components must not share mass"
        )));
    }
    let symmetric =
        nalgebra::DMatrix::<f64>::from_fn(m, m, |i, j| 0.5 * (k_r[(i, j)] + k_r[(j, i)]));
    let (values, y) = symmetric_eigen(symmetric);
    let omega_max = 2.0 * std::f64::consts::PI * max_frequency_hz;
    let upper = omega_max * omega_max;
    let selected: Vec<usize> = (0..m).filter(|&k| values[k] < upper).collect();
    let y_selected = Mat::<f64>::from_fn(m, selected.len(), |i, k| y[(i, selected[k])]);
    let shapes = &psi * &y_selected;
    let eigenvalues: Vec<f64> = selected.iter().map(|&k| values[k]).collect();
    let truncated: Vec<usize> = (0..m).filter(|&k| values[k] >= upper).collect();
    let residual_modes = if loads.is_empty() || truncated.is_empty() {
        ResidualModes::none(n)
    } else {
        let y_truncated = Mat::<f64>::from_fn(m, truncated.len(), |i, k| y[(i, truncated[k])]);
        let truncated_values: Vec<f64> = truncated.iter().map(|&k| values[k]).collect();
        ResidualModes::from_truncated(&psi, &truncated_values, &y_truncated, loads)?
    };

    let t = Instant::now();
    let analysis = PencilAnalysis::new(&system.stiffness, &system.mass)?;
    let expected = analysis.factor(upper)?.negative_pivots;
    let factorization_seconds = t.elapsed().as_secs_f64();
    let floor = 0.01 * upper;
    let residuals = (0..shapes.ncols())
        .map(|k| {
            let phi: Vec<f64> = (0..n).map(|i| shapes[(i, k)]).collect();
            let (mut kp, mut mp) = (vec![0.0; n], vec![0.0; n]);
            matvec(&system.stiffness, &phi, &mut kp);
            matvec(&system.mass, &phi, &mut mp);
            let reference = norm(&kp).max(eigenvalues[k].abs().max(floor) * norm(&mp));
            let r: Vec<f64> = kp
                .iter()
                .zip(&mp)
                .map(|(a, b)| a - eigenvalues[k] * b)
                .collect();
            norm(&r) / reference.max(f64::MIN_POSITIVE)
        })
        .collect();
    let modes = RealModes {
        sturm: SturmCheck {
            lower_shift: -floor,
            upper_shift: upper,
            expected,
            found: eigenvalues.len(),
        },
        eigenvalues,
        shapes,
        residuals,
        shifts: Vec::new(),
        factorization_seconds,
        total_seconds: start.elapsed().as_secs_f64(),
        factor_nonzeros: analysis.factor_nonzeros(),
    };
    Ok((modes, residual_modes))
}
