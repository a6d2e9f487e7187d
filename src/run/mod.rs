//! End to end, as `corrugation run` does it: a curve → the vehicle's quasi-static curving
//! (`corrugation-vehicle`) → the leading wheelset's operating point
//! ([`crate::stability::curving_point`]) → the stability analysis, either through the
//! `WheelsetTrackStability` FMU loaded by our FMI host ([`analyse_with_fmu`]) or with the
//! library in this process ([`analyse_in_process`]) → a [`StabilityOutcome`] and its
//! [`verdict`].
//!
//! The two routes run the same solver on the same configuration and operating point and give
//! the same numbers; they differ in how much they can report. The FMU's outputs are a summary
//! (number of unstable and of all modes in the band; ξ, f, v/f and the two rail shares of the
//! least-damped mode) and the first K unstable modes (f, ξ, rail shares); the library gives
//! every mode in the band with all its energy shares, the contacts as linearised and the
//! solver statistics. [`StabilityOutcome`] holds the common part, and the library-only parts
//! as options that the FMU route leaves empty.

pub mod verdict;

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::eigen::Progress;
use crate::error::{Error, Result, ResultExt};
use crate::fmi::{Fmu, InstantiateOptions, Status};
use crate::stability::analysis::SolveSummary;
use crate::stability::contact::WheelContact;
use crate::stability::coupling::{self, CouplingReport};
use crate::stability::curving_point::ContactPositionCheck;
use crate::stability::operating_point::degrees;
use crate::stability::parameters::{self, fmu_name};
use crate::stability::{
    Fidelity, ModeReport, NormalForce, OperatingPoint, PreparedAnalysis, StabilityConfig,
    StabilityReport,
};
pub use verdict::{verdict, ProneBasis, Verdict, VerdictInput};

/// One unstable mode as both routes report it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnstableMode {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Effective damping ratio ξ (< −1e−6).
    pub damping_ratio: f64,
    /// Corrugation wavelength v/f (m).
    pub wavelength_m: f64,
    /// Low-rail kinetic-energy share.
    pub low_rail_share: f64,
    /// High-rail kinetic-energy share.
    pub high_rail_share: f64,
}

/// The stability result of one operating point, from either route (see the module
/// documentation for what each route fills in).
#[derive(Debug, Clone, Serialize)]
pub struct StabilityOutcome {
    /// Unstable modes (ξ below `unstable_below`) in the band.
    pub n_unstable: usize,
    /// Modes in the band.
    pub n_modes: usize,
    /// Least ξ in the band (0 when the band holds no mode).
    pub min_damping_ratio: f64,
    /// Frequency of the least-damped mode (Hz).
    pub frequency_at_min_hz: f64,
    /// v/f of the least-damped mode (m).
    pub wavelength_at_min_m: f64,
    /// Low-rail share of the least-damped mode.
    pub low_rail_share_at_min: f64,
    /// High-rail share of the least-damped mode.
    pub high_rail_share_at_min: f64,
    /// High-wheel share of the least-damped mode (library route only).
    pub high_wheel_share_at_min: Option<f64>,
    /// Low-wheel share of the least-damped mode (library route only).
    pub low_wheel_share_at_min: Option<f64>,
    /// The unstable modes by increasing frequency: all of them in-process, the first K the
    /// FMU reports otherwise.
    pub unstable_modes: Vec<UnstableMode>,
    /// Whether `unstable_modes` holds every unstable mode (false when the FMU found more
    /// than its K output slots).
    pub unstable_modes_complete: bool,
    /// The reporting band [f_min, f_max] (Hz).
    pub band_hz: [f64; 2],
    /// The instability threshold on ξ.
    pub unstable_below: f64,
    /// Every mode in the band with all its shares (library route only).
    pub modes: Option<Vec<ModeReport>>,
    /// Model size and solver statistics (library route only).
    pub solve: Option<SolveSummary>,
    /// The two contacts (high, low) as linearised (library route only).
    pub contacts: Option<[WheelContact; 2]>,
    /// The solver's doubts (the FMU's fmi2Warning log lines on the FMU route).
    pub warnings: Vec<String>,
    /// The coupling diagnostic of the least-damped mode (the FMU route has c, the windows
    /// and the shift to the nearest edge only); `None` when the band holds no mode.
    pub coupling: Option<CouplingReport>,
}

