//! The typed reader: checks that a file has the slhap layout (channels, schemas,
//! encodings, metadata, attachments) and rebuilds the [`Demonstration`] from its messages.
//! A file of another layout is refused with an error saying what is missing or wrong.

use crate::json_messages::{decode_joint_state, decode_narration, decode_snapshot, decode_span};
use crate::layout::{self, METADATA_DEMONSTRATION, METADATA_RECORDING, TOPICS};
use crate::meta::{DemoRecord, RecordingStatus, TopicCounts, parse_demo_metadata, parse_recording_metadata};
use crate::scene::decode_scene;
use crate::tf::decode_tf;
use mcap::{Channel, MAGIC};
use slhap_sim::demonstration::{Demonstration, FeatureSnapshot, JointStateSample, MocapFrame, PrimitiveSpan, Utterance, VisualShape};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Something that stops `file` from being read as a slhap recording.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {kind}")]
pub struct ReadError {
    /// The file (or a label for bytes in memory).
    pub file: String,
    /// What is missing or wrong.
    pub kind: ReadErrorKind,
}

/// What is missing or wrong in a file.
#[derive(Debug, thiserror::Error)]
pub enum ReadErrorKind {
    /// The file could not be read.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// The MCAP structure is broken.
    #[error("MCAP error: {0}")]
    Mcap(#[from] mcap::McapError),
    /// No summary section.
    #[error("no summary section: the file is truncated or was never finished; recovery can still read its complete chunks")]
    NoSummary,
    /// The metadata record that makes a file a slhap recording is absent.
    #[error("no {METADATA_DEMONSTRATION} metadata: not a slhap recording")]
    NoDemoMetadata,
    /// A metadata record appears twice.
    #[error("metadata {name} appears {count} times, expected once")]
    DuplicateMetadata {
        /// Record name.
        name: String,
        /// How often it appears.
        count: usize,
    },
    /// A metadata key is missing or unreadable.
    #[error("metadata {name} key `{key}` {problem}")]
    BadMetadata {
        /// Record name.
        name: String,
        /// The key.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// A topic of the layout has no channel.
    #[error("no channel on topic {topic} (expected schema {expected})")]
    MissingTopic {
        /// The topic.
        topic: String,
        /// Its schema in the layout.
        expected: String,
    },
    /// A topic of the layout has several channels.
    #[error("topic {topic} has {count} channels, expected one")]
    DuplicateTopic {
        /// The topic.
        topic: String,
        /// How many channels.
        count: usize,
    },
    /// A topic has the wrong schema.
    #[error("topic {topic} has schema {found}, expected {expected}")]
    WrongSchema {
        /// The topic.
        topic: String,
        /// The schema name found (`none` for no schema).
        found: String,
        /// The layout's schema name.
        expected: String,
    },
    /// A topic's schema has the wrong encoding.
    #[error("topic {topic} has schema encoding {found}, expected {expected}")]
    WrongSchemaEncoding {
        /// The topic.
        topic: String,
        /// The encoding found.
        found: String,
        /// The layout's encoding.
        expected: String,
    },
    /// A topic's messages have the wrong encoding.
    #[error("topic {topic} has message encoding {found}, expected {expected}")]
    WrongMessageEncoding {
        /// The topic.
        topic: String,
        /// The encoding found.
        found: String,
        /// The layout's encoding.
        expected: String,
    },
    /// A message cannot be decoded or breaks the layout's rules.
    #[error("message {index} on {topic}: {problem}")]
    BadMessage {
        /// The topic.
        topic: String,
        /// Position of the message among the topic's messages (from 0).
        index: u64,
        /// What is wrong.
        problem: String,
    },
    /// An attachment named by the metadata is absent.
    #[error("no attachment named `{name}` (the metadata names it)")]
    MissingAttachment {
        /// Its name.
        name: String,
    },
    /// An attachment is not text.
    #[error("attachment `{name}`: {problem}")]
    BadAttachment {
        /// Its name.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// `/scene` does not have exactly one message.
    #[error("topic {} has {found} messages, expected exactly 1", layout::TOPIC_SCENE)]
    SceneMessages {
        /// How many it has.
        found: u64,
    },
    /// The file holds a different number of messages than the writer recorded.
    #[error("{METADATA_RECORDING} says {recorded} messages on {topic}, but the file has {found}")]
    CountMismatch {
        /// The topic.
        topic: String,
        /// The count in `slhap.recording`.
        recorded: u64,
        /// The count in the file.
        found: u64,
    },
}

/// A recording read back: the demonstration, how the writer ended, and message counts.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Recording {
    /// The data.
    pub demonstration: Demonstration,
    /// Complete, partial (Ctrl-C) or unfinished (a crash or a cut file).
    pub status: RecordingStatus,
    /// Messages read per topic.
    pub counts: TopicCounts,
}

/// Checks the channels of a file against the layout: every topic present once, with the
/// layout's schema name, schema encoding and message encoding. Other topics are allowed.
pub(crate) fn check_channels<'a>(channels: impl IntoIterator<Item = &'a Channel<'a>>) -> Result<(), ReadErrorKind> {
    let channels: Vec<&Channel<'_>> = channels.into_iter().collect();
    for spec in &TOPICS {
        let on_topic: Vec<&&Channel<'_>> = channels.iter().filter(|c| c.topic == spec.topic).collect();
        let c = match on_topic.as_slice() {
            [] => {
                return Err(ReadErrorKind::MissingTopic { topic: spec.topic.into(), expected: spec.schema_name.into() });
            }
            [c] => c,
            many => {
                return Err(ReadErrorKind::DuplicateTopic { topic: spec.topic.into(), count: many.len() });
            }
        };
        let (name, encoding) = c.schema.as_ref().map_or(("none", ""), |s| (s.name.as_str(), s.encoding.as_str()));
        if name != spec.schema_name {
            return Err(ReadErrorKind::WrongSchema { topic: spec.topic.into(), found: name.into(), expected: spec.schema_name.into() });
        }
        if encoding != spec.schema_encoding {
            return Err(ReadErrorKind::WrongSchemaEncoding {
                topic: spec.topic.into(),
                found: encoding.into(),
                expected: spec.schema_encoding.into(),
            });
        }
        if c.message_encoding != spec.message_encoding {
            return Err(ReadErrorKind::WrongMessageEncoding {
                topic: spec.topic.into(),
                found: c.message_encoding.clone(),
                expected: spec.message_encoding.into(),
            });
        }
    }
    Ok(())
}

/// Finds the two metadata records among `records` (name, key-value map).
pub(crate) fn parse_metadata<'a>(
    records: impl IntoIterator<Item = (&'a str, &'a BTreeMap<String, String>)>,
) -> Result<(DemoRecord, Option<(RecordingStatus, TopicCounts)>), ReadErrorKind> {
    let mut demo = Vec::new();
    let mut recording = Vec::new();
    for (name, map) in records {
        match name {
            METADATA_DEMONSTRATION => demo.push(map),
            METADATA_RECORDING => recording.push(map),
            _ => {}
        }
    }
    let bad = |name: &str, (key, problem): (String, String)| ReadErrorKind::BadMetadata { name: name.into(), key, problem };
    let demo = match demo.as_slice() {
        [] => return Err(ReadErrorKind::NoDemoMetadata),
        [m] => parse_demo_metadata(m).map_err(|p| bad(METADATA_DEMONSTRATION, p))?,
        many => {
            return Err(ReadErrorKind::DuplicateMetadata { name: METADATA_DEMONSTRATION.into(), count: many.len() });
        }
    };
    let recording = match recording.as_slice() {
        [] => None,
        [m] => Some(parse_recording_metadata(m).map_err(|p| bad(METADATA_RECORDING, p))?),
        many => {
            return Err(ReadErrorKind::DuplicateMetadata { name: METADATA_RECORDING.into(), count: many.len() });
        }
    };
    Ok((demo, recording))
}

