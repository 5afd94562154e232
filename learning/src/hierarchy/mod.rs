//! Hierarchy learning (SLHAP sec. 4): HTNs learned from narrated primitives with the
//! data-flow and parts heuristics, their execution against a symbolic scene state,
//! export (JSON, Graphviz DOT, tree layout, HDDL), simulated teachers with the study of
//! sec. 4.2, and the interactive teaching dialogue.

pub mod catalog;
pub mod dialogue;
pub mod dot;
pub mod expand;
pub mod generalise;
pub mod hddl;
pub mod heuristics;
pub mod htn;
pub mod layout;
pub mod learner;
pub mod narrated;
pub mod network;
pub mod recording;
pub mod significance;
pub mod state;
pub mod study;
pub mod teacher;
pub mod tire_rotation;

pub use catalog::{CatalogError, CatalogObject, ObjectCatalog};
pub use dialogue::{Dialogue, Reply, parse_task_command};
pub use dot::to_dot;
pub use expand::{ExpandError, Expansion, StartEvent, bind_by_kind, expand};
pub use hddl::{HddlError, HddlExport, HddlOptions, HddlProfile, to_hddl};
pub use htn::{Arg, Body, Htn, HtnError, Param, Subtask, TaskDef, TaskNode, TaskRef};
pub use layout::{LayoutBox, LayoutStyle, TreeLayout, layout};
pub use learner::{Answer, LearnError, Learner, LearnerStats, Question, Turn};
pub use narrated::{Exchange, NarratedSession, group_name, learn_from_narration};
pub use network::{NetworkError, Plan, PlanFileError, TaskNetwork, commanded, demonstrated, from_command};
pub use recording::{RecordingError, learn_narrated, narrated_calls, scene_state};
pub use state::{GoalConfig, Location, SceneState, StateError};
pub use study::{Condition, Hypothesis, HypothesisTest, StudyConfig, StudyError, StudyResult, TeacherRecord, run_study};
pub use teacher::{TeacherPopulation, TeacherStyle, achieves_goal, teach};
pub use tire_rotation::{Concept, TireRotation};
