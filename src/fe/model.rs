//! The finite-element model: nodes, elements, discrete elements and constraints, assembled into
//! [`SystemMatrices`].
//!
//! Nodes carry a component group (for example "wheelset", "high rail") so that results can be
//! split into energy shares per component.

use nalgebra::SMatrix;

use super::assembly::{Assembler, SystemMatrices, Target};
use super::beam::{timoshenko_beam_matrices, BeamSection};
use super::discrete::{FrictionCoupling, PointMass, RotaryInertia, SpringDashpot};
use super::dofs::{DofMap, NodeKind};
use super::hex8::{
    hex8_consistent_mass, hex8_lumped_mass, hex8_natural_coordinates, hex8_shape_functions,
    hex8_stiffness, ElementError, HexFormulation,
};
use super::material::Material;
use super::point::{AttachmentPoint, PointError};

/// Consistent or lumped element mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MassKind {
    /// Consistent mass (same shape functions as the stiffness).
    Consistent,
    /// Lumped (diagonal) mass.
    Lumped,
}

/// An 8-node hexahedron (Abaqus C3D8 node order).
#[derive(Debug, Clone, Copy)]
pub struct Hexahedron {
    /// Node indices.
    pub nodes: [usize; 8],
    /// Material.
    pub material: Material,
    /// Plain trilinear or with incompatible modes.
    pub formulation: HexFormulation,
    /// Mass matrix kind.
    pub mass: MassKind,
}

/// A 3D Timoshenko beam between two structural nodes.
#[derive(Debug, Clone, Copy)]
pub struct Beam {
    /// Node indices (structural nodes).
    pub nodes: [usize; 2],
    /// Any vector not parallel to the axis, fixing the section orientation.
    pub up: [f64; 3],
    /// Cross-section properties.
    pub section: BeamSection,
    /// Material.
    pub material: Material,
}

/// An error building or assembling a model; names the offending item.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

impl From<ModelError> for crate::Error {
    fn from(e: ModelError) -> Self {
        crate::Error::Model(e.0)
    }
}

impl From<PointError> for ModelError {
    fn from(e: PointError) -> Self {
        ModelError(e.0)
    }
}

/// A linear finite-element model.
#[derive(Debug, Clone, Default)]
pub struct Model {
    positions: Vec<[f64; 3]>,
    groups: Vec<usize>,
    group_names: Vec<String>,
    layout: Option<DofMap>,
    /// Hexahedra.
    pub hexahedra: Vec<Hexahedron>,
    /// Timoshenko beams.
    pub beams: Vec<Beam>,
    /// Springs and dashpots.
    pub springs: Vec<SpringDashpot>,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Rotary inertias.
    pub rotary_inertias: Vec<RotaryInertia>,
    /// Friction couplings (unsymmetric stiffness).
    pub friction_couplings: Vec<FrictionCoupling>,
    fixed: Vec<usize>,
}

impl Model {
    /// An empty model.
    pub fn new() -> Model {
        Model::default()
    }

    /// The index of component group `name`, created if new.
    pub fn group(&mut self, name: &str) -> usize {
        match self.group_names.iter().position(|g| g == name) {
            Some(i) => i,
            None => {
                self.group_names.push(name.to_string());
                self.group_names.len() - 1
            }
        }
    }

    /// Names of the component groups, indexed by group.
    pub fn group_names(&self) -> &[String] {
        &self.group_names
    }

    /// Group of each node.
    pub fn node_groups(&self) -> &[usize] {
        &self.groups
    }

    /// Adds a node at `position_m` of `kind` in `group`; returns its index.
    pub fn add_node(&mut self, position_m: [f64; 3], kind: NodeKind, group: usize) -> usize {
        self.positions.push(position_m);
        self.groups.push(group);
        self.layout
            .get_or_insert_with(|| DofMap::new(&[], &[]))
            .push_node(kind)
    }

    /// Node coordinates (m).
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// The numbering of all DOFs (fixed ones included).
    pub fn layout(&self) -> DofMap {
        self.layout.clone().unwrap_or_else(|| DofMap::new(&[], &[]))
    }

