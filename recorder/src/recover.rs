//! Recovery of truncated, unfinished or damaged files. The records are walked one by one,
//! each taken only whole (a record cut by the end of the file is never half-used). A chunk
//! that does not decode or fails its CRC is skipped and reported with its bytes and log
//! times; a region where no record can be read (zeroed, overwritten) is skipped up to the
//! next record that reads whole (a chunk only if its CRC holds), so the intact chunks
//! after a damaged one are recovered too. The report says exactly which bytes were lost,
//! and which parts of the file (data end, summary, footer, end magic) are missing.

use crate::layout::METADATA_DEMONSTRATION;
use crate::meta::RecordingStatus;
use crate::read::{Assembler, ReadError, ReadErrorKind, Recording, check_channels, check_counts, parse_metadata};
use mcap::read::ChannelAccumulator;
use mcap::records::{Metadata, Record, op};
use mcap::{Channel, MAGIC, McapError, Message};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Arc;

/// Opcode and length prefix of every MCAP record.
const RECORD_PREFIX: u64 = crate::chunk::RECORD_PREFIX as u64;

/// The chunk that the end of the file cut, as far as its header could be read.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CutChunk {
    /// Offset of the chunk record in the file.
    pub offset: u64,
    /// Length the record declares (prefix included), if its prefix survived.
    pub declared_len: Option<u64>,
    /// Bytes of it that are in the file.
    pub available: u64,
    /// Log times (ns) of its first and last message, if its header survived.
    pub log_times: Option<(u64, u64)>,
}

/// A complete chunk record whose contents could not be used.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BadChunk {
    /// Offset of the chunk record in the file.
    pub offset: u64,
    /// Its length, prefix included: these bytes are lost.
    pub len: u64,
    /// Log times (ns) of its first and last message, as its header declares them.
    pub log_times: (u64, u64),
    /// Why (bad CRC, bad compression, unknown channel, ...).
    pub problem: String,
}

/// A region of the file where no record could be read, skipped up to the next record that
/// reads whole.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SkippedRegion {
    /// Offset of its first byte.
    pub offset: u64,
    /// Its length: these bytes are lost.
    pub len: u64,
    /// Why the record at its start could not be read.
    pub problem: String,
}

/// What recovery found and what was lost.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecoveryReport {
    /// Size of the input (bytes).
    pub file_len: u64,
    /// Offset just past the last complete record.
    pub recovered_len: u64,
    /// Bytes not recovered: bad chunks, skipped regions and the tail after the last
    /// complete record (a cut record, or a broken tail).
    pub lost_bytes: u64,
    /// Bytes after the last complete record.
    pub tail_bytes: u64,
    /// Chunks whose messages were recovered.
    pub complete_chunks: usize,
    /// Messages recovered.
    pub recovered_messages: usize,
    /// Complete chunks whose contents could not be used (their messages are lost).
    pub bad_chunks: Vec<BadChunk>,
    /// Regions skipped because no record could be read there.
    pub skipped: Vec<SkippedRegion>,
    /// The chunk cut by the end of the input, if the lost bytes begin with one.
    pub cut_chunk: Option<CutChunk>,
    /// Opcode of the record cut by the end of the input, if any bytes of one remain.
    pub cut_record_opcode: Option<u8>,
    /// Whether the data-end record was read.
    pub data_end: bool,
    /// Whether any summary-section record was read.
    pub summary: bool,
    /// Whether the footer was read.
    pub footer: bool,
    /// Whether the closing magic was read: the file is whole.
    pub end_magic: bool,
    /// Why the walk did not reach the closing magic (`None` when it did).
    pub stopped_by: Option<String>,
}

impl RecoveryReport {
    /// Whether the whole file was read and nothing was lost.
    pub fn is_whole(&self) -> bool {
        self.end_magic && self.lost_bytes == 0 && self.bad_chunks.is_empty() && self.skipped.is_empty()
    }

