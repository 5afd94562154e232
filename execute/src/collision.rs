//! Collision checks of youBot configurations (base pose + arm joints) against the scene, with
//! the kinematic model's link poses and one frozen collision scene per link; a held object is
//! checked as part of the robot. Also the validity checker of the joint-space RRT-Connect.

use crate::error::Result;
use nalgebra::{DVector, Isometry3};
use slhap_learning::plan::Validity;
use slhap_learning::tsr::circle::wrap_pi;
use slhap_sim::query::{CollisionScene, Exclusions};
use slhap_sim::robot::{BasePose, YoubotModel};
use slhap_sim::{ObjectId, ObjectKind, World};

/// Spacing (config-space metric: m and rad) at which straight joint-space motions are checked.
pub const MOTION_RESOLUTION: f64 = 0.01;

/// A configuration of the base and the arm.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Config {
    /// Base pose on the floor.
    pub base: BasePose,
    /// Arm joints 1–5 (rad).
    pub arm: [f64; 5],
}

impl Config {
    /// The 8-vector (x, y, yaw, q1..q5).
    pub fn to_vector(&self) -> DVector<f64> {
        let (b, a) = (self.base, self.arm);
        DVector::from_vec(vec![b.x, b.y, b.yaw, a[0], a[1], a[2], a[3], a[4]])
    }

    /// From an 8-vector (x, y, yaw, q1..q5).
    pub fn from_vector(v: &DVector<f64>) -> Config {
        Config { base: BasePose::new(v[0], v[1], v[2]), arm: [v[3], v[4], v[5], v[6], v[7]] }
    }

    /// The configuration a fraction `t` of the way to `to`, every coordinate linear (as the
    /// planner's Euclidean space interpolates; unwrap the yaw first with [`Config::unwrapped_near`]).
    pub fn lerp(&self, to: &Config, t: f64) -> Config {
        let l = |a: f64, b: f64| a + (b - a) * t;
        let mut arm = [0.0; 5];
        for (i, q) in arm.iter_mut().enumerate() {
            *q = l(self.arm[i], to.arm[i]);
        }
        Config { base: BasePose::new(l(self.base.x, to.base.x), l(self.base.y, to.base.y), l(self.base.yaw, to.base.yaw)), arm }
    }

    /// The same configuration with its yaw moved by whole turns to within π of `other`'s.
    pub fn unwrapped_near(&self, other: &Config) -> Config {
        let mut c = *self;
        c.base.yaw = other.base.yaw + wrap_pi(self.base.yaw - other.base.yaw);
        c
    }

    /// Euclidean distance in the config-space metric (m for the base position, rad for yaw and
    /// joints).
    pub fn distance(&self, to: &Config) -> f64 {
        let mut s = (to.base.x - self.base.x).powi(2) + (to.base.y - self.base.y).powi(2) + (to.base.yaw - self.base.yaw).powi(2);
        for i in 0..5 {
            s += (to.arm[i] - self.arm[i]).powi(2);
        }
        s.sqrt()
    }
}

/// Clearance a placed base keeps from the scene where it can (m). A base placed to graze the
/// table's side touched it on the way in (the motors track to a fraction of a millimetre) and
/// friction held it there, 5 cm and 0.09 rad short of its goal, with the wheel in the hand.
pub const BASE_CLEARANCE: f64 = 0.012;

/// A frozen robot-against-scene collision checker.
pub struct RobotChecker {
    model: YoubotModel,
    links: Vec<(usize, CollisionScene)>,
    held: Option<(CollisionScene, Isometry3<f64>)>,
    /// The held object against the robot's base link (tree index, scene in its frame, grasp).
    held_vs_base: Option<(usize, CollisionScene, Isometry3<f64>)>,
    fingers: [f64; 2],
    names: Vec<String>,
    /// The links below arm joint 5 (the hand), as indices into `links`.
    hand: Vec<usize>,
    /// The base link, as an index into `links`.
    base: Option<usize>,
}

impl RobotChecker {
    /// Freezes `world`'s geometry: every object is an obstacle except the floor (the base rides
    /// on a planar joint and its wheels stand on it), the objects in `ignore`, and the held
    /// object, which moves with the fingertip at `grasp` (its pose in the fingertip frame).
    pub fn new(world: &World, ignore: &[ObjectId], held: Option<(ObjectId, Isometry3<f64>)>) -> Result<RobotChecker> {
        let bot = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?;
        let mut exclude: Vec<ObjectId> = world.scene().of_kind(ObjectKind::Floor);
        exclude.extend_from_slice(ignore);
        if let Some((h, _)) = held {
            exclude.push(h);
        }
        let links = world.youbot_link_scenes(&exclude)?;
        let held_vs_base = match held {
            Some(h) => Some(against_base(world, h)?),
            None => None,
        };
        let held = match held {
            Some((h, grasp)) => {
                let mut ex = world.scene().of_kind(ObjectKind::Floor);
                ex.extend_from_slice(ignore);
                Some((world.collision_scene(h, &Exclusions { objects: ex, robot: true })?, grasp))
            }
            None => None,
        };
        let names = world.scene().objects.iter().map(|o| o.name.clone()).collect();
        let model = &bot.model;
        let hand = links.iter().enumerate().filter(|(_, (ti, _))| model.tree.is_below(*ti, model.arm[4])).map(|(k, _)| k).collect();
        let base = links.iter().position(|(ti, _)| *ti == model.tree.root);
        Ok(RobotChecker { model: model.clone(), links, held, held_vs_base, fingers: bot.state().fingers, names, hand, base })
    }

