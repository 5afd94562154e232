//! Whole tasks from a learned HTN: a teacher teaches "add nut" and its repetition "add three
//! nuts" in the dialogue of the hierarchy learner (the seed's Fig. 1 exchange), the command
//! "add three nuts to the right hub" expands to its primitives with the arguments bound and
//! checked against the scene, and the youBot executes them, narrating each task and primitive
//! as it starts; the physics says how many nuts are seated.
//! A demonstrated plan (main1) runs the same way: the task instances the HTN learned from its
//! narration holds, each expanded in turn.

use crate::episode::ExecutionRecording;
use crate::error::{Context as _, ExecuteError, Result};
use crate::scenario::{Sequence, Skill};
use crate::verdict::PrimitiveResult;
use serde::Serialize;
use slhap_learning::hierarchy::{
    Dialogue, Expansion, Htn, ObjectCatalog, Reply, StartEvent, TaskRef, commanded, demonstrated, scene_state,
};
use slhap_sim::perception::PerceptionParams;
use slhap_sim::task::PrimitiveCall;
use slhap_sim::{ObjectKind, Scene};

/// What the teacher says in the teaching dialogue, in order (Fig. 1 of seed 000).
pub const TEACHING: [&str; 6] = ["pick up nut 1 from table", "screw nut 1 on left hub stud 1", "yes", "add nut", "yes", "add three nuts"];

/// One line the robot said as a task or primitive started.
#[derive(Debug, Clone, Serialize)]
pub struct Said {
    /// Nesting depth of the task (0: the command itself, or a task of a learned plan).
    pub depth: usize,
    /// What it said, e.g. `starting task screw (nut 1, right hub stud 1)`.
    pub text: String,
    /// For a primitive, the index of its result in [`CommandRun::results`].
    pub result: Option<usize>,
}

/// One executed command.
#[derive(Debug, Clone, Serialize)]
pub struct CommandRun {
    /// The command, e.g. `add three nuts (right hub)`.
    pub command: String,
    /// What the robot said as each task and primitive started, in order.
    pub narration: Vec<Said>,
    /// Every primitive attempted, in order.
    pub results: Vec<PrimitiveResult>,
    /// Primitives not attempted because an earlier one failed.
    pub skipped: Vec<crate::verdict::Skipped>,
    /// The episode MCAP file, if recorded.
    pub recording: Option<String>,
    /// States recorded on `/tf` and `/youbot/joint_states`.
    pub recorded_states: Option<usize>,
    /// Studs of the target with a nut seated on them at the end, by the physics.
    pub seated: Vec<String>,
    /// Studs of the target.
    pub studs: usize,
    /// Wall time (s).
    pub wall_seconds: f64,
}

impl CommandRun {
    /// Whether every primitive was attempted and succeeded.
    pub fn end_to_end(&self) -> bool {
        self.skipped.is_empty() && self.results.iter().all(|r| r.success)
    }
}

/// Teaches "add nut" and "add three nuts" through the dialogue with `scene`'s objects; the
/// HTN learned and the catalogue it names objects from.
pub fn teach_add_three_nuts(scene: &Scene) -> Result<(Htn, ObjectCatalog)> {
    let catalog = ObjectCatalog::from_scene(scene);
    let state = scene_state(scene, &catalog).map_err(ExecuteError::hierarchy).context_with(|| format!("scene `{}`", scene.name))?;
    let mut d = Dialogue::new(catalog.clone(), state, true);
    for line in TEACHING {
        match d.handle(line) {
            Reply::Say(_) => {}
            other => crate::bail!("teaching `{line}`: the dialogue answered {:?}", other.lines()),
        }
    }
    Ok((d.learner().htn().clone(), catalog))
}

/// How one execution of a command or plan runs: its planner and sensor seed, what the robot
/// perceives, and the episode file it is recorded to, if any.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions<'a> {
    /// Seed of the planners and of the sensor's noise and biases.
    pub seed: u64,
    /// The robot's perception.
    pub perception: PerceptionParams,
    /// The episode MCAP file to record to.
    pub record: Option<&'a std::path::Path>,
}

/// Executes the learned task `task` on `objects` (bound by kind, e.g. the hub) in a fresh world
/// of `scene` with the learned `skills`, as `run` says.
pub fn run_command(
    scene: &Scene,
    htn: &Htn,
    catalog: &ObjectCatalog,
    task: &str,
    objects: &[String],
    skills: &[Skill],
    run: &RunOptions,
) -> Result<CommandRun> {
    let t0 = std::time::Instant::now();
    let state = scene_state(scene, catalog).map_err(ExecuteError::hierarchy).context_with(|| format!("scene `{}`", scene.name))?;
    let network = commanded(htn, catalog, &state, task, objects).context_with(|| format!("`{task}` on {objects:?}"))?;
    run_expansions(scene, &network.label, &network.expansions, objects, skills, run, t0)
}

