//! Real modes K φ = ω² M φ of every eigenvalue in [0, ω_max²] by block shift-invert Lanczos
//! with locking, several shifts, and a Sturm-sequence proof that none was missed.
//!
//! At a shift σ the operator A = (K − σM)⁻¹ M is self-adjoint in the M inner product; its
//! eigenvalues θ = 1/(λ − σ) are largest for λ nearest σ, so Lanczos (with full
//! M-reorthogonalisation, repeated where it cancelled: "twice is enough", Parlett, *The
//! Symmetric Eigenvalue Problem*, §6.9) finds the eigenvalues nearest the shift first. The
//! Krylov space is built in blocks of [`RealModeSettings::block_size`] vectors ([`lanczos`]):
//! the solves of a block share one pass over the factor, and the reorthogonalisation is
//! matrix–matrix products. A Ritz pair (θ, Q s) of the block-tridiagonal T_J has the residual
//! ‖A x − θ x‖_M = ‖B_J s_J‖ (Parlett §13.2 for one vector); converged pairs are locked and
//! deflated from later Krylov spaces. Shifts move up the interval as eigenvalues are found
//! (Ericsson & Ruhe 1980, *Math. Comp.* 35; Grimes, Lewis & Simon 1994), each into the middle
//! of the next batch of eigenvalues as the last run's unconverged Ritz values estimate them.
//! The first shift is negative, so rigid-body (zero) modes are found like any other. Few long
//! runs (200 modes, up to 1 000 vectors in blocks of 16) cost fewer Lanczos vectors per mode
//! than many short ones: a run spends its first ~150–300 vectors before anything converges.
//!
//! Proof of completeness: the LDLᵀ of K − σM at the first (negative) shift and at ω_max² gives,
//! by Sylvester's law of inertia, the exact number of eigenvalues in [σ₀, ω_max²); the solve
//! succeeds only when exactly that many mode pairs were found, each with a true residual
//! ‖Kφ − λMφ‖/‖Kφ‖ below the acceptance bound.

use std::time::Instant;

use faer::Mat;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::factor::{PencilAnalysis, ShiftedFactor};
use super::sparse_ops::{dot, norm};
use super::EigenError;
use crate::fe::SystemMatrices;
use lanczos::{lanczos_run, RunLimits};
use m_basis::MBasis;

mod lanczos;
mod m_basis;
mod refinement;

/// Settings of the real-mode extraction.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RealModeSettings {
    /// Upper end of the interval, f_extract (Hz).
    pub max_frequency_hz: f64,
    /// Ritz convergence: |β_j s_j| ≤ tolerance · |θ|.
    pub ritz_tolerance: f64,
    /// Acceptance bound on the true residual ‖Kφ − λMφ‖/‖Kφ‖ of every mode.
    pub residual_tolerance: f64,
    /// Modes sought per shift before the shift moves on.
    pub modes_per_shift: usize,
    /// Largest Lanczos basis per shift (vectors).
    pub max_lanczos_steps: usize,
    /// Vectors per Lanczos block: the solves of a block share one pass over the factor.
    pub block_size: usize,
    /// Seed of the random start vectors (results are reproducible).
    pub seed: u64,
    /// The time an analysis may take (s); absent: [`DEFAULT_MAX_SOLVE_SECONDS`]. A model
    /// estimated to take longer is refused before it is built
    /// (`crate::stability::model_size`), and an extraction still running at this time stops
    /// with an error naming the setting.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_solve_seconds: Option<f64>,
}

/// The default of [`RealModeSettings::max_solve_seconds`]: two hours, four times the
/// paper-size analysis (1e6 DOF, 23.5–50 min, docs/performance.md).
pub const DEFAULT_MAX_SOLVE_SECONDS: f64 = 7200.0;

