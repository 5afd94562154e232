//! A file cut at 50 seeded random offsets: recovery never panics and gives back every
//! message of every chunk that ends before the cut (checked against the full file's chunk
//! boundaries), and reports exactly the bytes after the last complete record.

mod common;

use mcap::{Message, Summary};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slhap_recorder::sample::sample_demonstration;
use slhap_recorder::{RecordingStatus, WriteSettings, recover_bytes, recover_file, write_demonstration_with};

/// What identifies a message: topic, sequence, log time and bytes.
fn key(m: &Message<'_>) -> (String, u32, u64, Vec<u8>) {
    (m.channel.topic.clone(), m.sequence, m.log_time, m.data.to_vec())
}

#[test]
fn a_file_cut_anywhere_gives_back_every_complete_chunk() {
    let dir = common::scratch_dir("truncation");
    let path = dir.join("t.mcap");
    let demo = sample_demonstration(21, 2000);
    write_demonstration_with(&path, &demo, &WriteSettings { chunk_size: 24 * 1024, ..WriteSettings::default() }).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.chunk_indexes.len() >= 10, "{} chunks", summary.chunk_indexes.len());
    // Each chunk's messages, straight from the full file through its index.
    let chunks: Vec<(u64, Vec<_>)> = summary
        .chunk_indexes
        .iter()
        .map(|c| (c.chunk_start_offset + c.chunk_length, summary.stream_chunk(&bytes, c).unwrap().map(|m| key(&m.unwrap())).collect()))
        .collect();
    let first_chunk_start = summary.chunk_indexes[0].chunk_start_offset;
    // The summary section starts right after the data-end record.
    let summary_start = mcap::read::footer(&bytes).unwrap().summary_start;
    let first_summary_record_len = u64::from_le_bytes(bytes[summary_start as usize + 1..summary_start as usize + 9].try_into().unwrap());
    let first_summary_record_end = summary_start + 9 + first_summary_record_len;

    // The whole file first: nothing lost.
    let whole = recover_bytes("whole", &bytes);
    assert!(whole.report.is_whole(), "{:?}", whole.report);
    assert_eq!(whole.report.complete_chunks, chunks.len());
    assert_eq!(whole.to_recording().unwrap().status, RecordingStatus::Complete);
    assert_eq!(whole.to_recording().unwrap().demonstration, demo);

    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut cuts: Vec<usize> = (0..46).map(|_| rng.random_range(0..bytes.len())).collect();
    // And the edges: inside the magic, just after it, inside the footer, one byte short.
    cuts.extend([3, 8, bytes.len() - 20, bytes.len() - 1]);
    let mut seen_cut_chunk = false;
    for cut in cuts {
        let file = &bytes[..cut];
        let r = recover_bytes("cut", file);
        let expected: Vec<_> = chunks.iter().filter(|(end, _)| *end as usize <= cut).flat_map(|(_, m)| m.clone()).collect();
        let got: Vec<_> = r.messages.iter().map(key).collect();
        assert_eq!(got.len(), expected.len(), "cut at {cut}: {:?}", r.report);
        assert!(got == expected, "cut at {cut}: other messages than the complete chunks' ones");
        let complete = chunks.iter().filter(|(end, _)| *end as usize <= cut).count();
        assert_eq!(r.report.complete_chunks, complete, "cut at {cut}");
        assert!(r.report.bad_chunks.is_empty());
        assert_eq!(r.report.file_len, cut as u64);
        assert_eq!(r.report.recovered_len + r.report.lost_bytes, cut as u64);
        assert!(!r.report.end_magic, "cut at {cut}");
        assert!(r.report.stopped_by.is_some());
        // Nothing after the last complete record is used, and no complete record is left.
        let last_chunk_end = chunks.iter().map(|(e, _)| *e).filter(|e| *e as usize <= cut).max().unwrap_or(0);
        assert!(r.report.recovered_len >= last_chunk_end && r.report.recovered_len <= cut as u64);
        if let Some(c) = &r.report.cut_chunk {
            seen_cut_chunk = true;
            assert_eq!(c.offset, r.report.recovered_len);
            assert_eq!(c.available, r.report.lost_bytes);
            let index = summary.chunk_indexes.iter().find(|i| i.chunk_start_offset == c.offset).unwrap();
            if let Some(len) = c.declared_len {
                assert_eq!(len, index.chunk_length);
            }
            if let Some((a, b)) = c.log_times {
                assert_eq!((a, b), (index.message_start_time, index.message_end_time));
            }
        }
        assert_eq!(r.report.summary, cut as u64 >= first_summary_record_end, "cut at {cut}");
        assert_eq!(r.report.data_end, cut as u64 >= summary_start, "cut at {cut}");
        // Metadata and attachments come before the first chunk: kept once it is reached;
        // slhap.recording comes after the last chunk.
        if cut as u64 >= first_chunk_start {
            assert_eq!(r.attachments.len(), 2);
            assert!(r.metadata.len() == 1 || (r.metadata.len() == 2 && complete == chunks.len()), "cut at {cut}");
            if r.report.data_end {
                assert_eq!(r.metadata.len(), 2);
            }
        }
        // Rebuilding the demonstration works once the first chunk (with the channels) is in.
        if complete > 0 {
            let rec = r.to_recording().unwrap();
            assert_eq!(rec.status, if r.metadata.len() == 2 { RecordingStatus::Complete } else { RecordingStatus::Unfinished });
            let n = rec.demonstration.frames.len();
            assert_eq!(rec.demonstration.frames, demo.frames[..n]);
            assert_eq!(rec.demonstration.meta, demo.meta);
        }
    }
    assert!(seen_cut_chunk, "some cut fell inside a chunk");
    // The same through a file on disk.
    let cut_path = dir.join("cut.mcap");
    std::fs::write(&cut_path, &bytes[..bytes.len() / 2]).unwrap();
    let r = recover_file(&cut_path).unwrap();
    assert!(r.report.complete_chunks > 0 && r.report.lost_bytes > 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sample demonstration of `frames` frames written in 24 KiB chunks to a scratch folder:
/// the folder, the file's bytes, its chunk indexes and each chunk's message count.
fn chunked_file(name: &str, seed: u64, frames: usize) -> (std::path::PathBuf, Vec<u8>, Vec<mcap::records::ChunkIndex>, Vec<usize>) {
    let dir = common::scratch_dir(name);
    let path = dir.join(format!("{name}.mcap"));
    let settings = WriteSettings { chunk_size: 24 * 1024, ..WriteSettings::default() };
    write_demonstration_with(&path, &sample_demonstration(seed, frames), &settings).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = Summary::read(&bytes).unwrap().unwrap();
    let per_chunk = summary.chunk_indexes.iter().map(|c| summary.stream_chunk(&bytes, c).unwrap().count()).collect();
    (dir, bytes, summary.chunk_indexes, per_chunk)
}

#[test]
fn a_damaged_chunk_is_reported_and_the_others_recovered() {
    let (dir, mut bytes, chunks, per_chunk) = chunked_file("damaged", 22, 800);
    let victim = &chunks[3];
    // One byte in the middle of the chunk's compressed data.
    let at = (victim.chunk_start_offset + victim.chunk_length / 2) as usize;
    bytes[at] ^= 0x5a;
    let r = recover_bytes("damaged", &bytes);
    assert_eq!(r.report.bad_chunks.len(), 1, "{:?}", r.report);
    assert_eq!(r.report.bad_chunks[0].offset, victim.chunk_start_offset);
    assert_eq!(r.report.complete_chunks, chunks.len() - 1);
    assert_eq!(r.report.recovered_messages, per_chunk.iter().sum::<usize>() - per_chunk[3]);
    // The chunk's bytes are lost, and only them (issue 16, item 8: this said 0 bytes lost).
    assert!(!r.report.is_whole() && r.report.end_magic);
    assert_eq!(r.report.bad_chunks[0].len, victim.chunk_length);
    assert_eq!(r.report.lost_bytes, victim.chunk_length);
    assert_eq!(r.report.bad_chunks[0].log_times, (victim.message_start_time, victim.message_end_time));
    // Its frames are gone, so the recording is not complete.
    assert_eq!(r.to_recording().unwrap().status, RecordingStatus::Unfinished);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 16, item 8: a zeroed 4 KiB region stopped recovery at the first bad chunk (the
/// intact chunks after it were dropped) and was reported as "0 bytes lost".
#[test]
fn a_zeroed_region_loses_only_the_chunks_it_touches() {
    let (dir, mut bytes, chunks, per_chunk) = chunked_file("zeroed", 23, 2000);
    assert!(chunks.len() >= 10);
    let start = (chunks[3].chunk_start_offset + chunks[3].chunk_length / 2) as usize;
    let end = start + 4096;
    bytes[start..end].fill(0);
    let touched: Vec<usize> = (0..chunks.len())
        .filter(|&i| {
            let (s, e) = (chunks[i].chunk_start_offset as usize, (chunks[i].chunk_start_offset + chunks[i].chunk_length) as usize);
            s < end && start < e
        })
        .collect();
    let r = recover_bytes("zeroed", &bytes);
    let expected: usize = (0..chunks.len()).filter(|i| !touched.contains(i)).map(|i| per_chunk[i]).sum();
    assert_eq!(r.report.recovered_messages, expected, "{}", r.report.loss());
    assert_eq!(r.report.complete_chunks, chunks.len() - touched.len());
    assert!(r.report.end_magic && !r.report.is_whole());
    // What is lost lies between the first touched chunk's start and the first intact
    // chunk's start after the region, and covers the zeroed bytes.
    let first = chunks[touched[0]].chunk_start_offset;
    let next = chunks[touched[touched.len() - 1] + 1].chunk_start_offset;
    assert!(r.report.lost_bytes >= 4096 && r.report.lost_bytes <= next - first, "{}", r.report.loss());
    for s in &r.report.skipped {
        assert!(s.offset >= first && s.offset + s.len <= next, "{s:?}");
    }
    assert!(r.report.loss().contains(&format!("{} of {} bytes lost", r.report.lost_bytes, bytes.len())));
    assert_eq!(r.to_recording().unwrap().status, RecordingStatus::Unfinished);
    std::fs::remove_dir_all(&dir).unwrap();
}
