//! The PyO3 boundary: `slhap._native.Core` (one environment), `VecCore` (N
//! environments stepped in parallel with the GIL released), `EpisodeRecorder`
//! and `read_episode`. Every call into Rust runs under `catch_unwind`: a
//! panic becomes a `RuntimeError` and the environment must be reset.

use crate::args::{EnvArgs, EnvKind};
use crate::core::{EnvCore, GOAL_DIM, ROBOT_OBS, StepOutcome};
use crate::error::EnvError;
use crate::guard::{guarded, panic_message, payload_text};
use crate::pose::numbers;
use crate::recording::EpisodeRecorder;
use crate::robot::ACTION_DIM;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::Mutex;

fn to_py(e: EnvError) -> PyErr {
    match e {
        EnvError::Argument { .. } | EnvError::Action(_) => PyValueError::new_err(e.to_string()),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Runs `f` on `core`; after a panic the core refuses to step until reset.
fn on_core<T>(core: &mut EnvCore, f: impl FnOnce(&mut EnvCore) -> Result<T, EnvError>) -> Result<T, EnvError> {
    let r = guarded(|| f(core));
    if let Err(EnvError::Panic(m)) = &r {
        core.poison(m);
    }
    r
}

/// A 1-D float32 action of length ACTION_DIM from any array-like.
fn action_of(py: Python<'_>, action: &Bound<'_, PyAny>) -> PyResult<[f32; ACTION_DIM]> {
    let copy = |s: &[f32]| -> PyResult<[f32; ACTION_DIM]> {
        EnvCore::check_action(s).map_err(to_py)?;
        let mut a = [0.0f32; ACTION_DIM];
        a.copy_from_slice(s);
        Ok(a)
    };
    if let Ok(arr) = action.cast::<PyArray1<f32>>()
        && let Ok(ro) = arr.try_readonly()
        && let Ok(s) = ro.as_slice()
    {
        return copy(s);
    }
    let np = py.import("numpy")?;
    let arr = np.call_method1("ascontiguousarray", (action, "float32"))?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    if shape != [ACTION_DIM] {
        return Err(PyValueError::new_err(format!("invalid action: expected shape ({ACTION_DIM},), got {shape:?}")));
    }
    let arr = arr.cast_into::<PyArray1<f32>>().map_err(|e| PyValueError::new_err(format!("invalid action: {e}")))?;
    let ro = arr.readonly();
    copy(ro.as_slice()?)
}

/// The observation of `core` as Python objects: a dict of three arrays for
/// YoubotReach, one array otherwise.
fn obs_py<'py>(py: Python<'py>, kind: EnvKind, obs: &[f32]) -> PyResult<Bound<'py, PyAny>> {
    if kind == EnvKind::Reach {
        let d = PyDict::new(py);
        d.set_item("observation", PyArray1::from_slice(py, &obs[..ROBOT_OBS]))?;
        d.set_item("achieved_goal", PyArray1::from_slice(py, &obs[ROBOT_OBS..ROBOT_OBS + GOAL_DIM]))?;
        d.set_item("desired_goal", PyArray1::from_slice(py, &obs[ROBOT_OBS + GOAL_DIM..]))?;
        Ok(d.into_any())
    } else {
        Ok(PyArray1::from_slice(py, obs).into_any())
    }
}

fn info_py<'py>(py: Python<'py>, core: &EnvCore, out: Option<&StepOutcome>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("is_success", out.is_some_and(|o| o.is_success))?;
    match core.args().kind {
        EnvKind::Reach => {}
        EnvKind::Primitive => {
            d.set_item("holding", core.holding())?;
        }
        EnvKind::TireRotation => {
            d.set_item("steps_done", core.current_step())?;
            if let Some(c) = core.calls().get(core.current_step()) {
                d.set_item("current", c.to_string())?;
            }
        }
    }
    if out.is_none() {
        d.set_item("episode_seed", core.episode_seed())?;
    }
    if let Some(e) = out.and_then(|o| o.error.as_ref()) {
        d.set_item("error", e)?;
    }
    Ok(d)
}

/// One environment (`slhap._native.Core`).
#[pyclass(module = "slhap._native", name = "Core")]
pub struct PyCore {
    core: EnvCore,
}

