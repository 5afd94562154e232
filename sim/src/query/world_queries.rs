//! Queries on the current state of a [`World`]: collision scenes for
//! planners and penetration between two objects.

use super::collision_scene::CollisionScene;
use crate::SimError;
use crate::geometry::ColliderPart;
use crate::scene::ObjectId;
use crate::world::{Owner, World};
use nalgebra::Isometry3;
use rapier3d::math::Pose;
use rapier3d::prelude::SharedShape;

/// Which colliders a [`CollisionScene`] leaves out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Exclusions {
    /// Objects that are not obstacles (besides the moving object itself).
    pub objects: Vec<ObjectId>,
    /// Leave out the robot (a free-flying object's planning scene).
    pub robot: bool,
}

/// Penetration (m) under which two shapes count as touching, not colliding:
/// resting contacts sink 0.003–0.01 mm into each other (narrow-passage.md
/// section 4).
pub const DEFAULT_TOLERANCE: f64 = 5e-5;

impl World {
    /// A frozen collision scene for moving object `moving` against
    /// everything in the world now, except `exclude`.
    pub fn collision_scene(&self, moving: ObjectId, exclude: &Exclusions) -> Result<CollisionScene, SimError> {
        if moving.0 >= self.scene.objects.len() {
            return Err(SimError::UnknownObject(format!("object id {}", moving.0)));
        }
        let obstacles = self.obstacles(|owner| match owner {
            Owner::Object(i) => i == moving.0 || exclude.objects.contains(&ObjectId(i)),
            Owner::RobotLink(_) => exclude.robot,
        });
        Ok(CollisionScene::new(obstacles, self.object_parts(moving), DEFAULT_TOLERANCE))
    }

    /// One frozen collision scene per youBot link (the link's own colliders
    /// as the moving shape, in the link's frame) against every scene
    /// object except those in `exclude` (the robot is never an obstacle of
    /// itself): for checking robot configurations with the kinematic
    /// model's link poses. Returns (tree index, scene) pairs.
    pub fn youbot_link_scenes(&self, exclude: &[ObjectId]) -> Result<Vec<(usize, CollisionScene)>, SimError> {
        let robot = self.robot.as_ref().ok_or(SimError::NoRobot)?;
        let obstacles = self.obstacles(|owner| match owner {
            Owner::Object(i) => exclude.contains(&ObjectId(i)),
            Owner::RobotLink(_) => true,
        });
        let mut out = Vec::new();
        for link in robot.links() {
            let parts: Vec<ColliderPart> = self.physics.bodies[link.body]
                .colliders()
                .iter()
                .filter_map(|h| self.physics.colliders.get(*h))
                .map(|c| ColliderPart {
                    shape: c.shared_shape().clone(),
                    pose: c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY),
                    mass: None,
                })
                .collect();
            if !parts.is_empty() {
                out.push((link.tree_index, CollisionScene::new(obstacles.clone(), &parts, DEFAULT_TOLERANCE)));
            }
        }
        Ok(out)
    }

    /// Object `object`'s shape moving against the youBot link `link` (tree index), the link's
    /// colliders frozen in the link's own frame: query it with the object's pose in that frame.
    /// For checking an object the robot holds against the robot's own base.
    pub fn object_against_link_scene(&self, object: ObjectId, link: usize) -> Result<CollisionScene, SimError> {
        if object.0 >= self.scene.objects.len() {
            return Err(SimError::UnknownObject(format!("object id {}", object.0)));
        }
        let robot = self.robot.as_ref().ok_or(SimError::NoRobot)?;
        let mut obstacles = Vec::new();
        for l in robot.links().iter().filter(|l| l.tree_index == link) {
            for h in self.physics.bodies[l.body].colliders() {
                if let Some(c) = self.physics.colliders.get(*h) {
                    let pose = c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
                    obstacles.push((pose, c.shared_shape().clone(), Owner::RobotLink(l.tree_index)));
                }
            }
        }
        Ok(CollisionScene::new(obstacles, self.object_parts(object), DEFAULT_TOLERANCE))
    }

    /// Every collider of the world now, except those whose owner `skip` names.
    fn obstacles(&self, skip: impl Fn(Owner) -> bool) -> Vec<(Pose, SharedShape, Owner)> {
        let mut obstacles = Vec::new();
        for (_, c) in self.physics.colliders.iter() {
            if let Some(owner) = Owner::from_user_data(c.user_data) {
                if !skip(owner) {
                    obstacles.push((*c.position(), c.shared_shape().clone(), owner));
                }
            }
        }
        obstacles
    }

    /// Deepest penetration (m) between objects `a` and `b` as they are now.
    pub fn penetration(&self, a: ObjectId, b: ObjectId) -> f64 {
        super::penetration_between(self.object_parts(a), &self.object_pose(a), self.object_parts(b), &self.object_pose(b))
    }

    /// Deepest penetration (m) between object `a` at `pose_a` and object `b`
    /// as it is now.
    pub fn penetration_at(&self, a: ObjectId, pose_a: &Isometry3<f64>, b: ObjectId) -> f64 {
        super::penetration_between(self.object_parts(a), pose_a, self.object_parts(b), &self.object_pose(b))
    }
}
