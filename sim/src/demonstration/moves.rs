//! The youBot *move* demonstrations of seed 002 (sec. 5.5) in the work
//! arena: from randomised start states (and, for the relative experiments,
//! randomised object placements) the robot is driven by its own controllers
//! to the experiment's goal, as the original teleoperated and kinesthetic
//! demonstrations were, and a feature snapshot is taken at the start and at
//! the end. Features are named as the original teleoperation recorder named
//! them: `<frame>_x`, `_y`, `_z`, `_ox`, `_oy`, `_oz`, `_ow` for every robot
//! link, object and platform, and `arm_joint_1..5`.

use super::record::*;
use crate::robot::{BasePose, IkOptions, IkTarget, Orientation, solve_ik};
use crate::scene::{ObjectId, ObjectKind, Scene, ShapeSpec};
use crate::seed::derive;
use crate::{SimError, World};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

/// The four experiments of seed 002 sec. 5.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MoveExperiment {
    /// Move the base to a fixed pose in the arena.
    BaseAbsolute,
    /// Move the base to a pose relative to object 1 (wherever it is).
    BaseRelative,
    /// Move the arm to a fixed joint configuration ("look at platform").
    ArmAbsolute,
    /// Move the tool tip to a pose relative to object 1.
    ArmRelative,
}

impl MoveExperiment {
    /// All four, in the seed's order.
    pub const ALL: [MoveExperiment; 4] =
        [MoveExperiment::BaseAbsolute, MoveExperiment::BaseRelative, MoveExperiment::ArmAbsolute, MoveExperiment::ArmRelative];

