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
