//! Inverse kinematics of the youBot's fingertip over base and arm together,
//! within the joint limits. Rapier's multibody IK ignores joint limits and
//! cannot free an axis (facts youbot-multibody.md section 6), so this is our
//! own damped least-squares (Levenberg–Marquardt) solver with projection
//! onto the limits and seeded restarts.

use super::model::{BasePose, YoubotModel};
use nalgebra::{DMatrix, DVector, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What the fingertip's orientation must be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Any orientation.
    Free,
    /// The tool's z axis (the approach direction) along this world direction;
    /// rotation about it is free.
    Axis(Unit<Vector3<f64>>),
    /// The whole orientation.
    Full(UnitQuaternion<f64>),
}

/// A fingertip target in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// Fingertip position (m).
    pub position: Vector3<f64>,
    /// Orientation constraint.
    pub orientation: Orientation,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Whether the base may move (x, y, yaw).
    pub move_base: bool,
    /// Iterations per attempt.
    pub max_iterations: usize,
    /// Attempts from perturbed seeds after the first.
    pub restarts: usize,
    /// Seed of the restarts.
    pub seed: u64,
    /// Position tolerance (m).
    pub position_tolerance: f64,
    /// Orientation tolerance (rad).
    pub orientation_tolerance: f64,
    /// Weight of orientation error against position error (m per rad).
    pub orientation_weight: f64,
    /// Pull towards the seed configuration in the first pass (weight per
    /// m² of base motion and per rad² of arm motion), so that among the many
    /// solutions of a redundant target one near the seed is found; a second
    /// pass without it then converges onto the exact solution nearby.
    pub stay_near_seed: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            move_base: true,
            max_iterations: 200,
            restarts: 8,
            seed: 0,
            position_tolerance: 1e-4,
            orientation_tolerance: 2e-3,
            orientation_weight: 0.3,
            stay_near_seed: 1e-3,
        }
    }
}

/// A solution of the inverse kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Base pose.
    pub base: BasePose,
    /// Arm joints 1–5 (rad), within the limits.
    pub arm: [f64; 5],
    /// Remaining fingertip position error (m).
    pub position_error: f64,
    /// Remaining orientation error (rad).
    pub orientation_error: f64,
}

/// Why no solution was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "fingertip target unreachable within the joint limits: best position error {position_error:.4} m, orientation error {orientation_error:.4} rad"
)]
pub struct IkError {
    /// The best position error reached (m).
    pub position_error: f64,
    /// The best orientation error reached (rad).
    pub orientation_error: f64,
    /// The best configuration found.
    pub best: IkSolution,
}

/// Error vector (position, weighted orientation) and its Jacobian rows.
fn residual(model: &YoubotModel, t: &IkTarget, base: &BasePose, arm: &[f64; 5], w: f64) -> (DVector<f64>, DMatrix<f64>, f64, f64) {
    let tip = model.tip_pose(base, arm);
    let jac = model.jacobian(base, arm);
    let dp = t.position - tip.translation.vector;
    let (rot_err, rot_rows): (Vector3<f64>, nalgebra::SMatrix<f64, 3, 8>) = match t.orientation {
        Orientation::Free => (Vector3::zeros(), nalgebra::SMatrix::zeros()),
        Orientation::Axis(d) => {
            // Tool z should equal d: f = z × d must reach 0, so the residual
            // is -(z × d) = d × z; f's rate is (ω × z) × d = [d]x [z]x ω.
            let z = tip.rotation * Vector3::z();
            let m = d.into_inner().cross_matrix() * z.cross_matrix();
            (d.cross(&z), m * jac.fixed_rows::<3>(3))
        }
        Orientation::Full(q) => ((q * tip.rotation.inverse()).scaled_axis(), jac.fixed_rows::<3>(3).into_owned()),
    };
    let n = if matches!(t.orientation, Orientation::Free) { 3 } else { 6 };
    let mut e = DVector::zeros(n);
    let mut j = DMatrix::zeros(n, 8);
    e.rows_mut(0, 3).copy_from(&dp);
    j.view_mut((0, 0), (3, 8)).copy_from(&jac.fixed_rows::<3>(0));
    if n == 6 {
        e.rows_mut(3, 3).copy_from(&(rot_err * w));
        j.view_mut((3, 0), (3, 8)).copy_from(&(rot_rows * w));
    }
    let oerr = match t.orientation {
        Orientation::Free => 0.0,
        Orientation::Axis(d) => (tip.rotation * Vector3::z()).angle(&d),
        Orientation::Full(q) => q.angle_to(&tip.rotation),
    };
    (e, j, dp.norm(), oerr)
}

fn config(base: &BasePose, arm: &[f64; 5]) -> [f64; 8] {
    [base.x, base.y, base.yaw, arm[0], arm[1], arm[2], arm[3], arm[4]]
}

fn unpack(q: &[f64; 8]) -> (BasePose, [f64; 5]) {
    (BasePose::new(q[0], q[1], q[2]), [q[3], q[4], q[5], q[6], q[7]])
}

/// One Levenberg–Marquardt descent from `start`.
fn descend(model: &YoubotModel, t: &IkTarget, start: [f64; 8], seed_cfg: &[f64; 8], o: &IkOptions) -> IkSolution {
    let first = descend_weighted(model, t, start, seed_cfg, o, o.stay_near_seed);
    let q = config(&first.base, &first.arm);
    descend_weighted(model, t, q, &q, o, 0.0)
}

