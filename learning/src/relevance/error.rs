//! The errors of the relevance recommender: every one names the file entry, snapshot or value at fault.

use crate::relevance::snapshot_ref::SnapshotRef;

/// Everything that can go wrong in `relevance`, each variant naming what was expected.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RelevanceError {
    /// The knowledge-base TOML does not parse or has fields of the wrong shape.
    #[error("knowledge base: {0}")]
    KnowledgeBaseSyntax(String),
    /// A template lists a feature that the knowledge base does not define.
    #[error("knowledge base: template '{template}' names unknown feature '{feature}'")]
    UnknownFeature {
        /// The template at fault.
        template: String,
        /// The feature name it lists.
        feature: String,
    },
    /// A part's `moved_if` list names a feature that the knowledge base does not define.
    #[error("knowledge base: part '{part}' names unknown feature '{feature}' in moved_if")]
    UnknownPartFeature {
        /// The part at fault.
        part: String,
        /// The feature name it lists.
        feature: String,
    },
    /// A template names a part that the knowledge base does not declare.
    #[error("knowledge base: template '{template}' names unknown part '{part}'")]
    UnknownPart {
        /// The template at fault.
        template: String,
        /// The part name it gives.
        part: String,
    },
    /// A feature refers to a frame role that the knowledge base does not declare.
    #[error("knowledge base: feature '{feature}' names unknown role '{role}' (declared roles: {declared})")]
    UnknownRole {
        /// The feature at fault.
        feature: String,
        /// The role it names.
        role: String,
        /// The declared roles, comma separated.
        declared: String,
    },
    /// A feature definition is malformed (missing or inapplicable field, bad value).
    #[error("knowledge base: feature '{feature}': {problem}")]
    InvalidFeature {
        /// The feature at fault.
        feature: String,
        /// What is wrong and what was expected.
        problem: String,
    },
    /// A template definition is malformed (no features, repeated feature).
    #[error("knowledge base: template '{template}': {problem}")]
    InvalidTemplate {
        /// The template at fault.
        template: String,
        /// What is wrong and what was expected.
        problem: String,
    },
    /// Two entries of the same kind share a name.
    #[error("knowledge base: two {what} entries are named '{name}'")]
    Duplicate {
        /// Which kind of entry: role, feature, part, template.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A template name asked for is not in the knowledge base.
    #[error("unknown template '{0}'")]
    UnknownTemplate(String),
    /// Start and end snapshot lists of different lengths.
    #[error("{starts} start snapshots but {ends} end snapshots, expected one of each per demonstration")]
    MismatchedSnapshots {
        /// Number of start snapshots.
        starts: usize,
        /// Number of end snapshots.
        ends: usize,
    },
    /// Fewer demonstrations than the method needs.
    #[error("need at least {need} demonstrations, got {got}")]
    TooFewDemonstrations {
        /// How many were given.
        got: usize,
        /// How many are needed.
        need: usize,
    },
    /// A value a feature needs is absent or null (a lost marker) in a snapshot.
    #[error("{at}: value '{key}' is missing or null (needed by feature '{feature}')")]
    MissingValue {
        /// Which snapshot.
        at: SnapshotRef,
        /// The snapshot key, e.g. `object_1_x`.
        key: String,
        /// The feature that needs it.
        feature: String,
    },
    /// A snapshot value is NaN or infinite.
    #[error("{at}: value '{key}' is {value}, expected a finite number (needed by feature '{feature}')")]
    NonFinite {
        /// Which snapshot.
        at: SnapshotRef,
        /// The snapshot key.
        key: String,
        /// The value found.
        value: f64,
        /// The feature that needs it.
        feature: String,
    },
    /// A frame's quaternion is far from unit length.
    #[error("{at}: quaternion of frame '{frame}' has norm {norm}, expected 1 within 0.1 (needed by feature '{feature}')")]
    BadQuaternion {
        /// Which snapshot.
        at: SnapshotRef,
        /// The frame whose `_ox.._ow` values are at fault.
        frame: String,
        /// The norm found.
        norm: f64,
        /// The feature that needs it.
        feature: String,
    },
    /// A role has no frame: neither the experiment nor the knowledge base names one.
    #[error("role '{role}' has no frame: the experiment's frame roles must name it (needed by feature '{feature}')")]
    UnmappedRole {
        /// The role, e.g. `object_1`.
        role: String,
        /// The feature that needs it.
        feature: String,
    },
    /// The labels TOML does not parse or has fields of the wrong shape.
    #[error("labels: {0}")]
    LabelsSyntax(String),
    /// A labels entry is inconsistent with the knowledge base or the Likert scale.
    #[error("labels: experiment '{experiment}': {problem}")]
    InvalidLabels {
        /// The experiment at fault.
        experiment: String,
        /// What is wrong and what was expected.
        problem: String,
    },
    /// A configuration or evaluation parameter is out of range.
    #[error("configuration: {0}")]
    InvalidConfig(String),
}

/// Result type of the relevance module.
pub type Result<T> = std::result::Result<T, RelevanceError>;

/// `Ok(None)` where `r` failed only because a value is missing or null (a lost marker, an
/// unpublished joint), so the caller can leave that snapshot out; every other error stays one.
pub fn unless_missing<T>(r: Result<T>) -> Result<Option<T>> {
    match r {
        Ok(v) => Ok(Some(v)),
        Err(RelevanceError::MissingValue { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}
