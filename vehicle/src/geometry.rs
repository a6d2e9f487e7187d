//! Wheel/rail contact geometry of a wheelset on a track, in the cross-section (2-D, yaw not
//! included).
//!
//! Each side is handled in its own side frame (S lateral toward the field side, H up, origin on
//! the track centre line at rail-top level), so the high (σ = +1, y > 0 side) and low (σ = −1)
//! sides use the same code: a wheelset displaced by y toward the high rail and rolled by φ
//! (right-handed about x, high side up) appears on side σ as a shift e = σ·y and a roll σ·φ.
//!
//! Placement: the rail profile is inclined by β (top normal tilted toward the track centre),
//! its crown put at H = 0 and its gauge point (gauge face, `gauge_height` below the crown) at
//! S = gauge/2. The wheel profile point s lies at S_w = a + s, H_w = −(r0 + z_w(s)) in wheelset
//! coordinates, a = back_to_back/2 + back_offset. With roll φ_σ = σφ and centre height H_c:
//!
//!   S(s) = e + cos φ_σ S_w − sin φ_σ H_w,   H(s) = H_c + sin φ_σ S_w + cos φ_σ H_w,
//!
//! and the vertical gap is g(s) = H(s) − h_r(S(s)). Contact points are the local minima of g
//! (where wheel and rail slopes agree); the rigid contact has the smallest gap equal to zero on
//! both sides, which fixes H_c and the roll φ (found by bracketing g_high(φ) = g_low(φ)).
//! The contact angle is δ = atan(dh_r/dS) at the contact (positive toward the flange side),
//! the rolling radius r = r0 + z_w(s_c), the lateral curvatures κ = z''/(1 + z'²)^{3/2} of the
//! wheel (negative for a hollow tread) and the rail (positive for a convex head).

use crate::error::{positive, Result, VehicleError};
use crate::profile::{Profile, ProfileKind};
pub use crate::side::Side;

/// How wheels and rails are placed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeometryConfig {
    /// Track gauge between the gauge points (m).
    pub gauge_m: f64,
    /// Depth of the gauge point below the rail crown (m).
    pub gauge_height_m: f64,
    /// Rail inclination β (rad); 0 when the rail profile is already inclined.
    pub rail_inclination_rad: f64,
    /// Distance between the wheels' flange back faces (m).
    pub back_to_back_m: f64,
    /// Nominal rolling radius at the tread datum (m).
    pub wheel_radius_m: f64,
}

impl Default for GeometryConfig {
    fn default() -> Self {
        Self::paper()
    }
}

impl GeometryConfig {
    /// The paper's track: LM wheels (840 mm) at the Chinese back-to-back 1353 mm on CHN60 rails
    /// inclined 1:40, gauge 1440 mm measured 16 mm below the crown.
    pub fn paper() -> Self {
        Self {
            gauge_m: 1.440,
            gauge_height_m: 0.016,
            rail_inclination_rad: (1.0f64 / 40.0).atan(),
            back_to_back_m: 1.353,
            wheel_radius_m: 0.420,
        }
    }

    /// Checks ranges; every violation is a named parameter error.
    pub fn validate(&self) -> Result<()> {
        positive("gauge_m", self.gauge_m)?;
        positive("gauge_height_m", self.gauge_height_m)?;
        positive("back_to_back_m", self.back_to_back_m)?;
        positive("wheel_radius_m", self.wheel_radius_m)?;
        let bad = |name: &str, value: f64, reason: &str| {
            Err(VehicleError::Parameter {
                name: name.into(),
                value,
                reason: reason.into(),
            })
        };
        if !(0.5..=2.5).contains(&self.gauge_m) {
            return bad("gauge_m", self.gauge_m, "outside 0.5..2.5 m");
        }
        if self.back_to_back_m >= self.gauge_m {
            return bad(
                "back_to_back_m",
                self.back_to_back_m,
                "must be below the gauge",
            );
        }
        if self.gauge_height_m > 0.05 {
            return bad("gauge_height_m", self.gauge_height_m, "above 50 mm");
        }
        if !(self.rail_inclination_rad.is_finite() && self.rail_inclination_rad.abs() <= 0.2) {
            return bad(
                "rail_inclination_rad",
                self.rail_inclination_rad,
                "must be finite and |β| <= 0.2 rad",
            );
        }
        if !(0.1..=1.0).contains(&self.wheel_radius_m) {
            return bad("wheel_radius_m", self.wheel_radius_m, "outside 0.1..1.0 m");
        }
        Ok(())
    }
}

