//! SVG plots of the effective damping ratio ξ against frequency f, one panel per case (the
//! style of the paper's Figs. 5–7 and 10), drawn with the `plotters` crate's SVG backend:
//! axes with ticks and units, the stability limit ξ = 0 dashed, a legend, stable modes as small
//! blue dots and unstable ones (ξ below the threshold) as larger red dots.
//!
//! Every mode inside the frequency window is one `<circle>` element, in the order of the
//! panel's modes (the HTML report attaches its hover to them by that order); the legend's
//! markers are squares, so the circles are the modes and nothing else.

use plotters::prelude::*;

/// One panel: a title and its modes (frequency Hz, ξ, unstable).
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// (f, ξ, unstable) of each mode.
    pub modes: Vec<(f64, f64, bool)>,
}

/// Width of one panel (px).
pub const PANEL_WIDTH_PX: u32 = 440;
/// Height of one panel (px).
pub const PANEL_HEIGHT_PX: u32 = 300;
/// The least half-range of the ξ axis.
pub const MIN_DAMPING_LIMIT: f64 = 0.005;

const STABLE: RGBColor = RGBColor(0x22, 0x33, 0x66);
const UNSTABLE: RGBColor = RGBColor(0xcc, 0x00, 0x00);

/// The half-range ξ_lim of the ξ axis: 1.5 × the largest |ξ| of the unstable modes of all
/// panels, at least 1.5 × [`MIN_DAMPING_LIMIT`]; ξ is shown clipped to [−ξ_lim, +ξ_lim] so
/// that the unstable modes stand out against the many well-damped ones.
pub fn damping_limit(panels: &[Panel]) -> f64 {
    1.5 * panels
        .iter()
        .flat_map(|p| p.modes.iter().filter(|m| m.2).map(|m| m.1.abs()))
        .filter(|x| x.is_finite())
        .fold(MIN_DAMPING_LIMIT, f64::max)
}

/// Panels of ξ against f in a grid of `columns` (each [`PANEL_WIDTH_PX`] ×
/// [`PANEL_HEIGHT_PX`]), f over [f_min_hz, f_max_hz], ξ clipped to ±[`damping_limit`].
/// Modes outside the window or with a non-finite f or ξ are left out. A drawing failure (not
/// expected for finite ranges) gives an SVG that says so in its text.
pub fn damping_panels_svg(
    panels: &[Panel],
    columns: usize,
    f_min_hz: f64,
    f_max_hz: f64,
) -> String {
    damping_panels_svg_sized(
        panels,
        columns,
        f_min_hz,
        f_max_hz,
        (PANEL_WIDTH_PX, PANEL_HEIGHT_PX),
    )
}

/// [`damping_panels_svg`] with panels of `panel_px` (width, height) pixels.
pub fn damping_panels_svg_sized(
    panels: &[Panel],
    columns: usize,
    f_min_hz: f64,
    f_max_hz: f64,
    panel_px: (u32, u32),
) -> String {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let size = (panel_px.0 * columns as u32, panel_px.1 * rows as u32);
    let mut svg = String::new();
    let drawn = draw_panels(&mut svg, size, panels, (rows, columns), f_min_hz, f_max_hz);
    match drawn {
        Ok(()) => svg,
        Err(e) => error_svg(size, &format!("damping plot failed: {e}")),
    }
}

/// Whether a mode (f, ξ) is drawn in the window [f_min_hz, f_max_hz]: f and ξ finite, f
/// inside (the order of the drawn modes is the order of the `<circle>` elements).
pub fn drawn(frequency_hz: f64, damping_ratio: f64, f_min_hz: f64, f_max_hz: f64) -> bool {
    frequency_hz.is_finite()
        && damping_ratio.is_finite()
        && (f_min_hz..=f_max_hz).contains(&frequency_hz)
}

/// An SVG of `size` that carries `message` as its only text.
pub fn error_svg(size: (u32, u32), message: &str) -> String {
    let escaped = message
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\"><text x=\"10\" y=\"20\">{escaped}</text></svg>\n",
        size.0, size.1
    )
}

fn draw_panels(
    svg: &mut String,
    size: (u32, u32),
    panels: &[Panel],
    grid: (usize, usize),
    f_min_hz: f64,
    f_max_hz: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let (f_lo, f_hi) = if f_max_hz > f_min_hz && f_min_hz.is_finite() && f_max_hz.is_finite() {
        (f_min_hz, f_max_hz)
    } else {
        return Err(format!("empty frequency window {f_min_hz}–{f_max_hz} Hz").into());
    };
    let limit = damping_limit(panels);
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    for (panel, area) in panels.iter().zip(root.split_evenly(grid)) {
        let mut chart = ChartBuilder::on(&area)
            .caption(&panel.title, ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(62)
            .build_cartesian_2d(f_lo..f_hi, -limit..limit)?;
        chart
            .configure_mesh()
            .x_desc("frequency f (Hz)")
            .y_desc("damping ratio ξ (–)")
            .x_labels(7)
            .y_labels(7)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.3}"))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        chart.draw_series(DashedLineSeries::new(
            [(f_lo, 0.0), (f_hi, 0.0)],
            4,
            4,
            BLACK.mix(0.5).stroke_width(1),
        ))?;
        let inside = panel
            .modes
            .iter()
            .filter(|&&(f, xi, _)| drawn(f, xi, f_lo, f_hi));
        chart.draw_series(inside.map(|&(f, xi, unstable)| {
            let (colour, radius) = if unstable { (UNSTABLE, 4) } else { (STABLE, 2) };
            Circle::new((f, xi.clamp(-limit, limit)), radius, colour.filled())
        }))?;
        for (label, colour) in [("stable", STABLE), ("unstable (ξ < 0)", UNSTABLE)] {
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 8, y + 4)], colour.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(modes: Vec<(f64, f64, bool)>) -> Panel {
        Panel {
            title: "test <&> panel".to_string(),
            modes,
        }
    }

    #[test]
    fn one_circle_per_mode_inside_the_window_and_axes_with_units() {
        let modes = vec![
            (100.0, 0.02, false),
            (450.0, -0.001, true),
            (2000.0, 0.01, false), // outside the window
            (f64::NAN, 0.01, false),
            (700.0, 0.5, false), // clipped, still drawn
        ];
        let svg = damping_panels_svg(&[panel(modes)], 1, 50.0, 1200.0);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<circle").count(), 3, "{svg}");
        assert!(svg.contains("frequency f (Hz)") && svg.contains("damping ratio ξ (–)"));
        assert!(svg.contains("test &lt;&amp;&gt; panel"), "title escaped");
        assert!(svg.contains("unstable (ξ &lt; 0)") || svg.contains("unstable (ξ < 0)"));
        // Ticks of the frequency axis: 200, 400, … Hz appear as labels.
        assert!(svg.contains(">\n200\n<"), "{svg}");
    }

    #[test]
    fn the_damping_axis_scales_with_the_unstable_modes() {
        let quiet = [panel(vec![(100.0, 0.3, false)])];
        assert_eq!(damping_limit(&quiet), 1.5 * MIN_DAMPING_LIMIT);
        let loud = [panel(vec![(100.0, -0.02, true), (200.0, 0.001, false)])];
        assert!((damping_limit(&loud) - 0.03).abs() < 1e-15);
    }

    #[test]
    fn an_empty_window_is_said_in_the_svg_not_a_panic() {
        let svg = damping_panels_svg(&[panel(vec![(100.0, 0.0, false)])], 2, 500.0, 500.0);
        assert!(svg.contains("damping plot failed: empty frequency window"));
    }
}
