//! The planning variants of Table 1 (seed 000) for a free-flying object, all in one planner
//! with one step, goal handling, iteration budget and collision checker, differing only in
//! three choices ([`Variant::sampler`], [`Variant::constraints`], [`Variant::waypoints`]):
//! the four rows of the seed (RRT-Connect, RRT-Connect with bridge sampling, CBiRRT with the
//! guiding TSRs, CBiRRT with pose and guiding TSRs, the last two planning one leg per segment
//! through the demonstrated boundary poses) and three ablation rows that take one piece of
//! learning away at a time: RRT-Connect through the boundary poses, and each constrained
//! variant as one leg without them.

use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::plan::bidirectional::plan_bidirectional;
use crate::plan::bridge::{BridgeParams, BridgeSampler};
use crate::plan::error::PlanError;
use crate::plan::outcome::{PlanOutcome, PlannerParams};
use crate::plan::projector::Unconstrained;
use crate::plan::sampler::UniformSampler;
use crate::plan::se3_space::Se3Space;
use crate::plan::sequence::plan_through;
use crate::plan::tsr_set::TsrSet;
use crate::plan::tsr_union::TsrUnion;
use crate::tsr::feasibility::Feasibility;
use crate::tsr::learn::LearnedTsr;

/// A row of Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Variant {
    /// RRT-Connect with uniform samples and no constraint.
    RrtConnect,
    /// RRT-Connect with bridge-test samples and no constraint.
    BridgeSampling,
    /// CBiRRT constrained by the guiding TSR of each segment, one leg per segment.
    Guiding,
    /// CBiRRT constrained by each segment's guiding TSR and the pose-constraint TSR, one leg per
    /// segment.
    PoseAndGuiding,
    /// Ablation: RRT-Connect with no constraint, one leg per segment through the demonstrated
    /// boundary poses.
    RrtConnectWaypoints,
    /// Ablation: CBiRRT in one leg constrained to the union of the segments' guiding TSRs.
    GuidingOneLeg,
    /// Ablation: CBiRRT in one leg constrained to the union over segments of (guiding ∩ pose).
    PoseAndGuidingOneLeg,
}

/// Where a variant's random targets come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplerKind {
    /// Uniform over the planning space.
    Uniform,
    /// The bridge test's samples in narrow passages.
    Bridge,
}

/// Which learned TSRs constrain a variant's motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Constraints {
    /// None.
    None,
    /// The guiding TSR of the segment.
    Guiding,
    /// The guiding TSR of the segment and the pose-constraint TSR.
    PoseAndGuiding,
}

impl Variant {
    /// The four rows of seed 000's Table 1, in its order.
    pub const ALL: [Variant; 4] = [Variant::RrtConnect, Variant::BridgeSampling, Variant::Guiding, Variant::PoseAndGuiding];
    /// The ablation rows.
    pub const ABLATIONS: [Variant; 3] = [Variant::RrtConnectWaypoints, Variant::GuidingOneLeg, Variant::PoseAndGuidingOneLeg];
    /// The seed's rows, then the ablations.
    pub const TABLE: [Variant; 7] = [
        Variant::RrtConnect,
        Variant::BridgeSampling,
        Variant::Guiding,
        Variant::PoseAndGuiding,
        Variant::RrtConnectWaypoints,
        Variant::GuidingOneLeg,
        Variant::PoseAndGuidingOneLeg,
    ];

    /// Where its random targets come from.
    pub fn sampler(self) -> SamplerKind {
        if self == Variant::BridgeSampling { SamplerKind::Bridge } else { SamplerKind::Uniform }
    }

    /// Which learned TSRs constrain it.
    pub fn constraints(self) -> Constraints {
        match self {
            Variant::RrtConnect | Variant::BridgeSampling | Variant::RrtConnectWaypoints => Constraints::None,
            Variant::Guiding | Variant::GuidingOneLeg => Constraints::Guiding,
            Variant::PoseAndGuiding | Variant::PoseAndGuidingOneLeg => Constraints::PoseAndGuiding,
        }
    }