/// One local minimum of the wheel/rail gap on one side.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SurfacePoint {
    /// Vertical gap (m); negative is interpenetration.
    pub gap: f64,
    /// Contact angle δ (rad), positive toward the flange side.
    pub contact_angle: f64,
    /// Rolling radius r0 + z_w (m).
    pub rolling_radius: f64,
    /// Position on the wheel profile (m, side frame of the wheel, from the tread datum).
    pub s_wheel: f64,
    /// Lateral position in the track side frame (m, from the track centre line).
    pub lateral: f64,
    /// Position on the rail relative to its crown (m, toward the field side).
    pub s_rail: f64,
    /// Height of the rail surface there (m, relative to the crown).
    pub height: f64,
    /// Lateral curvature of the wheel profile (1/m, convex toward the rail > 0).
    pub wheel_curvature: f64,
    /// Lateral curvature of the rail profile (1/m, convex head > 0).
    pub rail_curvature: f64,
}

/// A wheel/rail profile pair placed on a track.
#[derive(Debug, Clone)]
pub struct ContactGeometry {
    wheel: Profile,
    rail: Profile,
    crown_s: f64,
    a: f64,
    r0: f64,
    config: GeometryConfig,
    grid: Vec<f64>,
    /// Wheel profile z, z', z'' at the grid points (the grid scan's wheel half, evaluated once).
    wheel_grid: Vec<(f64, f64, f64)>,
}

/// Cosine and sine of a side roll, computed once per scan.
#[derive(Debug, Clone, Copy)]
struct Roll {
    c: f64,
    s: f64,
}

impl Roll {
    fn new(ph: f64) -> Self {
        let (s, c) = (ph.sin(), ph.cos());
        Self { c, s }
    }
}

/// Half width (m) of the window over which profile curvatures are averaged: the scale of a
/// contact patch. Profiles drawn from tangent arcs have curvature jumps at the tangent points;
/// the patch feels the mean curvature over its width, and the average keeps Hertz data
/// continuous as a contact point crosses a tangent point.
pub const CURVATURE_WINDOW: f64 = 1.5e-3;

/// Mean curvature dθ/dℓ of z(s) over [s − w, s + w] (clamped to the profile), θ = atan z'.
fn averaged_curvature(p: &Profile, s: f64, d1: f64, d2: f64) -> f64 {
    let (lo, hi) = p.s_range();
    let (s0, s1) = (
        (s - CURVATURE_WINDOW).max(lo),
        (s + CURVATURE_WINDOW).min(hi),
    );
    if s1 - s0 < 1e-6 {
        return d2 / (1.0 + d1 * d1).powf(1.5);
    }
    let (_, a1, _) = p.eval(s0);
    let (_, b1, _) = p.eval(s1);
    // Arc length of the window from the chord of z.
    let (za, _, _) = p.eval(s0);
    let (zb, _, _) = p.eval(s1);
    let len = (s1 - s0).hypot(zb - za);
    (b1.atan() - a1.atan()) / len
}

/// How far (m) the rail surface continues beyond the ends of its profile along the end
/// tangents ([`ContactGeometry::rail_surface`]).
pub const RAIL_EXTENSION_M: f64 = 5e-3;

/// Grid step (m) of the global gap search before Newton refinement.
const GRID_STEP: f64 = 0.5e-3;