impl Default for RealModeSettings {
    fn default() -> Self {
        RealModeSettings {
            max_frequency_hz: 2000.0,
            ritz_tolerance: 1e-11,
            residual_tolerance: 1e-8,
            modes_per_shift: 200,
            max_lanczos_steps: 1000,
            block_size: 16,
            seed: 20261214,
            max_solve_seconds: None,
        }
    }
}

impl RealModeSettings {
    /// Checks the convergence tolerances and the seed-independent counts: a NaN or negative
    /// tolerance would never be met and stall the extraction.
    ///
    /// Errors: [`crate::Error::OutOfRange`] naming the `solver.lanczos` key of a bad tolerance
    /// or time limit, [`crate::Error::InvalidInput`] for inconsistent counts.
    pub fn validate_tolerances(&self) -> crate::Result<()> {
        let tolerances = [
            ("ritz_tolerance", self.ritz_tolerance, 1e-3),
            ("residual_tolerance", self.residual_tolerance, 1e-2),
        ];
        for (name, value, largest) in tolerances {
            if !(value > 0.0 && value <= largest) {
                return Err(crate::Error::OutOfRange {
                    parameter: format!("solver.lanczos.{name}"),
                    requirement: format!("in (0, {largest:e}]"),
                    value,
                });
            }
        }
        let seconds = self.time_limit_seconds();
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(crate::Error::OutOfRange {
                parameter: "solver.lanczos.max_solve_seconds".into(),
                requirement: "finite and > 0".into(),
                value: seconds,
            });
        }
        if self.modes_per_shift == 0
            || self.max_lanczos_steps < 2
            || self.block_size == 0
            || self.block_size > self.max_lanczos_steps
        {
            return Err(crate::Error::InvalidInput(format!(
                "solver.lanczos needs modes_per_shift ≥ 1, max_lanczos_steps ≥ 2 and \
                 1 ≤ block_size ≤ max_lanczos_steps, got {}, {} and {}",
                self.modes_per_shift, self.max_lanczos_steps, self.block_size
            )));
        }
        Ok(())
    }

    /// [`Self::max_solve_seconds`] or its default (s).
    pub fn time_limit_seconds(&self) -> f64 {
        self.max_solve_seconds.unwrap_or(DEFAULT_MAX_SOLVE_SECONDS)
    }
}

/// One shift of the extraction.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ShiftRecord {
    /// The shift σ (rad²/s²).
    pub shift: f64,
    /// Negative pivots of the LDLᵀ of K − σM: eigenvalues below σ.
    pub eigenvalues_below: usize,
    /// Lanczos steps taken at this shift.
    pub lanczos_steps: usize,
    /// Modes locked at this shift.
    pub modes_found: usize,
}

/// The Sturm-sequence check of the interval.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SturmCheck {
    /// Lower shift σ₀ (negative, rad²/s²).
    pub lower_shift: f64,
    /// Upper end ω_max² (rad²/s²).
    pub upper_shift: f64,
    /// Eigenvalues in [σ₀, ω_max²) by inertia.
    pub expected: usize,
    /// Modes found in that interval.
    pub found: usize,
}

/// Mass-normalised real modes, ascending.
#[derive(Debug, Clone)]
pub struct RealModes {
    /// Eigenvalues λ = ω² (rad²/s²), ascending.
    pub eigenvalues: Vec<f64>,
    /// Mode shapes Φ (equations × modes), Φᵀ M Φ = I.
    pub shapes: Mat<f64>,
    /// True relative residual ‖Kφ − λMφ‖ / max(‖Kφ‖, |σ₀|‖Mφ‖) of each mode (the floor
    /// matters only for rigid-body modes, where Kφ ≈ 0).
    pub residuals: Vec<f64>,
    /// The interval check.
    pub sturm: SturmCheck,
    /// Shifts used, in order.
    pub shifts: Vec<ShiftRecord>,
    /// Time spent in numeric factorisations (s).
    pub factorization_seconds: f64,
    /// Total time (s).
    pub total_seconds: f64,
    /// Nonzeros of the LDLᵀ factor.
    pub factor_nonzeros: usize,
}

