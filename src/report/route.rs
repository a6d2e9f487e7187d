//! The page of `corrugation route --html`: a line's curves ranked by corrugation risk.
//!
//! - the table of curves, most at risk first (least ξ_min first; rows with an error last),
//!   each row coloured by its margin (red: unstable, the deeper the larger the margin; green:
//!   stable, the paler the closer to the limit);
//! - ξ_min per curve (bars, the stability limit ξ = 0 dashed);
//! - the corrugation wavelength against speed: a curve's unstable frequency f stays as the
//!   speed changes (it is a structural mode of the wheelset–track system) while the wavelength
//!   λ = v/f moves, so each curve's line λ(v) = v/f tells which wavelength to look for in the
//!   field at each speed; its own speed is marked.

use plotters::prelude::*;
use serde::Serialize;

use super::sections::{section, styled_table};
use super::{escape, num, opt_num, page as html_page};
use crate::error::Result;
use crate::stability::plot::error_svg;

/// One curve of a line as the route page shows it (plain data, filled by `route`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RouteRowView {
    /// The curve's name.
    pub name: String,
    /// Radius (m).
    pub radius_m: f64,
    /// Cant (mm).
    pub cant_mm: f64,
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// The verdict's rail prone to corrugation ("high"/"low"); `None`: stable (or failed).
    pub prone_rail: Option<String>,
    /// Frequency of the least-damped mode (Hz).
    pub frequency_hz: Option<f64>,
    /// Corrugation wavelength v/f of that mode (m).
    pub wavelength_m: Option<f64>,
    /// Least damping ratio ξ_min in the band.
    pub min_damping_ratio: Option<f64>,
    /// The verdict's margin: how far ξ_min is from 0 (≥ 0).
    pub margin: Option<f64>,
    /// Why the curve has no result, if it has none.
    pub error: Option<String>,
}

impl RouteRowView {
    fn failed(&self) -> bool {
        self.error.is_some() || self.min_damping_ratio.is_none_or(|x| !x.is_finite())
    }

    fn unstable(&self) -> bool {
        !self.failed() && self.prone_rail.is_some()
    }
}

/// Size of each route plot (px).
pub const ROUTE_PLOT_PX: (u32, u32) = (900, 360);

/// The rows most at risk first: ascending ξ_min, failed rows last in their given order.
pub fn ranked(rows: &[RouteRowView]) -> Vec<&RouteRowView> {
    let mut ranked: Vec<&RouteRowView> = rows.iter().collect();
    ranked.sort_by(|a, b| match (a.failed(), b.failed()) {
        (false, false) => a
            .min_damping_ratio
            .unwrap_or(0.0)
            .total_cmp(&b.min_damping_ratio.unwrap_or(0.0)),
        (x, y) => x.cmp(&y),
    });
    ranked
}

/// The row's background: red for unstable (opacity 0.15 + 0.6 · margin / largest unstable
/// margin), green for stable (0.1 + 0.5 · margin / largest stable margin), grey on error.
fn colour(row: &RouteRowView, largest: (f64, f64)) -> String {
    let margin = row.margin.unwrap_or(0.0).abs();
    if row.failed() {
        "rgba(128,128,128,0.2)".to_string()
    } else if row.unstable() {
        format!(
            "rgba(204,0,0,{:.2})",
            0.15 + 0.6 * margin / largest.0.max(1e-12)
        )
    } else {
        format!(
            "rgba(0,150,60,{:.2})",
            0.1 + 0.5 * margin / largest.1.max(1e-12)
        )
    }
}

#[derive(Serialize)]
struct RouteData<'a> {
    kind: &'static str,
    rows: &'a [RouteRowView],
}

