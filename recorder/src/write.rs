//! The typed writer: a streaming [`DemoWriter`] (header first, then frames, utterances,
//! spans, snapshots and joint states as they come, then `finish`) and
//! [`write_demonstration`] for a whole [`Demonstration`]. Crash safety: the file is
//! written under a temporary name next to the target, each chunk is handed to the OS as
//! soon as it is complete, and only `finish`/`finish_partial` rename it into place.

use crate::json_messages::{encode_joint_state, encode_narration, encode_snapshot, encode_span};
use crate::layout::{self, METADATA_DEMONSTRATION, METADATA_RECORDING, TOPICS};
use crate::meta::{RecordingStatus, TopicCounts, demo_metadata, recording_metadata};
use crate::scene::encode_scene;
use crate::tf::TfEncoder;
use crate::time::{nanos_to_seconds, seconds_to_nanos, timestamp};
use foxglove::Encode;
use foxglove::messages::{FrameTransforms, Log, SceneUpdate, log::Level};
use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, WriteOptions};
use slhap_sim::demonstration::{
    DemoMeta, Demonstration, FeatureSnapshot, JointStateSample, MocapFrame, PrimitiveSpan, Utterance, VisualShape,
};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// Something that went wrong while writing `file`.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", file.display())]
pub struct WriteError {
    /// The file being written (the target, not the temporary name).
    pub file: PathBuf,
    /// What went wrong.
    pub kind: WriteErrorKind,
}

/// What went wrong while writing.
#[derive(Debug, thiserror::Error)]
pub enum WriteErrorKind {
    /// Creating, writing, syncing or renaming the file failed.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// The MCAP writer failed.
    #[error("MCAP error: {0}")]
    Mcap(mcap::McapError),
    /// The path names a folder.
    #[error("is a folder; expected a file name")]
    Folder,
    /// A value handed to the writer cannot be recorded.
    #[error("{record}: {problem}")]
    BadRecord {
        /// Which record, e.g. `frame 12 (t = 0.12 s)` or `utterance 3`.
        record: String,
        /// What is wrong with it.
        problem: String,
    },
}

impl From<mcap::McapError> for WriteErrorKind {
    /// An I/O error inside the MCAP writer is an I/O error: its message (a full disk) is kept.
    fn from(e: mcap::McapError) -> WriteErrorKind {
        match e {
            mcap::McapError::Io(e) => WriteErrorKind::Io(e),
            e => WriteErrorKind::Mcap(e),
        }
    }
}

/// Everything written before the first message: metadata, attachments, the shapes.
#[derive(Debug, Clone, Copy)]
pub struct DemoHeader<'a> {
    /// Metadata of the recording.
    pub meta: &'a DemoMeta,
    /// Names of the tracked frames; every frame's poses align with them.
    pub frame_names: &'a [String],
    /// Shapes to draw (`/scene`).
    pub visuals: &'a [VisualShape],
    /// The scene file (name, text); attached unless the name is empty.
    pub scene_file: &'a (String, String),
    /// The URDF (name, text), attached if present.
    pub urdf_file: Option<&'a (String, String)>,
}

impl<'a> DemoHeader<'a> {
    /// The header of a whole demonstration.
    pub fn of(demo: &'a Demonstration) -> DemoHeader<'a> {
        DemoHeader {
            meta: &demo.meta,
            frame_names: &demo.frame_names,
            visuals: &demo.visuals,
            scene_file: &demo.scene_file,
            urdf_file: demo.urdf_file.as_ref(),
        }
    }
}

/// Chunking and compression settings (the layout fixes zstd).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriteSettings {
    /// Uncompressed bytes after which a chunk is closed and handed to the OS.
    pub chunk_size: u64,
    /// zstd level; 0 means zstd's default (3).
    pub zstd_level: u32,
}

impl Default for WriteSettings {
    /// 1 MiB chunks (about 7 s of a 20-frame demonstration at 100 Hz), zstd level 3.
    fn default() -> Self {
        WriteSettings { chunk_size: 1024 * 1024, zstd_level: 0 }
    }
}

