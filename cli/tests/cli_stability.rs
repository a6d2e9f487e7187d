//! `corrugation stability`: bad input exits 2 with one line before any solve; a small
//! configuration runs end to end with the JSON contract keys (docs/contracts.md §7).

mod support;

use support::{common, corrugation};

fn small_config() -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("corrugation-small-{}.toml", std::process::id()));
    std::fs::write(&path, common::SMALL_CONFIG).unwrap();
    path
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let bad_key = std::env::temp_dir().join(format!("corrugation-bad-{}.toml", std::process::id()));
    std::fs::write(&bad_key, "[track]\nKRV_typo = 1e8\n").unwrap();
    let bad_key = bad_key.to_string_lossy().to_string();
    for args in [
        &["stability", "--contact-angle-high-deg", "80"][..],
        &["stability", "--contact-angle-low-deg", "-1"],
        &["stability", "--mu", "-0.1"],
        &[
            "stability",
            "--normal-force-low-n",
            "0",
            "--normal-force-high-n",
            "80000",
        ],
        &["stability", "--traction-angle-deg", "nan"],
        &["stability", "--lateral-creep-sign-low", "0.5"],
        &["stability", "--config", &bad_key],
        &["stability", "--config", "/nonexistent.toml"],
    ] {
        let out = corrugation(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}

#[test]
fn small_model_json_has_the_contract_keys() {
    let config = small_config();
    let out = corrugation(&["stability", "--config", config.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["n_unstable", "min_damping_ratio", "frequency_at_min_hz"] {
        assert!(!report[key].is_null(), "missing {key}");
    }
    let modes = report["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    for mode in modes {
        for key in ["frequency_hz", "damping_ratio", "unstable"] {
            assert!(!mode[key].is_null(), "mode misses {key}");
        }
        let shares = &mode["shares"];
        let sum: f64 = ["wheelset", "high_rail", "low_rail", "sleepers"]
            .iter()
            .map(|k| shares[k].as_f64().unwrap())
            .sum();
        assert!((sum - 1.0).abs() < 1e-9, "shares sum to {sum}");
    }
    // The coupling diagnostic (docs/contracts.md §7): the windows of the Fig. 4 point, lateral
    // creep +1 on both wheels, μ 0.4, α 0: low (tan δ, tan(δ + β)), high (tan(δ − β), tan δ).
    let beta = 0.4_f64.atan();
    for (side, delta_deg, lo, hi) in [
        ("low", 1.53_f64, 0.0, beta),
        ("high", 37.02_f64, -beta, 0.0),
    ] {
        let k = &report["coupling"][side];
        let delta = delta_deg.to_radians();
        let c = k["c"].as_f64().unwrap();
        let (min, max) = (
            k["window_min"].as_f64().unwrap(),
            k["window_max"].as_f64().unwrap(),
        );
        assert!(
            (min - (delta + lo).tan()).abs() < 1e-12,
            "{side}: window_min {min}"
        );
        assert!(
            (max - (delta + hi).tan()).abs() < 1e-12,
            "{side}: window_max {max}"
        );
        assert_eq!(
            k["inside"].as_bool(),
            Some(min < c && c < max),
            "{side}: inside"
        );
    }
    assert_eq!(
        report["config"]["track"]["KRV"].as_f64(),
        Some(7.8e7),
        "the report carries its parameters"
    );
}

#[test]
fn vtk_files_hold_the_unstable_modes() {
    let config = small_config();
    let dir = std::env::temp_dir().join(format!("corrugation-vtk-{}", std::process::id()));
    let out = corrugation(&[
        "stability",
        "--config",
        config.to_str().unwrap(),
        "--vtk",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(
        !files.is_empty(),
        "the small model has an unstable mode, so a VTK file"
    );
    let text = std::fs::read_to_string(&files[0]).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0"));
    for section in [
        "POINTS",
        "CELLS",
        "CELL_TYPES",
        "VECTORS displacement_real",
        "SCALARS displacement_magnitude",
    ] {
        assert!(text.contains(section), "missing {section}");
    }
}
