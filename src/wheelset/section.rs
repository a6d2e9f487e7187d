//! The wheel's half cross-section in the (a, r) plane, as wheel drawings give it.
//!
//! Coordinates of the section (wheel-local): `a` axial, measured from the **back face of the
//! flange** (the inner face of the rim, toward the track centre) positive toward the **field
//! side** (away from the track centre, toward the axle end); `r` radial from the axle axis. The
//! rim occupies `0 ≤ a ≤ W` (W the rim width); the tape (nominal rolling) circle of radius R₀
//! lies at `a = a_tape`, the wheel profile's back offset (70 mm for LM). All dimensions and
//! their sources: `docs/wheelset.md`; the built-in wheels: [`super::catalog`].
//!
//! ```text
//!   r ▲     rim: a ∈ [0, W], r from R_ri up to the tread contour r_o(a)
//!     │  ┌──flange──┬──────tread──────┐
//!     │  │          │web│             │  R_ri
//!     │  └──────────┤   ├─────────────┘
//!     │              )   )             web: centre line (a, r) points from the rim junction
//!     │             (   (              (r = R_ri) to the hub junction (r = R_ho), thickness
//!     │        ┌─────┤   ├────────┐    t normal to it at each point (super::web)
//!     │        │      hub         │  R_ho, length L centred on the web's hub end + offset
//!     │        └──────────────────┘  R_bore (= axle wheel seat)
//!     └───────────────────────────────► a
//! ```
//!
//! Tread contour `r_o(a) = R₀ + z(s)`, `s = a − a_tape`, with `z(s)` the radius increase in
//! the profile side frame of `corrugation-vehicle` (s toward the field side, z = radius
//! increase): [`TreadContour::from_profile`] takes the contact's wheel profile itself.

use super::outline::WheelOutline;
use super::web::{WebCurve, WebPoint};
use crate::fe::ModelError;
use corrugation_vehicle::Profile;

pub use super::section_mesh::SectionMesh;
pub use super::tread::TreadContour;

/// How far (m) a wheel profile may stop short of the rim's faces: the built-in LM stops its
/// back face where it is 75° steep, 0.5 mm before the flange back; beyond its end the contour
/// is continued at the end point's radius.
pub const PROFILE_COVER_TOLERANCE_M: f64 = 0.001;

/// The wheel's half cross-section (m), wheel-local (a, r) as in the module docs. Read from a
/// configuration as a built-in name, a file or a table ([`super::drawing`]); its `Default` is
/// the `paper` wheel ([`super::catalog`]).
///
/// Either a **drawing** (rim, web centre line, hub: `outline` is `None`) or an **outline**
/// (`outline` is `Some`, a CSV polygon meshed directly, [`super::outline_wheel`]). For an
/// outline wheel the fields that describe a drawing do not apply and are `NaN` (the rim's
/// inner radius, the hub's outer radius and offset) or empty (the web); the rim width, the
/// bore radius, the hub length (the bore's axial length) and R₀ (the outline's radius at the
/// tape circle) are derived from the outline. Equality treats two `NaN` (not applicable) as
/// equal (`PartialEq` in [`super::outline_wheel`]).
#[derive(Debug, Clone)]
pub struct WheelSection {
    /// Which wheel this is: a built-in name, a file, or a base name with overrides.
    pub name: String,
    /// Nominal rolling (tape-circle) radius R₀ (m).
    pub rolling_radius_m: f64,
    /// Rim width W (m).
    pub rim_width_m: f64,
    /// Tape circle from the flange back face, a_tape (m): the wheel profile's back offset.
    pub tape_offset_m: f64,
    /// Radius of the rim's inner (web-side) face R_ri (m); `NaN` for an outline wheel.
    pub rim_inner_radius_m: f64,
    /// The web's centre line from the rim junction (first point, r = R_ri) to the hub
    /// junction (last point, r = R_ho), r strictly decreasing, thickness normal to the line;
    /// empty for an outline wheel.
    pub web: Vec<WebPoint>,
    /// Hub length L (m).
    pub hub_length_m: f64,
    /// Axial offset of the hub centre from the web's hub junction (m, + toward the field
    /// side); 0 centres the hub on the web; `NaN` for an outline wheel.
    pub hub_offset_m: f64,
    /// Hub outer radius R_ho (m); `NaN` for an outline wheel.
    pub hub_outer_radius_m: f64,
    /// Bore radius R_bore = axle wheel-seat radius (m).
    pub bore_radius_m: f64,
    /// Tread contour (side frame of the vehicle crate's profiles); set from the contact's
    /// wheel profile by [`WheelSection::with_wheel_profile`], not a configuration key.
    pub tread: TreadContour,
    /// The closed outline this wheel is meshed from, if it was given as one (a `.csv` file);
    /// `None` for a drawing.
    pub outline: Option<WheelOutline>,
}

