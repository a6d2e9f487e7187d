//! The size of the model a configuration describes, estimated from the configuration alone
//! (no mesh is built), so that a model that cannot fit in memory is refused with one line
//! naming its largest part instead of ending in an allocation abort or hours of meshing.
//!
//! Counts (estimates: 22 663 against 21 119 built equations at the defaults, 29 703 against
//! 33 611 for a 2.4 m solid track; `cli/tests/bad_config.rs` keeps them within 0.8–2×):
//! * a quadrilateral mesh of a section of area A and perimeter P at element size h has about
//!   A/h² + P/(2h) + 1 nodes;
//! * a wheel revolved over n_θ segments has n_θ × (section nodes) nodes; the axle about
//!   n_θ × (r_body/h + 1) × (axial stations) nodes;
//! * a rail graded from the fine length h_f at the wheelset by the factor g up to the coarse
//!   length h_c has, per half of length L/2, n_g = ln(h_c/h_f)/ln g growing elements covering
//!   h_f (gⁿ⁻¹ − 1)/(g − 1), the rest at h_c (`mesh::extrude::graded_stations`); plus one station
//!   per sleeper; 6 DOF per beam station, 3 per solid section node;
//! * each rigid sleeper 6 DOF; each support point two spring–dashpots.
//!
//! Memory: a hexahedral stiffness row holds about 81 non-zeros (27 nodes × 3), K and M each
//! 16 bytes per non-zero (value and row index), and assembly keeps the element triplets
//! (24 bytes each, 576 per hexahedron): about 10 kB per equation before factorisation.
//!
//! Time ([`solve_seconds`]): the real modes to extract are counted per component, the
//! wheelset's 57 below 2 700 Hz growing as f, the track's 32.5 per metre of track growing as
//! √f (measured: 57 and 392 for the 12 m beam track, 1 154 for a 36 m one, 88 for a 2.4 m
//! solid one, 119 and 496 at 5 400 Hz), each at most its equations. The constants of the
//! time model were calibrated on the reference machine, 2 cores of an AMD EPYC shared with
//! other jobs, 23 GiB, by cold runs (no mode cache) of `corrugation stability`:
//!
//! | model | equations built (estimated) | modes found (estimated) | measured | estimated |
//! |---|---|---|---|---|
//! | defaults (12 m beam track) | 21 119 (22 663) | 449 (447) | 16.2 s | 21.2 s |
//! | 2.4 m solid track | 33 611 (29 703) | 145 (135) | 18.9 s | 13.3 s |
//! | 36 m beam track | 22 319 (24 343) | 1 211 (1 227) | 243 s | 226 s |
//! | defaults, f_extract_hz = 3 600 | 21 119 (22 663) | 615 (666) | 30.2 s | 41.8 s |
//! | paper size: 60 m solid, substructured | 1 030 037 (588 587) | 1 767 to 1 500 Hz (1 828 to 2 250 Hz) | 23.5–50.8 min | 74 min |
//!
//! (the paper-size runs from docs/performance.md, on other machines). `tests/bad_config.rs`
//! `the_time_estimate_reproduces_its_calibration_runs` keeps the first four within 0.5–2× of
//! their measured times and the last under the default limit.

use std::fmt;

use crate::track::chn60::{chn60_outline, section_properties};
use crate::track::{RailMesh, RailModel, TrackParameters};
use crate::wheelset::WheelsetSpec;

/// Bytes per equation while the matrices are assembled (module documentation).
const BYTES_PER_EQUATION: f64 = 10_000.0;
/// Bytes per spring–dashpot of the model (two attachment points, a direction, two values).
const BYTES_PER_SPRING: f64 = 400.0;

