//! Issue 3 acceptance, end to end through the `slhap` binary and the
//! recorder: the default dataset is generated and reads back with every
//! primitive's ground truth; same seed, same bytes; a cut file gives back
//! every complete chunk; `slhap inspect` prints main1's transcript; the
//! original snapshot format imports with its null reported; no recorded
//! frame interpenetrates.

use rand::{Rng, SeedableRng};
use slhap_recorder::RecordingStatus;
use slhap_recorder::read::read_recording;
use slhap_recorder::recover::recover_bytes;
use slhap_sim::Scene;
use slhap_sim::demonstration::{DemoConfig, NoiseParams, UserStyle, deepest_interpenetration, demonstrate};
use slhap_sim::task::Plan;
use std::path::{Path, PathBuf};
use std::process::Command;

fn slhap(args: &[&str]) -> (String, String, bool) {
    let out = Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap");
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned(), out.status.success())
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// FNV-1a over a file's bytes.
fn hash(path: &Path) -> u64 {
    std::fs::read(path).unwrap().iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3))
}

#[test]
fn nine_users_by_four_sequences_are_generated_and_read_back() {
    let dir = scratch("dataset");
    let (stdout, stderr, ok) =
        slhap(&["generate", "--plan", "main1,main2,nut,tire", "--users", "9", "--seed", "7", "--out", dir.to_str().unwrap(), "--json"]);
    assert!(ok, "{stderr}");
    let report: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let files = report["files"].as_array().unwrap();
    assert_eq!(files.len(), 36);
    let mut corrections = 0;
    for f in files {
        let path = PathBuf::from(f["path"].as_str().unwrap());
        let plan = Plan::builtin(f["plan"].as_str().unwrap()).unwrap();
        assert!(f["complete"].as_bool().unwrap());
        corrections += f["corrections"].as_u64().expect("the report says how many corrections happened");
        let rec = read_recording(&path).unwrap();
        assert_eq!(rec.status, RecordingStatus::Complete);
        let d = rec.demonstration;
        // Every primitive happened (the generator fails a run whose
        // predicate does not hold) and has its ground truth and narration.
        assert_eq!(d.ground_truth.len(), plan.steps.len(), "{}", path.display());
        assert_eq!(d.narration.len(), plan.steps.len());
        for (g, s) in d.ground_truth.iter().zip(&plan.steps) {
            assert_eq!(&g.call, s);
        }
    }
    println!("36 files, {corrections} corrections in all");
}

#[test]
fn same_seed_gives_the_same_bytes_and_another_seed_does_not() {
    let run = |seed: &str, dir: &Path| {
        let (_, err, ok) = slhap(&["generate", "--plan", "nut,main2", "--users", "2", "--seed", seed, "--out", dir.to_str().unwrap()]);
        assert!(ok, "{err}");
    };
    let (a, b, c) = (scratch("seed_a"), scratch("seed_b"), scratch("seed_c"));
    run("3", &a);
    run("3", &b);
    run("4", &c);
    for f in ["nut_user1.mcap", "nut_user2.mcap", "main2_user1.mcap", "main2_user2.mcap"] {
        let (ha, hb, hc) = (hash(&a.join(f)), hash(&b.join(f)), hash(&c.join(f)));
        println!("{f}: {ha:016x} {hb:016x} {hc:016x}");
        assert_eq!(ha, hb, "{f} differs between two runs with the same seed");
        assert_ne!(ha, hc, "{f} is the same under another seed");
    }
}

