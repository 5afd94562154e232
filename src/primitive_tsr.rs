//! TSR learning and planning for the four passage primitives (Screw,
//! Unscrew, Hang, Unhang) from recorded demonstrations: the moving
//! object's trajectory over the identified (or ground-truth) interval,
//! relative to its reference object; the planning world of that moment
//! rebuilt from the plan's symbolic state; the sim's collision and swept
//! queries as feasibility; Table 1 of seed 000.

use anyhow::Context;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use slhap_learning::plan::{BridgeParams, PlanStatus, PlannerParams, Se3Space, Variant as PlanVariant, plan_variant};
use slhap_learning::track::clean_track;
use slhap_learning::tsr::{Feasibility, LearnParams, LearnedTsr, learn_tsr};
use slhap_sim::demonstration::Demonstration;
use slhap_sim::query::{CollisionScene, Exclusions};
use slhap_sim::scene::{SceneObject, ShapeSpec};
use slhap_sim::task::{Plan, Primitive, PrimitiveCall, SymbolicState};
use slhap_sim::{ObjectId, ObjectKind, Scene, World};

/// The primitives of Table 1, in its column order.
pub const TSR_PRIMITIVES: [Primitive; 4] = [Primitive::Unhang, Primitive::Hang, Primitive::Unscrew, Primitive::Screw];

/// Half-width (frames) of the moving average that takes the motion-capture
/// noise off a demonstrated trajectory before learning: ±7 frames (±70 ms)
/// divide 1 mm of noise by about 3.9 and keep a 20 mm/s insertion within
/// 0.1 mm of its true path.
pub const SMOOTHING: usize = 7;
/// Free motion (m of travel) a learned skill keeps before and after its
/// demonstrated passage; the rest of an identified trajectory's free ends is
/// transition, planned on the fly (`LearnedTsr::trim_free_ends`).
pub const FREE_MARGIN: f64 = 0.06;
/// Demonstrated poses up to this deep in the scene (m) are pushed out to the
/// nearest free pose (noise of a resting part); deeper ones make the
/// trajectory unusable.
pub const MAX_DEMO_PENETRATION: f64 = 0.0015;

/// One demonstrated primitive, ready to learn from.
#[derive(Clone)]
pub struct Case {
    /// The call, as narrated.
    pub call: PrimitiveCall,
    /// The world state just before it.
    pub state: SymbolicState,
    /// The moving object's poses in its reference object's frame.
    pub trajectory: Vec<Isometry3<f64>>,
    /// Where it came from (file, time range, how the interval was chosen).
    pub source: String,
    /// The scene it was demonstrated in.
    pub scene: Scene,
}

impl Case {
    /// The primitive.
    pub fn primitive(&self) -> Primitive {
        self.call.primitive
    }
}

/// Averages unit quaternions (aligned to the first's hemisphere).
fn mean_rotation(qs: &[UnitQuaternion<f64>]) -> UnitQuaternion<f64> {
    let first = qs.first().copied().unwrap_or_else(UnitQuaternion::identity);
    let mut acc = Quaternion::new(0.0, 0.0, 0.0, 0.0);
    for q in qs {
        let q = if q.quaternion().dot(first.quaternion()) < 0.0 { -q.into_inner() } else { q.into_inner() };
        acc += q;
    }
    UnitQuaternion::from_quaternion(acc)
}

/// The mean of poses (translation mean, rotation mean).
fn mean_pose(ps: &[Isometry3<f64>]) -> Isometry3<f64> {
    let n = ps.len().max(1) as f64;
    let t = ps.iter().fold(Vector3::zeros(), |a, p| a + p.translation.vector) / n;
    let r = mean_rotation(&ps.iter().map(|p| p.rotation).collect::<Vec<_>>());
    Isometry3::from_parts(Translation3::from(t), r)
}

/// Centred moving average over ±`k` samples.
pub fn smooth(poses: &[Isometry3<f64>], k: usize) -> Vec<Isometry3<f64>> {
    (0..poses.len()).map(|i| mean_pose(&poses[i.saturating_sub(k)..(i + k + 1).min(poses.len())])).collect()
}

/// The scene attached to a recording.
pub fn attached_scene(demo: &Demonstration, label: &str) -> anyhow::Result<Scene> {
    let (name, text) = &demo.scene_file;
    let files: Vec<(String, String)> = demo.urdf_file.iter().cloned().collect();
    Scene::from_memory(text, &format!("{label} (attached {name})"), &files).map_err(|e| anyhow::anyhow!("{e}"))
}

