//! Episodes of an agent in the slhap layout: every topic of a recording (the robot and the
//! objects on `/tf`, the joints on `/youbot/joint_states`, the scene, metadata of kind
//! `episode` with the seed and the environment's arguments) plus three JSON topics of the
//! agent's own: `/agent/observation`, `/agent/action` and `/agent/reward`. An episode file
//! is a recording like any other (`read_recording` and `slhap inspect` read it; they ignore
//! the agent topics); [`read_episode`] also returns the agent's steps.
//!
//! Step `i` of an episode: observation `i` and the state at time `t_i = i · dt`; action `i`
//! applied at `t_i`; reward `i` (with the termination flags) received at `t_{i+1}`.

use crate::layout;
use crate::read::{ReadError, ReadErrorKind, Recording};
use crate::time::{Stamp, nanos_to_seconds, seconds_to_nanos};
use crate::write::{DemoHeader, DemoWriter, FileSink, WriteError, WriteErrorKind, WriteSettings, WriteStats};
use serde::{Deserialize, Serialize};
use slhap_sim::demonstration::{JointStateSample, MocapFrame};
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

/// Topic of the agent's observations: one `slhap.AgentObservation` per step (and one at reset).
pub const TOPIC_OBSERVATION: &str = "/agent/observation";
/// Topic of the agent's actions: one `slhap.AgentAction` per step.
pub const TOPIC_ACTION: &str = "/agent/action";
/// Topic of the rewards: one `slhap.AgentReward` per step.
pub const TOPIC_REWARD: &str = "/agent/reward";
/// Schema name of `/agent/observation`.
pub const SCHEMA_OBSERVATION: &str = "slhap.AgentObservation";
/// Schema name of `/agent/action`.
pub const SCHEMA_ACTION: &str = "slhap.AgentAction";
/// Schema name of `/agent/reward`.
pub const SCHEMA_REWARD: &str = "slhap.AgentReward";

/// A JSON schema of an agent topic: `timestamp` (the `{sec, nsec}` of the layout), `step`,
/// then `properties` (JSON members), every property required.
fn agent_schema(title: &str, description: &str, properties: &str, required: &[&str]) -> String {
    let time = r#"{"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0, "maximum": 4294967295}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"], "additionalProperties": false}"#;
    let required: Vec<String> = ["timestamp", "step"].iter().chain(required).map(|r| format!("\"{r}\"")).collect();
    format!(
        r##"{{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "{title}",
  "description": "{description}",
  "type": "object",
  "properties": {{
    "timestamp": {{"$ref": "#/$defs/time"}},
    "step": {{"type": "integer", "minimum": 0}},
    {properties}
  }},
  "required": [{}],
  "additionalProperties": false,
  "$defs": {{"time": {time}}}
}}"##,
        required.join(", ")
    )
}

/// JSON schema of `slhap.AgentObservation`.
pub fn json_schema_observation() -> String {
    agent_schema(
        SCHEMA_OBSERVATION,
        "What the agent observed at step `step` (a Box observation under the key `observation`, a Dict observation under its keys), flattened. timestamp = log time = step * dt.",
        r#""observation": {"type": "object", "additionalProperties": {"type": "array", "items": {"type": "number"}}}"#,
        &["observation"],
    )
}

/// JSON schema of `slhap.AgentAction`.
pub fn json_schema_action() -> String {
    agent_schema(
        SCHEMA_ACTION,
        "The action taken at step `step`, as the agent gave it. timestamp = log time = step * dt.",
        r#""action": {"type": "array", "items": {"type": "number"}}"#,
        &["action"],
    )
}

/// JSON schema of `slhap.AgentReward`.
pub fn json_schema_reward() -> String {
    agent_schema(
        SCHEMA_REWARD,
        "The reward of step `step` and whether the episode ended there. timestamp = log time = (step + 1) * dt.",
        r#""reward": {"type": "number"}, "terminated": {"type": "boolean"}, "truncated": {"type": "boolean"}"#,
        &["reward", "terminated", "truncated"],
    )
}

/// An observation of the agent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentObservation {
    /// Step index (0 = after reset).
    pub step: u64,
    /// Simulation time (s).
    pub time: f64,
    /// Values by key (`observation` for a Box space), flattened.
    pub values: BTreeMap<String, Vec<f64>>,
}

/// An action of the agent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentAction {
    /// Step index.
    pub step: u64,
    /// Time it was applied (s).
    pub time: f64,
    /// The values.
    pub action: Vec<f64>,
}

