//! The tread outer contour of a wheel: the radius increase z(s) over the rolling radius R₀ in
//! the profile side frame of `corrugation-vehicle` (s from the tape circle toward the field
//! side), as [`super::section::WheelSection`] and the outline mesher
//! ([`super::outline::WheelOutline::mesh`]) both use it.

use crate::fe::ModelError;
use corrugation_vehicle::{Profile, ProfileKind};

/// The tread outer contour z(s) (m), piecewise linear through points in increasing s;
/// constant beyond its ends.
#[derive(Clone, PartialEq)]
pub struct TreadContour {
    points: Vec<(f64, f64)>,
}

/// A summary (a profile has hundreds of points): their number and the range of s.
impl std::fmt::Debug for TreadContour {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (first, last) = (self.points[0], self.points[self.points.len() - 1]);
        write!(
            f,
            "TreadContour {{ {} points, s {:.4} … {:.4} m }}",
            self.points.len(),
            first.0,
            last.0
        )
    }
}

impl TreadContour {
    /// From side-frame points (s, z) in metres: s from the tape circle toward the field side, z
    /// the radius increase over R₀. Points are sorted by s; needs ≥ 2 distinct finite points.
    pub fn from_points(points: &[(f64, f64)]) -> Result<TreadContour, ModelError> {
        let mut pts: Vec<(f64, f64)> = points.to_vec();
        if pts.iter().any(|p| !(p.0.is_finite() && p.1.is_finite())) {
            return Err(ModelError("tread contour: non-finite point".into()));
        }
        pts.sort_by(|p, q| p.0.total_cmp(&q.0));
        pts.dedup_by(|p, q| (p.0 - q.0).abs() < 1e-9);
        if pts.len() < 2 {
            return Err(ModelError(
                "tread contour: needs at least two points".into(),
            ));
        }
        Ok(TreadContour { points: pts })
    }

    /// Samples a closure `z(s)` every `step_m` over `[s_min, s_max]` (ends included).
    pub fn from_fn(
        z: impl Fn(f64) -> f64,
        s_min: f64,
        s_max: f64,
        step_m: f64,
    ) -> Result<TreadContour, ModelError> {
        if !(s_max > s_min && step_m > 0.0) {
            return Err(ModelError(
                "tread contour: need s_max > s_min, step > 0".into(),
            ));
        }
        let n = ((s_max - s_min) / step_m).ceil() as usize;
        let pts: Vec<(f64, f64)> = (0..=n)
            .map(|i| s_min + (s_max - s_min) * i as f64 / n as f64)
            .map(|s| (s, z(s)))
            .collect();
        TreadContour::from_points(&pts)
    }

    /// The contour of a wheel profile of `corrugation-vehicle`, the one the contact geometry
    /// uses: all its points ([`Profile::raw_points`], which keep the steep flange flanks that
    /// the profile's smooth representation leaves out), in the same side frame.
    pub fn from_profile(profile: &Profile) -> Result<TreadContour, ModelError> {
        if profile.kind() != ProfileKind::Wheel {
            return Err(ModelError(format!(
                "tread contour: profile `{}` is a rail profile, not a wheel profile",
                profile.name()
            )));
        }
        TreadContour::from_points(profile.raw_points())
            .map_err(|e| ModelError(format!("wheel profile `{}`: {}", profile.name(), e.0)))
    }

    /// Radius increase z(s) (m), linear between points, constant beyond the ends.
    pub fn radius_increase(&self, s: f64) -> f64 {
        let p = &self.points;
        let i = p.partition_point(|q| q.0 <= s);
        if i == 0 {
            return p[0].1;
        }
        if i == p.len() {
            return p[p.len() - 1].1;
        }
        let (a, b) = (p[i - 1], p[i]);
        a.1 + (b.1 - a.1) * (s - a.0) / (b.0 - a.0)
    }

    /// The points (s, z) (m).
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }
}
