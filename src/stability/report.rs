//! What a stability analysis reports (JSON keys are a contract: docs/contracts.md §7): the report of
//! one operating point, its modes in the band with their energy shares, the solver's summary
//! (with the component mode synthesis' and the substructuring's), and the coupling diagnostic
//! of the least-damped mode. The engine that fills them is [`super::analysis`].

use std::collections::BTreeMap;

use faer::c64;
use serde::Serialize;

use super::config::{RealModeMethod, StabilityConfig};
use super::contact::WheelContact;
use super::model::NormalForceSource;
use super::operating_point::OperatingPoint;

/// Energy shares of the four components (they sum to 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shares {
    /// Both wheels and the axle.
    pub wheelset: f64,
    /// The high rail.
    pub high_rail: f64,
    /// The low rail.
    pub low_rail: f64,
    /// All sleepers.
    pub sleepers: f64,
}

/// One mode in the reporting band.
#[derive(Debug, Clone, Serialize)]
pub struct ModeReport {
    /// f = Im λ / 2π (Hz).
    pub frequency_hz: f64,
    /// ξ = −2 Re λ / |Im λ|.
    pub damping_ratio: f64,
    /// ξ below the threshold (−1e−6).
    pub unstable: bool,
    /// Energy shares (every mode of a [`ShareScope::AllModes`] report; the unstable and the
    /// least-damped modes of a [`ShareScope::UnstableAndLeastDamped`] one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shares: Option<Shares>,
    /// Finer shares: high wheel, low wheel, axle, high rail, low rail, sleepers (empty when
    /// `shares` is None).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub component_shares: BTreeMap<String, f64>,
    /// Corrugation wavelength v/f (m).
    pub wavelength_m: f64,
    /// Eigenvalue λ = (re, im) (1/s).
    pub eigenvalue: [f64; 2],
}

/// Model size and solver statistics.
#[derive(Debug, Clone, Serialize)]
pub struct SolveSummary {
    /// Nodes.
    pub nodes: usize,
    /// Hexahedra.
    pub hexahedra: usize,
    /// Beams.
    pub beams: usize,
    /// Free DOFs.
    pub dof: usize,
    /// Real modes kept (all below f_extract).
    pub real_modes: usize,
    /// Residual modes beside them: the static flexibility of the truncated modes at the
    /// contacts (unit loads in x, y, z at the wheel and rail contact points, and at every DOF
    /// of the nodes the contacts are tied to).
    pub residual_modes: usize,
    /// Modes the Sturm count found in the interval.
    pub sturm_count: usize,
    /// Largest real-mode residual.
    pub worst_residual: f64,
    /// Shifts of the Lanczos extraction.
    pub shifts: usize,
    /// Worst relative residual of the complex (companion) solve.
    pub complex_residual: f64,
    /// How the complex modes were found: the low-rank update of the friction-free companion
    /// (its Aberth sweeps and deflated poles) or a dense solve (and why).
    pub complex_solver: String,
    /// How the real modes were found: "component_synthesis", "lanczos" or "substructured".
    pub real_mode_method: RealModeMethod,
    /// The component mode synthesis, when used.
    pub synthesis: Option<SynthesisSummary>,
    /// The track's substructuring, when used.
    pub substructures: Option<SubstructureSummary>,
    /// Wall-clock seconds: build, assembly, real modes, complex modes.
    pub seconds: BTreeMap<String, f64>,
}

/// The report of one stability analysis (JSON keys are a contract: docs/contracts.md §7).
#[derive(Debug, Clone, Serialize)]
pub struct StabilityReport {
    /// Modes in [f_min, f_max], by frequency.
    pub modes: Vec<ModeReport>,
    /// Number of unstable modes in the band.
    pub n_unstable: usize,
    /// Least ξ in the band.
    pub min_damping_ratio: f64,
    /// Frequency of the least-damped mode (Hz).
    pub frequency_at_min_hz: f64,
    /// v / f at the least-damped mode (m).
    pub wavelength_at_min_m: f64,
    /// Low-rail share of the least-damped mode.
    pub low_rail_share_at_min: f64,
    /// High-rail share of the least-damped mode.
    pub high_rail_share_at_min: f64,
    /// The two contacts (high, low) as linearised.
    pub contacts: [WheelContact; 2],
    /// Where the normal forces came from.
    pub normal_force_source: NormalForceSource,
    /// Lateral/vertical offsets (m) between the meshed wheel and rail contact points.
    pub contact_point_gaps_m: [[f64; 2]; 2],
    /// The operating point.
    pub operating_point: OperatingPoint,
    /// The configuration (parameters and solver settings).
    pub config: StabilityConfig,
    /// Model size and solver statistics.
    pub solve: SolveSummary,
    /// Where the solver is not sure.
    pub warnings: Vec<String>,
    /// The coupling diagnostic of the least-damped mode at both contacts
    /// ([`super::coupling`]); `None` when the band holds no mode.
    pub coupling: Option<CouplingReport>,
    /// Complex mode shapes (over the equations) of the unstable modes, by index into `modes`;
    /// not serialised (see [`crate::stability::vtk`]).
    #[serde(skip)]
    pub unstable_shapes: Vec<(usize, Vec<c64>)>,
}

