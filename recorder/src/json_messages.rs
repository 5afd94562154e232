//! The JSON bodies of slhap's own topics (`/narration`, `/ground_truth/primitives`,
//! `/youbot/joint_states`, `/snapshots`): how a data-model value is encoded (borrowing,
//! into a reused buffer) and decoded back, checked against the layout's rules.

use crate::time::Stamp;
use serde::{Deserialize, Serialize};
use slhap_sim::demonstration::{FeatureSnapshot, JointStateSample, NarrationTruth, PrimitiveSpan, SnapshotPhase, Utterance};
use slhap_sim::task::{Primitive, PrimitiveCall};
use std::collections::BTreeMap;

#[derive(Serialize)]
struct ArgsOut<'a> {
    target: &'a str,
    reference: &'a str,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArgsIn {
    target: String,
    reference: String,
}

#[derive(Serialize)]
struct NarrationOut<'a> {
    timestamp: Stamp,
    utterance: &'a str,
    primitive: &'static str,
    args: ArgsOut<'a>,
    onset: f64,
    duration: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NarrationIn {
    timestamp: Stamp,
    utterance: String,
    primitive: String,
    args: ArgsIn,
    onset: f64,
    duration: f64,
}

#[derive(Serialize)]
struct SpanOut<'a> {
    timestamp: Stamp,
    index: usize,
    primitive: &'static str,
    args: ArgsOut<'a>,
    start: f64,
    end: f64,
    start_band: [f64; 2],
    end_band: [f64; 2],
    essential: [f64; 2],
    corrections: u32,
    transition_start: f64,
    false_starts: u32,
    regrasps: u32,
    hesitations: u32,
    narration: &'a NarrationTruth,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpanIn {
    timestamp: Stamp,
    index: usize,
    primitive: String,
    args: ArgsIn,
    start: f64,
    end: f64,
    start_band: [f64; 2],
    end_band: [f64; 2],
    essential: [f64; 2],
    corrections: u32,
    // Fields added with the realistic demonstrator: absent in older files.
    #[serde(default)]
    transition_start: f64,
    #[serde(default)]
    false_starts: u32,
    #[serde(default)]
    regrasps: u32,
    #[serde(default)]
    hesitations: u32,
    #[serde(default)]
    narration: NarrationTruth,
}

#[derive(Serialize)]
struct JointStateOut<'a> {
    timestamp: Stamp,
    names: &'a [String],
    positions: &'a [f64],
    velocities: &'a [f64],
    efforts: &'a [f64],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointStateIn {
    timestamp: Stamp,
    names: Vec<String>,
    positions: Vec<f64>,
    velocities: Vec<f64>,
    efforts: Vec<f64>,
}

#[derive(Serialize)]
struct SnapshotOut<'a> {
    timestamp: Stamp,
    demo: usize,
    phase: SnapshotPhase,
    features: &'a BTreeMap<String, Option<f64>>,
    labels: &'a BTreeMap<String, String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SnapshotIn {
    timestamp: Stamp,
    demo: usize,
    phase: SnapshotPhase,
    features: BTreeMap<String, Option<f64>>,
    /// Absent in files written before labels existed.
    #[serde(default)]
    labels: BTreeMap<String, String>,
}

/// Fails with a message naming `field` unless `v` is finite (JSON has no NaN or infinity:
/// serde_json would write `null` and the value would come back as something else).
fn finite(field: &str, v: f64) -> Result<(), String> {
    if v.is_finite() { Ok(()) } else { Err(format!("{field} is {v}, but JSON numbers must be finite")) }
}

fn finite_all(field: &str, vs: &[f64]) -> Result<(), String> {
    vs.iter().enumerate().try_for_each(|(i, v)| finite(&format!("{field}[{i}]"), *v))
}

fn primitive_named(name: &str) -> Result<Primitive, String> {
    Primitive::ALL.into_iter().find(|p| p.name() == name).ok_or_else(|| format!("unknown primitive \"{name}\""))
}

fn check_stamp(stamp: Stamp, log_time: u64) -> Result<(), String> {
    match stamp.to_nanos() {
        Some(ns) if ns == log_time => Ok(()),
        Some(ns) => Err(format!("timestamp field is {ns} ns but the log time is {log_time} ns")),
        None => Err(format!("timestamp nsec {} is out of range", stamp.nsec)),
    }
}

fn to_buf<T: Serialize>(buf: &mut Vec<u8>, v: &T) -> Result<(), String> {
    buf.clear();
    serde_json::to_writer(&mut *buf, v).map_err(|e| e.to_string())
}

fn parse<'a, T: Deserialize<'a>>(data: &'a [u8]) -> Result<T, String> {
    serde_json::from_slice(data).map_err(|e| format!("invalid JSON for the registered schema: {e}"))
}

