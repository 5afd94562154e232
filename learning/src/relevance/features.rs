//! Feature extraction: the knowledge base's features evaluated on every demonstration's start and end snapshots.
//!
//! Conventions:
//! - Positions and quaternions are world-frame, read from `<frame>_x.._ow`.
//! - `orientation` components fold the double cover: every quaternion of a frame is taken in
//!   the hemisphere of that frame's **end quaternion in the first demonstration** (the
//!   reference, kept in the table so later snapshots are read the same way). Without it a
//!   heading near ±π would flip the sign of all four components between demonstrations.
//! - `angle` features are in [0, π] (`orientation::folded_angle`).
//! - `displacement` features are 0 at the start by definition. Their *spread reference* (what
//!   the convergence test compares the end spread with, see `stages`) is the displacement of
//!   every mismatched pair (start of demonstration i, end of demonstration j ≠ i): a
//!   displacement converged when pairing each end with its own start makes it more consistent
//!   than pairing it with another demonstration's start. For every other feature the spread
//!   reference is the start values, as in the report. Stage 1 asks of a displacement whether
//!   the frame travelled (its travel distance, `travel`), not whether this component did: a
//!   taught move straight ahead has a constant zero sideways component, which is consistent,
//!   not unchanged.
//! - Missing values (a marker the tracker lost, joints not published at that moment): a
//!   demonstration enters a feature's column only where the feature can be computed at both
//!   its start and its end; `present` lists which ones. First, though, the pose of a `still`
//!   role's frame (an object, which a move never moves) missing from one snapshot of a
//!   demonstration is taken from its other snapshot (`carried` lists each one). The hemisphere reference of a frame is
//!   the end quaternion of the first demonstration that has it. Every other bad value (NaN, a
//!   non-unit quaternion) is still an error naming the snapshot.

use std::borrow::Cow;
use std::collections::BTreeMap;

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::relevance::error::{RelevanceError, Result, unless_missing};
use crate::relevance::knowledge_base::{Axis, FeatureKind, KnowledgeBase, QuatComponent};
use crate::relevance::orientation::{aligned_components, folded_angle, from_components};
use crate::relevance::roles::FrameRoles;
use crate::relevance::snapshot::{Demonstration, Phase, Snapshot, SnapshotReader, SnapshotRef};

/// One feature's values over the demonstrations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureColumn {
    /// Feature name.
    pub name: String,
    /// Value at each demonstration's start.
    pub start: Vec<f64>,
    /// Value at each demonstration's end.
    pub end: Vec<f64>,
    /// Values whose spread the convergence test compares the end spread with (see module docs).
    pub spread_reference: Vec<f64>,
    /// Per-demonstration change stage 1 uses instead of |end − start|, if set (displacement:
    /// the frame's travel distance, so a displacement with a zero component still changed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travel: Option<Vec<f64>>,
    /// Smallest change that counts as a change (from the knowledge base).
    pub resolution: f64,
    /// Indices of the demonstrations the values come from (those where the feature can be
    /// computed at start and end), ascending; `start`, `end` and `travel` follow this order.
    pub present: Vec<usize>,
}

/// A feature with its roles resolved to frame names.
#[derive(Clone, Debug, PartialEq)]
enum Resolved {
    Value { key: String },
    Position { frame: String, axis: Axis },
    Orientation { frame: String, component: QuatComponent },
    Distance { frame: String, other: String, planar: bool },
    Angle { frame: String, other: String },
    Displacement { frame: String, axis: Axis, in_frame: String },
}

/// Evaluates a list of knowledge-base features on snapshot pairs, with a fixed hemisphere reference.
#[derive(Clone, Debug)]
pub struct FeatureEvaluator {
    names: Vec<String>,
    resolved: Vec<Resolved>,
    resolutions: Vec<f64>,
    reference: BTreeMap<String, UnitQuaternion<f64>>,
}

