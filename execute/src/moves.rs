//! Executing a learned *move*: from the winning relevance template, predict the goal for a new
//! start state and make the youBot in the sim reach it with its own controllers (base planar
//! PD, arm PD) and inverse kinematics; success when the template's features end within
//! tolerance of the prediction (`Goal::check`).
//!
//! A trial: the world is put in a new start state (objects and robot as a fresh
//! demonstration's start snapshot has them), settles for 0.3 s, and a start snapshot is taken
//! with the recorder's noise. The goal is predicted from that snapshot. Then the base drives
//! to the goal's base pose, the arm to the goal's joint angles, and the tool tip to the goal's
//! tool-tip pose by IK with the base held (the base moves only when the arm alone cannot
//! reach); the robot settles 0.5 s and the end snapshot is taken and checked.

use crate::drive::{drive_arm, drive_base};
use crate::error::{Context as _, Result};
use crate::experiments::generate_pool;
use crate::{ProgressFn, bail};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use slhap_learning::relevance::{Demonstration, FrameGoal, FrameRoles, Goal, GoalCheck, KnowledgeBase, Snapshot, predict_goal};
use slhap_sim::demonstration::{MoveExperiment, NoiseParams, feature_snapshot};
use slhap_sim::robot::{ARM_JOINTS, BASE_LINK, BasePose, CANDLE, FORWARD, IkOptions, IkSolution, IkTarget, Orientation, solve_ik};
use slhap_sim::{ObjectId, Scene, World};

/// Seconds the world settles in a new start state before the start snapshot.
const SETTLE_START: f64 = 0.3;
/// Seconds the robot settles after its paths end, before the end snapshot.
const SETTLE_END: f64 = 0.5;
/// Palm position error (m) below which the free-orientation IK iteration stops.
const PALM_TOLERANCE: f64 = 5e-4;

/// One execution from one new start state.
#[derive(Debug, Clone, Serialize)]
pub struct Trial {
    /// Index of the start state.
    pub index: usize,
    /// Every target of the goal met.
    pub success: bool,
    /// Why the trial could not run to the check (unreachable goal, missing value), if so.
    pub error: Option<String>,
    /// The targets checked against the end state.
    pub check: Option<GoalCheck>,
    /// The goal predicted for this start state.
    pub goal: Option<Goal>,
    /// Simulated time the motion took (s).
    pub motion_seconds: f64,
}

/// Execution of one experiment's winning template from several new start states.
#[derive(Debug, Clone, Serialize)]
pub struct ExecutionReport {
    /// Experiment name.
    pub experiment: String,
    /// Template executed.
    pub template: String,
    /// Demonstrations the template and goal were learned from.
    pub demonstrations: usize,
    /// Trials that met every target.
    pub successes: usize,
    /// Every trial, in start-state order.
    pub trials: Vec<Trial>,
}

impl ExecutionReport {
    /// One line per failed trial: its index and the error or the targets missed.
    pub fn failures(&self) -> Vec<String> {
        self.trials
            .iter()
            .filter(|t| !t.success)
            .map(|t| match (&t.error, &t.check) {
                (Some(e), _) => format!("start {}: {e}", t.index),
                (None, Some(c)) => {
                    let missed: Vec<String> = c
                        .targets
                        .iter()
                        .filter(|x| !x.within)
                        .map(|x| format!("{} {:.4} vs {:.4} ± {:.4}", x.feature, x.reached, x.target, x.tolerance))
                        .collect();
                    format!("start {}: {}", t.index, missed.join(", "))
                }
                (None, None) => format!("start {}", t.index),
            })
            .collect()
    }
}

/// Executes `template` (learned from `demos`) from `count` new start states of experiment `e`.
///
/// The start states are the start snapshots of `count` fresh demonstrations of `e` generated
/// with `seed` (so they are drawn exactly as the taught ones were, and none was taught).
/// Trials run in parallel; results are in start-state order. `progress` hears of each trial.
#[allow(clippy::too_many_arguments)]
pub fn execute_experiment(
    scene: &Scene,
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    e: MoveExperiment,
    demos: &[Demonstration],
    template: &str,
    count: usize,
    seed: u64,
    noise: &NoiseParams,
    progress: ProgressFn,
) -> Result<ExecutionReport> {
    let starts = generate_pool(scene, e, count, seed, noise).context_with(|| "generating new start states".to_string())?.demos;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let trials: Vec<Trial> = starts
        .par_iter()
        .enumerate()
        .map(|(i, d)| {
            let t = run_trial(scene, kb, roles, demos, template, &d.start, noise, slhap_sim::seed::derive(seed, 1000 + i as u64 + 1), i);
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(&crate::Progress::new("executing predicted goals", n, count));
            t
        })
        .collect();
    Ok(ExecutionReport {
        experiment: e.name().to_string(),
        template: template.to_string(),
        demonstrations: demos.len(),
        successes: trials.iter().filter(|t| t.success).count(),
        trials,
    })
}

