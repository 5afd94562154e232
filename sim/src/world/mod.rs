//! The Rapier world of a scene: millimetres inside, SI at every method,
//! z up, a fixed step, named bodies.

mod config;
pub(crate) mod groups;
mod hand;
mod show;
mod trace;

pub use config::WorldConfig;
pub use groups::Owner;
pub use hand::{Grasp, GraspCompliance, Hand};
pub use trace::{TraceSample, trace_joint_names};

use crate::error::SimError;
use crate::geometry::{ColliderPart, collider_parts};
use crate::robot::Youbot;
use crate::scene::{ObjectId, ObjectKind, Scene};
use crate::units::{self, S, pose_from_world, pose_to_world, vec_from_world};
use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

/// Gravity (m/s²), along −z.
pub const GRAVITY: f64 = 9.81;

/// The bodies of one scene object.
#[derive(Clone)]
pub(crate) struct ObjectBody {
    pub body: RigidBodyHandle,
    pub colliders: Vec<ColliderHandle>,
    pub parts: Vec<ColliderPart>,
}

/// The physics world of a scene.
pub struct World {
    pub(crate) physics: PhysicsWorld,
    pub(crate) scene: Scene,
    pub(crate) objects: Vec<ObjectBody>,
    pub(crate) hand: Option<Hand>,
    pub(crate) robot: Option<Youbot>,
    config: WorldConfig,
    steps: u64,
    trace: Option<trace::Trace>,
}

impl World {
    /// Builds the world of `scene` with the default (contact-faithful)
    /// configuration.
    pub fn new(scene: &Scene) -> Result<World, SimError> {
        World::with_config(scene, WorldConfig::default())
    }

