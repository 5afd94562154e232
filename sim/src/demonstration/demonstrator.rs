//! The synthetic demonstrator: a person's hand performing a plan in the
//! physics world, recorded as a motion-capture cell and a microphone would.
//!
//! Each primitive is a *transition* — from wherever the hand is, along a
//! bowed minimum-jerk route whose shape depends on where it comes from and
//! where it goes — then a *core* relative to the reference object:
//! approach, align, insert or extract along the post axis (with a twist
//! for Screw and Unscrew), release, retract. Grasped parts move only by
//! physics, through the compliant grasp; a misaligned insertion jams on the
//! post's top, the demonstrator notices that the part no longer follows
//! the hand down the axis, backs off, re-aligns and tries again, at most
//! `max_corrections` times. After every primitive the world's predicate
//! must hold, or the demonstration fails with an error naming the step.
//!
//! People vary more than a script (seed 001 Fig. 1): the hand comes in from
//! the user's side of the object, a motion inside a core may stop part way
//! and resume (a hesitation), the hand wanders a little in every pause, a
//! transition may first head for a wrong object, stop and turn back (a false
//! start), and a pick-up's grasp may be let go and taken again (a regrasp).
//! Each is counted in the ground truth; none changes what the primitive
//! achieves. The narration is placed after the motion by the narrator
//! (`narrator`), the motion capture by the tracker model (`mocap`).

use super::mocap::Mocap;
use super::narrator::{Timing, narrate};
use super::path::{HandPath, Route};
use super::record::*;
use super::user::UserStyle;
use crate::robot::min_jerk;
use crate::scene::{ObjectId, ObjectKind, Scene, ShapeSpec};
use crate::seed::derive;
use crate::task::{Plan, PlanError, Primitive, PrimitiveCall, SymbolicState};
use crate::world::{GraspCompliance, WorldConfig};
use crate::{SimError, World};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicBool, Ordering};

/// Settings of a demonstration run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemoConfig {
    /// Motion-capture noise and sampling.
    pub noise: NoiseParams,
    /// Physics settings.
    pub world: WorldConfig,
    /// Corrections allowed per primitive before the demonstration fails.
    pub max_corrections: u32,
    /// Grasp stiffness of the hand.
    pub grasp: GraspCompliance,
}

impl Default for DemoConfig {
    fn default() -> Self {
        DemoConfig { noise: NoiseParams::default(), world: WorldConfig::default(), max_corrections: 3, grasp: GraspCompliance::default() }
    }
}

/// Why a demonstration could not be made.
#[derive(Debug, Clone, thiserror::Error)]
pub enum DemoError {
    /// The plan is invalid for this scene.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The simulation refused something.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A primitive's predicate failed after every correction.
    #[error("step {step} ({call}) failed after {corrections} corrections: {detail}")]
    PrimitiveFailed {
        /// 1-based step number.
        step: usize,
        /// The step.
        call: PrimitiveCall,
        /// Corrections tried.
        corrections: u32,
        /// What the predicate measured.
        detail: String,
    },
    /// Stopped from outside (Ctrl-C): what was recorded so far.
    #[error("stopped after {} of {} steps", .0.ground_truth.len(), .0.meta.steps.len())]
    Stopped(Box<Demonstration>),
}

/// Lag between a part and the hand-commanded position along the insertion
/// axis at which a person notices a jam (m).
const JAM_LAG: f64 = 0.002;
/// Misalignment of a deliberately sloppy insertion (m): beyond the capture
/// range of 1 mm clearance plus two 1 mm chamfers, so the part lands on the
/// post's top.
const SLOPPY_OFFSET: (f64, f64) = (0.0042, 0.0055);
/// Yaw error of a sloppy wheel hanging (rad): the holes miss the posts.
const SLOPPY_YAW: (f64, f64) = (0.045, 0.08);

/// What made one primitive's performance unlike the script.
#[derive(Debug, Clone, Copy, Default)]
struct Variations {
    hesitations: u32,
    regrasps: u32,
    false_starts: u32,
}

/// What the tracker did over a recording.
#[derive(Debug, Clone, Copy, Default)]
struct TrackerCounts {
    occlusions: usize,
    outliers: usize,
}

/// One recording in progress.
struct Run<'a> {
    world: World,
    scene: &'a Scene,
    user: &'a UserStyle,
    config: &'a DemoConfig,
    motion: ChaCha8Rng,
    mocap: Mocap,
    tracker: TrackerCounts,
    tracked: Vec<Option<ObjectId>>,
    frames: Vec<MocapFrame>,
    next_sample: f64,
    sample_index: u64,
    stop: Option<&'a AtomicBool>,
    stopped: bool,
    state: SymbolicState,
    varied: Variations,
}

/// What a primitive's core did.
struct CoreResult {
    essential: [f64; 2],
    corrections: u32,
}

impl<'a> Run<'a> {
    fn gauss(&mut self, sd: f64) -> f64 {
        Normal::new(0.0, sd.max(1e-12)).map(|d| d.sample(&mut self.motion)).unwrap_or(0.0)
    }

    /// Duration scaled by the user's tempo and a per-motion variation.
    fn dur(&mut self, base: f64) -> f64 {
        let v = (self.gauss(self.user.motion_variability)).exp();
        (base * self.user.tempo * v).max(0.15)
    }

    fn uniform(&mut self, range: (f64, f64)) -> f64 {
        range.0 + self.motion.random_range(0.0..1.0) * (range.1 - range.0)
    }

    fn chance(&mut self, p: f64) -> bool {
        self.motion.random_range(0.0..1.0) < p
    }