impl ContactGeometry {
    /// Places `wheel` and `rail` on the track described by `config`.
    pub fn new(wheel: &Profile, rail: &Profile, config: &GeometryConfig) -> Result<Self> {
        config.validate()?;
        if wheel.kind() != ProfileKind::Wheel {
            return Err(VehicleError::Profile {
                name: wheel.name().into(),
                reason: "is a rail profile, a wheel profile is needed".into(),
            });
        }
        if rail.kind() != ProfileKind::Rail {
            return Err(VehicleError::Profile {
                name: rail.name().into(),
                reason: "is a wheel profile, a rail profile is needed".into(),
            });
        }
        let (c, s) = (
            config.rail_inclination_rad.cos(),
            config.rail_inclination_rad.sin(),
        );
        // Inclined rail in (s, h), h up.
        let mut pts: Vec<(f64, f64)> = rail
            .raw_points()
            .iter()
            .map(|&(x, z)| (c * x + s * z, s * x - c * z))
            .collect();
        pts.sort_by(|p, q| p.0.total_cmp(&q.0));
        let i_top = (0..pts.len())
            .max_by(|&i, &j| pts[i].1.total_cmp(&pts[j].1))
            .unwrap_or(0);
        let h_top = pts[i_top].1;
        let target = h_top - config.gauge_height_m;
        let gauge_s = (1..=i_top)
            .rev()
            .find(|&i| pts[i - 1].1 <= target && pts[i].1 >= target)
            .map(|i| {
                let (p, q) = (pts[i - 1], pts[i]);
                p.0 + (target - p.1) / (q.1 - p.1) * (q.0 - p.0)
            })
            .ok_or_else(|| VehicleError::Profile {
                name: rail.name().into(),
                reason: format!(
                    "gauge face does not reach {:.1} mm below the crown",
                    config.gauge_height_m * 1e3
                ),
            })?;
        let shift = config.gauge_m / 2.0 - gauge_s;
        let placed: Vec<(f64, f64)> = pts.iter().map(|&(x, h)| (x + shift, h_top - h)).collect();
        let rail_placed = Profile::from_points(rail.name(), ProfileKind::Rail, &placed, None)?;
        let crown_s = pts[i_top].0 + shift;
        let (w0, w1) = wheel.s_range();
        let n = ((w1 - w0) / GRID_STEP).ceil() as usize;
        let grid: Vec<f64> = (0..=n)
            .map(|i| w0 + (w1 - w0) * i as f64 / n as f64)
            .collect();
        let wheel_grid = grid.iter().map(|&s| wheel.eval(s)).collect();
        Ok(Self {
            wheel: wheel.clone(),
            rail: rail_placed,
            crown_s,
            a: config.back_to_back_m / 2.0 + wheel.back_offset(),
            r0: config.wheel_radius_m,
            config: config.clone(),
            grid,
            wheel_grid,
        })
    }

    /// The placement used.
    pub fn config(&self) -> &GeometryConfig {
        &self.config
    }

    /// The wheel profile (side frame, unplaced).
    pub fn wheel_profile(&self) -> &Profile {
        &self.wheel
    }

    /// Nominal rolling radius (m).
    pub fn nominal_radius(&self) -> f64 {
        self.r0
    }

    /// Gap and its first two derivatives along the wheel coordinate s, for shift `e`, centre
    /// height `hc` and side roll `ph`; `None` when s or S(s) lies outside the profiles.
    fn gap(&self, s: f64, e: f64, hc: f64, ph: Roll) -> Option<(f64, f64, f64, f64)> {
        if !self.wheel.contains(s) {
            return None;
        }
        self.gap_with(s, self.wheel.eval(s), e, hc, ph)
    }

    /// [`Self::gap`] with the wheel profile values `(z, z', z'')` at `s` given.
    fn gap_with(
        &self,
        s: f64,
        (zw, zw1, zw2): (f64, f64, f64),
        e: f64,
        hc: f64,
        ph: Roll,
    ) -> Option<(f64, f64, f64, f64)> {
        let (c, sn) = (ph.c, ph.s);
        let (sw, hw) = (self.a + s, -(self.r0 + zw));
        let big_s = e + c * sw - sn * hw;
        let (zr, zr1, zr2) = self.rail_surface(big_s)?;
        let h = hc + sn * sw + c * hw;
        let (hr, hr1, hr2) = (-zr, -zr1, -zr2);
        let (ds, dds) = (c + sn * zw1, sn * zw2);
        let (dh, ddh) = (sn - c * zw1, -c * zw2);
        let g = h - hr;
        let g1 = dh - hr1 * ds;
        let g2 = ddh - hr2 * ds * ds - hr1 * dds;
        Some((g, g1, g2, big_s))
    }

    /// The rail surface z, z', z'' at lateral position `s` (side frame): the profile inside its
    /// range, and beyond either end, for [`RAIL_EXTENSION_M`], the end's tangent line (z'' = 0).
    /// The profile stops where its slope passes 80° ([`crate::profile::MAX_SLOPE`]), at the
    /// gauge corner; a flange pressed against the corner penetrates up to that end, and
    /// without the continuation the penetrated region would be cut there, its deepest point and
    /// its force jumping as the end crosses the search grid.
    fn rail_surface(&self, s: f64) -> Option<(f64, f64, f64)> {
        if self.rail.contains(s) {
            return Some(self.rail.eval(s));
        }
        let (lo, hi) = self.rail.s_range();
        let end = if s < lo && s > lo - RAIL_EXTENSION_M {
            lo
        } else if s > hi && s < hi + RAIL_EXTENSION_M {
            hi
        } else {
            return None;
        };
        let (z, z1, _) = self.rail.eval(end);
        Some((z + z1 * (s - end), z1, 0.0))
    }

