//! Table 1 of seed 000: every passage primitive planned with each planner variant over seeded
//! trials, in a scene or a perturbation of it, from the TSR chains learned from demonstrations.

use crate::error::{ExecuteError, Result};
use crate::feasibility::{Perturbation, feasibility};
use crate::planning::{Step, Trial, trial};
use crate::skill::{Case, Learned, planning_world};
use rayon::prelude::*;
use slhap_learning::plan::{Constraints, SamplerKind, Variant as PlanVariant};
use slhap_sim::progress::{Counter, ProgressFn};

/// The name of a planner variant in Table 1.
pub fn variant_name(v: PlanVariant) -> &'static str {
    match v {
        PlanVariant::RrtConnect => "RRT-Connect",
        PlanVariant::BridgeSampling => "bridge sampling",
        PlanVariant::Guiding => "CBiRRT guiding",
        PlanVariant::PoseAndGuiding => "CBiRRT pose+guiding",
        PlanVariant::RrtConnectWaypoints => "RRT-Connect waypoints",
        PlanVariant::GuidingOneLeg => "CBiRRT guiding 1 leg",
        PlanVariant::PoseAndGuidingOneLeg => "CBiRRT pose+guid. 1 leg",
    }
}

/// The planner seed of trial `t` of a cell (also the seed of its query, `planning::query`).
pub fn trial_seed(t: usize) -> u64 {
    1000 + t as u64
}

/// One cell of Table 1.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Cell {
    /// Primitive.
    pub primitive: String,
    /// Planner variant.
    pub variant: String,
    /// Whether the row is one of seed 000's four or an ablation.
    pub ablation: bool,
    /// The extension step every variant of the table used.
    pub step: Step,
    /// Where its random targets came from.
    pub sampler: SamplerKind,
    /// Which learned TSRs constrained it.
    pub constraints: Constraints,
    /// Whether it planned one leg per segment through the demonstrated boundary poses.
    pub waypoints: bool,
    /// Successful trials.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
    /// Median wall time of all trials (s).
    pub median_seconds: f64,
    /// Median planner iterations of all trials.
    pub median_iterations: f64,
    /// 90th percentile wall time (s).
    pub p90_seconds: f64,
    /// Deepest penetration any successful path showed in the fine re-check (m).
    pub worst_recheck_depth: f64,
    /// How the trials ended (planner status, and `deep` for a solved path
    /// that failed the fine re-check), with counts.
    pub outcomes: Vec<(String, usize)>,
}

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Table 1 of a set of cases, with their `learned` TSRs ([`learn_cases`]), under a
/// perturbation, every variant with extension step `step`; and the learning time per primitive.
#[allow(clippy::too_many_arguments)]
pub fn table1(
    cases: &[Case],
    learned: &[Learned],
    variants: &[PlanVariant],
    step: Step,
    trials: usize,
    time_limit: f64,
    max_iterations: Option<usize>,
    perturb: &Perturbation,
    progress: ProgressFn,
) -> Result<(Vec<Cell>, Vec<(String, f64)>)> {
    if learned.len() != cases.len() {
        return Err(ExecuteError::invalid(format!("{} cases but {} learned TSR chains", cases.len(), learned.len())));
    }
    let timings: Vec<(String, f64)> = cases.iter().zip(learned).map(|(c, l)| (c.primitive().name().to_string(), l.seconds)).collect();
    let mut worlds = Vec::new();
    for c in cases {
        let (w, r, target) = planning_world(c, perturb)?;
        worlds.push((feasibility(&w, target)?, r));
    }
    let jobs: Vec<(usize, PlanVariant, usize)> =
        (0..cases.len()).flat_map(|c| variants.iter().flat_map(move |&v| (0..trials).map(move |t| (c, v, t)))).collect();
    let counter = Counter::new("planning trials", jobs.len(), progress);
    let results: Vec<Result<Trial>> = jobs
        .par_iter()
        .map(|&(c, v, t)| {
            let (f, r) = &worlds[c];
            let out = trial(f, &learned[c].tsr, r, v, step, time_limit, max_iterations, trial_seed(t));
            counter.inc();
            out
        })
        .collect();
    let mut cells = Vec::new();
    for (ci, c) in cases.iter().enumerate() {
        for &v in variants {
            let rs: Vec<&Trial> =
                jobs.iter().zip(&results).filter(|((cc, vv, _), _)| *cc == ci && *vv == v).filter_map(|(_, r)| r.as_ref().ok()).collect();
            if let Some(Err(e)) = jobs.iter().zip(&results).find(|((cc, vv, _), r)| *cc == ci && *vv == v && r.is_err()).map(|(_, r)| r) {
                return Err(ExecuteError::invalid(format!("{} {}: {e}", c.primitive().name(), variant_name(v))));
            }
            let times: Vec<f64> = rs.iter().map(|t| t.seconds).collect();
            cells.push(Cell {
                primitive: c.primitive().name().into(),
                variant: variant_name(v).into(),
                ablation: !PlanVariant::ALL.contains(&v),
                step,
                sampler: v.sampler(),
                constraints: v.constraints(),
                waypoints: v.waypoints(),
                successes: rs.iter().filter(|t| t.success).count(),
                trials: rs.len(),
                median_iterations: quantile(rs.iter().map(|t| t.iterations as f64).collect(), 0.5),
                median_seconds: quantile(times.clone(), 0.5),
                p90_seconds: quantile(times, 0.9),
                worst_recheck_depth: rs.iter().filter(|t| t.success).map(|t| t.recheck_depth).fold(0.0, f64::max),
                outcomes: {
                    let mut o: Vec<(String, usize)> = Vec::new();
                    for t in &rs {
                        let k = if t.status == "Solved" && !t.success {
                            format!("Solved but {:.3} mm deep", t.recheck_depth * 1e3)
                        } else {
                            t.status.clone()
                        };
                        match o.iter_mut().find(|(x, _)| *x == k) {
                            Some((_, n)) => *n += 1,
                            None => o.push((k, 1)),
                        }
                    }
                    o
                },
            });
        }
    }
    Ok((cells, timings))
}