/// What a finished file holds.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WriteStats {
    /// The file.
    pub path: PathBuf,
    /// Its size (bytes).
    pub bytes: u64,
    /// Messages on all topics.
    pub messages: u64,
    /// Chunks.
    pub chunks: usize,
    /// Messages per topic.
    pub counts: TopicCounts,
    /// Earliest log time (s), 0 without messages.
    pub start_time: f64,
    /// Latest log time (s), 0 without messages.
    pub end_time: f64,
    /// Complete or partial.
    pub status: RecordingStatus,
}

/// Fixed per-message overhead of an MCAP message record (opcode, length, channel id,
/// sequence, log time, publish time), counted towards the chunk size.
const MESSAGE_RECORD_OVERHEAD: u64 = 1 + 8 + 2 + 4 + 8 + 8;

// Positions of the topics in `layout::TOPICS` (checked by a test).
const TF: usize = 0;
const SCENE: usize = 1;
const NARRATION: usize = 2;
const NARRATION_LOG: usize = 3;
const GROUND_TRUTH: usize = 4;
const JOINT_STATES: usize = 5;
const SNAPSHOTS: usize = 6;

/// The temporary name next to `target` that a file is written under until it is finished.
pub fn temporary_path(target: &Path) -> Option<PathBuf> {
    let name = target.file_name()?;
    let mut temp = name.to_os_string();
    temp.push(".part");
    Some(target.with_file_name(temp))
}

/// A streaming writer of one recording in the slhap layout.
///
/// Dropped without `finish`/`finish_partial` (a panic, an error path), the temporary file
/// stays under its `.part` name as a valid MCAP without a `slhap.recording` record: the
/// reader reports it as [`RecordingStatus::Unfinished`].
pub struct DemoWriter<W: Write + Seek = FileSink> {
    label: PathBuf,
    w: mcap::Writer<W>,
    channels: [u16; 7],
    sequences: [u32; 7],
    tf: TfEncoder,
    visuals: Vec<VisualShape>,
    scene_written: bool,
    buf: Vec<u8>,
    chunk_bytes: u64,
    chunk_size: u64,
    counts: TopicCounts,
    bounds: Option<(u64, u64)>,
}

fn protobuf_schema<T: Encode>(topic: &str) -> Result<foxglove::Schema, WriteErrorKind> {
    T::get_schema().ok_or_else(|| WriteErrorKind::BadRecord {
        record: format!("schema of {topic}"),
        problem: "the foxglove crate gave no schema".into(),
    })
}

/// The default destination of a writer: a file written under its temporary name
/// ([`temporary_path`]) and renamed into place when finished, so a reader never sees a
/// half-written file under the final name. After a failed write (a full disk) the
/// temporary file is removed when the sink is dropped; dropped without a failure (a panic,
/// an interruption) it stays, a valid MCAP up to its last complete chunk.
pub struct FileSink {
    file: Option<BufWriter<File>>,
    temp: PathBuf,
    target: PathBuf,
    failed: bool,
}

impl FileSink {
    /// Creates the temporary file of `target`.
    pub fn create(target: &Path) -> Result<FileSink, WriteError> {
        let fail = |kind: WriteErrorKind| WriteError { file: target.to_path_buf(), kind };
        if target.is_dir() {
            return Err(fail(WriteErrorKind::Folder));
        }
        let temp = temporary_path(target)
            .ok_or_else(|| fail(WriteErrorKind::BadRecord { record: "path".into(), problem: "has no file name".into() }))?;
        let file = File::create(&temp).map_err(|e| fail(e.into()))?;
        Ok(FileSink { file: Some(BufWriter::with_capacity(256 * 1024, file)), temp, target: target.to_path_buf(), failed: false })
    }

