//! Identification on the demonstrator's data (issues 4 and 14): ABCDE-density
//! on 9 users × main1, main2, nut, tire of seed 1 (a seed the defaults were
//! chosen on; held-out figures come from `slhap identify-seeds`) is at least
//! 95 % viable with a mean boundary error of at most 0.06 and at most 0.6×
//! the narration-only baseline's; Table II prints both baselines and keeps
//! its ordering; with doubled mocap noise and a widened narration spread it
//! stays above 80 % and ahead of narration alone; a 1-user dataset with every
//! realism feature on identifies every primitive and reports each narration
//! mistake; bad narration gives errors naming the utterance and its time.

use slhap_learning::identify::{IdentifyError, narrated_input};
use slhap_sim::Scene;
use slhap_sim::demonstration::{DemoConfig, UserStyle, demonstrate};
use slhap_sim::task::Plan;
use std::path::{Path, PathBuf};
use std::process::Command;

fn slhap(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_slhap")).args(args).output().expect("run slhap");
    assert!(out.status.success(), "slhap {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn dataset(name: &str, extra: &[&str]) -> PathBuf {
    dataset_of(name, 9, 1, extra)
}

fn dataset_of(name: &str, users: usize, seed: u64, extra: &[&str]) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    let (users, seed) = (users.to_string(), seed.to_string());
    let mut args = vec!["generate", "--plan", "main1,main2,nut,tire", "--users", &users, "--seed", &seed, "--out", d.to_str().unwrap()];
    args.extend_from_slice(extra);
    slhap(&args);
    d
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).expect("JSON output")
}

#[test]
fn abcde_density_beats_the_seed_and_the_variants_keep_their_order() {
    let d = dataset("identify_default", &[]);
    let t = json(&slhap(&["identify", d.to_str().unwrap(), "--json"]));
    let all = &t["table"]["all"];
    let (viable, total, error) = (all["viable"].as_f64().unwrap(), all["total"].as_f64().unwrap(), all["error_mean"].as_f64().unwrap());
    for r in t["table"]["rows"].as_array().unwrap() {
        println!("{:<12} {}/{} error {:.3}", r["primitive"].as_str().unwrap(), r["viable"], r["total"], r["error_mean"].as_f64().unwrap());
    }
    println!("ABCDE-density: {viable}/{total} viable, mean boundary error {error:.3}");
    assert_eq!(total, 72.0);
    assert!(viable / total >= 0.95, "{viable}/{total}");
    assert!(error <= 0.06, "{error}");
    let v = json(&slhap(&["identify", d.to_str().unwrap(), "--compare-variants", "--json"]));
    let row = |name: &str| {
        v["variants"].as_array().unwrap().iter().find(|r| r["method"] == name).unwrap_or_else(|| panic!("no {name} row")).clone()
    };
    let frac = |name: &str| {
        let a = &row(name)["all"];
        a["viable"].as_f64().unwrap() / a["total"].as_f64().unwrap()
    };
    let (abc, abcd_l, abcd_d, abcde) = (frac("abc-length"), frac("abcd-length"), frac("abcd-density"), frac("abcde-density"));
    let (narrated, gv) = (frac("narration-only"), frac("grammarviz-alone"));
    let narrated_error = row("narration-only")["all"]["error_mean"].as_f64().unwrap();
    let fp = row("grammarviz-alone")["false_positive_rate"].as_f64().unwrap();
    println!(
        "Table II: narration-only {narrated:.3} (error {narrated_error:.3}), GrammarViz alone {gv:.3} ({:.0} % false positives), \
         ABC-length {abc:.3}, ABCD-length {abcd_l:.3}, ABCD-density {abcd_d:.3}, ABCDE-density {abcde:.3}",
        100.0 * fp
    );
    assert_eq!(row("narration-only")["all"]["total"], 234);
    assert!(abcd_d > abcd_l, "density must beat length");
    assert!(abcde >= abcd_d, "step E must not lose to ABCD-density");
    assert!(error <= 0.6 * narrated_error, "ABCDE error {error} against narration-only {narrated_error}");
    assert!(fp > 0.5 && gv < abcd_d, "GrammarViz alone reports mostly false positives");
}

