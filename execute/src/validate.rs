//! The closed-loop check of learned skills: learn the passage skills from one user's
//! recordings, then let the youBot execute the nut episode (PickUpNut, Screw, Unscrew,
//! PutDownNut) and the wheel episode (PickUpTire, Hang, Unhang, PutDownTire) in a scene and
//! seeded perturbations of it, and optionally main1 from the hierarchy learned from the user's
//! narration and the taught command "add three nuts to the right hub". The physics' predicates
//! decide; the report holds every verdict, the failure classes and the goal errors.
//!
//! [`validate`] is the one entry point, for the command line, Rust tests and Python.

use crate::error::{Context as _, ExecuteError, Result};
use crate::handling::LearnedHandling;
use crate::scenario::{Episode, SceneRun, Skill, learn_skills, perturbation, run_episode};
use crate::skill::{Source, occurrences};
use crate::tasks::{CommandRun, RunOptions, run_command, run_learned_plan, run_plan, teach_add_three_nuts};
use crate::verdict::FailureClass;
use crate::wilson::Wilson;
use rayon::prelude::*;
use serde::Serialize;
pub use slhap_learning::hierarchy::Plan;
use slhap_learning::hierarchy::{ObjectCatalog, learn_narrated, scene_state};
use slhap_sim::Scene;
use slhap_sim::demonstration::UserRecordings;
use slhap_sim::perception::PerceptionParams;
use slhap_sim::progress::{Counter, ProgressFn};
use slhap_sim::task::Primitive;
use std::path::PathBuf;

/// The primitives of the two episodes, in execution order.
pub const EPISODE_ORDER: [Primitive; 8] = [
    Primitive::PickUpNut,
    Primitive::Screw,
    Primitive::Unscrew,
    Primitive::PutDownNut,
    Primitive::PickUpTire,
    Primitive::Hang,
    Primitive::Unhang,
    Primitive::PutDownTire,
];

/// What to run besides the unperturbed scene.
#[derive(Debug, Clone)]
pub struct ValidateSpec {
    /// Where the skills' demonstrated intervals come from.
    pub source: Option<Source>,
    /// Seeded perturbations besides the scene itself.
    pub perturb: usize,
    /// Only these of the scenes (indices, 0 the scene itself), to run again one a report
    /// named; empty: all of them.
    pub only: Vec<usize>,
    /// Seed of the perturbations and the planners.
    pub seed: u64,
    /// Planner seeds (from `seed` on) for the taught command "add three nuts to the right hub".
    pub command: usize,
    /// Planner seeds (from `seed` on) for main1 from the hierarchy learned from the user's
    /// narration of it.
    pub main1: usize,
    /// A plan to execute instead of the taught command, as many times as `command` says (e.g.
    /// an HTN planner's plan of "add three nuts to the right hub").
    pub plan: Option<Plan>,
    /// A folder to record the command's and main1's executions in
    /// (`add_three_nuts_seed<S>.mcap`, `plan_seed<S>.mcap`, `main1_seed<S>.mcap`).
    pub record: Option<PathBuf>,
    /// What the robot sees of the objects in every execution (default: the demonstrations'
    /// motion-capture noise, `PerceptionParams::default()`; `PerceptionParams::exact()` for none).
    pub perception: PerceptionParams,
}

impl Default for ValidateSpec {
    /// The identified intervals, the scene alone, seed 0, no command or main1, nothing recorded,
    /// the default perception.
    fn default() -> Self {
        ValidateSpec {
            source: None,
            perturb: 0,
            only: Vec::new(),
            seed: 0,
            command: 0,
            main1: 0,
            plan: None,
            record: None,
            perception: PerceptionParams::default(),
        }
    }
}

/// A skill as the report lists it.
#[derive(Debug, Clone, Serialize)]
pub struct LearnedSkill {
    /// The demonstrated call.
    pub call: String,
    /// Where it was learned from.
    pub source: String,
    /// Wall time of the learning (s).
    pub seconds: f64,
    /// Its learned passage, which the executor straightens nut paths along: its length (mm),
    /// whether the demonstration shows the way out of it, and its axis in the reference frame.
    pub passage: Option<PassageSummary>,
    /// How the hand took or let go of the object: the heights the executor goes (m) and each
    /// occurrence's.
    pub handling: LearnedHandling,
}

