//! Goal prediction for execution: from a template and the demonstrations, the goal for a new start state as plain data.
//!
//! The goal has two layers:
//! - `targets`: the end value every feature of the template should reach (the mean of the
//!   demonstrations' end values) with a tolerance max(3·std of those end values, the
//!   feature's resolution). Success is every target met (`Goal::check`).
//! - a command a controller can execute: joint targets for `value` features (`values`), and
//!   one world pose per frame the template is about (`frames`). A frame's pose is built from
//!   the new start pose in three steps, later steps overriding earlier ones:
//!   1. relative features (`distance`, `angle` to an object): the frame's end pose in the
//!      object's frame, averaged over the demonstrations, placed at the object's pose in the new
//!      start state; then its distance and angle to the object set exactly to the targets
//!      (planar distances keep the frame's current height); with several objects, the mean of
//!      the per-object poses;
//!   2. absolute features: the targeted world coordinates; targeted quaternion components
//!      replace those of the pose so far (in the table's hemisphere), then renormalise;
//!   3. displacement features: the targeted travel from the new start position along the
//!      axes of the reference frame's new start pose.
//!
//!   Unconstrained coordinates keep their values in the new start state; the `*_constrained`
//!   flags say which coordinates the template fixes.

use std::collections::BTreeMap;

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::relevance::error::{RelevanceError, Result, unless_missing};
use crate::relevance::features::{FeatureEvaluator, FeatureTable, evaluate_query};
use crate::relevance::knowledge_base::{FeatureKind, KnowledgeBase, Metric, TemplateType};
use crate::relevance::orientation::{aligned_components, from_components, mean_rotation, with_angle_from};
use crate::relevance::roles::FrameRoles;
use crate::relevance::snapshot::{Demonstration, Phase, Snapshot, SnapshotReader, SnapshotRef};
use crate::relevance::stages::population_std;

/// The end value a feature should reach.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureTarget {
    /// Feature name.
    pub feature: String,
    /// Target end value (mean of the demonstrations' end values).
    pub value: f64,
    /// Accepted deviation: max(3·std of the end values, resolution).
    pub tolerance: f64,
}

/// A world pose a frame should reach.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameGoal {
    /// Recorded frame name (e.g. `base_link`).
    pub frame: String,
    /// Target position (m, world).
    pub position: [f64; 3],
    /// Target orientation, quaternion `[x, y, z, w]` (world).
    pub orientation: [f64; 4],
    /// Which world coordinates the template fixes (others are the new start's).
    pub position_constrained: [bool; 3],
    /// Whether the template fixes the orientation.
    pub orientation_constrained: bool,
    /// Frames the pose is relative to (the objects of relative features), empty if none.
    pub relative_to: Vec<String>,
}

/// The predicted goal of a template for a new start state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Goal {
    /// Template name.
    pub template: String,
    /// Its part.
    pub part: String,
    /// Its effect metric.
    pub metric: Metric,
    /// Its type.
    #[serde(rename = "type")]
    pub template_type: TemplateType,
    /// One target per feature of the template.
    pub targets: Vec<FeatureTarget>,
    /// Snapshot key to target value for `value` features (joint angles).
    pub values: BTreeMap<String, f64>,
    /// One pose per frame the template's other features are about.
    pub frames: Vec<FrameGoal>,
    /// The hemisphere reference the orientation targets are expressed in.
    pub orientation_reference: BTreeMap<String, [f64; 4]>,
}

/// One target checked against a reached state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetCheck {
    /// Feature name.
    pub feature: String,
    /// Target value.
    pub target: f64,
    /// Tolerance.
    pub tolerance: f64,
    /// Value reached.
    pub reached: f64,
    /// |reached − target| ≤ tolerance.
    pub within: bool,
}

/// A goal checked against a reached state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoalCheck {
    /// Every target.
    pub targets: Vec<TargetCheck>,
    /// All targets within tolerance.
    pub success: bool,
}

