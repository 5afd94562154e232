//! The whole TSR learning of one primitive from one demonstration: steps A-D in order, and the
//! learned constraints as a plain, serialisable value that maps into a new scene.

use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::tsr::chain::TsrChain;
use crate::tsr::error::TsrError;
use crate::tsr::explore::{Exploration, ExploreParams, explore};
use crate::tsr::feasibility::Feasibility;
use crate::tsr::guiding::{GuidingParams, GuidingSegment, learn_guiding};
use crate::tsr::pose_constraint::{PoseConstraint, PoseConstraintParams, learn_pose_constraint};
use crate::tsr::region::Tsr;
use crate::tsr::segmentation::{Segmentation, SegmentationParams, segment};
use crate::tsr::trajectory::validate_trajectory;

/// All parameters of TSR learning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct LearnParams {
    /// Step A.
    pub pose: PoseConstraintParams,
    /// Step B (its `seed` seeds the exploration).
    pub explore: ExploreParams,
    /// Step C.
    pub segmentation: SegmentationParams,
    /// Step D.
    pub guiding: GuidingParams,
    /// Seed of the volume descents of steps A and D.
    pub seed: u64,
}

/// The constraints learned for one primitive, in the frame the trajectory was given in
/// (give it relative to the reference object; `transformed` maps it into a scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnedTsr {
    /// Step A: the pose-constraint TSR.
    pub pose: PoseConstraint,
    /// Step C: ratio series, denoised series, staircase, segments.
    pub segmentation: Segmentation,
    /// Step D: one guiding TSR per segment, in order.
    pub guiding: Vec<GuidingSegment>,
    /// First demonstrated pose (the planning start).
    pub start: Isometry3<f64>,
    /// Last demonstrated pose (the planning goal).
    pub goal: Isometry3<f64>,
    /// The demonstrated pose at each segment boundary (the first pose of segments 2..K); it
    /// lies in both neighbouring guiding TSRs.
    pub waypoints: Vec<Isometry3<f64>>,
}

impl LearnedTsr {
    /// The same constraints with everything left-multiplied by `reference` (the reference
    /// object's pose in the new scene).
    pub fn transformed(&self, reference: &Isometry3<f64>) -> LearnedTsr {
        let mut out = self.clone();
        out.pose.tsr = self.pose.tsr.transformed(reference);
        for g in &mut out.guiding {
            g.tsr = g.tsr.transformed(reference);
        }
        out.start = reference * self.start;
        out.goal = reference * self.goal;
        out.waypoints = self.waypoints.iter().map(|w| reference * w).collect();
        out
    }

    /// The guiding constraint as TSR chains, one single-link chain per segment.
    pub fn guiding_chains(&self) -> Vec<TsrChain> {
        self.guiding.iter().map(|g| TsrChain::single(g.tsr.clone())).collect()
    }

    /// The guiding TSRs, one per segment.
    pub fn guiding_tsrs(&self) -> Vec<Tsr> {
        self.guiding.iter().map(|g| g.tsr.clone()).collect()
    }

    /// The same constraints between nearer ends: the start and goal moved along `trajectory`
    /// (the demonstration it was learned from) to at most `margin` (m of travel) outside the
    /// first and last bounded segments. A demonstration's free motion before and after its
    /// passage is transition (seed 001 sec. III: transitions are planned on the fly, and an
    /// identified trajectory that keeps some of one is less reusable); its unbounded segments
    /// hold any pose, so only the ends change. Without a bounded segment nothing changes.
    pub fn trim_free_ends(&self, trajectory: &[Isometry3<f64>], margin: f64) -> LearnedTsr {
        let bounded: Vec<&GuidingSegment> = self.guiding.iter().filter(|g| !g.unbounded).collect();
        let (Some(first), Some(last)) = (bounded.first(), bounded.last()) else { return self.clone() };
        if trajectory.len() < 2 {
            return self.clone();
        }
        let n = trajectory.len();
        let step = |i: usize| (trajectory[i + 1].translation.vector - trajectory[i].translation.vector).norm();
        let (mut i0, mut travel) = (first.start.min(n - 1), 0.0);
        while i0 > 0 && travel + step(i0 - 1) <= margin {
            travel += step(i0 - 1);
            i0 -= 1;
        }
        let (mut i1, mut travel) = (last.end.min(n - 1), 0.0);
        while i1 + 1 < n && travel + step(i1) <= margin {
            travel += step(i1);
            i1 += 1;
        }
        LearnedTsr { start: trajectory[i0], goal: trajectory[i1], ..self.clone() }
    }
}

