//! Curve entry (issue 20 item 4): the leading wheelset's stability along an entry transition,
//! from straight track through a spiral into the paper's 300 m curve at 70 km/h, run as a
//! co-simulation of `CurveToStability.ssp` (VehicleCurving → WheelsetTrackStability) by
//! corrugation's master (`corrugation::cosim`, the engine of `corrugation cosim`).
//!
//! `cargo run --release -- fmu` first (it writes target/fmu/CurveToStability.ssp), then
//! `cargo run --release --example curve_entry [-- --quick] [--out DIR] [--ssp FILE]
//! [--config FILE.toml] [--step-m M]`.
//!
//! The track, by distance s from the start: straight for 20 m, a spiral of 60 m, then the
//! circular curve for 20 m. In the spiral the curvature rises linearly,
//! κ(s) = κ₀ + (1/R − κ₀)·(s − s₁)/L (a clothoid), and the cant linearly from 0 to 100 mm;
//! R = 300 m, L = 60 m. The curving FMU's `radius` input must be positive and finite, so the
//! straight is a curve of R₀ = 1/κ₀ = 100 km (its curving forces differ from a straight's by
//! less than 0.3 % of the 300 m curve's). The input time series has one row per communication
//! point (t = s/v, v = 70/3.6 m/s) with `curving.radius` = 1/κ, `curving.cant`,
//! `curving.speed` and `stability.speed` (the stability FMU's speed is an input, not connected:
//! the curving FMU has `speed` as an input too). The master samples it at the end of each step
//! (`InputSampling::StepEnd`): both FMUs analyse the inputs they hold when the step ends, so
//! each row's outputs belong to that row's distance.
//!
//! Writes `curve_entry_input.csv` (the time series), `curve_entry.csv` (s, R, cant, contact
//! angles, ξ_min, f at ξ_min, number of unstable modes) and `curve_entry.svg` (ξ_min and its
//! frequency against s) into DIR (default target/examples-out/curve_entry). `--quick`: the
//! small stability model (2.4 m of track, coarse wheelset; as the tests) and a 10 m step.
//! `--config FILE.toml` sets the stability FMU's `configFile`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use corrugation::cosim::{CosimSystem, Experiment, InputSampling, InputTable, RunOptions};
use corrugation::fmi::Value;

#[path = "common/study.rs"]
#[allow(dead_code)]
mod study;
use study::out_dir;

/// The small model of `--quick` (tests/common's SMALL_CONFIG).
const QUICK_CONFIG: &str = "[track]\ntrack_length_m = 2.4\n[rail_mesh]\nfine_length_m = 0.05\ncoarse_length_m = 0.15\n[wheelset]\nn_theta = 16\nelement_size_m = 0.04\naxle_element_length_m = 0.1\n[solver]\nf_max_hz = 1000.0\nf_extract_hz = 1500.0\n";

/// The entry transition (module documentation).
#[derive(Debug, Clone, Copy)]
struct Entry {
    straight_m: f64,
    spiral_m: f64,
    curve_m: f64,
    radius_m: f64,
    straight_radius_m: f64,
    cant_m: f64,
    speed_mps: f64,
}

impl Entry {
    const PAPER: Entry = Entry {
        straight_m: 20.0,
        spiral_m: 60.0,
        curve_m: 20.0,
        radius_m: 300.0,
        straight_radius_m: 1.0e5,
        cant_m: 0.1,
        speed_mps: 70.0 / 3.6,
    };

    fn length_m(&self) -> f64 {
        self.straight_m + self.spiral_m + self.curve_m
    }

    /// The fraction of the spiral run at distance s: 0 on the straight, 1 in the curve.
    fn progress(&self, s_m: f64) -> f64 {
        ((s_m - self.straight_m) / self.spiral_m).clamp(0.0, 1.0)
    }

    /// Radius 1/κ(s) with κ linear in the spiral (m).
    fn radius_at(&self, s_m: f64) -> f64 {
        let k0 = 1.0 / self.straight_radius_m;
        1.0 / (k0 + (1.0 / self.radius_m - k0) * self.progress(s_m))
    }

    /// Cant, linear in the spiral (m).
    fn cant_at(&self, s_m: f64) -> f64 {
        self.cant_m * self.progress(s_m)
    }
}

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
}