    fn owner(&self, h: &slhap_sim::query::Hit) -> String {
        match h.owner {
            slhap_sim::world::Owner::Object(i) => self.names.get(i).cloned().unwrap_or_else(|| format!("object {i}")),
            slhap_sim::world::Owner::RobotLink(i) => format!("robot link {i}"),
        }
    }

    /// The first collision at `c`, if any: which link (URDF name) or the held object, against
    /// which object, how deep.
    pub fn collision(&self, c: &Config) -> Option<String> {
        let poses = self.model.link_poses(&c.base, &c.arm, self.fingers);
        for (ti, scene) in &self.links {
            if let Some(h) = scene.collision(&poses[*ti]) {
                return Some(format!("{} in {} by {:.1} mm", self.model.tree.links[*ti].name, self.owner(&h), h.depth * 1e3));
            }
        }
        if let Some((scene, grasp)) = &self.held {
            if let Some(h) = scene.collision(&(poses[self.model.tip] * grasp)) {
                return Some(format!("the held object in {} by {:.1} mm", self.owner(&h), h.depth * 1e3));
            }
        }
        // The robot is not an obstacle of its own links, but a held wheel can come down on the
        // base's top plate.
        if let Some((link, base, grasp)) = &self.held_vs_base {
            if let Some(h) = base.collision(&(poses[*link].inverse() * poses[self.model.tip] * grasp)) {
                return Some(format!("the held object in {} by {:.1} mm", self.model.tree.links[*link].name, h.depth * 1e3));
            }
        }
        None
    }

    /// The base's distance from the scene at `base` (m), up to [`BASE_CLEARANCE`].
    pub fn base_distance(&self, base: &BasePose) -> f64 {
        self.base.map_or(BASE_CLEARANCE, |k| {
            let (ti, scene) = &self.links[k];
            let pose = self.model.link_poses(base, &[0.0; 5], self.fingers)[*ti];
            scene.signed_distance(&pose, BASE_CLEARANCE)
        })
    }

    /// Whether the base at `base` keeps [`BASE_CLEARANCE`] from the scene.
    pub fn base_clear(&self, base: &BasePose) -> bool {
        self.base_distance(base) >= BASE_CLEARANCE
    }

    /// This checker for a move from `from` to `to`: free configurations whose base also stays
    /// [`BASE_CLEARANCE`] from the scene, or as far as the nearer end of the move is.
    pub fn keeping_clearance(&self, from: &Config, to: &Config) -> ClearanceKeeping<'_> {
        let margin = BASE_CLEARANCE.min(self.base_distance(&from.base)).min(self.base_distance(&to.base)) - CLEARANCE_SLACK;
        ClearanceKeeping { checker: self, margin }
    }

    /// The first collision of the hand (the links below arm joint 5: wrist, palm, fingers) with
    /// the fingertip at `tip`, whatever the rest of the arm does: a necessary condition for
    /// a configuration with that fingertip pose to be free, at a fraction of the IK's cost.
    pub fn hand_collision(&self, tip: &Isometry3<f64>) -> Option<String> {
        self.hand_collision_with(tip, self.fingers)
    }

    /// As [`RobotChecker::hand_collision`] with each finger at `opening` (m) instead.
    pub fn hand_collision_open(&self, tip: &Isometry3<f64>, opening: f64) -> Option<String> {
        self.hand_collision_with(tip, [opening; 2])
    }

    /// Checks with each finger at `opening` (m) from now on.
    pub fn set_fingers(&mut self, opening: f64) {
        self.fingers = [opening; 2];
    }

    /// The hand's first collision with the fingertip at `tip` and the fingers at `fingers`; the
    /// hand's links are rigid with the fingertip but for the fingers, so any arm joints will do.
    fn hand_collision_with(&self, tip: &Isometry3<f64>, fingers: [f64; 2]) -> Option<String> {
        let poses = self.model.link_poses(&BasePose::new(0.0, 0.0, 0.0), &[0.0; 5], fingers);
        let to_tip = tip * poses[self.model.tip].inverse();
        self.hand.iter().find_map(|k| {
            let (ti, scene) = &self.links[*k];
            scene
                .collision(&(to_tip * poses[*ti]))
                .map(|h| format!("{} in {} by {:.1} mm", self.model.tree.links[*ti].name, self.owner(&h), h.depth * 1e3))
        })
    }

    /// The same checker with the scene's objects where `belief` has them.
    pub fn believing(mut self, belief: &crate::belief::Belief) -> RobotChecker {
        if belief.is_exact() {
            return self;
        }
        self.links = self.links.into_iter().map(|(ti, scene)| (ti, belief.apply(scene))).collect();
        self.held = self.held.map(|(scene, grasp)| (belief.apply(scene), grasp));
        self
    }

    /// The same checker, also checking `held` (an object and its pose in the fingertip frame)
    /// against the robot's base, though not against the scene.
    pub fn with_held_against_base(mut self, world: &World, held: (ObjectId, Isometry3<f64>)) -> Result<RobotChecker> {
        self.held_vs_base = Some(against_base(world, held)?);
        Ok(self)
    }

    /// Checks the object of [`RobotChecker::with_held_against_base`] at grasp `grasp` from now on.
    pub fn set_held_grasp(&mut self, grasp: Isometry3<f64>) {
        if let Some((_, _, g)) = &mut self.held_vs_base {
            *g = grasp;
        }
    }

    /// Whether configuration `c` is collision-free.
    pub fn free(&self, c: &Config) -> bool {
        self.collision(c).is_none()
    }

    /// Whether the straight joint-space motion from `a` to `b` is free, checked every
    /// [`MOTION_RESOLUTION`] (endpoint `b` included, `a` not).
    pub fn motion_free(&self, a: &Config, b: &Config) -> bool {
        straight_free(a, b, |c| self.free(c))
    }
}

