//! The FMI 2.0 co-simulation machinery shared by the corrugation FMUs (`WheelsetTrackStability`
//! in fmu/, `VehicleCurving` in fmu/curving/), in the manner of the Modelica Reference-FMUs'
//! `fmi2Functions.c`: written once, generic over a [`Model`].
//!
//! * [`types`] — the C types of FMI 2.0, the fixed-arity logger adapter, log categories;
//! * [`table`] — the generic variable table row and the value storage;
//! * [`instance`] — logger, state machine, `catch_unwind` guard around every call;
//! * [`imp`] — the bodies of the 34 FMI functions;
//! * [`state`] — FMU state: get/set/free and the serialised byte format;
//! * [`describe`] — modelDescription.xml, documentation/index.html (and their C exports for
//!   the packager), the docs table and the GUID, all from the model's variable table;
//! * [`export_fmi2!`] — expands the `#[no_mangle]` C exports for one model type in the
//!   cdylib crate that invokes it (each FMU is its own cdylib, so each has its own symbols).
//!
//! Rules that hold for every FMU built on this crate:
//! * Instances: every `fmi2Component` is a `Box<Instance<M>>`; no global mutable state, so
//!   instances may live side by side on different threads (one thread per instance at a
//!   time, as FMI requires).
//! * No panic crosses the C boundary: every export runs under `catch_unwind`; a caught
//!   panic is logged and returned as fmi2Error.
//! * Every fmi2Error is logged (category `logStatusError`) with its reason and moves the
//!   instance to the `error` state, from which fmi2Reset (or fmi2FreeInstance) recovers.
//! * The logger is variadic in C; it is always called with the format `"%s"` and one string
//!   argument (see [`types::logger_from_fixed_arity`]).
//! * Memory comes from Rust's allocator, not the host's callbacks
//!   (`canNotUseMemoryManagementFunctions="true"`); `stepFinished` is unused (no async step).

pub mod describe;
pub mod imp;
pub mod instance;
pub mod state;
pub mod table;
pub mod types;

use std::path::{Path, PathBuf};

pub use instance::{resource_dir_from_uri, Instance};
pub use table::{BaseType, Bounds, Causality, Start, Value, Values, Variability, Variable};
pub use types::*;

/// What one computation (fmi2ExitInitializationMode, fmi2DoStep, an output read during
/// initialisation) produced, for the FMI layer to log and return.
#[derive(Debug, Default)]
pub struct Outcome {
    /// Whether a computation ran (false: the inputs had not changed).
    pub solved: bool,
    /// Doubts about the result (each becomes a logged fmi2Warning).
    pub warnings: Vec<String>,
}

/// The text of the interface besides the variables: what [`describe`] writes.
#[derive(Debug, Clone, Copy)]
pub struct Interface {
    /// The model identifier (the binary's name inside the .fmu).
    pub model_identifier: &'static str,
    /// The GUID constant (a test keeps it equal to [`describe::guid_of_interface`]).
    pub guid: &'static str,
    /// The crate version written into the modelDescription.
    pub version: &'static str,
    /// The `description` attribute of `<fmiModelDescription>`.
    pub description: &'static str,
    /// The first paragraph of documentation/index.html (HTML).
    pub html_intro: &'static str,
    /// The rules of use (one HTML list item each, escaped).
    pub rules: &'static [&'static str],
    /// Units with their SI base-unit exponents.
    pub units: &'static [(&'static str, &'static str)],
    /// A line under the Markdown table of docs/fmu.md ("" for none).
    pub markdown_footnote: &'static str,
}

/// One FMU's model: its variable table, its values, and what fmi2ExitInitializationMode and
/// fmi2DoStep compute. Everything FMI-specific (state machine, C types, logging, state
/// serialisation) is this crate's.
pub trait Model: Sized + Send + 'static {
    /// What a row of the table is connected to in the model.
    type Binding: 'static + Sync;
    /// What an FMU state keeps besides the variable values and the FMI state (configuration
    /// fixed at initialisation, caches to share); cloned by fmi2GetFMUstate.
    type Saved: Clone + Send + 'static;

    /// The interface texts.
    const INTERFACE: Interface;

    /// The variable table (built once per process, immutable).
    fn variables() -> &'static [Variable<Self::Binding>];
    /// Whether output row `output` depends on input row `input` (ModelStructure).
    fn depends_on(output: &Variable<Self::Binding>, input: &Variable<Self::Binding>) -> bool;

    /// A model with the start values; `resource_dir` is the FMU's unpacked resources.
    fn new(resource_dir: Option<PathBuf>) -> Self;
    /// The resources directory given at instantiation.
    fn resource_dir(&self) -> Option<&Path>;
    /// The values.
    fn values(&self) -> &Values;
    /// The values, to set.
    fn values_mut(&mut self) -> &mut Values;
    /// Checks beyond the row's bounds before an Integer is set (codes of an enumeration).
    fn check_integer(&self, _v: &Variable<Self::Binding>, _value: i32) -> Result<(), String> {
        Ok(())
    }
    /// Back to the start values, as after fmi2Instantiate (caches that depend only on what
    /// they were built from may be kept).
    fn reset(&mut self);
    /// Fixes the parameters (fmi2ExitInitializationMode, before the first computation).
    fn freeze_parameters(&mut self, events: &mut dyn FnMut(&str)) -> Result<(), String>;
    /// Computes the outputs from the current inputs and parameters; on error the outputs keep
    /// their previous values.
    fn update_outputs(&mut self, events: &mut dyn FnMut(&str)) -> Result<Outcome, String>;

    /// What an FMU state keeps of the model (besides the values).
    fn save(&self) -> Self::Saved;
    /// Restores a saved model part (after the values were restored); a part decoded from
    /// bytes rebuilds what it needs here (`events` hears how).
    fn restore(&mut self, saved: &Self::Saved, events: &mut dyn FnMut(&str)) -> Result<(), String>;
    /// The saved part as bytes (caches are not written: a restored instance rebuilds them).
    fn encode_saved(saved: &Self::Saved) -> Result<Vec<u8>, String>;
    /// The saved part from [`Model::encode_saved`]'s bytes.
    fn decode_saved(bytes: &[u8]) -> Result<Self::Saved, String>;
}

mod exports;
