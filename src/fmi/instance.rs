//! A safe co-simulation instance (FMI 2.0 standard §2.1 common functions, §4.2 co-simulation
//! functions, state machine §4.2.4).
//!
//! [`Instance`] is created by [`super::Fmu::instantiate`] and keeps the FMU's library loaded
//! (it holds an `Arc` of it). Every call returns `Ok` only for `fmi2OK`; any other status is an
//! [`FmiError::Status`] carrying the lines the FMU logged during that call (`fmi2Warning`
//! too, unless [`InstantiateOptions::accept_warnings`] is set). After
//! `fmi2Error` the instance only allows `reset` (and is freed on drop without `fmi2Terminate`);
//! after `fmi2Fatal` no further call reaches the FMU, not even `fmi2FreeInstance` (§2.1.3).
//! Dropping the instance calls `fmi2Terminate` if it is initialised and not yet terminated,
//! then `fmi2FreeInstance`.//!
//! The callbacks and the log buffer are in [`super::callbacks`].

use std::ffi::{c_int, c_void, CString};
use std::ptr::NonNull;
use std::sync::Arc;

use super::callbacks::{self, LogSink};
use super::error::{FmiError, LogRecord, Result, Status};
use super::library::{c_text, CallbackFunctions, Fmi2String};
use super::model_description::{ModelDescription, ScalarVariable, Value, VariableType};
use super::Shared;

/// Options of `fmi2Instantiate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct InstantiateOptions {
    /// `visible`: the FMU may show a user interface.
    pub visible: bool,
    /// `loggingOn`: debug logging (errors are logged regardless, by convention).
    pub logging_on: bool,
    /// Treat `fmi2Warning` as success (the standard: "the computation can continue"); the
    /// warning's lines stay in the instance's log ([`Instance::log`]). Off by default: every
    /// status other than `fmi2OK` is an error.
    pub accept_warnings: bool,
}

/// A co-simulation instance of an FMU. See the module documentation.
pub struct Instance {
    component: NonNull<c_void>,
    sink: Arc<LogSink>,
    // Boxed: the FMU may keep the pointer to the struct (FMI 2.0 allows it) until it is freed.
    _callbacks: Box<CallbackFunctions>,
    _name: CString,
    accept_warnings: bool,
    initialized: bool,
    terminated: bool,
    errored: bool,
    fatal: bool,
    // Declared last: the library is released after the instance is freed.
    shared: Arc<Shared>,
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("model", &self.shared.description.model_name)
            .field("name", &self.sink.instance_name)
            .finish_non_exhaustive()
    }
}

impl Instance {
    /// `fmi2Instantiate` with `fmuType = fmi2CoSimulation` and the model's GUID.
    pub(super) fn new(
        shared: Arc<Shared>,
        name: &str,
        resource_uri: &str,
        options: InstantiateOptions,
    ) -> Result<Instance> {
        let description = &shared.description;
        let c_name = CString::new(name)
            .map_err(|_| FmiError::Variable(format!("instance name {name:?} contains NUL")))?;
        let guid = CString::new(description.guid.as_str())
            .map_err(|_| FmiError::ModelDescription("the guid contains NUL".into()))?;
        let resources = CString::new(resource_uri)
            .map_err(|_| FmiError::Variable("the resource URI contains NUL".into()))?;
        let sink = callbacks::register(name);
        let callbacks = callbacks::callbacks(&sink);
        let component = unsafe {
            (shared.library.functions().instantiate)(
                c_name.as_ptr(),
                1, // fmi2CoSimulation
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                c_int::from(options.visible),
                c_int::from(options.logging_on),
            )
        };
        match NonNull::new(component) {
            Some(component) => Ok(Instance {
                component,
                sink,
                _callbacks: callbacks,
                _name: c_name,
                accept_warnings: options.accept_warnings,
                initialized: false,
                terminated: false,
                errored: false,
                fatal: false,
                shared,
            }),
            None => {
                callbacks::unregister(&sink);
                let log = std::mem::take(&mut *sink.lock());
                Err(FmiError::Instantiate {
                    model: description.model_name.clone(),
                    log,
                })
            }
        }
    }

