//! Real modes of the wheelset–track model with the track reduced by Craig–Bampton
//! substructuring ([`crate::eigen::craig_bampton`]), for tracks whose modes do not fit in
//! memory as full-length vectors (the paper's 60 m of solid rails: 1e6 equations, 2 232 modes).
//!
//! The track is cut through both rails at mid-span every `bays` sleeper bays
//! ([`super::track_substructures`]). Kept whole (physical equations of the reduced model) are
//! the wheelset, the cuts' rail nodes, and every rail equation that the wheelset reaches
//! through K, M or C (the contact springs) or that a contact may be tied to (all DOFs of the
//! contacts' mesh nodes, so that a contact moved within them — a new contact angle — stays
//! on kept equations). With T = blockdiag(I, T_track) the reduced model is TᵀKT, TᵀMT on
//! q = [wheelset equations; η_s, ξ_s per substructure; the track's kept equations]; the
//! damping TᵀCT and the component masses T_gᵀ M_g T_g (high rail, low rail, sleepers) are
//! projected substructure by substructure, never as full-length vectors. Its modes to
//! f_extract come from the Sturm-checked Lanczos; one factorisation of the whole assembled
//! model at f_extract gives the true count, which the reduced one must equal (by Rayleigh–Ritz
//! it can only be lower). The residual modes of the contact loads are those of the reduced
//! model (the loads sit on kept equations).

use std::collections::BTreeMap;
use std::time::Instant;

use faer::sparse::{SparseColMat, Triplet};
use faer::{c64, Mat, MatRef};

use super::config::StabilityConfig;
use super::model::StabilityModel;
pub use super::report::SubstructureSummary;
use super::shares::{component_mass_matrices, share_groups};
use super::synthesis::{
    contact_loads, wheelset_equations, NODE_RESIDUAL_MODE_DEPTH, RESIDUAL_MODE_DEPTH,
};
use super::track_substructures::{cut_positions_m, track_substructures};
use crate::eigen::complex_modes::normalised;
use crate::eigen::craig_bampton::{pseudo_dofs, CraigBampton};
use crate::eigen::factor::PencilAnalysis;
use crate::eigen::residual_modes::{ResidualLoad, ResidualModes};
use crate::eigen::synthesis::sub_system;
use crate::eigen::{
    project, real_modes_with_progress, Progress, ProgressStage, RealModeSettings, RealModes,
};
use crate::error::ResultExt;
use crate::fe::point::AttachmentPoint;
use crate::fe::SystemMatrices;
use crate::Error;

/// Share groups (of [`share_groups`]) of the track whose masses are projected: the high rail
/// and the sleepers, extras 1 and 2 of the reduction (0 is the damping). The low rail's is
/// the rest of the track's reduced mass (M joins none of the groups, so the three add up to
/// it): its projection would cost as much as the high rail's, the largest of the extras.
const PROJECTED_GROUPS: [usize; 2] = [3, 5];

/// The share group of the low rail, [`PROJECTED_GROUPS`]' complement in the track.
const REMAINDER_GROUP: usize = 4;

/// A row in no share group for [`component_mass_matrices`].
const NO_GROUP: usize = usize::MAX;

/// The wheelset–track model on the wheelset's equations and the track's reduced coordinates.
#[derive(Debug)]
pub struct SubstructuredModel {
    /// K and M of the reduced model; its damping holds the entries between kept equations
    /// only (the substructures' part is projected by [`Self::damping`]); its friction
    /// stiffness is that of the kept equations.
    pub reduced: SystemMatrices,
    /// The reduced equation of each equation of the assembled model kept whole, `None` inside a
    /// substructure.
    row_of_equation: Vec<Option<usize>>,
    /// The share group of each of the wheelset's reduced equations, [`NO_GROUP`] for the
    /// track's coordinates (whose energy matrices are projected).
    row_groups: Vec<usize>,
    /// The track's reduction; extras: the damping, then the masses of [`PROJECTED_GROUPS`].
    track: CraigBampton,
    /// The masses of [`PROJECTED_GROUPS`] between the track's kept equations (reduced
    /// numbering).
    kept_group_mass: Vec<SparseColMat<usize, f64>>,
    /// Equations of the assembled model in the track, in the track's order.
    track_equations: Vec<usize>,
    /// First reduced coordinate of the track (the wheelset's equations come first).
    track_offset: usize,
    /// For the report.
    pub summary: SubstructureSummary,
}