/// The frequency of the mode counts below (Hz): the default component cut-off, 1.5 × 1 800.
const MODE_COUNT_REFERENCE_HZ: f64 = 2700.0;
/// Real modes of the wheelset below [`MODE_COUNT_REFERENCE_HZ`] (module documentation).
const WHEELSET_MODES: f64 = 57.0;
/// Exponent of the wheelset's mode count in the frequency: 1, the constant modal density of
/// a plate (the wheel webs; measured 57 → 119 modes from 2 700 to 5 400 Hz, 1.06).
const WHEELSET_MODE_EXPONENT: f64 = 1.0;
/// Real modes of the track per metre below [`MODE_COUNT_REFERENCE_HZ`].
const TRACK_MODES_PER_M: f64 = 32.5;
/// Exponent of the track's mode count in the frequency: ½, the bending waves of a beam,
/// N = (L/π)(ρAω²/EI)^¼ (the measured 392 → 496 of the 12 m beam track, 0.34, is held
/// down by its 872 equations).
const TRACK_MODE_EXPONENT: f64 = 0.5;
/// Residual vectors added to the Ritz basis (36 per component).
const RESIDUAL_VECTORS: f64 = 72.0;
/// [`solve_seconds`]: a, per equation.
const SECONDS_PER_EQUATION: f64 = 6e-5;
/// [`solve_seconds`]: b, per Lanczos vector and equation.
const SECONDS_PER_LANCZOS_VECTOR_EQUATION: f64 = 5e-7;
/// [`solve_seconds`]: m₀, Lanczos vectors before the first mode converges.
const STARTUP_VECTORS: f64 = 300.0;
/// [`solve_seconds`]: c, per equation and squared mode count.
const SECONDS_PER_LOCKED_PRODUCT: f64 = 9.3e-9;
/// [`solve_seconds`]: d, per equation and Ritz vector.
const SECONDS_PER_PROJECTION: f64 = 8e-7;
/// [`solve_seconds`]: e, per Ritz vector to the fourth.
const SECONDS_PER_DENSE_FOURTH: f64 = 5.5e-11;

/// What the estimate needs of a configuration (`StabilityConfig` converts into it).
#[derive(Debug, Clone, Copy)]
pub struct ModelDescription<'a> {
    /// Beam or solid rails.
    pub fidelity: RailModel,
    /// The wheelset's geometry and mesh.
    pub wheelset: &'a WheelsetSpec,
    /// The track.
    pub track: &'a TrackParameters,
    /// The rails' mesh.
    pub rail_mesh: &'a RailMesh,
    /// How the real modes are extracted.
    pub extraction: Extraction,
}

/// How the real modes are extracted, for the time estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Extraction {
    /// The wheelset's and the track's modes separately up to `component_hz`
    /// (f_extract × component_cutoff_factor), joined by Rayleigh–Ritz (component synthesis).
    Components {
        /// Highest component mode (Hz).
        component_hz: f64,
    },
    /// The track cut into `pieces` substructures, each reduced by its modes up to
    /// `component_hz`, then Lanczos on the wheelset and the reduced track together (estimated
    /// as the wheelset and one substructure's equations).
    Substructured {
        /// Highest fixed-interface mode of a substructure (Hz).
        component_hz: f64,
        /// Substructures along the track.
        pieces: f64,
    },
    /// Lanczos on the whole coupled model up to `extract_hz`.
    Whole {
        /// Highest mode (Hz).
        extract_hz: f64,
    },
}

/// The estimated size of a configuration's model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModelSizeEstimate {
    /// Nodes of the two wheels.
    pub wheel_nodes: f64,
    /// Nodes of the axle.
    pub axle_nodes: f64,
    /// Stations along each rail.
    pub rail_stations: f64,
    /// Equations of the two rails.
    pub rail_equations: f64,
    /// Sleepers.
    pub sleepers: f64,
    /// Support spring–dashpots (rail pads and ballast, both rails).
    pub support_springs: f64,
    /// All equations (DOF).
    pub equations: f64,
    /// Memory to assemble the matrices (bytes).
    pub assembly_bytes: f64,
    /// Real modes of the wheelset to extract ([`Extraction`]).
    pub wheelset_modes: f64,
    /// Real modes of the track to extract.
    pub track_modes: f64,
    /// Time to build and solve the model on the reference machine ([`solve_seconds`]) (s).
    pub solve_seconds: f64,
}

