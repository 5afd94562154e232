//! Skills learned from identified demonstrations: the moving object's trajectory over an
//! identified interval, relative to its reference object and smoothed (lost markers and
//! outliers skipped, never filled in); the planning world of that moment rebuilt from the
//! plan's symbolic state; and the TSR chain learned from it with the sim's queries as
//! feasibility, its free ends trimmed to the passage.

use crate::error::{Context as _, ExecuteError, Result};
use crate::feasibility::{Perturbation, feasibility, perturbed_world};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use slhap_learning::track::clean_track;
use slhap_learning::tsr::{LearnParams, LearnedTsr, learn_tsr};
use slhap_sim::demonstration::Demonstration;
use slhap_sim::demonstration::UserRecordings;
use slhap_sim::task::{Plan, Primitive, PrimitiveCall, SymbolicState};
use slhap_sim::{ObjectId, Scene, World};

/// The primitives of Table 1, in its column order.
pub const TSR_PRIMITIVES: [Primitive; 4] = [Primitive::Unhang, Primitive::Hang, Primitive::Unscrew, Primitive::Screw];

/// The primitives learned as the hand's handling of the object alone (no TSR chain): the
/// pick-ups and put-downs.
pub const HANDLED_ONLY: [Primitive; 4] = [Primitive::PickUpNut, Primitive::PutDownNut, Primitive::PickUpTire, Primitive::PutDownTire];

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
    /// The demonstrator's hand in the same frame at the same instants, smoothed like the
    /// object; `None` where its marker was lost.
    pub hand: Vec<Option<Isometry3<f64>>>,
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
    smooth_sparse(&poses.iter().copied().map(Some).collect::<Vec<_>>(), k).into_iter().flatten().collect()
}

/// [`smooth`] over the poses present, each averaged with the present ones within ±`k` samples;
/// the missing stay missing.
pub fn smooth_sparse(poses: &[Option<Isometry3<f64>>], k: usize) -> Vec<Option<Isometry3<f64>>> {
    (0..poses.len())
        .map(|i| {
            poses[i]?;
            let near: Vec<Isometry3<f64>> = poses[i.saturating_sub(k)..(i + k + 1).min(poses.len())].iter().flatten().copied().collect();
            Some(mean_pose(&near))
        })
        .collect()
}

/// Builds the case of narrated step `index` of `demo` over `[t0, t1]`.
pub fn case_from(demo: &Demonstration, label: &str, index: usize, t0: f64, t1: f64, how: &str) -> Result<Case> {
    let scene = demo.attached_scene(label)?;
    let plan = Plan::builtin(&demo.meta.plan)
        .map_err(|_| ExecuteError::invalid(format!("{label}: plan `{}` is not built in, so its start state is unknown", demo.meta.plan)))?;
    let states = plan.check(&scene).context_with(|| label.to_string())?;
    let call = demo.meta.steps.get(index).cloned().context_with(|| format!("{label}: no step {index}"))?;
    let state = states.get(index).cloned().context_with(|| format!("{label}: no state before step {index}"))?;
    let (ti, ri) = (
        demo.frame_index(&call.target).context_with(|| format!("{label}: `{}` is not tracked", call.target))?,
        demo.frame_index(&call.reference).context_with(|| format!("{label}: `{}` is not tracked", call.reference))?,
    );
    let mut obj = Vec::new();
    let mut reference = Vec::new();
    let mut hand = Vec::new();
    // Lost markers and single-frame outliers are skipped, never filled in.
    let (target_track, reference_track) = (clean_track(demo, ti), clean_track(demo, ri));
    let hand_track = demo.frame_index("hand").map(|h| clean_track(demo, h)).unwrap_or_default();
    let hand_name = "hand".to_string();
    for (k, f) in demo.frames.iter().enumerate().filter(|(_, f)| f.time >= t0 && f.time <= t1) {
        if let (Some(o), Some(r)) = (target_track[k], reference_track[k]) {
            let h = hand_track.get(k).copied().flatten();
            for (p, name) in [(&o, &call.target), (&r, &call.reference)].into_iter().chain(h.as_ref().map(|h| (h, &hand_name))) {
                if !p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|v| v.is_finite()) {
                    return Err(ExecuteError::invalid(format!(
                        "{label}: frame {k} ({:.3} s): the pose of `{name}` is not finite; expected finite poses",
                        f.time
                    )));
                }
            }
            obj.push(o);
            reference.push(r);
            hand.push(h);
        }
    }
    if obj.len() < 2 {
        return Err(ExecuteError::invalid(format!(
            "{label}: {} frames of {} between {t0:.2} and {t1:.2} s; expected at least 2 poses",
            obj.len(),
            call.target
        )));
    }
    // The reference is fixed: its mean pose over the interval.
    let r = mean_pose(&reference);
    let rel: Vec<Isometry3<f64>> = obj.iter().map(|o| r.inverse() * o).collect();
    let trajectory = smooth(&rel, SMOOTHING);
    let hand = smooth_sparse(&hand.iter().map(|h| h.map(|h| r.inverse() * h)).collect::<Vec<_>>(), SMOOTHING);
    Ok(Case { call, state, trajectory, hand, source: format!("{label}, {t0:.2}–{t1:.2} s ({how})"), scene })
}