#[pymethods]
impl PyCore {
    /// Builds an environment from its arguments as a JSON object.
    #[new]
    fn new(args_json: &str) -> PyResult<Self> {
        let core = guarded(|| EnvArgs::from_json(args_json).and_then(EnvCore::new)).map_err(to_py)?;
        Ok(PyCore { core })
    }

    /// The arguments, as JSON (with defaults filled in).
    #[getter]
    fn args_json(&self) -> String {
        self.core.args().to_json()
    }

    /// Length of the flat observation.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.core.obs_dim()
    }

    /// Length of the action.
    #[getter]
    fn action_dim(&self) -> usize {
        ACTION_DIM
    }

    /// Seconds per env step.
    #[getter]
    fn dt(&self) -> f64 {
        self.core.dt()
    }

    /// Names of the objects whose poses the observation reports (Primitive, TireRotation).
    #[getter]
    fn object_names(&self) -> Vec<String> {
        let scene = self.core.scene();
        scene
            .objects
            .iter()
            .filter(|o| matches!(o.kind, slhap_sim::ObjectKind::Nut | slhap_sim::ObjectKind::Tire))
            .map(|o| o.name.clone())
            .collect()
    }

    /// The plan steps of the task, as text.
    #[getter]
    fn calls(&self) -> Vec<String> {
        self.core.calls().iter().map(|c| c.to_string()).collect()
    }

    /// The seed of the current episode.
    #[getter]
    fn episode_seed(&self) -> u64 {
        self.core.episode_seed()
    }

    /// Starts an episode; returns (observation, info).
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
        let core = &mut self.core;
        py.detach(|| on_core(core, |c| c.reset(seed))).map_err(to_py)?;
        Ok((obs_py(py, self.core.args().kind, self.core.obs())?, info_py(py, &self.core, None)?))
    }

    /// Starts the episode of `episode_seed` exactly (replays a recorded episode's start).
    fn reset_episode<'py>(&mut self, py: Python<'py>, episode_seed: u64) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
        let core = &mut self.core;
        py.detach(|| on_core(core, |c| c.reset_episode(episode_seed))).map_err(to_py)?;
        Ok((obs_py(py, self.core.args().kind, self.core.obs())?, info_py(py, &self.core, None)?))
    }

    /// One step; returns (observation, reward, terminated, truncated, info).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, f64, bool, bool, Bound<'py, PyDict>)> {
        let a = action_of(py, action)?;
        let core = &mut self.core;
        let out = py.detach(|| on_core(core, |c| c.step(&a))).map_err(to_py)?;
        Ok((
            obs_py(py, self.core.args().kind, self.core.obs())?,
            out.reward,
            out.terminated,
            out.truncated,
            info_py(py, &self.core, Some(&out))?,
        ))
    }

    /// Renders the scene: uint8 array (height, width, 3).
    fn render<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let core = &mut self.core;
        let img = py.detach(|| on_core(core, |c| c.render())).map_err(to_py)?;
        let (h, w) = (img.height as usize, img.width as usize);
        Ok(PyArray1::from_vec(py, img.rgb).reshape([h, w, 3])?.into_any())
    }

    /// Moves an object outside the world (for the tests: the next step is truncated with an error).
    fn _blow_up_for_test(&mut self) -> PyResult<()> {
        on_core(&mut self.core, |c| c.blow_up_for_test()).map_err(to_py)
    }

    /// Panics inside Rust (for the tests: the panic must come back as a RuntimeError).
    fn _panic_for_test(&mut self) -> PyResult<()> {
        on_core(&mut self.core, |_| -> Result<(), EnvError> { panic!("deliberate panic for the test") }).map_err(to_py)
    }
}

/// N environments stepped in parallel (`slhap._native.VecCore`), autoreset on the next step.
#[pyclass(module = "slhap._native", name = "VecCore")]
pub struct PyVecCore {
    envs: Vec<EnvCore>,
    /// Sub-envs whose episode ended on the last step: reset on the next step (NEXT_STEP).
    pending: Vec<bool>,
    kind: EnvKind,
}

/// Per-env results of a batched call.
type Batch = Vec<Result<StepOutcome, EnvError>>;