/// Learning's full output: the constraints and the exploration behind them (samples, queries).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TsrLearning {
    /// The learned constraints.
    pub learned: LearnedTsr,
    /// Step B's samples and query counts.
    pub exploration: Exploration,
}

/// Learns the pose and guiding constraints of one primitive from its demonstrated trajectory
/// (at least two finite poses; the error names the bad index).
pub fn learn_tsr<F: Feasibility>(trajectory: &[Isometry3<f64>], feasibility: &F, params: &LearnParams) -> Result<TsrLearning, TsrError> {
    validate_trajectory(trajectory)?;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let pose = learn_pose_constraint(trajectory, &params.pose, &mut rng)?;
    let exploration = explore(trajectory, Some(&pose.tsr), feasibility, &params.explore)?;
    let segmentation = segment(&exploration.ratios(), &params.segmentation)?;
    let guiding = learn_guiding(trajectory, &exploration, &segmentation.segments, &params.guiding, &mut rng)?;
    let waypoints = segmentation.segments.iter().skip(1).map(|&(s, _)| trajectory[s]).collect();
    let learned = LearnedTsr {
        pose,
        segmentation,
        guiding,
        // Invariant: validate_trajectory guarantees at least two poses.
        start: trajectory[0],
        goal: trajectory[trajectory.len() - 1],
        waypoints,
    };
    Ok(TsrLearning { learned, exploration })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tsr::peg_slot::{PegSlot, demonstration};
    use nalgebra::{Translation3, UnitQuaternion, Vector3};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn learns_free_passage_free_on_the_peg_demo() {
        let scene = PegSlot::default();
        let demo = demonstration();
        let out = learn_tsr(&demo, &scene, &LearnParams::default()).unwrap();
        let l = &out.learned;
        let n = demo.len();
        // Free approach and free exit, bounded segments in between.
        assert!(l.guiding.len() >= 3, "segments {:?}", l.segmentation.segments);
        assert!(l.guiding[0].unbounded && l.guiding[l.guiding.len() - 1].unbounded);
        // The pose with the peg centred in the wall (x = 0) is in a bounded segment, whose
        // TSR is thin across the passage: its samples are mostly free, unlike the perturbations.
        let mid = (0..n).min_by(|&a, &b| demo[a].translation.vector.norm().total_cmp(&demo[b].translation.vector.norm())).unwrap();
        let g = l.guiding.iter().find(|g| g.start <= mid && mid < g.end).unwrap();
        assert!(!g.unbounded && g.ratio < 0.4, "ratio {}", g.ratio);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut free, mut inside) = (0, 0);
        for _ in 0..400 {
            let s = g.tsr.sample(&mut rng).unwrap();
            if l.pose.tsr.contains(&s, 1e-9) {
                inside += 1;
                free += usize::from(scene.exact_free(&s));
            }
        }
        let frac = free as f64 / inside as f64;
        assert!(inside > 50 && frac > 0.5 && frac > 2.5 * g.ratio, "free {free} of {inside}, ratio {}", g.ratio);
        // Every demonstrated pose is inside the pose TSR and its segment's TSR (and the next
        // segment's first pose too); waypoints are in both neighbouring TSRs.
        for g in &l.guiding {
            for p in &demo[g.start..(g.end + 1).min(n)] {
                assert!(g.tsr.distance(p) < 1e-9 && l.pose.tsr.distance(p) < 1e-9);
            }
        }
        for (k, w) in l.waypoints.iter().enumerate() {
            assert!(l.guiding[k].tsr.distance(w) < 1e-9 && l.guiding[k + 1].tsr.distance(w) < 1e-9);
        }
        assert_eq!(l.segmentation.ratios.len(), n);
        assert!(out.exploration.pose_checks > 0 && out.exploration.motion_checks <= out.exploration.pose_checks);
        // Deterministic, and JSON round-trips.
        let again = learn_tsr(&demo, &scene, &LearnParams::default()).unwrap();
        assert_eq!(again.learned, out.learned);
        let json = serde_json::to_string(&out.learned).unwrap();
        let back: LearnedTsr = serde_json::from_str(&json).unwrap();
        // serde_json's default float parsing may differ in the last bit; compare to 1e-12.
        assert_eq!(back.segmentation.segments, l.segmentation.segments);
        assert_eq!(back.pose.free, l.pose.free);
        for (a, b) in back.guiding.iter().zip(&l.guiding) {
            assert_eq!(a.unbounded, b.unbounded);
            for k in 0..6 {
                for j in 0..2 {
                    let (x, y) = (a.tsr.bw.axes[k][j], b.tsr.bw.axes[k][j]);
                    assert!(x == y || (x - y).abs() < 1e-12);
                }
            }
            assert!(a.tsr.t0_w.rotation.angle_to(&b.tsr.t0_w.rotation) < 1e-12);
        }
        // Mapping into a moved scene moves every TSR with it.
        let reference = Isometry3::from_parts(Translation3::new(0.1, 0.2, 0.0), UnitQuaternion::from_scaled_axis(Vector3::z() * 0.5));
        let moved = out.learned.transformed(&reference);
        for p in &demo[g.start..g.end] {
            assert!(moved.guiding[l.guiding.iter().position(|x| x == g).unwrap()].tsr.distance(&(reference * p)) < 1e-9);
        }
    }

    #[test]
    fn free_ends_are_trimmed_to_the_margin_around_the_passage() {
        let scene = PegSlot::default();
        let demo = demonstration();
        let l = learn_tsr(&demo, &scene, &LearnParams::default()).unwrap().learned;
        let first = l.guiding.iter().find(|g| !g.unbounded).unwrap().start;
        let last = l.guiding.iter().rev().find(|g| !g.unbounded).unwrap().end.min(demo.len() - 1);
        let t = l.trim_free_ends(&demo, 0.01);
        let at = |p: &Isometry3<f64>| demo.iter().position(|q| q == p).unwrap();
        let (i0, i1) = (at(&t.start), at(&t.goal));
        assert!(i0 <= first && i1 >= last && (i0, i1) != (0, demo.len() - 1), "{i0}..{i1} around {first}..{last}");
        let travel = |a: usize, b: usize| (a..b).map(|i| (demo[i + 1].translation.vector - demo[i].translation.vector).norm()).sum::<f64>();
        assert!(travel(i0, first) <= 0.01 + 1e-12 && travel(last, i1) <= 0.01 + 1e-12);
        assert_eq!((t.guiding.clone(), t.waypoints.clone()), (l.guiding.clone(), l.waypoints.clone()));
        // A margin longer than the demonstration keeps its ends.
        let all = l.trim_free_ends(&demo, 10.0);
        assert_eq!((all.start, all.goal), (demo[0], demo[demo.len() - 1]));
    }

    #[test]
    fn bad_trajectories_are_refused_naming_the_index() {
        let scene = PegSlot::default();
        let mut demo = demonstration();
        demo[5] = Isometry3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), UnitQuaternion::identity());
        assert_eq!(
            learn_tsr(&demo, &scene, &LearnParams::default()).unwrap_err(),
            TsrError::NonFinitePose { index: 5, field: "translation" }
        );
        assert_eq!(learn_tsr(&demo[..1], &scene, &LearnParams::default()).unwrap_err(), TsrError::TooFewPoses { len: 1 });
        let bad = LearnParams { explore: ExploreParams { samples_per_pose: 0, ..Default::default() }, ..Default::default() };
        assert!(matches!(
            learn_tsr(&demonstration(), &scene, &bad),
            Err(TsrError::InvalidParameter { name: "explore.samples_per_pose", .. })
        ));
    }
}