    fn pause(&mut self) -> f64 {
        let u: f64 = self.motion.random_range(1e-6..1.0);
        (-u.ln() * self.user.pause_mean).clamp(0.05, 1.5)
    }

    /// One physics step, then a motion-capture sample when one is due.
    fn step(&mut self) -> Result<(), SimError> {
        if let Some(flag) = self.stop {
            if flag.load(Ordering::Relaxed) {
                self.stopped = true;
            }
        }
        self.world.step();
        if self.world.time() + 1e-9 >= self.next_sample {
            self.record();
            self.sample_index += 1;
            self.next_sample = self.sample_index as f64 / self.config.noise.rate_hz;
        }
        Ok(())
    }

    fn record(&mut self) {
        let truth: Vec<Isometry3<f64>> = self
            .tracked
            .iter()
            .map(|t| match t {
                None => self.world.hand_pose().unwrap_or_else(|_| Isometry3::identity()),
                Some(id) => self.world.object_pose(*id),
            })
            .collect();
        let sample = self.mocap.observe(self.sample_index as f64 / self.config.noise.rate_hz, &truth);
        self.tracker.occlusions += sample.occlusions_started;
        self.tracker.outliers += sample.outliers;
        if let Some(frame) = sample.frame {
            self.frames.push(frame);
        }
    }

    fn hold(&mut self, seconds: f64) -> Result<(), SimError> {
        let end = self.world.time() + seconds;
        let pose = self.world.hand_pose()?;
        self.world.set_hand_target(&pose)?;
        while self.world.time() < end - 1e-9 && !self.stopped {
            self.step()?;
        }
        Ok(())
    }

    /// Follows a hand path to its end; `monitor` may stop it early
    /// (returns true to stop).
    fn follow(&mut self, path: &HandPath, mut monitor: impl FnMut(&World, f64) -> bool) -> Result<bool, SimError> {
        while self.world.time() < path.end() - 1e-9 && !self.stopped {
            let t = self.world.time() + self.world.dt();
            self.world.set_hand_target(&path.pose(t))?;
            self.step()?;
            if monitor(&self.world, t) {
                return Ok(true);
            }
        }
        Ok(false)
    }

    fn move_to(&mut self, to: Isometry3<f64>, duration: f64, route: Route) -> Result<(), SimError> {
        let from = self.world.hand_pose()?;
        let path = HandPath { from, to, route, t0: self.world.time(), duration };
        self.follow(&path, |_, _| false)?;
        Ok(())
    }

    /// A straight motion inside a core that, with the user's hesitation
    /// rate, stops 30–70 % of the way for 0.2–0.7 s and then goes on.
    fn move_hesitant(&mut self, to: Isometry3<f64>, duration: f64) -> Result<(), SimError> {
        let hesitate = self.chance(self.user.hesitation_rate);
        let f = self.uniform((0.3, 0.7));
        let wait = self.uniform((0.2, 0.7));
        if !hesitate {
            return self.move_to(to, duration, Route::Straight);
        }
        let from = self.world.hand_pose()?;
        let mid = from.lerp_slerp(&to, f);
        self.move_to(mid, (duration * f * 1.1).max(0.15), Route::Straight)?;
        self.hold(wait)?;
        self.move_to(to, (duration * (1.0 - f) * 1.1).max(0.15), Route::Straight)?;
        self.varied.hesitations += 1;
        Ok(())
    }

    /// A pause between motions in which the hand wanders idly by up to the
    /// user's fidget distance (a held part stays clear: it is in the air).
    fn idle(&mut self, seconds: f64) -> Result<(), SimError> {
        let from = self.world.hand_pose()?;
        let dir = Vector3::new(self.gauss(1.0), self.gauss(1.0), 0.5 * self.gauss(1.0));
        let reach = self.user.fidget * self.uniform((0.3, 1.0));
        let to = Isometry3::from_parts(Translation3::from(from.translation.vector + dir.normalize() * reach), from.rotation);
        if !dir.norm().is_finite() || dir.norm() < 1e-9 || seconds < 0.2 {
            return self.hold(seconds);
        }
        self.move_to(to, seconds, Route::Straight)
    }

    /// The hand pose that puts the held object at `object_pose`.
    fn hand_for(&self, object_pose: &Isometry3<f64>) -> Result<Isometry3<f64>, SimError> {
        let g = self
            .world
            .hand()
            .and_then(|h| h.grasp().copied())
            .ok_or(SimError::Invalid { what: "grasp".into(), why: "the hand holds nothing".into() })?;
        Ok(object_pose * g.offset.inverse())
    }

    fn grip_offset(&self, id: ObjectId) -> Isometry3<f64> {
        let yaw = UnitQuaternion::from_euler_angles(0.0, 0.0, self.user.hand_yaw);
        match &self.scene.get(id).shape {
            ShapeSpec::Nut(n) => Isometry3::from_parts(Translation3::new(0.0, 0.0, n.height / 2.0), yaw),
            ShapeSpec::Tire(t) => Isometry3::from_parts(Translation3::new(0.0, 0.0, t.disc_thickness + t.knob_length - 0.012), yaw),
            _ => Isometry3::identity(),
        }
    }
}

fn shape_of_nut(scene: &Scene, id: ObjectId) -> crate::scene::NutSpec {
    match scene.get(id).shape {
        ShapeSpec::Nut(n) => n,
        _ => crate::scene::NutSpec { across_flats: 0.017, height: 0.02, bore: 0.014, chamfer: 0.001, mass: 0.005 },
    }
}

fn shape_of_tire(scene: &Scene, id: ObjectId) -> Option<crate::scene::TireSpec> {
    match scene.get(id).shape {
        ShapeSpec::Tire(t) => Some(t),
        _ => None,
    }
}

