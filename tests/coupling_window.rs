//! The coupling diagnostic's window (src/stability/coupling.rs, docs/theory.md §15).
//!
//! (a) A two-mode friction model through the library's pipeline (model → assembly → Lanczos
//! → projected complex modes): a unit mass in the y–z plane of a wheel's contact whose two
//! structural modes are the direction d₁ (its c placed anywhere) and d₂ ⊥ d₁, on a contact
//! of normal stiffness k_n with the contact's normal n, creep direction t and the friction
//! coupling s μ k_n t nᵀ of the stability model. Tuned so that the two coupled diagonal
//! stiffnesses are equal, the model flutters exactly when K₁₂ K₂₁ < 0, i.e. when one mode of
//! the pair has its c inside the window (the partner d₂ has c₂ = −1/c): the window must say
//! so for every c, both wheels, both lateral creep signs, α = 0° and 60°, s = 1 and 0.5.
//! Detuned, a mode of the pair inside the window stays necessary.
//!
//! (b) On the FE model (the small configuration, the Fig. 4 point and a dish sweep) the
//! report's coupling block against the computed verdict, where the least-damped mode is
//! isolated and lives in one wheel.

mod common;

use corrugation::eigen::{complex_modes, real_modes, RealModeSettings};
use corrugation::fe::discrete::{FrictionCoupling, PointMass, SpringDashpot};
use corrugation::fe::{Model, NodeKind};
use corrugation::stability::contact::creep_direction;
use corrugation::stability::coupling::{friction_angle_rad, inside, window, ContactCoupling};
use corrugation::stability::{NormalForce, Sign, WheelPoint};
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityReport};
use corrugation::wheelset::Side;

const MU: f64 = 0.4;
/// Contact stiffness against the structural stiffness 1 N/m of the two modes.
const K_N: f64 = 0.2;
/// The second mode's stiffness over its tuned value in the detuned test.
const DETUNED: f64 = 1.02;

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| x * y).sum()
}

/// One contact of the analytic model.
#[derive(Debug, Clone, Copy)]
struct Contact {
    side: Side,
    delta_deg: f64,
    alpha_deg: f64,
    lateral_sign: f64,
    saturation: f64,
}

impl Contact {
    fn input(&self) -> WheelPoint {
        WheelPoint {
            contact_angle_rad: self.delta_deg.to_radians(),
            traction_angle_rad: self.alpha_deg.to_radians(),
            lateral_creep: Sign::of(self.lateral_sign),
            longitudinal_creep: Sign::Plus,
            saturation: self.saturation,
            normal_force: NormalForce::Given(1.0),
            wheel_position_m: None,
        }
    }

    /// n = (0, −f sin δ, cos δ), rail → wheel.
    fn normal(&self) -> [f64; 3] {
        let (s, c) = self.delta_deg.to_radians().sin_cos();
        [0.0, -self.side.sign() * s, c]
    }

    fn window(&self) -> (f64, f64) {
        window(
            self.side,
            self.delta_deg.to_radians(),
            friction_angle_rad(MU, self.saturation, self.alpha_deg.to_radians()),
            self.lateral_sign,
        )
    }

    /// The unit direction of motion with ratio c: axial a = −f u_y = 1, into the rail
    /// r = −u_z = c.
    fn direction(&self, c: f64) -> [f64; 3] {
        let norm = (1.0 + c * c).sqrt();
        [0.0, -self.side.sign() / norm, -c / norm]
    }
}

