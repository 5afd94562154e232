//! The KUKA youBot: its kinematic model from the URDF, inverse kinematics,
//! minimum-jerk references, and the multibody in the physics world.

mod ik;
mod model;
mod trajectory;
mod tree;
mod youbot;

pub use ik::{IkError, IkOptions, IkSolution, IkTarget, Orientation, solve as solve_ik};
pub use model::{ARM_JOINTS, BASE_HEIGHT, BASE_LINK, BasePose, CANDLE, FINGER_JOINTS, FORWARD, POSTURES, TIP_LINK, YoubotModel};
pub use trajectory::{MinJerk, min_jerk};
pub use tree::{JointKind, KinematicTree, TreeJoint, TreeLink};
pub use youbot::{ArmGains, BASE_ACCEL, BASE_MAX_SPEED, BASE_MAX_YAW_RATE, FINGER_GAINS, RobotLink, RobotState, Youbot};
