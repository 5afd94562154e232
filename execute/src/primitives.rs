//! The primitives executed by the youBot: pick-ups and put-downs of a nut or the wheel with the
//! heights learned from their demonstrations (the hand's approach onto the object, the lift,
//! the descent, the release and the retreat; [`Handling`]), a put-down into its learned goal
//! region (`LearnedHandling::goal`); Screw, Unscrew, Hang and Unhang
//! along the object path that CBiRRT plans with the learned TSR chain in the believed scene,
//! taken and let go with their demonstrations' approach and retreat. The gripper comes down
//! onto an object and leaves it straight along the vertical, since its open fingers straddle
//! the object from above (the gripper's geometry). Each returns the predicate's verdict after a
//! settling time, or a classified failure.

use crate::belief::Belief;
use crate::collision::RobotChecker;
use crate::drive::{gripper, reference, set_opening, track_arm, transition};
use crate::feasibility::{SceneFeasibility, feasibility};
use crate::grasp::{close_on, heading, knob_grasps, nut_grasps, raised};
use crate::handling::{Handling, LearnedHandling};
use crate::opening::{FreeOpenings, OPENING_STEP};
use crate::passage::{Passage, clear_height};
use crate::planning::{CBIRRT_STEP, ROTATION_WEIGHT, space_for};
use crate::reach::{JointPath, PATH_CHECK_EVERY, densify, line, place_base, solve_path};
use crate::skill::FREE_MARGIN;
use crate::verdict::{Failure, FailureClass, PrimitiveResult};
use nalgebra::{Isometry3, Translation3, Vector3};
use slhap_learning::plan::{BridgeParams, PlannerParams, Variant as PlanVariant, plan_variant};
use slhap_learning::tsr::{LearnedTsr, Tsr};
use slhap_sim::ObjectId;
use slhap_sim::World;
use slhap_sim::perception::{Perception, PerceptionParams};
use slhap_sim::predicates::PICKED_LIFT;
use slhap_sim::task::{Primitive, PrimitiveCall};
use std::collections::BTreeMap;

/// Settling time after a primitive, before its predicate is checked (s).
pub const SETTLE: f64 = 0.5;
/// Longest wait after [`SETTLE`] for the object to come to rest (s): the demonstrator's own
/// check lets a released part settle up to 1 s more, and a verdict taken while it still moves
/// judges an instant of its motion rather than where the physics leaves it.
pub const REST_WAIT: f64 = 1.0;
/// Object paths planned for an insertion before its failure to be reachable is final.
pub const PLAN_ATTEMPTS: usize = 3;
/// Wall-clock limit of one CBiRRT object path (s).
pub const OBJECT_TIME_LIMIT: f64 = 30.0;
/// Iteration budget of one CBiRRT object path.
pub const OBJECT_ITERATIONS: usize = 5000;

/// A world being executed in, with what the gripper holds.
pub struct Execution {
    /// The physics.
    pub world: World,
    /// The held object and its pose in the fingertip frame.
    pub held: Option<(ObjectId, Isometry3<f64>)>,
    /// Seed of the planners; each planning call advances a counter.
    pub seed: u64,
    calls: u64,
    planning: f64,
    /// The joint path a grasp was placed with, after its descent (arm joints, times from its
    /// start): the way out if the path re-solved for the measured grasp is not reachable.
    placed_rest: Option<(Vec<[f64; 5]>, Vec<f64>)>,
    /// What the robot sees of the objects (exact unless set with `with_perception`).
    pub perception: Perception,
    /// Where the robot believes the objects are, perceived at the start of each primitive: the
    /// world its planners and collision checks work in.
    pub belief: Belief,
    /// The last estimate of each object's pose, for an object occluded when looked at again.
    memory: BTreeMap<ObjectId, Isometry3<f64>>,
}

/// Looks averaged into one estimate of an object's pose: a quarter of a second of a 100 Hz
/// tracker while the robot holds still. Five looks left a nut's and a stud's noise at 0.45 mm
/// each, and on planner seed 5 two of ten Screws jammed on the stud's tip.
pub const LOOKS: usize = 25;
/// Rounds of [`LOOKS`] looks before an unseen object fails the primitive; the robot waits
/// [`LOOK_WAIT`] between rounds.
pub const LOOK_ROUNDS: usize = 3;
/// See [`LOOK_ROUNDS`] (s).
pub const LOOK_WAIT: f64 = 0.3;

/// What a primitive's motion measured, for its result.
struct Outcome {
    holds: bool,
    predicate: String,
    detail: String,
    errors: Option<(f64, f64)>,
}

impl Execution {
    /// Starts executing in `world` with planner seed `seed`.
    pub fn new(mut world: World, seed: u64) -> Result<Execution, Failure> {
        crate::grasp::set_grip(&mut world)?;
        let perception =
            Perception::new(PerceptionParams::exact(), seed).map_err(|e| Failure::new(FailureClass::Occluded, e.to_string()))?;
        Ok(Execution {
            world,
            held: None,
            seed,
            calls: 0,
            planning: 0.0,
            placed_rest: None,
            perception,
            belief: Belief::exact(),
            memory: BTreeMap::new(),
        })
    }

    /// This execution deciding from `perception` instead of exact poses.
    pub fn with_perception(mut self, perception: Perception) -> Self {
        self.perception = perception;
        self
    }

    /// The pose of `object` as the robot perceives it: the mean of [`LOOKS`] looks, looking
    /// again after [`LOOK_WAIT`] up to [`LOOK_ROUNDS`] times while every look is occluded.
    pub fn seen(&mut self, object: ObjectId) -> Result<Isometry3<f64>, Failure> {
        for round in 0..LOOK_ROUNDS {
            if let Some(p) = self.perception.estimate(&self.world, object, LOOKS) {
                self.memory.insert(object, p);
                return Ok(p);
            }
            if round + 1 < LOOK_ROUNDS {
                self.world.step_for(LOOK_WAIT);
            }
        }
        let name = &self.world.scene().get(object).name;
        Err(Failure::new(FailureClass::Occluded, format!("`{name}` not seen in {} looks", LOOKS * LOOK_ROUNDS)))
    }

    /// Looks at every rigid body but the floor and the held object and believes it where it is
    /// seen ([`LOOKS`] looks), or where it was last seen if it is occluded now; one never seen
    /// is looked at as [`Execution::seen`] does. Exact perception believes the physics.
    pub fn believe(&mut self) -> Result<(), Failure> {
        if self.perception.params == PerceptionParams::exact() {
            self.belief = Belief::exact();
            return Ok(());
        }
        let held = self.world.held_by_youbot();
        let mut seen = BTreeMap::new();
        let roots: Vec<ObjectId> = (self.world.scene().objects.iter().enumerate())
            .filter(|(i, o)| o.parent.is_none() && o.kind != slhap_sim::ObjectKind::Floor && held != Some(ObjectId(*i)))
            .map(|(i, _)| ObjectId(i))
            .collect();
        for id in roots {
            let pose = match self.perception.estimate(&self.world, id, LOOKS) {
                Some(p) => p,
                None => match self.memory.get(&id) {
                    Some(p) => *p,
                    None => self.seen(id)?,
                },
            };
            self.memory.insert(id, pose);
            seen.insert(id, pose);
        }
        self.belief = Belief::from_seen(&self.world, &seen);
        Ok(())
    }