/// The planning world of a case: the scene without the robot, its objects
/// placed as before the primitive, perturbed; and the reference's pose.
pub fn planning_world(case: &Case, p: &Perturbation) -> Result<(World, Isometry3<f64>, ObjectId)> {
    let mut scene = case.scene.clone();
    scene.robot = None;
    let reference = scene.id(&case.call.reference).context_with(|| format!("the case's scene has no `{}`", case.call.reference))?;
    let mut world = perturbed_world(&scene, reference, p)?;
    world.place(&case.state)?;
    let target = world.id(&case.call.target)?;
    let r = world.pose(&case.call.reference)?;
    Ok((world, r, target))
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
pub fn learn(case: &Case, params: &LearnParams) -> Result<Learned> {
    let (world, reference, target) = planning_world(case, &Perturbation::default())?;
    let feas = feasibility(&world, target)?;
    // Motion-capture noise left after smoothing can put a resting part a
    // fraction of a millimetre into its support; push such poses out to the
    // nearest free pose. Deeper penetrations mean a bad trajectory.
    let mut in_world = Vec::with_capacity(case.trajectory.len());
    for (i, p) in case.trajectory.iter().enumerate() {
        if !p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|v| v.is_finite()) {
            return Err(ExecuteError::invalid(format!(
                "{}: demonstrated pose {i} of {} is not finite; expected finite poses",
                case.source,
                case.trajectory.len()
            )));
        }
        let p = reference * p;
        match feas.scene.collision(&p) {
            None => in_world.push(p),
            Some(h) if h.depth <= MAX_DEMO_PENETRATION => match feas.scene.push_out(&p) {
                Some(q) => in_world.push(q),
                None => {
                    return Err(ExecuteError::Unusable(format!(
                        "{}: demonstrated pose {i} cannot be freed from {}",
                        case.source,
                        world.owner_name(h.owner)
                    )));
                }
            },
            Some(h) => {
                return Err(ExecuteError::Unusable(format!(
                    "{}: demonstrated pose {i} of {} is {:.2} mm inside {}; expected a collision-free trajectory",
                    case.source,
                    case.trajectory.len(),
                    h.depth * 1e3,
                    world.owner_name(h.owner)
                )));
            }
        }
    }
    let t = std::time::Instant::now();
    let out = learn_tsr(&in_world, &feas, params).context_with(|| case.source.clone())?;
    let seconds = t.elapsed().as_secs_f64();
    let skill = out.learned.trim_free_ends(&in_world, FREE_MARGIN);
    Ok(Learned { tsr: skill.transformed(&reference.inverse()), ratios: out.exploration.ratios(), seconds })
}

