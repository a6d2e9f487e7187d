//! What the what-if studies share (through `#[path]`): the small model of their `--quick`
//! runs and their output directory.

use std::path::PathBuf;

use corrugation::stability::StabilityConfig;

/// The small model of the tests and `--quick` runs (2.4 m of track, 16-segment wheelset, band
/// to 1 kHz).
pub fn quick_config() -> StabilityConfig {
    let mut c = StabilityConfig::default();
    c.track.track_length_m = 2.4;
    c.rail_mesh.fine_length_m = 0.05;
    c.rail_mesh.coarse_length_m = 0.15;
    c.wheelset.n_theta = 16;
    c.wheelset.element_size_m = 0.04;
    c.wheelset.axle_element_length_m = 0.1;
    c.solver.f_max_hz = 1000.0;
    c.solver.f_extract_hz = 1500.0;
    c
}

/// The directory after `--out`, or `target/examples-out/<name>`.
pub fn out_dir(args: &[String], name: &str) -> PathBuf {
    args.iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/examples-out").join(name))
}
