//! Energy shares of the components in a complex mode: the kinetic-energy distribution
//! e_c = Re(φ_cᴴ (Mφ)_c) / Re(φᴴ M φ) over the equations of c's nodes, computed in modal
//! coordinates from the component mass matrices B_g = Φ_gᵀ (MΦ)_g, and the report row of a
//! mode. M couples no two of wheelset, rails and sleepers (consistent masses stay inside their
//! elements), so those shares are exact; the split of the wheelset into wheels and axle
//! attributes the wheel-seat nodes (shared by both) to the wheels.

use std::collections::BTreeMap;

use faer::{c64, Mat};

use super::complex_solve::BandMode;
use super::model::StabilityModel;
use super::report::{ModeReport, Shares};
use crate::fe::SystemMatrices;
use crate::wheelset::{AXLE_GROUP, HIGH_WHEEL_GROUP, LOW_WHEEL_GROUP};

/// The component name of every equation.
pub(super) fn share_groups(built: &StabilityModel, system: &SystemMatrices) -> Vec<usize> {
    let names = built.model.group_names();
    let node_groups = built.model.node_groups();
    let component = |g: usize| -> usize {
        match names[g].as_str() {
            HIGH_WHEEL_GROUP => 0,
            LOW_WHEEL_GROUP => 1,
            AXLE_GROUP => 2,
            "high rail" => 3,
            "low rail" => 4,
            _ => 5,
        }
    };
    system
        .dofs
        .dof_of_equation()
        .iter()
        .map(|&d| component(node_groups[system.dofs.node_and_component(d).0]))
        .collect()
}

const COMPONENTS: [&str; 6] = [
    "high wheel",
    "low wheel",
    "axle",
    "high rail",
    "low rail",
    "sleepers",
];

/// B_g = Φ_gᵀ (MΦ)_g for every component g of `groups`.
pub(super) fn component_mass_matrices(
    phi: &Mat<f64>,
    mass_phi: &Mat<f64>,
    groups: &[usize],
) -> Vec<Mat<f64>> {
    (0..COMPONENTS.len())
        .map(|g| {
            let rows: Vec<usize> = (0..groups.len()).filter(|&i| groups[i] == g).collect();
            let pick = |a: &Mat<f64>| Mat::from_fn(rows.len(), a.ncols(), |r, k| a[(rows[r], k)]);
            pick(phi).transpose() * pick(mass_phi)
        })
        .collect()
}

/// Kinetic energy Re(qᴴ B_g q) = q_reᵀ B_g q_re + q_imᵀ B_g q_im of every component in every
/// mode of modal coordinates q (B_g real), by matrix products over all modes at once.
pub(super) fn component_energies(component_mass: &[Mat<f64>], modes: &[&[c64]]) -> Vec<[f64; 6]> {
    let size = component_mass.first().map_or(0, |b| b.nrows());
    let q_re = Mat::from_fn(size, modes.len(), |i, k| modes[k][i].re);
    let q_im = Mat::from_fn(size, modes.len(), |i, k| modes[k][i].im);
    let mut energies = vec![[0.0; 6]; modes.len()];
    for (g, b) in component_mass.iter().enumerate() {
        let (b_re, b_im) = (b * &q_re, b * &q_im);
        for (k, energy) in energies.iter_mut().enumerate() {
            energy[g] = (0..size)
                .map(|i| q_re[(i, k)] * b_re[(i, k)] + q_im[(i, k)] * b_im[(i, k)])
                .sum();
        }
    }
    energies
}

pub(super) fn mode_report(
    mode: &BandMode,
    energy: Option<[f64; 6]>,
    speed_mps: f64,
    threshold: f64,
) -> ModeReport {
    let share = energy.map(|energy| {
        let total: f64 = energy.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        energy.map(|e| e / total)
    });
    ModeReport {
        frequency_hz: mode.frequency_hz,
        damping_ratio: mode.damping_ratio,
        unstable: mode.damping_ratio < threshold,
        shares: share.map(|share| Shares {
            wheelset: share[0] + share[1] + share[2],
            high_rail: share[3],
            low_rail: share[4],
            sleepers: share[5],
        }),
        component_shares: share.map_or_else(BTreeMap::new, |share| {
            COMPONENTS
                .iter()
                .zip(share)
                .map(|(c, s)| (c.to_string(), s))
                .collect()
        }),
        wavelength_m: if mode.frequency_hz > 0.0 {
            speed_mps / mode.frequency_hz
        } else {
            0.0
        },
        eigenvalue: [mode.eigenvalue.re, mode.eigenvalue.im],
    }
}