    /// Where `object` is believed to be since [`Execution::believe`] (for the reference of a
    /// primitive, so that its chain and the scene it is planned in agree), else as seen now.
    fn believed(&mut self, object: ObjectId) -> Result<Isometry3<f64>, Failure> {
        match self.belief.pose(object) {
            Some(p) => Ok(p),
            None => self.seen(object),
        }
    }

    /// `object` as seen now, pushed out of what it is in in the believed scene if that takes at
    /// most [`MAX_START_PUSH`] (else as seen): a nut resting on the hung wheel, each seen with
    /// its own error, is seen a fraction of a millimetre into it, and the grasp would be planned
    /// that much low.
    fn seen_resting(&mut self, object: ObjectId) -> Result<Isometry3<f64>, Failure> {
        let pose = self.seen(object)?;
        if self.belief.is_exact() {
            return Ok(pose);
        }
        Ok(free_start(&self.world, &self.believed_feasibility(object)?, &pose, "the seen pose").unwrap_or(pose))
    }

    /// The moving `object` against the scene without the robot, as the robot believes it.
    fn believed_feasibility(&self, object: ObjectId) -> Result<SceneFeasibility, Failure> {
        feasibility(&self.world, object)
            .map(|f| SceneFeasibility { scene: self.belief.apply(f.scene) })
            .map_err(|e| Failure::new(FailureClass::PlanningTimeOut, format!("{e:#}")))
    }

    fn next_seed(&mut self) -> u64 {
        self.calls += 1;
        slhap_sim::seed::sequence(self.seed, self.calls)
    }

    /// The robot, with the held object, against the scene.
    fn checker(&self) -> Result<RobotChecker, Failure> {
        RobotChecker::new(&self.world, &[], self.held)
            .map(|c| c.believing(&self.belief))
            .map_err(|e| Failure::new(FailureClass::Ik, format!("{e:#}")))
    }

    /// The robot's links against the scene without `object` (the one a path handles).
    fn links_checker(&self, object: ObjectId) -> Result<RobotChecker, Failure> {
        RobotChecker::new(&self.world, &[object], None)
            .map(|c| c.believing(&self.belief))
            .map_err(|e| Failure::new(FailureClass::Ik, format!("{e:#}")))
    }

    fn model(&self) -> Result<&slhap_sim::robot::YoubotModel, Failure> {
        Ok(&self.world.youbot().ok_or_else(|| Failure::new(FailureClass::Contact, "no youBot"))?.model)
    }

    /// Carries the held `object` (grasp transform `grasp`) along `objects`: places the base,
    /// moves there without collision and tracks the gripper path; with `spin_free` (a nut) its
    /// turn about its axis is free, and with `turns` fixed turns of it are tried too where the
    /// IK's own choice fails.
    fn run_object_path(
        &mut self,
        object: ObjectId,
        objects: &[Isometry3<f64>],
        grasp: &Isometry3<f64>,
        spin_free: bool,
        turns: bool,
    ) -> Result<JointPath, Failure> {
        let path = self.place_object_path(object, objects, grasp, spin_free, turns)?;
        self.run_placed(&path)?;
        Ok(path)
    }

    /// Moves to the start of a placed path without collision and tracks it.
    fn run_placed(&mut self, path: &JointPath) -> Result<(), Failure> {
        let checker = self.checker()?;
        let seed = self.next_seed();
        self.planning += transition(&mut self.world, &checker, &path.config(0), seed)?;
        track_arm(&mut self.world, &path.arm, &path.times)
    }

