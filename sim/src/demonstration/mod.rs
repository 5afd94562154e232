//! Demonstrations: what a recording holds, and the synthetic demonstrator
//! that produces them.

mod check;
mod demonstrator;
mod mocap;
mod moves;
mod narrator;
mod noise_kind;
mod path;
mod record;
mod user;
mod visuals;

pub use check::{Interpenetration, deepest_interpenetration};
pub use demonstrator::{DemoConfig, DemoError, demonstrate, demonstrate_as_user};
pub use moves::{
    ARM_GOAL, BASE_FROM_OBJECT, BASE_GOAL, MoveExperiment, OBJECT_1, OBJECT_2, TIP_ABOVE_OBJECT, demonstrate_moves, feature_snapshot,
};
pub use noise_kind::{LevelError, NoiseKind};
pub use record::{
    DemoMeta, Demonstration, FeatureSnapshot, JointStateSample, MocapFrame, NarrationTruth, NoiseParams, OCCLUSION_SECONDS, OUTLIER_JUMP,
    POSE_SUFFIXES, PrimitiveSpan, QUATERNION_NORM_TOLERANCE, RecordKind, SnapshotPhase, UserRecordings, Utterance, VisualKind, VisualShape,
};
pub use user::{UserStyle, demo_seed, user_name};
pub use visuals::scene_visuals;
