//! Showing a recorded state without simulating it: the inverse of a trace sample, for
//! rendering recordings (the LeRobot export's videos).

use super::World;
use super::trace::trace_joint_names;
use crate::error::SimError;
use crate::robot::BasePose;
use nalgebra::Isometry3;

impl World {
    /// Puts the world in a recorded state, at rest: each frame `frame_names[i]` that names a
    /// movable object at `poses[i]`, the frame `"hand"` as the hand's pose, and the youBot in
    /// the configuration of `joints` (positions named as [`trace_joint_names`]). Frames that
    /// were not seen (`None`), fixed objects and robot links are left as they are. Collider
    /// positions follow at once, so queries and the renderer see the state.
    pub fn show(
        &mut self,
        frame_names: &[String],
        poses: &[Option<Isometry3<f64>>],
        joints: Option<(&[String], &[f64])>,
    ) -> Result<(), SimError> {
        for (name, pose) in frame_names.iter().zip(poses) {
            let Some(pose) = pose else { continue };
            if name == "hand" {
                if self.hand.is_some() {
                    self.teleport_hand(pose)?;
                }
            } else if let Ok(id) = self.id(name) {
                if self.scene.objects[id.0].is_dynamic() {
                    self.set_object_pose(id, pose)?;
                }
            }
        }
        if let (Some((names, positions)), true) = (joints, self.robot.is_some()) {
            let wanted = trace_joint_names();
            let mut q = Vec::with_capacity(wanted.len());
            for w in &wanted {
                let i = names
                    .iter()
                    .position(|n| n == w)
                    .ok_or_else(|| SimError::Invalid { what: "joint state".into(), why: format!("no joint `{w}` among {names:?}") })?;
                q.push(*positions.get(i).ok_or_else(|| SimError::Invalid {
                    what: "joint state".into(),
                    why: format!("{} names but {} positions", names.len(), positions.len()),
                })?);
            }
            self.teleport_youbot(&BasePose::new(q[7], q[8], q[9]), &[q[0], q[1], q[2], q[3], q[4]], [q[5], q[6]])?;
        }
        self.physics.bodies.propagate_modified_body_positions_to_colliders(&mut self.physics.colliders);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::robot::BasePose;
    use crate::{Scene, World};

    #[test]
    fn a_shown_trace_sample_gives_back_its_poses_and_a_bad_joint_state_is_refused() {
        let scene = Scene::default_scene().unwrap();
        let mut a = World::new(&scene).unwrap();
        let nut = a.id("nut 1").unwrap();
        let mut p = a.object_pose(nut);
        p.translation.vector.z += 0.2;
        a.set_object_pose(nut, &p).unwrap();
        a.teleport_youbot(&BasePose::new(0.1, -0.2, 0.3), &[2.5, 1.0, -2.0, 1.5, 2.9], [0.004, 0.006]).unwrap();
        let s = a.trace_sample();
        let names = a.trace_frame_names();
        let mut b = World::new(&scene).unwrap();
        let poses: Vec<_> = s.poses.iter().map(|p| Some(*p)).collect();
        b.show(&names, &poses, Some((&s.joints.names, &s.joints.positions))).unwrap();
        assert!((b.object_pose(nut).translation.vector - p.translation.vector).norm() < 1e-6);
        let (la, lb) = (a.youbot_link_poses().unwrap(), b.youbot_link_poses().unwrap());
        for ((n, x), (_, y)) in la.iter().zip(&lb) {
            assert!((x.translation.vector - y.translation.vector).norm() < 1e-4, "{n}: {x} vs {y}");
        }
        let err = b.show(&names, &poses, Some((&s.joints.names[1..], &s.joints.positions[1..]))).unwrap_err();
        assert!(err.to_string().contains("joint"), "{err}");
    }
}
