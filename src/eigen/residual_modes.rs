//! Residual modes: a few vectors beside the kept modes Φ (f ≤ f_extract) that carry the
//! static flexibility of the truncated modes for given loads F, so that a projection on
//! [Φ, R] responds to a load F as the full model does at zero frequency (the mode-acceleration
//! correction; MacNeal 1971, *Comput. Struct.* 1; Craig & Kurdila, *Fundamentals of
//! Structural Dynamics*, 2nd ed., §18.4).
//!
//! With the truncated eigenpairs (λ_k, φ_k), k > m, the residual flexibility of F is
//! G_r F = Σ_{k>m} φ_k φ_kᵀ F / λ_k, and each further block of the Krylov sequence
//! Σ_{k>m} φ_k φ_kᵀ F / λ_k^d adds the next term of its expansion in ω²/λ_k. The block is
//! M-orthonormalised and diagonalised by Rayleigh–Ritz, so the residual modes are
//! M-orthonormal, K- and M-orthogonal to Φ (they lie in the span of the truncated modes) and
//! to each other: the projected K and M stay diagonal, and the friction-free reduced system
//! simply has a few more (stiff) coordinates. Their eigenvalues are Rayleigh quotients above
//! the cutoff, not eigenvalues of the model.
//!
//! Why: the contact springs (k_n ≈ 1e9 N/m) are stiff, so the contact's static compliance
//! sits largely in modes above f_extract. A change of a contact spring Δk g gᵀ projected on Φ
//! alone misses it (ξ off by 2 % against a rebuild, docs/numerics.md); with the residual
//! modes of the contact loads the projection of the changed spring is exact at zero
//! frequency, and a change of normal force can be analysed on the prepared basis.

use faer::Mat;

use super::dense_ops::{
    column, dot_columns, symmetric_eigen, tall_times_add, tall_transpose_times,
};
use super::factor::PencilAnalysis;
use super::sparse_ops::{dot, matvec, symmetric_matmat};
use super::EigenError;
use crate::fe::SystemMatrices;

/// A load (an equation vector) whose residual flexibility is wanted, to `depth` Krylov blocks:
/// depth 1 the static response of the truncated modes, each further block its next dynamic
/// correction.
#[derive(Debug, Clone, PartialEq)]
pub struct ResidualLoad {
    /// The load over the equations.
    pub vector: Vec<f64>,
    /// Krylov blocks (≥ 1).
    pub depth: usize,
}

impl ResidualLoad {
    /// Each of `vectors` to the same `depth`.
    pub fn all(vectors: Vec<Vec<f64>>, depth: usize) -> Vec<ResidualLoad> {
        vectors
            .into_iter()
            .map(|vector| ResidualLoad { vector, depth })
            .collect()
    }
}

/// Residual modes R (equations × count), M-orthonormal and K-orthogonal to the kept modes and
/// to each other, with their Rayleigh quotients rᵀKr.
#[derive(Debug, Clone)]
pub struct ResidualModes {
    /// Shapes, one column per residual mode.
    pub shapes: Mat<f64>,
    /// Rayleigh quotients rᵀKr (rad²/s²), ascending.
    pub eigenvalues: Vec<f64>,
}

/// Coefficient vectors whose Euclidean remainder after Gram–Schmidt falls below this × their
/// length are spanned by the ones before and dropped.
const SPANNED: f64 = 1e-8;

impl ResidualModes {
    /// None, for a model of `equations` equations.
    pub fn none(equations: usize) -> ResidualModes {
        ResidualModes {
            shapes: Mat::zeros(equations, 0),
            eigenvalues: Vec::new(),
        }
    }

    /// Residual modes.
    pub fn len(&self) -> usize {
        self.eigenvalues.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.eigenvalues.is_empty()
    }

