//! Driving the youBot in the World: straight joint-space moves (base and arm together on one
//! minimum-jerk profile, so the executed motion is the checked straight line), joint paths
//! tracked sample by sample with velocity feed-forward, and collision-checked transitions
//! (RRT-Connect in the 8-D base + arm space when the straight move collides); base and arm
//! moves to a target (the move goals); and velocity commands held for a number of physics
//! steps (the agents' actions in the Gymnasium environments).

use crate::collision::{ClearanceKeeping, Config, RobotChecker};
use crate::verdict::{Failure, FailureClass};
use nalgebra::DVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use slhap_learning::plan::{EuclideanSpace, PlanStatus, PlannerParams, Unconstrained, UniformSampler, plan_bidirectional};
use slhap_sim::World;
use slhap_sim::angle::wrap_angle;
use slhap_sim::robot::BasePose;

/// Mean joint speed of a joint-space move (rad/s): the minimum-jerk peak is 1.875× the mean,
/// 1.5 rad/s, under the real π/2 limit.
pub const JOINT_SPEED: f64 = 0.8;
/// Mean base speed of a move (m/s).
pub const BASE_SPEED: f64 = 0.25;
/// Mean base turn rate of a move (rad/s).
pub const YAW_SPEED: f64 = 0.6;
/// Fingertip speed along a Cartesian path (m/s).
pub const CARTESIAN_SPEED: f64 = 0.03;
/// Fingertip turn rate along a Cartesian path (rad/s).
pub const CARTESIAN_TURN: f64 = 0.4;
/// Largest joint speed along a tracked path (rad/s).
pub const TRACK_JOINT_SPEED: f64 = 0.5;
/// Wall-clock limit of one transition's RRT-Connect (s).
pub const TRANSITION_TIME_LIMIT: f64 = 20.0;
/// Iteration budget of one transition's RRT-Connect.
pub const TRANSITION_ITERATIONS: usize = 4000;

fn bot(world: &World) -> Result<&slhap_sim::robot::Youbot, Failure> {
    world.youbot().ok_or_else(|| Failure::new(FailureClass::Contact, "the scene has no youBot"))
}

/// The youBot of `world`, for commands.
pub fn bot_mut(world: &mut World) -> Result<&mut slhap_sim::robot::Youbot, Failure> {
    world.youbot_mut().ok_or_else(|| Failure::new(FailureClass::Contact, "the scene has no youBot"))
}

/// The configuration the controllers track now (the reference, not the measured state, so
/// consecutive commands join without a jump).
pub fn reference(world: &World) -> Result<Config, Failure> {
    let b = bot(world)?;
    Ok(Config { base: b.base_reference(), arm: b.arm_reference() })
}

/// Moves base and arm on one minimum-jerk profile to `to` (yaw unwrapped near the reference).
pub fn move_straight(world: &mut World, to: &Config) -> Result<(), Failure> {
    let from = reference(world)?;
    let to = to.unwrapped_near(&from);
    let dq = (0..5).map(|i| (to.arm[i] - from.arm[i]).abs()).fold(0.0, f64::max);
    let d = (to.base.x - from.base.x).hypot(to.base.y - from.base.y);
    let duration = (dq / JOINT_SPEED).max(d / BASE_SPEED).max((to.base.yaw - from.base.yaw).abs() / YAW_SPEED).max(0.4);
    let b = bot_mut(world)?;
    b.move_base_to(&to.base, duration);
    b.move_arm_to(&to.arm, duration);
    wait_idle(world)?;
    Ok(())
}