/// A reward and the episode flags.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentReward {
    /// Step index.
    pub step: u64,
    /// Time it was received (s).
    pub time: f64,
    /// The reward.
    pub reward: f64,
    /// The episode terminated at this step.
    pub terminated: bool,
    /// The episode was truncated at this step.
    pub truncated: bool,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObservationMsg {
    timestamp: Stamp,
    step: u64,
    observation: BTreeMap<String, Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActionMsg {
    timestamp: Stamp,
    step: u64,
    action: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RewardMsg {
    timestamp: Stamp,
    step: u64,
    reward: f64,
    terminated: bool,
    truncated: bool,
}

/// A streaming writer of one episode: the recording's writer plus the agent topics.
pub struct EpisodeWriter<W: Write + Seek = FileSink> {
    inner: DemoWriter<W>,
    /// Channel ids of observation, action, reward.
    channels: [u16; 3],
    sequences: [u32; 3],
    buf: Vec<u8>,
}

/// Uncompressed bytes per chunk of an episode file: small, so that a crash loses at most
/// a few dozen steps (each chunk is handed to the OS as soon as it is closed).
pub const EPISODE_CHUNK_SIZE: u64 = 64 * 1024;

fn finite_all(what: &str, vs: &[f64]) -> Result<(), String> {
    match vs.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(format!("{what}[{i}] is {}, but JSON numbers must be finite", vs[i])),
        None => Ok(()),
    }
}

impl EpisodeWriter<FileSink> {
    /// Starts `path` (written as `path.part` until finished). `header.meta.kind` should be
    /// [`slhap_sim::demonstration::RecordKind::Episode`].
    pub fn create(path: impl AsRef<Path>, header: &DemoHeader<'_>) -> Result<EpisodeWriter, WriteError> {
        let settings = WriteSettings { chunk_size: EPISODE_CHUNK_SIZE, ..WriteSettings::default() };
        EpisodeWriter::with(DemoWriter::create_with(path, header, &settings)?)
    }

    /// Starts `path` for an episode in `scene`, with the scene file and its URDF attached.
    pub fn create_in_scene(
        path: impl AsRef<Path>,
        scene: &slhap_sim::Scene,
        meta: &slhap_sim::demonstration::DemoMeta,
        frame_names: &[String],
        visuals: &[slhap_sim::demonstration::VisualShape],
    ) -> Result<EpisodeWriter, WriteError> {
        let scene_file = scene.attachment();
        let urdf_file = scene.urdf_attachment();
        let header = DemoHeader { meta, frame_names, visuals, scene_file: &scene_file, urdf_file: urdf_file.as_ref() };
        EpisodeWriter::create(path, &header)
    }

    /// Finishes the file as complete (the episode ended) and renames it into place.
    pub fn finish(self) -> Result<WriteStats, WriteError> {
        self.inner.finish()
    }

    /// Finishes the file as partial (closed before the episode ended), with `reason`.
    pub fn finish_partial(self, reason: &str) -> Result<WriteStats, WriteError> {
        self.inner.finish_partial(reason)
    }
}

impl<W: Write + Seek> EpisodeWriter<W> {
    /// Starts an episode on any `Write + Seek` destination (e.g. a `Cursor<Vec<u8>>` in a
    /// test); `label` names it in errors.
    pub fn on(sink: W, label: &Path, header: &DemoHeader<'_>) -> Result<EpisodeWriter<W>, WriteError> {
        let settings = WriteSettings { chunk_size: EPISODE_CHUNK_SIZE, ..WriteSettings::default() };
        EpisodeWriter::with(DemoWriter::on(sink, label, header, &settings)?)
    }

    /// Finishes the episode as complete; its statistics and the destination.
    pub fn finish_into(self) -> Result<(WriteStats, W), WriteError> {
        self.inner.finish_into()
    }

    fn with(mut inner: DemoWriter<W>) -> Result<EpisodeWriter<W>, WriteError> {
        let channels = [
            inner.add_json_channel(TOPIC_OBSERVATION, SCHEMA_OBSERVATION, &json_schema_observation())?,
            inner.add_json_channel(TOPIC_ACTION, SCHEMA_ACTION, &json_schema_action())?,
            inner.add_json_channel(TOPIC_REWARD, SCHEMA_REWARD, &json_schema_reward())?,
        ];
        Ok(EpisodeWriter { inner, channels, sequences: [0; 3], buf: Vec::with_capacity(4096) })
    }

    fn bad(&self, record: String, problem: impl ToString) -> WriteError {
        WriteError { file: self.inner.path().to_path_buf(), kind: WriteErrorKind::BadRecord { record, problem: problem.to_string() } }
    }

    fn emit<T: Serialize>(&mut self, topic: usize, log_time: u64, msg: &T, record: impl Fn() -> String) -> Result<(), WriteError> {
        self.buf.clear();
        if let Err(e) = serde_json::to_writer(&mut self.buf, msg) {
            return Err(self.bad(record(), e));
        }
        let seq = self.sequences[topic];
        self.sequences[topic] = seq.wrapping_add(1);
        let buf = std::mem::take(&mut self.buf);
        let r = self.inner.write_extra(self.channels[topic], seq, log_time, &buf);
        self.buf = buf;
        r
    }

    /// Writes what the robot says on `/narration` (a robot narrating its own execution).
    pub fn write_utterance(&mut self, u: &slhap_sim::demonstration::Utterance) -> Result<(), WriteError> {
        self.inner.write_utterance(u)
    }

    /// Writes the state at a step: the frame on `/tf` and the joints on `/youbot/joint_states`.
    pub fn write_state(&mut self, frame: &MocapFrame, joints: &JointStateSample) -> Result<(), WriteError> {
        self.inner.write_frame(frame)?;
        self.inner.write_joint_state(joints)
    }

    /// Writes observation `step` at `time`.
    pub fn write_observation(&mut self, step: u64, time: f64, values: &BTreeMap<String, Vec<f64>>) -> Result<(), WriteError> {
        let record = || format!("observation {step} (t = {time} s)");
        let ns = seconds_to_nanos(time).map_err(|e| self.bad(record(), e))?;
        for (k, v) in values {
            finite_all(k, v).map_err(|e| self.bad(record(), e))?;
        }
        let msg = ObservationMsg { timestamp: Stamp::from_nanos(ns), step, observation: values.clone() };
        self.emit(0, ns, &msg, record)
    }

    /// Writes action `step`, applied at `time`.
    pub fn write_action(&mut self, step: u64, time: f64, action: &[f64]) -> Result<(), WriteError> {
        let record = || format!("action {step} (t = {time} s)");
        let ns = seconds_to_nanos(time).map_err(|e| self.bad(record(), e))?;
        finite_all("action", action).map_err(|e| self.bad(record(), e))?;
        let msg = ActionMsg { timestamp: Stamp::from_nanos(ns), step, action: action.to_vec() };
        self.emit(1, ns, &msg, record)
    }

    /// Writes reward `step`, received at `time`.
    pub fn write_reward(&mut self, r: &AgentReward) -> Result<(), WriteError> {
        let (step, time) = (r.step, r.time);
        let record = || format!("reward {step} (t = {time} s)");
        let ns = seconds_to_nanos(time).map_err(|e| self.bad(record(), e))?;
        finite_all("reward", &[r.reward]).map_err(|e| self.bad(record(), e))?;
        let msg = RewardMsg { timestamp: Stamp::from_nanos(ns), step, reward: r.reward, terminated: r.terminated, truncated: r.truncated };
        self.emit(2, ns, &msg, record)
    }

    /// Closes the current chunk and hands it to the OS now.
    pub fn flush_chunk(&mut self) -> Result<(), WriteError> {
        self.inner.flush_chunk()
    }

    /// The file this writer produces.
    pub fn path(&self) -> &Path {
        self.inner.path()
    }
}

/// An episode read back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Everything in the layout: metadata, frames, joint states, scene, status.
    pub recording: Recording,
    /// Observations, in step order.
    pub observations: Vec<AgentObservation>,
    /// Actions, in step order.
    pub actions: Vec<AgentAction>,
    /// Rewards, in step order.
    pub rewards: Vec<AgentReward>,
}