/// One trial from the start state `start` (a recorded snapshot); never fails, errors go into the trial.
#[allow(clippy::too_many_arguments)]
pub fn run_trial(
    scene: &Scene,
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    demos: &[Demonstration],
    template: &str,
    start: &Snapshot,
    noise: &NoiseParams,
    seed: u64,
    index: usize,
) -> Trial {
    let mut goal_out = None;
    let mut motion = 0.0;
    let result = (|| -> Result<GoalCheck> {
        let mut world = world_at(scene, start)?;
        world.step_for(SETTLE_START);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s0 = Snapshot(feature_snapshot(&world, noise, &mut rng)?);
        let goal = predict_goal(kb, roles, demos, template, &s0)?;
        goal_out = Some(goal.clone());
        let t0 = world.time();
        drive_to_goal(&mut world, kb, roles, &goal)?;
        motion = world.time() - t0;
        world.step_for(SETTLE_END);
        world.check_finite()?;
        let s1 = Snapshot(feature_snapshot(&world, noise, &mut rng)?);
        Ok(goal.check(kb, roles, &s0, &s1)?)
    })();
    match result {
        Ok(check) => Trial { index, success: check.success, error: None, check: Some(check), goal: goal_out, motion_seconds: motion },
        Err(e) => Trial { index, success: false, error: Some(format!("{e:#}")), check: None, goal: goal_out, motion_seconds: motion },
    }
}

/// The pose of `frame` in a snapshot (`<frame>_x .. _ow`), or an error naming the missing key.
fn snapshot_pose(s: &Snapshot, frame: &str) -> Result<Isometry3<f64>> {
    let v = |suffix: &str| {
        let key = format!("{frame}_{suffix}");
        s.get(&key).filter(|x| x.is_finite()).ok_or_else(|| crate::invalid!("start state: value `{key}` is missing or not a number"))
    };
    let q = nalgebra::Quaternion::new(v("ow")?, v("ox")?, v("oy")?, v("oz")?);
    // Every component is finite (checked above), so the norm is a number.
    if q.norm() <= 0.5 {
        bail!("start state: quaternion of `{frame}` has norm {}, expected 1", q.norm());
    }
    Ok(Isometry3::from_parts(Translation3::new(v("x")?, v("y")?, v("z")?), UnitQuaternion::from_quaternion(q)))
}

/// A world of `scene` in the state a snapshot records: every movable object at its recorded
/// pose, the youBot's base at the recorded `base_link` pose and its arm at the recorded joints.
pub fn world_at(scene: &Scene, s: &Snapshot) -> Result<World> {
    let mut world = World::new(scene)?;
    for (i, o) in scene.objects.iter().enumerate() {
        if o.is_dynamic() {
            let pose = snapshot_pose(s, &o.name.replace(' ', "_"))?;
            world.set_object_pose(ObjectId(i), &pose)?;
        }
    }
    let b = snapshot_pose(s, BASE_LINK)?;
    let base = BasePose::new(b.translation.x, b.translation.y, b.rotation.euler_angles().2);
    let mut arm = [0.0; 5];
    for (q, name) in arm.iter_mut().zip(ARM_JOINTS) {
        *q = s
            .get(name)
            .filter(|x| x.is_finite())
            .ok_or_else(|| crate::invalid!("start state: value `{name}` is missing or not a number"))?;
    }
    world.teleport_youbot(&base, &arm, [0.0; 2])?;
    Ok(world)
}

/// Commands the robot to the goal: base pose, then joint angles, then the tool-tip pose.
pub fn drive_to_goal(world: &mut World, kb: &KnowledgeBase, roles: &FrameRoles, goal: &Goal) -> Result<()> {
    let base_frame = kb.resolve_role("base", roles, "execution")?;
    let tip_frame = kb.resolve_role("tool_tip", roles, "execution")?;
    let mut base_goal = None;
    let mut tip_goal = None;
    for f in &goal.frames {
        if f.frame == base_frame {
            base_goal = Some(f);
        } else if f.frame == tip_frame {
            tip_goal = Some(f);
        } else {
            bail!("template `{}` sets the pose of `{}`; the youBot drives only `{base_frame}` and `{tip_frame}`", goal.template, f.frame);
        }
    }
    if let Some(f) = base_goal {
        let now = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?.state().base;
        let yaw = if f.orientation_constrained { yaw_of(f.orientation) } else { now.yaw };
        drive_base(world, &BasePose::new(f.position[0], f.position[1], yaw))?;
    }
    if !goal.values.is_empty() {
        let mut q = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?.state().arm;
        for (key, v) in &goal.values {
            let Some(i) = ARM_JOINTS.iter().position(|j| j == key) else {
                bail!("template `{}` sets `{key}`; the youBot's joints are {}", goal.template, ARM_JOINTS.join(", "));
            };
            q[i] = *v;
        }
        drive_arm(world, &q)?;
    }
    if let Some(f) = tip_goal {
        let sol = solve_tool_tip(world, &tip_frame, f)?;
        let now = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?.state().base;
        if (sol.base.x - now.x).hypot(sol.base.y - now.y) > 1e-4 || slhap_sim::angle::wrap_angle(sol.base.yaw - now.yaw).abs() > 1e-4 {
            drive_base(world, &sol.base)?;
        }
        drive_arm(world, &sol.arm)?;
    }
    Ok(())
}