impl SubstructuredModel {
    /// The reduced row of equation `eq` of the assembled model, if it is kept whole.
    pub fn row(&self, eq: usize) -> Option<usize> {
        self.row_of_equation[eq]
    }

    /// ΦᵀCΦ of reduced vectors Φ: the kept equations' entries plus each substructure's block.
    pub fn damping(&self, phi: &Mat<f64>) -> crate::Result<Mat<f64>> {
        let track = self.track_rows(phi);
        let blocks = self.track.project_extra(0, track)?;
        Ok(project(&self.reduced.damping, phi) + blocks)
    }

    /// B_g = (TΦ)_gᵀ (M T Φ)_g for the six share groups: the wheelset's rows as kept, the
    /// high rail and the sleepers from their projected masses (M joins none of the groups, so
    /// M_g is M restricted to group g's rows and columns), the low rail as the rest of
    /// `projected_mass` = ΦᵀMΦ (`mass_phi` = MΦ on the reduced model).
    pub fn component_masses(
        &self,
        phi: &Mat<f64>,
        mass_phi: &Mat<f64>,
        projected_mass: &Mat<f64>,
    ) -> crate::Result<Vec<Mat<f64>>> {
        let track = self.track_rows(phi);
        let mut masses = component_mass_matrices(phi, mass_phi, &self.row_groups);
        // The track's part of ΦᵀMΦ (M joins no wheelset equation to the track).
        let mut rest = projected_mass.clone();
        for wheelset in &masses {
            rest -= wheelset;
        }
        for (extra, &g) in PROJECTED_GROUPS.iter().enumerate() {
            let blocks = self.track.project_extra(extra + 1, track)?;
            masses[g] = project(&self.kept_group_mass[extra], phi) + blocks;
            rest -= &masses[g];
        }
        masses[REMAINDER_GROUP] = rest;
        Ok(masses)
    }

    /// The physical shape (equations of the assembled model) of reduced coordinates Φ q,
    /// scaled so its largest component is 1; `None` when the substructures' shapes were not
    /// kept.
    pub fn physical_shape(&self, phi: &Mat<f64>, q: &[c64]) -> Option<Vec<c64>> {
        if !self.track.shapes_kept {
            return None;
        }
        let q = Mat::from_fn(q.len(), 2, |i, c| if c == 0 { q[i].re } else { q[i].im });
        let y = phi * &q;
        let track = self.track.expand(self.track_rows(&y)).ok()?;
        let mut x = vec![c64::new(0.0, 0.0); self.row_of_equation.len()];
        for (eq, row) in self.row_of_equation.iter().enumerate() {
            if let Some(r) = row.filter(|&r| r < self.track_offset) {
                x[eq] = c64::new(y[(r, 0)], y[(r, 1)]);
            }
        }
        for (local, &eq) in self.track_equations.iter().enumerate() {
            x[eq] = c64::new(track[(local, 0)], track[(local, 1)]);
        }
        Some(normalised(x))
    }

    /// The rows of `a` at the track's reduced coordinates.
    fn track_rows<'a>(&self, a: &'a Mat<f64>) -> MatRef<'a, f64> {
        a.subrows(self.track_offset, self.track.size())
    }
}