/// The route page of `rows` under `title` (the line's name or file).
pub fn page(rows: &[RouteRowView], title: &str) -> Result<String> {
    let ranked = ranked(rows);
    let largest = rows
        .iter()
        .filter(|r| !r.failed())
        .fold((0.0f64, 0.0f64), |acc, r| {
            let m = r.margin.unwrap_or(0.0).abs();
            if r.unstable() {
                (acc.0.max(m), acc.1)
            } else {
                (acc.0, acc.1.max(m))
            }
        });
    let table_rows: Vec<Vec<String>> = ranked
        .iter()
        .enumerate()
        .map(|(i, r)| {
            vec![
                (i + 1).to_string(),
                escape(&r.name),
                num(r.radius_m, 0),
                num(r.cant_mm, 0),
                num(r.speed_kmh, 1),
                if r.failed() {
                    "–".into()
                } else if r.unstable() {
                    format!(
                        "unstable: {} rail",
                        escape(r.prone_rail.as_deref().unwrap_or("?"))
                    )
                } else {
                    "stable".into()
                },
                opt_num(r.frequency_hz, 1),
                opt_num(r.wavelength_m.map(|w| w * 1e3), 1),
                r.min_damping_ratio
                    .map_or("–".into(), crate::run::verdict::format_damping_ratio),
                r.margin
                    .map_or("–".into(), crate::run::verdict::format_damping_ratio),
                escape(r.error.as_deref().unwrap_or("")),
            ]
        })
        .collect();
    let styles: Vec<String> = ranked
        .iter()
        .map(|r| format!("background:{}", colour(r, largest)))
        .collect();
    let table_html = styled_table(
        "route-table",
        &[
            "rank",
            "curve",
            "R (m)",
            "cant (mm)",
            "v (km/h)",
            "verdict",
            "f (Hz)",
            "λ = v/f (mm)",
            "ξ_min",
            "margin",
            "error",
        ],
        &table_rows,
        &styles,
    );
    let n_unstable = rows.iter().filter(|r| r.unstable()).count();
    let n_failed = rows.iter().filter(|r| r.failed()).count();
    let summary = format!(
        "<div class=\"verdict {}\"><p id=\"route-summary\"><span id=\"n-curves\">{}</span> curves: <span id=\"n-unstable\">{n_unstable}</span> prone to corrugation, {} stable, {n_failed} without a result. Most at risk: {}.</p></div>\n",
        if n_unstable > 0 { "unstable" } else { "stable" },
        rows.len(),
        rows.len() - n_unstable - n_failed,
        ranked
            .first()
            .filter(|r| !r.failed())
            .map_or("–".to_string(), |r| escape(&r.name))
    );
    let body = format!(
        "<header><h1>{}</h1></header>\n<main>\n{summary}{}{}{}</main>\n<footer>Written by corrugation {}; self-contained, works offline.</footer>",
        escape(title),
        section("curves", "Curves by corrugation risk", &table_html),
        section(
            "damping",
            "Least damping ratio per curve",
            &format!("<div class=\"plot\" id=\"route-damping\">{}</div>\n", damping_svg(&ranked))
        ),
        section(
            "wavelengths",
            "Corrugation wavelength against speed",
            &format!(
                "<div class=\"plot\" id=\"route-wavelength\">{}</div>\n<p class=\"note\">The least-damped mode's frequency f is a property of the wheelset–track system and stays when the speed changes; the wavelength λ = v/f moves with the speed. Each line is one curve; the dot is its own speed.</p>\n",
                wavelength_svg(&ranked)
            )
        ),
        env!("CARGO_PKG_VERSION")
    );
    html_page(
        title,
        &body,
        &RouteData {
            kind: "route",
            rows,
        },
    )
}

fn damping_svg(rows: &[&RouteRowView]) -> String {
    let mut svg = String::new();
    match draw_damping(&mut svg, rows) {
        Ok(()) => svg,
        Err(e) => error_svg(ROUTE_PLOT_PX, &format!("damping plot failed: {e}")),
    }
}

fn draw_damping(
    svg: &mut String,
    rows: &[&RouteRowView],
) -> Result<(), Box<dyn std::error::Error>> {
    let values: Vec<(usize, f64, bool)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| !r.failed())
        .map(|(i, r)| (i, r.min_damping_ratio.unwrap_or(0.0), r.unstable()))
        .collect();
    let limit = 1.2 * values.iter().map(|v| v.1.abs()).fold(1e-4, f64::max);
    let n = rows.len().max(1) as f64;
    let root = SVGBackend::with_string(svg, ROUTE_PLOT_PX).into_drawing_area();
    root.fill(&WHITE)?;
    let names: Vec<String> = rows.iter().map(|r| r.name.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .margin(12)
        .x_label_area_size(60)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n - 0.5, -limit..limit)?;
    chart
        .configure_mesh()
        .x_desc("curve (most at risk first)")
        .y_desc("least damping ratio ξ_min (–)")
        .x_labels(rows.len().max(1))
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                names.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|v| format!("{v:.4}"))
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14))
        .draw()?;
    chart.draw_series(values.iter().map(|&(i, xi, unstable)| {
        let colour = if unstable {
            RGBColor(0xcc, 0, 0)
        } else {
            RGBColor(0, 0x96, 0x3c)
        };
        let x = i as f64;
        Rectangle::new([(x - 0.35, 0.0), (x + 0.35, xi)], colour.filled())
    }))?;
    chart.draw_series(DashedLineSeries::new(
        [(-0.5, 0.0), (n - 0.5, 0.0)],
        4,
        4,
        BLACK.mix(0.6).stroke_width(1),
    ))?;
    root.present()?;
    Ok(())
}

