//! Tight curves: the quasi-static curving of the default vehicle solves R 150–250 m curves
//! where the Newton once stalled, the state it reports is an equilibrium, and a curve beyond
//! the vehicle's overturning limit is reported as having no equilibrium.

use corrugation_vehicle::curving::residual_name;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::{curve_report, curving_solver, VehicleError};

fn curve(radius_m: f64, cant_mm: f64, speed_kmh: f64) -> Curve {
    Curve::from_radius_cant_speed(radius_m, cant_mm, speed_kmh)
}

/// Solves the curve and re-evaluates the equilibrium of the reported state: every force
/// residual below 1 N and every moment residual below 1 N·m (the solver stops at 10⁻⁴ N).
fn assert_equilibrium(radius_m: f64, cant_mm: f64, speed_kmh: f64) {
    let vehicle = Vehicle::default();
    let c = curve(radius_m, cant_mm, speed_kmh);
    let (solution, _) = curve_report(&vehicle, &c)
        .unwrap_or_else(|e| panic!("R {radius_m} m, {cant_mm} mm, {speed_kmh} km/h: {e}"));
    let residual = curving_solver(&vehicle, &c)
        .unwrap()
        .equilibrium_residual(&solution.state, &c)
        .unwrap();
    let (i, worst) = residual
        .iter()
        .enumerate()
        .max_by(|p, q| p.1.abs().total_cmp(&q.1.abs()))
        .unwrap();
    assert!(
        worst.abs() < 1.0,
        "R {radius_m} m, {cant_mm} mm, {speed_kmh} km/h: {} residual {worst}",
        residual_name(i)
    );
}

/// Curves that stopped with "line search found no decrease" when the continuation ran at ten
/// times the friction: R 250 m / 60 mm / 70 km/h, and R 150 m at low, balanced and high speed
/// (at μ = 3–4 the flange contact climbed, μ > tan δ, and the path folded back).
#[test]
fn tight_curves_solve_to_an_equilibrium() {
    for (radius_m, cant_mm, speed_kmh) in [
        (250.0, 60.0, 70.0),
        (150.0, 0.0, 20.0),
        (150.0, 60.0, 50.0),
        (150.0, 150.0, 80.0),
        (200.0, 30.0, 70.0),
    ] {
        assert_equilibrium(radius_m, cant_mm, speed_kmh);
    }
}

/// The continuation point t where a curve's front bogie tips over (radius R/t, cant t·h at
/// the curve's speed), and the lateral specific force a cos θ − g sin θ there (m/s²).
fn tipping(radius_m: f64, cant_mm: f64, speed_kmh: f64) -> (f64, f64) {
    let c = curve(radius_m, cant_mm, speed_kmh);
    match curve_report(&Vehicle::default(), &c) {
        Err(VehicleError::WheelLift {
            bogie,
            side,
            loads_n,
            static_load_n,
            curve_fraction,
        }) => {
            assert_eq!((bogie, side.as_str()), (1, "low"));
            assert!(loads_n
                .iter()
                .all(|&q| (0.0..0.05 * static_load_n).contains(&q)));
            let stage = Curve {
                radius_m: radius_m / curve_fraction,
                cant_m: c.cant_m * curve_fraction,
                ..c
            };
            (curve_fraction, stage.specific_forces().0)
        }
        other => panic!("R {radius_m} m, {cant_mm} mm, {speed_kmh} km/h: {other:?}"),
    }
}

/// R 150 m without cant at 100 km/h (5.1 m/s² uncompensated) and R 200 m with 120 mm at
/// 100 km/h (3.1 m/s²) exceed the overturning limit: both say so, and the two lift off at the
/// same uncompensated lateral acceleration (a property of the vehicle, not of the curve),
/// within 5 %.
#[test]
fn a_curve_past_the_overturning_limit_has_no_equilibrium() {
    let (t1, a1) = tipping(150.0, 0.0, 100.0);
    let (t2, a2) = tipping(200.0, 120.0, 100.0);
    eprintln!("tips at t {t1:.4} ({a1:.3} m/s²) and t {t2:.4} ({a2:.3} m/s²)");
    assert!(t1 < 0.9 && t2 > t1, "t {t1}, {t2}");
    assert!((a1 / a2 - 1.0).abs() < 0.05, "{a1} vs {a2} m/s²");
}
