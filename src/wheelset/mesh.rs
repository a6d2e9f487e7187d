//! Revolution of the wheel section into 8-node hexahedra, and the axle as a solid of
//! revolution with an O-grid core.
//!
//! Angles θ are measured about the axle axis (global y) from **straight down** (−z): a point
//! at radius r, angle θ and lateral position y lies at
//!
//! `x = x₀ + r sin θ,  y = y₀ + y,  z = z₀ − r cos θ`,   θ_k = 2πk / n_θ,
//!
//! so the ring k = 0 is the bottom of the wheel, where the rail contact sits. A wheel node is
//! (section node p, ring k); its hexahedra are (section quad q, segment [θ_k, θ_{k+1}]).
//!
//! The axle cross-section (unit radius, scaled by the local radius r(y)) is an O-grid: a core
//! square with its corners on the axes at distance d = 0.6 (the corners at θ = 0, 90°, 180°,
//! 270°), m = n_θ/4 elements per side, bilinear; and a ring from the core's perimeter (its
//! node k, counted counterclockwise from the θ = 0 corner) to the circle node at θ_k, in
//! n_ring layers. No element touches the axis degenerately. At the wheel seats the circle
//! nodes *are* the wheels' bore nodes (same θ_k, same stations), so wheels and axle are
//! conforming. Every hexahedron is checked: if its signed volume is negative (the mirrored
//! low wheel), the two node layers are swapped, so all Jacobians are positive.

use std::f64::consts::PI;
use std::ops::Range;

use super::section::SectionMesh;
use super::{Side, WheelsetSpec};
use crate::fe::hex8::hex8_volume;
use crate::fe::model::Hexahedron;
use crate::fe::{Model, ModelError, NodeKind};

/// Distance of the O-grid core's corners from the axis, as a fraction of the local radius.
const CORE_CORNER: f64 = 0.6;

/// Global position of (r, θ_k, y) relative to the axle centre `origin`.
fn ring_point(origin: [f64; 3], r: f64, theta: f64, y: f64) -> [f64; 3] {
    [
        origin[0] + r * theta.sin(),
        origin[1] + y,
        origin[2] - r * theta.cos(),
    ]
}

/// Angle of ring k of n.
fn theta(k: usize, n: usize) -> f64 {
    2.0 * PI * k as f64 / n as f64
}

/// Pushes a hexahedron on the quads `lower` → `upper` (corresponding corners), fixing the
/// orientation so that the volume is positive; returns its volume.
fn push_hex(
    model: &mut Model,
    spec: &WheelsetSpec,
    lower: [usize; 4],
    upper: [usize; 4],
) -> Result<f64, ModelError> {
    let mut nodes = [
        lower[0], lower[1], lower[2], lower[3], upper[0], upper[1], upper[2], upper[3],
    ];
    let coords = |n: &[usize; 8]| n.map(|i| model.positions()[i]);
    let mut volume = hex8_volume(&coords(&nodes));
    if volume < 0.0 {
        nodes = [
            upper[0], upper[1], upper[2], upper[3], lower[0], lower[1], lower[2], lower[3],
        ];
        volume = hex8_volume(&coords(&nodes));
    }
    if volume.is_nan() || volume <= 0.0 {
        return Err(ModelError(format!(
            "wheelset mesh: degenerate hexahedron {nodes:?} (volume {volume:e} m³)"
        )));
    }
    model.hexahedra.push(Hexahedron {
        nodes,
        material: spec.material,
        formulation: spec.formulation,
        mass: spec.mass,
    });
    Ok(volume)
}