impl StabilityOutcome {
    /// The library's report, reduced to the outcome (nothing is lost but the mode shapes).
    pub fn from_report(report: StabilityReport) -> StabilityOutcome {
        let least = report
            .modes
            .iter()
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        let wheel = |name: &str| least.and_then(|m| m.component_shares.get(name).copied());
        let unstable_modes = report
            .modes
            .iter()
            .filter(|m| m.unstable)
            .map(|m| UnstableMode {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                wavelength_m: m.wavelength_m,
                // Unstable modes always carry their shares (ShareScope).
                low_rail_share: m.shares.map_or(0.0, |s| s.low_rail),
                high_rail_share: m.shares.map_or(0.0, |s| s.high_rail),
            })
            .collect();
        let solver = &report.config.solver;
        StabilityOutcome {
            n_unstable: report.n_unstable,
            n_modes: report.modes.len(),
            min_damping_ratio: report.min_damping_ratio,
            frequency_at_min_hz: report.frequency_at_min_hz,
            wavelength_at_min_m: report.wavelength_at_min_m,
            low_rail_share_at_min: report.low_rail_share_at_min,
            high_rail_share_at_min: report.high_rail_share_at_min,
            high_wheel_share_at_min: wheel("high wheel"),
            low_wheel_share_at_min: wheel("low wheel"),
            unstable_modes,
            unstable_modes_complete: true,
            band_hz: [solver.f_min_hz, solver.f_max_hz],
            unstable_below: solver.unstable_below,
            modes: Some(report.modes),
            solve: Some(report.solve),
            contacts: Some(report.contacts),
            warnings: report.warnings,
            coupling: report.coupling,
        }
    }

    /// The input of the verdict at speed `speed_mps`.
    pub fn verdict_input(&self, speed_mps: f64) -> VerdictInput {
        VerdictInput {
            n_unstable: self.n_unstable,
            n_modes: self.n_modes,
            min_damping_ratio: self.min_damping_ratio,
            frequency_at_min_hz: self.frequency_at_min_hz,
            wavelength_at_min_m: self.wavelength_at_min_m,
            low_rail_share_at_min: self.low_rail_share_at_min,
            high_rail_share_at_min: self.high_rail_share_at_min,
            wheel_shares_at_min: self
                .high_wheel_share_at_min
                .zip(self.low_wheel_share_at_min),
            speed_mps,
            band_hz: (self.band_hz[0], self.band_hz[1]),
            unstable_below: self.unstable_below,
            coupling: self.coupling,
        }
    }
}

/// The library route: builds the model of `op` under `config`, extracts its real modes
/// (`progress` hears the extraction) and analyses the friction state with `config.mu`.
pub fn analyse_in_process(
    config: &StabilityConfig,
    op: &OperatingPoint,
    progress: &mut dyn FnMut(Progress),
) -> Result<StabilityOutcome> {
    let prepared = PreparedAnalysis::new(config, op, progress)?;
    let report = prepared.analyse(op)?;
    Ok(StabilityOutcome::from_report(report))
}

/// What the FMU route hands to the FMU besides the operating point.
#[derive(Debug, Clone, Copy)]
pub struct FmuRequest<'a> {
    /// The `.fmu` archive.
    pub fmu: &'a Path,
    /// The `configFile` parameter (made absolute), if any.
    pub config_file: Option<&'a Path>,
    /// The `mu` parameter, when set explicitly.
    pub mu: Option<f64>,
    /// The `fidelity` parameter, when set explicitly.
    pub fidelity: Option<Fidelity>,
    /// The `wheel` parameter (a built-in wheel or a drawing file), when set explicitly.
    pub wheel: Option<&'a str>,
}

/// The FMU a run used.
#[derive(Debug, Clone, Serialize)]
pub struct FmuInfo {
    /// The `.fmu` archive.
    pub path: PathBuf,
    /// Its model name.
    pub model_name: String,
    /// Its GUID.
    pub guid: String,
    /// Its `generationTool`, if declared.
    pub generation_tool: Option<String>,
    /// The number of `mode[k]` output slots (K).
    pub mode_slots: usize,
}

pub use crate::stability::parameters::fidelity_code;

