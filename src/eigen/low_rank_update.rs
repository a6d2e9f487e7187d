//! Eigenvalues and eigenvectors of a low-rank update A = A₀ + U Wᵀ of a diagonalised real
//! matrix A₀ = V D V⁻¹, from the secular determinant, in O(n²) instead of the O(n³) of a new
//! dense solve.
//!
//! With Ũ = V⁻¹U and W̃ = VᵀW (n × r, r ≪ n), A is similar to D + Ũ W̃ᵀ, and Sylvester's
//! identity det(I_n + X Yᵀ) = det(I_r + Yᵀ X) gives
//!
//! ```text
//! det(A − λI) = Π_k (d_k − λ) · det S(λ),   S(λ) = I_r + Σ_k w̃_k ũ_kᵀ / (d_k − λ)
//! ```
//!
//! (ũ_k, w̃_k the k-th rows of Ũ, W̃). Each eigenvalue λ_i is followed from the pole d_i it
//! starts at (plus its first-order shift ũ_iᵀw̃_i). Taking the pole out of S, with
//! A_i(λ) = I_r + Σ_{k≠i} w̃_k ũ_kᵀ/(d_k − λ), the matrix-determinant lemma gives
//!
//! ```text
//! det(A − λI) = Π_{k≠i}(d_k − λ) · det A_i(λ) · q_i(λ),   q_i(λ) = d_i − λ + ũ_iᵀ A_i(λ)⁻¹ w̃_i,
//! ```
//!
//! whose logarithmic derivative is finite at d_i. All eigenvalues are found at once by the
//! Ehrlich–Aberth iteration (Aberth, Math. Comp. 27 (1973); Bini, Numer. Algorithms 13 (1996);
//! Bini & Robol, J. Comput. Appl. Math. 272 (2014) for secular equations):
//!
//! ```text
//! λ_i ← λ_i − 1 / ( p'/p(λ_i) − Σ_{j≠i} 1/(λ_i − λ_j) ),
//! p'/p − Σ_{j≠i} 1/(λ_i − λ_j) = tr(A_i⁻¹A_i') + q_i'/q_i + Σ_{k≠i} (d_k − λ_k)/((λ_i − d_k)(λ_i − λ_k)),
//! ```
//!
//! the last sum pairing each pole with its own eigenvalue so that nothing cancels when the
//! eigenvalues barely move. A real A₀, U, W give conjugate pairs: only the members with
//! Im ≥ 0 are iterated. Poles whose coupling ‖ũ_k‖‖w̃_k‖ is below rounding are eigenvalues
//! of A unchanged (deflated) and leave the iteration.
//!
//! Every result checks itself: the power sums Σλ = tr A and Σλ² = tr A² (computed from A₀,
//! U and W, not from V), the residual of each eigenvector in the similar form, and the
//! similarity residual ‖V⁻¹A₀V − D‖ of the decomposition. Callers fall back to a dense solve
//! when a check fails.

use faer::linalg::solvers::DenseSolveCore;
use faer::{c64, Mat, MatRef};

use super::real_schur::real_eigen;
use super::secular::{RigidPole, Roots, Secular, VectorRequest};
use super::EigenError;

/// Relative error of the power sums Σλ, Σλ² above which the eigenvalues are rejected.
const POWER_SUM_TOLERANCE: f64 = 1e-10;

/// Which eigenpairs of an update the caller wants: eigenvectors of `vectors`, residual checks
/// of `checked` (indices into the eigenvalues).
#[derive(Debug, Clone, Default)]
pub struct Selection {
    /// Eigenvalues whose eigenvectors are formed.
    pub vectors: Vec<usize>,
    /// Eigenvalues whose eigenpair residuals are checked (usually a superset).
    pub checked: Vec<usize>,
}

/// Free rigid-body modes beside A₀ that an update reaches ([`super::secular`]): each is a
/// Jordan block [0 ω_s; 0 0] of the companion, decoupled from A₀, with U non-zero only at its
/// velocity state and W only at its displacement state. The update then solves the matrix
/// [A₀ 0; 0 J] + [U; U_r][W; W_r]ᵀ.
#[derive(Debug, Clone, Copy)]
pub struct RigidCoupling<'a> {
    /// The companion's scale ω_s (rad/s).
    pub omega_s: f64,
    /// W at the rigid modes' displacement states (m × r).
    pub w_displacement: MatRef<'a, f64>,
    /// U at their velocity states (m × r).
    pub u_velocity: MatRef<'a, f64>,
}

