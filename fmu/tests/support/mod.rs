//! Shared by the FMU crate's integration tests: the small configuration (a few seconds per full
//! solve) and where cargo put the corrugation-fmu cdylib.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use corrugation::fmi::package::CDYLIB_FILE_NAME;
use corrugation::stability::{OperatingPoint, WheelPoint};
use corrugation::wheelset::Side;

/// The small configuration (2.4 m of track, a coarse wheelset), shared with the main
/// crate's integration tests.
#[path = "../../../tests/common/mod.rs"]
mod common;
#[allow(unused_imports)]
pub use common::{generated_section::check_generated_section, SMALL_CONFIG};

pub mod capi;
pub mod host_state;
pub mod python;

/// The workspace root (the parent of fmu/).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu/ has a parent")
        .to_path_buf()
}

/// target/<profile>/deps, where this test executable is.
pub fn deps_dir() -> PathBuf {
    std::env::current_exe()
        .expect("current_exe")
        .parent()
        .expect("the test executable has a directory")
        .to_path_buf()
}

/// The corrugation-fmu cdylib cargo built with this test: in the test executable's directory
/// (target/<profile>/deps/, where `cargo test` leaves it) or its parent (target/<profile>/,
/// after a `cargo build`).
pub fn cdylib() -> PathBuf {
    let deps = deps_dir();
    let candidates = [
        deps.join(CDYLIB_FILE_NAME),
        deps.parent()
            .map(|p| p.join(CDYLIB_FILE_NAME))
            .unwrap_or_default(),
    ];
    candidates
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .unwrap_or_else(|| {
            panic!(
                "the corrugation-fmu cdylib is in none of {candidates:?}: cargo builds it for \
                 this crate's integration tests (crate-type cdylib)"
            )
        })
}

/// The cdylib named `file` that cargo built with this test (as [`cdylib`]: beside the test
/// executable or one directory up) — for the curving FMU's tests, `CURVING_CDYLIB_FILE_NAME`.
pub fn cdylib_named(file: &str) -> PathBuf {
    let deps = deps_dir();
    let candidates = [
        deps.join(file),
        deps.parent().map(|p| p.join(file)).unwrap_or_default(),
    ];
    candidates
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .unwrap_or_else(|| panic!("{file} is in none of {candidates:?}"))
}

/// The operating point the stability FMU analyses from its inputs, each read by its FMU
/// variable name through `value` (contactAngle, tractionAngle, the creep signs, saturation and
/// normalForce of each wheel, speed, mu), the contact positions left to the placement: the
/// test's own reading of the variable table, to compare the FMU with the library.
pub fn operating_point_of_inputs(value: impl Fn(&str) -> f64) -> OperatingPoint {
    let wheel = |side: Side, name: &str| {
        WheelPoint::from_degrees(
            side,
            value(&format!("contactAngle{name}")),
            value(&format!("tractionAngle{name}")),
            [
                value(&format!("lateralCreepSign{name}")),
                value(&format!("longitudinalCreepSign{name}")),
            ],
            value(&format!("saturation{name}")),
            Some(value(&format!("normalForce{name}"))),
            None,
        )
        .unwrap()
    };
    OperatingPoint {
        high: wheel(Side::High, "High"),
        low: wheel(Side::Low, "Low"),
        speed_mps: value("speed"),
        mu: value("mu"),
    }
}