/// Which modes of a report carry energy shares (and so need their eigenvectors).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShareScope {
    /// Every mode in the band: the stability report of the CLI and the library route of `run`.
    AllModes,
    /// The unstable modes and the least-damped one: what the FMU's outputs and a sweep's rows
    /// carry. A low-rank re-analysis then needs the eigenvectors of those modes only, and the
    /// report holds no physical mode shapes (`unstable_shapes` is empty).
    UnstableAndLeastDamped,
}

/// The coupling diagnostic of one contact (JSON keys `c`, `window_min`, `window_max`,
/// `inside`: docs/contracts.md §7; the others are extras).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactCoupling {
    /// c = Re[(−u_z)/(−f u_y)] at the wheel's contact point: motion into the rail over axial
    /// motion toward the track centre (the flange side).
    pub c: f64,
    /// Lower edge of the instability window (tan of the smaller of δ and δ − σβ).
    pub window_min: f64,
    /// Upper edge of the window (below `window_min` when the window wraps through ±∞).
    pub window_max: f64,
    /// c lies inside the window: the two-mode reduction allows flutter of this mode.
    pub inside: bool,
    /// Im[(−u_z)/(−f u_y)] (0 for a standing mode shape); `None` when only c is known.
    pub c_imaginary: Option<f64>,
    /// The same ratio for the relative displacement wheel − rail at the contact.
    pub relative_c: Option<f64>,
    /// dc/da along the tread, a toward the field side (1/m).
    pub dc_da_per_m: Option<f64>,
    /// The axial shift of the contact toward the field side (m; negative: toward the flange)
    /// that brings c to the nearest window edge, linearised with `dc_da_per_m` (equivalently
    /// the web hinge shifted the other way).
    pub shift_to_edge_m: Option<f64>,
}

/// The coupling diagnostic of the least-damped mode (JSON `coupling`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CouplingReport {
    /// The high wheel's contact.
    pub high: ContactCoupling,
    /// The low wheel's contact.
    pub low: ContactCoupling,
    /// Frequency of the mode the diagnostic is of (Hz).
    pub frequency_hz: f64,
    /// Its damping ratio ξ.
    pub damping_ratio: f64,
}

/// What the synthesis did, for the report.
#[derive(Debug, Clone, Serialize)]
pub struct SynthesisSummary {
    /// Per component ("wheelset", "track"): equations, modes kept, residual vectors, whether
    /// the modes came from the cache, seconds.
    pub components: Vec<ComponentSummary>,
    /// Size of the Rayleigh–Ritz problem.
    pub ritz_size: usize,
}

/// One component of the synthesis.
#[derive(Debug, Clone, Serialize)]
pub struct ComponentSummary {
    /// "wheelset" or "track".
    pub name: String,
    /// Equations of the component.
    pub equations: usize,
    /// Component modes kept (to cutoff).
    pub modes: usize,
    /// Residual vectors added.
    pub residual_vectors: usize,
    /// Modes read from the verified cache.
    pub from_cache: bool,
    /// Seconds for the component's modes.
    pub seconds: f64,
}

/// What the substructuring did, for the report.
#[derive(Debug, Clone, Serialize)]
pub struct SubstructureSummary {
    /// Substructures of the track.
    pub substructures: usize,
    /// Of them, how many re-used an identical one's reduction.
    pub reused: usize,
    /// Track equations kept whole (cuts and contacts).
    pub kept_track_equations: usize,
    /// Fixed-interface modes, all substructures.
    pub fixed_interface_modes: usize,
    /// Residual vectors of the interface loads, all substructures.
    pub residual_vectors: usize,
    /// Equations of the reduced model (wheelset + the track's reduced coordinates).
    pub reduced_equations: usize,
    /// Nonzeros of the reduced model's LDLᵀ factor.
    pub reduced_factor_nonzeros: usize,
    /// Seconds: substructure modes, constraint modes and residual vectors, reduced matrices,
    /// the reduced model's assembly, its Lanczos, the whole model's Sturm count, the residual
    /// modes.
    pub seconds: BTreeMap<String, f64>,
}