/// Length (m) of stud `id`, or the mockup's 45 mm for anything else.
fn stud_length(scene: &Scene, id: ObjectId) -> f64 {
    scene.stud_length(id).unwrap_or(0.045)
}

fn up(p: &Isometry3<f64>, dz: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(p.translation.vector + Vector3::new(0.0, 0.0, dz)), p.rotation)
}

fn yaw_of(r: &UnitQuaternion<f64>) -> f64 {
    let v = r * Vector3::x();
    v.y.atan2(v.x)
}

/// The 0-based `user` of a dataset seeded `seed` demonstrating `plan`: the user's style,
/// name and the demonstration's seed as every dataset derives them (`slhap generate`, the
/// in-memory sweeps, the benchmarks).
pub fn demonstrate_as_user(
    scene: &Scene,
    plan: &Plan,
    seed: u64,
    user: usize,
    config: &DemoConfig,
    stop: Option<&AtomicBool>,
) -> Result<Demonstration, DemoError> {
    let style = UserStyle::draw(seed, user);
    demonstrate(scene, plan, &style, &super::user::user_name(user), super::user::demo_seed(seed, &plan.name, user), config, stop)
}

/// Makes a narrated demonstration of `plan` in `scene` by `user`. The
/// youBot is left out of the physics (the person does not need it); its
/// URDF is still attached to the record.
pub fn demonstrate(
    scene: &Scene,
    plan: &Plan,
    user: &UserStyle,
    user_name: &str,
    seed: u64,
    config: &DemoConfig,
    stop: Option<&AtomicBool>,
) -> Result<Demonstration, DemoError> {
    let states = plan.check(scene)?;
    let mut phys_scene = scene.clone();
    phys_scene.robot = None;
    let mut world = World::with_config(&phys_scene, config.world)?;
    world.place(&states[0])?;
    let tracked: Vec<Option<ObjectId>> = std::iter::once(None)
        .chain(scene.objects.iter().enumerate().filter(|(_, o)| o.kind != ObjectKind::Floor).map(|(i, _)| Some(ObjectId(i))))
        .collect();
    let frame_names = tracked.iter().map(|t| t.map(|id| scene.get(id).name.clone()).unwrap_or_else(|| "hand".into())).collect();
    let hand0 = scene.hand.ok_or(SimError::NoHand)?;
    world.teleport_hand(&(hand0 * Isometry3::rotation(Vector3::new(0.0, 0.0, user.hand_yaw))))?;
    let mut run = Run {
        world,
        scene,
        user,
        config,
        motion: ChaCha8Rng::seed_from_u64(derive(seed, 0x4d4f_5449_4f4e)),
        mocap: Mocap::new(config.noise, ChaCha8Rng::seed_from_u64(derive(seed, 0x4e4f_4953_45)), tracked.len()),
        tracker: TrackerCounts::default(),
        tracked,
        frames: Vec::new(),
        next_sample: 0.0,
        sample_index: 0,
        stop,
        stopped: false,
        state: states[0].clone(),
        varied: Variations::default(),
    };
    run.record();
    run.sample_index = 1;
    run.next_sample = 1.0 / config.noise.rate_hz;
    // Stand still a moment before starting.
    let t0 = run.dur(0.6);
    run.hold(t0)?;
    let mut spans = Vec::new();
    let mut timings = Vec::new();
    // A stop (Ctrl-C) cuts the motion in progress short; whatever then fails in the cut
    // primitive is the stop's doing, not a failed demonstration: the primitive is left out
    // and the demonstration ends as stopped.
    macro_rules! unless_stopped {
        ($e:expr) => {
            match $e {
                Ok(v) => v,
                Err(_) if run.stopped => break,
                Err(e) => return Err(e.into()),
            }
        };
    }
    for (i, call) in plan.steps.iter().enumerate() {
        if run.stopped {
            break;
        }
        let step = i + 1;
        run.varied = Variations::default();
        let transition_start = run.world.time();
        let (core_start_pose, plan_transition) = unless_stopped!(approach_pose(&mut run, call));
        unless_stopped!(false_start(&mut run, call));
        // The transition.
        let from = unless_stopped!(run.world.hand_pose());
        let dist = (core_start_pose.translation.vector - from.translation.vector).norm();
        let duration = run.dur(0.5 + 1.1 * dist);
        let route = if plan_transition { bowed_route(&mut run, &from, &core_start_pose, dist) } else { Route::Straight };
        unless_stopped!(run.move_to(core_start_pose, duration, route));
        let core_start = run.world.time();
        let p1 = run.pause();
        unless_stopped!(run.idle(p1));
        let core = unless_stopped!(perform_core(&mut run, step, call));
        let core_end = run.world.time();
        if run.stopped {
            break;
        }
        verify(&run, step, call, core.corrections)?;
        run.state.apply(scene, step, call).map_err(|error| PlanError::Precondition { plan: plan.name.clone(), error })?;
        let p2 = run.pause();
        run.idle(p2)?;
        spans.push(PrimitiveSpan {
            index: i,
            call: call.clone(),
            start: core_start,
            end: core_end,
            start_band: [core_start - 0.15, core_start + p1 + 0.15],
            end_band: [core_end - 0.15, core_end + p2 + 0.15],
            essential: core.essential,
            corrections: core.corrections,
            transition_start,
            false_starts: run.varied.false_starts,
            regrasps: run.varied.regrasps,
            hesitations: run.varied.hesitations,
            narration: NarrationTruth::Spoken,
        });
        timings.push(Timing { transition_start, core_start, core_end });
    }
    // A stop can come within a sample interval (or a dropped frame) of the last completed
    // primitive's end: record on until the frames cover it, so that a stopped recording holds
    // all of every primitive its ground truth names (at most a second of simulated time).
    if run.stopped {
        let first = run.frames.first().map_or(0.0, |f| f.time);
        let covered = spans.last().map_or(0.0, |s| s.end) + first;
        let limit = run.world.time() + 1.0;
        while run.frames.last().is_none_or(|f| f.time < covered - 1e-9) && run.world.time() < limit {
            run.step()?;
        }
    }
    // The narration, now that the motion is known (its own random stream).
    let calls: Vec<PrimitiveCall> = spans.iter().map(|s| s.call.clone()).collect();
    let mut speech = ChaCha8Rng::seed_from_u64(derive(seed, 0x5350_4545_4348));
    let (narration, said) = narrate(&calls, &timings, user, &config.noise, &scene.names_and_kinds(), &mut speech);
    for (span, truth) in spans.iter_mut().zip(said) {
        span.narration = truth;
    }
    // Step back from the scene at the end; the recording runs until the
    // person has finished speaking.
    if !run.stopped {
        let last = run.world.hand_pose()?;
        let d = run.dur(0.8);
        run.move_to(up(&last, 0.1), d, Route::Straight)?;
        let h = run.dur(0.4);
        let speech_end = narration.iter().map(|u| u.onset + u.duration).fold(0.0, f64::max);
        run.idle(h.max(speech_end + 0.3 - run.world.time()))?;
    }
    let sum = |f: fn(&PrimitiveSpan) -> u32| spans.iter().map(f).sum::<u32>().to_string();
    let mut extra = std::collections::BTreeMap::new();
    extra.insert("corrections".into(), sum(|s| s.corrections));
    extra.insert("false_starts".into(), sum(|s| s.false_starts));
    extra.insert("regrasps".into(), sum(|s| s.regrasps));
    extra.insert("hesitations".into(), sum(|s| s.hesitations));
    extra.insert("misnarrations".into(), spans.iter().filter(|s| s.narration != NarrationTruth::Spoken).count().to_string());
    extra.insert("occlusion_gaps".into(), run.tracker.occlusions.to_string());
    extra.insert("outliers".into(), run.tracker.outliers.to_string());
    extra.insert("physics_steps".into(), run.world.steps().to_string());
    extra.insert("dt".into(), format!("{}", config.world.dt));
    let meta = DemoMeta {
        kind: RecordKind::Demonstration,
        plan: plan.name.clone(),
        steps: plan.steps.clone(),
        user: user_name.to_string(),
        user_style: user.to_map(),
        seed,
        noise: config.noise,
        scene: scene.name.clone(),
        generator: format!("slhap {}", env!("CARGO_PKG_VERSION")),
        extra,
    };
    let demo = Demonstration {
        meta,
        frame_names,
        frames: run.frames,
        narration,
        ground_truth: spans,
        snapshots: Vec::new(),
        joint_states: Vec::new(),
        visuals: super::scene_visuals(scene),
        scene_file: scene.attachment(),
        urdf_file: scene.urdf_attachment(),
    };
    if run.stopped {
        return Err(DemoError::Stopped(Box::new(demo)));
    }
    Ok(demo)
}