/// Rebuilds a demonstration from the messages of a file, in file order.
pub(crate) struct Assembler {
    record: DemoRecord,
    index: HashMap<String, usize>,
    frames: Vec<MocapFrame>,
    narration: Vec<Utterance>,
    ground_truth: Vec<PrimitiveSpan>,
    snapshots: Vec<FeatureSnapshot>,
    joint_states: Vec<JointStateSample>,
    visuals: Vec<VisualShape>,
    scene_messages: u64,
    log_messages: u64,
}

impl Assembler {
    /// An assembler for the recording described by `record`.
    pub(crate) fn new(record: DemoRecord) -> Assembler {
        let index = record.frame_names.iter().enumerate().map(|(i, n)| (n.clone(), i)).collect();
        Assembler {
            record,
            index,
            frames: Vec::new(),
            narration: Vec::new(),
            ground_truth: Vec::new(),
            snapshots: Vec::new(),
            joint_states: Vec::new(),
            visuals: Vec::new(),
            scene_messages: 0,
            log_messages: 0,
        }
    }

    /// Adds one message; messages on topics outside the layout are ignored.
    pub(crate) fn add(&mut self, topic: &str, log_time: u64, data: &[u8]) -> Result<(), ReadErrorKind> {
        let (index, decoded) = match topic {
            layout::TOPIC_TF => (
                self.frames.len() as u64,
                decode_tf(data, log_time, &self.index, self.record.frame_names.len()).map(|f| self.frames.push(f)),
            ),
            layout::TOPIC_NARRATION => (self.narration.len() as u64, decode_narration(data, log_time).map(|u| self.narration.push(u))),
            layout::TOPIC_GROUND_TRUTH => (self.ground_truth.len() as u64, decode_span(data, log_time).map(|s| self.ground_truth.push(s))),
            layout::TOPIC_SNAPSHOTS => (self.snapshots.len() as u64, decode_snapshot(data, log_time).map(|s| self.snapshots.push(s))),
            layout::TOPIC_JOINT_STATES => {
                (self.joint_states.len() as u64, decode_joint_state(data, log_time).map(|j| self.joint_states.push(j)))
            }
            layout::TOPIC_SCENE => {
                self.scene_messages += 1;
                if self.scene_messages > 1 {
                    return Err(ReadErrorKind::SceneMessages { found: self.scene_messages });
                }
                (0, decode_scene(data, log_time).map(|v| self.visuals = v))
            }
            layout::TOPIC_NARRATION_LOG => {
                // Only the text for Foxglove's log panel: the narration itself is on /narration.
                self.log_messages += 1;
                (self.log_messages - 1, Ok(()))
            }
            _ => return Ok(()),
        };
        decoded.map_err(|problem| ReadErrorKind::BadMessage { topic: topic.into(), index, problem })
    }