/// The largest Re λ / |λ| (1/s per rad/s; > 0 unstable) of the two-mode model whose first
/// mode moves the contact with ratio `c`; detuning 1 equalises the coupled diagonal
/// stiffnesses, other values scale the second one.
fn growth(contact: &Contact, c: f64, detuning: f64) -> f64 {
    let n = contact.normal();
    let t = creep_direction(contact.side, &contact.input());
    let s_mu = contact.saturation * MU;
    let g: [f64; 3] = std::array::from_fn(|i| n[i] + s_mu * t[i]);
    let d1 = contact.direction(c);
    let d2 = [0.0, -d1[2], d1[1]];
    let k1 = 1.0;
    // Tuned (detuning 1): K₂₂ = k₂ + k_n (n·d₂)(g·d₂) = K₁₁ = k₁ + k_n (n·d₁)(g·d₁).
    let k2 = detuning * (k1 + K_N * (dot(n, d1) * dot(g, d1) - dot(n, d2) * dot(g, d2)));
    let mut model = Model::new();
    let group = model.group("wheel");
    let node = model.add_node([0.0; 3], NodeKind::Solid, group);
    model.fix(node, 0).unwrap();
    let point = model.point_at_node(node).unwrap();
    for (k, d) in [(k1, d1), (k2, d2), (K_N, n)] {
        model.springs.push(SpringDashpot {
            a: point.clone(),
            b: None,
            direction: d,
            stiffness_n_per_m: k,
            damping_n_s_per_m: 0.0,
        });
    }
    model.point_masses.push(PointMass {
        point: point.clone(),
        mass_kg: 1.0,
    });
    // As the stability model builds it (src/stability/model.rs): K_f = s μ k_n t nᵀ.
    model.friction_couplings.push(FrictionCoupling {
        force_a: point.clone(),
        force_b: None,
        tangent: t,
        normal_a: point,
        normal_b: None,
        normal: n,
        coefficient_n_per_m: s_mu * K_N,
    });
    let system = model.assemble().unwrap();
    let settings = RealModeSettings {
        max_frequency_hz: 1.0,
        ..Default::default()
    };
    let real = real_modes(&system, &settings).unwrap();
    assert_eq!(real.len(), 2);
    complex_modes(&system, &real)
        .unwrap()
        .modes
        .iter()
        .map(|m| -m.damping_ratio / 2.0)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// c values: a coarse sweep over −80°…80° of the direction's angle, points inside the window
/// and just outside either edge (0.3° away).
fn scan(window: (f64, f64)) -> Vec<f64> {
    let (lo, hi) = (window.0.atan(), window.1.atan());
    let mut angles: Vec<f64> = (-16..=16).map(|i| (5.0 * i as f64).to_radians()).collect();
    let edge = 0.3_f64.to_radians();
    angles.extend([lo - edge, lo + edge, hi - edge, hi + edge]);
    angles.extend((1..10).map(|i| lo + (hi - lo) * i as f64 / 10.0));
    // The partner d₂ (at a − 90°) inside and just outside the window too.
    let partner: Vec<f64> = angles
        .iter()
        .map(|a| a - std::f64::consts::FRAC_PI_2)
        .collect();
    angles.extend(partner);
    let away = |a: f64, e: f64| {
        let d = (a - e).rem_euclid(std::f64::consts::FRAC_PI_2);
        d.min(std::f64::consts::FRAC_PI_2 - d) > 0.1_f64.to_radians()
    };
    angles
        .into_iter()
        .map(|a| {
            (a + std::f64::consts::FRAC_PI_2).rem_euclid(std::f64::consts::PI)
                - std::f64::consts::FRAC_PI_2
        })
        .filter(|&a| a.abs() < 89.0_f64.to_radians() && away(a, lo) && away(a, hi))
        .map(f64::tan)
        .collect()
}

/// Whether a mode of the pair (d₁ of ratio c, or d₂ ⊥ d₁ of ratio −1/c) lies inside `w`.
fn pair_inside(c: f64, w: (f64, f64)) -> (bool, bool) {
    (inside(c, w), inside(-1.0 / c, w))
}

fn contacts() -> Vec<Contact> {
    let mut out = Vec::new();
    for (side, delta_deg) in [(Side::Low, 1.53), (Side::High, 37.02), (Side::Low, 10.0)] {
        for lateral_sign in [1.0, -1.0] {
            for (alpha_deg, saturation) in [(0.0, 1.0), (60.0, 1.0), (0.0, 0.5)] {
                out.push(Contact {
                    side,
                    delta_deg,
                    alpha_deg,
                    lateral_sign,
                    saturation,
                });
            }
        }
    }
    out
}

#[test]
fn the_window_predicts_the_sign_of_re_lambda_of_the_two_mode_model() {
    for contact in contacts() {
        let w = contact.window();
        let beta = friction_angle_rad(MU, contact.saturation, contact.alpha_deg.to_radians());
        assert!(
            ((w.1.atan() - w.0.atan()) - beta).abs() < 1e-12,
            "{contact:?}: the window spans the friction angle"
        );
        let (mut n_inside, mut n_outside) = (0, 0);
        for c in scan(w) {
            let g = growth(&contact, c, 1.0);
            let (first, second) = pair_inside(c, w);
            assert!(
                !(first && second),
                "{contact:?}: both modes of a pair inside"
            );
            let predicted = first || second;
            // Undamped: outside the window Re λ = 0 to round-off.
            assert_eq!(
                g > 1e-9,
                predicted,
                "{contact:?}: c = {c:.5}, window ({:.5}, {:.5}), Re λ/|λ| = {g:.3e}",
                w.0,
                w.1
            );
            if predicted {
                n_inside += 1;
            } else {
                n_outside += 1;
                assert!(g.abs() < 1e-9, "{contact:?}: c = {c}: {g:e}");
            }
        }
        assert!(n_inside >= 18 && n_outside >= 40, "{contact:?}");
    }
}

#[test]
fn the_window_is_necessary_when_the_modes_are_detuned() {
    let (mut unstable, mut stable_inside) = (0, 0);
    for contact in contacts() {
        let w = contact.window();
        for c in scan(w) {
            let g = growth(&contact, c, DETUNED);
            if g <= 1e-9 && (pair_inside(c, w).0 || pair_inside(c, w).1) {
                stable_inside += 1;
            }
            if g > 1e-9 {
                unstable += 1;
                let (first, second) = pair_inside(c, w);
                assert!(
                    first || second,
                    "{contact:?}: unstable at c = {c} with both modes outside {w:?}"
                );
            }
        }
    }
    // Detuned, a mode inside is necessary, not sufficient: both kinds occur.
    println!("detuned: {unstable} unstable, {stable_inside} stable with a mode inside");
    assert!(unstable > 0 && stable_inside > 0);
}

/// The least-damped mode's wheel shares and its isolation: the relative gap to the nearest
/// other mode in the band.
fn least_damped(report: &StabilityReport) -> (f64, f64, f64) {
    let modes = &report.modes;
    let (i, m) = modes
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.damping_ratio.total_cmp(&b.1.damping_ratio))
        .unwrap();
    let mut gaps: Vec<f64> = modes
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(_, n)| (n.frequency_hz - m.frequency_hz).abs() / m.frequency_hz)
        .collect();
    gaps.sort_by(f64::total_cmp);
    let gap = gaps[0];
    let share = |name: &str| m.component_shares.get(name).copied().unwrap_or(0.0);
    (share("high wheel"), share("low wheel"), gap)
}

