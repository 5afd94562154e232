//! The youBot in the physics world: one Rapier multibody loaded from the
//! URDF by rapier3d-urdf, on a planar joint to a fixed anchor, with
//! force-based PD motors on every joint.
//!
//! How the base is driven, and why: a kinematic multibody root never moves
//! in Rapier 0.36 and double-integrates the arm, and a velocity written into
//! a free root whips the arm on impact (facts youbot-multibody.md section 3).
//! So base_link hangs on a 3-DOF planar joint (x, y, yaw) from a fixed anchor
//! and three ForceBased motors track a reference pose integrated from the
//! commanded velocity (position + velocity feed-forward: "PlanarPd"). The
//! base then drives exactly (1.0000 m for 1 m in the facts), follows arcs to
//! 0.3 mm, and stops at an obstacle with the force of a real drive instead of
//! passing through it.

use super::model::{ARM_JOINTS, BASE_LINK, BasePose, FINGER_JOINTS, YoubotModel};
use super::trajectory::MinJerk;
use crate::error::SimError;
use crate::scene::RobotSpec;
use crate::units::{self, S, pose_from_world};
use crate::world::groups::{self, Owner};
use nalgebra::Isometry3;
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use std::path::Path;

/// PD gains of the arm motors (SI: N·m/rad, N·m·s/rad, N·m). Damping is about
/// critical for the worst-case joint inertias (facts youbot-multibody.md
/// section 4); k_j2 >= 1000 N·m/rad keeps the error under 0.01 rad, and
/// gravity feed-forward removes the remaining sag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmGains {
    /// Stiffness per joint.
    pub stiffness: [f64; 5],
    /// Damping per joint.
    pub damping: [f64; 5],
    /// Torque limit per joint.
    pub max_torque: [f64; 5],
}

impl Default for ArmGains {
    fn default() -> Self {
        ArmGains {
            stiffness: [1000.0, 3000.0, 1500.0, 500.0, 50.0],
            damping: [30.0, 60.0, 25.0, 5.0, 0.3],
            max_torque: [30.0, 30.0, 20.0, 10.0, 5.0],
        }
    }
}

/// Finger motor: stiffness (N/m), damping (N·s/m), force limit (N).
pub const FINGER_GAINS: (f64, f64, f64) = (1000.0, 6.0, 5.0);
/// Finger speed limit of the real gripper (m/s).
const FINGER_SPEED: f64 = 0.1;
/// Base motors: linear stiffness (N/m), damping (N·s/m), force limit (N).
const BASE_LIN_GAINS: (f64, f64, f64) = (20_000.0, 3_000.0, 600.0);
/// Base motors: yaw stiffness (N·m/rad), damping (N·m·s/rad), torque limit (N·m).
const BASE_YAW_GAINS: (f64, f64, f64) = (2_000.0, 100.0, 300.0);
/// Base speed limits of the real robot: 0.8 m/s, and a yaw rate (rad/s).
pub const BASE_MAX_SPEED: f64 = 0.8;
/// Base yaw-rate limit (rad/s).
pub const BASE_MAX_YAW_RATE: f64 = 1.5;
/// Base acceleration used to ramp velocity commands (m/s², rad/s²): a step
/// in velocity would jerk the arm (7 mm at the tip; 1.2 mm with a 2 m/s²
/// ramp, facts section 3).
pub const BASE_ACCEL: f64 = 2.0;

/// A link of the robot in the world.
#[derive(Debug, Clone)]
pub struct RobotLink {
    /// URDF name.
    pub name: String,
    /// Its body.
    pub body: RigidBodyHandle,
    /// Index in the kinematic tree.
    pub tree_index: usize,
}

/// What the robot is doing now, read from the physics after each step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotState {
    /// Base pose.
    pub base: BasePose,
    /// Base velocity in the world frame (m/s, m/s, rad/s).
    pub base_velocity: [f64; 3],
    /// Arm joint positions (rad).
    pub arm: [f64; 5],
    /// Arm joint velocities (rad/s).
    pub arm_velocity: [f64; 5],
    /// Arm motor torques commanded in the last step (N·m).
    pub arm_effort: [f64; 5],
    /// Finger positions (m).
    pub fingers: [f64; 2],
    /// Finger velocities (m/s).
    pub finger_velocity: [f64; 2],
}

