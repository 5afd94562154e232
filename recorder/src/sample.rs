//! A synthetic demonstration with every topic filled (20 tracked frames at 100 Hz, lost
//! markers, narration from the sim's grammar, ground truth, joint states, snapshots with a
//! lost value, shapes, both attachments), for tests, write benchmarks and the Python layout
//! check until real generated files exist. It is not a simulation: the motion is a smooth
//! closed-form path and the "noise" is a hash of (seed, frame, object).

use nalgebra::{Isometry3, Vector3};
use slhap_sim::demonstration::{
    DemoMeta, Demonstration, FeatureSnapshot, JointStateSample, MocapFrame, NarrationTruth, NoiseParams, PrimitiveSpan, RecordKind,
    SnapshotPhase, Utterance, VisualKind, VisualShape,
};
use slhap_sim::task::{Primitive, PrimitiveCall, phrasings, render_narration};
use std::collections::BTreeMap;

/// Sampling rate of the sample's frames (Hz).
pub const SAMPLE_RATE_HZ: f64 = 100.0;

/// The tracked frames of the sample (20, like a tire-rotation scene with a robot).
pub const SAMPLE_FRAMES: [&str; 20] = [
    "hand",
    "nut 1",
    "nut 2",
    "nut 3",
    "nut 4",
    "tire",
    "left hub",
    "left hub stud 1",
    "left hub stud 2",
    "left hub stud 3",
    "right hub",
    "right hub stud 1",
    "right hub stud 2",
    "right hub stud 3",
    "table 1",
    "table 2",
    "base_link",
    "arm_link_1",
    "arm_link_2",
    "arm_link_3",
];

/// splitmix64: a well-mixed 64-bit hash of `x`.
fn mix(x: u64) -> u64 {
    slhap_sim::seed::finalise(x.wrapping_add(slhap_sim::seed::GOLDEN))
}

/// A number in [0, 1) determined by the seed and two indices.
fn unit(seed: u64, a: u64, b: u64) -> f64 {
    (mix(seed ^ mix(a ^ mix(b))) >> 11) as f64 / (1u64 << 53) as f64
}

/// The calls the sample narrates, cycling through every primitive.
fn sample_calls(n: usize) -> Vec<PrimitiveCall> {
    let cycle = [
        (Primitive::Unscrew, "nut 1", "left hub stud 1"),
        (Primitive::PutDownNut, "nut 1", "table 1"),
        (Primitive::Unhang, "tire", "left hub"),
        (Primitive::PutDownTire, "tire", "table 2"),
        (Primitive::PickUpTire, "tire", "table 2"),
        (Primitive::Hang, "tire", "right hub"),
        (Primitive::PickUpNut, "nut 1", "table 1"),
        (Primitive::Screw, "nut 1", "right hub stud 1"),
    ];
    (0..n)
        .map(|i| {
            let (primitive, target, reference) = cycle[i % cycle.len()];
            PrimitiveCall { primitive, target: target.into(), reference: reference.into() }
        })
        .collect()
}

