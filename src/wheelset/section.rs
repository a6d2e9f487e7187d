//! The wheel's half cross-section in the (a, r) plane and its structured quadrilateral mesh.
//!
//! Coordinates of the section (wheel-local): `a` axial, measured from the **back face of the
//! flange** (the inner face of the rim, toward the track centre) positive toward the **field
//! side** (away from the track centre, toward the axle end); `r` radial from the axle axis. The
//! rim occupies `0 ≤ a ≤ W` (W the rim width); the tape (nominal rolling) circle of radius R₀
//! lies at `a = a_tape` (70 mm for LM). All dimensions and their sources: `docs/wheelset.md`.
//!
//! The section is three mapped patches sharing node rows (so the mesh is conforming):
//!
//! ```text
//!   r ▲     rim: a ∈ [0, W], r from R_ri up to the tread contour r_o(a)
//!     │  ┌──flange──┬──────tread──────┐
//!     │  │          │web│             │  R_ri
//!     │  └──────────┤   ├─────────────┘
//!     │              \   \             web: straight (conical) plate, thickness t_r at the
//!     │               \   \            rim → t_h at the hub, midline from a_wr (rim) to
//!     │        ┌───────┤   ├──────┐    a_wr + dish (hub)
//!     │        │      hub         │  R_ho
//!     │        └──────────────────┘  R_bore (= axle wheel seat)
//!     └───────────────────────────────► a
//! ```
//!
//! Tread contour `r_o(a) = R₀ + z(s)`, `s = a − a_tape`, with `z(s)` the radius increase in
//! the profile side frame of `corrugation-vehicle` (s toward the field side, z = radius
//! increase): so `Profile::points()` of the vehicle crate's LM profile can be passed to
//! [`TreadContour::from_points`] unchanged.

use crate::fe::ModelError;

/// The tread outer contour z(s) (m), piecewise linear through points in increasing s;
/// constant beyond its ends.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "TreadPoints")]
pub struct TreadContour {
    points: Vec<(f64, f64)>,
}

/// The serialised form of a [`TreadContour`]; read through [`TreadContour::from_points`], so a
/// configuration's points are sorted, de-duplicated and checked like any other.
#[derive(serde::Deserialize)]
struct TreadPoints {
    points: Vec<(f64, f64)>,
}