#[test]
fn a_real_recording_cut_at_50_offsets_gives_back_every_complete_chunk() {
    let dir = scratch("cut");
    let (_, err, ok) = slhap(&["generate", "--plan", "main1", "--users", "1", "--seed", "5", "--out", dir.to_str().unwrap()]);
    assert!(ok, "{err}");
    let bytes = std::fs::read(dir.join("main1_user1.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.chunk_indexes.len() >= 3, "{} chunks", summary.chunk_indexes.len());
    let key = |m: &mcap::Message| (m.channel.topic.clone(), m.sequence, m.log_time);
    let chunks: Vec<(u64, Vec<_>)> = summary
        .chunk_indexes
        .iter()
        .map(|c| (c.chunk_start_offset + c.chunk_length, summary.stream_chunk(&bytes, c).unwrap().map(|m| key(&m.unwrap())).collect()))
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(50);
    for _ in 0..50 {
        let cut = rng.random_range(0..bytes.len());
        let r = recover_bytes("cut", &bytes[..cut]);
        let expected: Vec<_> = chunks.iter().filter(|(end, _)| *end as usize <= cut).flat_map(|(_, m)| m.clone()).collect();
        let got: Vec<_> = r.messages.iter().filter(|m| expected.contains(&key(m))).map(key).collect();
        assert_eq!(
            got.len(),
            expected.len(),
            "cut at {cut}: recovered {} of the {} messages of complete chunks",
            got.len(),
            expected.len()
        );
        assert_eq!(r.report.file_len, cut as u64);
        assert!(r.report.lost_bytes as usize <= cut);
    }
}

#[test]
fn inspect_prints_the_main1_transcript_in_order() {
    let dir = scratch("inspect");
    let (_, err, ok) = slhap(&["generate", "--plan", "main1", "--users", "1", "--seed", "2", "--out", dir.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (out, err, ok) = slhap(&["inspect", dir.join("main1_user1.mcap").to_str().unwrap()]);
    assert!(ok, "{err}");
    println!("{out}");
    let plan = Plan::builtin("main1").unwrap();
    let names = Scene::default_scene().unwrap().names_and_kinds();
    let lines: Vec<&str> = out.lines().skip_while(|l| !l.contains("transcript:")).skip(1).take_while(|l| l.starts_with("    ")).collect();
    assert_eq!(lines.len(), 14);
    let mut last = -1.0;
    for (line, step) in lines.iter().zip(&plan.steps) {
        let t: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!(t > last, "{line}");
        last = t;
        let text = line.split("s)  ").nth(1).unwrap().split("  ").next().unwrap().trim();
        assert_eq!(&slhap_sim::task::parse_narration(text, &names).unwrap(), step, "{line}");
    }
}

#[test]
fn original_snapshot_files_import_with_the_null_reported() {
    let dir = scratch("import");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let out = dir.join("moves.mcap");
    let (stdout, err, ok) = slhap(&[
        "import-snapshots",
        data.join("snapshots_initial.json").to_str().unwrap(),
        data.join("snapshots_final.json").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    println!("{stdout}");
    assert!(stdout.contains("1 missing value"), "{stdout}");
    assert!(stdout.contains("cube_x"));
    let d = read_recording(&out).unwrap().demonstration;
    assert_eq!(d.snapshots.len(), 6);
    let end1 = d.snapshots.iter().find(|s| s.demo == 1 && s.phase == slhap_sim::demonstration::SnapshotPhase::End).unwrap();
    assert_eq!(end1.features["cube_x"], None);
    assert_eq!(end1.features["arm_joint_3"], Some(-1.41));
    assert_eq!(end1.features["base_link_oz"], Some(0.3827));
}

#[test]
fn no_frame_of_the_default_dataset_interpenetrates() {
    use rayon::prelude::*;
    let scene = Scene::default_scene().unwrap();
    let clean = DemoConfig { noise: NoiseParams::none(100.0), ..DemoConfig::default() };
    let jobs: Vec<(String, usize)> =
        ["main1", "main2", "nut", "tire"].iter().flat_map(|p| (0..9).map(move |u| (p.to_string(), u))).collect();
    let worst: Vec<_> = jobs
        .par_iter()
        .map(|(p, u)| {
            let plan = Plan::builtin(p).unwrap();
            let d = demonstrate(&scene, &plan, &UserStyle::draw(1, *u), "u", 1000 + *u as u64, &clean, None).unwrap();
            (p.clone(), *u, deepest_interpenetration(&d, &scene).unwrap())
        })
        .collect();
    let frames: usize = worst.iter().map(|w| w.2.frames).sum();
    let deepest = worst.iter().max_by(|a, b| a.2.depth.total_cmp(&b.2.depth)).unwrap();
    println!("{frames} frames checked; deepest {:.3} mm ({} user {}: {})", deepest.2.depth * 1e3, deepest.0, deepest.1 + 1, deepest.2.what);
    assert!(deepest.2.depth < 0.001);
}