/// The web where it meets the rim and the hub: the axial positions of its two faces there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Junctions {
    /// Flange-side and field-side face at the rim's inner face (r = R_ri).
    pub rim: [f64; 2],
    /// Flange-side and field-side face at the hub's outer face (r = R_ho).
    pub hub: [f64; 2],
}

impl WheelSection {
    /// Outer radius r_o(a) = R₀ + z(a − a_tape) (m).
    pub fn outer_radius(&self, a: f64) -> f64 {
        self.rolling_radius_m + self.tread.radius_increase(a - self.tape_offset_m)
    }

    /// Hub axial extent [h0, h1] (m, wheel-local a): length L centred on the web's hub
    /// junction plus the hub offset; for an outline wheel, the bore's extent
    /// ([`WheelOutline::hub_extent_m`]).
    pub fn hub_extent(&self) -> (f64, f64) {
        if let Some(outline) = &self.outline {
            return outline.hub_extent_m();
        }
        let centre = self.web.last().map_or(f64::NAN, |p| p.a_m) + self.hub_offset_m;
        (
            centre - 0.5 * self.hub_length_m,
            centre + 0.5 * self.hub_length_m,
        )
    }

    /// The interpolated web centre line and thickness ([`WebCurve`]).
    pub fn web_curve(&self) -> Result<WebCurve, ModelError> {
        WebCurve::new(&self.web)
    }

    /// The dish (m): axial offset of the web's hub junction from its rim junction, positive
    /// when the hub sits toward the field side (`docs/wheelset.md`, "The dish and its sign").
    /// `NaN` for an outline wheel: an outline has no web centre line to measure it on.
    pub fn dish_m(&self) -> f64 {
        match (self.web.first(), self.web.last()) {
            (Some(rim), Some(hub)) => hub.a_m - rim.a_m,
            _ => f64::NAN,
        }
    }

    /// The same wheel with the dish changed to `dish_m`: every centre-line point moves
    /// axially by `(dish_m − dish) (R_ri − r) / (R_ri − R_ho)`, a shear that keeps the rim
    /// junction and moves the hub junction (and the hub, centred on it) by the change.
    /// An outline wheel has no centre line and is returned unchanged (its `dish_m()` stays
    /// `NaN`).
    pub fn with_dish_m(&self, dish_m: f64) -> WheelSection {
        if self.outline.is_some() {
            return self.clone();
        }
        let change = dish_m - self.dish_m();
        let (ri, rh) = (self.rim_inner_radius_m, self.hub_outer_radius_m);
        let mut out = self.clone();
        for p in &mut out.web {
            p.a_m += change * (ri - p.r_m) / (ri - rh);
        }
        out
    }

    /// The same wheel with the tread contour and the tape offset of wheel profile `profile`
    /// (the contour [`TreadContour::from_profile`], the tape offset its
    /// [`Profile::back_offset`]). Errors if the back offset does not lie inside the rim or
    /// the profile does not cover the rim from the flange back to the field face (within
    /// [`PROFILE_COVER_TOLERANCE_M`]). For an outline wheel R₀ is derived again at the new
    /// tape circle ([`WheelOutline::radius_at_m`]).
    pub fn with_wheel_profile(&self, profile: &Profile) -> Result<WheelSection, ModelError> {
        let tread = TreadContour::from_profile(profile)?;
        let (b, w) = (profile.back_offset(), self.rim_width_m);
        if !(b > 0.0 && b < w) {
            return Err(ModelError(format!(
                "wheel profile `{}`: its back offset {:.1} mm (flange back to tape circle) does \
                 not fit the rim of width {:.1} mm",
                profile.name(),
                b * 1e3,
                w * 1e3
            )));
        }
        let pts = tread.points();
        let (s0, s1) = (pts[0].0, pts[pts.len() - 1].0);
        let tol = PROFILE_COVER_TOLERANCE_M;
        if s0 > -b + tol || s1 < w - b - tol {
            return Err(ModelError(format!(
                "wheel profile `{}` covers s = {:.1} … {:.1} mm from the tape circle, but the \
                 rim runs from {:.1} (flange back) to {:.1} mm (field face)",
                profile.name(),
                s0 * 1e3,
                s1 * 1e3,
                -b * 1e3,
                (w - b) * 1e3
            )));
        }
        let mut out = self.clone();
        out.tread = tread;
        out.tape_offset_m = b;
        if let Some(outline) = &self.outline {
            out.rolling_radius_m = outline.radius_at_m(b);
        }
        Ok(out)
    }

