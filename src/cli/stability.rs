//! `corrugation stability`: the complex eigenvalue stability analysis of one operating point.

use std::path::PathBuf;

use crate::stability::model_size::ModelSizeEstimate;
use crate::stability::parameters::{wheel_rows, Parameter, MU, SPEED, TRACTION_ANGLE};
use crate::stability::vtk::mode_shape_vtk;
use crate::stability::{OperatingPoint, PreparedAnalysis, Shares, StabilityReport, WheelPoint};
use crate::wheelset::Side;
use clap::Args;

use super::model_args::ModelArgs;
use super::operating_point_args::OperatingPointArgs;
use super::{finite, to_json, write_file, CliError, CliResult};

/// Stability of the leading wheelset and the track at one operating point: builds the
/// wheelset–track finite-element model (two CHN60 rails on fasteners and sleepers, a flexible
/// 840 mm LM wheelset, Hertz contact springs and the saturated creep forces linearised into an
/// unsymmetric friction stiffness), extracts the real modes by shift-invert Lanczos with a
/// Sturm check, projects M, C and the full K onto them and solves the complex eigenproblem.
/// Every mode in the band is reported with its frequency, effective damping ratio
/// ξ = −2 Re λ / |Im λ| (unstable when ξ < −1e−6) and energy shares.
///
/// Defaults: the paper's Fig. 4 point (δ 37.02° high / 1.53° low, lateral saturated creep,
/// μ 0.4, normal forces from the wheelset's equilibrium under FSVL 88 kN / FSVR 72 kN).
///
/// Example: `corrugation stability --traction-angle-deg 30 --json > report.json`
#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// The operating point: one flag per row of the parameter table.
    #[command(flatten)]
    point: OperatingPointArgs,
    /// Check the inputs and print the model's estimated size (equations, nodes, memory to
    /// assemble) without building or solving it.
    #[arg(long)]
    dry_run: bool,
    /// Wheel profile of the contacts and of the wheelset mesh's tread: LM or a .prw/.csv file
    /// (overrides the configuration's `wheel_profile`).
    #[arg(long)]
    wheel_profile: Option<String>,
    /// Rail profile of the contacts: CHN60 or a .prr/.csv file (overrides the configuration's
    /// `rail_profile`).
    #[arg(long)]
    rail_profile: Option<String>,
    /// Write each unstable mode shape as a VTK file (ParaView) into this directory.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// Also write the report as one self-contained HTML page (works offline): the verdict,
    /// the inputs, the profiles with the contacts, ξ against f of every mode (hover for the
    /// shares), the least-damped unstable mode in 3-D (WebGL) and the coupling diagnostic.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Print the report as JSON on stdout instead of the table.
    #[arg(long)]
    json: bool,
    /// The model: --config, --fidelity, --wheel, --max-memory-gib.
    #[command(flatten)]
    model: ModelArgs,
}

/// A progress callback for the long stages (real modes, track substructures) that reports on
/// stderr, one line per stage rewritten in place, once the solve has taken more than a second
/// since `started`.
pub fn progress_on_stderr(started: std::time::Instant) -> impl FnMut(crate::eigen::Progress) {
    let mut last_stage = None;
    move |p: crate::eigen::Progress| {
        if started.elapsed().as_secs_f64() > 1.0 {
            if last_stage.is_some_and(|s| s != p.stage) {
                super::end_progress_line();
            }
            last_stage = Some(p.stage);
            super::progress_line(&p.to_string());
        }
    }
}

/// Runs the command.
pub fn run(args: &StabilityArgs) -> CliResult {
    if let Some(path) = &args.html {
        super::check_parent("--html", path)?;
    }
    let mut config = args.model.load(args.point.value(&MU))?;
    if let Some(profile) = &args.wheel_profile {
        config.wheel_profile.clone_from(profile);
    }
    if let Some(profile) = &args.rail_profile {
        config.rail_profile.clone_from(profile);
    }
    config.validate().map_err(CliError::from)?;
    if args.dry_run {
        let estimate = ModelSizeEstimate::of(&config).map_err(CliError::from)?;
        if args.json {
            println!("{}", to_json(&estimate)?);
        } else {
            print!("{}", dry_run_text(&estimate));
        }
        return Ok(());
    }
    let op = operating_point(&args.point, config.mu)?;
    let started = std::time::Instant::now();
    let mut progress = progress_on_stderr(started);
    let prepared = PreparedAnalysis::new(&config, &op, &mut progress).map_err(CliError::from)?;
    let report = prepared.analyse(&op).map_err(CliError::from)?;
    if let Some(dir) = &args.vtk {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError(format!("cannot create {}: {e}", dir.display())))?;
        for (index, shape) in &report.unstable_shapes {
            let mode = &report.modes[*index];
            let title = format!(
                "unstable mode {index}: {:.2} Hz, damping ratio {:.5}",
                mode.frequency_hz, mode.damping_ratio
            );
            let path = dir.join(format!("mode_{index:03}_{:.0}Hz.vtk", mode.frequency_hz));
            write_file(
                &path,
                &mode_shape_vtk(&prepared.model().model, prepared.system(), shape, &title),
            )?;
        }
    }
    if let Some(path) = &args.html {
        let page = crate::report::stability_page(&prepared, &report)?;
        write_file(path, &page)?;
    }
    super::end_progress_line();
    if args.json {
        println!("{}", to_json(&report)?);
    } else {
        print!("{}", table(&report));
    }
    Ok(())
}