impl PyVecCore {
    fn batch_obs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let n = self.envs.len();
        let d = self.envs.first().map_or(0, |e| e.obs_dim());
        let cols = |a: usize, b: usize| -> PyResult<Bound<'py, PyAny>> {
            let mut v = Vec::with_capacity(n * (b - a));
            for e in &self.envs {
                v.extend_from_slice(&e.obs()[a..b]);
            }
            Ok(PyArray1::from_vec(py, v).reshape([n, b - a])?.into_any())
        };
        if self.kind == EnvKind::Reach {
            let dict = PyDict::new(py);
            dict.set_item("observation", cols(0, ROBOT_OBS)?)?;
            dict.set_item("achieved_goal", cols(ROBOT_OBS, ROBOT_OBS + GOAL_DIM)?)?;
            dict.set_item("desired_goal", cols(ROBOT_OBS + GOAL_DIM, d)?)?;
            Ok(dict.into_any())
        } else {
            cols(0, d)
        }
    }
}

#[pymethods]
impl PyVecCore {
    /// Builds `num_envs` environments from the same arguments (JSON).
    #[new]
    fn new(args_json: &str, num_envs: usize) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        let args = EnvArgs::from_json(args_json).map_err(to_py)?;
        let kind = args.kind;
        let envs = guarded(|| (0..num_envs).map(|_| EnvCore::new(args.clone())).collect::<Result<Vec<_>, _>>()).map_err(to_py)?;
        Ok(PyVecCore { envs, pending: vec![false; num_envs], kind })
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// Length of one environment's flat observation.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.envs[0].obs_dim()
    }

    /// Seconds per env step.
    #[getter]
    fn dt(&self) -> f64 {
        self.envs[0].dt()
    }

    /// Resets the environments where `mask` is true (all without a mask), env `i`
    /// with `seeds[i]` (None: its stream goes on); returns (observations, episode seeds).
    #[pyo3(signature = (seeds, mask=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seeds: Vec<Option<u64>>, mask: Option<Vec<bool>>) -> PyResult<(Bound<'py, PyAny>, Vec<u64>)> {
        let n = self.envs.len();
        if seeds.len() != n || mask.as_ref().is_some_and(|m| m.len() != n) {
            return Err(PyValueError::new_err(format!("expected {n} seeds and mask entries")));
        }
        let mask = mask.unwrap_or_else(|| vec![true; n]);
        let envs = &mut self.envs;
        let results: Vec<Result<(), EnvError>> = py.detach(|| {
            envs.par_iter_mut()
                .zip(seeds.par_iter().zip(mask.par_iter()))
                .map(|(e, (s, m))| if *m { on_core(e, |c| c.reset(*s)) } else { Ok(()) })
                .collect()
        });
        for r in results {
            r.map_err(to_py)?;
        }
        for (p, m) in self.pending.iter_mut().zip(&mask) {
            if *m {
                *p = false;
            }
        }
        Ok((self.batch_obs(py)?, self.envs.iter().map(|e| e.episode_seed()).collect()))
    }

    /// One step of every environment with `actions` (num_envs, 9); an environment whose
    /// episode ended on the previous step is reset instead and its action ignored.
    /// Returns (observations, rewards, terminations, truncations, successes, errors, was_reset).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Vec<Option<String>>,
        Vec<bool>,
    )> {
        let n = self.envs.len();
        let np = py.import("numpy")?;
        let arr = np.call_method1("ascontiguousarray", (actions, "float32"))?;
        let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
        if shape != [n, ACTION_DIM] {
            return Err(PyValueError::new_err(format!("invalid actions: expected shape ({n}, {ACTION_DIM}), got {shape:?}")));
        }
        let arr = arr.cast_into::<numpy::PyArray2<f32>>().map_err(|e| PyValueError::new_err(format!("invalid actions: {e}")))?;
        let ro = arr.readonly();
        let flat = ro.as_slice()?.to_vec();
        for (i, row) in flat.chunks(ACTION_DIM).enumerate() {
            EnvCore::check_action(row).map_err(|e| PyValueError::new_err(format!("env {i}: {e}")))?;
        }
        let pending = self.pending.clone();
        let envs = &mut self.envs;
        let results: Batch = py.detach(|| {
            envs.par_iter_mut()
                .zip(flat.par_chunks(ACTION_DIM).zip(pending.par_iter()))
                .map(|(e, (a, p))| {
                    if *p {
                        on_core(e, |c| c.reset(None)).map(|_| StepOutcome {
                            reward: 0.0,
                            terminated: false,
                            truncated: false,
                            is_success: false,
                            error: None,
                        })
                    } else {
                        on_core(e, |c| c.step(a))
                    }
                })
                .collect()
        });
        let mut rewards = Vec::with_capacity(n);
        let mut terms = Vec::with_capacity(n);
        let mut truncs = Vec::with_capacity(n);
        let mut success = Vec::with_capacity(n);
        let mut errors = Vec::with_capacity(n);
        let mut outs = Vec::with_capacity(n);
        for (i, r) in results.into_iter().enumerate() {
            let o = r.map_err(|e| {
                let err = to_py(e);
                PyRuntimeError::new_err(format!("env {i}: {err}"))
            })?;
            outs.push(o);
        }
        for (i, o) in outs.into_iter().enumerate() {
            self.pending[i] = o.terminated || o.truncated;
            rewards.push(o.reward);
            terms.push(o.terminated);
            truncs.push(o.truncated);
            success.push(o.is_success);
            errors.push(o.error);
        }
        Ok((
            self.batch_obs(py)?,
            PyArray1::from_vec(py, rewards),
            PyArray1::from_vec(py, terms),
            PyArray1::from_vec(py, truncs),
            PyArray1::from_vec(py, success),
            errors,
            pending,
        ))
    }

    /// Renders environment `index`: uint8 (height, width, 3).
    fn render<'py>(&mut self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyAny>> {
        let e = self.envs.get_mut(index).ok_or_else(|| PyValueError::new_err(format!("no environment {index}")))?;
        let img = py.detach(|| on_core(e, |c| c.render())).map_err(to_py)?;
        let (h, w) = (img.height as usize, img.width as usize);
        Ok(PyArray1::from_vec(py, img.rgb).reshape([h, w, 3])?.into_any())
    }
}