impl RealModes {
    /// Natural frequencies f = √λ / 2π (Hz); negative round-off λ gives 0.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues
            .iter()
            .map(|&l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.eigenvalues.len()
    }

    /// Whether no mode was found.
    pub fn is_empty(&self) -> bool {
        self.eigenvalues.is_empty()
    }
}

/// All real modes with f ≤ `settings.max_frequency_hz`.
pub fn real_modes(
    system: &SystemMatrices,
    settings: &RealModeSettings,
) -> Result<RealModes, EigenError> {
    real_modes_with_progress(system, settings, &mut |_| {})
}

/// Progress of a long solve: of a real-mode extraction, reported after every shift, or of a
/// substructured track's reduction, after every substructure.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// What is counted.
    pub stage: ProgressStage,
    /// Done so far (modes found, or substructures reduced).
    pub found: usize,
    /// In all (the Sturm count of the interval, or the substructures).
    pub expected: usize,
    /// Seconds since the start of the stage.
    pub elapsed_seconds: f64,
}

/// What a [`Progress`] report counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressStage {
    /// Real modes found, of the Sturm count in the interval.
    RealModes,
    /// Track substructures reduced by Craig–Bampton (`real_modes = "substructured"`), of all.
    TrackSubstructures,
}

impl ProgressStage {
    /// A name for reports: "real modes", "track substructures".
    pub fn label(self) -> &'static str {
        match self {
            ProgressStage::RealModes => "real modes",
            ProgressStage::TrackSubstructures => "track substructures",
        }
    }
}

impl std::fmt::Display for Progress {
    /// `real modes: 125 / 400 (8 s)`, `track substructures: 4 / 11 (212 s)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: {} / {} ({:.0} s)",
            self.stage.label(),
            self.found,
            self.expected,
            self.elapsed_seconds
        )
    }
}

