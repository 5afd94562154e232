//! Issue 16, item 1: a scene's file references are resolved before anything is read. A
//! symbolic link out of the scene's folder (to a file elsewhere, to `/dev/zero`), a linked
//! folder, a FIFO or a device is refused without reading a byte of it.

#![cfg(unix)]

use slhap_sim::Scene;
use std::path::{Path, PathBuf};

/// A fresh folder holding the default mockup's scene file (its URDF reference is set up by the
/// test).
fn scene_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("slhap-refs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = builtin("tire_mockup.toml");
    std::fs::write(dir.join("tire_mockup.toml"), scene).unwrap();
    dir
}

/// A file compiled into the binary.
fn builtin(name: &str) -> String {
    slhap_sim::scene::BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| t.to_string()).unwrap()
}

fn load(dir: &Path) -> String {
    match Scene::load(&dir.join("tire_mockup.toml")) {
        Ok(_) => "loaded".into(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_link_to_a_file_outside_the_folder_is_refused_and_its_bytes_never_appear() {
    let dir = scene_folder("outside");
    let outside = std::env::temp_dir().join(format!("slhap-refs-secret-{}.urdf", std::process::id()));
    // A valid URDF with a marker that must not reach any output.
    let urdf = builtin("youbot.urdf").replace("<robot", "<!-- SECRET-MARKER-7f3a --><robot");
    std::fs::write(&outside, &urdf).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("youbot.urdf")).unwrap();
    let err = load(&dir);
    assert!(err.contains("outside the scene's folder"), "{err}");
    assert!(err.contains("youbot.urdf"), "{err}");
    assert!(!err.contains("SECRET-MARKER"), "{err}");
    let _ = std::fs::remove_file(&outside);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_linked_folder_is_refused() {
    let dir = scene_folder("folder");
    let elsewhere = std::env::temp_dir().join(format!("slhap-refs-elsewhere-{}", std::process::id()));
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::write(elsewhere.join("youbot.urdf"), builtin("youbot.urdf")).unwrap();
    // The scene names `youbot.urdf`; put the link where the file is expected.
    std::os::unix::fs::symlink(elsewhere.join("youbot.urdf"), dir.join("youbot.urdf")).unwrap();
    let err = load(&dir);
    assert!(err.contains("outside the scene's folder"), "{err}");
    std::fs::remove_dir_all(&elsewhere).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn dev_zero_and_a_fifo_are_refused_without_reading() {
    let dir = scene_folder("devzero");
    std::os::unix::fs::symlink("/dev/zero", dir.join("youbot.urdf")).unwrap();
    let err = load(&dir);
    assert!(err.contains("outside the scene's folder"), "{err}");
    std::fs::remove_file(dir.join("youbot.urdf")).unwrap();
    // A FIFO inside the folder: opening it for reading would block forever.
    let status = std::process::Command::new("mkfifo").arg(dir.join("youbot.urdf")).status().unwrap();
    assert!(status.success());
    let err = load(&dir);
    assert!(err.contains("not a regular file"), "{err}");
    // The scene file itself as a FIFO.
    let fifo = dir.join("scene_fifo.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let err = Scene::load(&fifo).err().expect("refused").to_string();
    assert!(err.contains("not a regular file"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_link_inside_the_folder_is_followed() {
    let dir = scene_folder("inside");
    std::fs::write(dir.join("robot_v1.urdf"), builtin("youbot.urdf")).unwrap();
    std::os::unix::fs::symlink("robot_v1.urdf", dir.join("youbot.urdf")).unwrap();
    assert_eq!(load(&dir), "loaded");
    std::fs::remove_dir_all(&dir).unwrap();
}
