//! Degree-of-freedom numbering.
//!
//! Every node carries either three translations (solid nodes) or three translations and three
//! rotations (structural nodes: beams, rigid bodies). A node's DOFs are numbered consecutively in
//! the order [ux, uy, uz, θx, θy, θz]; this "all-DOF" index is what elements and attachment
//! points refer to. Fixed (zero) DOFs are then removed, and the remaining free DOFs get equation
//! numbers, the rows of the assembled matrices.

/// How many DOFs a node carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum NodeKind {
    /// Three translations (hexahedra, point masses).
    Solid,
    /// Three translations and three rotations (beams, rigid bodies).
    Structural,
}

impl NodeKind {
    /// Number of DOFs of this kind of node.
    pub fn dof_count(self) -> usize {
        match self {
            NodeKind::Solid => 3,
            NodeKind::Structural => 6,
        }
    }
}

/// Map from (node, component) to the all-DOF index and from there to equation numbers.
#[derive(Debug, Clone)]
pub struct DofMap {
    first_dof: Vec<usize>,
    kinds: Vec<NodeKind>,
    equation: Vec<Option<usize>>,
    dof_of_equation: Vec<usize>,
}

impl DofMap {
    /// Numbers the DOFs of `kinds` (one entry per node); `fixed` lists the all-DOF indices held
    /// at zero.
    pub fn new(kinds: &[NodeKind], fixed: &[usize]) -> DofMap {
        let mut first_dof = Vec::with_capacity(kinds.len());
        let mut total = 0;
        for kind in kinds {
            first_dof.push(total);
            total += kind.dof_count();
        }
        let mut is_fixed = vec![false; total];
        for &dof in fixed {
            if dof < total {
                is_fixed[dof] = true;
            }
        }
        let mut equation = vec![None; total];
        let mut dof_of_equation = Vec::with_capacity(total);
        for (dof, fixed) in is_fixed.iter().enumerate() {
            if !fixed {
                equation[dof] = Some(dof_of_equation.len());
                dof_of_equation.push(dof);
            }
        }
        DofMap {
            first_dof,
            kinds: kinds.to_vec(),
            equation,
            dof_of_equation,
        }
    }

    /// Appends a node of `kind` with all its DOFs free; returns the node index.
    pub fn push_node(&mut self, kind: NodeKind) -> usize {
        let first = self.equation.len();
        self.first_dof.push(first);
        self.kinds.push(kind);
        for dof in first..first + kind.dof_count() {
            self.equation.push(Some(self.dof_of_equation.len()));
            self.dof_of_equation.push(dof);
        }
        self.kinds.len() - 1
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.kinds.len()
    }

    /// Total number of DOFs, fixed ones included.
    pub fn dof_count(&self) -> usize {
        self.equation.len()
    }

    /// Number of free DOFs (equations).
    pub fn equation_count(&self) -> usize {
        self.dof_of_equation.len()
    }

    /// The kind of `node`.
    pub fn kind(&self, node: usize) -> NodeKind {
        self.kinds[node]
    }

    /// All-DOF index of `component` (0..6) of `node`, or `None` if the node lacks it.
    pub fn dof(&self, node: usize, component: usize) -> Option<usize> {
        (component < self.kinds[node].dof_count()).then(|| self.first_dof[node] + component)
    }

    /// Equation number of an all-DOF index, `None` when it is fixed.
    pub fn equation(&self, dof: usize) -> Option<usize> {
        self.equation[dof]
    }

    /// The node and component of an all-DOF index.
    pub fn node_and_component(&self, dof: usize) -> (usize, usize) {
        let node = self.first_dof.partition_point(|&first| first <= dof) - 1;
        (node, dof - self.first_dof[node])
    }

    /// The same numbering with only the equations flagged in `keep` left free (every other
    /// DOF fixed); equations keep their relative order, so local equation i is the i-th kept
    /// global one. Used to cut a component out of an assembled system.
    pub fn restricted(&self, keep: &[bool]) -> DofMap {
        assert_eq!(keep.len(), self.equation_count(), "one flag per equation");
        let fixed: Vec<usize> = (0..self.dof_count())
            .filter(|&dof| self.equation[dof].is_none_or(|eq| !keep[eq]))
            .collect();
        DofMap::new(&self.kinds, &fixed)
    }

    /// The all-DOF index of each equation.
    pub fn dof_of_equation(&self) -> &[usize] {
        &self.dof_of_equation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbering_skips_fixed_dofs() {
        let map = DofMap::new(&[NodeKind::Solid, NodeKind::Structural], &[1, 5]);
        assert_eq!(map.dof_count(), 9);
        assert_eq!(map.equation_count(), 7);
        assert_eq!(map.dof(1, 5), Some(8));
        assert_eq!(map.dof(0, 3), None);
        assert_eq!(map.equation(1), None);
        assert_eq!(map.equation(2), Some(1));
        assert_eq!(map.node_and_component(8), (1, 5));
        assert_eq!(map.node_and_component(2), (0, 2));
        let mut grown = DofMap::new(&[NodeKind::Solid], &[]);
        assert_eq!(grown.push_node(NodeKind::Structural), 1);
        assert_eq!(grown.dof(1, 5), Some(8));
        assert_eq!(grown.equation(8), Some(8));
    }
}
