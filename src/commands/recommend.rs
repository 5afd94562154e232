//! `slhap recommend`: the relevance-template recommender of seed 002 on move
//! recordings (ranked templates with β), and the four experiments of its
//! section 5.5 from freshly generated demonstrations (winners, nDCG@1/@3,
//! win fractions over random draws, and execution of the predicted goals).

use crate::UsageError;
use crate::args::{ExperimentArgs, config_of, load_kb_and_labels, parse_measure};
use crate::commands::recommend_draws::{draws_text, file_draws, parse_counts};
use crate::text::relevance::template_number;
use anyhow::Context;
use clap::Args;
use serde::Serialize;
use slhap_execute::experiments::{ExperimentOutcome, ExperimentsSpec, arena, arena_roles, move_demonstrations, run_experiments};
use slhap_execute::moves::{ExecutionReport, execute_experiment};
use slhap_learning::relevance::{
    Demonstration, ExperimentLabels, FrameRoles, KnowledgeBase, LabelSet, Measure, Ranking, RelevanceConfig, RelevanceError, recommend,
};
use slhap_sim::demonstration::{self as sim_demo, MoveExperiment, NoiseParams};
use std::collections::BTreeMap;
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
    /// Rank --draws random subsets of the file's demonstrations per count, e.g. `2..12`,
    /// `3` or `2,3,6`, and report how often each template wins (seeded by --seed).
    #[arg(long, value_name = "COUNTS", conflicts_with = "experiments")]
    counts: Option<String>,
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
    /// What to do with missing values: `carry` (default: an object's pose lost in one snapshot
    /// is taken from the demonstration's other one, then each feature is scored on the
    /// demonstrations that have it with the gap correction), `correct` (no carrying) or
    /// `plain` (neither: the plug-in entropy of whatever is there).
    #[arg(long, default_value = "carry", value_name = "RULE")]
    gap_rule: String,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// The frames a recording's snapshots hold (`<frame>_x` .. `<frame>_ow`).
fn recorded_frames(rec: &sim_demo::Demonstration) -> std::collections::BTreeSet<&str> {
    rec.snapshots.iter().flat_map(|s| s.features.keys()).filter_map(|f| slhap_recorder::snapshot_import::pose_frame(f)).collect()
}

/// Frame roles of a recording: its metadata's `object_1`/`object_2`, then frames named like
/// the knowledge base's roles, then `--role ROLE=FRAME` overrides.
pub fn roles_of(kb: &KnowledgeBase, rec: &sim_demo::Demonstration, overrides: &[String]) -> Result<FrameRoles, UsageError> {
    let mut roles = FrameRoles::new();
    for key in ["object_1", "object_2"] {
        if let Some(frame) = rec.meta.extra.get(key) {
            roles = roles.with(key, frame.replace(' ', "_"));
        }
    }
    roles = kb.roles_named_like_frames(&roles, recorded_frames(rec));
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

/// A move recording's demonstrations, ready to rank.
pub struct FileInput {
    /// The file, as given.
    pub source: String,
    /// Its start/end snapshot pairs (the first `--demos` of them).
    pub demos: Vec<Demonstration>,
    /// Frame roles: metadata, frames named like roles, then `--role`.
    pub roles: FrameRoles,
    /// The experiment whose labels apply (`--experiment`, else the file's metadata).
    pub experiment: Option<String>,
    /// Frames the file records, for error messages.
    frames: Vec<String>,
}

impl FileInput {
    /// Reads `file` (recovering a damaged one, with a warning), keeps its first `limit` demonstrations.
    pub fn load(kb: &KnowledgeBase, file: &Path, limit: Option<usize>, roles: &[String], experiment: Option<&str>) -> anyhow::Result<Self> {
        let (rec, note) = crate::args::load_recording(file)?;
        if let Some(n) = note {
            eprintln!("warning: {n}");
        }
        let source = file.display().to_string();
        let demo = &rec.demonstration;
        let mut demos = move_demonstrations(demo, &source).map_err(|e| UsageError(e.to_string()))?;
        if demos.len() < 2 {
            return Err(UsageError(format!("{source}: {} demonstration(s), the recommender needs at least 2", demos.len())).into());
        }
        if let Some(n) = limit {
            if n < 2 || n > demos.len() {
                return Err(UsageError(format!("--demos {n}: expected 2 to {} (the demonstrations in {source})", demos.len())).into());
            }
            demos.truncate(n);
        }
        Ok(Self {
            roles: roles_of(kb, demo, roles)?,
            experiment: experiment.map(str::to_string).or_else(|| demo.meta.extra.get("experiment").cloned()),
            frames: recorded_frames(demo).into_iter().map(str::to_string).collect(),
            demos,
            source,
        })
    }

    /// A relevance error as a usage error naming the file; an unmapped role says how to name it.
    pub fn usage_error(&self, e: RelevanceError) -> UsageError {
        match &e {
            // The usual case of an imported file, whose metadata names no roles: say how to name them.
            RelevanceError::UnmappedRole { role, .. } => UsageError(format!(
                "{}: {e}; name it with --role {role}=FRAME (the file's frames: {})",
                self.source,
                self.frames.join(", ")
            )),
            _ => UsageError(format!("{}: {e}", self.source)),
        }
    }

    /// The labels of the file's experiment, if it names one; an unknown name is an error.
    pub fn labels<'a>(&self, labels: &'a LabelSet) -> Result<Option<&'a ExperimentLabels>, UsageError> {
        let Some(name) = &self.experiment else { return Ok(None) };
        labels.experiment(name).map(Some).ok_or_else(|| {
            let known: Vec<&str> = labels.experiments.iter().map(|e| e.name.as_str()).collect();
            UsageError(format!("--experiment `{name}`: no labels for it (labelled: {})", known.join(", ")))
        })
    }
}

