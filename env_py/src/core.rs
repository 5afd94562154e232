//! One environment in Rust: the scene, the robot (kinematic model or the
//! Rapier world), the task, the seeded random streams, the observation.
//! The Python classes hold one (`Core`) or several (`VecCore`) of these.

use crate::args::{EnvArgs, EnvKind, Physics, RewardType};
use crate::error::EnvError;
use crate::robot::{ACTION_DIM, Command, KinematicBot, RobotView, command, drive, view_of};
use crate::task::{TaskStep, put_down_spot};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use slhap_execute::held_start::{grasp_point, place_holding};
use slhap_sim::render::{Camera, Image, render};
use slhap_sim::robot::{BasePose, YoubotModel};
use slhap_sim::scene::ObjectKind;
use slhap_sim::task::{Plan, Primitive, PrimitiveCall};
use slhap_sim::{ObjectId, Scene, World};
use std::path::Path;
use std::sync::Arc;

/// Length of the robot part of every observation.
pub const ROBOT_OBS: usize = 26;
/// Length of the goal vectors of YoubotReach.
pub const GOAL_DIM: usize = 3;
/// Reward bonus of a Primitive episode on success (dense reward).
pub const SUCCESS_BONUS: f64 = 10.0;
/// Physics step of the contact-faithful world (s).
pub const PHYSICS_DT: f64 = 1.0 / 480.0;

/// What one step returned besides the observation.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOutcome {
    /// The reward.
    pub reward: f64,
    /// The task ended (success, or the whole plan done).
    pub terminated: bool,
    /// Cut short: the physics blew up, or `max_episode_steps` was reached.
    pub truncated: bool,
    /// Whether the task (Reach: the goal; Primitive: the primitive; TireRotation: the plan) is achieved.
    pub is_success: bool,
    /// Why the physics failed, if it did.
    pub error: Option<String>,
}

/// The things the core builds once per construction.
struct Fixed {
    scene: Arc<Scene>,
    model: Arc<YoubotModel>,
    /// Movable objects whose poses the observation reports (nuts, tires), in scene order.
    movables: Vec<ObjectId>,
    /// Studs (the goals of Reach are above them).
    studs: Vec<ObjectId>,
    /// The plan steps the task follows (Primitive: one step; TireRotation: all).
    calls: Vec<PrimitiveCall>,
    /// The symbolic state before the Primitive's step.
    start_state: Option<slhap_sim::task::SymbolicState>,
}

/// The robot and world of one episode.
#[allow(clippy::large_enum_variant)]
enum Sim {
    /// The kinematic youBot; a world is built only to render or record.
    Kinematic { bot: KinematicBot, world: Option<Box<World>> },
    /// The Rapier world.
    Dynamic(Box<World>),
}

/// One environment.
pub struct EnvCore {
    args: EnvArgs,
    fixed: Fixed,
    stream: ChaCha8Rng,
    episode_seed: u64,
    reset_seed: Option<u64>,
    sim: Option<Sim>,
    steps: Vec<TaskStep>,
    current: usize,
    goal: Vector3<f64>,
    step_count: u64,
    obs: Vec<f32>,
    ended: Option<String>,
    last_action: [f32; ACTION_DIM],
}

fn loaded_scene(spec: &str) -> Result<Scene, EnvError> {
    let s = match spec.strip_prefix("builtin:") {
        Some(name) => Scene::builtin(name),
        None => Scene::load(Path::new(spec)),
    };
    s.map_err(|e| EnvError::arg("scene", e.to_string()))
}

