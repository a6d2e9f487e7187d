//! The VehicleCurving model: the values of one instance, the vehicle the parameters name, and
//! the quasi-static curving that fmi2ExitInitializationMode and every fmi2DoStep solve at
//! the current inputs.
//!
//! * Vehicle: `vehicle` is `paper` (the built-in car, `Vehicle::default()`) or a vehicle TOML
//!   file (relative paths: the resources directory first, then the working directory); `mu`,
//!   when set through fmi2Set*, replaces the vehicle's `contact.mu`. Both are fixed at
//!   fmi2ExitInitializationMode, after which `mu` reads back the value used.
//! * Each computation builds the curve {R = `radius`, v = `speed`, h = `cant`, base 1.5 m,
//!   gauge `gauge`} and solves it with `corrugation_vehicle`'s `CurvingSolver::solve`, the
//!   solver of `corrugation curve` and `corrugation run`; the outputs are the solution's
//!   wheelsets mapped by `corrugation::stability::curving_point::wheel_point` (the mapping
//!   `corrugation run` uses to feed the stability analysis), Y/Q from the report.
//! * Cache: the solver (contact geometry tables of the profiles at the gauge) is built once
//!   per vehicle and gauge and shared (`Arc`); unchanged inputs keep the outputs. There is no
//!   warm start: `CurvingSolver::solve` always runs its continuation from the centred
//!   wheelsets (the vehicle crate has no entry point that takes an initial state), which
//!   costs a full solve per step (tens of milliseconds).
//! * A curve the solver cannot solve (no convergence, a wheel without contact) is an error
//!   with the solver's reason; fmi2Reset makes the instance usable again.
//! * FMU state: the values, the fixed vehicle, the curve the outputs belong to and the shared
//!   solver; a state read from bytes re-derives the vehicle from the parameters on restore
//!   and rebuilds the solver at its next step.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use corrugation::error::ResultExt;
use corrugation::stability::curving_point::wheel_point;
use corrugation::{Error, Result as LibResult};
use corrugation_fmi2::{Interface, Outcome, Value, Values};
use corrugation_vehicle::curving::CurvingSolver;
use corrugation_vehicle::report::{CurveReport, WheelsetReport};
use corrugation_vehicle::side::Side;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::wheelset::WheelsetContacts;
use corrugation_vehicle::{curving_solver, FLANGE_ANGLE};

use crate::variables::{
    start_curve, variables, Binding, Variable, WheelsetPoint, BUILTIN_VEHICLE, N_WHEELSETS,
};

/// A solver with what it was built for.
#[derive(Debug)]
struct PreparedSolver {
    vehicle: Vehicle,
    gauge_m: f64,
    solver: CurvingSolver,
}

/// The values and caches of one instance.
#[derive(Debug)]
pub struct Model {
    values: Values,
    resource_dir: Option<PathBuf>,
    /// The effective vehicle, fixed at fmi2ExitInitializationMode.
    frozen: Option<Vehicle>,
    solver: Option<Arc<PreparedSolver>>,
    /// The vehicle and curve the outputs were computed for.
    analysed: Option<(Vehicle, Curve)>,
}

/// What an FMU state keeps of the model besides the values.
#[derive(Debug, Clone)]
pub struct Saved {
    frozen: Option<Vehicle>,
    solver: Option<Arc<PreparedSolver>>,
    analysed: Option<(Vehicle, Curve)>,
    /// Read from bytes with the vehicle fixed: restoring re-derives it.
    refreeze: bool,
}

/// Where a `vehicle` file name points: absolute as it is; a relative path in the resources
/// directory when it exists there, else relative to the working directory.
pub fn resolve_vehicle_path(path: &str, resource_dir: Option<&Path>) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        return p.to_path_buf();
    }
    match resource_dir.map(|dir| dir.join(p)) {
        Some(in_resources) if in_resources.exists() => in_resources,
        _ => p.to_path_buf(),
    }
}

