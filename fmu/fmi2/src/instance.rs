//! One FMU instance: the host's logger, the FMI 2.0 co-simulation state machine, the model,
//! and the guard ([`guarded`]) every export runs its body under.

use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use crate::table::{Causality, Variability, Variable};
use crate::types::*;
use crate::{Model, Outcome};

/// The host's logger and the categories switched on.
pub struct Log {
    pub(crate) callback: fmi2CallbackLogger,
    pub(crate) env: fmi2ComponentEnvironment,
    pub(crate) instance_name: CString,
    pub(crate) enabled: [bool; 3],
}

impl Log {
    /// Sends `message` to the host when `category` is switched on.
    pub fn emit(&self, category: Category, status: fmi2Status, message: &str) {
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

/// The states of the FMI 2.0 co-simulation state machine that these FMUs can reach (they
/// never return fmi2Discard or fmi2Pending, so stepFailed, stepCanceled and stepInProgress do
/// not occur).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 2,
    /// After initialisation and after each successful step.
    StepComplete = 4,
    /// After fmi2Terminate.
    Terminated = 8,
    /// After an fmi2Error.
    Error = 16,
}

impl State {
    pub(crate) const ALL: [State; 5] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
    ];

    pub(crate) fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::Terminated => "terminated",
            State::Error => "error",
        }
    }

    /// The state of its code (the `as u8` value), for deserialisation.
    pub(crate) fn from_code(code: u8) -> Option<State> {
        State::ALL.into_iter().find(|s| *s as u8 == code)
    }
}

/// Every state.
pub const ANY_STATE: u8 = 31;
/// Where fmi2Get* is allowed.
pub const GET_STATES: u8 = State::InitializationMode as u8
    | State::StepComplete as u8
    | State::Terminated as u8
    | State::Error as u8;
/// Where fmi2Set* is allowed.
pub const SET_STATES: u8 =
    State::Instantiated as u8 | State::InitializationMode as u8 | State::StepComplete as u8;
/// Where fmi2Get*Status is allowed.
pub const STATUS_STATES: u8 = State::StepComplete as u8 | State::Terminated as u8;

/// One FMU instance (behind `fmi2Component`).
pub struct Instance<M: Model> {
    pub(crate) log: Log,
    pub(crate) state: State,
    pub(crate) model: M,
    /// Communication time reached (s).
    pub(crate) time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_step_status: fmi2Status,
}

impl<M: Model> Instance<M> {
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

    /// Logs the model's doubts; the status of a call that computed.
    fn outcome_status(&self, function: &str, outcome: &Outcome) -> fmi2Status {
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

    /// Fixes the parameters (fmi2ExitInitializationMode).
    pub(crate) fn freeze(&mut self) -> Result<(), String> {
        let Instance { log, model, .. } = self;
        model.freeze_parameters(&mut |m| log.emit(Category::Events, fmi2Status::Ok, m))
    }

    /// Computes the outputs if needed (fmi2ExitInitializationMode, fmi2DoStep, or an output
    /// read during initialisation).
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
        let table = M::variables();
        let wants_output = vrs.iter().any(|vr| {
            table
                .get(*vr as usize)
                .is_some_and(|v| v.causality == Causality::Output)
        });
        if self.state == State::InitializationMode && wants_output {
            self.analyse(function)
        } else {
            Ok(fmi2Status::Ok)
        }
    }

    /// Whether variable `vr` may be set now (FMI 2.0 §4.2.4 and the causality/variability
    /// table).
    pub(crate) fn settable(&self, vr: u32) -> Result<&'static Variable<M::Binding>, String> {
        let v = M::variables()
            .get(vr as usize)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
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
pub unsafe fn input_slice<'a, T>(ptr: *const T, n: usize) -> Result<&'a [T], String> {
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
pub unsafe fn output_slice<'a, T>(ptr: *mut T, n: usize) -> Result<&'a mut [T], String> {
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
/// `c` must be NULL or an instance of `M` returned by fmi2Instantiate and not yet freed.
pub unsafe fn guarded<M: Model>(
    c: fmi2Component,
    function: &str,
    allowed: u8,
    body: impl FnOnce(&mut Instance<M>) -> Result<fmi2Status, String>,
) -> fmi2Status {
    // SAFETY: by the caller's promise.
    let Some(instance) = (unsafe { (c as *mut Instance<M>).as_mut() }) else {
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

/// The function is an optional FMI 2.0 capability these FMUs declare `false`.
pub fn unsupported(capability: &str) -> Result<fmi2Status, String> {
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
