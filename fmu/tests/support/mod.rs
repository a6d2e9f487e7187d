//! Shared by the FMU crate's integration tests: the small configuration (a few seconds per full
//! solve) and where cargo put the corrugation-fmu cdylib.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use corrugation::fmi::package::CDYLIB_FILE_NAME;

/// The small configuration of the FMU tests (2.4 m of track, a coarse wheelset).
pub const SMALL_CONFIG: &str = "\
[track]
track_length_m = 2.4
[rail_mesh]
fine_length_m = 0.05
coarse_length_m = 0.15
[wheelset]
n_theta = 16
element_size_m = 0.04
axle_element_length_m = 0.1
[solver]
f_max_hz = 1000.0
f_extract_hz = 1500.0
";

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