impl TryFrom<TreadPoints> for TreadContour {
    type Error = String;
    fn try_from(raw: TreadPoints) -> Result<Self, String> {
        TreadContour::from_points(&raw.points).map_err(|e| e.0)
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

    /// An LM-like contour from the published characteristic dimensions (metres, side frame):
    /// flange back face at s = −b (b = 70 mm), flange height h = 27 mm, flange thickness
    /// t = 32 mm measured z_t = 10 mm above the datum, flange face at φ = 70°; one flange-tip
    /// arc tangent to the vertical back face and to the face, of radius
    ///
    /// `R_t = (k (b + s_f) − h + z_t) / (k − 1 + √(1 + k²))`, k = tan φ, s_f = t − b
    ///
    /// (tangency of the circle centred at (R_t − b, h − R_t) to the face line
    /// z = z_t − k (s − s_f)), ≈ 15.2 mm; a flange-root fillet R16 into a 1:20 cone from the
    /// root to s = +32 mm, then a 1:10 cone to the field face at s = +65 mm. A reconstruction
    /// (see `docs/wheelset.md`), not the TB/T 449 drawing.
    pub fn lm_like() -> TreadContour {
        let (b, h, t, z_t) = (0.070, 0.027, 0.032, 0.010);
        let k = 70f64.to_radians().tan();
        let s_f = t - b;
        let norm = (1.0 + k * k).sqrt();
        let r_t = (k * (b + s_f) - h + z_t) / (k - 1.0 + norm);
        let tip = (r_t - b, h - r_t);
        // Outward unit normal of the face (toward +s, +z) and of the 1:20 tread line.
        let n_face = (k / norm, 1.0 / norm);
        let g: f64 = 1.0 / 20.0;
        let n_tread = (g / (1.0 + g * g).sqrt(), 1.0 / (1.0 + g * g).sqrt());
        let mut pts = Vec::new();
        // Tip arc from the back face (angle π) over the top to the face tangent point.
        let a_end = n_face.1.atan2(n_face.0);
        arc(&mut pts, tip, r_t, std::f64::consts::PI, a_end);
        // Root fillet (radius R, centre outside the material): n·C = c + R for both lines,
        // face: n_face·x = n_face·(s_f, z_t); tread: n_tread·x = 0.
        let r_root = 0.016;
        let c_face = n_face.0 * s_f + n_face.1 * z_t + r_root;
        let c_tread = r_root;
        let det = n_face.0 * n_tread.1 - n_face.1 * n_tread.0;
        let centre = (
            (c_face * n_tread.1 - n_face.1 * c_tread) / det,
            (n_face.0 * c_tread - c_face * n_tread.0) / det,
        );
        let a0 = (-n_face.1).atan2(-n_face.0);
        let a1 = (-n_tread.1).atan2(-n_tread.0);
        arc(&mut pts, centre, r_root, a0, a1);
        let s_break = 0.032;
        pts.push((s_break, -g * s_break));
        pts.push((0.065, -g * s_break - (0.065 - s_break) / 10.0));
        TreadContour { points: pts }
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

/// Appends arc points (centre `c`, radius `r`) from angle `a0` to `a1`, every ≤ 5°.
fn arc(pts: &mut Vec<(f64, f64)>, c: (f64, f64), r: f64, a0: f64, a1: f64) {
    let n = ((a1 - a0).abs() / 5f64.to_radians()).ceil().max(1.0) as usize;
    for i in 0..=n {
        let a = a0 + (a1 - a0) * i as f64 / n as f64;
        pts.push((c.0 + r * a.cos(), c.1 + r * a.sin()));
    }
}

/// The wheel's half cross-section (m), wheel-local (a, r) as in the module docs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WheelSection {
    /// Nominal rolling (tape-circle) radius R₀ (m): 0.420 (840 mm wheel).
    pub rolling_radius_m: f64,
    /// Rim width W (m): 0.135.
    pub rim_width_m: f64,
    /// Tape circle from the flange back face, a_tape (m): 0.070 (LM).
    pub tape_offset_m: f64,
    /// Radius of the rim's inner (web-side) face R_ri (m): 0.360 (60 mm rim under the tape
    /// circle).
    pub rim_inner_radius_m: f64,
    /// Web thickness where it meets the rim t_r (m): 0.026.
    pub web_thickness_rim_m: f64,
    /// Web thickness where it meets the hub t_h (m): 0.036.
    pub web_thickness_hub_m: f64,
    /// Axial position of the web midline at the rim, a_wr (m from the flange back): 0.060.
    pub web_rim_axial_m: f64,
    /// Dish: axial offset of the web midline at the hub (= hub centre) relative to a_wr (m).
    /// **Positive: the hub sits toward the field side (outboard, toward the axle end) of the
    /// web–rim junction.** Default +0.030 (see `docs/wheelset.md` for how sure this is).
    pub dish_m: f64,
    /// Hub length (m): 0.180, centred on a_wr + dish.
    pub hub_length_m: f64,
    /// Hub outer radius R_ho (m): 0.140.
    pub hub_outer_radius_m: f64,
    /// Bore radius R_bore = axle wheel-seat radius (m): 0.0975 (195 mm seat).
    pub bore_radius_m: f64,
    /// Tread contour (side frame of the vehicle crate's profiles).
    pub tread: TreadContour,
}

impl Default for WheelSection {
    fn default() -> Self {
        WheelSection {
            rolling_radius_m: 0.420,
            rim_width_m: 0.135,
            tape_offset_m: 0.070,
            rim_inner_radius_m: 0.360,
            web_thickness_rim_m: 0.026,
            web_thickness_hub_m: 0.036,
            web_rim_axial_m: 0.060,
            dish_m: 0.030,
            hub_length_m: 0.180,
            hub_outer_radius_m: 0.140,
            bore_radius_m: 0.0975,
            tread: TreadContour::lm_like(),
        }
    }
}

/// Key axial positions (m, wheel-local a) of the section.
#[derive(Debug, Clone, Copy)]
struct Stations {
    /// Web edges at the rim (a1 < a2) and at the hub (b1 < b2).
    a1: f64,
    a2: f64,
    b1: f64,
    b2: f64,
    /// Hub faces (h0 < h1).
    h0: f64,
    h1: f64,
}

impl WheelSection {
    /// Outer radius r_o(a) = R₀ + z(a − a_tape) (m).
    pub fn outer_radius(&self, a: f64) -> f64 {
        self.rolling_radius_m + self.tread.radius_increase(a - self.tape_offset_m)
    }

    /// Hub axial extent [h0, h1] (m, wheel-local a).
    pub fn hub_extent(&self) -> (f64, f64) {
        let s = self.stations();
        (s.h0, s.h1)
    }

    fn stations(&self) -> Stations {
        let hub_centre = self.web_rim_axial_m + self.dish_m;
        Stations {
            a1: self.web_rim_axial_m - 0.5 * self.web_thickness_rim_m,
            a2: self.web_rim_axial_m + 0.5 * self.web_thickness_rim_m,
            b1: hub_centre - 0.5 * self.web_thickness_hub_m,
            b2: hub_centre + 0.5 * self.web_thickness_hub_m,
            h0: hub_centre - 0.5 * self.hub_length_m,
            h1: hub_centre + 0.5 * self.hub_length_m,
        }
    }

    /// Checks the ordering of the dimensions: 0 < a1 < a2 < W, h0 < b1 < b2 < h1,
    /// R_bore < R_ho < R_ri < r_o(a) over the rim.
    pub fn validate(&self) -> Result<(), ModelError> {
        let s = self.stations();
        let ok = 0.0 < s.a1
            && s.a2 < self.rim_width_m
            && s.h0 < s.b1
            && s.b2 < s.h1
            && self.web_thickness_rim_m > 0.0
            && self.web_thickness_hub_m > 0.0
            && 0.0 < self.bore_radius_m
            && self.bore_radius_m < self.hub_outer_radius_m
            && self.hub_outer_radius_m < self.rim_inner_radius_m
            && (0..=20).all(|i| {
                self.outer_radius(self.rim_width_m * i as f64 / 20.0) > self.rim_inner_radius_m
            });
        if ok
            && [s.a1, s.a2, s.b1, s.b2, s.h0, s.h1]
                .iter()
                .all(|v| v.is_finite())
        {
            Ok(())
        } else {
            Err(ModelError(format!(
                "wheel section: inconsistent dimensions (need 0 < web at rim < rim width, web \
                 inside the hub, bore < hub < rim inner < tread radius): {self:?}"
            )))
        }
    }

    /// The exact section outline (the tread contour at its own points), counterclockwise in
    /// the (a, r) plane, as a closed polygon (first point not repeated).
    pub fn outline(&self) -> Vec<[f64; 2]> {
        let s = self.stations();
        let (rb, rh, ri) = (
            self.bore_radius_m,
            self.hub_outer_radius_m,
            self.rim_inner_radius_m,
        );
        let w = self.rim_width_m;
        let mut p = vec![
            [s.h0, rb],
            [s.h1, rb],
            [s.h1, rh],
            [s.b2, rh],
            [s.a2, ri],
            [w, ri],
        ];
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
        p.extend([[0.0, ri], [s.a1, ri], [s.b1, rh], [s.h0, rh]]);
        p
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

/// A structured quadrilateral mesh of the section.
#[derive(Debug, Clone)]
pub struct SectionMesh {
    /// Node coordinates (a, r) (m).
    pub nodes: Vec<[f64; 2]>,
    /// Quads, counterclockwise in (a, r).
    pub quads: Vec<[usize; 4]>,
    /// Nodes of the tread contour (rim top row), in increasing a.
    pub tread_nodes: Vec<usize>,
    /// Quads of the rim top row; `tread_quads[i]` spans tread_nodes[i]..tread_nodes[i + 1].
    pub tread_quads: Vec<usize>,
    /// Nodes of the bore (r = R_bore), in increasing a.
    pub bore_nodes: Vec<usize>,
}

/// Number of divisions of a length at element size h: max(min, ⌈len/h⌉).
fn divisions(len: f64, h: f64, min: usize) -> usize {
    ((len / h - 1e-9).ceil() as usize).max(min)
}

/// Axial node positions over consecutive zones [x_k, x_{k+1}] with the given divisions.
fn zone_nodes(bounds: &[f64], divs: &[usize]) -> Vec<f64> {
    let mut out = vec![bounds[0]];
    for (k, &n) in divs.iter().enumerate() {
        let (x0, x1) = (bounds[k], bounds[k + 1]);
        out.extend((1..=n).map(|i| x0 + (x1 - x0) * i as f64 / n as f64));
    }
    out
}

impl SectionMesh {
    /// Meshes `section` with in-plane element size `h` (m): rim, web and hub as mapped patches
    /// (at least two elements through the rim, web and hub thicknesses); the web's top and
    /// bottom node rows are the rim's and the hub's, so the mesh is conforming.
    pub fn new(section: &WheelSection, h: f64) -> Result<SectionMesh, ModelError> {
        section.validate()?;
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError(format!("element size {h} m must be > 0")));
        }
        let s = section.stations();
        let w = section.rim_width_m;
        let (rb, rh, ri) = (
            section.bore_radius_m,
            section.hub_outer_radius_m,
            section.rim_inner_radius_m,
        );
        let n_web = divisions(
            section.web_thickness_rim_m.max(section.web_thickness_hub_m),
            h,
            2,
        );
        let mut mesh = SectionMesh {
            nodes: Vec::new(),
            quads: Vec::new(),
            tread_nodes: Vec::new(),
            tread_quads: Vec::new(),
            bore_nodes: Vec::new(),
        };
        // Rim grid: columns over [0, a1], [a1, a2] (n_web), [a2, W]; rows to the contour.
        let rim_divs = [divisions(s.a1, h, 1), n_web, divisions(w - s.a2, h, 1)];
        let rim_a = zone_nodes(&[0.0, s.a1, s.a2, w], &rim_divs);
        let rim_rows = divisions(section.rolling_radius_m - ri, h, 2);
        let rim = mesh.grid(&rim_a, rim_rows, |a, t| {
            [a, ri + (section.outer_radius(a) - ri) * t]
        });
        mesh.tread_nodes = rim.iter().map(|col| col[rim_rows]).collect();
        // Hub grid: columns over [h0, b1], [b1, b2] (n_web), [b2, h1]; rows bore → R_ho.
        let hub_divs = [
            divisions(s.b1 - s.h0, h, 1),
            n_web,
            divisions(s.h1 - s.b2, h, 1),
        ];
        let hub_a = zone_nodes(&[s.h0, s.b1, s.b2, s.h1], &hub_divs);
        let hub_rows = divisions(rh - rb, h, 2);
        let hub = mesh.grid(&hub_a, hub_rows, |a, t| [a, rb + (rh - rb) * t]);
        mesh.bore_nodes = hub.iter().map(|col| col[0]).collect();
        // Web: bilinear between the hub's top row on [b1, b2] and the rim's bottom row on
        // [a1, a2], sharing those rows.
        let web_len = ((ri - rh).powi(2) + (0.5 * (s.a1 + s.a2 - s.b1 - s.b2)).powi(2)).sqrt();
        let web_rows = divisions(web_len, h, 1);
        let (rim_i0, hub_i0) = (rim_divs[0], hub_divs[0]);
        let mut web: Vec<Vec<usize>> = Vec::with_capacity(n_web + 1);
        for i in 0..=n_web {
            let u = i as f64 / n_web as f64;
            let (bottom, top) = (s.b1 + (s.b2 - s.b1) * u, s.a1 + (s.a2 - s.a1) * u);
            let mut col = vec![hub[hub_i0 + i][hub_rows]];
            for j in 1..web_rows {
                let v = j as f64 / web_rows as f64;
                mesh.nodes
                    .push([bottom + (top - bottom) * v, rh + (ri - rh) * v]);
                col.push(mesh.nodes.len() - 1);
            }
            col.push(rim[rim_i0 + i][0]);
            web.push(col);
        }
        mesh.quads_of(&hub);
        mesh.quads_of(&web);
        let first_rim_quad = mesh.quads.len();
        mesh.quads_of(&rim);
        mesh.tread_quads = (0..rim_a.len() - 1)
            .map(|i| first_rim_quad + i * rim_rows + rim_rows - 1)
            .collect();
        Ok(mesh)
    }

    /// Adds a grid of nodes: columns at `a_values`, `rows` divisions each, node (a, t) placed
    /// by `place(a, t)` with t = j/rows. Returns node ids [column][row].
    fn grid(
        &mut self,
        a_values: &[f64],
        rows: usize,
        place: impl Fn(f64, f64) -> [f64; 2],
    ) -> Vec<Vec<usize>> {
        a_values
            .iter()
            .map(|&a| {
                (0..=rows)
                    .map(|j| {
                        self.nodes.push(place(a, j as f64 / rows as f64));
                        self.nodes.len() - 1
                    })
                    .collect()
            })
            .collect()
    }

    /// Quads of a grid [column][row]: (i, j), (i+1, j), (i+1, j+1), (i, j+1), column-major.
    fn quads_of(&mut self, grid: &[Vec<usize>]) {
        for i in 0..grid.len() - 1 {
            for j in 0..grid[i].len() - 1 {
                self.quads.push([
                    grid[i][j],
                    grid[i + 1][j],
                    grid[i + 1][j + 1],
                    grid[i][j + 1],
                ]);
            }
        }
    }

    /// The tread quad spanning axial position `a` and the mesh's (faceted) contour radius
    /// there; `a` is clamped to the rim.
    pub fn tread_at(&self, a: f64) -> (usize, f64, f64) {
        let at = |i: usize| self.nodes[self.tread_nodes[i]];
        let last = self.tread_nodes.len() - 1;
        let a = a.clamp(at(0)[0], at(last)[0]);
        let i = (0..last).find(|&i| a <= at(i + 1)[0]).unwrap_or(last - 1);
        let (p, q) = (at(i), at(i + 1));
        let r = p[1] + (q[1] - p[1]) * (a - p[0]) / (q[0] - p[0]);
        (i, a, r)
    }
}