/// Where the core of `call` starts (the hand pose at the end of the
/// transition), and whether the transition is a free-space route.
fn approach_pose(run: &mut Run, call: &PrimitiveCall) -> Result<(Isometry3<f64>, bool), SimError> {
    let w = &run.world;
    let target = w.id(&call.target)?;
    let reference = w.id(&call.reference)?;
    let tp = w.object_pose(target);
    let above = 0.05 + run.motion.random_range(0.0..0.03);
    let pose = match call.primitive {
        Primitive::PickUpNut | Primitive::PickUpTire | Primitive::Unscrew | Primitive::Unhang => {
            let grip = run.grip_offset(target);
            let hand = Isometry3::from_parts(tp.translation, UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_of(&tp.rotation))) * grip;
            up(&hand, above)
        }
        Primitive::Screw => {
            let s = w.object_pose(reference);
            let lift = stud_length(run.scene, reference) + 0.02 + above;
            let keep_yaw = yaw_of(&(s.rotation.inverse() * tp.rotation));
            let nut = s * Isometry3::from_parts(Translation3::new(0.0, 0.0, lift), UnitQuaternion::from_euler_angles(0.0, 0.0, keep_yaw));
            run.hand_for(&nut)?
        }
        Primitive::Hang => {
            let h = w.object_pose(reference);
            let studs = run.scene.get(reference).parts.first().map(|s| stud_length(run.scene, *s)).unwrap_or(0.045);
            let yaw = nearest_hole_yaw(run, target, reference);
            let tire = h * Isometry3::from_parts(
                Translation3::new(0.0, 0.0, studs + 0.015 + above),
                UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
            );
            run.hand_for(&tire)?
        }
        Primitive::PutDownNut | Primitive::PutDownTire => {
            let spot = put_down_spot(run, target, reference)?;
            let obj = up(&spot, 0.04 + above);
            run.hand_for(&obj)?
        }
    };
    // The hand arrives from the user's side, varying per repetition.
    let azimuth = run.user.approach_azimuth + run.gauss(0.7);
    let side = run.user.approach_offset * run.uniform((0.3, 1.0));
    let shifted = pose.translation.vector + Vector3::new(azimuth.cos(), azimuth.sin(), 0.0) * side;
    Ok((Isometry3::from_parts(Translation3::from(shifted), pose.rotation), true))
}

