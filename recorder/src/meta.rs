//! The two metadata records of the layout: `slhap.demonstration` (what the recording is,
//! written first so a truncated file keeps it) and `slhap.recording` (whether the writer
//! finished completely or partially, and how many messages it wrote, written last).

use crate::layout::{LAYOUT_VERSION, meta_keys as k, recording_keys as rk};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use slhap_sim::demonstration::{DemoMeta, NoiseParams, RecordKind};
use slhap_sim::task::PrimitiveCall;
use std::collections::BTreeMap;

/// How a recording ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordingStatus {
    /// `finish()`: everything the producer meant to record is there.
    Complete,
    /// `finish_partial()`: finished early (e.g. Ctrl-C) with what was complete.
    Partial {
        /// Why, as given to `finish_partial`.
        reason: String,
    },
    /// No `slhap.recording` record: the writer never finished (a crash, or a cut file).
    Unfinished,
}

/// Messages written per topic.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TopicCounts {
    /// `/tf` messages (motion-capture frames).
    pub frames: u64,
    /// `/narration` messages (and as many `/narration/log`).
    pub utterances: u64,
    /// `/ground_truth/primitives` messages.
    pub spans: u64,
    /// `/snapshots` messages.
    pub snapshots: u64,
    /// `/youbot/joint_states` messages.
    pub joint_states: u64,
}

/// What the `slhap.demonstration` record holds besides the data-model metadata.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DemoRecord {
    pub(crate) meta: DemoMeta,
    pub(crate) frame_names: Vec<String>,
    pub(crate) scene_file: String,
    pub(crate) urdf_file: Option<String>,
}

fn json<T: Serialize>(key: &str, v: &T) -> Result<String, String> {
    serde_json::to_string(v).map_err(|e| format!("metadata `{key}`: {e}"))
}

fn check_finite(key: &str, named: &[(&str, f64)]) -> Result<(), String> {
    match named.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, v)) => Err(format!("metadata `{key}`: {name} is {v}, but JSON numbers must be finite")),
        None => Ok(()),
    }
}

fn kind_name(kind: RecordKind) -> &'static str {
    match kind {
        RecordKind::Demonstration => "demonstration",
        RecordKind::Moves => "moves",
        RecordKind::Episode => "episode",
    }
}

/// The `slhap.demonstration` key-value map.
pub(crate) fn demo_metadata(
    meta: &DemoMeta,
    frame_names: &[String],
    scene_file: &str,
    urdf_file: Option<&str>,
) -> Result<BTreeMap<String, String>, String> {
    let style: Vec<(&str, f64)> = meta.user_style.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    check_finite(k::USER_STYLE, &style)?;
    let n = &meta.noise;
    check_finite(
        k::NOISE,
        &[
            ("position_sd", n.position_sd),
            ("rotation_sd", n.rotation_sd),
            ("drop_probability", n.drop_probability),
            ("rate_hz", n.rate_hz),
            ("narration_jitter", n.narration_jitter),
            ("drift_sd", n.drift_sd),
            ("drift_time", n.drift_time),
            ("occlusions_per_minute", n.occlusions_per_minute),
            ("outlier_probability", n.outlier_probability),
            ("misnarration_rate", n.misnarration_rate),
        ],
    )?;
    let mut m = BTreeMap::new();
    m.insert(k::LAYOUT.to_string(), LAYOUT_VERSION.to_string());
    m.insert(k::KIND.to_string(), kind_name(meta.kind).to_string());
    m.insert(k::PLAN.to_string(), meta.plan.clone());
    m.insert(k::STEPS.to_string(), json(k::STEPS, &meta.steps)?);
    m.insert(k::USER.to_string(), meta.user.clone());
    m.insert(k::USER_STYLE.to_string(), json(k::USER_STYLE, &meta.user_style)?);
    m.insert(k::SEED.to_string(), meta.seed.to_string());
    m.insert(k::NOISE.to_string(), json(k::NOISE, &meta.noise)?);
    m.insert(k::SCENE.to_string(), meta.scene.clone());
    m.insert(k::GENERATOR.to_string(), meta.generator.clone());
    m.insert(k::FRAME_NAMES.to_string(), json(k::FRAME_NAMES, &frame_names)?);
    m.insert(k::EXTRA.to_string(), json(k::EXTRA, &meta.extra)?);
    m.insert(k::SCENE_FILE.to_string(), scene_file.to_string());
    if let Some(u) = urdf_file {
        m.insert(k::URDF_FILE.to_string(), u.to_string());
    }
    Ok(m)
}

