//! What the robot believes of the scene: each rigid body where its perception last put it, with
//! the body's model (its shapes and its parts' places on it) unchanged. The planners and the
//! collision checks of an execution work in this world, not in the physics': a stud perceived
//! half a millimetre off is planned around where it is seen, and the physics then says whether
//! the nut goes on.

use nalgebra::Isometry3;
use slhap_sim::perception::rigid_root;
use slhap_sim::query::CollisionScene;
use slhap_sim::world::Owner;
use slhap_sim::{ObjectId, World};
use std::collections::BTreeMap;

/// The believed pose of every object, as the world-frame transform from its pose in the physics
/// (`None`: where the physics has it, as for the floor the base stands on).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Belief {
    deltas: Vec<Option<Isometry3<f64>>>,
    poses: Vec<Option<Isometry3<f64>>>,
}

impl Belief {
    /// Every object where the physics has it: what exact perception believes.
    pub fn exact() -> Belief {
        Belief::default()
    }

    /// The belief of rigid bodies seen at `seen` (poses of root objects, those without a parent):
    /// each seen body and its parts move with it; objects not in `seen` stay where they are.
    pub fn from_seen(world: &World, seen: &BTreeMap<ObjectId, Isometry3<f64>>) -> Belief {
        let n = world.scene().objects.len();
        let (mut deltas, mut poses) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            let root = rigid_root(world, ObjectId(i));
            let truth = world.object_pose(root);
            let at = seen.get(&root);
            // A part keeps its place on the body as the body's model has it.
            poses.push(at.map(|p| p * (truth.inverse() * world.object_pose(ObjectId(i)))));
            // Seen exactly: no transform, so exact perception plans in the physics' scene.
            deltas.push(at.filter(|p| **p != truth).map(|p| p * truth.inverse()));
        }
        Belief { deltas, poses }
    }

    /// Whether every object is believed where the physics has it.
    pub fn is_exact(&self) -> bool {
        self.deltas.iter().all(|d| d.is_none())
    }

    /// Where `object` is believed to be, if it was seen (a part through its body).
    pub fn pose(&self, object: ObjectId) -> Option<Isometry3<f64>> {
        self.poses.get(object.0).copied().flatten()
    }

    /// How far `object` is believed from where it is (world frame, applied on the left).
    pub fn delta(&self, object: ObjectId) -> Option<Isometry3<f64>> {
        self.deltas.get(object.0).copied().flatten()
    }

    /// `scene` with its object obstacles where they are believed.
    pub fn apply(&self, scene: CollisionScene) -> CollisionScene {
        if self.is_exact() {
            return scene;
        }
        scene.moved(|owner| match owner {
            Owner::Object(i) => self.delta(ObjectId(i)),
            Owner::RobotLink(_) => None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slhap_sim::Scene;
    use slhap_sim::query::Exclusions;

    #[test]
    fn a_seen_hub_moves_its_studs_in_the_believed_scene() {
        let world = World::new(&Scene::default_scene().unwrap()).unwrap();
        let (nut, hub, stud) = (world.id("nut 1").unwrap(), world.id("right hub").unwrap(), world.id("right hub stud 1").unwrap());
        let scene = world.collision_scene(nut, &Exclusions { robot: true, ..Default::default() }).unwrap();
        // The nut 5 mm beside the stud's axis, halfway up: in the stud in the physics.
        let on = world.object_pose(stud) * Isometry3::translation(0.005, 0.0, 0.02);
        assert!(scene.collides(&on));
        // The hub seen 5 mm that way: that pose is on the believed stud's axis, in the bore's
        // 1 mm clearance.
        let shift = world.object_pose(stud).rotation * nalgebra::Vector3::new(0.005, 0.0, 0.0);
        let seen = BTreeMap::from([(hub, Isometry3::translation(shift.x, shift.y, shift.z) * world.object_pose(hub))]);
        let belief = Belief::from_seen(&world, &seen);
        assert!(!belief.is_exact());
        assert!(belief.delta(stud).is_some() && belief.delta(nut).is_none());
        let believed_stud = belief.pose(stud).unwrap();
        assert!((believed_stud.translation.vector - world.object_pose(stud).translation.vector - shift).norm() < 1e-12);
        let believed = belief.apply(scene.clone());
        assert!(!believed.collides(&on));
        // The true axis is 5 mm off the believed stud: in it.
        let true_axis = world.object_pose(stud) * Isometry3::translation(0.0, 0.0, 0.02);
        assert!(!scene.collides(&true_axis) && believed.collides(&true_axis));
        assert!(Belief::exact().apply(scene).collides(&on));
    }
}
