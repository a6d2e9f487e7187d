//! Per-curve results of a route, read back from its CSV rows (so resumed rows and rows
//! computed now are the same thing), the corrugation-risk ranking and the text table.
//!
//! **Risk** ranks the curves that have a result: the least effective damping ratio ξ_min
//! first (lowest = most prone to self-excited vibration, hence corrugation; ξ_min < −1e−6 is
//! unstable), then, at equal ξ_min, the signed instability margin (ξ_min − threshold), then the
//! number of unstable modes (more first), then the input order. Rows with an error are not
//! ranked.

use std::cmp::Ordering;
use std::fmt::Write;

use serde::Serialize;

use crate::sweep::{LeadingCurving, WheelCurving};

/// One curve of a route: its inputs as written, the curving summary and the stability
/// verdict (`None` where the row failed before that stage).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RouteCurve {
    /// 1-based row in the line file.
    pub row: usize,
    /// The curve's name.
    pub name: String,
    /// Radius (m).
    pub radius_m: Option<f64>,
    /// Cant (mm).
    pub cant_mm: Option<f64>,
    /// Speed (km/h).
    pub speed_kmh: Option<f64>,
    /// μ used (curving and stability).
    pub mu: Option<f64>,
    /// Contact angles of the leading wheelset [high, low] (deg).
    pub contact_angle_deg: Option<[f64; 2]>,
    /// The leading wheelset's curving summary.
    pub curving: Option<LeadingCurving>,
    /// Unstable modes in the band.
    pub n_unstable: Option<usize>,
    /// Least ξ in the band.
    pub min_damping_ratio: Option<f64>,
    /// Its frequency (Hz).
    pub frequency_at_min_hz: Option<f64>,
    /// v/f at it (m).
    pub wavelength_at_min_m: Option<f64>,
    /// The rail prone to corrugation ("low" / "high"), when unstable.
    pub prone_rail: Option<String>,
    /// ξ_min − threshold: > 0 stable by that much, < 0 unstable.
    pub instability_margin: Option<f64>,
    /// 1 = the most corrugation-prone curve; `None` for failed rows.
    pub risk_rank: Option<usize>,
    /// Why the row has no (complete) result.
    pub error: Option<String>,
}

impl RouteCurve {
    /// Whether the curve has a stability result.
    pub fn has_result(&self) -> bool {
        self.min_damping_ratio.is_some()
    }

    /// Reads one CSV row of a route (`header` the route's columns).
    pub fn from_fields(header: &[String], fields: &[String]) -> RouteCurve {
        let get = |name: &str| -> &str {
            header
                .iter()
                .position(|h| h == name)
                .and_then(|i| fields.get(i))
                .map_or("", String::as_str)
        };
        let num = |name: &str| get(name).parse::<f64>().ok();
        let flag = |name: &str| get(name) == "true";
        let wheel = |side: &str| -> Option<WheelCurving> {
            Some(WheelCurving {
                y_over_q: num(&format!("curve_y_over_q_{side}"))?,
                nadal_margin: num(&format!("curve_nadal_margin_{side}"))?,
                flange_contact: flag(&format!("curve_flange_contact_{side}")),
                wear_number_n: num(&format!("curve_wear_number_{side}_n"))?,
                friction_work_rate_w: num(&format!("curve_friction_work_rate_{side}_w"))?,
            })
        };
        let curving = (|| {
            Some(LeadingCurving {
                lateral_displacement_mm: num("curve_lateral_displacement_mm")?,
                angle_of_attack_mrad: num("curve_angle_of_attack_mrad")?,
                high: wheel("high")?,
                low: wheel("low")?,
            })
        })();
        let text = |name: &str| Some(get(name).to_string()).filter(|s| !s.is_empty());
        RouteCurve {
            row: get("row").parse().unwrap_or(0),
            name: get("name").to_string(),
            radius_m: num("radius_m"),
            cant_mm: num("cant_mm"),
            speed_kmh: num("speed_kmh"),
            mu: num("curve_mu"),
            contact_angle_deg: num("op_contact_angle_high_deg")
                .zip(num("op_contact_angle_low_deg"))
                .map(|(h, l)| [h, l]),
            curving,
            n_unstable: get("n_unstable").parse().ok(),
            min_damping_ratio: num("min_damping_ratio"),
            frequency_at_min_hz: num("frequency_at_min_hz"),
            wavelength_at_min_m: num("wavelength_at_min_m"),
            prone_rail: text("prone_rail"),
            instability_margin: num("instability_margin"),
            risk_rank: None,
            error: text("error"),
        }
    }
}

/// The risk order of two curves with results (see the module documentation).
fn risk_order(a: &RouteCurve, b: &RouteCurve) -> Ordering {
    let f = |v: Option<f64>| v.unwrap_or(f64::INFINITY);
    f(a.min_damping_ratio)
        .total_cmp(&f(b.min_damping_ratio))
        .then(f(a.instability_margin).total_cmp(&f(b.instability_margin)))
        .then(b.n_unstable.cmp(&a.n_unstable))
        .then(a.row.cmp(&b.row))
}

