//! What the Primitive and TireRotation environments ask for: each plan step's
//! goal position for its target object, its success predicate (decided by
//! the sim's physics predicates), and the start state of a primitive (the
//! plan's symbolic state before it, put into the world; an object the plan
//! has in the hand is grasped by the youBot's fingers and lifted by
//! `slhap_execute::held_start`). A put-down succeeds only in its goal region:
//! within [`PUT_DOWN_RADIUS_NUT`] or [`PUT_DOWN_RADIUS_TIRE`] of the goal spot
//! across the table, upright within [`PUT_DOWN_TILT`], released and at rest.

use crate::error::EnvError;
use nalgebra::Vector3;
use rand::Rng;
use slhap_sim::scene::ShapeSpec;
use slhap_sim::task::{Primitive, PrimitiveCall};
use slhap_sim::{ObjectId, World};

/// Height (m) a picked object must rise above its start (DESIGN.md section 6).
pub const LIFT: f64 = 0.03;
/// How far (m) above the studs' tops an unscrewed nut or unhung tire must be.
pub const CLEAR: f64 = 0.01;
/// Height (m) above its goal position of the goal of a pick (start + LIFT + margin).
const PICK_GOAL_RISE: f64 = 0.05;
/// How far (m) across the table a put-down nut may come to rest from its goal spot: a
/// little more than its 17 mm across flats.
pub const PUT_DOWN_RADIUS_NUT: f64 = 0.02;
/// How far (m) across the table a put-down tire may come to rest from its goal spot: a
/// sixth of its 24 cm ring.
pub const PUT_DOWN_RADIUS_TIRE: f64 = 0.04;
/// How far (rad) from upright a put-down object may rest (10°).
pub const PUT_DOWN_TILT: f64 = 10.0 * std::f64::consts::PI / 180.0;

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

/// Nearest and farthest (m) a Primitive-v0 put-down's goal spot is drawn from where the object
/// was picked up.
pub const PUT_DOWN_SPOT_DISTANCE: [f64; 2] = [0.10, 0.25];
/// Clearance (m) between a drawn goal spot's object and the other objects and the table's edge.
const SPOT_CLEARANCE: f64 = 0.01;
/// Draws of a goal spot before giving up.
const SPOT_DRAWS: usize = 500;

/// Radius (m) of the circle an object's shape covers across the ground.
fn footprint(shape: &ShapeSpec) -> f64 {
    match shape {
        ShapeSpec::Nut(n) => n.across_flats / (std::f64::consts::PI / 6.0).cos() / 2.0,
        ShapeSpec::Tire(t) => t.ring_outer_diameter / 2.0,
        ShapeSpec::Box { size, .. } => size[0].hypot(size[1]) / 2.0,
        ShapeSpec::Cylinder { diameter, .. } => diameter / 2.0,
        _ => 0.0,
    }
}

/// A goal spot for putting `target` down on `table` (a box): on its top with the object whole
/// on it, [`PUT_DOWN_SPOT_DISTANCE`] across from where the object is now, clear of every other
/// movable object; drawn from `rng`.
pub fn put_down_spot(world: &World, target: ObjectId, table: ObjectId, rng: &mut impl Rng) -> Result<Vector3<f64>, EnvError> {
    let scene = world.scene();
    let (t, tb) = (scene.get(target), scene.get(table));
    let ShapeSpec::Box { size, .. } = tb.shape else {
        return Err(EnvError::Setup(format!("putting `{}` down: `{}` is not a box to draw a goal spot on", t.name, tb.name)));
    };
    let r = footprint(&t.shape);
    let from = world.object_pose(target).translation.vector;
    let table_pose = world.object_pose(table);
    let others: Vec<(Vector3<f64>, f64)> = scene
        .objects
        .iter()
        .enumerate()
        .filter(|(i, o)| *i != target.0 && o.is_dynamic())
        .map(|(i, o)| (world.object_pose(ObjectId(i)).translation.vector, footprint(&o.shape)))
        .collect();
    let [near, far] = PUT_DOWN_SPOT_DISTANCE;
    for _ in 0..SPOT_DRAWS {
        let (d, a) = (rng.random_range(near..=far), rng.random_range(0.0..std::f64::consts::TAU));
        let spot = Vector3::new(from.x + d * a.cos(), from.y + d * a.sin(), table_pose.translation.z + size[2]);
        let local = table_pose.inverse_transform_point(&spot.into());
        let on_table = local.x.abs() + r + SPOT_CLEARANCE <= size[0] / 2.0 && local.y.abs() + r + SPOT_CLEARANCE <= size[1] / 2.0;
        let clear = others.iter().all(|(p, ro)| (p - spot).xy().norm() >= r + ro + SPOT_CLEARANCE);
        if on_table && clear {
            return Ok(spot);
        }
    }
    Err(EnvError::Setup(format!(
        "putting `{}` down: no free spot on `{}` {near}-{far} m from where it lies ({SPOT_DRAWS} draws)",
        t.name, tb.name
    )))
}

/// The hub a stud belongs to (or the stud itself).
fn hub_of(world: &World, stud: ObjectId) -> ObjectId {
    world.scene().get(stud).parent.unwrap_or(stud)
}

impl TaskStep {
    /// The step `call` in `world` as it is now; a put-down's goal spot is `put_down_goal` if
    /// given, else the target's spot in the scene file.
    pub fn new(world: &World, call: &PrimitiveCall, put_down_goal: Option<Vector3<f64>>) -> Result<TaskStep, EnvError> {
        let target = world.id(&call.target)?;
        let reference = world.id(&call.reference)?;
        let start = world.object_pose(target).translation.vector;
        let rp = world.object_pose(reference).translation.vector;
        let file_pose = world.scene().get(target).pose.translation.vector;
        let goal = match call.primitive {
            Primitive::PickUpNut | Primitive::PickUpTire => start + Vector3::new(0.0, 0.0, PICK_GOAL_RISE),
            Primitive::PutDownNut | Primitive::PutDownTire => put_down_goal.unwrap_or(file_pose),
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

    /// How far across the table from its goal spot this put-down's object may rest (m).
    pub fn put_down_radius(&self) -> f64 {
        if self.call.primitive == Primitive::PutDownTire { PUT_DOWN_RADIUS_TIRE } else { PUT_DOWN_RADIUS_NUT }
    }

    /// Whether the step is achieved, by the physics predicates (a put-down also in its goal region).
    pub fn achieved(&self, world: &World) -> Result<bool, EnvError> {
        let z = world.object_pose(self.target).translation.z;
        Ok(match self.call.primitive {
            Primitive::PickUpNut | Primitive::PickUpTire => z - self.start_z >= LIFT && world.held(self.target)?.holds,
            Primitive::PutDownNut | Primitive::PutDownTire => {
                let pose = world.object_pose(self.target);
                let across = (pose.translation.vector - self.goal).xy().norm();
                let tilt = (pose.rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos();
                across <= self.put_down_radius()
                    && tilt <= PUT_DOWN_TILT
                    && world.resting_on(self.target, self.reference)?.holds
                    && !world.held(self.target)?.holds
            }
            Primitive::Screw => world.nut_seated(self.target, self.reference)?.holds,
            Primitive::Hang => world.tire_hung(self.target, self.reference)?.holds,
            Primitive::Unscrew | Primitive::Unhang => z >= self.goal.z - 2.0 * CLEAR && world.held(self.target)?.holds,
        })
    }
}