    /// The command-line name (`base-absolute`, ...).
    pub fn name(self) -> &'static str {
        match self {
            MoveExperiment::BaseAbsolute => "base-absolute",
            MoveExperiment::BaseRelative => "base-relative",
            MoveExperiment::ArmAbsolute => "arm-absolute",
            MoveExperiment::ArmRelative => "arm-relative",
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<MoveExperiment> {
        MoveExperiment::ALL.into_iter().find(|e| e.name() == s)
    }
}

/// The object the relative experiments are taught against.
pub const OBJECT_1: &str = "cube";
/// The second object of the arena's templates.
pub const OBJECT_2: &str = "cylinder";
/// The taught goal of base-absolute (x, y, yaw).
pub const BASE_GOAL: [f64; 3] = [-0.30, 0.28, 0.9];
/// The taught base pose relative to object 1, in its frame (x, y, yaw).
pub const BASE_FROM_OBJECT: [f64; 3] = [-0.52, 0.0, 0.0];
/// The taught "look at platform" arm configuration of arm-absolute (rad).
pub const ARM_GOAL: [f64; 5] = [2.95, 0.55, -1.40, 2.60, 2.95];
/// The taught fingertip position relative to object 1's top (m), pointing
/// down.
pub const TIP_ABOVE_OBJECT: f64 = 0.04;

/// How precisely a person reaches a taught goal when teleoperating.
const TEACH_POS_SD: f64 = 0.008;
const TEACH_YAW_SD: f64 = 0.02;
const TEACH_JOINT_SD: f64 = 0.01;

/// The platforms of the arena as (centre, half extents, top height).
fn platforms(scene: &Scene) -> Vec<(ObjectId, [f64; 2], [f64; 2], f64)> {
    scene
        .of_kind(ObjectKind::Platform)
        .into_iter()
        .filter_map(|id| match scene.get(id).shape {
            ShapeSpec::Box { size, .. } => {
                let t = scene.get(id).pose.translation.vector;
                Some((id, [t.x, t.y], [size[0] / 2.0, size[1] / 2.0], size[2]))
            }
            _ => None,
        })
        .collect()
}

/// Whether the base footprint (0.58 × 0.38 m, plus 3 cm) at `b` is clear
/// of every platform and inside the arena.
fn footprint_clear(b: &BasePose, plats: &[(ObjectId, [f64; 2], [f64; 2], f64)]) -> bool {
    let (hx, hy) = (0.29 + 0.015, 0.19 + 0.015);
    let (c, s) = (b.yaw.cos(), b.yaw.sin());
    let corners: Vec<[f64; 2]> =
        [(hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)].iter().map(|(x, y)| [b.x + c * x - s * y, b.y + s * x + c * y]).collect();
    if b.x.abs() > 2.2 || b.y.abs() > 2.2 {
        return false;
    }
    plats.iter().all(|(_, p, h, _)| {
        // Separating axes of two rectangles: the platform's (world) axes and
        // the base's axes.
        let plat: Vec<[f64; 2]> =
            [(h[0], h[1]), (h[0], -h[1]), (-h[0], h[1]), (-h[0], -h[1])].iter().map(|(x, y)| [p[0] + x, p[1] + y]).collect();
        let axes = [[1.0, 0.0], [0.0, 1.0], [c, s], [-s, c]];
        axes.iter().any(|a| {
            let proj = |pts: &[[f64; 2]]| {
                let v: Vec<f64> = pts.iter().map(|q| q[0] * a[0] + q[1] * a[1]).collect();
                (v.iter().cloned().fold(f64::MAX, f64::min), v.iter().cloned().fold(f64::MIN, f64::max))
            };
            let (a0, a1) = proj(&corners);
            let (b0, b1) = proj(&plat);
            a1 < b0 || b1 < a0
        })
    })
}

/// Whether the straight base path from `a` to `b` stays clear.
fn path_clear(a: &BasePose, b: &BasePose, plats: &[(ObjectId, [f64; 2], [f64; 2], f64)]) -> bool {
    let n = 40;
    (0..=n).all(|k| {
        let t = k as f64 / n as f64;
        let dyaw = crate::angle::wrap_angle(b.yaw - a.yaw);
        footprint_clear(&BasePose::new(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.yaw + dyaw * t), plats)
    })
}

fn gauss(rng: &mut ChaCha8Rng, sd: f64) -> f64 {
    Normal::new(0.0, sd).map(|d| d.sample(rng)).unwrap_or(0.0)
}

/// The feature snapshot of the world now, with measurement noise.
pub fn feature_snapshot(world: &World, noise: &NoiseParams, rng: &mut ChaCha8Rng) -> Result<BTreeMap<String, Option<f64>>, SimError> {
    let mut f = BTreeMap::new();
    let robot = world.youbot().ok_or(SimError::NoRobot)?;
    for (i, q) in robot.state().arm.iter().enumerate() {
        f.insert(
            format!("arm_joint_{}", i + 1),
            Some(q + if noise.rotation_sd > 0.0 { gauss(rng, noise.rotation_sd / 10.0) } else { 0.0 }),
        );
    }
    let mut frames: Vec<(String, Isometry3<f64>)> = world.youbot_link_poses()?;
    for (i, o) in world.scene().objects.iter().enumerate() {
        if o.kind != ObjectKind::Floor {
            frames.push((o.name.replace(' ', "_"), world.object_pose(ObjectId(i))));
        }
    }
    for (name, p) in frames {
        let t = p.translation.vector;
        let n = |rng: &mut ChaCha8Rng| {
            if noise.position_sd > 0.0 { gauss(rng, noise.position_sd) } else { 0.0 }
        };
        let q = if noise.rotation_sd > 0.0 {
            let d = Vector3::new(gauss(rng, noise.rotation_sd), gauss(rng, noise.rotation_sd), gauss(rng, noise.rotation_sd));
            UnitQuaternion::from_scaled_axis(d) * p.rotation
        } else {
            p.rotation
        };
        let qq = q.quaternion();
        for (suffix, v) in POSE_SUFFIXES.iter().zip([t.x + n(rng), t.y + n(rng), t.z + n(rng), qq.i, qq.j, qq.k, qq.w]) {
            f.insert(format!("{name}_{suffix}"), Some(v));
        }
    }
    Ok(f)
}

/// Records `count` demonstrations of `experiment` in the work arena.
pub fn demonstrate_moves(
    scene: &Scene,
    experiment: MoveExperiment,
    count: usize,
    seed: u64,
    noise: &NoiseParams,
) -> Result<Demonstration, SimError> {
    if scene.robot.is_none() {
        return Err(SimError::NoRobot);
    }
    for name in [OBJECT_1, OBJECT_2] {
        if scene.object(name).is_none() {
            return Err(SimError::UnknownObject(name.to_string()));
        }
    }
    let plats = platforms(scene);
    if plats.is_empty() {
        return Err(SimError::Invalid { what: "scene".into(), why: format!("`{}` has no platforms", scene.name) });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(derive(seed, 0x4d4f_5645));
    let mut noise_rng = ChaCha8Rng::seed_from_u64(derive(seed, 0x4e4f_4953));
    let mut snapshots = Vec::with_capacity(2 * count);
    let mut frames = Vec::new();
    let mut joint_states = Vec::new();
    let mut time = 0.0;
    let mut attempts = 0;
    let mut demo = 0;
    while demo < count {
        attempts += 1;
        if attempts > 40 * count + 40 {
            return Err(SimError::Invalid {
                what: "experiment".into(),
                why: format!("could not set up {} reachable demonstrations", count),
            });
        }
        let mut world = World::new(scene)?;
        let Some(setup) = set_up(&mut world, experiment, &plats, &mut rng)? else {
            continue;
        };
        world.step_for(0.3);
        let start = feature_snapshot(&world, noise, &mut noise_rng)?;
        let t_start = on_ns_grid(time + world.time());
        // Drive there with the robot's own controllers.
        let bot = world.youbot_mut().ok_or(SimError::NoRobot)?;
        match setup {
            Goal::Base(b) => {
                let d = bot.state().base;
                let dist = ((b.x - d.x).powi(2) + (b.y - d.y).powi(2)).sqrt();
                bot.move_base_to(&b, (dist / 0.3).max(1.0) + 0.5 * (b.yaw - d.yaw).abs());
            }
            Goal::Arm(q) => {
                let d = (0..5).map(|i| (q[i] - bot.state().arm[i]).abs()).fold(0.0, f64::max);
                bot.move_arm_to(&q, (d / 1.0).max(1.0));
            }
        }
        let mut guard = 0;
        while !world.youbot().is_some_and(|r| r.is_idle()) && guard < 30 * 480 {
            world.step();
            guard += 1;
            if guard % 48 == 0 {
                if let Some(r) = world.youbot() {
                    let s = r.state();
                    let mut names: Vec<String> = crate::robot::ARM_JOINTS.iter().map(|s| s.to_string()).collect();
                    names.extend(["base_x", "base_y", "base_yaw"].iter().map(|s| s.to_string()));
                    let mut pos = s.arm.to_vec();
                    pos.extend([s.base.x, s.base.y, s.base.yaw]);
                    let mut vel = s.arm_velocity.to_vec();
                    vel.extend(s.base_velocity);
                    let mut eff = s.arm_effort.to_vec();
                    eff.extend([0.0; 3]);
                    joint_states.push(JointStateSample {
                        time: on_ns_grid(time + world.time()),
                        names,
                        positions: pos,
                        velocities: vel,
                        efforts: eff,
                    });
                }
            }
        }
        world.step_for(0.5);
        world.check_finite()?;
        // The move must have arrived (a platform in the way is a failed
        // set-up, not a demonstration).
        let arrived = match setup {
            Goal::Base(b) => {
                let s = world.youbot().map(|r| r.state().base).unwrap_or_default();
                ((s.x - b.x).powi(2) + (s.y - b.y).powi(2)).sqrt() < 0.01
            }
            Goal::Arm(q) => world.youbot().is_some_and(|r| (0..5).all(|i| (r.state().arm[i] - q[i]).abs() < 0.02)),
        };
        if !arrived {
            continue;
        }
        let end = feature_snapshot(&world, noise, &mut noise_rng)?;
        snapshots.push(FeatureSnapshot { demo, phase: SnapshotPhase::Start, time: t_start, features: start, labels: BTreeMap::new() });
        snapshots.push(FeatureSnapshot {
            demo,
            phase: SnapshotPhase::End,
            time: on_ns_grid(time + world.time()),
            features: end,
            labels: BTreeMap::new(),
        });
        // One pose frame per demonstration end, so viewers can show it.
        let names: Vec<String> = world.youbot_link_poses()?.into_iter().map(|(n, _)| n).collect();
        let poses = world.youbot_link_poses()?.into_iter().map(|(_, p)| Some(p)).collect();
        if frames.is_empty() {
            frames.reserve(count);
        }
        frames.push((names, MocapFrame { time: on_ns_grid(time + world.time()), poses }));
        time += world.time() + 1.0;
        demo += 1;
    }
    let frame_names = frames.first().map(|(n, _)| n.clone()).unwrap_or_default();
    let mut extra = BTreeMap::new();
    extra.insert("experiment".into(), experiment.name().to_string());
    extra.insert("object_1".into(), OBJECT_1.to_string());
    extra.insert("object_2".into(), OBJECT_2.to_string());
    extra.insert("demonstrations".into(), count.to_string());
    extra.insert("attempts".into(), attempts.to_string());
    Ok(Demonstration {
        meta: DemoMeta {
            kind: RecordKind::Moves,
            plan: format!("moves:{}", experiment.name()),
            steps: Vec::new(),
            user: "teleoperator".into(),
            user_style: BTreeMap::new(),
            seed,
            noise: *noise,
            scene: scene.name.clone(),
            generator: format!("slhap {}", env!("CARGO_PKG_VERSION")),
            extra,
        },
        frame_names,
        frames: frames.into_iter().map(|(_, f)| f).collect(),
        narration: Vec::new(),
        ground_truth: Vec::new(),
        snapshots,
        joint_states,
        visuals: super::scene_visuals(scene),
        scene_file: scene.attachment(),
        urdf_file: scene.urdf_attachment(),
    })
}

/// What a demonstration drives to.
#[derive(Debug, Clone, Copy)]
enum Goal {
    Base(BasePose),
    Arm([f64; 5]),
}

/// Places an item on a random platform, near its edge, facing a random way
/// (object 1 always faces the platform's centre so that the base can stand
/// in front of it).
fn place_item(
    world: &mut World,
    name: &str,
    plats: &[(ObjectId, [f64; 2], [f64; 2], f64)],
    rng: &mut ChaCha8Rng,
    taken: &mut Vec<[f64; 2]>,
) -> Result<(Isometry3<f64>, [f64; 2]), SimError> {
    let id = world.id(name)?;
    for _ in 0..50 {
        let (_, c, h, top) = plats[rng.random_range(0..plats.len())];
        let a: f64 = rng.random_range(0.0..TAU);
        // Near the platform's edge (within the arm's reach from beside it).
        let r = rng.random_range(0.11..(h[0].min(h[1]) - 0.035).max(0.111));
        let p = [c[0] + r * a.cos(), c[1] + r * a.sin()];
        if taken.iter().any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < 0.08) {
            continue;
        }
        // Object x points towards the platform's centre.
        let yaw = (c[1] - p[1]).atan2(c[0] - p[0]);
        let pose = Isometry3::from_parts(Translation3::new(p[0], p[1], top), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw));
        world.set_object_pose(id, &pose)?;
        taken.push(p);
        return Ok((pose, c));
    }
    Err(SimError::Invalid { what: "placement".into(), why: format!("no free spot for `{name}`") })
}