/// One wheel revolved from its section.
#[derive(Debug, Clone)]
pub struct WheelMesh {
    /// Which wheel.
    pub side: Side,
    /// Its component group.
    pub group: usize,
    /// The section mesh it was revolved from.
    pub section: SectionMesh,
    /// Segments around the circumference.
    pub n_theta: usize,
    /// Node (p, k) is `first_node + p·n_θ + k` (consecutive ids).
    pub first_node: usize,
    /// Hexahedron (q, k) is `elements.start + q·n_θ + k`.
    pub elements: Range<usize>,
    /// Mass ρ·ΣV (kg).
    pub mass_kg: f64,
    origin: [f64; 3],
    back_half_m: f64,
}

impl WheelMesh {
    /// Revolves `section` for wheel `side`; its flange back face at |y| = back-to-back/2.
    pub(crate) fn build(
        model: &mut Model,
        spec: &WheelsetSpec,
        side: Side,
        section: SectionMesh,
        origin: [f64; 3],
        group: usize,
    ) -> Result<WheelMesh, ModelError> {
        let n = spec.n_theta;
        let first_node = model.node_count();
        let mut wheel = WheelMesh {
            side,
            group,
            section,
            n_theta: n,
            first_node,
            elements: 0..0,
            mass_kg: 0.0,
            origin,
            back_half_m: 0.5 * spec.back_to_back_m,
        };
        for p in 0..wheel.section.nodes.len() {
            let [a, r] = wheel.section.nodes[p];
            let y = wheel.lateral(a);
            for k in 0..n {
                model.add_node(
                    ring_point(origin, r, theta(k, n), y),
                    NodeKind::Solid,
                    group,
                );
            }
        }
        let first_hex = model.hexahedra.len();
        let mut volume = 0.0;
        for q in 0..wheel.section.quads.len() {
            let quad = wheel.section.quads[q];
            for k in 0..n {
                let lower = quad.map(|p| wheel.node(p, k));
                let upper = quad.map(|p| wheel.node(p, (k + 1) % n));
                volume += push_hex(model, spec, lower, upper)?;
            }
        }
        wheel.elements = first_hex..model.hexahedra.len();
        wheel.mass_kg = volume * spec.material.density_kg_m3;
        Ok(wheel)
    }

    /// Lateral position (m, relative to the axle centre) of wheel-local axial position a.
    pub fn lateral(&self, a: f64) -> f64 {
        self.side.sign() * (self.back_half_m + a)
    }

    /// Wheel-local axial position of lateral position y (m, relative to the axle centre).
    pub fn local_axial(&self, y: f64) -> f64 {
        self.side.sign() * y - self.back_half_m
    }

    /// Model node of section node p on ring k.
    pub fn node(&self, p: usize, k: usize) -> usize {
        self.first_node + p * self.n_theta + k % self.n_theta
    }

    /// The ring of nodes (k = 0..n_θ) of section node p.
    pub fn ring(&self, p: usize) -> Vec<usize> {
        (0..self.n_theta).map(|k| self.node(p, k)).collect()
    }

    /// The tread ring nearest the tape circle (a = `tape_offset_m`), for plotting.
    pub fn tape_ring(&self, tape_offset_m: f64) -> Vec<usize> {
        let p = *self
            .section
            .tread_nodes
            .iter()
            .min_by(|&&p, &&q| {
                let d = |i: usize| (self.section.nodes[i][0] - tape_offset_m).abs();
                d(p).total_cmp(&d(q))
            })
            .expect("a section has tread nodes");
        self.ring(p)
    }

    /// Nodes of the hub bore (all rings of the bore section nodes).
    pub fn bore_nodes(&self) -> Vec<usize> {
        self.section
            .bore_nodes
            .iter()
            .flat_map(|&p| self.ring(p))
            .collect()
    }

    /// The lowest point (θ = 0, −z) of the meshed tread at lateral position `y` (m, relative
    /// to the axle centre): on the faceted contour between the tread nodes, so it lies on the
    /// element face; y is clamped to the rim.
    pub fn tread_point(&self, y: f64) -> [f64; 3] {
        let (_, a, r) = self.section.tread_at(self.local_axial(y));
        ring_point(self.origin, r, 0.0, self.lateral(a))
    }