    /// Flushes, syncs and renames the file into place; its size in bytes.
    fn close(mut self) -> Result<u64, WriteError> {
        let target = self.target.clone();
        let mut fail = |kind: WriteErrorKind| {
            self.failed = true;
            WriteError { file: target.clone(), kind }
        };
        let Some(file) = self.file.take() else { return Err(fail(WriteErrorKind::Io(std::io::ErrorKind::BrokenPipe.into()))) };
        let file = file.into_inner().map_err(|e| fail(e.into_error().into()))?;
        file.sync_all().map_err(|e| fail(e.into()))?;
        drop(file);
        std::fs::rename(&self.temp, &target).map_err(|e| fail(e.into()))?;
        Ok(std::fs::metadata(&target).map_err(|e| fail(e.into()))?.len())
    }

    fn io<T>(&mut self, op: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<T>) -> std::io::Result<T> {
        let result = match self.file.as_mut() {
            Some(f) => op(f),
            None => Err(std::io::ErrorKind::BrokenPipe.into()),
        };
        self.failed |= result.is_err();
        result
    }
}

/// Writes `bytes` to `target` whole or not at all, through a [`FileSink`]: under the
/// temporary name, synced and renamed into place; a folder is refused before writing, and
/// after a failed write (a full disk) no file is left. Its size in bytes.
pub fn write_file(target: &Path, bytes: &[u8]) -> Result<u64, WriteError> {
    let mut sink = FileSink::create(target)?;
    sink.write_all(bytes).map_err(|e| WriteError { file: target.to_path_buf(), kind: e.into() })?;
    sink.close()
}

impl Drop for FileSink {
    fn drop(&mut self) {
        if self.failed {
            self.file = None;
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

impl Write for FileSink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.io(|f| f.write(buf))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.io(|f| f.flush())
    }
}

impl Seek for FileSink {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.io(|f| f.seek(pos))
    }
}

impl DemoWriter<FileSink> {
    /// Starts `path` (written as `path.part` until finished) with default settings.
    pub fn create(path: impl AsRef<Path>, header: &DemoHeader<'_>) -> Result<DemoWriter, WriteError> {
        DemoWriter::create_with(path, header, &WriteSettings::default())
    }

    /// Starts `path` with the given chunking and compression settings.
    pub fn create_with(path: impl AsRef<Path>, header: &DemoHeader<'_>, settings: &WriteSettings) -> Result<DemoWriter, WriteError> {
        let target = path.as_ref().to_path_buf();
        let sink = FileSink::create(&target)?;
        DemoWriter::on(sink, &target, header, settings)
    }

    /// Finishes the file as complete and renames it into place.
    pub fn finish(self) -> Result<WriteStats, WriteError> {
        let (mut stats, sink) = self.finish_as(RecordingStatus::Complete)?;
        stats.bytes = sink.close()?;
        Ok(stats)
    }

    /// Finishes the file with what has been written so far, marked partial with `reason`
    /// in the `slhap.recording` metadata (for Ctrl-C), and renames it into place.
    pub fn finish_partial(self, reason: &str) -> Result<WriteStats, WriteError> {
        let (mut stats, sink) = self.finish_as(RecordingStatus::Partial { reason: reason.to_string() })?;
        stats.bytes = sink.close()?;
        Ok(stats)
    }
}

impl<W: Write + Seek> DemoWriter<W> {
    /// Starts a recording on any `Write + Seek` destination (e.g. a `Cursor<Vec<u8>>` in
    /// memory); `label` names it in errors and in [`WriteStats::path`].
    pub fn on(sink: W, label: &Path, header: &DemoHeader<'_>, settings: &WriteSettings) -> Result<DemoWriter<W>, WriteError> {
        DemoWriter::open(sink, label, header, settings).map_err(|kind| WriteError { file: label.to_path_buf(), kind })
    }

    /// Finishes the recording as complete; its statistics and the destination.
    pub fn finish_into(self) -> Result<(WriteStats, W), WriteError> {
        let (mut stats, mut sink) = self.finish_as(RecordingStatus::Complete)?;
        stats.bytes = sink.stream_position().map_err(|e| WriteError { file: stats.path.clone(), kind: e.into() })?;
        Ok((stats, sink))
    }

