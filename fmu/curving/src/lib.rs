//! FMI 2.0 co-simulation export of the vehicle's quasi-static curving (docs/contracts.md §6):
//! model identifier `VehicleCurving`, built as `libcorrugation_fmu_curving.so` and packed by
//! `corrugation fmu` into `target/fmu/VehicleCurving.fmu`.
//!
//! The FMI machinery (C types, logger, state machine, the 34 functions, FMU state,
//! modelDescription and GUID generation) is the shared crate `corrugation_fmi2` (fmu/fmi2),
//! the one WheelsetTrackStability uses; this crate adds the variable table ([`variables`])
//! and the model ([`model`]), and expands the C exports in [`fmi2`]. Linked with
//! `-z nodelete` like the stability FMU (fmu/build.rs). docs/fmu.md has the user-facing
//! description.

pub mod model;
pub mod variables;

/// The C interface: `corrugation_fmi2`'s exports for [`model::Model`].
pub mod fmi2 {
    pub use corrugation_fmi2::resource_dir_from_uri;
    pub use corrugation_fmi2::types::*;

    corrugation_fmi2::export_fmi2!(crate::model::Model);
}

use corrugation_fmi2::describe;

/// The FMI model identifier (also the name of the binary inside the .fmu).
pub const MODEL_IDENTIFIER: &str = "VehicleCurving";

/// The FMU's GUID: the hash of its interface (`corrugation_fmi2::describe` has the rule; a
/// test keeps this constant equal to [`guid_of_interface`]).
pub const GUID: &str = "{507fabe6-26f3-86d3-9e96-199bca5011a9}";

/// The GUID the current interface must have.
pub fn guid_of_interface() -> String {
    describe::guid_of_interface::<model::Model>()
}

/// The `modelDescription.xml` of the FMU.
pub fn model_description_xml() -> String {
    describe::model_description_xml::<model::Model>()
}

/// The `documentation/index.html` of the FMU.
pub fn documentation_html() -> String {
    describe::documentation_html::<model::Model>()
}

/// The variable table of docs/fmu.md's VehicleCurving section (between its
/// `curving-variables:begin` and `curving-variables:end` markers; a test keeps them equal).
pub fn variables_markdown() -> String {
    describe::variables_markdown::<model::Model>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_constant_is_the_hash_of_the_interface() {
        assert_eq!(
            GUID,
            guid_of_interface(),
            "the interface changed: set crate::GUID to the new value"
        );
    }
}
