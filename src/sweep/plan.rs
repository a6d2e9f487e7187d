//! The execution engine shared by `sweep` and `route`: a list of resolved points (an operating
//! point or why there is none, and the stability μ), grouped by model, analysed in parallel.
//!
//! * Points with the same model key share one [`PreparedAnalysis`] (real modes and
//!   projection), built from the group's configuration and its first point; each point then
//!   costs one low-rank update of the complex eigenproblem ([`PreparedAnalysis::analyse_with`]).
//!   The caller chooses the key: two points may share it only when their configurations agree
//!   apart from μ and their contacts sit at the same place (contact angles, and positions where
//!   given).
//! * Normal forces that are not given come from the wheelset's equilibrium of the group's
//!   first point unless `equilibrium_per_point` ([`super`] explains why).
//! * Parallel over groups and over the points of a group (rayon; faer's kernels run in the
//!   same pool): at most one model per thread at a time. A panic inside the solver becomes the
//!   point's error.

use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use rayon::prelude::*;

use super::PointSummary;
use crate::stability::{
    NormalForce, OperatingPoint, PreparedAnalysis, ShareScope, StabilityConfig, StabilityReport,
};

/// One point to analyse.
#[derive(Debug, Clone)]
pub struct PlannedPoint {
    /// Its operating point (with the stability model's μ), or why it has none (the point
    /// fails with that reason).
    pub op: Result<OperatingPoint, String>,
}

/// What the engine found for one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Executed {
    /// Index of the point in the plan.
    pub index: usize,
    /// The stability summary, unless the point failed.
    pub summary: Option<PointSummary>,
    /// The operating point as analysed (normal forces resolved), when it was resolved.
    pub op: Option<OperatingPoint>,
    /// Why the point has no result.
    pub error: Option<String>,
}

/// Points that share one prepared model; the first sets the equilibrium normal forces.
#[derive(Debug, Clone)]
struct Group {
    members: Vec<usize>,
    config: StabilityConfig,
}

/// Points grouped by model, ready to execute.
#[derive(Debug, Default)]
pub struct Plan {
    points: Vec<PlannedPoint>,
    groups: Vec<Group>,
    by_key: HashMap<Vec<u64>, usize>,
    /// Resolve the equilibrium normal forces at every point instead of the group's first.
    pub equilibrium_per_point: bool,
}

/// What an execution did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExecutionStats {
    /// Points analysed (or failed) in this execution.
    pub computed: usize,
    /// Of these, points without a result.
    pub failed: usize,
    /// Models prepared.
    pub model_builds: usize,
}

