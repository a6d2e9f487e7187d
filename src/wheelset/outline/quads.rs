//! Triangulation of the outline polygon, its split into quadrilaterals and their smoothing,
//! and the thinning of the tread polyline (see the parent module's docs for the method).

use std::collections::HashMap;

use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};

use super::{dist, orient, segment_distance};
use crate::fe::ModelError;
use crate::wheelset::SectionMesh;

/// Nodes (a, r) and counterclockwise triangles.
pub(super) type Triangulation2 = (Vec<[f64; 2]>, Vec<[usize; 3]>);

/// Minimum angle of the refined triangulation (degrees).
const MIN_ANGLE_DEG: f64 = 25.0;

/// Constrained Delaunay triangulation of a simple counterclockwise polygon, edges divided
/// into pieces ≤ `side`, refined to a minimum angle of [`MIN_ANGLE_DEG`] and an area ≤
/// √3/4 · side². Returns the nodes and the counterclockwise triangles inside the polygon.
pub(super) fn triangulate(poly: &[[f64; 2]], side: f64) -> Result<Triangulation2, ModelError> {
    let n = poly.len();
    let mut boundary: Vec<Point2<f64>> = Vec::new();
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let k = ((dist(p, q) / side - 1e-9).ceil() as usize).max(1);
        boundary.extend((0..k).map(|j| {
            let t = j as f64 / k as f64;
            Point2::new(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
        }));
    }
    let m = boundary.len();
    let edges: Vec<[usize; 2]> = (0..m).map(|i| [i, (i + 1) % m]).collect();
    let mut conflicts = 0;
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::try_bulk_load_cdt(boundary, edges, |_| conflicts += 1)
            .map_err(|e| ModelError(format!("triangulation failed: {e:?}")))?;
    if conflicts > 0 || cdt.num_vertices() != m {
        return Err(ModelError(format!("{conflicts} boundary edges conflict")));
    }
    let params = RefinementParameters::<f64>::new()
        .exclude_outer_faces(true)
        .with_angle_limit(AngleLimit::from_deg(MIN_ANGLE_DEG))
        .with_max_allowed_area(0.25 * 3f64.sqrt() * side * side)
        .with_max_additional_vertices(100 * m + 100_000);
    let result = cdt.refine(params);
    if !result.refinement_complete {
        return Err(ModelError("the quality refinement did not finish".into()));
    }
    let excluded: std::collections::HashSet<_> = result.excluded_faces.into_iter().collect();
    let nodes: Vec<[f64; 2]> = cdt
        .vertices()
        .map(|v| [v.position().x, v.position().y])
        .collect();
    let mut triangles = Vec::new();
    for face in cdt.inner_faces() {
        if excluded.contains(&face.fix()) {
            continue;
        }
        let mut t = face.vertices().map(|v| v.fix().index());
        if orient(nodes[t[0]], nodes[t[1]], nodes[t[2]]) < 0.0 {
            t.swap(1, 2);
        }
        triangles.push(t);
    }
    Ok((nodes, triangles))
}

pub(super) fn edge_key(i: usize, j: usize) -> (usize, usize) {
    (i.min(j), i.max(j))
}

/// Splits each triangle ABC into the quads [A, M_AB, G, M_CA], [B, M_BC, G, M_AB],
/// [C, M_CA, G, M_BC] (counterclockwise like ABC), sharing the edge midpoints; nodes used by
/// no triangle are dropped. Tread and bore lists are left empty.
pub(super) fn split_into_quads(nodes: &[[f64; 2]], triangles: &[[usize; 3]]) -> SectionMesh {
    let mut mesh = SectionMesh {
        nodes: Vec::new(),
        quads: Vec::with_capacity(3 * triangles.len()),
        tread_nodes: Vec::new(),
        tread_quads: Vec::new(),
        bore_nodes: Vec::new(),
    };
    let mut vertex: HashMap<usize, usize> = HashMap::new();
    let mut midpoint: HashMap<(usize, usize), usize> = HashMap::new();
    for t in triangles {
        let v = t.map(|i| {
            *vertex.entry(i).or_insert_with(|| {
                mesh.nodes.push(nodes[i]);
                mesh.nodes.len() - 1
            })
        });
        let mut mid = |i: usize, j: usize, out: &mut Vec<[f64; 2]>| {
            *midpoint.entry(edge_key(t[i], t[j])).or_insert_with(|| {
                let (p, q) = (nodes[t[i]], nodes[t[j]]);
                out.push([0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]);
                out.len() - 1
            })
        };
        let m = [
            mid(0, 1, &mut mesh.nodes),
            mid(1, 2, &mut mesh.nodes),
            mid(2, 0, &mut mesh.nodes),
        ];
        let c = t.map(|i| nodes[i]);
        mesh.nodes.push([
            (c[0][0] + c[1][0] + c[2][0]) / 3.0,
            (c[0][1] + c[1][1] + c[2][1]) / 3.0,
        ]);
        let g = mesh.nodes.len() - 1;
        mesh.quads.push([v[0], m[0], g, m[2]]);
        mesh.quads.push([v[1], m[1], g, m[0]]);
        mesh.quads.push([v[2], m[2], g, m[1]]);
    }
    mesh
}

