//! Broken scene and URDF files, one per error kind: each is refused with an
//! error that names the file, the problem and (where the format has one)
//! the line; none panics (issue 2, acceptance 8).

use slhap_sim::Scene;
use std::path::Path;

/// (file, expected line, substrings the message must contain)
const CASES: &[(&str, Option<usize>, &[&str])] = &[
    ("syntax.toml", Some(8), &["syntax.toml"]),
    ("unknown_field.toml", Some(12), &["unknown field", "colour"]),
    ("missing_field.toml", Some(7), &["missing field", "kind"]),
    ("duplicate_name.toml", Some(14), &["duplicate object name", "table"]),
    ("part_names_no_object.toml", Some(13), &["part `left hub stud 4` names no object"]),
    ("nonpositive_size.toml", Some(11), &["object[1].size[1]", "positive"]),
    ("negative_mass.toml", Some(15), &["object[1].mass", "positive", "-0.005"]),
    ("nan.toml", Some(10), &["object[1].pose.xyz[1]", "finite", "NaN"]),
    ("overlapping_static.toml", Some(16), &["static bodies", "table", "obstacle", "overlap"]),
    ("wrong_kind_field.toml", Some(12), &["bore", "does not apply", "table"]),
    ("unknown_kind.toml", Some(9), &["unknown variant", "truck"]),
    ("car_off_floor.toml", Some(10), &["car", "pose", "z = 0"]),
    ("no_floor.toml", Some(3), &["exactly one object of kind `floor`"]),
    ("urdf_missing_link.toml", Some(7), &["missing_link.urdf", "joint \"arm_joint_1\"", "child link \"arm_link_1\" is not defined"]),
    ("urdf_missing_parent.toml", Some(7), &["two_roots.urdf", "root link", "arm_link_1"]),
    ("urdf_mesh_package.toml", Some(3), &["mesh_package.urdf", "package://", "inside the scene's folder"]),
    ("urdf_outside_folder.toml", Some(4), &["robot.urdf", "leaves the scene's folder"]),
    ("urdf_absolute_path.toml", Some(4), &["robot.urdf", "is absolute"]),
    // Issue 16, items 2, 3 and 11: implausible values that once passed `scene check` and
    // then panicked in the physics.
    ("huge_size.toml", Some(11), &["object[1].size[1]", "from 0.000001 to 10000", "100000000000000000000"]),
    ("large_size.toml", Some(11), &["object[1].size[1]", "10000000000"]),
    ("tiny_size.toml", Some(11), &["object[1].size[1]", "0.000001"]),
    ("far_pose.toml", Some(10), &["object[1].pose.xyz[0]", "within 1000 m", "1000000"]),
    ("arm_outside_limits.toml", Some(6), &["robot.arm[1]", "100 rad", "arm_joint_2", "youbot.urdf"]),
    // Item 12: the message said "(it has parent None)".
    ("part_without_parent.toml", Some(13), &["part `nut 1` must name `left hub` as its parent (it has no parent)"]),
    // Found by fuzzing: a nut 6 m tall and 17 mm across degenerated every wedge, and parry
    // panicked on the empty compound.
    ("degenerate_nut.toml", Some(7), &["object[1]", "`nut 1`", "12 of the nut's 12 wedges degenerate"]),
    // Item 11: a NUL in a name was accepted.
    ("nul_in_name.toml", Some(8), &["object[1].name", "control character '\\0'"]),
    // Item 11: a URDF without a joint the youBot model needs passed `check`, then `sim` failed.
    ("urdf_missing_joint.toml", None, &["missing_joint.urdf", "joint \"gripper_finger_joint_l\"", "the youBot model needs it"]),
];

#[test]
fn every_broken_file_gives_a_clear_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/broken");
    for (file, line, needles) in CASES {
        let path = dir.join(file);
        let err = match Scene::load(&path) {
            Ok(_) => panic!("{file} loaded but is broken"),
            Err(e) => e,
        };
        let msg = err.to_string();
        println!("{msg}");
        assert!(msg.contains(file.trim_end_matches(".toml")) || msg.contains(".urdf"), "{file}: message does not name the file: {msg}");
        for n in *needles {
            assert!(msg.contains(n), "{file}: `{msg}` does not mention `{n}`");
        }
        if let Some(l) = line {
            assert_eq!(err.line, Some(*l), "{file}: wrong line in `{msg}`");
        }
    }
    assert!(CASES.len() >= 10);
}

/// Issue 16, item 4: a URDF nested 100,000 deep overflowed urdf-rs's stack after 35 s.
#[test]
fn a_deeply_nested_urdf_is_refused_with_its_line() {
    let mut text = String::from("<robot name=\"deep\">\n");
    text.push_str(&"<link name=\"a\">".repeat(100_000));
    text.push_str(&"</link>".repeat(100_000));
    text.push_str("\n</robot>\n");
    let e = slhap_sim::scene::validate_urdf(&text, "deep.urdf").err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("deep.urdf") && e.contains("nest more than 32 deep"), "{e}");
}

/// Issue 16, item 12: a cut URDF said only "No elements found"; a joint cycle said
/// "expected one root link, found 0: ;".
#[test]
fn a_cut_urdf_and_a_joint_cycle_say_where_and_what() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/youbot.urdf");
    let full = std::fs::read_to_string(dir).unwrap_or_default();
    let cut = &full[..full.len() / 2];
    let e = slhap_sim::scene::validate_urdf(cut, "cut.urdf").expect_err("a cut URDF is refused");
    assert!(e.to_string().contains("cut.urdf") && e.to_string().contains("well-formed"), "{e}");
    assert_eq!(e.line, Some(cut.lines().count()), "the error gives the line where the text ends: {e}");
    let cycle = r#"<robot name="c">
  <link name="a"/>
  <link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>"#;
    let e = slhap_sim::scene::validate_urdf(cycle, "cycle.urdf").err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("joint cycle") && (e.contains("a -> b -> a") || e.contains("b -> a -> b")), "{e}");
}

/// Found by fuzzing: scenes that pass `scene check` whose physics blows up at the first
/// step (an item placed inside the youBot, a URDF with 5 m wheels on 1 kg links); rapier
/// panicked on the second step (`min > max, or either was NaN`). The world now stops
/// stepping and `check_finite` says where it went.
#[test]
fn a_world_whose_physics_blows_up_stops_instead_of_panicking() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/diverging");
    for file in ["item_inside_the_robot.toml", "huge_wheels.toml"] {
        let scene = Scene::load(&dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let mut world = slhap_sim::World::new(&scene).unwrap();
        world.step_for(0.05);
        assert_eq!(world.steps(), 24, "{file}: the clock goes on");
        let e = world.check_finite().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("blew up") && e.contains("base_link"), "{file}: {e}");
    }
}

/// Found by fuzzing the URDF: a link's box of 5e28 m passed and parry panicked (EPA index
/// out of bounds) at the first contact; shapes and origins are now bounded by 10 m.
#[test]
fn a_robot_shape_larger_than_a_robot_is_refused() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/broken/huge_box.urdf");
    let text = std::fs::read_to_string(dir).unwrap();
    let e = slhap_sim::scene::validate_urdf(&text, "huge_box.urdf").err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("huge_box.urdf") && e.contains("from 0.000001 to 10 m") && e.contains("50000000000000000000000000000"), "{e}");
}