/// Flat float64 values of a dict of array-likes.
fn values_of(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<BTreeMap<String, Vec<f64>>> {
    let np = py.import("numpy")?;
    let mut out = BTreeMap::new();
    for (k, v) in d.iter() {
        let a = np.call_method1("ravel", (np.call_method1("asarray", (v, "float64"))?,))?;
        out.insert(k.extract::<String>()?, a.call_method0("tolist")?.extract::<Vec<f64>>()?);
    }
    Ok(out)
}

/// Writes the episodes of one environment as MCAP files (`slhap._native.EpisodeRecorder`).
#[pyclass(module = "slhap._native", name = "EpisodeRecorder")]
pub struct PyEpisodeRecorder {
    inner: Mutex<EpisodeRecorder>,
}

#[pymethods]
impl PyEpisodeRecorder {
    /// Starts `path` right after a reset of `core`, with the first observation (a dict of arrays).
    #[new]
    fn new(
        py: Python<'_>,
        path: PathBuf,
        core: &Bound<'_, PyCore>,
        env_id: &str,
        kwargs_json: &str,
        observation: &Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        let obs = values_of(py, observation)?;
        let mut c = core.borrow_mut();
        let r = on_core(&mut c.core, |c| EpisodeRecorder::start(&path, c, env_id, kwargs_json, &obs)).map_err(to_py)?;
        Ok(PyEpisodeRecorder { inner: Mutex::new(r) })
    }

    /// Records a step: the action, reward, flags, and the observation after it (a dict of arrays).
    #[allow(clippy::too_many_arguments)]
    fn record_step(
        &self,
        py: Python<'_>,
        core: &Bound<'_, PyCore>,
        action: &Bound<'_, PyAny>,
        reward: f64,
        terminated: bool,
        truncated: bool,
        observation: &Bound<'_, PyDict>,
    ) -> PyResult<()> {
        let obs = values_of(py, observation)?;
        let np = py.import("numpy")?;
        let a: Vec<f64> =
            np.call_method1("ravel", (np.call_method1("asarray", (action, "float64"))?,))?.call_method0("tolist")?.extract()?;
        let mut c = core.borrow_mut();
        let mut r = self.inner.lock().map_err(|_| PyRuntimeError::new_err("recorder lock poisoned"))?;
        on_core(&mut c.core, |c| r.record_step(c, &a, reward, terminated, truncated, &obs)).map_err(to_py)
    }

    /// Finishes the file (partial with `reason` if given); returns its path, or None if already finished.
    #[pyo3(signature = (reason=None))]
    fn finish(&self, reason: Option<String>) -> PyResult<Option<PathBuf>> {
        let mut r = self.inner.lock().map_err(|_| PyRuntimeError::new_err("recorder lock poisoned"))?;
        let stats = guarded(|| r.finish(reason.as_deref())).map_err(to_py)?;
        Ok(stats.map(|s| s.path))
    }
}

/// Reads an episode file into a dict of lists and numbers (numpy arrays are made in Python).
#[pyfunction]
fn read_episode<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let e = guarded(|| slhap_recorder::read_episode(&path).map_err(|e| EnvError::Setup(e.to_string())))
        .map_err(|e| PyValueError::new_err(e.to_string().replace("cannot set up the start state: ", "")))?;
    let demo = &e.recording.demonstration;
    let d = PyDict::new(py);
    d.set_item("frame_names", demo.frame_names.clone())?;
    d.set_item("time", demo.frames.iter().map(|f| f.time).collect::<Vec<_>>())?;
    let poses: Vec<Vec<[f64; 7]>> =
        demo.frames.iter().map(|f| f.poses.iter().map(|p| p.as_ref().map_or([f64::NAN; 7], numbers)).collect()).collect();
    d.set_item("poses", poses)?;
    d.set_item("joint_names", demo.joint_states.first().map(|j| j.names.clone()).unwrap_or_default())?;
    d.set_item("joint_positions", demo.joint_states.iter().map(|j| j.positions.clone()).collect::<Vec<_>>())?;
    d.set_item("joint_velocities", demo.joint_states.iter().map(|j| j.velocities.clone()).collect::<Vec<_>>())?;
    d.set_item("joint_efforts", demo.joint_states.iter().map(|j| j.efforts.clone()).collect::<Vec<_>>())?;
    let obs = PyDict::new(py);
    let keys: Vec<String> = e.observations.first().map(|o| o.values.keys().cloned().collect()).unwrap_or_default();
    for k in keys {
        let rows: Vec<Vec<f64>> = e.observations.iter().map(|o| o.values.get(&k).cloned().unwrap_or_default()).collect();
        obs.set_item(k, rows)?;
    }
    d.set_item("observation", obs)?;
    d.set_item("observation_time", e.observations.iter().map(|o| o.time).collect::<Vec<_>>())?;
    d.set_item("action", e.actions.iter().map(|a| a.action.clone()).collect::<Vec<_>>())?;
    d.set_item("reward", e.rewards.iter().map(|r| r.reward).collect::<Vec<_>>())?;
    d.set_item("terminated", e.rewards.iter().map(|r| r.terminated).collect::<Vec<_>>())?;
    d.set_item("truncated", e.rewards.iter().map(|r| r.truncated).collect::<Vec<_>>())?;
    let meta = PyDict::new(py);
    let m = &demo.meta;
    meta.set_item("kind", "episode")?;
    meta.set_item("env_id", m.plan.clone())?;
    meta.set_item("seed", m.seed)?;
    meta.set_item("scene", m.scene.clone())?;
    meta.set_item("generator", m.generator.clone())?;
    meta.set_item("steps", m.steps.iter().map(|c| c.to_string()).collect::<Vec<_>>())?;
    let extra = PyDict::new(py);
    for (k, v) in &m.extra {
        extra.set_item(k, v)?;
    }
    meta.set_item("extra", extra)?;
    d.set_item("metadata", meta)?;
    let status = match &e.recording.status {
        slhap_recorder::RecordingStatus::Complete => "complete".to_string(),
        slhap_recorder::RecordingStatus::Partial { reason } => format!("partial: {reason}"),
        slhap_recorder::RecordingStatus::Unfinished => "unfinished".to_string(),
    };
    d.set_item("status", status)?;
    d.set_item("scene_file", PyList::new(py, [demo.scene_file.0.clone(), demo.scene_file.1.clone()])?)?;
    Ok(d)
}

