//! `slhap recommend`: the relevance-template recommender of seed 002 on move
//! recordings (ranked templates with β), and the four experiments of its
//! section 5.5 from freshly generated demonstrations (winners, nDCG@1/@3,
//! win fractions over random draws, and execution of the predicted goals).

use crate::UsageError;
use crate::move_execution::{self, ExecutionReport};
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use slhap_learning::relevance::{
    Demonstration, EvaluationRow, EvaluationSpec, ExperimentLabels, FrameRoles, KnowledgeBase, LabelSet, Measure, Ranking, RelevanceConfig,
    Snapshot, evaluate, recommend,
};
use slhap_sim::Scene;
use slhap_sim::demonstration::{self as sim_demo, MoveExperiment, NoiseParams, SnapshotPhase, demonstrate_moves};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `slhap recommend`.
#[derive(Args)]
pub struct RecommendArgs {
    /// A move recording with `/snapshots` (from `generate-moves` or `import-snapshots`).
    #[arg(required_unless_present = "experiments", conflicts_with = "experiments")]
    file: Option<PathBuf>,
    /// Relevance measure: entropy or conditional (H(end | start)); --experiments reports both.
    #[arg(long, default_value = "entropy")]
    measure: String,
    /// Use only the file's first N demonstrations (at least 2).
    #[arg(long, conflicts_with = "experiments")]
    demos: Option<usize>,
    /// Map a knowledge-base role to a recorded frame, e.g. `object_1=cube`
    /// (default: the file's metadata, then the knowledge base's defaults).
    #[arg(long = "role", value_name = "ROLE=FRAME", conflicts_with = "experiments")]
    roles: Vec<String>,
    /// Which experiment's expert labels to score the ranking against
    /// (default: the file's metadata; none for imported files).
    #[arg(long, conflicts_with = "experiments")]
    experiment: Option<String>,
    /// Run the four experiments of seed 002 sec. 5.5 on fresh demonstrations.
    #[arg(long)]
    experiments: bool,
    #[command(flatten)]
    spec: ExperimentArgs,
    /// With --experiments: execute the winning template's goal from N new start states per experiment.
    #[arg(long, value_name = "N")]
    execute: Option<usize>,
    /// Demonstrations the executed template and goal are learned from.
    #[arg(long, default_value_t = 3)]
    execute_demos: usize,
    /// Write the generated demonstrations to DIR/moves_<experiment>.mcap.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Knowledge base TOML (default: the shipped learning/data/move_templates.toml).
    #[arg(long)]
    kb: Option<PathBuf>,
    /// Expert labels TOML (default: the shipped learning/data/move_labels.toml).
    #[arg(long)]
    labels: Option<PathBuf>,
    /// α of β = −2 log p − αL (default 0.2).
    #[arg(long)]
    alpha: Option<f64>,
    /// The original code's choices (plain 9-bin grid, mean-difference change test, no part gate, α → 0).
    #[arg(long)]
    original: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// How the experiments are run: pool size, draws and seed (shared by `recommend --experiments` and `plot relevance`).
#[derive(Args, Clone, Copy)]
pub struct ExperimentArgs {
    /// Random draws of which demonstrations are used, per experiment and count.
    #[arg(long, default_value_t = 50)]
    pub draws: usize,
    /// Demonstrations generated per experiment (the pool the draws take from; 2..12 are evaluated up to it).
    #[arg(long, default_value_t = 12)]
    pub pool: usize,
    /// Seed of the generated demonstrations, the draws and the execution trials.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Loads the knowledge base and the labels (shipped or from files).
pub fn load_kb_and_labels(kb: Option<&Path>, labels: Option<&Path>) -> anyhow::Result<(KnowledgeBase, LabelSet)> {
    let kb_given = kb.is_some();
    let kb = match kb {
        None => KnowledgeBase::move_default()?,
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| UsageError(format!("--kb {}: {e}", p.display())))?;
            KnowledgeBase::from_toml_str(&text).map_err(|e| UsageError(format!("{}: {e}", p.display())))?
        }
    };
    let labels = match labels {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| UsageError(format!("--labels {}: {e}", p.display())))?;
            LabelSet::from_toml_str(&text, &kb).map_err(|e| UsageError(format!("{}: {e}", p.display())))?
        }
        // A user's own knowledge base need not match the shipped labels: then rank without labels.
        None if kb_given => LabelSet::move_default(&kb).unwrap_or(LabelSet { experiments: Vec::new() }),
        None => LabelSet::move_default(&kb)?,
    };
    Ok((kb, labels))
}