/// The criterion of part (b): where the least-damped mode is isolated, i.e. it is one wheel's
/// mode — at least 70 % of its energy in that wheel, not a mixture of wheelset, rail and
/// sleeper modes of comparable shares — that wheel's c lies inside its window exactly when
/// the mode is unstable. (A frequency gap cannot be the criterion: each wheel's n = 2 mode
/// has its degenerate twin, the orientation with a node at the contact, within 0.1 %, and the
/// other wheel's pair lies as close in the small model; the gap column prints the nearest.)
/// A mode shared by the two wheels (≥ 90 % together, neither ≥ 70 %) is checked for the
/// necessary condition only: unstable ⇒ some contact inside. Returns `None` where the
/// criterion does not apply, and prints the row.
fn consistent(label: &str, report: &StabilityReport) -> Option<bool> {
    let k = report.coupling.expect("the band holds a mode");
    let (high_share, low_share, gap) = least_damped(report);
    let unstable = report.n_unstable > 0 && report.min_damping_ratio < -1e-6;
    let row = |c: &ContactCoupling| {
        format!(
            "{:8.4} {:+8.4}i ({:7.4}, {:7.4}) {:5}",
            c.c,
            c.c_imaginary.unwrap_or(f64::NAN),
            c.window_min,
            c.window_max,
            c.inside
        )
    };
    println!(
        "{label:>10} {:8.2} {:9.5} {:5.2} {:5.2} {:6.3} | high {} | low {}",
        report.frequency_at_min_hz,
        report.min_damping_ratio,
        high_share,
        low_share,
        gap,
        row(&k.high),
        row(&k.low)
    );
    let wheel = if low_share >= 0.7 {
        &k.low
    } else if high_share >= 0.7 {
        &k.high
    } else if low_share + high_share >= 0.9 {
        // The two wheels' n = 2 modes hybridised (equal wheels, neither contact driving):
        // each contact adds its own term to K₁₂ K₂₁, so only the necessary condition holds —
        // unstable needs some contact inside.
        return Some(!unstable || k.low.inside || k.high.inside);
    } else {
        return None;
    };
    Some(wheel.inside == unstable)
}

fn prepare(dish_m: Option<f64>) -> (f64, PreparedAnalysis) {
    prepare_in(dish_m, "")
}

