//! Curving safety and wear figures (issue 21 item 1): Y/Q, the Nadal limit, Tγ and H against
//! hand calculations, a published Nadal value and the paper's curve, and their columns in
//! `sweep --from-curve`.

#[path = "../../tests/common/mod.rs"]
mod common;

use corrugation_vehicle::creep::{CreepForce, Creepage};
use corrugation_vehicle::geometry::{Side, SurfacePoint};
use corrugation_vehicle::safety::{
    max_flange_angle, nadal_limit, wheel_figures, wheel_rail_forces, FigureSettings,
};
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::wheelset::ContactState;
use corrugation_vehicle::{curve_report, wheel_profile, FLANGE_ANGLE};

/// A contact point on `side` with angle `delta_deg`, normal force `n`, creep forces `fx`, `fy`
/// (contact frame) and creepages `xi`, `eta`; the track-axis force is written out by hand:
/// f = N (0, −σ sin δ, cos δ) + Fx e_x + Fy (0, cos δ, σ sin δ).
fn point(side: Side, delta_deg: f64, n: f64, fx: f64, fy: f64, xi: f64, eta: f64) -> ContactState {
    let (sd, cd) = delta_deg.to_radians().sin_cos();
    let sg = side.sign();
    ContactState {
        side,
        point: SurfacePoint {
            gap: 0.0,
            contact_angle: delta_deg.to_radians(),
            rolling_radius: 0.42,
            s_wheel: 0.0,
            lateral: 0.75,
            s_rail: 0.0,
            height: 0.0,
            wheel_curvature: 0.0,
            rail_curvature: 0.0,
        },
        normal_force: n,
        semi_axes: (6e-3, 4e-3),
        creepage: Creepage {
            longitudinal: xi,
            lateral: eta,
            spin: 0.0,
        },
        creep: CreepForce {
            fx,
            fy,
            saturation: fx.hypot(fy) / (0.4 * n),
        },
        force: [fx, -sg * n * sd + fy * cd, n * cd + sg * fy * sd],
        position: [0.0; 3],
    }
}

fn settings(mu: f64) -> FigureSettings {
    FigureSettings {
        mu,
        speed_mps: 20.0,
        max_flange_angle_rad: 70f64.to_radians(),
        flange_threshold_rad: FLANGE_ANGLE,
    }
}

#[test]
fn nadal_limit_matches_published_values() {
    // δ = 70°, μ = 0.3: (2.7475 − 0.3)/(1 + 0.3·2.7475) = 1.3416 (the textbook example).
    assert!((nadal_limit(70f64.to_radians(), 0.3) - 1.3416).abs() < 1e-3);
    // EN 14363's (Y/Q)_lim = 1.2 comes from δ = 70°, μ = 0.36.
    assert!((nadal_limit(70f64.to_radians(), 0.36) - 1.2003).abs() < 1e-3);
    // δ = 60°, μ = 0.4: (1.7321 − 0.4)/(1 + 0.6928) = 0.7869.
    assert!((nadal_limit(60f64.to_radians(), 0.4) - 0.7869).abs() < 1e-3);
    // No friction: Y/Q = tan δ.
    assert!((nadal_limit(0.5, 0.0) - 0.5f64.tan()).abs() < 1e-12);
}

#[test]
fn y_over_q_by_hand_on_both_sides() {
    // High wheel, δ = 30°, N = 50 kN, Fy = 10 kN along t (toward the high rail, up the flange):
    // Y = N sin δ − Fy cos δ = 25 000 − 8 660.25 = 16 339.75 N,
    // Q = N cos δ + Fy sin δ = 43 301.27 + 5 000 = 48 301.27 N, Y/Q = 0.33829.
    let p = point(Side::High, 30.0, 50e3, 0.0, 10e3, 0.0, 0.0);
    let (y, q) = wheel_rail_forces(Side::High, &[&p]);
    assert!((y - 16_339.746).abs() < 0.01, "{y}");
    assert!((q - 48_301.270).abs() < 0.01, "{q}");
    let f = wheel_figures(Side::High, &[&p], 0.0, &settings(0.4));
    assert!((f.y_over_q - 0.338_287).abs() < 1e-5, "{f:?}");
    assert!(f.flange_contact);
    // Low wheel, same numbers: t = (0, cos δ, −sin δ), so Fy toward the high rail pushes the low
    // rail toward its field side: Y = N sin δ + Fy cos δ = 33 660.25 N,
    // Q = N cos δ − Fy sin δ = 38 301.27 N.
    let p = point(Side::Low, 30.0, 50e3, 0.0, 10e3, 0.0, 0.0);
    let (y, q) = wheel_rail_forces(Side::Low, &[&p]);
    assert!((y - 33_660.254).abs() < 0.01, "{y}");
    assert!((q - 38_301.270).abs() < 0.01, "{q}");
}