/// The model reduced, its real modes to `config.solver.f_extract_hz` (their Sturm check against
/// the whole assembled `system`), and the residual modes of the contact loads.
///
/// Errors: [`Error::InvalidInput`] for a track too short for `solver.substructures.bays`, the
/// eigen solvers' [`Error::Eigen`] in the context of the step ("track substructures",
/// "reduced model modes", "Sturm count of the whole model", "residual modes"),
/// [`Error::Solver`] when the reduction's own checks fail.
pub fn substructured_modes(
    built: &StabilityModel,
    system: &SystemMatrices,
    config: &StabilityConfig,
    progress: &mut dyn FnMut(Progress),
) -> crate::Result<(SubstructuredModel, RealModes, ResidualModes)> {
    let settings = &config.solver.substructures;
    let mut seconds = BTreeMap::new();
    let in_wheelset = wheelset_equations(built, system);
    let wheelset: Vec<usize> = (0..system.size()).filter(|&e| in_wheelset[e]).collect();
    let keep: Vec<bool> = in_wheelset.iter().map(|&w| !w).collect();
    let track_equations: Vec<usize> = (0..system.size()).filter(|&e| keep[e]).collect();
    let track = sub_system(system, &keep);
    let cuts = cut_positions_m(built, settings.bays);
    if cuts.is_empty() {
        return Err(Error::InvalidInput(format!(
            "solver.substructures.bays = {}: the track is too short to cut into substructures \
             of that many bays",
            settings.bays
        )));
    }
    let mut substructure = track_substructures(built, system, &track_equations, &cuts);
    let mut track_local = vec![None; system.size()];
    for (i, &e) in track_equations.iter().enumerate() {
        track_local[e] = Some(i);
    }
    for eq in kept_track_equations(built, system, &in_wheelset) {
        if let Some(i) = track_local[eq] {
            substructure[i] = None;
        }
    }
    let groups = share_groups(built, system);
    let track_groups: Vec<usize> = track_equations.iter().map(|&e| groups[e]).collect();
    let group_masses: Vec<SparseColMat<usize, f64>> = PROJECTED_GROUPS
        .iter()
        .map(|&g| masked(&track.mass, &track_groups, g))
        .collect();
    let mut extras = vec![&track.damping];
    extras.extend(group_masses.iter());
    let omega_extract = 2.0 * std::f64::consts::PI * config.solver.f_extract_hz;
    let interior = RealModeSettings {
        max_frequency_hz: config.solver.f_extract_hz * config.solver.component_cutoff_factor,
        ..config.solver.lanczos.clone()
    };
    let mut reduction = CraigBampton::new(
        &track,
        &substructure,
        &interior,
        settings.residual_depth,
        settings.keep_shapes,
        &extras,
        &mut |p| {
            progress(Progress {
                stage: ProgressStage::TrackSubstructures,
                found: p.done,
                expected: p.total,
                elapsed_seconds: p.elapsed_seconds,
            })
        },
    )
    .context("track substructures")?;
    drop(track);
    for (name, s) in [
        "substructure_modes",
        "constraint_and_residual_vectors",
        "reduced_matrices",
    ]
    .iter()
    .zip(reduction.seconds)
    {
        seconds.insert(name.to_string(), s);
    }

    let track_offset = wheelset.len();
    let size = track_offset + reduction.size();
    let interface_offset = size - reduction.interface.len();
    let mut row_of_equation = vec![None; system.size()];
    for (r, &e) in wheelset.iter().enumerate() {
        row_of_equation[e] = Some(r);
    }
    for (p, &local) in reduction.interface.iter().enumerate() {
        row_of_equation[track_equations[local]] = Some(interface_offset + p);
    }
    let mut row_groups = vec![NO_GROUP; size];
    for (r, &eq) in wheelset.iter().enumerate() {
        row_groups[r] = groups[eq];
    }
    let t = Instant::now();
    let reduced = reduced_model(
        system,
        &mut reduction,
        &row_of_equation,
        &in_wheelset,
        track_offset,
    )?;
    let kept_group_mass = PROJECTED_GROUPS
        .iter()
        .map(|&g| {
            let entries = kept_entries(&system.mass, &row_of_equation, |i, j| {
                let kept = |e: usize| row_of_equation[e].is_some() && !in_wheelset[e];
                kept(i) && kept(j) && groups[i] == g && groups[j] == g
            })?;
            Ok(sparse(size, &entries))
        })
        .collect::<crate::Result<Vec<_>>>()?;
    seconds.insert("reduced_model".to_string(), t.elapsed().as_secs_f64());

    let t = Instant::now();
    let lanczos = RealModeSettings {
        max_frequency_hz: config.solver.f_extract_hz,
        ..config.solver.lanczos.clone()
    };
    let mut real =
        real_modes_with_progress(&reduced, &lanczos, progress).context("reduced model modes")?;
    seconds.insert("reduced_lanczos".to_string(), t.elapsed().as_secs_f64());
    seconds.insert(
        "reduced_lanczos_factorizations".to_string(),
        real.factorization_seconds,
    );
    let t = Instant::now();
    let full_count = PencilAnalysis::new(&system.stiffness, &system.mass)
        .and_then(|a| {
            a.factor(omega_extract * omega_extract)
                .map(|f| f.negative_pivots)
        })
        .context("Sturm count of the whole model")?;
    seconds.insert("sturm_check".to_string(), t.elapsed().as_secs_f64());
    // The true count, which the reduced model's (its `found`) must equal.
    real.sturm.expected = full_count;

    let t = Instant::now();
    let loads = contact_loads(built, system, RESIDUAL_MODE_DEPTH, NODE_RESIDUAL_MODE_DEPTH)
        .into_iter()
        .map(|load| {
            let mut vector = vec![0.0; size];
            for (eq, &v) in load.vector.iter().enumerate().filter(|(_, v)| **v != 0.0) {
                let row = row_of_equation[eq].ok_or_else(|| {
                    Error::Solver("a contact load lies inside a substructure".into())
                })?;
                vector[row] = v;
            }
            Ok(ResidualLoad {
                vector,
                depth: load.depth,
            })
        })
        .collect::<crate::Result<Vec<_>>>()?;
    let residual = ResidualModes::from_system(
        &reduced,
        &real.shapes,
        &loads,
        -1e-4 * omega_extract * omega_extract,
    )
    .context("residual modes")?;
    seconds.insert("residual_modes".to_string(), t.elapsed().as_secs_f64());

    let substructures = &reduction.substructures;
    let summary = SubstructureSummary {
        substructures: substructures.len(),
        reused: substructures.iter().filter(|s| s.copy_of.is_some()).count(),
        kept_track_equations: reduction.interface.len(),
        fixed_interface_modes: substructures.iter().map(|s| s.modes.len()).sum(),
        residual_vectors: substructures.iter().map(|s| s.residual_count).sum(),
        reduced_equations: size,
        reduced_factor_nonzeros: real.factor_nonzeros,
        seconds,
    };
    Ok((
        SubstructuredModel {
            reduced,
            row_of_equation,
            row_groups,
            track: reduction,
            kept_group_mass,
            track_equations,
            track_offset,
            summary,
        },
        real,
        residual,
    ))
}