/// One wheelset's outputs: its wheels from the solution's contacts (`contacts`), Y/Q and the
/// pose from its report (`w`); `k` 0-based, for the error text.
pub fn wheelset_point(
    contacts: &WheelsetContacts,
    w: &WheelsetReport,
    k: usize,
) -> LibResult<WheelsetPoint> {
    let wheel = |s: &str| format!("{s} wheel of wheelset {}", k + 1);
    Ok(WheelsetPoint {
        high: wheel_point(contacts, Side::High, &wheel("high"))?,
        low: wheel_point(contacts, Side::Low, &wheel("low"))?,
        y_over_q: [w.contacts.high.y_over_q, w.contacts.low.y_over_q],
        lateral_displacement_m: w.lateral_displacement_mm * 1e-3,
        angle_of_attack_rad: w.angle_of_attack_mrad * 1e-3,
    })
}

impl Model {
    fn vr(binding: fn(&Binding) -> bool) -> u32 {
        variables()
            .iter()
            .find(|v| binding(&v.binding))
            .map(|v| v.vr)
            .expect("the table has the row")
    }

    /// The vehicle the parameters name, with `mu` applied when it was set.
    pub fn effective_vehicle(&self, events: &mut dyn FnMut(&str)) -> LibResult<Vehicle> {
        let spec = self
            .values
            .text(Self::vr(|b| matches!(b, Binding::Vehicle)));
        let mut vehicle = if spec == BUILTIN_VEHICLE {
            Vehicle::default()
        } else if spec.to_ascii_lowercase().ends_with(".toml") {
            let path = resolve_vehicle_path(&spec, self.resource_dir.as_deref());
            events(&format!("vehicle read from {}", path.display()));
            Vehicle::from_toml_file(&path).with_context(|| format!("vehicle {}", path.display()))?
        } else {
            return Err(Error::InvalidInput(format!(
                "vehicle {spec:?}: neither the built-in {BUILTIN_VEHICLE:?} nor a .toml file"
            )));
        };
        let mu = Self::vr(|b| matches!(b, Binding::Mu));
        if self.values.user_set[mu as usize] {
            vehicle.contact.mu = self.values.real(mu);
        }
        vehicle.validate().context("vehicle")?;
        Ok(vehicle)
    }

    /// The curve of the current inputs, every input checked.
    pub fn curve(&self) -> LibResult<Curve> {
        let mut curve = start_curve();
        for v in variables() {
            match v.binding {
                Binding::Curve(field) => {
                    let x = self.values.real(v.vr);
                    v.bounds
                        .check(x)
                        .map_err(|e| Error::InvalidInput(format!("{} = {e}", v.name)))?;
                    *field(&mut curve) = x;
                }
                Binding::Gauge => curve.gauge_m = self.values.real(v.vr),
                _ => {}
            }
        }
        curve.validate().context("curve")?;
        Ok(curve)
    }

    /// Fixes the vehicle (fmi2ExitInitializationMode) and writes `mu` back.
    fn freeze(&mut self, events: &mut dyn FnMut(&str)) -> LibResult<()> {
        let vehicle = self.effective_vehicle(events)?;
        let mu = Self::vr(|b| matches!(b, Binding::Mu));
        self.values.values[mu as usize] = Value::Real(vehicle.contact.mu);
        self.frozen = Some(vehicle);
        Ok(())
    }

