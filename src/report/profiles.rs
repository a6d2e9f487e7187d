//! The wheel and rail profiles at each contact, drawn with `plotters` (SVG): one panel per
//! wheel in that wheel's side frame (`corrugation-vehicle`'s profile convention: s lateral,
//! positive toward the field side, from the wheel's tread datum; heights up, h = −z).
//!
//! The rail is placed so that its contact point meets the wheel's: a rail point (s_r, z_r)
//! is drawn at s = s_r − s_rc + s_w, h = −(z_r − z_r(s_rc) + z_w(s_w)), with the wheel's
//! contact at s_w (from the tread datum) and the rail's at s_rc = s_crown + offset (the
//! stability model's [`WheelContact`]). Both axes are in mm at the same scale.

use corrugation_vehicle::Profile;
use plotters::prelude::*;

use crate::stability::contact::WheelContact;
use crate::stability::plot::error_svg;

/// Size of the two-panel SVG (px).
pub const PROFILES_SIZE_PX: (u32, u32) = (900, 340);
/// Lateral window of each panel (mm, from the tread datum).
const S_RANGE_MM: (f64, f64) = (-50.0, 75.0);

/// One contact point to mark: position on the wheel (m from the tread datum) and on the rail
/// (m from the crown), both toward the field side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMark {
    /// Wheel position (m).
    pub wheel_m: f64,
    /// Rail position from the crown (m).
    pub rail_m: f64,
    /// Contact angle (deg), for the label.
    pub angle_deg: f64,
}

impl ContactMark {
    /// The mark of a linearised contact.
    pub fn of(contact: &WheelContact) -> ContactMark {
        ContactMark {
            wheel_m: contact.wheel_offset_m,
            rail_m: contact.rail_offset_m,
            angle_deg: contact.input.contact_angle_deg(),
        }
    }
}

/// The profile panels: `marks[0]` the high wheel's contact points (the first places the
/// rail), `marks[1]` the low wheel's. `rail_crown_m` is the rail crown (s, z) in the rail
/// profile's frame.
pub fn profiles_svg(
    wheel: &Profile,
    rail: &Profile,
    rail_crown_m: (f64, f64),
    marks: [&[ContactMark]; 2],
) -> String {
    let mut svg = String::new();
    match draw(&mut svg, wheel, rail, rail_crown_m, marks) {
        Ok(()) => svg,
        Err(e) => error_svg(PROFILES_SIZE_PX, &format!("profile plot failed: {e}")),
    }
}

/// Points of `profile` as (s, h) in mm, every 0.5 mm, mapped by `place` (m → m).
fn curve(profile: &Profile, place: impl Fn(f64, f64) -> (f64, f64)) -> Vec<(f64, f64)> {
    let (s0, s1) = profile.s_range();
    let n = ((s1 - s0) / 5e-4).ceil().max(2.0) as usize;
    (0..=n)
        .map(|i| {
            let s = s0 + (s1 - s0) * i as f64 / n as f64;
            let (x, z) = place(s, profile.eval(s).0);
            (x * 1e3, -z * 1e3)
        })
        .filter(|(x, h)| {
            x.is_finite() && h.is_finite() && (S_RANGE_MM.0..=S_RANGE_MM.1).contains(x)
        })
        .collect()
}

fn draw(
    svg: &mut String,
    wheel: &Profile,
    rail: &Profile,
    crown: (f64, f64),
    marks: [&[ContactMark]; 2],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(svg, PROFILES_SIZE_PX).into_drawing_area();
    root.fill(&WHITE)?;
    let wheel_colour = RGBColor(0x44, 0x44, 0x44);
    let rail_colour = RGBColor(0x1f, 0x6f, 0xb4);
    let mark_colour = RGBColor(0xcc, 0x00, 0x00);
    for ((side, marks), area) in ["high (outer) wheel", "low (inner) wheel"]
        .iter()
        .zip(marks)
        .zip(root.split_evenly((1, 2)))
    {
        let Some(first) = marks.first() else {
            continue;
        };
        let s_w = first.wheel_m;
        let z_w = wheel
            .eval(s_w.clamp(wheel.s_range().0, wheel.s_range().1))
            .0;
        let s_rc = crown.0 + first.rail_m;
        let z_rc = rail.eval(s_rc.clamp(rail.s_range().0, rail.s_range().1)).0;
        // Equal scales: the plot area is about 360 × 250 px for 125 mm across.
        let h_c = -z_w * 1e3;
        let span = (S_RANGE_MM.1 - S_RANGE_MM.0) * 250.0 / 360.0;
        let (h0, h1) = (h_c - 0.62 * span, h_c + 0.38 * span);
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!("{side}: contact δ {:.2}°", first.angle_deg),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(52)
            .build_cartesian_2d(S_RANGE_MM.0..S_RANGE_MM.1, h0..h1)?;
        chart
            .configure_mesh()
            .x_desc("s (mm, toward the field side, from the tread datum)")
            .y_desc("height (mm)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 13))
            .draw()?;
        let wheel_points = curve(wheel, |s, z| (s, z));
        chart
            .draw_series(LineSeries::new(wheel_points, wheel_colour.stroke_width(2)))?
            .label(format!("wheel {}", wheel.name()))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], wheel_colour.stroke_width(2))
            });
        let rail_points = curve(rail, |s, z| (s - s_rc + s_w, z - z_rc + z_w));
        chart
            .draw_series(LineSeries::new(rail_points, rail_colour.stroke_width(2)))?
            .label(format!("rail {}", rail.name()))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], rail_colour.stroke_width(2))
            });
        chart
            .draw_series(marks.iter().map(|m| {
                let z = wheel
                    .eval(m.wheel_m.clamp(wheel.s_range().0, wheel.s_range().1))
                    .0;
                Cross::new((m.wheel_m * 1e3, -z * 1e3), 6, mark_colour.stroke_width(2))
            }))?
            .label("contact point")
            .legend(move |(x, y)| Cross::new((x + 9, y), 5, mark_colour.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 13))
            .draw()?;
    }
    root.present()?;
    Ok(())
}