    fn open(sink: W, label: &Path, header: &DemoHeader<'_>, settings: &WriteSettings) -> Result<DemoWriter<W>, WriteErrorKind> {
        let metadata = demo_metadata(header.meta, header.frame_names, &header.scene_file.0, header.urdf_file.map(|u| u.0.as_str()))
            .map_err(|problem| WriteErrorKind::BadRecord { record: "metadata".into(), problem })?;
        for (i, a) in header.frame_names.iter().enumerate() {
            if header.frame_names[..i].contains(a) {
                return Err(WriteErrorKind::BadRecord { record: "frame_names".into(), problem: format!("names `{a}` twice") });
            }
        }
        let options = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .compression_level(settings.zstd_level)
            // Single-threaded zstd: the output does not depend on the machine's core count,
            // and parallel generation already keeps the cores busy.
            .compression_threads(0)
            // This writer closes chunks itself (see `emit`), so it can flush each one.
            .chunk_size(None)
            .library(format!("slhap-recorder/{} {}", env!("CARGO_PKG_VERSION"), mcap::LIBRARY_IDENTIFIER));
        let mut w = options.create(sink)?;
        for (file, media_type) in [(Some(header.scene_file), layout::MEDIA_TYPE_SCENE), (header.urdf_file, layout::MEDIA_TYPE_URDF)] {
            if let Some((name, text)) = file.filter(|f| !f.0.is_empty()) {
                w.attach(&Attachment {
                    log_time: 0,
                    create_time: 0,
                    name: name.clone(),
                    media_type: media_type.to_string(),
                    data: Cow::Borrowed(text.as_bytes()),
                })?;
            }
        }
        w.write_metadata(&Metadata { name: METADATA_DEMONSTRATION.to_string(), metadata })?;
        let mut channels = [0u16; 7];
        for (i, spec) in TOPICS.iter().enumerate() {
            let schema_id = match spec.schema_name {
                layout::SCHEMA_FRAME_TRANSFORMS => {
                    let s = protobuf_schema::<FrameTransforms>(spec.topic)?;
                    w.add_schema(&s.name, &s.encoding, &s.data)?
                }
                layout::SCHEMA_SCENE_UPDATE => {
                    let s = protobuf_schema::<SceneUpdate>(spec.topic)?;
                    w.add_schema(&s.name, &s.encoding, &s.data)?
                }
                layout::SCHEMA_LOG => {
                    let s = protobuf_schema::<Log>(spec.topic)?;
                    w.add_schema(&s.name, &s.encoding, &s.data)?
                }
                json_name => {
                    // True invariant: every other topic of TOPICS has a JSON schema (tested).
                    let text = layout::json_schema(json_name).expect("a JSON schema for every JSON topic");
                    w.add_schema(json_name, spec.schema_encoding, text.as_bytes())?
                }
            };
            channels[i] = w.add_channel(schema_id, spec.topic, spec.message_encoding, &BTreeMap::new())?;
        }
        Ok(DemoWriter {
            label: label.to_path_buf(),
            w,
            channels,
            sequences: [0; 7],
            tf: TfEncoder::new(header.frame_names),
            visuals: header.visuals.to_vec(),
            scene_written: false,
            buf: Vec::with_capacity(4096),
            chunk_bytes: 0,
            chunk_size: settings.chunk_size.max(1),
            counts: TopicCounts::default(),
            bounds: None,
        })
    }

    /// The file this writer will produce (or the label of its destination).
    pub fn path(&self) -> &Path {
        &self.label
    }

    /// Messages written so far, per topic.
    pub fn counts(&self) -> TopicCounts {
        self.counts
    }

    fn err(&self, kind: WriteErrorKind) -> WriteError {
        WriteError { file: self.label.clone(), kind }
    }

    fn bad(&self, record: String, problem: impl ToString) -> WriteError {
        self.err(WriteErrorKind::BadRecord { record, problem: problem.to_string() })
    }

