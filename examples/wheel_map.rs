//! The least stable mode of the paper's Fig. 4 point over the wheel's web dish × web thickness:
//! the study from which the `paper` wheel's dish and web are identified (docs/wheelset.md,
//! docs/paper-comparison.md), and a map of how the wheel's web decides the verdict.
//!
//! `cargo run --release --example wheel_map [-- --dish-mm -40,-20,0,20,40] [--web-mm 30,45,60]
//! [--hub-extra-mm 10] [--quick] [--out DIR]`
//!
//! Each grid point is the default configuration with `[wheelset.wheel] dish_m`,
//! `web_thickness_rim_m = web` and `web_thickness_hub_m = web + hub_extra` (the web thickens
//! toward the hub, as on drawings of 840 mm wheels), analysed at Fig. 4 (δ 37.02° / 1.53°,
//! α = 0, μ 0.4, normal forces from the equilibrium). Written: `wheel_map.csv` (one row per
//! point: the least-damped mode in the band, its shares, and the mode nearest the paper's
//! 500 Hz among the unstable ones) and `wheel_map.svg` (ξ_min coloured, its frequency written in
//! each cell). Printed, the identification of docs/wheelset.md: at each web the dish of least
//! ξ (an unstable mode with ≥ 5 % of its energy in the low rail), and of those the web whose
//! frequency is nearest the paper's 500 Hz; the CSV's distance to the paper's Fig. 4 is
//! √((f/500 − 1)² + ((ξ + 0.026)/0.026)²).

#[path = "common/study.rs"]
mod study;

use std::fmt::Write as _;

use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport};

/// The paper's Fig. 4 result (FACTS.md).
const PAPER_FREQUENCY_HZ: f64 = 500.0;
const PAPER_DAMPING_RATIO: f64 = -0.026;

fn list(args: &[String], flag: &str, default: &[f64]) -> Vec<f64> {
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1))
        .map(|v| {
            v.split(',')
                .map(|x| x.trim().parse().expect("a number list"))
                .collect()
        })
        .unwrap_or_else(|| default.to_vec())
}

/// One grid point's result.
struct Cell {
    dish_mm: f64,
    web_mm: f64,
    report: StabilityReport,
}

impl Cell {
    fn least(&self) -> &corrugation::stability::ModeReport {
        self.report
            .modes
            .iter()
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
            .expect("a mode in the band")
    }

    fn share(&self, name: &str) -> f64 {
        self.least()
            .component_shares
            .get(name)
            .copied()
            .unwrap_or(0.0)
    }

    /// Distance to the paper's Fig. 4 result, infinite when the low rail takes < 5 %.
    fn distance(&self) -> f64 {
        let m = self.least();
        if self.share("low rail") < 0.05 || !m.unstable {
            return f64::INFINITY;
        }
        ((m.frequency_hz / PAPER_FREQUENCY_HZ - 1.0).powi(2)
            + ((m.damping_ratio - PAPER_DAMPING_RATIO) / PAPER_DAMPING_RATIO).powi(2))
        .sqrt()
    }
}

fn config_for(
    base: &StabilityConfig,
    dish_mm: f64,
    web_mm: f64,
    hub_extra_mm: f64,
) -> StabilityConfig {
    let toml = format!(
        "[wheelset.wheel]\ndish_m = {}\nweb_thickness_rim_m = {}\nweb_thickness_hub_m = {}\n",
        dish_mm * 1e-3,
        web_mm * 1e-3,
        (web_mm + hub_extra_mm) * 1e-3
    );
    let mut config = StabilityConfig::from_toml_str(&toml).expect("a valid wheel");
    config.track = base.track.clone();
    config.rail_mesh = base.rail_mesh.clone();
    config.solver = base.solver.clone();
    config.wheelset.n_theta = base.wheelset.n_theta;
    config.wheelset.element_size_m = base.wheelset.element_size_m;
    config.wheelset.axle_element_length_m = base.wheelset.axle_element_length_m;
    config
}

