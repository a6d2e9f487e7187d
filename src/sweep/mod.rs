//! What-if sweeps: the Cartesian product of parameter values (curve, operating point, track,
//! solver), each point analysed for stability, one CSV row per point ([`output`]).
//!
//! * Points: the product of the parameters' values in the order given, the first parameter
//!   varying slowest (as nested loops). Each point starts from a base — the leading
//!   wheelset's operating point from the curving solver when `from_curve` (the curve built
//!   from `radius-m`, `speed-kmh`, `cant-mm`, `curve-mu`, defaults the paper's curve R 300 m,
//!   70 km/h, 100 mm), else the `stability` command's default point (the paper's Fig. 4) —
//!   and the explicit operating-point parameters then override single fields of it
//!   (`traction-angle-deg` sets both wheels, `traction-angle-high-deg` and `-low-deg` override
//!   it per wheel).
//! * Shared models: points that differ only in the friction state (μ, traction angles, creep
//!   signs, saturation, speed) and the normal forces share one [`PreparedAnalysis`]; each such
//!   group is prepared once and each point costs one low-rank update of its complex
//!   eigenproblem. Normal forces that are neither given nor from curving come from the
//!   wheelset's equilibrium, which involves the friction state: a group takes them from the
//!   equilibrium of its first point in sweep order (the first value of every friction
//!   parameter), as the paper holds the loads of its Fig. 4 point through the Fig. 10
//!   traction-angle study. `equilibrium_per_point` resolves them at every point instead (on
//!   the same shared model).
//! * Parallel over groups and over the points of a group (rayon; faer's parallel kernels run
//!   in the same pool, so `jobs` threads in all).
//!
//! The engine is shared with `corrugation route` ([`crate::route`]): [`plan::Plan`] groups and
//! analyses any list of resolved points, [`output::run_to_csv`] writes, resumes and
//! fingerprints the CSV of any [`output::CsvStudy`]. The sweep's own part here is the product
//! of parameter values, the bases and the curving of each distinct curve.

pub mod curving;
pub mod output;
pub mod plan;
pub mod spec;

use std::collections::HashMap;

use corrugation_vehicle::vehicle::{Curve, Vehicle};
use rayon::prelude::*;

use crate::stability::curving_point::curve_operating_point;
use crate::stability::operating_point::degrees;
use crate::stability::{
    NormalForce, OperatingPoint, Shares, Sign, StabilityConfig, StabilityReport,
};

pub use curving::{LeadingCurving, WheelCurving, CURVING_COLUMNS};
pub use output::{run_to_csv, CsvStudy, CsvSummary};
pub use plan::{Executed, ExecutionStats, Plan, PlannedPoint};
pub use spec::{parse_spec, parse_specs, Param, ParamSpec, Role, PARAMETERS};

/// Largest number of points of one sweep.
pub const MAX_POINTS: usize = 1_000_000;

/// The result columns, after the input columns.
pub const RESULT_COLUMNS: [&str; 8] = [
    "n_unstable",
    "min_damping_ratio",
    "frequency_at_min_hz",
    "wavelength_at_min_m",
    "wheelset_share_at_min",
    "high_rail_share_at_min",
    "low_rail_share_at_min",
    "sleepers_share_at_min",
];

/// The operating point as analysed (normal forces resolved), after the results.
pub const OPERATING_POINT_COLUMNS: [&str; 12] = [
    "op_contact_angle_high_deg",
    "op_contact_angle_low_deg",
    "op_normal_force_high_n",
    "op_normal_force_low_n",
    "op_traction_angle_high_deg",
    "op_traction_angle_low_deg",
    "op_lateral_creep_sign_high",
    "op_lateral_creep_sign_low",
    "op_longitudinal_creep_sign_high",
    "op_longitudinal_creep_sign_low",
    "op_saturation_high",
    "op_saturation_low",
];

/// The last column: empty, or why the point has no result.
pub const ERROR_COLUMN: &str = "error";

