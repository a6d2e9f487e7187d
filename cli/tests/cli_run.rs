//! `corrugation run` through the binary: at the default curve its operating point is the
//! leading wheelset of `corrugation curve`, and its modes (`--in-process`, the full report)
//! are those of `corrugation stability` at that operating point given explicitly; bad input
//! anywhere exits 2 with one line. The FMU route is compared with the in-process route in
//! fmu/tests/run.rs, where cargo builds the FMU's cdylib for the test.

mod support;

use support::{common, corrugation};

use std::path::PathBuf;

use serde_json::Value;

fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("corrugation-run-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// The small model of the FMU and stability tests (a few seconds per solve).
fn small_config() -> PathBuf {
    temp_file("small.toml", common::SMALL_CONFIG)
}

fn json_of(args: &[&str]) -> Value {
    let out = corrugation(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-12,
        "{what}: {a} vs {b}"
    );
}

#[test]
fn run_at_the_defaults_is_curve_then_stability_at_the_leading_wheelset() {
    let config = small_config();
    let config = config.to_str().unwrap();
    let run = json_of(&["run", "--in-process", "--config", config, "--json"]);
    let curve = json_of(&["curve", "--json"]);
    assert_eq!(run["route"], "in_process");
    // The curving is `curve`'s, and the operating point its leading wheelset.
    assert_eq!(run["curving"], curve, "run's curving differs from `curve`");
    let op = &run["operating_point"];
    let leading = &curve["wheelsets"][0];
    for side in ["high", "low"] {
        let (w, c) = (&op[side], &leading["contacts"][side]);
        assert_eq!(w["contact_angle_deg"], c["contact_angle_deg"], "{side}");
        assert_eq!(w["normal_force_n"], c["normal_force_n"], "{side}");
        close(
            number(&w["traction_angle_deg"]),
            number(&c["traction_angle_deg"]),
            "traction angle",
        );
        assert_eq!(
            number(&w["lateral_creep_sign"]),
            number(&c["lateral_creep_sign"])
        );
        assert_eq!(
            number(&w["longitudinal_creep_sign"]),
            number(&c["longitudinal_creep_sign"])
        );
        assert_eq!(
            number(&w["saturation"]),
            number(&c["saturation"]).clamp(0.0, 1.0)
        );
    }
    assert_eq!(number(&op["speed_mps"]), 70.0 / 3.6);

    // `stability` at that operating point, every field given explicitly.
    let flag = |side: &str, key: &str| op[side][key].to_string();
    let values: Vec<(String, String)> = ["high", "low"]
        .iter()
        .flat_map(|side| {
            [
                (
                    format!("--contact-angle-{side}-deg"),
                    flag(side, "contact_angle_deg"),
                ),
                (
                    format!("--normal-force-{side}-n"),
                    flag(side, "normal_force_n"),
                ),
                (
                    format!("--traction-angle-{side}-deg"),
                    flag(side, "traction_angle_deg"),
                ),
                (
                    format!("--lateral-creep-sign-{side}"),
                    flag(side, "lateral_creep_sign"),
                ),
                (
                    format!("--longitudinal-creep-sign-{side}"),
                    flag(side, "longitudinal_creep_sign"),
                ),
                (format!("--saturation-{side}"), flag(side, "saturation")),
                (
                    format!("--wheel-position-{side}-mm"),
                    (number(&op[side]["wheel_position_m"]) * 1e3).to_string(),
                ),
            ]
        })
        .collect();
    let mut args = vec![
        "stability",
        "--config",
        config,
        "--speed-kmh",
        "70",
        "--json",
    ];
    for (name, value) in &values {
        args.extend([name.as_str(), value.as_str()]);
    }
    let mut stability = json_of(&args);
    // The contact positions go through millimetres on the command line: equal to rounding.
    for side in ["high", "low"] {
        let given = &mut stability["operating_point"][side]["wheel_position_m"];
        let (a, b) = (number(given), number(&op[side]["wheel_position_m"]));
        assert!((a - b).abs() < 1e-15, "{side}: {a} vs {b}");
        *given = op[side]["wheel_position_m"].clone();
    }
    assert_eq!(stability["operating_point"], run["operating_point"]);
    let (a, b) = (
        run["modes"].as_array().unwrap(),
        stability["modes"].as_array().unwrap(),
    );
    assert!(!a.is_empty());
    assert_eq!(a.len(), b.len(), "number of modes");
    assert_eq!(run["n_modes"].as_u64(), Some(a.len() as u64));
    for (i, (m, n)) in a.iter().zip(b).enumerate() {
        assert_eq!(m["unstable"], n["unstable"], "mode {i}");
        for key in ["frequency_hz", "damping_ratio", "wavelength_m"] {
            close(number(&m[key]), number(&n[key]), &format!("mode {i} {key}"));
        }
        for key in ["wheelset", "high_rail", "low_rail", "sleepers"] {
            close(
                number(&m["shares"][key]),
                number(&n["shares"][key]),
                &format!("mode {i} {key} share"),
            );
        }
    }
    assert_eq!(run["n_unstable"], stability["n_unstable"]);
    for key in [
        "min_damping_ratio",
        "frequency_at_min_hz",
        "wavelength_at_min_m",
        "low_rail_share_at_min",
        "high_rail_share_at_min",
    ] {
        close(number(&run[key]), number(&stability[key]), key);
    }
    // The unstable modes and the verdict are drawn from those modes.
    let unstable: Vec<&Value> = a.iter().filter(|m| m["unstable"] == true).collect();
    assert_eq!(
        run["unstable_modes"].as_array().unwrap().len(),
        unstable.len()
    );
    let verdict = &run["verdict"];
    assert_eq!(verdict["stable"], Value::Bool(unstable.is_empty()));
    let text = verdict["text"].as_str().unwrap();
    // The coupling diagnostic of the same mode, and its sentence in the verdict.
    for side in ["high", "low"] {
        for key in ["c", "window_min", "window_max"] {
            let what = format!("coupling.{side}.{key}");
            close(
                number(&run["coupling"][side][key]),
                number(&stability["coupling"][side][key]),
                &what,
            );
        }
        assert_eq!(
            run["coupling"][side]["inside"],
            stability["coupling"][side]["inside"]
        );
    }
    assert!(text.contains(" Coupling: "), "{text}");
    if unstable.is_empty() {
        assert!(text.starts_with("Stable: "), "{text}");
    } else {
        assert!(text.starts_with("Unstable: "), "{text}");
        assert!(["low", "high"].contains(&verdict["prone_rail"].as_str().unwrap()));
        close(
            number(&verdict["wavelength_m"]),
            number(&run["wavelength_at_min_m"]),
            "verdict wavelength",
        );
    }
}

#[test]
fn out_dir_gets_the_report_the_tables_and_the_plot() {
    let config = small_config();
    let dir = std::env::temp_dir().join(format!("corrugation-run-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = corrugation(&[
        "run",
        "--in-process",
        "--config",
        config.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("quasi-static curving: R 300.0 m, 70.0 km/h, cant 100.0 mm"));
    assert!(text.contains("leading wheelset → operating point at 19.44 m/s"));
    assert!(
        text.contains("\nUnstable: ") || text.contains("\nStable: "),
        "{text}"
    );
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let modes = std::fs::read_to_string(dir.join("modes.csv")).unwrap();
    assert_eq!(
        modes.lines().count(),
        1 + report["modes"].as_array().unwrap().len()
    );
    assert!(modes.starts_with("frequency_hz,damping_ratio,unstable,"));
    let curving = std::fs::read_to_string(dir.join("curving.csv")).unwrap();
    assert_eq!(curving.lines().count(), 1 + 2 * 4, "4 wheelsets × 2 wheels");
    assert!(curving.lines().nth(1).unwrap().starts_with("1,high,"));
    let svg = std::fs::read_to_string(dir.join("damping.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(
        svg.matches("<circle").count(),
        report["modes"].as_array().unwrap().len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_anywhere_exits_2_with_one_line() {
    let bad_key = temp_file("bad-key.toml", "[track]\nKRV_typo = 1e8\n");
    let bad_vehicle = temp_file("bad-vehicle.toml", "car_body_mass_kg = -1.0\n");
    let not_an_fmu = temp_file("not.fmu", "this is not a zip archive");
    let a_file = temp_file("a-file", "");
    let under_a_file = a_file.join("out");
    let (bad_key, bad_vehicle, not_an_fmu, under_a_file) = (
        bad_key.to_str().unwrap(),
        bad_vehicle.to_str().unwrap(),
        not_an_fmu.to_str().unwrap(),
        under_a_file.to_str().unwrap(),
    );
    // Without --in-process (and without --fmu) the binary would locate or package the
    // workspace's FMU, but every case here fails before that (the curve, the files and the
    // options are checked first); --in-process keeps the others independent of it.
    let cases: &[(&[&str], &str)] = &[
        (&["run", "--radius-m", "nan"], "--radius-m"),
        (&["run", "--radius-m", "-300"], "radius"),
        (&["run", "--radius-m", "20", "--in-process"], "curving"),
        (&["run", "--speed-kmh", "fast"], "--speed-kmh"),
        (&["run", "--speed-kmh", "-5", "--in-process"], "speed"),
        (&["run", "--cant-mm", "500", "--in-process"], "cant"),
        (&["run", "--gauge-mm", "1000", "--in-process"], "gauge"),
        (&["run", "--radius-m"], "--radius-m"),
        (&["run", "--mu", "-0.1"], "mu"),
        (&["run", "--mu", "inf"], "mu"),
        (&["run", "--fidelity", "shell"], "shell"),
        (
            &["run", "--config", "/nonexistent.toml"],
            "/nonexistent.toml",
        ),
        (&["run", "--config", bad_key], "KRV_typo"),
        (
            &["run", "--vehicle", "/nonexistent.toml"],
            "/nonexistent.toml",
        ),
        (
            &["run", "--vehicle", bad_vehicle, "--in-process"],
            "car_body_mass_kg",
        ),
        (&["run", "--fmu", "/nonexistent.fmu"], "/nonexistent.fmu"),
        (&["run", "--fmu", not_an_fmu], "not.fmu"),
        (
            &["run", "--fmu", not_an_fmu, "--in-process"],
            "--in-process",
        ),
        (&["run", "--in-process", "--out", under_a_file], "--out"),
        (&["run", "--bogus"], "--bogus"),
        // The `stability` flags `run`'s operating point needs besides the original ones.
        (&["stability", "--saturation-low", "1.5"], "saturation"),
        (
            &["stability", "--saturation-high", "nan"],
            "--saturation-high",
        ),
        (
            &["stability", "--traction-angle-high-deg", "95"],
            "traction angle",
        ),
        (
            &["stability", "--longitudinal-creep-sign-low", "0"],
            "longitudinal creep sign",
        ),
        // A missing required argument is named on the one line.
        (&["sweep", "mu=0.3"], "--out"),
    ];
    for (args, names) in cases {
        let out = corrugation(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(
            stderr.contains(names),
            "{args:?}: the line does not name {names}: {stderr}"
        );
        assert!(out.stdout.is_empty(), "{args:?}: stdout not empty");
    }
}
