//! The error type of primitive identification: every bad input names where it is and what was expected.

/// Everything that can go wrong in `identify` on input that comes from a user or a file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// A field of one occurrence of one primitive is malformed.
    #[error("primitive {primitive:?}, occurrence {occurrence}: {field}: expected {expected}")]
    Occurrence {
        /// The primitive's name.
        primitive: String,
        /// Index of the occurrence in the primitive's list.
        occurrence: usize,
        /// The offending field (with a sample index where it helps).
        field: String,
        /// What a valid value looks like.
        expected: String,
    },
    /// A primitive is malformed as a whole (no occurrences, duplicate name, ...).
    #[error("primitive {primitive:?}: expected {expected}")]
    Primitive {
        /// The primitive's name.
        primitive: String,
        /// What a valid value looks like.
        expected: String,
    },
    /// A configuration value is out of range.
    #[error("config {field}: expected {expected}")]
    Config {
        /// The offending configuration field.
        field: String,
        /// What a valid value looks like.
        expected: String,
    },
    /// An argument of a low-level algorithm (SAX, DTW, ...) is out of range.
    #[error("{field}: expected {expected}")]
    Argument {
        /// The offending argument.
        field: String,
        /// What a valid value looks like.
        expected: String,
    },
    /// A demonstration's narration cannot be used: no narration, an
    /// utterance the grammar cannot parse, or a reference object that is not
    /// tracked.
    #[error("{demo}: {problem}")]
    Narration {
        /// The demonstration (file or label).
        demo: String,
        /// What is wrong, naming the utterance and its time.
        problem: String,
    },
    /// One user's recordings cannot be identified (none, or a scene that does not load).
    #[error("user {user}: {problem}")]
    User {
        /// The user.
        user: String,
        /// What is wrong.
        problem: String,
    },
    /// Ground truth handed to the evaluation does not fit the identification.
    #[error("ground truth {field}: expected {expected}")]
    Truth {
        /// The offending ground-truth field.
        field: String,
        /// What a valid value looks like.
        expected: String,
    },
}

impl IdentifyError {
    /// Shorthand for an [`IdentifyError::Argument`].
    pub fn argument(field: impl Into<String>, expected: impl Into<String>) -> Self {
        Self::Argument { field: field.into(), expected: expected.into() }
    }

    /// Shorthand for an [`IdentifyError::Config`].
    pub fn config(field: impl Into<String>, expected: impl Into<String>) -> Self {
        Self::Config { field: field.into(), expected: expected.into() }
    }

    /// Shorthand for an [`IdentifyError::Truth`].
    pub fn truth(field: impl Into<String>, expected: impl Into<String>) -> Self {
        Self::Truth { field: field.into(), expected: expected.into() }
    }
}
