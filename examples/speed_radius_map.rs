//! Corrugation propensity over curve radius × speed, through the curving front end: for each
//! (R, v) the vehicle's quasi-static curving gives the leading wheelset's operating point
//! (contact angles, normal forces, creep-force directions and saturation of both wheels), and
//! the stability model its modes. The map shows the least effective damping ratio ξ with the
//! unstable region (some ξ < −1e−6) outlined.
//!
//! `cargo run --release --example speed_radius_map [-- --quick] [--out DIR]`
//!
//! Runs the sweep engine (`corrugation sweep --from-curve radius-m=… speed-kmh=…`, resumable:
//! an interrupted run continues where it stopped) into DIR/speed_radius_map.csv, then writes
//! DIR/speed_radius_map.svg and prints the map as a table. DIR defaults to
//! `target/examples-out/speed_radius_map`. Full run: R 200–1000 m in 100 m steps × 40–80 km/h
//! in 10 km/h steps with the default model and 100 mm cant (45 models); `--quick`: a 2 × 2 grid
//! with a 2.4 m track and a coarse wheelset.

use std::fmt::Write as _;

use corrugation::stability::StabilityConfig;
use corrugation::sweep::{parse_specs, run_to_csv, Sweep};

#[path = "common/study.rs"]
mod study;
use study::{out_dir, quick_config};

/// One cell of the map.
#[derive(Debug, Clone)]
struct Cell {
    radius_m: f64,
    speed_kmh: f64,
    n_unstable: usize,
    min_damping_ratio: f64,
    frequency_hz: f64,
    wavelength_m: f64,
    error: String,
}

fn read_cells(path: &std::path::Path) -> Vec<Cell> {
    let mut reader = csv::Reader::from_path(path).expect("read the sweep CSV");
    let header = reader.headers().expect("header").clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let (r, v, n, xi, f, l, e) = (
        col("radius_m"),
        col("speed_kmh"),
        col("n_unstable"),
        col("min_damping_ratio"),
        col("frequency_at_min_hz"),
        col("wavelength_at_min_m"),
        col("error"),
    );
    reader
        .records()
        .map(|rec| {
            let rec = rec.expect("CSV row");
            let num = |i: usize| rec[i].parse::<f64>().unwrap_or(f64::NAN);
            Cell {
                radius_m: num(r),
                speed_kmh: num(v),
                n_unstable: rec[n].parse().unwrap_or(0),
                min_damping_ratio: num(xi),
                frequency_hz: num(f),
                wavelength_m: num(l),
                error: rec[e].to_string(),
            }
        })
        .collect()
}