impl ModelSizeEstimate {
    /// The estimate for `config`; an error when a dimension makes it meaningless (checked by
    /// the configuration's own validation first): the wheel's outline or the axle's profile
    /// that cannot be drawn ([`crate::Error::Model`]).
    pub fn of<'a>(model: impl Into<ModelDescription<'a>>) -> crate::Result<ModelSizeEstimate> {
        let config = model.into();
        let ws = config.wheelset;
        let h = ws.element_size_m;
        let outline = ws.wheel.outline()?;
        let wheel_section_nodes = section_nodes(&outline, h);
        let wheel_nodes = 2.0 * ws.n_theta as f64 * wheel_section_nodes;
        let axle = ws.axle_profile()?;
        let axle_length = 2.0 * axle.last().map_or(0.0, |p| p.0);
        let axial_stations = axle_length / ws.axle_element_length_m + 2.0 * axle.len() as f64;
        let rings = 0.5 * ws.axle.body_diameter_m / h + 1.0;
        let axle_nodes = ws.n_theta as f64 * rings * axial_stations;

        let track = config.track;
        let mesh = config.rail_mesh;
        let sleepers = (track.track_length_m / track.sleeper_spacing_m).floor() + 1.0;
        let rail_stations =
            2.0 * graded_elements(
                0.5 * track.track_length_m,
                mesh.fine_length_m,
                mesh.coarse_length_m,
                mesh.growth,
            ) + sleepers
                + 1.0;
        let rail_equations = 2.0
            * rail_stations
            * match config.fidelity {
                RailModel::Beam => 6.0,
                RailModel::Solid => 3.0 * section_nodes(&chn60_outline(), mesh.section_element_m),
            };
        let support_springs = 2.0 * 2.0 * sleepers * track.support_points_per_sleeper as f64;
        let equations = 3.0 * (wheel_nodes + axle_nodes) + rail_equations + 6.0 * sleepers;
        let assembly_bytes = equations * BYTES_PER_EQUATION + support_springs * BYTES_PER_SPRING;
        let wheelset_equations = 3.0 * (wheel_nodes + axle_nodes);
        let track_equations = equations - wheelset_equations;
        let mode_hz = match config.extraction {
            Extraction::Components { component_hz }
            | Extraction::Substructured { component_hz, .. } => component_hz,
            Extraction::Whole { extract_hz } => extract_hz,
        };
        let wheelset_modes = (WHEELSET_MODES
            * (mode_hz / MODE_COUNT_REFERENCE_HZ).powf(WHEELSET_MODE_EXPONENT))
        .min(wheelset_equations);
        let track_modes = (TRACK_MODES_PER_M
            * track.track_length_m
            * (mode_hz / MODE_COUNT_REFERENCE_HZ).powf(TRACK_MODE_EXPONENT))
        .min(track_equations);
        let components = match config.extraction {
            Extraction::Components { .. } => vec![
                (1.0, wheelset_equations, wheelset_modes),
                (1.0, track_equations, track_modes),
            ],
            Extraction::Substructured { pieces, .. } => {
                let pieces = pieces.max(1.0);
                let piece_equations = track_equations / pieces;
                vec![
                    (pieces, piece_equations, track_modes / pieces),
                    (
                        1.0,
                        wheelset_equations + piece_equations,
                        wheelset_modes + track_modes,
                    ),
                ]
            }
            Extraction::Whole { .. } => vec![(1.0, equations, wheelset_modes + track_modes)],
        };
        let solve_seconds = solve_seconds(equations, &components, wheelset_modes + track_modes);
        Ok(ModelSizeEstimate {
            wheel_nodes,
            axle_nodes,
            rail_stations,
            rail_equations,
            sleepers,
            support_springs,
            equations,
            assembly_bytes,
            wheelset_modes,
            track_modes,
            solve_seconds,
        })
    }

    /// Refuses a model whose build and solve are estimated to take longer than
    /// `limit_seconds` (`[solver.lanczos] max_solve_seconds`), naming what makes it slow
    /// ([`crate::Error::ResourceLimit`]).
    pub fn check_time(&self, limit_seconds: f64) -> crate::Result<()> {
        if self.solve_seconds.is_finite() && self.solve_seconds <= limit_seconds {
            return Ok(());
        }
        Err(crate::Error::ResourceLimit(format!(
            "the analysis would take about {} (estimated from {} equations and {} real modes; \
             limit {}): raise [solver.lanczos] max_solve_seconds, or make the model smaller \
             ([track] track_length_m, the mesh sizes) or the mode count lower ([solver] \
             f_extract_hz, component_cutoff_factor)",
            format_seconds(self.solve_seconds),
            format_count(self.equations),
            format_count(self.wheelset_modes + self.track_modes),
            format_seconds(limit_seconds)
        )))
    }

    /// Refuses a model whose assembly would need more than `limit_bytes`, naming the part of
    /// the configuration that makes it large ([`crate::Error::ResourceLimit`]).
    pub fn check(&self, limit_bytes: f64) -> crate::Result<()> {
        if self.assembly_bytes.is_finite() && self.assembly_bytes <= limit_bytes {
            return Ok(());
        }
        let wheelset = 3.0 * (self.wheel_nodes + self.axle_nodes) * BYTES_PER_EQUATION;
        let rails = self.rail_equations * BYTES_PER_EQUATION;
        let supports = self.support_springs * BYTES_PER_SPRING;
        let culprit = if wheelset >= rails.max(supports) {
            "the wheelset ([wheelset] n_theta, element_size_m, axle_element_length_m, the \
             wheel's dimensions)"
        } else if rails >= supports {
            "the rails ([track] track_length_m, sleeper_spacing_m; [rail_mesh] fine_length_m, \
             growth, section_element_m)"
        } else {
            "the supports ([track] support_points_per_sleeper, sleeper_spacing_m)"
        };
        Err(crate::Error::ResourceLimit(format!(
            "the model is too large: about {} equations needing {} to assemble (limit {}), \
             most of it in {culprit}",
            format_count(self.equations),
            format_bytes(self.assembly_bytes),
            format_bytes(limit_bytes)
        )))
    }
}

