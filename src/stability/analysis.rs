//! The stability analysis of one operating point: real modes to f_extract (the basis,
//! [`super::basis`]), complex modes by projection (Abaqus-style, [`super::complex_solve`]),
//! every mode in [f_min, f_max] reported with f, ξ and its energy shares ([`super::shares`]),
//! and the verdict (unstable count, least ξ, corrugation wavelength v/f). The report types are
//! in [`super::report`] (re-exported here).

use std::collections::BTreeMap;
use std::time::Instant;

use faer::sparse::SparseColMat;
use faer::{c64, Mat};

use super::basis::{real_mode_basis, RealBasis, RealModeStats};
use super::complex_solve::{ComplexSolver, ContactTerm, ReducedSystem};
use super::config::{ComplexModeMethod, StabilityConfig};
use super::contact::WheelContact;
use super::coupling::coupling_report;
use super::model::{
    build_stability_model, contact_points, contact_state, ContactPoints, ContactState,
    StabilityModel,
};
use super::operating_point::{OperatingPoint, WheelPoint};
use super::report::SynthesisSummary;
pub use super::report::{ModeReport, ShareScope, Shares, SolveSummary, StabilityReport};
use super::shares::{component_energies, component_mass_matrices, mode_report, share_groups};
use super::substructured::SubstructuredModel;
use crate::eigen::complex_modes::{damping_ratio, normalised};
use crate::eigen::sparse_ops::{matmat, symmetric_matmat};
use crate::eigen::{project, Progress};
use crate::fe::point::{relative_along, DofCombination};
use crate::fe::SystemMatrices;
use crate::wheelset::WheelGroup;
use crate::Error;

/// Analyses `op` under `config`; `progress` hears the real-mode extraction.
pub fn analyse(
    config: &StabilityConfig,
    op: &OperatingPoint,
    progress: &mut dyn FnMut(Progress),
) -> crate::Result<StabilityReport> {
    PreparedAnalysis::new(config, op, progress)?.analyse(op)
}

/// The part of an analysis that depends only on the configuration and the mesh nodes the
/// contacts sit on: the model, its real modes with the contacts' residual modes (the basis Φ),
/// and the projected M, C and symmetric K. The friction state (μ, α, creep signs, saturation),
/// the normal forces and the contact angles enter only through rank-one contact terms: the
/// friction K_f = Σ_j c_j h_j g_jᵀ, the change of the Hertz springs Δk_j g_j g_jᵀ, and for a
/// contact moved within its nodes its spring −k₀ g gᵀ + k g′ g′ᵀ at the new point, projected on
/// Φ for each new state and solved as a low-rank update of the friction-free companion. The
/// residual modes make these exact at zero frequency (docs/numerics.md).
#[derive(Debug)]
pub struct PreparedAnalysis {
    config: StabilityConfig,
    built: StabilityModel,
    system: SystemMatrices,
    /// The model with its track substructured, when `real_modes = "substructured"`: `basis`
    /// is then given on its reduced equations.
    substructured: Option<Box<SubstructuredModel>>,
    /// What the reports say of the real-mode solve (its shapes are the first columns of
    /// `basis`).
    real: RealModeStats,
    /// Φ = [real modes, residual modes of the contact loads] (rows: the assembled model's
    /// equations, or the substructured model's).
    basis: Mat<f64>,
    /// Residual modes in `basis` (its last columns).
    residual_modes: usize,
    /// B_g = Φ_gᵀ (MΦ)_g per component g (rows of component g only): the kinetic energy of
    /// component g in a mode of modal coordinates q is Re(qᴴ B_g q).
    component_mass: Vec<Mat<f64>>,
    seconds: BTreeMap<String, f64>,
    synthesis: Option<SynthesisSummary>,
    /// Doubts of the real-mode solve, repeated in every report.
    real_mode_warnings: Vec<String>,
    /// The friction-free companion, diagonalised for the low-rank friction updates.
    complex: ComplexSolver,
}