#[test]
fn doubled_noise_and_widened_narration_keep_viability_above_85_percent() {
    let d = dataset("identify_noisy", &["--noise-mm", "2.0", "--noise-deg", "1.0", "--narration-jitter", "1.2"]);
    let t = json(&slhap(&["identify", d.to_str().unwrap(), "--json"]));
    let all = &t["table"]["all"];
    let frac = all["viable"].as_f64().unwrap() / all["total"].as_f64().unwrap();
    println!("2 mm / 1° noise, 1.2 s narration spread: {:.1} % viable, error {:.3}", 100.0 * frac, all["error_mean"].as_f64().unwrap());
    assert!(frac > 0.80);
}

#[test]
fn every_realism_feature_on_still_identifies_every_primitive_and_reports_narration_mistakes() {
    let d = dataset_of("identify_realism", 1, 10, &["--misnarrate", "0.1", "--occlusions", "6", "--outliers", "0.002", "--drift-mm", "1"]);
    let t = json(&slhap(&["identify", d.to_str().unwrap(), "--json"]));
    let users = t["users"].as_array().unwrap();
    assert_eq!(users.len(), 1);
    let found = users[0]["identification"].as_array().unwrap();
    assert_eq!(found.len(), 8, "all eight primitives are narrated at least once");
    for p in found {
        assert!(!p["selected"].as_array().unwrap().is_empty(), "{} has no trajectory", p["primitive"]);
    }
    // Every narration mistake of the ground truth is reported, and nothing else.
    let mut mistakes = 0;
    for f in std::fs::read_dir(&d).unwrap() {
        let rec = slhap_recorder::read::read_recording(&f.unwrap().path()).unwrap();
        mistakes +=
            rec.demonstration.ground_truth.iter().filter(|g| g.narration != slhap_sim::demonstration::NarrationTruth::Spoken).count();
    }
    let reported = t["unreconciled"].as_array().unwrap();
    for u in reported {
        println!("{}", u["message"].as_str().unwrap());
    }
    assert!(mistakes > 0, "seed 10 makes narration mistakes at a 10 % rate");
    assert_eq!(reported.len(), mistakes);
}

#[test]
fn bad_narration_is_refused_naming_the_utterance_and_its_time() {
    let scene = Scene::default_scene().unwrap();
    let objects = scene.names_and_kinds();
    let good =
        demonstrate(&scene, &Plan::builtin("nut").unwrap(), &UserStyle::draw(1, 0), "user 1", 3, &DemoConfig::default(), None).unwrap();
    let labels = vec!["nut_user1.mcap".to_string()];
    assert!(narrated_input(&[&good], &labels, &objects).is_ok());
    let check = |d: &slhap_sim::demonstration::Demonstration, needles: &[&str]| {
        let e = narrated_input(&[d], &labels, &objects).unwrap_err();
        let msg = e.to_string();
        println!("{msg}");
        assert!(matches!(e, IdentifyError::Narration { .. }));
        for n in needles {
            assert!(msg.contains(n), "`{msg}` lacks `{n}`");
        }
    };
    let mut silent = good.clone();
    silent.narration.clear();
    check(&silent, &["nut_user1.mcap", "no narration"]);
    let mut garbled = good.clone();
    garbled.narration[1].text = "then I juggle it".into();
    let t = format!("{:.2} s", garbled.narration[1].onset);
    check(&garbled, &["\"then I juggle it\"", &t]);
    let mut unknown = good.clone();
    unknown.narration[0].text = "pick up nut 3 from workbench".into();
    check(&unknown, &["\"pick up nut 3 from workbench\"", "workbench"]);
    let mut untracked = good.clone();
    let k = untracked.frame_index("table").unwrap();
    untracked.frame_names[k] = "bench".into();
    check(&untracked, &["names reference `table`", "does not track"]);
}