/// A learned passage as the report lists it.
#[derive(Debug, Clone, Serialize)]
pub struct PassageSummary {
    /// From the inner end to the mouth (mm).
    pub length_mm: f64,
    /// Whether the demonstration leaves (or enters) it at the mouth.
    pub open: bool,
    /// Unit axis out of it, in the reference object's frame.
    pub axis: [f64; 3],
}

impl PassageSummary {
    /// The passage of `skill`, if its chain has one.
    pub fn of(skill: &Skill) -> Option<PassageSummary> {
        let inserting = matches!(skill.call.primitive, Primitive::Screw | Primitive::Hang);
        let p = crate::passage::Passage::of(skill.tsr.as_ref()?, inserting)?;
        Some(PassageSummary { length_mm: p.length() * 1e3, open: p.open, axis: [p.out.x, p.out.y, p.out.z] })
    }
}

/// Successes and failure classes of one primitive over all scenes.
#[derive(Debug, Clone, Serialize)]
pub struct PrimitiveSummary {
    /// The primitive.
    pub primitive: String,
    /// Times it was scheduled: attempted plus skipped after an earlier failure.
    pub scheduled: usize,
    /// Times it was attempted.
    pub attempted: usize,
    /// Times it was not attempted because an earlier primitive of its episode failed (failures).
    pub skipped: usize,
    /// Times its predicate held.
    pub successes: usize,
    /// 95 % Wilson interval of successes / scheduled.
    pub wilson: Wilson,
    /// Failures of attempts per class.
    pub failures: Vec<(FailureClass, usize)>,
    /// Median position error of the successes (mm).
    pub median_position_error_mm: Option<f64>,
    /// Largest position error of the successes (mm).
    pub max_position_error_mm: Option<f64>,
}

/// Everything one validation measured.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// The scene's name.
    pub scene: String,
    /// The seed.
    pub seed: u64,
    /// Scenes executed (the unperturbed one and the perturbations).
    pub scenes: usize,
    /// The skills learned.
    pub learned: Vec<LearnedSkill>,
    /// Wall time of learning the skills and main1's hierarchy (s).
    pub learning_seconds: f64,
    /// Per primitive over all scenes, in execution order.
    pub summary: Vec<PrimitiveSummary>,
    /// Every scene's verdicts.
    pub runs: Vec<SceneRun>,
    /// The taught command, per planner seed.
    pub commands: Vec<CommandRun>,
    /// main1, per planner seed.
    pub main1: Vec<CommandRun>,
    /// Wall time of everything (s).
    pub wall_seconds: f64,
}

impl ValidationReport {
    /// Whether every attempted primitive of every scene, command and main1 run succeeded and
    /// none was skipped.
    pub fn all_succeeded(&self) -> bool {
        self.runs.iter().all(|r| r.skipped.is_empty() && r.results.iter().all(|x| x.success))
            && self.commands.iter().chain(&self.main1).all(|c| c.end_to_end())
    }
}

/// Summarises the runs per primitive, in execution order: every scheduled primitive counts,
/// one skipped after an earlier failure as a failure.
pub fn summarise(runs: &[SceneRun]) -> Vec<PrimitiveSummary> {
    EPISODE_ORDER
        .iter()
        .filter_map(|p| {
            let rs: Vec<_> = runs.iter().flat_map(|r| r.results.iter()).filter(|r| r.primitive == p.name()).collect();
            let skipped = runs.iter().flat_map(|r| r.skipped.iter()).filter(|s| s.primitive == p.name()).count();
            if rs.is_empty() && skipped == 0 {
                return None;
            }
            let mut errs: Vec<f64> = rs.iter().filter(|r| r.success).filter_map(|r| r.position_error_mm).collect();
            errs.sort_by(f64::total_cmp);
            let successes = rs.iter().filter(|r| r.success).count();
            Some(PrimitiveSummary {
                primitive: p.name().to_string(),
                scheduled: rs.len() + skipped,
                attempted: rs.len(),
                skipped,
                successes,
                wilson: Wilson::of(successes, rs.len() + skipped),
                failures: FailureClass::ALL
                    .iter()
                    .map(|c| (*c, rs.iter().filter(|r| r.failure == Some(*c)).count()))
                    .filter(|(_, n)| *n > 0)
                    .collect(),
                median_position_error_mm: errs.get(errs.len() / 2).copied(),
                max_position_error_mm: errs.last().copied(),
            })
        })
        .collect()
}

