//! slhap-env-py: the slhap world as Gymnasium environments. The Rust side
//! (`slhap._native`) holds the environments ([`core::EnvCore`]): the scene,
//! the youBot, the task, the seeded random streams, the observation; one per
//! single env, N stepped in parallel with rayon (the GIL released) per
//! vector env; and the episode recorder. The Python package `slhap`
//! (env_py/python/slhap) subclasses `gymnasium.Env` and
//! `gymnasium.vector.VectorEnv` around them and registers the ids.
#![warn(missing_docs)]

pub mod args;
mod arrays;
pub mod core;
pub mod error;
mod generation;
mod guard;
mod identification;
mod passage;
mod pose;
mod python;
pub mod recording;
pub mod robot;
pub mod task;
mod video;

pub use args::{EnvArgs, EnvKind};
pub use core::{EnvCore, StepOutcome};
pub use error::EnvError;

#[cfg(test)]
mod tests;