/// The track equations kept whole besides the cuts: those K, M or C join to the wheelset (the
/// contact springs' rail ends), every DOF of the contacts' mesh nodes, and every DOF the
/// contacts' normal and creep-force functionals touch.
fn kept_track_equations(
    built: &StabilityModel,
    system: &SystemMatrices,
    in_wheelset: &[bool],
) -> Vec<usize> {
    let mut kept = Vec::new();
    for a in [
        &system.stiffness,
        &system.mass,
        &system.damping,
        &system.friction_stiffness,
    ] {
        let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        for j in (0..a.ncols()).filter(|&j| in_wheelset[j]) {
            for p in col_ptr[j]..col_ptr[j + 1] {
                if values[p] != 0.0 && !in_wheelset[row_idx[p]] {
                    kept.push(row_idx[p]);
                }
            }
        }
    }
    let layout = built.model.layout_ref();
    let layout = &*layout;
    let node_dofs = built
        .contact_nodes
        .iter()
        .flatten()
        .flat_map(|&node| (0..6).map_while(move |c| layout.dof(node, c)));
    let points: Vec<&AttachmentPoint> = built
        .model
        .friction_couplings
        .iter()
        .flat_map(|c| {
            [
                Some(&c.normal_a),
                c.normal_b.as_ref(),
                Some(&c.force_a),
                c.force_b.as_ref(),
            ]
        })
        .flatten()
        .collect();
    let point_dofs = points
        .into_iter()
        .flat_map(|p| p.components.iter().flatten().map(|&(dof, _)| dof));
    kept.extend(
        node_dofs
            .chain(point_dofs)
            .filter_map(|dof| system.dofs.equation(dof)),
    );
    kept.sort_unstable();
    kept.dedup();
    kept
}