/// The relevance configuration of the command-line flags.
pub fn config_of(original: bool, alpha: Option<f64>) -> Result<RelevanceConfig, UsageError> {
    let mut c = if original { RelevanceConfig::original() } else { RelevanceConfig::default() };
    if let Some(a) = alpha {
        c.alpha = a;
    }
    c.validate().map_err(|e| UsageError(format!("--alpha: {e}")))?;
    Ok(c)
}

/// Parses `--measure`.
pub fn parse_measure(s: &str) -> Result<Measure, UsageError> {
    s.parse::<Measure>().map_err(|_| UsageError(format!("--measure `{s}`: expected `entropy` or `conditional`")))
}

/// The start/end snapshot pairs of a move recording, by demonstration index.
///
/// Every demonstration index must have exactly one start and one end snapshot; `source`
/// names the recording in errors.
pub fn move_demonstrations(rec: &sim_demo::Demonstration, source: &str) -> Result<Vec<Demonstration>, UsageError> {
    if rec.snapshots.is_empty() {
        return Err(UsageError(format!(
            "{source}: no /snapshots messages; expected a move recording (generate-moves or import-snapshots)"
        )));
    }
    let mut by_demo: BTreeMap<usize, (Option<Snapshot>, Option<Snapshot>)> = BTreeMap::new();
    for s in &rec.snapshots {
        let slot = by_demo.entry(s.demo).or_default();
        let (target, phase) = match s.phase {
            SnapshotPhase::Start => (&mut slot.0, "start"),
            SnapshotPhase::End => (&mut slot.1, "end"),
        };
        if target.is_some() {
            return Err(UsageError(format!("{source}: demonstration {} has two {phase} snapshots, expected one", s.demo)));
        }
        *target = Some(Snapshot(s.features.clone()));
    }
    by_demo
        .into_iter()
        .map(|(demo, pair)| match pair {
            (Some(start), Some(end)) => Ok(Demonstration { start, end }),
            (None, _) => Err(UsageError(format!("{source}: demonstration {demo} has no start snapshot"))),
            (_, None) => Err(UsageError(format!("{source}: demonstration {demo} has no end snapshot"))),
        })
        .collect()
}

/// Frame roles of a recording: its metadata's `object_1`/`object_2`, then `--role ROLE=FRAME` overrides.
pub fn roles_of(rec: &sim_demo::Demonstration, overrides: &[String]) -> Result<FrameRoles, UsageError> {
    let mut roles = FrameRoles::new();
    for key in ["object_1", "object_2"] {
        if let Some(frame) = rec.meta.extra.get(key) {
            roles = roles.with(key, frame.replace(' ', "_"));
        }
    }
    for o in overrides {
        let Some((role, frame)) = o.split_once('=').filter(|(r, f)| !r.is_empty() && !f.is_empty()) else {
            return Err(UsageError(format!("--role `{o}`: expected ROLE=FRAME, e.g. object_1=cube")));
        };
        roles = roles.with(role.trim(), frame.trim());
    }
    Ok(roles)
}

