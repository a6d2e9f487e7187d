//! The normal contact stays continuous when a flange presses against the rail's gauge corner,
//! where the rail profile ends (its slope passes 80°), and the curving solves the curves that
//! a jump there made unsolvable.

use corrugation_vehicle::geometry::Side;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::{curve_report, curving_solver};

fn curve(radius_m: f64, cant_mm: f64, speed_kmh: f64) -> Curve {
    Curve::from_radius_cant_speed(radius_m, cant_mm, speed_kmh)
}

/// Along a lateral sweep of a flange-contact pose in 0.1 µm steps, the high wheel's total normal
/// force never changes by more than 1 % of its value at the pose between neighbouring steps (a region cut at
/// the rail's end, or found only once its deepest point has moved inside, jumped by far more).
#[test]
fn the_flange_force_is_continuous_up_to_and_past_the_rail_end() {
    let vehicle = Vehicle::default();
    let c = curve(300.0, 50.0, 70.0);
    let (solution, _) = curve_report(&vehicle, &c).expect("R 300 m, 50 mm, 70 km/h solves");
    let solver = curving_solver(&vehicle, &c).unwrap();
    let model = solver.model();
    let pose = solution.state.wheelsets[0];
    let high_force = |y: f64| -> f64 {
        model
            .normal_contacts(y, pose.centre_height, pose.roll)
            .unwrap()
            .points
            .iter()
            .filter(|p| p.side == Side::High)
            .map(|p| p.hertz.normal_force)
            .sum()
    };
    // From 0.1 mm beside the solution to 0.4 mm deeper into the flange contact; the force
    // changes by about 0.2 % per 0.1 µm there.
    let at_pose = high_force(pose.y);
    let mut previous = high_force(pose.y - 0.1e-3);
    let mut largest_jump: f64 = 0.0;
    for k in 1..=5000 {
        let y = pose.y - 0.1e-3 + k as f64 * 1e-7;
        let n = high_force(y);
        assert!(n.is_finite() && n > 0.0, "high-wheel force {n} N at y {y}");
        largest_jump = largest_jump.max((n - previous).abs() / at_pose);
        previous = n;
    }
    eprintln!(
        "largest change between steps: {:.3} %",
        largest_jump * 100.0
    );
    assert!(
        largest_jump < 0.01,
        "the high wheel's normal force jumps by {:.2} % between 0.1 µm steps",
        largest_jump * 100.0
    );
}

/// Curves whose curving failed on that jump (issue notes: R 300 m / 50 mm / 70 km/h, R 280 m /
/// 110 mm / 55 km/h) solve, with the leading wheelset in flange contact on the high rail.
#[test]
fn curves_with_flange_contact_at_the_gauge_corner_solve() {
    let vehicle = Vehicle::default();
    for (radius_m, cant_mm, speed_kmh) in [(300.0, 50.0, 70.0), (280.0, 110.0, 55.0)] {
        let (solution, report) = curve_report(&vehicle, &curve(radius_m, cant_mm, speed_kmh))
            .unwrap_or_else(|e| panic!("R {radius_m} m, {cant_mm} mm, {speed_kmh} km/h: {e}"));
        let leading = &report.wheelsets[0];
        assert!(
            leading.contacts.high.contact_angle_deg > 30.0,
            "R {radius_m}: leading high contact angle {}°",
            leading.contacts.high.contact_angle_deg
        );
        assert!(solution.iterations > 0);
    }
}
