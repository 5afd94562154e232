//! Episodes recorded as MCAP files in the recorder's layout, the one recorder of both the
//! youBot's executions and the agents' episodes in the Gymnasium environments:
//!
//! - [`EpisodeRecording`]: an episode's metadata (what was run, by whom, with which seed),
//!   the scene's shapes on the frames it tracks, and then states (`/tf`,
//!   `/youbot/joint_states`), narration (`/narration`) and an agent's observations, actions
//!   and rewards, finished complete or partial;
//! - [`ExecutionRecording`]: an execution of [`tasks`](crate::tasks) traced from the world
//!   (every [`TRACE_PERIOD`] of simulation time) with what the robot says as each task and
//!   primitive starts, so a person can watch it in Foxglove.

use crate::error::Result;
use slhap_recorder::{AgentReward, EpisodeWriter, WriteStats};
use slhap_sim::demonstration::{DemoMeta, JointStateSample, MocapFrame, NoiseParams, RecordKind, Utterance, VisualShape, scene_visuals};
use slhap_sim::task::PrimitiveCall;
use slhap_sim::{Scene, World};
use std::collections::BTreeMap;
use std::path::Path;

/// Simulation time between recorded states of an execution (s): 50 Hz.
pub const TRACE_PERIOD: f64 = 0.02;
/// Duration given to each narration line (s).
pub const SAY_SECONDS: f64 = 1.0;

/// What an episode file says about itself.
#[derive(Debug, Clone)]
pub struct EpisodeInfo {
    /// What was run: a plan, a command or an environment id.
    pub plan: String,
    /// The primitives it runs.
    pub steps: Vec<PrimitiveCall>,
    /// Who ran it (`youBot`, `agent`).
    pub user: String,
    /// Its seed.
    pub seed: u64,
    /// States per second.
    pub rate_hz: f64,
    /// The program that wrote it.
    pub generator: String,
    /// Anything else worth keeping (environment arguments, ...).
    pub extra: BTreeMap<String, String>,
    /// A scene frame whose shapes are shown on another recorded frame, e.g. the
    /// demonstrator's `hand` marker on an environment's `goal`.
    pub rename_frame: Option<(String, String)>,
}

/// An episode being recorded.
pub struct EpisodeRecording {
    writer: EpisodeWriter,
    states: usize,
}

impl EpisodeRecording {
    /// Starts `path` (written under a temporary name until finished) for an episode in
    /// `scene` whose states track `frame_names`.
    pub fn start(path: &Path, scene: &Scene, info: &EpisodeInfo, frame_names: &[String]) -> Result<EpisodeRecording> {
        let meta = DemoMeta {
            kind: RecordKind::Episode,
            plan: info.plan.clone(),
            steps: info.steps.clone(),
            user: info.user.clone(),
            user_style: BTreeMap::new(),
            seed: info.seed,
            noise: NoiseParams::none(info.rate_hz),
            scene: scene.name.clone(),
            generator: info.generator.clone(),
            extra: info.extra.clone(),
        };
        let visuals: Vec<VisualShape> = scene_visuals(scene)
            .into_iter()
            .map(|mut v| {
                if let Some((from, to)) = &info.rename_frame
                    && &v.frame == from
                {
                    v.frame = to.clone();
                    v.id = v.id.replacen(from.as_str(), to, 1);
                }
                v
            })
            .filter(|v| frame_names.contains(&v.frame))
            .collect();
        let writer = EpisodeWriter::create_in_scene(path, scene, &meta, frame_names, &visuals)?;
        Ok(EpisodeRecording { writer, states: 0 })
    }

    /// Writes a state: the frame on `/tf` and the joints on `/youbot/joint_states`.
    pub fn state(&mut self, frame: &MocapFrame, joints: &JointStateSample) -> Result<()> {
        self.writer.write_state(frame, joints)?;
        self.states += 1;
        Ok(())
    }

    /// Writes what the robot says on `/narration`.
    pub fn say(&mut self, u: &Utterance) -> Result<()> {
        Ok(self.writer.write_utterance(u)?)
    }

    /// Writes the agent's observation `step` at `time`.
    pub fn observation(&mut self, step: u64, time: f64, values: &BTreeMap<String, Vec<f64>>) -> Result<()> {
        Ok(self.writer.write_observation(step, time, values)?)
    }

    /// Writes the agent's action `step`, applied at `time`.
    pub fn action(&mut self, step: u64, time: f64, action: &[f64]) -> Result<()> {
        Ok(self.writer.write_action(step, time, action)?)
    }

    /// Writes a reward.
    pub fn reward(&mut self, r: &AgentReward) -> Result<()> {
        Ok(self.writer.write_reward(r)?)
    }

    /// States written so far.
    pub fn states(&self) -> usize {
        self.states
    }

    /// Finishes the file: complete, or partial with `reason` when the episode stopped early.
    pub fn finish(self, partial: Option<&str>) -> Result<WriteStats> {
        Ok(match partial {
            None => self.writer.finish()?,
            Some(r) => self.writer.finish_partial(r)?,
        })
    }
}

/// An execution being recorded.
pub struct ExecutionRecording {
    episode: EpisodeRecording,
}

impl ExecutionRecording {
    /// Starts recording `world` (tracing it from now) to `path`; `plan` names what is executed,
    /// `calls` its primitives, `seed` the planner seed.
    pub fn start(path: &Path, world: &mut World, plan: &str, calls: &[PrimitiveCall], seed: u64) -> Result<ExecutionRecording> {
        let every = (TRACE_PERIOD / world.dt()).round().max(1.0) as u64;
        let frame_names = world.trace_frame_names();
        let mut extra = BTreeMap::new();
        extra.insert("executed_by".to_string(), "youBot (slhap validate)".to_string());
        let info = EpisodeInfo {
            plan: plan.to_string(),
            steps: calls.to_vec(),
            user: "youBot".into(),
            seed,
            rate_hz: 1.0 / TRACE_PERIOD,
            generator: format!("slhap {}", env!("CARGO_PKG_VERSION")),
            extra,
            rename_frame: None,
        };
        let episode = EpisodeRecording::start(path, &world.scene().clone(), &info, &frame_names)?;
        world.set_trace(Some(every));
        Ok(ExecutionRecording { episode })
    }

    /// Writes the states traced since the last call.
    pub fn flush(&mut self, world: &mut World) -> Result<()> {
        for s in world.take_trace() {
            let frame = MocapFrame { time: s.time, poses: s.poses.into_iter().map(Some).collect() };
            self.episode.state(&frame, &s.joints)?;
        }
        Ok(())
    }

    /// Writes what the robot says now; `call` is the primitive the line is about (for a task,
    /// its first primitive).
    pub fn say(&mut self, world: &mut World, text: &str, call: &PrimitiveCall) -> Result<()> {
        self.flush(world)?;
        self.episode.say(&Utterance { text: text.to_string(), call: call.clone(), onset: world.time(), duration: SAY_SECONDS })
    }

    /// Finishes the file (complete, or partial with `reason` when the execution stopped early);
    /// the number of states written.
    pub fn finish(mut self, world: &mut World, partial: Option<&str>) -> Result<usize> {
        self.flush(world)?;
        world.set_trace(None);
        let states = self.episode.states();
        self.episode.finish(partial)?;
        Ok(states)
    }
}