impl PreparedAnalysis {
    /// Builds the model of `op` (its contact angles and normal forces), extracts and projects
    /// the real modes.
    pub fn new(
        config: &StabilityConfig,
        op: &OperatingPoint,
        progress: &mut dyn FnMut(Progress),
    ) -> crate::Result<PreparedAnalysis> {
        let mut seconds = BTreeMap::new();
        let t = Instant::now();
        let built = build_stability_model(config, op)?;
        seconds.insert("build".to_string(), t.elapsed().as_secs_f64());
        let t = Instant::now();
        let system = built.model.assemble()?;
        seconds.insert("assembly".to_string(), t.elapsed().as_secs_f64());
        let t = Instant::now();
        let RealBasis {
            basis,
            residual_modes,
            stats: real_stats,
            substructured,
            synthesis,
            warnings: real_mode_warnings,
        } = real_mode_basis(&built, &system, config, progress)?;
        seconds.insert("real_modes".to_string(), t.elapsed().as_secs_f64());
        let t = Instant::now();
        let basis_system = substructured.as_ref().map_or(&system, |s| &s.reduced);
        let phi = &basis;
        // The substructured model's K and M have dense blocks, which make the column-by-column
        // product memory-bound (5 min at 1e6 DOF): its products with Φ take the blocked
        // gather form, which reads each entry once per block of columns. The assembled
        // model's products stay column by column: the complex residual of the ill-conditioned
        // 84.5 Hz cluster depends on their round-off, and the tests' reference values are for
        // this order of summation.
        let times_phi = |a: &SparseColMat<usize, f64>| match &substructured {
            Some(_) => symmetric_matmat(a, phi.as_ref()),
            None => matmat(a, phi),
        };
        let mass_phi = times_phi(&basis_system.mass);
        let rows = BasisRows {
            system: &system,
            substructured: substructured.as_deref(),
        };
        let normals = (0..2)
            .map(|j| {
                let coupling = &built.model.friction_couplings[j];
                let g = relative_along(
                    &coupling.normal_a,
                    coupling.normal_b.as_ref(),
                    coupling.normal,
                );
                rows.project(phi, &g)
            })
            .collect::<crate::Result<Vec<_>>>()?;
        let damping = match &substructured {
            Some(s) => s.damping(phi)?,
            None => project(&system.damping, phi),
        };
        let reduced = ReducedSystem {
            normal_stiffness: built
                .contacts
                .iter()
                .map(|c| c.normal_stiffness_n_per_m)
                .collect(),
            mass: phi.transpose() * &mass_phi,
            damping,
            stiffness: phi.transpose() * times_phi(&basis_system.stiffness),
            normals,
        };
        let component_mass = match &substructured {
            Some(s) => s.component_masses(phi, &mass_phi, &reduced.mass)?,
            None => component_mass_matrices(phi, &mass_phi, &share_groups(&built, &system)),
        };
        seconds.insert("projection".to_string(), t.elapsed().as_secs_f64());
        let t = Instant::now();
        let complex = ComplexSolver::new(reduced, config.solver.complex_modes);
        seconds.insert(
            "friction_free_diagonalisation".to_string(),
            t.elapsed().as_secs_f64(),
        );
        Ok(PreparedAnalysis {
            config: config.clone(),
            built,
            system,
            substructured,
            real: real_stats,
            basis,
            residual_modes,
            component_mass,
            seconds,
            synthesis,
            real_mode_warnings,
            complex,
        })
    }

    /// Whether `op` under `config` differs from the prepared one only in the friction state
    /// (μ, traction angles, creep signs, saturation, speed), the normal forces and contact
    /// angles that keep each contact on the nodes it was prepared on, so that
    /// [`Self::analyse`] applies. Without residual modes (none were left above f_extract) the
    /// contact angles and normal forces must be the prepared ones.
    pub fn reusable_for(&self, config: &StabilityConfig, op: &OperatingPoint) -> bool {
        let same_config = StabilityConfig {
            mu: self.config.mu,
            ..config.clone()
        } == self.config;
        if !same_config {
            return false;
        }
        if self.residual_modes == 0 {
            let same = |c: &WheelContact, w: &WheelPoint| {
                c.input.wheel.contact_angle_rad == w.contact_angle_rad
                    && w.normal_force.given() == Some(c.input.normal_force_n)
            };
            return same(&self.built.contacts[0], &op.high)
                && same(&self.built.contacts[1], &op.low);
        }
        let Ok(state) = contact_state(
            config,
            &self.built.placement,
            op,
            &self.built.track,
            self.built.wheelset.total_mass_kg,
        ) else {
            return false;
        };
        (0..2).all(|j| {
            self.moved_contact(j, &state.contacts[j], state.wheel_y_m[j])
                .is_ok()
        })
    }