/// Builds the case of narrated step `index` of `demo` over `[t0, t1]`.
pub fn case_from(demo: &Demonstration, label: &str, index: usize, t0: f64, t1: f64, how: &str) -> anyhow::Result<Case> {
    let scene = attached_scene(demo, label)?;
    let plan = Plan::builtin(&demo.meta.plan)
        .map_err(|_| anyhow::anyhow!("{label}: plan `{}` is not built in, so its start state is unknown", demo.meta.plan))?;
    let states = plan.check(&scene).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
    let call = demo.meta.steps.get(index).cloned().with_context(|| format!("{label}: no step {index}"))?;
    let state = states.get(index).cloned().with_context(|| format!("{label}: no state before step {index}"))?;
    let (ti, ri) = (
        demo.frame_index(&call.target).with_context(|| format!("{label}: `{}` is not tracked", call.target))?,
        demo.frame_index(&call.reference).with_context(|| format!("{label}: `{}` is not tracked", call.reference))?,
    );
    let mut obj = Vec::new();
    let mut reference = Vec::new();
    // Lost markers and single-frame outliers are skipped, never filled in.
    let (target_track, reference_track) = (clean_track(demo, ti), clean_track(demo, ri));
    for (k, f) in demo.frames.iter().enumerate().filter(|(_, f)| f.time >= t0 && f.time <= t1) {
        if let (Some(o), Some(r)) = (target_track[k], reference_track[k]) {
            for (p, name) in [(&o, &call.target), (&r, &call.reference)] {
                if !p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|v| v.is_finite()) {
                    anyhow::bail!("{label}: frame {k} ({:.3} s): the pose of `{name}` is not finite; expected finite poses", f.time);
                }
            }
            obj.push(o);
            reference.push(r);
        }
    }
    if obj.len() < 2 {
        anyhow::bail!("{label}: {} frames of {} between {t0:.2} and {t1:.2} s; expected at least 2 poses", obj.len(), call.target);
    }
    // The reference is fixed: its mean pose over the interval.
    let r = mean_pose(&reference);
    let rel: Vec<Isometry3<f64>> = obj.iter().map(|o| r.inverse() * o).collect();
    let trajectory = smooth(&rel, SMOOTHING);
    Ok(Case { call, state, trajectory, source: format!("{label}, {t0:.2}–{t1:.2} s ({how})"), scene })
}

/// A scene change for transfer experiments.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Perturbation {
    /// Move the reference object's hub by this much (m) in x.
    pub hub_shift: f64,
    /// Turn it about its axis (rad).
    pub hub_turn: f64,
    /// Put a box obstacle beside it.
    pub obstacle: bool,
    /// Move the table, with what lies on it, by this much (m) in x and y.
    pub table_shift: [f64; 2],
}

/// The planning world of a case: the scene without the robot, its objects
/// placed as before the primitive, perturbed; and the reference's pose.
pub fn planning_world(case: &Case, p: &Perturbation) -> anyhow::Result<(World, Isometry3<f64>, ObjectId)> {
    let mut scene = case.scene.clone();
    scene.robot = None;
    let reference = scene.id(&case.call.reference).with_context(|| format!("no `{}`", case.call.reference))?;
    let mut world = perturbed_world(&scene, reference, p)?;
    world.place(&case.state)?;
    let target = world.id(&case.call.target)?;
    let r = world.pose(&case.call.reference)?;
    Ok((world, r, target))
}

/// The world of `scene` with perturbation `p` applied to the hub of
/// `reference` (the reference itself if it is a hub, else its parent):
/// a box obstacle 20 cm beside the hub, the hub shifted in x and turned; the table moved with
/// the objects that lie on it.
pub fn perturbed_world(scene: &Scene, reference: ObjectId, p: &Perturbation) -> anyhow::Result<World> {
    let mut scene = scene.clone();
    if p.table_shift != [0.0; 2] {
        let shift = Vector3::new(p.table_shift[0], p.table_shift[1], 0.0);
        let on: Vec<usize> = scene.of_kind(ObjectKind::Table).into_iter().flat_map(|t| on_table(&scene, t)).collect();
        for i in on {
            scene.objects[i].pose.translation.vector += shift;
        }
    }
    let hub = match scene.get(reference).kind {
        ObjectKind::Hub => reference,
        _ => scene.get(reference).parent.unwrap_or(reference),
    };
    if p.obstacle {
        let h = scene.get(hub).pose;
        let at = h * nalgebra::Point3::new(0.0, 0.20, 0.0);
        scene.objects.push(SceneObject {
            name: "obstacle".into(),
            kind: ObjectKind::Obstacle,
            pose: Isometry3::translation(at.x, at.y, 0.0),
            parent: None,
            parts: Vec::new(),
            shape: ShapeSpec::Box { size: [0.10, 0.10, 0.25], mass: None },
            friction: 0.5,
            color: [0.7, 0.25, 0.25],
        });
    }
    let mut world = World::new(&scene)?;
    if p.hub_shift != 0.0 || p.hub_turn != 0.0 {
        let h = world.object_pose(hub);
        let moved = Isometry3::from_parts(
            Translation3::from(h.translation.vector + Vector3::new(p.hub_shift, 0.0, 0.0)),
            UnitQuaternion::from_euler_angles(0.0, 0.0, p.hub_turn) * h.rotation,
        );
        world.move_fixed_object(hub, &moved)?;
    }
    Ok(world)
}

