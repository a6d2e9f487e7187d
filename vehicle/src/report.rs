//! Reports for the CLI (`corrugation geometry`, `corrugation curve`): serde structs whose field
//! names are the JSON contract keys of docs/contracts.md §7, human-readable tables, CSV and an SVG plot of
//! the contact angle against the lateral displacement (paper Fig. 5 style).

use crate::curving::CurvingSolution;
use crate::geometry::{RigidContact, Side};
use crate::safety::{wheel_figures, FigureSettings, WheelFigures};
pub use crate::side::Sides;
use crate::wheelset::ContactState;
use serde::Serialize;
use std::fmt::Write;

/// One row of the geometry table (contract keys first, extra keys after).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometryRow {
    pub y_mm: f64,
    pub contact_angle_high_deg: f64,
    pub contact_angle_low_deg: f64,
    pub rolling_radius_high_mm: f64,
    pub rolling_radius_low_mm: f64,
    pub roll_rad: f64,
    pub two_point: bool,
    /// Rolling radius difference high − low (mm).
    pub rolling_radius_difference_mm: f64,
    /// Contact position on the high wheel / rail (mm; wheel from the tread datum, rail from
    /// the crown, both positive toward the field side).
    pub wheel_position_high_mm: f64,
    pub rail_position_high_mm: f64,
    pub wheel_position_low_mm: f64,
    pub rail_position_low_mm: f64,
    /// Second contact point (two-point contact) angle on the high / low side, if any (deg).
    pub second_contact_angle_high_deg: Option<f64>,
    pub second_contact_angle_low_deg: Option<f64>,
}

/// The geometry report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometryReport {
    pub wheel: String,
    pub rail: String,
    pub gauge_mm: f64,
    pub rows: Vec<GeometryRow>,
}

impl GeometryReport {
    /// Builds the report from a sweep.
    pub fn new(wheel: &str, rail: &str, gauge_m: f64, sweep: &[RigidContact]) -> Self {
        let rows = sweep
            .iter()
            .map(|c| {
                let (h, l) = (c.high[0], c.low[0]);
                GeometryRow {
                    y_mm: c.y * 1e3,
                    contact_angle_high_deg: h.contact_angle.to_degrees(),
                    contact_angle_low_deg: l.contact_angle.to_degrees(),
                    rolling_radius_high_mm: h.rolling_radius * 1e3,
                    rolling_radius_low_mm: l.rolling_radius * 1e3,
                    roll_rad: c.roll,
                    two_point: c.two_point(),
                    rolling_radius_difference_mm: (h.rolling_radius - l.rolling_radius) * 1e3,
                    wheel_position_high_mm: h.s_wheel * 1e3,
                    rail_position_high_mm: h.s_rail * 1e3,
                    wheel_position_low_mm: l.s_wheel * 1e3,
                    rail_position_low_mm: l.s_rail * 1e3,
                    second_contact_angle_high_deg: c
                        .high
                        .get(1)
                        .map(|p| p.contact_angle.to_degrees()),
                    second_contact_angle_low_deg: c
                        .low
                        .get(1)
                        .map(|p| p.contact_angle.to_degrees()),
                }
            })
            .collect();
        Self {
            wheel: wheel.into(),
            rail: rail.into(),
            gauge_mm: gauge_m * 1e3,
            rows,
        }
    }

