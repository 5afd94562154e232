//! Episodes of an environment written with the recorder's [`EpisodeWriter`]: the state
//! at every step (every object, every youBot link and the goal on `/tf`, the joints on
//! `/youbot/joint_states`), so an episode replays by state, plus what the agent saw,
//! did and got.

use crate::core::EnvCore;
use crate::error::EnvError;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use slhap_recorder::{AgentReward, EpisodeWriter, WriteStats};
use slhap_sim::demonstration::{DemoMeta, JointStateSample, MocapFrame, NoiseParams, RecordKind, VisualShape, scene_visuals};
use std::collections::BTreeMap;
use std::path::Path;

/// Name of the tracked frame that marks the goal (the renderer's ball).
pub const GOAL_FRAME: &str = "goal";

/// Names of the joints in `/youbot/joint_states`: arm, fingers, then the planar base.
pub fn joint_names() -> Vec<String> {
    slhap_sim::world::trace_joint_names()
}

/// The state of `core` now: every object, every youBot link and the goal, and the joints.
pub fn state_of(core: &mut EnvCore, time: f64) -> Result<(Vec<String>, MocapFrame, JointStateSample), EnvError> {
    let goal = core.goal();
    let view = core.robot_view();
    let effort = {
        let w = core.world_now()?;
        let mut names: Vec<String> = w.scene().objects.iter().map(|o| o.name.clone()).collect();
        let mut poses: Vec<Option<Isometry3<f64>>> = (0..names.len()).map(|i| Some(w.object_pose(slhap_sim::ObjectId(i)))).collect();
        for (n, p) in w.youbot_link_poses()? {
            names.push(n);
            poses.push(Some(p));
        }
        names.push(GOAL_FRAME.into());
        poses.push(Some(Isometry3::from_parts(Translation3::from(goal), UnitQuaternion::identity())));
        let effort = w.youbot().map(|r| r.state().arm_effort).unwrap_or([0.0; 5]);
        (names, MocapFrame { time, poses }, effort)
    };
    let (names, frame, arm_effort) = effort;
    let mut positions = view.arm.to_vec();
    positions.extend(view.fingers);
    positions.extend([view.base.x, view.base.y, view.base.yaw]);
    let mut velocities = view.arm_velocity.to_vec();
    velocities.extend([0.0, 0.0]);
    velocities.extend(view.base_velocity);
    let mut efforts = arm_effort.to_vec();
    efforts.extend([0.0; 5]);
    Ok((names, frame, JointStateSample { time, names: joint_names(), positions, velocities, efforts }))
}

/// Writes the episodes of one environment, one file each.
pub struct EpisodeRecorder {
    writer: Option<EpisodeWriter>,
    frame_names: Vec<String>,
    dt_ns: u64,
    step: u64,
}

fn write_err(e: impl std::fmt::Display) -> EnvError {
    EnvError::Setup(format!("recording: {e}"))
}

impl EpisodeRecorder {
    /// Starts `path` at the state right after `core`'s reset; `env_id` and `kwargs_json`
    /// go into the metadata, with the seeds.
    pub fn start(
        path: &Path,
        core: &mut EnvCore,
        env_id: &str,
        kwargs_json: &str,
        observation: &BTreeMap<String, Vec<f64>>,
    ) -> Result<EpisodeRecorder, EnvError> {
        let (frame_names, frame, joints) = state_of(core, 0.0)?;
        let scene = core.scene().clone();
        let mut extra = BTreeMap::new();
        extra.insert("env_id".to_string(), env_id.to_string());
        extra.insert("env_kwargs".to_string(), kwargs_json.to_string());
        extra.insert("env_args".to_string(), core.args().to_json());
        extra.insert("episode_seed".to_string(), core.episode_seed().to_string());
        extra.insert("reset_seed".to_string(), core.reset_seed().map(|s| s.to_string()).unwrap_or_else(|| "none".into()));
        extra.insert("dt".to_string(), core.dt().to_string());
        extra.insert(
            "action".to_string(),
            "base forward, base left, base yaw rate, arm joint 1-5 velocities, gripper; each in [-1, 1]".into(),
        );
        let dt = core.dt();
        let meta = DemoMeta {
            kind: RecordKind::Episode,
            plan: env_id.to_string(),
            steps: core.calls().to_vec(),
            user: "agent".into(),
            user_style: BTreeMap::new(),
            seed: core.reset_seed().unwrap_or(core.episode_seed()),
            noise: NoiseParams::none(1.0 / dt),
            scene: scene.name.clone(),
            generator: format!("slhap-env-py {}", env!("CARGO_PKG_VERSION")),
            extra,
        };
        let visuals: Vec<VisualShape> = scene_visuals(&scene)
            .into_iter()
            .map(|mut v| {
                if v.frame == "hand" {
                    v.frame = GOAL_FRAME.into();
                    v.id = v.id.replacen("hand", GOAL_FRAME, 1);
                }
                v
            })
            .filter(|v| frame_names.contains(&v.frame))
            .collect();
        let mut writer = EpisodeWriter::create_in_scene(path, &scene, &meta, &frame_names, &visuals).map_err(write_err)?;
        writer.write_state(&frame, &joints).map_err(write_err)?;
        writer.write_observation(0, 0.0, observation).map_err(write_err)?;
        Ok(EpisodeRecorder { writer: Some(writer), frame_names, dt_ns: core.dt_nanos(), step: 0 })
    }

    fn time(&self, step: u64) -> f64 {
        slhap_recorder::time::nanos_to_seconds(step * self.dt_ns)
    }

    /// Records one step: the action taken, the reward and flags, the state and observation after it.
    pub fn record_step(
        &mut self,
        core: &mut EnvCore,
        action: &[f64],
        reward: f64,
        terminated: bool,
        truncated: bool,
        observation: &BTreeMap<String, Vec<f64>>,
    ) -> Result<(), EnvError> {
        let (t0, t1) = (self.time(self.step), self.time(self.step + 1));
        let (names, frame, joints) = state_of(core, t1)?;
        if names != self.frame_names {
            return Err(EnvError::Setup("recording: the tracked frames changed during the episode".into()));
        }
        let step = self.step;
        let w = self.writer.as_mut().ok_or_else(|| EnvError::NeedsReset("recording: the episode file is already finished".into()))?;
        w.write_action(step, t0, action).map_err(write_err)?;
        w.write_reward(&AgentReward { step, time: t1, reward, terminated, truncated }).map_err(write_err)?;
        w.write_state(&frame, &joints).map_err(write_err)?;
        w.write_observation(step + 1, t1, observation).map_err(write_err)?;
        self.step += 1;
        Ok(())
    }

    /// Finishes the file: complete if the episode ended, else partial with `reason`.
    pub fn finish(&mut self, partial_reason: Option<&str>) -> Result<Option<WriteStats>, EnvError> {
        let Some(w) = self.writer.take() else { return Ok(None) };
        let stats = match partial_reason {
            None => w.finish(),
            Some(r) => w.finish_partial(r),
        };
        stats.map(Some).map_err(write_err)
    }
}