impl RigidCoupling<'_> {
    /// P = −ω_s W_dᵀ U_v, its non-zero rows (the columns of W_d that are not zero) and ‖U_v‖.
    fn pole(&self) -> RigidPole {
        let r = self.w_displacement.ncols();
        let p = -self.omega_s * (self.w_displacement.transpose() * self.u_velocity);
        RigidPole {
            p: (0..r * r)
                .map(|e| c64::new(p[(e / r, e % r)], 0.0))
                .collect(),
            rows: (0..r)
                .filter(|&c| self.w_displacement.col(c).iter().any(|&x| x != 0.0))
                .collect(),
            u_velocity_norm: self.u_velocity.norm_l2(),
        }
    }
}

/// A₀ = V D V⁻¹ of a real matrix, kept for updates.
#[derive(Debug, Clone)]
pub struct Diagonalised {
    /// The matrix A₀.
    matrix: Mat<f64>,
    /// Eigenvalues d_k: conjugate pairs adjacent (Im > 0 first), then as the Schur form gives.
    values: Vec<c64>,
    /// Right eigenvectors V (columns, unit norm).
    right: Mat<c64>,
    /// V⁻¹ (its rows are the left eigenvectors), as real and imaginary parts (so that V⁻¹U
    /// for a real U is two real products).
    left: [Mat<f64>; 2],
    /// For each pole, the index of its conjugate partner (itself for a real pole).
    partner: Vec<usize>,
    /// max|d_k|.
    spectral_radius: f64,
    /// tr A₀ and tr A₀².
    traces: [f64; 2],
    /// ‖V⁻¹A₀V − D‖_max / max|d_k|.
    similarity_residual: f64,
    /// The column norms ‖E e_j‖ of the decomposition's error E = V⁻¹A₀V − D.
    error_columns: Vec<f64>,
}

/// Eigenpairs of an updated matrix.
#[derive(Debug, Clone)]
pub struct UpdatedEigen {
    /// All eigenvalues, in the order of the poles they moved from.
    pub values: Vec<c64>,
    /// Eigenvectors (columns, in the original coordinates, rows `rows` only) of the eigenvalues
    /// at `vector_indices`.
    pub vectors: Mat<c64>,
    /// Which eigenvalues the columns of `vectors` belong to.
    pub vector_indices: Vec<usize>,
    /// The eigenvalues that moved away from the rigid modes' zero (2ρ of them; the other
    /// 2m − 2ρ stay at zero); no eigenvectors are formed for them.
    pub rigid_values: Vec<c64>,
    /// The coupling s = W̃ᵀy (+ W_rᵀ z_r) of each eigenvector in `vectors` (r × count): what
    /// the update feeds back, for responses of further decoupled states.
    pub couplings: Mat<c64>,
    /// The same eigenvectors y in the coordinates of D + ŨW̃ᵀ (z = V y).
    pub coordinates: Mat<c64>,
    /// Worst relative residual ‖(V⁻¹AV − λ)y‖ / (max|d_k| ‖y‖) of the checked eigenpairs: the
    /// residual in the similar form D + ŨW̃ᵀ plus a bound on ‖E y‖ for the decomposition's
    /// error E = V⁻¹A₀V − D.
    pub worst_residual: f64,
    /// Relative errors of Σλ and Σλ² against tr A and tr A².
    pub power_sum_errors: [f64; 2],
    /// Aberth sweeps taken.
    pub sweeps: usize,
    /// Poles deflated (coupling below rounding).
    pub deflated: usize,
}