    /// From the truncated eigenpairs of a Rayleigh–Ritz problem on the M-orthonormal basis Ψ:
    /// their eigenvalues λ_k and coefficient vectors y_k (columns of `truncated`, orthonormal),
    /// for the loads F (equation vectors), Krylov blocks c_d = Λ⁻ᵈ Yᵀ Ψᵀ f to each load's
    /// depth. Within the Ritz space this is exact: the residual flexibility of the truncated
    /// Ritz vectors.
    pub fn from_truncated(
        psi: &Mat<f64>,
        truncated_values: &[f64],
        truncated: &Mat<f64>,
        loads: &[ResidualLoad],
    ) -> Result<ResidualModes, EigenError> {
        let d = truncated_values.len();
        if truncated.ncols() != d || truncated.nrows() != psi.ncols() {
            return Err(EigenError::Input(
                "residual modes: truncated vectors do not match the basis".into(),
            ));
        }
        if let Some(&l) = truncated_values.iter().find(|l| l.is_nan() || **l <= 0.0) {
            return Err(EigenError::Input(format!(
                "residual modes: a truncated eigenvalue {l:.3e} is not positive"
            )));
        }
        let load_matrix = Mat::<f64>::from_fn(psi.nrows(), loads.len(), |i, j| loads[j].vector[i]);
        let projected = truncated.transpose() * (psi.transpose() * load_matrix);
        let deepest = loads.iter().map(|l| l.depth).max().unwrap_or(0);
        let mut candidates = Vec::new();
        for level in 1..=deepest {
            for (j, _) in loads.iter().enumerate().filter(|(_, l)| l.depth >= level) {
                candidates.push(
                    (0..d)
                        .map(|k| projected[(k, j)] / truncated_values[k].powi(level as i32))
                        .collect::<Vec<f64>>(),
                );
            }
        }
        let q = orthonormal(candidates);
        let r = q.len();
        let stiffness = nalgebra::DMatrix::<f64>::from_fn(r, r, |a, b| {
            (0..d)
                .map(|k| q[a][k] * truncated_values[k] * q[b][k])
                .sum()
        });
        let (eigenvalues, z) = symmetric_eigen(stiffness);
        let coefficients =
            Mat::<f64>::from_fn(d, r, |k, c| (0..r).map(|a| q[a][k] * z[(a, c)]).sum());
        Ok(ResidualModes {
            shapes: psi * (truncated * &coefficients),
            eigenvalues,
        })
    }

    /// For the whole model: residual vectors (K − σM)⁻¹F, (K − σM)⁻¹MR, … to each load's depth,
    /// M-orthogonalised against the kept `modes` ([`residual_vectors`]), diagonalised by
    /// Rayleigh–Ritz on K. σ must lie below the lowest eigenvalue (a near-static shift).
    pub fn from_system(
        system: &SystemMatrices,
        modes: &Mat<f64>,
        loads: &[ResidualLoad],
        shift: f64,
    ) -> Result<ResidualModes, EigenError> {
        let vectors = residual_vectors(system, modes, loads, shift)?;
        let r = vectors.ncols();
        let stiffness = super::project(&system.stiffness, &vectors);
        let symmetric = nalgebra::DMatrix::<f64>::from_fn(r, r, |a, b| {
            0.5 * (stiffness[(a, b)] + stiffness[(b, a)])
        });
        let (eigenvalues, z) = symmetric_eigen(symmetric);
        let z = Mat::<f64>::from_fn(r, r, |a, b| z[(a, b)]);
        Ok(ResidualModes {
            shapes: &vectors * &z,
            eigenvalues,
        })
    }
}

/// Gram–Schmidt (twice) of `candidates`, dropping those already spanned.
fn orthonormal(candidates: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut kept: Vec<Vec<f64>> = Vec::new();
    for mut x in candidates {
        let before = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        for _pass in 0..2 {
            for q in &kept {
                let c: f64 = q.iter().zip(&x).map(|(a, b)| a * b).sum();
                x.iter_mut().zip(q).for_each(|(v, qi)| *v -= c * qi);
            }
        }
        let after = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if before > 0.0 && after > SPANNED * before {
            x.iter_mut().for_each(|v| *v /= after);
            kept.push(x);
        }
    }
    kept
}

