//! A record's declared field lengths checked against its body before mcap parses it.
//!
//! mcap parses records with binrw, which reserves a string's, map's or byte array's
//! declared length before reading it: a flipped length byte in a 30-byte attachment asked
//! for 2 GB (an abort). The field layouts below are those of the MCAP specification
//! (<https://mcap.dev/spec>); mcap has no bounded parser, so this is written here.

use mcap::McapError;
use mcap::records::op;

/// One field of a record body.
#[derive(Clone, Copy)]
enum Field {
    /// Fixed-size integer of this many bytes.
    Int(usize),
    /// `uint32` length, then that many bytes (a string or byte array).
    Bytes32,
    /// `uint64` length, then that many bytes (a chunk's records, an attachment's data).
    Bytes64,
    /// `uint32` byte length, then string-to-string entries.
    StringMap,
    /// `uint32` byte length, then entries of this fixed size (a map of integers, an array
    /// of tuples).
    Fixed(usize),
    /// The rest of the body (a message's data).
    Rest,
}

use Field::{Bytes32, Bytes64, Fixed, Int, Rest, StringMap};

/// The fields of records of `opcode`, or `None` for an opcode this reader does not parse
/// (the specification says to skip unknown records).
fn layout(opcode: u8) -> Option<&'static [Field]> {
    Some(match opcode {
        op::HEADER => &[Bytes32, Bytes32],
        op::FOOTER => &[Int(8), Int(8), Int(4)],
        op::SCHEMA => &[Int(2), Bytes32, Bytes32, Bytes32],
        op::CHANNEL => &[Int(2), Int(2), Bytes32, Bytes32, StringMap],
        op::MESSAGE => &[Int(2), Int(4), Int(8), Int(8), Rest],
        op::CHUNK => &[Int(8), Int(8), Int(8), Int(4), Bytes32, Bytes64],
        op::MESSAGE_INDEX => &[Int(2), Fixed(16)],
        op::CHUNK_INDEX => &[Int(8), Int(8), Int(8), Int(8), Fixed(10), Int(8), Bytes32, Int(8), Int(8)],
        op::ATTACHMENT => &[Int(8), Int(8), Bytes32, Bytes32, Bytes64, Int(4)],
        op::ATTACHMENT_INDEX => &[Int(8), Int(8), Int(8), Int(8), Int(8), Bytes32, Bytes32],
        op::STATISTICS => &[Int(8), Int(2), Int(4), Int(4), Int(4), Int(4), Int(8), Int(8), Fixed(10)],
        op::METADATA => &[Bytes32, StringMap],
        op::METADATA_INDEX => &[Int(8), Int(8), Bytes32],
        op::SUMMARY_OFFSET => &[Int(1), Int(8), Int(8)],
        op::DATA_END => &[Int(4)],
        _ => return None,
    })
}

/// A little-endian unsigned number of `n` (at most 8) bytes at `at`, if the body has them.
pub(crate) fn length(body: &[u8], at: usize, n: usize) -> Option<u64> {
    let bytes = body.get(at..at.checked_add(n)?)?;
    let mut le = [0u8; 8];
    le[..n].copy_from_slice(bytes);
    Some(u64::from_le_bytes(le))
}

/// The end of a `uint32`- or `uint64`-prefixed span at `at`, if it fits in the body.
fn span(body: &[u8], at: usize, prefix: usize) -> Option<usize> {
    let len = length(body, at, prefix)?;
    let end = (at + prefix).checked_add(usize::try_from(len).ok()?)?;
    (end <= body.len()).then_some(end)
}

/// Whether a string map's entries (each a `uint32`-prefixed key and value) exactly fill
/// `body[start..end]`.
fn string_map_fits(body: &[u8], start: usize, end: usize) -> bool {
    let entries = &body[..end];
    let mut at = start;
    while at < end {
        for _ in 0..2 {
            match span(entries, at, 4) {
                Some(next) => at = next,
                None => return false,
            }
        }
    }
    true
}

/// Checks that every length `body` declares for a record of `opcode` fits inside it; the
/// error names the record and the field.
pub(crate) fn check(opcode: u8, body: &[u8]) -> Result<(), McapError> {
    let Some(fields) = layout(opcode) else { return Ok(()) };
    let mut at = 0usize;
    for field in fields {
        // The error gives the length the field declares (or the record's, for a record
        // too short for the field itself).
        let declared = |prefix: usize| length(body, at, prefix).unwrap_or(body.len() as u64);
        let too_short = || match *field {
            Bytes64 => McapError::RecordTooLarge { opcode, len: declared(8) },
            Int(_) | Rest => McapError::RecordTooLarge { opcode, len: body.len() as u64 },
            _ => McapError::RecordTooLarge { opcode, len: declared(4) },
        };
        let next = match *field {
            Int(n) => at.checked_add(n).filter(|&e| e <= body.len()),
            Bytes32 => span(body, at, 4),
            Bytes64 => span(body, at, 8),
            StringMap => span(body, at, 4).filter(|&end| string_map_fits(body, at + 4, end)),
            Fixed(size) => span(body, at, 4).filter(|&end| (end - at - 4).is_multiple_of(size)),
            Rest => Some(body.len()),
        };
        at = next.ok_or_else(too_short)?;
    }
    Ok(())
}

/// Parses a record of `opcode` after [`check`]: no declared length can exceed the body.
pub(crate) fn parse_record(opcode: u8, body: &[u8]) -> Result<mcap::records::Record<'_>, McapError> {
    check(opcode, body)?;
    mcap::parse_record(opcode, body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_length_past_the_body_is_refused_before_parsing() {
        // An attachment whose name claims 2 GB in a 40-byte record.
        let mut body = vec![0u8; 16];
        body.extend_from_slice(&0x7a29_1a25u32.to_le_bytes());
        body.extend_from_slice(&[0u8; 20]);
        let e = parse_record(op::ATTACHMENT, &body).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("opcode 09") && e.contains("2049514021"), "{e}");
    }

    #[test]
    fn a_well_formed_metadata_record_passes() {
        let mut body = Vec::new();
        let put = |b: &mut Vec<u8>, s: &str| {
            b.extend_from_slice(&(s.len() as u32).to_le_bytes());
            b.extend_from_slice(s.as_bytes());
        };
        put(&mut body, "demo");
        let mut map = Vec::new();
        put(&mut map, "k");
        put(&mut map, "v");
        body.extend_from_slice(&(map.len() as u32).to_le_bytes());
        body.extend_from_slice(&map);
        assert!(check(op::METADATA, &body).is_ok());
        // One byte short in the map's last value.
        body.pop();
        assert!(check(op::METADATA, &body).is_err());
    }
}
