#![doc = include_str!("../README.md")]
//! slhap-learning: the learners of slhap. They take values and return
//! values: no files, no printing, no clock.
//!
//! - [`hierarchy`]: SLHAP hierarchy learning (HTNs from narrated primitives
//!   with the data-flow and parts heuristics), simulated teachers, the
//!   teaching dialogue.
//! - [`identify`]: primitive identification from narrated demonstrations
//!   (SAX, Sequitur, motif ranking, global selection, DTW) and its scoring.
//! - [`tsr`]: task-space-region constraints learned from one demonstration.
//! - [`plan`]: RRT-Connect, bridge sampling and CBiRRT.
//! - [`relevance`]: the relevance-template recommender for the youBot
//!   *move* primitive.
//! - [`track`]: motion-capture tracks with single-frame outliers removed.
#![warn(missing_docs)]

pub mod hierarchy;
pub mod identify;
pub mod plan;
pub mod relevance;
pub mod track;
pub mod tsr;