impl Diagonalised {
    /// Diagonalises `a0` (dense real Schur form and back substitution, then V⁻¹ by LU) and
    /// measures how well V⁻¹A₀V = D holds.
    pub fn new(a0: MatRef<'_, f64>) -> Result<Diagonalised, EigenError> {
        let n = a0.nrows();
        if a0.ncols() != n || n == 0 {
            return Err(EigenError::Input(
                "the matrix to diagonalise must be square and not empty".into(),
            ));
        }
        let (values, vectors) = real_eigen(nalgebra::DMatrix::from_fn(n, n, |i, j| a0[(i, j)]))?;
        let right = Mat::<c64>::from_fn(n, n, |i, k| vectors[k][i]);
        let partner = conjugate_partners(&values);
        let left = conjugate_symmetric_rows(right.partial_piv_lu().inverse(), &partner);
        let spectral_radius = values.iter().map(|d| d.norm()).fold(0.0, f64::max);
        let a0_complex = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a0[(i, j)], 0.0));
        let similar = &left * (&a0_complex * &right);
        let left = [
            Mat::<f64>::from_fn(n, n, |i, j| left[(i, j)].re),
            Mat::<f64>::from_fn(n, n, |i, j| left[(i, j)].im),
        ];
        let mut worst: f64 = 0.0;
        let mut error_columns = vec![0.0; n];
        for (j, column) in error_columns.iter_mut().enumerate() {
            for i in 0..n {
                let target = if i == j {
                    values[i]
                } else {
                    c64::new(0.0, 0.0)
                };
                let error = (similar[(i, j)] - target).norm_sqr();
                worst = worst.max(error);
                *column += error;
            }
            *column = column.sqrt();
        }
        let worst = worst.sqrt();
        let traces = [
            (0..n).map(|i| a0[(i, i)]).sum(),
            (0..n)
                .map(|i| (0..n).map(|j| a0[(i, j)] * a0[(j, i)]).sum::<f64>())
                .sum(),
        ];
        Ok(Diagonalised {
            matrix: a0.to_owned(),
            values,
            right,
            left,
            partner,
            spectral_radius: spectral_radius.max(f64::MIN_POSITIVE),
            traces,
            similarity_residual: worst / spectral_radius.max(f64::MIN_POSITIVE),
            error_columns,
        })
    }

    /// An upper bound Σ_j ‖E e_j‖ |y_j| / (max|d_k| ‖y‖) on ‖E y‖ / (max|d_k| ‖y‖): how far y
    /// is from satisfying the true V⁻¹A₀V in place of D. Since V⁻¹(A₀ + UWᵀ)V = D + ŨW̃ᵀ + E,
    /// a pair (λ, y) of the similar form with residual ρ_s has the true residual
    /// ‖(V⁻¹AV − λ)y‖ ≤ ρ_s + ‖E y‖. E is concentrated in the columns of ill-conditioned
    /// clusters of poles, so the bound is small for the modes that stay away from them.
    fn decomposition_error(&self, y: &[c64]) -> f64 {
        let bound: f64 = self
            .error_columns
            .iter()
            .zip(y)
            .map(|(c, v)| c * v.norm_sqr().sqrt())
            .sum();
        let y_norm = y.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        bound / (self.spectral_radius * y_norm.max(f64::MIN_POSITIVE))
    }

    /// ‖V⁻¹A₀V − D‖_max / max|d_k|: how far the decomposition can be trusted.
    pub fn similarity_residual(&self) -> f64 {
        self.similarity_residual
    }

    /// M V for a real M (rows × n): what maps eigenvector coordinates y to M z.
    pub fn times_right(&self, m: MatRef<'_, f64>) -> Mat<c64> {
        let m = Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
        &m * &self.right
    }

    /// W̃ = VᵀW for a real W (n × r); it depends only on W, so callers that keep W keep W̃.
    pub fn project_right(&self, w: MatRef<'_, f64>) -> Mat<c64> {
        let w = Mat::<c64>::from_fn(w.nrows(), w.ncols(), |i, j| c64::new(w[(i, j)], 0.0));
        self.right.transpose() * &w
    }

    /// Ũ = V⁻¹U for a real U (n × r).
    pub fn project_left(&self, u: MatRef<'_, f64>) -> Mat<c64> {
        let (re, im) = (&self.left[0] * u, &self.left[1] * u);
        Mat::from_fn(re.nrows(), re.ncols(), |i, j| {
            c64::new(re[(i, j)], im[(i, j)])
        })
    }

    /// Eigenvalues of A₀ + U Wᵀ (beside the free `rigid` modes, if the update reaches any),
    /// and the eigenvectors (rows `rows` of them) and residual checks of the eigenvalues
    /// `select` picks from the list of those that moved from the poles d_k. `w_tilde` is
    /// [`Self::project_right`] of `w`.
    pub fn update(
        &self,
        u: MatRef<'_, f64>,
        w: MatRef<'_, f64>,
        w_tilde: MatRef<'_, c64>,
        rigid: Option<RigidCoupling<'_>>,
        rows: std::ops::Range<usize>,
        select: impl FnOnce(&[c64]) -> Selection,
    ) -> Result<UpdatedEigen, EigenError> {
        let n = self.values.len();
        let r = u.ncols();
        if u.nrows() != n || w.nrows() != n || w.ncols() != r || w_tilde.nrows() != n {
            return Err(EigenError::Input(format!(
                "a rank-{r} update of an {n} × {n} matrix needs U and W of {n} × {r}"
            )));
        }
        let u_tilde = self.project_left(u);
        let rigid_pole = rigid.map(|r| r.pole());
        let rigid_trace = rigid_pole
            .as_ref()
            .map_or(0.0, |p| (0..r).map(|a| p.p[a * r + a].re).sum());
        let secular = Secular::new(
            &self.values,
            &self.partner,
            u_tilde.as_ref(),
            w_tilde,
            self.spectral_radius,
            rigid_pole,
        );
        let Roots {
            values,
            free: rigid_values,
            inverses,
            sweeps,
        } = secular.roots()?;
        let all: Vec<c64> = values.iter().chain(&rigid_values).copied().collect();
        let power_sum_errors = self.power_sum_errors(u, w, rigid_trace, &all);
        if power_sum_errors
            .iter()
            .any(|e| e.is_nan() || *e > POWER_SUM_TOLERANCE)
        {
            return Err(EigenError::NotConverged {
                detail: format!(
                    "the updated eigenvalues fail the trace checks (Σλ off by {:.1e}, Σλ² by {:.1e})",
                    power_sum_errors[0], power_sum_errors[1]
                ),
            });
        }
        let Selection {
            vectors: vector_indices,
            checked,
        } = select(&values);
        // The residual check covers every eigenpair in `checked`, whichever vectors are kept,
        // so that it does not depend on what the caller needed; each vector is formed once.
        let mut requests: Vec<VectorRequest> = checked
            .iter()
            .map(|&index| VectorRequest {
                index,
                check: true,
                keep: false,
            })
            .collect();
        let mut position = vec![usize::MAX; n];
        for (j, request) in requests.iter().enumerate() {
            position[request.index] = j;
        }
        for &index in &vector_indices {
            match position[index] {
                usize::MAX => {
                    position[index] = requests.len();
                    requests.push(VectorRequest {
                        index,
                        check: false,
                        keep: true,
                    });
                }
                j => requests[j].keep = true,
            }
        }
        let pairs = secular.eigenpairs(&requests, &values, &inverses, &|y| {
            self.decomposition_error(y)
        });
        // A NaN residual counts as the worst (f64::max would drop it).
        let worst = pairs
            .iter()
            .filter_map(|pair| pair.residual)
            .map(|[similar, bound]| similar / self.spectral_radius + bound)
            .map(|residual| {
                if residual.is_nan() {
                    f64::INFINITY
                } else {
                    residual
                }
            })
            .fold(0.0, f64::max);
        let mut y = Mat::<c64>::zeros(n, vector_indices.len());
        let mut couplings = Mat::<c64>::zeros(r, vector_indices.len());
        for (c, &i) in vector_indices.iter().enumerate() {
            let pair = &pairs[position[i]];
            for (k, v) in pair.y.iter().flatten().enumerate() {
                y[(k, c)] = *v;
            }
            for (a, v) in pair.coupling.iter().enumerate() {
                couplings[(a, c)] = *v;
            }
        }
        let vectors = self.right.subrows(rows.start, rows.len()) * &y;
        Ok(UpdatedEigen {
            values,
            vectors,
            vector_indices,
            rigid_values,
            couplings,
            coordinates: y,
            worst_residual: worst,
            power_sum_errors,
            sweeps,
            deflated: secular.deflated.iter().filter(|d| **d).count(),
        })
    }

    /// |Σλ − tr A| / Σ|λ| and |Σλ² − tr A²| / Σ|λ|², with tr A = tr A₀ + tr(WᵀU) and
    /// tr A² = tr A₀² + 2 tr(Wᵀ A₀ U) + tr((WᵀU)²) − 2 tr P: the rigid modes' Jordan blocks J
    /// add nothing to tr A and tr A₀², and W_rᵀ J U_r = −P (their W_rᵀU_r vanishes).
    fn power_sum_errors(
        &self,
        u: MatRef<'_, f64>,
        w: MatRef<'_, f64>,
        rigid_trace: f64,
        values: &[c64],
    ) -> [f64; 2] {
        let wu = w.transpose() * u;
        let wau = w.transpose() * (&self.matrix * u);
        let r = wu.nrows();
        let trace_wu: f64 = (0..r).map(|a| wu[(a, a)]).sum();
        let trace_wau: f64 = (0..r).map(|a| wau[(a, a)]).sum();
        let trace_wu_sq: f64 = (0..r)
            .map(|a| (0..r).map(|b| wu[(a, b)] * wu[(b, a)]).sum::<f64>())
            .sum();
        let trace = self.traces[0] + trace_wu;
        let trace_sq = self.traces[1] + 2.0 * trace_wau + trace_wu_sq - 2.0 * rigid_trace;
        let sum: c64 = values.iter().sum();
        let sum_sq: c64 = values.iter().map(|v| v * v).sum();
        let scale: f64 = values
            .iter()
            .map(|v| v.norm_sqr().sqrt())
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let scale_sq: f64 = values
            .iter()
            .map(|v| v.norm_sqr())
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        [
            (sum - trace).norm() / scale,
            (sum_sq - trace_sq).norm() / scale_sq,
        ]
    }
}