    /// Whether it plans one leg per segment through the demonstrated boundary poses.
    pub fn waypoints(self) -> bool {
        matches!(self, Variant::Guiding | Variant::PoseAndGuiding | Variant::RrtConnectWaypoints)
    }
}

/// The per-leg constraints of a guided variant: one `TsrSet` per segment.
pub fn leg_constraints(learned: &LearnedTsr, with_pose: bool) -> Vec<TsrSet> {
    learned
        .guiding
        .iter()
        .map(|g| {
            let mut tsrs = vec![g.tsr.clone()];
            if with_pose {
                tsrs.push(learned.pose.tsr.clone());
            }
            TsrSet::new(tsrs)
        })
        .collect()
}

/// Plans one trial of `variant` from `learned.start` to `learned.goal` (map `learned` into the
/// scene first with `LearnedTsr::transformed`), seeded by `seed`.
#[allow(clippy::too_many_arguments)]
pub fn plan_variant<F: Feasibility>(
    variant: Variant,
    space: &Se3Space,
    feasibility: &F,
    learned: &LearnedTsr,
    params: &PlannerParams,
    bridge: &BridgeParams,
    should_stop: &dyn Fn() -> bool,
    seed: u64,
) -> Result<PlanOutcome<Isometry3<f64>>, PlanError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (start, goal) = (&learned.start, &learned.goal);
    let legs = match variant.constraints() {
        // An unconstrained leg is an empty set, which the planners do not project onto.
        Constraints::None => vec![TsrSet::new(vec![]); learned.guiding.len()],
        c => leg_constraints(learned, c == Constraints::PoseAndGuiding),
    };
    if variant.waypoints() {
        let mut points = Vec::with_capacity(legs.len() + 1);
        points.push(*start);
        points.extend(learned.waypoints.iter().copied());
        points.push(*goal);
        for k in 1..points.len().saturating_sub(1) {
            // Only a waypoint on its legs' TSRs that is blocked here: one off them is refused.
            let on_legs = [&legs[k - 1], &legs[k]].iter().all(|l| l.max_distance(&points[k]) <= params.constraint_tolerance);
            if on_legs && !crate::plan::validity::Validity::state_free(feasibility, &points[k]) {
                if let Some(p) = free_waypoint(space, feasibility, &legs[k - 1], &legs[k], &points[k], params, &mut rng) {
                    points[k] = p;
                }
            }
        }
        return plan_through(space, feasibility, &legs, &points, &mut UniformSampler, params, should_stop, &mut rng);
    }
    match (variant.sampler(), variant.constraints()) {
        (SamplerKind::Uniform, Constraints::None) => {
            plan_bidirectional(space, feasibility, &Unconstrained, &mut UniformSampler, start, goal, params, should_stop, &mut rng)
        }
        (SamplerKind::Bridge, Constraints::None) => {
            let mut sampler = BridgeSampler::new(*bridge);
            plan_bidirectional(space, feasibility, &Unconstrained, &mut sampler, start, goal, params, should_stop, &mut rng)
        }
        // Every constrained variant samples uniformly (the seed's CBiRRT).
        _ => {
            let union = TsrUnion { sets: legs };
            plan_bidirectional(space, feasibility, &union, &mut UniformSampler, start, goal, params, should_stop, &mut rng)
        }
    }
}

/// Attempts [`free_waypoint`] makes.
pub const WAYPOINT_TRIES: usize = 400;
/// The largest move of a waypoint by [`free_waypoint`] (m, and rad about any axis).
pub const WAYPOINT_REACH: (f64, f64) = (0.004, 0.05);

