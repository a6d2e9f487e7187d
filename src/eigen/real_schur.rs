//! Eigenvalues and eigenvectors of a dense real non-symmetric matrix from its real Schur
//! form A = Q T Qᵀ (nalgebra's Francis double-shift QR, with an iteration cap so it cannot
//! hang), the eigenvectors by back substitution on the quasi-triangular T (as LAPACK's
//! dtrevc: Golub & Van Loan, 4th ed., §7.6.4) and z = Q y.
//!
//! Used for the companion problem instead of faer 0.24.4's real `Eigen`, which looped without
//! end (in its aggressive-early-deflation Schur swap) on a friction-coupled companion matrix of
//! order ~200 (docs/numerics.md); from order 1 000 on, faer's complex path is used instead
//! ([`super::complex_schur`]), which is bounded and blocked.

use faer::c64;
use nalgebra::DMatrix;

use super::EigenError;

/// Eigenvalues λ_k and right eigenvectors z_k (A z_k = λ_k z_k, ‖z_k‖ = 1) of a real matrix.
pub fn real_eigen(a: DMatrix<f64>) -> Result<(Vec<c64>, Vec<Vec<c64>>), EigenError> {
    let n = a.nrows();
    let norm = a.norm().max(f64::MIN_POSITIVE);
    let schur =
        nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 100 * n.max(10)).ok_or_else(|| {
            EigenError::NotConverged {
                detail: format!(
                    "the real Schur decomposition of a {n}×{n} matrix did not converge"
                ),
            }
        })?;
    let (q, t) = schur.unpack();
    let small = f64::EPSILON * norm;
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    let mut k = 0;
    while k < n {
        let pair = k + 1 < n && t[(k + 1, k)] != 0.0;
        if pair {
            let (a11, a12, a21, a22) = (t[(k, k)], t[(k, k + 1)], t[(k + 1, k)], t[(k + 1, k + 1)]);
            let mean = 0.5 * (a11 + a22);
            let disc = 0.25 * (a11 - a22).powi(2) + a12 * a21;
            let lambda = c64::new(mean, (-disc).max(0.0).sqrt());
            // Null vector of the 2×2 block: (a12, λ − a11) or (λ − a22, a21).
            let first = (c64::new(a12, 0.0), lambda - c64::new(a11, 0.0));
            let second = (lambda - c64::new(a22, 0.0), c64::new(a21, 0.0));
            let start = if first.0.norm() + first.1.norm() >= second.0.norm() + second.1.norm() {
                first
            } else {
                second
            };
            let y = back_substitute(&t, k, Some(start), lambda, small);
            let z = normalised(&q, &y);
            let conj: Vec<c64> = z.iter().map(|x| x.conj()).collect();
            values.push(lambda);
            vectors.push(z);
            values.push(lambda.conj());
            vectors.push(conj);
            k += 2;
        } else {
            let lambda = c64::new(t[(k, k)], 0.0);
            let y = back_substitute(&t, k, None, lambda, small);
            values.push(lambda);
            vectors.push(normalised(&q, &y));
            k += 1;
        }
    }
    Ok((values, vectors))
}