/// The ranking of one recording, with its scores against the labels when known.
#[derive(Debug, Clone, Serialize)]
pub struct FileRecommendation {
    /// The recording.
    pub file: String,
    /// Demonstrations used.
    pub demonstrations: usize,
    /// Frame roles used.
    pub roles: BTreeMap<String, String>,
    /// The ranking, best first.
    pub ranking: Ranking,
    /// The experiment whose labels scored it, if any.
    pub experiment: Option<String>,
    /// Expected template of that experiment.
    pub expected: Option<String>,
    /// nDCG@1 against the labels.
    pub ndcg_at_1: Option<f64>,
    /// nDCG@3 against the labels.
    pub ndcg_at_3: Option<f64>,
}

/// Runs `slhap recommend`.
pub fn run(a: RecommendArgs) -> anyhow::Result<()> {
    let (kb, labels) = load_kb_and_labels(a.kb.as_deref(), a.labels.as_deref())?;
    let config = config_of(a.original, a.alpha)?;
    if a.experiments {
        return run_experiments_command(&a, &kb, &labels, &config);
    }
    if a.execute.is_some() {
        return Err(UsageError("--execute needs --experiments (the start states come from the experiments' generator)".into()).into());
    }
    // clap requires FILE unless --experiments is given.
    let file = a.file.as_ref().ok_or_else(|| UsageError("FILE: expected a move recording".into()))?;
    let measure = parse_measure(&a.measure)?;
    let (rec, note) = crate::commands::inspect::load(file)?;
    if let Some(n) = note {
        eprintln!("warning: {n}");
    }
    let source = file.display().to_string();
    let demo = &rec.demonstration;
    let mut demos = move_demonstrations(demo, &source)?;
    if demos.len() < 2 {
        return Err(UsageError(format!("{source}: {} demonstration(s), the recommender needs at least 2", demos.len())).into());
    }
    if let Some(n) = a.demos {
        if n < 2 || n > demos.len() {
            return Err(UsageError(format!("--demos {n}: expected 2 to {} (the demonstrations in {source})", demos.len())).into());
        }
        demos.truncate(n);
    }
    let roles = roles_of(demo, &a.roles)?;
    let ranking = recommend(&kb, &roles, &demos, &config, measure).map_err(|e| UsageError(format!("{source}: {e}")))?;
    let experiment = a.experiment.clone().or_else(|| demo.meta.extra.get("experiment").cloned());
    let lab: Option<&ExperimentLabels> = match &experiment {
        Some(name) => Some(labels.experiment(name).ok_or_else(|| {
            let known: Vec<&str> = labels.experiments.iter().map(|e| e.name.as_str()).collect();
            UsageError(format!("--experiment `{name}`: no labels for it (labelled: {})", known.join(", ")))
        })?),
        None => None,
    };
    let out = FileRecommendation {
        file: source,
        demonstrations: demos.len(),
        roles: roles.0.clone(),
        experiment: experiment.clone(),
        expected: lab.map(|l| l.expected.clone()),
        ndcg_at_1: lab.map(|l| l.ndcg(&ranking, 1)).transpose()?,
        ndcg_at_3: lab.map(|l| l.ndcg(&ranking, 3)).transpose()?,
        ranking,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_ranking(&kb, &out, lab);
    }
    Ok(())
}

/// The 1-based number of a template in knowledge-base order (the report's T1, T2, ...).
pub fn template_number(kb: &KnowledgeBase, name: &str) -> usize {
    kb.templates.iter().position(|t| t.name == name).map_or(0, |i| i + 1)
}