/// [`real_modes`], calling `progress` after each shift (for progress bars on long solves).
pub fn real_modes_with_progress(
    system: &SystemMatrices,
    settings: &RealModeSettings,
    progress: &mut dyn FnMut(Progress),
) -> Result<RealModes, EigenError> {
    let start = Instant::now();
    validate(system, settings)?;
    let omega_max = 2.0 * std::f64::consts::PI * settings.max_frequency_hz;
    let upper = omega_max * omega_max;
    let lower = -0.01 * upper;
    let analysis = PencilAnalysis::new(&system.stiffness, &system.mass)?;
    let mut factorization_seconds = 0.0;
    let mut factor_at = |shift: f64| -> Result<ShiftedFactor<'_>, EigenError> {
        let t = Instant::now();
        let f = analysis
            .factor(shift)
            .or_else(|_| analysis.factor(shift * (1.0 + 1e-7) + 1e-9 * upper));
        factorization_seconds += t.elapsed().as_secs_f64();
        f
    };
    // The first Lanczos shift σ₁ = −10⁻⁴ ω_max² lies nearer the lowest modes than σ₀: seen
    // from σ₀ every eigenvalue λ ≪ |σ₀| has θ = 1/(λ − σ₀) ≈ 1/|σ₀|, a tight cluster that
    // converges slowly. K − σ₁M is positive definite when K is positive semi-definite, and
    // then its LDLᵀ (no negative pivot: no eigenvalue below σ₁ > σ₀) is also the lower Sturm
    // check of [σ₀, ω_max²); only otherwise is K − σ₀M factorised.
    let first = factor_at(START_SHIFT_FRACTION * lower)?;
    let lower_factor = if first.negative_pivots == 0 {
        first
    } else {
        factor_at(lower)?
    };
    if lower_factor.negative_pivots > 0 {
        return Err(EigenError::Input(format!(
            "the stiffness matrix is not positive semi-definite: {} eigenvalues lie below {lower:.3e} rad²/s²",
            lower_factor.negative_pivots
        )));
    }
    let upper_factor = factor_at(upper)?;
    let expected = upper_factor.negative_pivots;
    if expected == 0 {
        return Err(EigenError::EmptyInterval {
            max_frequency_hz: settings.max_frequency_hz,
        });
    }

    check_basis_memory(system.size(), expected, settings)?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut locked = MBasis::with_capacity(system.size(), expected);
    let mut locked_values: Vec<f64> = Vec::new();
    let mut residuals = Vec::new();
    let mut shifts = Vec::new();
    let mut current = lower_factor;
    let mut upper_factor = Some(upper_factor);
    let mut stalls = 0;
    let mut max_steps = settings.max_lanczos_steps;
    while locked_values.len() < expected {
        let remaining = expected - locked_values.len();
        let below_shift = current
            .negative_pivots
            .saturating_sub(locked_values.iter().filter(|&&l| l < current.shift).count());
        // A run spends its first few hundred vectors before anything converges, so a tail of
        // fewer than a quarter of a run's modes is taken on by this run instead of a new shift.
        let mut want = remaining.min(settings.modes_per_shift.max(below_shift));
        if 4 * (remaining - want) < want {
            want = remaining;
        }
        let limits = RunLimits {
            want,
            max_steps,
            block_size: settings.block_size,
            ritz_tolerance: settings.ritz_tolerance,
            residual_tolerance: settings.residual_tolerance,
            lower,
            upper,
            deadline: (start, settings.time_limit_seconds()),
        };
        let run = lanczos_run(system, &current, &locked, &limits, &mut rng)?;
        shifts.push(ShiftRecord {
            shift: current.shift,
            eigenvalues_below: current.negative_pivots,
            lanczos_steps: run.steps,
            modes_found: run.values.len(),
        });
        let found_here = run.values.len();
        let pending = run.pending;
        progress(Progress {
            stage: ProgressStage::RealModes,
            found: locked_values.len() + found_here,
            expected,
            elapsed_seconds: start.elapsed().as_secs_f64(),
        });
        locked.push(run.vectors.as_ref(), run.mass_vectors.as_ref());
        locked_values.extend(run.values);
        residuals.extend(run.residuals);
        if locked_values.len() > expected {
            return Err(EigenError::SturmMismatch {
                expected,
                found: locked_values.len(),
                detail: "more modes than the inertia count allows".into(),
            });
        }
        if locked_values.len() == expected {
            break;
        }
        if found_here == 0 {
            stalls += 1;
            max_steps *= 2;
            if stalls > 3 {
                return Err(EigenError::NotConverged {
                    detail: format!(
                        "no new mode converged at shift {:.4e} rad²/s² after {} tries",
                        current.shift, stalls
                    ),
                });
            }
            // Locate the missing modes by inertia and shift next to them.
            let shift = missing_mode_shift(&locked_values, lower, upper, &mut factor_at)?;
            current = factor_at(shift)?;
            continue;
        }
        stalls = 0;
        let next = next_shift(
            current.shift,
            &locked_values,
            &pending,
            (expected - locked_values.len()).min(settings.modes_per_shift),
            upper,
        );
        if next >= upper {
            if let Some(f) = upper_factor.take() {
                current = f;
            }
        } else if next > current.shift {
            let f = factor_at(next)?;
            let found_below = locked_values.iter().filter(|&&l| l < f.shift).count();
            if found_below > f.negative_pivots {
                return Err(EigenError::SturmMismatch {
                    expected: f.negative_pivots,
                    found: found_below,
                    detail: format!("below shift {:.4e} rad²/s²", f.shift),
                });
            }
            current = f;
        }
    }
    let mut order: Vec<usize> = (0..locked_values.len()).collect();
    order.sort_by(|&a, &b| locked_values[a].total_cmp(&locked_values[b]));
    let vectors = locked.matrix();
    let shapes = Mat::<f64>::from_fn(system.size(), order.len(), |i, col| {
        vectors[(i, order[col])]
    });
    Ok(RealModes {
        eigenvalues: order.iter().map(|&k| locked_values[k]).collect(),
        residuals: order.iter().map(|&k| residuals[k]).collect(),
        shapes,
        sturm: SturmCheck {
            lower_shift: lower,
            upper_shift: upper,
            expected,
            found: locked_values.len(),
        },
        shifts,
        factorization_seconds,
        total_seconds: start.elapsed().as_secs_f64(),
        factor_nonzeros: analysis.factor_nonzeros(),
    })
}