/// Reads an episode file: the recording and the agent topics.
pub fn read_episode(path: impl AsRef<Path>) -> Result<Episode, ReadError> {
    let path = path.as_ref();
    let label = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ReadError { file: label.clone(), kind: e.into() })?;
    read_episode_bytes(&label, &bytes)
}

/// Reads an episode held in memory; `label` names it in errors.
pub fn read_episode_bytes(label: &str, bytes: &[u8]) -> Result<Episode, ReadError> {
    let fail = |kind: ReadErrorKind| ReadError { file: label.to_string(), kind };
    let (recording, scan) = crate::read::read_scanned(bytes).map_err(fail)?;
    let mut episode = Episode { recording, observations: Vec::new(), actions: Vec::new(), rewards: Vec::new() };
    let mut seen = [false; 3];
    for m in scan.messages {
        let topic = m.channel.topic.as_str();
        let slot = match topic {
            TOPIC_OBSERVATION => 0,
            TOPIC_ACTION => 1,
            TOPIC_REWARD => 2,
            _ => continue,
        };
        if !seen[slot] {
            let expected = [SCHEMA_OBSERVATION, SCHEMA_ACTION, SCHEMA_REWARD][slot];
            let found = m.channel.schema.as_ref().map_or("none", |s| s.name.as_str());
            if found != expected {
                return Err(fail(ReadErrorKind::WrongSchema { topic: topic.into(), found: found.into(), expected: expected.into() }));
            }
            seen[slot] = true;
        }
        let index = [episode.observations.len(), episode.actions.len(), episode.rewards.len()][slot] as u64;
        let bad = |problem: String| fail(ReadErrorKind::BadMessage { topic: topic.into(), index, problem });
        let parse_err = |e: serde_json::Error| bad(format!("invalid JSON for the registered schema: {e}"));
        let check = |stamp: Stamp| match stamp.to_nanos() {
            Some(ns) if ns == m.log_time => Ok(()),
            _ => Err(bad(format!("timestamp field {}.{:09} s differs from the log time {} ns", stamp.sec, stamp.nsec, m.log_time))),
        };
        let time = nanos_to_seconds(m.log_time);
        match slot {
            0 => {
                let o: ObservationMsg = serde_json::from_slice(&m.data).map_err(parse_err)?;
                check(o.timestamp)?;
                episode.observations.push(AgentObservation { step: o.step, time, values: o.observation });
            }
            1 => {
                let a: ActionMsg = serde_json::from_slice(&m.data).map_err(parse_err)?;
                check(a.timestamp)?;
                episode.actions.push(AgentAction { step: a.step, time, action: a.action });
            }
            _ => {
                let r: RewardMsg = serde_json::from_slice(&m.data).map_err(parse_err)?;
                check(r.timestamp)?;
                episode.rewards.push(AgentReward {
                    step: r.step,
                    time,
                    reward: r.reward,
                    terminated: r.terminated,
                    truncated: r.truncated,
                });
            }
        }
    }
    Ok(episode)
}