/// Tracks the arm along `arm` (with the base held) reaching sample `k` at `times[k]` s after
/// now: linear interpolation with its velocity fed forward, then holds the last sample.
pub fn track_arm(world: &mut World, arm: &[[f64; 5]], times: &[f64]) -> Result<(), Failure> {
    let (Some(last), Some(&end)) = (arm.last(), times.last()) else {
        return Ok(());
    };
    let t0 = world.time();
    let mut k = 0;
    loop {
        let t = world.time() + world.dt() - t0;
        if t > end {
            break;
        }
        while k + 1 < times.len() && times[k + 1] < t {
            k += 1;
        }
        let (q, qd) = if k + 1 < times.len() {
            let span = (times[k + 1] - times[k]).max(1e-9);
            let s = ((t - times[k]) / span).clamp(0.0, 1.0);
            let mut q = [0.0; 5];
            let mut qd = [0.0; 5];
            for i in 0..5 {
                q[i] = arm[k][i] + (arm[k + 1][i] - arm[k][i]) * s;
                qd[i] = (arm[k + 1][i] - arm[k][i]) / span;
            }
            (q, qd)
        } else {
            (*last, [0.0; 5])
        };
        bot_mut(world)?.set_arm_reference(&q, &qd);
        world.step();
    }
    bot_mut(world)?.set_arm_reference(last, &[0.0; 5]);
    world.check_finite()?;
    Ok(())
}

/// Moves to `to` without collision: straight if the straight move is free, else along an
/// RRT-Connect path in the base + arm space (seeded by `seed`). Returns the wall time spent
/// planning (s).
pub fn transition(world: &mut World, checker: &RobotChecker, to: &Config, seed: u64) -> Result<f64, Failure> {
    let from = reference(world)?;
    let to = to.unwrapped_near(&from);
    if let Some(hit) = checker.collision(&to) {
        return Err(Failure::new(FailureClass::Ik, format!("the transition's goal configuration collides ({hit})")));
    }
    let t = std::time::Instant::now();
    // The base keeps its clearance on the way: a base that grazes the table on its way past
    // touches it and sticks there.
    let keeping = checker.keeping_clearance(&from, &to);
    if keeping.motion_free(&from, &to) {
        move_straight(world, &to)?;
        return Ok(t.elapsed().as_secs_f64());
    }
    let path = plan_transition(world, &keeping, &from, &to, seed)?;
    let seconds = t.elapsed().as_secs_f64();
    for c in path.iter().skip(1) {
        move_straight(world, c)?;
    }
    Ok(seconds)
}

/// RRT-Connect from `from` to `to` in the base + arm space: the base within 1 m of both ends'
/// box (yaw within 1 rad), the arm within its joint limits.
pub fn plan_transition(world: &World, checker: &ClearanceKeeping, from: &Config, to: &Config, seed: u64) -> Result<Vec<Config>, Failure> {
    if let Some(hit) = checker.checker().collision(from) {
        return Err(Failure::new(FailureClass::PlanningTimeOut, format!("the transition starts in collision ({hit})")));
    }
    let model = &bot(world)?.model;
    let (a, b) = (from.to_vector(), to.to_vector());
    let mut lo = a.inf(&b);
    let mut hi = a.sup(&b);
    for k in 0..3 {
        lo[k] -= 1.0;
        hi[k] += 1.0;
    }
    for i in 0..5 {
        lo[3 + i] = model.arm_limits[i].0.min(a[3 + i]).min(b[3 + i]);
        hi[3 + i] = model.arm_limits[i].1.max(a[3 + i]).max(b[3 + i]);
    }
    let space = EuclideanSpace::new(lo, hi).map_err(|e| Failure::new(FailureClass::PlanningTimeOut, e.to_string()))?;
    let mut params = PlannerParams { max_iterations: TRANSITION_ITERATIONS, ..PlannerParams::default() };
    params.extend.step = 0.1;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs_f64(TRANSITION_TIME_LIMIT);
    let stop = || std::time::Instant::now() >= deadline;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let out = plan_bidirectional(&space, checker, &Unconstrained, &mut UniformSampler, &a, &b, &params, &stop, &mut rng)
        .map_err(|e| Failure::new(FailureClass::PlanningTimeOut, format!("transition: {e}")))?;
    match (out.status, out.path) {
        (PlanStatus::Solved, Some(p)) => Ok(p.iter().map(|v: &DVector<f64>| Config::from_vector(v)).collect()),
        (s, _) => Err(Failure::new(
            FailureClass::PlanningTimeOut,
            format!("transition RRT-Connect: {s:?} after {} iterations", out.stats.iterations),
        )),
    }
}