/// With the user's false-start rate, the hand first heads for a wrong
/// object (another nut, stud, hub or the wheel) over the scene, stops
/// 35–65 % of the way there, and then turns for the right one.
fn false_start(run: &mut Run, call: &PrimitiveCall) -> Result<(), SimError> {
    let go = run.chance(run.user.false_start_rate);
    let pick = run.motion.random_range(0.0..1.0);
    let f = run.uniform((0.35, 0.65));
    let wait = run.uniform((0.15, 0.45));
    if !go {
        return Ok(());
    }
    let held = run.world.held_by_hand();
    let decoys: Vec<ObjectId> = run
        .scene
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| matches!(o.kind, ObjectKind::Nut | ObjectKind::Stud | ObjectKind::Hub | ObjectKind::Tire))
        .map(|(i, _)| ObjectId(i))
        .filter(|id| {
            let name = &run.scene.get(*id).name;
            *name != call.target && *name != call.reference && Some(*id) != held
        })
        .collect();
    if decoys.is_empty() {
        return Ok(());
    }
    let decoy = decoys[((pick * decoys.len() as f64) as usize).min(decoys.len() - 1)];
    let from = run.world.hand_pose()?;
    let goal = run.world.object_pose(decoy).translation.vector;
    let toward = Vector3::new(goal.x, goal.y, from.translation.z.max(goal.z + 0.12));
    let stop = from.translation.vector + (toward - from.translation.vector) * f;
    let to = Isometry3::from_parts(Translation3::from(stop), from.rotation);
    let dist = (stop - from.translation.vector).norm();
    let d = run.dur(0.4 + 1.1 * dist);
    let route = bowed_route(run, &from, &to, dist);
    run.move_to(to, d, route)?;
    run.hold(wait)?;
    run.varied.false_starts += 1;
    Ok(())
}

/// With the user's regrasp rate, the grasp just taken is let go, the hand
/// lifts a little, turns 6–17° and grasps again (the part stays put).
fn maybe_regrasp(run: &mut Run, target: ObjectId) -> Result<(), SimError> {
    let go = run.chance(run.user.regrasp_rate);
    let turn = run.uniform((0.1, 0.3)) * if run.chance(0.5) { 1.0 } else { -1.0 };
    if !go {
        return Ok(());
    }
    let p = run.dur(0.2);
    run.hold(p)?;
    run.world.release();
    let hand = run.world.hand_pose()?;
    let d = run.dur(0.3);
    run.move_to(up(&hand, 0.012), d, Route::Straight)?;
    let tp = run.world.object_pose(target);
    let grip = run.grip_offset(target);
    let turned = Isometry3::from_parts(tp.translation, UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_of(&tp.rotation) + turn)) * grip;
    let d = run.dur(0.35);
    run.move_to(turned, d, Route::Straight)?;
    let p = run.dur(0.2);
    run.hold(p)?;
    run.world.grasp(target, run.config.grasp)?;
    run.varied.regrasps += 1;
    Ok(())
}

/// The tire's yaw in the hub frame that puts its holes on the studs,
/// nearest to its current yaw.
fn nearest_hole_yaw(run: &Run, tire: ObjectId, hub: ObjectId) -> f64 {
    let n = shape_of_tire(run.scene, tire).map(|t| t.hole_count.max(1)).unwrap_or(3) as f64;
    let rel = run.world.object_pose(hub).inverse() * run.world.object_pose(tire);
    let yaw = yaw_of(&rel.rotation);
    let step = TAU / n;
    (yaw / step).round() * step
}

/// Where on the table to put an object down: its start spot if free,
/// else a free spot along the table.
fn put_down_spot(run: &Run, target: ObjectId, table: ObjectId) -> Result<Isometry3<f64>, SimError> {
    let scene = run.scene;
    let tp = run.world.object_pose(table);
    let ShapeSpec::Box { size, .. } = scene.get(table).shape else {
        return Err(SimError::Invalid { what: "table".into(), why: format!("`{}` is not a box", scene.get(table).name) });
    };
    let top = size[2];
    let home = scene.get(target).pose;
    let rel = tp.inverse() * home;
    let mut candidates = vec![Vector3::new(rel.translation.x, rel.translation.y, top)];
    for k in 0..20 {
        candidates.push(Vector3::new(-size[0] / 2.0 + 0.1, -size[1] / 2.0 + 0.06 + 0.05 * k as f64, top));
    }
    let radius = |id: ObjectId| match &scene.get(id).shape {
        ShapeSpec::Tire(t) => t.ring_outer_diameter / 2.0,
        ShapeSpec::Nut(n) => n.across_flats * 0.6,
        _ => 0.03,
    };
    for c in candidates {
        if c.x.abs() > size[0] / 2.0 || c.y.abs() > size[1] / 2.0 {
            continue;
        }
        let world_c = tp * Point3::from(c);
        let free = scene.objects.iter().enumerate().all(|(i, o)| {
            let id = ObjectId(i);
            if id == target || !o.is_dynamic() {
                return true;
            }
            let p = run.world.object_pose(id).translation.vector;
            let d = ((p.x - world_c.x).powi(2) + (p.y - world_c.y).powi(2)).sqrt();
            d > radius(id) + radius(target) + 0.01
        });
        if free {
            let yaw = yaw_of(&run.world.object_pose(target).rotation);
            return Ok(Isometry3::from_parts(
                Translation3::from(world_c.coords + Vector3::new(0.0, 0.0, 0.001)),
                UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
            ));
        }
    }
    Err(SimError::Invalid {
        what: "table".into(),
        why: format!("no free spot on `{}` for `{}`", scene.get(table).name, scene.get(target).name),
    })
}