/// Table `table` and the loose objects (no parent) whose origin is over its top, as indices.
fn on_table(scene: &Scene, table: ObjectId) -> Vec<usize> {
    let t = scene.get(table);
    let ShapeSpec::Box { size, .. } = t.shape else {
        return vec![table.0];
    };
    let mut out = vec![table.0];
    for (i, o) in scene.objects.iter().enumerate() {
        let local = t.pose.inverse() * nalgebra::Point3::from(o.pose.translation.vector);
        let over = local.x.abs() <= size[0] / 2.0 && local.y.abs() <= size[1] / 2.0 && local.z >= size[2] - 1e-3;
        if i != table.0 && o.parent.is_none() && o.is_dynamic() && over {
            out.push(i);
        }
    }
    out
}

/// Feasibility of the moving object from the sim's queries.
pub struct SceneFeasibility {
    /// The frozen collision scene.
    pub scene: CollisionScene,
}

impl Feasibility for SceneFeasibility {
    fn pose_free(&self, pose: &Isometry3<f64>) -> bool {
        !self.scene.collides(pose)
    }
    fn motion_free(&self, from: &Isometry3<f64>, to: &Isometry3<f64>) -> bool {
        self.scene.motion_free(from, to)
    }
}

/// The feasibility checker of a case's planning world.
pub fn feasibility(world: &World, target: ObjectId) -> anyhow::Result<SceneFeasibility> {
    Ok(SceneFeasibility { scene: world.collision_scene(target, &Exclusions { robot: true, ..Default::default() })? })
}

/// A learned primitive.
pub struct Learned {
    /// In the reference object's frame.
    pub tsr: LearnedTsr,
    /// The feasible-sample ratio series (for plots).
    pub ratios: Vec<f64>,
    /// Wall time of the learning (s).
    pub seconds: f64,
}

