//! The youBot's kinematic model (SI, f64): base pose on the floor plus five
//! arm joints and two fingers, forward kinematics of the fingertip and of
//! every link, the fingertip Jacobian over base and arm, and the gravity
//! torques of the arm joints.

use super::tree::{JointKind, KinematicTree};
use crate::scene::SceneError;
use nalgebra::{Isometry3, SMatrix, Translation3, UnitQuaternion, Vector3};

/// Height of base_link's origin above the floor (m): wheel radius 0.0475 +
/// 0.034 from the wheel axes to base_link (facts file section 1).
pub const BASE_HEIGHT: f64 = 0.0815;

/// URDF names of the arm joints 1–5.
pub const ARM_JOINTS: [&str; 5] = ["arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5"];
/// URDF names of the finger joints (left, right).
pub const FINGER_JOINTS: [&str; 2] = ["gripper_finger_joint_l", "gripper_finger_joint_r"];
/// URDF name of the base link.
pub const BASE_LINK: &str = "base_link";
/// URDF name of the fingertip frame.
pub const TIP_LINK: &str = "gripper_tip_link";

/// Pose of the base on the floor.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct BasePose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad).
    pub yaw: f64,
}

impl BasePose {
    /// Creates a base pose.
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        BasePose { x, y, yaw }
    }

    /// The pose of base_link in the world.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(self.x, self.y, BASE_HEIGHT), UnitQuaternion::from_euler_angles(0.0, 0.0, self.yaw))
    }
}

/// The youBot's kinematic model.
#[derive(Debug, Clone)]
pub struct YoubotModel {
    /// The whole kinematic tree.
    pub tree: KinematicTree,
    /// Tree indices of arm joints 1–5.
    pub arm: [usize; 5],
    /// Tree indices of the finger joints.
    pub fingers: [usize; 2],
    /// Tree index of the fingertip link.
    pub tip: usize,
    /// Position limits of the arm joints (rad).
    pub arm_limits: [(f64, f64); 5],
    /// Position limits of the fingers (m).
    pub finger_limits: [(f64, f64); 2],
    /// Effort limits of the arm joints (N·m).
    pub arm_effort: [f64; 5],
}

impl YoubotModel {
    /// Builds the model from a validated URDF, checking it has the youBot's
    /// joints and links.
    pub fn from_urdf(robot: &urdf_rs::Robot, file: &str) -> Result<YoubotModel, SceneError> {
        let tree = KinematicTree::from_urdf(robot);
        let missing = |what: &str, name: &str| {
            SceneError::new(file, None, format!("{what} \"{name}\""), "the youBot model needs it; it is not in the URDF")
        };
        let mut arm = [0; 5];
        let mut arm_limits = [(0.0, 0.0); 5];
        let mut arm_effort = [0.0; 5];
        for (i, n) in ARM_JOINTS.iter().enumerate() {
            arm[i] = tree.joint(n).ok_or_else(|| missing("joint", n))?;
            let j = &tree.joints[arm[i]];
            if j.kind != JointKind::Revolute {
                return Err(SceneError::new(file, None, format!("joint \"{n}\""), "expected a revolute joint"));
            }
            arm_limits[i] = j.limits.unwrap_or((-std::f64::consts::PI, std::f64::consts::PI));
            arm_effort[i] = j.effort;
        }
        let mut fingers = [0; 2];
        let mut finger_limits = [(0.0, 0.0); 2];
        for (i, n) in FINGER_JOINTS.iter().enumerate() {
            fingers[i] = tree.joint(n).ok_or_else(|| missing("joint", n))?;
            let j = &tree.joints[fingers[i]];
            if j.kind != JointKind::Prismatic {
                return Err(SceneError::new(file, None, format!("joint \"{n}\""), "expected a prismatic joint"));
            }
            finger_limits[i] = j.limits.unwrap_or((0.0, 0.0));
        }
        let tip = tree.link(TIP_LINK).ok_or_else(|| missing("link", TIP_LINK))?;
        if tree.links[tree.root].name != BASE_LINK {
            return Err(SceneError::new(file, None, "robot", format!("expected the root link to be \"{BASE_LINK}\"")));
        }
        for (i, &j) in arm.iter().enumerate() {
            if !tree.is_below(tip, j) {
                return Err(SceneError::new(file, None, format!("joint \"{}\"", ARM_JOINTS[i]), "is not on the path to the fingertip"));
            }
        }
        Ok(YoubotModel { tree, arm, fingers, tip, arm_limits, finger_limits, arm_effort })
    }

    fn joint_vector(&self, arm: &[f64; 5], fingers: [f64; 2]) -> Vec<f64> {
        let mut q = vec![0.0; self.tree.joints.len()];
        for i in 0..5 {
            q[self.arm[i]] = arm[i];
        }
        for i in 0..2 {
            q[self.fingers[i]] = fingers[i];
        }
        q
    }

