//! The paper's Fig. 6 study: how the contact angles of the two wheels, as the curving cases of
//! the paper set them (FACTS.md: 6a 2.65°/5.62° … 6i 35.83°/1.54°), change the stability of
//! the leading wheelset and the track, with lateral saturated creep (α = 0) on both wheels.
//! Conclusion to hold the model against: no self-excited vibration on a rail whose contact
//! angle exceeds 8.41°; the unstable modes live on the low rail, where the angle is small.
//!
//! `cargo run --release --example contact_angle_sweep [-- --quick] [--out DIR]`
//!
//! Prints a table and writes `contact_angle_sweep.csv` and `contact_angle_sweep.svg` (ξ
//! against f, one panel per case) into DIR (default `target/examples-out/contact_angle_sweep`).
//! `--quick`: a 2.4 m track, a coarse wheelset and three cases (6a, 6e, 6i), for a smoke test;
//! the full run uses the default model and all nine cases (one model each, in parallel).

use std::fmt::Write as _;

use corrugation::stability::plot::{damping_panels_svg, Panel};
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport};
use rayon::prelude::*;

/// (label, δ high, δ low, the paper's result).
const FIG6: [(&str, f64, f64, &str); 9] = [
    ("6a", 2.65, 5.62, "one unstable mode"),
    ("6b", 3.01, 4.63, "—"),
    ("6c", 3.44, 4.25, "—"),
    ("6d", 4.56, 3.21, "—"),
    ("6e", 6.63, 2.56, "six, least 504.33 Hz ξ −0.02119"),
    (
        "6f",
        8.41,
        2.42,
        "two: 505.66 Hz −0.01778; 517.20 Hz −0.01781",
    ),
    ("6g", 15.21, 1.63, "two (low rail)"),
    ("6h", 22.40, 1.51, "two (low rail)"),
    ("6i", 35.83, 1.54, "two (low rail)"),
];

#[path = "common/study.rs"]
mod study;
use study::{out_dir, quick_config};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let dir = out_dir(&args, "contact_angle_sweep");
    std::fs::create_dir_all(&dir).expect("create the output directory");
    let config = if quick {
        quick_config()
    } else {
        StabilityConfig::default()
    };
    let cases: Vec<_> = FIG6
        .iter()
        .filter(|c| !quick || ["6a", "6e", "6i"].contains(&c.0))
        .collect();
    let started = std::time::Instant::now();
    let reports: Vec<StabilityReport> = cases
        .par_iter()
        .map(|&&(label, high, low, _)| {
            let mut op = OperatingPoint::paper_fig4();
            op.high.contact_angle_rad = f64::to_radians(high);
            op.low.contact_angle_rad = f64::to_radians(low);
            let t = std::time::Instant::now();
            let report = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
                .and_then(|p| p.analyse(&op.with_mu(config.mu)))
                .unwrap_or_else(|e| panic!("Fig. {label}: {e}"));
            eprintln!("Fig. {label}: {:.1} s", t.elapsed().as_secs_f64());
            report
        })
        .collect();

    let mut table = format!(
        "Fig. 6 (α = 0, μ {}): {:?} fidelity, {} m of track, band {}–{} Hz\n{:<4} {:>7} {:>7} {:>8} {:>8} {:>4} {:>10} {:>9} {:>8} {:>6}  paper\n",
        config.mu, config.fidelity, config.track.track_length_m, config.solver.f_min_hz,
        config.solver.f_max_hz, "case", "δ high", "δ low", "N hi kN", "N lo kN", "unst",
        "least ξ", "f Hz", "λ mm", "low %"
    );
    let mut csv = String::from("case,contact_angle_high_deg,contact_angle_low_deg,normal_force_high_n,normal_force_low_n,n_unstable,min_damping_ratio,frequency_at_min_hz,wavelength_at_min_m,low_rail_share_at_min,high_rail_share_at_min\n");
    let mut panels = Vec::new();
    for (&&(label, high, low, paper), r) in cases.iter().zip(&reports) {
        let (n_high, n_low) = (
            r.contacts[0].input.normal_force_n,
            r.contacts[1].input.normal_force_n,
        );
        let _ = writeln!(
            table,
            "{label:<4} {high:>7.2} {low:>7.2} {:>8.1} {:>8.1} {:>4} {:>10.5} {:>9.1} {:>8.1} {:>6.0}  {paper}",
            n_high / 1e3,
            n_low / 1e3,
            r.n_unstable,
            r.min_damping_ratio,
            r.frequency_at_min_hz,
            r.wavelength_at_min_m * 1e3,
            r.low_rail_share_at_min * 100.0
        );
        let _ = writeln!(
            csv,
            "{label},{high},{low},{n_high},{n_low},{},{},{},{},{},{}",
            r.n_unstable,
            r.min_damping_ratio,
            r.frequency_at_min_hz,
            r.wavelength_at_min_m,
            r.low_rail_share_at_min,
            r.high_rail_share_at_min
        );
        panels.push(Panel {
            title: format!("Fig. {label}: δ {high:.2}° / {low:.2}°"),
            modes: r
                .modes
                .iter()
                .map(|m| (m.frequency_hz, m.damping_ratio, m.unstable))
                .collect(),
        });
    }
    print!("{table}");
    let csv_path = dir.join("contact_angle_sweep.csv");
    let svg_path = dir.join("contact_angle_sweep.svg");
    std::fs::write(&csv_path, csv).expect("write the CSV");
    std::fs::write(
        &svg_path,
        damping_panels_svg(&panels, 3, config.solver.f_min_hz, config.solver.f_max_hz),
    )
    .expect("write the SVG");
    println!(
        "{} cases in {:.1} s; wrote {} and {}",
        cases.len(),
        started.elapsed().as_secs_f64(),
        csv_path.display(),
        svg_path.display()
    );
}
