//! Shared by the integration tests: the small model (2.4 m of track, a 16-segment wheelset,
//! the band to 1 kHz; a few seconds per solve).

#![allow(dead_code)]

use corrugation::stability::StabilityConfig;

/// The small model's configuration file.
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

/// The small model's configuration; `solver_lines` are appended to its `[solver]` table.
pub fn small_config(solver_lines: &str) -> StabilityConfig {
    StabilityConfig::from_toml_str(&format!("{SMALL_CONFIG}{solver_lines}"))
        .expect("valid configuration")
}