    /// World poses of every link (in tree order).
    pub fn link_poses(&self, base: &BasePose, arm: &[f64; 5], fingers: [f64; 2]) -> Vec<Isometry3<f64>> {
        self.tree.link_poses(&base.to_isometry(), &self.joint_vector(arm, fingers))
    }

    /// World pose of the fingertip frame.
    pub fn tip_pose(&self, base: &BasePose, arm: &[f64; 5]) -> Isometry3<f64> {
        self.link_poses(base, arm, [0.0; 2])[self.tip]
    }

    /// World origin and axis of each arm joint, and the fingertip pose.
    fn arm_axes(&self, base: &BasePose, arm: &[f64; 5]) -> ([(Vector3<f64>, Vector3<f64>); 5], Isometry3<f64>, Vec<Isometry3<f64>>) {
        let poses = self.link_poses(base, arm, [0.0; 2]);
        let mut axes = [(Vector3::zeros(), Vector3::zeros()); 5];
        for i in 0..5 {
            let j = &self.tree.joints[self.arm[i]];
            // The joint frame is the parent's frame times the origin; the
            // rotation about the axis does not move the axis.
            let frame = poses[j.parent] * j.origin;
            axes[i] = (frame.translation.vector, frame.rotation * j.axis.into_inner());
        }
        (axes, poses[self.tip], poses)
    }

    /// The fingertip's geometric Jacobian: rows are linear (3) then angular
    /// (3) velocity in the world frame; columns are base x, base y, base yaw
    /// and arm joints 1–5.
    pub fn jacobian(&self, base: &BasePose, arm: &[f64; 5]) -> SMatrix<f64, 6, 8> {
        let (axes, tip, _) = self.arm_axes(base, arm);
        let p = tip.translation.vector;
        let mut j = SMatrix::<f64, 6, 8>::zeros();
        j[(0, 0)] = 1.0;
        j[(1, 1)] = 1.0;
        let z = Vector3::z();
        let lin = z.cross(&(p - Vector3::new(base.x, base.y, 0.0)));
        j.fixed_view_mut::<3, 1>(0, 2).copy_from(&lin);
        j.fixed_view_mut::<3, 1>(3, 2).copy_from(&z);
        for (i, (o, a)) in axes.iter().enumerate() {
            j.fixed_view_mut::<3, 1>(0, 3 + i).copy_from(&a.cross(&(p - o)));
            j.fixed_view_mut::<3, 1>(3, 3 + i).copy_from(a);
        }
        j
    }

    /// Torque (N·m) gravity exerts on each arm joint about its axis; a motor
    /// holds the arm still by applying the opposite.
    pub fn gravity_torques(&self, base: &BasePose, arm: &[f64; 5], fingers: [f64; 2]) -> [f64; 5] {
        let poses = self.link_poses(base, arm, fingers);
        let (axes, _, _) = self.arm_axes(base, arm);
        let g = Vector3::new(0.0, 0.0, -9.81);
        let mut tau = [0.0; 5];
        for (i, (o, a)) in axes.iter().enumerate() {
            for (l, link) in self.tree.links.iter().enumerate() {
                if link.mass > 0.0 && self.tree.is_below(l, self.arm[i]) {
                    let c = poses[l] * nalgebra::Point3::from(link.com);
                    tau[i] += a.dot(&(c.coords - o).cross(&(g * link.mass)));
                }
            }
        }
        tau
    }

    /// Clamps arm joint positions into their limits.
    pub fn clamp_arm(&self, arm: &mut [f64; 5]) {
        for i in 0..5 {
            let (lo, hi) = self.arm_limits[i];
            arm[i] = arm[i].clamp(lo, hi);
        }
    }

    /// Whether every arm joint is within its limits (with `tol` rad slack).
    pub fn within_limits(&self, arm: &[f64; 5], tol: f64) -> bool {
        (0..5).all(|i| arm[i] >= self.arm_limits[i].0 - tol && arm[i] <= self.arm_limits[i].1 + tol)
    }
}

/// The candle configuration: the arm straight up (facts file section 2).
pub const CANDLE: [f64; 5] = [2.9496, 1.1345, -2.5482, 1.7890, 2.9234];

/// The forward-reaching posture: the arm over the front of the base, gripper down, the seed of
/// the IK for grasps in front of the robot and the posture it travels in.
pub const FORWARD: [f64; 5] = [2.95, 1.5, -1.4, 3.0, 2.95];

/// The youBot's named postures, for commands and docs.
pub const POSTURES: [(&str, [f64; 5]); 2] = [("candle", CANDLE), ("forward", FORWARD)];