    /// The mesh points of contact j at its new state when its contact angle differs from the
    /// prepared one (`None` when it does not); an error when the new points leave the nodes
    /// the contact was prepared on or the basis has no residual modes to carry them.
    fn moved_contact(
        &self,
        j: usize,
        contact: &WheelContact,
        wheel_y_m: f64,
    ) -> crate::Result<Option<ContactPoints>> {
        let prepared = &self.built.contacts[j];
        if contact.input.wheel.contact_angle_rad == prepared.input.wheel.contact_angle_rad {
            return Ok(None);
        }
        let name = contact.side.group_name();
        let angles = format!(
            "the contact angle {}° differs from the prepared {}°",
            contact.input.contact_angle_deg(),
            prepared.input.contact_angle_deg()
        );
        if self.residual_modes == 0 {
            return Err(Error::InvalidInput(format!(
                "{name}: {angles} and the basis has no residual modes: prepare the analysis again"
            )));
        }
        let points = contact_points(
            &self.built.model,
            &self.built.track,
            &self.built.wheelset,
            contact,
            wheel_y_m,
        )?;
        let nodes = points.nodes(&self.built.model);
        let prepared_nodes = &self.built.contact_nodes[j];
        if !nodes
            .iter()
            .all(|n| prepared_nodes.binary_search(n).is_ok())
        {
            return Err(Error::InvalidInput(format!(
                "{name}: {angles} and moves the contact off the mesh nodes it was prepared on: \
                 prepare the analysis again"
            )));
        }
        Ok(Some(points))
    }

    /// Analyses the friction state of `op` (μ, traction angles, signs, saturation), its normal
    /// forces (given, or from the equilibrium at its μ) and contact angles on the prepared
    /// modes. A contact angle may differ from the prepared one as long as the contact stays on
    /// the mesh nodes it was prepared on ([`Self::reusable_for`]).
    pub fn analyse(&self, op: &OperatingPoint) -> crate::Result<StabilityReport> {
        self.analyse_with(op, ShareScope::AllModes)
    }