impl FeatureEvaluator {
    /// An evaluator of `names` (knowledge-base features) with the experiment's `roles`.
    ///
    /// The hemisphere reference starts empty; set it with `with_reference` or
    /// `reference_from` before evaluating `orientation` features.
    pub fn new(kb: &KnowledgeBase, roles: &FrameRoles, names: &[&str]) -> Result<Self> {
        let mut resolved = Vec::with_capacity(names.len());
        let mut resolutions = Vec::with_capacity(names.len());
        for &name in names {
            let def = kb.feature(name).ok_or_else(|| RelevanceError::InvalidFeature {
                feature: name.to_string(),
                problem: "not defined in the knowledge base".into(),
            })?;
            let role = |r: &str| kb.resolve_role(r, roles, name);
            resolved.push(match &def.kind {
                FeatureKind::Value { key } => Resolved::Value { key: key.clone() },
                FeatureKind::Position { frame, axis } => Resolved::Position { frame: role(frame)?, axis: *axis },
                FeatureKind::Orientation { frame, component } => Resolved::Orientation { frame: role(frame)?, component: *component },
                FeatureKind::Distance { frame, other, planar } => {
                    Resolved::Distance { frame: role(frame)?, other: role(other)?, planar: *planar }
                }
                FeatureKind::Angle { frame, other } => Resolved::Angle { frame: role(frame)?, other: role(other)? },
                FeatureKind::Displacement { frame, axis, in_frame } => {
                    Resolved::Displacement { frame: role(frame)?, axis: *axis, in_frame: role(in_frame)? }
                }
            });
            resolutions.push(def.resolution);
        }
        Ok(Self { names: names.iter().map(|s| s.to_string()).collect(), resolved, resolutions, reference: BTreeMap::new() })
    }

    /// This evaluator with the hemisphere reference `reference` (frame name to `[x, y, z, w]`).
    pub fn with_reference(mut self, reference: &BTreeMap<String, [f64; 4]>) -> Self {
        self.reference = reference.iter().filter_map(|(k, c)| from_components(*c).map(|q| (k.clone(), q))).collect();
        self
    }

