//! The `geometry` and `curve` commands: JSON contract keys (docs/contracts.md §7) and bad input giving
//! exit status 2 with one line.

mod support;

use support::corrugation;

fn json(args: &[&str]) -> serde_json::Value {
    let out = corrugation(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

#[test]
fn geometry_json_has_the_contract_keys() {
    let report = json(&[
        "geometry",
        "--y-min-mm",
        "-4",
        "--y-max-mm",
        "12",
        "--y-step-mm",
        "4",
        "--json",
    ]);
    let rows = report["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 5);
    for key in [
        "y_mm",
        "contact_angle_high_deg",
        "contact_angle_low_deg",
        "rolling_radius_high_mm",
        "rolling_radius_low_mm",
        "roll_rad",
        "two_point",
    ] {
        assert!(rows.iter().all(|r| !r[key].is_null()), "missing {key}");
    }
    let centred = &rows[1];
    assert_eq!(centred["y_mm"].as_f64(), Some(0.0));
    let (high, low) = (
        centred["contact_angle_high_deg"].as_f64().unwrap(),
        centred["contact_angle_low_deg"].as_f64().unwrap(),
    );
    assert!((high - low).abs() < 1e-9, "a centred wheelset is symmetric");
}

#[test]
fn curve_json_has_the_contract_keys() {
    let report = json(&[
        "curve",
        "--radius-m",
        "300",
        "--speed-kmh",
        "70",
        "--cant-mm",
        "100",
        "--json",
    ]);
    let wheelsets = report["wheelsets"].as_array().expect("wheelsets");
    assert_eq!(wheelsets.len(), 4);
    let leading = &wheelsets[0];
    assert!(
        leading["lateral_displacement_mm"].as_f64().unwrap() > 0.0,
        "the leading wheelset moves toward the high rail"
    );
    assert!(!leading["angle_of_attack_mrad"].is_null());
    for side in ["high", "low"] {
        let contact = &leading["contacts"][side];
        for key in [
            "contact_angle_deg",
            "normal_force_n",
            "saturation",
            "traction_angle_deg",
        ] {
            assert!(contact[key].as_f64().is_some(), "{side}: missing {key}");
        }
        assert_eq!(contact["creep_force_n"].as_array().map(Vec::len), Some(2));
        for key in ["vertical_n", "lateral_n"] {
            assert!(
                leading["axle_box"][side][key].as_f64().is_some(),
                "{side} axle box: missing {key}"
            );
        }
    }
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for args in [
        &["curve", "--radius-m", "-5"][..],
        &["curve", "--radius-m", "0"],
        &["curve", "--speed-kmh", "-1"],
        &["curve", "--cant-mm", "250"],
        &["curve", "--speed-kmh", "nan"],
        &["curve", "--bogus"],
        &["geometry", "--wheel", "/nonexistent/wheel.prw"],
        &["geometry", "--y-step-mm", "0"],
        &["geometry", "--rail-inclination", "0.5"],
    ] {
        let out = corrugation(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    }
}