    /// [`Self::analyse`] with energy shares for the modes of `scope` only.
    pub fn analyse_with(
        &self,
        op: &OperatingPoint,
        scope: ShareScope,
    ) -> crate::Result<StabilityReport> {
        op.validate()?;
        let mu = op.mu;
        let t = Instant::now();
        let phi = &self.basis;
        let mut config = self.config.clone();
        config.mu = mu;
        // The point the model was built for is resolved already.
        let state = if *op == self.built.operating_point {
            ContactState {
                contacts: self.built.contacts,
                normal_force_source: self.built.normal_force_source,
                wheel_y_m: self.built.wheel_y_m,
            }
        } else {
            contact_state(
                &config,
                &self.built.placement,
                op,
                &self.built.track,
                self.built.wheelset.total_mass_kg,
            )?
        };
        let contacts = state.contacts;
        let mut forces = Vec::with_capacity(2);
        let mut moved_normals = Vec::with_capacity(2);
        let mut gaps = self.built.contact_point_gaps_m;
        for (j, contact) in contacts.iter().enumerate() {
            let (h, normal) = match self.moved_contact(j, contact, state.wheel_y_m[j])? {
                None => {
                    let coupling = &self.built.model.friction_couplings[j];
                    let h = relative_along(
                        &coupling.force_a,
                        coupling.force_b.as_ref(),
                        contact.creep_direction,
                    );
                    (h, None)
                }
                Some(points) => {
                    gaps[j] = points.gap_m;
                    let (wheel, rail) = (&points.wheel, Some(&points.rail));
                    let g = relative_along(wheel, rail, contact.normal);
                    let h = relative_along(wheel, rail, contact.creep_direction);
                    (h, Some(self.rows().project(phi, &g)?))
                }
            };
            forces.push(self.rows().project(phi, &h)?);
            moved_normals.push(normal);
        }
        let terms: Vec<ContactTerm> = forces
            .iter()
            .zip(&contacts)
            .zip(&moved_normals)
            .map(|((creep_force, contact), moved)| ContactTerm {
                friction_coefficient: contact.input.wheel.saturation
                    * mu
                    * contact.normal_stiffness_n_per_m,
                creep_force,
                normal_stiffness: contact.normal_stiffness_n_per_m,
                moved_normal: moved.as_deref(),
            })
            .collect();
        let band = &self.config.solver;
        let threshold = band.unstable_below;
        let select = |eigenvalues: &[c64]| -> Vec<bool> {
            let xi: Vec<f64> = eigenvalues.iter().map(|&l| damping_ratio(l)).collect();
            let least = xi.iter().copied().min_by(f64::total_cmp);
            xi.iter()
                .map(|&x| scope == ShareScope::AllModes || x < threshold || Some(x) == least)
                .collect()
        };
        let complex = self
            .complex
            .solve(&terms, (band.f_min_hz, band.f_max_hz), &select)?;
        let with_vectors: Vec<&[c64]> = complex
            .modes
            .iter()
            .filter_map(|m| m.coordinates.as_deref())
            .collect();
        let mut energies = component_energies(&self.component_mass, &with_vectors).into_iter();
        let modes: Vec<ModeReport> = complex
            .modes
            .iter()
            .map(|m| {
                let energy = m.coordinates.as_ref().and_then(|_| energies.next());
                mode_report(m, energy, op.speed_mps, threshold)
            })
            .collect();
        let unstable_shapes: Vec<(usize, Vec<c64>)> = modes
            .iter()
            .zip(&complex.modes)
            .enumerate()
            .filter(|(_, (m, _))| m.unstable && scope == ShareScope::AllModes)
            .filter_map(|(i, (_, band_mode))| {
                let q = band_mode.coordinates.as_deref()?;
                let shape = match &self.substructured {
                    Some(s) => s.physical_shape(phi, q)?,
                    None => physical_shape(phi, q),
                };
                Some((i, shape))
            })
            .collect();
        let shapes_missing = self.substructured.is_some()
            && scope == ShareScope::AllModes
            && modes.iter().any(|m| m.unstable)
            && unstable_shapes.is_empty();
        let mut seconds = self.seconds.clone();
        seconds.insert("complex_modes".to_string(), t.elapsed().as_secs_f64());
        let least = modes
            .iter()
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        // The least-damped mode always carries its coordinates (ShareScope).
        let coupling = least
            .and_then(|m| {
                let i = modes.iter().position(|n| std::ptr::eq(n, m))?;
                let q = complex.modes[i].coordinates.as_deref()?;
                let project = |v: &DofCombination| self.rows().project(phi, v);
                Some(coupling_report(
                    &self.built,
                    &contacts,
                    state.wheel_y_m,
                    mu,
                    m,
                    q,
                    &project,
                ))
            })
            .transpose()?;
        let mut warnings = self.real_mode_warnings.clone();
        let springs_changed = contacts
            .iter()
            .zip(&self.built.contacts)
            .any(|(c, p)| c.normal_stiffness_n_per_m != p.normal_stiffness_n_per_m);
        if self.residual_modes == 0 && springs_changed {
            warnings.push(
                "the normal forces differ from the prepared model's and its basis has no residual modes: the changed contact springs miss their static flexibility; prepare the analysis at these forces".to_string(),
            );
        }
        if shapes_missing {
            warnings.push(
                "no mode shapes: the substructures' shapes were not kept (solver.substructures.keep_shapes = false)".to_string(),
            );
        }
        warnings.extend(complex.warnings.iter().cloned());
        if complex.worst_residual > 1e-8 {
            warnings.push(format!(
                "the complex solve has an eigenvector residual of {:.1e} (repeated or near-defective mode pairs); eigenvalues are reliable, energy shares of such pairs less so",
                complex.worst_residual
            ));
        }
        let summary = SolveSummary {
            nodes: self.built.model.node_count(),
            hexahedra: self.built.model.hexahedra.len(),
            beams: self.built.model.beams.len(),
            dof: self.system.size(),
            real_modes: self.real.modes,
            residual_modes: self.residual_modes,
            sturm_count: self.real.sturm_count,
            worst_residual: self.real.worst_residual,
            shifts: self.real.shifts,
            complex_residual: complex.worst_residual,
            complex_solver: complex.solver.clone(),
            real_mode_method: self.config.solver.real_modes,
            synthesis: self.synthesis.clone(),
            substructures: self.substructured.as_ref().map(|s| s.summary.clone()),
            seconds,
        };
        Ok(StabilityReport {
            n_unstable: modes.iter().filter(|m| m.unstable).count(),
            min_damping_ratio: least.map_or(0.0, |m| m.damping_ratio),
            frequency_at_min_hz: least.map_or(0.0, |m| m.frequency_hz),
            wavelength_at_min_m: least.map_or(0.0, |m| m.wavelength_m),
            // The least-damped mode always carries its shares (ShareScope).
            low_rail_share_at_min: least.and_then(|m| m.shares).map_or(0.0, |s| s.low_rail),
            high_rail_share_at_min: least.and_then(|m| m.shares).map_or(0.0, |s| s.high_rail),
            modes,
            contacts,
            normal_force_source: state.normal_force_source,
            contact_point_gaps_m: gaps,
            operating_point: *op,
            config,
            solve: summary,
            warnings,
            coupling,
            unstable_shapes,
        })
    }

