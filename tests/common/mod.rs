//! Shared by the integration tests: the small model (2.4 m of track, a 16-segment wheelset,
//! the band to 1 kHz; a few seconds per solve).

#![allow(dead_code)]

use corrugation::stability::StabilityConfig;

pub mod generated_section;

/// The small model's configuration file.
pub const SMALL_CONFIG: &str = "\
[track]
track_length_m = 2.4
[rail_mesh]
fine_length_m = 0.05
coarse_length_m = 0.15
[wheelset]
n_theta = 16
element_size_m = 0.04
axle_element_length_m = 0.1
[solver]
f_max_hz = 1000.0
f_extract_hz = 1500.0
";

/// The small model's configuration; `solver_lines` are appended to its `[solver]` table.
pub fn small_config(solver_lines: &str) -> StabilityConfig {
    StabilityConfig::from_toml_str(&format!("{SMALL_CONFIG}{solver_lines}"))
        .expect("valid configuration")
}

/// det J at the eight corners of a trilinear hexahedron (C3D8 order): the triple product of
/// ∂x/∂ξ, ∂x/∂η, ∂x/∂ζ evaluated at each corner.
pub fn hex_corner_jacobians(c: &[[f64; 3]; 8]) -> [f64; 8] {
    const XI: [[f64; 3]; 8] = [
        [-1., -1., -1.],
        [1., -1., -1.],
        [1., 1., -1.],
        [-1., 1., -1.],
        [-1., -1., 1.],
        [1., -1., 1.],
        [1., 1., 1.],
        [-1., 1., 1.],
    ];
    std::array::from_fn(|corner| {
        let x = XI[corner];
        let mut j = [[0.0; 3]; 3];
        for (a, xa) in XI.iter().enumerate() {
            let d = [
                xa[0] * (1. + xa[1] * x[1]) * (1. + xa[2] * x[2]) / 8.,
                xa[1] * (1. + xa[0] * x[0]) * (1. + xa[2] * x[2]) / 8.,
                xa[2] * (1. + xa[0] * x[0]) * (1. + xa[1] * x[1]) / 8.,
            ];
            for (row, dr) in j.iter_mut().zip(d) {
                for (v, xc) in row.iter_mut().zip(c[a]) {
                    *v += dr * xc;
                }
            }
        }
        j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
            - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
            + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
    })
}