/// Nodes of a quadrilateral mesh of the closed polygon `outline` at element size `h`.
fn section_nodes(outline: &[[f64; 2]], h: f64) -> f64 {
    let area = section_properties(outline).area_m2.abs();
    let perimeter: f64 = (0..outline.len())
        .map(|i| {
            let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum();
    area / (h * h) + perimeter / (2.0 * h) + 1.0
}

/// Elements over `extent` graded from `fine` by `growth` up to `coarse` (module documentation).
fn graded_elements(extent: f64, fine: f64, coarse: f64, growth: f64) -> f64 {
    if growth <= 1.0 || coarse <= fine {
        return (extent / fine).ceil();
    }
    let growing = ((coarse / fine).ln() / growth.ln()).ceil();
    let covered = fine * (growth.powf(growing) - 1.0) / (growth - 1.0);
    if covered >= extent {
        ((extent * (growth - 1.0) / fine + 1.0).ln() / growth.ln()).ceil()
    } else {
        growing + ((extent - covered) / coarse).ceil()
    }
}

/// The time to build and solve a model of `equations` equations whose real modes come from
/// the extractions `components` (how many alike, equations n and modes m of each) and are
/// `modes` in all.
///
/// T = a N + Σ (b n (m + m₀) + c n m²) + d N r + e r⁴ with r = modes + 72 residual vectors:
/// assembly and factorisations (a N); per extraction the Lanczos vectors, each one solve
/// with the factor and a reorthogonalisation (b n per vector, m₀ vectors spent before the
/// first converges), and the reorthogonalisation against the locked modes (c n m²); the
/// projection of the matrices on the r Ritz vectors and the Rayleigh–Ritz solve (d N r), and
/// the friction-free companion matrix of size 2r, diagonalised densely (e r⁴: an r³ solve whose
/// time grew as r⁴·⁸ from r = 521 to 1 283, as the matrices leave the cache and the low-rank
/// update falls back to the dense solve; r³ would underestimate the 36 m track threefold).
/// The constants are calibrated on the reference machine (module documentation).
pub fn solve_seconds(equations: f64, components: &[(f64, f64, f64)], modes: f64) -> f64 {
    let extraction: f64 = components
        .iter()
        .map(|&(count, n, m)| {
            count
                * (SECONDS_PER_LANCZOS_VECTOR_EQUATION * n * (m + STARTUP_VECTORS)
                    + SECONDS_PER_LOCKED_PRODUCT * n * m * m)
        })
        .sum();
    let ritz = modes + RESIDUAL_VECTORS;
    SECONDS_PER_EQUATION * equations
        + extraction
        + SECONDS_PER_PROJECTION * equations * ritz
        + SECONDS_PER_DENSE_FOURTH * ritz.powi(4)
}

/// `1.2 s`, `3.4 min`, `5.6 h`, `7.8e3 h`.
fn format_seconds(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.1} s")
    } else if seconds < 3600.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 3.6e7 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1e} h", seconds / 3600.0)
    }
}