impl EnvCore {
    /// Builds an environment; `reset` must come before `step`.
    pub fn new(args: EnvArgs) -> Result<EnvCore, EnvError> {
        let scene = loaded_scene(&args.scene)?;
        let spec = scene.robot.as_ref().ok_or_else(|| EnvError::arg("scene", format!("`{}` has no robot", args.scene)))?;
        let model = YoubotModel::from_urdf(&spec.urdf, &spec.urdf_file).map_err(|e| EnvError::arg("scene", e.to_string()))?;
        let movables: Vec<ObjectId> =
            (0..scene.objects.len()).map(ObjectId).filter(|&id| matches!(scene.get(id).kind, ObjectKind::Nut | ObjectKind::Tire)).collect();
        let studs = scene.of_kind(ObjectKind::Stud);
        if args.kind == EnvKind::Reach && studs.is_empty() {
            return Err(EnvError::arg("scene", "YoubotReach needs studs to put its goals above"));
        }
        let (calls, start_state) = match args.kind {
            EnvKind::Reach => (Vec::new(), None),
            EnvKind::Primitive | EnvKind::TireRotation => {
                let plan = Plan::load(&args.plan).map_err(|e| EnvError::arg("plan", e.to_string()))?;
                let states = plan.check(&scene).map_err(|e| EnvError::arg("plan", e.to_string()))?;
                if args.kind == EnvKind::TireRotation {
                    (plan.steps.clone(), Some(states[0].clone()))
                } else {
                    let p = args.primitive()?;
                    let i = plan.steps.iter().position(|c| c.primitive == p).ok_or_else(|| {
                        EnvError::arg("primitive", format!("plan `{}` has no {p} step to take the start state from", plan.name))
                    })?;
                    (vec![plan.steps[i].clone()], Some(states[i].clone()))
                }
            }
        };
        let fixed = Fixed { scene: Arc::new(scene), model: Arc::new(model), movables, studs, calls, start_state };
        let dim = obs_dim(&args, &fixed);
        Ok(EnvCore {
            args,
            fixed,
            stream: ChaCha8Rng::seed_from_u64(0),
            episode_seed: 0,
            reset_seed: None,
            sim: None,
            steps: Vec::new(),
            current: 0,
            goal: Vector3::zeros(),
            step_count: 0,
            obs: vec![0.0; dim],
            ended: Some("call reset() before step()".into()),
            last_action: [0.0; ACTION_DIM],
        })
    }

    /// The arguments.
    pub fn args(&self) -> &EnvArgs {
        &self.args
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.fixed.scene
    }

    /// Length of the flat observation.
    pub fn obs_dim(&self) -> usize {
        self.obs.len()
    }

    /// The observation after the last reset or step (Reach: observation,
    /// achieved_goal, desired_goal concatenated).
    pub fn obs(&self) -> &[f32] {
        &self.obs
    }

    /// The seed of the current episode's random stream.
    pub fn episode_seed(&self) -> u64 {
        self.episode_seed
    }

    /// The seed given to the last seeded reset.
    pub fn reset_seed(&self) -> Option<u64> {
        self.reset_seed
    }

    /// Env steps taken in this episode.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }

    /// Seconds per env step.
    pub fn dt(&self) -> f64 {
        match self.args.physics() {
            Physics::Kinematic => self.args.control_dt,
            Physics::Dynamic => self.args.frame_skip() as f64 * PHYSICS_DT,
        }
    }

    /// Nanoseconds per env step (the recording's time grid).
    pub fn dt_nanos(&self) -> u64 {
        (self.dt() * 1e9).round() as u64
    }

    /// Index of the current plan step (TireRotation; Primitive: 0, 1 when done).
    pub fn current_step(&self) -> usize {
        self.current
    }

    /// The plan steps of the task.
    pub fn calls(&self) -> &[PrimitiveCall] {
        &self.fixed.calls
    }

    /// The goal position (m): Reach's desired goal, or where the current step's target should go.
    pub fn goal(&self) -> Vector3<f64> {
        self.goal
    }

    /// The last action taken (after clipping to [-1, 1]).
    pub fn last_action(&self) -> [f32; ACTION_DIM] {
        self.last_action
    }