/// Edges used by exactly one quad, each with that quad.
pub(super) fn boundary_edges(quads: &[[usize; 4]]) -> HashMap<(usize, usize), usize> {
    let mut count: HashMap<(usize, usize), (usize, usize)> = HashMap::new();
    for (q, quad) in quads.iter().enumerate() {
        for k in 0..4 {
            count
                .entry(edge_key(quad[k], quad[(k + 1) % 4]))
                .or_insert((0, q))
                .0 += 1;
        }
    }
    count
        .into_iter()
        .filter(|(_, (c, _))| *c == 1)
        .map(|(e, (_, q))| (e, q))
        .collect()
}

/// Constrained Laplacian smoothing: `sweeps` times, each interior node (on no boundary edge)
/// moves to the mean of the nodes it shares an edge with, unless that would make a corner of
/// one of its quads flat or reflex (`(b − a) × (c − b) ≤ 0`), where it stays.
pub(super) fn smooth(
    mesh: &mut SectionMesh,
    boundary: &HashMap<(usize, usize), usize>,
    sweeps: usize,
) {
    let n = mesh.nodes.len();
    let mut fixed = vec![false; n];
    for e in boundary.keys() {
        fixed[e.0] = true;
        fixed[e.1] = true;
    }
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut quads_of: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (q, quad) in mesh.quads.iter().enumerate() {
        for k in 0..4 {
            let (i, j) = (quad[k], quad[(k + 1) % 4]);
            neighbours[i].push(j);
            neighbours[j].push(i);
            quads_of[i].push(q);
        }
    }
    let convex = |nodes: &[[f64; 2]], quad: &[usize; 4]| {
        (0..4).all(|k| {
            let [a, b, c] = [quad[k], quad[(k + 1) % 4], quad[(k + 2) % 4]].map(|i| nodes[i]);
            orient(a, b, c) > 0.0
        })
    };
    for _ in 0..sweeps {
        for i in (0..n).filter(|&i| !fixed[i]) {
            let (mut sum, count) = ([0.0, 0.0], neighbours[i].len() as f64);
            for &j in &neighbours[i] {
                sum[0] += mesh.nodes[j][0];
                sum[1] += mesh.nodes[j][1];
            }
            let old = mesh.nodes[i];
            mesh.nodes[i] = [sum[0] / count, sum[1] / count];
            if !quads_of[i]
                .iter()
                .all(|&q| convex(&mesh.nodes, &mesh.quads[q]))
            {
                mesh.nodes[i] = old;
            }
        }
    }
}

/// Douglas–Peucker thinning of a polyline: keeps its ends and the fewest vertices for which
/// every dropped vertex lies within `tol` of the kept chords.
pub(super) fn simplify(line: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    let mut keep = vec![false; line.len()];
    let (first, last) = (0, line.len() - 1);
    keep[first] = true;
    keep[last] = true;
    let mut stack = vec![(first, last)];
    while let Some((i, j)) = stack.pop() {
        let worst = (i + 1..j)
            .map(|k| (k, segment_distance(line[k], line[i], line[j])))
            .fold((0, 0.0), |m, d| if d.1 > m.1 { d } else { m });
        if worst.1 > tol {
            keep[worst.0] = true;
            stack.extend([(i, worst.0), (worst.0, j)]);
        }
    }
    line.iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(p, _)| *p)
        .collect()
}