    /// Sets the hemisphere reference of every frame with `orientation` features from the first
    /// of `snapshots` that has the frame (a frame in none of them keeps no reference).
    pub fn reference_from(&mut self, snapshots: &[SnapshotReader<'_>]) -> Result<()> {
        for (name, r) in self.names.iter().zip(&self.resolved) {
            if let Resolved::Orientation { frame, .. } = r
                && !self.reference.contains_key(frame)
            {
                for snapshot in snapshots {
                    if let Some(q) = unless_missing(snapshot.rotation(frame, name))? {
                        self.reference.insert(frame.clone(), q);
                        break;
                    }
                }
            }
        }
        Ok(())
    }

    /// The hemisphere reference as `[x, y, z, w]` per frame.
    pub fn reference(&self) -> BTreeMap<String, [f64; 4]> {
        self.reference
            .iter()
            .map(|(k, q)| {
                let c = q.quaternion();
                (k.clone(), [c.i, c.j, c.k, c.w])
            })
            .collect()
    }

    /// Names of the evaluated features.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Resolution of feature `index`.
    pub fn resolution(&self, index: usize) -> f64 {
        self.resolutions[index]
    }

    /// The frame name a feature is about and, for relative features, the reference frame.
    pub fn frames(&self, index: usize) -> (Option<&str>, Option<&str>) {
        match &self.resolved[index] {
            Resolved::Value { .. } => (None, None),
            Resolved::Position { frame, .. } | Resolved::Orientation { frame, .. } => (Some(frame), None),
            Resolved::Distance { frame, other, .. } | Resolved::Angle { frame, other } => (Some(frame), Some(other)),
            Resolved::Displacement { frame, in_frame, .. } => (Some(frame), Some(in_frame)),
        }
    }

    /// Value of feature `index` at `phase` of the pair (`start`, `end`).
    pub fn value(&self, index: usize, start: &SnapshotReader<'_>, end: &SnapshotReader<'_>, phase: Phase) -> Result<f64> {
        let name = self.names[index].as_str();
        let at = match phase {
            Phase::Start => start,
            Phase::End => end,
        };
        match &self.resolved[index] {
            Resolved::Value { key } => at.value(key, name),
            Resolved::Position { frame, axis } => Ok(at.position(frame, name)?[axis.index()]),
            Resolved::Orientation { frame, component } => {
                let q = at.rotation(frame, name)?;
                // The reference is set from the first demonstration before any evaluation; a
                // missing one (an evaluator used without `reference_from`) reads the frame's
                // own quaternion as reference, which folds to w >= 0.
                let reference = self.reference.get(frame).copied().unwrap_or_else(UnitQuaternion::identity);
                Ok(aligned_components(&q, &reference)[component.index()])
            }
            Resolved::Distance { frame, other, planar } => {
                let mut d = at.position(frame, name)? - at.position(other, name)?;
                if *planar {
                    d.z = 0.0;
                }
                Ok(d.norm())
            }
            Resolved::Angle { frame, other } => Ok(folded_angle(&at.rotation(frame, name)?, &at.rotation(other, name)?)),
            Resolved::Displacement { frame, axis, in_frame } => {
                let p0 = start.position(frame, name)?;
                let r0 = start.rotation(in_frame, name)?;
                match phase {
                    Phase::Start => Ok(0.0),
                    Phase::End => {
                        let p1 = end.position(frame, name)?;
                        let local: Vector3<f64> = r0.inverse() * (p1 - p0);
                        Ok(local[axis.index()])
                    }
                }
            }
        }
    }

    /// Distance the frame of feature `index` moved between `start` and `end`.
    pub fn travel(&self, index: usize, start: &SnapshotReader<'_>, end: &SnapshotReader<'_>) -> Result<f64> {
        let name = self.names[index].as_str();
        match self.frames(index).0 {
            Some(frame) => Ok((end.position(frame, name)? - start.position(frame, name)?).norm()),
            None => Ok((self.value(index, start, end, Phase::End)? - self.value(index, start, end, Phase::Start)?).abs()),
        }
    }

    /// Whether feature `index` is a displacement (0 at the start by definition).
    pub fn is_displacement(&self, index: usize) -> bool {
        matches!(self.resolved[index], Resolved::Displacement { .. })
    }
}

/// A still frame's pose one snapshot of a demonstration lacked, taken from its other snapshot.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CarriedPose {
    /// Index of the demonstration, in the order given.
    pub demonstration: usize,
    /// The snapshot that lacked the pose.
    pub phase: Phase,
    /// The frame.
    pub frame: String,
}

/// The seven snapshot keys of a frame's pose.
fn pose_keys(frame: &str) -> [String; 7] {
    slhap_sim::demonstration::POSE_SUFFIXES.map(|s| format!("{frame}_{s}"))
}

/// The demonstrations with every still frame's pose filled in from the other snapshot where one
/// snapshot lacks some of its values and the other has all seven; unchanged ones are borrowed.
fn carry_still_poses<'a>(
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    demos: &[&'a Demonstration],
) -> (Vec<Cow<'a, Demonstration>>, Vec<CarriedPose>) {
    // A still role without a frame is left alone; its features report it.
    let frames: Vec<String> = kb.roles.iter().filter(|r| r.still).filter_map(|r| kb.resolve_role(&r.name, roles, "").ok()).collect();
    let mut carried = Vec::new();
    let out = demos
        .iter()
        .enumerate()
        .map(|(index, &d)| {
            let mut demo = Cow::Borrowed(d);
            for frame in &frames {
                let keys = pose_keys(frame);
                // Only a missing or null value is filled, and only from a whole, finite pose: a NaN
                // stays where it is and is reported as the bad value it is.
                let lacks = |s: &Snapshot| keys.iter().any(|k| s.get(k).is_none());
                let whole = |s: &Snapshot| keys.iter().all(|k| s.get(k).is_some_and(f64::is_finite));
                let phase = match (lacks(&d.start), lacks(&d.end)) {
                    (true, false) if whole(&d.end) => Phase::Start,
                    (false, true) if whole(&d.start) => Phase::End,
                    _ => continue,
                };
                let m = demo.to_mut();
                let (from, to) = match phase {
                    Phase::Start => (&m.end, &mut m.start),
                    Phase::End => (&m.start, &mut m.end),
                };
                for k in &keys {
                    to.0.insert(k.clone(), from.0.get(k).copied().flatten());
                }
                carried.push(CarriedPose { demonstration: index, phase, frame: frame.clone() });
            }
            demo
        })
        .collect();
    (out, carried)
}

