//! All FMI 2.0 boilerplate, in the manner of the Modelica Reference-FMUs' `fmi2Functions.c`:
//! the C types ([`types`]), the logger, the instance state machine (here) and the 34 exported
//! co-simulation functions ([`exports`]). The model itself (variables, what DoStep computes)
//! is in [`crate::variables`] and [`crate::model`]; nothing here knows the physics.
//!
//! * Instances: every `fmi2Component` is a `Box<Instance>`; the FMU keeps no global mutable
//!   state, so instances may live side by side on different threads (one thread per instance
//!   at a time, as FMI requires).
//! * No panic crosses the C boundary: every export runs under `catch_unwind`; a caught
//!   panic is logged and returned as fmi2Error.
//! * Every fmi2Error is logged (category `logStatusError`) with its reason and moves the
//!   instance to the `error` state, from which fmi2Reset (or fmi2FreeInstance) recovers.
//! * The logger is variadic in C; it is always called with the format `"%s"` and one string
//!   argument, so a host may implement it with the fixed arity (env, instanceName, status,
//!   category, message, arg1) — see [`logger_from_fixed_arity`].
//! * Memory comes from Rust's allocator, not the host's callbacks
//!   (`canNotUseMemoryManagementFunctions="true"`); `stepFinished` is unused (no async step).

pub mod exports;
pub mod types;

use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub use exports::*;
pub use types::*;

use crate::model::{AnalysisOutcome, Model};
use crate::variables::{variable, Causality, Variability, Variable};

/// The host's logger and the categories switched on.
pub(crate) struct Log {
    pub(crate) callback: fmi2CallbackLogger,
    pub(crate) env: fmi2ComponentEnvironment,
    pub(crate) instance_name: CString,
    pub(crate) enabled: [bool; 3],
}

impl Log {
    pub(crate) fn emit(&self, category: Category, status: fmi2Status, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.enabled[category as usize] {
            return;
        }
        let text = CString::new(message.replace('\0', "\u{fffd}")).unwrap_or_default();
        // SAFETY: the host gave this logger for this environment; every pointer is a valid
        // NUL-terminated string that outlives the call.
        unsafe {
            callback(
                self.env,
                self.instance_name.as_ptr(),
                status,
                category.c_name().as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        }
    }
}

/// The states of the FMI 2.0 co-simulation state machine that this FMU can reach (it never
/// returns fmi2Discard or fmi2Pending, so stepFailed, stepCanceled and stepInProgress do not
/// occur).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    Terminated = 8,
    Error = 16,
}

impl State {
    const ALL: [State; 5] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
    ];

    fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::Terminated => "terminated",
            State::Error => "error",
        }
    }
}

pub(crate) const ANY_STATE: u8 = 31;
pub(crate) const GET_STATES: u8 = State::InitializationMode as u8
    | State::StepComplete as u8
    | State::Terminated as u8
    | State::Error as u8;
pub(crate) const SET_STATES: u8 =
    State::Instantiated as u8 | State::InitializationMode as u8 | State::StepComplete as u8;
pub(crate) const STATUS_STATES: u8 = State::StepComplete as u8 | State::Terminated as u8;

/// One FMU instance (behind `fmi2Component`).
pub struct Instance {
    pub(crate) log: Log,
    pub(crate) state: State,
    pub(crate) model: Model,
    /// Communication time reached (s).
    pub(crate) time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_step_status: fmi2Status,
}

impl Instance {
    fn check_state(&self, allowed: u8) -> Result<(), String> {
        if self.state as u8 & allowed != 0 {
            return Ok(());
        }
        let names: Vec<&str> = State::ALL
            .iter()
            .filter(|s| **s as u8 & allowed != 0)
            .map(|s| s.name())
            .collect();
        Err(format!(
            "may not be called in state {} (allowed in: {})",
            self.state.name(),
            names.join(", ")
        ))
    }

    pub(crate) fn event(&self, message: &str) {
        self.log.emit(Category::Events, fmi2Status::Ok, message);
    }

    pub(crate) fn fail(&mut self, function: &str, reason: &str) -> fmi2Status {
        self.log.emit(
            Category::StatusError,
            fmi2Status::Error,
            &format!("{function}: {reason}"),
        );
        self.state = State::Error;
        fmi2Status::Error
    }

    /// Logs the solver's doubts; the status of a call that ran an analysis.
    fn outcome_status(&self, function: &str, outcome: &AnalysisOutcome) -> fmi2Status {
        for w in &outcome.warnings {
            self.log.emit(
                Category::StatusWarning,
                fmi2Status::Warning,
                &format!("{function}: {w}"),
            );
        }
        if outcome.warnings.is_empty() {
            fmi2Status::Ok
        } else {
            fmi2Status::Warning
        }
    }