fn print_ranking(kb: &KnowledgeBase, r: &FileRecommendation, lab: Option<&ExperimentLabels>) {
    println!(
        "{}: {} demonstrations, measure {}, α = {}",
        r.file,
        r.demonstrations,
        r.ranking.measure,
        if r.ranking.alpha < 1e-6 { "0⁺".to_string() } else { format!("{}", r.ranking.alpha) }
    );
    if !r.roles.is_empty() {
        let roles: Vec<String> = r.roles.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        println!("roles: {}", roles.join(", "));
    }
    println!();
    println!(
        "{:>4}  {:<4} {:<37} {:<5} {:<9} {:<12} {:>2} {:>8} {:>8}  notes",
        "rank", "T", "template", "part", "metric", "type", "L", "ΣE", "β"
    );
    for (i, s) in r.ranking.scores.iter().enumerate() {
        let mut notes = Vec::new();
        if s.unchanged > 0 {
            notes.push(format!("{} unchanged", s.unchanged));
        }
        if s.unconverged > 0 {
            notes.push(format!("{} not converged", s.unconverged));
        }
        if !s.part_moved {
            notes.push(format!("{} did not move", s.part));
        }
        if let Some(g) = lab.and_then(|l| l.label(&s.template)) {
            notes.push(format!("label {g}"));
        }
        println!(
            "{:>4}  T{:<3} {:<37} {:<5} {:<9} {:<12} {:>2} {:>8.3} {:>8.3}  {}",
            i + 1,
            template_number(kb, &s.template),
            s.template,
            s.part,
            s.metric.to_string(),
            s.template_type.to_string(),
            s.features,
            s.cost,
            s.beta,
            notes.join(", ")
        );
    }
    if let (Some(e), Some(x), Some(n1), Some(n3)) = (&r.experiment, &r.expected, r.ndcg_at_1, r.ndcg_at_3) {
        let hit = r.ranking.winner().is_some_and(|w| &w.template == x);
        println!();
        println!("experiment {e}: expected {x} — {}; nDCG@1 {n1:.3}, nDCG@3 {n3:.3}", if hit { "recommended" } else { "not recommended" });
    }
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
    /// The spec of `--pool`, `--draws`, `--seed`: counts 2..=min(12, pool), both measures.
    pub fn new(a: &ExperimentArgs) -> Result<Self, UsageError> {
        let ExperimentArgs { pool, draws, seed } = *a;
        if !(2..=100).contains(&pool) {
            return Err(UsageError(format!("--pool {pool}: expected 2 to 100 demonstrations per experiment")));
        }
        if !(1..=100_000).contains(&draws) {
            return Err(UsageError(format!("--draws {draws}: expected 1 to 100000")));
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

/// A seed for item `salt` of a run seeded `seed` (splitmix64 finaliser).
pub fn derive_seed(seed: u64, salt: u64) -> u64 {
    let mut z = seed ^ salt.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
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
pub fn generate_pool(scene: &Scene, e: MoveExperiment, count: usize, seed: u64, noise: &NoiseParams) -> anyhow::Result<Pool> {
    let rec = demonstrate_moves(scene, e, count, seed, noise).with_context(|| format!("generating {count} {} demonstrations", e.name()))?;
    let demos = move_demonstrations(&rec, &format!("generated {}", e.name()))?;
    Ok(Pool { recording: rec, demos })
}

/// The work arena scene.
pub fn arena() -> anyhow::Result<Scene> {
    crate::scene_arg::load_scene(Some("builtin:work_arena"))
}

/// The labels of experiment `e`, or an error saying the labels file lacks it.
pub fn labels_of(labels: &LabelSet, e: MoveExperiment) -> Result<&ExperimentLabels, UsageError> {
    labels.experiment(e.name()).ok_or_else(|| UsageError(format!("the labels have no experiment `{}`", e.name())))
}

/// The four experiments: a pool of fresh demonstrations each, evaluated over random draws.
///
/// Returns the outcomes and the pools (in `MoveExperiment::ALL` order).
pub fn run_experiments(
    kb: &KnowledgeBase,
    labels: &LabelSet,
    config: &RelevanceConfig,
    spec: &ExperimentsSpec,
    progress: bool,
) -> anyhow::Result<(Vec<ExperimentOutcome>, Vec<Pool>)> {
    let scene = arena()?;
    let noise = NoiseParams::default();
    for e in MoveExperiment::ALL {
        labels_of(labels, e)?;
    }
    let bar = if progress { ProgressBar::new(MoveExperiment::ALL.len() as u64 * 2) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{msg:<32} {bar:30} {pos}/{len} [{elapsed_precise}]")?);
    bar.set_message(format!("generating {} demonstrations each", spec.pool));
    let pools: Vec<anyhow::Result<(Pool, f64)>> = MoveExperiment::ALL
        .par_iter()
        .enumerate()
        .map(|(k, &e)| {
            let t = std::time::Instant::now();
            let r = generate_pool(&scene, e, spec.pool, derive_seed(spec.seed, k as u64), &noise);
            bar.inc(1);
            r.map(|p| (p, t.elapsed().as_secs_f64()))
        })
        .collect();
    let pools: Vec<(Pool, f64)> = pools.into_iter().collect::<anyhow::Result<_>>()?;
    bar.set_message(format!("evaluating {} draws per count", spec.draws));
    let roles = arena_roles();
    let mut outcomes = Vec::new();
    for (k, (&e, (pool, secs))) in MoveExperiment::ALL.iter().zip(&pools).enumerate() {
        let lab = labels_of(labels, e)?;
        let eval = EvaluationSpec {
            counts: spec.counts.clone(),
            draws: spec.draws,
            seed: derive_seed(spec.seed, 100 + k as u64),
            measures: spec.measures.clone(),
        };
        let rows = evaluate(kb, &roles, lab, &pool.demos, config, &eval).with_context(|| format!("experiment {}", e.name()))?;
        outcomes.push(ExperimentOutcome {
            experiment: e.name().to_string(),
            expected: lab.expected.clone(),
            rows,
            generation_seed: derive_seed(spec.seed, k as u64),
            generation_seconds: *secs,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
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

/// Generates `n` demonstrations per experiment and ranks them with both measures.
pub fn quick_winners(n: usize, seed: u64) -> anyhow::Result<Vec<QuickWinner>> {
    let (kb, labels) = load_kb_and_labels(None, None)?;
    let config = RelevanceConfig::default();
    let scene = arena()?;
    let roles = arena_roles();
    let noise = NoiseParams::default();
    MoveExperiment::ALL
        .par_iter()
        .enumerate()
        .map(|(k, &e)| {
            let demos = generate_pool(&scene, e, n, derive_seed(seed, k as u64), &noise)?.demos;
            let winner = |m: Measure| -> anyhow::Result<String> {
                let r = recommend(&kb, &roles, &demos, &config, m)?;
                Ok(r.winner().map(|w| w.template.clone()).unwrap_or_default())
            };
            Ok(QuickWinner {
                experiment: e.name().to_string(),
                expected: labels_of(&labels, e)?.expected.clone(),
                entropy: winner(Measure::Entropy)?,
                conditional: winner(Measure::Conditional)?,
            })
        })
        .collect()
}

/// Demonstrations per experiment in the pipeline's relevance stage (the seed's "three demonstrations").
pub const PIPELINE_DEMOS: usize = 3;

/// Prints the pipeline's winners table.
pub fn quick_winners_text(w: &[QuickWinner], n: usize) -> anyhow::Result<String> {
    let mut out = String::new();
    let kb_names = &KnowledgeBase::move_default()?;
    writeln!(out, "  {:<14} {:<32} {:<38} conditional entropy", "experiment", "expected", "entropy")?;
    for q in w {
        let mark = |t: &str| if t == q.expected { "ok" } else { "--" };
        writeln!(
            out,
            "  {:<14} {:<32} {} T{:<3}{:<31} {} T{:<3}{}",
            q.experiment,
            q.expected,
            mark(&q.entropy),
            template_number(kb_names, &q.entropy),
            q.entropy,
            mark(&q.conditional),
            template_number(kb_names, &q.conditional),
            q.conditional
        )?;
    }
    let hits = w.iter().filter(|q| q.entropy == q.expected).count();
    let chits = w.iter().filter(|q| q.conditional == q.expected).count();
    writeln!(out, "  {n} demonstrations each: entropy picks the expected template in {hits} of 4, conditional entropy in {chits} of 4")?;
    Ok(out)
}

/// Everything `recommend --experiments` reports.
#[derive(Debug, Clone, Serialize)]
struct ExperimentsReport {
    spec: ExperimentsSpec,
    alpha: f64,
    experiments: Vec<ExperimentOutcome>,
    execution: Vec<ExecutionReport>,
    timings: BTreeMap<String, f64>,
}

fn run_experiments_command(a: &RecommendArgs, kb: &KnowledgeBase, labels: &LabelSet, config: &RelevanceConfig) -> anyhow::Result<()> {
    let spec = ExperimentsSpec::new(&a.spec)?;
    if let Some(n) = a.execute
        && !(1..=1000).contains(&n)
    {
        return Err(UsageError(format!("--execute {n}: expected 1 to 1000 start states")).into());
    }
    if a.execute.is_some() && !(2..=a.spec.pool).contains(&a.execute_demos) {
        return Err(UsageError(format!("--execute-demos {}: expected 2 to --pool ({})", a.execute_demos, a.spec.pool)).into());
    }
    let mut timings = BTreeMap::new();
    let t = std::time::Instant::now();
    let (outcomes, pools) = run_experiments(kb, labels, config, &spec, !a.json)?;
    timings.insert("experiments".to_string(), t.elapsed().as_secs_f64());
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
        for (e, pool) in MoveExperiment::ALL.iter().zip(&pools) {
            let path = dir.join(format!("moves_{}.mcap", e.name()));
            slhap_recorder::write::write_demonstration(&path, &pool.recording)?;
        }
    }
    let mut execution = Vec::new();
    if let Some(n) = a.execute {
        let t = std::time::Instant::now();
        let scene = arena()?;
        let roles = arena_roles();
        let bar = if a.json { ProgressBar::hidden() } else { ProgressBar::new((n * MoveExperiment::ALL.len()) as u64) };
        bar.set_style(ProgressStyle::with_template("{msg:<32} {bar:30} {pos}/{len} [{elapsed_precise}]")?);
        bar.set_message("executing predicted goals");
        for (k, (&e, pool)) in MoveExperiment::ALL.iter().zip(&pools).enumerate() {
            let learn = &pool.demos[..a.execute_demos];
            let ranking = recommend(kb, &roles, learn, config, Measure::Entropy)?;
            let template = ranking.winner().map(|w| w.template.clone()).unwrap_or_default();
            let report = move_execution::execute_experiment(
                &scene,
                kb,
                &roles,
                e,
                learn,
                &template,
                n,
                derive_seed(a.spec.seed, 200 + k as u64),
                &NoiseParams::default(),
                &bar,
            )?;
            execution.push(report);
        }
        bar.finish_and_clear();
        timings.insert("execution".to_string(), t.elapsed().as_secs_f64());
    }
    let report = ExperimentsReport { spec, alpha: config.alpha, experiments: outcomes, execution, timings };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_experiments(kb, &report);
    }
    Ok(())
}

fn short(kb: &KnowledgeBase, template: &str) -> String {
    format!("T{} {template}", template_number(kb, template))
}

fn print_experiments(kb: &KnowledgeBase, r: &ExperimentsReport) {
    let s = &r.spec;
    println!(
        "seed 002 sec. 5.5: four move experiments, {} fresh demonstrations each (seed {}), {} random draws per count, α = {}",
        s.pool, s.seed, s.draws, r.alpha
    );
    for o in &r.experiments {
        println!();
        println!("experiment {} — expected {} (pool generated in {:.1} s)", o.experiment, short(kb, &o.expected), o.generation_seconds);
        println!(
            "  {:>5} | {:<41} {:>5} {:>6} {:>6} | {:<41} {:>5} {:>6} {:>6}",
            "demos",
            "entropy: most frequent winner",
            "win",
            "nDCG@1",
            "nDCG@3",
            "conditional: most frequent winner",
            "win",
            "nDCG@1",
            "nDCG@3"
        );
        for &n in &s.counts {
            let cell = |m: Measure| match o.row(n, m) {
                Some(row) => format!(
                    "{:<41} {:>4.0}% {:>6.3} {:>6.3}",
                    row.winners.first().map(|w| short(kb, &w.template)).unwrap_or_default(),
                    100.0 * row.win_fraction,
                    row.mean_ndcg_at_1,
                    row.mean_ndcg_at_3
                ),
                None => String::new(),
            };
            println!("  {n:>5} | {} | {}", cell(Measure::Entropy), cell(Measure::Conditional));
        }
    }
    println!();
    println!("summary with 3 demonstrations (expected template wins / draws):");
    for o in &r.experiments {
        let f = |m: Measure| o.row(3, m).map_or("n/a".to_string(), |row| format!("{:.1}%", 100.0 * row.win_fraction));
        println!("  {:<14} entropy {:>6}   conditional {:>6}", o.experiment, f(Measure::Entropy), f(Measure::Conditional));
    }
    let mean = |m: Measure| {
        let v: Vec<f64> = r.experiments.iter().filter_map(|o| o.row(3, m)).map(|row| row.win_fraction).collect();
        if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 }
    };
    println!(
        "  {:<14} entropy {:>5.1}%   conditional {:>5.1}%   (seed 002: 100% and 62.8%)",
        "all four",
        100.0 * mean(Measure::Entropy),
        100.0 * mean(Measure::Conditional)
    );
    if !r.execution.is_empty() {
        println!();
        println!("execution: the winning template's goal from new start states, driven by the youBot's controllers");
        for x in &r.execution {
            println!(
                "  {:<14} {:<41} learned from {} demos: {}/{} reached{}",
                x.experiment,
                short(kb, &x.template),
                x.demonstrations,
                x.successes,
                x.trials.len(),
                if x.failures().is_empty() { String::new() } else { format!(" (failed: {})", x.failures().join("; ")) }
            );
        }
    }
    println!();
    let t: Vec<String> = r.timings.iter().map(|(k, v)| format!("{k} {v:.1} s")).collect();
    println!("time: {}", t.join(", "));
}

/// Runs the four move experiments of `spec` and draws their nDCG bars to `bars` (and the grid of
/// selected templates to `grid`).
pub fn draw_experiment_plots(
    bars: &Path,
    grid: Option<&Path>,
    spec: &ExperimentsSpec,
    progress: bool,
) -> anyhow::Result<Vec<ExperimentOutcome>> {
    let (kb, labels) = load_kb_and_labels(None, None)?;
    let (outcomes, _) = run_experiments(&kb, &labels, &RelevanceConfig::default(), spec, progress)?;
    crate::plots::relevance::ndcg_bars(&outcomes, Measure::Entropy, bars)?;
    if let Some(g) = grid {
        crate::plots::relevance::winner_grid(&outcomes, &kb, g)?;
    }
    Ok(outcomes)
}

/// `slhap plot relevance`: runs the experiments and draws the nDCG bars (and the grid).
pub fn run_plot(out: &Path, grid: Option<&Path>, experiments: &ExperimentArgs) -> anyhow::Result<()> {
    let spec = ExperimentsSpec::new(experiments)?;
    let outcomes = draw_experiment_plots(out, grid, &spec, true)?;
    println!("wrote {}", out.display());
    if let Some(g) = grid {
        println!("wrote {}", g.display());
    }
    for o in &outcomes {
        let n3: Vec<String> =
            spec.counts.iter().filter_map(|&n| o.row(n, Measure::Entropy)).map(|r| format!("{:.2}", r.mean_ndcg_at_3)).collect();
        println!(
            "  {:<14} nDCG@3 (entropy) for {}..{} demos: {}",
            o.experiment,
            spec.counts[0],
            spec.counts[spec.counts.len() - 1],
            n3.join(" ")
        );
    }
    Ok(())
}
