//! Write-then-read round trips, byte-identical output, crash safety (temporary name,
//! partial finish, an unfinished file), and the reader's refusal of other layouts.

mod common;

use mcap::{Message, MessageStream, Schema, Summary};
use nalgebra::Isometry3;
use slhap_recorder::sample::sample_demonstration;
use slhap_recorder::{
    DemoHeader, DemoWriter, ReadErrorKind, RecordingStatus, TopicCounts, WriteSettings, layout, read_recording, read_recording_bytes,
    recover_bytes, temporary_path, write_demonstration, write_demonstration_to, write_demonstration_with, write_partial_demonstration,
};
use slhap_sim::demonstration::{MocapFrame, Utterance};
use std::io::Cursor;
use std::sync::Arc;

fn small_chunks() -> WriteSettings {
    WriteSettings { chunk_size: 32 * 1024, ..WriteSettings::default() }
}

#[test]
fn write_then_read_gives_back_the_same_demonstration() {
    let dir = common::scratch_dir("round-trip");
    let demo = sample_demonstration(11, 1500);
    for (name, settings) in [("default.mcap", WriteSettings::default()), ("small.mcap", small_chunks())] {
        let path = dir.join(name);
        let stats = write_demonstration_with(&path, &demo, &settings).unwrap();
        assert_eq!(stats.counts, TopicCounts { frames: 1500, utterances: 7, spans: 7, snapshots: 2, joint_states: 150 });
        // frames + scene + narration and its log + spans + joint states + snapshots
        assert_eq!(stats.messages, 1500 + 1 + 2 * 7 + 7 + 150 + 2);
        assert_eq!(stats.status, RecordingStatus::Complete);
        assert_eq!((stats.start_time, stats.end_time), (0.0, 14.99));
        assert_eq!(stats.bytes, std::fs::metadata(&path).unwrap().len());
        let r = read_recording(&path).unwrap();
        assert_eq!(r.status, RecordingStatus::Complete);
        assert_eq!(r.counts, stats.counts);
        // Everything, floats bit for bit: poses, awkward onsets, colours, metadata.
        assert_eq!(r.demonstration, demo, "{name}");
        if name == "small.mcap" {
            assert!(stats.chunks > 5, "{} chunks", stats.chunks);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_recording_written_to_memory_has_the_bytes_of_the_file() {
    let dir = common::scratch_dir("memory");
    let demo = sample_demonstration(5, 400);
    let path = dir.join("file.mcap");
    let on_disk = write_demonstration(&path, &demo).unwrap();
    let (stats, sink) = write_demonstration_to(Cursor::new(Vec::new()), std::path::Path::new("memory"), &demo).unwrap();
    let bytes = sink.into_inner();
    assert_eq!(bytes, std::fs::read(&path).unwrap());
    assert_eq!((stats.bytes, stats.messages, stats.counts), (on_disk.bytes, on_disk.messages, on_disk.counts));
    assert_eq!(read_recording_bytes("memory", &bytes).unwrap().demonstration, demo);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_file_has_zstd_chunks_a_summary_indexes_metadata_and_attachments() {
    let dir = common::scratch_dir("structure");
    let path = dir.join("d.mcap");
    write_demonstration_with(&path, &sample_demonstration(2, 800), &small_chunks()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.chunk_indexes.len() > 2);
    for c in &summary.chunk_indexes {
        assert_eq!(c.compression, "zstd");
        assert!(c.compressed_size < c.uncompressed_size);
        assert!(!c.message_index_offsets.is_empty(), "message indexes");
    }
    let stats = summary.stats.unwrap();
    assert_eq!(stats.channel_count, 7);
    assert_eq!(stats.attachment_count, 2);
    assert_eq!(stats.metadata_count, 2);
    let names: Vec<&str> = summary.attachment_indexes.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["sample_scene.toml", "youbot.urdf"]);
    let meta: Vec<&str> = summary.metadata_indexes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(meta, [layout::METADATA_DEMONSTRATION, layout::METADATA_RECORDING]);
    // Log time = publish time = the message's own time; sequences count per channel.
    let mut seq = std::collections::HashMap::new();
    let mut last_tf = 0;
    for m in MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, m.publish_time);
        let next = seq.entry(m.channel.id).or_insert(0u32);
        assert_eq!(m.sequence, *next, "{}", m.channel.topic);
        *next += 1;
        if m.channel.topic == layout::TOPIC_TF {
            assert!(m.log_time >= last_tf);
            last_tf = m.log_time;
        }
    }
    assert_eq!(stats.message_start_time, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_same_demonstration_gives_the_same_bytes_and_another_gives_others() {
    let dir = common::scratch_dir("determinism");
    let demo = sample_demonstration(5, 600);
    let a = dir.join("a.mcap");
    let b = dir.join("b.mcap");
    let c = dir.join("c.mcap");
    write_demonstration(&a, &demo).unwrap();
    write_demonstration(&b, &demo.clone()).unwrap();
    write_demonstration(&c, &sample_demonstration(6, 600)).unwrap();
    let (a, b, c) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap(), std::fs::read(c).unwrap());
    assert_eq!(a, b, "same demonstration, same bytes");
    assert_ne!(a, c, "another seed, other bytes");
    // A one-bit change of one pose changes the file too.
    let mut nudged = demo.clone();
    let p = nudged.frames[300].poses[0].as_mut().unwrap();
    p.translation.x = f64::from_bits(p.translation.x.to_bits() ^ 1);
    let d = dir.join("d.mcap");
    write_demonstration(&d, &nudged).unwrap();
    assert_ne!(a, std::fs::read(d).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn streaming_in_any_order_reads_back_the_same_demonstration() {
    let dir = common::scratch_dir("streaming");
    let demo = sample_demonstration(8, 400);
    let path = dir.join("s.mcap");
    let mut w = DemoWriter::create_with(&path, &DemoHeader::of(&demo), &small_chunks()).unwrap();
    // Topic by topic instead of in time order: each topic keeps its own order.
    demo.narration.iter().try_for_each(|u| w.write_utterance(u)).unwrap();
    demo.snapshots.iter().try_for_each(|s| w.write_snapshot(s)).unwrap();
    demo.frames.iter().try_for_each(|f| w.write_frame(f)).unwrap();
    demo.ground_truth.iter().try_for_each(|s| w.write_span(s)).unwrap();
    demo.joint_states.iter().try_for_each(|j| w.write_joint_state(j)).unwrap();
    assert_eq!(w.counts().frames, 400);
    let stats = w.finish().unwrap();
    assert_eq!(read_recording(&path).unwrap().demonstration, demo);
    assert_eq!(stats.path, path);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn until_finished_only_the_temporary_file_exists_and_a_crash_loses_no_complete_chunk() {
    let dir = common::scratch_dir("crash");
    let demo = sample_demonstration(9, 1000);
    let path = dir.join("c.mcap");
    let temp = temporary_path(&path).unwrap();
    let mut w = DemoWriter::create_with(&path, &DemoHeader::of(&demo), &small_chunks()).unwrap();
    for f in &demo.frames[..600] {
        w.write_frame(f).unwrap();
    }
    w.flush_chunk().unwrap();
    assert!(!path.exists(), "the target appears only on finish");
    assert!(temp.exists());
    // What a crash right now would leave on disk: every chunk so far, no summary.
    let crashed = std::fs::read(&temp).unwrap();
    assert!(matches!(read_recording_bytes("crashed", &crashed).unwrap_err().kind, ReadErrorKind::NoSummary));
    let recovered = recover_bytes("crashed", &crashed);
    assert!(!recovered.report.summary && !recovered.report.footer && !recovered.report.end_magic);
    assert_eq!(recovered.report.lost_bytes, 0, "the flushed chunk is complete");
    let r = recovered.to_recording().unwrap();
    assert_eq!(r.status, RecordingStatus::Unfinished);
    assert_eq!(r.demonstration.frames, demo.frames[..600]);
    assert_eq!(r.demonstration.visuals, demo.visuals);
    assert_eq!(r.demonstration.meta, demo.meta);
    assert_eq!(r.demonstration.scene_file, demo.scene_file);
    // Dropped without finish: the temporary file is left, readable, and marked unfinished.
    drop(w);
    assert!(!path.exists());
    let left = read_recording(&temp).unwrap();
    assert_eq!(left.status, RecordingStatus::Unfinished);
    assert_eq!(left.demonstration.frames.len(), 600);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn finish_partial_marks_the_file_and_renames_it_into_place() {
    let dir = common::scratch_dir("partial");
    let demo = sample_demonstration(10, 500);
    let path = dir.join("p.mcap");
    let mut w = DemoWriter::create(&path, &DemoHeader::of(&demo)).unwrap();
    for f in &demo.frames[..300] {
        w.write_frame(f).unwrap();
    }
    w.write_utterance(&demo.narration[0]).unwrap();
    let stats = w.finish_partial("interrupted (Ctrl-C)").unwrap();
    assert_eq!(stats.status, RecordingStatus::Partial { reason: "interrupted (Ctrl-C)".into() });
    assert!(path.exists() && !temporary_path(&path).unwrap().exists());
    let r = read_recording(&path).unwrap();
    assert_eq!(r.status, stats.status);
    assert_eq!(r.demonstration.frames, demo.frames[..300]);
    assert_eq!(r.demonstration.narration, demo.narration[..1]);
    // A whole interrupted demonstration, in one call.
    let whole = dir.join("w.mcap");
    let stats = write_partial_demonstration(&whole, &demo, "stopped").unwrap();
    assert_eq!(stats.status, RecordingStatus::Partial { reason: "stopped".into() });
    let r = read_recording(&whole).unwrap();
    assert_eq!((r.status, r.demonstration), (stats.status, demo.clone()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_refused_with_the_record_named() {
    let dir = common::scratch_dir("bad-input");
    let demo = sample_demonstration(1, 10);
    let path = dir.join("b.mcap");
    let mut w = DemoWriter::create(&path, &DemoHeader::of(&demo)).unwrap();
    w.write_frame(&demo.frames[0]).unwrap();
    let short = MocapFrame { time: 0.01, poses: vec![Some(Isometry3::identity()); 3] };
    let e = w.write_frame(&short).unwrap_err();
    assert_eq!(e.to_string(), format!("{}: frame 1 (t = 0.01 s): has 3 poses but there are 20 tracked frames", path.display()));
    let early = Utterance { onset: -0.25, ..demo.narration[0].clone() };
    let e = w.write_utterance(&early).unwrap_err();
    assert!(
        e.to_string().ends_with(&format!("utterance 0 (\"{}\"): onset: time -0.25 s is negative; simulation time starts at 0", early.text)),
        "{e}"
    );
    drop(w);
    let mut twice = demo.clone();
    twice.frame_names[3] = "hand".into();
    let e = write_demonstration(&path, &twice).unwrap_err();
    assert_eq!(e.to_string(), format!("{}: frame_names: names `hand` twice", path.display()));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Copies a file through mcap's own writer, renaming one schema, dropping one topic and
/// one metadata record.
fn rewrite(bytes: &[u8], rename: Option<(&str, &str)>, drop_topic: Option<&str>, drop_metadata: Option<&str>) -> Vec<u8> {
    let summary = Summary::read(bytes).unwrap().unwrap();
    let mut out = Cursor::new(Vec::new());
    {
        let mut w = mcap::Writer::new(&mut out).unwrap();
        for i in &summary.attachment_indexes {
            w.attach(&mcap::read::attachment(bytes, i).unwrap()).unwrap();
        }
        for i in &summary.metadata_indexes {
            let m = mcap::read::metadata(bytes, i).unwrap();
            if Some(m.name.as_str()) != drop_metadata {
                w.write_metadata(&m).unwrap();
            }
        }
        for m in MessageStream::new(bytes).unwrap() {
            let m = m.unwrap();
            if Some(m.channel.topic.as_str()) == drop_topic {
                continue;
            }
            let mut channel = (*m.channel).clone();
            if let (Some((from, to)), Some(s)) = (rename, channel.schema.clone())
                && s.name == from
            {
                channel.schema = Some(Arc::new(Schema { name: to.into(), ..(*s).clone() }));
            }
            w.write(&Message { channel: Arc::new(channel), ..m }).unwrap();
        }
        w.finish().unwrap();
    }
    out.into_inner()
}

#[test]
fn files_of_another_layout_are_refused_with_what_is_missing() {
    let dir = common::scratch_dir("layout");
    let path = dir.join("ok.mcap");
    write_demonstration(&path, &sample_demonstration(4, 300)).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    // The copy itself reads fine (the copy keeps the layout).
    read_recording_bytes("copy", &rewrite(&bytes, None, None, None)).unwrap();
    let err = |b: Vec<u8>| read_recording_bytes("other.mcap", &b).unwrap_err().to_string();
    assert_eq!(
        err(rewrite(&bytes, None, None, Some(layout::METADATA_DEMONSTRATION))),
        "other.mcap: no slhap.demonstration metadata: not a slhap recording"
    );
    assert_eq!(
        err(rewrite(&bytes, Some(("foxglove.FrameTransforms", "foxglove.PoseInFrame")), None, None)),
        "other.mcap: topic /tf has schema foxglove.PoseInFrame, expected foxglove.FrameTransforms"
    );
    assert_eq!(
        err(rewrite(&bytes, None, Some("/snapshots"), None)),
        "other.mcap: no channel on topic /snapshots (expected schema slhap.FeatureSnapshot)"
    );
    // Without slhap.recording the file still reads, as unfinished.
    let r = read_recording_bytes("x", &rewrite(&bytes, None, None, Some(layout::METADATA_RECORDING))).unwrap();
    assert_eq!(r.status, RecordingStatus::Unfinished);
    assert!(err(bytes[..bytes.len() - 100].to_vec()).starts_with("other.mcap: no summary section"));
    assert!(err(b"plain text, not MCAP".to_vec()).starts_with("other.mcap: MCAP error"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_byte_flipped_in_a_chunk_is_refused_by_its_crc() {
    // Issue 16, item 7: chunk CRCs are checked on every read.
    let demo = sample_demonstration(9, 800);
    let (_, sink) = write_demonstration_to(Cursor::new(Vec::new()), std::path::Path::new("memory"), &demo).unwrap();
    let bytes = sink.into_inner();
    let (mut refused, mut crc) = (0, 0);
    // Flip one byte at a time across the first half of the file (chunks come first).
    for k in 1..40 {
        let at = bytes.len() / 2 * k / 40;
        let mut b = bytes.clone();
        b[at] ^= 0x5a;
        match read_recording_bytes("flipped", &b) {
            Err(e) => {
                refused += 1;
                crc += e.to_string().to_lowercase().contains("crc") as usize;
            }
            // A flip outside any message (e.g. in a record's padding) may change nothing.
            Ok(r) => assert_eq!(r.demonstration, demo, "a flip at byte {at} was read as different data"),
        }
    }
    assert!(refused >= 30, "{refused} of 39 flips refused");
    assert!(crc >= 1, "no flip was refused by a CRC");
}

#[test]
fn byte_flips_and_cuts_never_panic_or_abort_the_reader_or_recovery() {
    // Issue 16, item 5: flipped length bytes once asked mcap's readers for 6.7e18 bytes (an
    // abort) or overflowed a capacity (a panic); 17 of 150 flipped files crashed `inspect`.
    use rand::{Rng, SeedableRng};
    let demo = sample_demonstration(3, 600);
    let (_, sink) = write_demonstration_to(Cursor::new(Vec::new()), std::path::Path::new("memory"), &demo).unwrap();
    let bytes = sink.into_inner();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
    for _ in 0..300 {
        let mut b = bytes.clone();
        for _ in 0..rng.random_range(1..=8) {
            let at = rng.random_range(0..b.len());
            b[at] = rng.random();
        }
        if rng.random_bool(0.3) {
            b.truncate(rng.random_range(0..b.len()));
        }
        if let Ok(r) = read_recording_bytes("flipped", &b) {
            // Read without error: then it is the recording, bit for bit.
            assert_eq!(r.demonstration, demo);
        }
        let rec = recover_bytes("flipped", &b);
        let _ = rec.to_recording();
    }
}

/// Issue 16, item 10: a full disk left the `.part` file and said only "I/O error from
/// writing"; `--out` naming a folder left `d.part` beside it. The temporary file is linked
/// to /dev/full, where every write fails with ENOSPC.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_leaves_no_part_file_and_says_why() {
    let dir = common::scratch_dir("full_disk");
    let target = dir.join("full.mcap");
    let part = dir.join("full.mcap.part");
    std::os::unix::fs::symlink("/dev/full", &part).unwrap();
    let e = slhap_recorder::write_demonstration(&target, &sample_demonstration(5, 400)).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("full.mcap") && e.contains("No space left on device"), "{e}");
    assert!(std::fs::symlink_metadata(&part).is_err(), "the temporary file is removed");
    assert!(!target.exists());
    // A folder as the target: refused before anything is written.
    let folder = dir.join("d");
    std::fs::create_dir(&folder).unwrap();
    let e = slhap_recorder::write_demonstration(&folder, &sample_demonstration(5, 10)).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("is a folder; expected a file name"), "{e}");
    assert!(!dir.join("d.part").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