struct Relative {
    other: String,
    distance: Option<(f64, bool, String)>,
    angle: Option<(f64, String)>,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Predicts the goal of `template` for the new start state `new_start` from `demos`.
pub fn predict_goal(kb: &KnowledgeBase, roles: &FrameRoles, demos: &[Demonstration], template: &str, new_start: &Snapshot) -> Result<Goal> {
    let t = kb.template(template).ok_or_else(|| RelevanceError::UnknownTemplate(template.to_string()))?;
    let table = FeatureTable::compute(kb, roles, demos)?;
    let names: Vec<&str> = t.features.iter().map(String::as_str).collect();
    let eval = FeatureEvaluator::new(kb, roles, &names)?.with_reference(&table.orientation_reference);
    let mut targets = Vec::with_capacity(names.len());
    for &n in &names {
        // Template features are validated against the knowledge base, and the table holds
        // every feature a template uses.
        let col =
            table.column(n).ok_or_else(|| RelevanceError::UnknownFeature { template: template.to_string(), feature: n.to_string() })?;
        let def_res = kb.feature(n).map_or(0.0, |d| d.resolution);
        if col.end.len() < 2 {
            return Err(RelevanceError::TooFewDemonstrations { got: col.end.len(), need: 2 });
        }
        targets.push(FeatureTarget {
            feature: n.to_string(),
            value: mean(&col.end),
            tolerance: (3.0 * population_std(&col.end)).max(def_res),
        });
    }
    let now = SnapshotReader::new(new_start, SnapshotRef::Query { phase: Phase::Start });
    let ends: Vec<SnapshotReader<'_>> = demos
        .iter()
        .enumerate()
        .map(|(index, d)| SnapshotReader::new(&d.end, SnapshotRef::Demonstration { index, phase: Phase::End }))
        .collect();

    let mut values = BTreeMap::new();
    let mut frame_order: Vec<String> = Vec::new();
    for (i, &n) in names.iter().enumerate() {
        // Every name was found in the knowledge base by `FeatureEvaluator::new`.
        let Some(def) = kb.feature(n) else { continue };
        if let FeatureKind::Value { key } = &def.kind {
            values.insert(key.clone(), targets[i].value);
        } else if let (Some(frame), _) = eval.frames(i)
            && !frame_order.iter().any(|f| f == frame)
        {
            frame_order.push(frame.to_string());
        }
    }

    let mut frames = Vec::new();
    for frame in &frame_order {
        let feats: Vec<usize> = (0..names.len()).filter(|&i| eval.frames(i).0 == Some(frame.as_str())).collect();
        let first_name = names[feats[0]];
        let p0 = now.position(frame, first_name)?;
        let needs_rotation = feats
            .iter()
            .any(|&i| matches!(kb.feature(names[i]).map(|d| &d.kind), Some(FeatureKind::Orientation { .. } | FeatureKind::Angle { .. })));
        let q0 = if needs_rotation {
            now.rotation(frame, first_name)?
        } else {
            now.rotation(frame, first_name).unwrap_or_else(|_| UnitQuaternion::identity())
        };
        let mut p = p0;
        let mut q = q0;
        let mut pc = [false; 3];
        let mut qc = false;

        // 1. Relative features, grouped by object.
        let mut rel: Vec<Relative> = Vec::new();
        for &i in &feats {
            let n = names[i];
            let Some(def) = kb.feature(n) else { continue };
            let (_, Some(other)) = eval.frames(i) else {
                continue;
            };
            let slot = match rel.iter().position(|r| r.other == other) {
                Some(k) => k,
                None => {
                    rel.push(Relative { other: other.to_string(), distance: None, angle: None });
                    rel.len() - 1
                }
            };
            match &def.kind {
                FeatureKind::Distance { planar, .. } => rel[slot].distance = Some((targets[i].value, *planar, n.to_string())),
                FeatureKind::Angle { .. } => rel[slot].angle = Some((targets[i].value, n.to_string())),
                _ => {}
            }
        }
        rel.retain(|r| r.distance.is_some() || r.angle.is_some());
        let mut cand_p: Vec<Vector3<f64>> = Vec::new();
        let mut cand_q: Vec<UnitQuaternion<f64>> = Vec::new();
        for r in &rel {
            let feature = r.distance.as_ref().map(|d| d.2.as_str()).or(r.angle.as_ref().map(|a| a.1.as_str())).unwrap_or(first_name);
            let po = now.position(&r.other, feature)?;
            let qo = now.rotation(&r.other, feature)?;
            if let Some((d_t, planar, ref fname)) = r.distance {
                // Demonstrations whose end lacks the frame or the object are left out; the
                // target check above made sure at least two have both.
                let mut offsets = Vec::with_capacity(ends.len());
                for e in &ends {
                    let offset = || Ok(e.rotation(&r.other, fname)?.inverse() * (e.position(frame, fname)? - e.position(&r.other, fname)?));
                    if let Some(o) = unless_missing(offset())? {
                        offsets.push(o);
                    }
                }
                let mean_off = offsets.iter().sum::<Vector3<f64>>() / offsets.len() as f64;
                let mut dir = qo * mean_off;
                let mut fallback = p0 - po;
                if planar {
                    dir.z = 0.0;
                    fallback.z = 0.0;
                }
                if dir.norm() < 1e-9 {
                    dir = fallback;
                }
                if dir.norm() < 1e-9 {
                    dir = qo * Vector3::x();
                    if planar {
                        dir.z = 0.0;
                    }
                }
                let dir = if dir.norm() < 1e-9 { Vector3::x() } else { dir.normalize() };
                let mut c = po + dir * d_t;
                if planar {
                    c.z = p0.z;
                    pc[0] = true;
                    pc[1] = true;
                } else {
                    pc = [true; 3];
                }
                cand_p.push(c);
            }
            if let Some((a_t, ref fname)) = r.angle {
                let mut rels = Vec::with_capacity(ends.len());
                for e in &ends {
                    let relative = || Ok(e.rotation(&r.other, fname)?.inverse() * e.rotation(frame, fname)?);
                    if let Some(q) = unless_missing(relative())? {
                        rels.push(q);
                    }
                }
                // At least two demonstrations (checked by FeatureTable::compute), so the mean exists
                // unless the relative rotations cancel exactly; then keep the current orientation.
                let mean_rel = mean_rotation(&rels).unwrap_or_else(|| qo.inverse() * q0);
                let c = with_angle_from(&qo, &(qo * mean_rel), a_t);
                cand_q.push(c);
                qc = true;
            }
        }
        if !cand_p.is_empty() {
            let mut m = cand_p.iter().sum::<Vector3<f64>>() / cand_p.len() as f64;
            if !pc[2] {
                m.z = p0.z;
            }
            p = m;
        }
        if let Some(m) = mean_rotation(&cand_q) {
            q = m;
        }

        // 2. Absolute features.
        let mut comps: Option<[f64; 4]> = None;
        for &i in &feats {
            let Some(def) = kb.feature(names[i]) else {
                continue;
            };
            match &def.kind {
                FeatureKind::Position { axis, .. } => {
                    p[axis.index()] = targets[i].value;
                    pc[axis.index()] = true;
                }
                FeatureKind::Orientation { component, .. } => {
                    let reference =
                        table.orientation_reference.get(frame).and_then(|c| from_components(*c)).unwrap_or_else(UnitQuaternion::identity);
                    let c = comps.get_or_insert_with(|| aligned_components(&q, &reference));
                    c[component.index()] = targets[i].value;
                }
                _ => {}
            }
        }
        if let Some(c) = comps {
            q = from_components(c).unwrap_or(q);
            qc = true;
        }

        // 3. Displacement features.
        for &i in &feats {
            let Some(def) = kb.feature(names[i]) else {
                continue;
            };
            if let FeatureKind::Displacement { axis, .. } = &def.kind {
                let (_, Some(in_frame)) = eval.frames(i) else {
                    continue;
                };
                let r_in = now.rotation(in_frame, names[i])?;
                let mut local = r_in.inverse() * (p - p0);
                local[axis.index()] = targets[i].value;
                p = p0 + r_in * local;
                let world_axis = r_in * Vector3::ith(axis.index(), 1.0);
                for (k, flag) in pc.iter_mut().enumerate() {
                    if world_axis[k].abs() > 1e-9 {
                        *flag = true;
                    }
                }
            }
        }

        let qv = q.quaternion();
        frames.push(FrameGoal {
            frame: frame.clone(),
            position: [p.x, p.y, p.z],
            orientation: [qv.i, qv.j, qv.k, qv.w],
            position_constrained: pc,
            orientation_constrained: qc,
            relative_to: rel.iter().map(|r| r.other.clone()).collect(),
        });
    }

    Ok(Goal {
        template: t.name.clone(),
        part: t.part.clone(),
        metric: t.metric,
        template_type: t.template_type,
        targets,
        values,
        frames,
        orientation_reference: table.orientation_reference,
    })
}

impl Goal {
    /// Checks the template's features of (`new_start`, `reached`) against the targets.
    pub fn check(&self, kb: &KnowledgeBase, roles: &FrameRoles, new_start: &Snapshot, reached: &Snapshot) -> Result<GoalCheck> {
        let names: Vec<&str> = self.targets.iter().map(|t| t.feature.as_str()).collect();
        let values = evaluate_query(kb, roles, &self.orientation_reference, &names, new_start, reached)?;
        let targets: Vec<TargetCheck> = self
            .targets
            .iter()
            .zip(values)
            .map(|(t, (_, end))| TargetCheck {
                feature: t.feature.clone(),
                target: t.value,
                tolerance: t.tolerance,
                reached: end,
                within: (end - t.value).abs() <= t.tolerance,
            })
            .collect();
        let success = targets.iter().all(|c| c.within);
        Ok(GoalCheck { targets, success })
    }
}

/// Writes a frame goal's pose into a snapshot (to build the state a perfect controller reaches).
pub fn apply_frame_goal(snapshot: &mut Snapshot, goal: &FrameGoal) {
    snapshot.set_pose(&goal.frame, goal.position, goal.orientation);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relevance::config::{Measure, RelevanceConfig};
    use crate::relevance::labels::LabelSet;
    use crate::relevance::ranking::recommend;
    use crate::relevance::synthetic::{self, Experiment};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn pose_of(s: &Snapshot, frame: &str) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let r = SnapshotReader::new(s, SnapshotRef::Query { phase: Phase::Start });
        (r.position(frame, "t").unwrap(), r.rotation(frame, "t").unwrap())
    }

