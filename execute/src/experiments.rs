//! The four move experiments of seed 002 sec. 5.5 on fresh youBot move demonstrations in the
//! work arena: pools of demonstrations generated from seeded start states, their start/end
//! snapshot pairs, and the recommender evaluated over random draws (the winning template per
//! count, win fractions, nDCG@1/@3 for entropy and conditional entropy).

use crate::error::{Context as _, Result};
use rayon::prelude::*;
use serde::Serialize;
use slhap_learning::relevance::{
    Demonstration, EvaluationRow, EvaluationSpec, ExperimentLabels, FrameRoles, KnowledgeBase, LabelSet, Measure, RelevanceConfig,
    Snapshot, evaluate, recommend,
};
use slhap_sim::Scene;
use slhap_sim::demonstration::{self as sim_demo, MoveExperiment, NoiseParams, SnapshotPhase, demonstrate_moves};
use slhap_sim::seed::derive;
use std::collections::BTreeMap;

/// The start/end snapshot pairs of a move recording, by demonstration index.
///
/// Every demonstration index must have exactly one start and one end snapshot; `source`
/// names the recording in errors.
pub fn move_demonstrations(rec: &sim_demo::Demonstration, source: &str) -> Result<Vec<Demonstration>> {
    if rec.snapshots.is_empty() {
        return Err(crate::invalid!("{source}: no /snapshots messages; expected a move recording (generate-moves or import-snapshots)"));
    }
    let mut by_demo: BTreeMap<usize, (Option<Snapshot>, Option<Snapshot>)> = BTreeMap::new();
    for s in &rec.snapshots {
        let slot = by_demo.entry(s.demo).or_default();
        let (target, phase) = match s.phase {
            SnapshotPhase::Start => (&mut slot.0, "start"),
            SnapshotPhase::End => (&mut slot.1, "end"),
        };
        if target.is_some() {
            return Err(crate::invalid!("{source}: demonstration {} has two {phase} snapshots, expected one", s.demo));
        }
        *target = Some(Snapshot(s.features.clone()));
    }
    by_demo
        .into_iter()
        .map(|(demo, pair)| match pair {
            (Some(start), Some(end)) => Ok(Demonstration { start, end }),
            (None, _) => Err(crate::invalid!("{source}: demonstration {demo} has no start snapshot")),
            (_, None) => Err(crate::invalid!("{source}: demonstration {demo} has no end snapshot")),
        })
        .collect()
}

/// What `run_experiments` does.
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentsSpec {
    /// Demonstrations generated per experiment.
    pub pool: usize,
    /// Demonstration counts evaluated (each 2..=pool).
    pub counts: Vec<usize>,
    /// Random draws per count.
    pub draws: usize,
    /// Seed of generation and draws.
    pub seed: u64,
    /// Measures evaluated.
    pub measures: Vec<Measure>,
}

impl ExperimentsSpec {
    /// `pool` demonstrations per experiment, `draws` random draws per count, seeded `seed`:
    /// counts 2..=min(12, pool), both measures.
    pub fn new(pool: usize, draws: usize, seed: u64) -> Result<Self> {
        if !(2..=100).contains(&pool) {
            return Err(crate::invalid!("pool {pool}: expected 2 to 100 demonstrations per experiment"));
        }
        if !(1..=100_000).contains(&draws) {
            return Err(crate::invalid!("draws {draws}: expected 1 to 100000"));
        }
        Ok(Self { pool, counts: (2..=pool.min(12)).collect(), draws, seed, measures: Measure::ALL.to_vec() })
    }
}

/// The evaluation of one experiment.
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentOutcome {
    /// Experiment name (`base-absolute`, ...).
    pub experiment: String,
    /// The template a correct recommendation picks.
    pub expected: String,
    /// Rows by count, then measure.
    pub rows: Vec<EvaluationRow>,
    /// Seed the pool was generated with.
    pub generation_seed: u64,
    /// Wall time of generating the pool (s).
    pub generation_seconds: f64,
}

impl ExperimentOutcome {
    /// The row of `count` demonstrations and `measure`.
    pub fn row(&self, count: usize, measure: Measure) -> Option<&EvaluationRow> {
        self.rows.iter().find(|r| r.demonstrations == count && r.measure == measure)
    }
}

/// Frame roles of the work arena's move experiments.
pub fn arena_roles() -> FrameRoles {
    FrameRoles::objects(sim_demo::OBJECT_1.replace(' ', "_"), sim_demo::OBJECT_2.replace(' ', "_"))
}

/// Freshly generated demonstrations of one experiment: the recording and its snapshot pairs.
#[derive(Debug, Clone)]
pub struct Pool {
    /// The recording, as `generate-moves` would write it.
    pub recording: sim_demo::Demonstration,
    /// Its start/end snapshot pairs, in demonstration order.
    pub demos: Vec<Demonstration>,
}