    /// Writes `self.buf` on topic `topic` (an index into TOPICS) at `log_time`.
    fn emit(&mut self, topic: usize, log_time: u64) -> Result<(), WriteError> {
        let header = MessageHeader { channel_id: self.channels[topic], sequence: self.sequences[topic], log_time, publish_time: log_time };
        self.sequences[topic] = self.sequences[topic].wrapping_add(1);
        if let Err(e) = self.w.write_to_known_channel(&header, &self.buf) {
            return Err(self.err(e.into()));
        }
        self.bounds = Some(match self.bounds {
            None => (log_time, log_time),
            Some((a, b)) => (a.min(log_time), b.max(log_time)),
        });
        self.chunk_bytes += MESSAGE_RECORD_OVERHEAD + self.buf.len() as u64;
        if self.chunk_bytes >= self.chunk_size {
            // Closes the chunk and flushes it to the OS: a crash from here on loses nothing
            // written so far.
            self.w.flush().map_err(|e| self.err(e.into()))?;
            self.chunk_bytes = 0;
        }
        Ok(())
    }

    fn write_scene(&mut self, log_time: u64) -> Result<(), WriteError> {
        let visuals = std::mem::take(&mut self.visuals);
        let encoded = encode_scene(&mut self.buf, &visuals, log_time);
        self.visuals = visuals;
        encoded.map_err(|p| self.bad("scene".into(), p))?;
        self.emit(SCENE, log_time)?;
        self.scene_written = true;
        Ok(())
    }

    /// Writes one motion-capture frame on `/tf` (and `/scene` before the first one).
    pub fn write_frame(&mut self, frame: &MocapFrame) -> Result<(), WriteError> {
        let n = self.counts.frames;
        let record = move || format!("frame {n} (t = {} s)", frame.time);
        let ns = seconds_to_nanos(frame.time).map_err(|e| self.bad(record(), e))?;
        if !self.scene_written {
            self.write_scene(ns)?;
        }
        if let Err(p) = self.tf.encode(&mut self.buf, frame, ns) {
            return Err(self.bad(record(), p));
        }
        self.emit(TF, ns)?;
        self.counts.frames += 1;
        Ok(())
    }

    /// Writes one utterance on `/narration` and its text on `/narration/log`, at its onset.
    pub fn write_utterance(&mut self, u: &Utterance) -> Result<(), WriteError> {
        let n = self.counts.utterances;
        let record = move || format!("utterance {n} (\"{}\")", u.text);
        let ns = seconds_to_nanos(u.onset).map_err(|e| self.bad(record(), format!("onset: {e}")))?;
        if let Err(p) = encode_narration(&mut self.buf, u, ns) {
            return Err(self.bad(record(), p));
        }
        self.emit(NARRATION, ns)?;
        let log = Log {
            timestamp: Some(timestamp(ns)),
            level: Level::Info as i32,
            message: u.text.clone(),
            name: layout::NARRATION_LOG_NAME.to_string(),
            file: String::new(),
            line: 0,
        };
        self.buf.clear();
        if let Err(e) = log.encode(&mut self.buf) {
            return Err(self.bad(record(), format!("protobuf encoding failed: {e}")));
        }
        self.emit(NARRATION_LOG, ns)?;
        self.counts.utterances += 1;
        Ok(())
    }

    /// Writes one ground-truth span on `/ground_truth/primitives`, at its start.
    pub fn write_span(&mut self, s: &PrimitiveSpan) -> Result<(), WriteError> {
        let n = self.counts.spans;
        let record = move || format!("span {n} ({})", s.call);
        let ns = seconds_to_nanos(s.start).map_err(|e| self.bad(record(), format!("start: {e}")))?;
        if let Err(p) = encode_span(&mut self.buf, s, ns) {
            return Err(self.bad(record(), p));
        }
        self.emit(GROUND_TRUTH, ns)?;
        self.counts.spans += 1;
        Ok(())
    }