    /// Fixed-width table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "contact geometry: wheel {}, rail {}, gauge {:.1} mm\n{:>8} {:>9} {:>9} {:>10} {:>10} {:>9} {:>11} {}\n",
            self.wheel, self.rail, self.gauge_mm, "y mm", "δhigh °", "δlow °", "r_high mm", "r_low mm",
            "Δr mm", "roll rad", "two-point"
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{:8.2} {:9.3} {:9.3} {:10.3} {:10.3} {:9.3} {:11.3e} {}",
                r.y_mm,
                r.contact_angle_high_deg,
                r.contact_angle_low_deg,
                r.rolling_radius_high_mm,
                r.rolling_radius_low_mm,
                r.rolling_radius_difference_mm,
                r.roll_rad,
                if r.two_point { "yes" } else { "" }
            );
        }
        s
    }

    /// CSV with the contract columns.
    pub fn csv(&self) -> String {
        let mut s = String::from(
            "y_mm,contact_angle_high_deg,contact_angle_low_deg,rolling_radius_high_mm,rolling_radius_low_mm,roll_rad,two_point\n",
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{}",
                r.y_mm,
                r.contact_angle_high_deg,
                r.contact_angle_low_deg,
                r.rolling_radius_high_mm,
                r.rolling_radius_low_mm,
                r.roll_rad,
                r.two_point
            );
        }
        s
    }

    /// SVG plot of both contact angles against y (paper Fig. 5 style), drawn with the
    /// `plotters` SVG backend: axes with ticks and units, one line per wheel, a legend. A
    /// drawing failure gives an SVG that says so in its text.
    pub fn svg(&self) -> String {
        let size = (640, 420);
        let mut s = String::new();
        match self.draw_svg(&mut s, size) {
            Ok(()) => s,
            Err(e) => format!(
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\"><text x=\"10\" y=\"20\">contact angle plot failed: {}</text></svg>\n",
                size.0,
                size.1,
                e.to_string().replace('&', "&amp;").replace('<', "&lt;")
            ),
        }
    }

    fn draw_svg(
        &self,
        out: &mut String,
        size: (u32, u32),
    ) -> Result<(), Box<dyn std::error::Error>> {
        use plotters::prelude::*;
        let ys = self.rows.iter().map(|r| r.y_mm).filter(|y| y.is_finite());
        let x0 = ys.clone().fold(f64::INFINITY, f64::min);
        let x1 = ys.fold(f64::NEG_INFINITY, f64::max);
        let (x0, x1) = if !x0.is_finite() {
            (0.0, 1.0)
        } else if x1 > x0 {
            (x0, x1)
        } else {
            (x0, x0 + 1.0)
        };
        let dmax = self
            .rows
            .iter()
            .flat_map(|r| [r.contact_angle_high_deg, r.contact_angle_low_deg])
            .filter(|d| d.is_finite())
            .fold(1.0f64, f64::max);
        let y1 = (dmax / 10.0).ceil() * 10.0;
        let root = SVGBackend::with_string(out, size).into_drawing_area();
        root.fill(&WHITE)?;
        let title = format!(
            "Contact angle vs lateral displacement ({} / {}, gauge {:.0} mm)",
            self.wheel, self.rail, self.gauge_mm
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, 0.0..y1)?;
        chart
            .configure_mesh()
            .x_desc("lateral displacement y (mm, toward the high rail)")
            .y_desc("contact angle δ (deg)")
            .x_label_formatter(&|v| format!("{v:.1}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .draw()?;
        let high = RGBColor(0xc0, 0x39, 0x2b);
        let low = RGBColor(0x24, 0x71, 0xa3);
        for (label, colour, get) in [
            (
                "high (outer) wheel",
                high,
                (|r: &GeometryRow| r.contact_angle_high_deg) as fn(&GeometryRow) -> f64,
            ),
            ("low (inner) wheel", low, |r: &GeometryRow| {
                r.contact_angle_low_deg
            }),
        ] {
            let points = self
                .rows
                .iter()
                .map(|r| (r.y_mm, get(r)))
                .filter(|(y, d)| y.is_finite() && d.is_finite());
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 13))
            .draw()?;
        root.present()?;
        Ok(())
    }
}