    /// Starts an episode. `seed` restarts the random stream; without it the
    /// stream goes on. Each episode's randomness comes from its own seed drawn
    /// from the stream.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(), EnvError> {
        if let Some(s) = seed {
            self.stream = ChaCha8Rng::seed_from_u64(s);
        }
        self.reset_seed = seed;
        // 63 bits: the seed fits a signed 64-bit integer (numpy's default int, Gymnasium's info arrays).
        let episode_seed = self.stream.next_u64() >> 1;
        self.reset_episode(episode_seed)
    }

    /// Starts the episode of `episode_seed` exactly (to replay a recorded one).
    pub fn reset_episode(&mut self, episode_seed: u64) -> Result<(), EnvError> {
        self.episode_seed = episode_seed;
        self.sim = None;
        self.ended = Some("the last reset failed; call reset() again".into());
        let mut rng = ChaCha8Rng::seed_from_u64(episode_seed);
        let scene = self.fixed.scene.clone();
        let spec = scene.robot.as_ref().ok_or(slhap_sim::SimError::NoRobot)?;
        let base = BasePose::new(
            spec.base[0] + rng.random_range(-0.05..=0.05),
            spec.base[1] + rng.random_range(-0.05..=0.05),
            spec.base[2] + rng.random_range(-0.1..=0.1),
        );
        let mut arm = spec.arm;
        for q in &mut arm {
            *q += rng.random_range(-0.05..=0.05);
        }
        self.fixed.model.clamp_arm(&mut arm);
        let fingers = [spec.gripper; 2];
        self.step_count = 0;
        self.current = 0;
        self.last_action = [0.0; ACTION_DIM];
        match self.args.kind {
            EnvKind::Reach => {
                let stud = self.fixed.studs[rng.random_range(0..self.fixed.studs.len())];
                let length = match scene.get(stud).shape {
                    slhap_sim::scene::ShapeSpec::Stud { length, .. } => length,
                    _ => 0.0,
                };
                // Scene poses are world poses (parts included).
                let top = scene.get(stud).pose * Point3::new(0.0, 0.0, length);
                self.goal = top.coords
                    + Vector3::new(rng.random_range(-0.02..=0.02), rng.random_range(-0.02..=0.02), rng.random_range(0.03..=0.15));
                self.steps.clear();
                self.sim = Some(match self.args.physics() {
                    Physics::Kinematic => {
                        Sim::Kinematic { bot: KinematicBot::new(self.fixed.model.clone(), base, arm, fingers), world: None }
                    }
                    Physics::Dynamic => {
                        let mut w = World::new(&scene)?;
                        w.teleport_youbot(&base, &arm, fingers)?;
                        Sim::Dynamic(Box::new(w))
                    }
                });
            }
            EnvKind::Primitive | EnvKind::TireRotation => {
                let mut w = World::new(&scene)?;
                w.teleport_youbot(&base, &arm, fingers)?;
                if let Some(state) = &self.fixed.start_state {
                    w.place(state)?;
                    // Let placed parts settle before the robot acts.
                    w.step_for(0.1);
                    if let Some(held) = &state.holding {
                        let id = w.id(held)?;
                        place_holding(&mut w, id).map_err(|e| EnvError::Setup(e.to_string()))?;
                    }
                }
                w.check_finite()?;
                let call = &self.fixed.calls[0];
                // Primitive-v0's put-down goes to a spot drawn on the free table away from where
                // the object was picked up; TireRotation-v0's to the plan's, its spot in the file.
                let spot = match (self.args.kind, call.primitive) {
                    (EnvKind::Primitive, Primitive::PutDownNut | Primitive::PutDownTire) => {
                        Some(put_down_spot(&w, w.id(&call.target)?, w.id(&call.reference)?, &mut rng)?)
                    }
                    _ => None,
                };
                self.steps = vec![TaskStep::new(&w, call, spot)?];
                self.goal = self.steps[0].goal;
                self.sim = Some(Sim::Dynamic(Box::new(w)));
            }
        }
        self.mark_goal();
        self.ended = None;
        self.observe();
        Ok(())
    }

    /// Throws the first movable object 50 m up, outside the world's 20 m box (for the
    /// tests: the next step must be truncated with an error).
    pub fn blow_up_for_test(&mut self) -> Result<(), EnvError> {
        let id = *self.fixed.movables.first().ok_or_else(|| EnvError::Setup("no movable object".into()))?;
        match self.sim.as_mut() {
            Some(Sim::Dynamic(w)) => Ok(w.set_object_pose(id, &Isometry3::translation(0.0, 0.0, 50.0))?),
            _ => Err(EnvError::Setup("only the dynamic world can blow up".into())),
        }
    }

    /// Marks the core unusable after a panic until the next reset.
    pub fn poison(&mut self, why: &str) {
        self.sim = None;
        self.ended = Some(format!("an internal error (a Rust panic: {why}) left the environment unusable; call reset()"));
    }

    /// Puts the scene's hand (a ball drawn by the renderer, no collider) at the goal as a marker.
    fn mark_goal(&mut self) {
        let pose = Isometry3::from_parts(Translation3::from(self.goal), UnitQuaternion::identity());
        if let Some(Sim::Dynamic(w)) = &mut self.sim {
            let _ = w.teleport_hand(&pose);
        }
    }

    /// Checks an action: length and finite values.
    pub fn check_action(action: &[f32]) -> Result<(), EnvError> {
        if action.len() != ACTION_DIM {
            return Err(EnvError::Action(format!("expected {ACTION_DIM} numbers, got {}", action.len())));
        }
        if let Some(i) = action.iter().position(|v| !v.is_finite()) {
            return Err(EnvError::Action(format!("element {i} is {} (actions must be finite numbers in [-1, 1])", action[i])));
        }
        Ok(())
    }

    /// Takes one env step with `action` (checked by [`EnvCore::check_action`]).
    pub fn step(&mut self, action: &[f32]) -> Result<StepOutcome, EnvError> {
        EnvCore::check_action(action)?;
        if let Some(why) = &self.ended {
            return Err(EnvError::NeedsReset(why.clone()));
        }
        for (dst, src) in self.last_action.iter_mut().zip(action) {
            *dst = src.clamp(-1.0, 1.0);
        }
        let cmd: Command = command(&self.fixed.model, action);
        let dt = self.dt();
        let frame_skip = self.args.frame_skip();
        let mut error = None;
        match self.sim.as_mut() {
            Some(Sim::Kinematic { bot, .. }) => bot.step(&cmd, dt),
            Some(Sim::Dynamic(w)) => {
                drive(w, &cmd, frame_skip);
                if let Err(e) = w.check_finite() {
                    error = Some(e.to_string());
                }
            }
            None => return Err(EnvError::NeedsReset("call reset() before step()".into())),
        }
        self.step_count += 1;
        let mut out = StepOutcome { reward: 0.0, terminated: false, truncated: false, is_success: false, error: None };
        if error.is_none() {
            out = self.evaluate()?;
        }
        self.observe();
        if error.is_none() && self.obs.iter().any(|v| !v.is_finite()) {
            error = Some("the observation is not finite".into());
        }
        if let Some(e) = error {
            for v in &mut self.obs {
                if !v.is_finite() {
                    *v = 0.0;
                }
            }
            out = StepOutcome { reward: 0.0, terminated: false, truncated: true, is_success: false, error: Some(e.clone()) };
            self.ended = Some(format!("the episode was truncated because the physics failed ({e}); call reset()"));
            return Ok(out);
        }
        if let Some(n) = self.args.max_episode_steps
            && self.step_count >= n
            && !out.terminated
        {
            out.truncated = true;
        }
        if out.terminated || out.truncated {
            self.ended = Some("the episode has ended; call reset()".into());
        }
        Ok(out)
    }

    /// Reward, termination and success after a step.
    fn evaluate(&mut self) -> Result<StepOutcome, EnvError> {
        let view = self.robot_view();
        let sparse = self.args.reward_type() == RewardType::Sparse;
        match self.args.kind {
            EnvKind::Reach => {
                let d = (view.tip.translation.vector - self.goal).norm();
                let success = d < self.args.distance_threshold;
                let reward = if sparse { -((!success) as u8 as f64) } else { -d };
                Ok(StepOutcome { reward, terminated: false, truncated: false, is_success: success, error: None })
            }
            EnvKind::Primitive => {
                let Some(Sim::Dynamic(w)) = &self.sim else { return Err(EnvError::NeedsReset("no world".into())) };
                let step = &self.steps[0];
                let success = step.achieved(w)?;
                let (reach, to_goal) = distances(w, step, &view);
                let bonus = if success { SUCCESS_BONUS } else { 0.0 };
                let reward = if sparse { success as u8 as f64 } else { bonus - reach - to_goal };
                if success {
                    self.current = 1;
                }
                Ok(StepOutcome { reward, terminated: success, truncated: false, is_success: success, error: None })
            }
            EnvKind::TireRotation => {
                let Some(Sim::Dynamic(w)) = &self.sim else { return Err(EnvError::NeedsReset("no world".into())) };
                let mut reward = 0.0;
                // One step can complete at most one primitive: the next one's state is read afresh.
                if self.steps[0].achieved(w)? {
                    reward = 1.0;
                    self.current += 1;
                    if self.current < self.fixed.calls.len() {
                        self.steps[0] = TaskStep::new(w, &self.fixed.calls[self.current], None)?;
                        self.goal = self.steps[0].goal;
                        self.mark_goal();
                    }
                }
                let done = self.current >= self.fixed.calls.len();
                Ok(StepOutcome { reward, terminated: done, truncated: false, is_success: done, error: None })
            }
        }
    }

    /// The robot's state now.
    pub fn robot_view(&self) -> RobotView {
        match &self.sim {
            Some(Sim::Kinematic { bot, .. }) => bot.view(),
            Some(Sim::Dynamic(w)) => {
                view_of(w).unwrap_or_else(|| KinematicBot::new(self.fixed.model.clone(), BasePose::default(), [0.0; 5], [0.0; 2]).view())
            }
            None => KinematicBot::new(self.fixed.model.clone(), BasePose::default(), [0.0; 5], [0.0; 2]).view(),
        }
    }

    /// Whether the gripper holds the current step's target (Primitive, TireRotation).
    pub fn holding(&self) -> bool {
        match (&self.sim, self.steps.first()) {
            (Some(Sim::Dynamic(w)), Some(s)) => w.held(s.target).map(|v| v.holds).unwrap_or(false),
            _ => false,
        }
    }

    fn observe(&mut self) {
        let view = self.robot_view();
        let mut o: Vec<f32> = Vec::with_capacity(self.obs.len());
        robot_obs(&view, &mut o);
        match self.args.kind {
            EnvKind::Reach => {
                o.extend(view.tip.translation.vector.iter().map(|v| *v as f32));
                o.extend(self.goal.iter().map(|v| *v as f32));
            }
            EnvKind::Primitive | EnvKind::TireRotation => {
                let inv = view.tip.inverse();
                if let Some(Sim::Dynamic(w)) = &self.sim {
                    for &id in &self.fixed.movables {
                        push_pose(&(inv * w.object_pose(id)), &mut o);
                    }
                    let step = &self.steps[0];
                    let target = w.object_pose(step.target).translation.vector;
                    o.extend((inv * Point3::from(self.goal)).coords.iter().map(|v| *v as f32));
                    o.extend((self.goal - target).iter().map(|v| *v as f32));
                    let p = step.call.primitive;
                    o.extend(Primitive::ALL.iter().map(|q| (*q == p) as u8 as f32));
                    o.push(self.holding() as u8 as f32);
                    o.push(self.current as f32 / self.fixed.calls.len().max(1) as f32);
                }
            }
        }
        o.resize(self.obs.len(), 0.0);
        self.obs = o;
    }

    /// The dynamic world, for tests that move objects by hand.
    #[cfg(test)]
    pub(crate) fn world_mut_for_test(&mut self) -> Option<&mut World> {
        match self.sim.as_mut() {
            Some(Sim::Dynamic(w)) => Some(w),
            _ => None,
        }
    }

    /// The world, built on demand in the kinematic mode (to render or record).
    pub fn world_now(&mut self) -> Result<&World, EnvError> {
        let scene = self.fixed.scene.clone();
        let goal = self.goal;
        match self.sim.as_mut() {
            Some(Sim::Dynamic(w)) => Ok(w),
            Some(Sim::Kinematic { bot, world }) => {
                if world.is_none() {
                    *world = Some(Box::new(World::new(&scene)?));
                }
                let w = world.as_mut().ok_or_else(|| EnvError::NeedsReset("no world".into()))?;
                let v = bot.view();
                w.teleport_youbot(&v.base, &v.arm, v.fingers)?;
                let _ = w.teleport_hand(&Isometry3::from_parts(Translation3::from(goal), UnitQuaternion::identity()));
                Ok(w)
            }
            None => Err(EnvError::NeedsReset("call reset() before render()".into())),
        }
    }

    /// Renders the scene as the episode stands.
    pub fn render(&mut self) -> Result<Image, EnvError> {
        let (width, height) = (self.args.width, self.args.height);
        let w = self.world_now()?;
        Ok(render(w, &camera(width, height)).image)
    }
}