    /// The joint path that carries the held `object` along `objects` (see
    /// [`Self::run_object_path`]), without moving: an error here leaves the robot where it is.
    fn place_object_path(
        &mut self,
        object: ObjectId,
        objects: &[Isometry3<f64>],
        grasp: &Isometry3<f64>,
        spin_free: bool,
        turns: bool,
    ) -> Result<JointPath, Failure> {
        let tips: Vec<Isometry3<f64>> = objects.iter().map(|o| o * grasp.inverse()).collect();
        let t = std::time::Instant::now();
        let checker = self.checker()?;
        let along = self
            .links_checker(object)?
            .with_held_against_base(&self.world, (object, *grasp))
            .map_err(|e| Failure::new(FailureClass::Ik, format!("{e:#}")))?;
        let model = self.model()?;
        let now = reference(&self.world)?;
        // The fingers must open off the nut where this path leaves it (to let go, and to grasp
        // it again there): from where they hold it now, out to whatever the believed scene puts
        // beyond them, the object itself aside.
        let closed = self.finger_positions()?.into_iter().fold(0.0, f64::max);
        let widest = model.finger_limits[0].1;
        let reopen = |tip: &Isometry3<f64>| FreeOpenings::opening_from(&along, std::slice::from_ref(tip), closed, widest);
        let mut placed = place_base(model, &checker, &along, &tips, if spin_free { 0 } else { usize::MAX }, &now);
        if let (true, Ok(p)) = (spin_free, &placed) {
            // The IK's own turn must leave that room.
            let end = p.config(p.arm.len() - 1);
            let tip = model.tip_pose(&end.base, &end.arm);
            if reopen(&tip).is_none() {
                let hit = along.hand_collision_open(&tip, closed + OPENING_STEP).unwrap_or_default();
                placed = Err(Failure::new(FailureClass::Ik, format!("the fingers could not open off the nut at the path's end ({hit})")));
            }
        }
        if spin_free && turns && placed.is_err() {
            // A nut that turns freely: the IK's own choice of the turn about the axis can put a
            // finger into something beside the stud (a hung wheel's ring is 2-6 mm from the
            // fingers when they close across the radius); try the whole orientation at fixed
            // turns of the nut about its axis instead, those with the most room first.
            let spins = free_spins(&along, objects, grasp, |tip| reopen(tip).map_or(0.0, |r| r.width()));
            for phi in spins {
                let r = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), phi);
                let turned: Vec<Isometry3<f64>> =
                    objects.iter().map(|o| Isometry3::from_parts(o.translation, o.rotation * r) * grasp.inverse()).collect();
                match place_base(model, &checker, &along, &turned, usize::MAX, &now) {
                    Ok(p) => {
                        placed = Ok(p);
                        break;
                    }
                    Err(e) => placed = Err(e),
                }
            }
        }
        self.planning += t.elapsed().as_secs_f64();
        placed
    }

    /// Tracks `tips` from where the arm is, with the base held.
    fn continue_path(&mut self, tips: &[Isometry3<f64>]) -> Result<JointPath, Failure> {
        let t = std::time::Instant::now();
        let now = reference(&self.world)?;
        let path = solve_path(self.model()?, tips, &now.base, &[now.arm], 0).ok_or_else(|| {
            Failure::new(FailureClass::Ik, format!("the {}-pose gripper path is not reachable from the base", tips.len()))
        })?;
        self.planning += t.elapsed().as_secs_f64();
        track_arm(&mut self.world, &path.arm, &path.times)?;
        Ok(path)
    }

    /// Tracks `tips` from where the arm is ([`Execution::continue_path`]); if that is out of
    /// reach, the path placed with the grasp's descent instead: the measured grasp differs from
    /// the intended one by a fraction of a millimetre, and the placed path is reachable.
    fn continue_or_placed(&mut self, tips: &[Isometry3<f64>]) -> Result<(), Failure> {
        match (self.continue_path(tips), self.placed_rest.take()) {
            (Ok(_), _) => Ok(()),
            (Err(e), Some((arm, times))) if e.class == FailureClass::Ik => track_arm(&mut self.world, &arm, &times),
            (Err(e), _) => Err(e),
        }
    }

    /// The grasp transform of `object` measured now (the object's pose in the fingertip frame),
    /// for a primitive (`what`) that starts with it in the gripper: measured at the start of each
    /// primitive, since a held object settles in the hold's springs while the robot moves.
    fn held_grasp(&mut self, object: ObjectId, what: &str) -> Result<Isometry3<f64>, Failure> {
        match self.held {
            Some((o, _)) if o == object && self.world.held_by_youbot() == Some(object) => {
                let g = self.measured_grasp(object)?;
                self.held = Some((object, g));
                Ok(g)
            }
            _ => Err(Failure::new(FailureClass::Grasp, format!("{what} starts without the object in the gripper"))),
        }
    }

    /// The grasp transform of `object` in the fingers as the robot knows it: the fingertip from
    /// the joints, the object as it is seen, but for its place along the fingers' closing axis
    /// (the tip's y), which is the fingers' mean: both fingers touch the object's flats or its
    /// knob, each symmetric about the object's axis (the gripper's geometry, not the task's).
    fn measured_grasp(&mut self, object: ObjectId) -> Result<Isometry3<f64>, Failure> {
        let mut g = self.world.youbot_tip_pose()?.inverse() * self.seen(object)?;
        let fingers = self.finger_positions()?;
        g.translation.vector.y = (fingers[0] - fingers[1]) / 2.0;
        Ok(g)
    }

    /// The fingertip pose the controllers aim at now.
    fn commanded_tip(&self) -> Result<Isometry3<f64>, Failure> {
        let c = reference(&self.world)?;
        Ok(self.model()?.tip_pose(&c.base, &c.arm))
    }

    /// Where the two fingers stand now (m from the palm's centre), as their joints measure it.
    fn finger_positions(&self) -> Result<[f64; 2], Failure> {
        self.world.youbot().map(|b| b.state().fingers).ok_or_else(|| Failure::new(FailureClass::Contact, "no youBot"))
    }

    /// Lets the world run [`SETTLE`], then until `object` is at rest, at most [`REST_WAIT`] more.
    fn settle(&mut self, object: ObjectId) {
        self.world.step_for(SETTLE);
        let end = self.world.time() + REST_WAIT;
        while !self.world.is_at_rest(object) && self.world.time() < end {
            self.world.step();
        }
    }

    /// Opens the gripper and retreats straight up by `by`, or by the fractions of it in
    /// [`REACH_LADDER`] where the arm, at the edge of its reach, cannot go that far from where
    /// the base stands: the transition to the next primitive plans from wherever the retreat ends.
    /// Returns the height it went.
    fn release_and_retreat(&mut self, by: f64) -> Result<f64, Failure> {
        gripper(&mut self.world, false)?;
        self.held = None;
        let tip = self.commanded_tip()?;
        self.reaching(&REACH_LADDER, |me, f| me.continue_path(&line(&tip, &raised(&tip, by * f))).map(|_| by * f)).map(|(h, _)| h)
    }

    /// Runs `attempt` with each fraction of [`REACH_LADDER`] in turn until one is not out of
    /// the arm's reach (an IK failure); returns its result and the fraction it took.
    fn reaching<T>(&mut self, ladder: &[f64], mut attempt: impl FnMut(&mut Self, f64) -> Result<T, Failure>) -> Result<(T, f64), Failure> {
        let mut last = None;
        for &f in ladder {
            match attempt(self, f) {
                Err(e) if e.class == FailureClass::Ik => last = Some(e),
                r => return r.map(|t| (t, f)),
            }
        }
        Err(last.unwrap_or_else(|| Failure::new(FailureClass::Ik, "nothing to reach")))
    }

    /// Descends on `object` from `approach` above (fingers open) and closes on it: a nut on a
    /// pair of its flats, its turn about its axis free; the wheel by its knob, its whole
    /// orientation kept (its holes go over the studs). The fingertip poses of `after` (built from
    /// the intended grasp) are solved with the descent so the base does not move between them.
    /// Returns the grasp transform measured after closing.
    fn grasp(
        &mut self,
        object: ObjectId,
        approach: f64,
        after: impl Fn(&Isometry3<f64>) -> Vec<Isometry3<f64>>,
    ) -> Result<Isometry3<f64>, Failure> {
        let knob = match &self.world.scene().get(object).shape {
            slhap_sim::scene::ShapeSpec::Nut(_) => None,
            slhap_sim::scene::ShapeSpec::Tire(t) => Some(t.clone()),
            _ => return Err(Failure::new(FailureClass::Grasp, "neither a nut nor a wheel")),
        };
        self.grasp_retrying(approach, |me| {
            let pose = me.seen_resting(object)?;
            let current = heading(&me.commanded_tip()?);
            let grasps = match &knob {
                None => nut_grasps(&pose, current),
                Some(t) => knob_grasps(&pose, t, current),
            };
            me.grasp_object(object, &pose, grasps, knob.is_none(), approach, &after)
        })
    }

    /// Runs `grasp`; if the fingers closed on nothing or not on the object, opens them,
    /// retreats `approach` straight up and runs it once more (from the object's pose then).
    fn grasp_retrying(
        &mut self,
        approach: f64,
        grasp: impl Fn(&mut Self) -> Result<Isometry3<f64>, Failure>,
    ) -> Result<Isometry3<f64>, Failure> {
        match grasp(self) {
            Err(e) if e.class == FailureClass::Grasp => {
                self.release_and_retreat(approach)?;
                grasp(self).map_err(|again| Failure::new(again.class, format!("{}; before that, {}", again.message, e.message)))
            }
            r => r,
        }
    }

    /// Grasps `object`, perceived at `pose`, with the first of `grasps` the arm reaches.
    fn grasp_object(
        &mut self,
        object: ObjectId,
        pose: &Isometry3<f64>,
        grasps: Vec<Isometry3<f64>>,
        spin_free: bool,
        approach: f64,
        after: impl Fn(&Isometry3<f64>) -> Vec<Isometry3<f64>>,
    ) -> Result<Isometry3<f64>, Failure> {
        let pose = *pose;
        let mut checker = self.checker()?;
        let widest = self.model()?.finger_limits[0].1;
        // The object leaves with the gripper along `after`: checked against the robot's base.
        let mut along = self
            .links_checker(object)?
            .with_held_against_base(&self.world, (object, Isometry3::identity()))
            .map_err(|e| Failure::new(FailureClass::Ik, format!("{e:#}")))?;
        let mut last = None;
        for g in grasps {
            let grasp = g.inverse() * pose;
            along.set_held_grasp(grasp);
            let mut tips = line(&raised(&g, approach), &g);
            // The fingers open as wide as the believed scene leaves room for on the way down,
            // the object included (a wheel's ring can stand 2 mm beyond the fingers closed on a
            // nut); where no opening is free the hand alone collides: no base pose or arm shape
            // helps.
            let checked: Vec<Isometry3<f64>> = tips.iter().step_by(PATH_CHECK_EVERY).chain(tips.last()).copied().collect();
            let Some(run) = FreeOpenings::outermost(&checker, &checked, 0.0, widest) else {
                let hit = checked.iter().rev().find_map(|t| checker.hand_collision_open(t, widest)).unwrap_or_default();
                last = Some(Failure::new(FailureClass::Ik, format!("the grasp's descent collides at every finger opening ({hit})")));
                continue;
            };
            let opening = run.chosen();
            checker.set_fingers(opening);
            along.set_fingers(opening);
            let descent = tips.len();
            tips.extend(after(&grasp));
            let t = std::time::Instant::now();
            let free_from = if spin_free { descent } else { usize::MAX };
            let placed = place_base(self.model()?, &checker, &along, &tips, free_from, &reference(&self.world)?);
            self.planning += t.elapsed().as_secs_f64();
            match placed {
                Ok(path) => {
                    set_opening(&mut self.world, opening)?;
                    let seed = self.next_seed();
                    self.planning += transition(&mut self.world, &checker, &path.config(0), seed)?;
                    track_arm(&mut self.world, &path.arm[..descent], &path.times[..descent])?;
                    let t0 = path.times[descent - 1];
                    self.placed_rest = Some((path.arm[descent - 1..].to_vec(), path.times[descent - 1..].iter().map(|t| t - t0).collect()));
                    self.world.step_for(0.2);
                    close_on(&mut self.world, object)?;
                    let measured = self.measured_grasp(object)?;
                    self.held = Some((object, measured));
                    return Ok(measured);
                }
                Err(e) => last = Some(e),
            }
        }
        Err(last.unwrap_or_else(|| Failure::new(FailureClass::Ik, "no grasp")))
    }

    /// Plans the object path of `learned` (mapped into this world) from its start to its goal
    /// with CBiRRT (pose and guiding TSRs) against `feas`, the live scene without the robot.
    fn object_path(&mut self, feas: &SceneFeasibility, learned: &LearnedTsr) -> Result<Vec<Isometry3<f64>>, Failure> {
        let t = std::time::Instant::now();
        let space = space_for(&learned.start, &learned.goal, ROTATION_WEIGHT)
            .map_err(|e| Failure::new(FailureClass::PlanningTimeOut, format!("{e:#}")))?;
        let mut params = PlannerParams { max_iterations: OBJECT_ITERATIONS, ..PlannerParams::default() };
        params.extend.step = CBIRRT_STEP;
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs_f64(OBJECT_TIME_LIMIT);
        let stop = || std::time::Instant::now() >= deadline;
        let seed = self.next_seed();
        let out = plan_variant(PlanVariant::PoseAndGuiding, &space, feas, learned, &params, &BridgeParams::default(), &stop, seed)
            .map_err(|e| Failure::new(FailureClass::PlanningTimeOut, format!("CBiRRT: {e}")));
        self.planning += t.elapsed().as_secs_f64();
        match out?.path {
            Some(p) if !p.is_empty() => Ok(p),
            _ => Err(Failure::new(FailureClass::PlanningTimeOut, "CBiRRT found no object path within its budget")),
        }
    }

    /// The chain `mapped` (mapped onto the believed reference), raised out along its learned
    /// passage as far as its seated end (an insertion's goal, a removal's start; `inserting`) is
    /// in something that was not there in the demonstration (`feas`: the moving object against
    /// the believed world): a nut screwed on where the demonstrated nut went onto a bare stud
    /// seats on the hung wheel, 1–30 mm higher, and is taken off from there.
    fn seated_on(feas: &SceneFeasibility, mapped: &LearnedTsr, passage: Option<&Passage>, inserting: bool) -> Result<LearnedTsr, Failure> {
        use slhap_learning::tsr::feasibility::Feasibility as _;
        let (seated, what) = if inserting { (&mapped.goal, "goal") } else { (&mapped.start, "start") };
        if feas.pose_free(seated) {
            return Ok(mapped.clone());
        }
        let p = passage.ok_or_else(|| {
            Failure::new(
                FailureClass::PlanningTimeOut,
                format!("the learned {what} is in collision, and its chain has no passage to raise it along"),
            )
        })?;
        let raised = |d: f64| Isometry3::from_parts(Translation3::from(p.out.into_inner() * d), nalgebra::UnitQuaternion::identity());
        (1..=SEAT_STEPS)
            .map(|k| k as f64 * SEAT_STEP)
            .find(|d| feas.pose_free(&(raised(*d) * seated)))
            .map(|d| mapped.transformed(&raised(d + SEAT_STEP)))
            .ok_or_else(|| {
                Failure::new(FailureClass::PlanningTimeOut, format!("the learned {what} is in collision, and stays so raised 30 mm"))
            })
    }

    /// Executes `call` (`learned` is its TSR chain in the reference's frame for Screw, Unscrew,
    /// Hang and Unhang; `place` the pose a put-down puts the object at) and checks its predicate.
    pub fn run(
        &mut self,
        call: &PrimitiveCall,
        learned: Option<&LearnedTsr>,
        handling: Option<&LearnedHandling>,
        start: Option<&Isometry3<f64>>,
    ) -> PrimitiveResult {
        let t0 = self.world.time();
        self.planning = 0.0;
        self.placed_rest = None;
        let out = self.believe().and_then(|()| self.run_inner(call, learned, handling, start));
        let sim_seconds = self.world.time() - t0;
        let (success, predicate, detail, failure, errors) = match out {
            Ok(o) => (o.holds, o.predicate, o.detail, if o.holds { None } else { Some(FailureClass::Contact) }, o.errors),
            Err(f) => (false, predicate_name(call), f.message, Some(f.class), None),
        };
        PrimitiveResult {
            call: call.to_string(),
            primitive: call.primitive.name().to_string(),
            success,
            predicate,
            detail,
            failure,
            position_error_mm: errors.map(|e| e.0 * 1e3),
            axis_error_deg: errors.map(|e| e.1.to_degrees()),
            planning_seconds: self.planning,
            sim_seconds,
        }
    }

    fn run_inner(
        &mut self,
        call: &PrimitiveCall,
        learned: Option<&LearnedTsr>,
        learned_handling: Option<&LearnedHandling>,
        start: Option<&Isometry3<f64>>,
    ) -> Result<Outcome, Failure> {
        let object = self.world.id(&call.target)?;
        let reference = self.world.id(&call.reference)?;
        let handling = learned_handling.map(|h| &h.chosen);
        match call.primitive {
            Primitive::PickUpNut | Primitive::PickUpTire => {
                let approach = learned_height(handling, call, "approach", |h| h.approach)?;
                let lift_by = learned_height(handling, call, "lift", |h| h.lift)?;
                // The verdict's lift is measured from the true start.
                let start = self.world.object_pose(object);
                // The base is placed for the descent and the lift the postcondition asks
                // (`picked`) with the hold's margin; the rest of the learned lift goes from there
                // as far as the arm reaches.
                let floor_lift = PICKED_LIFT + LIFT_MARGIN;
                let seen = self.seen(object)?;
                let floor = move |grasp: &Isometry3<f64>| {
                    let g = seen * grasp.inverse();
                    line(&g, &raised(&g, floor_lift))
                };
                let (_, fa) = self.reaching(&REACH_LADDER, |me, f| me.grasp(object, approach * f, floor))?;
                let tip = self.commanded_tip()?;
                self.continue_or_placed(&line(&tip, &raised(&tip, floor_lift)))?;
                let tip = self.commanded_tip()?;
                let rest = (lift_by - floor_lift).max(0.0);
                let higher = self.reaching(&REACH_LADDER, |me, f| me.continue_path(&line(&tip, &raised(&tip, rest * f))).map(|_| rest * f));
                let lifted_by = floor_lift
                    + match higher {
                        Ok((h, _)) => h,
                        Err(e) if e.class == FailureClass::Ik => 0.0,
                        Err(e) => return Err(e),
                    };
                self.settle(object);
                let now = self.world.object_pose(object);
                let lifted = now.translation.z - start.translation.z;
                let held = self.world.held(object)?;
                let want = raised(&start, lifted_by);
                Ok(Outcome {
                    holds: held.holds && lifted >= PICKED_LIFT,
                    predicate: predicate_name(call),
                    detail: format!(
                        "lifted {:.1} mm, {} (approach {:.1} mm, {:.0} % of the learned; lift {:.1} mm of the learned {:.1})",
                        lifted * 1e3,
                        held.detail,
                        approach * fa * 1e3,
                        fa * 100.0,
                        lifted_by * 1e3,
                        lift_by * 1e3
                    ),
                    errors: Some(errors(&now, &want)),
                })
            }
            Primitive::Screw | Primitive::Unscrew | Primitive::Hang | Primitive::Unhang => {
                let learned = learned.ok_or_else(|| Failure::new(FailureClass::PlanningTimeOut, "no learned TSR"))?;
                let is_nut = matches!(call.primitive, Primitive::Screw | Primitive::Unscrew);
                let inserting = matches!(call.primitive, Primitive::Screw | Primitive::Hang);
                // One frozen scene for the object serves the seat search and the planner.
                let t = std::time::Instant::now();
                let feas = self.believed_feasibility(object)?;
                self.planning += t.elapsed().as_secs_f64();
                let at = self.believed(reference)?;
                let mapped = learned.transformed(&at);
                let passage = Passage::of(&mapped, inserting);
                let mut l = Self::seated_on(&feas, &mapped, passage.as_ref(), inserting)?;
                l.start = free_start(&self.world, &feas, &l.start, "the learned start")?;
                // A removal whose demonstration ends in its passage goes on out along its axis
                // until the nut has room, as learning tells room, in the believed scene.
                let clear = match &passage {
                    Some(p) if is_nut && !inserting && !p.open => {
                        let seed = self.next_seed();
                        let h = clear_height(&feas, p, &p.mouth, seed).ok_or_else(|| {
                            Failure::new(
                                FailureClass::PlanningTimeOut,
                                "the learned removal ends in its passage, with no room within 10 cm",
                            )
                        })?;
                        Some(p.length() + h)
                    }
                    _ => None,
                };
                // A nut's free part along the axis is FREE_MARGIN long, or the fraction `f` of it
                // where the arm cannot follow all of it from one base pose: the base then moves
                // between that part and the transition that reaches it (seed 000 sec. 6's "move
                // the base between segments"), as a 5-joint arm pointing down reaches less the
                // higher the hand. A wheel's path has no such part (see REACH_TOP).
                let dense_path = |planned: &[Isometry3<f64>], f: f64| match &passage {
                    Some(p) if is_nut => densify(&along_axis(planned, p, clear, inserting, FREE_MARGIN * f)),
                    _ => densify(planned),
                };
                let ladder: &[f64] = if is_nut { &REACH_LADDER } else { &REACH_LADDER[..1] };
                // A nut's path starts at the demonstrated pose above the stud; a wheel's top
                // part is left to the transition (see [`REACH_TOP`]).
                let cut = |dense: &[Isometry3<f64>], grasp: &Isometry3<f64>| -> Vec<Isometry3<f64>> {
                    if is_nut { dense.to_vec() } else { within_reach(dense, grasp).to_vec() }
                };
                let (end, used);
                if inserting {
                    // CBiRRT is randomised: a path the arm cannot follow from any base pose is
                    // planned again (the robot has not moved yet), up to PLAN_ATTEMPTS times.
                    let grasp = self.held_grasp(object, call.primitive.name())?;
                    let mut attempt = 0;
                    let ((objects, path), f) = loop {
                        attempt += 1;
                        let planned = self.object_path(&feas, &l)?;
                        let placed = self.reaching(ladder, |me, f| {
                            let objects = cut(&dense_path(&planned, f), &grasp);
                            me.place_object_path(object, &objects, &grasp, is_nut, is_nut).map(|p| (objects, p))
                        });
                        match placed {
                            Ok(r) => break r,
                            Err(e) if e.class == FailureClass::Ik && attempt < PLAN_ATTEMPTS => continue,
                            Err(e) => return Err(e),
                        }
                    };
                    end = objects.last().copied();
                    self.run_placed(&path)?;
                    let learned = learned_height(handling, call, "retreat", |h| h.retreat)?;
                    let gone = self.release_and_retreat(learned)?;
                    used = format!("{}retreat {:.1} mm of the learned {:.1}", free_part(is_nut, f), gone * 1e3, learned * 1e3);
                } else {
                    let approach = learned_height(handling, call, "approach", |h| h.approach)?;
                    let planned = self.object_path(&feas, &l)?;
                    let after = |dense: &[Isometry3<f64>], grasp: &Isometry3<f64>| {
                        cut(dense, grasp).iter().map(|o| o * grasp.inverse()).collect::<Vec<_>>()
                    };
                    // The approach and the free part beyond the passage shrink together; the
                    // path is densified once per fraction, not once per grasp tried.
                    let ((grasp, dense), f) = self.reaching(&REACH_LADDER, |me, f| {
                        let dense = dense_path(&planned, f);
                        me.grasp(object, approach * f, |g: &Isometry3<f64>| after(&dense, g)).map(|g| (g, dense))
                    })?;
                    used = format!("{}approach {:.1} mm of the learned {:.1}", free_part(is_nut, f), approach * f * 1e3, approach * 1e3);
                    let objects = cut(&dense, &grasp);
                    end = objects.last().copied();
                    let mut tips = vec![self.commanded_tip()?];
                    tips.extend(objects.iter().map(|o| o * grasp.inverse()));
                    self.continue_or_placed(&densify(&tips))?;
                }
                self.settle(object);
                let now = self.world.object_pose(object);
                let (on, word) = if is_nut {
                    (self.world.nut_seated(object, reference)?, "seated")
                } else {
                    (self.world.tire_hung(object, reference)?, "hung")
                };
                let (holds, detail) = if inserting {
                    (on.holds, on.detail)
                } else {
                    // Removed means held and clear of the stud tips, as the demonstrator is judged.
                    let off = self.world.removed_from(object, reference)?;
                    (!on.holds && off.holds, format!("{word}: {}; {}", on.detail, off.detail))
                };
                let end = end.unwrap_or(l.goal);
                Ok(Outcome {
                    holds,
                    predicate: predicate_name(call),
                    detail: format!("{detail} ({used})"),
                    errors: Some(errors(&now, &end)),
                })
            }
            Primitive::PutDownNut | Primitive::PutDownTire => {
                // Where the demonstrator put such objects down, relative to the perceived
                // support: of the learned goal region, the pose nearest to where the object was
                // seen at the start (the demonstrator, too, puts it back where it was if free).
                let region = learned_handling.and_then(|h| h.goal.as_ref()).ok_or_else(|| {
                    Failure::new(
                        FailureClass::Ik,
                        format!("no goal region was learned for {} (no demonstration of it was identified)", call.primitive.name()),
                    )
                })?;
                let start = start.copied().ok_or_else(|| Failure::new(FailureClass::Ik, "the object was not seen at the start"))?;
                let region = region.transformed(&self.believed(reference)?);
                let release = learned_height(handling, call, "release", |h| h.release)?;
                // Where the object is let go, pushed out of the believed support if perception
                // puts it a little in (the demonstrated release is within a millimetre of it);
                // where something else stands there, the nearest free pose of the region.
                let (place, at) = free_place(&self.world, &self.believed_feasibility(object)?, &region, &start, release)?;
                let moved = (place.translation.vector - start.translation.vector).norm();
                let grasp = self.held_grasp(object, call.primitive.name())?;
                let descent = learned_height(handling, call, "descent", |h| h.descent)?;
                let retreat = learned_height(handling, call, "retreat", |h| h.retreat)?;
                let nut = call.primitive == Primitive::PutDownNut;
                // Each share of the descent with the IK's own turn of a nut first (a failure to
                // place the base costs seconds), then with fixed turns.
                let down = |f: f64| line(&raised(&at, descent * f), &at);
                let (_, f) = match self.reaching(&REACH_LADDER, |me, f| me.run_object_path(object, &down(f), &grasp, nut, false)) {
                    Err(e) if e.class == FailureClass::Ik && nut => {
                        self.reaching(&REACH_LADDER, |me, f| me.run_object_path(object, &down(f), &grasp, nut, true))?
                    }
                    r => r?,
                };
                let gone = self.release_and_retreat(retreat)?;
                let above = (at.translation.vector - place.translation.vector).norm();
                self.settle(object);
                let now = self.world.object_pose(object);
                let resting = self.world.resting_on(object, reference)?;
                Ok(Outcome {
                    holds: resting.holds,
                    predicate: predicate_name(call),
                    detail: format!(
                        "{} (put down in the learned goal region {:.1} mm from where it was seen at the start; descent {:.1} mm of the learned {:.1}; let go {:.1} mm from the place, the learned release {:.1}; retreat {:.1} mm of the learned {:.1})",
                        resting.detail,
                        moved * 1e3,
                        descent * f * 1e3,
                        descent * 1e3,
                        above * 1e3,
                        release * 1e3,
                        gone * 1e3,
                        retreat * 1e3
                    ),
                    errors: Some(errors(&now, &place)),
                })
            }
        }
    }
}

