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

use super::config::{Fidelity, StabilityConfig};
use crate::track::chn60::{chn60_outline, section_properties};

/// Bytes per equation while the matrices are assembled (module documentation).
const BYTES_PER_EQUATION: f64 = 10_000.0;
/// Bytes per spring–dashpot of the model (two attachment points, a direction, two values).
const BYTES_PER_SPRING: f64 = 400.0;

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
}

impl ModelSizeEstimate {
    /// The estimate for `config`; an error when a dimension makes it meaningless (checked by
    /// the configuration's own validation first).
    pub fn of(config: &StabilityConfig) -> Result<ModelSizeEstimate, String> {
        let ws = &config.wheelset;
        let h = ws.element_size_m;
        let outline = ws.wheel.outline().map_err(|e| e.to_string())?;
        let wheel_section_nodes = section_nodes(&outline, h);
        let wheel_nodes = 2.0 * ws.n_theta as f64 * wheel_section_nodes;
        let axle = ws.axle_profile().map_err(|e| e.to_string())?;
        let axle_length = 2.0 * axle.last().map_or(0.0, |p| p.0);
        let axial_stations = axle_length / ws.axle_element_length_m + 2.0 * axle.len() as f64;
        let rings = 0.5 * ws.axle.body_diameter_m / h + 1.0;
        let axle_nodes = ws.n_theta as f64 * rings * axial_stations;

        let track = &config.track;
        let mesh = &config.rail_mesh;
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
                Fidelity::Beam => 6.0,
                Fidelity::Solid => 3.0 * section_nodes(&chn60_outline(), mesh.section_element_m),
            };
        let support_springs = 2.0 * 2.0 * sleepers * track.support_points_per_sleeper as f64;
        let equations = 3.0 * (wheel_nodes + axle_nodes) + rail_equations + 6.0 * sleepers;
        let assembly_bytes = equations * BYTES_PER_EQUATION + support_springs * BYTES_PER_SPRING;
        Ok(ModelSizeEstimate {
            wheel_nodes,
            axle_nodes,
            rail_stations,
            rail_equations,
            sleepers,
            support_springs,
            equations,
            assembly_bytes,
        })
    }

    /// Refuses a model whose assembly would need more than `limit_bytes`, naming the part of
    /// the configuration that makes it large.
    pub fn check(&self, limit_bytes: f64) -> Result<(), String> {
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
        Err(format!(
            "the model is too large: about {} equations needing {} to assemble (limit {}), \
             most of it in {culprit}",
            format_count(self.equations),
            format_bytes(self.assembly_bytes),
            format_bytes(limit_bytes)
        ))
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