/// The FMU route: opens `request.fmu` with our FMI 2.0 host, instantiates it accepting
/// fmi2Warning (whose log lines become the outcome's warnings), sets `configFile`, `mu` and
/// `fidelity` as requested and the operating point as inputs, and reads the outputs after
/// fmi2ExitInitializationMode (which analyses the inputs). `config` is the configuration the
/// FMU is expected to use (the file's, with the same overrides): its band and threshold go
/// into the outcome, and a parameter the FMU reads back differently is a warning.
pub fn analyse_with_fmu(
    request: &FmuRequest,
    config: &StabilityConfig,
    op: &OperatingPoint,
) -> Result<(StabilityOutcome, FmuInfo)> {
    let at = || format!("FMU {}", request.fmu.display());
    let fmu = Fmu::open(request.fmu).with_context(at)?;
    let description = fmu.model_description();
    let mode_slots = (1..)
        .take_while(|k| {
            description
                .variable(&format!("mode[{k}].frequency"))
                .is_some()
        })
        .count();
    let info = FmuInfo {
        path: request.fmu.to_path_buf(),
        model_name: description.model_name.clone(),
        guid: description.guid.clone(),
        generation_tool: description.generation_tool.clone(),
        mode_slots,
    };
    let normal = |n: NormalForce, side: &str| {
        n.given().ok_or_else(|| {
            Error::InvalidInput(format!("the FMU needs the {side} wheel's normal force"))
        })
    };
    let inputs = [
        (fmu_name(&parameters::SPEED), op.speed_mps),
        (
            fmu_name(&parameters::NORMAL_FORCE_HIGH),
            normal(op.high.normal_force, "high")?,
        ),
        (
            fmu_name(&parameters::NORMAL_FORCE_LOW),
            normal(op.low.normal_force, "low")?,
        ),
        (
            fmu_name(&parameters::CONTACT_ANGLE_HIGH),
            degrees(op.high.contact_angle_rad),
        ),
        (
            fmu_name(&parameters::CONTACT_ANGLE_LOW),
            degrees(op.low.contact_angle_rad),
        ),
        (
            fmu_name(&parameters::TRACTION_ANGLE_HIGH),
            degrees(op.high.traction_angle_rad),
        ),
        (
            fmu_name(&parameters::TRACTION_ANGLE_LOW),
            degrees(op.low.traction_angle_rad),
        ),
        (
            fmu_name(&parameters::LATERAL_CREEP_SIGN_HIGH),
            op.high.lateral_creep.value(),
        ),
        (
            fmu_name(&parameters::LATERAL_CREEP_SIGN_LOW),
            op.low.lateral_creep.value(),
        ),
        (
            fmu_name(&parameters::LONGITUDINAL_CREEP_SIGN_HIGH),
            op.high.longitudinal_creep.value(),
        ),
        (
            fmu_name(&parameters::LONGITUDINAL_CREEP_SIGN_LOW),
            op.low.longitudinal_creep.value(),
        ),
        (fmu_name(&parameters::SATURATION_HIGH), op.high.saturation),
        (fmu_name(&parameters::SATURATION_LOW), op.low.saturation),
    ];
    let positions = match (op.high.wheel_position_m, op.low.wheel_position_m) {
        (Some(high), Some(low)) => Some([high, low]),
        _ => None,
    };
    let options = InstantiateOptions {
        accept_warnings: true,
        ..InstantiateOptions::default()
    };
    let mut instance = fmu
        .instantiate_with("corrugation run", options)
        .with_context(at)?;
    let mut outcome = (|| -> crate::fmi::Result<StabilityOutcome> {
        instance.setup_experiment(None, 0.0, None)?;
        if let Some(path) = request.config_file {
            let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
            instance.set_string("configFile", &absolute.to_string_lossy())?;
        }
        if let Some(mu) = request.mu {
            instance.set_real("mu", mu)?;
        }
        if let Some(fidelity) = request.fidelity {
            instance.set_integer("fidelity", fidelity_code(fidelity))?;
        }
        for (name, value) in inputs {
            instance.set_real(name, value)?;
        }
        if let Some([high, low]) = positions {
            instance.set_integer("contactPositionsGiven", 1)?;
            instance.set_real(fmu_name(&parameters::WHEEL_POSITION_HIGH), high)?;
            instance.set_real(fmu_name(&parameters::WHEEL_POSITION_LOW), low)?;
        }
        if let Some(wheel) = request.wheel {
            instance.set_string("wheel", wheel)?;
        }
        instance.set_string("wheelProfile", &config.wheel_profile)?;
        instance.set_string("railProfile", &config.rail_profile)?;
        instance.enter_initialization_mode()?;
        instance.exit_initialization_mode()?;
        let n_unstable = instance.get_integer("nUnstable")?.max(0) as usize;
        let n_modes = instance.get_integer("nModes")?.max(0) as usize;
        let mut unstable_modes = Vec::new();
        for k in 1..=n_unstable.min(mode_slots) {
            let frequency_hz = instance.get_real(&format!("mode[{k}].frequency"))?;
            unstable_modes.push(UnstableMode {
                frequency_hz,
                damping_ratio: instance.get_real(&format!("mode[{k}].dampingRatio"))?,
                wavelength_m: if frequency_hz > 0.0 {
                    op.speed_mps / frequency_hz
                } else {
                    0.0
                },
                low_rail_share: instance.get_real(&format!("mode[{k}].lowRailShare"))?,
                high_rail_share: instance.get_real(&format!("mode[{k}].highRailShare"))?,
            });
        }
        let band_hz = [instance.get_real("fMin")?, instance.get_real("fMax")?];
        let mut warnings = Vec::new();
        let read_back = [
            ("mu", instance.get_real("mu")?, config.mu),
            (
                "fidelity",
                f64::from(instance.get_integer("fidelity")?),
                f64::from(fidelity_code(config.fidelity)),
            ),
            (
                "trackLength",
                instance.get_real("trackLength")?,
                config.track.track_length_m,
            ),
            ("fMin", band_hz[0], config.solver.f_min_hz),
            ("fMax", band_hz[1], config.solver.f_max_hz),
        ];
        for (name, fmu_value, expected) in read_back {
            if fmu_value != expected {
                warnings.push(format!(
                    "the FMU analysed with {name} = {fmu_value}, the configuration says {expected}"
                ));
            }
        }
        let coupling = if n_modes == 0 {
            None
        } else {
            // couplingShift* is 0 where the FMU has no shift.
            let mut side = |name: &str| -> crate::fmi::Result<_> {
                let shift = instance.get_real(&format!("couplingShift{name}"))?;
                Ok(coupling::ContactCoupling {
                    shift_to_edge_m: (shift != 0.0).then_some(shift),
                    ..coupling::from_window(
                        instance.get_real(&format!("coupling{name}"))?,
                        instance.get_real(&format!("couplingWindow{name}Min"))?,
                        instance.get_real(&format!("couplingWindow{name}Max"))?,
                    )
                })
            };
            Some(CouplingReport {
                high: side("High")?,
                low: side("Low")?,
                frequency_hz: instance.get_real("frequencyAtMin")?,
                damping_ratio: instance.get_real("minDampingRatio")?,
            })
        };
        Ok(StabilityOutcome {
            coupling,
            n_unstable,
            n_modes,
            min_damping_ratio: instance.get_real("minDampingRatio")?,
            frequency_at_min_hz: instance.get_real("frequencyAtMin")?,
            wavelength_at_min_m: instance.get_real("wavelengthAtMin")?,
            low_rail_share_at_min: instance.get_real("lowRailShareAtMin")?,
            high_rail_share_at_min: instance.get_real("highRailShareAtMin")?,
            high_wheel_share_at_min: None,
            low_wheel_share_at_min: None,
            unstable_modes,
            unstable_modes_complete: n_unstable <= mode_slots,
            band_hz,
            unstable_below: config.solver.unstable_below,
            modes: None,
            solve: None,
            contacts: None,
            warnings,
        })
    })()
    .with_context(at)?;
    let fmu_warnings: Vec<String> = instance
        .log()
        .into_iter()
        .filter(|r| r.status == Status::Warning)
        .map(|r| format!("FMU: {}", r.message))
        .collect();
    outcome.warnings.splice(0..0, fmu_warnings);
    instance.terminate().with_context(at)?;
    Ok((outcome, info))
}

