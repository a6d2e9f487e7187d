//! Extruded hexahedral meshes of a cross-section.
//!
//! 1. [`SectionMesh::from_patches`]: a structured quadrilateral mesh of a plane section, built
//!    from four-sided mapped patches. Each side is a polyline resampled at equal arc length
//!    into its number of divisions; the interior follows the transfinite (Coons) interpolation
//!    `P(u,v) = (1−v)B(u) + vT(u) + (1−u)L(v) + uR(v) − [(1−u)(1−v)P₀₀ + u(1−v)P₁₀ +
//!    (1−u)v P₀₁ + uv P₁₁]` with u = i/n_u, v = j/n_v (Gordon & Hall, *Construction of
//!    curvilinear co-ordinate systems and applications to mesh generation*, Int. J. Numer.
//!    Meth. Eng. 7 (1973) 461–477). Nodes on sides shared by two patches are merged, so the
//!    mesh is conforming when neighbouring sides carry the same divisions. Every quad is
//!    checked to be counterclockwise and convex at all four corners (so its bilinear Jacobian
//!    is positive everywhere).
//! 2. [`ExtrudedMesh::add_to`]: the section swept along global x into 8-node hexahedra, the
//!    section rotated about x by a cant angle (rail inclination) and placed at a given (y, z).
//!
//! Section coordinates are (y, z); a section point (y, z) at station x lands at
//! `(x, y₀ + y cos β − z sin β, z₀ + y sin β + z cos β)` (β the cant, counterclockwise about +x).
//! Hexahedron nodes: the quad's corners (counterclockwise in y–z) at x_k, then at x_{k+1}: with
//! ξ, η along the quad and ζ along +x, det J = ((∂x/∂ξ × ∂x/∂η)·∂x/∂ζ) > 0.

use std::collections::BTreeMap;

use crate::fe::hex8::HexFormulation;
use crate::fe::model::{Hexahedron, MassKind};
use crate::fe::{Material, Model, ModelError, NodeKind};

/// Node-set label of the foot bottom (fastener seats).
pub const FOOT_BOTTOM: &str = "foot_bottom";
/// Node-set label of the running surface (contact).
pub const RUNNING_SURFACE: &str = "running_surface";

/// One side of a patch: a polyline (m), its number of element divisions, and an optional
/// node-set label given to every node placed on it.
#[derive(Debug, Clone)]
pub struct Side {
    /// Polyline points (at least two), in the side's direction (see [`Patch`]).
    pub points: Vec<[f64; 2]>,
    /// Element divisions along the side (≥ 1); the opposite side must have the same.
    pub divisions: usize,
    /// Node set the side's nodes belong to.
    pub label: Option<&'static str>,
}

/// A four-sided mapped patch. Directions: `bottom` and `top` run with u (left to right),
/// `left` and `right` with v (bottom to top); the patch is counterclockwise, so its corners
/// are bottom[0] = left[0], bottom[end] = right[0], top[0] = left[end], top[end] = right[end].
#[derive(Debug, Clone)]
pub struct Patch {
    /// Side v = 0.
    pub bottom: Side,
    /// Side u = 1.
    pub right: Side,
    /// Side v = 1.
    pub top: Side,
    /// Side u = 0.
    pub left: Side,
}

fn mirror_side(side: &Side, reverse: bool) -> Side {
    let mut points: Vec<[f64; 2]> = side.points.iter().map(|p| [-p[0], p[1]]).collect();
    if reverse {
        points.reverse();
    }
    Side {
        points,
        divisions: side.divisions,
        label: side.label,
    }
}

/// `n + 1` points at equal arc length along a polyline, ends exact.
fn resample(points: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    let seg: Vec<f64> = points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .collect();
    let total: f64 = seg.iter().sum();
    let mut out = vec![points[0]];
    let (mut k, mut start) = (0, 0.0);
    for i in 1..n {
        let s = total * i as f64 / n as f64;
        while k + 1 < seg.len() && start + seg[k] < s {
            start += seg[k];
            k += 1;
        }
        let f = if seg[k] > 0.0 {
            (s - start) / seg[k]
        } else {
            0.0
        };
        let (a, b) = (points[k], points[k + 1]);
        out.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
    }
    out.push(*points.last().expect("a side has points"));
    out
}