/// How much higher than the postcondition's lift (`PICKED_LIFT`) the base is placed to lift a
/// picked object (m): the compliant hold lets a wheel sag 0.4 mm under its weight, and a lift
/// that reached the postcondition's 30 mm at the fingertip left the wheel 29.6 mm up
/// (demonstration seed 4, one of the seeds main1 is reported on). The robot's hold, not the task.
pub const LIFT_MARGIN: f64 = 0.005;

/// Fractions of a learned vertical motion of the hand (an approach, a lift, a descent, a
/// retreat) the robot goes in turn where the arm cannot reach all of it from where the base can
/// stand: a 5-joint arm pointing down reaches less the higher the hand (the arm's reach, not the
/// task's). Halving: each failure to place the base costs seconds. A demonstrator lifts a wheel
/// 10–13 cm; from beside the table the arm lifted it 41–52 mm (seed 0, 50 scenes).
pub const REACH_LADDER: [f64; 5] = [1.0, 0.5, 0.25, 0.125, 0.0625];

/// The learned height `what` of `call`'s handling, or a failure saying it was not learned.
fn learned_height(
    handling: Option<&Handling>,
    call: &PrimitiveCall,
    what: &str,
    of: impl Fn(&Handling) -> Option<f64>,
) -> Result<f64, Failure> {
    handling.and_then(of).ok_or_else(|| {
        Failure::new(
            FailureClass::Ik,
            format!("no {what} was learned for {} (no demonstration of it was identified)", call.primitive.name()),
        )
    })
}

