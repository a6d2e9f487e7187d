//! Where each contact sits on the wheel when only the contact angles are given: one wheelset,
//! one lateral displacement.
//!
//! A contact angle δ can occur at several places of a wheel profile: the LM tread's slope
//! falls from 2.9° at the tread datum to 0.6° at s = +20 mm and rises again into the 1:8
//! field-side cone, so δ = 1.53° lies both at s ≈ +11.6 mm and at s ≈ +21.6 mm. Which one is
//! meant follows from the other wheel: both wheels belong to one wheelset at one lateral
//! displacement y. The rigid contact geometry of the profile pair (`corrugation-vehicle`,
//! [`ContactGeometry::rigid_contact`]: the single-point contact of each wheel as the wheelset
//! moves laterally on the track) gives, for each y, each wheel's contact point s(y) and angle
//! δ(y). For each wheel we collect the displacements at which its δ(y) crosses the given angle
//! and take the pair (y_high, y_low) that lies closest together; each wheel's contact is the
//! point of its profile with slope tan δ nearest to its rigid contact point at its own y (so
//! the table picks the branch and the profile the point, whatever the wheelset's roll).
//!
//! Where the rigid contact jumps (the flange root: from ≈ 5° on the tread to ≈ 70° on the
//! flange between two neighbouring displacements), the angles in between are reached by the
//! elastic two-point contact that a curving solver finds under penetration: a δ inside the jump
//! is placed at the point of the wheel profile between the two contact points whose slope is
//! tan δ, the one nearest the tread (the curving's 43.8° flange-root contact at R 300 m is such
//! a point).
//!
//! With both contacts given (the curving's points, `WheelPoint::wheel_position_m`) the table is
//! not consulted.

use corrugation_vehicle::geometry::{ContactGeometry, GeometryConfig, SurfacePoint};
use corrugation_vehicle::Profile;

use super::config::StabilityConfig;
use crate::error::ResultExt;
use crate::wheelset::{Side, WheelGroup};
use crate::Error;

/// Lateral displacements of the table: ±[`DISPLACEMENT_RANGE_M`] in steps of
/// [`DISPLACEMENT_STEP_M`].
pub const DISPLACEMENT_RANGE_M: f64 = 0.025;
/// Step of the table (m).
pub const DISPLACEMENT_STEP_M: f64 = 1e-4;
/// A change of the contact point by more than this (m) between neighbouring displacements is
/// a jump of the contact.
const JUMP_M: f64 = 2e-3;
/// Depth (m) below the crown at which the gauge is measured (the paper's 16 mm).
const GAUGE_HEIGHT_M: f64 = 0.016;

/// One wheel's principal rigid contact at one displacement: position s on the wheel (m) and
/// contact angle δ (rad).
#[derive(Debug, Clone, Copy)]
struct Point {
    s_m: f64,
    delta_rad: f64,
}

/// The wheel and rail profiles of the contacts and their rigid contact table.
#[derive(Debug, Clone)]
pub struct ContactPlacement {
    /// Wheel profile.
    pub wheel: Profile,
    /// Rail profile.
    pub rail: Profile,
    /// The rail head's crown (s, z) in the rail profile's frame ([`rail_crown`]): contacts are
    /// placed on the rail section by their offset from it.
    pub rail_crown_m: (f64, f64),
    /// (y, [high, low]) for every displacement with a rigid contact, increasing y.
    rows: Vec<(f64, [Point; 2])>,
}

