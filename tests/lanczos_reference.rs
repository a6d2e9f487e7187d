//! Shift-invert Lanczos with Sturm checks against faer's dense symmetric solver: random sparse
//! SPD pencils (spring–mass networks, with and without rigid-body modes) and small FE models.
//! Same count of eigenvalues in the interval, relative error < 1e-9.

use corrugation::eigen::dense::to_dense;
use corrugation::eigen::dense_ops::generalized_symmetric;
use corrugation::eigen::{real_modes, EigenError, RealModeSettings};
use corrugation::fe::discrete::{PointMass, SpringDashpot};
use corrugation::fe::hex8::HexFormulation;
use corrugation::fe::model::MassKind;
use corrugation::fe::{Material, Model, NodeKind, SystemMatrices};
use corrugation::mesh::{Block, BlockSpec};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random network of `nodes` point masses joined by springs in random directions; grounded
/// springs on some nodes unless `free` (then the three rigid translations are zero modes).
fn spring_network(nodes: usize, seed: u64, free: bool) -> SystemMatrices {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut model = Model::new();
    let group = model.group("network");
    let points: Vec<_> = (0..nodes)
        .map(|_| {
            let n = model.add_node([0.0; 3], NodeKind::Solid, group);
            model.point_at_node(n).unwrap()
        })
        .collect();
    let direction = |rng: &mut ChaCha8Rng| {
        [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ]
    };
    for i in 0..nodes {
        for _ in 0..4 {
            let j = (i + 1 + rng.random_range(0..nodes - 1)) % nodes;
            let k = rng.random_range(1.0e5..1.0e7);
            model.springs.push(SpringDashpot {
                a: points[i].clone(),
                b: Some(points[j].clone()),
                direction: direction(&mut rng),
                stiffness_n_per_m: k,
                damping_n_s_per_m: 0.0,
            });
        }
        // Three springs along the axes to the next node keep the network connected in every
        // direction, so that only rigid translations are free.
        for axis in 0..3 {
            let mut d = [0.0; 3];
            d[axis] = 1.0;
            model.springs.push(SpringDashpot {
                a: points[i].clone(),
                b: Some(points[(i + 1) % nodes].clone()),
                direction: d,
                stiffness_n_per_m: 1.0e6,
                damping_n_s_per_m: 0.0,
            });
        }
        if !free && rng.random_range(0.0..1.0) < 0.2 {
            model.springs.push(SpringDashpot {
                a: points[i].clone(),
                b: None,
                direction: direction(&mut rng),
                stiffness_n_per_m: 1.0e6,
                damping_n_s_per_m: 0.0,
            });
        }
        model.point_masses.push(PointMass {
            point: points[i].clone(),
            mass_kg: rng.random_range(0.5..5.0),
        });
    }
    if !free {
        for axis in 0..3 {
            model.fix(0, axis).unwrap();
        }
    }
    model.assemble().unwrap()
}

/// Dense reference eigenvalues, each refined by the Rayleigh quotient φᵀKφ/φᵀMφ of its dense
/// eigenvector: the dense QR is accurate to about ε·λ_max in absolute terms, which for the
/// lowest modes of an FE pencil (λ_max/λ_1 ≈ 1e7) is only ~1e−9 relative, while the Rayleigh
/// quotient's error is quadratic in the eigenvector's (Parlett §4.6).
fn dense_reference(system: &SystemMatrices) -> Vec<f64> {
    let (values, vectors) = generalized_symmetric(&system.stiffness, &system.mass).unwrap();
    let (k, m) = (to_dense(&system.stiffness), to_dense(&system.mass));
    let kv = &k * &vectors;
    let mv = &m * &vectors;
    let mut refined: Vec<f64> = (0..values.len())
        .map(|i| {
            let v = vectors.col(i);
            (v.transpose() * kv.col(i)) / (v.transpose() * mv.col(i))
        })
        .collect();
    refined.sort_by(f64::total_cmp);
    refined
}

