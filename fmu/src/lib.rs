//! FMI 2.0 co-simulation export of the corrugation stability solver (docs/contracts.md §6): model
//! identifier `WheelsetTrackStability`, built as `libcorrugation_fmu.so` and packed by
//! `corrugation fmu` into `target/fmu/WheelsetTrackStability.fmu`.
//!
//! Layout, after the Modelica Reference-FMUs:
//! * [`fmi2`] — the C interface: the shared FMI machinery of `corrugation_fmi2` (fmu/fmi2:
//!   C types, logger, state machine, the 34 functions, FMU state) expanded for [`model::Model`];
//! * [`variables`] — the variable table, written once;
//! * [`model`] — values, the configuration rule, the cached analysis behind DoStep;
//! * [`description`] — modelDescription.xml, documentation/index.html, docs table, GUID,
//!   and the two extra exports the packager calls.
//!
//! The cdylib is linked with `-z nodelete` (build.rs): the solver runs on rayon's global
//! thread pool, whose worker threads outlive fmi2FreeInstance and would execute unmapped
//! code if a host's `dlclose` really unloaded the library; with `nodelete` the code stays
//! mapped and a later `dlopen` re-uses it (the FMU has no global mutable state to reset).
//! docs/fmu.md has the user-facing description.

pub mod description;
pub mod fmi2;
pub mod model;
pub mod variables;

pub use description::{
    documentation_html, guid_of_interface, model_description_xml, variables_markdown,
};

/// The FMI model identifier (also the name of the binary inside the .fmu).
pub const MODEL_IDENTIFIER: &str = "WheelsetTrackStability";

/// The FMU's GUID: the hash of its interface ([`description`] has the rule; a test keeps
/// this constant equal to [`guid_of_interface`]).
pub const GUID: &str = "{e2bdd523-c429-8e3f-a960-358d57d04a00}";