/// The small model with `solver_lines` added to its `[solver]` table.
fn prepare_in(dish_m: Option<f64>, solver_lines: &str) -> (f64, PreparedAnalysis) {
    let mut config = common::small_config(solver_lines);
    if let Some(dish) = dish_m {
        // The generic wheel's thin web: its c falls by ≈ 0.03 per 10 mm of dish and crosses
        // the low wheel's window edge (tan 1.53° = 0.027) between +40 and +80 mm at the
        // placed contact (+21.7 mm from the tread datum).
        config.wheelset.wheel = corrugation::wheelset::catalog::generic().with_dish_m(dish);
    }
    let op = OperatingPoint::paper_fig4();
    let prepared = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {}).unwrap();
    (config.mu, prepared)
}

#[test]
fn the_fe_models_coupling_block_matches_its_verdict_at_fig4() {
    let (mu, prepared) = prepare(None);
    let mut op = OperatingPoint::paper_fig4();
    let report = prepared.analyse(&op.with_mu(mu)).unwrap();
    assert_eq!(
        consistent("fig4", &report),
        Some(true),
        "at Fig. 4 the least-damped mode is the low wheel's, unstable, c inside"
    );
    // The low wheel's lateral creep reversed mirrors its window about tan δ: c = 0.032 is
    // then outside (−0.39, 0.027) and the low wheel's mode must not be unstable.
    op.low.lateral_creep = corrugation::stability::Sign::of(-1.0);
    let mirrored = prepared.analyse(&op.with_mu(mu)).unwrap();
    let k = mirrored.coupling.expect("coupling");
    assert!(
        k.low.window_max < 0.03 && k.low.window_min < 0.0,
        "{:?}",
        k.low
    );
    assert_ne!(
        consistent("low s_lat -1", &mirrored),
        Some(false),
        "the mirrored window contradicts the verdict"
    );
    let k = report.coupling.expect("coupling");
    // The windows are those of the contacts as linearised.
    for (c, contact) in [
        (&k.high, &report.contacts[0]),
        (&k.low, &report.contacts[1]),
    ] {
        let w = window(
            contact.side,
            contact.input.wheel.contact_angle_rad,
            friction_angle_rad(report.config.mu, contact.input.wheel.saturation, 0.0),
            contact.input.wheel.lateral_creep.value(),
        );
        assert_eq!((c.window_min, c.window_max), w);
        assert!(c.dc_da_per_m.is_some() && c.shift_to_edge_m.is_some());
    }
    assert_eq!(
        (k.frequency_hz, k.damping_ratio),
        (report.frequency_at_min_hz, report.min_damping_ratio)
    );
}

/// The dish sweep −40 … +80 mm (the generic wheel): the window's verdict against the computed one wherever the
/// criterion of [`consistent`] applies (nine models, ≈ 1 min).
#[test]
fn a_dish_sweep_agrees_with_the_computed_verdict_where_the_mode_is_isolated() {
    println!(
        "{:>10} {:>8} {:>9} {:>5} {:>5} {:>6} | high c (window) inside | low c (window) inside",
        "dish mm", "f Hz", "ξ", "hw", "lw", "gap"
    );
    let mut disagreements = Vec::new();
    let mut applied = 0;
    let mut stable_outside = 0;
    for dish_mm in [-40, -20, 0, 20, 40, 50, 60, 70, 80] {
        // From 300 Hz: the band then holds the wheel's n = 2 mode (≈ 430 Hz) but not the
        // 168 Hz wheelset mode that is least damped at +40 mm once the wheel mode is stable.
        let (mu, prepared) = prepare_in(Some(dish_mm as f64 * 1e-3), "f_min_hz = 300.0\n");
        let report = prepared
            .analyse(&OperatingPoint::paper_fig4().with_mu(mu))
            .unwrap();
        match consistent(&format!("{dish_mm}"), &report) {
            Some(false) => disagreements.push(dish_mm),
            Some(true) => {
                applied += 1;
                if report.n_unstable == 0 {
                    stable_outside += 1;
                }
            }
            None => {}
        }
    }
    assert!(
        applied >= 7,
        "the criterion applied at {applied} dishes only"
    );
    assert!(
        stable_outside >= 1,
        "no stable dish: the sweep tests one direction only"
    );
    assert!(
        disagreements.is_empty(),
        "disagreements at dish {disagreements:?} mm"
    );
}