    /// Writes one feature snapshot on `/snapshots`, at its time.
    pub fn write_snapshot(&mut self, s: &FeatureSnapshot) -> Result<(), WriteError> {
        let n = self.counts.snapshots;
        let record = move || format!("snapshot {n} (demo {}, {:?})", s.demo, s.phase);
        let ns = seconds_to_nanos(s.time).map_err(|e| self.bad(record(), e))?;
        if let Err(p) = encode_snapshot(&mut self.buf, s, ns) {
            return Err(self.bad(record(), p));
        }
        self.emit(SNAPSHOTS, ns)?;
        self.counts.snapshots += 1;
        Ok(())
    }

    /// Writes one joint-state sample on `/youbot/joint_states`, at its time.
    pub fn write_joint_state(&mut self, j: &JointStateSample) -> Result<(), WriteError> {
        let n = self.counts.joint_states;
        let record = move || format!("joint state {n} (t = {} s)", j.time);
        let ns = seconds_to_nanos(j.time).map_err(|e| self.bad(record(), e))?;
        if let Err(p) = encode_joint_state(&mut self.buf, j, ns) {
            return Err(self.bad(record(), p));
        }
        self.emit(JOINT_STATES, ns)?;
        self.counts.joint_states += 1;
        Ok(())
    }

    /// Closes the current chunk and hands it to the OS now (e.g. after each primitive).
    pub fn flush_chunk(&mut self) -> Result<(), WriteError> {
        self.w.flush().map_err(|e| self.err(e.into()))?;
        self.chunk_bytes = 0;
        Ok(())
    }

    /// Adds a JSON channel outside the layout (the episode topics of `episode.rs`); returns its id.
    pub(crate) fn add_json_channel(&mut self, topic: &str, schema_name: &str, schema: &str) -> Result<u16, WriteError> {
        let id = self.w.add_schema(schema_name, layout::SCHEMA_ENCODING_JSONSCHEMA, schema.as_bytes()).map_err(|e| self.err(e.into()))?;
        self.w.add_channel(id, topic, layout::MESSAGE_ENCODING_JSON, &BTreeMap::new()).map_err(|e| self.err(e.into()))
    }

    /// Writes `data` on a channel from [`DemoWriter::add_json_channel`], counted towards the
    /// chunk size like every other message.
    pub(crate) fn write_extra(&mut self, channel_id: u16, sequence: u32, log_time: u64, data: &[u8]) -> Result<(), WriteError> {
        let header = MessageHeader { channel_id, sequence, log_time, publish_time: log_time };
        self.w.write_to_known_channel(&header, data).map_err(|e| self.err(e.into()))?;
        self.bounds = Some(match self.bounds {
            None => (log_time, log_time),
            Some((a, b)) => (a.min(log_time), b.max(log_time)),
        });
        self.chunk_bytes += MESSAGE_RECORD_OVERHEAD + data.len() as u64;
        if self.chunk_bytes >= self.chunk_size {
            self.flush_chunk()?;
        }
        Ok(())
    }

    fn finish_as(mut self, status: RecordingStatus) -> Result<(WriteStats, W), WriteError> {
        if !self.scene_written {
            // No frame came: the scene goes at the earliest time of the recording.
            let t = self.bounds.map_or(0, |(a, _)| a);
            self.write_scene(t)?;
        }
        let metadata = recording_metadata(&status, &self.counts);
        if let Err(e) = self.w.write_metadata(&Metadata { name: METADATA_RECORDING.to_string(), metadata }) {
            return Err(self.err(e.into()));
        }
        let summary = self.w.finish().map_err(|e| self.err(e.into()))?;
        let (label, counts, bounds) = (self.label, self.counts, self.bounds);
        let sink = self.w.into_inner();
        let (a, b) = bounds.unwrap_or((0, 0));
        let stats = WriteStats {
            path: label,
            bytes: 0,
            messages: summary.stats.map_or(0, |s| s.message_count),
            chunks: summary.chunk_indexes.len(),
            counts,
            start_time: nanos_to_seconds(a),
            end_time: nanos_to_seconds(b),
            status,
        };
        Ok((stats, sink))
    }
}

/// Writes a whole demonstration to `path`, all topics merged in time order.
pub fn write_demonstration(path: impl AsRef<Path>, demo: &Demonstration) -> Result<WriteStats, WriteError> {
    write_demonstration_with(path, demo, &WriteSettings::default())
}

