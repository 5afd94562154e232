//! Import of the original teleoperation recorder's snapshots: two JSON files (initial and
//! final states), each a list with one object per demonstration mapping feature names
//! (`<frame>_x/_y/_z/_ox/_oy/_oz/_ow`, `arm_joint_1..5`) to numbers. A value that is
//! `null` or absent (a lost marker) becomes `None` and is listed in the report.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use slhap_sim::demonstration::{DemoMeta, Demonstration, FeatureSnapshot, NoiseParams, RecordKind, SnapshotPhase};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Suffixes of pose features, in the original recorder's order.
pub const POSE_SUFFIXES: [&str; 7] = ["_x", "_y", "_z", "_ox", "_oy", "_oz", "_ow"];
/// Prefix of arm joint features (`arm_joint_1` .. `arm_joint_5`).
pub const ARM_JOINT_PREFIX: &str = "arm_joint_";
/// Time (s) of demonstration `i`'s start snapshot is `i * SNAPSHOT_SPACING`; its end
/// snapshot comes half a spacing later (the original files carry no times).
pub const SNAPSHOT_SPACING: f64 = 2.0;

/// One of the two input files: its name (for errors and the report) and its text.
#[derive(Debug, Clone, Copy)]
pub struct SnapshotJson<'a> {
    /// File name.
    pub name: &'a str,
    /// File contents.
    pub text: &'a str,
}

/// How a value was lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lost {
    /// The feature is there with the value `null`.
    Null,
    /// The feature is absent from this demonstration's object (other objects have it).
    Missing,
}

/// One value that was not a number.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct MissingValue {
    /// Demonstration index (position in the lists, from 0).
    pub demo: usize,
    /// Start (initial file) or end (final file).
    pub phase: SnapshotPhase,
    /// Feature name.
    pub feature: String,
    /// Null or absent.
    pub lost: Lost,
}

impl std::fmt::Display for MissingValue {
    /// `demonstration 0, start: box_y is null` (or `... is missing`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let phase = match self.phase {
            SnapshotPhase::Start => "start",
            SnapshotPhase::End => "end",
        };
        let lost = match self.lost {
            Lost::Null => "null",
            Lost::Missing => "missing",
        };
        write!(f, "demonstration {}, {phase}: {} is {lost}", self.demo, self.feature)
    }
}

/// What the import found.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ImportReport {
    /// Demonstrations imported.
    pub demos: usize,
    /// Every feature name seen in either file, sorted; every snapshot has all of them.
    pub features: Vec<String>,
    /// Frames with pose features (`<frame>` of `<frame>_x`, ...), sorted.
    pub frames: Vec<String>,
    /// Feature names that are neither pose features nor arm joints (kept as they are).
    pub unrecognised: Vec<String>,
    /// Non-numeric fields seen (kept as each snapshot's labels), sorted.
    pub labels: Vec<String>,
    /// Every value that was null or absent, by demonstration, phase and feature.
    pub missing: Vec<MissingValue>,
}

