//! `corrugation stability`: the complex eigenvalue stability analysis of one operating point.

use std::path::PathBuf;

use crate::stability::model_size::ModelSizeEstimate;
use crate::stability::vtk::mode_shape_vtk;
use crate::stability::{OperatingPoint, PreparedAnalysis, Shares, StabilityReport, WheelPoint};
use crate::wheelset::Side;
use clap::Args;

use super::model_args::ModelArgs;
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
    /// Contact angle of the high (outer) wheel (deg).
    #[arg(long, default_value_t = 37.02, allow_negative_numbers = true)]
    contact_angle_high_deg: f64,
    /// Contact angle of the low (inner) wheel (deg).
    #[arg(long, default_value_t = 1.53, allow_negative_numbers = true)]
    contact_angle_low_deg: f64,
    /// Traction angle α of both wheels (deg): 0 lateral, 90 longitudinal saturated creep.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    traction_angle_deg: f64,
    /// Traction angle α of the high wheel (deg); overrides --traction-angle-deg.
    #[arg(long, allow_negative_numbers = true)]
    traction_angle_high_deg: Option<f64>,
    /// Traction angle α of the low wheel (deg); overrides --traction-angle-deg.
    #[arg(long, allow_negative_numbers = true)]
    traction_angle_low_deg: Option<f64>,
    /// Lateral creep-force sign on the high wheel (+1: toward the high rail).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    lateral_creep_sign_high: f64,
    /// Lateral creep-force sign on the low wheel (+1: toward the high rail).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    lateral_creep_sign_low: f64,
    /// Longitudinal creep-force sign on the high wheel (+1: along the direction of travel;
    /// matters only for α > 0).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    longitudinal_creep_sign_high: f64,
    /// Longitudinal creep-force sign on the low wheel (+1: along the direction of travel).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    longitudinal_creep_sign_low: f64,
    /// Creep saturation |F|/(μN) of the high wheel (1 = saturated): scales its friction term.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    saturation_high: f64,
    /// Creep saturation |F|/(μN) of the low wheel (1 = saturated).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    saturation_low: f64,
    /// Friction coefficient μ (overrides the configuration).
    #[arg(long, allow_negative_numbers = true)]
    mu: Option<f64>,
    /// Normal force on the high wheel (N); default from the wheelset's equilibrium.
    #[arg(long, allow_negative_numbers = true)]
    normal_force_high_n: Option<f64>,
    /// Normal force on the low wheel (N); default from the wheelset's equilibrium.
    #[arg(long, allow_negative_numbers = true)]
    normal_force_low_n: Option<f64>,
    /// Where the high wheel's contact sits on the wheel profile (mm from the tread datum,
    /// toward the field side), e.g. from `corrugation curve --json`; default: where the
    /// profile pair's rigid contact gives both contact angles at one lateral displacement of
    /// the wheelset (docs/model.md, src/stability/placement.rs).
    #[arg(long, allow_negative_numbers = true)]
    wheel_position_high_mm: Option<f64>,
    /// Where the low wheel's contact sits on the wheel profile (mm from the tread datum).
    #[arg(long, allow_negative_numbers = true)]
    wheel_position_low_mm: Option<f64>,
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
    /// Vehicle speed (km/h), for the corrugation wavelength v/f.
    #[arg(long, default_value_t = 70.0, allow_negative_numbers = true)]
    speed_kmh: f64,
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
    let mut config = args.model.load(args.mu)?;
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
    let op = operating_point(args, config.mu)?;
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
        let page = crate::report::stability_page(&prepared, &report).map_err(CliError)?;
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

/// The operating point of the flags, at friction coefficient `mu`: each value checked for
/// being finite here (naming its flag), the ranges by [`OperatingPoint::validate`]; the
/// traction angles by [`OperatingPoint::set_traction_angles`] (`--traction-angle-deg` for
/// both wheels, a wheel's own flag over it).
pub fn operating_point(args: &StabilityArgs, mu: f64) -> Result<OperatingPoint, CliError> {
    let wheel = |side: Side,
                 delta: f64,
                 signs: [f64; 2],
                 saturation: f64,
                 n: Option<f64>,
                 position_mm: Option<f64>|
     -> Result<WheelPoint, CliError> {
        let name = if side == Side::High { "high" } else { "low" };
        let n = n
            .map(|n| finite(&format!("--normal-force-{name}-n"), n))
            .transpose()?;
        let position_m = position_mm
            .map(|s| finite(&format!("--wheel-position-{name}-mm"), s).map(|s| s * 1e-3))
            .transpose()?;
        WheelPoint::from_degrees(
            side,
            finite(&format!("--contact-angle-{name}-deg"), delta)?,
            0.0,
            signs,
            finite(&format!("--saturation-{name}"), saturation)?,
            n,
            position_m,
        )
        .map_err(CliError::from)
    };
    let traction = |flag: &str, alpha: Option<f64>| {
        alpha
            .map(|a| finite(flag, a).map(f64::to_radians))
            .transpose()
    };
    let mut op = OperatingPoint {
        high: wheel(
            Side::High,
            args.contact_angle_high_deg,
            [
                args.lateral_creep_sign_high,
                args.longitudinal_creep_sign_high,
            ],
            args.saturation_high,
            args.normal_force_high_n,
            args.wheel_position_high_mm,
        )?,
        low: wheel(
            Side::Low,
            args.contact_angle_low_deg,
            [
                args.lateral_creep_sign_low,
                args.longitudinal_creep_sign_low,
            ],
            args.saturation_low,
            args.normal_force_low_n,
            args.wheel_position_low_mm,
        )?,
        speed_mps: finite("--speed-kmh", args.speed_kmh)? / 3.6,
        mu,
    };
    op.set_traction_angles(
        traction("--traction-angle-deg", Some(args.traction_angle_deg))?,
        traction("--traction-angle-high-deg", args.traction_angle_high_deg)?,
        traction("--traction-angle-low-deg", args.traction_angle_low_deg)?,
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
