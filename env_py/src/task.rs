//! What the Primitive and TireRotation environments ask for: each plan step's
//! goal position for its target object, its success predicate (decided by
//! the sim's physics predicates), and the start state of a primitive (the
//! plan's symbolic state before it, put into the world; an object the plan
//! has in the hand is grasped by the youBot's fingers and lifted by
//! `slhap_execute::held_start`).

use crate::error::EnvError;
use nalgebra::Vector3;
use slhap_sim::scene::ShapeSpec;
use slhap_sim::task::{Primitive, PrimitiveCall};
use slhap_sim::{ObjectId, World};

/// Height (m) a picked object must rise above its start (DESIGN.md section 6).
pub const LIFT: f64 = 0.03;
/// How far (m) above the studs' tops an unscrewed nut or unhung tire must be.
pub const CLEAR: f64 = 0.01;
/// Height (m) above its goal position of the goal of a pick (start + LIFT + margin).
const PICK_GOAL_RISE: f64 = 0.05;

/// One plan step as the environment tracks it.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskStep {
    /// The call.
    pub call: PrimitiveCall,
    /// The moving object.
    pub target: ObjectId,
    /// The reference object.
    pub reference: ObjectId,
    /// Where the target object's origin should end up (m, world).
    pub goal: Vector3<f64>,
    /// The target's height when the step began (m).
    pub start_z: f64,
}

/// Height of the tallest stud of `hub` above its frame (m).
fn stud_length(world: &World, hub: ObjectId) -> f64 {
    world
        .scene()
        .get(hub)
        .parts
        .iter()
        .filter_map(|s| match world.scene().get(*s).shape {
            ShapeSpec::Stud { length, .. } => Some(length),
            _ => None,
        })
        .fold(0.0, f64::max)
}

/// The hub a stud belongs to (or the stud itself).
fn hub_of(world: &World, stud: ObjectId) -> ObjectId {
    world.scene().get(stud).parent.unwrap_or(stud)
}

impl TaskStep {
    /// The step `call` in `world` as it is now.
    pub fn new(world: &World, call: &PrimitiveCall) -> Result<TaskStep, EnvError> {
        let target = world.id(&call.target)?;
        let reference = world.id(&call.reference)?;
        let start = world.object_pose(target).translation.vector;
        let rp = world.object_pose(reference).translation.vector;
        let file_pose = world.scene().get(target).pose.translation.vector;
        let goal = match call.primitive {
            Primitive::PickUpNut | Primitive::PickUpTire => start + Vector3::new(0.0, 0.0, PICK_GOAL_RISE),
            Primitive::PutDownNut | Primitive::PutDownTire => file_pose,
            Primitive::Screw => {
                // On the flange, or on the disc of a tire hung on the stud's hub.
                let hub = hub_of(world, reference);
                let on_tire = world
                    .scene()
                    .of_kind(slhap_sim::ObjectKind::Tire)
                    .into_iter()
                    .find(|&t| world.tire_hung(t, hub).map(|v| v.holds).unwrap_or(false))
                    .and_then(|t| match world.scene().get(t).shape {
                        ShapeSpec::Tire(ts) => Some(ts.disc_thickness),
                        _ => None,
                    })
                    .unwrap_or(0.0);
                rp + Vector3::new(0.0, 0.0, on_tire)
            }
            Primitive::Hang => rp,
            Primitive::Unscrew => {
                let hub = hub_of(world, reference);
                rp + Vector3::new(0.0, 0.0, stud_length(world, hub) + 3.0 * CLEAR)
            }
            Primitive::Unhang => rp + Vector3::new(0.0, 0.0, stud_length(world, reference) + 3.0 * CLEAR),
        };
        Ok(TaskStep { call: call.clone(), target, reference, goal, start_z: start.z })
    }

    /// Whether the step is achieved, by the physics predicates.
    pub fn achieved(&self, world: &World) -> Result<bool, EnvError> {
        let z = world.object_pose(self.target).translation.z;
        Ok(match self.call.primitive {
            Primitive::PickUpNut | Primitive::PickUpTire => z - self.start_z >= LIFT && world.held(self.target)?.holds,
            Primitive::PutDownNut | Primitive::PutDownTire => {
                world.resting_on(self.target, self.reference)?.holds && !world.held(self.target)?.holds
            }
            Primitive::Screw => world.nut_seated(self.target, self.reference)?.holds,
            Primitive::Hang => world.tire_hung(self.target, self.reference)?.holds,
            Primitive::Unscrew | Primitive::Unhang => z >= self.goal.z - 2.0 * CLEAR && world.held(self.target)?.holds,
        })
    }
}