/// The reduced model: the track's reduced K and M (taken out of `reduction`, which keeps its
/// equation count and the rest), and the assembled model's entries that the
/// reduction does not hold — K and M where the wheelset is involved, C and K_f between kept
/// equations (C inside the substructures is projected with them; K_f lies at the contacts).
fn reduced_model(
    system: &SystemMatrices,
    reduction: &mut CraigBampton,
    row_of_equation: &[Option<usize>],
    in_wheelset: &[bool],
    track_offset: usize,
) -> crate::Result<SystemMatrices> {
    let size = track_offset + reduction.size();
    let with_wheelset = |i: usize, j: usize| in_wheelset[i] || in_wheelset[j];
    let shifted = |a: &SparseColMat<usize, f64>| -> Vec<Triplet<usize, usize, f64>> {
        let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        (0..a.ncols())
            .flat_map(|j| {
                (col_ptr[j]..col_ptr[j + 1]).map(move |p| {
                    Triplet::new(track_offset + row_idx[p], track_offset + j, values[p])
                })
            })
            .collect()
    };
    // One pattern for K and M (the Lanczos factorises K − σM): the track's reduced K and M
    // have one already; the kept entries of each get the other's positions as zeros (the
    // contact springs are in K only). The track's reduced matrices move into the model (each
    // is dropped once copied: at the paper's size they are gigabytes).
    let kept_stiffness = kept_entries(&system.stiffness, row_of_equation, with_wheelset)?;
    let kept_mass = kept_entries(&system.mass, row_of_equation, with_wheelset)?;
    let zeros = |entries: &[Triplet<usize, usize, f64>]| -> Vec<Triplet<usize, usize, f64>> {
        entries
            .iter()
            .map(|t| Triplet::new(t.row, t.col, 0.0))
            .collect()
    };
    let empty = sparse(reduction.size(), &[]);
    let assemble = |kept: &[Triplet<usize, usize, f64>],
                    other: &[Triplet<usize, usize, f64>],
                    track: SparseColMat<usize, f64>| {
        let mut entries = zeros(other);
        entries.extend_from_slice(kept);
        entries.extend(shifted(&track));
        drop(track);
        sparse(size, &entries)
    };
    let track_stiffness = std::mem::replace(&mut reduction.reduced.stiffness, empty.clone());
    let stiffness = assemble(&kept_stiffness, &kept_mass, track_stiffness);
    let track_mass = std::mem::replace(&mut reduction.reduced.mass, empty);
    let mass = assemble(&kept_mass, &kept_stiffness, track_mass);
    let both_kept =
        |i: usize, j: usize| row_of_equation[i].is_some() && row_of_equation[j].is_some();
    let damping = kept_entries(&system.damping, row_of_equation, both_kept)?;
    let friction = kept_entries(&system.friction_stiffness, row_of_equation, both_kept)?;
    Ok(SystemMatrices {
        stiffness,
        mass,
        damping: sparse(size, &damping),
        friction_stiffness: sparse(size, &friction),
        dofs: pseudo_dofs(size),
    })
}

/// The nonzero entries (i, j) of `a` with `wanted(i, j)`, in reduced numbering; an error when
/// one of them has an end inside a substructure ([`Error::Solver`]: the reduction kept too
/// little).
fn kept_entries(
    a: &SparseColMat<usize, f64>,
    row_of_equation: &[Option<usize>],
    wanted: impl Fn(usize, usize) -> bool,
) -> crate::Result<Vec<Triplet<usize, usize, f64>>> {
    let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let mut entries = Vec::new();
    for j in 0..a.ncols() {
        for p in col_ptr[j]..col_ptr[j + 1] {
            let i = row_idx[p];
            if values[p] == 0.0 || !wanted(i, j) {
                continue;
            }
            match (row_of_equation[i], row_of_equation[j]) {
                (Some(r), Some(c)) => entries.push(Triplet::new(r, c, values[p])),
                _ => {
                    return Err(Error::Solver(format!(
                        "equations {i} and {j} are joined across a substructure's boundary"
                    )))
                }
            }
        }
    }
    Ok(entries)
}

/// A `size` × `size` matrix of `entries` (duplicates summed).
fn sparse(size: usize, entries: &[Triplet<usize, usize, f64>]) -> SparseColMat<usize, f64> {
    SparseColMat::try_new_from_triplets(size, size, entries).expect("entries inside the matrix")
}

/// The entries of `a` whose row and column both lie in group `group` (`groups`: per equation).
fn masked(
    a: &SparseColMat<usize, f64>,
    groups: &[usize],
    group: usize,
) -> SparseColMat<usize, f64> {
    let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let entries: Vec<Triplet<usize, usize, f64>> = (0..a.ncols())
        .filter(|&j| groups[j] == group)
        .flat_map(|j| {
            (col_ptr[j]..col_ptr[j + 1])
                .filter(|&p| groups[row_idx[p]] == group)
                .map(move |p| Triplet::new(row_idx[p], j, values[p]))
        })
        .collect();
    sparse(a.nrows(), &entries)
}
