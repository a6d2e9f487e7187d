//! Everything generated from the variable table ([`crate::variables`]): the
//! `modelDescription.xml`, the `documentation/index.html`, the Markdown table of
//! docs/fmu.md, and the GUID.
//!
//! GUID rule: the FNV-1a 128-bit hash of the modelDescription rendered with an empty `guid`
//! attribute, written as an RFC 9562 version-8 (custom) UUID in braces. Anything in the
//! interface — a name, value reference, unit, start value, bound, description, capability
//! flag, the crate version — changes it. [`crate::GUID`] holds the value as a constant; a
//! test checks that it equals [`guid_of_interface`].
//!
//! The generators are the shared crate's (`corrugation_fmi2::describe`), fed with this FMU's
//! table and [`corrugation_fmi2::Interface`] (in [`crate::model`]). The packager (src/fmi,
//! loading the cdylib with libloading) gets both texts from the exported C functions
//! [`corrugation_fmu_model_description`] and [`corrugation_fmu_documentation_html`].

use corrugation_fmi2::describe;

pub use crate::fmi2::{corrugation_fmu_documentation_html, corrugation_fmu_model_description};
use crate::model::Model;
pub use crate::model::UNITS;

/// The GUID the current interface must have (see the module doc).
pub fn guid_of_interface() -> String {
    describe::guid_of_interface::<Model>()
}

/// The `modelDescription.xml` of the FMU.
pub fn model_description_xml() -> String {
    describe::model_description_xml::<Model>()
}

/// The `documentation/index.html` of the FMU: every variable with its causality, unit,
/// start value and description, and the rules of use.
pub fn documentation_html() -> String {
    describe::documentation_html::<Model>()
}

/// The variable table of docs/fmu.md (between its `variables:begin` and `variables:end`
/// markers; a test keeps the two equal).
pub fn variables_markdown() -> String {
    describe::variables_markdown::<Model>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::variables;
    use crate::GUID;
    use corrugation_fmi2::describe::{escape, format_real};

    #[test]
    fn guid_constant_is_the_hash_of_the_interface() {
        assert_eq!(
            GUID,
            guid_of_interface(),
            "the interface changed: set crate::GUID to the new value"
        );
    }

    #[test]
    fn every_unit_used_is_defined() {
        for v in variables() {
            if let Some(unit) = v.unit {
                assert!(UNITS.iter().any(|(u, _)| *u == unit), "{}: {unit}", v.name);
            }
        }
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.4, 7.8e7, 2.947e7, 70.0 / 3.6, 1e-6, 0.0, 37.02] {
            assert_eq!(format_real(x).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn html_lists_every_variable() {
        let html = documentation_html();
        for v in variables() {
            assert!(
                html.contains(&format!("<code>{}</code>", escape(&v.name))),
                "{}",
                v.name
            );
        }
    }

    #[test]
    fn speed_is_a_dependency_of_the_wavelength_only() {
        let xml = model_description_xml();
        let speed = crate::variables::variable_by_name("speed").unwrap().vr + 1;
        let lines: Vec<&str> = xml
            .lines()
            .filter(|l| l.contains("dependencies="))
            .collect();
        let with_speed: Vec<&&str> = lines
            .iter()
            .filter(|l| {
                l.split('"')
                    .nth(3)
                    .unwrap()
                    .split(' ')
                    .any(|d| d == speed.to_string())
            })
            .collect();
        let wavelength = crate::variables::variable_by_name("wavelengthAtMin")
            .unwrap()
            .vr
            + 1;
        assert_eq!(with_speed.len(), 1);
        assert!(with_speed[0].contains(&format!("index=\"{wavelength}\"")));
    }
}