    /// Messages read per topic.
    pub(crate) fn counts(&self) -> TopicCounts {
        TopicCounts {
            frames: self.frames.len() as u64,
            utterances: self.narration.len() as u64,
            spans: self.ground_truth.len() as u64,
            snapshots: self.snapshots.len() as u64,
            joint_states: self.joint_states.len() as u64,
        }
    }

    /// The demonstration, with its attachments (`attachment(name)` gives an attachment's
    /// bytes). `complete` demands exactly one `/scene` message.
    pub(crate) fn finish<'b>(self, attachment: impl Fn(&str) -> Option<&'b [u8]>, complete: bool) -> Result<Demonstration, ReadErrorKind> {
        if complete && self.scene_messages != 1 {
            return Err(ReadErrorKind::SceneMessages { found: self.scene_messages });
        }
        let text = |name: &str| -> Result<(String, String), ReadErrorKind> {
            let bytes = attachment(name).ok_or_else(|| ReadErrorKind::MissingAttachment { name: name.into() })?;
            let text = std::str::from_utf8(bytes)
                .map_err(|e| ReadErrorKind::BadAttachment { name: name.into(), problem: format!("not UTF-8 text: {e}") })?;
            Ok((name.to_string(), text.to_string()))
        };
        let scene_file = if self.record.scene_file.is_empty() { (String::new(), String::new()) } else { text(&self.record.scene_file)? };
        let urdf_file = self.record.urdf_file.as_deref().map(text).transpose()?;
        Ok(Demonstration {
            meta: self.record.meta,
            frame_names: self.record.frame_names,
            frames: self.frames,
            narration: self.narration,
            ground_truth: self.ground_truth,
            snapshots: self.snapshots,
            joint_states: self.joint_states,
            visuals: self.visuals,
            scene_file,
            urdf_file,
        })
    }
}

