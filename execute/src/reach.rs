//! From a gripper path to a joint path: the fingertip poses (dense) are solved by the damped
//! least-squares IK of the sim, each seeded from the previous solution, with the base held at
//! one pose for the whole path; the base pose is the current one if it reaches, else the first
//! collision-free candidate facing the path (nearest first) that reaches every pose.

use crate::collision::{Config, RobotChecker};
use crate::drive::{CARTESIAN_SPEED, CARTESIAN_TURN, TRACK_JOINT_SPEED};
use crate::verdict::{Failure, FailureClass};
use nalgebra::{Isometry3, Translation3};
use slhap_learning::tsr::circle::wrap_pi;
use slhap_sim::robot::{BasePose, CANDLE, FORWARD, IkOptions, IkTarget, Orientation, YoubotModel, solve_ik};

/// Largest fingertip step between path samples (m).
pub const PATH_STEP: f64 = 0.002;
/// Largest fingertip turn between path samples (rad).
pub const PATH_TURN: f64 = 0.02;
/// Spacing (samples) of the collision checks along a placed path.
pub const PATH_CHECK_EVERY: usize = 4;
/// Largest joint change between consecutive samples (rad); a bigger one is a jump to another
/// IK branch, which the arm cannot track.
pub const MAX_JOINT_JUMP: f64 = 0.25;

/// A joint path for one base pose.
#[derive(Debug, Clone)]
pub struct JointPath {
    /// Where the base stands during the path.
    pub base: BasePose,
    /// Arm joints per sample.
    pub arm: Vec<[f64; 5]>,
    /// Time of each sample from the start (s).
    pub times: Vec<f64>,
}

impl JointPath {
    /// The configuration of sample `k`.
    pub fn config(&self, k: usize) -> Config {
        Config { base: self.base, arm: self.arm[k] }
    }
}

/// IK tolerances along a path: 0.3 mm and 0.03 rad, with orientation weighted 0.05 m/rad so
/// that a tilt the 5-joint arm cannot give (out of its plane) costs little position.
pub fn path_ik_options() -> IkOptions {
    IkOptions { move_base: false, position_tolerance: 3e-4, orientation_tolerance: 0.03, orientation_weight: 0.05, ..IkOptions::default() }
}

/// The poses of `path` with samples inserted so consecutive ones are at most [`PATH_STEP`]
/// and [`PATH_TURN`] apart.
pub fn densify(path: &[Isometry3<f64>]) -> Vec<Isometry3<f64>> {
    let mut out = Vec::new();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = (b.translation.vector - a.translation.vector).norm();
        let ang = a.rotation.angle_to(&b.rotation);
        let n = ((d / PATH_STEP).ceil().max((ang / PATH_TURN).ceil()) as usize).max(1);
        for k in 0..n {
            let s = k as f64 / n as f64;
            out.push(Isometry3::from_parts(
                Translation3::from(a.translation.vector.lerp(&b.translation.vector, s)),
                a.rotation.try_slerp(&b.rotation, s, 1e-9).unwrap_or(b.rotation),
            ));
        }
    }
    if let Some(l) = path.last() {
        out.push(*l);
    }
    out
}

