//! A wheel's half cross-section given as a closed outline of (y, r) points, as digitised from
//! a drawing, and its unstructured all-quadrilateral mesh.
//!
//! **Input.** CSV in millimetres, columns `y_mm,r_mm` (the header line is optional, `#` starts
//! a comment), one point per line, the polygon in either orientation, its first point repeated
//! at the end or not. y is axial, **increasing from the flange back face toward the field
//! side**; r is the radius. The outline is moved axially so that the flange back face lies at
//! a = 0, giving the wheel-local (a, r) frame of [`super::section`]: `a = y − y_back`.
//!
//! **Rim, tread and bore.** The polygon is made counterclockwise in (a, r). Its *top chain* is
//! the longest run of consecutive edges through the highest vertex (the flange tip) that all go
//! toward −a (|Δa| > 1 µm): the running surface from the field face (a = W) to the flange back
//! face (a = 0); its axial extent is the rim width W. The *bore* is the run of vertices at the
//! smallest radius (within 1 µm), which must be one axial segment [h₀, h₁] (the axle seat).
//!
//! **Mesh** ([`WheelOutline::mesh`]). The top chain is replaced by the contact's tread contour
//! `r(a) = R₀ + z(a − a_tape)` (R₀ the outline's own top-chain radius at a = a_tape), after
//! checking that the two lie within [`TREAD_TOLERANCE_M`] of each other, so that the mesh's
//! tread *is* the profile the contact uses (up to chords of [`TREAD_CHORD_SAG_M`]). The
//! polygon's edges are divided into pieces ≤ L = 2·3^¼·h ≈ 2.63 h (every vertex kept),
//! triangulated by a constrained Delaunay triangulation refined to a minimum angle of 25° and
//! an area ≤ √3/4 · L² = 3h² (Delaunay refinement: J. Ruppert, J. Algorithms 18 (1995)
//! 548–585; L. P. Chew, 1989; as implemented by the `spade` crate), and each triangle ABC is
//! split into three quadrilaterals through its centroid G and its edge midpoints,
//! `[A, M_AB, G, M_CA]` etc. (the barycentric subdivision; convex for every triangle, since the
//! split is affine-invariant and convex for the equilateral one). Midpoints of shared edges are
//! shared nodes, so the mesh is conforming; three quads per triangle give a mean quad area
//! ≤ h² away from small features. Four sweeps of Laplacian smoothing then move each interior
//! node to the mean of its neighbours wherever every quad stays convex.

mod quads;

use std::path::Path;

use quads::{boundary_edges, edge_key, simplify, smooth, split_into_quads, triangulate};

use super::section::{SectionMesh, TreadContour};
use super::{Side, WheelGroup, WheelMesh, WheelsetSpec};
use crate::fe::{Model, ModelError};

/// Largest allowed distance (m) between the outline's own tread and the contact's tread
/// contour: 1.0 mm.
pub const TREAD_TOLERANCE_M: f64 = 1.0e-3;
/// Chord tolerance (m) with which the tread contour is thinned before meshing (a measured
/// profile may have a point every 0.1 mm): 0.1 mm, so the mesh's tread lies within 0.1 mm of
/// the contour (chords of 3.6 mm on a 16 mm flange-root radius, 20 mm on an R500 tread arc).
pub const TREAD_CHORD_SAG_M: f64 = 1.0e-4;
/// An edge with |Δa| at most this (m) is a face (vertical), not part of the top chain: 1 µm.
const FACE_TOLERANCE_M: f64 = 1.0e-6;
/// Bore vertices have r within this (m) of the smallest radius: 1 µm.
const BORE_TOLERANCE_M: f64 = 1.0e-6;
/// Consecutive points closer than this (m) are duplicates: 1 nm.
const DUPLICATE_TOLERANCE_M: f64 = 1.0e-9;
/// Sweeps of constrained Laplacian smoothing of the quad mesh's interior nodes.
const SMOOTHING_SWEEPS: usize = 4;
/// A mesh node lies on a polygon edge if it is closer than this (m).
const ON_EDGE_M: f64 = 1.0e-9;