/// A transition route bowed up over the scene and sideways by the user's
/// curvature: its shape depends on where the hand comes from and goes.
fn bowed_route(run: &mut Run, from: &Isometry3<f64>, to: &Isometry3<f64>, dist: f64) -> Route {
    let a = from.translation.vector;
    let b = to.translation.vector;
    let mid = (a + b) / 2.0;
    let horiz = Vector3::new(b.x - a.x, b.y - a.y, 0.0);
    let side = if horiz.norm() > 1e-6 { Vector3::new(-horiz.y, horiz.x, 0.0).normalize() } else { Vector3::x() };
    let sign = if run.motion.random_range(0.0..1.0) < 0.7 { 1.0 } else { -1.0 };
    let bow = sign * run.user.curvature * dist * (1.0 + run.gauss(0.2));
    let lift = if dist > 0.15 { run.user.transit_height * (0.8 + run.motion.random_range(0.0..0.4)) } else { 0.02 };
    let z = a.z.max(b.z) + lift;
    Route::Bowed(Point3::new(mid.x + side.x * bow + run.gauss(0.01), mid.y + side.y * bow + run.gauss(0.01), z + run.gauss(0.01)))
}

/// Performs the core of a primitive; the hand is at the approach pose.
fn perform_core(run: &mut Run, step: usize, call: &PrimitiveCall) -> Result<CoreResult, DemoError> {
    let target = run.world.id(&call.target)?;
    let reference = run.world.id(&call.reference)?;
    match call.primitive {
        Primitive::PickUpNut | Primitive::PickUpTire => {
            let grip = run.grip_offset(target);
            let tp = run.world.object_pose(target);
            let hand = Isometry3::from_parts(tp.translation, UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_of(&tp.rotation))) * grip;
            let d = run.dur(0.7);
            run.move_hesitant(hand, d)?;
            let p = run.dur(0.25);
            run.hold(p)?;
            run.world.grasp(target, run.config.grasp)?;
            let e0 = run.world.time();
            maybe_regrasp(run, target)?;
            let hand = run.world.hand_pose()?;
            let lift = if call.primitive == Primitive::PickUpTire { 0.10 } else { 0.08 } + run.motion.random_range(0.0..0.03);
            let d = run.dur(0.8);
            // Essential: from the grasp until the part is lifted 3 cm, the
            // "picked" predicate's height.
            let z0 = tp.translation.z;
            let path =
                HandPath { from: run.world.hand_pose()?, to: up(&hand, lift), route: Route::Straight, t0: run.world.time(), duration: d };
            let mut lifted = None;
            run.follow(&path, |w, _| {
                if lifted.is_none() && w.object_pose(target).translation.z > z0 + crate::predicates::PICKED_LIFT {
                    lifted = Some(w.time());
                }
                false
            })?;
            Ok(CoreResult { essential: [e0, lifted.unwrap_or(run.world.time())], corrections: 0 })
        }
        Primitive::PutDownNut | Primitive::PutDownTire => {
            let spot = put_down_spot(run, target, reference)?;
            let hand = run.hand_for(&spot)?;
            let d = run.dur(if call.primitive == Primitive::PutDownTire { 1.0 } else { 0.8 });
            // Essential: the last 3 cm of the descent and the release.
            let zs = spot.translation.z;
            let path = HandPath { from: run.world.hand_pose()?, to: hand, route: Route::Straight, t0: run.world.time(), duration: d };
            let mut low = None;
            run.follow(&path, |w, _| {
                if low.is_none() && w.object_pose(target).translation.z < zs + 0.03 {
                    low = Some(w.time());
                }
                false
            })?;
            run.world.release();
            let e1 = run.world.time();
            let e0 = low.unwrap_or(e1);
            let p = run.dur(0.3);
            run.hold(p)?;
            let last = run.world.hand_pose()?;
            let d = run.dur(0.6);
            run.move_hesitant(up(&last, 0.06), d)?;
            settle(run, target)?;
            Ok(CoreResult { essential: [e0, e1], corrections: 0 })
        }
        Primitive::Screw => screw(run, step, call, target, reference),
        Primitive::Unscrew => unscrew(run, target, reference),
        Primitive::Hang => hang(run, step, call, target, reference),
        Primitive::Unhang => unhang(run, target, reference),
    }
}

/// Lets a released part come to rest (at most 1 s more).
fn settle(run: &mut Run, id: ObjectId) -> Result<(), SimError> {
    for _ in 0..(1.0 / run.world.dt()) as usize {
        if run.world.is_at_rest(id) || run.stopped {
            break;
        }
        run.step()?;
    }
    Ok(())
}

/// Height of the surface a nut on `stud` comes to rest on (stud frame): the
/// flange, or the disc of a tire hung on the stud's hub.
fn support_height(run: &Run, stud: ObjectId) -> f64 {
    let Some(hub) = run.scene.get(stud).parent else {
        return 0.0;
    };
    let hub_name = &run.scene.get(hub).name;
    match run.state.tire_on(hub_name).and_then(|t| run.scene.id(t)) {
        Some(t) => {
            let th = shape_of_tire(run.scene, t).map(|s| s.disc_thickness).unwrap_or(0.0);
            (run.world.object_pose(stud).inverse() * run.world.object_pose(t)).translation.z + th
        }
        None => 0.0,
    }
}

