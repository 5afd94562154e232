//! Primitive identification over a recorded dataset: recordings grouped by
//! user (seed 001 ran the algorithm for each user independently), each
//! user's narration turned into identification input, the learner run, and
//! the result scored against the recordings' ground truth.

use anyhow::Context;
use rayon::prelude::*;
use slhap_learning::identify::{
    self, Evaluation, Identification, IdentifyConfig, PrimitiveTruth, Variant, evaluate::evaluate, narrated_input, truth_of,
};
use slhap_recorder::read::read_recording;
use slhap_sim::demonstration::Demonstration;
use slhap_sim::{ObjectKind, Scene};
use std::path::PathBuf;

/// One user's recordings.
pub struct UserData {
    /// The user's name as recorded.
    pub user: String,
    /// Their demonstrations, in plan order (main1, main2, nut, tire, others).
    pub demos: Vec<Demonstration>,
    /// The files, for error messages.
    pub labels: Vec<String>,
}

/// Lists the MCAP files of the arguments (files, or folders of files).
pub fn mcap_files(args: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for a in args {
        if a.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(a)
                .with_context(|| format!("cannot read folder {}", a.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
                .collect();
            v.sort();
            files.extend(v);
        } else {
            files.push(a.clone());
        }
    }
    if files.is_empty() {
        anyhow::bail!(crate::UsageError("no .mcap files given".into()));
    }
    Ok(files)
}

fn plan_rank(plan: &str) -> usize {
    crate::dataset::DEFAULT_PLANS.iter().position(|p| *p == plan).unwrap_or(crate::dataset::DEFAULT_PLANS.len())
}

/// Reads the recordings and groups them by user.
pub fn load_users(files: &[PathBuf]) -> anyhow::Result<Vec<UserData>> {
    let read: Vec<anyhow::Result<(PathBuf, Demonstration)>> =
        files.par_iter().map(|f| Ok((f.clone(), read_recording(f).map_err(|e| anyhow::anyhow!("{e}"))?.demonstration))).collect();
    let mut users: Vec<UserData> = Vec::new();
    for r in read {
        let (path, demo) = r?;
        let label = path.display().to_string();
        match users.iter_mut().find(|u| u.user == demo.meta.user) {
            Some(u) => {
                u.demos.push(demo);
                u.labels.push(label);
            }
            None => users.push(UserData { user: demo.meta.user.clone(), demos: vec![demo], labels: vec![label] }),
        }
    }
    for u in &mut users {
        let mut idx: Vec<usize> = (0..u.demos.len()).collect();
        idx.sort_by_key(|&i| (plan_rank(&u.demos[i].meta.plan), u.labels[i].clone()));
        u.demos = idx.iter().map(|&i| u.demos[i].clone()).collect();
        u.labels = idx.iter().map(|&i| u.labels[i].clone()).collect();
    }
    users.sort_by_key(|u| (u.user.split_whitespace().last().and_then(|n| n.parse::<usize>().ok()).unwrap_or(usize::MAX), u.user.clone()));
    Ok(users)
}

/// The scene objects (names and kinds) for the narration grammar, from the
/// scene attached to a recording.
pub fn scene_objects(demo: &Demonstration, label: &str) -> anyhow::Result<Vec<(String, ObjectKind)>> {
    let (name, text) = &demo.scene_file;
    let mut files = vec![];
    if let Some((n, t)) = &demo.urdf_file {
        files.push((n.clone(), t.clone()));
    }
    let scene = Scene::from_memory(text, &format!("{label} (attached {name})"), &files).map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(scene.names_and_kinds())
}

/// One user's identification input, result and score.
pub struct UserResult {
    /// The user.
    pub user: String,
    /// The ground truth of the input's occurrences.
    pub truth: Vec<PrimitiveTruth>,
    /// One identification per variant run.
    pub results: Vec<(Identification, Evaluation)>,
    /// The plans demonstrated, as primitive abbreviations (PUT, H, ...).
    pub plans: Vec<Vec<String>>,
    /// Per primitive (as in the identification), what each occurrence's
    /// narration said and where it is.
    pub narrated: Vec<Vec<slhap_learning::identify::NarratedOccurrence>>,
    /// Narrations the plan does not confirm, left out.
    pub unreconciled: Vec<slhap_learning::identify::Unreconciled>,
    /// The baselines' evaluations: narration-only, then GrammarViz alone when asked for.
    pub baselines: Vec<Evaluation>,
}

/// Runs `variants` of the identification for every user (in parallel) and
/// scores them beside the narration-only baseline; with `grammarviz` also the
/// GrammarViz-alone row (steps A–B over whole recordings, which takes longer).
pub fn identify_users(
    users: &[UserData],
    config: &IdentifyConfig,
    variants: &[Variant],
    grammarviz: bool,
) -> anyhow::Result<Vec<UserResult>> {
    users
        .par_iter()
        .map(|u| {
            let first = u.demos.first().ok_or_else(|| anyhow::anyhow!("user {} has no recordings", u.user))?;
            let objects = scene_objects(first, &u.labels[0])?;
            let refs: Vec<&Demonstration> = u.demos.iter().collect();
            let input = narrated_input(&refs, &u.labels, &objects)?;
            let truth = truth_of(&input, &refs)?;
            let ids =
                identify::identify_variants(&input.problems, config, variants).map_err(|e| anyhow::anyhow!("user {}: {e}", u.user))?;
            let results = ids
                .into_iter()
                .map(|id| {
                    let ev = evaluate(&id, &truth).map_err(|e| anyhow::anyhow!("user {}: {e}", u.user))?;
                    Ok((id, ev))
                })
                .collect::<anyhow::Result<Vec<_>>>()?;
            let err = |e: identify::IdentifyError| anyhow::anyhow!("user {}: {e}", u.user);
            let mut base =
                vec![identify::evaluate_picks(identify::Method::NarrationOnly, &identify::narration_only(&input), &truth).map_err(err)?];
            if grammarviz {
                let found = identify::grammarviz_alone(&refs, &input, config).map_err(err)?;
                let names: Vec<String> = found.iter().map(|f| f.primitive.clone()).collect();
                let chosen: Vec<_> = found.iter().flat_map(|f| f.chosen.iter().cloned()).collect();
                let all: Vec<_> = found.into_iter().flat_map(|f| f.all).collect();
                base.push(identify::evaluate_detections(&names, &chosen, &all, &truth).map_err(err)?);
            }
            let plans = u.demos.iter().map(|d| d.meta.steps.iter().map(|c| c.primitive.abbrev().to_string()).collect()).collect();
            Ok(UserResult {
                user: u.user.clone(),
                truth,
                results,
                plans,
                narrated: input.narrated,
                unreconciled: input.unreconciled,
                baselines: base,
            })
        })
        .collect()
}

/// Reads every recording under `args` and identifies with every variant.
pub fn identify_paths(
    args: &[PathBuf],
    config: &IdentifyConfig,
    variants: &[Variant],
    grammarviz: bool,
) -> anyhow::Result<(Vec<UserResult>, f64, f64)> {
    let files = mcap_files(args)?;
    let users = load_users(&files)?;
    let demo_seconds: f64 = users.iter().flat_map(|u| u.demos.iter()).map(|d| d.duration()).sum();
    let t = std::time::Instant::now();
    let results = identify_users(&users, config, variants, grammarviz)?;
    Ok((results, t.elapsed().as_secs_f64(), demo_seconds))
}

/// The evaluations of variant slot `k` across users.
pub fn evaluations(results: &[UserResult], k: usize) -> Vec<Evaluation> {
    results.iter().filter_map(|r| r.results.get(k).map(|(_, e)| e.clone())).collect()
}

/// Every evaluation of every user: the variants and the baselines (for Table II).
pub fn all_evaluations(results: &[UserResult]) -> Vec<Evaluation> {
    results.iter().flat_map(|r| r.results.iter().map(|(_, e)| e.clone()).chain(r.baselines.iter().cloned())).collect()
}

/// A kind of recording imperfection that `slhap plot noise` sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseKind {
    /// White position noise (mm s.d.; rotation noise half as many degrees,
    /// per-utterance narration jitter 0.6 s per mm).
    Position,
    /// Drifting marker bias (mm, stationary s.d.).
    Drift,
    /// Occlusion gaps per marker per minute.
    Occlusion,
    /// Single-frame outliers per marker and frame.
    Outliers,
    /// Narration mistakes per utterance.
    Misnarration,
}