/// How far a planning start or a put-down pose in collision in the believed scene may be pushed
/// out of it (m): perception puts two bodies that touch (a nut on the hung wheel) up to a
/// millimetre or two into each other, and a wheel seen 0.6° tilted (2.4 SD of the calibration
/// bias; planner seed 5, scene 3) its rim 3 mm into the table it is put back on.
pub const MAX_START_PUSH: f64 = 0.005;

/// `start` (`what`, for the error), or the nearest pose out of what it is in in the believed
/// scene `feas` if that is at most [`MAX_START_PUSH`] away.
fn free_start(world: &World, feas: &SceneFeasibility, start: &Isometry3<f64>, what: &str) -> Result<Isometry3<f64>, Failure> {
    let Some(hit) = feas.scene.collision(start) else { return Ok(*start) };
    match feas.scene.push_out(start) {
        Some(q) if (q.translation.vector - start.translation.vector).norm() <= MAX_START_PUSH => Ok(q),
        _ => Err(Failure::new(
            FailureClass::PlanningTimeOut,
            format!(
                "{what} is {:.2} mm in `{}` in the believed scene and cannot be pushed out within {:.0} mm",
                hit.depth * 1e3,
                world.owner_name(hit.owner),
                MAX_START_PUSH * 1e3
            ),
        )),
    }
}

