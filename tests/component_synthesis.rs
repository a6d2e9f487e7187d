//! Component mode synthesis against references: two spring–mass networks joined by stiff
//! springs against the dense solution of the joined system; the wheelset–track model against
//! the whole-model Lanczos; the disk cache of component modes (round trip, key, corruption).

mod common;

use corrugation::eigen::dense_ops::generalized_symmetric;
use corrugation::eigen::mode_cache;
use corrugation::eigen::residual_modes::residual_vectors;
use corrugation::eigen::residual_modes::ResidualLoad;
use corrugation::eigen::synthesis::{sub_system, synthesize, ComponentBasis};
use corrugation::eigen::{real_modes, RealModeSettings};
use corrugation::fe::discrete::{PointMass, SpringDashpot};
use corrugation::fe::point::AttachmentPoint;
use corrugation::fe::{Model, NodeKind, SystemMatrices};
use corrugation::stability::config::RealModeMethod;
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Two random networks of `nodes` point masses each (the first free, the second grounded at a
/// few nodes), joined by three stiff springs; returns the networks without and with the joint
/// springs, the component flag of every equation (true = first network) and the joint points.
fn joined_networks(
    nodes: usize,
) -> (
    SystemMatrices,
    SystemMatrices,
    Vec<bool>,
    Vec<AttachmentPoint>,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut model = Model::new();
    let mut points = Vec::new();
    for (network, name) in ["first", "second"].iter().enumerate() {
        let group = model.group(name);
        let first = points.len();
        for _ in 0..nodes {
            let n = model.add_node([0.0; 3], NodeKind::Solid, group);
            points.push(model.point_at_node(n).unwrap());
        }
        for i in 0..nodes {
            let a = points[first + i].clone();
            for axis in 0..4 {
                let mut d: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                if axis < 3 {
                    d = [0.0; 3];
                    d[axis] = 1.0;
                }
                let j = if axis < 3 {
                    (i + 1) % nodes
                } else {
                    rng.random_range(0..nodes)
                };
                if j == i {
                    continue;
                }
                model.springs.push(SpringDashpot {
                    a: a.clone(),
                    b: Some(points[first + j].clone()),
                    direction: d,
                    stiffness_n_per_m: rng.random_range(1.0e5..1.0e7),
                    damping_n_s_per_m: 0.0,
                });
            }
            if network == 1 && i % 7 == 0 {
                for axis in 0..3 {
                    let mut d = [0.0; 3];
                    d[axis] = 1.0;
                    model.springs.push(SpringDashpot {
                        a: a.clone(),
                        b: None,
                        direction: d,
                        stiffness_n_per_m: 1.0e6,
                        damping_n_s_per_m: 0.0,
                    });
                }
            }
            model.point_masses.push(PointMass {
                point: a,
                mass_kg: rng.random_range(0.5..2.0),
            });
        }
    }
    let free = model.assemble().unwrap();
    let in_first: Vec<bool> = free
        .dofs
        .dof_of_equation()
        .iter()
        .map(|&d| free.dofs.node_and_component(d).0 < nodes)
        .collect();
    let joints = vec![points[3].clone(), points[nodes + 5].clone()];
    for (axis, k) in [(0, 3e8), (1, 1e8), (2, 5e8)] {
        let mut d = [0.0; 3];
        d[axis] = 1.0;
        model.springs.push(SpringDashpot {
            a: joints[0].clone(),
            b: Some(joints[1].clone()),
            direction: d,
            stiffness_n_per_m: k,
            damping_n_s_per_m: 0.0,
        });
    }
    (free, model.assemble().unwrap(), in_first, joints)
}

#[test]
fn synthesis_of_joined_networks_matches_the_dense_solution() {
    let nodes = 60;
    let (free, coupled, in_first, joints) = joined_networks(nodes);
    let (exact, _) = generalized_symmetric(&coupled.stiffness, &coupled.mass).unwrap();
    // Modes wanted: the lowest 60 of the 360.
    let f_of = |lambda: f64| lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
    let f_extract = 0.5 * (f_of(exact[59]) + f_of(exact[60]));
    let settings = RealModeSettings {
        max_frequency_hz: 1.5 * f_extract,
        ..RealModeSettings::default()
    };
    let omega = 2.0 * std::f64::consts::PI * 1.5 * f_extract;
    let mut bases = Vec::new();
    for wanted in [true, false] {
        let keep: Vec<bool> = in_first.iter().map(|&w| w == wanted).collect();
        let equations: Vec<usize> = (0..keep.len()).filter(|&e| keep[e]).collect();
        let component = sub_system(&free, &keep);
        let modes = real_modes(&component, &settings).unwrap();
        let loads: Vec<Vec<f64>> = joints
            .iter()
            .flat_map(|p| p.components.iter())
            .map(|combination| {
                let mut load = vec![0.0; component.size()];
                for &(dof, w) in combination {
                    if let Some(eq) = component.dofs.equation(dof) {
                        load[eq] += w;
                    }
                }
                load
            })
            .filter(|l| l.iter().any(|&v| v != 0.0))
            .collect();
        assert_eq!(loads.len(), 3, "three joint directions per component");
        let residual = residual_vectors(
            &component,
            &modes.shapes,
            &ResidualLoad::all(loads, 4),
            -1e-4 * omega * omega,
        )
        .unwrap();
        let (m, r) = (modes.len(), residual.ncols());
        let vectors = faer::Mat::from_fn(equations.len(), m + r, |i, k| {
            if k < m {
                modes.shapes[(i, k)]
            } else {
                residual[(i, k - m)]
            }
        });
        bases.push(ComponentBasis { equations, vectors });
    }
    let synthesized = synthesize(&coupled, &bases, f_extract).unwrap();
    assert_eq!(
        synthesized.sturm.expected, 60,
        "inertia count of the joined system"
    );
    assert_eq!(
        synthesized.len(),
        60,
        "every mode below f_extract synthesised"
    );
    let worst = (0..40)
        .map(|k| (synthesized.eigenvalues[k] - exact[k]).abs() / exact[k].abs().max(1.0))
        .fold(0.0, f64::max);
    println!("worst relative eigenvalue error of the lowest 40 modes: {worst:.2e}");
    assert!(worst < 1e-6, "synthesis error {worst:.2e}");
    assert!(
        synthesized
            .eigenvalues
            .iter()
            .zip(&exact)
            .all(|(s, e)| *s >= *e - 1e-9 * e.abs()),
        "Ritz values are upper bounds"
    );
}

fn small_config(method: RealModeMethod) -> StabilityConfig {
    let mut config = common::small_config("component_cache = false\n");
    config.solver.real_modes = method;
    config
}

#[test]
fn wheelset_track_synthesis_matches_the_whole_model_lanczos() {
    let op = OperatingPoint::paper_fig4();
    let reports: Vec<_> = [RealModeMethod::Lanczos, RealModeMethod::ComponentSynthesis]
        .iter()
        .map(|&method| {
            let config = small_config(method);
            PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
                .and_then(|p| p.analyse(&op.with_mu(config.mu)))
                .unwrap()
        })
        .collect();
    let (lanczos, synthesis) = (&reports[0], &reports[1]);
    assert_eq!(synthesis.solve.sturm_count, synthesis.solve.real_modes);
    assert_eq!(lanczos.solve.real_modes, synthesis.solve.real_modes);
    assert_eq!(lanczos.modes.len(), synthesis.modes.len());
    assert_eq!(lanczos.n_unstable, synthesis.n_unstable);
    let (mut worst_f, mut worst_xi) = (0.0_f64, 0.0_f64);
    for (a, b) in lanczos.modes.iter().zip(&synthesis.modes) {
        worst_f = worst_f.max((a.frequency_hz - b.frequency_hz).abs() / a.frequency_hz);
        worst_xi = worst_xi
            .max((a.damping_ratio - b.damping_ratio).abs() / a.damping_ratio.abs().max(1.0));
    }
    println!(
        "{} modes in band: worst relative f {worst_f:.1e}, worst ξ {worst_xi:.1e}; least ξ {:.6} vs {:.6}",
        lanczos.modes.len(),
        lanczos.min_damping_ratio,
        synthesis.min_damping_ratio
    );
    assert!(worst_f < 1e-6, "frequencies differ by {worst_f:.1e}");
    assert!(worst_xi < 1e-5, "damping ratios differ by {worst_xi:.1e}");
}

#[test]
fn the_mode_cache_round_trips_and_rejects_what_does_not_fit() {
    let (system, _, _, _) = joined_networks(30);
    let settings = RealModeSettings {
        max_frequency_hz: 200.0,
        ..RealModeSettings::default()
    };
    let modes = real_modes(&system, &settings).unwrap();
    let dir = std::env::temp_dir().join(format!("corrugation-cache-test-{}", std::process::id()));
    let key = mode_cache::cache_key(&system, &settings);
    assert_eq!(key.len(), 32);
    mode_cache::store(&dir, &key, &modes).unwrap();
    let loaded = mode_cache::load(&dir, &key, &system, 1e-8).expect("cached modes load");
    assert_eq!(
        loaded.eigenvalues, modes.eigenvalues,
        "bit-identical eigenvalues"
    );
    assert_eq!(loaded.shapes, modes.shapes, "bit-identical shapes");

    // Any change of the matrices or the settings changes the key.
    let mut stiffer = system.clone();
    stiffer.stiffness.val_mut()[0] *= 1.0 + 1e-12;
    assert_ne!(mode_cache::cache_key(&stiffer, &settings), key);
    let other = RealModeSettings {
        seed: settings.seed + 1,
        ..settings.clone()
    };
    assert_ne!(mode_cache::cache_key(&system, &other), key);

    // Modes that do not satisfy the current matrices are refused and removed.
    let mut changed = system.clone();
    changed
        .stiffness
        .val_mut()
        .iter_mut()
        .for_each(|v| *v *= 1.01);
    assert!(mode_cache::load(&dir, &key, &changed, 1e-8).is_none());
    assert!(
        mode_cache::load(&dir, &key, &system, 1e-8).is_none(),
        "the refused file is gone"
    );

    // A torn file is refused.
    mode_cache::store(&dir, &key, &modes).unwrap();
    let path = dir.join(format!("{key}.modes"));
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    assert!(mode_cache::load(&dir, &key, &system, 1e-8).is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 22: a flipped bit anywhere in a cache file (the mode count's high bits once made
/// `decode` overflow and panic; a low bit of a shape once moved ξ by 3e-8 unnoticed) is a
/// miss: `load` returns nothing and removes the file, and the next store is read back intact.
#[test]
fn a_damaged_cache_file_is_a_miss_never_a_panic_or_another_mode() {
    let (system, _, _, _) = joined_networks(12);
    let settings = RealModeSettings {
        max_frequency_hz: 200.0,
        ..RealModeSettings::default()
    };
    let modes = real_modes(&system, &settings).unwrap();
    let dir = std::env::temp_dir().join(format!("corrugation-cache-flip-{}", std::process::id()));
    let key = mode_cache::cache_key(&system, &settings);
    let path = dir.join(format!("{key}.modes"));
    mode_cache::store(&dir, &key, &modes).unwrap();
    let good = std::fs::read(&path).unwrap();
    let header_bits = 8 * 40;
    let bits = (0..header_bits).chain((header_bits..8 * good.len()).step_by(13));
    let mut tried = 0;
    for bit in bits.chain([8 * good.len() - 1]) {
        let mut bad = good.clone();
        bad[bit / 8] ^= 1 << (bit % 8);
        std::fs::write(&path, &bad).unwrap();
        assert!(
            mode_cache::load(&dir, &key, &system, 1e-8).is_none(),
            "bit {bit} flipped was accepted"
        );
        assert!(!path.exists(), "the damaged file (bit {bit}) is removed");
        tried += 1;
    }
    assert!(tried > 400, "{tried} flips tried");
    for length in [0, 3, 8, 47, good.len() - 4, good.len() - 1] {
        std::fs::write(&path, &good[..length]).unwrap();
        assert!(mode_cache::load(&dir, &key, &system, 1e-8).is_none());
    }
    let mut longer = good.clone();
    longer.push(0);
    std::fs::write(&path, &longer).unwrap();
    assert!(mode_cache::load(&dir, &key, &system, 1e-8).is_none());

    // Writers on four threads at once leave one whole file and no temporary ones.
    std::thread::scope(|scope| {
        for _ in 0..4 {
            scope.spawn(|| mode_cache::store(&dir, &key, &modes).unwrap());
        }
    });
    let loaded = mode_cache::load(&dir, &key, &system, 1e-8).expect("the rewritten file loads");
    assert_eq!(loaded.shapes, modes.shapes, "bit-identical shapes");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