/// Encodes an utterance as `slhap.Narration` into `buf` (cleared first).
pub(crate) fn encode_narration(buf: &mut Vec<u8>, u: &Utterance, log_time: u64) -> Result<(), String> {
    finite("onset", u.onset)?;
    finite("duration", u.duration)?;
    if u.duration < 0.0 {
        return Err(format!("duration is {} s, but it cannot be negative", u.duration));
    }
    let msg = NarrationOut {
        timestamp: Stamp::from_nanos(log_time),
        utterance: &u.text,
        primitive: u.call.primitive.name(),
        args: ArgsOut { target: &u.call.target, reference: &u.call.reference },
        onset: u.onset,
        duration: u.duration,
    };
    to_buf(buf, &msg)
}

/// Decodes a `slhap.Narration` message logged at `log_time`.
pub(crate) fn decode_narration(data: &[u8], log_time: u64) -> Result<Utterance, String> {
    let m: NarrationIn = parse(data)?;
    check_stamp(m.timestamp, log_time)?;
    Ok(Utterance {
        text: m.utterance,
        call: PrimitiveCall { primitive: primitive_named(&m.primitive)?, target: m.args.target, reference: m.args.reference },
        onset: m.onset,
        duration: m.duration,
    })
}

/// Encodes a ground-truth span as `slhap.PrimitiveSpan` into `buf` (cleared first).
pub(crate) fn encode_span(buf: &mut Vec<u8>, s: &PrimitiveSpan, log_time: u64) -> Result<(), String> {
    finite("start", s.start)?;
    finite("end", s.end)?;
    finite_all("start_band", &s.start_band)?;
    finite_all("end_band", &s.end_band)?;
    finite_all("essential", &s.essential)?;
    finite("transition_start", s.transition_start)?;
    let msg = SpanOut {
        timestamp: Stamp::from_nanos(log_time),
        index: s.index,
        primitive: s.call.primitive.name(),
        args: ArgsOut { target: &s.call.target, reference: &s.call.reference },
        start: s.start,
        end: s.end,
        start_band: s.start_band,
        end_band: s.end_band,
        essential: s.essential,
        corrections: s.corrections,
        transition_start: s.transition_start,
        false_starts: s.false_starts,
        regrasps: s.regrasps,
        hesitations: s.hesitations,
        narration: &s.narration,
    };
    to_buf(buf, &msg)
}

/// Decodes a `slhap.PrimitiveSpan` message logged at `log_time`.
pub(crate) fn decode_span(data: &[u8], log_time: u64) -> Result<PrimitiveSpan, String> {
    let m: SpanIn = parse(data)?;
    check_stamp(m.timestamp, log_time)?;
    Ok(PrimitiveSpan {
        index: m.index,
        call: PrimitiveCall { primitive: primitive_named(&m.primitive)?, target: m.args.target, reference: m.args.reference },
        start: m.start,
        end: m.end,
        start_band: m.start_band,
        end_band: m.end_band,
        essential: m.essential,
        corrections: m.corrections,
        transition_start: m.transition_start,
        false_starts: m.false_starts,
        regrasps: m.regrasps,
        hesitations: m.hesitations,
        narration: m.narration,
    })
}

/// Encodes a joint-state sample as `slhap.JointState` into `buf` (cleared first).
pub(crate) fn encode_joint_state(buf: &mut Vec<u8>, j: &JointStateSample, log_time: u64) -> Result<(), String> {
    let n = j.names.len();
    for (field, len) in [("positions", j.positions.len()), ("velocities", j.velocities.len()), ("efforts", j.efforts.len())] {
        if len != n {
            return Err(format!("{field} has {len} entries but names has {n}"));
        }
    }
    finite_all("positions", &j.positions)?;
    finite_all("velocities", &j.velocities)?;
    finite_all("efforts", &j.efforts)?;
    let msg = JointStateOut {
        timestamp: Stamp::from_nanos(log_time),
        names: &j.names,
        positions: &j.positions,
        velocities: &j.velocities,
        efforts: &j.efforts,
    };
    to_buf(buf, &msg)
}

/// Decodes a `slhap.JointState` message logged at `log_time`; its time is the log time.
pub(crate) fn decode_joint_state(data: &[u8], log_time: u64) -> Result<JointStateSample, String> {
    let m: JointStateIn = parse(data)?;
    check_stamp(m.timestamp, log_time)?;
    let n = m.names.len();
    for (field, len) in [("positions", m.positions.len()), ("velocities", m.velocities.len()), ("efforts", m.efforts.len())] {
        if len != n {
            return Err(format!("{field} has {len} entries but names has {n}"));
        }
    }
    Ok(JointStateSample {
        time: crate::time::nanos_to_seconds(log_time),
        names: m.names,
        positions: m.positions,
        velocities: m.velocities,
        efforts: m.efforts,
    })
}

/// Encodes a feature snapshot as `slhap.FeatureSnapshot` into `buf` (cleared first).
pub(crate) fn encode_snapshot(buf: &mut Vec<u8>, s: &FeatureSnapshot, log_time: u64) -> Result<(), String> {
    for (name, v) in &s.features {
        if let Some(v) = v {
            finite(&format!("feature {name}"), *v)?;
        }
    }
    let msg =
        SnapshotOut { timestamp: Stamp::from_nanos(log_time), demo: s.demo, phase: s.phase, features: &s.features, labels: &s.labels };
    to_buf(buf, &msg)
}