/// The closed loop (`slhap_execute::validate::validate`): skills learned from one user's
/// recordings (`paths`: files or folders; none: user 1 of a fresh default dataset) executed in
/// `scene` (a file, `builtin:<name>`, or the default mockup) and its perturbations; the report
/// as JSON. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (paths, scene=None, user=None, perturb=0, seed=0, command=0, main1=0, record=None, source="identified", perception=1.0, plan=None))]
#[allow(clippy::too_many_arguments)]
fn validate_json(
    py: Python<'_>,
    paths: Vec<PathBuf>,
    scene: Option<String>,
    user: Option<String>,
    perturb: usize,
    seed: u64,
    command: usize,
    main1: usize,
    record: Option<PathBuf>,
    source: &str,
    perception: f64,
    plan: Option<PathBuf>,
) -> PyResult<String> {
    use slhap_execute::skill::Source;
    use slhap_execute::validate::{ValidateSpec, chosen_user, validate};
    for (name, n) in [("perturb", perturb), ("command", command), ("main1", main1)] {
        if n > 1000 {
            return Err(PyValueError::new_err(format!("{name}={n}: expected at most 1000")));
        }
    }
    let source = Source::parse(source)
        .ok_or_else(|| PyValueError::new_err(format!("source={source:?}: expected 'identified' or 'ground-truth'")))?;
    let scene = slhap_sim::Scene::from_argument(scene.as_deref()).map_err(|e| PyValueError::new_err(format!("scene: {e}")))?;
    let perception = slhap_sim::perception::PerceptionParams::multiple(perception)
        .map_err(|e| PyValueError::new_err(format!("perception={perception}: {e}")))?;
    let plan = match plan {
        Some(_) if command == 0 => {
            return Err(PyValueError::new_err("plan: expected command > 0 too (the planner seeds to execute it with)"));
        }
        Some(p) => Some(slhap_execute::validate::Plan::read(&p).map_err(|e| PyValueError::new_err(format!("plan: {e}")))?),
        None => None,
    };
    let spec = ValidateSpec { source: Some(source), perturb, only: Vec::new(), seed, command, main1, plan, record, perception };
    let run = || -> Result<String, String> {
        let chosen = chosen_user(&paths, user.as_deref()).map_err(|e| e.to_string())?;
        let report = validate(&scene, &chosen, &spec, &slhap_sim::progress::quiet).map_err(|e| e.to_string())?;
        serde_json::to_string(&report).map_err(|e| e.to_string())
    };
    py.detach(|| catch_unwind(AssertUnwindSafe(run)))
        .map_err(|p| PyRuntimeError::new_err(format!("validate: Rust panic: {}", panic_message(p))))?
        .map_err(PyValueError::new_err)
}

