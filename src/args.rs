//! Arguments and inputs shared by several commands: where demonstrations come from, noise,
//! the move experiments, the pipeline's options, and the parsers of names given on the
//! command line.

use crate::UsageError;
use clap::Args;
use slhap_execute::feasibility::Perturbation;
use slhap_execute::skill::{Case, Source, TSR_PRIMITIVES};
use slhap_learning::identify::Variant;
use slhap_learning::plan::Variant as PlanVariant;
use slhap_learning::relevance::{KnowledgeBase, LabelSet, Measure, RelevanceConfig};
use slhap_recorder::read::{Recording, read_recording};
use slhap_recorder::recover::recover_file;
use slhap_sim::demonstration::{NoiseParams, UserRecordings};
use slhap_sim::task::Primitive;
use std::path::{Path, PathBuf};

/// The options every command that writes results shares: its seed and JSON output.
#[derive(Args, Clone, Copy)]
pub struct Common {
    /// Seed of every random choice of the command.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Motion-capture noise and narration options, shared by the generating
/// commands; each defaults to `NoiseParams::default()`.
#[derive(Args, Clone, Copy)]
pub struct NoiseArgs {
    /// White position noise on every recorded pose (s.d., mm; default 1).
    #[arg(long)]
    pub noise_mm: Option<f64>,
    /// Rotation noise on every recorded pose (s.d. per axis, degrees; default 0.5).
    #[arg(long)]
    pub noise_deg: Option<f64>,
    /// Probability that a motion-capture frame is dropped (default 0.01).
    #[arg(long)]
    pub drop: Option<f64>,
    /// Per-utterance jitter of the narration's onset on top of the user's
    /// habit (s; default 0.6).
    #[arg(long)]
    pub narration_jitter: Option<f64>,
    /// Slowly drifting bias of every marker (stationary s.d., mm; default 0.3).
    #[arg(long)]
    pub drift_mm: Option<f64>,
    /// Occlusion gaps (0.1–1 s) per marker per minute (default 2).
    #[arg(long)]
    pub occlusions: Option<f64>,
    /// Probability per marker and frame of a single-frame outlier of 2–8 cm
    /// (default 0.0005).
    #[arg(long)]
    pub outliers: Option<f64>,
    /// Probability per utterance of a narration mistake: a wrong reference
    /// object or a skipped utterance (default 0).
    #[arg(long)]
    pub misnarrate: Option<f64>,
}

impl NoiseArgs {
    /// The noise parameters, checked.
    pub fn params(&self) -> Result<NoiseParams, UsageError> {
        let d = NoiseParams::default();
        let ok = |name: &str, v: Option<f64>, default: f64, hi: f64| {
            let v = v.unwrap_or(default);
            if v.is_finite() && (0.0..=hi).contains(&v) {
                Ok(v)
            } else {
                Err(UsageError(format!("--{name} {v}: expected a number from 0 to {hi}")))
            }
        };
        Ok(NoiseParams {
            position_sd: ok("noise-mm", self.noise_mm, d.position_sd * 1000.0, 50.0)? / 1000.0,
            rotation_sd: ok("noise-deg", self.noise_deg, d.rotation_sd.to_degrees(), 30.0)?.to_radians(),
            drop_probability: ok("drop", self.drop, d.drop_probability, 0.5)?,
            rate_hz: d.rate_hz,
            narration_jitter: ok("narration-jitter", self.narration_jitter, d.narration_jitter, 5.0)?,
            drift_sd: ok("drift-mm", self.drift_mm, d.drift_sd * 1000.0, 20.0)? / 1000.0,
            drift_time: d.drift_time,
            occlusions_per_minute: ok("occlusions", self.occlusions, d.occlusions_per_minute, 60.0)?,
            outlier_probability: ok("outliers", self.outliers, d.outlier_probability, 0.1)?,
            misnarration_rate: ok("misnarrate", self.misnarrate, d.misnarration_rate, 1.0)?,
        })
    }
}

/// Arguments shared by the TSR commands: where the demonstrations come from.
#[derive(Args, Clone)]
pub struct CaseArgs {
    /// Recordings (files or folders); default: a fresh default dataset's user 1.
    pub paths: Vec<PathBuf>,
    /// How the demonstrated interval is chosen: identified (by primitive
    /// identification, no ground truth) or ground-truth.
    #[arg(long, default_value = "identified")]
    pub from: String,
    /// Which user's demonstrations (default: the first).
    #[arg(long)]
    pub user: Option<String>,
}

impl CaseArgs {
    /// The cases of `primitives`.
    pub fn cases(&self, primitives: &[Primitive]) -> anyhow::Result<Vec<Case>> {
        Ok(slhap_execute::skill::cases(&self.user_recordings()?, primitives, self.source()?)?)
    }

    /// How the demonstrated interval is chosen (`--from`).
    pub fn source(&self) -> anyhow::Result<Source> {
        Ok(Source::parse(&self.from).ok_or_else(|| UsageError(format!("--from `{}`: expected identified or ground-truth", self.from)))?)
    }

