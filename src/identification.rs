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
    /// The baselines' evaluations (narration-only, GrammarViz alone), when asked for.
    pub baselines: Vec<Evaluation>,
}

/// Runs `variants` of the identification for every user (in parallel) and
/// scores them; with `baselines` also the narration-only and GrammarViz-alone rows.
pub fn identify_users(
    users: &[UserData],
    config: &IdentifyConfig,
    variants: &[Variant],
    baselines: bool,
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
            let mut base = Vec::new();
            if baselines {
                let err = |e: identify::IdentifyError| anyhow::anyhow!("user {}: {e}", u.user);
                base.push(
                    identify::evaluate_picks(identify::Method::NarrationOnly, &identify::narration_only(&input), &truth).map_err(err)?,
                );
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
    baselines: bool,
) -> anyhow::Result<(Vec<UserResult>, f64, f64)> {
    let files = mcap_files(args)?;
    let users = load_users(&files)?;
    let demo_seconds: f64 = users.iter().flat_map(|u| u.demos.iter()).map(|d| d.duration()).sum();
    let t = std::time::Instant::now();
    let results = identify_users(&users, config, variants, baselines)?;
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

/// Generates the default dataset at each position-noise level (mm; rotation
/// noise half as many degrees, narration spread 0.6 s per mm) and scores
/// ABCDE-density on it.
pub fn noise_sweep(levels: &[f64], users: usize, seed: u64) -> anyhow::Result<Vec<crate::plots::identification::NoisePoint>> {
    use slhap_sim::demonstration::{DemoConfig, NoiseParams};
    let mut points = Vec::new();
    for &mm in levels {
        if !(mm.is_finite() && (0.0..=50.0).contains(&mm)) {
            anyhow::bail!(crate::UsageError(format!("noise level {mm} mm: expected 0 to 50")));
        }
        let noise = NoiseParams {
            position_sd: mm / 1000.0,
            rotation_sd: (mm * 0.5).to_radians(),
            narration_jitter: 0.6 * mm,
            ..NoiseParams::default()
        };
        let dir = std::env::temp_dir().join(format!("slhap-noise-{}-{mm}", std::process::id()));
        crate::dataset::generate_default(users, seed, &DemoConfig { noise, ..DemoConfig::default() }, &dir, true)?;
        let (results, _, _) = identify_paths(std::slice::from_ref(&dir), &IdentifyConfig::default(), &[Variant::AbcdeDensity], false)?;
        let _ = std::fs::remove_dir_all(&dir);
        let t = identify::table(&evaluations(&results, 0));
        points.push(crate::plots::identification::NoisePoint {
            noise_mm: mm,
            narration_jitter: noise.narration_jitter,
            viable: t.all.viable_fraction(),
            error: t.all.error_mean,
        });
    }
    Ok(points)
}
