//! Curving safety and wear figures per wheel: Y/Q with the Nadal limit, the wear number Tγ and
//! the paper's friction work rate H.
//!
//! **Frame and signs.** Track axes (x forward, y toward the high rail, z normal to the track
//! plane, up; docs/contracts.md §3). On side σ (+1 high, −1 low) a contact with angle δ has the normal
//! n = (0, −σ sin δ, cos δ) from the rail into the wheel and the lateral tangent
//! t = (0, cos δ, σ sin δ) (see [`crate::wheelset`]); the force of the rail on the wheel is
//! f = N n + F_x e_x + F_y t. Following the usual derailment convention (Iwnicki (ed.),
//! *Handbook of Railway Vehicle Dynamics*, CRC 2006, the flange-climbing section; EN 14363,
//! guiding force Y and wheel force Q), per wheel
//!
//! - Y = the lateral force of the wheel on its rail in the track plane, positive toward that
//!   rail's **field side** (outward of the track): Y = −σ Σ f_y = Σ (N sin δ − σ F_y cos δ);
//! - Q = the force of the wheel on its rail normal to the track plane, positive downward:
//!   Q = Σ f_z = Σ (N cos δ + σ F_y sin δ);
//!
//! summed over every contact point of that wheel (tread and flange in two-point contact).
//!
//! **Nadal.** A wheel in flange contact whose creep force is saturated up the flange
//! (σ F_y = μN, the case of a positive angle of attack) is on the point of climbing when
//! Y/Q = (tan δ − μ)/(1 + μ tan δ) (Nadal, Annales des Mines 1896; Iwnicki; EN 14363 takes
//! its limit (Y/Q)_lim = 1.2 from δ = 70°, μ = 0.36). For δ = 70°, μ = 0.3 it is 1.34.
//!
//! At a single contact point the Y/Q above is (tan δ − f)/(1 + f tan δ) with f = σF_y/N and
//! |f| ≤ μ: it can never fall below the Nadal value *at its own contact angle*, and equals it
//! whenever the lateral creep is saturated up the flange. A margin to that value would only
//! restate the saturation. The limit is therefore taken at the steepest flange angle the wheel
//! profile offers, δ_max (where a climbing flange ends up; the angle behind the EN 14363
//! limit), or at the contact's own angle if that is steeper: the margin Nadal(δ_max, μ) − Y/Q
//! says how much lateral force the wheel can still take before it climbs.
//!
//! **Wear number** (Pearce & Sherratt, Wear 144 (1991) 343–351): Tγ = Σ (|F_x ξ| + |F_y η|)
//! over the wheel's points (N, energy dissipated per metre travelled). The spin term |M_z φ| is
//! not included: the creep laws here give forces only, no spin moment (spin, when enabled,
//! enters F_y).
//!
//! **Friction work rate** (the paper, after Brockley & Ko 1988): H = F·V with F = μN
//! (saturated creep) and V = ψ·v, ψ the wheelset's angle of attack (rad), v its forward speed
//! (m/s): H = μ N |ψ| v (W), N the wheel's total normal force.

use crate::geometry::Side;
use crate::profile::Profile;
use crate::wheelset::ContactState;

/// Nadal's flange-climbing limit (tan δ − μ)/(1 + μ tan δ) for contact angle
/// `contact_angle_rad` (δ) and friction coefficient `mu` (dimensionless).
pub fn nadal_limit(contact_angle_rad: f64, mu: f64) -> f64 {
    let t = contact_angle_rad.tan();
    (t - mu) / (1.0 + mu * t)
}

