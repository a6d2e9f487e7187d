//! The 3-D mode shape the HTML report animates: the wheelset and the track near it, from the
//! same model, equations and complex mode vector that [`crate::stability::vtk`] writes for
//! ParaView ([`nodal_displacements`]).
//!
//! Kept: every hexahedron and beam whose nodes all lie within [`WINDOW_M`] of the wheelset's
//! axle along the track (x). The solids are drawn by their boundary faces (a face of a kept
//! hexahedron that no other kept hexahedron shares), split into two triangles; beams (the
//! rails at beam fidelity, the axle, sleepers) are drawn as lines. The mode vector φ is
//! rotated in the complex plane so that its largest translation is real and scaled so that
//! it has length 1; the page shows u(t) = s · Re(φ e^{iωt}) = s (φ_re cos ωt − φ_im sin ωt)
//! with the deformation scale s (m) from its slider.

use std::collections::HashMap;

use faer::c64;
use serde::Serialize;

use crate::fe::SystemMatrices;
use crate::stability::model::StabilityModel;
use crate::stability::vtk::nodal_displacements;

/// Half-length (m) of the track kept either side of the wheelset.
pub const WINDOW_M: f64 = 1.2;

/// C3D8 faces of a hexahedron (outward with the element's node order).
const HEX_FACES: [[usize; 4]; 6] = [
    [0, 3, 2, 1],
    [4, 5, 6, 7],
    [0, 1, 5, 4],
    [1, 2, 6, 5],
    [2, 3, 7, 6],
    [3, 0, 4, 7],
];

/// The mesh near the wheelset and one complex mode on it, flattened for WebGL.
#[derive(Debug, Clone, Serialize)]
pub struct ModeShape3d {
    /// What the shape is ("unstable mode 12: 571.53 Hz, ξ −0.00210").
    pub title: String,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Damping ratio ξ.
    pub damping_ratio: f64,
    /// Node positions x, y, z (m), relative to the wheelset's centre, flattened.
    pub positions_m: Vec<f32>,
    /// Re φ at each node (unit-length mode vector), flattened.
    pub real: Vec<f32>,
    /// Im φ at each node, flattened.
    pub imaginary: Vec<f32>,
    /// Component index of each node (into `component_names`).
    pub components: Vec<u8>,
    /// Component names.
    pub component_names: Vec<String>,
    /// Triangles (node indices, flattened) of the solids' boundary.
    pub triangles: Vec<u32>,
    /// Lines (node indices, flattened): beams.
    pub lines: Vec<u32>,
    /// The size of the kept mesh: its largest extent (m).
    pub extent_m: f64,
}

/// The wheelset and track near it with `shape` (over the equations of `system`) on them;
/// `None` when the model has no wheelset node or the shape is zero.
pub fn mode_shape_3d(
    built: &StabilityModel,
    system: &SystemMatrices,
    shape: &[c64],
    title: &str,
    frequency_hz: f64,
    damping_ratio: f64,
) -> Option<ModeShape3d> {
    let model = &built.model;
    let positions = model.positions();
    let groups = model.node_groups();
    let names = model.group_names();
    let wheelset_group = |g: usize| {
        let n = names[g].as_str();
        n == crate::wheelset::HIGH_WHEEL_GROUP
            || n == crate::wheelset::LOW_WHEEL_GROUP
            || n == crate::wheelset::AXLE_GROUP
    };
    let wheelset_nodes: Vec<usize> = (0..positions.len())
        .filter(|&i| wheelset_group(groups[i]))
        .collect();
    if wheelset_nodes.is_empty() {
        return None;
    }
    let mut centre = [0.0; 3];
    for &i in &wheelset_nodes {
        for (c, p) in centre.iter_mut().zip(positions[i]) {
            *c += p / wheelset_nodes.len() as f64;
        }
    }
    let near = |i: usize| (positions[i][0] - centre[0]).abs() <= WINDOW_M;
    let displacement = nodal_displacements(model, system, shape);
    // The phase that makes the largest translation real, and the norm.
    let (mut largest, mut norm_sqr) = (c64::new(0.0, 0.0), 0.0);
    for (i, d) in displacement.iter().enumerate() {
        if !near(i) {
            continue;
        }
        for z in d {
            norm_sqr += z.norm_sqr();
            if z.norm_sqr() > largest.norm_sqr() {
                largest = *z;
            }
        }
    }
    let norm = norm_sqr.sqrt();
    if norm == 0.0 || !norm.is_finite() {
        return None;
    }
    let rotate = largest.conj() / (largest.norm() * norm);

    let mut index = HashMap::new();
    let mut out = ModeShape3d {
        title: title.to_string(),
        frequency_hz,
        damping_ratio,
        positions_m: Vec::new(),
        real: Vec::new(),
        imaginary: Vec::new(),
        components: Vec::new(),
        component_names: names.to_vec(),
        triangles: Vec::new(),
        lines: Vec::new(),
        extent_m: 0.0,
    };
    let mut take = |node: usize, out: &mut ModeShape3d| -> u32 {
        *index.entry(node).or_insert_with(|| {
            for k in 0..3 {
                out.positions_m
                    .push((positions[node][k] - centre[k]) as f32);
                let z = displacement[node][k] * rotate;
                out.real.push(z.re as f32);
                out.imaginary.push(z.im as f32);
            }
            out.components.push(groups[node].min(255) as u8);
            (out.components.len() - 1) as u32
        })
    };
    let mut face_count: HashMap<[usize; 4], (usize, [usize; 4])> = HashMap::new();
    for hex in &model.hexahedra {
        if !hex.nodes.iter().all(|&n| near(n)) {
            continue;
        }
        for face in HEX_FACES {
            let nodes = face.map(|k| hex.nodes[k]);
            let mut key = nodes;
            key.sort_unstable();
            face_count.entry(key).or_insert((0, nodes)).0 += 1;
        }
    }
    let mut faces: Vec<[usize; 4]> = face_count
        .into_values()
        .filter(|(count, _)| *count == 1)
        .map(|(_, nodes)| nodes)
        .collect();
    faces.sort_unstable();
    for f in faces {
        let v = f.map(|n| take(n, &mut out));
        out.triangles.extend([v[0], v[1], v[2], v[0], v[2], v[3]]);
    }
    for beam in &model.beams {
        if beam.nodes.iter().all(|&n| near(n)) {
            let a = take(beam.nodes[0], &mut out);
            let b = take(beam.nodes[1], &mut out);
            out.lines.extend([a, b]);
        }
    }
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in out.positions_m.chunks(3) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    out.extent_m = (0..3).map(|k| f64::from(hi[k] - lo[k])).fold(0.0, f64::max);
    Some(out)
}