impl NoiseKind {
    /// Every kind, in the order `--kind all` draws them.
    pub const ALL: [NoiseKind; 5] =
        [NoiseKind::Position, NoiseKind::Drift, NoiseKind::Occlusion, NoiseKind::Outliers, NoiseKind::Misnarration];

    /// Parses a `--kind` name.
    pub fn parse(s: &str) -> Option<NoiseKind> {
        NoiseKind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Its command-line name.
    pub fn name(self) -> &'static str {
        match self {
            NoiseKind::Position => "position",
            NoiseKind::Drift => "drift",
            NoiseKind::Occlusion => "occlusion",
            NoiseKind::Outliers => "outliers",
            NoiseKind::Misnarration => "misnarration",
        }
    }

    /// What a level means, for axis labels.
    pub fn unit(self) -> &'static str {
        match self {
            NoiseKind::Position => "position noise s.d. (mm)",
            NoiseKind::Drift => "marker drift s.d. (mm)",
            NoiseKind::Occlusion => "occlusion gaps per marker per minute",
            NoiseKind::Outliers => "outliers per marker and frame",
            NoiseKind::Misnarration => "narration mistakes per utterance",
        }
    }

    /// The levels swept by default (the default noise is among them).
    pub fn default_levels(self) -> &'static [f64] {
        match self {
            NoiseKind::Position => &[0.5, 1.0, 2.0, 4.0],
            NoiseKind::Drift => &[0.0, 0.3, 1.0, 3.0],
            NoiseKind::Occlusion => &[0.0, 2.0, 6.0, 12.0],
            NoiseKind::Outliers => &[0.0, 0.0005, 0.002, 0.01],
            NoiseKind::Misnarration => &[0.0, 0.05, 0.1, 0.2],
        }
    }

    /// The default noise with this kind set to `level`, or an error naming the range.
    pub fn params(self, level: f64) -> anyhow::Result<slhap_sim::demonstration::NoiseParams> {
        use slhap_sim::demonstration::NoiseParams;
        let hi = match self {
            NoiseKind::Position | NoiseKind::Drift => 20.0,
            NoiseKind::Occlusion => 60.0,
            NoiseKind::Outliers => 0.1,
            NoiseKind::Misnarration => 1.0,
        };
        if !(level.is_finite() && (0.0..=hi).contains(&level)) {
            anyhow::bail!(crate::UsageError(format!("{} level {level}: expected 0 to {hi} ({})", self.name(), self.unit())));
        }
        let d = NoiseParams::default();
        Ok(match self {
            NoiseKind::Position => {
                NoiseParams { position_sd: level / 1000.0, rotation_sd: (level * 0.5).to_radians(), narration_jitter: 0.6 * level, ..d }
            }
            NoiseKind::Drift => NoiseParams { drift_sd: level / 1000.0, ..d },
            NoiseKind::Occlusion => NoiseParams { occlusions_per_minute: level, ..d },
            NoiseKind::Outliers => NoiseParams { outlier_probability: level, ..d },
            NoiseKind::Misnarration => NoiseParams { misnarration_rate: level, ..d },
        })
    }
}

