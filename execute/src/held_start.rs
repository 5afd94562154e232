//! Start states with an object in the hand, for the environments whose primitive begins with
//! it held: the youBot is placed (teleported; no motion is planned) behind the object with the
//! fingertip at its grasp point pointing down, the fingers close and the arm lifts it. Not a
//! skill: the robot's own grasps are in [`grasp`](crate::grasp).

use crate::error::Result;
use nalgebra::{Point3, Unit, Vector3};
use slhap_sim::robot::{BasePose, FORWARD, IkOptions, IkTarget, Orientation, solve_ik};
use slhap_sim::scene::ShapeSpec;
use slhap_sim::{ObjectId, World};

/// Height (m) a grasped nut is lifted to when a primitive starts with it in the gripper.
pub const NUT_LIFT: f64 = 0.05;
/// Height (m) the grasped tire is lifted to (the knob is high; the arm's reach shrinks with height).
pub const TIRE_LIFT: f64 = 0.035;
/// Base distance behind a grasp point when setting up a grasp (m): within
/// the arm's straight-down reach and clear of the table and hub stands.
const GRASP_BASE_OFFSET: f64 = 0.42;

/// Where the fingertip grasps an object (m, world): a nut at its middle, the
/// tire at its knob.
pub fn grasp_point(world: &World, id: ObjectId) -> Point3<f64> {
    let pose = world.object_pose(id);
    let local = match world.scene().get(id).shape {
        ShapeSpec::Nut(n) => Point3::new(0.0, 0.0, n.height / 2.0),
        ShapeSpec::Tire(t) => Point3::new(0.0, 0.0, t.disc_thickness + t.knob_length * 0.5),
        ShapeSpec::Box { size, .. } => Point3::new(0.0, 0.0, size[2] / 2.0),
        _ => Point3::origin(),
    };
    pose * local
}

/// Grasps `id` where it lies with the youBot: the base behind it, the
/// fingertip at the grasp point pointing down with the fingers open, the
/// fingers closed, then the object lifted by `lift` m. Fails unless the
/// `held` predicate holds afterwards.
pub fn place_holding(world: &mut World, id: ObjectId) -> Result<()> {
    // The tire's knob is higher than a nut: lift it less, within the arm's reach.
    let lift = if world.scene().get(id).kind == slhap_sim::ObjectKind::Tire { TIRE_LIFT } else { NUT_LIFT };
    let name = world.scene().get(id).name.clone();
    let g = grasp_point(world, id);
    let base = BasePose::new(g.x - GRASP_BASE_OFFSET, g.y, 0.0);
    let down = Orientation::Axis(Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0)));
    let model = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?.model.clone();
    let open = model.finger_limits[0].1;
    let seed = FORWARD;
    let options = IkOptions { move_base: false, ..IkOptions::default() };
    let at = solve_ik(&model, &IkTarget { position: g.coords, orientation: down }, &base, &seed, &options)
        .map_err(|e| crate::ExecuteError::Invalid(format!("grasping `{name}`: {e}")))?;
    let up = solve_ik(&model, &IkTarget { position: g.coords + Vector3::new(0.0, 0.0, lift), orientation: down }, &base, &at.arm, &options)
        .map_err(|e| crate::ExecuteError::Invalid(format!("lifting `{name}`: {e}")))?;
    world.teleport_youbot(&base, &at.arm, [open; 2])?;
    world.step_for(0.05);
    if let Some(bot) = world.youbot_mut() {
        bot.set_gripper(0.0);
    }
    world.step_for(0.25);
    if let Some(bot) = world.youbot_mut() {
        bot.move_arm_to(&up.arm, 0.6);
    }
    world.step_for(0.8);
    world.check_finite()?;
    let held = world.held(id)?;
    if !held.holds {
        return Err(crate::ExecuteError::Invalid(format!("the youBot's fingers do not hold `{name}` after grasping it: {}", held.detail)));
    }
    Ok(())
}