/// Runs `slhap recommend`.
pub fn run(a: RecommendArgs) -> anyhow::Result<()> {
    let (kb, labels) = load_kb_and_labels(a.kb.as_deref(), a.labels.as_deref())?;
    let mut config = config_of(a.original, a.alpha)?;
    let kb = match a.gap_rule.as_str() {
        "carry" => kb,
        "correct" => kb.without_still_roles(),
        "plain" => {
            config.gap_correction = false;
            kb.without_still_roles()
        }
        other => return Err(UsageError(format!("--gap-rule `{other}`: expected carry, correct or plain")).into()),
    };
    if a.experiments {
        return run_experiments_command(&a, &kb, &labels, &config);
    }
    if a.execute.is_some() {
        return Err(UsageError("--execute needs --experiments (the start states come from the experiments' generator)".into()).into());
    }
    // clap requires FILE unless --experiments is given.
    let file = a.file.as_ref().ok_or_else(|| UsageError("FILE: expected a move recording".into()))?;
    let measure = parse_measure(&a.measure)?;
    let input = FileInput::load(&kb, file, a.demos, &a.roles, a.experiment.as_deref())?;
    let lab = input.labels(&labels)?;
    if let Some(counts) = &a.counts {
        let counts = parse_counts(counts, input.demos.len())?;
        let spec = a.spec.spec()?;
        let draws = file_draws(&kb, lab, &input, &config, counts, spec.draws, spec.seed)?;
        if a.json {
            println!("{}", serde_json::to_string_pretty(&draws)?);
        } else {
            print!("{}", draws_text(&kb, &draws));
        }
        return Ok(());
    }
    let ranking = recommend(&kb, &input.roles, &input.demos, &config, measure).map_err(|e| input.usage_error(e))?;
    let out = FileRecommendation {
        demonstrations: input.demos.len(),
        roles: input.roles.0.clone(),
        experiment: input.experiment.clone(),
        expected: lab.map(|l| l.expected.clone()),
        ndcg_at_1: lab.map(|l| l.ndcg(&ranking, 1)).transpose()?,
        ndcg_at_3: lab.map(|l| l.ndcg(&ranking, 3)).transpose()?,
        ranking,
        file: input.source,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_ranking(&kb, &out, lab);
    }
    Ok(())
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
    if !r.ranking.carried.is_empty() {
        // Demonstrations are numbered from 0, as in errors and in `import-snapshots`.
        let at: Vec<String> = r.ranking.carried.iter().map(|c| format!("{} in {} {}", c.frame, c.demonstration, c.phase)).collect();
        println!("poses of still objects taken from the demonstration's other snapshot: {}", at.join(", "));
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
        if !s.rankable {
            notes.push(format!("not rankable: a feature seen in {} demonstration(s)", s.demonstrations));
        } else if s.demonstrations < r.demonstrations {
            notes.push(format!("scored on {} of {} demonstrations", s.demonstrations, r.demonstrations));
        }
        if let Some(g) = lab.and_then(|l| l.label(&s.template)) {
            notes.push(format!("label {g}"));
        }
        let num = |v: f64| if v.is_finite() { format!("{v:>8.3}") } else { format!("{:>8}", "—") };
        println!(
            "{:>4}  T{:<3} {:<37} {:<5} {:<9} {:<12} {:>2} {} {}  {}",
            if s.rankable { (i + 1).to_string() } else { "-".to_string() },
            template_number(kb, &s.template),
            s.template,
            s.part,
            s.metric.to_string(),
            s.template_type.to_string(),
            s.features,
            num(s.cost),
            num(s.beta),
            notes.join(", ")
        );
    }
    if let (Some(e), Some(x), Some(n1), Some(n3)) = (&r.experiment, &r.expected, r.ndcg_at_1, r.ndcg_at_3) {
        let hit = r.ranking.winner().is_some_and(|w| &w.template == x);
        println!();
        println!("experiment {e}: expected {x} — {}; nDCG@1 {n1:.3}, nDCG@3 {n3:.3}", if hit { "recommended" } else { "not recommended" });
    }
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
    let spec = a.spec.spec()?;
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
    let bar = crate::progress::Bar::new(!a.json);
    let (outcomes, pools) = run_experiments(kb, labels, config, &spec, &|p| bar.report(p))?;
    drop(bar);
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
        let bar = crate::progress::Bar::new(!a.json);
        for (k, (&e, pool)) in MoveExperiment::ALL.iter().zip(&pools).enumerate() {
            let learn = &pool.demos[..a.execute_demos];
            let ranking = recommend(kb, &roles, learn, config, Measure::Entropy)?;
            let template = ranking.winner().map(|w| w.template.clone()).unwrap_or_default();
            let report = execute_experiment(
                &scene,
                kb,
                &roles,
                e,
                learn,
                &template,
                n,
                slhap_sim::seed::derive(a.spec.seed, 200 + k as u64 + 1),
                &NoiseParams::default(),
                &|p| bar.report(p),
            )?;
            execution.push(report);
        }
        drop(bar);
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