/// Spacing (m) of the positions of a goal region searched for a free put-down pose, where the
/// one nearest to the object's start is taken (by another object put there), and the most
/// per side of the region.
pub const PLACE_STEP: f64 = 0.005;
/// See [`PLACE_STEP`].
pub const PLACE_GRID: usize = 41;

/// The put-down pose in `region` (in the world) for an object seen at `start` and where it is
/// let go, `release` above it ([`free_start`] in the believed scene `feas`): the region's pose
/// nearest to `start`, else the nearest free one of a grid over the region's positions (its
/// turn and height those of the first), as the demonstrator takes a free spot.
fn free_place(
    world: &World,
    feas: &SceneFeasibility,
    region: &Tsr,
    start: &Isometry3<f64>,
    release: f64,
) -> Result<(Isometry3<f64>, Isometry3<f64>), Failure> {
    let first = region.closest(start);
    let at = |pose: &Isometry3<f64>| free_start(world, feas, &raised(pose, release), "the put-down pose");
    let refused = match at(&first) {
        Ok(a) => return Ok((first, a)),
        Err(e) => e,
    };
    let d = region.bw.clamp(&region.displacement(&first).0);
    let side = |i: usize| -> Vec<f64> {
        let [lo, hi] = region.bw.axes[i];
        if !(lo.is_finite() && hi.is_finite()) {
            return vec![d[i]];
        }
        // A side of zero width is one position (`ceil` of 0); any wider side has both its ends.
        match (((hi - lo) / PLACE_STEP).ceil() as usize).min(PLACE_GRID - 1) {
            0 => vec![lo],
            n => (0..=n).map(|k| lo + (hi - lo) * k as f64 / n as f64).collect(),
        }
    };
    let (xs, ys) = (side(0), side(1));
    let mut grid: Vec<Isometry3<f64>> = xs
        .iter()
        .flat_map(|x| ys.iter().map(move |y| (*x, *y)))
        .map(|(x, y)| region.pose_from_coordinates(&[x, y, d[2], d[3], d[4], d[5]]))
        .collect();
    let away = |p: &Isometry3<f64>| (p.translation.vector - first.translation.vector).norm();
    grid.sort_by(|a, b| away(a).total_cmp(&away(b)));
    let tried = grid.len();
    for g in grid {
        if let Ok(a) = at(&g) {
            return Ok((g, a));
        }
    }
    Err(Failure::new(refused.class, format!("{}; so is every other of {tried} poses of the learned goal region", refused.message)))
}