    /// The numbering of all DOFs, borrowed; empty (so that any node is unknown) before the
    /// first node.
    pub fn layout_ref(&self) -> std::borrow::Cow<'_, DofMap> {
        match &self.layout {
            Some(layout) => std::borrow::Cow::Borrowed(layout),
            None => std::borrow::Cow::Owned(DofMap::new(&[], &[])),
        }
    }

    /// Holds `component` (0..6) of `node` at zero.
    pub fn fix(&mut self, node: usize, component: usize) -> Result<(), ModelError> {
        let dof = self
            .layout_ref()
            .dof(node, component)
            .ok_or_else(|| ModelError(format!("node {node} has no DOF component {component}")))?;
        self.fixed.push(dof);
        Ok(())
    }

    /// The attachment point at `node`.
    pub fn point_at_node(&self, node: usize) -> Result<AttachmentPoint, ModelError> {
        Ok(AttachmentPoint::at_node(&self.layout_ref(), node)?)
    }

    /// A point rigidly offset by `offset_m` from structural `node`.
    pub fn point_rigid_offset(
        &self,
        node: usize,
        offset_m: [f64; 3],
    ) -> Result<AttachmentPoint, ModelError> {
        Ok(AttachmentPoint::rigid_offset(
            &self.layout_ref(),
            node,
            offset_m,
        )?)
    }

    /// A point at `position_m` tied to the nodes of hexahedron `element` by its shape functions.
    /// Errors when the point lies outside the element (tolerance 1e-6 in natural coordinates).
    pub fn point_in_hexahedron(
        &self,
        element: usize,
        position_m: [f64; 3],
    ) -> Result<AttachmentPoint, ModelError> {
        let hex = *self
            .hexahedra
            .get(element)
            .ok_or_else(|| ModelError(format!("hexahedron {element} does not exist")))?;
        let coords = hex.nodes.map(|n| self.positions[n]);
        let xi = hex8_natural_coordinates(&coords, position_m)
            .filter(|xi| xi.iter().all(|c| c.abs() <= 1.0 + 1e-6))
            .ok_or_else(|| {
                ModelError(format!(
                    "point {position_m:?} is not inside hexahedron {element}"
                ))
            })?;
        let weights = hex8_shape_functions(xi);
        Ok(AttachmentPoint::tied(
            &self.layout_ref(),
            &hex.nodes,
            &weights,
        )?)
    }

    /// The point of the hexahedra `candidates` nearest to `position_m`, tied by shape
    /// functions: inside an element it is the point itself; outside all of them it is moved to
    /// the nearest point of the closest element (natural coordinates clamped to [−1, 1]).
    /// Returns the point, its actual position and the distance moved; errors when it would move
    /// more than 10 mm.
    pub fn point_near_hexahedra(
        &self,
        candidates: &[usize],
        position_m: [f64; 3],
    ) -> Result<(AttachmentPoint, [f64; 3], f64), ModelError> {
        let mut best: Option<(f64, usize, [f64; 3], [f64; 8])> = None;
        for &element in candidates {
            let hex = *self
                .hexahedra
                .get(element)
                .ok_or_else(|| ModelError(format!("hexahedron {element} does not exist")))?;
            let coords = hex.nodes.map(|n| self.positions[n]);
            let Some(xi) = hex8_natural_coordinates(&coords, position_m) else {
                continue;
            };
            let weights = hex8_shape_functions(xi.map(|c| c.clamp(-1.0, 1.0)));
            let actual: [f64; 3] =
                std::array::from_fn(|a| (0..8).map(|i| weights[i] * coords[i][a]).sum());
            let distance = (0..3)
                .map(|a| (actual[a] - position_m[a]).powi(2))
                .sum::<f64>()
                .sqrt();
            if best.is_none_or(|(d, ..)| distance < d) {
                best = Some((distance, element, actual, weights));
            }
        }
        let (distance, element, actual, weights) =
            best.ok_or_else(|| ModelError(format!("no hexahedron near {position_m:?}")))?;
        if distance > 0.01 {
            return Err(ModelError(format!(
                "point {position_m:?} lies {distance:.4} m from the nearest hexahedron"
            )));
        }
        let nodes = self.hexahedra[element].nodes;
        Ok((
            AttachmentPoint::tied(&self.layout_ref(), &nodes, &weights)?,
            actual,
            distance,
        ))
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.positions.len()
    }

    /// Assembles M, C, K and K_f over the free DOFs.
    pub fn assemble(&self) -> Result<SystemMatrices, ModelError> {
        let layout = self.layout();
        let kinds: Vec<NodeKind> = (0..layout.node_count()).map(|n| layout.kind(n)).collect();
        let dofs = DofMap::new(&kinds, &self.fixed);
        if dofs.equation_count() == 0 {
            return Err(ModelError("the model has no free DOFs".into()));
        }
        let mut asm = Assembler::new(dofs.clone());
        for (i, hex) in self.hexahedra.iter().enumerate() {
            self.assemble_hexahedron(&mut asm, &dofs, hex)
                .map_err(|e| ModelError(format!("hexahedron {i}: {e}")))?;
        }
        for (i, beam) in self.beams.iter().enumerate() {
            self.assemble_beam(&mut asm, &dofs, beam)
                .map_err(|e| ModelError(format!("beam {i}: {e}")))?;
        }
        for (i, spring) in self.springs.iter().enumerate() {
            let (k, c) = (spring.stiffness_n_per_m, spring.damping_n_s_per_m);
            if !(k.is_finite() && c.is_finite() && k >= 0.0 && c >= 0.0) {
                return Err(ModelError(format!(
                    "spring {i}: stiffness {k} N/m and damping {c} N·s/m must be finite and ≥ 0"
                )));
            }
            let g = spring
                .functional()
                .map_err(|e| ModelError(format!("spring {i}: {e}")))?;
            asm.add_rank_one(Target::Stiffness, k, &g, &g);
            asm.add_rank_one(Target::Damping, c, &g, &g);
        }
        for (i, mass) in self.point_masses.iter().enumerate() {
            if !(mass.mass_kg.is_finite() && mass.mass_kg >= 0.0) {
                return Err(ModelError(format!(
                    "point mass {i}: {} kg must be finite and ≥ 0",
                    mass.mass_kg
                )));
            }
            for component in &mass.point.components {
                asm.add_rank_one(Target::Mass, mass.mass_kg, component, component);
            }
        }
        for (i, inertia) in self.rotary_inertias.iter().enumerate() {
            for (axis, &j) in inertia.inertia_kg_m2.iter().enumerate() {
                let dof = dofs
                    .dof(inertia.node, 3 + axis)
                    .filter(|_| j.is_finite() && j >= 0.0)
                    .ok_or_else(|| {
                        ModelError(format!(
                            "rotary inertia {i}: needs a structural node and finite inertias ≥ 0"
                        ))
                    })?;
                asm.add_rank_one(Target::Mass, j, &vec![(dof, 1.0)], &vec![(dof, 1.0)]);
            }
        }
        for (i, coupling) in self.friction_couplings.iter().enumerate() {
            if !coupling.coefficient_n_per_m.is_finite() {
                return Err(ModelError(format!(
                    "friction coupling {i}: coefficient is not finite"
                )));
            }
            let (h, g) = coupling
                .functionals()
                .map_err(|e| ModelError(format!("friction coupling {i}: {e}")))?;
            asm.add_rank_one(
                Target::FrictionStiffness,
                coupling.coefficient_n_per_m,
                &h,
                &g,
            );
        }
        asm.finish().map_err(|e| ModelError(e.to_string()))
    }

    fn element_dofs(
        dofs: &DofMap,
        nodes: &[usize],
        per_node: usize,
    ) -> Result<Vec<usize>, ElementError> {
        let mut out = Vec::with_capacity(nodes.len() * per_node);
        for &node in nodes {
            if node >= dofs.node_count() {
                return Err(ElementError(format!("node {node} does not exist")));
            }
            for c in 0..per_node {
                out.push(
                    dofs.dof(node, c).ok_or_else(|| {
                        ElementError(format!("node {node} lacks DOF component {c}"))
                    })?,
                );
            }
        }
        Ok(out)
    }

    fn assemble_hexahedron(
        &self,
        asm: &mut Assembler,
        dofs: &DofMap,
        hex: &Hexahedron,
    ) -> Result<(), ElementError> {
        let element_dofs = Self::element_dofs(dofs, &hex.nodes, 3)?;
        let coords = hex.nodes.map(|n| self.positions[n]);
        hex.material
            .validate()
            .map_err(|e| ElementError(e.to_string()))?;
        let k = hex8_stiffness(&coords, &hex.material, hex.formulation)?;
        let m = match hex.mass {
            MassKind::Consistent => hex8_consistent_mass(&coords, &hex.material),
            MassKind::Lumped => hex8_lumped_mass(&coords, &hex.material),
        }?;
        add_dense(asm, Target::Stiffness, &element_dofs, &k);
        add_dense(asm, Target::Mass, &element_dofs, &m);
        Ok(())
    }

    fn assemble_beam(
        &self,
        asm: &mut Assembler,
        dofs: &DofMap,
        beam: &Beam,
    ) -> Result<(), ElementError> {
        let element_dofs = Self::element_dofs(dofs, &beam.nodes, 6)?;
        beam.material
            .validate()
            .map_err(|e| ElementError(e.to_string()))?;
        let [a, b] = beam.nodes.map(|n| self.positions[n]);
        let (k, m) = timoshenko_beam_matrices(a, b, beam.up, &beam.section, &beam.material)?;
        add_dense(asm, Target::Stiffness, &element_dofs, &k);
        add_dense(asm, Target::Mass, &element_dofs, &m);
        Ok(())
    }
}

fn add_dense<const N: usize>(
    asm: &mut Assembler,
    target: Target,
    element_dofs: &[usize],
    matrix: &SMatrix<f64, N, N>,
) {
    asm.add_element(target, element_dofs, |i, j| matrix[(i, j)]);
}