    /// Solves the curving of the current inputs and writes the outputs (unchanged inputs
    /// keep them; the solver is built once per vehicle and gauge).
    fn solve(&mut self, events: &mut dyn FnMut(&str)) -> LibResult<Outcome> {
        let vehicle = match &self.frozen {
            Some(v) => v.clone(),
            None => self.effective_vehicle(events)?,
        };
        let curve = self.curve()?;
        if self.analysed.as_ref() == Some(&(vehicle.clone(), curve)) {
            events("inputs unchanged: outputs kept");
            return Ok(Outcome::default());
        }
        let reusable = self
            .solver
            .as_ref()
            .is_some_and(|s| s.vehicle == vehicle && s.gauge_m == curve.gauge_m);
        if !reusable {
            let built = Instant::now();
            let solver = curving_solver(&vehicle, &curve).context("curving")?;
            events(&format!(
                "building the curving solver (contact geometry of the vehicle's profiles at the gauge): {:.1} ms",
                built.elapsed().as_secs_f64() * 1e3
            ));
            self.solver = Some(Arc::new(PreparedSolver {
                vehicle: vehicle.clone(),
                gauge_m: curve.gauge_m,
                solver,
            }));
        }
        let prepared = self.solver.as_ref().expect("built above");
        let start = Instant::now();
        let solution = prepared.solver.solve(&curve).with_context(|| {
            format!(
                "curving at R {} m, cant {} m, v {} m/s",
                curve.radius_m, curve.cant_m, curve.speed_mps
            )
        })?;
        let report = CurveReport::new(&solution, FLANGE_ANGLE);
        if report.wheelsets.len() != N_WHEELSETS {
            return Err(Error::InvalidInput(format!(
                "the curving report has {} wheelsets, the FMU {N_WHEELSETS}",
                report.wheelsets.len()
            )));
        }
        let points = report
            .wheelsets
            .iter()
            .enumerate()
            .map(|(k, w)| wheelset_point(&solution.contacts[k], w, k))
            .collect::<LibResult<Vec<_>>>()?;
        self.write_outputs(&points);
        events(&format!(
            "curving solved in {:.1} ms ({} Newton iterations, {} continuation steps): leading wheelset δ {:.2}° / {:.2}°, N {:.0} / {:.0} N",
            start.elapsed().as_secs_f64() * 1e3,
            report.newton_iterations,
            report.continuation_steps,
            points[0].high.contact_angle_rad.to_degrees(),
            points[0].low.contact_angle_rad.to_degrees(),
            points[0].high.normal_force.given().unwrap_or(0.0),
            points[0].low.normal_force.given().unwrap_or(0.0),
        ));
        self.analysed = Some((vehicle, curve));
        Ok(Outcome {
            solved: true,
            warnings: Vec::new(),
        })
    }

    fn write_outputs(&mut self, points: &[WheelsetPoint]) {
        for v in variables() {
            let value = match v.binding {
                Binding::Real { k, get } => Value::Real(get(&points[k])),
                Binding::PositionsGiven { k } => {
                    let given = points[k].high.wheel_position_m.is_some()
                        && points[k].low.wheel_position_m.is_some();
                    Value::Integer(given as i32)
                }
                _ => continue,
            };
            self.values.values[v.vr as usize] = value;
        }
    }
}

/// The FMU's edge: a library error as the reason logged with fmi2Error (its one-line
/// message).
fn logged(e: Error) -> String {
    e.to_string()
}

/// The rules of use, for the HTML documentation.
const RULES: [&str; 5] = [
    "vehicle is paper (the built-in A-type metro car) or a vehicle TOML file; mu set through fmi2Set* replaces the vehicle's friction coefficient. Both and gauge are fixed at fmi2ExitInitializationMode; mu then reads back the value used.",
    "fmi2ExitInitializationMode and every fmi2DoStep solve the quasi-static curving at the current radius, cant and speed (the values at the end of the step), as corrugation curve does; unchanged inputs keep the outputs. The solver of a vehicle and gauge is built once; each solve runs its continuation from the centred wheelsets (no warm start), tens of milliseconds.",
    "The outputs without a prefix are the leading wheelset's, under the WheelsetTrackStability FMU's input names (its speed is this FMU's speed input); wheelset[k].* are wheelset k = 1 (leading) … 4.",
    "Bad inputs (NaN, radius <= 0, |cant| > 0.2 m, speed outside 0-150 m/s) and curves the solver cannot solve are fmi2Error with the reason logged; the instance is usable again after fmi2Reset.",
    "FMU state: fmi2GetFMUstate/fmi2SetFMUstate save and restore every variable, the time and the instance state (the solver is shared, never copied); fmi2SerializeFMUstate's bytes restore into another instance, which re-reads the vehicle file and rebuilds the solver when it next steps.",
];

