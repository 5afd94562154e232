#![doc = include_str!("../README.md")]
//! slhap-execute: everything the youBot does in the slhap world. It sees the world through the
//! learned skills and the perceived poses, never the scene file's geometry of a goal or the
//! demonstrations' ground truth; it prints nothing and reports progress through callbacks.
//!
//! - [`drive`]: moving base, arm and fingers (joint-space moves, tracked paths, transitions).
//! - [`belief`]: where the robot believes the objects are, from what it perceives.
//! - [`collision`]: the robot (and what it holds) against the scene, for the planners.
//! - [`reach`]: inverse kinematics along gripper paths, with the base placed.
//! - [`grasp`]: grasps of a nut and of the wheel's knob.
//! - [`held_start`]: start states with an object in the hand, for the environments.
//! - [`feasibility`]: the world-backed checks the learners' traits need, and perturbed scenes.
//! - [`planning`]: planning an object's path with a learned TSR chain, as in Table 1.
//! - [`table1`]: Table 1 of seed 000, the planner variants over seeded trials.
//! - [`skill`]: skills learned from identified demonstrations (TSR chains).
//! - [`passage`]: the passage of a learned insertion or removal, read off its TSR chain.
//! - [`primitives`]: executing one primitive and its verdict ([`verdict`]).
//! - [`scenario`]: episodes in a scene and its perturbations.
//! - [`initial_state`]: the check that a scene starts as its file says.
//! - [`tasks`]: executing HTN tasks and taught commands.
//! - [`experiments`]: the four move experiments of seed 002 (pools of demonstrations, evaluation).
//! - [`moves`]: move goals of the relevance recommender, reached by the youBot.
//! - [`episode`]: recording an execution or an agent's episode as MCAP.
//! - [`validate`]: the closed-loop check of learned skills, for tests and Python.
#![warn(missing_docs)]

pub mod belief;
pub mod collision;
pub mod drive;
pub mod episode;
pub mod error;
pub mod experiments;
pub mod feasibility;
pub mod grasp;
pub mod handling;
pub mod held_start;
pub mod initial_state;
pub mod moves;
pub mod opening;
pub mod passage;
pub mod passage_problem;
pub mod planning;
pub mod primitives;
pub mod reach;
pub mod scenario;
pub mod skill;
pub mod table1;
pub mod tasks;
pub mod validate;
pub mod verdict;
pub mod wilson;

pub use error::{ExecuteError, Result};

pub use slhap_sim::progress::{Counter, Progress, ProgressFn, quiet};