/// Per-contact output (contract keys first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactReport {
    pub contact_angle_deg: f64,
    pub normal_force_n: f64,
    /// Creep force on the wheel in the contact frame: [longitudinal, lateral in the tangent
    /// plane (positive toward the high rail)].
    pub creep_force_n: [f64; 2],
    pub saturation: f64,
    pub traction_angle_deg: f64,
    /// +1: lateral creep force on the wheel toward the high rail; −1 the reverse (docs/contracts.md §3).
    pub lateral_creep_sign: i32,
    /// +1: longitudinal creep force on the wheel forward (direction of travel).
    pub longitudinal_creep_sign: i32,
    pub rolling_radius_mm: f64,
    /// Creepages [longitudinal, lateral, spin (1/m)].
    pub creepage: [f64; 3],
    /// Hertz semi-axes [a (rolling direction), b] (mm).
    pub semi_axes_mm: [f64; 2],
    /// Y/Q of the wheel (all its points): Y lateral toward the rail's field side, Q downward,
    /// track axes ([`crate::safety`]).
    pub y_over_q: f64,
    /// Nadal limit (tan δ − μ)/(1 + μ tan δ) at `nadal_angle_deg` and the solution's μ.
    pub nadal_limit: f64,
    /// `nadal_limit − y_over_q` (> 0: below the flange-climbing limit).
    pub nadal_margin: f64,
    /// Angle of the Nadal limit: the profile's steepest flange angle, or the contact's own
    /// angle if steeper (deg).
    pub nadal_angle_deg: f64,
    /// Some point of this wheel is above the flange-contact angle.
    pub flange_contact: bool,
    /// Wear number Tγ = Σ |F_x ξ| + |F_y η| (N; no spin moment).
    pub wear_number_n: f64,
    /// The paper's friction work rate H = μ N |ψ| v (W).
    pub friction_work_rate_w: f64,
    /// Y: lateral force of the wheel on the rail, toward the field side (N).
    pub lateral_force_y_n: f64,
    /// Q: vertical force of the wheel on the rail, downward (N).
    pub vertical_force_q_n: f64,
    /// Every contact point on this wheel (the first is the one reported above).
    pub points: Vec<PointReport>,
}

/// One contact point of a wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointReport {
    pub contact_angle_deg: f64,
    pub normal_force_n: f64,
    pub creep_force_n: [f64; 2],
    pub saturation: f64,
    pub wheel_position_mm: f64,
    pub rail_position_mm: f64,
}

/// Axle-box forces on one side (on the wheelset: vertical downward, lateral toward the high
/// rail).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxleBoxReport {
    pub vertical_n: f64,
    pub lateral_n: f64,
}

/// One wheelset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelsetReport {
    pub lateral_displacement_mm: f64,
    pub angle_of_attack_mrad: f64,
    pub contacts: Sides<ContactReport>,
    pub axle_box: Sides<AxleBoxReport>,
    pub roll_rad: f64,
    pub flange_contact: bool,
}

/// The curving report (wheelsets leading first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveReport {
    pub radius_m: f64,
    pub speed_kmh: f64,
    pub cant_mm: f64,
    pub gauge_mm: f64,
    /// Friction coefficient of the solution.
    pub mu: f64,
    /// Steepest flange angle of the wheel profile, where the Nadal limit is taken (deg).
    pub max_flange_angle_deg: f64,
    pub wheelsets: Vec<WheelsetReport>,
    pub bogies_lateral_mm: [f64; 2],
    pub bogies_yaw_mrad: [f64; 2],
    pub car_body_lateral_mm: f64,
    pub newton_iterations: usize,
    pub continuation_steps: usize,
}

fn sign(v: f64) -> i32 {
    if v >= 0.0 {
        1
    } else {
        -1
    }
}

