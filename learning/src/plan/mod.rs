//! Motion planners for the moving object (section 6.2 of seed 000, Table 1): RRT-Connect, bridge
//! sampling, and CBiRRT with TSR constraints, generic over the configuration space, the validity
//! checker and the constraint projection, so that the robot arm's IK projection plugs in.
//!
//! Every planner is seeded, bounded by an iteration limit and by the caller's `should_stop`
//! closure (the library never reads the clock), shortcuts its path keeping the constraint, and
//! re-checks the returned path edge by edge with `motion_free`.

pub mod bidirectional;
pub mod bridge;
pub mod error;
pub mod euclidean_space;
pub mod extend;
pub mod ik_projector;
pub mod outcome;
pub mod projector;
pub mod recheck;
pub mod sampler;
pub mod se3_space;
pub mod sequence;
pub mod shortcut;
pub mod space;
pub mod tree;
pub mod tsr_set;
pub mod tsr_union;
pub mod validity;
pub mod variants;

pub use bidirectional::plan_bidirectional;
pub use bridge::{BridgeParams, BridgeSampler};
pub use error::PlanError;
pub use euclidean_space::EuclideanSpace;
pub use ik_projector::{IkParams, IkProjector, Kinematics};
pub use outcome::{ExtendParams, PlanOutcome, PlanStats, PlanStatus, PlannerParams};
pub use projector::{Projector, Unconstrained};
pub use sampler::{StateSampler, UniformSampler};
pub use se3_space::Se3Space;
pub use sequence::plan_through;
pub use space::ConfigurationSpace;
pub use tsr_set::TsrSet;
pub use tsr_union::TsrUnion;
pub use validity::{Counted, Validity};
pub use variants::{Constraints, SamplerKind, Variant, leg_constraints, plan_variant};