/// Why the snapshot files cannot be imported.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// A file could not be read.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file is not JSON.
    #[error("{file}: not valid JSON: {problem}")]
    InvalidJson {
        /// The file.
        file: String,
        /// The parser's message (with line and column).
        problem: String,
    },
    /// A file's top level is not a list.
    #[error("{file}: expected a JSON list with one object per demonstration, found {found}")]
    NotAList {
        /// The file.
        file: String,
        /// What it is instead.
        found: &'static str,
    },
    /// An element of a list is not an object.
    #[error("{file}: demonstration {demo} is {found}, expected an object mapping feature names to numbers")]
    NotAnObject {
        /// The file.
        file: String,
        /// Position in the list.
        demo: usize,
        /// What it is instead.
        found: &'static str,
    },
    /// A feature's value is neither a number nor null.
    #[error("{file}: demonstration {demo}, feature `{feature}` is {found}, expected a number or null")]
    NotANumber {
        /// The file.
        file: String,
        /// Position in the list.
        demo: usize,
        /// The feature.
        feature: String,
        /// What it is instead.
        found: &'static str,
    },
    /// A frame's orientation quaternion is not a unit quaternion.
    #[error(
        "{file}: demonstration {demo}, frame `{frame}`: the quaternion ({frame}_ox, _oy, _oz, _ow) has norm {norm}; expected a unit quaternion (norm 1 within {})",
        slhap_sim::demonstration::QUATERNION_NORM_TOLERANCE
    )]
    BadQuaternion {
        /// The file.
        file: String,
        /// Position in the list.
        demo: usize,
        /// The frame.
        frame: String,
        /// The norm found.
        norm: f64,
    },
    /// A snapshot's `state` label contradicts its file.
    #[error("{file}: demonstration {demo}, field `state` is \"{found}\", expected {expected} in this file")]
    WrongState {
        /// The file.
        file: String,
        /// Position in the list.
        demo: usize,
        /// The label found.
        found: String,
        /// The labels this file's snapshots may carry.
        expected: String,
    },
    /// The lists have different lengths.
    #[error(
        "{initial} has {initial_len} demonstrations but {final_file} has {final_len}; each demonstration needs an initial and a final state"
    )]
    LengthMismatch {
        /// The initial-states file.
        initial: String,
        /// Its length.
        initial_len: usize,
        /// The final-states file.
        final_file: String,
        /// Its length.
        final_len: usize,
    },
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// The frame of a pose feature (`left_hub_x` -> `left_hub`), if it is one.
pub fn pose_frame(feature: &str) -> Option<&str> {
    POSE_SUFFIXES.iter().find_map(|s| feature.strip_suffix(s)).filter(|f| !f.is_empty())
}

