//! `corrugation run` through the FMU against `corrugation run --in-process`, at the default
//! curve with the small model: the same curving and operating point, and every output the FMU
//! gives equal to the corresponding field of the library's full report (to 1e-9 relative).
//!
//! The test lives in the corrugation-fmu package because cargo builds the package's cdylib
//! for its integration tests (`cargo test --release` leaves it in target/release/deps/, which
//! the root package's tests cannot rely on); the FMU is packaged from it into a temporary
//! directory and handed to `run` with `--fmu`. The arguments are parsed as the binary parses
//! them ([`RunArgs::parse_from`]) and the command's own [`report`] is called, so nothing but
//! `main` is left out.

mod support;

use std::path::{Path, PathBuf};
use support::{cdylib, SMALL_CONFIG};

use corrugation::cli::run::{report, text, RunArgs};
use corrugation::fmi::archive::TempDir;
use corrugation::fmi::package::package;
use corrugation::run::{analyse_with_fmu, FmuRequest, Route};
use corrugation::stability::{OperatingPoint, StabilityConfig};

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-12,
        "{what}: FMU {a} vs in-process {b}"
    );
}

fn args(config: &Path, fmu: Option<&Path>, extra: &[&str]) -> RunArgs {
    let mut argv: Vec<String> = vec!["--config".into(), config.display().to_string()];
    if let Some(fmu) = fmu {
        argv.extend(["--fmu".into(), fmu.display().to_string()]);
    }
    argv.extend(extra.iter().map(|s| s.to_string()));
    RunArgs::parse_from(argv).unwrap_or_else(|e| panic!("{e}"))
}

/// The FMU packaged into `dir`, and the small configuration beside it.
fn setup(dir: &TempDir) -> (PathBuf, PathBuf) {
    let fmu = dir.path().join("WheelsetTrackStability.fmu");
    package(&cdylib(), &fmu).unwrap_or_else(|e| panic!("packaging: {e}"));
    let config = dir.path().join("small.toml");
    std::fs::write(&config, SMALL_CONFIG).unwrap();
    (fmu, config)
}

