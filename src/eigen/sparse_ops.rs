//! Sparse–dense products on faer column-compressed matrices.

use faer::sparse::SparseColMat;
use faer::Mat;

/// y = A x for a column-compressed A.
pub fn matvec(a: &SparseColMat<usize, f64>, x: &[f64], y: &mut [f64]) {
    debug_assert_eq!(a.ncols(), x.len());
    debug_assert_eq!(a.nrows(), y.len());
    y.fill(0.0);
    let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for (j, &xj) in x.iter().enumerate() {
        if xj == 0.0 {
            continue;
        }
        for p in col_ptr[j]..col_ptr[j + 1] {
            y[row_idx[p]] += values[p] * xj;
        }
    }
}

/// A X for a column-compressed A and dense X (columns in parallel).
pub fn matmat(a: &SparseColMat<usize, f64>, x: &Mat<f64>) -> Mat<f64> {
    use rayon::prelude::*;
    let columns: Vec<Vec<f64>> = (0..x.ncols())
        .into_par_iter()
        .map(|k| {
            let column: Vec<f64> = (0..x.nrows()).map(|i| x[(i, k)]).collect();
            let mut y = vec![0.0; a.nrows()];
            matvec(a, &column, &mut y);
            y
        })
        .collect();
    Mat::from_fn(a.nrows(), x.ncols(), |i, k| columns[k][i])
}

/// Euclidean dot product.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Euclidean norm.
pub fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}