/// A sweep: parameters, base configuration and where the operating point comes from.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The parameters and their values, in the order given.
    pub params: Vec<ParamSpec>,
    /// The base stability configuration.
    pub config: StabilityConfig,
    /// Take the operating point from the vehicle's curving solution.
    pub from_curve: bool,
    /// The vehicle (with `from_curve`).
    pub vehicle: Vehicle,
    /// The base curve (with `from_curve`).
    pub base_curve: Curve,
    /// The base operating point (without `from_curve`).
    pub base_op: OperatingPoint,
    /// Resolve the equilibrium normal forces at every friction state (on the shared model)
    /// instead of taking those of the group's first point.
    pub equilibrium_per_point: bool,
}

/// The stability summary of one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSummary {
    /// Unstable modes in the band.
    pub n_unstable: usize,
    /// Least ξ in the band.
    pub min_damping_ratio: f64,
    /// Its frequency (Hz).
    pub frequency_at_min_hz: f64,
    /// v / f at it (m).
    pub wavelength_at_min_m: f64,
    /// The energy shares of the least-damped mode.
    pub shares_at_min: Shares,
}

impl PointSummary {
    /// From a report.
    pub fn of(report: &StabilityReport) -> PointSummary {
        let least = report
            .modes
            .iter()
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        PointSummary {
            n_unstable: report.n_unstable,
            min_damping_ratio: report.min_damping_ratio,
            frequency_at_min_hz: report.frequency_at_min_hz,
            wavelength_at_min_m: report.wavelength_at_min_m,
            // The least-damped mode always carries its shares (ShareScope).
            shares_at_min: least.and_then(|m| m.shares).unwrap_or(Shares {
                wheelset: 0.0,
                high_rail: 0.0,
                low_rail: 0.0,
                sleepers: 0.0,
            }),
        }
    }
}

/// The outcome of one point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointOutcome {
    /// Index in the product (sweep order).
    pub index: usize,
    /// The parameter values, in the order of [`Sweep::params`].
    pub values: Vec<f64>,
    /// The stability summary, unless the point failed.
    pub summary: Option<PointSummary>,
    /// The operating point as analysed (normal forces resolved), when it was resolved.
    pub op: Option<OperatingPoint>,
    /// The leading wheelset's curving summary (with `from_curve`).
    pub curving: Option<LeadingCurving>,
    /// Why the point has no result.
    pub error: Option<String>,
}

/// Formats a number for the CSV: Rust's shortest round-trip representation, in exponent form
/// outside 1e−4 ≤ |v| < 1e15 (same value, same text).
pub fn fmt_value(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) || !a.is_finite() {
        format!("{}", v + 0.0)
    } else {
        format!("{v:e}")
    }
}

impl PointOutcome {
    /// The CSV fields after the inputs: results, operating point, curving (with
    /// `from_curve`), error.
    pub fn fields(&self, from_curve: bool) -> Vec<String> {
        let mut out = Vec::with_capacity(24);
        match &self.summary {
            Some(s) => {
                out.push(s.n_unstable.to_string());
                for v in [
                    s.min_damping_ratio,
                    s.frequency_at_min_hz,
                    s.wavelength_at_min_m,
                    s.shares_at_min.wheelset,
                    s.shares_at_min.high_rail,
                    s.shares_at_min.low_rail,
                    s.shares_at_min.sleepers,
                ] {
                    out.push(fmt_value(v));
                }
            }
            None => out.extend((0..RESULT_COLUMNS.len()).map(|_| String::new())),
        }
        match &self.op {
            Some(op) => {
                let (h, l) = (op.high, op.low);
                let n = |n: NormalForce| n.given().map(fmt_value).unwrap_or_default();
                let deg = |rad: f64| fmt_value(degrees(rad));
                out.extend([
                    deg(h.contact_angle_rad),
                    deg(l.contact_angle_rad),
                    n(h.normal_force),
                    n(l.normal_force),
                    deg(h.traction_angle_rad),
                    deg(l.traction_angle_rad),
                    fmt_value(h.lateral_creep.value()),
                    fmt_value(l.lateral_creep.value()),
                    fmt_value(h.longitudinal_creep.value()),
                    fmt_value(l.longitudinal_creep.value()),
                    fmt_value(h.saturation),
                    fmt_value(l.saturation),
                ]);
            }
            None => out.extend((0..OPERATING_POINT_COLUMNS.len()).map(|_| String::new())),
        }
        if from_curve {
            out.extend(LeadingCurving::fields(self.curving.as_ref()));
        }
        out.push(
            self.error
                .as_deref()
                .unwrap_or("")
                .replace(['\n', '\r'], " "),
        );
        out
    }
}

