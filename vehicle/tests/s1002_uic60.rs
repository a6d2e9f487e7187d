//! The shared S1002/UIC60 pair (Manchester benchmark): gauge 1435 mm measured 14 mm down,
//! back-to-back 1360 mm, nominal radius 460 mm, rail already inclined.

use corrugation_vehicle::geometry::GeometryConfig;
use corrugation_vehicle::{geometry_report, Profile};
use std::path::Path;

fn pair() -> (Profile, Profile) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/profiles");
    let w = Profile::from_simpack_file(&dir.join("MBench_S1002_v3.prw"))
        .unwrap()
        // S1002: tread datum 70 mm from the flange back face.
        .with_back_offset(0.070)
        .unwrap();
    let r = Profile::from_simpack_file(&dir.join("MBench_UIC60_v3.prr")).unwrap();
    (w, r)
}

#[test]
fn s1002_uic60_contact_geometry_behaves_as_the_standard_curves() {
    let (w, r) = pair();
    let cfg = GeometryConfig {
        gauge_m: 1.435,
        gauge_height_m: 0.014,
        rail_inclination_rad: 0.0,
        back_to_back_m: 1.360,
        wheel_radius_m: 0.460,
    };
    let rep = geometry_report(&w, &r, &cfg, 0.0, 10e-3, 0.25e-3).unwrap();
    let rows = &rep.rows;
    // Centred: symmetric, Δr = 0, small tread contact angles (1:40 rail, S1002 tread).
    assert!(rows[0].rolling_radius_difference_mm.abs() < 1e-6);
    assert!((rows[0].contact_angle_high_deg - rows[0].contact_angle_low_deg).abs() < 1e-6);
    assert!(rows[0].contact_angle_high_deg < 5.0);
    // Δr grows monotonically with y (within the tread region) and is positive.
    for pair in rows.windows(2).take(20) {
        assert!(
            pair[1].rolling_radius_difference_mm >= pair[0].rolling_radius_difference_mm - 1e-9
        );
    }
    // Two-point contact and flange contact (δ > 60°) appear before 7 mm.
    let two = rows
        .iter()
        .find(|r| r.two_point && r.y_mm > 0.5)
        .map(|r| r.y_mm)
        .unwrap();
    let flange = rows
        .iter()
        .find(|r| r.contact_angle_high_deg > 60.0)
        .map(|r| r.y_mm)
        .unwrap();
    assert!(two < 7.0, "two-point from {two} mm");
    assert!(flange < 7.0, "flange contact from {flange} mm");
    // S1002 flange angle is 70°: no contact angle above it.
    assert!(rows.iter().all(|r| r.contact_angle_high_deg < 71.0));
    // Low wheel stays on the tread.
    assert!(rows.iter().all(|r| r.contact_angle_low_deg < 5.0));
    // Outputs.
    assert!(rep.svg().starts_with("<svg") && rep.csv().lines().count() == rows.len() + 1);
    assert!(rep.table().contains("two-point"));
}

#[test]
fn profile_errors_are_specific() {
    let e = Profile::from_simpack_file(Path::new("/nonexistent.prw")).unwrap_err();
    assert!(e.to_string().contains("cannot read"));
    let (w, _) = pair();
    // A wheel used as a rail is refused.
    assert!(
        corrugation_vehicle::geometry::ContactGeometry::new(&w, &w, &GeometryConfig::paper())
            .is_err()
    );
}

/// Issue 22: a wrong length unit and a non-finite point are errors that say so, not a
/// nonsense geometry or a silently dropped point.
#[test]
fn wrong_units_and_non_finite_points_are_refused() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/profiles");
    let text = std::fs::read_to_string(dir.join("MBench_UIC60_v3.prr")).unwrap();
    assert!(Profile::from_simpack_str("UIC60", &text).is_ok());
    let declared = "units.len.f    = +1.000000000000000e+03";
    assert!(text.contains(declared));
    let units = |factor: &str| text.replace(declared, &format!("units.len.f = {factor}"));
    for factor in ["1", "1e-300"] {
        let e = Profile::from_simpack_str("UIC60", &units(factor)).unwrap_err();
        assert!(e.to_string().contains("units.len.f"), "{factor}: {e}");
    }
    let begin = text.find("point.begin").unwrap() + "point.begin".len();
    let mut with_nan = text.clone();
    with_nan.insert_str(begin, "\n nan nan\n");
    let e = Profile::from_simpack_str("UIC60", &with_nan).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
    let e = Profile::from_csv_str(
        "w",
        corrugation_vehicle::ProfileKind::Wheel,
        "0,0\nnan,1\n5,1\n",
    )
    .unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    let e = Profile::from_csv_str(
        "w",
        corrugation_vehicle::ProfileKind::Wheel,
        "0,0\n0.01,0.001\n0.02,0.002\n",
    )
    .unwrap_err();
    assert!(e.to_string().contains("millimetres"), "{e}");
}

/// Issue 22: a huge value prints in scientific notation, and a vehicle TOML error gives the
/// line and the reason.
#[test]
fn messages_print_huge_numbers_short_and_toml_errors_with_their_reason() {
    let e = corrugation_vehicle::VehicleError::Parameter {
        name: "speed_mps".into(),
        value: 2.8e305,
        reason: "above 150 m/s".into(),
    };
    assert_eq!(
        e.to_string(),
        "invalid parameter speed_mps = 2.8e305: above 150 m/s"
    );
    let e = corrugation_vehicle::vehicle::Vehicle::from_toml_str(
        "# a car\ncar_body_mass_kg = \"heavy\"\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("line 2") && e.contains("invalid type"), "{e}");
}

/// Issue 22: a FASTSIM grid that would run for days is refused when the vehicle is read.
#[test]
fn a_fastsim_grid_too_fine_is_refused() {
    let text = "[contact]\ncreep_law = { fastsim = { nx = 100000, ny = 100000 } }\n";
    let e = corrugation_vehicle::vehicle::Vehicle::from_toml_str(text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("FASTSIM grid"), "{e}");
    let fine = "[contact]\ncreep_law = { fastsim = { nx = 30, ny = 30 } }\n";
    assert!(corrugation_vehicle::vehicle::Vehicle::from_toml_str(fine).is_ok());
}