    /// The web's faces at the rim's inner face and at the hub's outer face.
    pub(crate) fn junctions(&self, curve: &WebCurve) -> Junctions {
        let (ri, rh) = (self.rim_inner_radius_m, self.hub_outer_radius_m);
        let at = |r: f64, f: f64| curve.face_point_at(r, f)[0];
        Junctions {
            rim: [at(ri, -0.5), at(ri, 0.5)],
            hub: [at(rh, -0.5), at(rh, 0.5)],
        }
    }

    /// Checks the section: the radii ordered `R_bore < R_ho < R_ri < r_o(a)` over the rim,
    /// the web's centre line from the rim's inner face to the hub's outer face with r
    /// decreasing, the web's faces inside the rim (0 < a < W) at the rim and inside the hub
    /// (h0 < a < h1) at the hub. An outline wheel is checked as
    /// [`WheelSection::validate_outline`] says.
    pub fn validate(&self) -> Result<(), ModelError> {
        if let Some(outline) = &self.outline {
            return self.validate_outline(outline);
        }
        let mm = |x: f64| x * 1e3;
        let (rb, rh, ri) = (
            self.bore_radius_m,
            self.hub_outer_radius_m,
            self.rim_inner_radius_m,
        );
        let w = self.rim_width_m;
        let dims = [
            self.rolling_radius_m,
            w,
            self.tape_offset_m,
            ri,
            self.hub_length_m,
            self.hub_offset_m,
            rh,
            rb,
        ];
        let radii_ok = 0.0 < rb
            && rb < rh
            && rh < ri
            && self.hub_length_m > 0.0
            && w > 0.0
            && (0..=20).all(|i| self.outer_radius(w * i as f64 / 20.0) > ri);
        if !(radii_ok && dims.iter().all(|v| v.is_finite())) {
            return Err(ModelError(format!(
                "wheel `{}`: inconsistent dimensions (need 0 < bore {:.1} < hub outer {:.1} < \
                 rim inner {:.1} mm < the tread over the rim width {:.1} mm, hub length > 0)",
                self.name,
                mm(rb),
                mm(rh),
                mm(ri),
                mm(w)
            )));
        }
        let (first, last) = match (self.web.first(), self.web.last()) {
            (Some(f), Some(l)) if self.web.len() >= 2 => (*f, *l),
            _ => {
                return Err(ModelError(format!(
                    "wheel `{}`: the web centre line needs at least two points",
                    self.name
                )))
            }
        };
        if (first.r_m - ri).abs() > 1e-6 {
            return Err(ModelError(format!(
                "wheel `{}`: the web centre line must start on the rim's inner face \
                 (r = {:.1} mm), its first point is at r = {:.1} mm",
                self.name,
                mm(ri),
                mm(first.r_m)
            )));
        }
        if (last.r_m - rh).abs() > 1e-6 {
            return Err(ModelError(format!(
                "wheel `{}`: the web centre line must end on the hub's outer face \
                 (r = {:.1} mm), its last point is at r = {:.1} mm",
                self.name,
                mm(rh),
                mm(last.r_m)
            )));
        }
        if let Some(k) = self.web.iter().position(|p| p.r_m < rh - 1e-6) {
            return Err(ModelError(format!(
                "wheel `{}`: web centre line point {k} (r = {:.1} mm) crosses into the hub \
                 (outer radius {:.1} mm)",
                self.name,
                mm(self.web[k].r_m),
                mm(rh)
            )));
        }
        let curve = self
            .web_curve()
            .map_err(|e| ModelError(format!("wheel `{}`: {}", self.name, e.0)))?;
        let j = self.junctions(&curve);
        if !(j.rim[0] > 0.0 && j.rim[1] < w) {
            return Err(ModelError(format!(
                "wheel `{}`: the web leaves the rim: at the rim's inner face its faces are at \
                 a = {:.1} and {:.1} mm, the rim spans 0 … {:.1} mm",
                self.name,
                mm(j.rim[0]),
                mm(j.rim[1]),
                mm(w)
            )));
        }
        let (h0, h1) = self.hub_extent();
        if !(j.hub[0] > h0 && j.hub[1] < h1) {
            return Err(ModelError(format!(
                "wheel `{}`: the web meets the hub outside it: at the hub's outer face its \
                 faces are at a = {:.1} and {:.1} mm, the hub spans {:.1} … {:.1} mm",
                self.name,
                mm(j.hub[0]),
                mm(j.hub[1]),
                mm(h0),
                mm(h1)
            )));
        }
        Ok(())
    }

