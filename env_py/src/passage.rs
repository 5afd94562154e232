//! `slhap._native.PassageProblem`: a passage primitive's planning problem of Table 1 for
//! planners outside this project (OMPL, `env_py/bench/table1_ompl.py`), built from one user's
//! demonstrations as `slhap plan-bench` builds it: the learned TSR chain, each trial's query
//! and planning space, the project's own pose and motion checks and the fine re-check. Poses
//! are `[x, y, z, qx, qy, qz, qw]` (m; a unit quaternion, normalised on the way in).

use crate::error::EnvError;
use crate::guard::guarded;
use crate::pose::{numbers, path_of, pose_of};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use slhap_execute::feasibility::Perturbation;
use slhap_execute::passage_problem::{PassageProblem, PassageQuery};
use slhap_execute::skill::{Source, TSR_PRIMITIVES, cases, learn_cases};
use slhap_execute::validate::chosen_user;
use std::path::PathBuf;

fn value_error(e: EnvError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A passage primitive's planning problem (Table 1 of seed 000) from one user's recordings.
#[pyclass(module = "slhap._native", name = "PassageProblem", frozen)]
pub struct PyPassageProblem {
    inner: PassageProblem,
}

impl PyPassageProblem {
    fn query_of(&self, trial: usize) -> PyResult<PassageQuery> {
        guarded(|| self.inner.query(trial).map_err(|e| EnvError::arg("trial", e.to_string()))).map_err(value_error)
    }
}

#[pymethods]
impl PyPassageProblem {
    /// Learns `primitive`'s TSR chain (Unhang, Hang, Unscrew or Screw) from the recordings at
    /// `paths` (files or folders; the first user, or `user`; none: user 1 of a fresh default
    /// dataset), from its `source` interval
    /// (`identified` or `ground-truth`), in the scene changed by `perturb` (`none`, `moved`,
    /// `obstacle` or `both`). The GIL is released while it learns.
    #[new]
    #[pyo3(signature = (paths, primitive, perturb="none", user=None, source="identified"))]
    fn new(py: Python<'_>, paths: Vec<PathBuf>, primitive: &str, perturb: &str, user: Option<String>, source: &str) -> PyResult<Self> {
        let prim = slhap_sim::task::Primitive::parse(primitive)
            .filter(|p| TSR_PRIMITIVES.contains(p))
            .ok_or_else(|| PyValueError::new_err(format!("primitive={primitive:?}: expected Unhang, Hang, Unscrew or Screw")))?;
        let perturbation = Perturbation::named(perturb)
            .ok_or_else(|| PyValueError::new_err(format!("perturb={perturb:?}: expected 'none', 'moved', 'obstacle' or 'both'")))?;
        let source = Source::parse(source)
            .ok_or_else(|| PyValueError::new_err(format!("source={source:?}: expected 'identified' or 'ground-truth'")))?;
        let inner = py
            .detach(|| {
                guarded(|| {
                    let chosen = chosen_user(&paths, user.as_deref()).map_err(|e| EnvError::arg("paths", e.to_string()))?;
                    let case = cases(&chosen, &[prim], source).map_err(|e| EnvError::arg("paths", e.to_string()))?.remove(0);
                    let learned = learn_cases(std::slice::from_ref(&case)).map_err(|e| EnvError::arg("paths", e.to_string()))?.remove(0);
                    PassageProblem::new(&case, &learned, &perturbation).map_err(|e| EnvError::arg("perturb", e.to_string()))
                })
            })
            .map_err(value_error)?;
        Ok(PyPassageProblem { inner })
    }

    /// The primitive's name.
    #[getter]
    fn primitive(&self) -> &'static str {
        self.inner.primitive.name()
    }

    /// The learned TSR chain in the reference object's frame, as JSON.
    #[getter]
    fn tsr_chain(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner.learned).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The reference object's pose in the scene.
    #[getter]
    fn reference(&self) -> [f64; 7] {
        numbers(&self.inner.reference)
    }

    /// Trial `trial`'s query as `slhap plan-bench` plans it: a dict of `start`, `goal` (poses),
    /// `low`, `high` (the planning space's position bounds, m), `waypoints` (the demonstrated
    /// segment-boundary poses in the scene) and `tsr_chain` (JSON, mapped into the scene).
    fn query<'py>(&self, py: Python<'py>, trial: usize) -> PyResult<Bound<'py, PyDict>> {
        let q = self.query_of(trial)?;
        let d = PyDict::new(py);
        d.set_item("start", numbers(&q.learned.start))?;
        d.set_item("goal", numbers(&q.learned.goal))?;
        d.set_item("low", [q.space.lo.x, q.space.lo.y, q.space.lo.z])?;
        d.set_item("high", [q.space.hi.x, q.space.hi.y, q.space.hi.z])?;
        d.set_item("waypoints", q.learned.waypoints.iter().map(numbers).collect::<Vec<_>>())?;
        d.set_item("tsr_chain", serde_json::to_string(&q.learned).map_err(|e| PyValueError::new_err(e.to_string()))?)?;
        Ok(d)
    }

    /// Whether the moving object at `pose` is free of the scene (the planners' state check).
    fn is_valid(&self, pose: Vec<f64>) -> PyResult<bool> {
        let p = pose_of("pose", &pose).map_err(value_error)?;
        guarded(|| Ok(self.inner.is_valid(&p))).map_err(value_error)
    }

    /// Whether the straight motion from pose `a` to pose `b` is free (the planners' edge check,
    /// conservative advancement).
    fn motion_valid(&self, a: Vec<f64>, b: Vec<f64>) -> PyResult<bool> {
        let (a, b) = (pose_of("a", &a).map_err(value_error)?, pose_of("b", &b).map_err(value_error)?);
        guarded(|| Ok(self.inner.motion_valid(&a, &b))).map_err(value_error)
    }

    /// The deepest penetration (m) of `path` (a list of poses) in the fine re-check, sampled
    /// every 0.2 mm and 0.5° along each edge.
    fn recheck_depth(&self, py: Python<'_>, path: Vec<Vec<f64>>) -> PyResult<f64> {
        let path = path_of("path", &path).map_err(value_error)?;
        py.detach(|| guarded(|| Ok(self.inner.recheck_depth(&path)))).map_err(value_error)
    }

    /// `None` if `path` solves trial `trial` as Table 1 counts a success (from the query's
    /// start to its goal, at most 0.1 mm deep in the fine re-check), else why not.
    fn check_solution(&self, py: Python<'_>, trial: usize, path: Vec<Vec<f64>>) -> PyResult<Option<String>> {
        let q = self.query_of(trial)?;
        let path = path_of("path", &path).map_err(value_error)?;
        py.detach(|| guarded(|| Ok(self.inner.accepts(&q, &path).err().map(|e| e.to_string())))).map_err(value_error)
    }
}
