//! The coupling diagnostic (docs/theory.md §15): for each contact and the
//! least-damped mode, c = the mode's motion into the rail over its axial motion toward the
//! track centre at the wheel's contact point, and the window of c in which the rank-one
//! friction term can make that mode flutter.
//!
//! With the contact normal n = (0, −f sin δ, cos δ) (rail → wheel, f = +1 high wheel, −1 low
//! wheel), the lateral creep direction t_lat = (0, cos δ, f sin δ) times the lateral creep
//! sign s_lat, saturation s and traction angle α, the contact adds k_n g nᵀ to the stiffness
//! with g = n + s μ t. In a two-mode reduction the off-diagonal modal stiffnesses are
//! K₁₂ = k_n (g·φ₁)(n·φ₂), K₂₁ = k_n (g·φ₂)(n·φ₁), and flutter needs K₁₂ K₂₁ < 0
//! (Hoffmann, Fischer, Allgaier & Gaul 2002), i.e. (n·φ)(g·φ) < 0 for exactly one of the two
//! modes. Written in c, with the friction angle β = atan(s μ cos α) and σ = f s_lat:
//!
//!   (n·φ)(g·φ) < 0  ⇔  c lies between tan δ and tan(δ − σ β)
//!
//! (low wheel, s_lat = +1: tan δ < c < tan(δ + β); high wheel: tan(δ − β) < c < tan δ, the
//! review's windows of issue 18). When δ − σβ passes 90° the window wraps through c = ±∞:
//! it is then c > `window_min` or c < `window_max` (`window_max` < `window_min`).
//!
//! c comes from the complex mode shape u at the wheel's contact attachment point:
//! c = Re[(−u_z) / (−f u_y)] (the real part of the ratio of the two complex components; its
//! imaginary part, reported too, is zero for a real mode and measures how far the shape is
//! from a standing one). dc/da is the central difference of c over tread points
//! [`TREAD_STEP_M`] either side of the contact (a toward the field side), and the shift of the
//! contact that would bring c to the nearest window edge is its linear extrapolation.

use faer::c64;

use super::contact::WheelContact;
use super::model::{contact_points, StabilityModel};
use super::report::ModeReport;
pub use super::report::{ContactCoupling, CouplingReport};
use crate::fe::point::{AttachmentPoint, DofCombination};
use crate::wheelset::Side;

/// Half the spacing of the tread points c is sampled at for dc/da (m).
pub const TREAD_STEP_M: f64 = 0.005;

/// The friction angle β = atan(s μ cos α) (rad) of saturation `saturation`, friction
/// coefficient `mu` and traction angle α.
pub fn friction_angle_rad(mu: f64, saturation: f64, traction_angle_rad: f64) -> f64 {
    (saturation * mu * traction_angle_rad.cos()).atan()
}

/// The window (min, max) of c: the tangents of δ and δ − σβ, σ = f · s_lat (f = +1 high
/// wheel, −1 low). Wraps (max < min) when δ − σβ > 90°.
pub fn window(
    side: Side,
    contact_angle_rad: f64,
    friction_angle_rad: f64,
    lateral_creep_sign: f64,
) -> (f64, f64) {
    let sigma = side.sign() * lateral_creep_sign;
    let turned = contact_angle_rad - sigma * friction_angle_rad;
    let (lo, hi) = if turned < contact_angle_rad {
        (turned, contact_angle_rad)
    } else {
        (contact_angle_rad, turned)
    };
    (lo.tan(), hi.tan())
}

/// Whether `c` lies strictly inside `window` (a wrapped window holds c > min or c < max).
pub fn inside(c: f64, (min, max): (f64, f64)) -> bool {
    if min <= max {
        min < c && c < max
    } else {
        c > min || c < max
    }
}

/// The window of `contact` under friction coefficient `mu`.
pub fn contact_window(contact: &WheelContact, mu: f64) -> (f64, f64) {
    let input = &contact.input;
    window(
        contact.side,
        input.wheel.contact_angle_rad,
        friction_angle_rad(mu, input.wheel.saturation, input.wheel.traction_angle_rad),
        input.wheel.lateral_creep.value(),
    )
}

/// The ratio (−u_z)/(−f u_y) of a displacement u at a contact of `side`.
pub fn ratio(side: Side, u: [c64; 3]) -> c64 {
    u[2] / (u[1] * side.sign())
}

/// The shift of a (linear) c(a) = c + slope · Δa to the nearest edge of a non-wrapped
/// `window`; `None` for a wrapped or empty window or a zero or non-finite slope.
pub fn shift_to_edge(c: f64, slope_per_m: f64, (min, max): (f64, f64)) -> Option<f64> {
    if !(min < max && slope_per_m.is_finite() && slope_per_m != 0.0 && c.is_finite()) {
        return None;
    }
    [min, max]
        .map(|edge| (edge - c) / slope_per_m)
        .into_iter()
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
}

/// The diagnostic of a contact from its window and c alone (what the FMU reports).
pub fn from_window(c: f64, window_min: f64, window_max: f64) -> ContactCoupling {
    ContactCoupling {
        c,
        window_min,
        window_max,
        inside: inside(c, (window_min, window_max)),
        c_imaginary: None,
        relative_c: None,
        dc_da_per_m: None,
        shift_to_edge_m: None,
    }
}