/// The units of the table.
const UNITS: [(&str, &str); 5] = [
    ("N", r#"kg="1" m="1" s="-2""#),
    ("m", r#"m="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("deg", r#"rad="1" factor="0.017453292519943295""#),
    ("rad", r#"rad="1""#),
];

impl corrugation_fmi2::Model for Model {
    type Binding = Binding;
    type Saved = Saved;

    const INTERFACE: Interface = Interface {
        model_identifier: crate::MODEL_IDENTIFIER,
        guid: crate::GUID,
        version: env!("CARGO_PKG_VERSION"),
        description: "Quasi-static curving of a railway vehicle (four wheelsets): the wheel-rail contacts per communication step",
        html_intro: "Each <code>fmi2DoStep</code> — and <code>fmi2ExitInitializationMode</code> — solves the quasi-static curving of the vehicle on the curve of the current inputs (radius, cant, speed) and gives every wheelset's contacts; the leading wheelset's under the names of the <code>WheelsetTrackStability</code> FMU's inputs.",
        rules: &RULES,
        units: &UNITS,
        markdown_footnote: "",
    };

    fn variables() -> &'static [Variable] {
        variables()
    }

    /// Every output depends on every input.
    fn depends_on(_output: &Variable, _input: &Variable) -> bool {
        true
    }

    fn new(resource_dir: Option<PathBuf>) -> Self {
        Model {
            values: Values::start(variables()),
            resource_dir,
            frozen: None,
            solver: None,
            analysed: None,
        }
    }

    fn resource_dir(&self) -> Option<&Path> {
        self.resource_dir.as_deref()
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    /// Back to the start values; the solver is kept (it depends only on what it was built
    /// for, which the next computation compares).
    fn reset(&mut self) {
        self.values = Values::start(variables());
        self.frozen = None;
        self.analysed = None;
    }

    fn freeze_parameters(&mut self, events: &mut dyn FnMut(&str)) -> Result<(), String> {
        self.freeze(events).map_err(logged)
    }

    fn update_outputs(&mut self, events: &mut dyn FnMut(&str)) -> Result<Outcome, String> {
        self.solve(events).map_err(logged)
    }

    fn save(&self) -> Saved {
        Saved {
            frozen: self.frozen.clone(),
            solver: self.solver.clone(),
            analysed: self.analysed.clone(),
            refreeze: false,
        }
    }

    fn restore(&mut self, saved: &Saved, events: &mut dyn FnMut(&str)) -> Result<(), String> {
        self.analysed = saved.analysed.clone();
        if let Some(solver) = &saved.solver {
            self.solver = Some(Arc::clone(solver));
        }
        self.frozen = if saved.refreeze {
            events(
                "restoring a deserialised state: the vehicle is derived again from the parameters",
            );
            Some(self.effective_vehicle(events).map_err(logged)?)
        } else {
            saved.frozen.clone()
        };
        Ok(())
    }

    /// One byte: whether the vehicle was fixed.
    fn encode_saved(saved: &Saved) -> Result<Vec<u8>, String> {
        Ok(corrugation_fmi2::state::encode_fixed_flag(
            saved.frozen.is_some() || saved.refreeze,
        ))
    }

    fn decode_saved(bytes: &[u8]) -> Result<Saved, String> {
        Ok(Saved {
            frozen: None,
            solver: None,
            analysed: None,
            refreeze: corrugation_fmi2::state::decode_fixed_flag(bytes)?,
        })
    }
}
