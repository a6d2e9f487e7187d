//! Which curves the quasi-static curving solves: the default vehicle on a grid of radius ×
//! cant × speed; every failure printed with its error, then the counts per radius: curves
//! with no quasi-static equilibrium (a wheel lifts off, [`VehicleError::WheelLift`]) apart
//! from solver failures (every other error).
//!
//! ```text
//! cargo run --release -p corrugation-vehicle --example curving_map
//! ```

use corrugation_vehicle::curve_report;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::VehicleError;

const RADII_M: [f64; 10] = [
    150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 500.0, 600.0, 800.0, 1200.0,
];
const CANTS_MM: [f64; 9] = [0.0, 30.0, 50.0, 60.0, 80.0, 100.0, 110.0, 120.0, 150.0];
const SPEEDS_KMH: [f64; 7] = [20.0, 35.0, 50.0, 55.0, 70.0, 80.0, 100.0];

fn main() {
    let vehicle = Vehicle::default();
    let mut per_radius = Vec::new();
    for radius_m in RADII_M {
        let (mut failed, mut lifted) = (0, 0);
        for cant_mm in CANTS_MM {
            for speed_kmh in SPEEDS_KMH {
                let curve = Curve::from_radius_cant_speed(radius_m, cant_mm, speed_kmh);
                match curve_report(&vehicle, &curve) {
                    Ok(_) => {}
                    Err(e @ VehicleError::WheelLift { .. }) => {
                        lifted += 1;
                        println!("R {radius_m} m, cant {cant_mm} mm, {speed_kmh} km/h: {e}");
                    }
                    Err(e) => {
                        failed += 1;
                        println!("R {radius_m} m, cant {cant_mm} mm, {speed_kmh} km/h: {e}");
                    }
                }
            }
        }
        per_radius.push((radius_m, failed, lifted));
    }
    let cases = CANTS_MM.len() * SPEEDS_KMH.len();
    println!(
        "\n| radius (m) | solver failed of {cases} | no equilibrium (wheel lift) |\n|---|---|---|"
    );
    for (radius_m, failed, lifted) in &per_radius {
        println!("| {radius_m} | {failed} | {lifted} |");
    }
    let failed: usize = per_radius.iter().map(|p| p.1).sum();
    let lifted: usize = per_radius.iter().map(|p| p.2).sum();
    println!(
        "\nsolver failed {failed}, no equilibrium {lifted}, of {}",
        cases * RADII_M.len()
    );
}