/// Whether `feature` is an arm joint (`arm_joint_` followed by digits).
pub fn is_arm_joint(feature: &str) -> bool {
    feature.strip_prefix(ARM_JOINT_PREFIX).is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

/// One demonstration of a file: its numeric features (None for null) and its other fields.
#[derive(Default)]
struct Parsed {
    features: BTreeMap<String, Option<f64>>,
    labels: BTreeMap<String, String>,
}

/// Whether `feature` belongs to a numeric family: a pose value or an arm joint.
fn is_numeric_family(feature: &str) -> bool {
    pose_frame(feature).is_some() || is_arm_joint(feature)
}

/// One file's demonstrations. A non-numeric value is kept as a label (a string as it is,
/// a boolean, list or object as its JSON text) unless its field is a pose value or an arm
/// joint, which must be a number or null.
fn parse_file(file: &SnapshotJson<'_>) -> Result<Vec<Parsed>, ImportError> {
    // A byte-order mark (files saved by some Windows editors) is not part of the JSON.
    let text = file.text.strip_prefix('\u{feff}').unwrap_or(file.text);
    let v: Value = serde_json::from_str(text).map_err(|e| ImportError::InvalidJson { file: file.name.into(), problem: e.to_string() })?;
    let Value::Array(items) = v else {
        return Err(ImportError::NotAList { file: file.name.into(), found: kind_of(&v) });
    };
    let mut demos = Vec::with_capacity(items.len());
    for (demo, item) in items.into_iter().enumerate() {
        let Value::Object(map) = item else {
            return Err(ImportError::NotAnObject { file: file.name.into(), demo, found: kind_of(&item) });
        };
        let mut parsed = Parsed::default();
        for (feature, value) in map {
            match value {
                Value::Null => {
                    parsed.features.insert(feature, None);
                }
                // True invariant: without serde_json's arbitrary_precision every JSON number
                // is representable as an f64.
                Value::Number(n) => {
                    parsed.features.insert(feature, Some(n.as_f64().expect("a JSON number is an f64")));
                }
                other if is_numeric_family(&feature) => {
                    return Err(ImportError::NotANumber { file: file.name.into(), demo, feature, found: kind_of(&other) });
                }
                Value::String(text) => {
                    parsed.labels.insert(feature, text);
                }
                other => {
                    parsed.labels.insert(feature, other.to_string());
                }
            }
        }
        demos.push(parsed);
    }
    Ok(demos)
}

/// The label a snapshot's `state` field may carry in each file.
const STATE_LABELS: [(SnapshotPhase, &[&str]); 2] =
    [(SnapshotPhase::Start, &["initial", "start"]), (SnapshotPhase::End, &["final", "end"])];

/// Refuses a `state` label that contradicts its file (a final state in the initial file),
/// and a field that is a number in some snapshot and text in another.
fn check_labels(file: &str, phase: SnapshotPhase, demos: &[Parsed], numeric: &BTreeSet<&str>) -> Result<(), ImportError> {
    let expected = STATE_LABELS.iter().find(|(p, _)| *p == phase).map_or(&[][..], |(_, l)| *l);
    for (demo, d) in demos.iter().enumerate() {
        if let Some(found) = d.labels.get("state")
            && !expected.iter().any(|e| e.eq_ignore_ascii_case(found.trim()))
        {
            return Err(ImportError::WrongState { file: file.into(), demo, found: found.clone(), expected: expected.join(" or ") });
        }
        if let Some(feature) = d.labels.keys().find(|k| numeric.contains(k.as_str())) {
            return Err(ImportError::NotANumber { file: file.into(), demo, feature: feature.clone(), found: "text" });
        }
    }
    Ok(())
}

/// Refuses a frame whose four quaternion values are all present and do not make a unit
/// quaternion (a lost value is reported as missing, not checked).
fn check_quaternions(file: &str, demos: &[Parsed]) -> Result<(), ImportError> {
    for (demo, features) in demos.iter().map(|d| &d.features).enumerate() {
        for frame in features.keys().filter_map(|f| f.strip_suffix("_ow")).filter(|f| !f.is_empty()) {
            let q: Option<Vec<f64>> =
                ["_ox", "_oy", "_oz", "_ow"].iter().map(|s| features.get(&format!("{frame}{s}")).copied().flatten()).collect();
            let Some(q) = q else { continue };
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !((norm - 1.0).abs() <= slhap_sim::demonstration::QUATERNION_NORM_TOLERANCE) {
                return Err(ImportError::BadQuaternion { file: file.into(), demo, frame: frame.into(), norm });
            }
        }
    }
    Ok(())
}

/// Imports the initial and final states as one move-demonstration recording (kind
/// `Moves`, start and end snapshots per demonstration) and reports every lost value.
pub fn import_snapshots(initial: &SnapshotJson<'_>, final_states: &SnapshotJson<'_>) -> Result<(Demonstration, ImportReport), ImportError> {
    let starts = parse_file(initial)?;
    let ends = parse_file(final_states)?;
    check_quaternions(initial.name, &starts)?;
    check_quaternions(final_states.name, &ends)?;
    let numeric: BTreeSet<&str> = starts.iter().chain(&ends).flat_map(|d| d.features.keys()).map(String::as_str).collect();
    check_labels(initial.name, SnapshotPhase::Start, &starts, &numeric)?;
    check_labels(final_states.name, SnapshotPhase::End, &ends, &numeric)?;
    if starts.len() != ends.len() {
        return Err(ImportError::LengthMismatch {
            initial: initial.name.into(),
            initial_len: starts.len(),
            final_file: final_states.name.into(),
            final_len: ends.len(),
        });
    }
    let features: BTreeSet<&String> = starts.iter().chain(&ends).flat_map(|d| d.features.keys()).collect();
    let labels: BTreeSet<&String> = starts.iter().chain(&ends).flat_map(|d| d.labels.keys()).collect();
    let mut missing = Vec::new();
    let mut snapshots = Vec::with_capacity(2 * starts.len());
    for (demo, (start, end)) in starts.iter().zip(&ends).enumerate() {
        for (phase, values, offset) in [(SnapshotPhase::Start, start, 0.0), (SnapshotPhase::End, end, 0.5)] {
            let mut snapshot = BTreeMap::new();
            for &feature in &features {
                let value = match values.features.get(feature) {
                    Some(Some(v)) => Some(*v),
                    Some(None) => {
                        missing.push(MissingValue { demo, phase, feature: feature.clone(), lost: Lost::Null });
                        None
                    }
                    None => {
                        missing.push(MissingValue { demo, phase, feature: feature.clone(), lost: Lost::Missing });
                        None
                    }
                };
                snapshot.insert(feature.clone(), value);
            }
            snapshots.push(FeatureSnapshot {
                demo,
                phase,
                time: (demo as f64 + offset) * SNAPSHOT_SPACING,
                features: snapshot,
                labels: values.labels.clone(),
            });
        }
    }
    let frames: BTreeSet<&str> = features.iter().filter_map(|f| pose_frame(f)).collect();
    let unrecognised: Vec<String> =
        features.iter().filter(|f| pose_frame(f).is_none() && !is_arm_joint(f)).map(|f| f.to_string()).collect();
    let report = ImportReport {
        demos: starts.len(),
        features: features.iter().map(|f| f.to_string()).collect(),
        frames: frames.iter().map(|f| f.to_string()).collect(),
        unrecognised,
        labels: labels.iter().map(|f| f.to_string()).collect(),
        missing,
    };
    let extra = BTreeMap::from([
        ("initial_file".to_string(), initial.name.to_string()),
        ("final_file".to_string(), final_states.name.to_string()),
        ("missing_values".to_string(), report.missing.len().to_string()),
    ]);
    let meta = DemoMeta {
        kind: RecordKind::Moves,
        plan: "moves:imported".into(),
        steps: Vec::new(),
        user: "teleoperation".into(),
        user_style: BTreeMap::new(),
        seed: 0,
        // Real data: no synthetic noise was added.
        noise: NoiseParams::none(0.0),
        scene: String::new(),
        generator: format!("slhap-recorder {} import-snapshots", env!("CARGO_PKG_VERSION")),
        extra,
    };
    let demo = Demonstration {
        meta,
        frame_names: Vec::new(),
        frames: Vec::new(),
        narration: Vec::new(),
        ground_truth: Vec::new(),
        snapshots,
        joint_states: Vec::new(),
        visuals: Vec::new(),
        scene_file: (String::new(), String::new()),
        urdf_file: None,
    };
    Ok((demo, report))
}

/// [`import_snapshots`] on two files.
pub fn import_snapshot_files(
    initial: impl AsRef<Path>,
    final_states: impl AsRef<Path>,
) -> Result<(Demonstration, ImportReport), ImportError> {
    let read = |p: &Path| {
        let name = p.display().to_string();
        std::fs::read_to_string(p).map(|text| (name.clone(), text)).map_err(|source| ImportError::Io { file: name, source })
    };
    let (a_name, a_text) = read(initial.as_ref())?;
    let (b_name, b_text) = read(final_states.as_ref())?;
    import_snapshots(&SnapshotJson { name: &a_name, text: &a_text }, &SnapshotJson { name: &b_name, text: &b_text })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file<'a>(name: &'a str, text: &'a str) -> SnapshotJson<'a> {
        SnapshotJson { name, text }
    }

    #[test]
    fn feature_names_are_classified() {
        assert_eq!(pose_frame("left_hub_stud_1_ox"), Some("left_hub_stud_1"));
        assert_eq!(pose_frame("base_link_z"), Some("base_link"));
        assert_eq!(pose_frame("_x"), None);
        assert_eq!(pose_frame("arm_joint_3"), None);
        assert!(is_arm_joint("arm_joint_3"));
        assert!(!is_arm_joint("arm_joint_"));
        assert!(!is_arm_joint("arm_joint_x"));
    }

    #[test]
    fn errors_name_the_file_demo_and_feature() {
        let ok = file("final.json", "[{}]");
        let e = import_snapshots(&file("initial.json", "{\"a\": 1}"), &ok).unwrap_err();
        assert_eq!(e.to_string(), "initial.json: expected a JSON list with one object per demonstration, found an object");
        let e = import_snapshots(&file("initial.json", "[{}, 3]"), &ok).unwrap_err();
        assert_eq!(e.to_string(), "initial.json: demonstration 1 is a number, expected an object mapping feature names to numbers");
        let e = import_snapshots(&file("initial.json", "[{}]"), &file("final.json", "[{\"box_x\": \"0.3\"}]")).unwrap_err();
        assert_eq!(e.to_string(), "final.json: demonstration 0, feature `box_x` is a string, expected a number or null");
        let e = import_snapshots(&file("initial.json", "[{}, {}]"), &ok).unwrap_err();
        assert_eq!(
            e.to_string(),
            "initial.json has 2 demonstrations but final.json has 1; each demonstration needs an initial and a final state"
        );
        let e = import_snapshots(&file("initial.json", "[{"), &ok).unwrap_err();
        assert!(e.to_string().starts_with("initial.json: not valid JSON: "), "{e}");
    }
}
