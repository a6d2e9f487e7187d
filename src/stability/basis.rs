//! The real-mode basis Φ of a prepared analysis, by the strategy the solver settings name
//! (`solver.real_modes`): component mode synthesis ([`super::synthesis`]), the substructured
//! track ([`super::substructured`]), or shift-invert Lanczos on the whole coupled model with
//! the residual modes of the contact loads. Each gives the real modes below f_extract and the
//! residual modes beside them; Φ = [real modes, residual modes] (docs/numerics.md), with the
//! solve's figures and warnings for the report.

use faer::Mat;

use super::config::{RealModeMethod, StabilityConfig};
use super::model::StabilityModel;
use super::report::SynthesisSummary;
use super::substructured::{substructured_modes, SubstructuredModel};
use super::synthesis::{
    contact_loads, synthesized_modes, NODE_RESIDUAL_MODE_DEPTH, RESIDUAL_MODE_DEPTH,
};
use crate::eigen::residual_modes::ResidualModes;
use crate::eigen::{real_modes_with_progress, Progress, RealModeSettings, RealModes};
use crate::error::ResultExt;
use crate::fe::SystemMatrices;

/// A real-mode basis and what the reports say of its solve.
#[derive(Debug)]
pub(super) struct RealBasis {
    /// Φ = [real modes, residual modes of the contact loads] (rows: the assembled model's
    /// equations, or the substructured model's).
    pub basis: Mat<f64>,
    /// Residual modes in `basis` (its last columns).
    pub residual_modes: usize,
    /// The real-mode solve's figures.
    pub stats: RealModeStats,
    /// The model with its track substructured, when `real_modes = "substructured"`: `basis`
    /// is then given on its reduced equations.
    pub substructured: Option<Box<SubstructuredModel>>,
    /// The component mode synthesis, when used.
    pub synthesis: Option<SynthesisSummary>,
    /// Doubts of the real-mode solve ([`real_mode_warnings`]).
    pub warnings: Vec<String>,
}

/// The basis of `built` (assembled as `system`) under `config.solver`: its real modes to
/// f_extract and their residual modes; `progress` hears the extraction.
///
/// Errors: the eigen solvers' [`crate::Error::Eigen`] (the residual modes' in the context
/// "residual modes"), the strategies' own errors.
pub(super) fn real_mode_basis(
    built: &StabilityModel,
    system: &SystemMatrices,
    config: &StabilityConfig,
    progress: &mut dyn FnMut(Progress),
) -> crate::Result<RealBasis> {
    let mut substructured = None;
    let (real, residual, synthesis) = match config.solver.real_modes {
        RealModeMethod::ComponentSynthesis => {
            let (real, residual, summary) = synthesized_modes(built, system, config, progress)?;
            (real, residual, Some(summary))
        }
        RealModeMethod::Substructured => {
            let (model, real, residual) = substructured_modes(built, system, config, progress)?;
            substructured = Some(Box::new(model));
            (real, residual, None)
        }
        RealModeMethod::Lanczos => {
            let settings = RealModeSettings {
                max_frequency_hz: config.solver.f_extract_hz,
                ..config.solver.lanczos.clone()
            };
            let real = real_modes_with_progress(system, &settings, progress)?;
            let omega = 2.0 * std::f64::consts::PI * config.solver.f_extract_hz;
            // Near-static (1 % of f_extract), below the wheelset's rigid-body modes.
            let residual = ResidualModes::from_system(
                system,
                &real.shapes,
                &contact_loads(built, system, RESIDUAL_MODE_DEPTH, NODE_RESIDUAL_MODE_DEPTH),
                -1e-4 * omega * omega,
            )
            .context("residual modes")?;
            (real, residual, None)
        }
    };
    let warnings = real_mode_warnings(&real, config);
    let (modes, residual_modes) = (real.len(), residual.len());
    let basis_system = substructured
        .as_deref()
        .map_or(system, |s: &SubstructuredModel| &s.reduced);
    let basis = Mat::<f64>::from_fn(basis_system.size(), modes + residual_modes, |i, k| {
        if k < modes {
            real.shapes[(i, k)]
        } else {
            residual.shapes[(i, k - modes)]
        }
    });
    // The shapes live on in `basis` only (`real` and `residual` are dropped here).
    Ok(RealBasis {
        basis,
        residual_modes,
        stats: RealModeStats::of(&real),
        substructured,
        synthesis,
        warnings,
    })
}

/// The real-mode solve's figures for the report's [`super::report::SolveSummary`].
#[derive(Debug, Clone, Copy)]
pub(super) struct RealModeStats {
    pub modes: usize,
    pub sturm_count: usize,
    pub worst_residual: f64,
    pub shifts: usize,
}

impl RealModeStats {
    fn of(real: &RealModes) -> RealModeStats {
        RealModeStats {
            modes: real.len(),
            sturm_count: real.sturm.expected,
            worst_residual: real.residuals.iter().copied().fold(0.0, f64::max),
            shifts: real.shifts.len(),
        }
    }
}

/// What a user should know about the real modes: a synthesis that found fewer modes below
/// f_extract than the inertia count (the missing ones sit just below f_extract, above the
/// reporting band), or modes whose residual exceeds the Lanczos acceptance bound.
fn real_mode_warnings(real: &RealModes, config: &StabilityConfig) -> Vec<String> {
    let mut warnings = Vec::new();
    let sturm = &real.sturm;
    if sturm.found != sturm.expected {
        warnings.push(format!(
            "the real-mode basis holds {} of the {} modes below f_extract = {} Hz (inertia count); the missing ones lie just below f_extract: raise solver.component_cutoff_factor or use solver.real_modes = \"lanczos\"",
            sturm.found, sturm.expected, config.solver.f_extract_hz
        ));
    }
    let band_top = config.solver.f_max_hz;
    let worst_in_band = real
        .frequencies_hz()
        .iter()
        .zip(&real.residuals)
        .filter(|(f, _)| **f <= band_top)
        .map(|(_, r)| *r)
        .fold(0.0, f64::max);
    if worst_in_band > SYNTHESIS_RESIDUAL_WARNING {
        warnings.push(format!(
            "a real mode below f_max has the residual {worst_in_band:.1e} (above {SYNTHESIS_RESIDUAL_WARNING:.0e}): raise solver.component_cutoff_factor"
        ));
    }
    warnings
}

/// Residual of a real mode in the reporting band above which the report warns.
const SYNTHESIS_RESIDUAL_WARNING: f64 = 1e-3;
