//! The stability analysis configuration (TOML), defaults the paper's (FACTS.md).

use serde::{Deserialize, Serialize};

use corrugation_vehicle::{rail_profile, wheel_profile, Profile};

use super::model_size::{Extraction, ModelDescription, ModelSizeEstimate};
use crate::eigen::RealModeSettings;
use crate::error::ResultExt;
use crate::track::{RailMesh, RailModel, TrackParameters};
use crate::wheelset::WheelsetSpec;
use crate::Error;

/// The model fidelity: the two fidelities differ only in the rails (Timoshenko beams or
/// C3D8I solids); sleepers are rigid and the wheelset solid in both.
pub type Fidelity = RailModel;

/// Suspension (axle-box) forces on the wheelset from the curving solution (Simpack in the
/// paper), held constant; they set the normal forces when these are not given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuspensionForces {
    /// Vertical axle-box force on the high side, downward on the wheelset, FSVL (N).
    pub vertical_high_n: f64,
    /// Vertical axle-box force on the low side, FSVR (N).
    pub vertical_low_n: f64,
    /// Lateral axle-box force, high side, FSLL (N), toward the high rail on the wheelset.
    pub lateral_high_n: f64,
    /// Lateral axle-box force, low side, FSLR (N).
    pub lateral_low_n: f64,
    /// Lateral distance of each axle box from the wheelset centre (m).
    pub axle_box_half_span_m: f64,
}

impl Default for SuspensionForces {
    fn default() -> Self {
        SuspensionForces {
            vertical_high_n: 88_000.0,
            vertical_low_n: 72_000.0,
            lateral_high_n: 4_000.0,
            lateral_low_n: 3_500.0,
            axle_box_half_span_m: 1.0,
        }
    }
}

/// Solver settings and the reporting band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Lower end of the reporting band (Hz).
    pub f_min_hz: f64,
    /// Upper end of the reporting band (Hz).
    pub f_max_hz: f64,
    /// Real modes are extracted up to this frequency (Hz): default 1.5 × f_max (the issue's
    /// minimum for the default band), and never below f_max.
    pub f_extract_hz: f64,
    /// A mode is reported unstable when ξ is below this (−1e−6).
    pub unstable_below: f64,
    /// How the real modes of the coupled model are found.
    pub real_modes: RealModeMethod,
    /// Component mode synthesis keeps each component's modes up to this multiple of
    /// `f_extract_hz` (≥ 1); the substructured track keeps its substructures' fixed-interface
    /// modes up to it.
    pub component_cutoff_factor: f64,
    /// The track's substructures, for `real_modes = "substructured"`.
    pub substructures: SubstructureSettings,
    /// Keep component modes in the disk cache (`$CORRUGATION_CACHE_DIR`, else
    /// `~/.cache/corrugation`); cached modes are re-verified before use.
    pub component_cache: bool,
    /// How the complex modes are found from the real ones.
    pub complex_modes: ComplexModeMethod,
    /// Lanczos settings (its `max_frequency_hz` is replaced by `f_extract_hz`).
    pub lanczos: RealModeSettings,
    /// The memory a model may need (GiB); absent: the machine's physical memory. A
    /// configuration whose model is estimated to need more is refused before it is built
    /// ([`super::model_size`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_memory_gib: Option<f64>,
}

/// How the complex modes of the projected friction-coupled problem are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ComplexModeMethod {
    /// The friction-free companion matrix is diagonalised once per prepared model; each
    /// friction state (a rank-two update) is then solved from its secular determinant in
    /// O(n²), checked by trace sums and residuals, with the dense solve as the fallback.
    LowRankUpdate,
    /// A dense real Schur solve of the whole companion matrix for every friction state.
    Dense,
}

/// How the real modes of the coupled wheelset–track model are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RealModeMethod {
    /// Modes of the wheelset and of the track separately (cached), joined through the contact
    /// springs by Rayleigh–Ritz with residual vectors: fast, and the same model.
    ComponentSynthesis,
    /// Shift-invert Lanczos on the whole coupled model: the reference.
    Lanczos,
    /// The track cut into substructures of a few sleeper bays and reduced by Craig–Bampton
    /// (fixed-interface modes, the cuts' and the contacts' nodes kept whole, residual vectors
    /// of the interface loads); Lanczos on the wheelset and the reduced track together. For
    /// models whose track modes do not fit in memory (the paper-size solid track).
    Substructured,
}

