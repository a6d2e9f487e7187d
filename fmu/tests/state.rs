//! FMU state of WheelsetTrackStability (issue 20 item 5), as the Modelica Reference-FMUs test
//! theirs: save at t1, step on, restore, step again — equal outputs; serialise, deserialise
//! into a fresh instance — equal outputs; bytes that are not a state of this FMU — fmi2Error
//! with the reason. Through the C API (the shared harness `support::capi`, also used by the
//! curving FMU's tests) and through our FMI host on the packaged .fmu
//! (`support::host_state`). The prepared analysis is shared by an instance and its states: a
//! restored state steps on the cached real modes (no rebuild is logged); a fresh instance
//! rebuilds once, from the disk cache.

mod support;

use std::path::PathBuf;
use std::sync::OnceLock;

use corrugation::fmi::archive::TempDir;
use corrugation::fmi::package::package;
use corrugation::fmi::Fmu;
use support::capi::{check_bad_state_bytes, check_state_round_trip, solved, Inst};
use support::host_state::check_host_state_round_trip;
use support::{cdylib, SMALL_CONFIG};

fn small_config_path() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let path = std::env::temp_dir().join(format!(
            "corrugation-fmu-state-small-{}.toml",
            std::process::id()
        ));
        std::fs::write(&path, SMALL_CONFIG).unwrap();
        path
    })
}

/// Outputs compared (Reals).
const OUTPUTS: [&str; 8] = [
    "minDampingRatio",
    "frequencyAtMin",
    "wavelengthAtMin",
    "lowRailShareAtMin",
    "couplingHigh",
    "mode[1].frequency",
    "mode[1].dampingRatio",
    "mode[2].frequency",
];

/// A change of the friction state (the outputs move, the prepared modes stay valid).
const CHANGE: [(&str, f64); 1] = [("tractionAngleHigh", 30.0)];

fn builds(inst: &Inst) -> usize {
    inst.log()
        .iter()
        .filter(|l| l.message.starts_with("building the model"))
        .count()
}

#[test]
fn state_round_trips_through_the_c_api() {
    let api = crate::capi_of!(corrugation_fmu);
    let a = Inst::new(&api, "a");
    let config = small_config_path().to_str().unwrap();
    assert_eq!(a.set_string("configFile", config), ok());
    assert_eq!(a.set_real("trackLength", 2.4), ok());
    assert_eq!(a.setup(), ok());
    assert_eq!(a.enter(), ok());
    assert!(solved(a.exit()), "{:?}", a.log().last());
    let fresh = Inst::new(&api, "fresh");
    let bytes = check_state_round_trip(&a, &fresh, &CHANGE, &OUTPUTS);
    assert_eq!(
        builds(&a),
        1,
        "states share the prepared analysis: one build"
    );
    assert_eq!(builds(&fresh), 1, "a deserialised state rebuilds once");
    assert!(fresh
        .log()
        .iter()
        .any(|l| l.message.contains("configuration is derived again")));
    println!("serialised state: {} bytes", bytes.len());
    check_bad_state_bytes(&fresh, &bytes, "{00000000-0000-8000-8000-000000000000}");
}

fn ok() -> corrugation_fmi2::fmi2Status {
    corrugation_fmi2::fmi2Status::Ok
}

#[test]
fn state_round_trips_through_our_host() {
    let dir = TempDir::new("corrugation-state-test").unwrap();
    let out = dir.path().join("WheelsetTrackStability.fmu");
    package(&cdylib(), &out).unwrap();
    let fmu = Fmu::open(&out).unwrap();
    let config = small_config_path().to_str().unwrap().to_string();
    check_host_state_round_trip(
        &fmu,
        |inst| {
            inst.setup_experiment(None, 0.0, None).unwrap();
            inst.set_string("configFile", &config).unwrap();
            inst.set_real("trackLength", 2.4).unwrap();
            inst.enter_initialization_mode().unwrap();
            inst.exit_initialization_mode().unwrap();
        },
        &CHANGE,
        &OUTPUTS,
    );
}