/// The complex displacement at `point` of the mode with modal coordinates `q`, given
/// `project` = v ↦ Φᵀv for a functional v of the all-DOF vector.
fn displacement(
    point: &AttachmentPoint,
    q: &[c64],
    project: &dyn Fn(&DofCombination) -> crate::Result<Vec<f64>>,
) -> crate::Result<[c64; 3]> {
    let mut u = [c64::new(0.0, 0.0); 3];
    for (ui, component) in u.iter_mut().zip(&point.components) {
        let row = project(component)?;
        *ui = row
            .iter()
            .zip(q)
            .fold(c64::new(0.0, 0.0), |acc, (&w, &qk)| acc + qk * w);
    }
    Ok(u)
}

/// The coupling diagnostic of `mode` (modal coordinates `q` on the basis that `project`
/// projects onto) at the two `contacts` of `built`, the wheel contact points at lateral
/// positions `wheel_y_m`, friction coefficient `mu`.
pub fn coupling_report(
    built: &StabilityModel,
    contacts: &[WheelContact; 2],
    wheel_y_m: [f64; 2],
    mu: f64,
    mode: &ModeReport,
    q: &[c64],
    project: &dyn Fn(&DofCombination) -> crate::Result<Vec<f64>>,
) -> crate::Result<CouplingReport> {
    let one = |j: usize| -> crate::Result<ContactCoupling> {
        let contact = &contacts[j];
        let side = contact.side;
        let points = contact_points(
            &built.model,
            &built.track,
            &built.wheelset,
            contact,
            wheel_y_m[j],
        )?;
        let wheel = displacement(&points.wheel, q, project)?;
        let rail = displacement(&points.rail, q, project)?;
        let rho = ratio(side, wheel);
        let relative = ratio(side, std::array::from_fn(|i| wheel[i] - rail[i]));
        let sample = |dy: f64| -> crate::Result<(f64, f64)> {
            let (element, tread) = built.wheelset.contact_element(side, wheel_y_m[j] + dy);
            let point = built.model.point_in_hexahedron(element, tread)?;
            Ok((tread[1], ratio(side, displacement(&point, q, project)?).re))
        };
        let (minus, plus) = (sample(-TREAD_STEP_M)?, sample(TREAD_STEP_M)?);
        // a (toward the field side) = f · y.
        let da = side.sign() * (plus.0 - minus.0);
        let slope = (da.abs() > 0.2 * TREAD_STEP_M).then(|| (plus.1 - minus.1) / da);
        let w = contact_window(contact, mu);
        Ok(ContactCoupling {
            c_imaginary: Some(rho.im),
            relative_c: Some(relative.re),
            dc_da_per_m: slope,
            shift_to_edge_m: slope.and_then(|s| shift_to_edge(rho.re, s, w)),
            ..from_window(rho.re, w.0, w.1)
        })
    };
    Ok(CouplingReport {
        high: one(0)?,
        low: one(1)?,
        frequency_hz: mode.frequency_hz,
        damping_ratio: mode.damping_ratio,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_reduce_to_the_reviews_formulas() {
        let (mu, alpha) = (0.4_f64, 30.0_f64.to_radians());
        let beta = friction_angle_rad(mu, 1.0, alpha);
        assert!((beta - (0.4 * alpha.cos()).atan()).abs() < 1e-15);
        let low = 1.53_f64.to_radians();
        let (lo, hi) = window(Side::Low, low, beta, 1.0);
        assert!((lo - low.tan()).abs() < 1e-15 && (hi - (low + beta).tan()).abs() < 1e-15);
        let high = 37.02_f64.to_radians();
        let (lo, hi) = window(Side::High, high, beta, 1.0);
        assert!((lo - (high - beta).tan()).abs() < 1e-15 && (hi - high.tan()).abs() < 1e-15);
        // The reversed lateral creep mirrors the windows.
        let (lo, hi) = window(Side::Low, low, beta, -1.0);
        assert!((lo - (low - beta).tan()).abs() < 1e-15 && (hi - low.tan()).abs() < 1e-15);
        // No friction (or α = 90°): an empty window.
        let (lo, hi) = window(
            Side::Low,
            low,
            friction_angle_rad(0.4, 1.0, 90f64.to_radians()),
            1.0,
        );
        assert!(!inside(low.tan(), (lo, hi)) && (hi - lo).abs() < 1e-15);
    }

    #[test]
    fn a_window_past_ninety_degrees_wraps() {
        let (delta, beta) = (75f64.to_radians(), 30f64.to_radians());
        let w = window(Side::Low, delta, beta, 1.0);
        assert!(w.1 < w.0);
        assert!(inside(10.0, w) && inside(-5.0, w) && !inside(1.0, w));
        assert_eq!(shift_to_edge(10.0, 1.0, w), None);
    }

    #[test]
    fn the_shift_goes_to_the_nearest_edge() {
        let w = (0.027, 0.4);
        // c = 0.2 rising 5 per metre: 40 mm back to 0.027 would need −34.6 mm, 0.4 +40 mm.
        let s = shift_to_edge(0.2, 5.0, w).unwrap();
        assert!((s - (0.027 - 0.2) / 5.0).abs() < 1e-15);
        assert!((shift_to_edge(0.35, 5.0, w).unwrap() - 0.01).abs() < 1e-15);
        assert_eq!(shift_to_edge(0.2, 0.0, w), None);
    }
}