/// An insertion along a vertical axis, monitored for jams. `object_at(z,
/// dxy)` gives the held object's target pose at height z (reference frame)
/// with lateral offset dxy; `height(world)` measures the object's actual
/// height. Returns (essential start, corrections).
fn insert(
    run: &mut Run,
    step: usize,
    call: &PrimitiveCall,
    object_at: &dyn Fn(&World, f64, [f64; 2], f64) -> Isometry3<f64>,
    height: &dyn Fn(&World) -> f64,
    z_entry: f64,
    z_top: f64,
    z_end: f64,
    sloppy: (f64, f64, bool),
) -> Result<(f64, u32), DemoError> {
    let mut corrections = 0;
    // The person's alignment error: small, or (with the user's correction
    // rate) a sloppy one that jams.
    let jam_first = run.motion.random_range(0.0..1.0) < run.user.correction_rate;
    let mut offset = if jam_first {
        let a: f64 = run.motion.random_range(0.0..TAU);
        let m = run.motion.random_range(sloppy.0..sloppy.1);
        if sloppy.2 { [0.0, 0.0] } else { [m * a.cos(), m * a.sin()] }
    } else {
        let p = run.user.precision;
        [run.gauss(p), run.gauss(p)]
    };
    let mut yaw_err = if jam_first && sloppy.2 {
        run.motion.random_range(sloppy.0..sloppy.1) * if run.motion.random_range(0.0..1.0) < 0.5 { 1.0 } else { -1.0 }
    } else {
        0.0
    };
    // Align above the entry.
    let pre = object_at(&run.world, z_entry, offset, yaw_err);
    let hand = run.hand_for(&pre)?;
    let d = run.dur(0.6);
    run.move_hesitant(hand, d)?;
    let mut essential_start = None;
    loop {
        let from = run.world.hand_pose()?;
        let goal = run.hand_for(&object_at(&run.world, z_end, offset, yaw_err))?;
        let speed = 0.025 / run.user.tempo;
        let duration = ((z_entry - z_end).abs() / speed).max(0.4);
        let path = HandPath { from, to: goal, route: Route::Straight, t0: run.world.time(), duration };
        let t0 = path.t0;
        let mut entered = None;
        let jammed = run.follow(&path, |w, t| {
            let (s, _) = min_jerk((t - t0) / duration);
            let commanded = z_entry + (z_end - z_entry) * s;
            let actual = height(w);
            if entered.is_none() && actual < z_top {
                entered = Some(w.time());
            }
            actual - commanded > JAM_LAG
        })?;
        if essential_start.is_none() {
            essential_start = entered;
        }
        if !jammed {
            break;
        }
        corrections += 1;
        if corrections > run.config.max_corrections {
            return Err(DemoError::PrimitiveFailed {
                step,
                call: call.clone(),
                corrections: corrections - 1,
                detail: "the part jams on the post every time".into(),
            });
        }
        // Notice, back off, re-align, try again.
        let p = run.dur(0.3);
        run.hold(p)?;
        let back = run.hand_for(&object_at(&run.world, z_entry, offset, yaw_err))?;
        let d = run.dur(0.5);
        run.move_to(back, d, Route::Straight)?;
        let p = run.user.precision / 2.0;
        offset = [run.gauss(p), run.gauss(p)];
        yaw_err = 0.0;
        let aligned = run.hand_for(&object_at(&run.world, z_entry, offset, yaw_err))?;
        let d = run.dur(0.4);
        run.move_to(aligned, d, Route::Straight)?;
    }
    Ok((essential_start.unwrap_or(run.world.time()), corrections))
}

fn screw(run: &mut Run, step: usize, call: &PrimitiveCall, nut: ObjectId, stud: ObjectId) -> Result<CoreResult, DemoError> {
    let n = shape_of_nut(run.scene, nut);
    let len = stud_length(run.scene, stud);
    let support = support_height(run, stud);
    let sp = run.world.object_pose(stud);
    let keep_yaw = yaw_of(&(sp.rotation.inverse() * run.world.object_pose(nut).rotation));
    let object_at = move |_: &World, z: f64, d: [f64; 2], _yaw: f64| {
        sp * Isometry3::from_parts(Translation3::new(d[0], d[1], z), UnitQuaternion::from_euler_angles(0.0, 0.0, keep_yaw))
    };
    let height = move |w: &World| (sp.inverse() * w.object_pose(nut)).translation.z;
    let (e0, corrections) =
        insert(run, step, call, &object_at, &height, len + 0.015, len, support + 0.0005, (SLOPPY_OFFSET.0, SLOPPY_OFFSET.1, false))?;
    // Twist the nut down.
    let hand = run.world.hand_pose()?;
    let angle = run.user.twist_turns * TAU * (1.0 + run.gauss(0.1));
    let d = run.dur(0.7 * angle / TAU + 0.3);
    let centre = sp * Point3::origin();
    let path = HandPath { from: hand, to: hand, route: Route::Twist { center: centre, angle }, t0: run.world.time(), duration: d };
    run.follow(&path, |_, _| false)?;
    run.world.release();
    let p = run.dur(0.25);
    run.hold(p)?;
    let e1 = run.world.time();
    let last = run.world.hand_pose()?;
    let d = run.dur(0.6);
    run.move_hesitant(up(&last, 0.06 + n.height), d)?;
    settle(run, nut)?;
    Ok(CoreResult { essential: [e0, e1], corrections })
}