/// Compares Lanczos with the dense solver on [0, f_max] where f_max lies halfway (in λ) between
/// eigenvalues `index` and `index + 1` of the dense spectrum.
fn compare(system: &SystemMatrices, index: usize, label: &str) {
    let dense = dense_reference(system);
    let cut = 0.5 * (dense[index] + dense[index + 1]);
    let max_frequency_hz = cut.sqrt() / (2.0 * std::f64::consts::PI);
    let modes = real_modes(
        system,
        &RealModeSettings {
            max_frequency_hz,
            ..Default::default()
        },
    )
    .unwrap();
    let expected = dense.iter().filter(|&&l| l < cut).count();
    assert_eq!(modes.len(), expected, "{label}: mode count");
    assert_eq!(modes.sturm.expected, expected, "{label}: Sturm count");
    let scale = dense[expected - 1];
    let worst = modes
        .eigenvalues
        .iter()
        .zip(&dense)
        .map(|(l, d)| (l - d).abs() / d.abs().max(1e-6 * scale))
        .fold(0.0, f64::max);
    let worst_residual = modes.residuals.iter().copied().fold(0.0, f64::max);
    println!(
        "{label}: {} equations, {expected} modes below {max_frequency_hz:.1} Hz, {} shifts, worst rel. error {worst:.2e}, worst residual {worst_residual:.2e}",
        system.size(),
        modes.shifts.len()
    );
    if worst >= 1e-9 {
        for (i, (l, d)) in modes.eigenvalues.iter().zip(&dense).enumerate() {
            println!("{i} {l:.10e} {d:.10e} res {:.2e}", modes.residuals[i]);
        }
    }
    assert!(worst < 1e-9, "{label}: relative eigenvalue error {worst:e}");
    let phi = &modes.shapes;
    let mphi = corrugation::eigen::sparse_ops::matmat(&system.mass, phi);
    let gram = phi.transpose() * mphi;
    for i in 0..gram.nrows() {
        for j in 0..gram.ncols() {
            let target = if i == j { 1.0 } else { 0.0 };
            assert!(
                (gram[(i, j)] - target).abs() < 1e-8,
                "{label}: Φᵀ M Φ ≠ I at ({i}, {j}): {}",
                gram[(i, j)]
            );
        }
    }
}

#[test]
fn random_grounded_networks() {
    for (nodes, seed, index) in [(20, 1, 30), (150, 2, 200), (400, 3, 110)] {
        compare(
            &spring_network(nodes, seed, false),
            index,
            &format!("grounded network n={nodes}"),
        );
    }
}

#[test]
fn free_network_with_rigid_body_modes() {
    let system = spring_network(120, 7, true);
    let (dense, _) = generalized_symmetric(&system.stiffness, &system.mass).unwrap();
    assert!(dense[2].abs() < 1e-6 * dense[3], "three rigid translations");
    compare(&system, 90, "free network");
}

fn cantilever(
    divisions: [usize; 3],
    formulation: HexFormulation,
    mass: MassKind,
) -> SystemMatrices {
    let mut model = Model::new();
    let group = model.group("bar");
    let spec = BlockSpec {
        origin_m: [0.0; 3],
        size_m: [0.6, 0.05, 0.08],
        divisions,
        material: Material::PAPER_STEEL,
        formulation,
        mass,
    };
    let block = Block::add_to(&mut model, &spec, group).unwrap();
    for node in block.face_x_min() {
        for c in 0..3 {
            model.fix(node, c).unwrap();
        }
    }
    model.assemble().unwrap()
}

#[test]
fn hexahedral_cantilevers() {
    compare(
        &cantilever(
            [24, 3, 4],
            HexFormulation::IncompatibleModes,
            MassKind::Consistent,
        ),
        60,
        "C3D8I cantilever",
    );
    compare(
        &cantilever([16, 3, 3], HexFormulation::Standard, MassKind::Lumped),
        40,
        "C3D8 lumped cantilever",
    );
}

#[test]
fn errors_instead_of_panics() {
    let system = cantilever(
        [4, 1, 1],
        HexFormulation::IncompatibleModes,
        MassKind::Consistent,
    );
    let too_low = real_modes(
        &system,
        &RealModeSettings {
            max_frequency_hz: 1.0,
            ..Default::default()
        },
    );
    assert!(
        matches!(too_low, Err(EigenError::EmptyInterval { .. })),
        "{too_low:?}"
    );
    let negative = real_modes(
        &system,
        &RealModeSettings {
            max_frequency_hz: -5.0,
            ..Default::default()
        },
    );
    assert!(matches!(negative, Err(EigenError::EmptyInterval { .. })));
    let mut model = Model::new();
    let group = model.group("massless");
    let node = model.add_node([0.0; 3], NodeKind::Solid, group);
    let point = model.point_at_node(node).unwrap();
    for axis in 0..3 {
        let mut d = [0.0; 3];
        d[axis] = 1.0;
        model.springs.push(SpringDashpot {
            a: point.clone(),
            b: None,
            direction: d,
            stiffness_n_per_m: 1.0,
            damping_n_s_per_m: 0.0,
        });
    }
    let system = model.assemble().unwrap();
    let singular = real_modes(&system, &RealModeSettings::default());
    assert!(
        matches!(
            singular,
            Err(EigenError::SingularMass {
                node: 0,
                component: 0
            })
        ),
        "{singular:?}"
    );
}