/// A sample demonstration of `frames` frames at 100 Hz, all of it determined by `seed`.
pub fn sample_demonstration(seed: u64, frames: usize) -> Demonstration {
    let frame_names: Vec<String> = SAMPLE_FRAMES.iter().map(|s| s.to_string()).collect();
    let n = frame_names.len();
    let phase = unit(seed, 0, 0) * std::f64::consts::TAU;
    // Resting places of the objects on a 5 x 4 grid, 0.3 m apart.
    let rest: Vec<Vector3<f64>> =
        (0..n).map(|j| Vector3::new(0.3 * (j % 5) as f64, 0.3 * (j / 5) as f64, 0.7 + 0.01 * unit(seed, 1, j as u64))).collect();
    let mocap: Vec<MocapFrame> = (0..frames)
        .map(|k| {
            // k / rate is on the nanosecond grid, so the time reads back exactly.
            let time = k as f64 / SAMPLE_RATE_HZ;
            let poses = (0..n)
                .map(|j| {
                    if unit(seed, 2 + k as u64, j as u64) < 0.01 {
                        return None; // a lost marker
                    }
                    let noise = |axis: u64| 0.002 * (unit(seed, 3 + 3 * k as u64 + axis, j as u64) - 0.5);
                    let moving = if j == 0 { 1.0 } else { 0.05 };
                    let p = rest[j]
                        + moving
                            * Vector3::new(0.4 * (0.5 * time + phase).sin(), 0.3 * (0.3 * time + phase).cos(), 0.1 * (0.7 * time).sin())
                        + Vector3::new(noise(0), noise(1), noise(2));
                    Some(Isometry3::new(p, Vector3::new(0.1 * (time + j as f64).sin(), 0.05 * j as f64, moving * (0.4 * time + phase))))
                })
                .collect();
            MocapFrame { time, poses }
        })
        .collect();
    let duration = frames as f64 / SAMPLE_RATE_HZ;
    let calls = sample_calls(((duration / 2.0) as usize).max(1));
    let mut narration = Vec::new();
    let mut ground_truth = Vec::new();
    for (i, call) in calls.iter().enumerate() {
        let start = 2.0 * i as f64 + 0.3 + 0.4 * unit(seed, 100, i as u64);
        let end = start + 1.2 + 0.3 * unit(seed, 101, i as u64);
        let which = (mix(seed ^ i as u64) % phrasings(call.primitive).len() as u64) as usize;
        // True invariant: `which` is below the number of phrasings.
        let text = render_narration(call, which).expect("a phrasing index in range");
        let onset = (start + 0.6 * (unit(seed, 102, i as u64) - 0.5)).max(0.0);
        narration.push(Utterance { duration: 0.35 * text.split_whitespace().count() as f64 / 1.7, text, call: call.clone(), onset });
        ground_truth.push(PrimitiveSpan {
            index: i,
            call: call.clone(),
            start,
            end,
            start_band: [start - 0.15, start + 0.1],
            end_band: [end - 0.1, end + 0.2],
            essential: [start + 0.3, end - 0.25],
            corrections: (mix(seed ^ (i as u64 + 77)) % 3) as u32,
            transition_start: (start - 0.5).max(0.0),
            false_starts: (mix(seed ^ (i as u64 + 78)) % 2) as u32,
            regrasps: 0,
            hesitations: (mix(seed ^ (i as u64 + 79)) % 2) as u32,
            narration: if i == 1 { NarrationTruth::WrongReference { said: "right hub stud 3".into() } } else { NarrationTruth::Spoken },
        });
    }
    let joint_names: Vec<String> = (1..=5).map(|i| format!("arm_joint_{i}")).collect();
    let joint_states = (0..frames)
        .step_by(10)
        .map(|k| {
            let time = k as f64 / SAMPLE_RATE_HZ;
            let positions: Vec<f64> = (0..5).map(|i| (0.2 * time + i as f64 + phase).sin()).collect();
            let velocities: Vec<f64> = (0..5).map(|i| 0.2 * (0.2 * time + i as f64 + phase).cos()).collect();
            let efforts: Vec<f64> = (0..5).map(|i| 0.5 * unit(seed, 200 + k as u64, i) - 0.25).collect();
            JointStateSample { time, names: joint_names.clone(), positions, velocities, efforts }
        })
        .collect();
    let snapshot = |demo: usize, phase: SnapshotPhase, time: f64| {
        let mut features = BTreeMap::new();
        for (j, name) in ["base_link", "nut_1"].iter().enumerate() {
            for (a, suffix) in slhap_sim::demonstration::POSE_SUFFIXES.iter().enumerate() {
                features.insert(format!("{name}_{suffix}"), Some(unit(seed, 300 + demo as u64 + j as u64, a as u64)));
            }
        }
        for i in 1..=5 {
            features.insert(format!("arm_joint_{i}"), Some(unit(seed, 400 + demo as u64, i)));
        }
        if phase == SnapshotPhase::End {
            features.insert("nut_1_x".into(), None); // a lost marker
        }
        FeatureSnapshot { demo, phase, time, features, labels: BTreeMap::new() }
    };
    let snapshots = vec![snapshot(0, SnapshotPhase::Start, 0.0), snapshot(0, SnapshotPhase::End, duration.max(0.01) - 0.01)];
    let visuals = frame_names
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let kind = if name == "hand" {
                VisualKind::Sphere { diameter: 0.04 }
            } else if name.starts_with("table") || name.contains("link") {
                VisualKind::Cube { size: [0.05 + 0.01 * j as f64, 0.04, 0.03] }
            } else {
                VisualKind::Cylinder { diameter: 0.01 + 0.002 * j as f64, height: 0.02 }
            };
            VisualShape {
                frame: name.clone(),
                id: format!("{name}/shape"),
                kind,
                pose: Isometry3::translation(0.0, 0.0, 0.01),
                color: [0.2, 0.4 + 0.02 * j as f32, 0.8, 1.0],
            }
        })
        .collect();
    let meta = DemoMeta {
        kind: RecordKind::Demonstration,
        plan: "sample".into(),
        steps: calls,
        user: "user 1".into(),
        user_style: BTreeMap::from([("speed".to_string(), 0.8 + 0.4 * unit(seed, 500, 0)), ("pause".to_string(), 0.25)]),
        seed,
        noise: NoiseParams::default(),
        scene: "sample".into(),
        generator: format!("slhap-recorder {} sample", env!("CARGO_PKG_VERSION")),
        extra: BTreeMap::from([("note".to_string(), "synthetic sample, not a simulation".to_string())]),
    };
    Demonstration {
        meta,
        frame_names,
        frames: mocap,
        narration,
        ground_truth,
        snapshots,
        joint_states,
        visuals,
        scene_file: ("sample_scene.toml".into(), format!("# synthetic sample scene (seed {seed})\nname = \"sample\"\n")),
        urdf_file: Some((
            "youbot.urdf".into(),
            "<?xml version=\"1.0\"?>\n<robot name=\"youbot\"><link name=\"base_link\"/></robot>\n".into(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_fills_every_topic_and_depends_on_the_seed() {
        let d = sample_demonstration(3, 500);
        assert_eq!(d.frames.len(), 500);
        assert_eq!(d.frame_names.len(), 20);
        assert_eq!(d.narration.len(), 2);
        assert_eq!(d.ground_truth.len(), 2);
        assert_eq!(d.joint_states.len(), 50);
        assert_eq!(d.snapshots.len(), 2);
        assert_eq!(d.visuals.len(), 20);
        let lost = d.frames.iter().flat_map(|f| &f.poses).filter(|p| p.is_none()).count();
        assert!((30..=170).contains(&lost), "about 1 % of 10000 poses lost, got {lost}");
        assert_eq!(d, sample_demonstration(3, 500));
        assert_ne!(d, sample_demonstration(4, 500));
    }
}
