//! The bodies of the 34 FMI 2.0 co-simulation functions, generic over the [`Model`], each a
//! thin shell over [`guarded`] (state check, `catch_unwind`, error logging). The cdylib of an
//! FMU exports them under their C names with [`crate::export_fmi2!`]; the FMU state functions
//! are in [`crate::state`].

#![allow(non_snake_case)]

use std::ffi::{c_char, CStr};
use std::panic::catch_unwind;

use crate::instance::{
    guarded, input_slice, output_slice, resource_dir_from_uri, unsupported, Instance, Log, State,
    ANY_STATE, GET_STATES, SET_STATES, STATUS_STATES,
};
use crate::table::Values;
use crate::types::*;
use crate::Model;

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`: switches the listed categories (all when `nCategories` is 0).
///
/// # Safety
/// `c` is a live instance; `categories` holds `nCategories` C strings.
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetDebugLogging", ANY_STATE, |inst| {
            let on = loggingOn != 0;
            let names = input_slice(categories, nCategories)?;
            if names.is_empty() {
                inst.log.enabled = [on; 3];
            }
            for &name in names {
                if name.is_null() {
                    return Err("NULL category name".into());
                }
                let name = CStr::from_ptr(name).to_string_lossy();
                let category = Category::ALL
                    .into_iter()
                    .find(|k| k.c_name().to_str() == Ok(name.as_ref()))
                    .ok_or_else(|| {
                        let declared: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                        format!(
                            "unknown log category {name:?} (declared: {})",
                            declared.join(", ")
                        )
                    })?;
                inst.log.enabled[category as usize] = on;
            }
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2Instantiate`: a co-simulation instance, or NULL (logged) on a wrong type or GUID.
///
/// # Safety
/// The strings are NULL or NUL-terminated; `functions` is NULL or valid for the call, its
/// logger and environment for the instance's lifetime.
pub unsafe fn fmi2Instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let created = catch_unwind(|| {
        // SAFETY: by the caller's promise.
        let functions = unsafe { functions.as_ref() }?;
        let text = |p: fmi2String| (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) });
        let name = text(instanceName).map(CStr::to_owned).unwrap_or_default();
        let log = Log {
            callback: functions.logger,
            env: functions.componentEnvironment,
            instance_name: name.clone(),
            enabled: [loggingOn != 0, true, true],
        };
        let refuse = |reason: String| {
            log.emit(
                Category::StatusError,
                fmi2Status::Error,
                &format!("fmi2Instantiate: {reason}"),
            );
            None
        };
        if name.is_empty() {
            return refuse("missing instance name".into());
        }
        if fmuType != FMI2_CO_SIMULATION {
            return refuse(format!(
                "fmuType {fmuType}: this FMU supports co-simulation (1) only"
            ));
        }
        let guid = text(fmuGUID).map(|g| g.to_string_lossy().into_owned());
        let own = M::INTERFACE.guid;
        if guid.as_deref() != Some(own) {
            return refuse(format!(
                "GUID mismatch: the FMU has {own}, the caller gave {}",
                guid.as_deref().unwrap_or("NULL")
            ));
        }
        let resource_dir = match text(fmuResourceLocation).map(|u| u.to_string_lossy()) {
            None => None,
            Some(uri) => match resource_dir_from_uri(&uri) {
                Ok(dir) => Some(dir),
                Err(e) => {
                    let message = format!("fmi2Instantiate: {e}; resources ignored");
                    log.emit(Category::StatusWarning, fmi2Status::Warning, &message);
                    None
                }
            },
        };
        let instance = Instance::<M> {
            log,
            state: State::Instantiated,
            model: M::new(resource_dir),
            time: 0.0,
            stop_time: None,
            last_step_status: fmi2Status::Ok,
        };
        let where_ = instance
            .model
            .resource_dir()
            .map(|d| d.display().to_string());
        instance.event(&format!(
            "instantiated (resources: {})",
            where_.as_deref().unwrap_or("none")
        ));
        Some(Box::into_raw(Box::new(instance)) as fmi2Component)
    });
    created.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: releases the instance (any state).
///
/// # Safety
/// `c` is NULL or a live instance; it is dangling afterwards.
pub unsafe fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: `c` came from `Box::into_raw` in fmi2Instantiate.
        let instance = unsafe { Box::from_raw(c as *mut Instance<M>) };
        instance.event("freed");
        drop(instance);
    });
}

