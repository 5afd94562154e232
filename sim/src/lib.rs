#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
pub mod angle;
pub mod demonstration;
pub mod error;
pub mod geometry;
pub mod perception;
pub mod predicates;
pub mod progress;
pub mod query;
pub mod render;
pub mod robot;
pub mod scene;
pub mod seed;
pub mod task;
pub mod units;
pub mod world;

pub use error::SimError;
pub use scene::{ObjectId, ObjectKind, Scene, SceneError};
pub use world::World;