/// Diverging colour: red for ξ < 0, blue for ξ > 0, white at 0; |ξ| scaled by `limit`.
fn colour(xi: f64, limit: f64) -> String {
    if !xi.is_finite() {
        return "#bbbbbb".into();
    }
    let t = (xi.abs() / limit).min(1.0);
    let fade = |full: f64| (255.0 + (full - 255.0) * t).round() as u8;
    let (r, g, b) = if xi < 0.0 {
        (fade(200.0), fade(30.0), fade(30.0))
    } else {
        (fade(40.0), fade(90.0), fade(190.0))
    };
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn heat_map_svg(cells: &[Cell], radii: &[f64], speeds: &[f64], title: &str) -> String {
    let (cw, ch, left, top) = (70.0, 44.0, 80.0, 50.0);
    let (width, height) = (
        (left + cw * radii.len() as f64 + 150.0).max(560.0),
        top + ch * speeds.len() as f64 + 60.0,
    );
    let limit = cells
        .iter()
        .map(|c| c.min_damping_ratio.abs())
        .filter(|x| x.is_finite())
        .fold(1e-4, f64::max);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        svg,
        r#"<rect width="{width}" height="{height}" fill="white"/>"#
    );
    let _ = writeln!(
        svg,
        r#"<text x="{left}" y="20" font-size="13" font-weight="bold">{title}</text>"#
    );
    let x_of = |r: f64| radii.iter().position(|&x| x == r);
    // Speed grows upward: the last speed in the top row.
    let y_of = |v: f64| {
        speeds
            .iter()
            .position(|&x| x == v)
            .map(|k| speeds.len() - 1 - k)
    };
    for c in cells {
        let (Some(i), Some(j)) = (x_of(c.radius_m), y_of(c.speed_kmh)) else {
            continue;
        };
        let (x, y) = (left + cw * i as f64, top + ch * j as f64);
        let fill = if c.error.is_empty() {
            colour(c.min_damping_ratio, limit)
        } else {
            "#bbbbbb".into()
        };
        let _ = writeln!(
            svg,
            r##"<rect x="{x:.1}" y="{y:.1}" width="{cw}" height="{ch}" fill="{fill}" stroke="#888" stroke-width="0.5"/>"##
        );
        let label = if !c.error.is_empty() {
            "n/a".to_string()
        } else {
            let v = c.min_damping_ratio * 1e3;
            format!("{:.2}", if v.abs() < 0.005 { 0.0 } else { v })
        };
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{label}</text>"#,
            x + cw / 2.0,
            y + ch / 2.0 + 4.0
        );
    }
    // Outline the unstable region: the edges between an unstable cell and a stable (or no)
    // neighbour.
    let unstable = |i: isize, j: isize| -> bool {
        if i < 0 || j < 0 || i as usize >= radii.len() || j as usize >= speeds.len() {
            return false;
        }
        cells.iter().any(|c| {
            x_of(c.radius_m) == Some(i as usize)
                && y_of(c.speed_kmh) == Some(j as usize)
                && c.error.is_empty()
                && c.n_unstable > 0
        })
    };
    for i in 0..radii.len() as isize {
        for j in 0..speeds.len() as isize {
            if !unstable(i, j) {
                continue;
            }
            let (x, y) = (left + cw * i as f64, top + ch * j as f64);
            for (di, dj, x1, y1, x2, y2) in [
                (-1, 0, x, y, x, y + ch),
                (1, 0, x + cw, y, x + cw, y + ch),
                (0, -1, x, y, x + cw, y),
                (0, 1, x, y + ch, x + cw, y + ch),
            ] {
                if !unstable(i + di, j + dj) {
                    let _ = writeln!(
                        svg,
                        r#"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="black" stroke-width="2.5"/>"#
                    );
                }
            }
        }
    }
    for (i, r) in radii.iter().enumerate() {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{r}</text>"#,
            left + cw * (i as f64 + 0.5),
            top + ch * speeds.len() as f64 + 16.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">curve radius R (m)</text>"#,
        left + cw * radii.len() as f64 / 2.0,
        top + ch * speeds.len() as f64 + 36.0
    );
    for (k, v) in speeds.iter().enumerate() {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{v}</text>"#,
            left - 8.0,
            top + ch * (speeds.len() - 1 - k) as f64 + ch / 2.0 + 4.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">speed (km/h)</text>"#,
        top + ch * speeds.len() as f64 / 2.0,
        top + ch * speeds.len() as f64 / 2.0
    );
    // Legend.
    let lx = left + cw * radii.len() as f64 + 20.0;
    let _ = writeln!(svg, r#"<text x="{lx}" y="{top}">least ξ × 1000</text>"#);
    for k in 0..=8 {
        let xi = limit * (1.0 - k as f64 / 4.0);
        let y = top + 10.0 + 16.0 * k as f64;
        let _ = writeln!(
            svg,
            r##"<rect x="{lx}" y="{y:.1}" width="18" height="16" fill="{}" stroke="#888" stroke-width="0.5"/><text x="{:.1}" y="{:.1}">{:+.2}</text>"##,
            colour(xi, limit),
            lx + 24.0,
            y + 12.0,
            xi * 1e3
        );
    }
    let y = top + 10.0 + 16.0 * 9.0 + 14.0;
    let _ = writeln!(
        svg,
        r#"<line x1="{lx}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="black" stroke-width="2.5"/><text x="{:.1}" y="{:.1}">unstable</text>"#,
        lx + 18.0,
        lx + 24.0,
        y + 4.0
    );
    svg.push_str("</svg>\n");
    svg
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let dir = out_dir(&args, "speed_radius_map");
    std::fs::create_dir_all(&dir).expect("create the output directory");
    let (config, radius, speed) = if quick {
        (quick_config(), "radius-m=300,800", "speed-kmh=50,70")
    } else {
        (
            StabilityConfig::default(),
            "radius-m=200:1000:100",
            "speed-kmh=40:80:10",
        )
    };
    let specs = parse_specs(&[radius, speed]).expect("parameter specifications");
    let (radii, speeds) = (specs[0].values.clone(), specs[1].values.clone());
    let sweep = Sweep::new(specs, config, true);
    let csv_path = dir.join("speed_radius_map.csv");
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let summary = run_to_csv(&sweep, &csv_path, jobs, true).unwrap_or_else(|e| panic!("{e}"));
    let cells = read_cells(&csv_path);

    let mut table = format!(
        "least ξ × 1000 over R × v (cant {} mm; * unstable; {:?} fidelity, {} m of track)\n{:>9}",
        sweep.base_curve.cant_m * 1e3,
        sweep.config.fidelity,
        sweep.config.track.track_length_m,
        "v \\ R"
    );
    for r in &radii {
        let _ = write!(table, " {r:>9}");
    }
    table.push('\n');
    for v in speeds.iter().rev() {
        let _ = write!(table, "{:>9}", format!("{v} km/h"));
        for r in &radii {
            let cell = cells.iter().find(|c| c.radius_m == *r && c.speed_kmh == *v);
            let text = match cell {
                Some(c) if c.error.is_empty() => format!(
                    "{:.3}{}",
                    if c.min_damping_ratio.abs() < 5e-7 {
                        0.0
                    } else {
                        c.min_damping_ratio * 1e3
                    },
                    if c.n_unstable > 0 { "*" } else { " " }
                ),
                _ => "n/a ".into(),
            };
            let _ = write!(table, " {text:>9}");
        }
        table.push('\n');
    }
    print!("{table}");
    let worst = cells
        .iter()
        .filter(|c| c.error.is_empty())
        .min_by(|a, b| a.min_damping_ratio.total_cmp(&b.min_damping_ratio));
    if let Some(c) = worst {
        println!(
            "least ξ {:.5} at R {} m, {} km/h: {:.1} Hz, corrugation wavelength {:.1} mm",
            c.min_damping_ratio,
            c.radius_m,
            c.speed_kmh,
            c.frequency_hz,
            c.wavelength_m * 1e3
        );
    }
    let svg_path = dir.join("speed_radius_map.svg");
    std::fs::write(
        &svg_path,
        heat_map_svg(
            &cells,
            &radii,
            &speeds,
            "Corrugation propensity: least damping ratio ξ of wheelset and track",
        ),
    )
    .expect("write the SVG");
    println!(
        "{} points ({} resumed, {} models) in {:.1} s; wrote {} and {}",
        summary.points,
        summary.resumed,
        summary.model_builds,
        summary.seconds,
        csv_path.display(),
        svg_path.display()
    );
}