/// A patch's grid: n_u, n_v, the points (i fastest) and each point's side labels.
type PatchGrid = (usize, usize, Vec<[f64; 2]>, Vec<Vec<&'static str>>);

impl Patch {
    /// The mirror image in y → −y, still counterclockwise (left and right swap, bottom and top
    /// reverse).
    pub fn mirrored(&self) -> Patch {
        Patch {
            bottom: mirror_side(&self.bottom, true),
            right: mirror_side(&self.left, false),
            top: mirror_side(&self.top, true),
            left: mirror_side(&self.right, false),
        }
    }

    /// Grid points (i fastest, (n_u + 1)(n_v + 1) of them) and, per point, the side labels that
    /// apply to it. Boundary points are the resampled sides themselves.
    fn grid(&self) -> Result<PatchGrid, ModelError> {
        let (nu, nv) = (self.bottom.divisions, self.left.divisions);
        if nu == 0 || nv == 0 || self.top.divisions != nu || self.right.divisions != nv {
            return Err(ModelError(format!(
                "patch divisions must be ≥ 1 and equal on opposite sides, got bottom {}, top {}, \
                 left {}, right {}",
                nu, self.top.divisions, nv, self.right.divisions
            )));
        }
        let sides = [&self.bottom, &self.right, &self.top, &self.left];
        if sides.iter().any(|s| s.points.len() < 2) {
            return Err(ModelError("a patch side needs at least two points".into()));
        }
        let b = resample(&self.bottom.points, nu);
        let t = resample(&self.top.points, nu);
        let l = resample(&self.left.points, nv);
        let r = resample(&self.right.points, nv);
        let close = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-9;
        if !(close(b[0], l[0]) && close(b[nu], r[0]) && close(t[0], l[nv]) && close(t[nu], r[nv])) {
            return Err(ModelError(format!(
                "patch sides do not meet at the corners: bottom {:?}→{:?}, top {:?}→{:?}, \
                 left {:?}→{:?}, right {:?}→{:?}",
                b[0], b[nu], t[0], t[nu], l[0], l[nv], r[0], r[nv]
            )));
        }
        let mut points = Vec::with_capacity((nu + 1) * (nv + 1));
        let mut labels = Vec::with_capacity(points.capacity());
        for j in 0..=nv {
            for i in 0..=nu {
                let (u, v) = (i as f64 / nu as f64, j as f64 / nv as f64);
                let p = if j == 0 {
                    b[i]
                } else if j == nv {
                    t[i]
                } else if i == 0 {
                    l[j]
                } else if i == nu {
                    r[j]
                } else {
                    std::array::from_fn(|a| {
                        (1.0 - v) * b[i][a] + v * t[i][a] + (1.0 - u) * l[j][a] + u * r[j][a]
                            - ((1.0 - u) * (1.0 - v) * b[0][a]
                                + u * (1.0 - v) * b[nu][a]
                                + (1.0 - u) * v * t[0][a]
                                + u * v * t[nu][a])
                    })
                };
                let mut here = Vec::new();
                for (on, side) in [
                    (j == 0, &self.bottom),
                    (i == nu, &self.right),
                    (j == nv, &self.top),
                    (i == 0, &self.left),
                ] {
                    if let (true, Some(label)) = (on, side.label) {
                        here.push(label);
                    }
                }
                points.push(p);
                labels.push(here);
            }
        }
        Ok((nu, nv, points, labels))
    }
}

/// A conforming quadrilateral mesh of a plane section.
#[derive(Debug, Clone)]
pub struct SectionMesh {
    /// Node coordinates (y, z) (m).
    pub points: Vec<[f64; 2]>,
    /// Quads, corner node indices counterclockwise.
    pub quads: Vec<[usize; 4]>,
    /// Labelled node sets (from the patch sides), each sorted by y.
    pub node_sets: BTreeMap<String, Vec<usize>>,
}

impl SectionMesh {
    /// Meshes the patches and merges the nodes of shared sides (distance < 1e-9 m).
    ///
    /// Errors: bad divisions, sides that do not meet, or a quad that is not strictly convex and
    /// counterclockwise at every corner (would give a non-positive hexahedron Jacobian).
    pub fn from_patches(patches: &[Patch]) -> Result<SectionMesh, ModelError> {
        let mut mesh = SectionMesh {
            points: Vec::new(),
            quads: Vec::new(),
            node_sets: BTreeMap::new(),
        };
        let mut boundary: Vec<usize> = Vec::new();
        for (p, patch) in patches.iter().enumerate() {
            let (nu, nv, points, labels) = patch
                .grid()
                .map_err(|e| ModelError(format!("patch {p}: {e}")))?;
            let mut ids = Vec::with_capacity(points.len());
            for (g, (point, labels)) in points.into_iter().zip(labels).enumerate() {
                let (i, j) = (g % (nu + 1), g / (nu + 1));
                let on_boundary = i == 0 || j == 0 || i == nu || j == nv;
                let existing = on_boundary
                    .then(|| {
                        boundary.iter().copied().find(|&n| {
                            let q = mesh.points[n];
                            (q[0] - point[0]).hypot(q[1] - point[1]) < 1e-9
                        })
                    })
                    .flatten();
                let id = existing.unwrap_or_else(|| {
                    mesh.points.push(point);
                    if on_boundary {
                        boundary.push(mesh.points.len() - 1);
                    }
                    mesh.points.len() - 1
                });
                for label in labels {
                    mesh.node_sets
                        .entry(label.to_string())
                        .or_default()
                        .push(id);
                }
                ids.push(id);
            }
            for j in 0..nv {
                for i in 0..nu {
                    let at = |di: usize, dj: usize| ids[i + di + (nu + 1) * (j + dj)];
                    mesh.quads.push([at(0, 0), at(1, 0), at(1, 1), at(0, 1)]);
                }
            }
        }
        for (q, quad) in mesh.quads.iter().enumerate() {
            for c in 0..4 {
                let [a, b, d] =
                    [quad[c], quad[(c + 1) % 4], quad[(c + 3) % 4]].map(|n| mesh.points[n]);
                let cross = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
                if cross <= 0.0 {
                    return Err(ModelError(format!(
                        "quad {q} is inverted or not convex at corner {c} ({a:?})"
                    )));
                }
            }
        }
        let points = mesh.points.clone();
        for set in mesh.node_sets.values_mut() {
            set.sort_by(|&a, &b| points[a][0].total_cmp(&points[b][0]));
            set.dedup();
        }
        Ok(mesh)
    }

    /// Area Σ over quads of the shoelace area (m²): the area of the polygon through the
    /// boundary nodes, the mesh's approximation of the section.
    pub fn area(&self) -> f64 {
        self.quads
            .iter()
            .map(|q| {
                (0..4)
                    .map(|c| {
                        let (a, b) = (self.points[q[c]], self.points[q[(c + 1) % 4]]);
                        a[0] * b[1] - b[0] * a[1]
                    })
                    .sum::<f64>()
                    / 2.0
            })
            .sum()
    }

    /// The nodes of node set `name` (empty if there is none), sorted by y.
    pub fn node_set(&self, name: &str) -> &[usize] {
        self.node_sets.get(name).map(Vec::as_slice).unwrap_or(&[])
    }
}

/// Placement and elements of an extrusion along global x.
#[derive(Debug, Clone)]
pub struct ExtrudeSpec {
    /// x of every station (m), strictly increasing: uniform ([`uniform_stations`]) or graded
    /// ([`graded_stations`]).
    pub stations_x_m: Vec<f64>,
    /// Global (y, z) of the section origin (m).
    pub origin_yz_m: [f64; 2],
    /// Cant β (rad): rotation of the section about +x, counterclockwise in y–z. A 1:40 rail
    /// inclination is β = ±atan(1/40), the sign turning the head towards the track centre.
    pub cant_rad: f64,
    /// Material.
    pub material: Material,
    /// Hexahedron formulation.
    pub formulation: HexFormulation,
    /// Mass kind.
    pub mass: MassKind,
}

/// `divisions` equal elements from `start_x_m` over `length_m`.
pub fn uniform_stations(start_x_m: f64, length_m: f64, divisions: usize) -> Vec<f64> {
    (0..=divisions)
        .map(|k| start_x_m + length_m * k as f64 / divisions.max(1) as f64)
        .collect()
}

/// Stations on [x_min, x_max] graded about `x_centre`: element length `fine_m` at the centre,
/// growing by at most `growth` per element up to `coarse_m` (a geometric grading, so that
/// waves near the wheelset are resolved and the far track costs little). The stations include
/// x_min, x_max and x_centre; every element length lies in [fine_m/growth, coarse_m].
pub fn graded_stations(
    x_min: f64,
    x_max: f64,
    x_centre: f64,
    fine_m: f64,
    coarse_m: f64,
    growth: f64,
) -> Vec<f64> {
    let one_side = |extent: f64| -> Vec<f64> {
        let mut offsets = vec![0.0];
        let mut h = fine_m;
        while offsets.last().copied().unwrap_or(0.0) < extent - 1e-12 {
            let last = *offsets.last().expect("non-empty");
            let remaining = extent - last;
            let step = if remaining < 1.5 * h { remaining } else { h };
            offsets.push(last + step);
            h = (h * growth).min(coarse_m);
        }
        offsets
    };
    let left = one_side(x_centre - x_min);
    let right = one_side(x_max - x_centre);
    let mut stations: Vec<f64> = left.iter().rev().map(|o| x_centre - o).collect();
    stations.extend(right.iter().skip(1).map(|o| x_centre + o));
    stations
}

/// The nodes and hexahedra of an extruded section in a model.
#[derive(Debug, Clone)]
pub struct ExtrudedMesh {
    /// The section.
    pub section: SectionMesh,
    /// The extrusion.
    pub spec: ExtrudeSpec,
    /// x of each station (divisions + 1).
    pub station_x_m: Vec<f64>,
    /// Model node of (section node s, station k) at `s + n_section · k`.
    pub nodes: Vec<usize>,
    /// Model hexahedron of (quad q, segment k) at `q + n_quads · k`.
    pub elements: Vec<usize>,
}

impl ExtrudedMesh {
    /// Adds the extrusion of `section` to `model`, nodes in component `group`.
    pub fn add_to(
        model: &mut Model,
        section: &SectionMesh,
        spec: &ExtrudeSpec,
        group: usize,
    ) -> Result<ExtrudedMesh, ModelError> {
        let stations = &spec.stations_x_m;
        if stations.len() < 2
            || stations.iter().any(|x| !x.is_finite())
            || stations.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(ModelError(format!(
                "an extrusion needs ≥ 2 finite, strictly increasing stations, got {} stations",
                stations.len()
            )));
        }
        if section.quads.is_empty() || !spec.cant_rad.is_finite() {
            return Err(ModelError(
                "an extrusion needs a meshed section and a finite cant".into(),
            ));
        }
        let station_x_m = stations.clone();
        let divisions = station_x_m.len() - 1;
        let mut mesh = ExtrudedMesh {
            section: section.clone(),
            spec: spec.clone(),
            station_x_m,
            nodes: Vec::with_capacity(section.points.len() * (divisions + 1)),
            elements: Vec::with_capacity(section.quads.len() * divisions),
        };
        for k in 0..=divisions {
            for &p in &section.points {
                let position = mesh.position(p, mesh.station_x_m[k]);
                mesh.nodes
                    .push(model.add_node(position, NodeKind::Solid, group));
            }
        }
        for k in 0..divisions {
            for quad in &section.quads {
                let lower = quad.map(|s| mesh.node(s, k));
                let upper = quad.map(|s| mesh.node(s, k + 1));
                mesh.elements.push(model.hexahedra.len());
                model.hexahedra.push(Hexahedron {
                    nodes: [
                        lower[0], lower[1], lower[2], lower[3], upper[0], upper[1], upper[2],
                        upper[3],
                    ],
                    material: spec.material,
                    formulation: spec.formulation,
                    mass: spec.mass,
                });
            }
        }
        Ok(mesh)
    }

    /// Global position of section point `p` = (y, z) at `x` (cant and origin applied).
    pub fn position(&self, p: [f64; 2], x: f64) -> [f64; 3] {
        let (s, c) = self.spec.cant_rad.sin_cos();
        let [y0, z0] = self.spec.origin_yz_m;
        [x, y0 + p[0] * c - p[1] * s, z0 + p[0] * s + p[1] * c]
    }

    /// Number of stations (divisions + 1).
    pub fn station_count(&self) -> usize {
        self.station_x_m.len()
    }

    /// Model node of section node `s` at station `k`.
    pub fn node(&self, s: usize, k: usize) -> usize {
        self.nodes[s + self.section.points.len() * k]
    }

    /// Model hexahedron of section quad `q` in segment `k` (between stations k and k + 1).
    pub fn element(&self, q: usize, k: usize) -> usize {
        self.elements[q + self.section.quads.len() * k]
    }

    /// All model nodes of station `k`, in section-node order.
    pub fn station_nodes(&self, k: usize) -> Vec<usize> {
        (0..self.section.points.len())
            .map(|s| self.node(s, k))
            .collect()
    }

    /// The end section at the first station (x = start).
    pub fn start_nodes(&self) -> Vec<usize> {
        self.station_nodes(0)
    }

    /// The end section at the last station (x = start + length).
    pub fn end_nodes(&self) -> Vec<usize> {
        self.station_nodes(self.station_count() - 1)
    }

    /// The station nearest to `x`.
    pub fn station_nearest(&self, x: f64) -> usize {
        (0..self.station_count())
            .min_by(|&a, &b| {
                (self.station_x_m[a] - x)
                    .abs()
                    .total_cmp(&(self.station_x_m[b] - x).abs())
            })
            .expect("an extrusion has stations")
    }

    /// Model nodes of section node set `name` at station `k`, sorted by section y.
    pub fn set_nodes(&self, name: &str, k: usize) -> Vec<usize> {
        self.section
            .node_set(name)
            .iter()
            .map(|&s| self.node(s, k))
            .collect()
    }

    /// The foot-bottom nodes at station `k` (fastener seats), sorted by section y.
    pub fn foot_bottom_nodes(&self, k: usize) -> Vec<usize> {
        self.set_nodes(FOOT_BOTTOM, k)
    }

    /// The section node of the running surface nearest (in section y) to lateral position
    /// `y_m`, or `None` if the section has no running surface set.
    pub fn running_surface_section_node(&self, y_m: f64) -> Option<usize> {
        self.section
            .node_set(RUNNING_SURFACE)
            .iter()
            .copied()
            .min_by(|&a, &b| {
                (self.section.points[a][0] - y_m)
                    .abs()
                    .total_cmp(&(self.section.points[b][0] - y_m).abs())
            })
    }

    /// The model node of the running surface nearest to section lateral position `y_m` at
    /// station `k`.
    pub fn running_surface_node(&self, y_m: f64, k: usize) -> Option<usize> {
        self.running_surface_section_node(y_m)
            .map(|s| self.node(s, k))
    }
}