/// The extension module `slhap._native`.
#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // A panic is caught at the boundary and raised as RuntimeError with its message; the
    // hook only prints one line (no backtrace) for it.
    std::panic::set_hook(Box::new(|info| {
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("slhap: Rust panic{at}: {}", payload_text(info.payload()));
    }));
    m.add_class::<PyCore>()?;
    m.add_class::<PyVecCore>()?;
    m.add_class::<PyEpisodeRecorder>()?;
    m.add_class::<crate::passage::PyPassageProblem>()?;
    m.add_class::<crate::video::PyRecordingRenderer>()?;
    m.add_function(wrap_pyfunction!(read_episode, m)?)?;
    m.add_function(wrap_pyfunction!(validate_json, m)?)?;
    m.add_function(wrap_pyfunction!(crate::arrays::recording_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(crate::generation::generation_jobs, m)?)?;
    m.add_function(wrap_pyfunction!(crate::generation::generate_job, m)?)?;
    m.add_function(wrap_pyfunction!(crate::identification::recording_users, m)?)?;
    m.add_function(wrap_pyfunction!(crate::identification::identify_job, m)?)?;
    m.add_function(wrap_pyfunction!(crate::identification::identification_table, m)?)?;
    m.add("ACTION_DIM", ACTION_DIM)?;
    m.add("ROBOT_OBS", ROBOT_OBS)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
