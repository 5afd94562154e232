//! Grasping by contact: the fingertip poses that put the two fingers on a pair of a nut's
//! opposite flats or around the wheel's knob, and the closing of the fingers until both touch
//! the object (the caller measures the grasp transform from what it then perceives).
//!
//! What holds the object: once both fingers touch it, the same compliant joint as the
//! demonstrator's hand (`World::youbot_hold`), released when the gripper opens. Finger
//! friction alone did not hold in Rapier (measured: at 5 N the finger contacts crept through
//! the nut's 1.5 mm wall, at 1 N the fingers went asymmetric and the nut fell during a base
//! move). The fingers close with [`FINGER_FORCE`] and then stay on the object with
//! [`HOLD_FORCE`], since a squeeze off the nut's centre twists it in the hold's springs.

use crate::drive::bot_mut;
use crate::verdict::{Failure, FailureClass};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use slhap_learning::tsr::circle::wrap_pi;
use slhap_sim::{ObjectId, World};
use std::f64::consts::PI;

/// Finger force limit while closing (N): the real gripper's 1 N per finger.
pub const FINGER_FORCE: f64 = 1.0;
/// Finger force while an object is held (N): a light touch on the flats.
pub const HOLD_FORCE: f64 = 0.02;
/// Height of the fingertip above the nut's bottom face in a grasp (m): the 45 mm fingers
/// cover the upper 12 mm of the 20 mm nut, and the palm stays 10 mm above a stud's tip when
/// the nut is seated.
pub const GRASP_HEIGHT: f64 = 0.008;
/// How far the fingertips reach down the wheel's 40 mm knob from its top (m): to 3 mm above
/// the disc, with the palm still 8 mm above the knob. The gripper's depth, not the learned
/// hold (`Handling::hold`, where the demonstrator's hand closed: 12 mm below the knob's top):
/// with the fingertips there the youBot reached the wheel from no base pose (its base 94–96 mm
/// in the table, 10 of 10 scenes of `validate --perturb 9 --seed 0`), 25 mm higher than a
/// 5-joint arm pointing down reaches beside the table.
pub const KNOB_DEPTH: f64 = 0.037;
/// A closed finger nearer the palm's centre than this (m) has closed on nothing.
pub const EMPTY_FINGER: f64 = 0.005;

/// Sets the finger gains of the grasps on the youBot in `world`.
pub fn set_grip(world: &mut World) -> Result<(), Failure> {
    set_finger_force(world, FINGER_FORCE)
}

/// The finger motors at the sim's stiffness and damping with force limit `force` (N).
fn set_finger_force(world: &mut World, force: f64) -> Result<(), Failure> {
    let (k, c, _) = slhap_sim::robot::FINGER_GAINS;
    bot_mut(world)?.set_finger_gains(k, c, force);
    Ok(())
}

/// The fingertip rotation pointing straight down with its closing axis (y) at heading `psi`.
fn down(psi: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.0, 0.0, psi) * UnitQuaternion::from_euler_angles(PI, 0.0, 0.0)
}

/// Fingertip poses grasping the nut at `nut`: pointing down, the fingers on one of the three
/// pairs of flats (each of the six headings), nearest to heading `current` first.
pub fn nut_grasps(nut: &Isometry3<f64>, current: f64) -> Vec<Isometry3<f64>> {
    // The fingers close along the tip's y axis (heading psi + 90°); the nut's flats face its
    // x axis and every 60° from it (sim geometry/nut.rs).
    let yaw = nut.rotation.euler_angles().2;
    down_grasps(&(nut * nalgebra::Point3::new(0.0, 0.0, GRASP_HEIGHT)), yaw + PI / 6.0, 6, current)
}

/// Fingertip poses grasping the wheel `tire` (at `pose`) by its knob: pointing down, the
/// fingertips [`KNOB_DEPTH`] below the knob's top, at 12 headings nearest to `current` first.
pub fn knob_grasps(pose: &Isometry3<f64>, tire: &slhap_sim::scene::TireSpec, current: f64) -> Vec<Isometry3<f64>> {
    let at = pose * nalgebra::Point3::new(0.0, 0.0, tire.disc_thickness + tire.knob_length - KNOB_DEPTH);
    down_grasps(&at, pose.rotation.euler_angles().2, 12, current)
}

/// Fingertip poses at `at` pointing down, at `count` headings evenly spaced from `first`,
/// nearest to heading `current` first.
fn down_grasps(at: &nalgebra::Point3<f64>, first: f64, count: usize, current: f64) -> Vec<Isometry3<f64>> {
    let mut out: Vec<(f64, Isometry3<f64>)> = (0..count)
        .map(|k| {
            let psi = first + k as f64 * std::f64::consts::TAU / count as f64;
            (wrap_pi(psi - current).abs(), Isometry3::from_parts(Translation3::from(at.coords), down(psi)))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter().map(|(_, p)| p).collect()
}

/// The heading `psi` of a fingertip pose made by [`nut_grasps`] or [`knob_grasps`] (the
/// direction of its x axis).
pub fn heading(tip: &Isometry3<f64>) -> f64 {
    let x = tip.rotation * Vector3::x();
    x.y.atan2(x.x)
}

/// `pose` moved by `dz` along the world's z.
pub fn raised(pose: &Isometry3<f64>, dz: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(pose.translation.vector + Vector3::new(0.0, 0.0, dz)), pose.rotation)
}

/// Closes the fingers on `object` and holds it, or a grasp failure if a finger closed on
/// nothing or the fingers do not both touch it (the fingers' touch sensing).
pub fn close_on(world: &mut World, object: ObjectId) -> Result<(), Failure> {
    // Close until both fingers touch the object (or stop), then hold them there: squeezing on
    // a 5 g nut tips it in the fingers, and the tilt would be frozen into the hold.
    bot_mut(world)?.set_gripper(0.0);
    let start = world.time();
    while world.time() - start < 1.0 && !world.both_fingers_touch(object) {
        let s = world.youbot().map(|b| b.state().finger_velocity).unwrap_or([0.0; 2]);
        if world.time() - start > 0.05 && s.iter().all(|v| v.abs() < 1e-3) {
            break;
        }
        world.step();
    }
    let fingers = world.youbot().map(|b| b.state().fingers).unwrap_or([0.0; 2]);
    if fingers.iter().any(|f| *f < EMPTY_FINGER) {
        return Err(Failure::new(
            FailureClass::Grasp,
            format!("a finger closed on nothing (fingers at {:.1} and {:.1} mm)", fingers[0] * 1e3, fingers[1] * 1e3),
        ));
    }
    if !world.both_fingers_touch(object) {
        let held = world.held(object)?;
        return Err(Failure::new(FailureClass::Grasp, format!("the fingers do not both touch it after closing: {}", held.detail)));
    }
    world
        .youbot_hold(object, slhap_sim::world::GraspCompliance::default())
        .map_err(|e| Failure::new(FailureClass::Grasp, e.to_string()))?;
    // The hold carries the load; the fingers stay on the object with a light touch, since a
    // squeeze off the nut's centre twists it in the hold's springs (1 N tilted it 4°).
    set_finger_force(world, HOLD_FORCE)?;
    world.step_for(0.05);
    Ok(())
}