    /// The hexahedron (model index) holding [`WheelMesh::tread_point`] (segment k = 0,
    /// θ ∈ [0, 2π/n_θ]) and that point.
    pub fn contact_element(&self, y: f64) -> (usize, [f64; 3]) {
        let (i, _, _) = self.section.tread_at(self.local_axial(y));
        let q = self.section.tread_quads[i];
        (self.elements.start + q * self.n_theta, self.tread_point(y))
    }
}

/// The axle of a wheelset.
#[derive(Debug, Clone)]
pub struct AxleMesh {
    /// Its component group.
    pub group: usize,
    /// Hexahedra (model indices).
    pub elements: Range<usize>,
    /// Axial stations y (m, relative to the axle centre), increasing.
    pub stations: Vec<f64>,
    /// Mass ρ·ΣV (kg) (the seat nodes are the wheels', the seat volume is the axle's).
    pub mass_kg: f64,
}

/// The O-grid cross-section of unit radius: node coordinates (p, q) with (p, q) =
/// (sin θ, −cos θ) on the circle, the ids of the circle nodes (ring index k), and the quads.
struct OGrid {
    points: Vec<[f64; 2]>,
    circle: Vec<usize>,
    quads: Vec<[usize; 4]>,
}

impl OGrid {
    fn new(n_theta: usize, n_ring: usize) -> OGrid {
        let m = n_theta / 4;
        let corner = |j: usize| {
            let t = theta(j * m, n_theta);
            [CORE_CORNER * t.sin(), -CORE_CORNER * t.cos()]
        };
        let (c0, c1, c3) = (corner(0), corner(1), corner(3));
        let mut points = Vec::new();
        for j in 0..=m {
            for i in 0..=m {
                let (u, v) = (i as f64 / m as f64, j as f64 / m as f64);
                points.push(std::array::from_fn(|d| {
                    c0[d] + u * (c1[d] - c0[d]) + v * (c3[d] - c0[d])
                }));
            }
        }
        let core = |i: usize, j: usize| i + (m + 1) * j;
        let mut quads = Vec::new();
        for j in 0..m {
            for i in 0..m {
                quads.push([
                    core(i, j),
                    core(i + 1, j),
                    core(i + 1, j + 1),
                    core(i, j + 1),
                ]);
            }
        }
        // Perimeter, counterclockwise from corner 0: sides c0→c1, c1→c2, c2→c3, c3→c0.
        let mut ring: Vec<usize> = (0..n_theta)
            .map(|k| {
                let (side, l) = (k / m, k % m);
                match side {
                    0 => core(l, 0),
                    1 => core(m, l),
                    2 => core(m - l, m),
                    _ => core(0, m - l),
                }
            })
            .collect();
        for level in 1..=n_ring {
            let t = level as f64 / n_ring as f64;
            let next: Vec<usize> = (0..n_theta)
                .map(|k| {
                    let s = points[ring[k]];
                    let th = theta(k, n_theta);
                    let c = [th.sin(), -th.cos()];
                    points.push(std::array::from_fn(|d| (1.0 - t) * s[d] + t * c[d]));
                    points.len() - 1
                })
                .collect();
            for k in 0..n_theta {
                let k1 = (k + 1) % n_theta;
                quads.push([ring[k], next[k], next[k1], ring[k1]]);
            }
            ring = next;
        }
        OGrid {
            points,
            circle: ring,
            quads,
        }
    }
}