impl ContactPlacement {
    /// The profiles of `config` and their rigid contact table on its track (gauge, rail
    /// inclination) and wheelset (back-to-back, rolling radius).
    ///
    /// Errors: the profiles' errors ([`StabilityConfig::profiles`]), the contact geometry's
    /// [`Error::Vehicle`] in the context of the two profiles, [`Error::InvalidInput`] when the
    /// profiles have no rigid contact at this gauge.
    pub fn new(config: &StabilityConfig) -> crate::Result<ContactPlacement> {
        let (wheel, rail) = config.profiles()?;
        let geometry = GeometryConfig {
            gauge_m: config.track.gauge_m,
            gauge_height_m: GAUGE_HEIGHT_M,
            rail_inclination_rad: config.track.rail_inclination_rad(),
            back_to_back_m: config.wheelset.back_to_back_m,
            wheel_radius_m: config.wheelset.wheel.rolling_radius_m,
        };
        let table = ContactGeometry::new(&wheel, &rail, &geometry)
            .with_context(|| format!("contact geometry of {} on {}", wheel.name(), rail.name()))?;
        let n = (DISPLACEMENT_RANGE_M / DISPLACEMENT_STEP_M).round() as i64;
        let principal = |points: &[SurfacePoint]| {
            points.first().map(|p| Point {
                s_m: p.s_wheel,
                delta_rad: p.contact_angle,
            })
        };
        let rows: Vec<(f64, [Point; 2])> = (-n..=n)
            .filter_map(|i| {
                let y = i as f64 * DISPLACEMENT_STEP_M;
                let contact = table.rigid_contact(y, 1e-4).ok()?;
                Some((y, [principal(&contact.high)?, principal(&contact.low)?]))
            })
            .collect();
        if rows.len() < 2 {
            return Err(Error::InvalidInput(format!(
                "the wheel profile {} has no rigid contact with the rail profile {} at this gauge",
                wheel.name(),
                rail.name()
            )));
        }
        let rail_crown_m = rail_crown(&rail);
        Ok(ContactPlacement {
            wheel,
            rail,
            rail_crown_m,
            rows,
        })
    }

    /// The contact positions (m from the tread datum, toward the field side) of the high and
    /// low wheels with contact angles `delta_rad` [high, low], at the pair of lateral
    /// displacements that lie closest together (module documentation).
    ///
    /// Errors: [`Error::InvalidInput`] naming the wheel whose contact angle the profiles
    /// cannot give.
    pub fn place(&self, delta_rad: [f64; 2]) -> crate::Result<[f64; 2]> {
        let high = self.crossings(0, delta_rad[0]);
        let low = self.crossings(1, delta_rad[1]);
        let none = |j: usize, side: Side| {
            let (lo, hi) = self.angle_range(j);
            Error::InvalidInput(format!(
                "{}: the profiles {} on {} give contact angles {:.2}° … {:.2}° over ±{:.0} mm of \
                 lateral displacement, not {:.2}°",
                side.group_name(),
                self.wheel.name(),
                self.rail.name(),
                lo.to_degrees(),
                hi.to_degrees(),
                DISPLACEMENT_RANGE_M * 1e3,
                delta_rad[j].to_degrees()
            ))
        };
        if high.is_empty() {
            return Err(none(0, Side::High));
        }
        if low.is_empty() {
            return Err(none(1, Side::Low));
        }
        let mut best = (f64::INFINITY, [0.0; 2]);
        for h in &high {
            for l in &low {
                let gap = (h.0 - l.0).abs();
                if gap < best.0 {
                    best = (gap, [h.1, l.1]);
                }
            }
        }
        Ok(best.1)
    }

    /// Smallest and largest principal contact angle of wheel `j` over the table (rad).
    fn angle_range(&self, j: usize) -> (f64, f64) {
        self.rows
            .iter()
            .map(|r| r.1[j].delta_rad)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            })
    }

    /// The displacements y (m) at which wheel `j`'s contact angle passes `delta`, with the
    /// contact position s there (m): the point of the wheel profile with slope tan δ nearest
    /// to the rigid contact's point (the table picks the branch; the profile gives the point,
    /// so that the wheel's slope there is δ whatever the wheelset's roll). Inside a jump of the
    /// contact, the root nearest to the jump's tread-side end: the contact reaches the flange
    /// root first.
    fn crossings(&self, j: usize, delta: f64) -> Vec<(f64, f64)> {
        let roots = self.slope_roots(delta);
        let nearest = |s: f64, lo: f64, hi: f64| {
            roots
                .iter()
                .copied()
                .filter(|r| (lo..=hi).contains(r))
                .min_by(|a, b| (a - s).abs().total_cmp(&(b - s).abs()))
        };
        let mut out = Vec::new();
        for w in self.rows.windows(2) {
            let ((y0, a), (y1, b)) = (w[0], w[1]);
            let (a, b) = (a[j], b[j]);
            let (d0, d1) = (a.delta_rad - delta, b.delta_rad - delta);
            if d0 != 0.0 && d0 * d1 >= 0.0 {
                continue;
            }
            let found = if (b.s_m - a.s_m).abs() > JUMP_M {
                let (lo, hi) = (a.s_m.min(b.s_m), a.s_m.max(b.s_m));
                nearest(hi, lo, hi).map(|s| (0.5 * (y0 + y1), s))
            } else {
                let t = if d0 == 0.0 { 0.0 } else { d0 / (d0 - d1) };
                let s = a.s_m + t * (b.s_m - a.s_m);
                nearest(s, s - JUMP_M, s + JUMP_M).map(|r| (y0 + t * (y1 - y0), r))
            };
            out.extend(found);
        }
        out
    }

    /// Every point of the wheel profile whose slope −dz/ds is tan δ (sampled every 0.1 mm,
    /// each sign change bisected to 1e−12 m).
    fn slope_roots(&self, delta: f64) -> Vec<f64> {
        let g = |s: f64| -self.wheel.eval(s).1 - delta.tan();
        let (lo, hi) = self.wheel.s_range();
        let n = ((hi - lo) / 1e-4).ceil().max(1.0) as usize;
        let at = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
        (0..n)
            .filter(|&i| g(at(i)) * g(at(i + 1)) <= 0.0)
            .map(|i| {
                let (mut p, mut q) = (at(i), at(i + 1));
                for _ in 0..60 {
                    let m = 0.5 * (p + q);
                    if g(m) * g(p) <= 0.0 {
                        q = m;
                    } else {
                        p = m;
                    }
                }
                0.5 * (p + q)
            })
            .collect()
    }
}

