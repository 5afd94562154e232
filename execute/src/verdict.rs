//! What an executed primitive came to: success by its predicate, or a failure with a class,
//! the predicate that failed and the pose error.

use serde::Serialize;

/// Why a primitive failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureClass {
    /// A planner (CBiRRT for the object, RRT-Connect for a transition) found no path in time.
    PlanningTimeOut,
    /// No base pose and joint path reach the gripper path (within the joint limits, collision-free).
    Ik,
    /// The motion ran but the contacts did not give the intended result (a jammed or knocked
    /// part, the predicate false after settling).
    Contact,
    /// The fingers did not close on the object, or it slipped out.
    Grasp,
    /// The object was not seen (every look occluded).
    Occluded,
}

impl FailureClass {
    /// Every class, in report order.
    pub const ALL: [FailureClass; 5] =
        [FailureClass::PlanningTimeOut, FailureClass::Ik, FailureClass::Contact, FailureClass::Grasp, FailureClass::Occluded];

    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            FailureClass::PlanningTimeOut => "planning time-out",
            FailureClass::Ik => "IK",
            FailureClass::Contact => "contact",
            FailureClass::Grasp => "grasp",
            FailureClass::Occluded => "occluded",
        }
    }
}

/// A failure during execution, before the predicate is checked.
#[derive(Debug, Clone)]
pub struct Failure {
    /// The class.
    pub class: FailureClass,
    /// What happened.
    pub message: String,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.class.name(), self.message)
    }
}

impl std::error::Error for Failure {}

impl Failure {
    /// A failure of `class`.
    pub fn new(class: FailureClass, message: impl Into<String>) -> Failure {
        Failure { class, message: message.into() }
    }
}

/// Errors of the sim (a diverged world, a missing robot) count as contact failures: the
/// physics, not the plan, went wrong.
impl From<slhap_sim::SimError> for Failure {
    fn from(e: slhap_sim::SimError) -> Failure {
        Failure::new(FailureClass::Contact, e.to_string())
    }
}

/// Other errors (a wait that timed out) count as contact failures too.
impl From<crate::ExecuteError> for Failure {
    fn from(e: crate::ExecuteError) -> Failure {
        Failure::new(FailureClass::Contact, e.to_string())
    }
}

/// A scheduled primitive not attempted because an earlier one of its episode failed: it
/// counts as a failure of its own primitive, with the failure that caused it.
#[derive(Debug, Clone, Serialize)]
pub struct Skipped {
    /// The call, e.g. `PutDownNut(nut 1, table)`.
    pub call: String,
    /// The primitive's name.
    pub primitive: String,
    /// The call whose failure stopped the episode.
    pub after: String,
    /// That failure's class.
    pub cause: Option<FailureClass>,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (not attempted: {} failed", self.call, self.after)?;
        match self.cause {
            Some(c) => write!(f, ", {})", c.name()),
            None => write!(f, ")"),
        }
    }
}

/// The outcome of one executed primitive.
#[derive(Debug, Clone, Serialize)]
pub struct PrimitiveResult {
    /// The call, e.g. `Screw(nut 1, left hub stud 1)`.
    pub call: String,
    /// The primitive's name.
    pub primitive: String,
    /// Its predicate held after the settling time.
    pub success: bool,
    /// The predicate checked, e.g. `nut_seated(nut 1, left hub stud 1)`.
    pub predicate: String,
    /// What the predicate measured (or the failure's message).
    pub detail: String,
    /// The class of a failure.
    pub failure: Option<FailureClass>,
    /// Distance (mm) of the object's final position from the primitive's intended end.
    pub position_error_mm: Option<f64>,
    /// Angle (°) between the object's final axis and the intended end's.
    pub axis_error_deg: Option<f64>,
    /// Wall time of planning (CBiRRT, RRT-Connect, IK) (s).
    pub planning_seconds: f64,
    /// Simulated time of the execution (s).
    pub sim_seconds: f64,
}