/// Checks the counts the writer recorded against the counts read.
pub(crate) fn check_counts(recorded: &TopicCounts, found: &TopicCounts, log_messages: Option<u64>) -> Result<(), ReadErrorKind> {
    let pairs = [
        (layout::TOPIC_TF, recorded.frames, found.frames),
        (layout::TOPIC_NARRATION, recorded.utterances, found.utterances),
        (layout::TOPIC_GROUND_TRUTH, recorded.spans, found.spans),
        (layout::TOPIC_SNAPSHOTS, recorded.snapshots, found.snapshots),
        (layout::TOPIC_JOINT_STATES, recorded.joint_states, found.joint_states),
    ];
    let log = log_messages.map(|n| (layout::TOPIC_NARRATION_LOG, recorded.utterances, n));
    for (topic, recorded, found) in pairs.into_iter().chain(log) {
        if recorded != found {
            return Err(ReadErrorKind::CountMismatch { topic: topic.into(), recorded, found });
        }
    }
    Ok(())
}

/// Reads a finished file and returns only the demonstration.
pub fn read_demonstration(path: impl AsRef<Path>) -> Result<Demonstration, ReadError> {
    read_recording(path).map(|r| r.demonstration)
}

/// Reads a finished file (summary present) in the slhap layout.
pub fn read_recording(path: impl AsRef<Path>) -> Result<Recording, ReadError> {
    let path = path.as_ref();
    let label = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ReadError { file: label.clone(), kind: e.into() })?;
    read_recording_bytes(&label, &bytes)
}

/// Reads a finished file held in memory; `label` names it in errors.
pub fn read_recording_bytes(label: &str, bytes: &[u8]) -> Result<Recording, ReadError> {
    read_scanned(bytes).map(|(recording, _)| recording).map_err(|kind| ReadError { file: label.to_string(), kind })
}

/// The recording in `bytes` and the one pass it was read from (the episode reader takes its
/// agent topics from the same pass).
pub(crate) fn read_scanned(bytes: &[u8]) -> Result<(Recording, crate::chunk::Scan), ReadErrorKind> {
    // An MCAP start without the closing magic: cut or never finished.
    if bytes.starts_with(MAGIC) && !bytes.ends_with(MAGIC) {
        return Err(ReadErrorKind::NoSummary);
    }
    // One pass, bounded by the bytes at hand, every chunk's and attachment's CRC checked
    // before its records are used: a flipped byte is refused, as Python's
    // `make_reader(validate_crcs=True)` refuses it. No offset the file gives is followed.
    let scan = crate::chunk::scan(bytes)?;
    if !scan.summary {
        return Err(ReadErrorKind::NoSummary);
    }
    check_channels(scan.channels.iter().map(|c| c.as_ref()))?;
    let (record, recording) = parse_metadata(scan.metadata.iter().map(|m| (m.name.as_str(), &m.metadata)))?;
    let mut asm = Assembler::new(record);
    for m in &scan.messages {
        asm.add(&m.channel.topic, m.log_time, &m.data)?;
    }
    let counts = asm.counts();
    let status = match recording {
        Some((status, recorded)) => {
            check_counts(&recorded, &counts, Some(asm.log_messages))?;
            status
        }
        None => RecordingStatus::Unfinished,
    };
    let demonstration = asm.finish(|name| scan.attachments.iter().find(|(n, _)| n == name).map(|(_, d)| d.as_slice()), true)?;
    Ok((Recording { demonstration, status, counts }, scan))
}
