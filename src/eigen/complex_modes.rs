//! Complex modes of the friction-coupled system M q̈ + C q̇ + (K + K_f) q = 0.
//!
//! Like Abaqus' complex eigenvalue extraction (Abaqus Theory Guide §2.5.1), the system is
//! projected onto the real modes Φ of (K, M): M_r = ΦᵀMΦ, C_r = ΦᵀCΦ, K_r = Φᵀ(K + K_f)Φ, and
//! the 2N companion (state-space) problem
//!
//! ```text
//! A z = λ z,   A = [ 0, ω_s I ; −M_r⁻¹K_r/ω_s, −M_r⁻¹C_r ],   z = [ω_s q; λq]
//! ```
//!
//! (scaled by ω_s = √‖M_r⁻¹K_r‖_max so both off-diagonal blocks have one size; the
//! eigenvalues are those of the unscaled form)
//!
//! is solved densely. Each conjugate pair λ = σ ± iω_d gives one mode with frequency
//! f = |Im λ|/2π and effective damping ratio ξ = −2 Re λ/|Im λ| (docs/contracts.md §3; for a viscously
//! damped oscillator of damping ratio ζ this is ξ = 2ζ/√(1 − ζ²)). The mode is unstable when
//! ξ < 0. Real eigenvalues (overdamped motions, or a divergence when λ > 0) are kept apart.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat, MatRef};

pub use super::complex_schur::is_real;
use super::complex_schur::real_eigen_by_complex_schur;
use super::real_modes::RealModes;
use super::real_schur::real_eigen;
use super::sparse_ops::matmat;
use super::EigenError;
use crate::fe::SystemMatrices;

/// One oscillatory complex mode (the member of its conjugate pair with Im λ > 0).
#[derive(Debug, Clone)]
pub struct ComplexMode {
    /// Eigenvalue λ (1/s).
    pub eigenvalue: c64,
    /// f = |Im λ|/2π (Hz).
    pub frequency_hz: f64,
    /// ξ = −2 Re λ/|Im λ|.
    pub damping_ratio: f64,
    /// Displacement part of the eigenvector in the coordinates solved for (modal coordinates
    /// for a projected solve, physical equations for a full-space solve).
    pub coordinates: Vec<c64>,
    /// Mode shape over the physical equations, scaled so its largest component is 1.
    pub shape: Vec<c64>,
}

/// The result of a complex eigenvalue analysis.
#[derive(Debug, Clone)]
pub struct ComplexModes {
    /// Oscillatory modes, ascending in frequency.
    pub modes: Vec<ComplexMode>,
    /// Real eigenvalues (1/s): overdamped motions (< 0) or divergence (> 0).
    pub real_eigenvalues: Vec<f64>,
    /// Size of the reduced problem (modes kept, or physical DOFs for a full-space solve).
    pub reduced_size: usize,
    /// Worst relative residual ‖Az − λz‖/(‖A‖‖z‖) of the dense companion solve.
    pub worst_residual: f64,
}

impl ComplexMode {
    /// Whether the mode is unstable (ξ < threshold, the report uses −1e−6).
    pub fn is_unstable(&self, threshold: f64) -> bool {
        self.damping_ratio < threshold
    }
}

/// Complex modes by projection onto `real` (all its modes).
pub fn complex_modes(
    system: &SystemMatrices,
    real: &RealModes,
) -> Result<ComplexModes, EigenError> {
    let phi = &real.shapes;
    if phi.ncols() == 0 {
        return Err(EigenError::Input("no real modes to project onto".into()));
    }
    let m_r = project(&system.mass, phi);
    let c_r = project(&system.damping, phi);
    let k_r = project(&system.stiffness, phi) + project(&system.friction_stiffness, phi);
    projected_modes(phi, m_r.as_ref(), c_r.as_ref(), k_r.as_ref())
}

/// Φᵀ A Φ for a sparse A.
pub fn project(a: &faer::sparse::SparseColMat<usize, f64>, phi: &Mat<f64>) -> Mat<f64> {
    phi.transpose() * matmat(a, phi)
}

/// Complex modes of the reduced system (M_r, C_r, K_r) on the basis Φ, with the physical
/// shapes Φ q (computed as Φ Re q + i Φ Im q for all modes at once).
pub fn projected_modes(
    phi: &Mat<f64>,
    m_r: MatRef<'_, f64>,
    c_r: MatRef<'_, f64>,
    k_r: MatRef<'_, f64>,
) -> Result<ComplexModes, EigenError> {
    let mut result = companion_modes(m_r, c_r, k_r)?;
    let count = result.modes.len();
    let q_re = Mat::<f64>::from_fn(phi.ncols(), count, |i, k| result.modes[k].coordinates[i].re);
    let q_im = Mat::<f64>::from_fn(phi.ncols(), count, |i, k| result.modes[k].coordinates[i].im);
    let (shape_re, shape_im) = (phi * &q_re, phi * &q_im);
    for (k, mode) in result.modes.iter_mut().enumerate() {
        mode.shape = normalised(
            (0..phi.nrows())
                .map(|i| c64::new(shape_re[(i, k)], shape_im[(i, k)]))
                .collect(),
        );
    }
    Ok(result)
}