/// What is wrong with an outline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OutlineFault {
    /// A line that is neither a comment, the header nor two numbers.
    #[error("line {line}: {message}")]
    Parse { line: usize, message: String },
    /// The file could not be read.
    #[error("cannot read: {0}")]
    Io(String),
    /// Fewer than four distinct points.
    #[error("{count} points; a closed outline needs at least 4")]
    TooFewPoints { count: usize },
    /// A coordinate is NaN or infinite.
    #[error("point {index} is not finite")]
    NonFinite { index: usize },
    /// A radius ≤ 0.
    #[error("point {index}: radius {r_mm} mm must be > 0")]
    NonPositiveRadius { index: usize, r_mm: f64 },
    /// Two consecutive points coincide.
    #[error("points {index} and {next} coincide at ({y_mm}, {r_mm}) mm")]
    DuplicatePoint {
        index: usize,
        next: usize,
        y_mm: f64,
        r_mm: f64,
    },
    /// Two edges cross, touch or overlap.
    #[error("edges {first} and {second} intersect (edge k joins points k and k + 1)")]
    SelfIntersecting { first: usize, second: usize },
    /// The polygon encloses no area.
    #[error("encloses zero area ({area_mm2:e} mm²)")]
    ZeroArea { area_mm2: f64 },
    /// No top chain, or the flange on the wrong side.
    #[error("rim: {0}")]
    Rim(String),
    /// The smallest radius is not one axial segment.
    #[error("bore: {0}")]
    Bore(String),
    /// The outline's tread and the contact's tread contour differ by more than 1 mm.
    #[error(
        "its tread deviates {:.3} mm from the tread contour at a = {:.2} mm from the flange \
         back face (allowed {:.1} mm)",
        .deviation_m * 1e3, .a_m * 1e3, TREAD_TOLERANCE_M * 1e3
    )]
    TreadDeviation { a_m: f64, deviation_m: f64 },
}

/// An error about a named outline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("wheel outline {name}: {fault}")]
pub struct OutlineError {
    /// The outline's name (its file).
    pub name: String,
    /// What is wrong.
    pub fault: OutlineFault,
}

impl From<OutlineError> for ModelError {
    fn from(e: OutlineError) -> Self {
        ModelError(e.to_string())
    }
}

/// A wheel's half cross-section as a closed polygon in wheel-local (a, r) metres
/// (counterclockwise, a from the flange back face toward the field side); see the module docs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WheelOutline {
    name: String,
    points: Vec<[f64; 2]>,
    /// y of the flange back face in the input (m): a = y − y_back.
    y_back_m: f64,
    rim_width_m: f64,
    bore_radius_m: f64,
    hub_extent_m: (f64, f64),
    /// Top chain: vertex indices from the field end to the back end (counterclockwise).
    #[serde(skip)]
    top: (usize, usize),
}