/// How `real_modes = "substructured"` cuts and reduces the track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SubstructureSettings {
    /// Sleeper bays per substructure (≥ 1): cuts through both rails at mid-span every
    /// `bays` bays, symmetric about the wheelset.
    pub bays: usize,
    /// Krylov blocks (0–4) of residual vectors of the interface loads per substructure: 0 is
    /// the classical Craig–Bampton reduction, 2 brings the solid test track to 4e−12 in the
    /// eigenvalues (docs/numerics.md).
    pub residual_depth: usize,
    /// Keep the substructures' shapes, so that physical mode shapes (VTK) can be formed;
    /// without, only the reduced problem is kept (the paper-size track's shapes need
    /// ≈ 10 GB) and reports carry no mode shapes.
    pub keep_shapes: bool,
}

impl Default for SubstructureSettings {
    fn default() -> Self {
        SubstructureSettings {
            bays: 10,
            residual_depth: 2,
            keep_shapes: true,
        }
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            f_min_hz: 50.0,
            f_max_hz: 1200.0,
            f_extract_hz: 1800.0,
            unstable_below: -1e-6,
            real_modes: RealModeMethod::ComponentSynthesis,
            component_cutoff_factor: 1.5,
            substructures: SubstructureSettings::default(),
            component_cache: true,
            complex_modes: ComplexModeMethod::LowRankUpdate,
            lanczos: RealModeSettings::default(),
            max_memory_gib: None,
        }
    }
}

/// Everything that defines the model apart from the operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StabilityConfig {
    /// Model fidelity.
    pub fidelity: Fidelity,
    /// Friction coefficient μ.
    pub mu: f64,
    /// The wheel profile: `LM` (built in) or a `.prw`/`.csv` file. It places the contacts on
    /// the wheel and is the tread of the wheelset mesh (one contact geometry).
    pub wheel_profile: String,
    /// The rail profile: `CHN60` (built in) or a `.prr`/`.csv` file. It places the contacts
    /// on the rail head (the rail's section for the beams and the solid mesh stays CHN60).
    pub rail_profile: String,
    /// Track parameters.
    pub track: TrackParameters,
    /// Rail mesh sizes.
    pub rail_mesh: RailMesh,
    /// Wheelset geometry and mesh.
    pub wheelset: WheelsetSpec,
    /// Suspension forces.
    pub suspension: SuspensionForces,
    /// Solver settings.
    pub solver: SolverSettings,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        StabilityConfig {
            fidelity: Fidelity::Beam,
            mu: 0.4,
            wheel_profile: "LM".into(),
            rail_profile: "CHN60".into(),
            track: TrackParameters::default(),
            rail_mesh: RailMesh::default(),
            wheelset: WheelsetSpec::default(),
            suspension: SuspensionForces::default(),
            solver: SolverSettings::default(),
        }
    }
}

impl StabilityConfig {
    /// Reads and validates a TOML configuration; unknown keys are errors
    /// ([`Self::parse_toml_str`], [`Self::validate`]).
    pub fn from_toml_str(text: &str) -> crate::Result<StabilityConfig> {
        let config = Self::parse_toml_str(text)?;
        config.validate()?;
        Ok(config)
    }

