//! Geometric queries for planners and checks: penetration depth, collision
//! of an object at a pose, signed distance, and swept straight SE(3)
//! motions, all through parry in the millimetre world with SI at the
//! interface. None of them uses Rapier's broad phase, so they work on a
//! world that has not stepped and on frozen copies in other threads.

mod collision_scene;
mod penetration;
mod world_queries;

pub use collision_scene::{CollisionScene, Hit};
pub(crate) use penetration::{Piece, piece_depth};
pub use penetration::{penetrating_pairs, penetration_between, signed_distance_between};
pub use world_queries::{DEFAULT_TOLERANCE, Exclusions};
