//! Which snapshot a value comes from (a demonstration's start or end, or the new state given
//! for prediction), for error messages.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Which of a demonstration's two snapshots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// The start snapshot.
    Start,
    /// The end snapshot.
    End,
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Phase::Start => "start",
            Phase::End => "end",
        })
    }
}

/// Names a snapshot in error messages: a demonstration's, or the new state given for prediction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SnapshotRef {
    /// Snapshot `phase` of demonstration `index` (0-based, in the order given).
    Demonstration {
        /// Position of the demonstration in the input list.
        index: usize,
        /// Start or end.
        phase: Phase,
    },
    /// The new state given to goal prediction or to a goal check.
    Query {
        /// Start (the new start state) or end (the state reached).
        phase: Phase,
    },
}

impl fmt::Display for SnapshotRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SnapshotRef::Demonstration { index, phase } => {
                write!(f, "demonstration {index}, {phase} snapshot")
            }
            SnapshotRef::Query { phase } => write!(f, "new {phase} snapshot"),
        }
    }
}