impl WheelOutline {
    /// Reads CSV text (`y_mm,r_mm`, see the module docs); `name` labels errors.
    pub fn from_csv_str(name: &str, text: &str) -> Result<WheelOutline, OutlineError> {
        let err = |fault| OutlineError {
            name: name.to_string(),
            fault,
        };
        let mut points = Vec::new();
        let mut first_data = true;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parse = |message: String| {
                err(OutlineFault::Parse {
                    line: i + 1,
                    message,
                })
            };
            if fields.len() != 2 {
                return Err(parse(format!(
                    "expected two fields y_mm,r_mm, got {line:?}"
                )));
            }
            let numbers: Vec<Option<f64>> = fields.iter().map(|f| f.parse().ok()).collect();
            match (numbers[0], numbers[1]) {
                (Some(y), Some(r)) => points.push([y * 1e-3, r * 1e-3]),
                _ if first_data && fields[0] == "y_mm" && fields[1] == "r_mm" => {}
                _ => return Err(parse(format!("expected two numbers (mm), got {line:?}"))),
            }
            first_data = false;
        }
        WheelOutline::new(name, &points)
    }

    /// Reads a CSV file (see [`WheelOutline::from_csv_str`]).
    pub fn from_file(path: &Path) -> Result<WheelOutline, OutlineError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| OutlineError {
            name: name.clone(),
            fault: OutlineFault::Io(e.to_string()),
        })?;
        WheelOutline::from_csv_str(&name, &text)
    }

    /// From points (y, r) in metres (y as in the CSV); checks them as the module docs say.
    pub fn new(name: &str, points_m: &[[f64; 2]]) -> Result<WheelOutline, OutlineError> {
        let err = |fault| OutlineError {
            name: name.to_string(),
            fault,
        };
        let mut p = points_m.to_vec();
        if p.len() > 1 && dist(p[0], p[p.len() - 1]) <= DUPLICATE_TOLERANCE_M {
            p.pop();
        }
        check_polygon(&mut p).map_err(err)?;
        let top = top_chain(&p).map_err(err)?;
        let y_back = p[top.1][0];
        for q in &mut p {
            q[0] -= y_back;
        }
        let (bore_radius_m, hub_extent_m) = bore(&p).map_err(err)?;
        Ok(WheelOutline {
            name: name.to_string(),
            rim_width_m: p[top.0][0],
            points: p,
            y_back_m: y_back,
            bore_radius_m,
            hub_extent_m,
            top,
        })
    }

    /// The polygon (a, r) (m), counterclockwise, first point not repeated.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The outline's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// y of the flange back face in the input (m).
    pub fn y_back_m(&self) -> f64 {
        self.y_back_m
    }

    /// Rim width W (m): the axial extent of the top chain, flange back face to field face.
    pub fn rim_width_m(&self) -> f64 {
        self.rim_width_m
    }

    /// Bore radius (m): the smallest radius of the outline.
    pub fn bore_radius_m(&self) -> f64 {
        self.bore_radius_m
    }

    /// Axial extent [h₀, h₁] of the bore (m, wheel-local a): the axle's wheel seat.
    pub fn hub_extent_m(&self) -> (f64, f64) {
        self.hub_extent_m
    }

    /// The top chain (a, r) in increasing a, from the flange back face to the field face.
    pub fn tread_points(&self) -> Vec<[f64; 2]> {
        let n = self.points.len();
        let (f, b) = self.top;
        let len = (b + n - f) % n;
        (0..=len).map(|k| self.points[(b + n - k) % n]).collect()
    }

    /// The polygon that [`WheelOutline::mesh`] meshes: the top chain replaced by the tread
    /// contour `r = R₀ + z(a − tape_offset_m)` over [0, W] (thinned to chords within
    /// [`TREAD_CHORD_SAG_M`]), after checking that it lies within [`TREAD_TOLERANCE_M`] of the
    /// outline's own tread. Returns the polygon and the number of its tread vertices (the
    /// last ones, in decreasing a).
    pub fn with_tread(
        &self,
        tread: &TreadContour,
        tape_offset_m: f64,
    ) -> Result<(Vec<[f64; 2]>, usize), OutlineError> {
        let err = |fault| OutlineError {
            name: self.name.clone(),
            fault,
        };
        let w = self.rim_width_m;
        if !(tape_offset_m > 0.0 && tape_offset_m < w) {
            return Err(err(OutlineFault::Rim(format!(
                "tape circle at a = {:.1} mm lies outside the rim [0, {:.1}] mm",
                tape_offset_m * 1e3,
                w * 1e3
            ))));
        }
        let own = self.tread_points();
        let r0 = interpolate(&own, tape_offset_m);
        let at = |a: f64| [a, r0 + tread.radius_increase(a - tape_offset_m)];
        let mut contour = vec![at(0.0)];
        contour.extend(
            tread
                .points()
                .iter()
                .map(|q| q.0 + tape_offset_m)
                .filter(|&a| a > ON_EDGE_M && a < w - ON_EDGE_M)
                .map(at),
        );
        contour.push(at(w));
        let (a_m, deviation_m) = worst_deviation(&own, &contour);
        if deviation_m > TREAD_TOLERANCE_M {
            return Err(err(OutlineFault::TreadDeviation { a_m, deviation_m }));
        }
        let contour = simplify(&contour, TREAD_CHORD_SAG_M);
        let n = self.points.len();
        let (f, b) = self.top;
        let rest = (f + n - b) % n - 1;
        let mut poly: Vec<[f64; 2]> = (1..=rest).map(|k| self.points[(b + k) % n]).collect();
        poly.extend(contour.iter().rev());
        check_polygon(&mut poly).map_err(err)?;
        Ok((poly, contour.len()))
    }

    /// Meshes the outline with the tread contour (see the module docs) into quadrilaterals of
    /// in-plane size ≈ `h` (m).
    pub fn mesh(
        &self,
        tread: &TreadContour,
        tape_offset_m: f64,
        h: f64,
    ) -> Result<SectionMesh, ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError(format!("element size {h} m must be > 0")));
        }
        let (poly, n_tread) = self.with_tread(tread, tape_offset_m)?;
        let n = poly.len();
        let tread_edges: Vec<usize> = (n - n_tread..n - 1).collect();
        let (h0, h1) = self.hub_extent_m;
        let bore = [[h0, self.bore_radius_m], [h1, self.bore_radius_m]];
        let (nodes, triangles) = triangulate(&poly, 2.0 * 3f64.powf(0.25) * h)
            .map_err(|m| ModelError(format!("wheel outline {}: mesh: {m}", self.name)))?;
        let mut mesh = split_into_quads(&nodes, &triangles);
        let boundary = boundary_edges(&mesh.quads);
        smooth(&mut mesh, &boundary, SMOOTHING_SWEEPS);
        let on = |p: [f64; 2], edges: &[([f64; 2], [f64; 2])]| {
            edges
                .iter()
                .any(|&(u, v)| segment_distance(p, u, v) < ON_EDGE_M)
        };
        let tread_segments: Vec<_> = tread_edges
            .iter()
            .map(|&e| (poly[e], poly[e + 1]))
            .collect();
        let mut boundary_nodes: Vec<usize> = boundary.keys().flat_map(|e| [e.0, e.1]).collect();
        boundary_nodes.sort_unstable();
        boundary_nodes.dedup();
        let mut tread_nodes: Vec<usize> = boundary_nodes
            .iter()
            .copied()
            .filter(|&i| on(mesh.nodes[i], &tread_segments))
            .collect();
        let mut bore_nodes: Vec<usize> = boundary_nodes
            .iter()
            .copied()
            .filter(|&i| on(mesh.nodes[i], &[(bore[0], bore[1])]))
            .collect();
        let by_a = |v: &mut Vec<usize>, nodes: &[[f64; 2]]| {
            v.sort_by(|&i, &j| nodes[i][0].total_cmp(&nodes[j][0]));
        };
        by_a(&mut tread_nodes, &mesh.nodes);
        by_a(&mut bore_nodes, &mesh.nodes);
        mesh.tread_quads = tread_nodes
            .windows(2)
            .map(|w| boundary.get(&edge_key(w[0], w[1])).copied())
            .collect::<Option<Vec<usize>>>()
            .ok_or_else(|| {
                ModelError(format!(
                    "wheel outline {}: mesh: the tread nodes are not one boundary chain",
                    self.name
                ))
            })?;
        if bore_nodes.len() < 2 {
            return Err(ModelError(format!(
                "wheel outline {}: mesh: fewer than two bore nodes",
                self.name
            )));
        }
        mesh.tread_nodes = tread_nodes;
        mesh.bore_nodes = bore_nodes;
        Ok(mesh)
    }
}