/// The operating point of the table's flags, at friction coefficient `mu`: each value checked
/// for being finite here (naming its flag), the ranges by [`OperatingPoint::validate`]; the
/// traction angles by [`OperatingPoint::set_traction_angles`] (`--traction-angle-deg` for
/// both wheels, a wheel's own flag over it).
pub fn operating_point(point: &OperatingPointArgs, mu: f64) -> Result<OperatingPoint, CliError> {
    let given = |row: &Parameter| {
        point
            .value(row)
            .map(|v| finite(&format!("--{}", row.name), v))
            .transpose()
    };
    let with_default =
        |row: &Parameter| finite(&format!("--{}", row.name), point.value_or_default(row));
    let wheel = |side: Side| -> Result<WheelPoint, CliError> {
        let rows = wheel_rows(side);
        WheelPoint::from_degrees(
            side,
            with_default(rows.contact_angle)?,
            0.0,
            [
                with_default(rows.lateral_creep_sign)?,
                with_default(rows.longitudinal_creep_sign)?,
            ],
            with_default(rows.saturation)?,
            given(rows.normal_force)?,
            given(rows.wheel_position)?.map(|mm| mm * 1e-3),
        )
        .map_err(CliError::from)
    };
    let traction = |row: &Parameter| Ok::<_, CliError>(given(row)?.map(f64::to_radians));
    let mut op = OperatingPoint {
        high: wheel(Side::High)?,
        low: wheel(Side::Low)?,
        speed_mps: with_default(&SPEED)? / 3.6,
        mu,
    };
    op.set_traction_angles(
        traction(&TRACTION_ANGLE)?,
        traction(wheel_rows(Side::High).traction_angle)?,
        traction(wheel_rows(Side::Low).traction_angle)?,
    );
    op.validated().map_err(CliError::from)
}

/// The human-readable report.
pub fn table(r: &StabilityReport) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let s = &r.solve;
    let _ = writeln!(out, "wheelset-track stability: {:?} fidelity, {} DOF, {} real modes to {} Hz (Sturm {}), worst residual {:.1e}", r.config.fidelity, s.dof, s.real_modes, r.config.solver.f_extract_hz, s.sturm_count, s.worst_residual);
    for c in &r.contacts {
        let _ = writeln!(
            out,
            "  {:<4} wheel: δ {:6.2}°  N {:7.1} kN  k_n {:.3e} N/m  α {:4.1}°  lateral sign {:+}  rail offset {:+.1} mm",
            format!("{:?}", c.side).to_lowercase(),
            c.input.contact_angle_deg(),
            c.input.normal_force_n / 1e3,
            c.normal_stiffness_n_per_m,
            c.input.traction_angle_deg(),
            c.input.wheel.lateral_creep.value(),
            c.rail_offset_m * 1e3
        );
    }
    let _ = writeln!(
        out,
        "\n  {:>9} {:>10} {:>5} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "f Hz", "ξ", "", "wheelset", "high rail", "low rail", "sleepers", "λ_c mm"
    );
    for m in &r.modes {
        let share = |pick: fn(&Shares) -> f64| m.shares.as_ref().map_or(f64::NAN, pick);
        let _ = writeln!(
            out,
            "  {:>9.2} {:>10.5} {:>5} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>8.1}",
            m.frequency_hz,
            m.damping_ratio,
            if m.unstable { "UNST" } else { "" },
            share(|s| s.wheelset),
            share(|s| s.high_rail),
            share(|s| s.low_rail),
            share(|s| s.sleepers),
            m.wavelength_m * 1e3
        );
    }
    if let Some(coupling) = &r.coupling {
        out.push_str(&coupling_table(coupling));
    }
    for warning in &r.warnings {
        let _ = writeln!(out, "warning: {warning}");
    }
    let _ = writeln!(
        out,
        "\n{} unstable mode(s) in {}–{} Hz; least ξ {:.5} at {:.2} Hz (corrugation wavelength {:.1} mm; low rail {:.0} %, high rail {:.0} % of its energy)",
        r.n_unstable,
        r.config.solver.f_min_hz,
        r.config.solver.f_max_hz,
        r.min_damping_ratio,
        r.frequency_at_min_hz,
        r.wavelength_at_min_m * 1e3,
        r.low_rail_share_at_min * 100.0,
        r.high_rail_share_at_min * 100.0
    );
    out
}

/// The coupling block of the table: c of the least-damped mode at each contact, its
/// instability window, dc/da and the contact shift to the nearest window edge.
fn coupling_table(k: &crate::stability::coupling::CouplingReport) -> String {
    use std::fmt::Write as _;
    let mut out = format!(
        "\n  coupling of the least-damped mode ({:.2} Hz): c = motion into the rail / axial motion toward the track centre\n  {:>5} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10} {:>11} {:>14}\n",
        k.frequency_hz, "wheel", "c", "Im", "relative", "inside", "min", "max", "dc/da 1/m", "shift mm (field+)"
    );
    let opt =
        |x: Option<f64>, scale: f64| x.map_or("-".to_string(), |x| format!("{:.3}", x * scale));
    for (name, c) in [("high", &k.high), ("low", &k.low)] {
        let _ = writeln!(
            out,
            "  {:>5} {:>9.4} {:>9} {:>9} {:>8} {:>9.4} {:>10.4} {:>11} {:>14}",
            name,
            c.c,
            opt(c.c_imaginary, 1.0),
            opt(c.relative_c, 1.0),
            if c.inside { "yes" } else { "no" },
            c.window_min,
            c.window_max,
            opt(c.dc_da_per_m, 1.0),
            opt(c.shift_to_edge_m, 1e3)
        );
    }
    out
}

/// The estimate of `--dry-run` as a table.
fn dry_run_text(e: &ModelSizeEstimate) -> String {
    e.to_string()
}