    fn point(&self, s: f64, e: f64, hc: f64, ph: Roll) -> Option<SurfacePoint> {
        let (g, _, _, big_s) = self.gap(s, e, hc, ph)?;
        let (zw, zw1, zw2) = self.wheel.eval(s);
        let (zr, zr1, zr2) = self.rail_surface(big_s)?;
        Some(SurfacePoint {
            gap: g,
            contact_angle: (-zr1).atan(),
            rolling_radius: self.r0 + zw,
            s_wheel: s,
            lateral: big_s,
            s_rail: big_s - self.crown_s,
            height: -zr,
            wheel_curvature: -averaged_curvature(&self.wheel, s, zw1, zw2),
            rail_curvature: averaged_curvature(&self.rail, big_s, zr1, zr2),
        })
    }

    /// All local minima of the gap on `side` for the wheelset pose (y, centre height `hc`,
    /// roll), sorted by gap (smallest first). Minima at the ends of the searched range are
    /// dropped unless nothing else exists (then `Err(NoContact)`).
    pub fn minima(&self, side: Side, y: f64, hc: f64, roll: f64) -> Result<Vec<SurfacePoint>> {
        let (e, ph) = (side.sign() * y, Roll::new(side.sign() * roll));
        let vals = self.scan(e, hc, ph);
        self.minima_from(&vals, side, y, e, hc, ph)
    }

    /// Gap at every grid point (`None` where the wheel point lies beside the rail).
    fn scan(&self, e: f64, hc: f64, ph: Roll) -> Vec<Option<f64>> {
        self.grid
            .iter()
            .zip(&self.wheel_grid)
            .map(|(&s, &w)| {
                if self.wheel.contains(s) {
                    self.gap_with(s, w, e, hc, ph).map(|v| v.0)
                } else {
                    None
                }
            })
            .collect()
    }

    /// [`Self::minima`] from the grid gaps `vals` of the same pose.
    fn minima_from(
        &self,
        vals: &[Option<f64>],
        side: Side,
        y: f64,
        e: f64,
        hc: f64,
        ph: Roll,
    ) -> Result<Vec<SurfacePoint>> {
        let mut out = Vec::new();
        for i in 1..self.grid.len().saturating_sub(1) {
            let (Some(gm), Some(g0), Some(gp)) = (vals[i - 1], vals[i], vals[i + 1]) else {
                continue;
            };
            if g0 <= gm && g0 < gp {
                let s = self.refine(self.grid[i - 1], self.grid[i], self.grid[i + 1], e, hc, ph);
                if let Some(p) = self.point(s, e, hc, ph) {
                    out.push(p);
                }
            }
        }
        out.sort_by(|p, q| p.gap.total_cmp(&q.gap));
        out.dedup_by(|p, q| (p.s_wheel - q.s_wheel).abs() < 1e-5);
        if out.is_empty() {
            return Err(VehicleError::NoContact {
                y_mm: y * 1e3,
                reason: format!("{side:?} wheel and rail profiles have no common tangent point"),
            });
        }
        Ok(out)
    }