/// The scaled companion matrix of (M, C, K), and the factorised M that maps force vectors
/// into its state space.
pub struct Companion {
    /// A = [0, ω_s I; −M⁻¹K/ω_s, −M⁻¹C] (2N × 2N).
    pub matrix: Mat<f64>,
    /// The scale ω_s = √‖M⁻¹K‖_max (rad/s).
    pub omega_s: f64,
    mass_lu: faer::linalg::solvers::PartialPivLu<f64>,
}

impl std::fmt::Debug for Companion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Companion")
            .field("order", &self.matrix.nrows())
            .field("omega_s", &self.omega_s)
            .finish()
    }
}

impl Companion {
    /// Checks the sizes and M > 0, and forms A.
    pub fn new(
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<Companion, EigenError> {
        let n = m.nrows();
        check_companion_memory(n)?;
        if [m.ncols(), c.nrows(), c.ncols(), k.nrows(), k.ncols()]
            .iter()
            .any(|&d| d != n)
        {
            return Err(EigenError::Input(
                "M, C and K must be square and of one size".into(),
            ));
        }
        if m.llt(faer::Side::Lower).is_err() {
            return Err(EigenError::Input(
                "the (reduced) mass matrix is not positive definite".into(),
            ));
        }
        let mass_lu = m.partial_piv_lu();
        let m_inv_k = mass_lu.solve(k);
        let m_inv_c = mass_lu.solve(c);
        // Scaled state z = [ω_s q; q̇]: A = [0, ω_s I; −M⁻¹K/ω_s, −M⁻¹C]. With ω_s ≈ √‖M⁻¹K‖ the
        // two off-diagonal blocks have one size and ‖A‖ ≈ ω_max instead of ω_max², so the
        // backward error of the dense solve, ε‖A‖, stays small next to the low eigenvalues.
        let omega_s = m_inv_k.norm_max().sqrt().max(f64::MIN_POSITIVE);
        let matrix = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => omega_s * f64::from(u8::from(j - n == i)),
            (false, true) => -m_inv_k[(i - n, j)] / omega_s,
            (false, false) => -m_inv_c[(i - n, j - n)],
        });
        if matrix
            .as_ref()
            .col_iter()
            .any(|col| col.iter().any(|x| !x.is_finite()))
        {
            return Err(EigenError::Input(
                "the companion matrix has non-finite entries".into(),
            ));
        }
        Ok(Companion {
            matrix,
            omega_s,
            mass_lu,
        })
    }

    /// N, the number of coordinates (A is 2N × 2N).
    pub fn coordinates(&self) -> usize {
        self.matrix.nrows() / 2
    }

    /// The state-space column [0; −M⁻¹f/ω_s] of a stiffness term: K += c f gᵀ changes the
    /// lower-left block −M⁻¹K/ω_s of A, i.e. A += U Wᵀ with c times this column in U and
    /// [g; 0] in W.
    pub fn stiffness_column(&self, f: &[f64]) -> Vec<f64> {
        let n = self.coordinates();
        let solved = self.mass_lu.solve(Mat::<f64>::from_fn(n, 1, |i, _| f[i]));
        (0..2 * n)
            .map(|i| {
                if i < n {
                    0.0
                } else {
                    -solved[(i - n, 0)] / self.omega_s
                }
            })
            .collect()
    }
}

/// Companion order from which the dense solve goes through faer's blocked complex Schur form
/// ([`real_eigen_by_complex_schur`], 2.5× faster at order 1 200, 3.5× at 3 606) instead of
/// nalgebra's real one ([`real_eigen`]); below it, the models of the tests and the default
/// run (orders up to ≈ 850) keep the real Schur solve, for which their reference values hold.
pub const COMPLEX_SCHUR_FROM_ORDER: usize = 1000;

/// Dense matrices of the companion order held at once by the solve (A, its Schur form and
/// vectors, and the complex copies of the blocked path).
const COMPANION_COPIES: f64 = 6.0;

/// Refuses a companion problem of order 2n whose dense solve cannot fit in the machine's
/// physical memory (8 bytes × (2n)² × [`COMPANION_COPIES`]).
fn check_companion_memory(n: usize) -> Result<(), EigenError> {
    let Some(limit) = crate::machine::physical_memory_bytes() else {
        return Ok(());
    };
    let order = 2.0 * n as f64;
    let bytes = 8.0 * order * order * COMPANION_COPIES;
    if bytes <= limit {
        return Ok(());
    }
    let gib = |b: f64| b / (1024.0 * 1024.0 * 1024.0);
    Err(EigenError::Input(format!(
        "the projected problem has {n} coordinates; its dense companion solve (order {}) \
         needs {:.1} GiB and the machine has {:.1} GiB: lower f_extract_hz or \
         component_cutoff_factor",
        2 * n,
        gib(bytes),
        gib(limit)
    )))
}