/// Steps of [`Execution::seated_on`]'s search up the reference's axis (m), and their number.
pub const SEAT_STEP: f64 = 0.0005;
/// See [`SEAT_STEP`]: 30 mm.
pub const SEAT_STEPS: usize = 60;

/// Turns of a nut about its axis considered when the IK's free choice collides (5° apart).
pub const SPIN_STEPS: usize = 72;
/// At most this many of them are tried with the IK.
pub const SPIN_TRIES: usize = 12;

/// Turns of the nut about its axis (of [`SPIN_STEPS`]) with which the hand is free of the scene
/// under `checker` at every [`PATH_CHECK_EVERY`]th pose of `objects` held at `grasp`, at most
/// [`SPIN_TRIES`] of them: those farthest from a turn whose hand collides first (the middle of
/// the free arcs), evenly spread if none collides; those where the fingers can open farther off
/// the nut at the path's end (`reopen`: how far, m, with the fingertip there) go first.
fn free_spins(
    checker: &RobotChecker,
    objects: &[Isometry3<f64>],
    grasp: &Isometry3<f64>,
    reopen: impl Fn(&Isometry3<f64>) -> f64,
) -> Vec<f64> {
    let turn = |k: usize| k as f64 * std::f64::consts::TAU / SPIN_STEPS as f64;
    let free: Vec<bool> = (0..SPIN_STEPS)
        .map(|k| {
            let r = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn(k));
            objects
                .iter()
                .step_by(PATH_CHECK_EVERY)
                .chain(objects.last())
                .all(|o| checker.hand_collision(&(Isometry3::from_parts(o.translation, o.rotation * r) * grasp.inverse())).is_none())
        })
        .collect();
    // Steps to the nearest colliding turn, around the circle.
    let room = |k: usize| (0..SPIN_STEPS / 2 + 1).find(|&d| !free[(k + d) % SPIN_STEPS] || !free[(k + SPIN_STEPS - d) % SPIN_STEPS]);
    // How far the fingers can open off the nut at the path's end, in opening steps (a nut put
    // on a stud is let go there, and grasped there again to take it off).
    let reopens = |k: usize| match objects.last() {
        Some(o) => {
            let r = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn(k));
            (reopen(&(Isometry3::from_parts(o.translation, o.rotation * r) * grasp.inverse())) / OPENING_STEP).round() as usize
        }
        None => 0,
    };
    let mut ks: Vec<(usize, usize, usize)> =
        (0..SPIN_STEPS).filter(|&k| free[k]).map(|k| (k, reopens(k), room(k).unwrap_or(SPIN_STEPS))).collect();
    if ks.len() == SPIN_STEPS && ks.iter().all(|k| k.1 == ks[0].1) {
        return (0..SPIN_TRIES).map(|i| turn(i * SPIN_STEPS / SPIN_TRIES)).collect();
    }
    ks.sort_by(|a, b| b.1.cmp(&a.1).then(b.2.cmp(&a.2)).then(a.0.cmp(&b.0)));
    ks.into_iter().take(SPIN_TRIES).map(|(k, _, _)| turn(k)).collect()
}

/// Highest fingertip a wheel path is followed to (m): above it a 5-joint arm pointing down
/// reaches too little, and the learned chains are unconstrained there anyway (the wheel is
/// clear of the studs), so that part is left to the free-space transitions.
pub const REACH_TOP: f64 = 0.165;

/// The part of `objects` (held with grasp transform `grasp`) between the first and the last
/// pose whose fingertip is at most [`REACH_TOP`] high; all of it if none is.
fn within_reach<'a>(objects: &'a [Isometry3<f64>], grasp: &Isometry3<f64>) -> &'a [Isometry3<f64>] {
    let low = |o: &Isometry3<f64>| (o * grasp.inverse()).translation.z <= REACH_TOP;
    match (objects.iter().position(low), objects.iter().rposition(low)) {
        (Some(a), Some(b)) => &objects[a..=b],
        _ => objects,
    }
}