    /// Reads a TOML configuration without validating its values (for callers that override
    /// some of them first and validate the result); unknown keys are errors.
    ///
    /// Errors: [`Error::InvalidInput`] with the TOML parser's message, in the context
    /// "configuration, line N".
    pub fn parse_toml_str(text: &str) -> crate::Result<StabilityConfig> {
        let config: StabilityConfig = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|span| text[..span.start].matches('\n').count() + 1);
            let fault = Error::InvalidInput(e.message().to_string());
            match line {
                Some(line) => fault.context(format!("configuration, line {line}")),
                None => fault.context("configuration"),
            }
        })?;
        Ok(config)
    }

    /// The wheel and rail profiles of the contacts, read from their names or files.
    ///
    /// Errors: the profile's [`Error::Vehicle`] in the context `wheel_profile "…"` or
    /// `rail_profile "…"`.
    pub fn profiles(&self) -> crate::Result<(Profile, Profile)> {
        let wheel = wheel_profile(&self.wheel_profile)
            .with_context(|| format!("wheel_profile {:?}", self.wheel_profile))?;
        let rail = rail_profile(&self.rail_profile)
            .with_context(|| format!("rail_profile {:?}", self.rail_profile))?;
        Ok((wheel, rail))
    }

    /// Checks the values that the builders do not.
    ///
    /// Errors: [`Error::OutOfRange`] for a single bad number (μ, `f_extract_hz`,
    /// `component_cutoff_factor`, `max_memory_gib`, a `[solver.lanczos]` tolerance, a track
    /// parameter), [`Error::InvalidInput`] for inconsistent settings, the builders' checks of
    /// the profiles, the rail mesh and the wheelset, and [`Error::ResourceLimit`] for a model
    /// estimated to exceed the memory or time limit.
    pub fn validate(&self) -> crate::Result<()> {
        if !(self.mu.is_finite() && self.mu >= 0.0) {
            return Err(Error::OutOfRange {
                parameter: "mu".into(),
                requirement: "finite and ≥ 0".into(),
                value: self.mu,
            });
        }
        let s = &self.solver;
        if !(s.f_min_hz.is_finite()
            && s.f_max_hz.is_finite()
            && s.f_min_hz >= 0.0
            && s.f_max_hz > s.f_min_hz)
        {
            return Err(Error::InvalidInput(format!(
                "the reporting band needs 0 ≤ f_min_hz < f_max_hz, got {} – {} Hz",
                s.f_min_hz, s.f_max_hz
            )));
        }
        if !(s.f_extract_hz.is_finite() && s.f_extract_hz >= s.f_max_hz) {
            return Err(Error::OutOfRange {
                parameter: "f_extract_hz".into(),
                requirement: format!("≥ f_max_hz ({} Hz)", s.f_max_hz),
                value: s.f_extract_hz,
            });
        }
        if !(s.component_cutoff_factor.is_finite() && s.component_cutoff_factor >= 1.0) {
            return Err(Error::OutOfRange {
                parameter: "component_cutoff_factor".into(),
                requirement: "≥ 1".into(),
                value: s.component_cutoff_factor,
            });
        }
        if !(s.unstable_below.is_finite() && s.unstable_below.abs() < 1.0) {
            return Err(Error::InvalidInput(format!(
                "unstable_below is a damping ratio and must be finite and between −1 and 1, got {}",
                s.unstable_below
            )));
        }
        s.lanczos.validate_tolerances()?;
        let sub = &s.substructures;
        if sub.bays == 0 || sub.residual_depth > 4 {
            return Err(Error::InvalidInput(format!(
                "solver.substructures needs bays ≥ 1 and residual_depth 0–4, got {} and {}",
                sub.bays, sub.residual_depth
            )));
        }
        self.profiles()?;
        self.track.validate()?;
        self.rail_mesh.validate()?;
        self.wheelset.validate()?;
        let limit_bytes = match s.max_memory_gib {
            Some(gib) if gib.is_finite() && gib > 0.0 => gib * 1024.0 * 1024.0 * 1024.0,
            Some(gib) => {
                return Err(Error::OutOfRange {
                    parameter: "max_memory_gib".into(),
                    requirement: "finite and > 0".into(),
                    value: gib,
                });
            }
            None => crate::machine::physical_memory_bytes().unwrap_or(f64::INFINITY),
        };
        let estimate = ModelSizeEstimate::of(self)?;
        estimate.check(limit_bytes)?;
        estimate.check_time(s.lanczos.time_limit_seconds())
    }
}

impl<'a> From<&'a StabilityConfig> for ModelDescription<'a> {
    /// The parts of the configuration that set the model's size and the modes to extract.
    fn from(config: &'a StabilityConfig) -> Self {
        let s = &config.solver;
        let extraction = match s.real_modes {
            RealModeMethod::Lanczos => Extraction::Whole {
                extract_hz: s.f_extract_hz,
            },
            RealModeMethod::ComponentSynthesis => Extraction::Components {
                component_hz: s.f_extract_hz * s.component_cutoff_factor,
            },
            RealModeMethod::Substructured => Extraction::Substructured {
                component_hz: s.f_extract_hz * s.component_cutoff_factor,
                pieces: config.track.track_length_m
                    / (s.substructures.bays as f64 * config.track.sleeper_spacing_m),
            },
        };
        ModelDescription {
            fidelity: config.fidelity,
            wheelset: &config.wheelset,
            track: &config.track,
            rail_mesh: &config.rail_mesh,
            extraction,
        }
    }
}