    /// The chosen user's demonstrations: from the recordings given, or from a fresh default
    /// dataset's user 1 (generated in a temporary folder that is removed once read).
    pub fn user_recordings(&self) -> anyhow::Result<UserRecordings> {
        let mut users = if self.paths.is_empty() {
            vec![slhap_execute::validate::default_user(1)?]
        } else {
            slhap_recorder::load_users_at(&self.paths)?
        };
        if let Some(u) = &self.user {
            users.retain(|x| &x.user == u);
        }
        Ok(users.into_iter().next().ok_or_else(|| UsageError(format!("no recordings by {}", self.user.as_deref().unwrap_or("anyone"))))?)
    }
}

/// Most scenes or runs a command repeats (`--perturb`, `--command`, `--main1`).
pub const MAX_RUNS: usize = 1000;

/// An error naming the argument `name` if its count `n` is above [`MAX_RUNS`].
pub fn at_most_runs(name: &str, n: usize) -> Result<(), UsageError> {
    if n > MAX_RUNS {
        return Err(UsageError(format!("{name} {n}: expected at most {MAX_RUNS}")));
    }
    Ok(())
}

/// Parses one of the four passage primitives.
pub fn parse_primitive(s: &str) -> Result<Primitive, UsageError> {
    Primitive::parse(s)
        .filter(|p| TSR_PRIMITIVES.contains(p))
        .ok_or_else(|| UsageError(format!("--primitive `{s}`: expected Screw, Unscrew, Hang or Unhang")))
}

pub fn parse_variant(s: &str) -> Result<Variant, UsageError> {
    Variant::parse(s).ok_or_else(|| UsageError(format!("--variant `{s}`: expected one of {}", Variant::ALL.map(|v| v.name()).join(", "))))
}

/// Parses `--perturb`.
pub fn parse_perturb(s: &str) -> Result<Perturbation, UsageError> {
    Perturbation::named(s).ok_or_else(|| UsageError(format!("--perturb `{s}`: expected none, moved, obstacle or both")))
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

impl ExperimentArgs {
    /// The experiments' spec, each flag checked.
    pub fn spec(&self) -> Result<slhap_execute::experiments::ExperimentsSpec, UsageError> {
        let ExperimentArgs { pool, draws, seed } = *self;
        if !(2..=100).contains(&pool) {
            return Err(UsageError(format!("--pool {pool}: expected 2 to 100 demonstrations per experiment")));
        }
        if !(1..=100_000).contains(&draws) {
            return Err(UsageError(format!("--draws {draws}: expected 1 to 100000")));
        }
        slhap_execute::experiments::ExperimentsSpec::new(pool, draws, seed).map_err(|e| UsageError(e.to_string()))
    }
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

/// Arguments of `slhap pipeline`.
#[derive(Args)]
pub struct PipelineArgs {
    /// Scene file or `builtin:<name>` (default: the built-in tire mockup).
    #[arg(long)]
    pub scene: Option<String>,
    /// Seconds to let the scene settle before checking.
    #[arg(long, default_value_t = 1.0)]
    pub settle: f64,
    /// Output folder for the dataset and reports.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Users of the dataset.
    #[arg(long, default_value_t = 9)]
    pub users: usize,
    /// Seeded perturbations of the scene the execution stage runs besides the scene itself
    /// (the standard run's 9 make the 10 scenes of its per-primitive table; at most
    /// [`MAX_RUNS`]).
    #[arg(long, default_value_t = 9)]
    pub perturb: usize,
    /// Seed of the dataset and of everything learned and executed.
    #[command(flatten)]
    pub common: Common,
}

/// Reads a recording given as an argument; a damaged file is recovered and the loss described.
pub fn load_recording(file: &Path) -> anyhow::Result<(Recording, Option<String>)> {
    match read_recording(file) {
        Ok(r) => Ok((r, None)),
        Err(first) => {
            let rec = recover_file(file).map_err(|e| anyhow::anyhow!("{first}; recovery also failed: {e}"))?;
            let r = rec
                .to_recording()
                .map_err(|e| anyhow::anyhow!("{first}; recovery: {}; what it read is not a recording: {e}", rec.report.loss()))?;
            let rep = &rec.report;
            Ok((
                r,
                Some(format!(
                    "{first}; recovered {} messages from {} complete chunks; {}",
                    rep.recovered_messages,
                    rep.complete_chunks,
                    rep.loss()
                )),
            ))
        }
    }
}

/// Parses a planner variant name.
pub fn parse_plan_variant(s: &str) -> Result<PlanVariant, UsageError> {
    Ok(match s {
        "rrt-connect" => PlanVariant::RrtConnect,
        "bridge" => PlanVariant::BridgeSampling,
        "guiding" => PlanVariant::Guiding,
        "pose-guiding" => PlanVariant::PoseAndGuiding,
        "rrt-connect-waypoints" => PlanVariant::RrtConnectWaypoints,
        "guiding-one-leg" => PlanVariant::GuidingOneLeg,
        "pose-guiding-one-leg" => PlanVariant::PoseAndGuidingOneLeg,
        other => {
            return Err(UsageError(format!(
                "variant `{other}`: expected rrt-connect, bridge, guiding, pose-guiding, rrt-connect-waypoints, guiding-one-leg or pose-guiding-one-leg"
            )));
        }
    })
}

/// Parses `--step`: a length in the planning metric (more than 0, at most 1) or `ompl` (OMPL's
/// default RRT-Connect range, a fifth of each query's space).
pub fn parse_step(s: &str) -> Result<slhap_execute::planning::Step, UsageError> {
    use slhap_execute::planning::Step;
    if s == "ompl" {
        return Ok(Step::OmplRange);
    }
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v <= 1.0 => Ok(Step::Fixed(v)),
        _ => Err(UsageError(format!("--step `{s}`: expected a length more than 0 and at most 1 (m and weighted rad), or `ompl`"))),
    }
}