/// One wheel's report from its points `pts`, largest normal force first
/// ([`crate::wheelset::WheelsetContacts::on`]).
fn contact_report(
    side: Side,
    pts: &[&ContactState],
    angle_of_attack_rad: f64,
    settings: &FigureSettings,
) -> ContactReport {
    let f: WheelFigures = wheel_figures(side, pts, angle_of_attack_rad, settings);
    let Some(p) = pts.first() else {
        return ContactReport {
            contact_angle_deg: 0.0,
            normal_force_n: 0.0,
            creep_force_n: [0.0; 2],
            saturation: 0.0,
            traction_angle_deg: 0.0,
            lateral_creep_sign: 0,
            longitudinal_creep_sign: 0,
            rolling_radius_mm: 0.0,
            creepage: [0.0; 3],
            semi_axes_mm: [0.0; 2],
            y_over_q: f.y_over_q,
            nadal_limit: f.nadal_limit,
            nadal_margin: f.nadal_margin,
            nadal_angle_deg: f.nadal_angle_deg,
            flange_contact: f.flange_contact,
            wear_number_n: f.wear_number_n,
            friction_work_rate_w: f.friction_work_rate_w,
            lateral_force_y_n: f.lateral_force_y_n,
            vertical_force_q_n: f.vertical_force_q_n,
            points: vec![],
        };
    };
    ContactReport {
        contact_angle_deg: p.point.contact_angle.to_degrees(),
        normal_force_n: p.normal_force,
        creep_force_n: [p.creep.fx, p.creep.fy],
        saturation: p.creep.saturation,
        traction_angle_deg: p.creep.traction_angle().to_degrees(),
        lateral_creep_sign: sign(p.creep.fy),
        longitudinal_creep_sign: sign(p.creep.fx),
        rolling_radius_mm: p.point.rolling_radius * 1e3,
        creepage: [p.creepage.longitudinal, p.creepage.lateral, p.creepage.spin],
        semi_axes_mm: [p.semi_axes.0 * 1e3, p.semi_axes.1 * 1e3],
        y_over_q: f.y_over_q,
        nadal_limit: f.nadal_limit,
        nadal_margin: f.nadal_margin,
        nadal_angle_deg: f.nadal_angle_deg,
        flange_contact: f.flange_contact,
        wear_number_n: f.wear_number_n,
        friction_work_rate_w: f.friction_work_rate_w,
        lateral_force_y_n: f.lateral_force_y_n,
        vertical_force_q_n: f.vertical_force_q_n,
        points: pts
            .iter()
            .map(|q| PointReport {
                contact_angle_deg: q.point.contact_angle.to_degrees(),
                normal_force_n: q.normal_force,
                creep_force_n: [q.creep.fx, q.creep.fy],
                saturation: q.creep.saturation,
                wheel_position_mm: q.point.s_wheel * 1e3,
                rail_position_mm: q.point.s_rail * 1e3,
            })
            .collect(),
    }
}

impl CurveReport {
    /// Builds the report from a solution; `flange_angle` (rad) is the contact angle above which
    /// a point counts as flange contact.
    pub fn new(sol: &CurvingSolution, flange_angle: f64) -> Self {
        let settings = FigureSettings {
            mu: sol.mu,
            speed_mps: sol.curve.speed_mps,
            max_flange_angle_rad: sol.max_flange_angle_rad,
            flange_threshold_rad: flange_angle,
        };
        let wheelsets = (0..4)
            .map(|j| {
                let w = &sol.state.wheelsets[j];
                let c = &sol.contacts[j];
                let ab = sol.axle_boxes[j];
                WheelsetReport {
                    lateral_displacement_mm: w.y * 1e3,
                    angle_of_attack_mrad: w.yaw * 1e3,
                    contacts: Sides {
                        high: contact_report(Side::High, &c.on(Side::High), w.yaw, &settings),
                        low: contact_report(Side::Low, &c.on(Side::Low), w.yaw, &settings),
                    },
                    axle_box: ab.map(|(vertical_n, lateral_n)| AxleBoxReport {
                        vertical_n,
                        lateral_n,
                    }),
                    roll_rad: w.roll,
                    flange_contact: c
                        .points
                        .iter()
                        .any(|p| p.point.contact_angle > flange_angle),
                }
            })
            .collect();
        Self {
            radius_m: sol.curve.radius_m,
            speed_kmh: sol.curve.speed_mps * 3.6,
            cant_mm: sol.curve.cant_m * 1e3,
            gauge_mm: sol.curve.gauge_m * 1e3,
            mu: sol.mu,
            max_flange_angle_deg: sol.max_flange_angle_rad.to_degrees(),
            wheelsets,
            bogies_lateral_mm: [sol.state.bogies[0].0 * 1e3, sol.state.bogies[1].0 * 1e3],
            bogies_yaw_mrad: [sol.state.bogies[0].1 * 1e3, sol.state.bogies[1].1 * 1e3],
            car_body_lateral_mm: sol.state.car_body.0 * 1e3,
            newton_iterations: sol.iterations,
            continuation_steps: sol.steps,
        }
    }

