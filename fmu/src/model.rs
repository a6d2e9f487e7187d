//! The model behind the FMI boilerplate: the variable values of one instance, the rule that
//! turns parameters (and the optional configuration file) into a [`StabilityConfig`], the
//! inputs into an [`OperatingPoint`], and the analysis that fmi2ExitInitializationMode and
//! fmi2DoStep run, with its cache.
//!
//! Configuration rule: the file named by `configFile` (empty: the library defaults, the
//! paper's) is read when the analysis first needs it — at fmi2ExitInitializationMode, or at
//! an fmi2Get* of an output during initialisation — and every parameter *set through
//! fmi2Set** (whatever its value) then overrides the file's value; parameters never set keep
//! the file's value. After fmi2ExitInitializationMode the parameters read back the
//! effective values. Setting `fMax` raises `solver.f_extract_hz` to 1.5 fMax when it is
//! below that (real modes must reach past the band).
//!
//! Cache: the [`PreparedAnalysis`] (model, real modes, projected matrices) depends on the
//! configuration and the mesh nodes the contacts sit on only. A change of the friction state
//! (μ, traction angles, creep signs, saturations), of a normal force, of the speed, or of a
//! contact angle that keeps each contact on its prepared nodes re-forms the contact terms on
//! the cached modes (a low-rank update of the complex eigenproblem); a contact angle that
//! moves a contact onto other nodes rebuilds. Unchanged inputs re-use the outputs as they are.
//! The instance keeps the two prepared analyses it used last, and fmi2Reset keeps them (each
//! depends only on what it was built from, which `reusable_for` compares): a host that
//! resets to the start values and sets its own inputs again builds nothing.
//!
//! FMU state ([`corrugation_fmi2::state`]): the values, and here the fixed configuration, the
//! point the outputs were computed from and the prepared analysis, an `Arc` shared by the
//! instance and every state taken from it (never deep-copied). A state read from bytes holds
//! none of these: restoring it re-derives the fixed configuration from the parameters as
//! fmi2ExitInitializationMode did (the configuration file read again), and the prepared
//! analysis is rebuilt when a step first needs it (its real modes come from the disk cache).