/// Learns the TSRs of a case, in the reference's frame.
pub fn learn(case: &Case, params: &LearnParams) -> anyhow::Result<Learned> {
    let (world, reference, target) = planning_world(case, &Perturbation::default())?;
    let feas = feasibility(&world, target)?;
    // Motion-capture noise left after smoothing can put a resting part a
    // fraction of a millimetre into its support; push such poses out to the
    // nearest free pose. Deeper penetrations mean a bad trajectory.
    let mut in_world = Vec::with_capacity(case.trajectory.len());
    for (i, p) in case.trajectory.iter().enumerate() {
        if !p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|v| v.is_finite()) {
            anyhow::bail!("{}: demonstrated pose {i} of {} is not finite; expected finite poses", case.source, case.trajectory.len());
        }
        let p = reference * p;
        match feas.scene.collision(&p) {
            None => in_world.push(p),
            Some(h) if h.depth <= MAX_DEMO_PENETRATION => match feas.scene.push_out(&p) {
                Some(q) => in_world.push(q),
                None => anyhow::bail!("{}: demonstrated pose {i} cannot be freed from {}", case.source, world.owner_name(h.owner)),
            },
            Some(h) => anyhow::bail!(
                "{}: demonstrated pose {i} of {} is {:.2} mm inside {}; expected a collision-free trajectory",
                case.source,
                case.trajectory.len(),
                h.depth * 1e3,
                world.owner_name(h.owner)
            ),
        }
    }
    let t = std::time::Instant::now();
    let out = learn_tsr(&in_world, &feas, params).map_err(|e| anyhow::anyhow!("{}: {e}", case.source))?;
    let seconds = t.elapsed().as_secs_f64();
    let skill = out.learned.trim_free_ends(&in_world, FREE_MARGIN);
    Ok(Learned { tsr: skill.transformed(&reference.inverse()), ratios: out.exploration.ratios(), seconds })
}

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
pub fn space_for(start: &Isometry3<f64>, goal: &Isometry3<f64>, rotation_weight: f64) -> anyhow::Result<Se3Space> {
    let a = start.translation.vector;
    let b = goal.translation.vector;
    let lo = a.inf(&b) - Vector3::repeat(SPACE_MARGIN);
    let hi = a.sup(&b) + Vector3::repeat(SPACE_MARGIN);
    Se3Space::new(lo, hi, rotation_weight).map_err(|e| anyhow::anyhow!("{e}"))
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

/// The extension step of a variant, as in the implementations the seed
/// compared: OMPL's RRT-Connect default range (a fifth of the space's
/// extent) for the unconstrained planners, CBiRRT's default step length for
/// the constrained ones.
pub fn step_for(variant: PlanVariant, space: &Se3Space) -> f64 {
    match variant {
        PlanVariant::RrtConnect | PlanVariant::BridgeSampling => space.ompl_default_range(),
        PlanVariant::Guiding | PlanVariant::PoseAndGuiding => CBIRRT_STEP,
    }
}

/// Runs one trial of `variant` on a learned case in `world` (reference pose
/// `reference`), with a wall-clock limit.
#[allow(clippy::too_many_arguments)]
pub fn trial(
    world_feas: &SceneFeasibility,
    learned: &LearnedTsr,
    reference: &Isometry3<f64>,
    variant: PlanVariant,
    time_limit: f64,
    max_iterations: Option<usize>,
    seed: u64,
) -> anyhow::Result<Trial> {
    let mut l = learned.transformed(reference);
    // Each trial's query: the demonstrated start and goal, with the end that
    // lies in free space (the start of an insertion, the goal of an
    // extraction) moved by a seeded random offset of up to 5 cm, kept
    // collision-free, so no trial is a straight drop down the passage.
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
    let mut params = PlannerParams { max_iterations: max_iterations.unwrap_or(usize::MAX / 4), ..PlannerParams::default() };
    params.extend.step = step_for(variant, &space);
    let t = std::time::Instant::now();
    let deadline = t + std::time::Duration::from_secs_f64(time_limit);
    let stop = || std::time::Instant::now() >= deadline;
    let out = plan_variant(variant, &space, world_feas, &l, &params, &BridgeParams::default(), &stop, seed)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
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

/// How a case's interval is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The trajectory primitive identification selected (no ground truth).
    Identified,
    /// The ground truth's core of the primitive's first occurrence.
    GroundTruth,
}

impl Source {
    /// Parses `identified` or `ground-truth`.
    pub fn parse(s: &str) -> Option<Source> {
        match s {
            "identified" => Some(Source::Identified),
            "ground-truth" => Some(Source::GroundTruth),
            _ => None,
        }
    }
}

/// The cases of `primitives` for one user's recordings.
pub fn cases_for_user(user: &crate::identification::UserData, primitives: &[Primitive], source: Source) -> anyhow::Result<Vec<Case>> {
    let mut out = Vec::new();
    match source {
        Source::GroundTruth => {
            for &p in primitives {
                let found = user
                    .demos
                    .iter()
                    .zip(&user.labels)
                    .find_map(|(d, l)| d.ground_truth.iter().find(|g| g.call.primitive == p).map(|g| (d, l, g)));
                let (d, l, g) = found.with_context(|| format!("{}: no recording of {} demonstrates {}", user.user, user.user, p.name()))?;
                out.push(case_from(d, l, g.index, g.start, g.end, "ground-truth core")?);
            }
        }
        Source::Identified => {
            let config = slhap_learning::identify::IdentifyConfig::default();
            let results = crate::identification::identify_users(
                std::slice::from_ref(user),
                &config,
                &[slhap_learning::identify::Variant::AbcdeDensity],
                false,
            )?;
            let r = &results[0];
            let (id, _) = &r.results[0];
            for &p in primitives {
                let k = id
                    .primitives
                    .iter()
                    .position(|x| x.primitive == p.name())
                    .with_context(|| format!("{}: {} is never narrated", user.user, p.name()))?;
                let sel = id.primitives[k]
                    .selected
                    .first()
                    .with_context(|| format!("{}: identification found no trajectory for {}", user.user, p.name()))?;
                let n = &r.narrated[k][sel.occurrence];
                let d = &user.demos[n.demo];
                out.push(case_from(d, &user.labels[n.demo], n.index, sel.start, sel.end, "identified, ABCDE-density")?);
            }
        }
    }
    Ok(out)
}