/// One wheel alone, revolved from `section` (e.g. [`WheelOutline::mesh`]) for wheel `side` of
/// `spec` (n_θ, back-to-back, material, element formulation and mass kind), positioned as in
/// the wheelset with axle centre `origin` (m); clamp [`WheelMesh::bore_nodes`] for
/// wheel-only modal studies.
pub fn build_wheel_from_section(
    model: &mut Model,
    spec: &WheelsetSpec,
    side: Side,
    section: SectionMesh,
    origin: [f64; 3],
) -> Result<WheelMesh, ModelError> {
    if spec.n_theta < 8 || !spec.n_theta.is_multiple_of(4) {
        return Err(ModelError(format!(
            "n_theta = {} must be a multiple of 4 and ≥ 8",
            spec.n_theta
        )));
    }
    let group = model.group(side.group_name());
    WheelMesh::build(model, spec, side, section, origin, group)
}

fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// Twice the signed area of triangle (p, q, s): `(q − p) × (s − p)`.
fn orient(p: [f64; 2], q: [f64; 2], s: [f64; 2]) -> f64 {
    (q[0] - p[0]) * (s[1] - p[1]) - (q[1] - p[1]) * (s[0] - p[0])
}

/// Signed area (shoelace formula), positive counterclockwise.
fn signed_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    0.5 * (0..n)
        .map(|i| orient([0.0, 0.0], p[i], p[(i + 1) % n]))
        .sum::<f64>()
}