/// The rail head's crown (s, z) in the profile's frame: its highest point (least depth) on
/// the smooth profile, sampled every 0.1 mm and refined by a parabola through the best sample
/// and its neighbours. The rail section (CHN60 for the beams and the solid mesh) has its
/// crown at the top of the section's centre line, so a contact's place on the section is its
/// offset from the crown, whatever origin the profile file uses.
fn rail_crown(rail: &Profile) -> (f64, f64) {
    let (s0, s1) = rail.s_range();
    let n = ((s1 - s0) / 1e-4).ceil().max(2.0) as usize;
    let at = |i: usize| s0 + (s1 - s0) * i as f64 / n as f64;
    let best = (0..=n)
        .min_by(|&i, &j| rail.eval(at(i)).0.total_cmp(&rail.eval(at(j)).0))
        .unwrap_or(0);
    if best == 0 || best == n {
        return (at(best), rail.eval(at(best)).0);
    }
    let (za, zb, zc) = (
        rail.eval(at(best - 1)).0,
        rail.eval(at(best)).0,
        rail.eval(at(best + 1)).0,
    );
    let h = (s1 - s0) / n as f64;
    let curvature = za - 2.0 * zb + zc;
    let shift = if curvature > 0.0 {
        (0.5 * h * (za - zc) / curvature).clamp(-h, h)
    } else {
        0.0
    };
    let s = at(best) + shift;
    (s, rail.eval(s).0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_fig4_low_contact_is_on_the_field_side_branch() {
        let placement = ContactPlacement::new(&StabilityConfig::default()).unwrap();
        // δ_high 37.02° (flange root, in the jump) and δ_low 1.53°: the wheelset is against
        // the high rail's flange, so the low wheel's contact is the field-side root (≈ +21.5
        // mm), not the one near the tread datum (≈ +11.6 mm).
        let [high, low] = placement
            .place([37.02_f64.to_radians(), 1.53_f64.to_radians()])
            .unwrap();
        assert!((-0.040..-0.030).contains(&high), "high {high}");
        assert!((0.020..0.023).contains(&low), "low {low}");
        let slope = |s: f64| (-placement.wheel.eval(s).1).atan().to_degrees();
        assert!((slope(high) - 37.02).abs() < 1e-6, "{}", slope(high));
        // A centred wheelset (both angles near the datum's 2.3°) stays near the datum.
        let [h, l] = placement.place([2.27_f64.to_radians(); 2]).unwrap();
        assert!(
            (h - 0.0052).abs() < 1e-3 && (l - 0.0052).abs() < 1e-3,
            "{h} {l}"
        );
        assert!(placement
            .place([37.02_f64.to_radians(), 89.0_f64.to_radians()])
            .is_err());
        // Every placed contact sits where the wheel profile's slope is its contact angle.
        for angles in [[37.02, 3.0], [8.41, 2.42], [2.65, 5.62], [43.77, 1.61]] {
            let placed = placement.place(angles.map(f64::to_radians)).unwrap();
            for (s, delta) in placed.iter().zip(angles) {
                assert!(
                    (slope(*s) - delta).abs() < 1e-6,
                    "{angles:?}: {s} has {}",
                    slope(*s)
                );
            }
        }
    }
}