#[test]
fn fmu_route_agrees_with_the_in_process_route_at_the_defaults() {
    let dir = TempDir::new("corrugation-run-test").unwrap();
    let (fmu, config) = setup(&dir);
    let through_fmu = report(&args(&config, Some(&fmu), &[])).unwrap_or_else(|e| panic!("{e}"));
    let in_process =
        report(&args(&config, None, &["--in-process"])).unwrap_or_else(|e| panic!("{e}"));

    assert_eq!(
        (through_fmu.route, in_process.route),
        (Route::Fmu, Route::InProcess)
    );
    let info = through_fmu
        .fmu
        .as_ref()
        .expect("the FMU route names its FMU");
    assert_eq!(info.path, fmu);
    assert_eq!(info.model_name, "WheelsetTrackStability");
    assert!(!through_fmu.fmu_packaged, "--fmu is used as given");
    assert_eq!(through_fmu.curving, in_process.curving);
    assert_eq!(through_fmu.operating_point, in_process.operating_point);
    assert_eq!(through_fmu.config, in_process.config);
    assert_eq!(
        through_fmu.config_file.as_deref(),
        Some(std::fs::canonicalize(&config).unwrap().as_path())
    );

    let (f, l) = (&through_fmu.stability, &in_process.stability);
    assert_eq!(f.n_unstable, l.n_unstable);
    assert_eq!(f.n_modes, l.n_modes);
    assert_eq!(f.band_hz, [50.0, 1000.0], "the file's band");
    assert_eq!(f.band_hz, l.band_hz);
    close(f.min_damping_ratio, l.min_damping_ratio, "minDampingRatio");
    close(
        f.frequency_at_min_hz,
        l.frequency_at_min_hz,
        "frequencyAtMin",
    );
    close(
        f.wavelength_at_min_m,
        l.wavelength_at_min_m,
        "wavelengthAtMin",
    );
    close(
        f.low_rail_share_at_min,
        l.low_rail_share_at_min,
        "lowRailShareAtMin",
    );
    close(
        f.high_rail_share_at_min,
        l.high_rail_share_at_min,
        "highRailShareAtMin",
    );
    // The coupling diagnostic: c and the windows through the FMU's six outputs.
    let (kf, kl) = (
        f.coupling.expect("FMU route: coupling"),
        l.coupling.expect("in-process: coupling"),
    );
    for (a, b, side) in [(kf.high, kl.high, "High"), (kf.low, kl.low, "Low")] {
        close(a.c, b.c, &format!("coupling{side}"));
        close(
            a.window_min,
            b.window_min,
            &format!("couplingWindow{side}Min"),
        );
        close(
            a.window_max,
            b.window_max,
            &format!("couplingWindow{side}Max"),
        );
        assert_eq!(a.inside, b.inside, "{side}: inside");
        match (a.shift_to_edge_m, b.shift_to_edge_m) {
            (Some(x), Some(y)) => close(x, y, &format!("couplingShift{side}")),
            (x, y) => assert_eq!(x, y, "{side}: shift"),
        }
    }
    // The FMU gives the first K unstable modes; the library all of them.
    assert_eq!(
        f.unstable_modes.len(),
        l.n_unstable.min(info.mode_slots),
        "unstable-mode slots"
    );
    assert_eq!(f.unstable_modes_complete, l.n_unstable <= info.mode_slots);
    for (k, (a, b)) in f.unstable_modes.iter().zip(&l.unstable_modes).enumerate() {
        close(
            a.frequency_hz,
            b.frequency_hz,
            &format!("mode[{}].frequency", k + 1),
        );
        close(
            a.damping_ratio,
            b.damping_ratio,
            &format!("mode[{}].dampingRatio", k + 1),
        );
        close(
            a.wavelength_m,
            b.wavelength_m,
            &format!("mode {} v/f", k + 1),
        );
        close(
            a.low_rail_share,
            b.low_rail_share,
            &format!("mode[{}].lowRailShare", k + 1),
        );
        close(
            a.high_rail_share,
            b.high_rail_share,
            &format!("mode[{}].highRailShare", k + 1),
        );
    }
    // The library-only parts are the in-process route's alone.
    assert!(f.modes.is_none() && f.solve.is_none() && f.contacts.is_none());
    assert!(f.low_wheel_share_at_min.is_none());
    let modes = l.modes.as_ref().expect("in-process: every mode");
    assert_eq!(modes.len(), l.n_modes);
    assert_eq!(
        modes.iter().filter(|m| m.unstable).count(),
        l.unstable_modes.len()
    );
    assert!(l.low_wheel_share_at_min.is_some() && l.solve.is_some());
    // The FMU route marks its warnings "FMU: <FMI function>: "; the texts are the library's.
    let fmu_texts: Vec<&str> = f
        .warnings
        .iter()
        .map(|w| {
            w.strip_prefix("FMU: ")
                .and_then(|w| w.split_once(": "))
                .map_or(w.as_str(), |(_, text)| text)
        })
        .collect();
    assert_eq!(
        fmu_texts, l.warnings,
        "the FMU's warnings are the library's"
    );

    // One verdict function: the same stability, wavelength and margin on both routes.
    let (vf, vl) = (&through_fmu.verdict, &in_process.verdict);
    assert_eq!(vf.stable, vl.stable);
    assert_eq!(vf.stable, l.n_unstable == 0);
    close(vf.margin, vl.margin, "margin");
    if let (Some(a), Some(b)) = (vf.wavelength_m, vl.wavelength_m) {
        close(a, b, "verdict wavelength");
    }
    for r in [&through_fmu, &in_process] {
        let t = text(r);
        assert!(t.starts_with("quasi-static curving: R 300.0 m"), "{t}");
        assert!(t.trim_end().ends_with(&r.verdict.text), "{t}");
    }
}

#[test]
fn inputs_the_fmu_refuses_are_one_line_errors() {
    let dir = TempDir::new("corrugation-run-bad").unwrap();
    let (fmu, config) = setup(&dir);
    let mut op = OperatingPoint::paper_fig4();
    op.high.normal_force = corrugation::stability::NormalForce::Given(90e3);
    op.low.normal_force = corrugation::stability::NormalForce::Given(70e3);
    op.high.contact_angle_rad = f64::to_radians(80.0);
    let request = FmuRequest {
        fmu: &fmu,
        config_file: Some(&config),
        mu: None,
        fidelity: None,
        wheel: None,
    };
    let small = StabilityConfig::from_toml_str(SMALL_CONFIG).unwrap();
    let e = analyse_with_fmu(&request, &small, &op).unwrap_err();
    // The FMU's refusal is the FMI host's error, with the FMU's path in front.
    assert!(
        matches!(e, corrugation::Error::Context { .. })
            && matches!(e.root(), corrugation::Error::Fmi(_)),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(
        e.contains("contactAngleHigh = 80 must lie in [0, 75]"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{e}");
    // Without normal forces the FMU route refuses before the FMU is called.
    op.high.contact_angle_rad = f64::to_radians(37.0);
    op.low.normal_force = corrugation::stability::NormalForce::Equilibrium;
    let e = analyse_with_fmu(&request, &small, &op).unwrap_err();
    assert!(matches!(e, corrugation::Error::InvalidInput(_)), "{e:?}");
    let e = e.to_string();
    assert!(e.contains("low wheel's normal force"), "{e}");
    // Host-side checks come first: a configuration the FMU would refuse at
    // fmi2ExitInitializationMode is refused by `run` before the FMU is opened.
    std::fs::write(&config, "[solver]\nf_min_hz = 2000.0\n").unwrap();
    let e = report(&args(&config, Some(&fmu), &[]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("reporting band"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
}