/// A collision-free pose near the demonstrated boundary pose `waypoint` that lies in both legs
/// it joins (`before` and `after`), or `None`: in a scene other than the demonstration's, a
/// part can stand a fraction of a millimetre from where it stood then (a hung wheel's hole
/// around the stud), and the demonstrated pose itself may touch it. Random moves of growing
/// size up to [`WAYPOINT_REACH`], each projected onto both legs' TSRs and checked.
fn free_waypoint<F: Feasibility, R: rand::Rng + ?Sized>(
    space: &Se3Space,
    feasibility: &F,
    before: &TsrSet,
    after: &TsrSet,
    waypoint: &Isometry3<f64>,
    params: &PlannerParams,
    rng: &mut R,
) -> Option<Isometry3<f64>> {
    use crate::plan::space::ConfigurationSpace as _;
    use crate::plan::validity::Validity as _;
    let both = TsrSet { tsrs: before.tsrs.iter().chain(&after.tsrs).cloned().collect(), tolerance: before.tolerance.min(after.tolerance) };
    (1..=WAYPOINT_TRIES).find_map(|k| {
        let scale = k as f64 / WAYPOINT_TRIES as f64;
        let moved = crate::tsr::explore::perturb(waypoint, WAYPOINT_REACH.0 * scale, WAYPOINT_REACH.1 * scale, rng);
        let p = both.closest(&moved)?;
        let inside = [before, after].iter().all(|l| l.max_distance(&p) <= params.constraint_tolerance);
        let near = (p.translation.vector - waypoint.translation.vector).norm() <= WAYPOINT_REACH.0;
        (inside && near && space.contains(&p) && feasibility.state_free(&p)).then_some(p)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::outcome::PlanStatus;
    use crate::plan::space::ConfigurationSpace;
    use crate::tsr::learn::{LearnParams, learn_tsr};
    use crate::tsr::peg_slot::{PegSlot, demonstration};
    use nalgebra::Vector3;

    fn space() -> Se3Space {
        Se3Space::new(Vector3::new(-0.3, -0.2, -0.2), Vector3::new(0.3, 0.2, 0.2), 0.05).unwrap()
    }

    fn learned() -> (PegSlot, LearnedTsr) {
        let scene = PegSlot::default();
        let learned = learn_tsr(&demonstration(), &scene, &LearnParams::default()).unwrap().learned;
        (scene, learned)
    }

    /// An independent re-check of a path: exact pose checks every 0.05 mm of point travel.
    fn fine_recheck(path: &[Isometry3<f64>]) -> bool {
        let scene = PegSlot::default();
        let radius = Vector3::from(crate::tsr::peg_slot::PEG_HALF).norm();
        path.windows(2).all(|w| {
            let d = (w[1].translation.vector - w[0].translation.vector).norm() + radius * w[0].rotation.angle_to(&w[1].rotation);
            let n = (d / 5e-5).ceil().max(1.0) as usize;
            (0..=n).all(|i| scene.exact_free(&space().interpolate(&w[0], &w[1], i as f64 / n as f64)))
        })
    }

    #[test]
    fn guided_variants_thread_the_slot_and_plain_ones_do_not() {
        let (scene, learned) = learned();
        let params = PlannerParams { max_iterations: 300, ..Default::default() };
        let bridge = BridgeParams::default();
        let mut solved = std::collections::HashMap::new();
        for v in Variant::ALL {
            let trials = if matches!(v, Variant::RrtConnect | Variant::BridgeSampling) { 5 } else { 10 };
            for seed in 0..trials {
                let out = plan_variant(v, &space(), &scene, &learned, &params, &bridge, &|| false, seed).unwrap();
                if let Some(path) = &out.path {
                    *solved.entry(v).or_insert(0) += 1;
                    assert_eq!(out.status, PlanStatus::Solved);
                    assert!((path[0].translation.vector - learned.start.translation.vector).norm() < 1e-12);
                    assert!((path[path.len() - 1].translation.vector - learned.goal.translation.vector).norm() < 1e-12);
                    assert!(fine_recheck(path), "{v:?} seed {seed}: path fails the fine re-check");
                    assert_eq!(out.stats.recheck_motion_checks as usize, path.len() - 1);
                    assert!(out.length <= out.raw_length + 1e-12);
                    if v == Variant::PoseAndGuiding {
                        assert!(path.iter().all(|p| learned.pose.tsr.distance(p) < 1e-6), "pose constraint kept");
                    }
                } else {
                    assert_eq!(out.status, PlanStatus::IterationLimit);
                }
            }
        }
        let count = |v| solved.get(&v).copied().unwrap_or(0);
        assert!(count(Variant::RrtConnect) <= 1, "plain RRT-Connect solved {}", count(Variant::RrtConnect));
        assert!(count(Variant::BridgeSampling) <= 1, "bridge solved {}", count(Variant::BridgeSampling));
        assert_eq!(count(Variant::Guiding), 10);
        assert_eq!(count(Variant::PoseAndGuiding), 10);
    }

    #[test]
    fn ablation_rows_take_one_piece_of_learning_away() {
        let (scene, learned) = learned();
        let bridge = BridgeParams::default();
        let plan = |v, l: &LearnedTsr, iterations, seed| {
            let params = PlannerParams { max_iterations: iterations, ..Default::default() };
            plan_variant(v, &space(), &scene, l, &params, &bridge, &|| false, seed).unwrap()
        };
        // The peg slot's chain starts with a free segment, whose guiding TSR is unbounded.
        assert!(learned.guiding.iter().any(|g| g.tsr.bw.is_unbounded()));
        // Its free segment alone, from the start to the first boundary pose, where one leg
        // under the union of (guiding ∩ pose) solves within a few hundred iterations.
        let free = LearnedTsr { goal: learned.waypoints[0], waypoints: vec![], guiding: learned.guiding[..1].to_vec(), ..learned.clone() };
        let (mut through, mut one_leg) = (0, 0);
        for seed in 0..5 {
            // Through the waypoints without constraints: the path passes every boundary pose.
            if let Some(path) = &plan(Variant::RrtConnectWaypoints, &learned, 3000, seed).path {
                through += 1;
                assert!(fine_recheck(path));
                for w in &learned.waypoints {
                    assert!(path.iter().any(|p| (p.translation.vector - w.translation.vector).norm() < 1e-12), "waypoint skipped");
                }
            }
            // One leg under the union of the guiding TSRs: with an unbounded (free) segment it
            // constrains nothing, so it is RRT-Connect itself, trial for trial.
            assert_eq!(plan(Variant::GuidingOneLeg, &learned, 300, seed), plan(Variant::RrtConnect, &learned, 300, seed));
            // One leg under the union of (guiding ∩ pose): every pose keeps the pose constraint.
            if let Some(path) = &plan(Variant::PoseAndGuidingOneLeg, &free, 300, seed).path {
                one_leg += 1;
                assert!(fine_recheck(path));
                assert!(path.iter().all(|p| learned.pose.tsr.distance(p) < 1e-6), "pose constraint kept");
            }
        }
        println!("of 5: RRT-Connect through the waypoints {through}, pose+guiding in one leg (free segment) {one_leg}");
        assert!(through > 0 && one_leg > 0, "the path checks above never ran");
        for v in Variant::TABLE {
            assert_eq!(Variant::ALL.contains(&v), !Variant::ABLATIONS.contains(&v));
            assert_eq!(v.sampler() == SamplerKind::Bridge, v == Variant::BridgeSampling);
        }
    }

    #[test]
    fn seeded_determinism_stop_and_errors() {
        let (scene, learned) = learned();
        let params = PlannerParams { max_iterations: 300, ..Default::default() };
        let bridge = BridgeParams::default();
        for v in Variant::ALL {
            let a = plan_variant(v, &space(), &scene, &learned, &params, &bridge, &|| false, 42).unwrap();
            let b = plan_variant(v, &space(), &scene, &learned, &params, &bridge, &|| false, 42).unwrap();
            assert_eq!(a, b, "{v:?} not deterministic");
            let stopped = plan_variant(v, &space(), &scene, &learned, &params, &bridge, &|| true, 42).unwrap();
            assert_eq!(stopped.status, PlanStatus::Stopped);
            assert_eq!(stopped.stats.iterations, 0);
        }
        // A different seed gives a different path.
        let a = plan_variant(Variant::PoseAndGuiding, &space(), &scene, &learned, &params, &bridge, &|| false, 1).unwrap();
        let b = plan_variant(Variant::PoseAndGuiding, &space(), &scene, &learned, &params, &bridge, &|| false, 2).unwrap();
        assert_ne!(a.path, b.path);
        // A start inside the wall is refused, naming the start.
        let mut bad = learned.clone();
        bad.start = Isometry3::translation(0.0, 0.05, 0.0);
        let err = plan_variant(Variant::RrtConnect, &space(), &scene, &bad, &params, &bridge, &|| false, 0).unwrap_err();
        assert_eq!(err, PlanError::InCollision { what: "start".into() });
        // A waypoint moved off its segments' TSRs is refused, naming the waypoint.
        let mut bad = learned.clone();
        bad.waypoints[1] = Isometry3::translation(0.0, 0.1, 0.1) * bad.waypoints[1];
        let err = plan_variant(Variant::Guiding, &space(), &scene, &bad, &params, &bridge, &|| false, 0).unwrap_err();
        assert!(matches!(err, PlanError::ConstraintViolated { ref what, .. } if what == "waypoint 2"), "{err:?}");
    }

    #[test]
    fn a_waypoint_blocked_in_the_new_scene_moves_to_a_free_pose_in_both_legs() {
        // Something now stands 0.5 mm around demonstrated waypoint 1: it is refused as it is,
        // and the planner moves it within its two legs' TSRs and plans through.
        struct Blocked<'a> {
            inner: &'a PegSlot,
            at: Vector3<f64>,
        }
        impl Blocked<'_> {
            fn clear(&self, p: &Isometry3<f64>) -> bool {
                (p.translation.vector - self.at).norm() > 5e-4
            }
        }
        impl Feasibility for Blocked<'_> {
            fn pose_free(&self, p: &Isometry3<f64>) -> bool {
                self.clear(p) && self.inner.pose_free(p)
            }
            fn motion_free(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
                self.inner.motion_free(a, b) && (0..=20).all(|i| self.clear(&space().interpolate(a, b, i as f64 / 20.0)))
            }
        }
        let (scene, learned) = learned();
        let w = learned.waypoints[0];
        let blocked = Blocked { inner: &scene, at: w.translation.vector };
        assert!(!blocked.pose_free(&w));
        let params = PlannerParams { max_iterations: 300, ..Default::default() };
        let out =
            plan_variant(Variant::PoseAndGuiding, &space(), &blocked, &learned, &params, &BridgeParams::default(), &|| false, 3).unwrap();
        let path = out.path.expect("a path through the moved waypoint");
        let legs = leg_constraints(&learned, true);
        let near = |p: &Isometry3<f64>| (p.translation.vector - w.translation.vector).norm() <= WAYPOINT_REACH.0 + 1e-9;
        assert!(path.iter().any(|p| near(p) && legs[0].max_distance(p) < 1e-6 && legs[1].max_distance(p) < 1e-6), "no moved waypoint");
        assert!(path.iter().all(|p| blocked.pose_free(p)));
    }

    #[test]
    fn transfer_to_a_moved_wall() {
        // The scene moved and turned: the wall's frame is `reference`; the TSRs learned relative
        // to the wall map over and still thread the slot.
        struct Moved<'a> {
            inner: &'a PegSlot,
            inv: Isometry3<f64>,
        }
        impl Feasibility for Moved<'_> {
            fn pose_free(&self, p: &Isometry3<f64>) -> bool {
                self.inner.pose_free(&(self.inv * p))
            }
            fn motion_free(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
                self.inner.motion_free(&(self.inv * a), &(self.inv * b))
            }
        }
        let (scene, learned) = learned();
        let reference = Isometry3::new(Vector3::new(0.05, -0.03, 0.02), Vector3::new(0.1, 0.2, 0.5));
        let moved = Moved { inner: &scene, inv: reference.inverse() };
        let mapped = learned.transformed(&reference);
        let big = Se3Space::new(Vector3::repeat(-0.4), Vector3::repeat(0.4), 0.05).unwrap();
        let params = PlannerParams { max_iterations: 300, ..Default::default() };
        for seed in 0..5 {
            let out =
                plan_variant(Variant::PoseAndGuiding, &big, &moved, &mapped, &params, &BridgeParams::default(), &|| false, seed).unwrap();
            let path = out.path.expect("solved in the moved scene");
            let local: Vec<Isometry3<f64>> = path.iter().map(|p| reference.inverse() * p).collect();
            assert!(fine_recheck(&local));
        }
    }
}