    /// One line on what was lost: bytes, bad chunks with their log times, skipped regions.
    pub fn loss(&self) -> String {
        let mut parts = vec![format!("{} of {} bytes lost", self.lost_bytes, self.file_len)];
        for c in &self.bad_chunks {
            parts.push(format!(
                "chunk at offset {} ({} bytes, log times {:.3}..{:.3} s) unusable: {}",
                c.offset,
                c.len,
                c.log_times.0 as f64 * 1e-9,
                c.log_times.1 as f64 * 1e-9,
                c.problem
            ));
        }
        for r in &self.skipped {
            parts.push(format!("{} bytes skipped at offset {}: {}", r.len, r.offset, r.problem));
        }
        if self.tail_bytes > 0 {
            parts.push(format!("{} bytes after the last complete record at offset {}", self.tail_bytes, self.recovered_len));
        }
        parts.join("; ")
    }
}

/// An attachment found by recovery.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecoveredAttachment {
    /// Its name.
    pub name: String,
    /// Its media type.
    pub media_type: String,
    /// Its bytes.
    pub data: Vec<u8>,
}

/// Everything recovered from a file, in file order, plus the report.
#[derive(Debug, Clone)]
pub struct RecoveredFile {
    /// The file (or a label for bytes in memory).
    pub label: String,
    /// What was found and lost.
    pub report: RecoveryReport,
    /// Channels seen, by id.
    pub channels: Vec<Arc<Channel<'static>>>,
    /// Messages of complete chunks (and any outside chunks), in file order.
    pub messages: Vec<Message<'static>>,
    /// Metadata records.
    pub metadata: Vec<Metadata>,
    /// Attachments.
    pub attachments: Vec<RecoveredAttachment>,
}

/// Recovers what a file holds, however it was cut. Fails only if the file cannot be read.
pub fn recover_file(path: impl AsRef<Path>) -> Result<RecoveredFile, ReadError> {
    let path = path.as_ref();
    let label = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ReadError { file: label.clone(), kind: e.into() })?;
    Ok(recover_bytes(&label, &bytes))
}

/// Scans a cut chunk's surviving bytes for its declared length and log times.
fn cut_chunk(offset: u64, rest: &[u8]) -> CutChunk {
    let u64_at = |at: usize| crate::bounds::length(rest, at, 8);
    let declared_len = u64_at(1).map(|len| len.saturating_add(RECORD_PREFIX));
    let log_times = u64_at(9).zip(u64_at(17));
    CutChunk { offset, declared_len, available: rest.len() as u64, log_times }
}

/// Decodes one complete chunk record: all its messages, or an error and none of them.
/// Schema and channel definitions read before a failure are kept (a definition is only
/// used by messages of a chunk that decodes whole). `channel_ids` collects channel ids.
fn decode_chunk(
    body: &[u8],
    acc: &mut ChannelAccumulator<'static>,
    channel_ids: &mut BTreeSet<u16>,
) -> Result<Vec<Message<'static>>, McapError> {
    let mut messages = Vec::new();
    for record in crate::chunk::chunk_records(body)? {
        match record {
            Record::Schema { header, data } => acc.add_schema_from_slice(header, &data)?,
            Record::Channel(c) => {
                let id = c.id;
                acc.add_channel(c)?;
                channel_ids.insert(id);
            }
            Record::Message { header, data } => messages.push(crate::chunk::linked(acc, header, data)?),
            _ => {}
        }
    }
    Ok(messages)
}

/// Whether a record of `opcode` reads whole from `body`: the test for where a damaged region
/// ends. A chunk must decode and pass its CRC; other records must parse within their length.
fn reads_whole(opcode: u8, body: &[u8]) -> bool {
    match opcode {
        op::CHUNK => crate::chunk::chunk_records(body).is_ok(),
        op::HEADER..=op::DATA_END => crate::bounds::parse_record(opcode, body).is_ok(),
        _ => false,
    }
}

/// The first offset after `from` where a record reads whole, if any.
fn next_whole_record(bytes: &[u8], from: usize) -> Option<usize> {
    (from..bytes.len()).find(|&at| crate::chunk::record_at(bytes, at).is_some_and(|(opcode, body, _)| reads_whole(opcode, body)))
}

/// What the walk collects.
#[derive(Default)]
struct Found {
    acc: ChannelAccumulator<'static>,
    channel_ids: BTreeSet<u16>,
    messages: Vec<Message<'static>>,
    metadata: Vec<Metadata>,
    attachments: Vec<RecoveredAttachment>,
}

/// What became of one whole record.
enum Outcome {
    /// Used (or rightly ignored).
    Used,
    /// A chunk that does not decode: skipped whole.
    BadChunk(String),
    /// Not a record at all: the walk resynchronises.
    Malformed(String),
}