/// A nut path (`inserting`: into `passage`; else out of it) with its free part beyond the
/// passage's learned mouth replaced by a straight line along the passage's axis, [`FREE_MARGIN`]
/// long (the free motion learning keeps beyond a passage), from where the path enters the mouth (or to where it leaves it): CBiRRT plans the nut
/// alone, and out there its path wanders where the fingers around the nut hit what stands
/// beside the stud (a hung wheel's ring, 2–6 mm from them). The part through the passage is
/// kept as planned but for the nut's free turn about its axis, held at one value. A removal
/// whose demonstration ends in the passage goes on out along the axis to `clear` (the height
/// where the nut has room again) and [`FREE_MARGIN`] beyond; an insertion that starts inside the
/// passage is kept whole.
fn along_axis(path: &[Isometry3<f64>], passage: &Passage, clear: Option<f64>, inserting: bool, margin: f64) -> Vec<Isometry3<f64>> {
    let mut p: Vec<Isometry3<f64>> = path.to_vec();
    if !inserting {
        p.reverse();
    }
    let (first_on, rise) = match (p.iter().rposition(|o| passage.height(o) > passage.length()), clear) {
        (Some(k), _) if k + 1 < p.len() && passage.open => (k + 1, margin),
        (_, Some(h)) if !inserting && !p.is_empty() => (0, (h + margin - passage.height(&p[0])).max(margin)),
        _ => return path.to_vec(),
    };
    // The nut's turn about its axis is free on the round post, and CBiRRT lets it wander; one
    // turn for the whole path keeps the fingers at one heading, which the caller picks.
    let yaw = p[first_on].rotation.euler_angles().2;
    let untwisted = |o: &Isometry3<f64>| {
        let tilt = nalgebra::UnitQuaternion::rotation_between(&Vector3::z(), &(o.rotation * Vector3::z())).unwrap_or_default();
        Isometry3::from_parts(o.translation, tilt * nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw))
    };
    let entry = untwisted(&p[first_on]);
    let top = Isometry3::from_parts(Translation3::from(entry.translation.vector + passage.out.into_inner() * rise), entry.rotation);
    let mut out = vec![top];
    out.extend(p[first_on..].iter().map(untwisted));
    if !inserting {
        out.reverse();
    }
    out
}

/// Position error (m) and axis angle (rad) of `pose` from `want`: only the axis direction
/// counts (a nut turns freely about it; a wheel's turn is judged by its predicate).
fn errors(pose: &Isometry3<f64>, want: &Isometry3<f64>) -> (f64, f64) {
    let d = (pose.translation.vector - want.translation.vector).norm();
    let (a, b) = (pose.rotation * Vector3::z(), want.rotation * Vector3::z());
    (d, a.angle(&b))
}

/// For a result's detail: how much of a nut's free part beyond the stud the robot went, where
/// it went less than [`FREE_MARGIN`] (`f` of it); empty otherwise.
fn free_part(is_nut: bool, f: f64) -> String {
    if is_nut && f < 1.0 {
        format!("free part beyond the stud {:.1} mm of {:.1}; ", FREE_MARGIN * f * 1e3, FREE_MARGIN * 1e3)
    } else {
        String::new()
    }
}

/// The predicate a primitive is judged by, in words.
pub fn predicate_name(call: &PrimitiveCall) -> String {
    let (t, r) = (&call.target, &call.reference);
    match call.primitive {
        Primitive::PickUpNut | Primitive::PickUpTire => format!("held({t}) and lifted 3 cm"),
        Primitive::PutDownNut | Primitive::PutDownTire => format!("resting_on({t}, {r})"),
        Primitive::Screw => format!("nut_seated({t}, {r})"),
        Primitive::Unscrew => format!("removed_from({t}, {r}): held and clear of the stud tip"),
        Primitive::Hang => format!("tire_hung({t}, {r})"),
        Primitive::Unhang => format!("removed_from({t}, {r}): held and clear of the stud tips"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slhap_learning::tsr::Bounds;

    fn at(z: f64) -> Isometry3<f64> {
        Isometry3::translation(0.0, 0.0, z)
    }

    #[test]
    fn a_put_down_whose_nearest_goal_pose_is_taken_goes_to_the_nearest_free_one() {
        let world = World::new(&slhap_sim::Scene::default_scene().unwrap()).unwrap();
        let (nut1, nut2) = (world.id("nut 1").unwrap(), world.id("nut 2").unwrap());
        let feas = feasibility(&world, nut1).unwrap();
        let spot = world.object_pose(nut2);
        // A region from nut 2's spot 60 mm along x (the frame of nut 2), nut 1 coming from there.
        let line = |x: f64| Bounds::new([[0.0, x], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]]).unwrap();
        let region = Tsr::new(spot, Isometry3::identity(), line(0.06));
        let (place, at) = free_place(&world, &feas, &region, &spot, 0.0).unwrap();
        let off = (spot.inverse() * place).translation.vector;
        assert!(off.x > 0.01 && off.x < 0.03 && off.yz().norm() < 1e-9, "{off}");
        let pushed = (at.translation.vector - place.translation.vector).norm();
        assert!(pushed <= MAX_START_PUSH, "{off} pushed {pushed} {:?}", feas.scene.collision(&at).map(|h| h.depth));
        // A free nearest pose is kept.
        let free = spot * Isometry3::translation(0.06, 0.0, 0.0);
        assert_eq!(free_place(&world, &feas, &region, &free, 0.0).unwrap().0, free);
        // A region that is only the taken spot is refused, with what is in the way.
        let err = free_place(&world, &feas, &Tsr::new(spot, Isometry3::identity(), line(0.0)), &spot, 0.0).unwrap_err();
        assert!(err.message.contains("`nut 2`") && err.message.contains("every other of 1 poses"), "{}", err.message);
    }

    #[test]
    fn along_axis_straightens_the_free_part_and_finishes_a_removal_cut_short() {
        let stud = Isometry3::translation(0.1, 0.2, 0.3);
        let on = |z: f64| stud * at(z);
        // A passage learned 48 mm long up the stud's axis.
        let up = nalgebra::Unit::new_normalize(Vector3::z());
        let passage = Passage { deep: on(0.0), mouth: on(0.048), open: true, out: up };
        // An insertion: the wandering part beyond the mouth becomes one line along the axis.
        let wander = Isometry3::translation(0.03, 0.0, 0.0) * on(0.09);
        let path = [wander, on(0.05), on(0.04), on(0.0)];
        let out = along_axis(&path, &passage, None, true, FREE_MARGIN);
        assert_eq!(out.len(), 3);
        let top = stud.inverse() * out[0];
        assert!(top.translation.vector.xy().norm() < 1e-12, "{top:?}");
        assert!((top.translation.z - (0.04 + FREE_MARGIN)).abs() < 1e-12, "{top:?}");
        // A removal whose demonstration ended 30 mm up goes on to where it has room (49 mm)
        // and FREE_MARGIN beyond.
        let cut = Passage { mouth: on(0.03), open: false, ..passage };
        let out = along_axis(&[on(0.0), on(0.01), on(0.03)], &cut, Some(0.049), false, FREE_MARGIN);
        assert_eq!(out.len(), 4);
        let end = stud.inverse() * out[3];
        assert!((end.translation.z - (0.049 + FREE_MARGIN)).abs() < 1e-12, "{end:?}");
        // An insertion that starts inside the passage is kept whole.
        let kept = [on(0.03), on(0.0)];
        assert_eq!(along_axis(&kept, &passage, None, true, FREE_MARGIN), kept.to_vec());
    }
}
