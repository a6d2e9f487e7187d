//! Dense kernels of the production path: the symmetric eigen-solve of small reduced
//! problems, the Cholesky reduction of a small generalized problem, and products of tall
//! matrices (n × k with n ≫ k) blocked by rows for coarse parallel tasks.

use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::sparse::SparseColMat;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

use super::EigenError;

/// Largest problem the dense solves accept (equations).
pub const MAX_DENSE_SIZE: usize = 4000;

/// Refuses a dense solve of more than [`MAX_DENSE_SIZE`] equations.
pub fn check_size(n: usize) -> Result<(), EigenError> {
    if n > MAX_DENSE_SIZE {
        return Err(EigenError::Input(format!(
            "dense solves take at most {MAX_DENSE_SIZE} equations, the model has {n}"
        )));
    }
    Ok(())
}

/// All eigenvalues λ (ascending) and M-normalised vectors of K φ = λ M φ, by the Cholesky
/// reduction M = L Lᵀ, L⁻¹ K L⁻ᵀ y = λ y, φ = L⁻ᵀ y (Golub & Van Loan, 4th ed., §8.7.2).
pub fn generalized_symmetric(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
) -> Result<(Vec<f64>, Mat<f64>), EigenError> {
    let n = k.nrows();
    check_size(n)?;
    let (k, m) = (k.to_dense(), m.to_dense());
    let llt = m
        .llt(Side::Lower)
        .map_err(|_| EigenError::Input("the mass matrix is not positive definite".into()))?;
    let l = llt.L();
    let mut a = k.clone();
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let mut a = a.transpose().to_owned();
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let a = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let (values, y) = symmetric_eigen(a);
    let mut vectors = Mat::<f64>::from_fn(n, n, |i, j| y[(i, j)]);
    solve_upper_triangular_in_place(l.transpose(), vectors.as_mut(), Par::Seq);
    Ok((values, vectors))
}

/// Eigenvalues (ascending) and orthonormal eigenvectors of a dense symmetric matrix, by
/// nalgebra's implicit symmetric QR (Golub & Van Loan §8.3), not faer's `self_adjoint_eigen`,
/// whose eigenpairs (faer 0.24) have O(1) residuals on FE pencils of ~1 500 DOF
/// (docs/numerics.md).
pub fn symmetric_eigen(a: nalgebra::DMatrix<f64>) -> (Vec<f64>, nalgebra::DMatrix<f64>) {
    let n = a.nrows();
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let vectors = nalgebra::DMatrix::<f64>::from_fn(n, n, |r, c| eig.eigenvectors[(r, order[c])]);
    (values, vectors)
}

/// Rows per task of the row-blocked products below.
const ROW_BLOCK: usize = 4096;

/// The dot product of column i of `a` with column k of `b`.
pub fn dot_columns(a: MatRef<'_, f64>, i: usize, b: MatRef<'_, f64>, k: usize) -> f64 {
    a.col(i)
        .iter()
        .zip(b.col(k).iter())
        .map(|(x, y)| x * y)
        .sum()
}

/// Column `c` of an owned matrix as a slice.
pub fn column(a: &Mat<f64>, c: usize) -> &[f64] {
    a.col(c).try_as_col_major().expect("contiguous").as_slice()
}

/// Aᵀ B for tall A (n × k) and B (n × p), as a sum over row blocks computed in parallel,
/// each block by a sequential product. Coarse tasks keep the products fast when another
/// process holds a core: rayon then runs the blocks on the threads it has, while a
/// fine-grained parallel product waits for the descheduled thread (measured 190 ms instead of
/// 18 ms for a 22 000 × 400 by 22 000 × 16 product on this machine under load).
pub fn tall_transpose_times(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    use rayon::prelude::*;
    let (n, k, p) = (a.nrows(), a.ncols(), b.ncols());
    let blocks = n.div_ceil(ROW_BLOCK).max(1);
    (0..blocks)
        .into_par_iter()
        .map(|i| {
            let start = i * ROW_BLOCK;
            let rows = ROW_BLOCK.min(n - start);
            let mut c = Mat::<f64>::zeros(k, p);
            matmul(
                c.as_mut(),
                Accum::Replace,
                a.subrows(start, rows).transpose(),
                b.subrows(start, rows),
                1.0,
                Par::Seq,
            );
            c
        })
        .collect::<Vec<_>>()
        .into_iter()
        // Summed in block order, so the result does not depend on how rayon split the work.
        .fold(Mat::<f64>::zeros(k, p), |x, y| x + y)
}

/// Rows per task of [`tall_times_add`]: a 512-row block of a 16-column C stays in the L1/L2
/// cache while the k columns of A stream past it (a 104 717 × 500 by 500 × 16 product: 17 GF/s
/// with 4 096-row blocks, 22 GF/s with 512).
const TIMES_ROW_BLOCK: usize = 512;

/// C ← C + α A B for tall C (n × p) and A (n × k), in parallel over row blocks of C (see
/// [`tall_transpose_times`]).
pub fn tall_times_add(c: MatMut<'_, f64>, a: MatRef<'_, f64>, b: MatRef<'_, f64>, alpha: f64) {
    use rayon::prelude::*;
    let n = c.nrows();
    let mut parts = Vec::new();
    let mut rest = c;
    let mut start = 0;
    while rest.nrows() > TIMES_ROW_BLOCK {
        let (head, tail) = rest.split_at_row_mut(TIMES_ROW_BLOCK);
        parts.push((start, head));
        start += TIMES_ROW_BLOCK;
        rest = tail;
    }
    parts.push((start, rest));
    debug_assert_eq!(start + parts.last().map_or(0, |p| p.1.nrows()), n);
    parts.into_par_iter().for_each(|(start, part)| {
        let rows = part.nrows();
        matmul(part, Accum::Add, a.subrows(start, rows), b, alpha, Par::Seq);
    });
}