/// Generates the default dataset at each level of `kind` (the other noise at its default) and
/// scores ABCDE-density and the narration-only baseline on it.
pub fn noise_sweep(
    kind: NoiseKind,
    levels: &[f64],
    users: usize,
    seed: u64,
) -> anyhow::Result<Vec<crate::plots::identification::NoisePoint>> {
    use slhap_sim::demonstration::DemoConfig;
    let mut points = Vec::new();
    for &level in levels {
        let noise = kind.params(level)?;
        let dir = std::env::temp_dir().join(format!("slhap-noise-{}-{}-{level}", std::process::id(), kind.name()));
        crate::dataset::generate_default(users, seed, &DemoConfig { noise, ..DemoConfig::default() }, &dir, true)?;
        let read = identify_paths(std::slice::from_ref(&dir), &IdentifyConfig::default(), &[Variant::AbcdeDensity], false);
        // Best effort: a leftover temporary folder does no harm.
        let _ = std::fs::remove_dir_all(&dir);
        let (results, _, _) = read?;
        let t = identify::table(&evaluations(&results, 0));
        let baseline = identify::table(&results.iter().flat_map(|r| r.baselines.first().cloned()).collect::<Vec<_>>());
        points.push(crate::plots::identification::NoisePoint {
            kind,
            level,
            viable: t.all.viable_fraction(),
            error: t.all.error_mean,
            narration_only_viable: baseline.all.viable_fraction(),
            narration_only_error: baseline.all.error_mean,
            unreconciled: results.iter().map(|r| r.unreconciled.len()).sum(),
        });
    }
    Ok(points)
}
