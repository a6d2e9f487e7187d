//! Assembly of element contributions into faer sparse matrices.
//!
//! The equations of motion of the linearised model are
//!
//! ```text
//! M q̈ + C q̇ + (K + K_f) q = 0,
//! ```
//!
//! with M, C, K symmetric and K_f the unsymmetric friction stiffness (Hoffmann et al. 2002;
//! Abaqus Theory Guide §2.5 "complex eigenvalue extraction"). Contributions are gathered as
//! triplets in equation numbers, fixed DOFs dropped (homogeneous constraints), duplicates summed
//! by faer. K and M are built on one common sparsity pattern (their union) so that K − σM for
//! every shift σ reuses one symbolic factorisation.

use faer::sparse::{SparseColMat, Triplet};

use super::dofs::DofMap;
use super::point::DofCombination;
use crate::Error;

/// Which matrix a contribution goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// Mass M.
    Mass,
    /// Viscous damping C.
    Damping,
    /// Symmetric stiffness K.
    Stiffness,
    /// Unsymmetric friction stiffness K_f.
    FrictionStiffness,
}

/// Assembled system matrices over the free DOFs.
#[derive(Debug, Clone)]
pub struct SystemMatrices {
    /// Mass matrix M (same pattern as `stiffness`).
    pub mass: SparseColMat<usize, f64>,
    /// Damping matrix C.
    pub damping: SparseColMat<usize, f64>,
    /// Symmetric stiffness K (same pattern as `mass`).
    pub stiffness: SparseColMat<usize, f64>,
    /// Unsymmetric friction stiffness K_f.
    pub friction_stiffness: SparseColMat<usize, f64>,
    /// The DOF numbering the rows refer to.
    pub dofs: DofMap,
}

impl SystemMatrices {
    /// Number of equations (free DOFs).
    pub fn size(&self) -> usize {
        self.dofs.equation_count()
    }
}

/// Collects contributions in equation numbers.
#[derive(Debug)]
pub struct Assembler {
    dofs: DofMap,
    triplets: [Vec<Triplet<usize, usize, f64>>; 4],
}

impl Assembler {
    /// An empty assembler over `dofs`.
    pub fn new(dofs: DofMap) -> Assembler {
        Assembler {
            dofs,
            triplets: Default::default(),
        }
    }

    fn slot(target: Target) -> usize {
        target as usize
    }

    /// Adds the dense element matrix with entries `entry(i, j)` acting on all-DOF indices
    /// `element_dofs` (i, j index into `element_dofs`).
    pub fn add_element(
        &mut self,
        target: Target,
        element_dofs: &[usize],
        entry: impl Fn(usize, usize) -> f64,
    ) {
        let equations: Vec<Option<usize>> = element_dofs
            .iter()
            .map(|&d| self.dofs.equation(d))
            .collect();
        let out = &mut self.triplets[Self::slot(target)];
        for (i, row) in equations.iter().enumerate() {
            let Some(row) = *row else { continue };
            for (j, col) in equations.iter().enumerate() {
                let Some(col) = *col else { continue };
                let value = entry(i, j);
                if value != 0.0 {
                    out.push(Triplet::new(row, col, value));
                }
            }
        }
    }

    /// Adds `coefficient · h gᵀ` for two linear functionals h (rows) and g (columns).
    pub fn add_rank_one(
        &mut self,
        target: Target,
        coefficient: f64,
        h: &DofCombination,
        g: &DofCombination,
    ) {
        let out = &mut self.triplets[Self::slot(target)];
        for &(row_dof, wh) in h {
            let Some(row) = self.dofs.equation(row_dof) else {
                continue;
            };
            for &(col_dof, wg) in g {
                let Some(col) = self.dofs.equation(col_dof) else {
                    continue;
                };
                let value = coefficient * wh * wg;
                if value != 0.0 {
                    out.push(Triplet::new(row, col, value));
                }
            }
        }
    }

    /// Builds the sparse matrices, summing duplicates; an [`Error::Model`] when the triplets do
    /// not form them.
    pub fn finish(self) -> crate::Result<SystemMatrices> {
        let n = self.dofs.equation_count();
        let [mass, damping, stiffness, friction] = self.triplets;
        let zeros = |t: &[Triplet<usize, usize, f64>]| {
            t.iter()
                .map(|t| Triplet::new(t.row, t.col, 0.0))
                .collect::<Vec<_>>()
        };
        let build = |triplets: &[Triplet<usize, usize, f64>]| {
            SparseColMat::<usize, f64>::try_new_from_triplets(n, n, triplets)
                .map_err(|e| Error::Model(format!("sparse assembly failed: {e:?}")))
        };
        let mass_pattern = zeros(&mass);
        let mut mass_on_union = mass;
        mass_on_union.extend(zeros(&stiffness));
        let mut stiffness_on_union = stiffness;
        stiffness_on_union.extend(mass_pattern);
        let mass = build(&mass_on_union)?;
        let stiffness = build(&stiffness_on_union)?;
        if mass.symbolic().col_ptr() != stiffness.symbolic().col_ptr()
            || mass.symbolic().row_idx() != stiffness.symbolic().row_idx()
        {
            return Err(Error::Model(
                "internal: M and K were not assembled on one sparsity pattern".into(),
            ));
        }
        Ok(SystemMatrices {
            mass,
            damping: build(&damping)?,
            stiffness,
            friction_stiffness: build(&friction)?,
            dofs: self.dofs,
        })
    }
}
