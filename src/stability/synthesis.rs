//! Real modes of the wheelset–track model by component mode synthesis
//! ([`crate::eigen::synthesis`]): the wheelset and the track are joined only by the two
//! contact springs, so each is solved alone — its modes do not depend on the operating point
//! and are cached on disk — and the coupled modes follow from a small Rayleigh–Ritz problem on
//! the component modes plus the residual vectors of unit loads at the four contact points
//! (three directions each, four Krylov blocks) and at every DOF of the nodes the contacts are
//! tied to (one block). The Ritz vectors above f_extract leave behind the residual modes of
//! the same loads ([`crate::eigen::residual_modes`]): the contacts' static flexibility, kept
//! beside the modes so that a changed contact spring, or a contact point moved within its
//! nodes, projects exactly at zero frequency.

use std::time::Instant;

use faer::Mat;

use super::config::StabilityConfig;
use super::model::StabilityModel;
pub use super::report::{ComponentSummary, SynthesisSummary};
use crate::eigen::residual_modes::{residual_vectors, ResidualLoad, ResidualModes};
use crate::eigen::synthesis::{
    coupling_across, sub_system, synthesize_with_residual_modes, ComponentBasis,
};
use crate::eigen::{mode_cache, real_modes_with_progress, Progress, RealModeSettings, RealModes};
use crate::error::ResultExt;
use crate::fe::point::{relative_along, DofCombination};
use crate::fe::SystemMatrices;
use crate::wheelset::{AXLE_GROUP, HIGH_WHEEL_GROUP, LOW_WHEEL_GROUP};
use crate::Error;

/// Krylov blocks of residual vectors per contact load: the static flexibility and three
/// dynamic corrections (docs/numerics.md: one block left 4e−4 in ξ, four leave 6e−7).
const RESIDUAL_DEPTH: usize = 4;

/// Krylov blocks of the coupled residual modes (of the Ritz vectors above f_extract) per
/// contact load.
pub const RESIDUAL_MODE_DEPTH: usize = 2;

/// Krylov blocks of the components' residual vectors per unit load at a DOF of a contact's
/// nodes: the static response and one dynamic correction (with the static one alone, the
/// heavily damped track modes, ξ 2–4, differed from the whole-model Lanczos by 2.8e−6 in f on
/// the small test model; with two, 2.2e−7, as without these loads).
const NODE_RESIDUAL_DEPTH: usize = 2;

/// Krylov blocks of the coupled residual modes per unit load at a DOF of a contact's nodes:
/// the static flexibility, which makes a contact point moved within its nodes exact at zero
/// frequency.
pub const NODE_RESIDUAL_MODE_DEPTH: usize = 1;

/// The coupled model's real modes to `config.solver.f_extract_hz` by synthesis, and the
/// residual modes of the contact loads; `system` is the assembled coupled model of `built`.
///
/// Errors: the eigen solvers' [`Error::Eigen`] (a component's in the context "wheelset
/// modes", "track residual vectors", …), [`Error::InvalidInput`] when more than the contact
/// springs join wheelset and track, [`Error::Solver`] when the uncoupled model's equations
/// differ from the coupled one's.
pub fn synthesized_modes(
    built: &StabilityModel,
    system: &SystemMatrices,
    config: &StabilityConfig,
    progress: &mut dyn FnMut(Progress),
) -> crate::Result<(RealModes, ResidualModes, SynthesisSummary)> {
    let mut uncoupled = built.model.clone();
    let mut contact_springs = built.contact_springs;
    contact_springs.sort_unstable();
    for &i in contact_springs.iter().rev() {
        uncoupled.springs.remove(i);
    }
    let free = uncoupled.assemble()?;
    if free.size() != system.size() {
        return Err(Error::Solver(
            "the uncoupled model numbers its equations differently".into(),
        ));
    }
    let in_wheelset = wheelset_equations(built, &free);
    check_uncoupled(&free, &in_wheelset)?;
    let cutoff_hz = config.solver.f_extract_hz * config.solver.component_cutoff_factor;
    let settings = RealModeSettings {
        max_frequency_hz: cutoff_hz,
        ..config.solver.lanczos.clone()
    };
    let omega_cut = 2.0 * std::f64::consts::PI * cutoff_hz;
    // Near-static (1 % of the cutoff frequency), only to keep the free wheelset regular.
    let static_shift = -1e-4 * omega_cut * omega_cut;
    let loads = contact_loads(built, &free, RESIDUAL_DEPTH, NODE_RESIDUAL_DEPTH);
    let cache_dir = config
        .solver
        .component_cache
        .then(mode_cache::default_cache_dir)
        .flatten();
    let mut bases = Vec::new();
    // Progress counts across the components: modes found so far of those known so far.
    let start = Instant::now();
    let mut modes_before = 0;
    let mut summaries = Vec::new();
    for (name, wanted) in [("wheelset", true), ("track", false)] {
        let t = Instant::now();
        let keep: Vec<bool> = in_wheelset.iter().map(|&w| w == wanted).collect();
        let equations: Vec<usize> = (0..keep.len()).filter(|&e| keep[e]).collect();
        let component = sub_system(&free, &keep);
        let key = mode_cache::cache_key(&component, &settings);
        let cached = cache_dir
            .as_deref()
            .and_then(|dir| mode_cache::load(dir, &key, &component, settings.residual_tolerance));
        let from_cache = cached.is_some();
        let modes = match cached {
            Some(modes) => modes,
            None => {
                let mut cumulative = |p: Progress| {
                    progress(Progress {
                        stage: p.stage,
                        found: modes_before + p.found,
                        expected: modes_before + p.expected,
                        elapsed_seconds: start.elapsed().as_secs_f64(),
                    })
                };
                let modes = real_modes_with_progress(&component, &settings, &mut cumulative)
                    .with_context(|| format!("{name} modes"))?;
                if let Some(dir) = &cache_dir {
                    // A failed store only costs a recomputation next time.
                    let _ = mode_cache::store(dir, &key, &modes);
                }
                modes
            }
        };
        let local_loads: Vec<ResidualLoad> = loads
            .iter()
            .map(|load| ResidualLoad {
                vector: equations.iter().map(|&e| load.vector[e]).collect(),
                depth: load.depth,
            })
            .filter(|load| load.vector.iter().any(|&v| v != 0.0))
            .collect();
        let residual = residual_vectors(&component, &modes.shapes, &local_loads, static_shift)
            .with_context(|| format!("{name} residual vectors"))?;
        let (n, m, r) = (equations.len(), modes.len(), residual.ncols());
        modes_before += m;
        let vectors = Mat::from_fn(n, m + r, |i, k| {
            if k < m {
                modes.shapes[(i, k)]
            } else {
                residual[(i, k - m)]
            }
        });
        summaries.push(ComponentSummary {
            name: name.to_string(),
            equations: n,
            modes: m,
            residual_vectors: r,
            from_cache,
            seconds: t.elapsed().as_secs_f64(),
        });
        bases.push(ComponentBasis { equations, vectors });
    }
    let ritz_size = bases.iter().map(|b| b.vectors.ncols()).sum();
    let loads = contact_loads(built, system, RESIDUAL_MODE_DEPTH, NODE_RESIDUAL_MODE_DEPTH);
    let (modes, residual_modes) =
        synthesize_with_residual_modes(system, &bases, config.solver.f_extract_hz, &loads)?;
    Ok((
        modes,
        residual_modes,
        SynthesisSummary {
            components: summaries,
            ritz_size,
        },
    ))
}