#[test]
fn saturated_climbing_creep_sits_on_the_nadal_line() {
    // A single point whose creep force is μN up the flange has Y/Q equal to Nadal at its own
    // angle (why the limit is taken at the profile's steepest flange angle instead).
    for (side, sg) in [(Side::High, 1.0), (Side::Low, -1.0)] {
        let p = point(side, 45.0, 60e3, 0.0, sg * 0.4 * 60e3, 0.0, 0.0);
        let f = wheel_figures(side, &[&p], 0.005, &settings(0.4));
        let at_own = nadal_limit(45f64.to_radians(), 0.4);
        assert!((f.y_over_q - at_own).abs() < 1e-12, "{side:?} {f:?}");
        // The reported limit is at 70° (the settings' profile angle): 1.1180 at μ 0.4.
        assert!((f.nadal_limit - 1.1180).abs() < 1e-3);
        assert!((f.nadal_margin - (f.nadal_limit - at_own)).abs() < 1e-12);
        assert!((f.nadal_angle_deg - 70.0).abs() < 1e-9);
    }
    // A contact steeper than the profile angle takes its own angle.
    let p = point(Side::High, 75.0, 60e3, 0.0, 0.0, 0.0, 0.0);
    let f = wheel_figures(Side::High, &[&p], 0.0, &settings(0.4));
    assert!((f.nadal_angle_deg - 75.0).abs() < 1e-9);
}

#[test]
fn two_point_wheel_sums_its_points() {
    // Tread (δ 3°, 70 kN, Fy 5 kN) + flange (δ 60°, 20 kN, Fy 8 kN) on the high wheel.
    let a = point(Side::High, 3.0, 70e3, 0.0, 5e3, 0.0, 0.0);
    let b = point(Side::High, 60.0, 20e3, 0.0, 8e3, 0.0, 0.0);
    let (s3, c3) = 3f64.to_radians().sin_cos();
    let (s60, c60) = 60f64.to_radians().sin_cos();
    let y = 70e3 * s3 - 5e3 * c3 + 20e3 * s60 - 8e3 * c60;
    let q = 70e3 * c3 + 5e3 * s3 + 20e3 * c60 + 8e3 * s60;
    let f = wheel_figures(Side::High, &[&a, &b], 0.0, &settings(0.4));
    assert!((f.y_over_q - y / q).abs() < 1e-12, "{f:?} {}", y / q);
    assert!(f.flange_contact);
    let f = wheel_figures(Side::High, &[&a], 0.0, &settings(0.4));
    assert!(!f.flange_contact);
}

#[test]
fn wear_number_and_friction_work_rate_by_hand() {
    // Tγ = |1000 · 0.002| + |−500 · −0.004| = 2 + 2 = 4 N; second point: |−200 · 0.01| = 2 N.
    let a = point(Side::Low, 2.0, 50e3, 1000.0, -500.0, 0.002, -0.004);
    let b = point(Side::Low, 2.5, 10e3, -200.0, 0.0, 0.01, 0.0);
    // H = μ ΣN |ψ| v = 0.4 · 60 000 · 0.005 · 20 = 2 400 W (sign of ψ does not matter).
    let f = wheel_figures(Side::Low, &[&a, &b], -0.005, &settings(0.4));
    assert!((f.wear_number_n - 6.0).abs() < 1e-12, "{f:?}");
    assert!((f.friction_work_rate_w - 2400.0).abs() < 1e-9, "{f:?}");
    // No contact: zeros, never NaN.
    let f = wheel_figures(Side::Low, &[], 0.005, &settings(0.4));
    assert_eq!(
        (f.y_over_q, f.wear_number_n, f.friction_work_rate_w),
        (0.0, 0.0, 0.0)
    );
    assert!(f.nadal_margin.is_finite());
}