/// Solves the companion problem of (M, C, K) densely; mode shapes are the coordinates.
pub fn companion_modes(
    m: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
) -> Result<ComplexModes, EigenError> {
    let n = m.nrows();
    let companion = Companion::new(m, c, k)?;
    let a = &companion.matrix;
    let (s, u) = if 2 * n >= COMPLEX_SCHUR_FROM_ORDER {
        real_eigen_by_complex_schur(a.as_ref())?
    } else {
        real_eigen(nalgebra::DMatrix::<f64>::from_fn(2 * n, 2 * n, |i, j| {
            a[(i, j)]
        }))?
    };
    let worst_residual = check_eigenpairs(a.as_ref(), &s, &u)?;
    let scale = s.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let mut modes = Vec::new();
    let mut real_eigenvalues = Vec::new();
    for (i, &lambda) in s.iter().enumerate() {
        if is_real(lambda, scale) {
            real_eigenvalues.push(lambda.re);
        } else if lambda.im > 0.0 {
            modes.push(oscillatory_mode(lambda, u[i][..n].to_vec()));
        }
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    real_eigenvalues.sort_by(f64::total_cmp);
    Ok(ComplexModes {
        modes,
        real_eigenvalues,
        reduced_size: n,
        worst_residual,
    })
}

/// f = Im λ / 2π (Hz) of an eigenvalue λ.
pub fn frequency_hz(lambda: c64) -> f64 {
    lambda.im / (2.0 * std::f64::consts::PI)
}

/// ξ = −2 Re λ / Im λ of an eigenvalue λ (Im λ > 0).
pub fn damping_ratio(lambda: c64) -> f64 {
    -2.0 * lambda.re / lambda.im
}

/// The mode of eigenvalue λ (Im λ > 0) with displacement part `coordinates`.
pub fn oscillatory_mode(lambda: c64, coordinates: Vec<c64>) -> ComplexMode {
    ComplexMode {
        eigenvalue: lambda,
        frequency_hz: frequency_hz(lambda),
        damping_ratio: damping_ratio(lambda),
        shape: normalised(coordinates.clone()),
        coordinates,
    }
}

/// Self-check of the dense solve: returns the worst relative residual ‖A z − λ z‖/(‖A‖‖z‖)
/// (reported with the modes, and flagged by callers above 1e−8); a residual above 1e−4 means
/// the solve failed and is an error. A sound solve leaves 2e−11 on the 2.4 m test model,
/// 1.2e−8 at 6 m and 2.2e−6 at 12 m, the last on an exactly repeated undamped pair (a wheel's n-diameter
/// sin/cos modes, λ ≈ 2643i) whose eigenvector the back substitution cannot pin down; the
/// eigenvalue itself is unaffected.
fn check_eigenpairs(a: MatRef<'_, f64>, s: &[c64], u: &[Vec<c64>]) -> Result<f64, EigenError> {
    let norm_a = a.norm_l2();
    let n = a.nrows();
    // Conjugate pairs share their residual: check the members with Im λ ≥ 0, all at once as
    // two matrix products A Re Z and A Im Z.
    let checked: Vec<usize> = (0..s.len()).filter(|&k| s[k].im >= 0.0).collect();
    let z_re = Mat::<f64>::from_fn(n, checked.len(), |i, c| u[checked[c]][i].re);
    let z_im = Mat::<f64>::from_fn(n, checked.len(), |i, c| u[checked[c]][i].im);
    let (az_re, az_im) = (a * &z_re, a * &z_im);
    let mut worst: f64 = 0.0;
    for (c, &k) in checked.iter().enumerate() {
        let (lambda, z) = (s[k], &u[k]);
        let residual = (0..n)
            .map(|i| (c64::new(az_re[(i, c)], az_im[(i, c)]) - lambda * z[i]).norm_sqr())
            .sum::<f64>()
            .sqrt();
        let z_norm = z.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        worst = worst.max(residual / (norm_a * z_norm));
        if residual.is_nan() || residual > 1e-4 * norm_a * z_norm {
            return Err(EigenError::NotConverged {
                detail: format!("dense companion eigenpair {k} (λ = {:.6e} {:+.6e}i) has residual {:.2e} relative to ‖A‖", lambda.re, lambda.im, residual / (norm_a * z_norm)),
            });
        }
    }
    Ok(worst)
}

/// Scales a complex vector so its largest-magnitude component is exactly 1.
pub fn normalised(mut v: Vec<c64>) -> Vec<c64> {
    let pivot = v
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(c64::new(1.0, 0.0));
    if pivot.norm() > 0.0 {
        let inv = c64::new(1.0, 0.0) / pivot;
        v.iter_mut().for_each(|x| *x *= inv);
    }
    v
}