/// Uses one whole record.
fn use_record(opcode: u8, body: &[u8], report: &mut RecoveryReport, found: &mut Found) -> Outcome {
    match opcode {
        op::CHUNK => match decode_chunk(body, &mut found.acc, &mut found.channel_ids) {
            Ok(mut m) => {
                report.complete_chunks += 1;
                found.messages.append(&mut m);
                Outcome::Used
            }
            Err(e) => Outcome::BadChunk(e.to_string()),
        },
        // Reserved opcode: what zeroed bytes read as.
        0x00 => Outcome::Malformed("opcode 0x00 is reserved; expected a record".into()),
        // Private records (>= 0x80) are skipped, as the specification says; other unknown
        // opcodes are not written by any MCAP version.
        o if o > op::DATA_END && o < 0x80 => Outcome::Malformed(format!("unknown opcode 0x{o:02x}")),
        o if o >= 0x80 => Outcome::Used,
        _ => match crate::bounds::parse_record(opcode, body) {
            Err(e) => Outcome::Malformed(e.to_string()),
            Ok(record) => {
                match record {
                    Record::DataEnd(_) => report.data_end = true,
                    Record::Footer(_) => report.footer = true,
                    Record::ChunkIndex(_)
                    | Record::AttachmentIndex(_)
                    | Record::MetadataIndex(_)
                    | Record::Statistics(_)
                    | Record::SummaryOffset(_) => report.summary = true,
                    // Schemas and channels repeat in the summary; definitions outside chunks
                    // are kept, and conflicting ones are ignored (the first wins).
                    Record::Schema { header, data } if !report.data_end => {
                        let _ = found.acc.add_schema_from_slice(header, &data);
                    }
                    Record::Channel(c) if !report.data_end => {
                        let id = c.id;
                        if found.acc.add_channel(c).is_ok() {
                            found.channel_ids.insert(id);
                        }
                    }
                    Record::Schema { .. } | Record::Channel(_) => report.summary = true,
                    // A message whose channel is unknown is dropped.
                    Record::Message { header, data } => {
                        if let Ok(m) = crate::chunk::linked(&found.acc, header, data) {
                            found.messages.push(m);
                        }
                    }
                    Record::Metadata(m) => found.metadata.push(m),
                    Record::Attachment { header, data, .. } => found.attachments.push(RecoveredAttachment {
                        name: header.name,
                        media_type: header.media_type,
                        data: data.into_owned(),
                    }),
                    _ => {}
                }
                Outcome::Used
            }
        },
    }
}

/// The log times a chunk's header declares (its first two fields).
fn chunk_log_times(body: &[u8]) -> (u64, u64) {
    let u64_at = |at: usize| crate::bounds::length(body, at, 8).unwrap_or(0);
    (u64_at(0), u64_at(8))
}

