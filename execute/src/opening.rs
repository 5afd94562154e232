//! How far the fingers open: as wide as the scene the robot believes leaves room for, not a
//! clearance set for the task. The openings with which the hand is free along a descent form
//! runs; the outermost run (scanning in from the gripper's widest) lies between the object and
//! whatever stands beyond the fingers (a hung wheel's ring beside a nut on its stud), or reaches
//! the widest opening where nothing does. The fingers open to its middle, as far from the
//! object as from what stands beyond, or fully where the run is open-ended.

use crate::collision::RobotChecker;
use nalgebra::Isometry3;

/// Step of the search over finger openings (m): a tenth of the youBot's 11.5 mm finger travel
/// would be coarser than the 1–2 mm gaps beside a nut on a stud; a quarter millimetre is finer
/// than the perception noise the gaps must absorb.
pub const OPENING_STEP: f64 = 0.00025;

/// A run of finger openings (m per finger, from the palm's centre) with which the hand is free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeOpenings {
    /// The narrowest free opening of the run.
    pub low: f64,
    /// The widest free opening of the run.
    pub high: f64,
    /// Whether the run reaches the widest opening searched (nothing stands beyond the fingers).
    pub open_ended: bool,
}

impl FreeOpenings {
    /// The outermost run of openings from `max` down to `low` with which the hand of `checker`
    /// is free at every fingertip pose of `tips`; `None` if every opening collides.
    pub fn outermost(checker: &RobotChecker, tips: &[Isometry3<f64>], low: f64, max: f64) -> Option<FreeOpenings> {
        let steps = steps_between(low, max);
        let at = |k: usize| max - k as f64 * OPENING_STEP;
        let first = (0..=steps).find(|&k| free(checker, tips, at(k)))?;
        let last = last_free(checker, tips, at, first + 1, steps).unwrap_or(first);
        Some(FreeOpenings { low: at(last), high: at(first), open_ended: first == 0 })
    }

    /// The run of openings from `from` (where the fingers stand, closed on what they hold) out
    /// towards `max` with which the hand of `checker` is free at every pose of `tips`: how far
    /// the fingers can open from there; `None` if they cannot open at all.
    pub fn opening_from(checker: &RobotChecker, tips: &[Isometry3<f64>], from: f64, max: f64) -> Option<FreeOpenings> {
        let steps = steps_between(from, max);
        let at = |k: usize| from + k as f64 * OPENING_STEP;
        let last = last_free(checker, tips, at, 1, steps)?;
        Some(FreeOpenings { low: from, high: at(last), open_ended: last == steps })
    }

    /// The opening to use: the run's widest if it is open-ended, else its middle.
    pub fn chosen(&self) -> f64 {
        if self.open_ended { self.high } else { (self.low + self.high) / 2.0 }
    }

    /// How wide the run is (m).
    pub fn width(&self) -> f64 {
        self.high - self.low
    }
}

/// Whole [`OPENING_STEP`]s from opening `a` to opening `b` (none if `b` is below `a`).
fn steps_between(a: f64, b: f64) -> usize {
    ((b - a).max(0.0) / OPENING_STEP).floor() as usize
}

/// The last step `k` of `from..=to` up to which every opening `at(k)` leaves the hand free (a
/// run of free openings from `from` on); `None` if `at(from)` already collides.
fn last_free(checker: &RobotChecker, tips: &[Isometry3<f64>], at: impl Fn(usize) -> f64, from: usize, to: usize) -> Option<usize> {
    (from..=to).take_while(|&k| free(checker, tips, at(k))).last()
}

/// Whether the hand of `checker` is free with the fingers at `opening` at every pose of `tips`,
/// the last one checked first (a descent's bottom decides most openings).
fn free(checker: &RobotChecker, tips: &[Isometry3<f64>], opening: f64) -> bool {
    tips.iter().rev().all(|t| checker.hand_collision_open(t, opening).is_none())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::RobotChecker;
    use crate::grasp::nut_grasps;
    use crate::reach::line;
    use slhap_sim::{Scene, World};
    use std::f64::consts::PI;

    #[test]
    fn beside_a_free_nut_the_fingers_open_fully() {
        let scene = Scene::default_scene().unwrap();
        let world = World::new(&scene).unwrap();
        let checker = RobotChecker::new(&world, &[], None).unwrap();
        let max = world.youbot().unwrap().model.finger_limits[0].1;
        let nut = world.id("nut 1").unwrap();
        let pose = world.object_pose(nut);
        let g = nut_grasps(&pose, 0.0)[0];
        let above = crate::grasp::raised(&g, 0.05);
        let run = FreeOpenings::outermost(&checker, &line(&above, &g), 0.0, max).expect("a free opening");
        // Nothing stands beside the nut on the table: the run reaches the gripper's widest, and
        // its narrow end is the nut's flats (17 mm across) with the fingers' pads.
        assert!(run.open_ended && run.chosen() == max, "{run:?}");
        assert!((0.006..0.0095).contains(&run.low), "{run:?}");
        // Every opening narrower than the run collides with the nut itself.
        assert!(checker.hand_collision_open(&g, run.low - OPENING_STEP).is_some());
    }

    #[test]
    fn beside_a_hung_wheels_ring_the_fingers_open_to_the_middle_of_the_gap() {
        // The car's front left wheel hangs on its hub, nut 1 on stud 1 against its disc; the
        // nut is turned about its axis until a pair of its flats can be grasped within the ring.
        let mut world = World::new(&Scene::builtin("car_four_hubs").unwrap()).unwrap();
        let max = world.youbot().unwrap().model.finger_limits[0].1;
        let nut = world.id("nut 1").unwrap();
        let seated = world.object_pose(nut);
        let mut ringed = Vec::new();
        for k in 0..12 {
            let turn = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), k as f64 * PI / 36.0);
            world.set_object_pose(nut, &Isometry3::from_parts(seated.translation, turn * seated.rotation)).unwrap();
            let checker = RobotChecker::new(&world, &[], None).unwrap();
            for g in nut_grasps(&world.object_pose(nut), 0.0) {
                match FreeOpenings::outermost(&checker, &line(&crate::grasp::raised(&g, 0.05), &g), 0.0, max) {
                    Some(r) if !r.open_ended => ringed.push((checker.hand_collision_open(&g, r.high + OPENING_STEP), r)),
                    _ => {}
                }
            }
        }
        // The ring stands within the fingers' travel: such a run ends short of the widest
        // opening against the wheel, and the fingers open to less than the run's widest.
        assert!(!ringed.is_empty());
        for (hit, r) in ringed {
            assert!(hit.as_deref().is_some_and(|h| h.contains("tire 1")), "{hit:?} {r:?}");
            assert!(r.high < max && r.chosen() < r.high && r.chosen() > r.low, "{r:?}");
        }
    }
}