/// Which route analysed the operating point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Route {
    /// The `WheelsetTrackStability` FMU through our FMI host.
    Fmu,
    /// The library in this process.
    InProcess,
}

/// The curve a run started from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveInput {
    /// Radius (m).
    pub radius_m: f64,
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Cant (mm).
    pub cant_mm: f64,
    /// Gauge (mm).
    pub gauge_mm: f64,
    /// The vehicle file, if not the default A-type metro car.
    pub vehicle_file: Option<PathBuf>,
}

/// The report of `corrugation run` (JSON keys: docs/contracts.md §7 for `modes`, `n_unstable`,
/// `min_damping_ratio`, `frequency_at_min_hz` and the curving's `wheelsets`).
#[derive(Debug, Clone, Serialize)]
pub struct RunReport {
    /// The route.
    pub route: Route,
    /// The FMU used (FMU route).
    pub fmu: Option<FmuInfo>,
    /// Whether this run packaged the FMU first.
    pub fmu_packaged: bool,
    /// The curve.
    pub curve: CurveInput,
    /// The vehicle's quasi-static curving.
    pub curving: corrugation_vehicle::report::CurveReport,
    /// The leading wheelset's operating point, as analysed.
    pub operating_point: OperatingPoint,
    /// Each contact [high, low] on the wheel profile: the curving's and the stability
    /// model's (placed from the contact angle on the same profiles).
    pub contact_positions: [ContactPositionCheck; 2],
    /// The stability configuration file, if any.
    pub config_file: Option<PathBuf>,
    /// The stability configuration (the file's or the defaults, with --mu and --fidelity).
    pub config: StabilityConfig,
    /// The stability result.
    #[serde(flatten)]
    pub stability: StabilityOutcome,
    /// The verdict.
    pub verdict: Verdict,
    /// Wall-clock seconds by stage.
    pub seconds: std::collections::BTreeMap<String, f64>,
}