/// Executes a plan's primitive `calls` (e.g. an HTN planner's plan of a learned task) in order
/// in a fresh world of `scene` as `label`, with the learned `skills`, as `run` says; at the end
/// the studs of `hubs` are checked for seated nuts.
pub fn run_plan(
    scene: &Scene,
    label: &str,
    calls: &[PrimitiveCall],
    hubs: &[String],
    skills: &[Skill],
    run: &RunOptions,
) -> Result<CommandRun> {
    let t0 = std::time::Instant::now();
    let events: Vec<StartEvent> = calls
        .iter()
        .map(|c| StartEvent { depth: 0, task: TaskRef::Primitive(c.primitive), args: vec![c.target.clone(), c.reference.clone()] })
        .collect();
    run_events(scene, label, calls.to_vec(), &events, hubs, skills, run, t0)
}

/// The task instances an HTN learned from a demonstration holds (its roots), each expanded in
/// turn from the scene's state with the objects the demonstration bound: the demonstrated plan
/// as the learned hierarchy executes it.
pub fn expand_roots(scene: &Scene, htn: &Htn, catalog: &ObjectCatalog) -> Result<Vec<Expansion>> {
    let state = scene_state(scene, catalog).map_err(ExecuteError::hierarchy).context_with(|| format!("scene `{}`", scene.name))?;
    Ok(demonstrated(htn, catalog, &state).context_with(|| "the demonstrated plan".to_string())?.expansions)
}

/// Executes the learned plan of `htn` (its roots, see [`expand_roots`]) named `plan` in a
/// fresh world of `scene` with the learned `skills`, as `run` says.
pub fn run_learned_plan(
    scene: &Scene,
    htn: &Htn,
    catalog: &ObjectCatalog,
    plan: &str,
    skills: &[Skill],
    run: &RunOptions,
) -> Result<CommandRun> {
    let t0 = std::time::Instant::now();
    let expansions = expand_roots(scene, htn, catalog)?;
    run_expansions(scene, plan, &expansions, &[], skills, run, t0)
}

/// Executes `expansions` in order in a fresh world of `scene` as `command`, narrating each task
/// and primitive as it starts; at the end the studs of `hubs` are checked for seated nuts.
fn run_expansions(
    scene: &Scene,
    command: &str,
    expansions: &[Expansion],
    hubs: &[String],
    skills: &[Skill],
    run: &RunOptions,
    t0: std::time::Instant,
) -> Result<CommandRun> {
    let calls: Vec<PrimitiveCall> = expansions.iter().flat_map(|e| e.calls.iter().cloned()).collect();
    let events: Vec<StartEvent> = expansions.iter().flat_map(|e| e.events.iter().cloned()).collect();
    run_events(scene, command, calls, &events, hubs, skills, run, t0)
}

/// Executes `calls` in order in a fresh world of `scene` as `command`, saying each of `events`
/// (tasks and primitives, in the order they start) as it starts; at the end the studs of
/// `hubs` are checked for seated nuts.
#[allow(clippy::too_many_arguments)]
fn run_events(
    scene: &Scene,
    command: &str,
    calls: Vec<PrimitiveCall>,
    events: &[StartEvent],
    hubs: &[String],
    skills: &[Skill],
    run: &RunOptions,
    t0: std::time::Instant,
) -> Result<CommandRun> {
    let (seed, record) = (run.seed, run.record);
    let mut world = slhap_sim::World::new(scene)?;
    let mut recording = match record {
        Some(p) => Some(ExecutionRecording::start(p, &mut world, command, &calls, seed)?),
        None => None,
    };
    let mut seq = Sequence::new(world, skills, seed, &run.perception)?;
    let mut calls = calls.iter().peekable();
    let mut narration = Vec::new();
    for ev in events {
        // A task's line is about its first primitive, the next one to run.
        let call = *calls.peek().ok_or_else(|| crate::invalid!("the expansion of `{command}` has fewer primitives than start events"))?;
        let text = ev.text();
        if let (Some(r), false) = (&mut recording, seq.failed()) {
            r.say(&mut seq.exec.world, &text, call)?;
        }
        let primitive = matches!(ev.task, TaskRef::Primitive(_));
        let result = (primitive && !seq.failed()).then_some(seq.results.len());
        narration.push(Said { depth: ev.depth, text, result });
        if primitive {
            seq.step(call);
            calls.next();
        }
    }
    let recorded_states = match recording {
        Some(r) => {
            let stopped = seq.results.iter().find(|r| !r.success).map(|r| format!("{} failed: {}", r.call, r.predicate));
            Some(r.finish(&mut seq.exec.world, stopped.as_deref())?)
        }
        None => None,
    };
    let studs: Vec<String> = hubs
        .iter()
        .filter_map(|o| scene.id(o))
        .flat_map(|h| scene.get(h).parts.clone())
        .filter(|p| scene.get(*p).kind == ObjectKind::Stud)
        .map(|p| scene.get(p).name.clone())
        .collect();
    let nuts: Vec<_> = scene.of_kind(ObjectKind::Nut);
    let mut seated = Vec::new();
    for s in &studs {
        let sid = seq.exec.world.id(s)?;
        for n in &nuts {
            if seq.exec.world.nut_seated(*n, sid)?.holds {
                seated.push(s.clone());
                break;
            }
        }
    }
    Ok(CommandRun {
        command: command.to_string(),
        recording: record.map(|p| p.display().to_string()),
        recorded_states,
        narration,
        results: seq.results,
        skipped: seq.skipped,
        seated,
        studs: studs.len(),
        wall_seconds: t0.elapsed().as_secs_f64(),
    })
}