/// The layout's topic names plus the agent topics of an episode file.
pub fn episode_topics() -> Vec<&'static str> {
    let mut t: Vec<&'static str> = layout::TOPICS.iter().map(|s| s.topic).collect();
    t.extend([TOPIC_OBSERVATION, TOPIC_ACTION, TOPIC_REWARD]);
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::sample_demonstration;
    use crate::time::nanos_to_seconds;
    use slhap_sim::demonstration::RecordKind;

    #[test]
    fn an_episode_round_trips_with_its_agent_topics() {
        let mut demo = sample_demonstration(3, 5);
        demo.meta.kind = RecordKind::Episode;
        demo.narration.clear();
        demo.ground_truth.clear();
        demo.snapshots.clear();
        let dir = std::env::temp_dir().join(format!("slhap-episode-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ep.mcap");
        let mut w = EpisodeWriter::create(&path, &DemoHeader::of(&demo)).unwrap();
        let joints =
            |t: f64| JointStateSample { time: t, names: vec!["a".into()], positions: vec![t], velocities: vec![0.1], efforts: vec![0.0] };
        for (i, f) in demo.frames.iter().enumerate() {
            let t = nanos_to_seconds(i as u64 * 25_000_000);
            let frame = MocapFrame { time: t, poses: f.poses.clone() };
            w.write_state(&frame, &joints(t)).unwrap();
            let obs = BTreeMap::from([("observation".to_string(), vec![i as f64, 0.1f32 as f64, -3.5e-7])]);
            w.write_observation(i as u64, t, &obs).unwrap();
            if i + 1 < demo.frames.len() {
                w.write_action(i as u64, t, &[0.25, -1.0, 1.0 / 3.0]).unwrap();
                let next = nanos_to_seconds((i as u64 + 1) * 25_000_000);
                let last = i + 2 == demo.frames.len();
                w.write_reward(&AgentReward { step: i as u64, time: next, reward: -0.1 * i as f64, terminated: last, truncated: false })
                    .unwrap();
            }
        }
        w.finish().unwrap();
        let e = read_episode(&path).unwrap();
        assert_eq!(e.recording.demonstration.frames.len(), 5);
        assert_eq!(e.recording.demonstration.joint_states.len(), 5);
        assert_eq!(e.observations.len(), 5);
        assert_eq!(e.actions.len(), 4);
        assert_eq!(e.rewards.len(), 4);
        assert_eq!(e.observations[2].values["observation"], vec![2.0, 0.1f32 as f64, -3.5e-7]);
        assert_eq!(e.actions[3].action, vec![0.25, -1.0, 1.0 / 3.0]);
        assert!(e.rewards[3].terminated && !e.rewards[2].terminated);
        assert_eq!(e.rewards[1].time, 0.05);
        // The layout reader takes it as a recording of kind episode.
        let r = crate::read_recording(&path).unwrap();
        assert_eq!(r.demonstration.meta.kind, RecordKind::Episode);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn agent_schemas_parse_and_list_every_property_as_required() {
        for text in [json_schema_observation(), json_schema_action(), json_schema_reward()] {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert_eq!(v["required"].as_array().unwrap().len(), v["properties"].as_object().unwrap().len());
        }
        assert_eq!(episode_topics().len(), layout::TOPICS.len() + 3);
    }
}