fn wavelength_svg(rows: &[&RouteRowView]) -> String {
    let mut svg = String::new();
    match draw_wavelength(&mut svg, rows) {
        Ok(()) => svg,
        Err(e) => error_svg(ROUTE_PLOT_PX, &format!("wavelength plot failed: {e}")),
    }
}

/// λ(v) = v/f (mm, v in km/h / 3.6) from 0.5 to 1.5 times the largest speed.
fn draw_wavelength(
    svg: &mut String,
    rows: &[&RouteRowView],
) -> Result<(), Box<dyn std::error::Error>> {
    let curves: Vec<(&str, f64, f64, bool)> = rows
        .iter()
        .filter(|r| !r.failed())
        .filter_map(|r| {
            let f = r.frequency_hz.filter(|f| f.is_finite() && *f > 0.0)?;
            Some((r.name.as_str(), f, r.speed_kmh, r.unstable()))
        })
        .collect();
    let v_max = 1.5 * curves.iter().map(|c| c.2).fold(10.0, f64::max);
    let v_min = 0.0;
    let lambda_mm = |v_kmh: f64, f: f64| v_kmh / 3.6 / f * 1e3;
    let l_max = 1.1
        * curves
            .iter()
            .map(|c| lambda_mm(v_max, c.1))
            .fold(1.0, f64::max);
    let root = SVGBackend::with_string(svg, ROUTE_PLOT_PX).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(v_min..v_max, 0.0..l_max)?;
    chart
        .configure_mesh()
        .x_desc("speed v (km/h)")
        .y_desc("wavelength λ = v/f (mm)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()?;
    for (k, &(name, f, v, unstable)) in curves.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let style = if unstable {
            colour.stroke_width(2)
        } else {
            colour.mix(0.5).stroke_width(1)
        };
        chart
            .draw_series(LineSeries::new(
                [(v_min, lambda_mm(v_min, f)), (v_max, lambda_mm(v_max, f))],
                style,
            ))?
            .label(format!(
                "{name} ({f:.0} Hz{})",
                if unstable { ", unstable" } else { "" }
            ))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        chart.draw_series(std::iter::once(Circle::new(
            (v, lambda_mm(v, f)),
            4,
            colour.filled(),
        )))?;
    }
    if !curves.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 11))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, xi: Option<f64>, rail: Option<&str>, error: Option<&str>) -> RouteRowView {
        RouteRowView {
            name: name.to_string(),
            radius_m: 300.0,
            cant_mm: 100.0,
            speed_kmh: 70.0,
            prone_rail: rail.map(str::to_string),
            frequency_hz: xi.map(|_| 500.0),
            wavelength_m: xi.map(|_| 70.0 / 3.6 / 500.0),
            min_damping_ratio: xi,
            margin: xi.map(f64::abs),
            error: error.map(str::to_string),
        }
    }

    #[test]
    fn curves_are_ranked_by_least_damping_and_failures_go_last() {
        let rows = [
            row("calm", Some(0.01), None, None),
            row("broken", None, None, Some("bad radius")),
            row("worst", Some(-0.004), Some("low"), None),
            row("bad", Some(-0.001), Some("high"), None),
        ];
        let names: Vec<&str> = ranked(&rows).iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["worst", "bad", "calm", "broken"]);
        let html = page(&rows, "test line").unwrap();
        assert!(html.contains("<span id=\"n-unstable\">2</span>"));
        assert!(html.contains("Most at risk: worst."));
        assert!(html.contains("bad radius"));
        // The deepest unstable row is the reddest.
        assert!(html.contains("<tr style=\"background:rgba(204,0,0,0.75)\"><td>1</td><td>worst"));
    }
}
