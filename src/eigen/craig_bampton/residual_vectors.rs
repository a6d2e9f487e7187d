//! Blocks of residual vectors of a substructure's interface loads, M-orthonormal to its
//! fixed-interface modes and to each other.

use faer::{Mat, MatRef};

use super::super::dense_ops::{dot_columns, symmetric_eigen, tall_times_add, tall_transpose_times};
use super::super::factor::ShiftedFactor;
use super::super::sparse_ops::symmetric_matmat;
use crate::fe::SystemMatrices;

/// Residual vectors of the loads F (columns) to `depth` Krylov blocks, as
/// [`super::super::residual_modes::residual_vectors`] but blocked for hundreds of loads:
/// X₁ = K⁻¹F, X_{d+1} = K⁻¹ M X_d, each block M-orthogonalised twice against the modes Φ and
/// the blocks before it (matrix products), then M-orthonormalised through the eigenvectors of
/// its Gram matrix XᵀMX (twice), dropping the directions whose M-norm fell below 1e−12 of the
/// unit-normalised column's (already spanned: [`RESIDUAL_DROP`]). Empty for depth 0.
pub(super) fn block_residual_vectors(
    interior: &SystemMatrices,
    factor: &ShiftedFactor<'_>,
    modes: MatRef<'_, f64>,
    loads: MatRef<'_, f64>,
    depth: usize,
) -> Mat<f64> {
    let n = interior.size();
    let mass_modes = symmetric_matmat(&interior.mass, modes);
    let mut kept: Vec<(Mat<f64>, Mat<f64>)> = Vec::new();
    for _ in 0..depth {
        // The next block's right-hand side: the loads, then M times the last block.
        let mut x = kept
            .last()
            .map_or_else(|| loads.to_owned(), |(_, mq)| mq.clone());
        factor.solve_in_place(x.as_mut());
        // Unit M-norm columns, so that the drop tolerance is relative.
        let mx = symmetric_matmat(&interior.mass, x.as_ref());
        for c in 0..x.ncols() {
            let norm = dot_columns(x.as_ref(), c, mx.as_ref(), c).max(0.0).sqrt();
            if norm > 0.0 {
                x.col_mut(c).iter_mut().for_each(|v| *v /= norm);
            }
        }
        // Deflate twice and orthonormalise, dropping what deflation left below the threshold;
        // then deflate the unit directions once more: one that kept its size is new, one that
        // lost more than half of it was round-off magnified by its normalisation (a load
        // already spanned, as when the modes fill a small substructure) and is dropped.
        let mut mx = Mat::<f64>::zeros(n, 0);
        for (passes, drop_below) in [(2, RESIDUAL_DROP), (1, 0.25)] {
            for _pass in 0..passes {
                let c = tall_transpose_times(mass_modes.as_ref(), x.as_ref());
                tall_times_add(x.as_mut(), modes, c.as_ref(), -1.0);
                for (q, mq) in &kept {
                    let c = tall_transpose_times(mq.as_ref(), x.as_ref());
                    tall_times_add(x.as_mut(), q.as_ref(), c.as_ref(), -1.0);
                }
            }
            (x, mx) = gram_orthonormal(interior, x, drop_below);
        }
        if x.ncols() == 0 {
            break;
        }
        kept.push((x, mx));
    }
    let total: usize = kept.iter().map(|(q, _)| q.ncols()).sum();
    let mut residual = Mat::<f64>::zeros(n, total);
    let mut column = 0;
    for (q, _) in &kept {
        residual.subcols_mut(column, q.ncols()).copy_from(q);
        column += q.ncols();
    }
    residual
}

/// A residual direction is dropped when deflation left less than 1e−12 of its M-norm (the
/// squared norm below this): round-off of the two Gram–Schmidt passes is ~1e−15, and the
/// directions left at 1e−8…1e−12 still carry accuracy (dropping below 1e−8 took the solid
/// test track's error with two blocks from 4e−12 to 4e−10).
const RESIDUAL_DROP: f64 = 1e-24;

/// Q = X U D^{-1/2} for the eigenpairs (D, U) of XᵀMX with D above `drop_below`, and MQ: an
/// M-orthonormal basis of what X spans beyond that tolerance. With columns of unit M-norm before their
/// deflation, D is the squared M-norm left of a unit combination, so the threshold is
/// absolute — not relative to the block's largest remainder, which may itself be small when
/// the block is nearly spanned (a relative threshold kept a round-off direction there, and
/// the reduced M lost its definiteness).
fn gram_orthonormal(
    interior: &SystemMatrices,
    x: Mat<f64>,
    drop_below: f64,
) -> (Mat<f64>, Mat<f64>) {
    let mx = symmetric_matmat(&interior.mass, x.as_ref());
    let g = tall_transpose_times(x.as_ref(), mx.as_ref());
    let p = g.nrows();
    let (values, vectors) = symmetric_eigen(nalgebra::DMatrix::from_fn(p, p, |i, j| {
        0.5 * (g[(i, j)] + g[(j, i)])
    }));
    let keep: Vec<usize> = (0..p)
        .filter(|&k| values[k] > drop_below && values[k] > 0.0)
        .collect();
    let transform = Mat::<f64>::from_fn(p, keep.len(), |i, c| {
        vectors[(i, keep[c])] / values[keep[c]].sqrt()
    });
    let mut q = Mat::<f64>::zeros(x.nrows(), keep.len());
    tall_times_add(q.as_mut(), x.as_ref(), transform.as_ref(), 1.0);
    let mut mq = Mat::<f64>::zeros(x.nrows(), keep.len());
    tall_times_add(mq.as_mut(), mx.as_ref(), transform.as_ref(), 1.0);
    (q, mq)
}