    /// The model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.shared.description
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.sink.instance_name
    }

    /// Everything the FMU logged so far (kept).
    pub fn log(&self) -> Vec<LogRecord> {
        self.sink.lock().clone()
    }

    /// Everything the FMU logged so far, removing it from the buffer.
    pub fn take_log(&mut self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.sink.lock())
    }

    fn component(&self) -> Result<*mut c_void> {
        if self.fatal {
            Err(FmiError::Fatal)
        } else {
            Ok(self.component.as_ptr())
        }
    }

    /// Runs one FMI call and maps its status, with the lines logged meanwhile.
    pub(super) fn call(
        &mut self,
        function: &'static str,
        f: impl FnOnce(&super::library::Functions, *mut c_void) -> c_int,
    ) -> Result<()> {
        let component = self.component()?;
        let mark = self.sink.lock().len();
        let status = Status::from_raw(f(self.shared.library.functions(), component));
        match status {
            Status::Ok => Ok(()),
            Status::Warning if self.accept_warnings => Ok(()),
            status => {
                match status {
                    Status::Fatal => self.fatal = true,
                    Status::Error | Status::Unknown(_) => self.errored = true,
                    _ => {}
                }
                let log = self.sink.lock().get(mark..).unwrap_or_default().to_vec();
                Err(FmiError::Status {
                    function,
                    status,
                    log,
                })
            }
        }
    }

    /// `fmi2SetDebugLogging`: debug logging on or off, for the given categories (all if
    /// empty).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()> {
        let owned = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|_| FmiError::Variable("a log category contains NUL".into()))?;
        let pointers: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        self.call("fmi2SetDebugLogging", |f, c| unsafe {
            (f.set_debug_logging)(c, c_int::from(on), pointers.len(), pointers.as_ptr())
        })
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<()> {
        self.call("fmi2SetupExperiment", |f, c| unsafe {
            (f.setup_experiment)(
                c,
                c_int::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                c_int::from(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        self.call("fmi2EnterInitializationMode", |f, c| unsafe {
            (f.enter_initialization_mode)(c)
        })
    }

    /// `fmi2ExitInitializationMode`: the outputs are valid afterwards.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        self.initialized = true;
        self.call("fmi2ExitInitializationMode", |f, c| unsafe {
            (f.exit_initialization_mode)(c)
        })
    }

    /// `fmi2DoStep(current, step, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, current_time: f64, step_size: f64) -> Result<()> {
        self.call("fmi2DoStep", |f, c| unsafe {
            (f.do_step)(c, current_time, step_size, 1)
        })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        self.terminated = true;
        self.call("fmi2Terminate", |f, c| unsafe { (f.terminate)(c) })
    }

    /// `fmi2Reset`: back to the state after instantiation (clears a previous error).
    pub fn reset(&mut self) -> Result<()> {
        self.call("fmi2Reset", |f, c| unsafe { (f.reset)(c) })?;
        self.initialized = false;
        self.terminated = false;
        self.errored = false;
        Ok(())
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let mut value = 0.0;
        self.call("fmi2GetRealStatus", |f, c| unsafe {
            (f.get_real_status)(c, 2, &mut value)
        })?;
        Ok(value)
    }

    /// The variable `name`, checked to be of one of the `types`.
    fn lookup(&self, name: &str, types: &[VariableType], accessor: &str) -> Result<u32> {
        let variable: &ScalarVariable = self.shared.description.require(name)?;
        if types.contains(&variable.variable_type) {
            Ok(variable.value_reference)
        } else {
            Err(FmiError::Variable(format!(
                "variable \"{name}\" of {} is {}, not {} (use the {} accessor)",
                self.shared.description.model_name,
                variable.variable_type.name(),
                accessor,
                variable.variable_type.name()
            )))
        }
    }

    /// `fmi2SetReal` by value references.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        same_length(vrs.len(), values.len())?;
        self.call("fmi2SetReal", |f, c| unsafe {
            (f.set_real)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetReal` by value references.
    pub fn get_reals(&mut self, vrs: &[u32]) -> Result<Vec<f64>> {
        let mut values = vec![0.0; vrs.len()];
        self.call("fmi2GetReal", |f, c| unsafe {
            (f.get_real)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        })?;
        Ok(values)
    }

    /// `fmi2SetInteger` by value references (also for Enumerations).
    pub fn set_integers(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        same_length(vrs.len(), values.len())?;
        self.call("fmi2SetInteger", |f, c| unsafe {
            (f.set_integer)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetInteger` by value references (also for Enumerations).
    pub fn get_integers(&mut self, vrs: &[u32]) -> Result<Vec<i32>> {
        let mut values = vec![0; vrs.len()];
        self.call("fmi2GetInteger", |f, c| unsafe {
            (f.get_integer)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        })?;
        Ok(values)
    }

    /// `fmi2SetBoolean` by value references.
    pub fn set_booleans(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        same_length(vrs.len(), values.len())?;
        let raw: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        self.call("fmi2SetBoolean", |f, c| unsafe {
            (f.set_boolean)(c, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    /// `fmi2GetBoolean` by value references.
    pub fn get_booleans(&mut self, vrs: &[u32]) -> Result<Vec<bool>> {
        let mut raw: Vec<c_int> = vec![0; vrs.len()];
        self.call("fmi2GetBoolean", |f, c| unsafe {
            (f.get_boolean)(c, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        })?;
        Ok(raw.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2SetString` by value references.
    pub fn set_strings(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        same_length(vrs.len(), values.len())?;
        let owned = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|_| FmiError::Variable("a String value contains NUL".into()))?;
        let pointers: Vec<Fmi2String> = owned.iter().map(|s| s.as_ptr()).collect();
        self.call("fmi2SetString", |f, c| unsafe {
            (f.set_string)(c, vrs.as_ptr(), vrs.len(), pointers.as_ptr())
        })
    }

    /// `fmi2GetString` by value references (copied at once: the FMU's pointers are valid
    /// only until its next call).
    pub fn get_strings(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let mut pointers: Vec<Fmi2String> = vec![std::ptr::null(); vrs.len()];
        self.call("fmi2GetString", |f, c| unsafe {
            (f.get_string)(c, vrs.as_ptr(), vrs.len(), pointers.as_mut_ptr())
        })?;
        Ok(pointers.into_iter().map(|p| unsafe { c_text(p) }).collect())
    }

    /// Sets the Real variable `name`.
    pub fn set_real(&mut self, name: &str, value: f64) -> Result<()> {
        let vr = self.lookup(name, &[VariableType::Real], "Real")?;
        self.set_reals(&[vr], &[value])
    }

    /// Gets the Real variable `name`.
    pub fn get_real(&mut self, name: &str) -> Result<f64> {
        let vr = self.lookup(name, &[VariableType::Real], "Real")?;
        Ok(self.get_reals(&[vr])?[0])
    }

    /// Sets the Integer or Enumeration variable `name`.
    pub fn set_integer(&mut self, name: &str, value: i32) -> Result<()> {
        let types = [VariableType::Integer, VariableType::Enumeration];
        let vr = self.lookup(name, &types, "Integer")?;
        self.set_integers(&[vr], &[value])
    }

    /// Gets the Integer or Enumeration variable `name`.
    pub fn get_integer(&mut self, name: &str) -> Result<i32> {
        let types = [VariableType::Integer, VariableType::Enumeration];
        let vr = self.lookup(name, &types, "Integer")?;
        Ok(self.get_integers(&[vr])?[0])
    }

    /// Sets the Boolean variable `name`.
    pub fn set_boolean(&mut self, name: &str, value: bool) -> Result<()> {
        let vr = self.lookup(name, &[VariableType::Boolean], "Boolean")?;
        self.set_booleans(&[vr], &[value])
    }

    /// Gets the Boolean variable `name`.
    pub fn get_boolean(&mut self, name: &str) -> Result<bool> {
        let vr = self.lookup(name, &[VariableType::Boolean], "Boolean")?;
        Ok(self.get_booleans(&[vr])?[0])
    }

    /// Sets the String variable `name`.
    pub fn set_string(&mut self, name: &str, value: &str) -> Result<()> {
        let vr = self.lookup(name, &[VariableType::String], "String")?;
        self.set_strings(&[vr], &[value])
    }

    /// Gets the String variable `name`.
    pub fn get_string(&mut self, name: &str) -> Result<String> {
        let vr = self.lookup(name, &[VariableType::String], "String")?;
        Ok(self.get_strings(&[vr])?.remove(0))
    }

    /// Sets `name` to a typed value (checked against the variable's type; an Integer value is
    /// accepted for an Enumeration and vice versa).
    pub fn set_value(&mut self, name: &str, value: &Value) -> Result<()> {
        match value {
            Value::Real(v) => self.set_real(name, *v),
            Value::Integer(v) | Value::Enumeration(v) => self.set_integer(name, *v),
            Value::Boolean(v) => self.set_boolean(name, *v),
            Value::String(v) => self.set_string(name, v),
        }
    }

    /// Gets `name` as a value of its declared type.
    pub fn get_value(&mut self, name: &str) -> Result<Value> {
        let variable = self.shared.description.require(name)?;
        let vr = variable.value_reference;
        Ok(match variable.variable_type {
            VariableType::Real => Value::Real(self.get_reals(&[vr])?[0]),
            VariableType::Integer => Value::Integer(self.get_integers(&[vr])?[0]),
            VariableType::Enumeration => Value::Enumeration(self.get_integers(&[vr])?[0]),
            VariableType::Boolean => Value::Boolean(self.get_booleans(&[vr])?[0]),
            VariableType::String => Value::String(self.get_strings(&[vr])?.remove(0)),
        })
    }
}

fn same_length(vrs: usize, values: usize) -> Result<()> {
    if vrs == values {
        Ok(())
    } else {
        Err(FmiError::Variable(format!(
            "{vrs} value references but {values} values"
        )))
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if !self.fatal {
            let functions = self.shared.library.functions();
            let component = self.component.as_ptr();
            unsafe {
                if self.initialized && !self.terminated && !self.errored {
                    let _ = (functions.terminate)(component);
                }
                (functions.free_instance)(component);
            }
        }
        // After fmi2Fatal the component is leaked: the standard allows no further call.
        callbacks::unregister(&self.sink);
        self.shared
            .live_instances
            .fetch_sub(1, std::sync::atomic::Ordering::SeqCst);
    }
}
