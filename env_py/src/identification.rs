//! Primitive identification as work units for a distributed driver (`python -m
//! slhap.distributed identify`, on Ray): the recordings grouped by user as `slhap identify`
//! groups them, one user identified from the recordings' bytes (seed 001 identifies each user
//! independently), and Table I gathered from the users' evaluations.

use crate::error::EnvError;
use crate::guard::guarded;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use slhap_learning::identify::{Evaluation, IdentifyConfig, Variant, identify_user, table};
use slhap_sim::demonstration::UserRecordings;
use std::path::PathBuf;

fn value_error(e: EnvError) -> PyErr {
    PyValueError::new_err(e.to_string().replace("cannot set up the start state: ", ""))
}

/// The recordings under `paths` (files, or folders of `.mcap` files) grouped by user as
/// `slhap identify` groups them: (user, the files in plan order), users by number.
#[pyfunction]
pub(crate) fn recording_users(py: Python<'_>, paths: Vec<PathBuf>) -> PyResult<Vec<(String, Vec<String>)>> {
    let users = py
        .detach(|| guarded(|| slhap_recorder::load_users_at(&paths).map_err(|e| EnvError::arg("paths", e.to_string()))))
        .map_err(value_error)?;
    Ok(users.into_iter().map(|u| (u.user, u.labels)).collect())
}

/// Identifies one user's primitives with `variant` (default settings, as `slhap identify`) from
/// `files`, (label, bytes of the recording) in plan order; the user's name, evaluation and the
/// narrations left out, as JSON. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (user, files, variant="abcde-density"))]
pub(crate) fn identify_job(py: Python<'_>, user: String, files: Vec<(String, Vec<u8>)>, variant: &str) -> PyResult<String> {
    let v = Variant::parse(variant).ok_or_else(|| {
        PyValueError::new_err(format!(
            "invalid argument `variant`: `{variant}`: expected one of {}",
            Variant::ALL.map(|v| v.name()).join(", ")
        ))
    })?;
    let run = || {
        guarded(|| {
            let mut u = UserRecordings { user: user.clone(), demos: Vec::new(), labels: Vec::new() };
            for (label, bytes) in &files {
                let r = slhap_recorder::read_recording_bytes(label, bytes).map_err(|e| EnvError::arg("files", e.to_string()))?;
                u.demos.push(r.demonstration);
                u.labels.push(label.clone());
            }
            let r = identify_user(&u, &IdentifyConfig::default(), &[v], false).map_err(|e| EnvError::Setup(e.to_string()))?;
            let evaluation = r.results.first().map(|(_, e)| e.clone());
            serde_json::to_string(&serde_json::json!({"user": r.user, "evaluation": evaluation, "unreconciled": r.unreconciled}))
                .map_err(|e| EnvError::Setup(e.to_string()))
        })
    };
    py.detach(run).map_err(value_error)
}

/// Table I of the users' evaluations (each the `evaluation` of an [`identify_job`] result, as
/// JSON): (the table as `slhap identify` prints it, the table as JSON).
#[pyfunction]
pub(crate) fn identification_table(evaluations: Vec<String>) -> PyResult<(String, String)> {
    let evals: Vec<Evaluation> = evaluations
        .iter()
        .enumerate()
        .map(|(i, e)| serde_json::from_str(e).map_err(|err| PyValueError::new_err(format!("invalid argument `evaluations[{i}]`: {err}"))))
        .collect::<PyResult<_>>()?;
    let t = table(&evals);
    let json = serde_json::to_string(&t).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((t.to_string(), json))
}