/// Recovers what bytes in memory hold; `label` names them. Never panics on any input.
pub fn recover_bytes(label: &str, bytes: &[u8]) -> RecoveredFile {
    let mut report = RecoveryReport {
        file_len: bytes.len() as u64,
        recovered_len: 0,
        lost_bytes: 0,
        tail_bytes: 0,
        complete_chunks: 0,
        recovered_messages: 0,
        bad_chunks: Vec::new(),
        skipped: Vec::new(),
        cut_chunk: None,
        cut_record_opcode: None,
        data_end: false,
        summary: false,
        footer: false,
        end_magic: false,
        stopped_by: None,
    };
    let mut found = Found::default();
    // Offset just past the last complete record (or the opening magic).
    let mut at = 0usize;
    if bytes.starts_with(MAGIC) {
        at = MAGIC.len();
        report.recovered_len = at as u64;
    } else {
        report.stopped_by = Some(McapError::BadMagic.to_string());
    }
    while report.stopped_by.is_none() {
        if report.footer && bytes[at..] == *MAGIC {
            report.end_magic = true;
            at = bytes.len();
            report.recovered_len = at as u64;
            break;
        }
        if at == bytes.len() {
            report.stopped_by = Some(McapError::UnexpectedEof.to_string());
            break;
        }
        let problem = match crate::chunk::record_at(bytes, at) {
            Some((opcode, body, end)) => match use_record(opcode, body, &mut report, &mut found) {
                Outcome::Used => {
                    at = end;
                    report.recovered_len = at as u64;
                    continue;
                }
                Outcome::BadChunk(problem) => {
                    let len = (end - at) as u64;
                    report.bad_chunks.push(BadChunk { offset: at as u64, len, log_times: chunk_log_times(body), problem });
                    report.lost_bytes += len;
                    at = end;
                    report.recovered_len = at as u64;
                    continue;
                }
                Outcome::Malformed(problem) => problem,
            },
            None => "record longer than the bytes left".to_string(),
        };
        match next_whole_record(bytes, at + 1) {
            Some(next) => {
                report.skipped.push(SkippedRegion { offset: at as u64, len: (next - at) as u64, problem });
                report.lost_bytes += (next - at) as u64;
                at = next;
            }
            // Nothing reads whole after it: a cut or broken tail.
            None => report.stopped_by = Some(format!("record at offset {at}: {problem}")),
        }
    }
    report.tail_bytes = report.file_len - report.recovered_len;
    report.lost_bytes += report.tail_bytes;
    // A cut record: the bytes after the last complete one (offset 0: the magic is cut or bad).
    if report.tail_bytes > 0 && report.recovered_len > 0 {
        let tail = &bytes[report.recovered_len as usize..];
        report.cut_record_opcode = tail.first().copied();
        if tail[0] == op::CHUNK {
            report.cut_chunk = Some(cut_chunk(report.recovered_len, tail));
        }
    }
    report.recovered_messages = found.messages.len();
    // Every channel defined, with or without messages (the layout checks for every topic).
    let channels: Vec<Arc<Channel<'static>>> = found.channel_ids.iter().filter_map(|&id| found.acc.get(id)).collect();
    RecoveredFile {
        label: label.to_string(),
        report,
        channels,
        messages: found.messages,
        metadata: found.metadata,
        attachments: found.attachments,
    }
}

impl RecoveredFile {
    /// Rebuilds the recording from what was recovered: the layout is checked on the
    /// channels found, and a cut file reads as [`RecordingStatus::Unfinished`].
    pub fn to_recording(&self) -> Result<Recording, ReadError> {
        self.assemble().map_err(|kind| ReadError { file: self.label.clone(), kind })
    }

    fn assemble(&self) -> Result<Recording, ReadErrorKind> {
        if !self.metadata.iter().any(|m| m.name == METADATA_DEMONSTRATION) {
            return Err(ReadErrorKind::NoDemoMetadata);
        }
        check_channels(self.channels.iter().map(|c| c.as_ref()))?;
        let (record, recording) = parse_metadata(self.metadata.iter().map(|m| (m.name.as_str(), &m.metadata)))?;
        let mut asm = Assembler::new(record);
        for m in &self.messages {
            asm.add(&m.channel.topic, m.log_time, &m.data)?;
        }
        let counts = asm.counts();
        let status = match recording {
            // The recording record comes after every message: if it survived, so did they.
            Some((status, recorded)) if self.report.bad_chunks.is_empty() => {
                check_counts(&recorded, &counts, None)?;
                status
            }
            _ => RecordingStatus::Unfinished,
        };
        let demonstration = asm.finish(|name| self.attachments.iter().find(|a| a.name == name).map(|a| a.data.as_slice()), false)?;
        Ok(Recording { demonstration, status, counts })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn garbage_and_empty_inputs_are_reported_not_panicked_on() {
        for input in [&b""[..], b"\x89MCA", b"not an mcap file at all", MAGIC] {
            let r = recover_bytes("x", input);
            assert_eq!(r.report.recovered_messages, 0);
            assert!(!r.report.end_magic);
            assert!(r.report.stopped_by.is_some(), "{input:?}");
            assert_eq!(r.report.recovered_len + r.report.lost_bytes, input.len() as u64);
        }
        // A bogus record length after a valid magic.
        let mut bogus = MAGIC.to_vec();
        bogus.extend_from_slice(&[op::CHUNK, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f, 1, 2, 3]);
        let r = recover_bytes("x", &bogus);
        assert_eq!(r.report.recovered_len, 8);
        assert_eq!(r.report.cut_record_opcode, Some(op::CHUNK));
        assert_eq!(r.report.cut_chunk.as_ref().and_then(|c| c.declared_len), Some(0x7fff_ffff_ffff_ffff + 9));
    }
}
