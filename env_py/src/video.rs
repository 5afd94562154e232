//! Rendering a recording's frames for the LeRobot export's videos (`slhap.lerobot --video`):
//! the recording's attached scene in a world that is not simulated, put in each recorded state
//! (`World::show`) and drawn by the CPU ray caster from the env's camera.

use crate::core::camera;
use crate::guard::guarded;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use slhap_sim::World;
use slhap_sim::demonstration::Demonstration;
use slhap_sim::render::{Camera, render};
use std::path::PathBuf;

/// Renders the states of one recording (`RecordingRenderer(path, width, height)`).
#[pyclass(name = "RecordingRenderer", module = "slhap._native")]
pub(crate) struct PyRecordingRenderer {
    demo: Demonstration,
    /// The times of the recording's `/tf` frames and of its joint states (s).
    frame_times: Vec<f64>,
    joint_times: Vec<f64>,
    world: World,
    camera: Camera,
}

/// The index of the last sample at or before `t` (the first before any), from sample times.
fn at_or_before(times: &[f64], t: f64) -> usize {
    times.partition_point(|s| *s <= t + 1e-9).saturating_sub(1)
}

#[pymethods]
impl PyRecordingRenderer {
    /// Reads `path` and builds the world of its attached scene; images are `width` × `height`.
    #[new]
    fn new(py: Python<'_>, path: PathBuf, width: u32, height: u32) -> PyResult<Self> {
        let camera = camera(width, height);
        camera.validate().map_err(|e| PyValueError::new_err(format!("RecordingRenderer({width}, {height}): {e}")))?;
        let label = path.display().to_string();
        let (demo, world) = py
            .detach(|| {
                guarded(|| {
                    let e = slhap_recorder::read_episode(&path).map_err(|e| crate::EnvError::arg("path", e.to_string()))?;
                    let demo = e.recording.demonstration;
                    let scene =
                        demo.attached_scene(&label).map_err(|e| crate::EnvError::arg("path", format!("the attached scene: {e}")))?;
                    let world = World::new(&scene).map_err(|e| crate::EnvError::arg("path", format!("the attached scene: {e}")))?;
                    Ok((demo, world))
                })
            })
            .map_err(|e| PyValueError::new_err(format!("{label}: {}", e.to_string().replace("invalid argument `path`: ", ""))))?;
        let frame_times = demo.frames.iter().map(|f| f.time).collect();
        let joint_times = demo.joint_states.iter().map(|j| j.time).collect();
        Ok(PyRecordingRenderer { demo, frame_times, joint_times, world, camera })
    }

    /// Renders the recorded state at each time of `times` (s, the recording's clock: the last
    /// `/tf` frame and joint state at or before it): uint8 array (len(times), height, width, 3).
    fn render<'py>(&mut self, py: Python<'py>, times: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyAny>> {
        let times: Vec<f64> = times.as_slice()?.to_vec();
        let (w, h) = (self.camera.width as usize, self.camera.height as usize);
        let PyRecordingRenderer { demo, frame_times, joint_times, world, camera } = self;
        let rgb = py
            .detach(|| {
                guarded(|| {
                    let mut rgb = Vec::with_capacity(times.len() * w * h * 3);
                    for t in &times {
                        let poses: &[Option<nalgebra::Isometry3<f64>>] =
                            if frame_times.is_empty() { &[] } else { &demo.frames[at_or_before(frame_times, *t)].poses };
                        let joints = (!joint_times.is_empty()).then(|| &demo.joint_states[at_or_before(joint_times, *t)]);
                        world
                            .show(&demo.frame_names, poses, joints.map(|j| (j.names.as_slice(), j.positions.as_slice())))
                            .map_err(|e| crate::EnvError::arg("path", e.to_string()))?;
                        rgb.extend(render(world, camera).image.rgb);
                    }
                    Ok(rgb)
                })
            })
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyArray1::from_vec(py, rgb).reshape([times.len(), h, w, 3])?.into_any())
    }
}