impl fmt::Display for ModelSizeEstimate {
    /// The table of `stability --dry-run`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "model size (estimated from the configuration, src/stability/model_size.rs):"
        )?;
        writeln!(
            f,
            "  wheels {:.0} nodes, axle {:.0} nodes",
            self.wheel_nodes, self.axle_nodes
        )?;
        writeln!(
            f,
            "  rails {:.0} stations each, {:.0} equations",
            self.rail_stations, self.rail_equations
        )?;
        writeln!(
            f,
            "  sleepers {:.0}, support spring-dashpots {:.0}",
            self.sleepers, self.support_springs
        )?;
        writeln!(
            f,
            "  equations {:.0}, memory to assemble {:.0} MiB",
            self.equations,
            self.assembly_bytes / (1024.0 * 1024.0)
        )?;
        writeln!(
            f,
            "  real modes: wheelset {:.0}, track {:.0}",
            self.wheelset_modes, self.track_modes
        )?;
        writeln!(
            f,
            "  time to build and solve about {} (on the reference machine)",
            format_seconds(self.solve_seconds)
        )
    }
}

/// `12 345 678` for counts below 10¹², else `1.2e15`.
fn format_count(n: f64) -> String {
    if n < 1e12 {
        let digits = format!("{n:.0}");
        let mut out = String::new();
        for (i, c) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i).is_multiple_of(3) {
                out.push(' ');
            }
            out.push(c);
        }
        out
    } else {
        format!("{n:.1e}")
    }
}

/// Bytes as MiB, GiB or (beyond 10⁶ GiB) in powers of ten.
fn format_bytes(bytes: f64) -> String {
    let gib = bytes / (1024.0 * 1024.0 * 1024.0);
    if gib < 1.0 {
        format!("{:.0} MiB", bytes / (1024.0 * 1024.0))
    } else if gib < 1e6 {
        format!("{gib:.1} GiB")
    } else {
        format!("{gib:.1e} GiB")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::extrude::graded_stations;

    #[test]
    fn graded_element_count_matches_the_mesher() {
        for (extent, fine, coarse, growth) in [
            (6.0, 0.02, 0.3, 1.2),
            (6.0, 0.05, 0.05, 1.0),
            (0.5, 0.02, 0.3, 1.2),
            (30.0, 0.01, 0.5, 1.05),
        ] {
            let built = graded_stations(0.0, extent, 0.0, fine, coarse, growth).len() - 1;
            let estimate = graded_elements(extent, fine, coarse, growth);
            assert!(
                (estimate - built as f64).abs() <= 2.0,
                "{extent} m at {fine}–{coarse} m ×{growth}: {estimate} against {built}"
            );
        }
    }

    #[test]
    fn a_square_section_has_about_its_grid_of_nodes() {
        let square = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]];
        // A 10 × 10 grid has 121 nodes; the estimate 100 + 20 + 1.
        assert!((section_nodes(&square, 0.01) - 121.0).abs() < 1e-9);
    }

    #[test]
    fn counts_print_in_groups_and_sizes_in_binary_units() {
        assert_eq!(format_count(12_345_678.0), "12 345 678");
        assert_eq!(format_count(3e15), "3.0e15");
        assert_eq!(format_bytes(3.0 * 1024.0 * 1024.0 * 1024.0), "3.0 GiB");
    }
}