/// Whether every configuration `free` accepts along the straight joint-space motion from `a`
/// to `b`, checked every [`MOTION_RESOLUTION`] (endpoint `b` included, `a` not).
fn straight_free(a: &Config, b: &Config, free: impl Fn(&Config) -> bool) -> bool {
    let n = (a.distance(b) / MOTION_RESOLUTION).ceil().max(1.0) as usize;
    (1..=n).all(|k| free(&a.lerp(b, k as f64 / n as f64)))
}

/// How much closer than the nearer end of a move a base may come to the scene (m): the
/// distance queries' own resolution.
const CLEARANCE_SLACK: f64 = 1e-4;

/// A [`RobotChecker`] for one move: see [`RobotChecker::keeping_clearance`].
pub struct ClearanceKeeping<'a> {
    checker: &'a RobotChecker,
    margin: f64,
}

impl ClearanceKeeping<'_> {
    /// The checker it keeps the clearance for.
    pub fn checker(&self) -> &RobotChecker {
        self.checker
    }

    /// Whether `c` is free and its base keeps the move's clearance.
    pub fn free(&self, c: &Config) -> bool {
        self.checker.free(c) && self.checker.base_distance(&c.base) >= self.margin
    }

    /// Whether the straight motion from `a` to `b` is, checked as [`RobotChecker::motion_free`].
    pub fn motion_free(&self, a: &Config, b: &Config) -> bool {
        straight_free(a, b, |c| self.free(c))
    }
}

impl Validity<DVector<f64>> for ClearanceKeeping<'_> {
    fn state_free(&self, s: &DVector<f64>) -> bool {
        self.free(&Config::from_vector(s))
    }
    fn motion_free(&self, a: &DVector<f64>, b: &DVector<f64>) -> bool {
        ClearanceKeeping::motion_free(self, &Config::from_vector(a), &Config::from_vector(b))
    }
}

/// The held object's collision scene against the youBot's base link, with the link's tree index
/// and the grasp.
fn against_base(world: &World, (object, grasp): (ObjectId, Isometry3<f64>)) -> Result<(usize, CollisionScene, Isometry3<f64>)> {
    let bot = world.youbot().ok_or(slhap_sim::SimError::NoRobot)?;
    let base = bot.model.tree.link("base_link").unwrap_or(bot.model.tree.root);
    Ok((base, world.object_against_link_scene(object, base)?, grasp))
}

impl Validity<DVector<f64>> for RobotChecker {
    fn state_free(&self, s: &DVector<f64>) -> bool {
        self.free(&Config::from_vector(s))
    }
    fn motion_free(&self, a: &DVector<f64>, b: &DVector<f64>) -> bool {
        RobotChecker::motion_free(self, &Config::from_vector(a), &Config::from_vector(b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_link_poses_match_the_physics_and_the_start_is_free() {
        let scene = slhap_sim::Scene::default_scene().unwrap();
        let world = World::new(&scene).unwrap();
        let bot = world.youbot().unwrap();
        let s = bot.state();
        let poses = bot.model.link_poses(&s.base, &s.arm, s.fingers);
        for (name, p) in world.youbot_link_poses().unwrap() {
            let i = bot.model.tree.link(&name).unwrap();
            let d = (poses[i].translation.vector - p.translation.vector).norm();
            println!("{name}: {:.3} mm, {:.4} rad", d * 1e3, poses[i].rotation.angle_to(&p.rotation));
            assert!(d < 1e-3 && poses[i].rotation.angle_to(&p.rotation) < 1e-3, "{name}");
        }
        let checker = RobotChecker::new(&world, &[], None).unwrap();
        let c = Config { base: s.base, arm: s.arm };
        assert_eq!(checker.collision(&c), None);
    }
}
