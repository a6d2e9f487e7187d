//! Craig–Bampton substructuring: a component cut into substructures that touch only through
//! interface equations, each reduced to its fixed-interface modes and the static constraint
//! modes of its interface (Craig & Bampton 1968, *AIAA J.* 6; Craig & Kurdila, *Fundamentals
//! of Structural Dynamics*, 2nd ed., §18.3).
//!
//! With the interior equations I_s of substructure s and the interface equations B, the
//! physical vector restricted to I_s is x_I = Φ_s η_s + Ψ_s u_B, where Φ_s are the modes of
//! (K_II, M_II) up to a cutoff (the interface held fixed) and Ψ_s = −K_II⁻¹ K_IB the static
//! response of the interior to unit interface displacements. On the coordinates
//! q = [η_1, …, η_S, u_B]:
//!
//! - K_r = diag(Λ_1, …, Λ_S) ⊕ (K_BB + Σ_s K_BI Ψ_s) — the η–u_B blocks vanish because
//!   Φ_sᵀ(K_IB + K_II Ψ_s) = 0;
//! - M_r: identity on each η_s (M-orthonormal modes), Φ_sᵀ(M_IB + M_II Ψ_s) between η_s and
//!   u_B, and M_BB + Σ_s (Ψ_sᵀ M_IB + M_BI Ψ_s + Ψ_sᵀ M_II Ψ_s) on u_B.
//!
//! The interface is kept whole, so the reduction is statically exact; its dynamic error comes
//! from the truncated interior modes and falls with their cutoff. By Rayleigh–Ritz every
//! reduced eigenvalue lies at or above the true one of the same index, so the reduced count
//! below a frequency never exceeds the Sturm count of the full component there; the two must
//! agree in the band that is used (checked by the caller with one factorisation of the full
//! component).
//!
//! The point is size: a substructure's Lanczos run costs with its own equations and modes, and
//! the reduced problem has Σ m_s + |B| equations instead of n. The 60 m solid track of the
//! paper has 1e6 equations and 2 231 modes to 2.25 kHz; cut every few metres it becomes
//! substructures of about 1e5 equations and an interface of a few hundred equations per cut.

mod interface;
mod residual_vectors;

use std::sync::Arc;
use std::time::Instant;

use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, MatRef};

use super::dense_ops::{column, generalized_symmetric, tall_times_add, tall_transpose_times};
use super::factor::PencilAnalysis;
use super::real_modes::{
    real_modes, real_modes_with_progress, relative_residual, Progress, RealModeSettings, RealModes,
    SturmCheck,
};
use super::sparse_ops::{dot, symmetric_matmat};
use super::synthesis::{coupling_across, sub_system};
use super::EigenError;
use crate::fe::{DofMap, NodeKind, SystemMatrices};
use interface::{dense_columns, extra_part, interface_columns, ExtraPart, Template};
use residual_vectors::block_residual_vectors;

/// One substructure's reduction.
#[derive(Debug, Clone)]
pub struct Substructure {
    /// Its interior equations (of the component), ascending.
    pub equations: Vec<usize>,
    /// Fixed-interface modes (interior equations × modes).
    pub modes: RealModes,
    /// Residual vectors of the interface's inertia loads (interior equations × vectors),
    /// M-orthonormal to the modes and each other.
    pub residual: Mat<f64>,
    /// Number of residual vectors (the columns of `residual` while the shapes are kept).
    pub residual_count: usize,
    /// K_II on the residual vectors: [Φ, X]ᵀ K_II X (modes + residual vectors × residual
    /// vectors).
    residual_stiffness: Mat<f64>,
    /// The interface equations it touches, as positions in [`CraigBampton::interface`].
    pub interface: Vec<usize>,
    /// Constraint modes Ψ_s (interior equations × its interface equations).
    pub constraint_modes: Mat<f64>,
    /// The earlier substructure whose reduction this one re-uses (same matrices), if any.
    pub copy_of: Option<usize>,
    /// [Φ, X]ᵀ(M_IB + M_IIΨ) (coordinates × its interface equations).
    coupling: Mat<f64>,
    /// K_BI Ψ on its interface equations.
    condensed_stiffness: Mat<f64>,
    /// Ψᵀ M_IB + M_BI Ψ + Ψᵀ M_II Ψ on its interface equations.
    condensed_mass: Mat<f64>,
    /// Per extra matrix A of [`CraigBampton::new`]: RᵀA_II R + RᵀA_IB E + EᵀA_BI R on its
    /// coordinates [η, ξ, u_B] (R = [Φ, X, Ψ], E the unit columns of its interface
    /// equations); A_BB is left to the caller. Shared by the substructures that re-use it.
    extra_blocks: Arc<Vec<Mat<f64>>>,
}

