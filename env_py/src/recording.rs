//! Episodes of an environment written with the one episode recorder of
//! [`slhap_execute::episode`]: the state
//! at every step (every object, every youBot link and the goal on `/tf`, the joints on
//! `/youbot/joint_states`), so an episode replays by state, plus what the agent saw,
//! did and got.

use crate::core::EnvCore;
use crate::error::EnvError;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use slhap_execute::episode::{EpisodeInfo, EpisodeRecording};
use slhap_recorder::{AgentReward, WriteStats};
use slhap_sim::demonstration::{JointStateSample, MocapFrame};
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
    episode: Option<EpisodeRecording>,
    frame_names: Vec<String>,
    dt_ns: u64,
    step: u64,
}

fn write_err(e: impl std::fmt::Display) -> EnvError {
    EnvError::Setup(format!("recording: {e}"))
}

impl EpisodeRecorder {
    /// Starts recording to `path`: the metadata (env id, arguments, seeds), the scene and
    /// the state and observation after reset.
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
        let info = EpisodeInfo {
            plan: env_id.to_string(),
            steps: core.calls().to_vec(),
            user: "agent".into(),
            seed: core.reset_seed().unwrap_or(core.episode_seed()),
            rate_hz: 1.0 / core.dt(),
            generator: format!("slhap-env-py {}", env!("CARGO_PKG_VERSION")),
            extra,
            rename_frame: Some(("hand".into(), GOAL_FRAME.into())),
        };
        let mut episode = EpisodeRecording::start(path, &scene, &info, &frame_names).map_err(write_err)?;
        episode.state(&frame, &joints).map_err(write_err)?;
        episode.observation(0, 0.0, observation).map_err(write_err)?;
        Ok(EpisodeRecorder { episode: Some(episode), frame_names, dt_ns: core.dt_nanos(), step: 0 })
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
        let e = self.episode.as_mut().ok_or_else(|| EnvError::NeedsReset("recording: the episode file is already finished".into()))?;
        e.action(step, t0, action).map_err(write_err)?;
        e.reward(&AgentReward { step, time: t1, reward, terminated, truncated }).map_err(write_err)?;
        e.state(&frame, &joints).map_err(write_err)?;
        e.observation(step + 1, t1, observation).map_err(write_err)?;
        self.step += 1;
        Ok(())
    }

    /// Finishes the file: complete if the episode ended, else partial with `reason`.
    pub fn finish(&mut self, partial_reason: Option<&str>) -> Result<Option<WriteStats>, EnvError> {
        let Some(e) = self.episode.take() else { return Ok(None) };
        e.finish(partial_reason).map(Some).map_err(write_err)
    }
}