/// Executes the nut episode and the wheel episode with `skills` in the scenes `indices`:
/// `scene` itself (0) and seeded perturbations of it (1 on), each episode in its own world, in
/// parallel. A scene's run lists the nut episode's primitives, then the wheel's.
/// `seen` is the robot's perception, a sensor of it per episode seeded like its planners.
pub fn run_scenes(
    scene: &Scene,
    skills: &[Skill],
    indices: &[usize],
    seed: u64,
    seen: &PerceptionParams,
    progress: ProgressFn,
) -> Result<Vec<SceneRun>> {
    let counter = Counter::new("executing episodes", 2 * indices.len(), progress);
    let episodes: Vec<Result<SceneRun>> = (0..2 * indices.len())
        .into_par_iter()
        .map(|j| {
            let (i, wheel) = (indices[j / 2], j % 2 == 1);
            let (p, s) = (perturbation(seed, i), seed.wrapping_add(i as u64));
            let out = run_episode(scene, skills, if wheel { Episode::Tire } else { Episode::Nut }, i, &p, s, seen);
            counter.inc();
            out
        })
        .collect();
    let mut runs: Vec<SceneRun> = Vec::new();
    for e in episodes {
        let e = e?;
        match runs.last_mut() {
            Some(r) if r.index == e.index => {
                r.results.extend(e.results);
                r.skipped.extend(e.skipped);
                r.wall_seconds += e.wall_seconds;
            }
            _ => runs.push(e),
        }
    }
    Ok(runs)
}

/// The indices of the scenes a run with `perturb` perturbations executes: `only` (each at most
/// `perturb`; an error starts with the first that is not), or all of them, 0 to `perturb`, if empty.
pub fn scene_indices(perturb: usize, only: &[usize]) -> std::result::Result<Vec<usize>, String> {
    match only.iter().find(|i| **i > perturb) {
        Some(i) => Err(format!("{i}: expected scene indices from 0 to --perturb ({perturb})")),
        None if only.is_empty() => Ok((0..=perturb).collect()),
        None => Ok(only.to_vec()),
    }
}

/// The closed loop: learns the passage skills from `user`'s recordings (identified intervals
/// unless `spec.source` says otherwise) and executes them in `scene` as `spec` asks; returns
/// the report. Errors are setup problems (no robot, no recording of main1, a file that cannot
/// be written); a primitive that fails is a verdict in the report.
pub fn validate(scene: &Scene, user: &UserRecordings, spec: &ValidateSpec, progress: ProgressFn) -> Result<ValidationReport> {
    if scene.robot.is_none() {
        crate::bail!("scene `{}` ({}): no robot to execute with", scene.name, scene.file);
    }
    if let Some(d) = &spec.record {
        std::fs::create_dir_all(d).map_err(|source| crate::ExecuteError::Io { path: d.clone(), source })?;
    }
    let indices = scene_indices(spec.perturb, &spec.only).map_err(|e| crate::ExecuteError::invalid(format!("scene {e}")))?;
    let t = std::time::Instant::now();
    let skills = learn_skills(&occurrences(user, &EPISODE_ORDER, spec.source.unwrap_or(Source::Identified))?)?;
    // main1 as the hierarchy learned from the user's narration of it executes it.
    let main1_htn = if spec.main1 > 0 {
        let k = user
            .demos
            .iter()
            .position(|d| d.meta.plan == "main1")
            .context_with(|| format!("main1: {} has no recording of main1 to learn its hierarchy from", user.user))?;
        let (catalog, session) = learn_narrated(&user.demos[k], &user.labels[k], 1.0, spec.seed)?;
        Some((catalog, session.htn))
    } else {
        None
    };
    let learning_seconds = t.elapsed().as_secs_f64();
    let perception = spec.perception;
    let runs = run_scenes(scene, &skills, &indices, spec.seed, &perception, progress)?;
    let summary = summarise(&runs);
    let commands: Vec<CommandRun> = match (&spec.plan, spec.command) {
        (_, 0) => Vec::new(),
        (Some(plan), n) => {
            check_plan(scene, plan)?;
            let label = format!("{} as {} planned it", plan.label, plan.planner);
            seeded(spec, n, "plan", |run| run_plan(scene, &label, &plan.calls, &plan.named, &skills, run))?
        }
        (None, n) => {
            let (htn, catalog) = teach_add_three_nuts(scene)?;
            let hub = ["right hub".to_string()];
            seeded(spec, n, "add_three_nuts", |run| run_command(scene, &htn, &catalog, "add three nuts", &hub, &skills, run))?
        }
    };
    let main1: Vec<CommandRun> = match &main1_htn {
        Some((catalog, htn)) => seeded(spec, spec.main1, "main1", |run| run_learned_plan(scene, htn, catalog, "main1", &skills, run))?,
        None => Vec::new(),
    };
    Ok(ValidationReport {
        scene: scene.name.clone(),
        seed: spec.seed,
        scenes: indices.len(),
        learned: skills
            .iter()
            .map(|s| LearnedSkill {
                call: s.call.to_string(),
                source: s.source.clone(),
                seconds: s.seconds,
                passage: PassageSummary::of(s),
                handling: s.handling.clone(),
            })
            .collect(),
        learning_seconds,
        summary,
        runs,
        commands,
        main1,
        wall_seconds: t.elapsed().as_secs_f64(),
    })
}