#[test]
fn lm_wheel_flange_angle_is_seventy_degrees() {
    let lm = wheel_profile("LM").unwrap();
    let d = max_flange_angle(&lm).to_degrees();
    assert!((d - 70.0).abs() < 1.0, "LM flange angle {d}°");
}

#[test]
fn paper_curve_figures_follow_from_the_reported_points() {
    let (sol, rep) = curve_report(&Vehicle::default(), &Curve::paper()).unwrap();
    assert_eq!(rep.mu, 0.4);
    let v = 70.0 / 3.6;
    for (j, w) in rep.wheelsets.iter().enumerate() {
        let psi = sol.state.wheelsets[j].yaw;
        for (side, c) in [(Side::High, &w.contacts.high), (Side::Low, &w.contacts.low)] {
            let sg = side.sign();
            // Y/Q and H from the reported points (N, δ, Fy) by the hand formulas.
            let (mut y, mut q, mut n) = (0.0, 0.0, 0.0);
            for p in &c.points {
                let (sd, cd) = p.contact_angle_deg.to_radians().sin_cos();
                y += p.normal_force_n * sd - sg * p.creep_force_n[1] * cd;
                q += p.normal_force_n * cd + sg * p.creep_force_n[1] * sd;
                n += p.normal_force_n;
            }
            assert!((c.y_over_q - y / q).abs() < 1e-9, "ws {j} {side:?}");
            assert!((c.friction_work_rate_w - 0.4 * n * psi.abs() * v).abs() < 1e-6);
            assert!(c.wear_number_n > 0.0 && c.wear_number_n.is_finite());
            assert!(c.nadal_margin > 0.0, "ws {j} {side:?} {}", c.nadal_margin);
            assert!((c.nadal_margin - (c.nadal_limit - c.y_over_q)).abs() < 1e-12);
        }
    }
    let lead = &rep.wheelsets[0].contacts;
    // The leading high wheel is on its flange (δ ≈ 44°), the low wheel on its tread.
    assert!(lead.high.flange_contact && !lead.low.flange_contact);
    // Leading wheelset, saturated creep toward the high rail: the low wheel pushes its rail
    // outward with Y ≈ |Fy| (Y/Q ≈ μ·sat·cos α), the high wheel's Y/Q stays far below Nadal.
    assert!(
        (0.25..0.45).contains(&lead.low.y_over_q),
        "{}",
        lead.low.y_over_q
    );
    assert!(
        (0.2..0.6).contains(&lead.high.y_over_q),
        "{}",
        lead.high.y_over_q
    );
    // The leading wheels wear much more than the trailing ones.
    let trail = &rep.wheelsets[1].contacts;
    assert!(lead.high.wear_number_n > 5.0 * trail.high.wear_number_n);
    let json = serde_json::to_value(&rep).unwrap();
    let c = &json["wheelsets"][0]["contacts"]["high"];
    for key in [
        "y_over_q",
        "nadal_limit",
        "nadal_margin",
        "flange_contact",
        "wear_number_n",
        "friction_work_rate_w",
    ] {
        assert!(!c[key].is_null(), "{key} missing");
    }
}

#[test]
fn sweep_from_curve_carries_the_figures_of_the_curving_report() {
    let dir = std::env::temp_dir().join(format!("corrugation-figures-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("small.toml");
    std::fs::write(&config, common::SMALL_CONFIG).unwrap();
    let csv = dir.join("sweep.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["sweep", "--from-curve", "radius-m=300", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let header = reader.headers().unwrap().clone();
    let row = reader.records().next().unwrap().unwrap();
    let get = |name: &str| -> &str {
        let i = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        &row[i]
    };
    let num = |name: &str| -> f64 { get(name).parse().unwrap() };
    let (_, rep) = curve_report(&Vehicle::default(), &Curve::paper()).unwrap();
    let c = &rep.wheelsets[0].contacts;
    for (side, w) in [("high", &c.high), ("low", &c.low)] {
        assert_eq!(num(&format!("curve_y_over_q_{side}")), w.y_over_q);
        assert_eq!(num(&format!("curve_nadal_margin_{side}")), w.nadal_margin);
        assert_eq!(num(&format!("curve_wear_number_{side}_n")), w.wear_number_n);
        assert_eq!(
            num(&format!("curve_friction_work_rate_{side}_w")),
            w.friction_work_rate_w
        );
        assert_eq!(
            get(&format!("curve_flange_contact_{side}")),
            w.flange_contact.to_string()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