    /// The state a perfect controller reaches: the new start with the goal's frames and joints set.
    fn reach(start: &Snapshot, goal: &Goal) -> Snapshot {
        let mut s = start.clone();
        for f in &goal.frames {
            apply_frame_goal(&mut s, f);
        }
        for (k, v) in &goal.values {
            s.set(k.clone(), *v);
        }
        s
    }

    fn heading(q: [f64; 4]) -> f64 {
        from_components(q).unwrap().euler_angles().2
    }

    use slhap_sim::angle::wrap_angle as wrap;

    #[test]
    fn predicted_goals_are_the_taught_ones_and_a_perfect_controller_meets_them() {
        let kb = KnowledgeBase::move_default().unwrap();
        let labels = LabelSet::move_default(&kb).unwrap();
        let roles = synthetic::roles();
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        for e in Experiment::ALL {
            let demos = synthetic::demonstrations(e, 3, &mut rng);
            let ranking = recommend(&kb, &roles, &demos, &RelevanceConfig::default(), Measure::Entropy).unwrap();
            let template = &ranking.winner().unwrap().template;
            assert_eq!(template, &labels.experiment(e.name()).unwrap().expected);
            for _ in 0..10 {
                let new = synthetic::demonstration(e, &mut rng).start;
                let goal = predict_goal(&kb, &roles, &demos, template, &new).unwrap();
                assert_eq!(goal.targets.len(), kb.template(template).unwrap().features.len());
                let check = goal.check(&kb, &roles, &new, &reach(&new, &goal)).unwrap();
                assert!(check.success, "{}: {check:?}", e.name());
                // Not moving at all misses the goal.
                let stay = goal.check(&kb, &roles, &new, &new).unwrap();
                assert!(!stay.success, "{}", e.name());
                match e {
                    Experiment::BaseAbsolute => {
                        let f = &goal.frames[0];
                        assert_eq!((f.frame.as_str(), goal.frames.len()), ("base_link", 1));
                        let (x, y, a) = synthetic::BASE_GOAL;
                        assert!((f.position[0] - x).abs() < 0.02 && (f.position[1] - y).abs() < 0.02);
                        assert!(wrap(heading(f.orientation) - a).abs() < 2f64.to_radians());
                        assert_eq!(f.position_constrained, [true, true, false]);
                        assert!(f.orientation_constrained && f.relative_to.is_empty());
                        // The height stays the new start's.
                        assert_eq!(f.position[2], pose_of(&new, "base_link").0.z);
                    }
                    Experiment::BaseRelative => {
                        let f = &goal.frames[0];
                        assert_eq!(f.relative_to, vec![synthetic::OBJECT_1.to_string()]);
                        let (po, qo) = pose_of(&new, synthetic::OBJECT_1);
                        let want = po + qo * Vector3::new(synthetic::BASE_STANDOFF, 0.0, 0.0);
                        let d = Vector3::new(f.position[0] - want.x, f.position[1] - want.y, 0.0);
                        assert!(d.norm() < 0.03, "{d:?}");
                        let want_heading = qo.euler_angles().2 + std::f64::consts::PI;
                        assert!(wrap(heading(f.orientation) - want_heading).abs() < 3f64.to_radians());
                    }
                    Experiment::ArmAbsolute => {
                        assert!(goal.frames.is_empty());
                        for (j, want) in synthetic::LOOK_PLATFORM.iter().enumerate() {
                            let got = goal.values[&format!("arm_joint_{}", j + 1)];
                            assert!((got - want).abs() < 0.02, "joint {}: {got}", j + 1);
                        }
                    }
                    Experiment::ArmRelative => {
                        let f = &goal.frames[0];
                        assert_eq!(f.frame, "gripper_palm_link");
                        let (po, qo) = pose_of(&new, synthetic::OBJECT_1);
                        let want = po + qo * Vector3::new(0.0, 0.0, synthetic::TOOL_ABOVE);
                        let d = Vector3::from(f.position) - want;
                        assert!(d.norm() < 0.01, "{d:?}");
                        assert_eq!(f.position_constrained, [true; 3]);
                    }
                }
            }
        }
    }