fn random_arm(world: &World, rng: &mut ChaCha8Rng) -> [f64; 5] {
    let m = &world.youbot().map(|r| r.model.clone());
    let Some(m) = m else { return [0.0; 5] };
    loop {
        let mut q = [0.0; 5];
        for i in 0..5 {
            let (lo, hi) = m.arm_limits[i];
            q[i] = rng.random_range(lo..hi);
        }
        let poses = m.link_poses(&BasePose::default(), &q, [0.0; 2]);
        if poses.iter().skip(2).all(|p| p.translation.z > 0.2) && m.tip_pose(&BasePose::default(), &q).translation.z > 0.2 {
            return q;
        }
    }
}

fn random_base(rng: &mut ChaCha8Rng, plats: &[(ObjectId, [f64; 2], [f64; 2], f64)]) -> BasePose {
    loop {
        let b = BasePose::new(rng.random_range(-0.6..0.6), rng.random_range(-0.6..0.6), rng.random_range(-PI..PI));
        if footprint_clear(&b, plats) {
            return b;
        }
    }
}

fn set_up(
    world: &mut World,
    e: MoveExperiment,
    plats: &[(ObjectId, [f64; 2], [f64; 2], f64)],
    rng: &mut ChaCha8Rng,
) -> Result<Option<Goal>, SimError> {
    // Re-place every item, in every experiment: what is not taught varies.
    let mut taken = Vec::new();
    let items: Vec<String> = world.scene().of_kind(ObjectKind::Item).into_iter().map(|i| world.scene().get(i).name.clone()).collect();
    let mut object1 = None;
    for name in &items {
        let placed = place_item(world, name, plats, rng, &mut taken)?;
        if name == OBJECT_1 {
            object1 = Some(placed);
        }
    }
    let Some((o1, _)) = object1 else {
        return Err(SimError::UnknownObject(OBJECT_1.into()));
    };
    let model = world.youbot().map(|r| r.model.clone()).ok_or(SimError::NoRobot)?;
    let start_arm = random_arm(world, rng);
    let fingers = [rng.random_range(0.0..0.0115); 2];
    Ok(match e {
        MoveExperiment::BaseAbsolute | MoveExperiment::BaseRelative => {
            let goal = if e == MoveExperiment::BaseAbsolute {
                BasePose::new(
                    BASE_GOAL[0] + gauss(rng, TEACH_POS_SD),
                    BASE_GOAL[1] + gauss(rng, TEACH_POS_SD),
                    BASE_GOAL[2] + gauss(rng, TEACH_YAW_SD),
                )
            } else {
                let o_yaw = o1.rotation.euler_angles().2;
                let off = o1 * nalgebra::Point3::new(BASE_FROM_OBJECT[0], BASE_FROM_OBJECT[1], 0.0);
                BasePose::new(
                    off.x + gauss(rng, TEACH_POS_SD),
                    off.y + gauss(rng, TEACH_POS_SD),
                    o_yaw + BASE_FROM_OBJECT[2] + gauss(rng, TEACH_YAW_SD),
                )
            };
            if !footprint_clear(&goal, plats) {
                return Ok(None);
            }
            let start = random_base(rng, plats);
            if !path_clear(&start, &goal, plats) || ((start.x - goal.x).hypot(start.y - goal.y) < 0.2) {
                return Ok(None);
            }
            world.teleport_youbot(&start, &start_arm, fingers)?;
            Some(Goal::Base(goal))
        }
        MoveExperiment::ArmAbsolute => {
            let base = random_base(rng, plats);
            world.teleport_youbot(&base, &start_arm, fingers)?;
            let mut q = ARM_GOAL;
            for v in &mut q {
                *v += gauss(rng, TEACH_JOINT_SD);
            }
            model.within_limits(&q, 0.0).then_some(Goal::Arm(q))
        }
        MoveExperiment::ArmRelative => {
            // The base stands somewhere in front of object 1, within reach.
            let o_yaw = o1.rotation.euler_angles().2;
            // Stand just off the platform's edge, facing the object.
            let edge = plats
                .iter()
                .find(|(_, c, h, _)| (o1.translation.x - c[0]).abs() <= h[0] && (o1.translation.y - c[1]).abs() <= h[1])
                .map(|(_, c, h, _)| h[0].min(h[1]) - (o1.translation.x - c[0]).hypot(o1.translation.y - c[1]))
                .unwrap_or(0.05);
            let reach = 0.305 + edge.max(0.0) + rng.random_range(0.0..0.04);
            let side = rng.random_range(-0.25..0.25);
            let yaw = o_yaw + side;
            let base = BasePose::new(o1.translation.x - reach * yaw.cos(), o1.translation.y - reach * yaw.sin(), yaw + gauss(rng, 0.1));
            if !footprint_clear(&base, plats) {
                return Ok(None);
            }
            world.teleport_youbot(&base, &start_arm, fingers)?;
            let top = match world.scene().object(OBJECT_1).map(|o| &o.shape) {
                Some(ShapeSpec::Box { size, .. }) => size[2],
                Some(ShapeSpec::Cylinder { length, .. }) => *length,
                _ => 0.03,
            };
            let target = IkTarget {
                position: o1.translation.vector
                    + Vector3::new(gauss(rng, TEACH_POS_SD / 2.0), gauss(rng, TEACH_POS_SD / 2.0), top + TIP_ABOVE_OBJECT),
                orientation: Orientation::Axis(Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0))),
            };
            let seed_arm = crate::robot::FORWARD;
            match solve_ik(&model, &target, &base, &seed_arm, &IkOptions { move_base: false, ..IkOptions::default() }) {
                Ok(sol) => Some(Goal::Arm(sol.arm)),
                Err(_) => None,
            }
        }
    })
}

/// Rounds a time to whole nanoseconds, the resolution of MCAP log times, so
/// that a recorded time reads back exactly.
fn on_ns_grid(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}