/// Progress of a reduction, reported after each substructure.
#[derive(Debug, Clone, Copy)]
pub struct SubstructureProgress {
    /// Substructures reduced so far.
    pub done: usize,
    /// Substructures in all.
    pub total: usize,
    /// Equations of the last one.
    pub equations: usize,
    /// Fixed-interface modes of the last one.
    pub modes: usize,
    /// The earlier substructure the last one re-used (same matrices), if any.
    pub copy_of: Option<usize>,
    /// Seconds since the start.
    pub elapsed_seconds: f64,
}

/// A component reduced to fixed-interface and constraint modes.
#[derive(Debug)]
pub struct CraigBampton {
    /// The interface equations of the component, ascending.
    pub interface: Vec<usize>,
    /// The substructures, in the order of their numbers.
    pub substructures: Vec<Substructure>,
    /// K_r and M_r on q = [η_1, …, η_S, u_B] (one pattern; damping and friction empty). Its
    /// `dofs` numbers the reduced coordinates as pseudo-nodes of three equations each, so
    /// only the equation count is meaningful.
    pub reduced: SystemMatrices,
    /// Seconds: the substructures' modes, their constraint modes and residual vectors, the
    /// reduced matrices.
    pub seconds: [f64; 3],
    /// Whether the substructures' shapes were kept (for [`Self::expand`]).
    pub shapes_kept: bool,
}

impl Substructure {
    /// Generalised coordinates: its modes and residual vectors.
    pub fn coordinates(&self) -> usize {
        self.modes.len() + self.residual_count
    }
}

impl CraigBampton {
    /// Reduces `system`: `substructure[e]` is the substructure of equation e, `None` for an
    /// interface equation; `settings.max_frequency_hz` is the interior modes' cutoff, and
    /// `residual_depth` Krylov blocks of residual vectors of the interface's inertia loads
    /// join each substructure's modes (0 for the classical reduction). Errors when two
    /// substructures' interiors are coupled directly. Without `keep_shapes` the substructures'
    /// modes, residual vectors and constraint modes are dropped once reduced (the reduced
    /// problem alone, for models whose shapes do not fit in memory). The symmetric `extras`
    /// (of the component's size: a damping matrix, the mass of a part) are projected on each
    /// substructure's coordinates as well ([`Self::project_extra`]). `progress` hears each
    /// finished substructure.
    pub fn new(
        system: &SystemMatrices,
        substructure: &[Option<usize>],
        settings: &RealModeSettings,
        residual_depth: usize,
        keep_shapes: bool,
        extras: &[&SparseColMat<usize, f64>],
        progress: &mut dyn FnMut(SubstructureProgress),
    ) -> Result<CraigBampton, EigenError> {
        let n = system.size();
        if substructure.len() != n {
            return Err(EigenError::Input(
                "one substructure entry per equation is needed".into(),
            ));
        }
        if let Some(a) = extras.iter().find(|a| a.nrows() != n || a.ncols() != n) {
            return Err(EigenError::Input(format!(
                "an extra matrix is {} × {}, the component has {n} equations",
                a.nrows(),
                a.ncols()
            )));
        }
        if let Some((i, j)) =
            coupling_across(&[&system.stiffness, &system.mass], |e| substructure[e])
        {
            return Err(EigenError::Input(format!(
                "substructures {} and {} are coupled without an interface (equations {i} and {j})",
                substructure[i].unwrap_or_default(),
                substructure[j].unwrap_or_default()
            )));
        }
        let count = substructure
            .iter()
            .flatten()
            .map(|&s| s + 1)
            .max()
            .unwrap_or(0);
        let interface: Vec<usize> = (0..n).filter(|&e| substructure[e].is_none()).collect();
        let mut interface_position = vec![usize::MAX; n];
        for (p, &e) in interface.iter().enumerate() {
            interface_position[e] = p;
        }
        let start = Instant::now();
        let mut seconds = [0.0; 3];
        let mut substructures: Vec<Substructure> = Vec::with_capacity(count);
        let mut templates: Vec<Template> = Vec::new();
        for s in 0..count {
            let keep: Vec<bool> = substructure.iter().map(|&x| x == Some(s)).collect();
            let equations: Vec<usize> = (0..n).filter(|&e| keep[e]).collect();
            if equations.is_empty() {
                return Err(EigenError::Input(format!("substructure {s} is empty")));
            }
            let interior = sub_system(system, &keep);
            let (touched, columns) =
                interface_columns(system, &equations, &interface_position, s, substructure);
            let extra_parts = extras
                .iter()
                .map(|a| extra_part(a, &equations, &touched, &interface, &interface_position))
                .collect::<Result<Vec<ExtraPart>, EigenError>>()?;
            let reduced = match templates
                .iter()
                .find(|t| t.matches(&interior, &columns, &extra_parts))
            {
                Some(t) => Substructure {
                    equations,
                    interface: touched,
                    copy_of: Some(t.substructure),
                    ..substructures[t.substructure].clone()
                },
                None => {
                    let (k_ib, m_ib) = dense_columns(equations.len(), &columns);
                    let mut reduced = reduce(
                        &interior,
                        k_ib,
                        m_ib,
                        settings,
                        residual_depth,
                        &extra_parts,
                        &mut seconds,
                    )?;
                    if !keep_shapes {
                        reduced.modes.shapes = Mat::zeros(0, 0);
                        reduced.residual = Mat::zeros(0, 0);
                        reduced.constraint_modes = Mat::zeros(0, 0);
                    }
                    templates.push(Template {
                        substructure: s,
                        stiffness: interior.stiffness,
                        mass: interior.mass,
                        columns,
                        extras: extra_parts,
                    });
                    Substructure {
                        equations,
                        interface: touched,
                        ..reduced
                    }
                }
            };
            progress(SubstructureProgress {
                done: s + 1,
                total: count,
                equations: reduced.equations.len(),
                modes: reduced.modes.len(),
                copy_of: reduced.copy_of,
                elapsed_seconds: start.elapsed().as_secs_f64(),
            });
            substructures.push(reduced);
        }
        let t = Instant::now();
        let reduced = reduced_system(system, &interface, &interface_position, &substructures);
        seconds[2] += t.elapsed().as_secs_f64();
        Ok(CraigBampton {
            interface,
            substructures,
            reduced,
            seconds,
            shapes_kept: keep_shapes,
        })
    }