fn svg(cells: &[Cell], dishes: &[f64], webs: &[f64]) -> String {
    let (w, h, left, top) = (90.0, 50.0, 90.0, 40.0);
    let width = left + w * dishes.len() as f64 + 20.0;
    let height = top + h * webs.len() as f64 + 60.0;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n\
         <text x=\"{left}\" y=\"20\" font-size=\"13\">Fig. 4: least ξ (colour) and its frequency, \
         over web dish × web thickness at the rim</text>\n"
    );
    for cell in cells {
        let i = dishes.iter().position(|&d| d == cell.dish_mm).unwrap_or(0) as f64;
        let j = webs.iter().position(|&t| t == cell.web_mm).unwrap_or(0) as f64;
        let m = cell.least();
        // Red for unstable (full at ξ ≤ −0.03), blue for stable (full at ξ ≥ 0.01).
        let (r, g, b) = if m.damping_ratio < 0.0 {
            let t = (-m.damping_ratio / 0.03).min(1.0);
            (255.0, 255.0 * (1.0 - t), 255.0 * (1.0 - t))
        } else {
            let t = (m.damping_ratio / 0.01).min(1.0);
            (255.0 * (1.0 - t), 255.0 * (1.0 - t), 255.0)
        };
        let (x, y) = (left + w * i, top + h * j);
        let _ = writeln!(
            s,
            "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"rgb({r:.0},{g:.0},{b:.0})\" \
             stroke=\"#444\"/>\n<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{:.0} Hz</text>\n\
             <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">ξ {:.4}</text>",
            x + w / 2.0,
            y + 20.0,
            m.frequency_hz,
            x + w / 2.0,
            y + 36.0,
            m.damping_ratio
        );
    }
    for (i, d) in dishes.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{d:+.0}</text>",
            left + w * (i as f64 + 0.5),
            top + h * webs.len() as f64 + 16.0
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">dish (mm; + hub toward the field side)</text>",
        left + w * dishes.len() as f64 / 2.0,
        top + h * webs.len() as f64 + 34.0
    );
    for (j, t) in webs.iter().enumerate() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">web {t:.0} mm</text>",
            left - 6.0,
            top + h * (j as f64 + 0.5) + 4.0
        );
    }
    s.push_str("</svg>\n");
    s
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dishes = list(&args, "--dish-mm", &[-40.0, -20.0, 0.0, 20.0, 40.0]);
    let webs = list(&args, "--web-mm", &[30.0, 45.0, 60.0]);
    let hub_extra = list(&args, "--hub-extra-mm", &[10.0])[0];
    let base = if args.iter().any(|a| a == "--quick") {
        study::quick_config()
    } else {
        StabilityConfig::default()
    };
    let out = study::out_dir(&args, "wheel_map");
    std::fs::create_dir_all(&out).expect("output directory");
    let op = OperatingPoint::paper_fig4();
    let mut cells = Vec::new();
    let mut csv = String::from(
        "dish_mm,web_rim_mm,web_hub_mm,n_unstable,min_damping_ratio,frequency_at_min_hz,\
         low_rail_share,high_rail_share,low_wheel_share,high_wheel_share,distance_to_paper\n",
    );
    for &web in &webs {
        for &dish in &dishes {
            let config = config_for(&base, dish, web, hub_extra);
            let t = std::time::Instant::now();
            let report = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
                .and_then(|p| p.analyse(&op.with_mu(config.mu)))
                .unwrap_or_else(|e| panic!("dish {dish} mm, web {web} mm: {e}"));
            let cell = Cell {
                dish_mm: dish,
                web_mm: web,
                report,
            };
            let m = cell.least();
            let row = format!(
                "{dish},{web},{},{},{:.6},{:.2},{:.4},{:.4},{:.4},{:.4},{:.4}",
                web + hub_extra,
                cell.report.n_unstable,
                m.damping_ratio,
                m.frequency_hz,
                cell.share("low rail"),
                cell.share("high rail"),
                cell.share("low wheel"),
                cell.share("high wheel"),
                cell.distance()
            );
            eprintln!("{row}  ({:.0} s)", t.elapsed().as_secs_f64());
            csv.push_str(&row);
            csv.push('\n');
            std::fs::write(out.join("wheel_map.csv"), &csv).expect("write the CSV");
            cells.push(cell);
        }
    }
    std::fs::write(out.join("wheel_map.svg"), svg(&cells, &dishes, &webs)).expect("write the SVG");
    // The identification (docs/wheelset.md): at each web thickness the dish whose mode is least
    // damped (an unstable mode with ≥ 5 % of its energy in the low rail); of those, the web
    // whose frequency is nearest the paper's 500 Hz.
    let least_per_web: Vec<&Cell> = webs
        .iter()
        .filter_map(|&web| {
            cells
                .iter()
                .filter(|c| c.web_mm == web && c.distance().is_finite())
                .min_by(|a, b| a.least().damping_ratio.total_cmp(&b.least().damping_ratio))
        })
        .collect();
    match least_per_web.iter().min_by(|a, b| {
        let off = |c: &Cell| (c.least().frequency_hz - PAPER_FREQUENCY_HZ).abs();
        off(a).total_cmp(&off(b))
    }) {
        Some(c) => {
            let m = c.least();
            println!(
                "identified: web {:.0}/{:.0} mm (frequency nearest {PAPER_FREQUENCY_HZ} Hz), dish {:+.0} mm \
                 (least ξ at that web): {:.1} Hz, ξ {:.5}, low rail {:.0} %; nearest to the paper in \
                 both: distance {:.3}",
                c.web_mm,
                c.web_mm + hub_extra,
                c.dish_mm,
                m.frequency_hz,
                m.damping_ratio,
                100.0 * c.share("low rail"),
                c.distance()
            );
        }
        None => {
            println!("no grid point has an unstable least-damped mode with ≥ 5 % in the low rail")
        }
    }
    println!("wrote {}", out.display());
}