/// Whether each equation belongs to the wheelset (its three groups) or the track.
pub fn wheelset_equations(built: &StabilityModel, system: &SystemMatrices) -> Vec<bool> {
    let names = built.model.group_names();
    let node_groups = built.model.node_groups();
    system
        .dofs
        .dof_of_equation()
        .iter()
        .map(|&d| {
            let group = names[node_groups[system.dofs.node_and_component(d).0]].as_str();
            [HIGH_WHEEL_GROUP, LOW_WHEEL_GROUP, AXLE_GROUP].contains(&group)
        })
        .collect()
}

/// Errors when anything but the contact springs joins wheelset and track.
fn check_uncoupled(free: &SystemMatrices, in_wheelset: &[bool]) -> crate::Result<()> {
    let matrices = [&free.stiffness, &free.mass, &free.damping];
    match coupling_across(&matrices, |e| Some(usize::from(in_wheelset[e]))) {
        Some(_) => Err(Error::InvalidInput(
            "the wheelset and the track are joined by more than the contact springs: use \
             solver.real_modes = \"lanczos\""
                .into(),
        )),
        None => Ok(()),
    }
}

/// The loads whose residual flexibility the basis carries: unit loads along x, y and z at the
/// wheel and rail points of both contacts, to `point_depth` Krylov blocks, and a unit load at
/// every DOF of the nodes each contact is tied to (its location on the mesh), to `node_depth`
/// blocks, so that a contact point moved within them (a new contact angle) is statically
/// exact too.
/// Equation vectors; each touches one component only.
pub fn contact_loads(
    built: &StabilityModel,
    system: &SystemMatrices,
    point_depth: usize,
    node_depth: usize,
) -> Vec<ResidualLoad> {
    let unit_load = |combination: DofCombination| {
        let mut load = vec![0.0; system.size()];
        for (dof, w) in combination {
            if let Some(eq) = system.dofs.equation(dof) {
                load[eq] += w;
            }
        }
        load
    };
    let mut loads = Vec::new();
    for coupling in &built.model.friction_couplings {
        for point in [Some(&coupling.normal_a), coupling.normal_b.as_ref()]
            .into_iter()
            .flatten()
        {
            for axis in 0..3 {
                let mut direction = [0.0; 3];
                direction[axis] = 1.0;
                loads.push(ResidualLoad {
                    vector: unit_load(relative_along(point, None, direction)),
                    depth: point_depth,
                });
            }
        }
    }
    let layout = built.model.layout_ref();
    for &node in built.contact_nodes.iter().flatten() {
        for dof in (0..6).map_while(|c| layout.dof(node, c)) {
            if system.dofs.equation(dof).is_some() {
                loads.push(ResidualLoad {
                    vector: unit_load(vec![(dof, 1.0)]),
                    depth: node_depth,
                });
            }
        }
    }
    loads
}
