//! Import of a hand-made pair of snapshot files in the original teleoperation recorder's
//! format (with a null and a missing value), then through the MCAP layout and back.

mod common;

use slhap_recorder::{Lost, MissingValue, SnapshotJson, import_snapshot_files, import_snapshots, read_recording, write_demonstration};
use slhap_sim::demonstration::{RecordKind, SnapshotPhase};

const INITIAL: &str = r#"[
  {"base_link_x": 0.5, "base_link_y": -0.25, "base_link_z": 0.0, "base_link_ox": 0, "base_link_oy": 0, "base_link_oz": 0.7071067811865476, "base_link_ow": 0.7071067811865476,
   "box_x": 1.25, "box_y": null, "box_z": 0.1,
   "arm_joint_1": 2.9496, "arm_joint_2": 1.1345, "arm_joint_3": -2.5482, "arm_joint_4": 1.7890, "arm_joint_5": 2.9234},
  {"base_link_x": 0.75, "base_link_y": 0.0, "base_link_z": 0.0, "base_link_ox": 0, "base_link_oy": 0, "base_link_oz": 0, "base_link_ow": 1,
   "box_x": 1.0, "box_y": 0.3, "box_z": 0.1,
   "arm_joint_1": 0.1, "arm_joint_2": 0.2, "arm_joint_3": -0.3, "arm_joint_4": 0.4, "arm_joint_5": 0.5}
]"#;

const FINAL: &str = r#"[
  {"base_link_x": 1.5, "base_link_y": -0.25, "base_link_z": 0.0, "base_link_ox": 0, "base_link_oy": 0, "base_link_oz": 0, "base_link_ow": 1,
   "box_x": 1.25, "box_y": 0.5, "box_z": 0.1,
   "arm_joint_1": 2.0, "arm_joint_2": 1.0, "arm_joint_3": -2.0, "arm_joint_4": 1.5, "arm_joint_5": 2.5},
  {"base_link_x": 1.75, "base_link_y": 0.5, "base_link_z": 0.0, "base_link_ox": 0, "base_link_oy": 0, "base_link_oz": 0, "base_link_ow": 1,
   "box_x": 1.0, "box_z": 0.1,
   "arm_joint_1": 0.1, "arm_joint_2": 0.2, "arm_joint_3": -0.3, "arm_joint_4": 0.4, "arm_joint_5": 0.5}
]"#;

#[test]
fn a_hand_made_pair_imports_with_its_lost_values_reported() {
    let (demo, report) =
        import_snapshots(&SnapshotJson { name: "initial.json", text: INITIAL }, &SnapshotJson { name: "final.json", text: FINAL }).unwrap();
    assert_eq!(demo.meta.kind, RecordKind::Moves);
    assert_eq!(report.demos, 2);
    assert_eq!(report.features.len(), 7 + 3 + 5);
    assert_eq!(report.frames, ["base_link", "box"]);
    assert!(report.unrecognised.is_empty());
    assert_eq!(
        report.missing,
        [
            MissingValue { demo: 0, phase: SnapshotPhase::Start, feature: "box_y".into(), lost: Lost::Null },
            MissingValue { demo: 1, phase: SnapshotPhase::End, feature: "box_y".into(), lost: Lost::Missing },
        ]
    );
    assert_eq!(report.missing[0].to_string(), "demonstration 0, start: box_y is null");
    assert_eq!(report.missing[1].to_string(), "demonstration 1, end: box_y is missing");
    assert_eq!(demo.snapshots.len(), 4);
    let phases: Vec<(usize, SnapshotPhase)> = demo.snapshots.iter().map(|s| (s.demo, s.phase)).collect();
    assert_eq!(phases, [(0, SnapshotPhase::Start), (0, SnapshotPhase::End), (1, SnapshotPhase::Start), (1, SnapshotPhase::End)]);
    let times: Vec<f64> = demo.snapshots.iter().map(|s| s.time).collect();
    assert_eq!(times, [0.0, 1.0, 2.0, 3.0]);
    let s0 = &demo.snapshots[0].features;
    assert_eq!(s0["base_link_oz"], Some(std::f64::consts::FRAC_1_SQRT_2)); // the file's digits, exactly
    assert_eq!(s0["arm_joint_4"], Some(1.789));
    assert_eq!(s0["box_y"], None);
    assert_eq!(demo.snapshots[1].features["box_y"], Some(0.5));
    assert_eq!(demo.snapshots[3].features["box_y"], None);
    assert!(demo.snapshots.iter().all(|s| s.features.len() == 15), "every snapshot has every feature");
    assert_eq!(demo.meta.extra["missing_values"], "2");

    // The same MCAP layout: written and read back unchanged, nulls included.
    let dir = common::scratch_dir("import");
    let out = dir.join("moves.mcap");
    let stats = write_demonstration(&out, &demo).unwrap();
    assert_eq!(stats.counts.snapshots, 4);
    assert_eq!(read_recording(&out).unwrap().demonstration, demo);

    // From files: the error names the file and the place.
    std::fs::write(dir.join("initial.json"), INITIAL).unwrap();
    std::fs::write(
        dir.join("final.json"),
        FINAL.replace("\"box_z\": 0.1,\n   \"arm_joint_1\": 0.1", "\"box_z\": true,\n   \"arm_joint_1\": 0.1"),
    )
    .unwrap();
    let e = import_snapshot_files(dir.join("initial.json"), dir.join("final.json")).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}: demonstration 1, feature `box_z` is a boolean, expected a number or null", dir.join("final.json").display())
    );
    std::fs::write(dir.join("final.json"), FINAL).unwrap();
    let (from_files, _) = import_snapshot_files(dir.join("initial.json"), dir.join("final.json")).unwrap();
    assert_eq!(from_files.snapshots, demo.snapshots);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 16, items 12 and 13: a byte-order mark made the file "not valid JSON at line 1
