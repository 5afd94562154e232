//! Dataset generation as work units for a distributed driver (`python -m slhap.distributed
//! generate`, on Ray): the dataset's jobs, checked once on the driver, and one job's recording
//! made in memory, with the bytes and the file name `slhap generate` gives it. Plans and scene
//! files travel as text, so a worker on another machine needs no shared file system.

use crate::error::EnvError;
use crate::guard::guarded;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use slhap_sim::Scene;
use slhap_sim::demonstration::DemoConfig;
use slhap_sim::task::Plan;

fn value_error(e: EnvError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A plan as a job carries it: a built-in name, or a file's path and text.
fn plan_source(spec: &str) -> Result<(Plan, Option<String>), EnvError> {
    if Plan::BUILTIN.contains(&spec) {
        let plan = Plan::builtin(spec).map_err(|e| EnvError::arg("plans", e.to_string()))?;
        return Ok((plan, None));
    }
    if !(spec.ends_with(".toml") || spec.ends_with(".json")) {
        return Err(EnvError::arg(
            "plans",
            format!("`{spec}`: expected a built-in plan ({}) or a .toml/.json plan file", Plan::BUILTIN.join(", ")),
        ));
    }
    let text = std::fs::read_to_string(spec).map_err(|e| EnvError::arg("plans", format!("{spec}: cannot read: {e}")))?;
    let plan = Plan::from_text(&text, spec).map_err(|e| EnvError::arg("plans", e.to_string()))?;
    Ok((plan, Some(text)))
}

/// The scene a job carries: `builtin:<name>` (or none: the default) as it is, a scene file as
/// its label, text and the URDF it references.
fn scene_of(arg: Option<&str>, text: Option<&str>, files: &[(String, String)]) -> Result<Scene, EnvError> {
    match (arg, text) {
        (Some(label), Some(text)) => Scene::from_memory(text, label, files),
        (arg, _) => Scene::from_argument(arg),
    }
    .map_err(|e| EnvError::arg("scene", e.to_string()))
}

/// The jobs of a dataset of `plans` × `users`, checked: a dict with the scene every job uses
/// (`scene`, and for a scene file its `scene_text` and `scene_files`) and `jobs`, one dict per
/// (plan, user) in `slhap generate`'s order: `plan` (name), `source` (built-in name or path),
/// `text` (a plan file's text, else None), `user` (0-based) and `file` (the file name).
/// A plan or scene that cannot be used raises ValueError naming it.
#[pyfunction]
#[pyo3(signature = (plans, users, scene=None))]
pub(crate) fn generation_jobs<'py>(
    py: Python<'py>,
    plans: Vec<String>,
    users: usize,
    scene: Option<String>,
) -> PyResult<Bound<'py, PyDict>> {
    if plans.is_empty() {
        return Err(PyValueError::new_err("invalid argument `plans`: expected at least one plan"));
    }
    if users == 0 || users > 1000 {
        return Err(PyValueError::new_err(format!("invalid argument `users`: {users}: expected 1 to 1000")));
    }
    let (loaded, scene_arg, scene_value) = guarded(|| {
        let loaded: Vec<(String, Plan, Option<String>)> =
            plans.iter().map(|p| plan_source(p).map(|(plan, text)| (p.clone(), plan, text))).collect::<Result<_, _>>()?;
        // As `slhap generate`: the scene asked for, else the first plan's own.
        let scene_arg = scene.clone().or_else(|| loaded[0].1.scene.as_ref().map(|s| format!("builtin:{s}")));
        let scene_value = scene_of(scene_arg.as_deref(), None, &[])?;
        for (_, plan, _) in &loaded {
            plan.check(&scene_value).map_err(|e| EnvError::arg("plans", e.to_string()))?;
        }
        Ok((loaded, scene_arg, scene_value))
    })
    .map_err(value_error)?;
    let d = PyDict::new(py);
    let is_file = scene_arg.as_deref().is_some_and(|s| !s.starts_with("builtin:"));
    d.set_item("scene", scene_arg.clone())?;
    d.set_item("scene_text", is_file.then(|| scene_value.text.clone()))?;
    let files: Vec<(String, String)> = if is_file { scene_value.urdf_attachment().into_iter().collect() } else { Vec::new() };
    d.set_item("scene_files", files)?;
    let jobs = PyList::empty(py);
    for (p, u) in slhap_recorder::generate::jobs(loaded.len(), users) {
        let (source, plan, text) = &loaded[p];
        let job = PyDict::new(py);
        job.set_item("plan", plan.name.clone())?;
        job.set_item("source", source.clone())?;
        job.set_item("text", text.clone())?;
        job.set_item("user", u)?;
        job.set_item("file", slhap_recorder::file_name(&plan.name, u + 1))?;
        jobs.append(job)?;
    }
    d.set_item("jobs", jobs)?;
    Ok(d)
}

/// One job of [`generation_jobs`] run: (`bytes` of the recording, a dict `file`, `plan`,
/// `user` (1-based), `seconds`, `primitives`, `corrections`, `bytes`). The same seed gives the
/// same bytes as `slhap generate`. The GIL is released while the demonstrator runs.
#[pyfunction]
#[pyo3(signature = (source, text, user, seed, scene=None, scene_text=None, scene_files=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn generate_job<'py>(
    py: Python<'py>,
    source: String,
    text: Option<String>,
    user: usize,
    seed: u64,
    scene: Option<String>,
    scene_text: Option<String>,
    scene_files: Vec<(String, String)>,
) -> PyResult<(Bound<'py, PyBytes>, Bound<'py, PyDict>)> {
    let run = || {
        guarded(|| {
            let plan = match &text {
                Some(t) => Plan::from_text(t, &source).map_err(|e| EnvError::arg("text", e.to_string()))?,
                None => plan_source(&source)?.0,
            };
            let scene = scene_of(scene.as_deref(), scene_text.as_deref(), &scene_files)?;
            plan.check(&scene).map_err(|e| EnvError::arg("source", e.to_string()))?;
            slhap_recorder::generate_in_memory(&scene, &plan, seed, user, &DemoConfig::default())
                .map_err(|e| EnvError::Setup(e.to_string()))
        })
    };
    let (g, bytes) = py.detach(run).map_err(|e| PyValueError::new_err(e.to_string().replace("cannot set up the start state: ", "")))?;
    let d = PyDict::new(py);
    d.set_item("file", g.path.display().to_string())?;
    d.set_item("plan", g.plan)?;
    d.set_item("user", g.user)?;
    d.set_item("seconds", g.seconds)?;
    d.set_item("primitives", g.primitives)?;
    d.set_item("corrections", g.corrections)?;
    d.set_item("bytes", g.bytes)?;
    Ok((PyBytes::new(py, &bytes), d))
}
