//! Eigenpairs of a large dense real matrix through faer's complex Schur form: the matrix is
//! taken as complex and reduced by faer's blocked Hessenberg reduction and multishift QR with
//! aggressive early deflation (Braman, Byers & Mathias 2002), the eigenvectors by its
//! triangular back substitution. The spectrum of a real matrix is closed under conjugation;
//! the complex solve returns each pair as two separately computed eigenvalues, so the members
//! with Im λ > 0 are kept and their partners are replaced by the exact conjugates (λ̄, z̄), and
//! the real eigenvalues (|Im λ| ≤ 1e−10 of the spectral radius, as
//! [`is_real`]) get Im λ = 0: the result has the form of
//! [`super::real_schur::real_eigen`]'s.
//!
//! Why not faer's real path: its real Schur swap looped without end on a companion of order
//! ≈ 200 (docs/numerics.md). The complex path swaps 1×1 blocks only, and every loop of its
//! QR is bounded (an iteration cap of 30·max(10, n) sweeps, deflation windows that shrink each
//! pass). Why not nalgebra at every size: its unblocked, single-threaded Francis QR took
//! 243 s on the paper-size companion of order 3 606, faer's complex path 69 s (same machine, a
//! companion-like test matrix of that order; order 1 200: 8.4 s against 3.4 s).

use faer::linalg::solvers::Eigen;
use faer::{c64, Mat, MatRef};

use super::EigenError;

/// Eigenvalues λ_k and right eigenvectors z_k (A z_k = λ_k z_k, ‖z_k‖ = 1) of a real matrix,
/// in conjugate pairs (λ, z), (λ̄, z̄) and real eigenvalues.
pub fn real_eigen_by_complex_schur(
    a: MatRef<'_, f64>,
) -> Result<(Vec<c64>, Vec<Vec<c64>>), EigenError> {
    let n = a.nrows();
    let complex = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a[(i, j)], 0.0));
    let evd = Eigen::<f64>::new(complex.as_ref()).map_err(|e| EigenError::NotConverged {
        detail: format!("the complex Schur decomposition of a {n}×{n} matrix: {e:?}"),
    })?;
    let (s, u) = (evd.S(), evd.U());
    let scale = (0..n).map(|k| s[k].norm()).fold(0.0, f64::max);
    let mut values = Vec::with_capacity(n);
    let mut vectors = Vec::with_capacity(n);
    let (mut above, mut below) = (0, 0);
    for k in 0..n {
        let lambda = s[k];
        let z: Vec<c64> = normalised((0..n).map(|i| u[(i, k)]).collect());
        if is_real(lambda, scale) {
            values.push(c64::new(lambda.re, 0.0));
            vectors.push(z);
        } else if lambda.im > 0.0 {
            above += 1;
            values.push(lambda.conj());
            vectors.push(z.iter().map(|x| x.conj()).collect());
            values.push(lambda);
            vectors.push(z);
        } else {
            below += 1;
        }
    }
    if above != below {
        return Err(EigenError::NotConverged {
            detail: format!(
                "the complex Schur decomposition of a {n}×{n} real matrix gave {above} eigenvalues above the real axis and {below} below"
            ),
        });
    }
    Ok((values, vectors))
}

fn normalised(z: Vec<c64>) -> Vec<c64> {
    let norm = z.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
    if norm > 0.0 {
        z.into_iter().map(|x| x / norm).collect()
    } else {
        z
    }
}

/// Whether an eigenvalue counts as real (an overdamped motion or a divergence): |Im λ| at
/// most 1e−10 of the spectral radius `scale`.
pub fn is_real(lambda: c64, scale: f64) -> bool {
    lambda.im.abs() <= 1e-10 * scale
}

#[cfg(test)]
mod tests {
    use super::super::real_schur::real_eigen;
    use super::*;

    /// A companion-like matrix [0 I; −K −C] with coupled K and C: lightly damped pairs, and
    /// two overdamped coordinates that give real eigenvalues.
    fn companion(half: usize) -> Mat<f64> {
        let n = 2 * half;
        let mut a = Mat::<f64>::zeros(n, n);
        for i in 0..half {
            a[(i, half + i)] = 1.0;
            let w = 10.0 + 100.0 * i as f64;
            for j in 0..half {
                let coupling = ((3 * i + 7 * j) % 11) as f64 - 5.0;
                a[(half + i, j)] = if i == j { -w * w } else { coupling };
                let damping = if i == j && i < 2 { 4.0 * w } else { 0.02 * w };
                a[(half + i, half + j)] = if i == j { -damping } else { 0.01 * coupling };
            }
        }
        a
    }

    #[test]
    fn equals_the_real_schur_solve_in_conjugate_pairs() {
        let a = companion(60);
        let n = a.nrows();
        let (values, vectors) = real_eigen_by_complex_schur(a.as_ref()).expect("converges");
        let (reference, _) =
            real_eigen(nalgebra::DMatrix::from_fn(n, n, |i, j| a[(i, j)])).expect("converges");
        assert_eq!(values.len(), n);
        let order = |v: &[c64]| {
            let mut v = v.to_vec();
            v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
            v
        };
        // Both solves are backward stable; the eigenvalues of this non-normal matrix (‖A‖ ≈
        // 4e7 against |λ| ≤ 6e3) agree to ≈ 5e−10 |λ|.
        for (x, y) in order(&values).iter().zip(order(&reference).iter()) {
            assert!((x - y).norm() < 1e-8 * y.norm(), "{x} vs {y}");
        }
        let real = values.iter().filter(|v| v.im == 0.0).count();
        assert_eq!(
            real, 4,
            "two overdamped coordinates, two real eigenvalues each"
        );
        for k in 0..n {
            let z = Mat::<c64>::from_fn(n, 1, |i, _| vectors[k][i]);
            let az = Mat::<c64>::from_fn(n, 1, |i, _| {
                (0..n).map(|j| vectors[k][j] * a[(i, j)]).sum::<c64>()
            });
            let residual = (0..n)
                .map(|i| (az[(i, 0)] - values[k] * z[(i, 0)]).norm_sqr())
                .sum::<f64>()
                .sqrt();
            assert!(residual < 1e-12 * a.norm_l2(), "pair {k}: {residual:e}");
            if values[k].im > 0.0 {
                let partner = values.iter().position(|v| *v == values[k].conj());
                assert!(partner.is_some(), "λ̄ of {} returned exactly", values[k]);
            }
        }
    }
}