/// A straight fingertip line from `a` to `b` (positions interpolated, rotation slerped).
pub fn line(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Vec<Isometry3<f64>> {
    densify(&[*a, *b])
}

/// Solves every pose of `tips` with the base at `base`, the first from `seeds`, each next one
/// from the previous solution; `None` if a pose is unreachable or the arm would jump. Poses
/// from index `spin_free_from` on constrain only the gripper's approach axis: the object
/// held then is a nut, which turns freely about its axis on a round post or a table, so
/// its rotation about the axis (the grasp's tilt is a fraction of a degree) is left to the IK.
pub fn solve_path(
    model: &YoubotModel,
    tips: &[Isometry3<f64>],
    base: &BasePose,
    seeds: &[[f64; 5]],
    spin_free_from: usize,
) -> Option<JointPath> {
    let first = tips.first()?;
    let orient = |k: usize, p: &Isometry3<f64>| {
        if k >= spin_free_from {
            Orientation::Axis(nalgebra::Unit::new_normalize(p.rotation * nalgebra::Vector3::z()))
        } else {
            Orientation::Full(p.rotation)
        }
    };
    let target = |k: usize, p: &Isometry3<f64>| IkTarget { position: p.translation.vector, orientation: orient(k, p) };
    let o = path_ik_options();
    let s0 = seeds.iter().find_map(|s| solve_ik(model, &target(0, first), base, s, &o).ok())?;
    let mut arm = vec![s0.arm];
    let next = IkOptions { restarts: 0, ..o };
    for (k, p) in tips.iter().enumerate().skip(1) {
        let prev = *arm.last()?;
        let s = solve_ik(model, &target(k, p), base, &prev, &next).ok()?;
        if (0..5).any(|i| (s.arm[i] - prev[i]).abs() > MAX_JOINT_JUMP) {
            return None;
        }
        arm.push(s.arm);
    }
    let mut times = vec![0.0];
    for k in 1..tips.len() {
        let (a, b) = (&tips[k - 1], &tips[k]);
        let d = (b.translation.vector - a.translation.vector).norm();
        let ang = a.rotation.angle_to(&b.rotation);
        let dq = (0..5).map(|i| (arm[k][i] - arm[k - 1][i]).abs()).fold(0.0, f64::max);
        let dt = (d / CARTESIAN_SPEED).max(ang / CARTESIAN_TURN).max(dq / TRACK_JOINT_SPEED).max(1e-3);
        times.push(times[k - 1] + dt);
    }
    Some(JointPath { base: *base, arm, times })
}

/// Base poses to try for a path whose first fingertip pose is at `target` (x, y): the current
/// one, then poses facing the target at 0.34–0.48 m (where a gripper pointing down reaches a
/// table-top object: facts/youbot-and-mockup.md, reach by FK) in 10° steps of heading,
/// nearest to `current` first. Fine steps matter: facing a table edge askew puts a corner
/// of the 0.58 m base into the table where facing it square does not.
fn base_candidates(current: &BasePose, target: (f64, f64)) -> Vec<BasePose> {
    let towards = (target.1 - current.y).atan2(target.0 - current.x);
    let mut out = Vec::new();
    for reach in [0.40, 0.38, 0.42, 0.36, 0.44, 0.34, 0.46, 0.48] {
        for k in 0..36 {
            let theta = towards + k as f64 * std::f64::consts::TAU / 36.0;
            out.push(BasePose::new(target.0 - reach * theta.cos(), target.1 - reach * theta.sin(), wrap_pi(theta)));
        }
    }
    let cost = |b: &BasePose| (b.x - current.x).hypot(b.y - current.y) + 0.2 * wrap_pi(b.yaw - current.yaw).abs();
    out.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
    out.insert(0, *current);
    out
}

/// The base pose and joint path for the fingertip poses `tips`: the first candidate base
/// (preferring those that keep [`BASE_CLEARANCE`](super::collision::BASE_CLEARANCE) from
/// the scene) from which every pose is reached, whose first configuration is collision-free under
/// `checker` and every [`PATH_CHECK_EVERY`]th one along the path under `path_checker`
/// (the robot's links against the scene without the object the path handles, which touches
/// the fingers and, at the end, the part it goes onto).
pub fn place_base(
    model: &YoubotModel,
    checker: &RobotChecker,
    path_checker: &RobotChecker,
    tips: &[Isometry3<f64>],
    spin_free_from: usize,
    current: &Config,
) -> Result<JointPath, Failure> {
    let first = tips.first().ok_or_else(|| Failure::new(FailureClass::Ik, "empty gripper path"))?;
    let seeds = [current.arm, FORWARD, CANDLE];
    let mut collided = None;
    let mut tight = None;
    for b in base_candidates(&current.base, (first.translation.x, first.translation.y)) {
        let clear = checker.base_clear(&b);
        if !clear && tight.is_some() {
            continue;
        }
        let Some(p) = solve_path(model, tips, &b, &seeds, spin_free_from) else {
            continue;
        };
        let hit = checker
            .collision(&p.config(0))
            .or_else(|| (1..p.arm.len()).step_by(PATH_CHECK_EVERY).find_map(|k| path_checker.collision(&p.config(k))));
        match (hit, clear) {
            (None, true) => return Ok(p),
            (None, false) => tight = Some(p),
            (Some(hit), _) => collided = Some(hit),
        }
    }
    // No base pose keeps its clearance: the nearest that is free will do.
    if let Some(p) = tight {
        return Ok(p);
    }
    Err(Failure::new(
        FailureClass::Ik,
        match collided {
            Some(hit) => format!("every base pose that reaches the {}-pose gripper path collides ({hit})", tips.len()),
            None => format!("no base pose reaches the {}-pose gripper path within the joint limits", tips.len()),
        },
    ))
}
