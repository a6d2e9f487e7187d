//! Sparse–dense products on faer column-compressed matrices.

use faer::sparse::SparseColMat;
use faer::{Mat, MatMut, MatRef};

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

/// A X for a symmetric A stored in full (both triangles) and dense X, as the gather
/// (A X)_i = Σ_j A_ji X_j over column i of A, which equals row i by symmetry: each output row
/// is one fixed sequential sum, so the rows can be computed in parallel blocks and the result
/// does not depend on the thread count. Up to [`GATHER_COLUMNS`] columns of X are carried
/// together (interleaved by row), so each entry of A is read once per group of columns
/// instead of once per column, while the rows of X that one row of A touches stay in cache.
pub fn symmetric_matmat(a: &SparseColMat<usize, f64>, x: MatRef<'_, f64>) -> Mat<f64> {
    gather(a, &[a.val()], x).pop().expect("one product")
}

/// (A X, B X) for symmetric A and B stored in full on the same pattern, in one pass over the
/// pattern ([`symmetric_matmat`] for each).
pub fn symmetric_matmat_pair(
    a: &SparseColMat<usize, f64>,
    b: &SparseColMat<usize, f64>,
    x: MatRef<'_, f64>,
) -> (Mat<f64>, Mat<f64>) {
    assert!(
        a.symbolic().col_ptr() == b.symbolic().col_ptr()
            && a.symbolic().row_idx() == b.symbolic().row_idx(),
        "symmetric_matmat_pair needs one pattern"
    );
    let mut out = gather(a, &[a.val(), b.val()], x);
    let bx = out.pop().expect("two products");
    let ax = out.pop().expect("two products");
    (ax, bx)
}

/// The products with the matrices of `a`'s pattern and the value arrays `values`.
fn gather(a: &SparseColMat<usize, f64>, values: &[&[f64]], x: MatRef<'_, f64>) -> Vec<Mat<f64>> {
    use rayon::prelude::*;
    debug_assert_eq!(a.nrows(), a.ncols());
    debug_assert_eq!(a.ncols(), x.nrows());
    let (n, p) = (x.nrows(), x.ncols());
    let (col_ptr, row_idx) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    let mut y: Vec<Mat<f64>> = values.iter().map(|_| Mat::<f64>::zeros(n, p)).collect();
    let mut rows = vec![[0.0; GATHER_COLUMNS]; n];
    let mut first = 0;
    while first < p {
        let width = GATHER_COLUMNS.min(p - first);
        for k in 0..width {
            for (row, &v) in rows.iter_mut().zip(x.col(first + k).iter()) {
                row[k] = v;
            }
        }
        for row in rows.iter_mut() {
            row[width..].fill(0.0);
        }
        // Disjoint row blocks of every output, one task each.
        let mut tasks: Vec<(usize, Vec<MatMut<'_, f64>>)> = Vec::new();
        let mut rests: Vec<MatMut<'_, f64>> = y
            .iter_mut()
            .map(|m| m.as_mut().subcols_mut(first, width))
            .collect();
        let mut start = 0;
        while start < n {
            let take = GATHER_ROWS.min(n - start);
            let mut heads = Vec::with_capacity(rests.len());
            let mut tails = Vec::with_capacity(rests.len());
            for rest in rests {
                let (head, tail) = rest.split_at_row_mut(take);
                heads.push(head);
                tails.push(tail);
            }
            tasks.push((start, heads));
            rests = tails;
            start += take;
        }
        let rows = &rows;
        tasks.into_par_iter().for_each(|(start, mut outputs)| {
            let mut sums = vec![[0.0; GATHER_COLUMNS]; values.len()];
            for r in 0..outputs[0].nrows() {
                let i = start + r;
                sums.iter_mut().for_each(|s| *s = [0.0; GATHER_COLUMNS]);
                for q in col_ptr[i]..col_ptr[i + 1] {
                    let xj = &rows[row_idx[q]];
                    for (sum, vals) in sums.iter_mut().zip(values) {
                        let v = vals[q];
                        for (s, xk) in sum.iter_mut().zip(xj) {
                            *s += v * xk;
                        }
                    }
                }
                for (out, sum) in outputs.iter_mut().zip(&sums) {
                    for (k, &s) in sum.iter().enumerate().take(width) {
                        out[(r, k)] = s;
                    }
                }
            }
        });
        first += width;
    }
    y
}

/// Rows per parallel task of [`symmetric_matmat`].
const GATHER_ROWS: usize = 2048;

/// Columns of X carried together by [`symmetric_matmat`].
const GATHER_COLUMNS: usize = 16;

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    /// The gather products equal the column-by-column scatter product on a symmetric matrix
    /// with more rows than one parallel task and more columns than one group.
    #[test]
    fn symmetric_gather_matches_scatter() {
        let n = 2 * GATHER_ROWS + 37;
        let mut triplets = Vec::new();
        for i in 0..n {
            triplets.push(Triplet::new(i, i, 4.0 + (i % 7) as f64));
            for (d, v) in [(1, -1.25), (97, 0.5), (1999, -0.3)] {
                if i + d < n {
                    let v = v * (1.0 + (i % 5) as f64);
                    triplets.push(Triplet::new(i + d, i, v));
                    triplets.push(Triplet::new(i, i + d, v));
                }
            }
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).unwrap();
        let b_values: Vec<f64> = a.val().iter().map(|v| 2.0 * v + 1.0).collect();
        let b = SparseColMat::new(a.symbolic().to_owned().unwrap(), b_values);
        let x = Mat::<f64>::from_fn(n, GATHER_COLUMNS + 5, |i, k| {
            ((i * 31 + k * 17) % 101) as f64 / 101.0 - 0.5
        });
        let reference_a = matmat(&a, &x);
        let reference_b = matmat(&b, &x);
        let single = symmetric_matmat(&a, x.as_ref());
        let (pa, pb) = symmetric_matmat_pair(&a, &b, x.as_ref());
        for k in 0..x.ncols() {
            for i in 0..n {
                for (got, want) in [
                    (single[(i, k)], reference_a[(i, k)]),
                    (pa[(i, k)], reference_a[(i, k)]),
                    (pb[(i, k)], reference_b[(i, k)]),
                ] {
                    assert!((got - want).abs() <= 1e-13 * (1.0 + want.abs()));
                }
            }
        }
    }
}