    /// Runs the analysis if needed (fmi2ExitInitializationMode, fmi2DoStep, or an output read
    /// during initialisation).
    pub(crate) fn analyse(&mut self, function: &str) -> Result<fmi2Status, String> {
        let Instance { log, model, .. } = self;
        let outcome =
            model.update_outputs(&mut |m| log.emit(Category::Events, fmi2Status::Ok, m))?;
        Ok(self.outcome_status(function, &outcome))
    }

    /// During initialisation an output is computed when read (FMI 2.0 §4.2.4).
    pub(crate) fn refresh_for_get(
        &mut self,
        function: &str,
        vrs: &[u32],
    ) -> Result<fmi2Status, String> {
        let wants_output = vrs
            .iter()
            .any(|vr| variable(*vr).is_some_and(|v| v.causality == Causality::Output));
        if self.state == State::InitializationMode && wants_output {
            self.analyse(function)
        } else {
            Ok(fmi2Status::Ok)
        }
    }

    /// Whether variable `vr` may be set now (FMI 2.0 §4.2.4 and the causality/variability table).
    pub(crate) fn settable(&self, vr: u32) -> Result<&'static Variable, String> {
        let v = variable(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        let before_exit = matches!(self.state, State::Instantiated | State::InitializationMode);
        match (v.causality, v.variability) {
            (Causality::Output, _) => Err(format!("{} is an output and cannot be set", v.name)),
            (Causality::Parameter, Variability::Fixed) if !before_exit => Err(format!(
                "{} is a fixed parameter: set it before fmi2ExitInitializationMode",
                v.name
            )),
            _ => Ok(v),
        }
    }
}

/// The slice of `n` elements at `ptr`; `n = 0` accepts any pointer.
///
/// # Safety
/// For `n > 0`, `ptr` must be NULL or point to `n` valid elements.
pub(crate) unsafe fn input_slice<'a, T>(ptr: *const T, n: usize) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(format!("NULL array for {n} elements"));
    }
    // SAFETY: the caller promises `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The mutable slice of `n` elements at `ptr`.
///
/// # Safety
/// As [`input_slice`], and the elements must not be aliased.
pub(crate) unsafe fn output_slice<'a, T>(ptr: *mut T, n: usize) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(format!("NULL array for {n} elements"));
    }
    // SAFETY: the caller promises `n` valid, unaliased elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The message of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `body` on the instance behind `c` when its state is in `allowed`, under
/// `catch_unwind`; errors and panics are logged and put the instance in the error state.
///
/// # Safety
/// `c` must be NULL or an instance returned by [`fmi2Instantiate`] and not yet freed.
pub(crate) unsafe fn guarded(
    c: fmi2Component,
    function: &str,
    allowed: u8,
    body: impl FnOnce(&mut Instance) -> Result<fmi2Status, String>,
) -> fmi2Status {
    // SAFETY: by the caller's promise.
    let Some(instance) = (unsafe { (c as *mut Instance).as_mut() }) else {
        return fmi2Status::Error;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        instance.check_state(allowed)?;
        body(instance)
    }));
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(reason)) => instance.fail(function, &reason),
        Err(payload) => {
            let reason = format!(
                "internal error (panic): {}",
                panic_message(payload.as_ref())
            );
            instance.fail(function, &reason)
        }
    }
}

/// The function is an optional FMI 2.0 capability this FMU declares `false`.
pub(crate) fn unsupported(capability: &str) -> Result<fmi2Status, String> {
    Err(format!(
        "not supported (modelDescription: {capability}=\"false\")"
    ))
}

/// The resources directory of a `fmuResourceLocation` URI: `file:///path`, `file:/path`
/// and `file://localhost/path`, percent-encoded; other forms are errors.
pub fn resource_dir_from_uri(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost/")
        .map(|r| format!("/{r}"))
        .or_else(|| uri.strip_prefix("file:///").map(|r| format!("/{r}")))
        .or_else(|| {
            uri.strip_prefix("file:/")
                .filter(|r| !r.starts_with('/'))
                .map(|r| format!("/{r}"))
        })
        .ok_or_else(|| format!("unsupported resource location {uri:?} (expected a file: URI)"))?;
    let bytes = rest.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape in resource location {uri:?}"))?;
            decoded.push(hex);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    let path = String::from_utf8(decoded)
        .map_err(|_| format!("resource location {uri:?} is not UTF-8 once decoded"))?;
    Ok(PathBuf::from(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        let p = |u: &str| resource_dir_from_uri(u).map(|p| p.display().to_string());
        assert_eq!(
            p("file:///tmp/fmu/resources").unwrap(),
            "/tmp/fmu/resources"
        );
        assert_eq!(
            p("file:/tmp/fmu/resources/").unwrap(),
            "/tmp/fmu/resources/"
        );
        assert_eq!(p("file://localhost/tmp/a%20b").unwrap(), "/tmp/a b");
        assert_eq!(p("file:///tmp/%C3%A9").unwrap(), "/tmp/é");
        assert!(p("http://example.com/x").is_err());
        assert!(p("file:///tmp/%zz").is_err());
        assert!(p("/tmp/plain").is_err());
    }
}
