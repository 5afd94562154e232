//! The passage of a learned insertion or removal, read off its TSR chain: the bounded guiding
//! segments are where the demonstration's moving object had no room (seed 000 sec. 3), so the
//! chain's first bounded pose is the mouth of an insertion and the pose after its last bounded
//! segment the mouth of a removal; the axis runs from the inner end (an insertion's goal, a
//! removal's start) to the mouth. The executor straightens and extends nut paths along this
//! axis, learned from the demonstration, instead of reading a stud's length and axis from the
//! scene file.

use nalgebra::{Isometry3, Unit, Vector3};
use slhap_learning::tsr::explore::explore;
use slhap_learning::tsr::{ExploreParams, Feasibility, GuidingParams, LearnedTsr};

/// A learned passage, in the frame its chain is in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passage {
    /// The pose at the passage's inner end: an insertion's goal, a removal's start.
    pub deep: Isometry3<f64>,
    /// The pose where the demonstration entered (insertion) or left (removal) the passage.
    pub mouth: Isometry3<f64>,
    /// Whether the demonstration shows the object outside the passage at the mouth's side; a
    /// removal whose demonstrated interval ends inside it has its last pose as `mouth`.
    pub open: bool,
    /// Unit axis from `deep` towards `mouth`: out of the passage.
    pub out: Unit<Vector3<f64>>,
}

impl Passage {
    /// The passage of `learned` (an insertion if `inserting`, else a removal), or `None` if its
    /// chain has no bounded segment or the passage has no length.
    pub fn of(learned: &LearnedTsr, inserting: bool) -> Option<Passage> {
        let segments = &learned.guiding;
        // The first pose of segment k (segment boundaries are the chain's waypoints).
        let first_pose = |k: usize| if k == 0 { Some(learned.start) } else { learned.waypoints.get(k - 1).copied() };
        let (deep, mouth, open) = if inserting {
            let k = segments.iter().position(|g| !g.unbounded)?;
            (learned.goal, first_pose(k)?, k > 0)
        } else {
            let k = segments.iter().rposition(|g| !g.unbounded)?;
            match first_pose(k + 1).filter(|_| k + 1 < segments.len()) {
                Some(m) => (learned.start, m, true),
                None => (learned.start, learned.goal, false),
            }
        };
        let out = Unit::try_new(mouth.translation.vector - deep.translation.vector, 1e-6)?;
        Some(Passage { deep, mouth, open, out })
    }

    /// How far out of the passage `pose` is along its axis, from the inner end (m).
    pub fn height(&self, pose: &Isometry3<f64>) -> f64 {
        self.out.dot(&(pose.translation.vector - self.deep.translation.vector))
    }

    /// The mouth's [`Passage::height`]: the passage's learned length.
    pub fn length(&self) -> f64 {
        self.height(&self.mouth)
    }
}

/// Steps up a passage's axis at which [`clear_height`] explores (m), and the farthest (m).
pub const CLEAR_STEP: f64 = 0.001;
/// See [`CLEAR_STEP`].
pub const CLEAR_REACH: f64 = 0.10;

/// How far out along `passage`'s axis from `from` the object has room again, as learning tells
/// room (step B's feasible-sample ratio reaching step D's free ratio, default parameters) in
/// `feasibility`, the scene as the robot believes it; `None` within [`CLEAR_REACH`]. For a
/// removal whose demonstration ends inside its passage: how far on it must go.
pub fn clear_height<F: Feasibility>(feasibility: &F, passage: &Passage, from: &Isometry3<f64>, seed: u64) -> Option<f64> {
    let steps = (CLEAR_REACH / CLEAR_STEP).round() as usize;
    let line: Vec<Isometry3<f64>> = (0..=steps)
        .map(|k| {
            let mut p = *from;
            p.translation.vector += passage.out.into_inner() * (k as f64 * CLEAR_STEP);
            p
        })
        .collect();
    let params = ExploreParams { seed, ..ExploreParams::default() };
    let free = GuidingParams::default().free_ratio;
    let found = explore(&line, None, feasibility, &params).ok()?;
    found.poses.iter().position(|p| p.ratio >= free).map(|k| k as f64 * CLEAR_STEP)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::feasibility::feasibility;
    use slhap_sim::{Scene, World};

    #[test]
    fn a_nut_on_a_stud_has_room_again_just_above_the_studs_tip() {
        let world = World::new(&Scene::default_scene().unwrap()).unwrap();
        let (nut, stud) = (world.id("nut 1").unwrap(), world.id("right hub stud 1").unwrap());
        let feas = feasibility(&world, nut).unwrap();
        // A passage up the stud's axis from the seated nut, its mouth 20 mm up.
        let seated = world.object_pose(stud);
        let mouth = seated * Isometry3::translation(0.0, 0.0, 0.02);
        let p = Passage { deep: seated, mouth, open: false, out: Unit::new_normalize(seated.rotation * Vector3::z()) };
        assert!((p.length() - 0.02).abs() < 1e-12 && (p.height(&seated)).abs() < 1e-12);
        // The 45 mm stud: the nut's 3 mm samples have room from a little below its tip on.
        let h = clear_height(&feas, &p, &seated, 3).expect("clear within 10 cm");
        assert!((0.040..0.050).contains(&h), "clear {h} m up");
        assert_eq!(h, clear_height(&feas, &p, &seated, 3).unwrap());
    }
}