/// The steepest flange angle of a wheel profile (rad): the largest atan(−dz/ds) of its smooth
/// representation (side frame: z the radius increase, s toward the field side, so the flange
/// rises toward negative s). Flanks steeper than [`crate::profile::MAX_SLOPE`] (80°) are not
/// kept by the profile, so the result is at most 80°.
pub fn max_flange_angle(wheel: &Profile) -> f64 {
    let (s0, s1) = wheel.s_range();
    let n = (((s1 - s0) / 1e-4).ceil() as usize).max(1);
    (0..=n)
        .map(|i| {
            let s = s0 + (s1 - s0) * i as f64 / n as f64;
            (-wheel.eval(s).1).atan()
        })
        .fold(0.0, f64::max)
}

/// Y and Q (N) of one wheel on its rail, from its contact points (all on `side`), in the
/// convention of the module doc: Y toward the rail's field side, Q downward.
pub fn wheel_rail_forces(side: Side, points: &[&ContactState]) -> (f64, f64) {
    let sg = side.sign();
    points.iter().fold((0.0, 0.0), |(y, q), p| {
        (y - sg * p.force[1], q + p.force[2])
    })
}

/// Curving safety and wear figures of one wheel.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WheelFigures {
    /// Lateral force of the wheel on the rail, toward the field side (N).
    pub lateral_force_y_n: f64,
    /// Vertical force of the wheel on the rail, downward (N).
    pub vertical_force_q_n: f64,
    /// Y/Q (0 when Q ≤ 0: wheel lifted).
    pub y_over_q: f64,
    /// Angle at which the Nadal limit is taken: max(δ_max of the profile, the contact's δ) (deg).
    pub nadal_angle_deg: f64,
    /// Nadal limit (tan δ − μ)/(1 + μ tan δ) at `nadal_angle_deg`.
    pub nadal_limit: f64,
    /// `nadal_limit − y_over_q` (> 0: below the climbing limit).
    pub nadal_margin: f64,
    /// Some point of the wheel has a contact angle above the flange threshold.
    pub flange_contact: bool,
    /// Tγ = Σ |F_x ξ| + |F_y η| (N); no spin moment.
    pub wear_number_n: f64,
    /// H = μ N |ψ| v (W).
    pub friction_work_rate_w: f64,
}

/// Inputs of [`wheel_figures`] that are the same for every wheel of a solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureSettings {
    /// Friction coefficient μ.
    pub mu: f64,
    /// Forward speed v (m/s).
    pub speed_mps: f64,
    /// Steepest flange angle of the wheel profile δ_max (rad).
    pub max_flange_angle_rad: f64,
    /// Contact angle above which a point counts as flange contact (rad).
    pub flange_threshold_rad: f64,
}

/// Figures of one wheel on `side` from its contact points and its wheelset's angle of attack
/// `angle_of_attack_rad` (ψ). A wheel without contact points gets zeros, the Nadal limit and
/// a full margin.
pub fn wheel_figures(
    side: Side,
    points: &[&ContactState],
    angle_of_attack_rad: f64,
    s: &FigureSettings,
) -> WheelFigures {
    let (y, q) = wheel_rail_forces(side, points);
    let y_over_q = if q > 0.0 { y / q } else { 0.0 };
    let delta = points
        .iter()
        .map(|p| p.point.contact_angle)
        .fold(s.max_flange_angle_rad, f64::max);
    let limit = nadal_limit(delta, s.mu);
    let n: f64 = points.iter().map(|p| p.normal_force).sum();
    let wear: f64 = points
        .iter()
        .map(|p| {
            (p.creep.fx * p.creepage.longitudinal).abs() + (p.creep.fy * p.creepage.lateral).abs()
        })
        .sum();
    WheelFigures {
        lateral_force_y_n: y,
        vertical_force_q_n: q,
        y_over_q,
        nadal_angle_deg: delta.to_degrees(),
        nadal_limit: limit,
        nadal_margin: limit - y_over_q,
        flange_contact: points
            .iter()
            .any(|p| p.point.contact_angle > s.flange_threshold_rad),
        wear_number_n: wear,
        friction_work_rate_w: s.mu * n * angle_of_attack_rad.abs() * s.speed_mps,
    }
}