/// A problem with one key of a metadata record: (key, what is wrong).
pub(crate) type KeyProblem = (String, String);

fn get<'a>(m: &'a BTreeMap<String, String>, key: &str) -> Result<&'a str, KeyProblem> {
    m.get(key).map(String::as_str).ok_or_else(|| (key.to_string(), "is missing".to_string()))
}

fn get_json<T: DeserializeOwned>(m: &BTreeMap<String, String>, key: &str, expected: &str) -> Result<T, KeyProblem> {
    let text = get(m, key)?;
    serde_json::from_str(text).map_err(|e| (key.to_string(), format!("is not {expected}: {e}")))
}

/// Parses a `slhap.demonstration` key-value map.
pub(crate) fn parse_demo_metadata(m: &BTreeMap<String, String>) -> Result<DemoRecord, KeyProblem> {
    let layout = get(m, k::LAYOUT)?;
    if layout != LAYOUT_VERSION {
        return Err((k::LAYOUT.to_string(), format!("is `{layout}`, this reader reads `{LAYOUT_VERSION}`")));
    }
    let kind = match get(m, k::KIND)? {
        "demonstration" => RecordKind::Demonstration,
        "moves" => RecordKind::Moves,
        "episode" => RecordKind::Episode,
        other => {
            return Err((k::KIND.to_string(), format!("is `{other}`, expected demonstration, moves or episode")));
        }
    };
    let seed_text = get(m, k::SEED)?;
    let seed = seed_text.parse::<u64>().map_err(|_| (k::SEED.to_string(), format!("is `{seed_text}`, not a decimal u64")))?;
    let steps: Vec<PrimitiveCall> = get_json(m, k::STEPS, "a JSON list of {primitive, target, reference}")?;
    let user_style: BTreeMap<String, f64> = get_json(m, k::USER_STYLE, "a JSON object of numbers")?;
    let noise: NoiseParams = get_json(m, k::NOISE, "a JSON noise object")?;
    let frame_names: Vec<String> = get_json(m, k::FRAME_NAMES, "a JSON list of strings")?;
    let extra: BTreeMap<String, String> = get_json(m, k::EXTRA, "a JSON object of strings")?;
    let meta = DemoMeta {
        kind,
        plan: get(m, k::PLAN)?.to_string(),
        steps,
        user: get(m, k::USER)?.to_string(),
        user_style,
        seed,
        noise,
        scene: get(m, k::SCENE)?.to_string(),
        generator: get(m, k::GENERATOR)?.to_string(),
        extra,
    };
    for (i, a) in frame_names.iter().enumerate() {
        if frame_names[..i].contains(a) {
            return Err((k::FRAME_NAMES.to_string(), format!("names `{a}` twice")));
        }
    }
    Ok(DemoRecord { meta, frame_names, scene_file: get(m, k::SCENE_FILE)?.to_string(), urdf_file: m.get(k::URDF_FILE).cloned() })
}

/// The `slhap.recording` key-value map.
pub(crate) fn recording_metadata(status: &RecordingStatus, counts: &TopicCounts) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    match status {
        RecordingStatus::Complete => {
            m.insert(rk::STATUS.to_string(), "complete".to_string());
        }
        RecordingStatus::Partial { reason } => {
            m.insert(rk::STATUS.to_string(), "partial".to_string());
            m.insert(rk::REASON.to_string(), reason.clone());
        }
        // The writer never writes this status; it is what the absence of the record means.
        RecordingStatus::Unfinished => {
            m.insert(rk::STATUS.to_string(), "unfinished".to_string());
        }
    }
    for (key, n) in [
        (rk::FRAMES, counts.frames),
        (rk::UTTERANCES, counts.utterances),
        (rk::SPANS, counts.spans),
        (rk::SNAPSHOTS, counts.snapshots),
        (rk::JOINT_STATES, counts.joint_states),
    ] {
        m.insert(key.to_string(), n.to_string());
    }
    m
}