/// Decodes a `slhap.FeatureSnapshot` message logged at `log_time`; its time is the log time.
pub(crate) fn decode_snapshot(data: &[u8], log_time: u64) -> Result<FeatureSnapshot, String> {
    let m: SnapshotIn = parse(data)?;
    check_stamp(m.timestamp, log_time)?;
    Ok(FeatureSnapshot {
        demo: m.demo,
        phase: m.phase,
        time: crate::time::nanos_to_seconds(log_time),
        features: m.features,
        labels: m.labels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn call() -> PrimitiveCall {
        PrimitiveCall { primitive: Primitive::Screw, target: "nut 1".into(), reference: "left hub stud 2".into() }
    }

    #[test]
    fn narration_round_trips_with_awkward_floats() {
        let u = Utterance { text: "Screw nut 1 on left hub stud 2".into(), call: call(), onset: 0.1 + 0.2, duration: 1.0 / 3.0 };
        let mut buf = Vec::new();
        encode_narration(&mut buf, &u, 300_000_000).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&buf).unwrap();
        assert_eq!(v["primitive"], "Screw");
        assert_eq!(v["args"]["reference"], "left hub stud 2");
        assert_eq!(v["timestamp"]["nsec"], 300_000_000);
        assert_eq!(decode_narration(&buf, 300_000_000).unwrap(), u);
        let err = decode_narration(&buf, 300_000_001).unwrap_err();
        assert!(err.contains("log time is 300000001"), "{err}");
    }

    #[test]
    fn span_and_snapshot_round_trip() {
        let s = PrimitiveSpan {
            index: 3,
            call: call(),
            start: 1.25,
            end: 4.5,
            start_band: [1.0, 1.5],
            end_band: [4.25, 4.75],
            essential: [2.0, 3.0],
            corrections: 2,
            transition_start: 0.5,
            false_starts: 1,
            regrasps: 0,
            hesitations: 2,
            narration: NarrationTruth::WrongReference { said: "right hub stud 1".into() },
        };
        let mut buf = Vec::new();
        encode_span(&mut buf, &s, 1_250_000_000).unwrap();
        assert_eq!(decode_span(&buf, 1_250_000_000).unwrap(), s);
        // A span written before these fields existed still reads.
        let old = br#"{"timestamp":{"sec":1,"nsec":250000000},"index":3,"primitive":"Screw","args":{"target":"nut 1","reference":"left hub stud 2"},"start":1.25,"end":4.5,"start_band":[1.0,1.5],"end_band":[4.25,4.75],"essential":[2.0,3.0],"corrections":2}"#;
        let read = decode_span(old, 1_250_000_000).unwrap();
        assert_eq!((read.false_starts, &read.narration), (0, &NarrationTruth::Spoken));
        let s = PrimitiveSpan { narration: NarrationTruth::Skipped, ..s };
        let mut buf = Vec::new();
        encode_span(&mut buf, &s, 1_250_000_000).unwrap();
        assert_eq!(decode_span(&buf, 1_250_000_000).unwrap(), s);

        let features = BTreeMap::from([("arm_joint_1".to_string(), Some(0.5)), ("nut_1_x".to_string(), None)]);
        let labels = BTreeMap::from([("state".to_string(), "final".to_string())]);
        let snap = FeatureSnapshot { demo: 4, phase: SnapshotPhase::End, time: 2.5, features, labels };
        encode_snapshot(&mut buf, &snap, 2_500_000_000).unwrap();
        assert!(std::str::from_utf8(&buf).unwrap().contains("\"nut_1_x\":null"));
        assert_eq!(decode_snapshot(&buf, 2_500_000_000).unwrap(), snap);
    }

    #[test]
    fn bad_values_are_named() {
        let j = JointStateSample {
            time: 0.0,
            names: vec!["a".into(), "b".into()],
            positions: vec![0.0, 1.0],
            velocities: vec![0.0],
            efforts: vec![0.0, 0.0],
        };
        let mut buf = Vec::new();
        assert_eq!(encode_joint_state(&mut buf, &j, 0).unwrap_err(), "velocities has 1 entries but names has 2");
        let j = JointStateSample { velocities: vec![0.0, f64::INFINITY], ..j };
        assert_eq!(encode_joint_state(&mut buf, &j, 0).unwrap_err(), "velocities[1] is inf, but JSON numbers must be finite");
        let err = decode_narration(br#"{"timestamp":{"sec":0,"nsec":0},"utterance":"x","primitive":"Jump","args":{"target":"a","reference":"b"},"onset":0,"duration":1}"#, 0).unwrap_err();
        assert_eq!(err, "unknown primitive \"Jump\"");
        let err = decode_snapshot(br#"{"timestamp":{"sec":0,"nsec":0},"demo":0,"phase":"start","features":{},"extra":1}"#, 0).unwrap_err();
        assert!(err.contains("unknown field `extra`"), "{err}");
    }
}