/// Solves (T − λI) y = 0 with y_j = 0 below the block at `k` (one row, or two with the start
/// vector of the 2×2 block), going upward; near-zero pivots are replaced by `small`.
fn back_substitute(
    t: &DMatrix<f64>,
    k: usize,
    block: Option<(c64, c64)>,
    lambda: c64,
    small: f64,
) -> Vec<c64> {
    let n = t.nrows();
    let mut y = vec![c64::new(0.0, 0.0); n];
    let top = match block {
        Some((y0, y1)) => {
            y[k] = y0;
            y[k + 1] = y1;
            k
        }
        None => {
            y[k] = c64::new(1.0, 0.0);
            k
        }
    };
    let last = if block.is_some() { k + 1 } else { k };
    // At a zero pivot (λ repeated on the diagonal of T) the equation is consistent when its
    // right-hand side is at rounding level: ≤ 1e3 ε ‖T‖ max|y| (|small| = ε‖A‖ = ε‖T‖).
    let consistent = |b: f64, y: &[c64]| -> bool {
        b <= 1e3 * small * y.iter().map(|v| v.norm()).fold(0.0, f64::max)
    };
    let rhs = |y: &[c64], i: usize| -> c64 {
        -(i + 1..=last)
            .map(|j| y[j] * t[(i, j)])
            .fold(c64::new(0.0, 0.0), |a, b| a + b)
    };
    let mut i = top as isize - 1;
    while i >= 0 {
        let r = i as usize;
        if r > 0 && t[(r, r - 1)] != 0.0 {
            // A 2×2 block in rows r−1, r.
            let p = r - 1;
            let (b1, b2) = (rhs(&y, p), rhs(&y, r));
            let m11 = c64::new(t[(p, p)], 0.0) - lambda;
            let m12 = c64::new(t[(p, r)], 0.0);
            let m21 = c64::new(t[(r, p)], 0.0);
            let m22 = c64::new(t[(r, r)], 0.0) - lambda;
            let det = m11 * m22 - m12 * m21;
            // |det| = |λ₁ − λ||λ₂ − λ| ≈ |λ₁ − λ| · 2|Im λ|: rounding level is ε‖T‖².
            let tiny_det = small * small / f64::EPSILON;
            let free = if det.norm() < tiny_det {
                semisimple_block_solution([[m11, m12], [m21, m22]], [b1, b2], &consistent, &y)
            } else {
                None
            };
            if let Some([y0, y1]) = free {
                // λ repeats here and the equations are consistent: a second eigenvector of
                // a semisimple eigenvalue (the minimum-norm solution on this block).
                y[p] = y0;
                y[r] = y1;
            } else {
                let det = if det.norm() < tiny_det {
                    c64::new(tiny_det, 0.0)
                } else {
                    det
                };
                y[p] = (b1 * m22 - m12 * b2) / det;
                y[r] = (m11 * b2 - m21 * b1) / det;
            }
            i -= 2;
        } else {
            let pivot = c64::new(t[(r, r)], 0.0) - lambda;
            let b = rhs(&y, r);
            y[r] = if pivot.norm() >= small {
                b / pivot
            } else if consistent(b.norm(), &y) {
                // A repeated semisimple eigenvalue: this component is free.
                c64::new(0.0, 0.0)
            } else {
                b / c64::new(small, 0.0)
            };
            i -= 1;
        }
        // Rescale to avoid overflow when pivots are tiny.
        let big = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
        if big > 1e100 {
            y.iter_mut().for_each(|v| *v /= big);
        }
    }
    y
}

/// The minimum-norm solution of a singular (rank-one) 2 × 2 block M y = b when the two
/// equations agree (`consistent` judges the disagreement), None otherwise.
fn semisimple_block_solution(
    m: [[c64; 2]; 2],
    b: [c64; 2],
    consistent: &dyn Fn(f64, &[c64]) -> bool,
    y: &[c64],
) -> Option<[c64; 2]> {
    let row_norm = |row: &[c64; 2]| row[0].norm_sqr() + row[1].norm_sqr();
    let (lead, other) = if row_norm(&m[0]) >= row_norm(&m[1]) {
        (0, 1)
    } else {
        (1, 0)
    };
    let norm = row_norm(&m[lead]);
    if norm == 0.0 {
        return consistent(b[0].norm().max(b[1].norm()), y).then_some([c64::new(0.0, 0.0); 2]);
    }
    let scale = b[lead] / norm;
    let solution = [m[lead][0].conj() * scale, m[lead][1].conj() * scale];
    let mismatch = m[other][0] * solution[0] + m[other][1] * solution[1] - b[other];
    consistent(mismatch.norm(), y).then_some(solution)
}

/// z = Q y, scaled to unit norm.
fn normalised(q: &DMatrix<f64>, y: &[c64]) -> Vec<c64> {
    let n = q.nrows();
    let mut z = vec![c64::new(0.0, 0.0); n];
    for (j, yj) in y.iter().enumerate() {
        if yj.re == 0.0 && yj.im == 0.0 {
            continue;
        }
        for (i, zi) in z.iter_mut().enumerate() {
            *zi += *yj * q[(i, j)];
        }
    }
    let norm = z.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    if norm > 0.0 {
        z.iter_mut().for_each(|v| *v /= norm);
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenpairs_of_a_random_matrix_have_small_residuals() {
        let n = 60;
        let mut seed = 12345u64;
        let a = DMatrix::<f64>::from_fn(n, n, |_, _| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        });
        let (values, vectors) = real_eigen(a.clone()).unwrap();
        assert_eq!(values.len(), n);
        assert!(
            values.iter().any(|v| v.im != 0.0),
            "a random matrix has complex pairs"
        );
        for (lambda, z) in values.iter().zip(&vectors) {
            let residual: f64 = (0..n)
                .map(|i| {
                    ((0..n)
                        .map(|j| z[j] * a[(i, j)])
                        .fold(c64::new(0.0, 0.0), |s, x| s + x)
                        - *lambda * z[i])
                        .norm_sqr()
                })
                .sum::<f64>()
                .sqrt();
            assert!(
                residual < 1e-12 * a.norm(),
                "λ = {lambda}: residual {residual}"
            );
        }
    }
}