fn descend_weighted(model: &YoubotModel, t: &IkTarget, start: [f64; 8], seed_cfg: &[f64; 8], o: &IkOptions, reg: f64) -> IkSolution {
    let mut q = start;
    let active: Vec<usize> = if o.move_base { (0..8).collect() } else { (3..8).collect() };
    let mut lambda = 1e-3;
    let eval = |q: &[f64; 8]| {
        let (b, a) = unpack(q);
        residual(model, t, &b, &a, o.orientation_weight)
    };
    let (mut e, mut j, mut perr, mut oerr) = eval(&q);
    let reg_w = reg;
    let cost = |e: &DVector<f64>, q: &[f64; 8]| {
        let reg: f64 = active.iter().map(|&k| (q[k] - seed_cfg[k]).powi(2)).sum();
        e.norm_squared() + reg_w * reg
    };
    let mut c = cost(&e, &q);
    for _ in 0..o.max_iterations {
        if reg_w == 0.0 && perr < o.position_tolerance * 0.1 && oerr < o.orientation_tolerance * 0.1 {
            break;
        }
        let ja = DMatrix::from_fn(e.len(), active.len(), |r, k| j[(r, active[k])]);
        let mut h = ja.transpose() * &ja;
        let mut g = ja.transpose() * &e;
        for (k, &idx) in active.iter().enumerate() {
            h[(k, k)] += lambda + reg_w;
            g[k] += reg_w * (seed_cfg[idx] - q[idx]);
        }
        let Some(step) = h.lu().solve(&g) else { break };
        let mut trial = q;
        for (k, &idx) in active.iter().enumerate() {
            trial[idx] += step[k];
        }
        let (mut b, mut a) = unpack(&trial);
        model.clamp_arm(&mut a);
        b.yaw = wrap(b.yaw);
        trial = config(&b, &a);
        let (e2, j2, p2, o2) = eval(&trial);
        let c2 = cost(&e2, &trial);
        if c2 < c {
            q = trial;
            (e, j, perr, oerr, c) = (e2, j2, p2, o2, c2);
            lambda = (lambda * 0.3).max(1e-9);
        } else {
            lambda *= 10.0;
            if lambda > 1e6 {
                break;
            }
        }
    }
    let (base, arm) = unpack(&q);
    IkSolution { base, arm, position_error: perr, orientation_error: oerr }
}

use crate::angle::wrap_angle as wrap;

/// Solves for a base pose and arm configuration that put the fingertip at
/// `target`, starting from (`base`, `arm`). Deterministic for a given
/// `options.seed`.
///
/// With `move_base`, the base is first kept where it is; if the target is
/// out of the arm's reach from there, candidate base poses facing the
/// target at a comfortable reach (0.32–0.48 m, approached from the seed's
/// side) are tried with the arm alone, and the feasible one nearest the seed
/// base wins. This keeps the base off the target (a free 8-DOF descent
/// happily parks the base on top of the stud and folds the arm backwards).
pub fn solve(model: &YoubotModel, target: &IkTarget, base: &BasePose, arm: &[f64; 5], options: &IkOptions) -> Result<IkSolution, IkError> {
    let arm_only = IkOptions { move_base: false, ..*options };
    let first = solve_from(model, target, base, arm, &arm_only, options.seed);
    if first.is_ok() || !options.move_base {
        return first;
    }
    let mut best_err = match &first {
        Err(e) => e.clone(),
        Ok(_) => unreachable!("returned above"),
    };
    let towards = (target.position.y - base.y).atan2(target.position.x - base.x);
    let mut found: Option<(f64, IkSolution)> = None;
    let mut k = 0u64;
    for reach in [0.40, 0.36, 0.44, 0.32, 0.48] {
        for offset in [0.0, 0.3, -0.3, 0.6, -0.6, 0.9, -0.9] {
            k += 1;
            let theta: f64 = towards + offset;
            let b = BasePose::new(target.position.x - reach * theta.cos(), target.position.y - reach * theta.sin(), theta);
            match solve_from(model, target, &b, arm, &arm_only, options.seed.wrapping_add(k)) {
                Ok(sol) => {
                    let travel = ((b.x - base.x).powi(2) + (b.y - base.y).powi(2)).sqrt() + 0.2 * wrap(b.yaw - base.yaw).abs();
                    if found.as_ref().is_none_or(|(t, _)| travel < *t) {
                        found = Some((travel, sol));
                    }
                }
                Err(e) => {
                    if e.position_error < best_err.position_error {
                        best_err = e;
                    }
                }
            }
        }
        if found.is_some() {
            break;
        }
    }
    found.map(|(_, s)| s).ok_or(best_err)
}

/// LM descents from the seed and from seeded random arm configurations.
fn solve_from(
    model: &YoubotModel,
    target: &IkTarget,
    base: &BasePose,
    arm: &[f64; 5],
    options: &IkOptions,
    seed: u64,
) -> Result<IkSolution, IkError> {
    let mut a0 = *arm;
    model.clamp_arm(&mut a0);
    let seed_cfg = config(base, &a0);
    let ok = |s: &IkSolution| s.position_error < options.position_tolerance && s.orientation_error < options.orientation_tolerance;
    let score = |s: &IkSolution| s.position_error + options.orientation_weight * s.orientation_error;
    let mut best = descend(model, target, seed_cfg, &seed_cfg, options);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..options.restarts {
        if ok(&best) {
            break;
        }
        let mut start = seed_cfg;
        for i in 0..5 {
            let (lo, hi) = model.arm_limits[i];
            start[3 + i] = rng.random_range(lo..=hi);
        }
        let s = descend(model, target, start, &seed_cfg, options);
        if score(&s) < score(&best) {
            best = s;
        }
    }
    if ok(&best) { Ok(best) } else { Err(IkError { position_error: best.position_error, orientation_error: best.orientation_error, best }) }
}
