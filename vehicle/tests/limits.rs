//! Issue 22: the curving solver's continuation has a time limit that ends in an error naming
//! the setting.

use corrugation_vehicle::curving::{CurvingSolver, SolverSettings};
use corrugation_vehicle::curving_solver;
use corrugation_vehicle::vehicle::{Curve, Vehicle};

#[test]
fn the_curving_continuation_stops_at_its_time_limit_with_an_error_naming_it() {
    let vehicle = Vehicle::default();
    let curve = Curve::paper();
    let solver = curving_solver(&vehicle, &curve).unwrap();
    assert!(solver.solve(&curve).is_ok(), "the paper's curve solves");
    let limited = CurvingSolver::new(
        vehicle.clone(),
        solver.model().clone(),
        SolverSettings {
            max_solve_seconds: -1.0,
            ..SolverSettings::default()
        },
    )
    .unwrap();
    let message = limited.solve(&curve).unwrap_err().to_string();
    assert!(message.contains("max_solve_seconds"), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
}
