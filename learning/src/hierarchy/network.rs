//! Task networks to execute or hand to a planner: the task instances an HTN learned from a
//! demonstration (its roots), or one learned task a command names ("add three nuts to the
//! right hub"), each with what the HTN's own expansion makes of it from a state.

use super::catalog::ObjectCatalog;
use super::dialogue::parse_task_command;
use super::expand::{ExpandError, Expansion, bind_by_kind, expand};
use super::htn::{Htn, TaskNode, TaskRef};
use super::state::SceneState;
use serde::{Deserialize, Serialize};
use slhap_sim::task::PrimitiveCall;

/// A task network and the HTN's own expansion of it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskNetwork {
    /// What it is, e.g. `add three nuts (right hub)` or `the demonstrated plan`.
    pub label: String,
    /// The tasks in order, each with all its arguments bound (no children).
    pub tasks: Vec<TaskNode>,
    /// The objects the command named (empty for the demonstrated plan).
    pub named: Vec<String>,
    /// The expansion of each task in turn, each from the state the previous one left.
    pub expansions: Vec<Expansion>,
}

impl TaskNetwork {
    /// The expansion's primitive calls, in order.
    pub fn calls(&self) -> Vec<PrimitiveCall> {
        self.expansions.iter().flat_map(|e| e.calls.iter().cloned()).collect()
    }
}

/// A plan of a task network, e.g. an HTN planner's, as a file the youBot can execute
/// (`slhap htn plan` writes it, `slhap validate --plan` runs it).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Plan {
    /// The task network's label.
    pub label: String,
    /// The objects its command named (the hubs whose studs are checked at the end).
    pub named: Vec<String>,
    /// Who made the plan, e.g. `aries`.
    pub planner: String,
    /// The primitive calls, in order.
    pub calls: Vec<PrimitiveCall>,
}

/// Why a plan file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum PlanFileError {
    /// The file cannot be read.
    #[error("cannot read plan file {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a plan.
    #[error("{path}: not a plan file (expected JSON with label, named, planner and calls): {source}")]
    Format {
        /// The file.
        path: String,
        /// Why.
        source: serde_json::Error,
    },
}

impl Plan {
    /// Reads a plan file.
    pub fn read(path: &std::path::Path) -> Result<Plan, PlanFileError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| PlanFileError::Io { path: p.clone(), source })?;
        serde_json::from_str(&text).map_err(|source| PlanFileError::Format { path: p, source })
    }
}

/// Why a command names no task network.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NetworkError {
    /// The command starts with no learned task's name.
    #[error("\"{command}\" names none of the learned tasks ({known})")]
    NoTask {
        /// The command.
        command: String,
        /// The learned tasks' names.
        known: String,
    },
    /// The command names something that is not an object of the scene.
    #[error("\"{command}\": {message}")]
    Object {
        /// The command.
        command: String,
        /// What is wrong.
        message: String,
    },
    /// The task cannot be expanded from the state.
    #[error(transparent)]
    Expand(#[from] ExpandError),
}

/// The HTN's roots, each expanded in turn from `initial` with the objects the demonstration
/// bound: the demonstrated plan as the learned hierarchy executes it.
pub fn demonstrated(htn: &Htn, catalog: &ObjectCatalog, initial: &SceneState) -> Result<TaskNetwork, ExpandError> {
    let mut state = initial.clone();
    let mut expansions = Vec::with_capacity(htn.roots.len());
    for node in &htn.roots {
        let args: Vec<Option<String>> = node.args.iter().cloned().map(Some).collect();
        let ex = expand(htn, catalog, &state, &node.task, &args)?;
        state = ex.state.clone();
        expansions.push(ex);
    }
    let tasks = htn.roots.iter().map(|n| TaskNode { task: n.task.clone(), args: n.args.clone(), children: Vec::new() }).collect();
    Ok(TaskNetwork { label: "the demonstrated plan".into(), tasks, named: Vec::new(), expansions })
}

/// The learned task `task` on `objects` (bound by kind, the rest as the expansion chooses
/// them) from `initial`.
pub fn commanded(
    htn: &Htn,
    catalog: &ObjectCatalog,
    initial: &SceneState,
    task: &str,
    objects: &[String],
) -> Result<TaskNetwork, ExpandError> {
    let task_ref = TaskRef::Compound(task.to_string());
    let args = bind_by_kind(htn, catalog, &task_ref, objects)?;
    let ex = expand(htn, catalog, initial, &task_ref, &args)?;
    let node = TaskNode { task: task_ref, args: ex.node.args.clone(), children: Vec::new() };
    Ok(TaskNetwork { label: format!("{task} ({})", objects.join(", ")), tasks: vec![node], named: objects.to_vec(), expansions: vec![ex] })
}

/// The task network a command in words names ("add three nuts to right hub"), as the
/// teaching dialogue reads it, from `initial`.
pub fn from_command(htn: &Htn, catalog: &ObjectCatalog, initial: &SceneState, command: &str) -> Result<TaskNetwork, NetworkError> {
    let (task, objects) = match parse_task_command(htn, catalog, command) {
        Some(Ok(c)) => c,
        Some(Err(message)) => return Err(NetworkError::Object { command: command.to_string(), message }),
        None => {
            let known = htn.tasks.iter().map(|t| format!("\"{}\"", t.name)).collect::<Vec<_>>().join(", ");
            return Err(NetworkError::NoTask { command: command.to_string(), known });
        }
    };
    Ok(commanded(htn, catalog, initial, &task, &objects)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hierarchy::state::Location;
    use slhap_sim::task::Primitive;

    #[test]
    fn a_command_binds_its_objects_and_expands_as_the_htn_does() {
        let c = ObjectCatalog::mockup();
        let on_table: Vec<(String, Location)> =
            ["tire", "nut 1", "nut 2", "nut 3"].iter().map(|n| (n.to_string(), Location::On("table".into()))).collect();
        let s = SceneState::new(&c, &on_table).unwrap();
        let mut l = crate::hierarchy::Learner::new(c.clone(), s.clone(), true);
        let call = |p, t: &str, r: &str| PrimitiveCall { primitive: p, target: t.into(), reference: r.into() };
        l.narrate(&call(Primitive::PickUpNut, "nut 1", "table")).unwrap();
        l.narrate(&call(Primitive::Screw, "nut 1", "left hub stud 1")).unwrap();
        for a in ["yes", "add nut", "yes", "add three nuts"] {
            let a = if a == "yes" { crate::hierarchy::Answer::Yes } else { crate::hierarchy::Answer::Name(a.into()) };
            l.answer(a).unwrap();
        }
        let n = from_command(l.htn(), &c, &s, "please add three nuts to the right hub").unwrap();
        assert_eq!(n.tasks[0].args, vec!["right hub".to_string(), "table".to_string()]);
        assert_eq!(n.named, vec!["right hub".to_string()]);
        let calls = n.calls();
        assert_eq!(calls.len(), 6);
        assert_eq!(calls[4], call(Primitive::PickUpNut, "nut 3", "table"));
        assert_eq!(calls[5], call(Primitive::Screw, "nut 3", "right hub stud 3"));
        assert!(matches!(from_command(l.htn(), &c, &s, "fly to the moon"), Err(NetworkError::NoTask { .. })));
        assert!(matches!(from_command(l.htn(), &c, &s, "add three nuts to the garage"), Err(NetworkError::Object { .. })));
    }
}
