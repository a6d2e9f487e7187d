//! The quadrilateral mesh of a wheel's half cross-section in the (a, r) plane, whichever mesher
//! made it: the mapped mesh of a drawn section ([`super::section_mesh`]) or the unstructured
//! mesh of an outline ([`super::outline`]); the revolution into hexahedra
//! ([`super::mesh::WheelMesh`]) reads it.

/// A quadrilateral mesh of the section: mapped ([`SectionMesh::new`]) or of an outline
/// ([`super::outline::WheelOutline::mesh`]).
#[derive(Debug, Clone)]
pub struct SectionMesh {
    /// Node coordinates (a, r) (m).
    pub nodes: Vec<[f64; 2]>,
    /// Quads, counterclockwise in (a, r).
    pub quads: Vec<[usize; 4]>,
    /// Nodes of the tread contour (rim top row), in increasing a.
    pub tread_nodes: Vec<usize>,
    /// Quads of the rim top row; `tread_quads[i]` spans `tread_nodes[i]..tread_nodes[i + 1]`.
    pub tread_quads: Vec<usize>,
    /// Nodes of the bore (r = R_bore), in increasing a.
    pub bore_nodes: Vec<usize>,
}

/// The four corner Jacobians of a quad (p0..p3 counterclockwise): `(p_{k+1} − p_k) ×
/// (p_{k−1} − p_k)` at corner k.
pub fn quad_corner_jacobians(p: [[f64; 2]; 4]) -> [f64; 4] {
    std::array::from_fn(|k| {
        let (c, n, prev) = (p[k], p[(k + 1) % 4], p[(k + 3) % 4]);
        (n[0] - c[0]) * (prev[1] - c[1]) - (n[1] - c[1]) * (prev[0] - c[0])
    })
}

impl SectionMesh {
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