fn unscrew(run: &mut Run, nut: ObjectId, stud: ObjectId) -> Result<CoreResult, DemoError> {
    let grip = run.grip_offset(nut);
    let np = run.world.object_pose(nut);
    let hand = Isometry3::from_parts(np.translation, UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_of(&np.rotation))) * grip;
    let d = run.dur(0.7);
    run.move_hesitant(hand, d)?;
    let p = run.dur(0.2);
    run.hold(p)?;
    run.world.grasp(nut, run.config.grasp)?;
    let e0 = run.world.time();
    let sp = run.world.object_pose(stud);
    let angle = -run.user.twist_turns * TAU * (1.0 + run.gauss(0.1));
    let d = run.dur(0.7 * angle.abs() / TAU + 0.3);
    let path =
        HandPath { from: hand, to: hand, route: Route::Twist { center: sp * Point3::origin(), angle }, t0: run.world.time(), duration: d };
    run.follow(&path, |_, _| false)?;
    // Pull it off along the axis until clear of the post.
    let len = stud_length(run.scene, stud);
    let nz = (sp.inverse() * run.world.object_pose(nut)).translation.z;
    let rise = len - nz + 0.02 + run.motion.random_range(0.0..0.015);
    let start = run.world.hand_pose()?;
    let speed = 0.03 / run.user.tempo;
    let d = (rise / speed).max(0.5);
    let path = HandPath { from: start, to: up(&start, rise), route: Route::Straight, t0: run.world.time(), duration: d };
    let mut cleared = None;
    run.follow(&path, |w, _| {
        if cleared.is_none() && (sp.inverse() * w.object_pose(nut)).translation.z > len + 0.001 {
            cleared = Some(w.time());
        }
        false
    })?;
    Ok(CoreResult { essential: [e0, cleared.unwrap_or(run.world.time())], corrections: 0 })
}

fn hang(run: &mut Run, step: usize, call: &PrimitiveCall, tire: ObjectId, hub: ObjectId) -> Result<CoreResult, DemoError> {
    let hp = run.world.object_pose(hub);
    let len = run.scene.get(hub).parts.first().map(|s| stud_length(run.scene, *s)).unwrap_or(0.045);
    let yaw = nearest_hole_yaw(run, tire, hub);
    let object_at = move |_: &World, z: f64, d: [f64; 2], dyaw: f64| {
        hp * Isometry3::from_parts(Translation3::new(d[0], d[1], z), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw + dyaw))
    };
    let height = move |w: &World| (hp.inverse() * w.object_pose(tire)).translation.z;
    let (e0, corrections) = insert(run, step, call, &object_at, &height, len + 0.012, len, 0.0005, (SLOPPY_YAW.0, SLOPPY_YAW.1, true))?;
    run.world.release();
    let p = run.dur(0.3);
    run.hold(p)?;
    let e1 = run.world.time();
    let last = run.world.hand_pose()?;
    let d = run.dur(0.6);
    run.move_hesitant(up(&last, 0.07), d)?;
    settle(run, tire)?;
    Ok(CoreResult { essential: [e0, e1], corrections })
}

fn unhang(run: &mut Run, tire: ObjectId, hub: ObjectId) -> Result<CoreResult, DemoError> {
    let grip = run.grip_offset(tire);
    let tp = run.world.object_pose(tire);
    let hand = Isometry3::from_parts(tp.translation, UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_of(&tp.rotation))) * grip;
    let d = run.dur(0.7);
    run.move_hesitant(hand, d)?;
    let p = run.dur(0.25);
    run.hold(p)?;
    run.world.grasp(tire, run.config.grasp)?;
    let e0 = run.world.time();
    let hp = run.world.object_pose(hub);
    let len = run.scene.get(hub).parts.first().map(|s| stud_length(run.scene, *s)).unwrap_or(0.045);
    let rise = len + 0.03 + run.motion.random_range(0.0..0.02);
    let speed = 0.04 / run.user.tempo;
    let start = run.world.hand_pose()?;
    let path =
        HandPath { from: start, to: up(&start, rise), route: Route::Straight, t0: run.world.time(), duration: (rise / speed).max(0.6) };
    let mut cleared = None;
    run.follow(&path, |w, _| {
        if cleared.is_none() && (hp.inverse() * w.object_pose(tire)).translation.z > len + 0.001 {
            cleared = Some(w.time());
        }
        false
    })?;
    Ok(CoreResult { essential: [e0, cleared.unwrap_or(run.world.time())], corrections: 0 })
}

/// Checks the primitive's success predicate.
fn verify(run: &Run, step: usize, call: &PrimitiveCall, corrections: u32) -> Result<(), DemoError> {
    let w = &run.world;
    let target = w.id(&call.target)?;
    let reference = w.id(&call.reference)?;
    let fail = |detail: String| Err(DemoError::PrimitiveFailed { step, call: call.clone(), corrections, detail });
    match call.primitive {
        Primitive::PickUpNut | Primitive::PickUpTire => {
            let held = w.held(target)?;
            let start_z = run.scene.get(target).pose.translation.z.min(w.object_pose(target).translation.z);
            let lifted = w.object_pose(target).translation.z - (w.object_pose(reference).translation.z + table_top(run.scene, reference));
            if !held.holds || lifted < 0.03 {
                return fail(format!(
                    "held {}, lifted {:.3} m above the table ({})",
                    held.holds,
                    lifted,
                    held.detail + &format!(" z0 {start_z:.3}")
                ));
            }
        }
        Primitive::PutDownNut | Primitive::PutDownTire => {
            let v = w.resting_on(target, reference)?;
            if !v.holds {
                return fail(format!("resting_on: {}", v.detail));
            }
        }
        Primitive::Screw => {
            let v = w.nut_seated(target, reference)?;
            if !v.holds || w.held_by_hand().is_some() {
                return fail(format!("nut_seated: {}", v.detail));
            }
        }
        Primitive::Hang => {
            let v = w.tire_hung(target, reference)?;
            if !v.holds || w.held_by_hand().is_some() {
                return fail(format!("tire_hung: {}", v.detail));
            }
        }
        Primitive::Unscrew | Primitive::Unhang => {
            let v = w.removed_from(target, reference)?;
            if !v.holds {
                return fail(format!("removed_from: {}", v.detail));
            }
        }
    }
    Ok(())
}

fn table_top(scene: &Scene, table: ObjectId) -> f64 {
    match scene.get(table).shape {
        ShapeSpec::Box { size, .. } => size[2],
        _ => 0.0,
    }
}