    /// The same prepared analysis with the complex modes found by `method` (the real modes
    /// and projections are kept; the low-rank update diagonalises the friction-free
    /// companion again).
    pub fn with_complex_method(mut self, method: ComplexModeMethod) -> PreparedAnalysis {
        self.config.solver.complex_modes = method;
        self.complex = self.complex.with_method(method);
        self
    }

    /// Where the basis rows of the assembled model's equations are.
    fn rows(&self) -> BasisRows<'_> {
        BasisRows {
            system: &self.system,
            substructured: self.substructured.as_deref(),
        }
    }

    /// The assembled system (for VTK output and checks).
    pub fn system(&self) -> &SystemMatrices {
        &self.system
    }

    /// The model as built.
    pub fn model(&self) -> &StabilityModel {
        &self.built
    }
}

/// The basis row of each equation of the assembled model: the equation itself, or its row in
/// the substructured model (where only the kept equations have one).
struct BasisRows<'a> {
    system: &'a SystemMatrices,
    substructured: Option<&'a SubstructuredModel>,
}

impl BasisRows<'_> {
    /// Φᵀ v for a functional v given over all-DOF indices (fixed DOFs drop out); an error when
    /// v touches an equation inside a substructure.
    fn project(&self, phi: &Mat<f64>, v: &DofCombination) -> crate::Result<Vec<f64>> {
        let mut out = vec![0.0; phi.ncols()];
        for &(dof, w) in v {
            let Some(eq) = self.system.dofs.equation(dof) else {
                continue;
            };
            let row = match self.substructured {
                Some(s) => s.row(eq).ok_or_else(|| {
                    Error::Solver(format!(
                        "a contact functional touches equation {eq} inside a track substructure"
                    ))
                })?,
                None => eq,
            };
            for (k, o) in out.iter_mut().enumerate() {
                *o += w * phi[(row, k)];
            }
        }
        Ok(out)
    }
}

/// The physical shape Φ q, scaled so its largest component is 1.
fn physical_shape(phi: &Mat<f64>, q: &[c64]) -> Vec<c64> {
    let (re, im) = (
        phi * Mat::from_fn(q.len(), 1, |i, _| q[i].re),
        phi * Mat::from_fn(q.len(), 1, |i, _| q[i].im),
    );
    normalised(
        (0..phi.nrows())
            .map(|i| c64::new(re[(i, 0)], im[(i, 0)]))
            .collect(),
    )
}