/// `n` executions by `exec` with planner seeds from `spec.seed` on, side by side, each recorded
/// to `<name>_seed<S>.mcap` in `spec.record` if that is given.
fn seeded<F>(spec: &ValidateSpec, n: usize, name: &str, exec: F) -> Result<Vec<CommandRun>>
where
    F: Fn(&RunOptions) -> Result<CommandRun> + Sync,
{
    (0..n)
        .into_par_iter()
        .map(|k| {
            let seed = spec.seed.wrapping_add(k as u64);
            let path = spec.record.as_ref().map(|d| d.join(format!("{name}_seed{seed}.mcap")));
            exec(&RunOptions { seed, perception: spec.perception, record: path.as_deref() })
        })
        .collect()
}

/// Checks that `plan`'s calls name objects of `scene` and follow from its state one after
/// another, as the symbolic scene state says, before the youBot tries them.
fn check_plan(scene: &Scene, plan: &Plan) -> Result<()> {
    let catalog = ObjectCatalog::from_scene(scene);
    let mut state = scene_state(scene, &catalog).map_err(ExecuteError::hierarchy).context_with(|| format!("scene `{}`", scene.name))?;
    for (i, call) in plan.calls.iter().enumerate() {
        state
            .apply(&catalog, call)
            .map_err(ExecuteError::hierarchy)
            .context_with(|| format!("plan `{}`, step {} ({call}) in scene `{}`", plan.label, i + 1, scene.name))?;
    }
    for h in &plan.named {
        if scene.id(h).is_none() {
            crate::bail!("plan `{}`: `{h}` (named) is not an object of scene `{}`", plan.label, scene.name);
        }
    }
    Ok(())
}

/// The recordings of `user` (default: the first user) at `paths` (files or folders); with no
/// paths, user 1 of a fresh default dataset ([`default_user`]). An error names what is missing.
pub fn chosen_user(paths: &[std::path::PathBuf], user: Option<&str>) -> Result<UserRecordings> {
    let users = if paths.is_empty() {
        vec![default_user(1)?]
    } else {
        slhap_recorder::load_users_at(paths).map_err(|e| crate::ExecuteError::invalid(format!("recordings: {e}")))?
    };
    let found = match user {
        Some(u) => users.into_iter().find(|x| x.user == u),
        None => users.into_iter().next(),
    };
    found.ok_or_else(|| crate::ExecuteError::invalid(format!("user={:?}: no recordings by that user", user.unwrap_or("anyone"))))
}

/// User 1 of a fresh default dataset seeded `seed` (main1, main2, nut, tire on the default
/// scene), written to a temporary folder and read back as a user of the files would read it;
/// the folder is removed once read.
pub fn default_user(seed: u64) -> Result<UserRecordings> {
    let tmp = std::env::temp_dir().join(format!("slhap-tsr-{}", std::process::id()));
    let config = slhap_sim::demonstration::DemoConfig::default();
    slhap_recorder::generate_default(1, seed, &config, &tmp, None, &slhap_sim::progress::quiet)
        .map_err(|e| crate::ExecuteError::invalid(format!("generating the default dataset: {e}")))?;
    let users = slhap_recorder::load_users_at(std::slice::from_ref(&tmp));
    // Best effort: a leftover temporary folder does no harm.
    let _ = std::fs::remove_dir_all(&tmp);
    users?.into_iter().next().context_with(|| "the default dataset has no users".to_string())
}