    /// The section outline, counterclockwise in the (a, r) plane, as a closed polygon (first
    /// point not repeated): the tread contour at its own points, each web face sampled at
    /// `web_samples` + 1 radii (the "exact" outline for Pappus checks as `web_samples` grows;
    /// a straight web is exact with 1). For an outline wheel: the polygon its mesh meshes, the
    /// outline with its top chain replaced by the tread contour ([`WheelOutline::with_tread`]);
    /// `web_samples` does not apply.
    pub fn outline_sampled(&self, web_samples: usize) -> Result<Vec<[f64; 2]>, ModelError> {
        self.validate()?;
        if let Some(outline) = &self.outline {
            return Ok(outline.with_tread(&self.tread, self.tape_offset_m)?.0);
        }
        let curve = self.web_curve()?;
        let (h0, h1) = self.hub_extent();
        let (rb, rh, ri) = (
            self.bore_radius_m,
            self.hub_outer_radius_m,
            self.rim_inner_radius_m,
        );
        let w = self.rim_width_m;
        let n = web_samples.max(1);
        let face = |f: f64, k: usize| {
            let r = rh + (ri - rh) * k as f64 / n as f64;
            [curve.face_point_at(r, f)[0], r]
        };
        let mut p = vec![[h0, rb], [h1, rb], [h1, rh]];
        p.extend((0..=n).map(|k| face(0.5, k)));
        p.push([w, ri]);
        p.push([w, self.outer_radius(w)]);
        let mut tread: Vec<f64> = self
            .tread
            .points()
            .iter()
            .map(|q| q.0 + self.tape_offset_m)
            .filter(|&a| a > 0.0 && a < w)
            .collect();
        tread.reverse();
        p.extend(tread.into_iter().map(|a| [a, self.outer_radius(a)]));
        p.push([0.0, self.outer_radius(0.0)]);
        p.push([0.0, ri]);
        p.extend((0..=n).rev().map(|k| face(-0.5, k)));
        p.push([h0, rh]);
        Ok(p)
    }

    /// [`WheelSection::outline_sampled`] with 200 samples per web face.
    pub fn outline(&self) -> Result<Vec<[f64; 2]>, ModelError> {
        self.outline_sampled(200)
    }
}

/// `∫∫ r dA` of a counterclockwise polygon in (a, r) by Green's theorem,
/// `∫∫ r dA = −½ ∮ r² da = −Σ (a_j − a_i)(r_i² + r_i r_j + r_j²)/6` (exact for straight edges);
/// the volume of the solid of revolution is `V = 2π ∫∫ r dA` (Pappus–Guldinus).
pub fn pappus_volume(polygon: &[[f64; 2]]) -> f64 {
    let n = polygon.len();
    let first_moment: f64 = (0..n)
        .map(|i| {
            let (p, q) = (polygon[i], polygon[(i + 1) % n]);
            -(q[0] - p[0]) * (p[1] * p[1] + p[1] * q[1] + q[1] * q[1]) / 6.0
        })
        .sum();
    2.0 * std::f64::consts::PI * first_moment.abs()
}