/// [`write_demonstration`] with the given chunking and compression settings.
pub fn write_demonstration_with(path: impl AsRef<Path>, demo: &Demonstration, settings: &WriteSettings) -> Result<WriteStats, WriteError> {
    let mut w = DemoWriter::create_with(path, &DemoHeader::of(demo), settings)?;
    write_messages(&mut w, demo)?;
    w.finish()
}

/// Writes what there is of an interrupted demonstration (e.g. stopped by Ctrl-C), marked
/// partial with `reason` in the `slhap.recording` metadata.
pub fn write_partial_demonstration(path: impl AsRef<Path>, demo: &Demonstration, reason: &str) -> Result<WriteStats, WriteError> {
    let mut w = DemoWriter::create(path, &DemoHeader::of(demo))?;
    write_messages(&mut w, demo)?;
    w.finish_partial(reason)
}

/// Writes a whole demonstration to any `Write + Seek` destination (e.g. memory); the
/// statistics and the destination back. `label` names it in errors.
pub fn write_demonstration_to<W: Write + Seek>(sink: W, label: &Path, demo: &Demonstration) -> Result<(WriteStats, W), WriteError> {
    let mut w = DemoWriter::on(sink, label, &DemoHeader::of(demo), &WriteSettings::default())?;
    write_messages(&mut w, demo)?;
    w.finish_into()
}

/// Writes every message of `demo`, all topics merged in time order.
fn write_messages<W: Write + Seek>(w: &mut DemoWriter<W>, demo: &Demonstration) -> Result<(), WriteError> {
    // A merge of the five time-ordered lists: each list keeps its own order even if it is
    // not sorted, and ties go to the list named first.
    let lens = [demo.frames.len(), demo.narration.len(), demo.ground_truth.len(), demo.joint_states.len(), demo.snapshots.len()];
    let mut next = [0usize; 5];
    let time_of = |list: usize, i: usize| -> f64 {
        match list {
            0 => demo.frames[i].time,
            1 => demo.narration[i].onset,
            2 => demo.ground_truth[i].start,
            3 => demo.joint_states[i].time,
            _ => demo.snapshots[i].time,
        }
    };
    loop {
        let mut best: Option<(u64, usize)> = None;
        for list in 0..5 {
            if next[list] < lens[list] {
                // A bad time sorts first, so the writer reports it with its record name.
                let t = seconds_to_nanos(time_of(list, next[list])).unwrap_or(0);
                if best.is_none_or(|(bt, _)| t < bt) {
                    best = Some((t, list));
                }
            }
        }
        let Some((_, list)) = best else { break };
        let i = next[list];
        next[list] += 1;
        match list {
            0 => w.write_frame(&demo.frames[i])?,
            1 => w.write_utterance(&demo.narration[i])?,
            2 => w.write_span(&demo.ground_truth[i])?,
            3 => w.write_joint_state(&demo.joint_states[i])?,
            _ => w.write_snapshot(&demo.snapshots[i])?,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topic_positions_match_the_layout() {
        let at = |i: usize| TOPICS[i].topic;
        assert_eq!(
            [at(TF), at(SCENE), at(NARRATION), at(NARRATION_LOG), at(GROUND_TRUTH), at(JOINT_STATES), at(SNAPSHOTS)],
            [
                layout::TOPIC_TF,
                layout::TOPIC_SCENE,
                layout::TOPIC_NARRATION,
                layout::TOPIC_NARRATION_LOG,
                layout::TOPIC_GROUND_TRUTH,
                layout::TOPIC_JOINT_STATES,
                layout::TOPIC_SNAPSHOTS
            ]
        );
    }

    #[test]
    fn temporary_names_sit_next_to_the_target() {
        assert_eq!(temporary_path(Path::new("/a/b/demo.mcap")), Some(PathBuf::from("/a/b/demo.mcap.part")));
        assert_eq!(temporary_path(Path::new("/")), None);
    }
}
