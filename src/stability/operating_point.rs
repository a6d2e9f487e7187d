//! The operating point of the leading wheelset: per wheel the contact angle, traction
//! direction, saturation and (optionally) normal force; the friction coefficient and speed.
//! When the normal forces are not given they follow from the wheelset's equilibrium.

use serde::{Deserialize, Serialize};

use super::config::SuspensionForces;
use super::contact::WheelContactInput;

/// Standard gravity (m/s²).
pub const GRAVITY_M_S2: f64 = 9.80665;

/// One wheel's operating inputs; `normal_force_n` `None` means "from equilibrium".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelInput {
    /// Contact angle δ (deg).
    pub contact_angle_deg: f64,
    /// Traction angle α (deg).
    pub traction_angle_deg: f64,
    /// Lateral creep sign on the wheel (+1 toward the high rail).
    pub lateral_creep_sign: f64,
    /// Longitudinal creep sign on the wheel (+1 along +x).
    pub longitudinal_creep_sign: f64,
    /// Saturation (1 = saturated).
    pub saturation: f64,
    /// Normal force (N), or `None` to take it from equilibrium.
    pub normal_force_n: Option<f64>,
    /// Where the contact sits on the wheel profile (m from the tread datum, toward the field
    /// side), as the curving found it; `None` places it where one lateral displacement of the
    /// wheelset gives both contact angles ([`super::placement::ContactPlacement::place`]).
    #[serde(default)]
    pub wheel_position_m: Option<f64>,
}

/// The operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    /// The high wheel.
    pub high: WheelInput,
    /// The low wheel.
    pub low: WheelInput,
    /// Vehicle speed (m/s), for the corrugation wavelength v/f.
    pub speed_mps: f64,
}

impl OperatingPoint {
    /// The paper's Fig. 4 point: δ 37.02° (high) and 1.53° (low), lateral saturated creep
    /// (α = 0), at 70 km/h; both lateral creep forces on the wheels toward the high rail,
    /// the direction the curving kinematics give for a leading wheelset with a positive angle
    /// of attack (docs/vehicle.md); normal forces from equilibrium.
    pub fn paper_fig4() -> OperatingPoint {
        let wheel = |delta: f64| WheelInput {
            contact_angle_deg: delta,
            traction_angle_deg: 0.0,
            lateral_creep_sign: 1.0,
            longitudinal_creep_sign: 1.0,
            saturation: 1.0,
            normal_force_n: None,
            wheel_position_m: None,
        };
        OperatingPoint {
            high: wheel(37.02),
            low: wheel(1.53),
            speed_mps: 70.0 / 3.6,
        }
    }

    /// Checks the speed and that both normal forces or neither are given (the wheel inputs are
    /// checked with their contacts).
    pub fn validate(&self) -> Result<(), String> {
        if !(self.speed_mps.is_finite() && self.speed_mps >= 0.0) {
            return Err(format!(
                "speed must be finite and ≥ 0 m/s, got {}",
                self.speed_mps
            ));
        }
        if self.high.normal_force_n.is_some() != self.low.normal_force_n.is_some() {
            return Err(
                "give both normal forces (normal-force-high-n and normal-force-low-n) or \
                 neither (both from the wheelset's equilibrium), not one"
                    .into(),
            );
        }
        Ok(())
    }
}

/// One contact for the equilibrium: its (y, z) position relative to the axle centre (m), its
/// normal n, its creep direction t and its saturation s.
#[derive(Debug, Clone, Copy)]
pub struct ContactLever {
    /// (y, z) of the contact point relative to the axle centre (m).
    pub position_m: [f64; 2],
    /// Contact normal n (rail → wheel).
    pub normal: [f64; 3],
    /// Creep-force direction t on the wheel.
    pub creep_direction: [f64; 3],
    /// Saturation s.
    pub saturation: f64,
}

/// Normal forces (N_high, N_low) from the vertical force and roll-moment equilibrium of the
/// wheelset (mass `wheelset_mass_kg`) under the suspension forces, with the saturated creep
/// forces s μ N t included (Cui, Chen et al., §2: the suspension forces are held constant).
/// Contact j at lateral position y_j (m) and height z_j (m, relative to the axle centre)
/// carries N_j (n_j + s_j μ t_j); the axle boxes at ±b carry the suspension forces downward.
/// Solves  Σ_j N_j g_jz = F_vh + F_vl + m g  and
///         Σ_j N_j (y_j g_jz − z_j g_jy) = b (F_vh − F_vl) (roll moment about x),
/// with g_j = n_j + s_j μ t_j. The lateral balance is not imposed (the flange force adjusts it
/// in the vehicle); its residual is returned as the third value.
pub fn equilibrium_normal_forces(
    contacts: [ContactLever; 2],
    mu: f64,
    suspension: &SuspensionForces,
    wheelset_mass_kg: f64,
) -> Result<(f64, f64, f64), String> {
    let g: Vec<[f64; 3]> = contacts
        .iter()
        .map(|c| std::array::from_fn(|i| c.normal[i] + c.saturation * mu * c.creep_direction[i]))
        .collect();
    let vertical =
        suspension.vertical_high_n + suspension.vertical_low_n + wheelset_mass_kg * GRAVITY_M_S2;
    let moment =
        suspension.axle_box_half_span_m * (suspension.vertical_high_n - suspension.vertical_low_n);
    let row_moment =
        |j: usize| contacts[j].position_m[0] * g[j][2] - contacts[j].position_m[1] * g[j][1];
    let (a11, a12, a21, a22) = (g[0][2], g[1][2], row_moment(0), row_moment(1));
    let det = a11 * a22 - a12 * a21;
    if det.abs() < 1e-9 * (a11.abs() + a12.abs()) * (a21.abs() + a22.abs()) {
        return Err("the wheelset equilibrium is singular for these contact angles".into());
    }
    let n_high = (vertical * a22 - a12 * moment) / det;
    let n_low = (a11 * moment - a21 * vertical) / det;
    if !(n_high > 0.0 && n_low > 0.0) {
        return Err(format!("the wheelset equilibrium gives non-positive normal forces ({n_high:.0} N, {n_low:.0} N): give them explicitly"));
    }
    let lateral =
        n_high * g[0][1] + n_low * g[1][1] + suspension.lateral_high_n + suspension.lateral_low_n;
    Ok((n_high, n_low, lateral))
}

impl WheelInput {
    /// The contact input with normal force `n`.
    pub fn with_normal_force(&self, n: f64) -> WheelContactInput {
        WheelContactInput {
            contact_angle_deg: self.contact_angle_deg,
            normal_force_n: n,
            traction_angle_deg: self.traction_angle_deg,
            lateral_creep_sign: self.lateral_creep_sign,
            longitudinal_creep_sign: self.longitudinal_creep_sign,
            saturation: self.saturation,
        }
    }
}
