//! Planning a moving object's path through a passage with a learned TSR chain: the planning
//! space around a query, the planners' step lengths as the seed ran them, a fine re-check of
//! every edge, and one seeded trial of a planner variant (a cell of Table 1 of seed 000).

use crate::error::Result;
use crate::feasibility::SceneFeasibility;
use nalgebra::{Isometry3, Translation3, Vector3};
use slhap_learning::plan::{BridgeParams, PlanStatus, PlannerParams, Se3Space, Variant as PlanVariant, plan_variant};
use slhap_learning::tsr::LearnedTsr;
use slhap_sim::query::CollisionScene;

/// Deepest penetration (m) a path may show in the fine re-check.
pub const MAX_PATH_PENETRATION: f64 = 0.0001;

/// Largest offset (m) of a trial's free-space end from the demonstrated one.
pub const QUERY_OFFSET: f64 = 0.05;

/// Margin (m) by which the planning space extends beyond the start and the
/// goal: the work volume around the hub in which a person or the robot moves
/// the part (half a metre across).
pub const SPACE_MARGIN: f64 = 0.25;

/// The planning space around a query: the start and goal boxes grown by
/// [`SPACE_MARGIN`].
pub fn space_for(start: &Isometry3<f64>, goal: &Isometry3<f64>, rotation_weight: f64) -> Result<Se3Space> {
    let a = start.translation.vector;
    let b = goal.translation.vector;
    let lo = a.inf(&b) - Vector3::repeat(SPACE_MARGIN);
    let hi = a.sup(&b) + Vector3::repeat(SPACE_MARGIN);
    Ok(Se3Space::new(lo, hi, rotation_weight)?)
}

/// Weight of rotation in the planning metric (m per rad): OMPL's SE(3)
/// state space convention, translation and rotation angle weighted 1:1, so
/// an extension step of 1 cm turns the part by at most 0.57°.
pub const ROTATION_WEIGHT: f64 = 1.0;

/// One planning trial.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Trial {
    /// Solved within the limit, and the path passed the fine re-check.
    pub success: bool,
    /// Wall time (s).
    pub seconds: f64,
    /// How the planner ended.
    pub status: String,
    /// The deepest penetration found by the fine re-check (m).
    pub recheck_depth: f64,
    /// Iterations.
    pub iterations: u64,
}

/// Re-checks a path independently, sampled every 0.2 mm and 0.5° along
/// every edge: returns the deepest penetration (m).
pub fn fine_recheck(scene: &CollisionScene, path: &[Isometry3<f64>]) -> f64 {
    let mut deepest = 0.0f64;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = (b.translation.vector - a.translation.vector).norm();
        let ang = a.rotation.angle_to(&b.rotation);
        let n = ((d / 0.0002).ceil().max((ang / 0.5f64.to_radians()).ceil()) as usize).max(1);
        for k in 0..=n {
            let s = k as f64 / n as f64;
            let p = Isometry3::from_parts(
                Translation3::from(a.translation.vector.lerp(&b.translation.vector, s)),
                a.rotation.try_slerp(&b.rotation, s, 1e-9).unwrap_or(b.rotation),
            );
            if let Some(h) = scene.collision(&p) {
                deepest = deepest.max(h.depth);
            }
        }
    }
    deepest
}

/// CBiRRT's reference step length (`steplength`, config-space units: m and
/// weighted rad).
pub const CBIRRT_STEP: f64 = 0.05;

/// The extension step of a planning trial, the same for every variant of a table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Step {
    /// This length (config-space units: m and weighted rad).
    Fixed(f64),
    /// OMPL's default RRT-Connect range: a fifth of the planning space's extent (about 0.66 in a
    /// passage query's space), for comparison with OMPL's planners as they ship.
    OmplRange,
}

impl Step {
    /// The step length in `space`.
    pub fn length(self, space: &Se3Space) -> f64 {
        match self {
            Step::Fixed(s) => s,
            Step::OmplRange => space.ompl_default_range(),
        }
    }
}

impl Default for Step {
    /// CBiRRT's step, [`CBIRRT_STEP`].
    fn default() -> Self {
        Step::Fixed(CBIRRT_STEP)
    }
}

/// The query of trial `seed` on a learned case in `world_feas` (reference pose `reference`):
/// the learned chain mapped into the scene, with the demonstrated start and goal, the end that
/// lies in free space (the start of an insertion, the goal of an extraction) moved by a seeded
/// random offset of up to [`QUERY_OFFSET`], kept collision-free, so no trial is a straight drop
/// down the passage; and its planning space.
pub fn query(world_feas: &SceneFeasibility, learned: &LearnedTsr, reference: &Isometry3<f64>, seed: u64) -> Result<(LearnedTsr, Se3Space)> {
    let mut l = learned.transformed(reference);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed ^ 0x5155_4552_59);
    let insertion = !world_feas.scene.collides(&l.start) && learned.guiding.first().is_some_and(|g| g.unbounded);
    for _ in 0..200 {
        let d = loop {
            let v = Vector3::new(
                rand::Rng::random_range(&mut rng, -1.0..1.0),
                rand::Rng::random_range(&mut rng, -1.0..1.0),
                rand::Rng::random_range(&mut rng, -1.0..1.0),
            );
            if v.norm() <= 1.0 {
                break v * QUERY_OFFSET;
            }
        };
        let end = if insertion { &l.start } else { &l.goal };
        let moved = Isometry3::from_parts(Translation3::from(end.translation.vector + d), end.rotation);
        if !world_feas.scene.collides(&moved) && world_feas.scene.signed_distance(&moved, 0.01) > 0.002 {
            if insertion {
                l.start = moved;
            } else {
                l.goal = moved;
            }
            break;
        }
    }
    let space = space_for(&l.start, &l.goal, ROTATION_WEIGHT)?;
    Ok((l, space))
}

/// Runs one trial of `variant` on a learned case in `world` (reference pose
/// `reference`) with extension step `step`, with a wall-clock limit: its [`query`] planned,
/// a solved path re-checked with [`fine_recheck`].
#[allow(clippy::too_many_arguments)]
pub fn trial(
    world_feas: &SceneFeasibility,
    learned: &LearnedTsr,
    reference: &Isometry3<f64>,
    variant: PlanVariant,
    step: Step,
    time_limit: f64,
    max_iterations: Option<usize>,
    seed: u64,
) -> Result<Trial> {
    let (l, space) = query(world_feas, learned, reference, seed)?;
    let mut params = PlannerParams { max_iterations: max_iterations.unwrap_or(usize::MAX / 4), ..PlannerParams::default() };
    params.extend.step = step.length(&space);
    let t = std::time::Instant::now();
    let deadline = t + std::time::Duration::from_secs_f64(time_limit);
    let stop = || std::time::Instant::now() >= deadline;
    let out = plan_variant(variant, &space, world_feas, &l, &params, &BridgeParams::default(), &stop, seed)?;
    let seconds = t.elapsed().as_secs_f64();
    let (success, depth) = match (&out.status, &out.path) {
        (PlanStatus::Solved, Some(path)) => {
            let depth = fine_recheck(&world_feas.scene, path);
            (depth <= MAX_PATH_PENETRATION && seconds <= time_limit, depth)
        }
        _ => (false, 0.0),
    };
    Ok(Trial { success, seconds, status: format!("{:?}", out.status), recheck_depth: depth, iterations: out.stats.iterations })
}
