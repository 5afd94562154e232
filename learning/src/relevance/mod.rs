//! Relevance-template recommender for the youBot *move* primitive (seed 002, Nair: "Use of Recommender System in Robotics").
//!
//! From a few demonstrations, each a start and an end snapshot of recorded features, decide
//! *what to imitate*: which template of an expert knowledge base (features grouped by part,
//! effect metric and type; Table 2) explains the demonstrations, then predict that template's
//! goal for a new start state.
//!
//! The flow:
//! 1. `KnowledgeBase` (TOML, `data/move_templates.toml`) and `FrameRoles` (which recorded
//!    frames are tool tip, base, object 1, object 2 in this experiment).
//! 2. `FeatureTable::compute`: every feature on every demonstration's start and end.
//! 3. `Assessment::new`: the three stages of Algorithm 1 per feature (changed? converged?
//!    entropy H(e) and conditional entropy H(e|s) of the quantised start/end table).
//! 4. `rank`: β = −2 log p(f|θ) − αL per template, best first (`recommend` does 2–4).
//! 5. `predict_goal`: the winning template's goal for a new start state; `Goal::check`.
//! 6. `LabelSet` (`data/move_labels.toml`) and `evaluate`: nDCG@1/@3 and win fractions over
//!    random draws of 2–12 demonstrations.
//!
//! Every result is plain serde data; nothing here prints, reads files or reads the clock.

pub mod config;
pub mod entropy;
pub mod error;
pub mod evaluation;
pub mod features;
pub mod goal;
pub mod knowledge_base;
pub mod labels;
pub mod ndcg;
pub mod orientation;
pub mod quantise;
pub mod ranking;
pub mod roles;
pub mod snapshot;
pub mod snapshot_ref;
pub mod stages;
#[cfg(test)]
mod synthetic;

pub use config::{ChangeTest, Measure, RelevanceConfig};
pub use error::{RelevanceError, Result};
pub use evaluation::{EvaluationRow, EvaluationSpec, WinnerCount, WinnerRow, draw_winners, evaluate, top_winner};
pub use features::{CarriedPose, FeatureColumn, FeatureTable};
pub use goal::{FeatureTarget, FrameGoal, Goal, GoalCheck, TargetCheck, predict_goal};
pub use knowledge_base::{FeatureDef, FeatureKind, KnowledgeBase, Metric, Template, TemplateType};
pub use labels::{ExperimentLabels, LabelSet};
pub use ndcg::{dcg_at, ndcg_at};
pub use quantise::Quantiser;
pub use ranking::{Assessment, Ranking, TemplateScore, rank, recommend};
pub use roles::FrameRoles;
pub use snapshot::{Demonstration, Phase, Snapshot};
pub use stages::FeatureRelevance;
