//! `corrugation-vehicle`: wheel/rail profiles, contact geometry, Hertz and Kalker contact,
//! creep forces with saturation and quasi-static curving of a whole vehicle.
//!
//! Conventions (docs/contracts.md §3): SI units inside; track axes x along travel, y lateral positive
//! toward the **high (outer) rail**, z up. Profiles live in a per-side frame described in
//! [`profile`].

pub mod builtin;
pub mod creep;
pub mod curving;
pub mod error;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod loads;
pub mod profile;
pub mod report;
pub mod safety;
pub mod side;
pub mod spline;
pub mod vehicle;
pub mod wheelset;

pub use error::{Result, VehicleError};
pub use profile::{Profile, ProfileKind};

use std::path::Path;

/// Default tolerance (m) within which a second gap minimum counts as a second contact point in
/// the rigid geometry table: about the Hertz approach under a static wheel load.
pub const TWO_POINT_TOLERANCE: f64 = 1e-4;

/// Contact angle (rad) above which a contact counts as flange contact in reports (20°).
pub const FLANGE_ANGLE: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// Resolves a wheel profile: `LM` (built in) or a `.prw`/`.csv` file.
pub fn wheel_profile(spec: &str) -> Result<Profile> {
    if spec.eq_ignore_ascii_case("LM") {
        builtin::lm_wheel()
    } else {
        let p = Profile::from_file(Path::new(spec), ProfileKind::Wheel)?;
        expect_kind(p, ProfileKind::Wheel)
    }
}

/// Resolves a rail profile: `CHN60` (built in) or a `.prr`/`.csv` file.
pub fn rail_profile(spec: &str) -> Result<Profile> {
    if spec.eq_ignore_ascii_case("CHN60") {
        builtin::chn60_rail()
    } else {
        let p = Profile::from_file(Path::new(spec), ProfileKind::Rail)?;
        expect_kind(p, ProfileKind::Rail)
    }
}

fn expect_kind(p: Profile, kind: ProfileKind) -> Result<Profile> {
    if p.kind() == kind {
        Ok(p)
    } else {
        Err(VehicleError::Profile {
            name: p.name().to_string(),
            reason: format!(
                "is a {:?} profile where a {kind:?} profile is needed",
                p.kind()
            ),
        })
    }
}

/// The `geometry` command: rigid contact table from `y_min` to `y_max` (m) in steps `y_step`.
pub fn geometry_report(
    wheel: &Profile,
    rail: &Profile,
    config: &geometry::GeometryConfig,
    y_min: f64,
    y_max: f64,
    y_step: f64,
) -> Result<report::GeometryReport> {
    let g = geometry::ContactGeometry::new(wheel, rail, config)?;
    let sweep = g.sweep(y_min, y_max, y_step, TWO_POINT_TOLERANCE)?;
    Ok(report::GeometryReport::new(
        wheel.name(),
        rail.name(),
        config.gauge_m,
        &sweep,
    ))
}

/// Builds the curving solver of `vehicle` for `curve` (the curve's gauge replaces the
/// vehicle's geometry gauge).
pub fn curving_solver(
    vehicle: &vehicle::Vehicle,
    curve: &vehicle::Curve,
) -> Result<curving::CurvingSolver> {
    vehicle.validate()?;
    curve.validate()?;
    let mut cfg = vehicle.contact.geometry.clone();
    cfg.gauge_m = curve.gauge_m;
    let wheel = wheel_profile(&vehicle.contact.wheel_profile)?;
    let rail = rail_profile(&vehicle.contact.rail_profile)?;
    let geo = geometry::ContactGeometry::new(&wheel, &rail, &cfg)?;
    let model = wheelset::ContactModel::new(
        geo,
        vehicle.contact.young_pa,
        vehicle.contact.poisson,
        vehicle.contact.creep_law,
        vehicle.contact.spin,
    )?;
    curving::CurvingSolver::new(vehicle.clone(), model, curving::SolverSettings::default())
}

/// The `curve` command: quasi-static curving of `vehicle` on `curve`.
pub fn curve_report(
    vehicle: &vehicle::Vehicle,
    curve: &vehicle::Curve,
) -> Result<(curving::CurvingSolution, report::CurveReport)> {
    let sol = curving_solver(vehicle, curve)?.solve(curve)?;
    let rep = report::CurveReport::new(&sol, FLANGE_ANGLE);
    Ok((sol, rep))
}