use std::ffi::{CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use corrugation::error::ResultExt;
use corrugation::stability::{
    OperatingPoint, PreparedAnalysis, ShareScope, StabilityConfig, StabilityReport,
};
use corrugation::wheelset::resolve_wheel;
use corrugation::{Error, Result as LibResult};
use corrugation_fmi2::{Interface, Outcome, Values};

pub use corrugation_fmi2::Value;

use crate::variables::{
    default_config, fidelity_code, fidelity_from_code, operating_point_from_inputs, variables,
    Binding, Causality, Input, Variable,
};

/// What one analysis produced (the shared crate's [`Outcome`]).
pub type AnalysisOutcome = Outcome;

/// The inputs the current outputs were computed from.
#[derive(Debug, Clone, PartialEq)]
struct AnalysedPoint {
    config: StabilityConfig,
    op: OperatingPoint,
}

/// The values and caches of one FMU instance.
#[derive(Debug)]
pub struct Model {
    values: Values,
    resource_dir: Option<PathBuf>,
    /// The effective configuration, fixed at fmi2ExitInitializationMode.
    frozen: Option<StabilityConfig>,
    /// The prepared analyses last used, most recent first (at most [`PREPARED_KEPT`]).
    prepared: Vec<Arc<PreparedAnalysis>>,
    analysed: Option<AnalysedPoint>,
}

/// Prepared analyses an instance keeps: two, so that a host which alternates between two
/// operating points on different mesh nodes — typically fmi2Reset, the start values analysed
/// at initialisation, then its own inputs again — builds each once instead of at every reset
/// (≈ 10–40 s a build at the defaults). Each holds the model, its real modes and the projected
/// matrices.
const PREPARED_KEPT: usize = 2;

/// What an FMU state keeps of the model besides the values (see the module documentation).
#[derive(Debug, Clone)]
pub struct Saved {
    frozen: Option<StabilityConfig>,
    analysed: Option<AnalysedPoint>,
    prepared: Option<Arc<PreparedAnalysis>>,
    /// Read from bytes with the configuration fixed: restoring re-derives it.
    refreeze: bool,
}

impl Model {
    /// A model with the start values; `resource_dir` is the FMU's unpacked resources.
    pub fn new(resource_dir: Option<PathBuf>) -> Model {
        Model {
            values: Values::start(variables()),
            resource_dir,
            frozen: None,
            prepared: Vec::new(),
            analysed: None,
        }
    }

    /// Back to the start values, as after fmi2Instantiate; the prepared analysis is kept.
    pub fn reset(&mut self) {
        self.values = Values::start(variables());
        self.frozen = None;
        self.analysed = None;
    }

    /// The resources directory given at instantiation.
    pub fn resource_dir(&self) -> Option<&Path> {
        self.resource_dir.as_deref()
    }

    /// Whether the prepared analysis of this instance is the same allocation as `other`'s
    /// (FMU states share it, never copy it).
    pub fn shares_prepared_with(&self, other: &Model) -> bool {
        match (self.prepared.first(), other.prepared.first()) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }

    /// The Real with value reference `vr`.
    pub fn get_real(&self, vr: u32) -> Result<f64, String> {
        self.values.get_real(variables(), vr)
    }

    /// The Integer with value reference `vr`.
    pub fn get_integer(&self, vr: u32) -> Result<i32, String> {
        self.values.get_integer(variables(), vr)
    }

    /// The String with value reference `vr` (valid until it is next set or reset).
    pub fn get_string(&self, vr: u32) -> Result<&CStr, String> {
        self.values.get_string(variables(), vr)
    }

    /// Sets a Real after checking its bounds (NaN is always rejected).
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        self.values.set_real(variables(), vr, value)
    }

    /// Sets an Integer after checking its bounds and, for `fidelity`, its code.
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        let v = Values::row(variables(), vr, corrugation_fmi2::BaseType::Integer)?;
        v.bounds
            .check(value as f64)
            .map_err(|e| format!("{} = {e}", v.name))?;
        check_code(v, value).map_err(|e| format!("{} = {e}", v.name))?;
        self.values.set_integer(variables(), vr, value)
    }

    /// Sets a String (UTF-8; a path).
    pub fn set_string(&mut self, vr: u32, value: &CStr) -> Result<(), String> {
        self.values.set_string(variables(), vr, value)
    }

    /// The parameters set through fmi2Set*, with their values.
    fn user_parameters(&self) -> Vec<(&'static Variable, &Value)> {
        variables()
            .iter()
            .filter(|v| v.causality == Causality::Parameter && self.values.user_set[v.vr as usize])
            .map(|v| (v, &self.values.values[v.vr as usize]))
            .collect()
    }

    /// The configuration file's text, or `None` when `configFile` is empty.
    fn config_file_text(&self) -> LibResult<Option<(PathBuf, String)>> {
        let path = variables()
            .iter()
            .find(|v| matches!(v.binding, Binding::ConfigFile))
            .and_then(|v| match &self.values.values[v.vr as usize] {
                Value::String(s) => Some(s.to_string_lossy().into_owned()),
                _ => None,
            })
            .unwrap_or_default();
        if path.is_empty() {
            return Ok(None);
        }
        let resolved = resolve_config_path(&path, self.resource_dir());
        let text = std::fs::read_to_string(&resolved)
            .map_err(|e| Error::InvalidInput(format!("configFile {}: {e}", resolved.display())))?;
        Ok(Some((resolved, text)))
    }

    /// The effective configuration: the file's (or the defaults), overridden by every
    /// parameter set through fmi2Set*; `events` hears where values came from.
    pub fn effective_config(&self, events: &mut dyn FnMut(&str)) -> LibResult<StabilityConfig> {
        let base = match self.config_file_text()? {
            Some((path, text)) => {
                events(&format!("configuration read from {}", path.display()));
                StabilityConfig::from_toml_str(&text)
                    .with_context(|| format!("configFile {}", path.display()))?
            }
            None => default_config(),
        };
        apply_parameters(base, &self.user_parameters(), events)
    }

    /// Fixes the effective configuration (fmi2ExitInitializationMode) and writes it back into
    /// the parameters, so that they read back what the analysis uses.
    pub fn freeze_parameters(&mut self, events: &mut dyn FnMut(&str)) -> LibResult<()> {
        let mut config = self.effective_config(events)?;
        let nul = |v: &Variable| Error::InvalidInput(format!("{}: a NUL character", v.name));
        for v in variables() {
            let value = match v.binding {
                Binding::ConfigReal(field) => Value::Real(*field(&mut config)),
                Binding::Fidelity => Value::Integer(fidelity_code(config.fidelity)),
                Binding::ConfigString(field) => {
                    Value::String(CString::new(field(&mut config).as_str()).map_err(|_| nul(v))?)
                }
                Binding::Wheel => Value::String(
                    CString::new(config.wheelset.wheel.name.as_str()).map_err(|_| nul(v))?,
                ),
                _ => continue,
            };
            self.values.values[v.vr as usize] = value;
        }
        self.frozen = Some(config);
        Ok(())
    }

    /// The configuration of the next analysis: the frozen one with the current μ after
    /// initialisation, the effective one during it.
    fn current_config(&self, events: &mut dyn FnMut(&str)) -> LibResult<StabilityConfig> {
        match &self.frozen {
            Some(frozen) => {
                let mut config = frozen.clone();
                for v in variables() {
                    if let (Binding::ConfigReal(field), Value::Real(x)) =
                        (v.binding, &self.values.values[v.vr as usize])
                    {
                        *field(&mut config) = *x;
                    }
                }
                Ok(config)
            }
            None => self.effective_config(events),
        }
    }

    /// The operating point of the current inputs, every input checked.
    pub fn operating_point(&self, mu: f64) -> LibResult<OperatingPoint> {
        let mut inputs = Vec::new();
        let mut positions_given = false;
        for v in variables() {
            match (v.binding, &self.values.values[v.vr as usize]) {
                (Binding::Input(input), Value::Real(x)) => {
                    v.bounds
                        .check(*x)
                        .map_err(|e| Error::InvalidInput(format!("{} = {e}", v.name)))?;
                    inputs.push((input, *x));
                }
                (Binding::PositionsGiven, Value::Integer(given)) => positions_given = *given == 1,
                _ => {}
            }
        }
        let value = |input: Input| {
            inputs
                .iter()
                .find(|(i, _)| *i == input)
                .map_or(f64::NAN, |(_, x)| *x)
        };
        operating_point_from_inputs(value, positions_given, mu)
    }

    /// Analyses the current inputs and writes the outputs; re-uses the cache as the module
    /// documentation says. On error the outputs keep their previous values.
    pub fn update_outputs(&mut self, events: &mut dyn FnMut(&str)) -> LibResult<AnalysisOutcome> {
        let config = self.current_config(events)?;
        let op = self.operating_point(config.mu)?;
        let point = AnalysedPoint { config, op };
        if self.analysed.as_ref() == Some(&point) {
            events("inputs and parameters unchanged: outputs kept");
            return Ok(AnalysisOutcome::default());
        }
        let AnalysedPoint { config, op } = &point;
        let start = Instant::now();
        let reusable = self
            .prepared
            .iter()
            .position(|p| p.reusable_for(config, op));
        let prepared = match reusable {
            Some(k) => {
                events(
                    "friction state, normal forces, speed or contact angles (on the prepared contact nodes) changed: re-using the prepared real modes",
                );
                self.prepared.remove(k)
            }
            None => {
                events("building the model and extracting its real modes (configuration changed, or a contact moved off its prepared mesh nodes)");
                let mut progress = |p: corrugation::eigen::Progress| events(&p.to_string());
                self.prepared.truncate(PREPARED_KEPT - 1);
                Arc::new(PreparedAnalysis::new(config, op, &mut progress)?)
            }
        };
        self.prepared.insert(0, prepared);
        let prepared = &self.prepared[0];
        // The outputs carry shares of the unstable and the least-damped modes only.
        let report = prepared.analyse_with(op, ShareScope::UnstableAndLeastDamped)?;
        self.write_outputs(&report);
        events(&format!(
            "analysis done in {:.2} s: {} unstable of {} modes, min ξ {:.3e} at {:.1} Hz",
            start.elapsed().as_secs_f64(),
            report.n_unstable,
            report.modes.len(),
            report.min_damping_ratio,
            report.frequency_at_min_hz
        ));
        self.analysed = Some(point);
        Ok(AnalysisOutcome {
            solved: true,
            warnings: report.warnings,
        })
    }

    fn write_outputs(&mut self, report: &StabilityReport) {
        let unstable: Vec<_> = report.modes.iter().filter(|m| m.unstable).collect();
        for v in variables() {
            let value = match v.binding {
                Binding::OutputReal { get, .. } => Value::Real(get(report)),
                Binding::OutputInteger(get) => Value::Integer(get(report)),
                Binding::Mode { k, field } => {
                    Value::Real(unstable.get(k - 1).map_or(0.0, |m| field.of(m)))
                }
                _ => continue,
            };
            self.values.values[v.vr as usize] = value;
        }
    }
}