/// `fmi2SetupExperiment`: start and stop time (the tolerance is not used: the analysis is
/// direct).
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded::<M>(
            c,
            "fmi2SetupExperiment",
            State::Instantiated as u8,
            |inst| {
                let stop_ok =
                    stopTimeDefined == 0 || (stopTime.is_finite() && stopTime >= startTime);
                if !startTime.is_finite() || !stop_ok {
                    return Err(format!(
                        "bad experiment: start {startTime} s, stop {stopTime} s"
                    ));
                }
                if toleranceDefined != 0 {
                    inst.event(&format!(
                        "tolerance {tolerance} ignored (direct eigen-analysis)"
                    ));
                }
                inst.time = startTime;
                inst.stop_time = (stopTimeDefined != 0).then_some(stopTime);
                Ok(fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded::<M>(
            c,
            "fmi2EnterInitializationMode",
            State::Instantiated as u8,
            |inst| {
                inst.state = State::InitializationMode;
                inst.event("entered initialization mode");
                Ok(fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2ExitInitializationMode`: fixes the configuration and analyses the inputs, so the
/// outputs are valid from here on.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = "fmi2ExitInitializationMode";
    unsafe {
        guarded::<M>(c, f, State::InitializationMode as u8, |inst| {
            inst.freeze()?;
            let status = inst.analyse(f)?;
            inst.state = State::StepComplete;
            inst.event("initialized: outputs valid");
            Ok(status)
        })
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2Terminate", State::StepComplete as u8, |inst| {
            inst.state = State::Terminated;
            inst.event("terminated");
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2Reset`: back to `instantiated` with the start values (any state, also `error`); the
/// prepared analysis is kept, it depends only on what it was built from.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2Reset", ANY_STATE, |inst| {
            inst.model.reset();
            inst.state = State::Instantiated;
            inst.time = 0.0;
            inst.stop_time = None;
            inst.last_step_status = fmi2Status::Ok;
            inst.event("reset to the start values");
            Ok(fmi2Status::Ok)
        })
    }
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $c_type:ty, |$inst:ident, $vr:ident, $out:ident| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is a live instance; `vr` and `value` hold `nvr` elements.
                pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $c_type,
        ) -> fmi2Status {
            let f = stringify!($name);
            unsafe {
                guarded::<M>(c, f, GET_STATES, |$inst| {
                    let vrs = input_slice(vr, nvr)?;
                    let out = output_slice(value, nvr)?;
                    let status = $inst.refresh_for_get(f, vrs)?;
                    for (&$vr, $out) in vrs.iter().zip(out) {
                        $body;
                    }
                    Ok(status)
                })
            }
        }
    };
}

getter!(
    /// `fmi2GetReal`.
    fmi2GetReal, fmi2Real, |inst, r, o| *o = inst.model.values().get_real(M::variables(), r)?
);
getter!(
    /// `fmi2GetInteger`.
    fmi2GetInteger, fmi2Integer, |inst, r, o| *o = inst.model.values().get_integer(M::variables(), r)?
);
getter!(
    /// `fmi2GetString`: pointers into per-instance buffers, valid until the variable is next
    /// set, the instance reset or freed.
    fmi2GetString, fmi2String, |inst, r, o| *o = inst.model.values().get_string(M::variables(), r)?.as_ptr()
);

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $c_type:ty, |$inst:ident, $vr:ident, $val:ident| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is a live instance; `vr` and `value` hold `nvr` elements.
                pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $c_type,
        ) -> fmi2Status {
            unsafe {
                guarded::<M>(c, stringify!($name), SET_STATES, |$inst| {
                    let vrs = input_slice(vr, nvr)?;
                    let values = input_slice(value, nvr)?;
                    for (&$vr, &$val) in vrs.iter().zip(values) {
                        $inst.settable($vr)?;
                        $body;
                    }
                    Ok(fmi2Status::Ok)
                })
            }
        }
    };
}

setter!(
    /// `fmi2SetReal`: NaN and out-of-range values are rejected here (logged fmi2Error).
    fmi2SetReal, fmi2Real, |inst, r, v| inst.model.values_mut().set_real(M::variables(), r, v)?
);
setter!(
    /// `fmi2SetInteger`.
    fmi2SetInteger, fmi2Integer, |inst, r, v| {
        let row = Values::row(M::variables(), r, crate::BaseType::Integer)?;
        row.bounds
            .check(v as f64)
            .map_err(|e| format!("{} = {e}", row.name))?;
        inst.model
            .check_integer(row, v)
            .map_err(|e| format!("{} = {e}", row.name))?;
        inst.model.values_mut().set_integer(M::variables(), r, v)?
    }
);
setter!(
    /// `fmi2SetString`: the string is copied.
    fmi2SetString, fmi2String, |inst, r, v| {
        if v.is_null() {
            return Err(format!("NULL string for value reference {r}"));
        }
        inst.model.values_mut().set_string(M::variables(), r, CStr::from_ptr(v))?
    }
);

/// `fmi2GetBoolean`: the FMU has no Boolean variables, so any value reference is unknown.
///
/// # Safety
/// `c` is a live instance; `vr` and `value` hold `nvr` elements.
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetBoolean", GET_STATES, |_| {
            output_slice(value, nvr)?;
            no_boolean(input_slice(vr, nvr)?)
        })
    }
}