    /// Elastic contact points on `side`: one per interpenetration region (a run of the wheel
    /// coordinate where the gap is negative). Each region's point has the region's smallest gap
    /// and the geometry at the penetration-weighted centroid s̄ = Σ wᵢ sᵢ / Σ wᵢ, wᵢ = −gᵢ,
    /// over the region's grid points and refined minima (after the interpenetration-region idea
    /// of Kik & Piotrowski, 1996). The centroid moves continuously as the pose changes, also when
    /// a new local minimum appears inside a penetrated region, where picking minima would jump.
    pub fn penetration_regions(
        &self,
        side: Side,
        y: f64,
        hc: f64,
        roll: f64,
    ) -> Result<Vec<SurfacePoint>> {
        let (e, ph) = (side.sign() * y, Roll::new(side.sign() * roll));
        let vals = self.scan(e, hc, ph);
        let minima = self.minima_from(&vals, side, y, e, hc, ph)?;
        let mut out = Vec::new();
        // Regions seeded by penetrating minima; extend over negative grid values.
        let mut used: Vec<(usize, usize)> = Vec::new();
        for m in minima.iter().filter(|m| m.gap < 0.0) {
            let i0 = self
                .grid
                .partition_point(|&s| s < m.s_wheel)
                .min(self.grid.len() - 1);
            let neg = |i: usize| matches!(vals[i], Some(g) if g < 0.0);
            let (mut lo, mut hi) = (i0, i0);
            while lo > 0 && neg(lo - 1) {
                lo -= 1;
            }
            while hi + 1 < self.grid.len() && neg(hi) {
                hi += 1;
            }
            if used.iter().any(|&(a, b)| a == lo && b == hi) {
                continue;
            }
            used.push((lo, hi));
            let mut sw = 0.0;
            let mut ss = 0.0;
            let mut gmin = 0.0f64;
            for (v, s) in vals[lo..=hi].iter().zip(&self.grid[lo..=hi]) {
                if let Some(g) = v.filter(|g| *g < 0.0) {
                    sw += -g;
                    ss += -g * s;
                }
            }
            for q in minima.iter().filter(|q| {
                q.gap < 0.0
                    && q.s_wheel >= self.grid[lo.saturating_sub(1)]
                    && q.s_wheel <= self.grid[hi]
            }) {
                sw += -q.gap;
                ss += -q.gap * q.s_wheel;
                gmin = gmin.min(q.gap);
            }
            if sw <= 0.0 {
                continue;
            }
            if let Some(mut p) = self.point(ss / sw, e, hc, ph) {
                p.gap = gmin;
                out.push(p);
            }
        }
        // A run of negative gaps with no interior minimum: its deepest point lies at the end of
        // the rail profile (a flange against the steep gauge face beyond the modelled head).
        // It is a region too, with the deepest grid gap, so that its force grows from zero as
        // it starts to penetrate instead of appearing whole once a minimum has moved inside.
        let mut k = 0;
        while k < vals.len() {
            if !matches!(vals[k], Some(g) if g < 0.0) {
                k += 1;
                continue;
            }
            let lo = k;
            while k < vals.len() && matches!(vals[k], Some(g) if g < 0.0) {
                k += 1;
            }
            if used.iter().any(|&(a, b)| a <= lo && lo < b.max(a + 1)) {
                continue;
            }
            let (mut sw, mut ss, mut gmin) = (0.0, 0.0, 0.0f64);
            for (v, s) in vals[lo..k].iter().zip(&self.grid[lo..k]) {
                let g = v.unwrap_or(0.0);
                sw += -g;
                ss += -g * s;
                gmin = gmin.min(g);
            }
            if let Some(mut p) = self.point(ss / sw, e, hc, ph) {
                p.gap = gmin;
                out.push(p);
            }
        }
        Ok(out)
    }

    /// Newton on g'(s) = 0 inside [lo, hi] from `s0`, falling back to golden section.
    fn refine(&self, lo: f64, s0: f64, hi: f64, e: f64, hc: f64, ph: Roll) -> f64 {
        let mut s = s0;
        for _ in 0..20 {
            let Some((_, g1, g2, _)) = self.gap(s, e, hc, ph) else {
                break;
            };
            if g2 <= 0.0 {
                break;
            }
            let step = g1 / g2;
            let next = s - step;
            if !(lo..=hi).contains(&next) {
                break;
            }
            s = next;
            if step.abs() < 1e-12 {
                return s;
            }
        }
        // Golden section on g (robust where the curvature is tiny or negative).
        let f = |x: f64| self.gap(x, e, hc, ph).map(|v| v.0).unwrap_or(f64::INFINITY);
        let (mut a, mut b) = (lo, hi);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (b - r * (b - a), a + r * (b - a));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..60 {
            if f1 < f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - r * (b - a);
                f1 = f(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + r * (b - a);
                f2 = f(x2);
            }
        }
        let best = 0.5 * (a + b);
        if f(best) <= f(s) {
            best
        } else {
            s
        }
    }