/// The extra check of an Integer code: `fidelity` must be 0 or 1.
fn check_code(v: &Variable, value: i32) -> LibResult<()> {
    if let Binding::Fidelity = v.binding {
        fidelity_from_code(value)?;
    }
    Ok(())
}

/// The FMU's edge: a library error as the reason logged with fmi2Error (its one-line
/// message).
fn logged(e: Error) -> String {
    e.to_string()
}

/// The rules of use, for the HTML documentation.
const RULES: [&str; 7] = [
    "configFile (a StabilityConfig TOML, empty for the paper defaults) is read when the analysis first needs it, at fmi2ExitInitializationMode; every parameter set through fmi2Set* then overrides the file's value, parameters never set keep it. After initialisation the parameters read back the effective values.",
    "Only mu is tunable; the other parameters shape the finite-element model and are fixed after fmi2ExitInitializationMode.",
    "The model and its real modes are cached: changes of mu, traction angles, creep signs, saturations, normal forces, speed, or of a contact angle that keeps the contact on the mesh nodes it was prepared on re-use them (a low-rank update, milliseconds); a contact angle that moves a contact onto other nodes rebuilds (seconds to minutes); unchanged inputs re-use the outputs.",
    "Bad values (NaN, N <= 0, contact angle outside 0-75 deg, traction angle outside 0-90 deg, a sign other than +1/-1, saturation outside (0, 1]) are rejected with fmi2Error and a logged reason; the instance is usable again after fmi2Reset.",
    "The mode[k] outputs hold the unstable modes in order of increasing frequency; unused slots are 0.",
    "FMU state: fmi2GetFMUstate/fmi2SetFMUstate save and restore every variable, the time and the instance state; the prepared analysis is shared between an instance and its states, never copied. A serialised state (fmi2SerializeFMUstate) restored into another instance re-reads configFile and rebuilds the prepared analysis at its next step (the real modes come from the disk cache).",
    "Directional derivatives, input interpolation and asynchronous steps are not supported (their functions log and return fmi2Error).",
];

