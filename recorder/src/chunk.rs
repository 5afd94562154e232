//! Reading a file's messages with every size bounded by the bytes at hand: the file's records
//! taken whole (no record longer than the file), each chunk decompressed into at most its
//! declared size (itself capped) and its CRC checked before any of its records is used, and
//! each record inside a chunk no longer than what is left of it.
//!
//! Written by hand because mcap's streaming readers size their buffers from a record's
//! declared length before checking it: a flipped length byte asked for 6.7e18 bytes
//! (an abort) or overflowed the capacity (a panic) in the reader and in recovery.

use mcap::read::ChannelAccumulator;
use mcap::records::{ChunkHeader, Record, op};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::{McapError, Message};
use std::borrow::Cow;

/// The largest uncompressed chunk accepted (bytes): the writer makes 1 MiB chunks.
pub const MAX_CHUNK_UNCOMPRESSED: u64 = 256 * 1024 * 1024;

/// Opcode (1 byte) and length (8 bytes) in front of every record.
pub(crate) const RECORD_PREFIX: usize = 9;

/// The records of one chunk (`body`: the chunk record's body), decompressed within its
/// declared size and checked against its CRC.
pub(crate) fn chunk_records(body: &[u8]) -> Result<Vec<Record<'static>>, McapError> {
    let Record::Chunk { header, data } = crate::bounds::parse_record(op::CHUNK, body)? else {
        return Err(McapError::UnexpectedEoc);
    };
    let raw = decompress(&header, &data)?;
    if header.uncompressed_crc != 0 {
        let calculated = crc32fast::hash(&raw);
        if calculated != header.uncompressed_crc {
            return Err(McapError::BadChunkCrc { saved: header.uncompressed_crc, calculated });
        }
    }
    let mut records = Vec::new();
    let mut at = 0;
    while at < raw.len() {
        let Some((opcode, body, end)) = record_at(&raw, at) else {
            return Err(match crate::bounds::length(&raw, at + 1, 8) {
                Some(len) => McapError::RecordTooLarge { opcode: raw[at], len },
                None => McapError::UnexpectedEoc,
            });
        };
        records.push(crate::bounds::parse_record(opcode, body)?.into_owned());
        at = end;
    }
    Ok(records)
}

/// The whole record at `at` (opcode, body, offset past it); `None` if its prefix or body
/// runs past the end of `bytes`.
pub(crate) fn record_at(bytes: &[u8], at: usize) -> Option<(u8, &[u8], usize)> {
    let opcode = *bytes.get(at)?;
    let len = usize::try_from(crate::bounds::length(bytes, at + 1, 8)?).ok()?;
    let start = at + RECORD_PREFIX;
    let end = start.checked_add(len)?;
    Some((opcode, bytes.get(start..end)?, end))
}

/// A chunk's data uncompressed, at most `header.uncompressed_size` bytes.
fn decompress<'a>(header: &ChunkHeader, data: &'a [u8]) -> Result<Cow<'a, [u8]>, McapError> {
    if header.uncompressed_size > MAX_CHUNK_UNCOMPRESSED {
        return Err(McapError::ChunkTooLarge(header.uncompressed_size));
    }
    let size = header.uncompressed_size as usize;
    let raw = match header.compression.as_str() {
        "" => Cow::Borrowed(data),
        // Bounded: zstd refuses to write past `size` bytes.
        "zstd" => Cow::Owned(zstd::bulk::decompress(data, size).map_err(|e| McapError::DecompressionError(e.to_string()))?),
        other => return Err(McapError::UnsupportedCompression(other.to_string())),
    };
    if raw.len() != size {
        return Err(McapError::BadChunkLength { header: header.uncompressed_size, available: raw.len() as u64 });
    }
    Ok(raw)
}

/// What a whole file holds, read in one pass in file order.
#[derive(Default)]
pub(crate) struct Scan {
    /// Every message, linked to its channel.
    pub messages: Vec<Message<'static>>,
    /// Every channel defined in the data section, by id.
    pub channels: Vec<std::sync::Arc<mcap::Channel<'static>>>,
    /// Metadata records.
    pub metadata: Vec<mcap::records::Metadata>,
    /// Attachments: name and bytes (their CRCs checked by mcap's parser).
    pub attachments: Vec<(String, Vec<u8>)>,
    /// Whether the footer points at a summary section.
    pub summary: bool,
}

/// Every record of a whole file in memory, in file order, each message linked to its
/// channel; the first malformed record, bad chunk, bad attachment CRC or cut end is an
/// error. No index or offset the file gives is followed: everything comes from one pass.
pub(crate) fn scan(bytes: &[u8]) -> Result<Scan, McapError> {
    let mut reader =
        LinearReader::new_with_options(LinearReaderOptions::default().with_emit_chunks(true).with_record_length_limit(bytes.len()));
    let mut acc: ChannelAccumulator<'static> = ChannelAccumulator::default();
    let mut ids = std::collections::BTreeSet::new();
    let mut out = Scan::default();
    let mut rest = bytes;
    let mut data_end = false;
    while let Some(event) = reader.next_event() {
        match event? {
            LinearReadEvent::ReadRequest(need) => {
                if rest.is_empty() {
                    return Err(McapError::UnexpectedEof);
                }
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            LinearReadEvent::Record { opcode, data } => {
                if opcode == op::DATA_END {
                    data_end = true;
                    continue;
                }
                let records =
                    if opcode == op::CHUNK { chunk_records(data)? } else { vec![crate::bounds::parse_record(opcode, data)?.into_owned()] };
                for record in records {
                    match record {
                        // Definitions repeat in the summary; those of the data section count.
                        Record::Schema { header, data } if !data_end => acc.add_schema_from_slice(header, &data)?,
                        Record::Channel(c) if !data_end => {
                            ids.insert(c.id);
                            acc.add_channel(c)?
                        }
                        Record::Message { header, data } => out.messages.push(linked(&acc, header, data)?),
                        Record::Metadata(m) => out.metadata.push(m),
                        // mcap's parser has checked the attachment's CRC.
                        Record::Attachment { header, data, .. } => out.attachments.push((header.name, data.into_owned())),
                        Record::Footer(f) => out.summary = f.summary_start != 0,
                        _ => {}
                    }
                }
            }
        }
    }
    out.channels = ids.iter().filter_map(|&id| acc.get(id)).collect();
    Ok(out)
}

/// A message record linked to its channel, which must have been defined before it.
pub(crate) fn linked(
    acc: &ChannelAccumulator<'static>,
    header: mcap::records::MessageHeader,
    data: Cow<'_, [u8]>,
) -> Result<Message<'static>, McapError> {
    let channel = acc.get(header.channel_id).ok_or(McapError::UnknownChannel(header.sequence, header.channel_id))?;
    Ok(Message {
        channel,
        sequence: header.sequence,
        log_time: header.log_time,
        publish_time: header.publish_time,
        data: Cow::Owned(data.into_owned()),
    })
}