/// Parses a `slhap.recording` key-value map.
pub(crate) fn parse_recording_metadata(m: &BTreeMap<String, String>) -> Result<(RecordingStatus, TopicCounts), KeyProblem> {
    let status = match get(m, rk::STATUS)? {
        "complete" => RecordingStatus::Complete,
        "partial" => RecordingStatus::Partial { reason: get(m, rk::REASON)?.to_string() },
        other => {
            return Err((rk::STATUS.to_string(), format!("is `{other}`, expected complete or partial")));
        }
    };
    let count = |key: &str| -> Result<u64, KeyProblem> {
        let text = get(m, key)?;
        text.parse().map_err(|_| (key.to_string(), format!("is `{text}`, not a count")))
    };
    let counts = TopicCounts {
        frames: count(rk::FRAMES)?,
        utterances: count(rk::UTTERANCES)?,
        spans: count(rk::SPANS)?,
        snapshots: count(rk::SNAPSHOTS)?,
        joint_states: count(rk::JOINT_STATES)?,
    };
    Ok((status, counts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use slhap_sim::task::Primitive;

    fn meta() -> DemoMeta {
        DemoMeta {
            kind: RecordKind::Demonstration,
            plan: "main1".into(),
            steps: vec![PrimitiveCall { primitive: Primitive::Unscrew, target: "nut 1".into(), reference: "left hub stud 1".into() }],
            user: "user 3".into(),
            user_style: BTreeMap::from([("speed".to_string(), 1.0 / 3.0), ("pause".to_string(), 0.25)]),
            seed: u64::MAX,
            noise: NoiseParams::default(),
            scene: "tire_mockup".into(),
            generator: "slhap 0.1.0".into(),
            extra: BTreeMap::from([("corrections".to_string(), "2".to_string())]),
        }
    }

    #[test]
    fn demonstration_metadata_round_trips() {
        let names = vec!["hand".to_string(), "nut 1".to_string()];
        let m = demo_metadata(&meta(), &names, "tire_mockup.toml", None).unwrap();
        assert_eq!(m[k::SEED], "18446744073709551615");
        assert_eq!(m[k::KIND], "demonstration");
        assert_eq!(m[k::FRAME_NAMES], r#"["hand","nut 1"]"#);
        assert!(!m.contains_key(k::URDF_FILE));
        let back = parse_demo_metadata(&m).unwrap();
        assert_eq!(back, DemoRecord { meta: meta(), frame_names: names, scene_file: "tire_mockup.toml".into(), urdf_file: None });
    }

    #[test]
    fn bad_metadata_names_the_key() {
        let names = vec!["hand".to_string()];
        let mut m = demo_metadata(&meta(), &names, "s.toml", Some("youbot.urdf")).unwrap();
        m.insert(k::SEED.to_string(), "-1".to_string());
        assert_eq!(parse_demo_metadata(&m).unwrap_err(), (k::SEED.to_string(), "is `-1`, not a decimal u64".to_string()));
        m.remove(k::PLAN);
        m.insert(k::SEED.to_string(), "1".to_string());
        assert_eq!(parse_demo_metadata(&m).unwrap_err(), (k::PLAN.to_string(), "is missing".to_string()));
        let mut bad = meta();
        bad.user_style.insert("speed".into(), f64::NAN);
        assert_eq!(
            demo_metadata(&bad, &names, "s", None).unwrap_err(),
            "metadata `user_style`: speed is NaN, but JSON numbers must be finite"
        );
    }

    #[test]
    fn recording_metadata_round_trips() {
        let counts = TopicCounts { frames: 10, utterances: 2, spans: 2, snapshots: 0, joint_states: 5 };
        for status in [RecordingStatus::Complete, RecordingStatus::Partial { reason: "interrupted (Ctrl-C)".into() }] {
            let m = recording_metadata(&status, &counts);
            assert_eq!(parse_recording_metadata(&m).unwrap(), (status, counts));
        }
    }
}