    /// One table per wheelset.
    pub fn table(&self) -> String {
        let mut s =
            format!(
            "quasi-static curving: R {:.1} m, {:.1} km/h, cant {:.1} mm, gauge {:.1} mm, μ {}\n\
             Y/Q: wheel on rail, Y toward the field side; Nadal limit at the flange angle {:.1}°; \
             margin = limit − Y/Q; Tγ = |Fx ξ| + |Fy η|; H = μN|ψ|v\n",
            self.radius_m, self.speed_kmh, self.cant_mm, self.gauge_mm, self.mu,
            self.max_flange_angle_deg
        );
        for (j, w) in self.wheelsets.iter().enumerate() {
            let _ = writeln!(
                s,
                "\nwheelset {} ({}): y {:.2} mm, angle of attack {:.2} mrad, roll {:.2e} rad{}",
                j + 1,
                [
                    "bogie 1 leading",
                    "bogie 1 trailing",
                    "bogie 2 leading",
                    "bogie 2 trailing"
                ][j],
                w.lateral_displacement_mm,
                w.angle_of_attack_mrad,
                w.roll_rad,
                if w.flange_contact {
                    ", flange contact"
                } else {
                    ""
                }
            );
            let _ = writeln!(
                s,
                "  {:<5} {:>8} {:>10} {:>10} {:>10} {:>6} {:>7} {:>5} {:>11} {:>11} {:>6} {:>6} {:>7} {:>8} {:>8} flange",
                "side",
                "δ °",
                "N kN",
                "Fx kN",
                "Fy kN",
                "sat",
                "α °",
                "sign",
                "box V kN",
                "box L kN",
                "Y/Q",
                "Nadal",
                "margin",
                "Tγ N",
                "H W"
            );
            for (name, c, b) in [
                ("high", &w.contacts.high, &w.axle_box.high),
                ("low", &w.contacts.low, &w.axle_box.low),
            ] {
                let line = format!(
                    "  {:<5} {:>8.2} {:>10.2} {:>10.2} {:>10.2} {:>6.3} {:>7.1} {:>5} {:>11.2} {:>11.2} {:>6.3} {:>6.3} {:>7.3} {:>8.1} {:>8.1} {}",
                    name,
                    c.contact_angle_deg,
                    c.normal_force_n / 1e3,
                    c.creep_force_n[0] / 1e3,
                    c.creep_force_n[1] / 1e3,
                    c.saturation,
                    c.traction_angle_deg,
                    c.lateral_creep_sign,
                    b.vertical_n / 1e3,
                    b.lateral_n / 1e3,
                    c.y_over_q,
                    c.nadal_limit,
                    c.nadal_margin,
                    c.wear_number_n,
                    c.friction_work_rate_w,
                    if c.flange_contact { "yes" } else { "" }
                );
                let _ = writeln!(s, "{}", line.trim_end());
                for p in c.points.iter().skip(1) {
                    let _ = writeln!(
                        s,
                        "   +2nd {:>7.2} {:>10.2} {:>10.2} {:>10.2} {:>6.3}",
                        p.contact_angle_deg,
                        p.normal_force_n / 1e3,
                        p.creep_force_n[0] / 1e3,
                        p.creep_force_n[1] / 1e3,
                        p.saturation
                    );
                }
            }
        }
        s
    }
}