/// How the base is being driven.
#[derive(Debug, Clone, Copy, PartialEq)]
enum BaseMode {
    /// Track a velocity command in the base frame, ramped.
    Velocity([f64; 3]),
    /// Follow a minimum-jerk path to a pose.
    Path(MinJerk<3>),
}

/// The youBot.
pub struct Youbot {
    /// The kinematic model (SI).
    pub model: YoubotModel,
    /// Arm gains.
    pub gains: ArmGains,
    links: Vec<RobotLink>,
    base_joint: MultibodyJointHandle,
    arm_joints: [MultibodyJointHandle; 5],
    finger_joints: [MultibodyJointHandle; 2],
    palm_body: RigidBodyHandle,
    palm_to_tip: Isometry3<f64>,
    base_mode: BaseMode,
    base_ref: [f64; 3],
    base_vel_ref: [f64; 3],
    arm_path: Option<MinJerk<5>>,
    arm_ref: [f64; 5],
    arm_vel_ref: [f64; 5],
    finger_target: [f64; 2],
    finger_ref: [f64; 2],
    finger_gains: (f64, f64, f64),
    pub(crate) held: Option<crate::world::Grasp>,
    time: f64,
    state: RobotState,
}

impl Youbot {
    /// Loads the robot of `spec` into `physics` and puts it in its start state.
    pub(crate) fn insert(physics: &mut PhysicsWorld, spec: &RobotSpec, scene_file: &str) -> Result<Youbot, SimError> {
        let model = YoubotModel::from_urdf(&spec.urdf, &spec.urdf_file)?;
        // rapier3d-urdf scales lengths but not inertias (facts pitfall 1).
        let mut robot = spec.urdf.clone();
        for l in &mut robot.links {
            let i = &mut l.inertial.inertia;
            for v in [&mut i.ixx, &mut i.iyy, &mut i.izz, &mut i.ixy, &mut i.ixz, &mut i.iyz] {
                *v *= S * S;
            }
        }
        let height = units::len_to_world(super::model::BASE_HEIGHT);
        let options = UrdfLoaderOptions {
            scale: S as f32,
            shift: Pose::from_translation(Vector::new(0.0, 0.0, height)),
            make_roots_fixed: false,
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            collider_blueprint: ColliderBuilder::default().density(0.0).friction(0.8),
            ..Default::default()
        };
        let mut urdf = UrdfRobot::from_robot(&robot, options, Path::new("."));
        let mut links = Vec::new();
        for (i, link) in urdf.links.iter_mut().enumerate() {
            let name = robot.links[link.urdf_link_index].name.clone();
            let tree_index = model.tree.link(&name).unwrap_or(0);
            link.body.user_data = Owner::RobotLink(i).to_user_data();
            let names: Vec<Option<String>> = robot.links[link.urdf_link_index].collision.iter().map(|c| c.name.clone()).collect();
            for (k, c) in link.colliders.iter_mut().enumerate() {
                let is_wheel = names.get(k).cloned().flatten().is_some_and(|n| n.starts_with("wheel"));
                c.collider.set_collision_groups(if is_wheel { groups::wheel() } else { groups::robot() });
                c.collider.user_data = Owner::RobotLink(i).to_user_data();
            }
            links.push((name, tree_index));
        }
        let joint_names: Vec<String> = urdf.joints.iter().map(|j| robot.joints[j.urdf_joint_index].name.clone()).collect();
        let handles = urdf.insert_using_multibody_joints(
            &mut physics.bodies,
            &mut physics.colliders,
            &mut physics.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let links: Vec<RobotLink> = links
            .into_iter()
            .zip(handles.links.iter())
            .map(|((name, tree_index), h)| RobotLink { name, body: h.body, tree_index })
            .collect();
        let body_of = |name: &str| links.iter().find(|l| l.name == name).map(|l| l.body);
        let missing = |n: &str| {
            SimError::Scene(crate::scene::SceneError::new(&spec.urdf_file, None, format!("\"{n}\""), "missing from the loaded robot"))
        };
        let joint_of = |name: &str| -> Result<MultibodyJointHandle, SimError> {
            joint_names
                .iter()
                .zip(handles.joints.iter())
                .find(|(j, _)| j.as_str() == name)
                .and_then(|(_, h)| h.joint)
                .ok_or_else(|| missing(name))
        };
        let mut arm_joints = [MultibodyJointHandle::invalid(); 5];
        for (i, n) in ARM_JOINTS.iter().enumerate() {
            arm_joints[i] = joint_of(n)?;
        }
        let finger_joints = [joint_of(FINGER_JOINTS[0])?, joint_of(FINGER_JOINTS[1])?];
        let base_body = body_of(BASE_LINK).ok_or_else(|| missing(BASE_LINK))?;
        let palm_body = body_of("gripper_palm_link").ok_or_else(|| missing("gripper_palm_link"))?;
        let palm_idx = model.tree.link("gripper_palm_link").ok_or_else(|| missing("gripper_palm_link"))?;
        let palm_to_tip = {
            let poses = model.tree.link_poses(&Isometry3::identity(), &vec![0.0; model.tree.joints.len()]);
            poses[palm_idx].inverse() * poses[model.tip]
        };
        // The planar base joint from a fixed anchor.
        let anchor = physics.bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, height)));
        let joint =
            GenericJointBuilder::new(JointAxesMask::LIN_Z | JointAxesMask::ANG_X | JointAxesMask::ANG_Y).contacts_enabled(false).build();
        let base_joint = physics
            .multibody_joints
            .insert(anchor, base_body, joint, true)
            .ok_or_else(|| SimError::Invalid { what: "robot".into(), why: format!("{scene_file}: cannot attach the base joint") })?;
        if let Some((mb, _)) = physics.multibody_joints.get_mut(base_joint) {
            mb.set_self_contacts_enabled(false);
            mb.forward_kinematics(&physics.bodies, true);
        }
        let mut bot = Youbot {
            model,
            gains: ArmGains::default(),
            links,
            base_joint,
            arm_joints,
            finger_joints,
            palm_body,
            palm_to_tip,
            base_mode: BaseMode::Velocity([0.0; 3]),
            base_ref: [0.0; 3],
            base_vel_ref: [0.0; 3],
            arm_path: None,
            arm_ref: spec.arm,
            arm_vel_ref: [0.0; 5],
            finger_target: [spec.gripper; 2],
            finger_ref: [spec.gripper; 2],
            finger_gains: FINGER_GAINS,
            held: None,
            time: 0.0,
            state: RobotState::default(),
        };
        bot.init_motors(physics);
        bot.teleport(physics, &BasePose::new(spec.base[0], spec.base[1], spec.base[2]), &spec.arm, [spec.gripper; 2]);
        Ok(bot)
    }

    fn init_motors(&self, physics: &mut PhysicsWorld) {
        let mbs = &mut physics.multibody_joints;
        if let Some((mb, id)) = mbs.get_mut(self.base_joint) {
            if let Some(link) = mb.link_mut(id) {
                for axis in [JointAxis::LinX, JointAxis::LinY, JointAxis::AngZ] {
                    link.joint.data.set_motor_model(axis, MotorModel::ForceBased);
                }
            }
        }
        for h in self.arm_joints {
            if let Some((mb, id)) = mbs.get_mut(h) {
                if let Some(link) = mb.link_mut(id) {
                    link.joint.data.set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
                }
            }
        }
        for h in self.finger_joints {
            if let Some((mb, id)) = mbs.get_mut(h) {
                if let Some(link) = mb.link_mut(id) {
                    link.joint.data.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
                }
            }
        }
    }

    /// Puts the robot in a configuration at rest (for setting up experiments).
    pub(crate) fn teleport(&mut self, physics: &mut PhysicsWorld, base: &BasePose, arm: &[f64; 5], fingers: [f64; 2]) {
        let Some((mb, _)) = physics.multibody_joints.get_mut(self.base_joint) else {
            return;
        };
        let mut disp = vec![0.0f32; mb.ndofs()];
        let set = |mb: &Multibody, h: MultibodyJointHandle, coord: usize, dof: usize, value: f64, disp: &mut Vec<f32>| {
            if let Some(link) = physics_link(mb, h) {
                let cur = link.joint.coords()[coord];
                disp[link.assembly_id() + dof] = value as f32 - cur;
            }
        };
        set(mb, self.base_joint, 0, 0, base.x * S, &mut disp);
        set(mb, self.base_joint, 1, 1, base.y * S, &mut disp);
        set(mb, self.base_joint, 5, 2, base.yaw, &mut disp);
        for i in 0..5 {
            set(mb, self.arm_joints[i], 3, 0, arm[i], &mut disp);
        }
        for i in 0..2 {
            set(mb, self.finger_joints[i], 0, 0, fingers[i] * S, &mut disp);
        }
        mb.apply_displacements(&disp);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&physics.bodies, true);
        mb.update_rigid_bodies(&mut physics.bodies, true);
        self.base_mode = BaseMode::Velocity([0.0; 3]);
        self.base_ref = [base.x, base.y, base.yaw];
        self.base_vel_ref = [0.0; 3];
        self.arm_path = None;
        self.arm_ref = *arm;
        self.arm_vel_ref = [0.0; 5];
        self.finger_target = fingers;
        self.finger_ref = fingers;
        self.after_step(physics);
    }

    /// Drives the base with a velocity in its own frame (m/s forward, m/s
    /// left, rad/s), clamped to the robot's limits and ramped at
    /// [`BASE_ACCEL`].
    pub fn set_base_velocity(&mut self, forward: f64, left: f64, yaw_rate: f64) {
        let v = [forward, left, yaw_rate].map(|x| if x.is_finite() { x } else { 0.0 });
        let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
        let s = if speed > BASE_MAX_SPEED { BASE_MAX_SPEED / speed } else { 1.0 };
        self.base_mode = BaseMode::Velocity([v[0] * s, v[1] * s, v[2].clamp(-BASE_MAX_YAW_RATE, BASE_MAX_YAW_RATE)]);
    }

    /// Moves the base to `target` along a minimum-jerk path of `duration` s.
    pub fn move_base_to(&mut self, target: &BasePose, duration: f64) {
        let from = self.base_ref;
        // Turn the short way.
        let dyaw = crate::angle::wrap_angle(target.yaw - from[2]);
        let to = [target.x, target.y, from[2] + dyaw];
        self.base_mode = BaseMode::Path(MinJerk::new(from, to, self.time, duration.max(1e-3)));
    }

    /// Moves the arm to `target` (clamped to the limits) along a minimum-jerk
    /// path of `duration` s.
    pub fn move_arm_to(&mut self, target: &[f64; 5], duration: f64) {
        let mut t = *target;
        self.model.clamp_arm(&mut t);
        self.arm_path = Some(MinJerk::new(self.arm_ref, t, self.time, duration.max(1e-3)));
    }

    /// Sets the arm's reference position and velocity directly (for
    /// following an externally planned trajectory sample by sample).
    pub fn set_arm_reference(&mut self, q: &[f64; 5], qd: &[f64; 5]) {
        let mut t = *q;
        self.model.clamp_arm(&mut t);
        self.arm_path = None;
        self.arm_ref = t;
        self.arm_vel_ref = *qd;
    }

    /// Sets each finger's target position (m, 0 = closed), reached at the real
    /// gripper's speed.
    pub fn set_gripper(&mut self, per_finger: f64) {
        let (lo, hi) = self.model.finger_limits[0];
        self.finger_target = [per_finger.clamp(lo, hi); 2];
    }

    /// Sets the finger motors' stiffness (N/m), damping (N·s/m) and force
    /// limit (N); the force limit is the grip force once a finger touches.
    pub fn set_finger_gains(&mut self, stiffness: f64, damping: f64, max_force: f64) {
        self.finger_gains = (stiffness, damping, max_force);
    }

    /// The body of the gripper's palm.
    pub(crate) fn palm_body(&self) -> RigidBodyHandle {
        self.palm_body
    }

    /// Whether the arm's and base's paths have finished.
    pub fn is_idle(&self) -> bool {
        let base_done = match self.base_mode {
            BaseMode::Path(p) => self.time >= p.end_time(),
            BaseMode::Velocity(v) => v.iter().all(|x| *x == 0.0) && self.base_vel_ref.iter().all(|x| x.abs() < 1e-9),
        };
        base_done && self.arm_path.is_none_or(|p| self.time >= p.end_time())
    }

    /// The base reference pose the controllers track.
    pub fn base_reference(&self) -> BasePose {
        BasePose::new(self.base_ref[0], self.base_ref[1], self.base_ref[2])
    }

    /// The arm reference the controllers track.
    pub fn arm_reference(&self) -> [f64; 5] {
        self.arm_ref
    }

    /// The robot's state after the last step.
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// The robot's links.
    pub fn links(&self) -> &[RobotLink] {
        &self.links
    }

    /// The name of link `i`.
    pub fn link_name(&self, i: usize) -> &str {
        self.links.get(i).map(|l| l.name.as_str()).unwrap_or("?")
    }

    /// Sets the motor references for the coming step.
    pub(crate) fn apply_controls(&mut self, physics: &mut PhysicsWorld, dt: f64) {
        self.time += dt;
        // Base reference.
        match self.base_mode {
            BaseMode::Velocity(cmd) => {
                let (c, s) = (self.base_ref[2].cos(), self.base_ref[2].sin());
                let want = [c * cmd[0] - s * cmd[1], s * cmd[0] + c * cmd[1], cmd[2]];
                for k in 0..3 {
                    let dv = (want[k] - self.base_vel_ref[k]).clamp(-BASE_ACCEL * dt, BASE_ACCEL * dt);
                    self.base_vel_ref[k] += dv;
                    self.base_ref[k] += self.base_vel_ref[k] * dt;
                }
            }
            BaseMode::Path(p) => {
                let (x, v) = p.sample(self.time);
                self.base_ref = x;
                self.base_vel_ref = v;
            }
        }
        // Arm reference.
        if let Some(p) = self.arm_path {
            let (q, qd) = p.sample(self.time);
            self.arm_ref = q;
            self.arm_vel_ref = qd;
        }
        // Fingers, at the real speed.
        for k in 0..2 {
            let d = (self.finger_target[k] - self.finger_ref[k]).clamp(-FINGER_SPEED * dt, FINGER_SPEED * dt);
            self.finger_ref[k] += d;
        }
        // Gravity feed-forward: offset each arm target so the spring holds
        // the arm's weight at the reference.
        let tau = self.model.gravity_torques(&self.base_reference(), &self.arm_ref, self.finger_ref);
        let Some((mb, _)) = physics.multibody_joints.get_mut(self.base_joint) else {
            return;
        };
        let set = |mb: &mut Multibody, h: MultibodyJointHandle, axis: JointAxis, pos: f32, vel: f32, k: f32, c: f32, max: f32| {
            if let Some(id) = physics_link(mb, h).map(|l| l.link_id()) {
                if let Some(link) = mb.link_mut(id) {
                    link.joint.data.set_motor(axis, pos, vel, k, c).set_motor_max_force(axis, max);
                }
            }
        };
        let (kl, cl, fl) = BASE_LIN_GAINS;
        let (ky, cy, fy) = BASE_YAW_GAINS;
        let bj = self.base_joint;
        set(
            mb,
            bj,
            JointAxis::LinX,
            (self.base_ref[0] * S) as f32,
            (self.base_vel_ref[0] * S) as f32,
            kl as f32,
            cl as f32,
            units::force_to_world(fl),
        );
        set(
            mb,
            bj,
            JointAxis::LinY,
            (self.base_ref[1] * S) as f32,
            (self.base_vel_ref[1] * S) as f32,
            kl as f32,
            cl as f32,
            units::force_to_world(fl),
        );
        set(
            mb,
            bj,
            JointAxis::AngZ,
            self.base_ref[2] as f32,
            self.base_vel_ref[2] as f32,
            units::torque_to_world(ky),
            units::torque_to_world(cy),
            units::torque_to_world(fy),
        );
        for i in 0..5 {
            let k = self.gains.stiffness[i];
            let q_cmd = self.arm_ref[i] - tau[i] / k;
            set(
                mb,
                self.arm_joints[i],
                JointAxis::AngX,
                q_cmd as f32,
                self.arm_vel_ref[i] as f32,
                units::torque_to_world(k),
                units::torque_to_world(self.gains.damping[i]),
                units::torque_to_world(self.gains.max_torque[i]),
            );
        }
        let (kf, cf, ff) = self.finger_gains;
        for i in 0..2 {
            set(
                mb,
                self.finger_joints[i],
                JointAxis::LinX,
                (self.finger_ref[i] * S) as f32,
                0.0,
                kf as f32,
                cf as f32,
                units::force_to_world(ff),
            );
        }
        // Effort estimate for the joint-state record.
        for i in 0..5 {
            let k = self.gains.stiffness[i];
            let q_cmd = self.arm_ref[i] - tau[i] / k;
            let e = k * (q_cmd - self.state.arm[i]) + self.gains.damping[i] * (self.arm_vel_ref[i] - self.state.arm_velocity[i]);
            self.state.arm_effort[i] = e.clamp(-self.gains.max_torque[i], self.gains.max_torque[i]);
        }
    }

    /// Reads the joint state from the physics.
    pub(crate) fn after_step(&mut self, physics: &PhysicsWorld) {
        let Some((mb, _)) = physics.multibody_joints.get(self.base_joint) else {
            return;
        };
        let read = |h: MultibodyJointHandle, coord: usize| physics_link(mb, h).map(|l| l.joint.coords()[coord] as f64).unwrap_or(0.0);
        let vel = |h: MultibodyJointHandle, dof: usize| {
            physics_link(mb, h).map(|l| mb.joint_velocity(l).get(dof).copied().unwrap_or(0.0) as f64).unwrap_or(0.0)
        };
        let bj = self.base_joint;
        self.state.base = BasePose::new(read(bj, 0) / S, read(bj, 1) / S, read(bj, 5));
        self.state.base_velocity = [vel(bj, 0) / S, vel(bj, 1) / S, vel(bj, 2)];
        for i in 0..5 {
            self.state.arm[i] = read(self.arm_joints[i], 3);
            self.state.arm_velocity[i] = vel(self.arm_joints[i], 0);
        }
        for i in 0..2 {
            self.state.fingers[i] = read(self.finger_joints[i], 0) / S;
            self.state.finger_velocity[i] = vel(self.finger_joints[i], 0) / S;
        }
    }

    /// The fingertip pose measured in the physics (m).
    pub fn tip_pose(&self, physics_bodies: &RigidBodySet) -> Isometry3<f64> {
        pose_from_world(physics_bodies[self.palm_body].position()) * self.palm_to_tip
    }

    /// World poses of every link measured in the physics (m), with names.
    pub fn link_poses(&self, physics_bodies: &RigidBodySet) -> Vec<(String, Isometry3<f64>)> {
        self.links.iter().map(|l| (l.name.clone(), pose_from_world(physics_bodies[l.body].position()))).collect()
    }
}

fn physics_link(mb: &Multibody, h: MultibodyJointHandle) -> Option<&MultibodyLink> {
    mb.links().find(|l| l.rigid_body_handle().0 == h.0)
}