    #[test]
    fn displacement_goal_is_the_taught_travel_from_the_new_start() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = synthetic::roles();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // Forward 0.9 m, no sideways travel: the zero component is consistent, not unchanged.
        let demos: Vec<Demonstration> = (0..3).map(|_| synthetic::displacement_demonstration((0.9, 0.0), &mut rng)).collect();
        let r = recommend(&kb, &roles, &demos, &RelevanceConfig::default(), Measure::Entropy).unwrap();
        assert_eq!(r.winner().unwrap().template, "base_displacement");
        let new = synthetic::displacement_demonstration((0.9, 0.0), &mut rng).start;
        let goal = predict_goal(&kb, &roles, &demos, "base_displacement", &new).unwrap();
        let (p0, q0) = pose_of(&new, "base_link");
        let want = p0 + q0 * Vector3::new(0.9, 0.0, 0.0);
        let got = Vector3::from(goal.frames[0].position);
        assert!((got - want).norm() < 0.03, "{got:?} vs {want:?}");
        assert!(!goal.frames[0].orientation_constrained);
        assert!(goal.check(&kb, &roles, &new, &reach(&new, &goal)).unwrap().success);
    }

    #[test]
    fn goal_errors_name_the_template_or_the_new_snapshot() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = synthetic::roles();
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let demos = synthetic::demonstrations(Experiment::BaseRelative, 3, &mut rng);
        let mut new = synthetic::demonstration(Experiment::BaseRelative, &mut rng).start;
        assert_eq!(predict_goal(&kb, &roles, &demos, "fly", &new).unwrap_err(), RelevanceError::UnknownTemplate("fly".into()));
        new.0.insert(format!("{}_x", synthetic::OBJECT_1), None);
        let e = predict_goal(&kb, &roles, &demos, "base_relative_pose_object_1", &new).unwrap_err();
        assert_eq!(e.to_string(), "new start snapshot: value 'motor_x' is missing or null (needed by feature 'base_object_1_distance')");
        assert!(matches!(
            predict_goal(&kb, &roles, &demos[..1], "base_absolute_pose", &new),
            Err(RelevanceError::TooFewDemonstrations { got: 1, need: 2 })
        ));
    }
}