/// `fmi2SetBoolean`: the FMU has no Boolean variables, so any value reference is unknown.
///
/// # Safety
/// `c` is a live instance; `vr` and `value` hold `nvr` elements.
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetBoolean", SET_STATES, |_| {
            input_slice(value, nvr)?;
            no_boolean(input_slice(vr, nvr)?)
        })
    }
}

/// fmi2OK for an empty request, else the error naming the first value reference.
fn no_boolean(vrs: &[fmi2ValueReference]) -> Result<fmi2Status, String> {
    match vrs.first() {
        None => Ok(fmi2Status::Ok),
        Some(r) => Err(format!(
            "unknown Boolean value reference {r} (the FMU has no Boolean variables)"
        )),
    }
}

macro_rules! unsupported_fn {
    ($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),*), $capability:literal) => {
        $(#[$doc])*
        /// Not supported: logs and returns fmi2Error.
        ///
        /// # Safety
        /// `c` is NULL or a live instance.
                pub unsafe fn $name<M: Model>(c: fmi2Component, $($arg: $ty),*) -> fmi2Status {
            $(let _ = $arg;)*
            unsafe { guarded::<M>(c, stringify!($name), ANY_STATE, |_| unsupported($capability)) }
        }
    };
}

unsupported_fn!(
    /// `fmi2GetDirectionalDerivative`.
    fmi2GetDirectionalDerivative(
        vUnknown_ref: *const fmi2ValueReference, nUnknown: usize,
        vKnown_ref: *const fmi2ValueReference, nKnown: usize,
        dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real),
    "providesDirectionalDerivative"
);
unsupported_fn!(
    /// `fmi2SetRealInputDerivatives`.
    fmi2SetRealInputDerivatives(
        vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real),
    "canInterpolateInputs"
);
unsupported_fn!(
    /// `fmi2GetRealOutputDerivatives`.
    fmi2GetRealOutputDerivatives(
        vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real),
    "maxOutputDerivativeOrder > 0"
);
unsupported_fn!(
    /// `fmi2CancelStep`: there is never an asynchronous step to cancel.
    fmi2CancelStep(), "canRunAsynchronuously"
);

/// `fmi2DoStep`: analyses the inputs at the end of the step (their current values); the
/// step size must be > 0 and the step must start where the previous one ended.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2DoStep<M: Model>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let f = "fmi2DoStep";
    unsafe {
        guarded::<M>(c, f, State::StepComplete as u8, |inst| {
            let (t, h) = (currentCommunicationPoint, communicationStepSize);
            if !(h > 0.0 && h.is_finite()) {
                return Err(format!("communicationStepSize must be > 0, got {h}"));
            }
            let tolerance = 1e-9 * inst.time.abs().max(1.0);
            if !t.is_finite() || (t - inst.time).abs() > tolerance {
                return Err(format!(
                    "currentCommunicationPoint {t} s is not the time reached, {} s",
                    inst.time
                ));
            }
            if let Some(stop) = inst.stop_time {
                if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                    return Err(format!(
                        "the step to {} s passes the stop time {stop} s",
                        t + h
                    ));
                }
            }
            let status = inst.analyse(f)?;
            inst.time = t + h;
            inst.last_step_status = status;
            Ok(status)
        })
    }
}

/// `fmi2GetStatus`: `fmi2DoStepStatus` gives the status of the last fmi2DoStep.
///
/// # Safety
/// `c` is a live instance; `value` is valid.
pub unsafe fn fmi2GetStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetStatus", STATUS_STATES, |inst| {
            let out = output_slice(value, 1)?;
            match s {
                STATUS_KIND_DO_STEP => out[0] = inst.last_step_status,
                _ => return Err(format!("status kind {s} has no fmi2Status value")),
            }
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// `c` is a live instance; `value` is valid.
pub unsafe fn fmi2GetRealStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetRealStatus", STATUS_STATES, |inst| {
            let out = output_slice(value, 1)?;
            match s {
                STATUS_KIND_LAST_SUCCESSFUL_TIME => out[0] = inst.time,
                _ => return Err(format!("status kind {s} has no Real value")),
            }
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2GetIntegerStatus`: FMI 2.0 defines no Integer status.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetIntegerStatus", STATUS_STATES, |_| {
            Err(format!(
                "status kind {s} has no Integer value (FMI 2.0 defines none)"
            ))
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never asks to stop).
///
/// # Safety
/// `c` is a live instance; `value` is valid.
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetBooleanStatus", STATUS_STATES, |_| {
            let out = output_slice(value, 1)?;
            match s {
                STATUS_KIND_TERMINATED => out[0] = 0,
                _ => return Err(format!("status kind {s} has no Boolean value")),
            }
            Ok(fmi2Status::Ok)
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` exists only for asynchronous steps.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetStringStatus", STATUS_STATES, |_| {
            Err(format!(
                "status kind {s}: no asynchronous step is pending (canRunAsynchronuously=\"false\")"
            ))
        })
    }
}
