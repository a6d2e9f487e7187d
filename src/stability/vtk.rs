//! Mode shapes for ParaView: legacy-format VTK unstructured grids (hexahedra and beam lines)
//! with the complex mode's real and imaginary displacement parts and its magnitude as point
//! data (VTK file formats, Kitware, "Simple Legacy Formats").

use std::fmt::Write as _;

use faer::c64;

use crate::fe::{Model, SystemMatrices};

/// The translations [u_x, u_y, u_z] of every node of `model` in `shape` (complex, over the
/// equations of `system`); rotations are dropped, constrained components are zero.
pub fn nodal_displacements(model: &Model, system: &SystemMatrices, shape: &[c64]) -> Vec<[c64; 3]> {
    let mut displacement = vec![[c64::new(0.0, 0.0); 3]; model.node_count()];
    for (equation, &dof) in system.dofs.dof_of_equation().iter().enumerate() {
        let (node, component) = system.dofs.node_and_component(dof);
        if component < 3 {
            displacement[node][component] = shape[equation];
        }
    }
    displacement
}

/// The VTK text of `shape` (complex, over the equations of `system`) on `model`'s mesh.
pub fn mode_shape_vtk(
    model: &Model,
    system: &SystemMatrices,
    shape: &[c64],
    title: &str,
) -> String {
    let nodes = model.node_count();
    let displacement = nodal_displacements(model, system, shape);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# vtk DataFile Version 3.0\n{}\nASCII\nDATASET UNSTRUCTURED_GRID",
        title.replace('\n', " ")
    );
    let _ = writeln!(out, "POINTS {nodes} double");
    for p in model.positions() {
        let _ = writeln!(out, "{:.6e} {:.6e} {:.6e}", p[0], p[1], p[2]);
    }
    let (hexes, beams) = (model.hexahedra.len(), model.beams.len());
    let _ = writeln!(out, "CELLS {} {}", hexes + beams, hexes * 9 + beams * 3);
    for h in &model.hexahedra {
        let n = h.nodes;
        let _ = writeln!(
            out,
            "8 {} {} {} {} {} {} {} {}",
            n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7]
        );
    }
    for b in &model.beams {
        let _ = writeln!(out, "2 {} {}", b.nodes[0], b.nodes[1]);
    }
    let _ = writeln!(out, "CELL_TYPES {}", hexes + beams);
    for _ in 0..hexes {
        out.push_str("12\n");
    }
    for _ in 0..beams {
        out.push_str("3\n");
    }
    let _ = writeln!(out, "POINT_DATA {nodes}");
    for (name, part) in [("displacement_real", 0), ("displacement_imaginary", 1)] {
        let _ = writeln!(out, "VECTORS {name} double");
        for d in &displacement {
            let v = d.map(|z| if part == 0 { z.re } else { z.im });
            let _ = writeln!(out, "{:.6e} {:.6e} {:.6e}", v[0], v[1], v[2]);
        }
    }
    let _ = writeln!(
        out,
        "SCALARS displacement_magnitude double 1\nLOOKUP_TABLE default"
    );
    for d in &displacement {
        let _ = writeln!(
            out,
            "{:.6e}",
            d.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
        );
    }
    let group_of: Vec<usize> = model.node_groups().to_vec();
    let _ = writeln!(out, "SCALARS component int 1\nLOOKUP_TABLE default");
    for g in group_of {
        let _ = writeln!(out, "{g}");
    }
    out
}