/// The first Lanczos shift as a fraction of σ₀ = −0.01 ω_max² (σ₁ = −10⁻⁴ ω_max², i.e.
/// (0.01 f_max)² below zero).
const START_SHIFT_FRACTION: f64 = 0.01;

/// Refuses an extraction whose vectors cannot fit in memory: n × (m + max_lanczos_steps + 2 ×
/// block_size) doubles for the m locked modes, the Krylov basis and the block in flight
/// (twice, for M times it), against the machine's physical memory.
fn check_basis_memory(
    n: usize,
    modes: usize,
    settings: &RealModeSettings,
) -> Result<(), EigenError> {
    let Some(limit) = crate::machine::physical_memory_bytes() else {
        return Ok(());
    };
    let vectors =
        modes as f64 + 2.0 * (settings.max_lanczos_steps + 2 * settings.block_size) as f64;
    let bytes = 8.0 * n as f64 * vectors;
    if bytes <= limit {
        return Ok(());
    }
    let gib = |b: f64| b / (1024.0 * 1024.0 * 1024.0);
    Err(EigenError::Input(format!(
        "the mode extraction needs {:.1} GiB for {modes} modes of {n} equations with \
         max_lanczos_steps = {} and block_size = {} (the machine has {:.1} GiB): lower \
         f_extract_hz, component_cutoff_factor or the Lanczos sizes",
        gib(bytes),
        settings.max_lanczos_steps,
        settings.block_size,
        gib(limit)
    )))
}

fn validate(system: &SystemMatrices, settings: &RealModeSettings) -> Result<(), EigenError> {
    if !(settings.max_frequency_hz.is_finite() && settings.max_frequency_hz > 0.0) {
        return Err(EigenError::EmptyInterval {
            max_frequency_hz: settings.max_frequency_hz,
        });
    }
    settings
        .validate_tolerances()
        .map_err(|e| EigenError::Input(e.to_string()))?;
    let mass = &system.mass;
    let (col_ptr, row_idx, values) = (
        mass.symbolic().col_ptr(),
        mass.symbolic().row_idx(),
        mass.val(),
    );
    for j in 0..mass.ncols() {
        let diagonal = (col_ptr[j]..col_ptr[j + 1])
            .find(|&p| row_idx[p] == j)
            .map_or(0.0, |p| values[p]);
        if diagonal.is_nan() || diagonal <= 0.0 {
            let (node, component) = system
                .dofs
                .node_and_component(system.dofs.dof_of_equation()[j]);
            return Err(EigenError::SingularMass { node, component });
        }
    }
    Ok(())
}