/// column 1"; a zero or unnormalised quaternion was imported and refused only later.
#[test]
fn a_byte_order_mark_is_read_and_a_non_unit_quaternion_refused_on_import() {
    let with_bom = format!("\u{feff}{INITIAL}");
    let (_, report) =
        import_snapshots(&SnapshotJson { name: "initial.json", text: &with_bom }, &SnapshotJson { name: "final.json", text: FINAL })
            .unwrap();
    assert_eq!(report.demos, 2);
    for (q, norm) in [
        ("0, \"base_link_oy\": 0, \"base_link_oz\": 0, \"base_link_ow\": 0", "0"),
        ("0, \"base_link_oy\": 0, \"base_link_oz\": 0, \"base_link_ow\": 2", "2"),
    ] {
        let bad = FINAL.replacen("0, \"base_link_oy\": 0, \"base_link_oz\": 0, \"base_link_ow\": 1", q, 1);
        let e = import_snapshots(&SnapshotJson { name: "initial.json", text: INITIAL }, &SnapshotJson { name: "final.json", text: &bad })
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("final.json: demonstration 0, frame `base_link`") && e.contains(&format!("norm {norm}")), "{e}");
    }
}

/// Issue 17, item 1: the original recorder's files carry `"state": "initial"` / `"final"`
/// beside the numbers. Non-numeric fields are kept as labels and round-trip through MCAP; a
/// `state` that contradicts its file, and text in a pose or joint field, are refused.
#[test]
fn state_fields_are_kept_as_labels_and_checked_against_their_file() {
    let label = |text: &str, state: &str| text.replace("{\"base_link_x\"", &format!("{{\"state\": \"{state}\", \"base_link_x\""));
    let (initial, final_states) = (label(INITIAL, "initial"), label(FINAL, "final"));
    let (demo, report) =
        import_snapshots(&SnapshotJson { name: "initial.json", text: &initial }, &SnapshotJson { name: "final.json", text: &final_states })
            .unwrap();
    assert_eq!(report.labels, ["state"]);
    assert!(!report.features.contains(&"state".to_string()));
    assert_eq!(demo.snapshots[0].labels.get("state").map(String::as_str), Some("initial"));
    assert_eq!(demo.snapshots[1].labels.get("state").map(String::as_str), Some("final"));
    let dir = common::scratch_dir("labels");
    let path = dir.join("labels.mcap");
    write_demonstration(&path, &demo).unwrap();
    assert_eq!(read_recording(&path).unwrap().demonstration.snapshots, demo.snapshots);
    std::fs::remove_dir_all(&dir).unwrap();
    // A final state in the initial file.
    let swapped = label(INITIAL, "final");
    let e =
        import_snapshots(&SnapshotJson { name: "initial.json", text: &swapped }, &SnapshotJson { name: "final.json", text: &final_states })
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
    assert!(e.contains("initial.json: demonstration 0, field `state` is \"final\", expected initial or start"), "{e}");
    // Text in a pose field is still an error naming file, demonstration and field.
    let bad = FINAL.replacen("\"box_z\": 0.1", "\"box_z\": \"0.1\"", 1);
    let e = import_snapshots(&SnapshotJson { name: "initial.json", text: INITIAL }, &SnapshotJson { name: "final.json", text: &bad })
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(e.contains("final.json: demonstration 0, feature `box_z` is a string, expected a number or null"), "{e}");
}