/// The features of a knowledge base evaluated on a set of demonstrations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureTable {
    /// One column per feature used by a template or a part, in knowledge-base order.
    pub columns: Vec<FeatureColumn>,
    /// Hemisphere reference per frame (`[x, y, z, w]`): the first demonstration's end quaternion.
    pub orientation_reference: BTreeMap<String, [f64; 4]>,
    /// Number of demonstrations.
    pub demonstrations: usize,
    /// Still frames' poses taken from the demonstration's other snapshot.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub carried: Vec<CarriedPose>,
}

impl FeatureTable {
    /// Evaluates every feature used by `kb`'s templates and parts on `demos` (at least two).
    pub fn compute(kb: &KnowledgeBase, roles: &FrameRoles, demos: &[Demonstration]) -> Result<Self> {
        let refs: Vec<&Demonstration> = demos.iter().collect();
        Self::compute_refs(kb, roles, &refs)
    }

    /// As `compute`, on borrowed demonstrations (a subset of a pool).
    pub fn compute_refs(kb: &KnowledgeBase, roles: &FrameRoles, demos: &[&Demonstration]) -> Result<Self> {
        if demos.len() < 2 {
            return Err(RelevanceError::TooFewDemonstrations { got: demos.len(), need: 2 });
        }
        let names = kb.used_features();
        let mut eval = FeatureEvaluator::new(kb, roles, &names)?;
        let (demos, carried) = carry_still_poses(kb, roles, demos);
        let readers: Vec<(SnapshotReader<'_>, SnapshotReader<'_>)> = demos
            .iter()
            .enumerate()
            .map(|(index, d)| {
                (
                    SnapshotReader::new(&d.start, SnapshotRef::Demonstration { index, phase: Phase::Start }),
                    SnapshotReader::new(&d.end, SnapshotRef::Demonstration { index, phase: Phase::End }),
                )
            })
            .collect();
        let ends: Vec<SnapshotReader<'_>> = readers.iter().map(|(_, e)| *e).collect();
        eval.reference_from(&ends)?;
        let mut columns = Vec::with_capacity(names.len());
        for (index, name) in names.iter().enumerate() {
            let displacement = eval.is_displacement(index);
            let mut present = Vec::with_capacity(demos.len());
            let mut start = Vec::with_capacity(demos.len());
            let mut end = Vec::with_capacity(demos.len());
            let mut travel = Vec::new();
            for (d, (s, e)) in readers.iter().enumerate() {
                let value = |phase| eval.value(index, s, e, phase);
                let Some(v0) = unless_missing(value(Phase::Start))? else { continue };
                let Some(v1) = unless_missing(value(Phase::End))? else { continue };
                if displacement {
                    let Some(t) = unless_missing(eval.travel(index, s, e))? else { continue };
                    travel.push(t);
                }
                present.push(d);
                start.push(v0);
                end.push(v1);
            }
            // A displacement's mismatched pairs (start of i, end of j ≠ i) among the demonstrations
            // that have it: both snapshots of each hold the frame, so every pair computes.
            let spread_reference = if displacement {
                let mut v = Vec::with_capacity(present.len() * present.len().saturating_sub(1));
                for &i in &present {
                    for &j in &present {
                        if i != j {
                            v.push(eval.value(index, &readers[i].0, &readers[j].1, Phase::End)?);
                        }
                    }
                }
                v
            } else {
                start.clone()
            };
            columns.push(FeatureColumn {
                name: name.to_string(),
                start,
                end,
                spread_reference,
                travel: displacement.then_some(travel),
                resolution: eval.resolution(index),
                present,
            });
        }
        Ok(Self { columns, orientation_reference: eval.reference(), demonstrations: demos.len(), carried })
    }

    /// The column of feature `name`.
    pub fn column(&self, name: &str) -> Option<&FeatureColumn> {
        self.columns.iter().find(|c| c.name == name)
    }
}