    /// The reduced problem's modes to `settings.max_frequency_hz`: by the Sturm-checked
    /// Lanczos (`progress` hears each of its shifts), or for a reduced problem of at most
    /// [`DENSE_REDUCED`] equations (where the modes sought can be most of the space) by the
    /// dense solver.
    pub fn reduced_modes(
        &self,
        settings: &RealModeSettings,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<RealModes, EigenError> {
        if self.size() <= DENSE_REDUCED {
            dense_modes(&self.reduced, settings.max_frequency_hz)
        } else {
            real_modes_with_progress(&self.reduced, settings, progress)
        }
    }

    /// Equations of the reduced problem, Σ m_s + |B|.
    pub fn size(&self) -> usize {
        self.reduced.size()
    }

    /// The physical vectors (component equations × columns) of reduced vectors `q`; an error
    /// when the shapes were not kept.
    pub fn expand(&self, q: MatRef<'_, f64>) -> Result<Mat<f64>, EigenError> {
        if !self.shapes_kept {
            return Err(EigenError::Input(
                "the substructures' shapes were not kept: physical vectors cannot be formed".into(),
            ));
        }
        let n = self
            .substructures
            .iter()
            .map(|s| s.equations.len())
            .sum::<usize>()
            + self.interface.len();
        let columns = q.ncols();
        let mut x = Mat::<f64>::zeros(n, columns);
        let interface_offset = self.size() - self.interface.len();
        for (p, &e) in self.interface.iter().enumerate() {
            for c in 0..columns {
                x[(e, c)] = q[(interface_offset + p, c)];
            }
        }
        let mut offset = 0;
        for s in &self.substructures {
            let (m, r) = (s.modes.len(), s.residual_count);
            let mut local = Mat::<f64>::zeros(s.equations.len(), columns);
            tall_times_add(
                local.as_mut(),
                s.modes.shapes.as_ref(),
                q.subrows(offset, m),
                1.0,
            );
            tall_times_add(
                local.as_mut(),
                s.residual.as_ref(),
                q.subrows(offset + m, r),
                1.0,
            );
            let u = Mat::<f64>::from_fn(s.interface.len(), columns, |i, c| {
                q[(interface_offset + s.interface[i], c)]
            });
            tall_times_add(local.as_mut(), s.constraint_modes.as_ref(), u.as_ref(), 1.0);
            for (i, &e) in s.equations.iter().enumerate() {
                for c in 0..columns {
                    x[(e, c)] = local[(i, c)];
                }
            }
            offset += m + r;
        }
        Ok(x)
    }

    /// Qᵀ A_r Q for the extra matrix `index` of [`Self::new`] without its interface–interface
    /// part A_BB (the caller's): Σ_s Q_sᵀ G_s Q_s, with G_s the substructure's block and Q_s
    /// the rows of `q` (reduced coordinates × columns) at its coordinates and interface
    /// equations.
    pub fn project_extra(&self, index: usize, q: MatRef<'_, f64>) -> Result<Mat<f64>, EigenError> {
        if q.nrows() != self.size() {
            return Err(EigenError::Input(format!(
                "{} rows given for {} reduced coordinates",
                q.nrows(),
                self.size()
            )));
        }
        let interface_offset = self.size() - self.interface.len();
        let mut out = Mat::<f64>::zeros(q.ncols(), q.ncols());
        let mut offset = 0;
        for s in &self.substructures {
            let block = s.extra_blocks.get(index).ok_or_else(|| {
                EigenError::Input(format!("no extra matrix {index} was projected"))
            })?;
            let v = s.coordinates();
            let rows: Vec<usize> = (offset..offset + v)
                .chain(s.interface.iter().map(|&p| interface_offset + p))
                .collect();
            let q_s = Mat::<f64>::from_fn(rows.len(), q.ncols(), |i, c| q[(rows[i], c)]);
            out += q_s.transpose() * (block * &q_s);
            offset += v;
        }
        Ok(out)
    }
}

/// The reduction of one substructure from its interior matrices and its interface columns
/// K_IB, M_IB; `equations` and `interface` are left empty for the caller.
fn reduce(
    interior: &SystemMatrices,
    k_ib: Mat<f64>,
    m_ib: Mat<f64>,
    settings: &RealModeSettings,
    residual_depth: usize,
    extras: &[ExtraPart],
    seconds: &mut [f64; 3],
) -> Result<Substructure, EigenError> {
    let t = Instant::now();
    let modes = if interior.size() <= DENSE_SUBSTRUCTURE {
        dense_modes(interior, settings.max_frequency_hz)?
    } else {
        real_modes(interior, settings)?
    };
    seconds[0] += t.elapsed().as_secs_f64();
    let t = Instant::now();
    let analysis = PencilAnalysis::new(&interior.stiffness, &interior.mass)?;
    let factor = analysis.factor(0.0)?;
    if factor.negative_pivots > 0 {
        return Err(EigenError::Input(
            "a substructure is not held by its interface: its fixed-interface stiffness is indefinite"
                .into(),
        ));
    }
    let mut psi = -&k_ib;
    factor.solve_in_place(psi.as_mut());
    // K_BI Ψ and Ψᵀ M_IB + M_BI Ψ + Ψᵀ M_II Ψ; each n_s × |B_s| block is dropped as soon as
    // it has been used (they dominate the memory of a large substructure).
    let condensed_stiffness = tall_transpose_times(k_ib.as_ref(), psi.as_ref());
    drop(k_ib);
    let m_psi = symmetric_matmat(&interior.mass, psi.as_ref());
    let psi_m_ib = tall_transpose_times(psi.as_ref(), m_ib.as_ref());
    let mut condensed_mass = tall_transpose_times(psi.as_ref(), m_psi.as_ref());
    condensed_mass += &psi_m_ib;
    condensed_mass += psi_m_ib.transpose();
    // The interior's inertia load from interface motion, M_IB + M_II Ψ: its response beyond
    // the kept modes is what the truncation misses.
    let mut inertia_load = m_ib;
    inertia_load += &m_psi;
    drop(m_psi);
    let residual = block_residual_vectors(
        interior,
        &factor,
        modes.shapes.as_ref(),
        inertia_load.as_ref(),
        residual_depth,
    );
    seconds[1] += t.elapsed().as_secs_f64();
    let t = Instant::now();
    // [Φ, X]ᵀ(M_IB + M_II Ψ) and [Φ, X]ᵀ K_II X.
    let on_basis = |b: &Mat<f64>| {
        stack(
            tall_transpose_times(modes.shapes.as_ref(), b.as_ref()),
            tall_transpose_times(residual.as_ref(), b.as_ref()),
        )
    };
    let coupling = on_basis(&inertia_load);
    drop(inertia_load);
    let residual_stiffness = on_basis(&symmetric_matmat(&interior.stiffness, residual.as_ref()));
    let basis = [modes.shapes.as_ref(), residual.as_ref(), psi.as_ref()];
    let extra_blocks = Arc::new(extras.iter().map(|e| e.block(basis)).collect());
    seconds[2] += t.elapsed().as_secs_f64();
    Ok(Substructure {
        equations: Vec::new(),
        residual_count: residual.ncols(),
        modes,
        residual,
        residual_stiffness,
        interface: Vec::new(),
        constraint_modes: psi,
        copy_of: None,
        coupling,
        condensed_stiffness,
        condensed_mass,
        extra_blocks,
    })
}

/// Reduced problems of at most this many equations are solved densely.
const DENSE_REDUCED: usize = 2000;

/// Substructures of at most this many equations get their modes from the dense solver (a
/// Lanczos run of blocks of 16 can exhaust so small a space).
const DENSE_SUBSTRUCTURE: usize = 800;

/// The modes below `max_frequency_hz` of a small system from the dense generalised solver,
/// each eigenvalue refined to the Rayleigh quotient φᵀKφ / φᵀMφ of its vector (the dense QR
/// is accurate to ~ε λ_max absolutely, ~1e−9 relative for the lowest modes of an FE pencil;
/// the quotient's error is quadratic in the vector's, Parlett §4.6), with their true
/// residuals; the count is exact, so the Sturm check holds by construction.
fn dense_modes(system: &SystemMatrices, max_frequency_hz: f64) -> Result<RealModes, EigenError> {
    let start = Instant::now();
    let (values, vectors) = generalized_symmetric(&system.stiffness, &system.mass)?;
    let upper = (2.0 * std::f64::consts::PI * max_frequency_hz).powi(2);
    // A margin, so that a mode whose refined eigenvalue crosses the cutoff is still seen.
    let candidates: Vec<usize> = (0..values.len())
        .filter(|&k| values[k] < upper * (1.0 + 1e-6))
        .collect();
    let n = system.size();
    let mut all = Mat::from_fn(n, candidates.len(), |i, c| vectors[(i, candidates[c])]);
    // The dense vectors are M-orthonormal only to ~ε κ(M) (1e−8 for a beam pencil); one
    // Cholesky QR in the M inner product, Φ ← Φ R⁻¹ with ΦᵀMΦ = RᵀR, brings them to
    // round-off, so that vectors deflated against them later lose no accuracy.
    let gram = tall_transpose_times(
        all.as_ref(),
        symmetric_matmat(&system.mass, all.as_ref()).as_ref(),
    );
    let p = gram.nrows();
    let gram = nalgebra::DMatrix::from_fn(p, p, |i, j| 0.5 * (gram[(i, j)] + gram[(j, i)]));
    if let Some(l) = gram.cholesky() {
        let r_inverse = l
            .l()
            .transpose()
            .try_inverse()
            .ok_or_else(|| EigenError::Input("dense modes: singular Gram matrix".into()))?;
        let r_inverse = Mat::<f64>::from_fn(p, p, |i, j| r_inverse[(i, j)]);
        let mut q = Mat::<f64>::zeros(n, p);
        tall_times_add(q.as_mut(), all.as_ref(), r_inverse.as_ref(), 1.0);
        all = q;
    }
    let (k_phi, m_phi) = (
        symmetric_matmat(&system.stiffness, all.as_ref()),
        symmetric_matmat(&system.mass, all.as_ref()),
    );
    let mut modes: Vec<(f64, usize, f64)> = (0..candidates.len())
        .map(|c| {
            let (x, kx, mx) = (column(&all, c), column(&k_phi, c), column(&m_phi, c));
            let l = dot(x, kx) / dot(x, mx);
            (l, c, relative_residual(x, mx, kx, l, 0.0).1)
        })
        .filter(|&(l, _, _)| l < upper)
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(RealModes {
        eigenvalues: modes.iter().map(|m| m.0).collect(),
        shapes: Mat::from_fn(n, modes.len(), |i, k| all[(i, modes[k].1)]),
        residuals: modes.iter().map(|m| m.2).collect(),
        sturm: SturmCheck {
            lower_shift: 0.0,
            upper_shift: upper,
            expected: modes.len(),
            found: modes.len(),
        },
        shifts: Vec::new(),
        factorization_seconds: 0.0,
        total_seconds: start.elapsed().as_secs_f64(),
        factor_nonzeros: 0,
    })
}

/// The rows of `top` above those of `bottom`.
fn stack(top: Mat<f64>, bottom: Mat<f64>) -> Mat<f64> {
    let split = top.nrows();
    Mat::from_fn(split + bottom.nrows(), top.ncols(), |i, j| {
        if i < split {
            top[(i, j)]
        } else {
            bottom[(i - split, j)]
        }
    })
}

/// The reduced K_r and M_r, one pattern, from each substructure's blocks.
fn reduced_system(
    system: &SystemMatrices,
    interface: &[usize],
    interface_position: &[usize],
    substructures: &[Substructure],
) -> SystemMatrices {
    let modal: usize = substructures.iter().map(Substructure::coordinates).sum();
    let b = interface.len();
    let size = modal + b;
    // The interface block, dense: K_BB and M_BB of the component plus the condensed parts.
    let (mut k_bb, mut m_bb) = (Mat::<f64>::zeros(b, b), Mat::<f64>::zeros(b, b));
    let (k, m) = (&system.stiffness, &system.mass);
    let (col_ptr, row_idx) = (k.symbolic().col_ptr(), k.symbolic().row_idx());
    for (pj, &j) in interface.iter().enumerate() {
        for p in col_ptr[j]..col_ptr[j + 1] {
            let pi = interface_position[row_idx[p]];
            if pi != usize::MAX {
                k_bb[(pi, pj)] += k.val()[p];
                m_bb[(pi, pj)] += m.val()[p];
            }
        }
    }
    for s in substructures {
        for (a, &pa) in s.interface.iter().enumerate() {
            for (c, &pc) in s.interface.iter().enumerate() {
                k_bb[(pa, pc)] += s.condensed_stiffness[(a, c)];
                m_bb[(pa, pc)] += s.condensed_mass[(a, c)];
            }
        }
    }
    // (row, column, k, m) of every stored entry, both triangles.
    let mut entries: Vec<(usize, usize, f64, f64)> = Vec::new();
    let mut offset = 0;
    for s in substructures {
        let (m, v) = (s.modes.len(), s.coordinates());
        // K on [Φ, X]: Λ, then the residual vectors' columns (and their transpose);
        // M: the identity, the basis being M-orthonormal.
        for i in 0..v {
            for j in 0..v {
                let k = match (i < m, j < m) {
                    (true, true) => {
                        if i == j {
                            s.modes.eigenvalues[i]
                        } else {
                            continue;
                        }
                    }
                    (_, false) => s.residual_stiffness[(i, j - m)],
                    (false, true) => s.residual_stiffness[(j, i - m)],
                };
                entries.push((offset + i, offset + j, k, if i == j { 1.0 } else { 0.0 }));
            }
        }
        for (c, &pc) in s.interface.iter().enumerate() {
            for i in 0..v {
                let value = s.coupling[(i, c)];
                entries.push((offset + i, modal + pc, 0.0, value));
                entries.push((modal + pc, offset + i, 0.0, value));
            }
        }
        offset += v;
    }
    for j in 0..b {
        for i in 0..b {
            let (kv, mv) = (
                0.5 * (k_bb[(i, j)] + k_bb[(j, i)]),
                0.5 * (m_bb[(i, j)] + m_bb[(j, i)]),
            );
            if kv != 0.0 || mv != 0.0 {
                entries.push((modal + i, modal + j, kv, mv));
            }
        }
    }
    let triplets = |value: fn(&(usize, usize, f64, f64)) -> f64| {
        let t: Vec<Triplet<usize, usize, f64>> = entries
            .iter()
            .map(|e| Triplet::new(e.0, e.1, value(e)))
            .collect();
        SparseColMat::try_new_from_triplets(size, size, &t).expect("valid reduced entries")
    };
    let stiffness = triplets(|e| e.2);
    let mass = triplets(|e| e.3);
    let empty = SparseColMat::try_new_from_triplets(size, size, &[]).expect("empty matrix");
    SystemMatrices {
        mass,
        damping: empty.clone(),
        stiffness,
        friction_stiffness: empty,
        dofs: pseudo_dofs(size),
    }
}

/// A numbering of `size` equations as pseudo-nodes of three, the surplus of the last fixed.
pub fn pseudo_dofs(size: usize) -> DofMap {
    let nodes = size.div_ceil(3);
    let fixed: Vec<usize> = (size..3 * nodes).collect();
    DofMap::new(&vec![NodeKind::Solid; nodes], &fixed)
}