/// Sets every curve's `risk_rank` (1 = riskiest); curves without a result get none.
pub fn rank_by_risk(curves: &mut [RouteCurve]) {
    let mut order: Vec<usize> = (0..curves.len())
        .filter(|&i| curves[i].has_result())
        .collect();
    order.sort_by(|&i, &j| risk_order(&curves[i], &curves[j]));
    for c in curves.iter_mut() {
        c.risk_rank = None;
    }
    for (rank, &i) in order.iter().enumerate() {
        curves[i].risk_rank = Some(rank + 1);
    }
}

/// The curves in risk order (ranked first, by rank; then the failed rows in input order).
pub fn by_risk(curves: &[RouteCurve]) -> Vec<&RouteCurve> {
    let mut v: Vec<&RouteCurve> = curves.iter().collect();
    v.sort_by_key(|c| (c.risk_rank.unwrap_or(usize::MAX), c.row));
    v
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// The text table of `curves` in the given order.
pub fn table(curves: &[&RouteCurve]) -> String {
    let mut s = format!(
        "{:>4} {:<18} {:>7} {:>6} {:>6} {:>7} {:>7} {:>6} {:>6} {:>6} {:>6} {:>7} {:>7} {:>4} {:>8} {:>8} {:>10} {:<5} {:>10}\n",
        "risk", "curve", "R m", "cant", "km/h", "y mm", "AoA", "Y/Qh", "Y/Ql", "Nad.h", "Nad.l",
        "Tγh N", "Hh kW", "uns", "f Hz", "λ mm", "ξ_min", "rail", "margin"
    );
    for c in curves {
        let cv = c.curving;
        let _ = write!(
            s,
            "{:>4} {:<18} {:>7} {:>6} {:>6} {:>7} {:>7} {:>6} {:>6} {:>6} {:>6} {:>7} {:>7} {:>4} {:>8} {:>8} {:>10} {:<5} {:>10}",
            c.risk_rank.map_or("-".into(), |r| r.to_string()),
            c.name.chars().take(18).collect::<String>(),
            opt(c.radius_m, 0),
            opt(c.cant_mm, 0),
            opt(c.speed_kmh, 0),
            opt(cv.map(|v| v.lateral_displacement_mm), 2),
            opt(cv.map(|v| v.angle_of_attack_mrad), 2),
            opt(cv.map(|v| v.high.y_over_q), 3),
            opt(cv.map(|v| v.low.y_over_q), 3),
            opt(cv.map(|v| v.high.nadal_margin), 3),
            opt(cv.map(|v| v.low.nadal_margin), 3),
            opt(cv.map(|v| v.high.wear_number_n), 0),
            opt(cv.map(|v| v.high.friction_work_rate_w / 1e3), 2),
            c.n_unstable.map_or("-".into(), |n| n.to_string()),
            opt(c.frequency_at_min_hz, 1),
            opt(c.wavelength_at_min_m.map(|l| l * 1e3), 1),
            c.min_damping_ratio
                .map_or("-".into(), crate::run::verdict::format_damping_ratio),
            c.prone_rail.as_deref().unwrap_or(""),
            c.instability_margin
                .map_or("-".into(), crate::run::verdict::format_damping_ratio),
        );
        if let Some(e) = &c.error {
            let _ = write!(s, "  error: {e}");
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(row: usize, xi: Option<f64>, n: usize) -> RouteCurve {
        RouteCurve {
            row,
            name: format!("c{row}"),
            radius_m: Some(300.0),
            cant_mm: Some(100.0),
            speed_kmh: Some(70.0),
            mu: Some(0.4),
            contact_angle_deg: None,
            curving: None,
            n_unstable: xi.map(|_| n),
            min_damping_ratio: xi,
            frequency_at_min_hz: None,
            wavelength_at_min_m: None,
            prone_rail: None,
            instability_margin: xi.map(|x| x + 1e-6),
            risk_rank: None,
            error: xi.is_none().then(|| "curving: failed".to_string()),
        }
    }

    #[test]
    fn risk_ranks_least_damping_first_and_skips_failed_rows() {
        let mut c = vec![
            curve(1, Some(0.002), 0),
            curve(2, Some(-0.01), 2),
            curve(3, None, 0),
            curve(4, Some(-0.01), 3),
            curve(5, Some(-0.0001), 1),
        ];
        rank_by_risk(&mut c);
        let ranks: Vec<Option<usize>> = c.iter().map(|c| c.risk_rank).collect();
        assert_eq!(ranks, [Some(4), Some(2), None, Some(1), Some(3)]);
        let order: Vec<usize> = by_risk(&c).iter().map(|c| c.row).collect();
        assert_eq!(order, [4, 2, 5, 1, 3]);
        let t = table(&by_risk(&c));
        assert_eq!(t.lines().count(), 6);
        assert!(t.contains("error: curving: failed"));
    }
}