/// Generates `count` demonstrations of `e` (seeded `seed`) and pairs their snapshots.
pub fn generate_pool(scene: &Scene, e: MoveExperiment, count: usize, seed: u64, noise: &NoiseParams) -> Result<Pool> {
    let rec = demonstrate_moves(scene, e, count, seed, noise).context_with(|| format!("generating {count} {} demonstrations", e.name()))?;
    let demos = move_demonstrations(&rec, &format!("generated {}", e.name()))?;
    Ok(Pool { recording: rec, demos })
}

/// The work arena scene.
pub fn arena() -> Result<Scene> {
    Ok(Scene::builtin("work_arena")?)
}

/// The labels of experiment `e`, or an error saying the labels file lacks it.
pub fn labels_of(labels: &LabelSet, e: MoveExperiment) -> Result<&ExperimentLabels> {
    labels.experiment(e.name()).ok_or_else(|| crate::invalid!("the labels have no experiment `{}`", e.name()))
}

/// The four experiments: a pool of fresh demonstrations each, evaluated over random draws;
/// `progress` hears of each pool generated and each experiment evaluated.
///
/// Returns the outcomes and the pools (in `MoveExperiment::ALL` order).
pub fn run_experiments(
    kb: &KnowledgeBase,
    labels: &LabelSet,
    config: &RelevanceConfig,
    spec: &ExperimentsSpec,
    progress: crate::ProgressFn,
) -> Result<(Vec<ExperimentOutcome>, Vec<Pool>)> {
    let scene = arena()?;
    let noise = NoiseParams::default();
    for e in MoveExperiment::ALL {
        labels_of(labels, e)?;
    }
    let total = MoveExperiment::ALL.len() * 2;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |stage: &str| progress(&crate::Progress::new(stage, done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, total));
    let generating = format!("generating {} demonstrations each", spec.pool);
    let pools: Vec<Result<(Pool, f64)>> = MoveExperiment::ALL
        .par_iter()
        .enumerate()
        .map(|(k, &e)| {
            let t = std::time::Instant::now();
            let r = generate_pool(&scene, e, spec.pool, derive(spec.seed, k as u64 + 1), &noise);
            tick(&generating);
            r.map(|p| (p, t.elapsed().as_secs_f64()))
        })
        .collect();
    let pools: Vec<(Pool, f64)> = pools.into_iter().collect::<Result<_>>()?;
    let evaluating = format!("evaluating {} draws per count", spec.draws);
    let roles = arena_roles();
    let mut outcomes = Vec::new();
    for (k, (&e, (pool, secs))) in MoveExperiment::ALL.iter().zip(&pools).enumerate() {
        let lab = labels_of(labels, e)?;
        let eval = EvaluationSpec {
            counts: spec.counts.clone(),
            draws: spec.draws,
            seed: derive(spec.seed, 100 + k as u64 + 1),
            measures: spec.measures.clone(),
        };
        let rows = evaluate(kb, &roles, lab, &pool.demos, config, &eval).context_with(|| format!("experiment {}", e.name()))?;
        outcomes.push(ExperimentOutcome {
            experiment: e.name().to_string(),
            expected: lab.expected.clone(),
            rows,
            generation_seed: derive(spec.seed, k as u64 + 1),
            generation_seconds: *secs,
        });
        tick(&evaluating);
    }
    Ok((outcomes, pools.into_iter().map(|(p, _)| p).collect()))
}

/// The winners of the four experiments with `n` fresh demonstrations each (the pipeline's stage).
#[derive(Debug, Clone, Serialize)]
pub struct QuickWinner {
    /// Experiment name.
    pub experiment: String,
    /// Expected template.
    pub expected: String,
    /// Winner under entropy.
    pub entropy: String,
    /// Winner under conditional entropy.
    pub conditional: String,
}

/// Generates `n` demonstrations per experiment (seeded from `seed`) and ranks them with both
/// measures, with the knowledge base `kb` and the expert `labels`.
pub fn quick_winners(kb: &KnowledgeBase, labels: &LabelSet, n: usize, seed: u64) -> Result<Vec<QuickWinner>> {
    let config = RelevanceConfig::default();
    let scene = arena()?;
    let roles = arena_roles();
    let noise = NoiseParams::default();
    MoveExperiment::ALL
        .par_iter()
        .enumerate()
        .map(|(k, &e)| {
            let demos = generate_pool(&scene, e, n, derive(seed, k as u64 + 1), &noise)?.demos;
            let winner = |m: Measure| -> Result<String> {
                let r = recommend(kb, &roles, &demos, &config, m)?;
                Ok(r.winner().map(|w| w.template.clone()).unwrap_or_default())
            };
            Ok(QuickWinner {
                experiment: e.name().to_string(),
                expected: labels_of(labels, e)?.expected.clone(),
                entropy: winner(Measure::Entropy)?,
                conditional: winner(Measure::Conditional)?,
            })
        })
        .collect()
}