/// Closes (`closed`) or opens the gripper and waits until the fingers stop (at most 1 s).
pub fn gripper(world: &mut World, closed: bool) -> Result<(), Failure> {
    let open = bot(world)?.model.finger_limits[0].1;
    set_opening(world, if closed { 0.0 } else { open })
}

/// Moves each finger to `opening` (m from the palm's centre; 0 closes), releasing any hold
/// first when opening, and waits until the fingers stop.
pub fn set_opening(world: &mut World, opening: f64) -> Result<(), Failure> {
    let closed = opening <= 0.0;
    if !closed {
        world.youbot_release();
        super::grasp::set_grip(world)?;
    }
    bot_mut(world)?.set_gripper(opening.max(0.0));
    let start = world.time();
    world.step_for(0.05);
    while world.time() - start < 1.0 {
        let s = bot(world)?.state();
        if s.finger_velocity.iter().all(|v| v.abs() < 1e-3) {
            break;
        }
        world.step();
    }
    world.step_for(0.05);
    Ok(())
}

/// Longest a commanded motion may take (s of simulation).
const MOTION_LIMIT: f64 = 30.0;

/// Steps until the robot's paths end (at most `MOTION_LIMIT` s).
pub fn wait_idle(world: &mut World) -> crate::Result<()> {
    let limit = world.time() + MOTION_LIMIT;
    while !world.youbot().is_some_and(|r| r.is_idle()) {
        if world.time() > limit {
            crate::bail!("the robot did not finish its motion within {MOTION_LIMIT} s");
        }
        world.step();
    }
    world.check_finite()?;
    Ok(())
}

/// Drives the base to `target` at the demonstrations' pace (0.3 m/s, at least 1 s).
pub fn drive_base(world: &mut World, target: &BasePose) -> crate::Result<()> {
    let bot = world.youbot_mut().ok_or(slhap_sim::SimError::NoRobot)?;
    let d = bot.state().base;
    let dist = (target.x - d.x).hypot(target.y - d.y);
    bot.move_base_to(target, (dist / 0.3).max(1.0) + 0.5 * wrap_angle(target.yaw - d.yaw).abs());
    wait_idle(world)
}

/// Moves the arm to `q` at the demonstrations' pace (1 rad/s on the largest joint, at least 1 s).
pub fn drive_arm(world: &mut World, q: &[f64; 5]) -> crate::Result<()> {
    let bot = world.youbot_mut().ok_or(slhap_sim::SimError::NoRobot)?;
    let d = (0..5).map(|i| (q[i] - bot.state().arm[i]).abs()).fold(0.0, f64::max);
    bot.move_arm_to(q, d.max(1.0));
    wait_idle(world)
}

/// A velocity command in SI units: an agent's action, applied for a number of physics steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityCommand {
    /// Base velocity in its own frame: forward (m/s), left (m/s), yaw rate (rad/s).
    pub base: [f64; 3],
    /// Arm joint velocities (rad/s).
    pub arm: [f64; 5],
    /// Finger target opening (m per finger).
    pub finger: f64,
}

/// Drives the youBot of `world` under `cmd` for `frame_skip` physics steps:
/// the base velocity command (ramped by the sim), the arm reference
/// integrated from the joint velocities within the limits (velocity
/// feed-forward where not at a limit), the finger target.
pub fn drive_velocity(world: &mut World, cmd: &VelocityCommand, frame_skip: u32) {
    let dt = world.dt();
    let Some(bot) = world.youbot_mut() else { return };
    bot.set_base_velocity(cmd.base[0], cmd.base[1], cmd.base[2]);
    bot.set_gripper(cmd.finger);
    for _ in 0..frame_skip {
        if let Some(bot) = world.youbot_mut() {
            let mut q = bot.arm_reference();
            for (qi, vi) in q.iter_mut().zip(cmd.arm) {
                *qi += vi * dt;
            }
            let mut clamped = q;
            bot.model.clamp_arm(&mut clamped);
            let mut qd = cmd.arm;
            for i in 0..5 {
                if clamped[i] != q[i] {
                    qd[i] = 0.0;
                }
            }
            bot.set_arm_reference(&clamped, &qd);
        }
        world.step();
    }
}