/// Distance from `p` to the segment [u, v].
fn segment_distance(p: [f64; 2], u: [f64; 2], v: [f64; 2]) -> f64 {
    let d = [v[0] - u[0], v[1] - u[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - u[0]) * d[0] + (p[1] - u[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, [u[0] + t * d[0], u[1] + t * d[1]])
}

/// Whether the closed segments [p1, p2] and [q1, q2] share a point.
fn segments_meet(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    let within = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (0..2).all(|k| c[k] >= a[k].min(b[k]) && c[k] <= a[k].max(b[k]))
    };
    (d1 == 0.0 && within(q1, q2, p1))
        || (d2 == 0.0 && within(q1, q2, p2))
        || (d3 == 0.0 && within(p1, p2, q1))
        || (d4 == 0.0 && within(p1, p2, q2))
}

/// Checks a polygon (closing point already removed) and makes it counterclockwise: ≥ 4
/// points, finite, r > 0, no consecutive duplicates, non-zero area, simple.
fn check_polygon(p: &mut [[f64; 2]]) -> Result<(), OutlineFault> {
    let n = p.len();
    if n < 4 {
        return Err(OutlineFault::TooFewPoints { count: n });
    }
    if let Some(index) = p
        .iter()
        .position(|q| !(q[0].is_finite() && q[1].is_finite()))
    {
        return Err(OutlineFault::NonFinite { index });
    }
    if let Some(index) = p.iter().position(|q| q[1] <= 0.0) {
        return Err(OutlineFault::NonPositiveRadius {
            index,
            r_mm: p[index][1] * 1e3,
        });
    }
    if let Some(index) = (0..n).find(|&i| dist(p[i], p[(i + 1) % n]) <= DUPLICATE_TOLERANCE_M) {
        return Err(OutlineFault::DuplicatePoint {
            index,
            next: (index + 1) % n,
            y_mm: p[index][0] * 1e3,
            r_mm: p[index][1] * 1e3,
        });
    }
    let area = signed_area(p);
    let extent = |k: usize| {
        let (lo, hi) = p.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, q| {
            (m.0.min(q[k]), m.1.max(q[k]))
        });
        hi - lo
    };
    if area.abs() <= 1e-12 * extent(0) * extent(1) {
        return Err(OutlineFault::ZeroArea {
            area_mm2: area * 1e6,
        });
    }
    for i in 0..n {
        let (p1, p2) = (p[i], p[(i + 1) % n]);
        // The next edge shares p2: it may only meet [p1, p2] there (no folding back).
        let p3 = p[(i + 2) % n];
        if orient(p1, p2, p3) == 0.0
            && (p3[0] - p2[0]) * (p1[0] - p2[0]) + (p3[1] - p2[1]) * (p1[1] - p2[1]) > 0.0
        {
            return Err(OutlineFault::SelfIntersecting {
                first: i,
                second: (i + 1) % n,
            });
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            if segments_meet(p1, p2, p[j], p[(j + 1) % n]) {
                return Err(OutlineFault::SelfIntersecting {
                    first: i,
                    second: j,
                });
            }
        }
    }
    if area < 0.0 {
        p.reverse();
    }
    Ok(())
}

