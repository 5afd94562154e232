//! Issue 6 acceptance through the command line: `slhap teach` driven
//! through a pseudo-terminal completes a short teaching dialogue (with
//! malformed lines in it) and saves an HTN that `slhap htn show` loads back;
//! `slhap study` reports simulated teachers and supports the hypotheses;
//! `slhap htn learn` from a recording's narration; `slhap htn hddl` and `htn plan` on the
//! taught HTN (the planner itself runs in tests/python/test_htn_plan.py).

use expectrl::{Eof, Expect, Session};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

fn slhap(args: &[&str]) -> (String, String, bool) {
    let out = Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap");
    (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned(), out.status.success())
}

#[test]
fn teach_in_a_terminal_and_load_the_htn_back() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("teach");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("taught.htn.json");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_slhap"));
    cmd.args(["teach", "--out", out.to_str().unwrap()]);
    let mut p = Session::spawn(cmd).expect("spawn slhap teach in a pty");
    p.set_expect_timeout(Some(Duration::from_secs(60)));
    p.expect("Teaching the robot in scene `tire_mockup`").unwrap();
    let mut exchange = |line: &str, reply: &str| {
        p.send_line(line).unwrap();
        p.expect(reply).unwrap_or_else(|e| panic!("{line:?}: expected {reply:?}: {e}"));
    };
    // Malformed lines: an unknown primitive, a missing argument, an object
    // not in the scene. Each gets a message; the dialogue goes on.
    exchange("fly nut 1 to table", "I did not understand \"fly nut 1 to table\"");
    exchange("pick up nut 1", "I did not understand");
    exchange("pick up nut 7 from table", "I did not understand");
    // Fig. 1 of seed 000, shortened: mount the tire, add a nut, repeat.
    exchange("pick up the tire from the table", "Noted");
    exchange("hang the tire on left hub", "Shall I group 'pick up tire' and 'hang'");
    exchange("yes", "What shall I call");
    exchange("put on tire", "OK, \"put on tire\"");
    exchange("pick up nut 1 from table", "Noted");
    exchange("screw nut 1 on left hub stud 1", "Shall I group 'pick up nut' and 'screw'");
    exchange("yes", "What shall I call");
    exchange("add nut", "Shall I repeat 'add nut' on the other studs of left hub");
    exchange("yes", "Starting task add nut");
    exchange("add three nuts", "OK, \"add three nuts\"");
    exchange("show tree", "add three nuts");
    exchange("save", "Saved to");
    p.send_line("quit").unwrap();
    p.expect(Eof).unwrap();
    let (stdout, err, ok) = slhap(&["htn", "show", out.to_str().unwrap(), "--out", dir.join("tree.svg").to_str().unwrap()]);
    assert!(ok, "{err}");
    println!("{stdout}");
    assert!(stdout.contains("scene `tire_mockup`") && stdout.contains("add three nuts"), "{stdout}");
    let svg = std::fs::read_to_string(dir.join("tree.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("add three nuts") && svg.matches("<rect").count() >= 9);
    // A broken HTN file is refused naming it.
    std::fs::write(dir.join("broken.json"), "{\"tasks\": 3}").unwrap();
    let (_, err, ok) = slhap(&["htn", "show", dir.join("broken.json").to_str().unwrap()]);
    assert!(!ok && err.contains("broken.json"), "{err}");
    // The taught command as an HDDL problem in the IPC profile: its one task, with the table
    // the expansion binds; the hang of "put on tire" behind the hub's guard.
    let hddl = dir.join("hddl");
    let file = out.to_str().unwrap();
    let (stdout, err, ok) = slhap(&["htn", "hddl", file, "--task", "add three nuts to the right hub", "--out", hddl.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(stdout.contains("add three nuts (right hub) (6 primitives"), "{stdout}");
    let problem = std::fs::read_to_string(hddl.join("problem.hddl")).unwrap();
    assert!(problem.contains("(t1 (add-three-nuts right-hub table-o))") && !problem.contains("(t2"), "{problem}");
    let domain = std::fs::read_to_string(hddl.join("domain.hddl")).unwrap();
    assert!(domain.contains("(studs-free ?hub-") && !domain.contains("forall"), "{domain}");
    // Bad input names the argument.
    let (_, err, ok) = slhap(&["htn", "hddl", file, "--profile", "strips", "--out", hddl.to_str().unwrap()]);
    assert!(!ok && err.contains("--profile") && err.contains("`ipc` or `full`"), "{err}");
    let (_, err, ok) = slhap(&["htn", "hddl", file, "--task", "add three nuts to the garage", "--out", hddl.to_str().unwrap()]);
    assert!(!ok && err.contains("--task") && err.contains("garage"), "{err}");
    let (_, err, ok) = slhap(&["htn", "plan", file, "--python", "/nonexistent/python", "--out", hddl.to_str().unwrap()]);
    assert!(!ok && err.contains("--python /nonexistent/python"), "{err}");
}

#[test]
fn the_study_reports_simulated_teachers_and_supports_the_hypotheses() {
    let plot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("study_fig3.svg");
    let (stdout, err, ok) = slhap(&["study", "--seed", "4", "--json", "--plot", plot.to_str().unwrap()]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["population"], "simulated teachers");
    assert_eq!(v["teachers"].as_array().unwrap().len(), 32);
    for h in v["hypotheses"].as_array().unwrap() {
        assert_eq!(h["supported"], true, "{h}");
    }
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("simulated teachers") && svg.contains("suggestions accepted"));
    let (stdout, _, ok) = slhap(&["study", "--seed", "4", "--plot", plot.to_str().unwrap()]);
    assert!(ok && stdout.contains("32 simulated teachers") && stdout.contains("H4 supported"), "{stdout}");
    let (_, err, ok) = slhap(&["study", "--teachers", "3"]);
    assert!(!ok && err.contains("--teachers 3"), "{err}");
    // The hypothesis tests need three per condition: five teachers are refused up front.
    let (_, err, ok) = slhap(&["study", "--teachers", "5"]);
    assert!(!ok && err.contains("--teachers 5: expected at least 6"), "{err}");
}

#[test]
fn htn_learned_from_a_recording_narration() {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("htn_user1");
    let _ = std::fs::remove_dir_all(&d);
    let (_, err, ok) = slhap(&["generate", "--plan", "main1", "--users", "1", "--seed", "5", "--out", d.to_str().unwrap()]);
    assert!(ok, "{err}");
    let out = d.join("main1.htn.json");
    let (stdout, err, ok) =
        slhap(&["htn", "learn", "--from", d.join("main1_user1.mcap").to_str().unwrap(), "--out", out.to_str().unwrap(), "--transcript"]);
    assert!(ok, "{err}");
    println!("{stdout}");
    for chunk in ["put on tire", "add nut", "remove nut", "move tire", "take off tire"] {
        assert!(stdout.contains(chunk), "{chunk}: {stdout}");
    }
    let (_, err, ok) = slhap(&["htn", "show", out.to_str().unwrap()]);
    assert!(ok, "{err}");
}
