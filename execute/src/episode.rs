//! An execution recorded as an episode MCAP file in the recorder's layout: the world's state
//! trace on `/tf` and `/youbot/joint_states` (sampled every [`TRACE_PERIOD`] of simulation
//! time), and what the robot says on `/narration` as each task and primitive starts, so a
//! person can watch it in Foxglove.

use crate::error::Result;
use slhap_recorder::EpisodeWriter;
use slhap_sim::World;
use slhap_sim::demonstration::{DemoMeta, MocapFrame, NoiseParams, RecordKind, Utterance, VisualShape, scene_visuals};
use slhap_sim::task::PrimitiveCall;
use std::collections::BTreeMap;
use std::path::Path;

/// Simulation time between recorded states (s): 50 Hz.
pub const TRACE_PERIOD: f64 = 0.02;
/// Duration given to each narration line (s).
pub const SAY_SECONDS: f64 = 1.0;

/// An execution being recorded.
pub struct ExecutionRecording {
    writer: EpisodeWriter,
    frames: usize,
}

impl ExecutionRecording {
    /// Starts recording `world` (tracing it from now) to `path`; `plan` names what is executed,
    /// `calls` its primitives, `seed` the planner seed.
    pub fn start(path: &Path, world: &mut World, plan: &str, calls: &[PrimitiveCall], seed: u64) -> Result<ExecutionRecording> {
        let every = (TRACE_PERIOD / world.dt()).round().max(1.0) as u64;
        let frame_names = world.trace_frame_names();
        let scene = world.scene().clone();
        let mut extra = BTreeMap::new();
        extra.insert("executed_by".to_string(), "youBot (slhap validate)".to_string());
        let meta = DemoMeta {
            kind: RecordKind::Episode,
            plan: plan.to_string(),
            steps: calls.to_vec(),
            user: "youBot".into(),
            user_style: BTreeMap::new(),
            seed,
            noise: NoiseParams::none(1.0 / TRACE_PERIOD),
            scene: scene.name.clone(),
            generator: format!("slhap {}", env!("CARGO_PKG_VERSION")),
            extra,
        };
        let visuals: Vec<VisualShape> = scene_visuals(&scene).into_iter().filter(|v| frame_names.contains(&v.frame)).collect();
        let writer = EpisodeWriter::create_in_scene(path, &scene, &meta, &frame_names, &visuals)?;
        world.set_trace(Some(every));
        Ok(ExecutionRecording { writer, frames: 0 })
    }

    /// Writes the states traced since the last call.
    pub fn flush(&mut self, world: &mut World) -> Result<()> {
        for s in world.take_trace() {
            let frame = MocapFrame { time: s.time, poses: s.poses.into_iter().map(Some).collect() };
            self.writer.write_state(&frame, &s.joints)?;
            self.frames += 1;
        }
        Ok(())
    }

    /// Writes what the robot says now; `call` is the primitive the line is about (for a task,
    /// its first primitive).
    pub fn say(&mut self, world: &mut World, text: &str, call: &PrimitiveCall) -> Result<()> {
        self.flush(world)?;
        self.writer.write_utterance(&Utterance {
            text: text.to_string(),
            call: call.clone(),
            onset: world.time(),
            duration: SAY_SECONDS,
        })?;
        Ok(())
    }

    /// Finishes the file (complete, or partial with `reason` when the execution stopped early);
    /// the number of states written.
    pub fn finish(mut self, world: &mut World, partial: Option<&str>) -> Result<usize> {
        self.flush(world)?;
        world.set_trace(None);
        match partial {
            None => self.writer.finish()?,
            Some(r) => self.writer.finish_partial(r)?,
        };
        Ok(self.frames)
    }
}