/// For each of `primitives`, its case over the interval primitive identification
/// (ABCDE-density, default configuration) selected from the narration alone and, with `all`,
/// those of the motif's other occurrences in signal order.
fn identified(user: &UserRecordings, primitives: &[Primitive], all: bool) -> Result<Vec<Vec<Case>>> {
    use slhap_learning::identify::{IdentifyConfig, Variant, identify, narrated_input};
    let first = user.demos.first().context_with(|| format!("{} has no recordings", user.user))?;
    let objects = slhap_recorder::scene_objects(first, &user.labels[0])?;
    let demos: Vec<&Demonstration> = user.demos.iter().collect();
    let input = narrated_input(&demos, &user.labels, &objects)?;
    let id = identify(&input.problems, &IdentifyConfig::default(), Variant::AbcdeDensity).context_with(|| user.user.clone())?;
    let how = "identified, ABCDE-density";
    let mut out = Vec::new();
    for &p in primitives {
        let k = id
            .primitives
            .iter()
            .position(|x| x.primitive == p.name())
            .context_with(|| format!("{}: {} is never narrated", user.user, p.name()))?;
        let sel = id.primitives[k]
            .selected
            .first()
            .context_with(|| format!("{}: identification found no trajectory for {}", user.user, p.name()))?;
        let case = |occurrence: usize, t0: f64, t1: f64| {
            let n = &input.narrated[k][occurrence];
            case_from(&user.demos[n.demo], &user.labels[n.demo], n.index, t0, t1, how)
        };
        let mut found = vec![case(sel.occurrence, sel.start, sel.end)?];
        for o in id.primitives[k].motif.iter().flat_map(|m| &m.occurrences).filter(|_| all) {
            if o.occurrence != sel.occurrence {
                found.push(case(o.occurrence, o.start, o.end)?);
            }
        }
        out.push(found);
    }
    Ok(out)
}

/// Where a skill's demonstrated interval comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// The trajectory primitive identification selected (no ground truth): what the robot uses.
    Identified,
    /// The ground truth's core of the primitive's first occurrence: an upper bound for
    /// experiments, never what the robot learns from by default.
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

/// The cases of `primitives` for one user's recordings, from `source`: one per primitive, the
/// first of [`occurrences`].
pub fn cases(user: &UserRecordings, primitives: &[Primitive], source: Source) -> Result<Vec<Case>> {
    Ok(gathered(user, primitives, source, false)?.into_iter().map(|mut o| o.swap_remove(0)).collect())
}

/// For each of `primitives`, its occurrences in one user's recordings as cases, from `source`:
/// the identified motif's (the selected trajectory first), or the ground truth's cores (the
/// first occurrence first).
pub fn occurrences(user: &UserRecordings, primitives: &[Primitive], source: Source) -> Result<Vec<Vec<Case>>> {
    gathered(user, primitives, source, true)
}

/// [`occurrences`], or only the first of each unless `all`.
fn gathered(user: &UserRecordings, primitives: &[Primitive], source: Source, all: bool) -> Result<Vec<Vec<Case>>> {
    match source {
        Source::Identified => identified(user, primitives, all),
        Source::GroundTruth => primitives
            .iter()
            .map(|&p| {
                let found: Vec<Case> = user
                    .demos
                    .iter()
                    .zip(&user.labels)
                    .flat_map(|(d, l)| d.ground_truth.iter().filter(|g| g.call.primitive == p).map(move |g| (d, l, g)))
                    .take(if all { usize::MAX } else { 1 })
                    .map(|(d, l, g)| case_from(d, l, g.index, g.start, g.end, "ground-truth core"))
                    .collect::<Result<_>>()?;
                if found.is_empty() {
                    return Err(ExecuteError::invalid(format!("{}: no recording of {} demonstrates {}", user.user, user.user, p.name())));
                }
                Ok(found)
            })
            .collect(),
    }
}

/// Learns the TSR chain of every case with the default parameters.
pub fn learn_cases(cases: &[Case]) -> Result<Vec<Learned>> {
    cases.iter().map(|c| learn(c, &LearnParams::default())).collect()
}
