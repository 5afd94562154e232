//! Issue 16, item 6: a command whose standard output cannot be written (a full disk behind
//! `> file`) fails with a clear error and exit status 1, not a panic.

#![cfg(target_os = "linux")]

use std::process::{Command, Stdio};

#[test]
fn a_full_disk_on_stdout_is_an_error_not_a_panic() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    let out = Command::new(env!("CARGO_BIN_EXE_slhap"))
        .args(["scene", "check", concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/tire_mockup.toml")])
        .stdout(Stdio::from(full))
        .output()
        .expect("run slhap");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("cannot write to standard output"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Issue 16, item 10: `render` on a full disk left a 0-byte PNG, and an `--out` that names
/// a folder was written beside it. The temporary file is linked to /dev/full, where every
/// write fails with ENOSPC.
#[test]
fn a_full_disk_or_a_folder_as_out_leaves_nothing_behind() {
    let dir = std::env::temp_dir().join(format!("slhap-output-errors-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("view.png");
    std::os::unix::fs::symlink("/dev/full", dir.join("view.png.part")).unwrap();
    let render = |out: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_slhap"))
            .args(["render", "--width", "40", "--height", "30", "--out"])
            .arg(out)
            .output()
            .expect("run slhap")
    };
    let out = render(&png);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("view.png") && err.contains("No space left on device"), "{err}");
    assert!(!png.exists() && std::fs::symlink_metadata(dir.join("view.png.part")).is_err(), "nothing is left behind");
    let out = render(&dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--out") && err.contains("is a folder; expected a file name"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing was written beside the folder");
    std::fs::remove_dir_all(&dir).unwrap();
}
