//! Recovery of truncated or unfinished files. mcap's sans-io linear reader is fed the
//! bytes and yields whole records only (chunks included, undecoded), so a record cut by
//! the end of the file is never half-used. Every complete chunk that decodes and passes
//! its CRC gives all its messages; the report says what was lost after the last complete
//! record and which parts of the file (data end, summary, footer, end magic) are missing.

use crate::layout::METADATA_DEMONSTRATION;
use crate::meta::RecordingStatus;
use crate::read::{Assembler, ReadError, ReadErrorKind, Recording, check_channels, check_counts, parse_metadata};
use mcap::read::ChannelAccumulator;
use mcap::records::{Metadata, Record, op};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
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
    /// Why (bad CRC, bad compression, unknown channel, ...).
    pub problem: String,
}

/// What recovery found and what was lost.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecoveryReport {
    /// Size of the input (bytes).
    pub file_len: u64,
    /// Offset just past the last complete record: everything before it was read.
    pub recovered_len: u64,
    /// Bytes after the last complete record (a cut record, or a broken tail).
    pub lost_bytes: u64,
    /// Chunks whose messages were recovered.
    pub complete_chunks: usize,
    /// Messages recovered.
    pub recovered_messages: usize,
    /// Complete chunks whose contents could not be used (their messages are lost).
    pub bad_chunks: Vec<BadChunk>,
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
    /// The reader's error that ended the scan (`None` when the file is whole).
    pub stopped_by: Option<String>,
}

impl RecoveryReport {
    /// Whether the whole file was read and nothing was lost.
    pub fn is_whole(&self) -> bool {
        self.end_magic && self.lost_bytes == 0 && self.bad_chunks.is_empty()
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
    let u64_at = |at: usize| rest.get(at..at + 8).map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])));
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

/// Recovers what bytes in memory hold; `label` names them. Never panics on any input.
pub fn recover_bytes(label: &str, bytes: &[u8]) -> RecoveredFile {
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            // Whole chunk records only: a chunk cut by the end is not read into.
            .with_emit_chunks(true)
            // No record can be longer than the file; a corrupt length fails at once.
            .with_record_length_limit(bytes.len()),
    );
    let mut acc: ChannelAccumulator<'static> = ChannelAccumulator::default();
    let mut channel_ids = BTreeSet::new();
    let mut rest = bytes;
    // Offset just past the last complete record (or the opening magic, which the reader
    // checks before it yields any record).
    let mut offset: u64 = if bytes.starts_with(MAGIC) { MAGIC.len() as u64 } else { 0 };
    let mut report = RecoveryReport {
        file_len: bytes.len() as u64,
        recovered_len: 0,
        lost_bytes: 0,
        complete_chunks: 0,
        recovered_messages: 0,
        bad_chunks: Vec::new(),
        cut_chunk: None,
        cut_record_opcode: None,
        data_end: false,
        summary: false,
        footer: false,
        end_magic: false,
        stopped_by: None,
    };
    let mut messages = Vec::new();
    let mut metadata = Vec::new();
    let mut attachments = Vec::new();
    loop {
        let Some(event) = reader.next_event() else {
            // The reader ends only after the closing magic.
            report.end_magic = true;
            offset += MAGIC.len() as u64;
            break;
        };
        match event {
            Err(e) => {
                report.stopped_by = Some(e.to_string());
                break;
            }
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            Ok(LinearReadEvent::Record { opcode, data }) => {
                let record_offset = offset;
                offset += RECORD_PREFIX + data.len() as u64;
                match opcode {
                    op::CHUNK => match decode_chunk(data, &mut acc, &mut channel_ids) {
                        Ok(mut m) => {
                            report.complete_chunks += 1;
                            messages.append(&mut m);
                        }
                        Err(e) => report.bad_chunks.push(BadChunk { offset: record_offset, problem: e.to_string() }),
                    },
                    op::DATA_END => report.data_end = true,
                    op::FOOTER => report.footer = true,
                    op::CHUNK_INDEX | op::ATTACHMENT_INDEX | op::METADATA_INDEX | op::STATISTICS | op::SUMMARY_OFFSET => {
                        report.summary = true
                    }
                    _ => {
                        // Schemas and channels repeat in the summary; definitions outside
                        // chunks are kept, and conflicting ones are ignored (the first wins).
                        match crate::bounds::parse_record(opcode, data) {
                            Ok(Record::Schema { header, data }) if !report.data_end => {
                                let _ = acc.add_schema_from_slice(header, &data);
                            }
                            Ok(Record::Channel(c)) if !report.data_end => {
                                let id = c.id;
                                if acc.add_channel(c).is_ok() {
                                    channel_ids.insert(id);
                                }
                            }
                            Ok(Record::Schema { .. } | Record::Channel(_)) => report.summary = true,
                            Ok(Record::Message { header, data }) => {
                                // A message whose channel is unknown is dropped.
                                if let Ok(m) = crate::chunk::linked(&acc, header, data) {
                                    messages.push(m);
                                }
                            }
                            Ok(Record::Metadata(m)) => metadata.push(m),
                            Ok(Record::Attachment { header, data, .. }) => attachments.push(RecoveredAttachment {
                                name: header.name,
                                media_type: header.media_type,
                                data: data.into_owned(),
                            }),
                            Ok(_) => {}
                            Err(e) => {
                                report.stopped_by = Some(format!("record at offset {record_offset}: {e}"));
                                break;
                            }
                        }
                    }
                }
            }
        }
    }
    report.recovered_len = offset;
    report.lost_bytes = report.file_len - offset.min(report.file_len);
    // A cut record: the bytes after the last complete one (offset 0: the magic is cut or bad).
    if report.lost_bytes > 0 && offset > 0 {
        let tail = &bytes[offset as usize..];
        report.cut_record_opcode = tail.first().copied();
        if tail[0] == op::CHUNK {
            report.cut_chunk = Some(cut_chunk(offset, tail));
        }
    }
    report.recovered_messages = messages.len();
    // Every channel defined, with or without messages (the layout checks for every topic).
    let channels: Vec<Arc<Channel<'static>>> = channel_ids.iter().filter_map(|&id| acc.get(id)).collect();
    RecoveredFile { label: label.to_string(), report, channels, messages, metadata, attachments }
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