    /// Smallest gap on `side` for centre height 0 (so H_c = −that is the touching height): the
    /// smallest interior minimum, or the smallest grid value when that is lower (a minimum at
    /// the edge of the profiles keeps the function continuous during the roll search).
    fn min_gap(&self, side: Side, y: f64, roll: f64) -> Result<f64> {
        let (e, ph) = (side.sign() * y, Roll::new(side.sign() * roll));
        let vals = self.scan(e, 0.0, ph);
        let grid_min = vals.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        let interior = self
            .minima_from(&vals, side, y, e, 0.0, ph)
            .map(|m| m[0].gap)
            .unwrap_or(f64::INFINITY);
        let g = interior.min(grid_min);
        if g.is_finite() {
            Ok(g)
        } else {
            Err(VehicleError::NoContact {
                y_mm: y * 1e3,
                reason: format!("{side:?} wheel lies entirely beside its rail"),
            })
        }
    }

    /// Rigid two-side contact at lateral displacement `y` (m): roll and centre height such that
    /// both wheels touch. A second local minimum within `two_point_tol` (m) of touching counts as
    /// a second contact point.
    pub fn rigid_contact(&self, y: f64, two_point_tol: f64) -> Result<RigidContact> {
        let f = |phi: f64| -> Result<f64> {
            Ok(self.min_gap(Side::High, y, phi)? - self.min_gap(Side::Low, y, phi)?)
        };
        let (mut a, mut b) = (-0.03, 0.03);
        let (mut fa, mut fb) = (f(a)?, f(b)?);
        if fa * fb > 0.0 {
            return Err(VehicleError::NoContact {
                y_mm: y * 1e3,
                reason: "no roll angle within ±0.03 rad lets both wheels touch".into(),
            });
        }
        // Bisection with a secant (Illinois) step: f is continuous but only piecewise smooth.
        let mut side = 0;
        for _ in 0..200 {
            let c = (a * fb - b * fa) / (fb - fa);
            let fc = f(c)?;
            if fc * fb < 0.0 {
                a = b;
                fa = fb;
                side = 0;
            } else {
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
            b = c;
            fb = fc;
            if (b - a).abs() < 1e-13 || fc.abs() < 1e-13 {
                break;
            }
        }
        let roll = b;
        if fb.abs() > 1e-9 {
            return Err(VehicleError::NoConvergence {
                solver: "rigid contact roll search".into(),
                iterations: 200,
                residual: "gap difference high - low (m)".into(),
                value: fb,
            });
        }
        let hc = -self.min_gap(Side::High, y, roll)?;
        let pick = |side: Side| -> Result<Vec<SurfacePoint>> {
            let all = self.minima(side, y, hc, roll)?;
            // The touching (smallest-gap) point always, further ones within the tolerance.
            Ok(all
                .into_iter()
                .enumerate()
                .filter(|(i, p)| *i == 0 || p.gap <= two_point_tol)
                .map(|(_, p)| p)
                .collect())
        };
        Ok(RigidContact {
            y,
            roll,
            centre_height: hc,
            high: pick(Side::High)?,
            low: pick(Side::Low)?,
        })
    }
}

/// Rigid contact of a wheelset at one lateral displacement.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RigidContact {
    /// Lateral displacement toward the high rail (m).
    pub y: f64,
    /// Roll (rad, high side up).
    pub roll: f64,
    /// Axle centre height above the crowns (m).
    pub centre_height: f64,
    /// Contact points on the high side, the touching one first.
    pub high: Vec<SurfacePoint>,
    /// Contact points on the low side, the touching one first.
    pub low: Vec<SurfacePoint>,
}

impl RigidContact {
    /// Whether either side has a second contact point.
    pub fn two_point(&self) -> bool {
        self.high.len() > 1 || self.low.len() > 1
    }
}

impl ContactGeometry {
    /// Rigid contact for y from `y_min` to `y_max` (inclusive) in steps of `y_step` (m).
    pub fn sweep(
        &self,
        y_min: f64,
        y_max: f64,
        y_step: f64,
        two_point_tol: f64,
    ) -> Result<Vec<RigidContact>> {
        crate::error::finite("y_min", y_min)?;
        crate::error::finite("y_max", y_max)?;
        positive("y_step", y_step)?;
        if y_max < y_min {
            return Err(VehicleError::Parameter {
                name: "y_max".into(),
                value: y_max,
                reason: format!("below y_min = {y_min}"),
            });
        }
        let n = ((y_max - y_min) / y_step + 1e-9).floor() as usize;
        if n > 100_000 {
            return Err(VehicleError::Parameter {
                name: "y_step".into(),
                value: y_step,
                reason: "more than 100000 rows".into(),
            });
        }
        (0..=n)
            .map(|i| self.rigid_contact(y_min + i as f64 * y_step, two_point_tol))
            .collect()
    }
}