/// V⁻¹ with the structure of the exact inverse of a real matrix's eigenvectors: the row of a
/// pair's second member the conjugate of the first's, a real pole's row real (an LU inverse
/// keeps it only to rounding). The secular sums rely on it ([`super::secular`]).
fn conjugate_symmetric_rows(mut left: Mat<c64>, partner: &[usize]) -> Mat<c64> {
    for (k, &first) in partner.iter().enumerate() {
        for j in 0..left.ncols() {
            left[(k, j)] = match first.cmp(&k) {
                std::cmp::Ordering::Less => left[(first, j)].conj(),
                std::cmp::Ordering::Equal => c64::new(left[(k, j)].re, 0.0),
                std::cmp::Ordering::Greater => left[(k, j)],
            };
        }
    }
    left
}

/// Each eigenvalue's conjugate partner (itself when real), assuming pairs are adjacent as
/// [`real_eigen`] returns them.
fn conjugate_partners(values: &[c64]) -> Vec<usize> {
    let mut partner: Vec<usize> = (0..values.len()).collect();
    let mut k = 0;
    while k < values.len() {
        if values[k].im != 0.0 && k + 1 < values.len() && values[k + 1] == values[k].conj() {
            partner[k] = k + 1;
            partner[k + 1] = k;
            k += 2;
        } else {
            k += 1;
        }
    }
    partner
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::complex_modes::Companion;

    fn random_matrix(rows: usize, cols: usize, seed: &mut u64) -> Mat<f64> {
        Mat::from_fn(rows, cols, |_, _| {
            *seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
    }

    /// The eigenvalues of `a` by the dense solve, sorted for matching.
    fn dense_values(a: MatRef<'_, f64>) -> Vec<c64> {
        let n = a.nrows();
        let (mut values, _) =
            real_eigen(nalgebra::DMatrix::from_fn(n, n, |i, j| a[(i, j)])).unwrap();
        values.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        values
    }

    /// Largest distance from each updated eigenvalue to the nearest dense one, relative to the
    /// spectral radius, and the same the other way round (so no eigenvalue is missed).
    fn spectrum_distance(updated: &[c64], dense: &[c64]) -> f64 {
        let radius = dense.iter().map(|d| d.norm()).fold(0.0, f64::max);
        let nearest = |x: &c64, set: &[c64]| {
            set.iter()
                .map(|y| (x - y).norm())
                .fold(f64::INFINITY, f64::min)
        };
        let forward = updated
            .iter()
            .map(|x| nearest(x, dense))
            .fold(0.0, f64::max);
        let backward = dense
            .iter()
            .map(|x| nearest(x, updated))
            .fold(0.0, f64::max);
        forward.max(backward) / radius
    }

    fn check_update(a0: &Mat<f64>, u: &Mat<f64>, w: &Mat<f64>) -> UpdatedEigen {
        let n = a0.nrows();
        let diagonalised = Diagonalised::new(a0.as_ref()).unwrap();
        let w_tilde = diagonalised.project_right(w.as_ref());
        let updated = diagonalised
            .update(
                u.as_ref(),
                w.as_ref(),
                w_tilde.as_ref(),
                None,
                0..n,
                |values| {
                    let upper: Vec<usize> =
                        (0..values.len()).filter(|&k| values[k].im >= 0.0).collect();
                    Selection {
                        vectors: upper.clone(),
                        checked: upper,
                    }
                },
            )
            .unwrap();
        let a = a0 + u * w.transpose();
        let distance = spectrum_distance(&updated.values, &dense_values(a.as_ref()));
        assert!(
            distance < 1e-10,
            "eigenvalues differ from the dense solve by {distance:.2e}"
        );
        // The eigenvectors satisfy A z = λ z in the original coordinates.
        let a_complex = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a[(i, j)], 0.0));
        let az = &a_complex * &updated.vectors;
        for (c, &k) in updated.vector_indices.iter().enumerate() {
            let lambda = updated.values[k];
            let (mut residual, mut norm) = (0.0, 0.0);
            for i in 0..n {
                residual += (az[(i, c)] - lambda * updated.vectors[(i, c)]).norm_sqr();
                norm += updated.vectors[(i, c)].norm_sqr();
            }
            let relative = (residual / norm).sqrt() / diagonalised.spectral_radius;
            assert!(
                relative < 1e-9,
                "eigenvector of λ = {lambda} has residual {relative:.2e}"
            );
        }
        updated
    }

    #[test]
    fn rank_two_update_of_a_random_matrix_matches_the_dense_solve() {
        let mut seed = 7u64;
        let a0 = random_matrix(80, 80, &mut seed);
        let u = random_matrix(80, 2, &mut seed);
        let w = random_matrix(80, 2, &mut seed);
        let updated = check_update(&a0, &u, &w);
        assert!(updated.power_sum_errors.iter().all(|e| *e < 1e-12));
    }

    /// K and C (n × n) of a spring chain on the first `chain` coordinates, with dashpots
    /// `damping(i)` to ground; the other coordinates are left free.
    fn damped_chain(
        chain: usize,
        n: usize,
        damping: impl Fn(usize) -> f64,
    ) -> (Mat<f64>, Mat<f64>) {
        let mut k = Mat::<f64>::zeros(n, n);
        let mut c = Mat::<f64>::zeros(n, n);
        for i in 0..chain {
            k[(i, i)] += 2.0e6 * (1.0 + 0.1 * i as f64);
            if i + 1 < chain {
                k[(i, i + 1)] -= 0.9e6;
                k[(i + 1, i)] -= 0.9e6;
            }
            c[(i, i)] = damping(i);
        }
        (k, c)
    }

    /// A damped spring chain with two identical oscillators that nothing couples to (an exactly
    /// repeated pair, deflated), and a friction-like rank-two term K += μ (h₁g₁ᵀ + h₂g₂ᵀ)
    /// strong enough to make modes coalesce (a flutter pair with Re λ > 0).
    #[test]
    fn friction_update_of_a_companion_with_a_repeated_decoupled_pair() {
        let chain = 10;
        let n = chain + 2;
        let (mut k, c) = damped_chain(chain, n, |i| 20.0 * (i % 3) as f64);
        for i in chain..n {
            k[(i, i)] = 3.0e6;
        }
        let m = Mat::<f64>::from_fn(n, n, |i, j| f64::from(u8::from(i == j)));
        let companion = Companion::new(m.as_ref(), c.as_ref(), k.as_ref()).unwrap();
        let mut u = Mat::<f64>::zeros(2 * n, 2);
        let mut w = Mat::<f64>::zeros(2 * n, 2);
        for (j, (row, col)) in [(2, 3), (6, 5)].into_iter().enumerate() {
            let mut h = vec![0.0; n];
            h[row] = 1.0;
            let column = companion.stiffness_column(&h);
            for i in 0..2 * n {
                u[(i, j)] = 2.0e6 * column[i];
            }
            w[(col, j)] = 1.0;
        }
        let updated = check_update(&companion.matrix, &u, &w);
        assert_eq!(
            updated.deflated, 4,
            "the decoupled pair (±iω twice) is deflated"
        );
        assert!(
            updated.values.iter().any(|v| v.re > 1e-6 * v.norm()),
            "the friction coupling is strong enough to destabilise a pair"
        );
    }

    /// Two free masses (K = C = 0: Jordan blocks of the companion) beside a damped chain, and a
    /// stiffness term a gᵀ (a spring and friction) that reaches them: the update with the rigid
    /// modes as a double pole at zero gives the dense eigenvalues of the whole matrix, two of
    /// the four rigid ones moved, two still at zero.
    #[test]
    fn update_reaching_free_rigid_modes_matches_the_dense_solve() {
        rigid_update_matches_the_dense_solve(1.0);
    }

    #[test]
    fn update_reaching_only_free_rigid_modes_matches_the_dense_solve() {
        // No chain mass in g or h: every pole is deflated, only the rigid modes move.
        rigid_update_matches_the_dense_solve(0.0);
    }

    /// A damped chain beside two free masses, updated by a spring along g and friction along
    /// h that reach the free masses, and the chain with weight `chain_weight`.
    fn rigid_update_matches_the_dense_solve(chain_weight: f64) {
        let (chain, rigid) = (8, 2);
        let n = chain + rigid;
        let (k, c) = damped_chain(chain, n, |i| 30.0 + 5.0 * i as f64);
        let m = Mat::<f64>::identity(n, n);
        let companion = Companion::new(m.as_ref(), c.as_ref(), k.as_ref()).unwrap();
        // The spring joins chain mass 3 to the first free mass along g; friction pushes the
        // chain and the second free mass along h.
        let mut g = vec![0.0; n];
        g[3] = chain_weight;
        g[chain] = -0.7;
        let mut h = vec![0.0; n];
        h[5] = chain_weight;
        h[chain + 1] = 0.4;
        let a: Vec<f64> = (0..n).map(|i| 1.5e6 * g[i] + 0.8e6 * h[i]).collect();
        let column = companion.stiffness_column(&a);
        let active: Vec<usize> = (0..chain).chain(n..n + chain).collect();
        let a0 = Mat::<f64>::from_fn(2 * chain, 2 * chain, |i, j| {
            companion.matrix[(active[i], active[j])]
        });
        let u = Mat::<f64>::from_fn(2 * chain, 1, |i, _| column[active[i]]);
        let w = Mat::<f64>::from_fn(2 * chain, 1, |i, _| if i < chain { g[i] } else { 0.0 });
        let w_rigid = Mat::<f64>::from_fn(rigid, 1, |t, _| g[chain + t]);
        let u_rigid = Mat::<f64>::from_fn(rigid, 1, |t, _| column[n + chain + t]);
        let diagonalised = Diagonalised::new(a0.as_ref()).unwrap();
        let w_tilde = diagonalised.project_right(w.as_ref());
        let coupling = RigidCoupling {
            omega_s: companion.omega_s,
            w_displacement: w_rigid.as_ref(),
            u_velocity: u_rigid.as_ref(),
        };
        let updated = diagonalised
            .update(
                u.as_ref(),
                w.as_ref(),
                w_tilde.as_ref(),
                Some(coupling),
                0..2 * chain,
                |_| Selection::default(),
            )
            .unwrap();
        assert_eq!(
            updated.rigid_values.len(),
            2,
            "one column reaches them: ρ = 1"
        );
        let mut all = updated.values.clone();
        all.extend(&updated.rigid_values);
        all.extend([c64::new(0.0, 0.0); 2]);
        let mut full = companion.matrix.clone();
        for i in 0..2 * n {
            for j in 0..n {
                full[(i, j)] += column[i] * g[j];
            }
        }
        // The dense solve finds a defective zero only to about √ε of the scale: compare the
        // zeros by count, the others to 1e−10.
        let dense = dense_values(full.as_ref());
        let radius = dense.iter().map(|d| d.norm()).fold(0.0, f64::max);
        let split = |values: &[c64]| -> (usize, Vec<c64>) {
            let zeros = values.iter().filter(|v| v.norm() < 1e-6 * radius).count();
            let rest = values
                .iter()
                .copied()
                .filter(|v| v.norm() >= 1e-6 * radius)
                .collect();
            (zeros, rest)
        };
        let ((ours_zero, ours), (dense_zero, dense_rest)) = (split(&all), split(&dense));
        assert_eq!(ours_zero, 2);
        assert_eq!(dense_zero, 2);
        let distance = spectrum_distance(&ours, &dense_rest);
        assert!(
            distance < 1e-10,
            "eigenvalues differ from the dense solve by {distance:.2e}"
        );
        assert!(updated
            .rigid_values
            .iter()
            .all(|v| v.norm() > 1e-3 * radius));
        assert!(updated.power_sum_errors.iter().all(|e| *e < 1e-10));
    }
}