/// IK tolerances for a goal: 1 mm (a tenth of the knowledge base's length resolution) and
/// 0.05 rad (its angle resolution). A goal orientation relative to an object tilts the tool out
/// of the plane of the youBot's 5-joint arm as far as the object is tilted (a few hundredths
/// of a radian for a cube resting on a platform edge), which no configuration reaches exactly;
/// the solver's default 2 mrad would call such a goal unreachable. `Goal::check` then decides.
fn ik_options() -> IkOptions {
    IkOptions { position_tolerance: 1e-3, orientation_tolerance: 0.05, ..IkOptions::default() }
}

fn yaw_of(q: [f64; 4]) -> f64 {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2])).euler_angles().2
}

/// IK for a goal pose of the tool-tip frame (`frame`, e.g. the gripper palm), through the
/// fingertip the solver works on: fingertip target = goal pose × (frame → fingertip).
///
/// Orientation constrained: the full orientation, else (if the arm's 5 joints cannot give it,
/// e.g. a roll about the approach axis beyond joint 5's limits) the approach axis only. Orientation free: the fingertip position for the palm to land on
/// its target, iterated since the offset turns with the solution's orientation. The base is
/// held; it moves only if the arm alone cannot reach.
fn solve_tool_tip(world: &World, frame: &str, f: &FrameGoal) -> Result<IkSolution> {
    let bot = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?;
    let model = &bot.model;
    let palm = model.tree.link(frame).ok_or_else(|| crate::invalid!("the youBot has no link `{frame}` (the tool tip role)"))?;
    let state = bot.state();
    let (base, arm) = (state.base, state.arm);
    let palm_pose_of = |b: &BasePose, a: &[f64; 5]| model.link_poses(b, a, [0.0; 2])[palm];
    let palm_to_tip = palm_pose_of(&base, &arm).inverse() * model.tip_pose(&base, &arm);
    let q =
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(f.orientation[3], f.orientation[0], f.orientation[1], f.orientation[2]));
    let goal = Isometry3::from_parts(Translation3::new(f.position[0], f.position[1], f.position[2]), q);
    // The arm alone first, with each target and from each seed posture (the current one, the
    // candle, arm forward); the base moves only if none is reachable from where it stands.
    let seeds = [arm, CANDLE, FORWARD];
    let solve = |targets: &[IkTarget]| -> Option<IkSolution> {
        let held = IkOptions { move_base: false, ..ik_options() };
        let with_base = ik_options();
        let attempt = |o: &IkOptions| targets.iter().find_map(|t| seeds.iter().find_map(|s| solve_ik(model, t, &base, s, o).ok()));
        attempt(&held).or_else(|| attempt(&with_base))
    };
    let tip = goal * palm_to_tip;
    if f.orientation_constrained {
        let full = IkTarget { position: tip.translation.vector, orientation: Orientation::Full(tip.rotation) };
        let axis =
            IkTarget { position: tip.translation.vector, orientation: Orientation::Axis(Unit::new_normalize(tip.rotation * Vector3::z())) };
        return solve(&[full, axis]).ok_or_else(|| crate::invalid!("tool-tip goal unreachable at {:?}", f.position));
    }
    let mut rotation = palm_pose_of(&base, &arm).rotation;
    let mut best = None;
    for _ in 0..6 {
        let target = goal.translation.vector + rotation * palm_to_tip.translation.vector;
        let Some(s) = solve(&[IkTarget { position: target, orientation: Orientation::Free }]) else { break };
        let reached = palm_pose_of(&s.base, &s.arm);
        let err = (reached.translation.vector - goal.translation.vector).norm();
        rotation = reached.rotation;
        best = Some(s);
        if err < PALM_TOLERANCE {
            break;
        }
    }
    best.ok_or_else(|| crate::invalid!("tool-tip goal unreachable at {:?}", f.position))
}