/// The units of the table, with their SI base-unit exponents.
pub const UNITS: [(&str, &str); 7] = [
    ("N", r#"kg="1" m="1" s="-2""#),
    ("m", r#"m="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("Hz", r#"s="-1""#),
    ("deg", r#"rad="1" factor="0.017453292519943295""#),
    ("N/m", r#"kg="1" s="-2""#),
    ("N.s/m", r#"kg="1" s="-1""#),
];

impl corrugation_fmi2::Model for Model {
    type Binding = Binding;
    type Saved = Saved;

    const INTERFACE: Interface = Interface {
        model_identifier: crate::MODEL_IDENTIFIER,
        guid: crate::GUID,
        version: env!("CARGO_PKG_VERSION"),
        description: "Friction-induced vibration stability of a wheelset and track (complex eigenvalue analysis per communication step)",
        html_intro: "Each <code>fmi2DoStep</code> — and <code>fmi2ExitInitializationMode</code> — analyses the friction-induced vibration stability of the leading wheelset and the track at the current inputs (the operating point at the end of the step): real modes of the finite-element model, projected complex eigenvalue problem, and the unstable modes (ξ &lt; −1e−6) in [fMin, fMax].",
        rules: &RULES,
        units: &UNITS,
        markdown_footnote: "(10 unstable-mode slots.)",
    };

    fn variables() -> &'static [Variable] {
        variables()
    }

    /// Every output depends on every input but `speed`, which only the wavelength uses.
    fn depends_on(output: &Variable, input: &Variable) -> bool {
        let uses_speed = matches!(
            output.binding,
            Binding::OutputReal {
                uses_speed: true,
                ..
            }
        );
        uses_speed || input.name != "speed"
    }

    fn new(resource_dir: Option<PathBuf>) -> Self {
        Model::new(resource_dir)
    }

    fn resource_dir(&self) -> Option<&Path> {
        Model::resource_dir(self)
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    fn check_integer(&self, v: &Variable, value: i32) -> Result<(), String> {
        check_code(v, value).map_err(logged)
    }

    fn reset(&mut self) {
        Model::reset(self)
    }

    fn freeze_parameters(&mut self, events: &mut dyn FnMut(&str)) -> Result<(), String> {
        Model::freeze_parameters(self, events).map_err(logged)
    }

    fn update_outputs(&mut self, events: &mut dyn FnMut(&str)) -> Result<Outcome, String> {
        Model::update_outputs(self, events).map_err(logged)
    }

    fn save(&self) -> Saved {
        Saved {
            frozen: self.frozen.clone(),
            analysed: self.analysed.clone(),
            prepared: self.prepared.first().cloned(),
            refreeze: false,
        }
    }

    fn restore(&mut self, saved: &Saved, events: &mut dyn FnMut(&str)) -> Result<(), String> {
        self.analysed = saved.analysed.clone();
        if let Some(prepared) = &saved.prepared {
            self.prepared.retain(|p| !Arc::ptr_eq(p, prepared));
            self.prepared.insert(0, Arc::clone(prepared));
            self.prepared.truncate(PREPARED_KEPT);
        }
        self.frozen = if saved.refreeze {
            events("restoring a deserialised state: the configuration is derived again from the parameters");
            Some(self.effective_config(events).map_err(logged)?)
        } else {
            saved.frozen.clone()
        };
        Ok(())
    }

    /// One byte: whether the configuration was fixed (the configuration itself is derived
    /// again on restore, see the module documentation).
    fn encode_saved(saved: &Saved) -> Result<Vec<u8>, String> {
        Ok(corrugation_fmi2::state::encode_fixed_flag(
            saved.frozen.is_some() || saved.refreeze,
        ))
    }

    fn decode_saved(bytes: &[u8]) -> Result<Saved, String> {
        Ok(Saved {
            frozen: None,
            analysed: None,
            prepared: None,
            refreeze: corrugation_fmi2::state::decode_fixed_flag(bytes)?,
        })
    }
}

/// The configuration with the user-set parameters applied (the rule in the module doc),
/// validated.
pub fn apply_parameters(
    mut config: StabilityConfig,
    set: &[(&Variable, &Value)],
    events: &mut dyn FnMut(&str),
) -> LibResult<StabilityConfig> {
    for (v, value) in set {
        match (v.binding, value) {
            (Binding::ConfigReal(field), Value::Real(x)) => *field(&mut config) = *x,
            (Binding::Fidelity, Value::Integer(code)) => {
                config.fidelity = fidelity_from_code(*code)?
            }
            (Binding::ConfigString(field), Value::String(text)) => {
                *field(&mut config) = text.to_string_lossy().into_owned()
            }
            (Binding::Wheel, Value::String(text)) => {
                config.wheelset.wheel = resolve_wheel(&text.to_string_lossy())
                    .map_err(|e| Error::InvalidInput(format!("{}: {e}", v.name)))?
            }
            _ => {}
        }
    }
    let f_max_set = set.iter().any(|(v, _)| v.name == "fMax");
    let wanted_extract = 1.5 * config.solver.f_max_hz;
    if f_max_set && config.solver.f_extract_hz < wanted_extract {
        events(&format!(
            "fMax = {} Hz: real modes extracted to {wanted_extract} Hz (was {} Hz)",
            config.solver.f_max_hz, config.solver.f_extract_hz
        ));
        config.solver.f_extract_hz = wanted_extract;
    }
    config.validate()?;
    Ok(config)
}

/// Where a `configFile` value points: absolute paths as they are; a relative path in the
/// resources directory when it exists there, else relative to the working directory.
pub fn resolve_config_path(path: &str, resource_dir: Option<&Path>) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        return p.to_path_buf();
    }
    match resource_dir.map(|dir| dir.join(p)) {
        Some(in_resources) if in_resources.exists() => in_resources,
        _ => p.to_path_buf(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::variable_by_name;
    use corrugation::stability::operating_point::degrees;

    fn vr(name: &str) -> u32 {
        variable_by_name(name).unwrap().vr
    }

    #[test]
    fn set_parameters_override_the_file_and_unset_ones_keep_it() {
        let file = StabilityConfig::from_toml_str(
            "mu = 0.3\n[track]\ntrack_length_m = 2.4\nKRV = 1.0e8\n[solver]\nf_max_hz = 1000.0\nf_extract_hz = 1500.0\n",
        )
        .unwrap();
        let krv = variable_by_name("KRV").unwrap();
        let f_max = variable_by_name("fMax").unwrap();
        let set = [(krv, &Value::Real(5.0e7)), (f_max, &Value::Real(1100.0))];
        let mut log = Vec::new();
        let config = apply_parameters(file, &set, &mut |e| log.push(e.to_string())).unwrap();
        assert_eq!(config.track.krv_n_per_m, 5.0e7);
        assert_eq!(config.track.track_length_m, 2.4);
        assert_eq!(config.mu, 0.3);
        assert_eq!(config.solver.f_max_hz, 1100.0);
        assert_eq!(config.solver.f_extract_hz, 1650.0);
        assert_eq!(log.len(), 1);
    }

    #[test]
    fn setters_check_type_bounds_and_causality() {
        let mut m = Model::new(None);
        assert!(m.set_real(vr("contactAngleHigh"), f64::NAN).is_err());
        assert!(m.set_real(vr("contactAngleHigh"), 80.0).is_err());
        assert!(m.set_real(vr("saturationLow"), 0.0).is_err());
        assert!(m.set_real(vr("lateralCreepSignLow"), 0.5).is_err());
        assert!(m.set_real(vr("normalForceLow"), -1.0).is_err());
        assert!(m.set_real(vr("minDampingRatio"), 0.0).is_err());
        assert!(m.set_integer(vr("fidelity"), 2).is_err());
        assert!(m.set_real(vr("fidelity"), 1.0).is_err());
        m.set_real(vr("tractionAngleHigh"), 30.0).unwrap();
        assert_eq!(m.get_real(vr("tractionAngleHigh")).unwrap(), 30.0);
        assert_eq!(
            degrees(m.operating_point(0.4).unwrap().high.traction_angle_rad),
            30.0
        );
        m.reset();
        assert_eq!(m.get_real(vr("tractionAngleHigh")).unwrap(), 0.0);
    }

    #[test]
    fn relative_config_paths_prefer_the_resources_directory() {
        let dir = std::env::temp_dir().join(format!("corrugation-fmu-res-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("small.toml"), "").unwrap();
        assert_eq!(
            resolve_config_path("small.toml", Some(&dir)),
            dir.join("small.toml")
        );
        assert_eq!(
            resolve_config_path("other.toml", Some(&dir)),
            PathBuf::from("other.toml")
        );
        assert_eq!(
            resolve_config_path("/abs/x.toml", Some(&dir)),
            PathBuf::from("/abs/x.toml")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
