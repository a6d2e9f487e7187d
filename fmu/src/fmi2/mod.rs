//! The FMI 2.0 C interface of this FMU: the shared machinery of `corrugation_fmi2` (C types,
//! logger, state machine, the 34 functions, FMU state) expanded for [`crate::model::Model`]
//! by [`corrugation_fmi2::export_fmi2!`]. Nothing here knows the physics and nothing is
//! written twice: the curving FMU (fmu/curving) expands the same macro for its own model.

pub use corrugation_fmi2::resource_dir_from_uri;
pub use corrugation_fmi2::types::*;

corrugation_fmi2::export_fmi2!(crate::model::Model);