/// Residual vectors of a component for the loads `loads` (local equation vectors): the block
/// Krylov sequence R₁ = (K − σM)⁻¹ F, R_{d+1} = (K − σM)⁻¹ M R_d to each load's depth (Wilson's
/// load-dependent Ritz vectors, Wilson, Yuan & Dickens 1982, *Earthq. Eng. Struct. Dyn.* 10),
/// each M-orthogonalised (twice) against `modes` and the vectors before it, and M-normalised.
/// With the modes Φ removed, R₁ is the residual flexibility Σ_{k>m} φ_k φ_kᵀ F / (λ_k − σ) and
/// R₂ its first dynamic correction, so the joint's response at frequency ω is captured to
/// O(((ω² − σ)/λ_{m+1})²). Vectors already spanned (remainder below 1e-8) are dropped.
///
/// The loads of one Krylov level are solved together and deflated (twice) against Φ by matrix
/// products (MΦ by the blocked [`symmetric_matmat`]: on the substructured paper-size model, 1 767
/// modes and a mass matrix of dense blocks, the column-by-column product alone took minutes);
/// then each, in load order, against the vectors kept before it (twice, column by column).
pub fn residual_vectors(
    component: &SystemMatrices,
    modes: &Mat<f64>,
    loads: &[ResidualLoad],
    shift: f64,
) -> Result<Mat<f64>, EigenError> {
    let analysis = PencilAnalysis::new(&component.stiffness, &component.mass)?;
    let factor = analysis.factor(shift)?;
    let n = component.size();
    let mass_modes = symmetric_matmat(&component.mass, modes.as_ref());
    let mut kept: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    // The current block: each right-hand side with the blocks still to come after it.
    let mut block: Vec<(Vec<f64>, usize)> = loads
        .iter()
        .filter(|l| l.depth > 0)
        .map(|l| (l.vector.clone(), l.depth - 1))
        .collect();
    while !block.is_empty() {
        let mut x = Mat::<f64>::from_fn(n, block.len(), |i, c| block[c].0[i]);
        factor.solve_in_place(x.as_mut());
        let mx = symmetric_matmat(&component.mass, x.as_ref());
        let before: Vec<f64> = (0..x.ncols())
            .map(|c| dot_columns(x.as_ref(), c, mx.as_ref(), c).max(0.0).sqrt())
            .collect();
        for _pass in 0..2 {
            let c = tall_transpose_times(mass_modes.as_ref(), x.as_ref());
            tall_times_add(x.as_mut(), modes.as_ref(), c.as_ref(), -1.0);
        }
        let mut next = Vec::new();
        for (col, &(_, remaining)) in block.iter().enumerate() {
            let mut v = column(&x, col).to_vec();
            for _pass in 0..2 {
                for (q, mq) in &kept {
                    let c = dot(mq, &v);
                    v.iter_mut().zip(q).for_each(|(a, qi)| *a -= c * qi);
                }
            }
            let mut mv = vec![0.0; n];
            matvec(&component.mass, &v, &mut mv);
            let after = dot(&v, &mv).max(0.0).sqrt();
            if before[col] > 0.0 && after > 1e-8 * before[col] {
                v.iter_mut().for_each(|a| *a /= after);
                mv.iter_mut().for_each(|a| *a /= after);
                if remaining > 0 {
                    next.push((mv.clone(), remaining - 1));
                }
                kept.push((v, mv));
            }
        }
        block = next;
    }
    Ok(Mat::from_fn(n, kept.len(), |i, k| kept[k].0[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a diagonal pencil (K = diag(λ), M = I, Ψ = I) the kept modes are the first m unit
    /// vectors; the static response to any load F is then reproduced exactly by projection on
    /// [Φ, R]: Φ Λ_m⁻¹ Φᵀ F + R (RᵀKR)⁻¹ Rᵀ F = K⁻¹ F.
    #[test]
    fn projection_on_kept_and_residual_modes_is_statically_exact() {
        let n = 12;
        let values: Vec<f64> = (1..=n).map(|k| (k * k) as f64).collect();
        let m = 5;
        let psi = Mat::<f64>::identity(n, n);
        let truncated = Mat::<f64>::from_fn(n, n - m, |i, k| if i == m + k { 1.0 } else { 0.0 });
        let loads = Mat::<f64>::from_fn(n, 2, |i, j| ((i + 3 * j) as f64).sin());
        let load_vectors = (0..2)
            .map(|j| (0..n).map(|i| loads[(i, j)]).collect())
            .collect();
        let residual = ResidualModes::from_truncated(
            &psi,
            &values[m..],
            &truncated,
            &ResidualLoad::all(load_vectors, 1),
        )
        .unwrap();
        assert_eq!(residual.len(), 2);
        for j in 0..2 {
            let exact: Vec<f64> = (0..n).map(|i| loads[(i, j)] / values[i]).collect();
            let mut approx = vec![0.0; n];
            for i in 0..m {
                approx[i] = loads[(i, j)] / values[i];
            }
            for (c, &lambda) in residual.eigenvalues.iter().enumerate() {
                let r: Vec<f64> = (0..n).map(|i| residual.shapes[(i, c)]).collect();
                let rtf: f64 = (0..n).map(|i| r[i] * loads[(i, j)]).sum();
                let rkr: f64 = (0..n).map(|i| r[i] * values[i] * r[i]).sum();
                assert!((rkr - lambda).abs() < 1e-10 * lambda);
                for i in 0..n {
                    approx[i] += r[i] * rtf / lambda;
                }
            }
            for i in 0..n {
                assert!(
                    (approx[i] - exact[i]).abs() < 1e-13,
                    "{i}: {} vs {}",
                    approx[i],
                    exact[i]
                );
            }
        }
        for c in 0..residual.len() {
            for i in 0..m {
                assert_eq!(residual.shapes[(i, c)], 0.0);
            }
        }
    }
}