impl Plan {
    /// An empty plan.
    pub fn new(equilibrium_per_point: bool) -> Plan {
        Plan {
            equilibrium_per_point,
            ..Plan::default()
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the plan has no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Adds a point (index = the number of points before it). A point with an operating point
    /// joins the group of `model_key`; `config` (called only for a new group) is its model's
    /// configuration.
    pub fn push(
        &mut self,
        point: PlannedPoint,
        model_key: Vec<u64>,
        config: impl FnOnce() -> StabilityConfig,
    ) {
        let index = self.points.len();
        if point.op.is_ok() {
            let groups = &mut self.groups;
            let g = *self.by_key.entry(model_key).or_insert_with(|| {
                groups.push(Group {
                    members: Vec::new(),
                    config: config(),
                });
                groups.len() - 1
            });
            self.groups[g].members.push(index);
        }
        self.points.push(point);
    }

    /// The operating point of point `index`, if it has one.
    pub fn op(&self, index: usize) -> Option<&OperatingPoint> {
        self.points[index].op.as_ref().ok()
    }

    /// Models to prepare for the points not `done`.
    pub fn builds_needed(&self, done: &[bool]) -> usize {
        self.groups
            .iter()
            .filter(|g| g.members.iter().any(|&i| !done[i]))
            .count()
    }

    /// Analyses every point not `done` in the current rayon pool; `on_row` hears each outcome
    /// (with its report when it has one) as it finishes, from any thread.
    pub fn execute(
        &self,
        done: &[bool],
        on_row: &(dyn Fn(&Executed, Option<&StabilityReport>) + Sync),
    ) -> ExecutionStats {
        let stats = std::sync::Mutex::new(ExecutionStats::default());
        let emit = |outcome: Executed, report: Option<&StabilityReport>| {
            {
                let mut s = stats.lock().expect("stats");
                s.computed += 1;
                s.failed += usize::from(outcome.summary.is_none());
            }
            on_row(&outcome, report);
        };
        let failed = |index: usize, op: Option<OperatingPoint>, error: String| Executed {
            index,
            summary: None,
            op,
            error: Some(error),
        };
        // Points without an operating point.
        for (index, p) in self.points.iter().enumerate() {
            if let (Err(e), false) = (&p.op, done[index]) {
                emit(failed(index, None, e.clone()), None);
            }
        }
        // At most one model per thread at a time (memory): as many workers as threads, each
        // taking the next group; a worker waiting inside a parallel kernel may run another
        // worker's tasks, but never starts a further model.
        let pending: Vec<(&Group, Vec<usize>)> = self
            .groups
            .iter()
            .map(|g| (g, g.members.iter().copied().filter(|&i| !done[i]).collect()))
            .filter(|(_, todo): &(&Group, Vec<usize>)| !todo.is_empty())
            .collect();
        let next = std::sync::atomic::AtomicUsize::new(0);
        let workers = rayon::current_num_threads().min(pending.len());
        let op_of = |i: usize| *self.op(i).expect("grouped points resolve");
        let run_group = |group: &Group, todo: &[usize]| {
            let first_op = op_of(group.members[0]);
            stats.lock().expect("stats").model_builds += 1;
            let prepared = catch_unwind(AssertUnwindSafe(|| {
                PreparedAnalysis::new(&group.config, &first_op, &mut |_| {}).map_err(String::from)
            }))
            .unwrap_or_else(|panic| Err(format!("internal error: {}", panic_text(&panic))));
            let prepared = match prepared {
                Ok(p) => p,
                Err(e) => {
                    for &i in todo {
                        emit(failed(i, Some(op_of(i)), e.clone()), None);
                    }
                    return;
                }
            };
            todo.par_iter().with_max_len(1).for_each(|&i| {
                let mut op = op_of(i);
                if !self.equilibrium_per_point {
                    // Normal forces from the equilibrium are those of the group's first point.
                    if op.high.normal_force == NormalForce::Equilibrium {
                        for (w, c) in [&mut op.high, &mut op.low]
                            .into_iter()
                            .zip(&prepared.model().contacts)
                        {
                            w.normal_force = NormalForce::Given(c.input.normal_force_n);
                        }
                    }
                }
                let result = catch_unwind(AssertUnwindSafe(|| {
                    prepared
                        .analyse_with(&op, ShareScope::UnstableAndLeastDamped)
                        .map_err(String::from)
                }))
                .unwrap_or_else(|panic| Err(format!("internal error: {}", panic_text(&panic))));
                match result {
                    Ok(report) => {
                        let mut used = op;
                        for (w, c) in [&mut used.high, &mut used.low]
                            .into_iter()
                            .zip(&report.contacts)
                        {
                            w.normal_force = NormalForce::Given(c.input.normal_force_n);
                        }
                        emit(
                            Executed {
                                index: i,
                                summary: Some(PointSummary::of(&report)),
                                op: Some(used),
                                error: None,
                            },
                            Some(&report),
                        );
                    }
                    Err(e) => emit(failed(i, Some(op), e), None),
                }
            });
        };
        rayon::scope(|scope| {
            for _ in 0..workers {
                scope.spawn(|_| loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((group, todo)) = pending.get(k) else {
                        break;
                    };
                    run_group(group, todo);
                });
            }
        });
        stats.into_inner().expect("stats")
    }
}

/// The text of a caught panic.
pub fn panic_text(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "panic".into())
}