fn real(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// One row of the result.
struct Point {
    s_m: f64,
    radius_m: f64,
    cant_mm: f64,
    delta_high_deg: f64,
    delta_low_deg: f64,
    xi_min: f64,
    f_hz: f64,
    n_unstable: i64,
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick");
    let out = out_dir(&args, "curve_entry");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let ssp = arg(&args, "--ssp").map_or_else(
        || PathBuf::from("target/fmu/CurveToStability.ssp"),
        PathBuf::from,
    );
    if !ssp.is_file() {
        return Err(format!(
            "{} not found: run `cargo run --release -- fmu` first (or pass --ssp FILE)",
            ssp.display()
        ));
    }
    let step_m: f64 = match arg(&args, "--step-m") {
        Some(text) => text
            .parse()
            .ok()
            .filter(|v: &f64| *v > 0.0 && v.is_finite())
            .ok_or_else(|| format!("--step-m {text}: expected a positive number"))?,
        None if quick => 10.0,
        None => 2.0,
    };
    let config = match (arg(&args, "--config"), quick) {
        (Some(path), _) => Some(std::path::absolute(&path).map_err(|e| format!("{path}: {e}"))?),
        (None, true) => {
            let path = std::path::absolute(out.join("quick.toml")).map_err(|e| e.to_string())?;
            std::fs::write(&path, QUICK_CONFIG).map_err(|e| format!("{}: {e}", path.display()))?;
            Some(path)
        }
        (None, false) => None,
    };

    let entry = Entry::PAPER;
    let n = (entry.length_m() / step_m).round().max(1.0) as usize;
    let h_s = entry.length_m() / n as f64 / entry.speed_mps;
    let mut input =
        String::from("time,curving.radius,curving.cant,curving.speed,stability.speed\n");
    for k in 0..=n {
        let t = k as f64 * h_s;
        let s = t * entry.speed_mps;
        let _ = writeln!(
            input,
            "{t},{},{},{v},{v}",
            entry.radius_at(s),
            entry.cant_at(s),
            v = entry.speed_mps
        );
    }
    let input_path = out.join("curve_entry_input.csv");
    std::fs::write(&input_path, &input).map_err(|e| format!("{}: {e}", input_path.display()))?;

    let mut system = CosimSystem::open(&ssp).map_err(|e| e.to_string())?;
    if let Some(config) = &config {
        system
            .set_parameter("stability.configFile", &config.to_string_lossy())
            .map_err(|e| e.to_string())?;
    }
    let columns = system.columns();
    let col = |name: &str| {
        columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| format!("{} has no connector {name}", ssp.display()))
    };
    let idx = [
        col("curving.contactAngleHigh")?,
        col("curving.contactAngleLow")?,
        col("stability.minDampingRatio")?,
        col("stability.frequencyAtMin")?,
        col("stability.nUnstable")?,
    ];
    let options = RunOptions {
        experiment: Experiment {
            start_s: 0.0,
            stop_s: n as f64 * h_s,
            step_s: h_s,
        },
        sampling: InputSampling::StepEnd,
        input: Some(
            InputTable::parse(&input, &input_path.display().to_string())
                .map_err(|e| e.to_string())?,
        ),
    };
    eprintln!(
        "curve entry: {n} steps of {:.2} m ({h_s:.4} s) over {} m, the stability model {}",
        entry.length_m() / n as f64,
        entry.length_m(),
        config
            .as_deref()
            .map_or("at its defaults".to_string(), |p| format!(
                "of {}",
                p.display()
            ))
    );
    let started = std::time::Instant::now();
    let mut points = Vec::new();
    let summary = system
        .run(
            &options,
            &mut |t, row| {
                let s = t * entry.speed_mps;
                points.push(Point {
                    s_m: s,
                    radius_m: entry.radius_at(s),
                    cant_mm: entry.cant_at(s) * 1e3,
                    delta_high_deg: real(&row[idx[0]]),
                    delta_low_deg: real(&row[idx[1]]),
                    xi_min: real(&row[idx[2]]),
                    f_hz: real(&row[idx[3]]),
                    n_unstable: real(&row[idx[4]]) as i64,
                });
                eprintln!(
                    "  s = {s:6.1} m  ξ_min = {:+.5}  f = {:7.2} Hz  ({:.0} s)",
                    real(&row[idx[2]]),
                    real(&row[idx[3]]),
                    started.elapsed().as_secs_f64()
                );
                Ok(())
            },
            &mut |_, _, _| {},
        )
        .map_err(|e| e.to_string())?;
    for w in &summary.warnings {
        eprintln!("warning: {w}");
    }

    let mut csv = String::from(
        "distance_m,radius_m,cant_mm,contact_angle_high_deg,contact_angle_low_deg,min_damping_ratio,frequency_at_min_hz,n_unstable\n",
    );
    println!("   s (m)    R (m)  cant (mm)  δ high  δ low    ξ_min      f (Hz)  unstable");
    for p in &points {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            p.s_m,
            p.radius_m,
            p.cant_mm,
            p.delta_high_deg,
            p.delta_low_deg,
            p.xi_min,
            p.f_hz,
            p.n_unstable
        );
        println!(
            "{:8.1} {:8.0} {:10.1} {:7.2} {:6.2} {:+9.5} {:10.2} {:9}",
            p.s_m,
            p.radius_m,
            p.cant_mm,
            p.delta_high_deg,
            p.delta_low_deg,
            p.xi_min,
            p.f_hz,
            p.n_unstable
        );
    }
    write(&out.join("curve_entry.csv"), &csv)?;
    write(&out.join("curve_entry.svg"), &svg(&points, &entry))?;
    eprintln!(
        "wrote {}/curve_entry{{_input.csv,.csv,.svg}} ({} rows, {:.0} s)",
        out.display(),
        points.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Two stacked panels against distance: ξ_min (top, with ξ = 0) and f at ξ_min (bottom); the
/// spiral's ends dashed. Small and self-contained on purpose (a plotting crate may replace it).
fn svg(points: &[Point], entry: &Entry) -> String {
    let (w, panel_h, left, top, gap) = (720.0, 220.0, 80.0, 30.0, 60.0);
    let plot_w = w - left - 30.0;
    let x_max = entry.length_m();
    let x = |s: f64| left + plot_w * s / x_max;
    let range = |values: Vec<f64>, include_zero: bool| {
        let mut lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let mut hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if include_zero {
            lo = lo.min(0.0);
            hi = hi.max(0.0);
        }
        if !(lo.is_finite() && hi.is_finite()) || hi - lo < 1e-12 {
            (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0)
        } else {
            let pad = 0.08 * (hi - lo);
            (lo - pad, hi + pad)
        }
    };
    let panels = [
        (
            "ξ_min (least damping ratio)",
            range(points.iter().map(|p| p.xi_min).collect(), true),
            0usize,
        ),
        (
            "frequency at ξ_min (Hz)",
            range(points.iter().map(|p| p.f_hz).collect(), false),
            1,
        ),
    ];
    let height = top + 2.0 * panel_h + gap + 50.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for (title, (lo, hi), which) in panels {
        let y0 = top + which as f64 * (panel_h + gap);
        let y = |v: f64| y0 + panel_h * (hi - v) / (hi - lo);
        let _ = writeln!(svg, "<rect x=\"{left}\" y=\"{y0}\" width=\"{plot_w}\" height=\"{panel_h}\" fill=\"none\" stroke=\"black\"/>");
        let _ = writeln!(svg, "<text x=\"{left}\" y=\"{}\">{title}</text>", y0 - 8.0);
        for k in 0..=4 {
            let v = lo + (hi - lo) * k as f64 / 4.0;
            let _ = writeln!(
                svg,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
                left - 6.0,
                y(v) + 4.0,
                if which == 0 {
                    format!("{v:.4}")
                } else {
                    format!("{v:.0}")
                }
            );
        }
        if which == 0 && lo < 0.0 && hi > 0.0 {
            let _ = writeln!(
                svg,
                "<line x1=\"{left}\" x2=\"{}\" y1=\"{y0z}\" y2=\"{y0z}\" stroke=\"gray\"/>",
                left + plot_w,
                y0z = y(0.0)
            );
        }
        for s in [entry.straight_m, entry.straight_m + entry.spiral_m] {
            let _ = writeln!(svg, "<line x1=\"{xs}\" x2=\"{xs}\" y1=\"{y0}\" y2=\"{}\" stroke=\"gray\" stroke-dasharray=\"4 3\"/>", y0 + panel_h, xs = x(s));
        }
        let path: Vec<String> = points
            .iter()
            .map(|p| {
                format!(
                    "{:.2},{:.2}",
                    x(p.s_m),
                    y(if which == 0 { p.xi_min } else { p.f_hz })
                )
            })
            .collect();
        let _ = writeln!(
            svg,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"1.5\"/>",
            path.join(" ")
        );
        for p in points {
            let v = if which == 0 { p.xi_min } else { p.f_hz };
            let _ = writeln!(
                svg,
                "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"2.5\" fill=\"#c0392b\"/>",
                x(p.s_m),
                y(v)
            );
        }
    }
    let axis_y = top + 2.0 * panel_h + gap;
    for k in 0..=5 {
        let s = x_max * k as f64 / 5.0;
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{s:.0}</text>",
            x(s),
            axis_y + 16.0
        );
    }
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">distance (m): straight (R = {:.0} km), spiral {:.0} m (cant 0 → {:.0} mm), curve R = {:.0} m, {:.0} km/h</text>\n</svg>",
        left + plot_w / 2.0,
        axis_y + 36.0,
        entry.straight_radius_m / 1e3,
        entry.spiral_m,
        entry.cant_m * 1e3,
        entry.radius_m,
        entry.speed_mps * 3.6
    );
    svg
}
