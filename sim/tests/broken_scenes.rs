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
