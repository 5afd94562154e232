//! Feature snapshots as the original teleoperation recorder named them, and reading frame poses from them.

use std::collections::BTreeMap;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::relevance::error::{RelevanceError, Result};
pub use crate::relevance::snapshot_ref::{Phase, SnapshotRef};

/// One recorded state of the world: feature name to value, `None` (JSON null) for a lost marker.
///
/// Keys follow the original recorder: `<frame>_x`, `<frame>_y`, `<frame>_z`, `<frame>_ox`,
/// `<frame>_oy`, `<frame>_oz`, `<frame>_ow` for every robot link, object and platform, and
/// `arm_joint_1..5`. Serialises as a plain JSON object (`{"base_link_x": 0.3, ...}`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Snapshot(pub BTreeMap<String, Option<f64>>);

impl Snapshot {
    /// An empty snapshot.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets `key` to `value`.
    pub fn set(&mut self, key: impl Into<String>, value: f64) {
        self.0.insert(key.into(), Some(value));
    }

    /// Sets the seven pose entries of `frame` (position, then quaternion x, y, z, w).
    pub fn set_pose(&mut self, frame: &str, position: [f64; 3], quaternion_xyzw: [f64; 4]) {
        let values = position.into_iter().chain(quaternion_xyzw);
        for (suffix, v) in slhap_sim::demonstration::POSE_SUFFIXES.iter().zip(values) {
            self.set(format!("{frame}_{suffix}"), v);
        }
    }

    /// The value of `key`, `None` when it is missing or null.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.0.get(key).copied().flatten()
    }
}

/// One demonstration: the snapshot at its start and the snapshot at its end.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Demonstration {
    /// The state recorded before the motion.
    pub start: Snapshot,
    /// The state recorded after the motion.
    pub end: Snapshot,
}

impl Demonstration {
    /// Pairs the i-th start snapshot with the i-th end snapshot, as the original recorder's
    /// two JSON files (initial and final states, one object per demonstration) list them.
    pub fn pair(starts: Vec<Snapshot>, ends: Vec<Snapshot>) -> Result<Vec<Demonstration>> {
        if starts.len() != ends.len() {
            return Err(RelevanceError::MismatchedSnapshots { starts: starts.len(), ends: ends.len() });
        }
        Ok(starts.into_iter().zip(ends).map(|(start, end)| Demonstration { start, end }).collect())
    }
}

/// Reads finite values out of one snapshot, naming the snapshot and the feature in every error.
#[derive(Clone, Copy, Debug)]
pub struct SnapshotReader<'a> {
    /// The snapshot read.
    pub snapshot: &'a Snapshot,
    /// Where it comes from, for error messages.
    pub at: SnapshotRef,
}

impl<'a> SnapshotReader<'a> {
    /// A reader of `snapshot`, known as `at` in errors.
    pub fn new(snapshot: &'a Snapshot, at: SnapshotRef) -> Self {
        Self { snapshot, at }
    }

    /// The finite value of `key`, or an error naming the snapshot, the key and `feature`.
    pub fn value(&self, key: &str, feature: &str) -> Result<f64> {
        match self.snapshot.get(key) {
            None => Err(RelevanceError::MissingValue { at: self.at, key: key.to_string(), feature: feature.to_string() }),
            Some(v) if !v.is_finite() => {
                Err(RelevanceError::NonFinite { at: self.at, key: key.to_string(), value: v, feature: feature.to_string() })
            }
            Some(v) => Ok(v),
        }
    }

    /// The position `(<frame>_x, <frame>_y, <frame>_z)` of `frame`.
    pub fn position(&self, frame: &str, feature: &str) -> Result<Vector3<f64>> {
        Ok(Vector3::new(
            self.value(&format!("{frame}_x"), feature)?,
            self.value(&format!("{frame}_y"), feature)?,
            self.value(&format!("{frame}_z"), feature)?,
        ))
    }

    /// The orientation of `frame` from `<frame>_ox.._ow`, normalised; norm must be 1 within 0.1.
    pub fn rotation(&self, frame: &str, feature: &str) -> Result<UnitQuaternion<f64>> {
        let x = self.value(&format!("{frame}_ox"), feature)?;
        let y = self.value(&format!("{frame}_oy"), feature)?;
        let z = self.value(&format!("{frame}_oz"), feature)?;
        let w = self.value(&format!("{frame}_ow"), feature)?;
        let q = Quaternion::new(w, x, y, z);
        let norm = q.norm();
        if !((norm - 1.0).abs() <= slhap_sim::demonstration::QUATERNION_NORM_TOLERANCE) {
            return Err(RelevanceError::BadQuaternion { at: self.at, frame: frame.to_string(), norm, feature: feature.to_string() });
        }
        Ok(UnitQuaternion::from_quaternion(q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshot_reads_null_and_missing_as_errors_naming_snapshot_and_feature() {
        let json = r#"{"base_link_x": 1.5, "base_link_y": null}"#;
        let s: Snapshot = serde_json::from_str(json).unwrap();
        let r = SnapshotReader::new(&s, SnapshotRef::Demonstration { index: 3, phase: Phase::End });
        assert_eq!(r.value("base_link_x", "f").unwrap(), 1.5);
        let e = r.value("base_link_y", "base_x").unwrap_err();
        assert_eq!(e.to_string(), "demonstration 3, end snapshot: value 'base_link_y' is missing or null (needed by feature 'base_x')");
        let e = r.value("base_link_z", "base_x").unwrap_err();
        assert!(matches!(e, RelevanceError::MissingValue { ref key, .. } if key == "base_link_z"));
    }

    #[test]
    fn original_recorder_json_lists_pair_into_demonstrations() {
        let initial = r#"[{"arm_joint_1": 0.1, "box_x": null}, {"arm_joint_1": 0.2}]"#;
        let fin = r#"[{"arm_joint_1": 1.1, "box_x": 2.0}, {"arm_joint_1": 1.2}]"#;
        let starts: Vec<Snapshot> = serde_json::from_str(initial).unwrap();
        let ends: Vec<Snapshot> = serde_json::from_str(fin).unwrap();
        let demos = Demonstration::pair(starts.clone(), ends.clone()).unwrap();
        assert_eq!(demos.len(), 2);
        assert_eq!(demos[1].end.get("arm_joint_1"), Some(1.2));
        assert_eq!(demos[0].start.get("box_x"), None);
        assert!(demos[0].start.0.contains_key("box_x"));
        let e = Demonstration::pair(starts, ends[..1].to_vec()).unwrap_err();
        assert_eq!(e.to_string(), "2 start snapshots but 1 end snapshots, expected one of each per demonstration");
    }

    #[test]
    fn rotation_rejects_far_from_unit_quaternion_and_normalises_near_unit() {
        let mut s = Snapshot::new();
        s.set_pose("a", [0.0; 3], [0.0, 0.0, 0.0, 1.02]);
        s.set_pose("b", [0.0; 3], [0.0, 0.0, 0.0, 0.5]);
        let r = SnapshotReader::new(&s, SnapshotRef::Query { phase: Phase::Start });
        let q = r.rotation("a", "f").unwrap();
        assert!((q.quaternion().norm() - 1.0).abs() < 1e-12);
        let e = r.rotation("b", "f").unwrap_err();
        assert!(matches!(e, RelevanceError::BadQuaternion { ref frame, .. } if frame == "b"));
        assert!(e.to_string().starts_with("new start snapshot: quaternion of frame 'b'"));
    }
}