/// A shift next to modes the Lanczos runs have missed. The count of missing eigenvalues below
/// x, d(x) = ν(K − xM) − #(found < x), is non-decreasing and positive at ω_max²; bisection over
/// the midpoints between found eigenvalues (one factorisation each) brackets the first missing
/// one between two midpoints. Missing modes are typically the partners of degenerate pairs
/// (a wheel's sin/cos n-diameter modes), so the shift goes just beside the found eigenvalue in
/// the bracket, or to its middle if there is none.
fn missing_mode_shift<'a>(
    found: &[f64],
    lower: f64,
    upper: f64,
    factor_at: &mut dyn FnMut(f64) -> Result<ShiftedFactor<'a>, EigenError>,
) -> Result<f64, EigenError> {
    let mut sorted = found.to_vec();
    sorted.sort_by(f64::total_cmp);
    let candidates: Vec<f64> = sorted
        .windows(2)
        .map(|w| 0.5 * (w[0] + w[1]))
        .filter(|&m| m > lower && m < upper && m > sorted[0])
        .collect();
    let missing_below = |x: f64, f: &ShiftedFactor<'_>| {
        f.negative_pivots as i64 - sorted.iter().filter(|&&l| l < x).count() as i64
    };
    let (mut lo, mut hi) = (0, candidates.len());
    while lo < hi {
        let mid = (lo + hi) / 2;
        let f = factor_at(candidates[mid])?;
        if missing_below(candidates[mid], &f) > 0 {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    let a = if lo == 0 { lower } else { candidates[lo - 1] };
    let b = candidates.get(lo).copied().unwrap_or(upper);
    Ok(match sorted.iter().copied().find(|&l| l > a && l < b) {
        Some(l) => l + 1e-3 * (b - l).min(l - a),
        None => 0.5 * (a + b),
    })
}

/// The next shift. Its run should converge the next `batch` eigenvalues above those found, so
/// it goes into the middle of them, where the run converges them from both sides: between the
/// (batch/2)-th and the next of the unconverged Ritz values `pending` of the last run above the
/// largest eigenvalue found (Ritz values resolve the spectrum at least as sparsely as it is, by
/// Cauchy interlacing, so this errs toward the found end; Grimes, Lewis & Simon 1994, §4, place
/// shifts from the same estimates). Without enough such estimates: past the largest eigenvalue
/// found, by half the gap to it from the eigenvalue below. Capped at the interval end.
fn next_shift(current: f64, found: &[f64], pending: &[f64], batch: usize, upper: f64) -> f64 {
    let mut sorted: Vec<f64> = found.iter().copied().filter(|&l| l > current).collect();
    sorted.sort_by(f64::total_cmp);
    let past_top = match sorted.as_slice() {
        [] => current + 0.25 * (upper - current),
        [only] => only + 0.5 * (only - current),
        [.., below, top] => top + 0.5 * (top - below).max(1e-6 * top.abs()),
    };
    let top = sorted.last().copied().unwrap_or(current);
    let mut ahead: Vec<f64> = pending.iter().copied().filter(|&l| l > top).collect();
    ahead.sort_by(f64::total_cmp);
    let half = batch / 2;
    let within = if half >= 1 && half < ahead.len() {
        0.5 * (ahead[half - 1] + ahead[half])
    } else {
        past_top
    };
    within.max(past_top).min(upper)
}

/// The M-normalisation factor 1/√(φᵀMφ) of `vector` and its relative residual
/// ‖Kφ − λMφ‖ / max(‖Kφ‖, max(|λ|, s)‖Mφ‖) after normalisation, from `mass_vector` = Mφ and
/// `stiffness_vector` = Kφ of the unnormalised vector. The floor s‖Mφ‖ (s = |σ₀|, the
/// magnitude of the first shift) makes the residual of a rigid-body mode, where Kφ ≈ 0,
/// relative to the interval's scale instead of to round-off.
pub(super) fn relative_residual(
    vector: &[f64],
    mass_vector: &[f64],
    stiffness_vector: &[f64],
    eigenvalue: f64,
    scale_floor: f64,
) -> (f64, f64) {
    let scale = 1.0 / dot(vector, mass_vector).sqrt();
    let reference =
        scale * norm(stiffness_vector).max(eigenvalue.abs().max(scale_floor) * norm(mass_vector));
    let r = stiffness_vector
        .iter()
        .zip(mass_vector)
        .map(|(k, m)| (k - eigenvalue * m) * (k - eigenvalue * m))
        .sum::<f64>()
        .sqrt()
        * scale;
    (scale, if reference > 0.0 { r / reference } else { 0.0 })
}
