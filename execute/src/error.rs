//! The error type of execution: what could not be set up or run, naming the object, the file or
//! the step and what was expected. A primitive that runs and fails is no error: it is a
//! [`Failure`](crate::verdict::Failure) in its result.

use std::path::PathBuf;

/// Everything that can go wrong before or around an execution.
#[derive(Debug, thiserror::Error)]
pub enum ExecuteError {
    /// The simulation refused something (a scene, a pose, a missing object).
    #[error(transparent)]
    Sim(#[from] slhap_sim::SimError),
    /// A scene file (or a recording's attached scene) cannot be loaded.
    #[error(transparent)]
    Scene(#[from] slhap_sim::scene::SceneError),
    /// A plan's preconditions or a scene's plan does not fit.
    #[error(transparent)]
    Plan(#[from] slhap_sim::task::PlanError),
    /// A demonstration could not be made.
    #[error(transparent)]
    Demo(#[from] slhap_sim::demonstration::DemoError),
    /// A recording could not be read.
    #[error(transparent)]
    Read(#[from] slhap_recorder::read::ReadError),
    /// A folder of recordings could not be used.
    #[error(transparent)]
    Dataset(#[from] slhap_recorder::DatasetError),
    /// A recording could not be written.
    #[error(transparent)]
    Write(#[from] slhap_recorder::write::WriteError),
    /// Primitive identification refused its input.
    #[error(transparent)]
    Identify(#[from] slhap_learning::identify::IdentifyError),
    /// TSR learning refused its input.
    #[error(transparent)]
    Tsr(#[from] slhap_learning::tsr::TsrError),
    /// A planner refused its input.
    #[error(transparent)]
    Planner(#[from] slhap_learning::plan::PlanError),
    /// The relevance recommender refused its input.
    #[error(transparent)]
    Relevance(#[from] slhap_learning::relevance::RelevanceError),
    /// Hierarchy learning or expansion refused its input.
    #[error("{0}")]
    Hierarchy(String),
    /// A file or folder could not be used.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// Input that does not fit: the message names it and what was expected.
    #[error("{0}")]
    Invalid(String),
    /// A demonstrated trajectory that cannot be learned from: a pose deep in the scene (the
    /// message names the recording, the pose and what it is inside).
    #[error("{0}")]
    Unusable(String),
    /// An error with what was being done when it happened.
    #[error("{context}: {source}")]
    Context {
        /// What was being done.
        context: String,
        /// The error.
        source: Box<ExecuteError>,
    },
}

impl ExecuteError {
    /// Input that does not fit (the message names it and what was expected).
    pub fn invalid(message: impl Into<String>) -> ExecuteError {
        ExecuteError::Invalid(message.into())
    }

    /// A hierarchy error (the learner's errors have several types).
    pub fn hierarchy(e: impl std::fmt::Display) -> ExecuteError {
        ExecuteError::Hierarchy(e.to_string())
    }
}

/// The results of this crate.
pub type Result<T, E = ExecuteError> = std::result::Result<T, E>;

/// Adds what was being done to an error, or turns a missing value into one.
pub trait Context<T> {
    /// The error (or `None`) with `context()` in front.
    fn context_with(self, context: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: Into<ExecuteError>> Context<T> for std::result::Result<T, E> {
    fn context_with(self, context: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| ExecuteError::Context { context: context(), source: Box::new(e.into()) })
    }
}

impl<T> Context<T> for Option<T> {
    fn context_with(self, context: impl FnOnce() -> String) -> Result<T> {
        self.ok_or_else(|| ExecuteError::Invalid(context()))
    }
}

/// An [`ExecuteError::Invalid`] with a formatted message.
#[macro_export]
macro_rules! invalid {
    ($($t:tt)*) => { $crate::ExecuteError::Invalid(format!($($t)*)) };
}

/// Returns an [`ExecuteError::Invalid`] with a formatted message.
#[macro_export]
macro_rules! bail {
    ($($t:tt)*) => { return Err($crate::ExecuteError::Invalid(format!($($t)*)).into()) };
}

impl From<slhap_learning::hierarchy::ExpandError> for ExecuteError {
    fn from(e: slhap_learning::hierarchy::ExpandError) -> Self {
        ExecuteError::Hierarchy(e.to_string())
    }
}

impl From<slhap_learning::hierarchy::RecordingError> for ExecuteError {
    fn from(e: slhap_learning::hierarchy::RecordingError) -> Self {
        ExecuteError::Hierarchy(e.to_string())
    }
}