    /// Builds the world of `scene` with `config`.
    pub fn with_config(scene: &Scene, config: WorldConfig) -> Result<World, SimError> {
        if !(config.dt > 0.0 && config.dt <= 0.01) {
            return Err(SimError::Invalid { what: "dt".into(), why: format!("expected 0 < dt <= 0.01 s, got {}", config.dt) });
        }
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -(GRAVITY * S) as f32);
        physics.integration_parameters = config.integration_parameters();
        let mut objects = Vec::with_capacity(scene.objects.len());
        for (i, o) in scene.objects.iter().enumerate() {
            let parts = collider_parts(&o.shape);
            let body = if o.is_dynamic() { RigidBodyBuilder::dynamic().can_sleep(true) } else { RigidBodyBuilder::fixed() }
                .pose(pose_to_world(&o.pose))
                .user_data(Owner::Object(i).to_user_data())
                .build();
            let bh = physics.bodies.insert(body);
            let groups = match (o.kind, o.is_dynamic()) {
                (ObjectKind::Floor, _) => groups::floor(),
                (_, true) => groups::movable(),
                (_, false) => groups::fixed(),
            };
            let mut colliders = Vec::with_capacity(parts.len());
            for part in &parts {
                let mut cb = ColliderBuilder::new(part.shape.clone())
                    .position(part.pose)
                    .friction(o.friction as f32)
                    .restitution(0.0)
                    .collision_groups(groups)
                    .user_data(Owner::Object(i).to_user_data());
                cb = match part.mass {
                    Some(m) => cb.mass(m as f32),
                    None => cb.density(0.0),
                };
                colliders.push(physics.colliders.insert_with_parent(cb.build(), bh, &mut physics.bodies));
            }
            objects.push(ObjectBody { body: bh, colliders, parts });
        }
        let hand = scene.hand.map(|pose| {
            let body = physics.bodies.insert(RigidBodyBuilder::kinematic_position_based().pose(pose_to_world(&pose)).build());
            Hand { body, grasp: None, target: None }
        });
        let robot = match &scene.robot {
            Some(spec) => Some(Youbot::insert(&mut physics, spec, &scene.file)?),
            None => None,
        };
        // No collision detection here: `PhysicsWorld::detect_collisions`
        // before the first step consumes Rapier's change tracking, and the
        // youBot's multibody was then never simulated (measured: the arm
        // stayed frozen). Queries do not use the broad phase (see `query`).
        Ok(World { physics, scene: scene.clone(), objects, hand, robot, config, steps: 0, trace: None })
    }

    /// The scene this world was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The step and contact configuration.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// The physics step (s).
    pub fn dt(&self) -> f64 {
        self.config.dt
    }

    /// Simulation time (s): steps taken × dt.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.dt
    }

    /// Number of steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Whether a body has left any plausible state (a coordinate or velocity not finite, or
    /// beyond 10 km): rapier panics on the next step of such a world (`min > max, or either
    /// was NaN`, found by fuzzing scenes that start with objects inside the robot).
    fn blown_up(&self) -> bool {
        const LIMIT_MM: f32 = 1e7;
        self.physics.bodies.iter().any(|(_, b)| {
            let (t, v) = (b.translation(), b.linvel());
            !(t.is_finite() && v.is_finite()) || t.abs().max_element() > LIMIT_MM || v.abs().max_element() > LIMIT_MM
        })
    }

    /// Advances the world by one step: applies the hand's target pose and
    /// the robot's controllers, then steps the physics. A world whose physics has blown up
    /// is not stepped further (it would panic inside rapier): its clock goes on and its bodies
    /// stay where they are; [`World::check_finite`] says where it went.
    pub fn step(&mut self) {
        if self.blown_up() {
            self.steps += 1;
            return;
        }
        if let Some(hand) = &mut self.hand {
            if let Some(t) = hand.target {
                self.physics.bodies[hand.body].set_next_kinematic_position(pose_to_world(&t));
            }
            if let Some(g) = hand.grasp {
                self.physics.bodies[self.objects[g.object.0].body].wake_up(true);
            }
        }
        if let Some(robot) = &mut self.robot {
            robot.apply_controls(&mut self.physics, self.config.dt);
        }
        self.physics.step();
        self.steps += 1;
        if let Some(robot) = &mut self.robot {
            robot.after_step(&self.physics);
        }
        self.record_trace();
    }

    /// Steps for `seconds` of simulation time.
    pub fn step_for(&mut self, seconds: f64) {
        let n = (seconds / self.config.dt).round().max(0.0) as u64;
        for _ in 0..n {
            self.step();
        }
    }

    /// The id of the object named `name`.
    pub fn id(&self, name: &str) -> Result<ObjectId, SimError> {
        self.scene.id(name).ok_or_else(|| SimError::UnknownObject(name.to_string()))
    }

    /// The pose of object `id` (m).
    pub fn object_pose(&self, id: ObjectId) -> Isometry3<f64> {
        pose_from_world(self.physics.bodies[self.objects[id.0].body].position())
    }

    /// The pose of the object named `name` (m).
    pub fn pose(&self, name: &str) -> Result<Isometry3<f64>, SimError> {
        Ok(self.object_pose(self.id(name)?))
    }

    /// Linear (m/s) and angular (rad/s) velocity of object `id`.
    pub fn object_velocity(&self, id: ObjectId) -> (Vector3<f64>, Vector3<f64>) {
        let b = &self.physics.bodies[self.objects[id.0].body];
        let w = b.angvel();
        (vec_from_world(b.linvel()), Vector3::new(w.x as f64, w.y as f64, w.z as f64))
    }

    /// Whether object `id` is at rest: speed under 5 mm/s and angular speed
    /// under 0.05 rad/s (or asleep).
    pub fn is_at_rest(&self, id: ObjectId) -> bool {
        let b = &self.physics.bodies[self.objects[id.0].body];
        if !b.is_dynamic() || b.is_sleeping() {
            return true;
        }
        let (v, w) = self.object_velocity(id);
        v.norm() < 0.005 && w.norm() < 0.05
    }

    /// Moves a movable object to `pose` at rest (a teleport, for setting up
    /// experiments).
    pub fn set_object_pose(&mut self, id: ObjectId, pose: &Isometry3<f64>) -> Result<(), SimError> {
        let o = &self.scene.objects[id.0];
        if !o.is_dynamic() {
            return Err(SimError::NotMovable(o.name.clone()));
        }
        let b = &mut self.physics.bodies[self.objects[id.0].body];
        b.set_position(pose_to_world(pose), true);
        b.set_linvel(Vector::ZERO, true);
        b.set_angvel(Vector::ZERO, true);
        // Queries read collider positions: bring them along now, not at the
        // next step.
        self.physics.bodies.propagate_modified_body_positions_to_colliders(&mut self.physics.colliders);
        Ok(())
    }

    /// Moves a fixed object (a hub with its studs, the table, an obstacle)
    /// to `pose`, carrying its parts along: for perturbed scenes.
    pub fn move_fixed_object(&mut self, id: ObjectId, pose: &Isometry3<f64>) -> Result<(), SimError> {
        let o = &self.scene.objects[id.0];
        if o.is_dynamic() {
            return Err(SimError::Invalid { what: "object".into(), why: format!("`{}` is movable; use set_object_pose", o.name) });
        }
        let old = o.pose;
        let delta = pose * old.inverse();
        // The object and its parts, their parts and so on (a car's hubs and
        // their studs).
        let mut ids = vec![id];
        let mut k = 0;
        while k < ids.len() {
            ids.extend(self.scene.objects[ids[k].0].parts.iter().copied());
            k += 1;
        }
        for i in ids {
            let new = delta * self.scene.objects[i.0].pose;
            self.scene.objects[i.0].pose = new;
            self.physics.bodies[self.objects[i.0].body].set_position(pose_to_world(&new), true);
        }
        self.physics.bodies.propagate_modified_body_positions_to_colliders(&mut self.physics.colliders);
        Ok(())
    }

    /// The collider parts (shapes in mm, object frame) of object `id`.
    pub fn object_parts(&self, id: ObjectId) -> &[ColliderPart] {
        &self.objects[id.0].parts
    }

    /// The hand, if the scene has one.
    pub fn hand(&self) -> Option<&Hand> {
        self.hand.as_ref()
    }

    /// The hand's current pose (m).
    pub fn hand_pose(&self) -> Result<Isometry3<f64>, SimError> {
        let h = self.hand.as_ref().ok_or(SimError::NoHand)?;
        Ok(pose_from_world(self.physics.bodies[h.body].position()))
    }

    /// Sets where the hand will be at the end of the next step.
    pub fn set_hand_target(&mut self, pose: &Isometry3<f64>) -> Result<(), SimError> {
        if !pose.translation.vector.iter().all(|v| v.is_finite()) {
            return Err(SimError::Invalid { what: "hand pose".into(), why: "expected finite numbers".into() });
        }
        let h = self.hand.as_mut().ok_or(SimError::NoHand)?;
        h.target = Some(*pose);
        Ok(())
    }

    /// Puts the hand at `pose` now (no motion in between; for setting up).
    pub fn teleport_hand(&mut self, pose: &Isometry3<f64>) -> Result<(), SimError> {
        let h = self.hand.as_mut().ok_or(SimError::NoHand)?;
        h.target = Some(*pose);
        self.physics.bodies[h.body].set_position(pose_to_world(pose), true);
        Ok(())
    }

    /// Grasps object `id` where it is now, with a compliant joint.
    pub fn grasp(&mut self, id: ObjectId, compliance: GraspCompliance) -> Result<(), SimError> {
        let hand = self.hand.as_ref().ok_or(SimError::NoHand)?;
        if let Some(g) = hand.grasp {
            return Err(SimError::AlreadyHolding(self.scene.objects[g.object.0].name.clone()));
        }
        let g = self.compliant_joint(hand.body, id, compliance)?;
        if let Some(h) = self.hand.as_mut() {
            h.grasp = Some(g);
        }
        Ok(())
    }

    /// Holds object `id` in the youBot's gripper where it is now, with the
    /// same compliant joint as the hand's grasp, from the palm. The caller
    /// decides when a grasp has formed (the validation: both fingers touch
    /// the object after closing); [`World::youbot_release`] ends it.
    pub fn youbot_hold(&mut self, id: ObjectId, compliance: GraspCompliance) -> Result<(), SimError> {
        let robot = self.robot.as_ref().ok_or(SimError::NoRobot)?;
        if let Some(g) = robot.held {
            return Err(SimError::AlreadyHolding(self.scene.objects[g.object.0].name.clone()));
        }
        let g = self.compliant_joint(robot.palm_body(), id, compliance)?;
        if let Some(r) = self.robot.as_mut() {
            r.held = Some(g);
        }
        Ok(())
    }

    /// Ends the youBot's hold; returns what it held.
    pub fn youbot_release(&mut self) -> Option<ObjectId> {
        let g = self.robot.as_mut()?.held.take()?;
        self.physics.impulse_joints.remove(g.joint, true);
        self.physics.bodies[self.objects[g.object.0].body].wake_up(true);
        Some(g.object)
    }

    /// The object the youBot's gripper holds.
    pub fn held_by_youbot(&self) -> Option<ObjectId> {
        self.robot.as_ref().and_then(|r| r.held.map(|g| g.object))
    }

    /// A compliant 6-DOF joint from `holder` to object `id` at their
    /// current relative pose: springs of `compliance`'s natural frequencies
    /// for the object's mass and mean inertia, contacts between the two off.
    fn compliant_joint(&mut self, holder: RigidBodyHandle, id: ObjectId, compliance: GraspCompliance) -> Result<Grasp, SimError> {
        let o = &self.scene.objects[id.0];
        if !o.is_dynamic() {
            return Err(SimError::NotMovable(o.name.clone()));
        }
        let obj_body = self.objects[id.0].body;
        let holder_pose = pose_from_world(self.physics.bodies[holder].position());
        let obj_pose = self.object_pose(id);
        let offset = holder_pose.inverse() * obj_pose;
        let rb = &self.physics.bodies[obj_body];
        let mass = rb.mass() as f64;
        let inertia = rb.mass_properties().local_mprops.principal_inertia();
        let i_mean = units::inertia_from_world_mean(inertia);
        let (wl, wa) = (std::f64::consts::TAU * compliance.linear_hz, std::f64::consts::TAU * compliance.angular_hz);
        let (kl, cl) = (mass * wl * wl, 2.0 * compliance.damping_ratio * mass * wl);
        let (ka, ca) = (i_mean * wa * wa, 2.0 * compliance.damping_ratio * i_mean * wa);
        let mut jb = GenericJointBuilder::new(JointAxesMask::empty())
            .local_frame1(pose_to_world(&offset))
            .local_frame2(Pose::IDENTITY)
            .contacts_enabled(false);
        for axis in [JointAxis::LinX, JointAxis::LinY, JointAxis::LinZ] {
            jb = jb.motor_model(axis, MotorModel::ForceBased).motor_position(axis, 0.0, kl as f32, cl as f32);
        }
        for axis in [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ] {
            jb = jb.motor_model(axis, MotorModel::ForceBased).motor_position(
                axis,
                0.0,
                units::torque_to_world(ka),
                units::torque_to_world(ca),
            );
        }
        let joint = self.physics.impulse_joints.insert(holder, obj_body, jb.build(), true);
        Ok(Grasp { object: id, offset, joint })
    }

    /// Releases whatever the hand holds; returns it.
    pub fn release(&mut self) -> Option<ObjectId> {
        let h = self.hand.as_mut()?;
        let g = h.grasp.take()?;
        self.physics.impulse_joints.remove(g.joint, true);
        self.physics.bodies[self.objects[g.object.0].body].wake_up(true);
        Some(g.object)
    }

    /// The object the hand holds.
    pub fn held_by_hand(&self) -> Option<ObjectId> {
        self.hand.as_ref().and_then(|h| h.grasp.map(|g| g.object))
    }

    /// The name of a collider's owner: the object's name, or `youBot <link>`.
    pub fn owner_name(&self, owner: Owner) -> String {
        match owner {
            Owner::Object(i) => self.scene.objects.get(i).map(|o| o.name.clone()).unwrap_or_else(|| format!("object {i}")),
            Owner::RobotLink(i) => match &self.robot {
                Some(r) if i < r.links().len() => format!("youBot {}", r.link_name(i)),
                _ => format!("robot link {i}"),
            },
        }
    }

    /// The youBot, if the scene has one.
    pub fn youbot(&self) -> Option<&Youbot> {
        self.robot.as_ref()
    }

    /// The youBot, for commands.
    pub fn youbot_mut(&mut self) -> Option<&mut Youbot> {
        self.robot.as_mut()
    }

    /// The youBot's fingertip pose measured in the physics (m).
    pub fn youbot_tip_pose(&self) -> Result<Isometry3<f64>, SimError> {
        Ok(self.robot.as_ref().ok_or(SimError::NoRobot)?.tip_pose(&self.physics.bodies))
    }

    /// World poses (m) of every youBot link measured in the physics.
    pub fn youbot_link_poses(&self) -> Result<Vec<(String, Isometry3<f64>)>, SimError> {
        Ok(self.robot.as_ref().ok_or(SimError::NoRobot)?.link_poses(&self.physics.bodies))
    }

    /// Puts the youBot in a configuration at rest.
    pub fn teleport_youbot(&mut self, base: &crate::robot::BasePose, arm: &[f64; 5], fingers: [f64; 2]) -> Result<(), SimError> {
        let r = self.robot.as_mut().ok_or(SimError::NoRobot)?;
        r.teleport(&mut self.physics, base, arm, fingers);
        Ok(())
    }

    /// Checks that every body is finite and inside a 20 m box around the
    /// origin.
    pub fn check_finite(&self) -> Result<(), SimError> {
        for (_, b) in self.physics.bodies.iter() {
            let t = b.translation();
            if !(t.x.is_finite() && t.y.is_finite() && t.z.is_finite()) || t.abs().max_element() > 20_000.0 {
                let owner = Owner::from_user_data(b.user_data);
                let name = match owner {
                    Some(Owner::Object(i)) => self.scene.objects[i].name.clone(),
                    Some(Owner::RobotLink(i)) => self.robot.as_ref().map(|r| r.link_name(i).to_string()).unwrap_or_default(),
                    None => "the hand".into(),
                };
                return Err(SimError::Diverged(format!("{name} is at {t:?} mm")));
            }
        }
        Ok(())
    }

    /// The owner of a collider.
    pub(crate) fn owner(&self, h: ColliderHandle) -> Option<Owner> {
        self.physics.colliders.get(h).and_then(|c| Owner::from_user_data(c.user_data))
    }
}
