//! `corrugation geometry`: rigid wheel–rail contact geometry against the wheelset's lateral
//! displacement.

use std::path::PathBuf;

use clap::Args;
use corrugation_vehicle::geometry::GeometryConfig;
use corrugation_vehicle::{geometry_report, rail_profile, wheel_profile};

use super::{finite, to_json, write_file, CliError, CliResult};

/// Contact geometry table: contact angles, rolling radii, roll and two-point contact of both
/// wheels as the wheelset shifts laterally (y > 0 toward the high rail).
///
/// Example: `corrugation geometry --y-min-mm -10 --y-max-mm 14 --y-step-mm 1 --svg fig5.svg`
#[derive(Args, Debug)]
pub struct GeometryArgs {
    /// Wheel profile: LM (built in) or a Simpack .prw / y,z-in-mm .csv file.
    #[arg(long, default_value = "LM")]
    wheel: String,
    /// Rail profile: CHN60 (built in) or a Simpack .prr / y,z-in-mm .csv file.
    #[arg(long, default_value = "CHN60")]
    rail: String,
    /// Track gauge between the gauge points (mm).
    #[arg(long, default_value_t = 1440.0, allow_negative_numbers = true)]
    gauge_mm: f64,
    /// Depth of the gauge point below the rail crown (mm).
    #[arg(long, default_value_t = 16.0, allow_negative_numbers = true)]
    gauge_height_mm: f64,
    /// Distance between the flange back faces (mm).
    #[arg(long, default_value_t = 1353.0, allow_negative_numbers = true)]
    back_to_back_mm: f64,
    /// Nominal rolling radius at the tread datum (mm).
    #[arg(long, default_value_t = 420.0, allow_negative_numbers = true)]
    wheel_radius_mm: f64,
    /// Rail inclination as 1:N (40 means 1:40); 0 when the rail profile is already inclined.
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    rail_inclination: f64,
    /// First lateral displacement (mm).
    #[arg(long, default_value_t = -10.0, allow_negative_numbers = true)]
    y_min_mm: f64,
    /// Last lateral displacement (mm).
    #[arg(long, default_value_t = 14.0, allow_negative_numbers = true)]
    y_max_mm: f64,
    /// Step of the lateral displacement (mm).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    y_step_mm: f64,
    /// Also write the table as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also write an SVG plot of contact angle against y (as the paper's Fig. 5).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Print the report as JSON on stdout instead of the table.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(args: &GeometryArgs) -> CliResult {
    let inclination = finite("--rail-inclination", args.rail_inclination)?;
    if inclination != 0.0 && inclination < 1.0 {
        return Err(CliError(format!(
            "--rail-inclination is N of 1:N (≥ 1, or 0 for none), got {inclination}"
        )));
    }
    let config = GeometryConfig {
        gauge_m: finite("--gauge-mm", args.gauge_mm)? * 1e-3,
        gauge_height_m: finite("--gauge-height-mm", args.gauge_height_mm)? * 1e-3,
        rail_inclination_rad: crate::track::parameters::rail_inclination_rad(inclination),
        back_to_back_m: finite("--back-to-back-mm", args.back_to_back_mm)? * 1e-3,
        wheel_radius_m: finite("--wheel-radius-mm", args.wheel_radius_mm)? * 1e-3,
    };
    let (y_min, y_max, y_step) = (
        finite("--y-min-mm", args.y_min_mm)? * 1e-3,
        finite("--y-max-mm", args.y_max_mm)? * 1e-3,
        finite("--y-step-mm", args.y_step_mm)? * 1e-3,
    );
    if y_step <= 0.0 || y_max < y_min {
        return Err(CliError(format!(
            "the lateral range needs --y-step-mm > 0 and --y-max-mm ≥ --y-min-mm, got {} to {} step {}",
            args.y_min_mm, args.y_max_mm, args.y_step_mm
        )));
    }
    let wheel = wheel_profile(&args.wheel)?;
    let rail = rail_profile(&args.rail)?;
    let report = geometry_report(&wheel, &rail, &config, y_min, y_max, y_step)?;
    if let Some(path) = &args.csv {
        write_file(path, &report.csv())?;
    }
    if let Some(path) = &args.svg {
        write_file(path, &report.svg())?;
    }
    if args.json {
        println!("{}", to_json(&report)?);
    } else {
        print!("{}", report.table());
    }
    Ok(())
}