/// A sweep with every point resolved and grouped by model.
#[derive(Debug)]
pub struct SweepPlan<'a> {
    sweep: &'a Sweep,
    plan: Plan,
    curving: Vec<Option<LeadingCurving>>,
}

impl Sweep {
    /// A sweep over `params` from `config`, with the default vehicle, the paper's curve and the
    /// Fig. 4 operating point as bases; [`Sweep::validate`] before use.
    pub fn new(params: Vec<ParamSpec>, config: StabilityConfig, from_curve: bool) -> Sweep {
        Sweep {
            params,
            config,
            from_curve,
            vehicle: Vehicle::default(),
            base_curve: Curve::paper(),
            base_op: OperatingPoint::paper_fig4(),
            equilibrium_per_point: false,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        spec::product_len(&self.params)
    }

    /// Whether the sweep has no points (never: an empty product is one point).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of point `index`.
    pub fn point_values(&self, index: usize) -> Vec<f64> {
        spec::product_point(&self.params, index)
    }

    /// The input columns.
    pub fn input_columns(&self) -> Vec<String> {
        self.params
            .iter()
            .map(|s| s.param.info().column.to_string())
            .collect()
    }

    /// The full CSV header.
    pub fn header(&self) -> Vec<String> {
        let mut h = self.input_columns();
        h.extend(RESULT_COLUMNS.iter().map(|s| s.to_string()));
        h.extend(OPERATING_POINT_COLUMNS.iter().map(|s| s.to_string()));
        if self.from_curve {
            h.extend(CURVING_COLUMNS.iter().map(|s| s.to_string()));
        }
        h.push(ERROR_COLUMN.to_string());
        h
    }

    /// Everything that defines the rows, as JSON: two runs with the same fingerprint write the
    /// same rows.
    pub fn fingerprint(&self) -> String {
        let params: Vec<serde_json::Value> = self
            .params
            .iter()
            .map(|s| serde_json::json!({"name": s.param.name(), "values": s.values}))
            .collect();
        let mut value = serde_json::json!({
            "format": 1,
            "parameters": params,
            "from_curve": self.from_curve,
            "equilibrium_per_point": self.equilibrium_per_point,
            "config": self.config,
        });
        if self.from_curve {
            value["vehicle"] = serde_json::to_value(&self.vehicle).unwrap_or_default();
            value["base_curve"] = serde_json::to_value(self.base_curve).unwrap_or_default();
        } else {
            value["base_operating_point"] = serde_json::to_value(self.base_op).unwrap_or_default();
        }
        serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
    }

    /// Checks the sweep as a whole and every point's inputs (bad input, before any solve):
    /// curve parameters need `from_curve`, each point's configuration and curve or operating
    /// point must be valid.
    pub fn validate(&self) -> Result<(), String> {
        for s in &self.params {
            if matches!(s.param.info().role, Role::Curve) && !self.from_curve {
                return Err(format!(
                    "{} is a curve parameter: add --from-curve to take the operating point from the curving solver",
                    s.param.name()
                ));
            }
            if s.values.is_empty() {
                return Err(format!("{} has no values", s.param.name()));
            }
            for &v in &s.values {
                s.param.check(v)?;
            }
        }
        let n = self
            .params
            .iter()
            .try_fold(1usize, |n, s| n.checked_mul(s.values.len()))
            .filter(|&n| n <= MAX_POINTS)
            .ok_or_else(|| format!("the sweep has more than {MAX_POINTS} points"))?;
        self.config.validate()?;
        self.vehicle.validate().map_err(|e| e.to_string())?;
        for index in 0..n {
            let values = self.point_values(index);
            let at = || self.describe(&values);
            self.config_for(&values)
                .validate()
                .map_err(|e| format!("at {}: {e}", at()))?;
            if self.from_curve {
                let (curve, _) = self.curve_for(&values);
                curve.validate().map_err(|e| format!("at {}: {e}", at()))?;
            } else {
                self.overridden(self.base_op, &values)
                    .and_then(|op| Ok(op.validate()?))
                    .map_err(|e| format!("at {}: {e}", at()))?;
            }
        }
        Ok(())
    }

    /// `name=value, …` of a point.
    pub fn describe(&self, values: &[f64]) -> String {
        self.params
            .iter()
            .zip(values)
            .map(|(s, v)| format!("{}={v}", s.param.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The configuration of a point.
    pub fn config_for(&self, values: &[f64]) -> StabilityConfig {
        let mut c = self.config.clone();
        for (s, &v) in self.params.iter().zip(values) {
            let t = &mut c.track;
            match s.param {
                Param::Mu => c.mu = v,
                Param::Krv => t.krv_n_per_m = v,
                Param::Krl => t.krl_n_per_m = v,
                Param::Crv => t.crv_n_s_per_m = v,
                Param::Crl => t.crl_n_s_per_m = v,
                Param::Ksv => t.ksv_n_per_m = v,
                Param::Ksl => t.ksl_n_per_m = v,
                Param::Csv => t.csv_n_s_per_m = v,
                Param::Csl => t.csl_n_s_per_m = v,
                Param::SleeperSpacingM => t.sleeper_spacing_m = v,
                Param::TrackLengthM => t.track_length_m = v,
                Param::FMinHz => c.solver.f_min_hz = v,
                Param::FMaxHz => c.solver.f_max_hz = v,
                Param::FExtractHz => c.solver.f_extract_hz = v,
                _ => {}
            }
        }
        c
    }

    /// The curve and the curving friction coefficient of a point (with `from_curve`).
    pub fn curve_for(&self, values: &[f64]) -> (Curve, f64) {
        let mut curve = self.base_curve;
        let mut mu = self.vehicle.contact.mu;
        for (s, &v) in self.params.iter().zip(values) {
            match s.param {
                Param::RadiusM => curve.radius_m = v,
                Param::CantMm => curve.cant_m = v * 1e-3,
                Param::SpeedKmh => curve.speed_mps = v / 3.6,
                Param::CurveMu => mu = v,
                _ => {}
            }
        }
        (curve, mu)
    }

    /// `op` with the point's operating-point parameters applied (the sweep point's
    /// constructor): μ of the point's configuration, the values converted from the sweep's
    /// units (deg, km/h, ±1), the traction angles by [`OperatingPoint::set_traction_angles`]
    /// (the both-wheel angle, then a wheel's own over it). Checked by the caller
    /// ([`OperatingPoint::validate`]).
    pub fn overridden(
        &self,
        mut op: OperatingPoint,
        values: &[f64],
    ) -> Result<OperatingPoint, String> {
        op.mu = self.config_for(values).mu;
        let mut traction: [Option<f64>; 3] = [None; 3];
        for (spec, &v) in self.params.iter().zip(values) {
            let (h, l) = (&mut op.high, &mut op.low);
            let sign = |v: f64| Sign::from_unit(v, spec.param.name());
            match spec.param {
                Param::SpeedKmh => op.speed_mps = v / 3.6,
                Param::ContactAngleHighDeg => h.contact_angle_rad = v.to_radians(),
                Param::ContactAngleLowDeg => l.contact_angle_rad = v.to_radians(),
                Param::TractionAngleDeg => traction[0] = Some(v.to_radians()),
                Param::TractionAngleHighDeg => traction[1] = Some(v.to_radians()),
                Param::TractionAngleLowDeg => traction[2] = Some(v.to_radians()),
                Param::LateralCreepSignHigh => h.lateral_creep = sign(v)?,
                Param::LateralCreepSignLow => l.lateral_creep = sign(v)?,
                Param::LongitudinalCreepSignHigh => h.longitudinal_creep = sign(v)?,
                Param::LongitudinalCreepSignLow => l.longitudinal_creep = sign(v)?,
                Param::SaturationHigh => h.saturation = v,
                Param::SaturationLow => l.saturation = v,
                Param::NormalForceHighN => h.normal_force = NormalForce::Given(v),
                Param::NormalForceLowN => l.normal_force = NormalForce::Given(v),
                _ => {}
            }
        }
        op.set_traction_angles(traction[0], traction[1], traction[2]);
        Ok(op)
    }

    /// Resolves every point (curving in parallel in the current rayon pool) and groups the
    /// points by model.
    pub fn plan(&self) -> Result<SweepPlan<'_>, String> {
        self.validate()?;
        let n = self.len();
        let curving: HashMap<[u64; 4], CurvingResult> = if self.from_curve {
            let mut keys: Vec<[u64; 4]> = (0..n)
                .map(|i| curve_key(self.curve_for(&self.point_values(i))))
                .collect();
            keys.sort_unstable();
            keys.dedup();
            keys.into_par_iter()
                .map(|key| {
                    let curve = Curve {
                        radius_m: f64::from_bits(key[0]),
                        speed_mps: f64::from_bits(key[1]),
                        cant_m: f64::from_bits(key[2]),
                        ..self.base_curve
                    };
                    let mut vehicle = self.vehicle.clone();
                    vehicle.contact.mu = f64::from_bits(key[3]);
                    // μ of the stability model is the point's, set by `overridden`.
                    let result =
                        curve_operating_point(&vehicle, &curve, 0.0).and_then(|(op, r)| {
                            let leading = LeadingCurving::of(&r)
                                .ok_or("the curving report has no wheelsets")?;
                            Ok((op, leading))
                        });
                    (key, result)
                })
                .collect()
        } else {
            HashMap::new()
        };
        let mut plan = Plan::new(self.equilibrium_per_point);
        let mut states = Vec::with_capacity(if self.from_curve { n } else { 0 });
        for index in 0..n {
            let values = self.point_values(index);
            let (op, state) = if self.from_curve {
                match &curving[&curve_key(self.curve_for(&values))] {
                    Ok((op, state)) => (self.overridden(*op, &values), Some(*state)),
                    Err(e) => (Err(e.clone()), None),
                }
            } else {
                (self.overridden(self.base_op, &values), None)
            };
            if self.from_curve {
                states.push(state);
            }
            let key = match &op {
                Ok(op) => self.model_key(&values, op),
                Err(_) => Vec::new(),
            };
            plan.push(PlannedPoint { op }, key, || self.config_for(&values));
        }
        Ok(SweepPlan {
            sweep: self,
            plan,
            curving: states,
        })
    }

    /// What selects the model of a point: the configuration apart from μ and the contact
    /// angles. The friction state and the normal forces are analysed on the prepared model
    /// ([`PreparedAnalysis::reusable_for`]).
    fn model_key(&self, values: &[f64], op: &OperatingPoint) -> Vec<u64> {
        let mut key: Vec<u64> = self
            .params
            .iter()
            .zip(values)
            .filter(|(s, _)| matches!(s.param.info().role, Role::Config) && s.param != Param::Mu)
            .map(|(_, v)| v.to_bits())
            .collect();
        key.extend([op.high.contact_angle_rad, op.low.contact_angle_rad].map(f64::to_bits));
        key
    }
}

/// The leading wheelset's operating point and curving summary of one curve, or why the
/// curving failed.
type CurvingResult = Result<(OperatingPoint, LeadingCurving), String>;

fn curve_key((curve, mu): (Curve, f64)) -> [u64; 4] {
    [curve.radius_m, curve.speed_mps, curve.cant_m, mu].map(f64::to_bits)
}

impl SweepPlan<'_> {
    /// Models to prepare for the points not `done`.
    pub fn builds_needed(&self, done: &[bool]) -> usize {
        self.plan.builds_needed(done)
    }

    /// Analyses every point not `done` in the current rayon pool; `on_row` hears each outcome
    /// (with its report when it has one) as it finishes, from any thread.
    pub fn execute(
        &self,
        done: &[bool],
        on_row: &(dyn Fn(&PointOutcome, Option<&StabilityReport>) + Sync),
    ) -> ExecutionStats {
        self.plan.execute(done, &|e, report| {
            on_row(
                &PointOutcome {
                    index: e.index,
                    values: self.sweep.point_values(e.index),
                    summary: e.summary,
                    op: e.op,
                    curving: self.curving.get(e.index).copied().flatten(),
                    error: e.error.clone(),
                },
                report,
            )
        })
    }
}