/// The top chain of a counterclockwise polygon: (field end, back end) vertex indices; see the
/// module docs.
fn top_chain(p: &[[f64; 2]]) -> Result<(usize, usize), OutlineFault> {
    let n = p.len();
    let top_edge = |i: usize| p[(i + 1) % n][0] - p[i][0] < -FACE_TOLERANCE_M;
    let m = (0..n)
        .max_by(|&i, &j| p[i][1].total_cmp(&p[j][1]))
        .unwrap_or(0);
    let (mut f, mut b) = (m, m);
    while top_edge(b) && (b + 1) % n != f {
        b = (b + 1) % n;
    }
    while top_edge((f + n - 1) % n) && (f + n - 1) % n != b {
        f = (f + n - 1) % n;
    }
    if f == b {
        return Err(OutlineFault::Rim(
            "no top chain: the highest point has no edge going along the rim".into(),
        ));
    }
    let (back, field) = (p[b][0], p[f][0]);
    if p[m][0] - back > 0.5 * (field - back) {
        return Err(OutlineFault::Rim(format!(
            "the highest point (the flange) lies {:.1} mm from the back end of the {:.1} mm \
             rim: y must increase from the flange back face toward the field side",
            (p[m][0] - back) * 1e3,
            (field - back) * 1e3
        )));
    }
    Ok((f, b))
}

/// Bore radius and axial extent of a counterclockwise polygon; see the module docs.
fn bore(p: &[[f64; 2]]) -> Result<(f64, (f64, f64)), OutlineFault> {
    let n = p.len();
    let r_min = p.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
    let low = |i: usize| p[i % n][1] <= r_min + BORE_TOLERANCE_M;
    let starts: Vec<usize> = (0..n).filter(|&i| low(i) && !low(i + n - 1)).collect();
    if starts.len() != 1 {
        return Err(OutlineFault::Bore(format!(
            "the vertices at the smallest radius {:.3} mm form {} separate runs, not one \
             axial segment",
            r_min * 1e3,
            starts.len()
        )));
    }
    let s = starts[0];
    let len = (0..n).take_while(|&k| low(s + k)).count();
    let (a0, a1) = (p[s][0], p[(s + len - 1) % n][0]);
    if len < 2 || a1 <= a0 {
        return Err(OutlineFault::Bore(format!(
            "the smallest radius {:.3} mm is reached at a single point, not along an axial \
             segment",
            r_min * 1e3
        )));
    }
    Ok((r_min, (a0, a1)))
}

/// Linear interpolation of r at `a` on a polyline in increasing a (clamped at the ends).
fn interpolate(line: &[[f64; 2]], a: f64) -> f64 {
    let i = line.partition_point(|q| q[0] <= a).clamp(1, line.len() - 1);
    let (p, q) = (line[i - 1], line[i]);
    p[1] + (q[1] - p[1]) * ((a - p[0]) / (q[0] - p[0])).clamp(0.0, 1.0)
}

/// The largest distance from a vertex of either polyline to the other one (the Hausdorff
/// distance of the vertex sets to the polylines) and the a at which it occurs.
fn worst_deviation(one: &[[f64; 2]], other: &[[f64; 2]]) -> (f64, f64) {
    let to = |p: [f64; 2], line: &[[f64; 2]]| {
        line.windows(2)
            .map(|w| segment_distance(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    };
    one.iter()
        .map(|&p| (p[0], to(p, other)))
        .chain(other.iter().map(|&p| (p[0], to(p, one))))
        .fold((0.0, 0.0), |m, d| if d.1 > m.1 { d } else { m })
}
