//! The action of every environment (base velocity, arm joint velocities,
//! gripper, each in [-1, 1]) scaled to the youBot's real limits, and the two
//! ways it moves the robot: on the kinematic model, or through the youBot's
//! motors in the Rapier world (`slhap_execute::drive::drive_velocity`, the one driving
//! stack).

use nalgebra::Isometry3;
use slhap_sim::World;
use slhap_sim::robot::{BASE_MAX_SPEED, BASE_MAX_YAW_RATE, BasePose, YoubotModel};
use std::sync::Arc;

/// Length of the action vector.
pub const ACTION_DIM: usize = 9;
/// Finger speed of the real gripper (m/s), as the sim's motor reference moves.
pub const FINGER_SPEED: f64 = 0.1;

pub use slhap_execute::drive::VelocityCommand as Command;

/// Scales a checked action in [-1, 1] (values outside are clipped) to the limits.
pub fn command(model: &YoubotModel, action: &[f32]) -> Command {
    let a = |i: usize| (action[i] as f64).clamp(-1.0, 1.0);
    let mut arm = [0.0; 5];
    for (i, v) in arm.iter_mut().enumerate() {
        let limit = model.tree.joints[model.arm[i]].velocity;
        *v = a(3 + i) * if limit > 0.0 { limit } else { std::f64::consts::FRAC_PI_2 };
    }
    let (lo, hi) = model.finger_limits[0];
    Command {
        base: [a(0) * BASE_MAX_SPEED, a(1) * BASE_MAX_SPEED, a(2) * BASE_MAX_YAW_RATE],
        arm,
        finger: lo + (a(8) + 1.0) / 2.0 * (hi - lo),
    }
}

/// What the observation reads off the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotView {
    /// Base pose.
    pub base: BasePose,
    /// Base velocity in the world frame (m/s, m/s, rad/s).
    pub base_velocity: [f64; 3],
    /// Arm joint positions (rad).
    pub arm: [f64; 5],
    /// Arm joint velocities (rad/s).
    pub arm_velocity: [f64; 5],
    /// Finger positions (m).
    pub fingers: [f64; 2],
    /// Fingertip pose in the world.
    pub tip: Isometry3<f64>,
}

/// The youBot moved on its kinematic model: velocities integrated over the
/// step, joint limits and speed limits enforced, no contacts.
#[derive(Debug, Clone)]
pub struct KinematicBot {
    model: Arc<YoubotModel>,
    base: BasePose,
    base_velocity: [f64; 3],
    arm: [f64; 5],
    arm_velocity: [f64; 5],
    fingers: [f64; 2],
    tip: Isometry3<f64>,
}

impl KinematicBot {
    /// The robot at rest in this configuration.
    pub fn new(model: Arc<YoubotModel>, base: BasePose, arm: [f64; 5], fingers: [f64; 2]) -> KinematicBot {
        let tip = model.tip_pose(&base, &arm);
        KinematicBot { model, base, base_velocity: [0.0; 3], arm, arm_velocity: [0.0; 5], fingers, tip }
    }

    /// Moves for `dt` seconds under `cmd`.
    pub fn step(&mut self, cmd: &Command, dt: f64) {
        let [f, l, w] = cmd.base;
        let speed = (f * f + l * l).sqrt();
        let s = if speed > BASE_MAX_SPEED { BASE_MAX_SPEED / speed } else { 1.0 };
        let (f, l) = (f * s, l * s);
        // Integrate along the arc at the mid-step heading.
        let mid = self.base.yaw + 0.5 * w * dt;
        let (c, sn) = (mid.cos(), mid.sin());
        let v = [c * f - sn * l, sn * f + c * l, w];
        self.base = BasePose::new(self.base.x + v[0] * dt, self.base.y + v[1] * dt, slhap_sim::angle::wrap_angle(self.base.yaw + w * dt));
        self.base_velocity = v;
        let mut q = self.arm;
        for (qi, vi) in q.iter_mut().zip(cmd.arm) {
            *qi += vi * dt;
        }
        self.model.clamp_arm(&mut q);
        for ((v, new), old) in self.arm_velocity.iter_mut().zip(q).zip(self.arm) {
            *v = (new - old) / dt;
        }
        self.arm = q;
        for f in &mut self.fingers {
            *f += (cmd.finger - *f).clamp(-FINGER_SPEED * dt, FINGER_SPEED * dt);
        }
        self.tip = self.model.tip_pose(&self.base, &self.arm);
    }

    /// The current state.
    pub fn view(&self) -> RobotView {
        RobotView {
            base: self.base,
            base_velocity: self.base_velocity,
            arm: self.arm,
            arm_velocity: self.arm_velocity,
            fingers: self.fingers,
            tip: self.tip,
        }
    }
}

pub use slhap_execute::drive::drive_velocity as drive;

/// The youBot's state in `world` (None without a robot).
pub fn view_of(world: &World) -> Option<RobotView> {
    let bot = world.youbot()?;
    let s = bot.state();
    Some(RobotView {
        base: s.base,
        base_velocity: s.base_velocity,
        arm: s.arm,
        arm_velocity: s.arm_velocity,
        fingers: s.fingers,
        tip: world.youbot_tip_pose().ok()?,
    })
}
