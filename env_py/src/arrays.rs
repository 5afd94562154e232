//! A recording of any kind (a narrated demonstration, a youBot execution from `slhap validate
//! --record`, a Gymnasium `RecordMcap` episode) as numpy arrays, read by the Rust reader: what
//! `slhap.lerobot` lays out as a LeRobot dataset without a Python loop over frames.

use crate::guard::guarded;
use crate::pose::numbers;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use slhap_sim::ObjectKind;
use slhap_sim::demonstration::RecordKind;
use slhap_sim::task::render_narration;
use std::path::PathBuf;

/// A 2-D float64 array of `rows` rows from row-major `flat`.
fn matrix<'py>(py: Python<'py>, flat: Vec<f64>, rows: usize) -> PyResult<Bound<'py, PyAny>> {
    let cols = flat.len().checked_div(rows).unwrap_or(0);
    Ok(PyArray1::from_vec(py, flat).reshape([rows, cols])?.into_any())
}

/// Reads `path` into a dict: `kind` ("demonstration", "moves" or "episode"), `status`,
/// `metadata` (plan, user, seed, scene, generator, `steps` as calls and `phrases` as the
/// narration's canonical sentences, `extra`), `frame_names` with `object_frames` (those that are
/// scene objects, with their kinds) and the `frame_time` (F) and `poses` (F × frames × 7: x, y,
/// z, qx, qy, qz, qw; NaN where a marker was not seen) of `/tf`, the joint states
/// (`joint_names`, `joint_time`, `joint_positions`), the `narration` as (onset, duration, text),
/// the `ground_truth` spans as (start, end, primitive, phrase), and an agent's `observation`
/// (key → rows), `observation_time`, `action`, `reward`, `terminated`, `truncated`.
#[pyfunction]
pub(crate) fn recording_arrays<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let e = py
        .detach(|| guarded(|| slhap_recorder::read_episode(&path).map_err(|e| crate::EnvError::arg("path", e.to_string()))))
        .map_err(|e| PyValueError::new_err(e.to_string().replace("invalid argument `path`: ", "")))?;
    let demo = &e.recording.demonstration;
    let label = path.display().to_string();
    let scene = demo.attached_scene(&label).map_err(|err| PyValueError::new_err(format!("{label}: the attached scene: {err}")))?;
    let d = PyDict::new(py);
    let kind = match demo.meta.kind {
        RecordKind::Demonstration => "demonstration",
        RecordKind::Moves => "moves",
        RecordKind::Episode => "episode",
    };
    d.set_item("kind", kind)?;
    d.set_item("status", format!("{:?}", e.recording.status))?;
    let m = &demo.meta;
    let meta = PyDict::new(py);
    meta.set_item("plan", m.plan.clone())?;
    meta.set_item("user", m.user.clone())?;
    meta.set_item("seed", m.seed.to_string())?;
    meta.set_item("scene", m.scene.clone())?;
    meta.set_item("generator", m.generator.clone())?;
    meta.set_item("steps", m.steps.iter().map(|c| c.to_string()).collect::<Vec<_>>())?;
    let phrase = |c: &slhap_sim::task::PrimitiveCall| render_narration(c, 0).unwrap_or_else(|_| c.to_string());
    meta.set_item("phrases", m.steps.iter().map(phrase).collect::<Vec<_>>())?;
    let extra = PyDict::new(py);
    for (k, v) in &m.extra {
        extra.set_item(k, v)?;
    }
    meta.set_item("extra", extra)?;
    d.set_item("metadata", meta)?;
    d.set_item("frame_names", demo.frame_names.clone())?;
    let kinds: Vec<(String, ObjectKind)> = scene.names_and_kinds();
    let objects = PyList::empty(py);
    for name in &demo.frame_names {
        if let Some((_, k)) = kinds.iter().find(|(n, _)| n == name) {
            objects.append((name.clone(), format!("{k:?}")))?;
        }
    }
    d.set_item("object_frames", objects)?;
    let n = demo.frame_names.len();
    d.set_item("frame_time", PyArray1::from_vec(py, demo.frames.iter().map(|f| f.time).collect()))?;
    let mut poses = Vec::with_capacity(demo.frames.len() * n * 7);
    for f in &demo.frames {
        for i in 0..n {
            poses.extend(f.poses.get(i).copied().flatten().as_ref().map_or([f64::NAN; 7], numbers));
        }
    }
    d.set_item("poses", PyArray1::from_vec(py, poses).reshape([demo.frames.len(), n, 7])?)?;
    d.set_item("joint_names", demo.joint_states.first().map(|j| j.names.clone()).unwrap_or_default())?;
    d.set_item("joint_time", PyArray1::from_vec(py, demo.joint_states.iter().map(|j| j.time).collect()))?;
    let joints: Vec<f64> = demo.joint_states.iter().flat_map(|j| j.positions.iter().copied()).collect();
    d.set_item("joint_positions", matrix(py, joints, demo.joint_states.len())?)?;
    let narration: Vec<(f64, f64, String)> = demo.narration.iter().map(|u| (u.onset, u.duration, u.text.clone())).collect();
    d.set_item("narration", narration)?;
    let truth: Vec<(f64, f64, String, String)> =
        demo.ground_truth.iter().map(|g| (g.start, g.end, g.call.primitive.name().to_string(), phrase(&g.call))).collect();
    d.set_item("ground_truth", truth)?;
    let obs = PyDict::new(py);
    let keys: Vec<String> = e.observations.first().map(|o| o.values.keys().cloned().collect()).unwrap_or_default();
    for k in keys {
        let rows: Vec<f64> = e.observations.iter().flat_map(|o| o.values.get(&k).cloned().unwrap_or_default()).collect();
        obs.set_item(k, matrix(py, rows, e.observations.len())?)?;
    }
    d.set_item("observation", obs)?;
    d.set_item("observation_time", PyArray1::from_vec(py, e.observations.iter().map(|o| o.time).collect()))?;
    let actions: Vec<f64> = e.actions.iter().flat_map(|a| a.action.iter().copied()).collect();
    d.set_item("action", matrix(py, actions, e.actions.len())?)?;
    d.set_item("reward", PyArray1::from_vec(py, e.rewards.iter().map(|r| r.reward).collect()))?;
    d.set_item("terminated", e.rewards.iter().map(|r| r.terminated).collect::<Vec<_>>())?;
    d.set_item("truncated", e.rewards.iter().map(|r| r.truncated).collect::<Vec<_>>())?;
    Ok(d)
}