/// Values of `names` at the start and end of one new pair, read with a table's hemisphere reference.
///
/// Used to check a goal: `start` is the new start state, `end` the state reached; errors name
/// them as the new start / end snapshot.
pub fn evaluate_query(
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    reference: &BTreeMap<String, [f64; 4]>,
    names: &[&str],
    start: &Snapshot,
    end: &Snapshot,
) -> Result<Vec<(f64, f64)>> {
    let eval = FeatureEvaluator::new(kb, roles, names)?.with_reference(reference);
    let s = SnapshotReader::new(start, SnapshotRef::Query { phase: Phase::Start });
    let e = SnapshotReader::new(end, SnapshotRef::Query { phase: Phase::End });
    (0..names.len()).map(|i| Ok((eval.value(i, &s, &e, Phase::Start)?, eval.value(i, &s, &e, Phase::End)?))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn pose(s: &mut Snapshot, frame: &str, p: [f64; 3], yaw: f64) {
        let q = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
        let c = q.quaternion();
        s.set_pose(frame, p, [c.i, c.j, c.k, c.w]);
    }

    fn demo(base0: ([f64; 3], f64), base1: ([f64; 3], f64), obj: [f64; 3]) -> Demonstration {
        let mut d = Demonstration::default();
        for (snap, b) in [(&mut d.start, base0), (&mut d.end, base1)] {
            pose(snap, "base_link", b.0, b.1);
            pose(snap, "gripper_palm_link", [b.0[0] + 0.3, b.0[1], 0.4], b.1);
            pose(snap, "box", obj, 0.0);
            pose(snap, "cup", [5.0, 5.0, 0.0], 0.0);
            for j in 1..=5 {
                snap.set(format!("arm_joint_{j}"), 0.1 * j as f64);
            }
        }
        d
    }

    #[test]
    fn features_match_hand_computed_values() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = FrameRoles::objects("box", "cup");
        let demos = vec![
            demo(([0.0, 0.0, 0.1], 0.0), ([1.0, 2.0, 0.1], std::f64::consts::FRAC_PI_2), [4.0, 2.0, 0.7]),
            demo(([1.0, 1.0, 0.1], 3.1), ([1.0, 2.0, 0.1], -3.1), [1.0, 2.0, 0.5]),
        ];
        let t = FeatureTable::compute(&kb, &roles, &demos).unwrap();
        let col = |n: &str| t.column(n).unwrap();
        assert_eq!(col("base_x").end, vec![1.0, 1.0]);
        assert_eq!(col("arm_joint_3").start, vec![0.30000000000000004, 0.30000000000000004]);
        // Planar distance ignores the 0.6 m height difference.
        assert!((col("base_object_1_distance").end[0] - 3.0).abs() < 1e-12);
        assert!((col("base_object_1_angle").end[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // Demonstration 0 ends with heading pi/2: base displacement (1, 2) in the start frame (yaw 0).
        assert!((col("base_displacement_x").end[0] - 1.0).abs() < 1e-12);
        assert!((col("base_displacement_y").end[0] - 2.0).abs() < 1e-12);
        assert_eq!(col("base_displacement_x").start, vec![0.0, 0.0]);
        let travel = col("base_displacement_x").travel.clone().unwrap();
        assert!((travel[0] - 5f64.sqrt()).abs() < 1e-12 && (travel[1] - 1.0).abs() < 1e-12);
        assert!(col("base_x").travel.is_none());
        // Mismatched pair (start 1, end 0): travel (0, 1) rotated into a 3.1 rad heading.
        let r = &col("base_displacement_y").spread_reference;
        assert_eq!(r.len(), 2);
        assert!((r[1] - (-(3.1f64).sin() * 0.0 + (3.1f64).cos() * 1.0)).abs() < 1e-12);
        // Headings 3.1 and -3.1 are 0.08 rad apart: with the hemisphere folded their qz agree in sign.
        let qz = &col("base_qz").start;
        assert!(qz[1] > 0.99, "{qz:?}");
        let qz_end = &col("base_qz").end;
        assert!(qz_end[1] > 0.99, "{qz_end:?}");
    }

    #[test]
    fn a_missing_value_leaves_that_demonstration_out_of_its_features_only() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = FrameRoles::objects("box", "cup");
        let mut demos = vec![
            demo(([0.0, 0.0, 0.1], 0.0), ([1.0, 2.0, 0.1], 0.0), [4.0, 2.0, 0.7]),
            demo(([1.0, 1.0, 0.1], 0.0), ([1.0, 2.0, 0.1], 0.0), [1.0, 2.0, 0.5]),
            demo(([2.0, 1.0, 0.1], 0.0), ([1.0, 2.0, 0.1], 0.0), [3.0, 2.0, 0.5]),
        ];
        // The box (object_1, a still role) lost at demonstration 1's end is taken from its start;
        // lost in both of demonstration 2's snapshots, that demonstration is left out.
        demos[1].end.0.insert("box_x".into(), None);
        demos[2].start.0.remove("box_y");
        demos[2].end.0.remove("box_y");
        demos[2].start.0.remove("arm_joint_2");
        let t = FeatureTable::compute(&kb, &roles, &demos).unwrap();
        let col = |n: &str| t.column(n).unwrap();
        assert_eq!(t.carried, vec![CarriedPose { demonstration: 1, phase: Phase::End, frame: "box".into() }]);
        assert_eq!(col("tool_tip_object_1_distance").present, vec![0, 1]);
        assert_eq!(col("tool_tip_object_1_distance").end.len(), 2);
        // Without the still role, demonstration 1 is left out too.
        let plain = FeatureTable::compute(&kb.clone().without_still_roles(), &roles, &demos).unwrap();
        assert!(plain.carried.is_empty());
        assert_eq!(plain.column("tool_tip_object_1_distance").unwrap().present, vec![0]);
        assert_eq!(col("arm_joint_2").present, vec![0, 1]);
        assert_eq!(col("arm_joint_1").present, vec![0, 1, 2]);
        assert_eq!(col("base_x").end, vec![1.0, 1.0, 1.0]);
        // The base's hemisphere reference comes from the first end that has its quaternion.
        demos[0].end.0.insert("base_link_ow".into(), None);
        let t = FeatureTable::compute(&kb, &roles, &demos).unwrap();
        assert_eq!(t.orientation_reference.get("base_link"), Some(&[0.0, 0.0, 0.0, 1.0]));
        assert_eq!(t.column("base_qz").unwrap().present, vec![1, 2]);
        // Any other bad value is still an error naming the snapshot and the feature.
        demos[0].end.set("box_y", f64::NAN);
        let e = FeatureTable::compute(&kb, &roles, &demos).unwrap_err();
        assert!(e.to_string().starts_with("demonstration 0, end snapshot: value 'box_y' is NaN, expected a finite number"), "{e}");
    }

    #[test]
    fn fewer_than_two_demonstrations_is_an_error() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = FrameRoles::objects("box", "cup");
        let demos = vec![demo(([0.0, 0.0, 0.1], 0.0), ([1.0, 2.0, 0.1], 0.0), [4.0, 2.0, 0.7])];
        assert_eq!(FeatureTable::compute(&kb, &roles, &demos).unwrap_err(), RelevanceError::TooFewDemonstrations { got: 1, need: 2 });
        assert!(FeatureTable::compute(&kb, &roles, &[]).is_err());
    }

    #[test]
    fn unmapped_object_role_is_an_error() {
        let kb = KnowledgeBase::move_default().unwrap();
        let demos = vec![
            demo(([0.0, 0.0, 0.1], 0.0), ([1.0, 2.0, 0.1], 0.0), [4.0, 2.0, 0.7]),
            demo(([1.0, 1.0, 0.1], 0.0), ([1.0, 2.0, 0.1], 0.0), [1.0, 2.0, 0.5]),
        ];
        let e = FeatureTable::compute(&kb, &FrameRoles::new().with("object_1", "box"), &demos).unwrap_err();
        assert!(matches!(e, RelevanceError::UnmappedRole { ref role, .. } if role == "object_2"));
    }
}
