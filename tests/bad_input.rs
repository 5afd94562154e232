//! Issue 16, acceptance 3: the kinds of bad input of the hardening issue, rerun over the
//! command line: broken scenes and URDFs, MCAP files cut, byte-flipped and zeroed, broken
//! snapshot files and bad arguments. None may panic or die of a signal; every refusal names
//! the file or argument and what was expected.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn slhap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap")
}

/// The run ended by itself (no panic, no signal); returns its exit code and stderr.
fn no_panic(what: &str, out: &Output) -> (i32, String) {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!err.contains("panicked"), "{what}: panicked: {err}");
    let code = out.status.code().unwrap_or_else(|| panic!("{what}: killed by a signal: {err}"));
    assert_ne!(code, 101, "{what}: exit 101 (a panic): {err}");
    (code, err)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("slhap-bad-input-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// How many times the seeded cases are multiplied (`SLHAP_BAD_INPUT_SCALE`, 1 by default):
/// 10 makes the rerun of about 1,000 inputs reported in issue 16's note.
fn scale() -> usize {
    std::env::var("SLHAP_BAD_INPUT_SCALE").ok().and_then(|v| v.parse().ok()).unwrap_or(1).max(1)
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn broken_scenes_and_urdfs_are_refused_by_check_and_sim() {
    let broken = root().join("sim/tests/broken");
    let mut n = 0;
    for entry in std::fs::read_dir(&broken).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let file = path.to_str().unwrap();
        for args in [vec!["scene", "check", file], vec!["sim", "--seconds", "0.01", "--scene", file]] {
            let (code, err) = no_panic(file, &slhap(&args));
            assert_eq!(code, 2, "{args:?}: {err}");
            assert!(err.contains(path.file_name().unwrap().to_str().unwrap()) || err.contains(".urdf"), "{args:?}: {err}");
        }
        n += 1;
    }
    assert!(n >= 25, "{n} broken scenes");
    // The youBot's URDF cut at seeded points, with a byte flipped, nested deep: beside the
    // default scene, each is refused naming the URDF.
    let dir = scratch("urdf");
    let scene = std::fs::read_to_string(root().join("scenes/tire_mockup.toml")).unwrap();
    std::fs::write(dir.join("tire_mockup.toml"), &scene).unwrap();
    let urdf = std::fs::read(root().join("scenes/youbot.urdf")).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut variants: Vec<Vec<u8>> = (0..12 * scale()).map(|_| urdf[..rng.random_range(0..urdf.len())].to_vec()).collect();
    for _ in 0..12 * scale() {
        let mut v = urdf.clone();
        let at = rng.random_range(0..v.len());
        v[at] = [b'<', b'>', b'"', 0, 0xff][rng.random_range(0..5)];
        variants.push(v);
    }
    variants.push(format!("<robot name=\"deep\">{}{}</robot>", "<link name=\"a\">".repeat(50_000), "</link>".repeat(50_000)).into_bytes());
    let path = dir.join("tire_mockup.toml");
    let mut refused = 0;
    for (i, v) in variants.iter().enumerate() {
        std::fs::write(dir.join("youbot.urdf"), v).unwrap();
        let (code, err) = no_panic(&format!("URDF variant {i}"), &slhap(&["scene", "check", path.to_str().unwrap()]));
        if code != 0 {
            assert_eq!(code, 2, "variant {i}: {err}");
            assert!(err.contains("youbot.urdf"), "variant {i}: {err}");
            refused += 1;
            continue;
        }
        // Accepted (a flip inside a comment or a number): it must also step.
        let (code, err) = no_panic(&format!("URDF variant {i}"), &slhap(&["sim", "--seconds", "0.01", "--scene", path.to_str().unwrap()]));
        assert_eq!(code, 0, "variant {i} passed check but sim failed: {err}");
    }
    println!("{refused} of {} URDF variants refused, the others stepped", variants.len());
    assert!(refused >= 12 * scale(), "{refused} of {} refused", variants.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn damaged_recordings_are_read_or_refused_naming_the_file() {
    let dir = scratch("mcap");
    let good = dir.join("moves.mcap");
    let (code, err) = no_panic(
        "generate-moves",
        &slhap(&["generate-moves", "--experiment", "base-relative", "--demos", "3", "--seed", "4", "--out", good.to_str().unwrap()]),
    );
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&good).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1616);
    let mut read = 0;
    let cases = 45 * scale();
    for i in 0..cases {
        let mut v = bytes.clone();
        match i % 3 {
            0 => v.truncate(rng.random_range(0..bytes.len())),
            1 => {
                for _ in 0..rng.random_range(1..4) {
                    let at = rng.random_range(0..v.len());
                    v[at] ^= 1 << rng.random_range(0..8);
                }
            }
            _ => {
                let at = rng.random_range(0..v.len());
                let end = (at + 4096).min(v.len());
                v[at..end].fill(0);
            }
        }
        let path = dir.join(format!("damaged_{i}.mcap"));
        std::fs::write(&path, &v).unwrap();
        let file = path.to_str().unwrap();
        for args in [vec!["inspect", file], vec!["recommend", file]] {
            let (code, err) = no_panic(&format!("{args:?}"), &slhap(&args));
            if code == 0 {
                read += 1;
            } else {
                assert!(err.contains(&format!("damaged_{i}.mcap")), "{args:?}: {err}");
            }
        }
    }
    // A flip in an unused byte is read (recovered with a warning); most are refused.
    println!("{read} of {} runs read a damaged file", 2 * cases);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn broken_snapshot_files_are_refused_naming_the_file() {
    let dir = scratch("snapshots");
    let initial = std::fs::read_to_string(root().join("tests/data/snapshots_initial.json")).unwrap();
    let final_states = std::fs::read_to_string(root().join("tests/data/snapshots_final.json")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        ("not_json", "{not json".into(), "not valid JSON"),
        ("not_a_list", "{\"a\": 1}".into(), "expected a JSON list"),
        ("string_value", "[{\"cube_x\": \"one\"}]".into(), "expected a number or null"),
        ("cut", initial[..initial.len() / 2].to_string(), "not valid JSON"),
        ("zero_quaternion", final_states.replacen("\"cube_ow\": 1", "\"cube_ow\": 0", 1), "expected a unit quaternion"),
        ("fewer", "[]".into(), "each demonstration needs an initial and a final state"),
    ];
    let init = dir.join("initial.json");
    std::fs::write(&init, &initial).unwrap();
    for (name, text, expected) in &cases {
        let f = dir.join(format!("{name}.json"));
        std::fs::write(&f, text).unwrap();
        let out = dir.join("out.mcap");
        let args = ["import-snapshots", init.to_str().unwrap(), f.to_str().unwrap(), "--out", out.to_str().unwrap()];
        let (code, err) = no_panic(name, &slhap(&args));
        assert_ne!(code, 0, "{name} was imported");
        assert!(err.contains(&format!("{name}.json")) && err.contains(expected), "{name}: {err}");
    }
    // A byte-order mark is read.
    let bom = dir.join("bom.json");
    std::fs::write(&bom, format!("\u{feff}{final_states}")).unwrap();
    let out = dir.join("bom.mcap");
    let (code, err) =
        no_panic("bom", &slhap(&["import-snapshots", init.to_str().unwrap(), bom.to_str().unwrap(), "--out", out.to_str().unwrap()]));
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_arguments_name_the_argument_and_what_was_expected() {
    let cases: &[(&[&str], &str)] = &[
        (&["generate", "--users", "-1"], "--users"),
        (&["identify-seeds", "--seeds", "-3"], "--seeds"),
        (&["render", "--out", "/tmp/x.png", "--camera", "1,2"], "--camera"),
        (&["render", "--out", "/tmp/x.png", "--width", "0"], "--width"),
        (&["learn-tsr", "--primitive", "Fly", "--out", "/tmp/x.json"], "Fly"),
        (&["sim", "--seconds", "nan"], "--seconds"),
        (&["sim", "--scene", "builtin:nowhere"], "nowhere"),
        (&["inspect", "/nonexistent/file.mcap"], "/nonexistent/file.mcap"),
        (&["validate", "--perturb", "-2"], "--perturb"),
        (&["plan-bench", "--step", "0"], "--step"),
        (&["plan-bench", "--step", "fast"], "--step"),
        (&["plan-bench", "--variants", "guiding,astar"], "astar"),
    ];
    for (args, named) in cases {
        let (code, err) = no_panic(&format!("{args:?}"), &slhap(args));
        assert!(code == 1 || code == 2, "{args:?}: exit {code}: {err}");
        assert!(err.contains(named), "{args:?}: the message does not name {named}: {err}");
    }
}

/// Issue 16, acceptance 1: a URDF that is a symbolic link out of the scene's folder is
/// refused unread by the commands that would copy it into a recording: no byte of the
/// outside file reaches standard output, standard error or any file written.
#[cfg(unix)]
#[test]
fn no_byte_of_a_linked_outside_file_reaches_any_output() {
    let dir = scratch("linked");
    let outside = scratch("outside").join("youbot.urdf");
    let marker = "OUTSIDE-MARKER-5c1e";
    let urdf = std::fs::read_to_string(root().join("scenes/youbot.urdf")).unwrap().replace("<robot", &format!("<!-- {marker} --><robot"));
    std::fs::write(&outside, urdf).unwrap();
    std::fs::copy(root().join("scenes/tire_mockup.toml"), dir.join("scene.toml")).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("youbot.urdf")).unwrap();
    let scene = dir.join("scene.toml");
    let out = dir.join("out");
    for args in [
        vec!["generate", "--plan", "nut", "--users", "1", "--scene", scene.to_str().unwrap(), "--out", out.to_str().unwrap()],
        vec!["scene", "check", scene.to_str().unwrap()],
        vec!["render", "--scene", scene.to_str().unwrap(), "--width", "8", "--height", "8", "--out", dir.join("r.png").to_str().unwrap()],
    ] {
        let run = slhap(&args);
        let (code, err) = no_panic(&format!("{args:?}"), &run);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("outside the scene's folder"), "{args:?}: {err}");
        assert!(!err.contains(marker) && !String::from_utf8_lossy(&run.stdout).contains(marker), "{args:?}");
    }
    // Every file under the folder, but the link itself, is free of the marker.
    let mut stack = vec![dir.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_symlink() {
                continue;
            }
            if p.is_dir() {
                stack.push(p);
            } else {
                let bytes = std::fs::read(&p).unwrap();
                assert!(!String::from_utf8_lossy(&bytes).contains(marker), "{} holds bytes of the outside file", p.display());
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(outside.parent().unwrap()).unwrap();
}