impl AxleMesh {
    /// Builds the axle of `spec` conforming to the wheels' bores. The radius profile r(|y|)
    /// is piecewise linear through `spec.axle_profile()`; the stations are the profile's
    /// breakpoints, the wheels' bore stations, and subdivisions at `axle_element_length_m`.
    pub(crate) fn build(
        model: &mut Model,
        spec: &WheelsetSpec,
        high: &WheelMesh,
        low: &WheelMesh,
        origin: [f64; 3],
        group: usize,
    ) -> Result<AxleMesh, ModelError> {
        let n = spec.n_theta;
        let profile = spec.axle_profile()?;
        let radius = |y: f64| {
            let y = y.abs();
            let i = profile
                .partition_point(|p| p.0 <= y)
                .clamp(1, profile.len() - 1);
            let (p, q) = (profile[i - 1], profile[i]);
            p.1 + (q.1 - p.1) * (y - p.0) / (q.0 - p.0)
        };
        // Positive half: stations with the shared ring (Some(section bore node)) or None.
        let seat: Vec<(f64, usize)> = high
            .section
            .bore_nodes
            .iter()
            .map(|&p| (high.lateral(high.section.nodes[p][0]), p))
            .collect();
        let (seat_start, seat_end) = (seat[0].0, seat[seat.len() - 1].0);
        let near = |u: f64, v: f64| (u - v).abs() < 1e-9;
        let mut half: Vec<(f64, Option<usize>)> = vec![(0.0, None)];
        let mut seat_found = false;
        for w in profile.windows(2) {
            let (y0, y1) = (w[0].0, w[1].0);
            if near(y0, seat_start) && near(y1, seat_end) {
                half.pop();
                half.extend(seat.iter().map(|&(y, p)| (y, Some(p))));
                seat_found = true;
            } else {
                let k = ((y1 - y0) / spec.axle_element_length_m - 1e-9)
                    .ceil()
                    .max(1.0) as usize;
                half.extend((1..=k).map(|i| (y0 + (y1 - y0) * i as f64 / k as f64, None)));
            }
        }
        if !seat_found {
            return Err(ModelError(
                "axle profile: no wheel-seat interval matching the hub bore".into(),
            ));
        }
        // Full station list: mirrored negative half (low wheel), then the positive half.
        let mut stations: Vec<(f64, Option<(Side, usize)>)> = half
            .iter()
            .rev()
            .filter(|s| s.0 > 0.0)
            .map(|&(y, p)| (-y, p.map(|p| (Side::Low, p))))
            .collect();
        stations.extend(half.iter().map(|&(y, p)| (y, p.map(|p| (Side::High, p)))));
        let n_ring = ((1.0 - CORE_CORNER / 2f64.sqrt()) * spec.wheel.bore_radius_m
            / (2.0 * spec.element_size_m)
            - 1e-9)
            .ceil()
            .max(1.0) as usize;
        let grid = OGrid::new(n, n_ring);
        let layers: Vec<Vec<usize>> = stations
            .iter()
            .map(|&(y, shared)| {
                let r = radius(y);
                let mut ids: Vec<usize> = grid.points.iter().map(|_| usize::MAX).collect();
                if let Some((side, p)) = shared {
                    let wheel = if side == Side::High { high } else { low };
                    for (k, &c) in grid.circle.iter().enumerate() {
                        ids[c] = wheel.node(p, k);
                    }
                }
                for (c, id) in ids.iter_mut().enumerate() {
                    if *id == usize::MAX {
                        let [p, q] = grid.points[c];
                        let pos = [origin[0] + r * p, origin[1] + y, origin[2] + r * q];
                        *id = model.add_node(pos, NodeKind::Solid, group);
                    }
                }
                ids
            })
            .collect();
        let first_hex = model.hexahedra.len();
        let mut volume = 0.0;
        for s in 0..layers.len() - 1 {
            for quad in &grid.quads {
                let lower = quad.map(|c| layers[s][c]);
                let upper = quad.map(|c| layers[s + 1][c]);
                volume += push_hex(model, spec, lower, upper)?;
            }
        }
        Ok(AxleMesh {
            group,
            elements: first_hex..model.hexahedra.len(),
            stations: stations.iter().map(|s| s.0).collect(),
            mass_kg: volume * spec.material.density_kg_m3,
        })
    }
}