/// The camera of `render()`: the whole mockup from the front left, above.
pub fn camera(width: u32, height: u32) -> Camera {
    Camera { eye: Point3::new(-0.75, -1.35, 1.25), target: Point3::new(0.45, 0.0, 0.12), fov: 42f64.to_radians(), width, height }
}

/// Distance from the fingertip to the target's grasp point, and from the target to its goal (m).
fn distances(w: &World, step: &TaskStep, view: &RobotView) -> (f64, f64) {
    let g = grasp_point(w, step.target);
    let reach = (view.tip.translation.vector - g.coords).norm();
    let to_goal = (w.object_pose(step.target).translation.vector - step.goal).norm();
    (reach, to_goal)
}

/// Appends a pose as position (3) and quaternion x, y, z, w with w >= 0 (4).
fn push_pose(p: &Isometry3<f64>, o: &mut Vec<f32>) {
    o.extend(p.translation.vector.iter().map(|v| *v as f32));
    let q = p.rotation.quaternion();
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    o.extend([q.i * s, q.j * s, q.k * s, q.w * s].map(|v| v as f32));
}

/// The robot part of every observation (26 numbers).
fn robot_obs(v: &RobotView, o: &mut Vec<f32>) {
    o.extend([v.base.x, v.base.y, v.base.yaw.sin(), v.base.yaw.cos()].map(|x| x as f32));
    o.extend(v.base_velocity.map(|x| x as f32));
    o.extend(v.arm.map(|x| x as f32));
    o.extend(v.arm_velocity.map(|x| x as f32));
    o.extend(v.fingers.map(|x| x as f32));
    push_pose(&v.tip, o);
}

/// Length of the flat observation of `args`.
fn obs_dim(args: &EnvArgs, fixed: &Fixed) -> usize {
    match args.kind {
        EnvKind::Reach => ROBOT_OBS + 2 * GOAL_DIM,
        _ => ROBOT_OBS + 7 * fixed.movables.len() + 3 + 3 + Primitive::ALL.len() + 2,
    }
}
