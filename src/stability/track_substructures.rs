//! The track cut into substructures for [`crate::eigen::craig_bampton`]: cuts through both
//! rails at mid-span between sleepers (a station layer of the rail mesh, so that no element
//! crosses it), every few sleeper bays, none in the bay of the wheelset. A cut's rail nodes
//! are the interface; everything between two cuts (rails, sleepers, their fasteners and
//! supports) is one substructure.

use super::model::StabilityModel;
use crate::fe::SystemMatrices;

/// The x of the cuts (m, ascending) for substructures of about `bays` sleeper bays: the rail
/// station nearest the mid-span nearest each of x = ±(j + ½)·bays·spacing, j = 0, 1, …, so
/// that the wheelset (x = 0, mid-span) is in the middle of the central substructure and the
/// cuts are symmetric about it.
pub fn cut_positions_m(built: &StabilityModel, bays: usize) -> Vec<f64> {
    let bays = bays.max(1) as f64;
    let mut sleepers: Vec<f64> = built.track.sleepers.iter().map(|s| s.x_m).collect();
    sleepers.sort_by(f64::total_cmp);
    let stations = &built.track.rails[0].stations_x_m;
    let Some(spacing) = sleepers
        .windows(2)
        .map(|w| w[1] - w[0])
        .min_by(f64::total_cmp)
    else {
        return Vec::new();
    };
    let mid_spans: Vec<(f64, f64, f64)> = sleepers
        .windows(2)
        .map(|w| (0.5 * (w[0] + w[1]), w[0], w[1]))
        .collect();
    let mut cuts = Vec::new();
    for j in 0.. {
        let target = (j as f64 + 0.5) * bays * spacing;
        if target > sleepers[sleepers.len() - 1] {
            break;
        }
        for target in [-target, target] {
            let Some(&(mid, a, b)) = mid_spans
                .iter()
                .min_by(|p, q| (p.0 - target).abs().total_cmp(&(q.0 - target).abs()))
            else {
                continue;
            };
            if (mid - target).abs() > 0.5 * spacing || mid.abs() < 0.5 * spacing {
                continue;
            }
            let station = stations
                .iter()
                .copied()
                .min_by(|x, y| (x - mid).abs().total_cmp(&(y - mid).abs()));
            if let Some(x) = station.filter(|x| *x > a && *x < b) {
                cuts.push(x);
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts
}

/// The substructure of each equation of the track component (`equations`: its equations in
/// `system`, the assembled model of `built`), `None` for the rail nodes on a cut.
pub fn track_substructures(
    built: &StabilityModel,
    system: &SystemMatrices,
    equations: &[usize],
    cuts_m: &[f64],
) -> Vec<Option<usize>> {
    let positions = built.model.positions();
    let node_groups = built.model.node_groups();
    let rail_groups = [built.track.rails[0].group, built.track.rails[1].group];
    equations
        .iter()
        .map(|&eq| {
            let (node, _) = system
                .dofs
                .node_and_component(system.dofs.dof_of_equation()[eq]);
            let x = positions[node][0];
            let on_cut = cuts_m.iter().any(|c| (c - x).abs() < 1e-9);
            if on_cut && rail_groups.contains(&node_groups[node]) {
                None
            } else {
                Some(cuts_m.iter().filter(|&&c| c < x).count())
            }
        })
        .collect()
}
