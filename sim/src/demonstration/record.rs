//! What a demonstration or episode records: motion-capture frames, the
//! narration, the ground truth real data never has, feature snapshots,
//! joint states, and what is needed to draw and rebuild the scene. The
//! recorder writes this to MCAP and reads it back.

use crate::task::PrimitiveCall;
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What kind of recording this is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordKind {
    /// A narrated demonstration of a plan by the synthetic demonstrator.
    Demonstration,
    /// Start/end feature snapshots of youBot *move* demonstrations.
    Moves,
    /// An agent's or the robot's episode.
    Episode,
}

/// Motion-capture noise and sampling settings, and the narration's timing
/// spread and mistakes (what a microphone and a tracker add to the truth).
/// Fields added after the first release default when a recording lacks them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NoiseParams {
    /// Standard deviation of the white position noise on every recorded pose (m).
    pub position_sd: f64,
    /// Standard deviation of the rotation noise (rad, per axis).
    pub rotation_sd: f64,
    /// Probability that a frame is dropped (every marker at once).
    pub drop_probability: f64,
    /// Sampling rate of the motion capture (Hz).
    pub rate_hz: f64,
    /// Per-utterance onset jitter on top of the user's habit (s; the
    /// standard deviation is half of it).
    pub narration_jitter: f64,
    /// Stationary standard deviation of each marker's slowly drifting bias
    /// (m per axis; an AR(1) process).
    #[serde(default)]
    pub drift_sd: f64,
    /// Correlation time of the drift (s).
    #[serde(default = "default_drift_time")]
    pub drift_time: f64,
    /// Occlusion gaps per marker per minute: the marker is missing (`None`)
    /// for 0.1–1 s while the others are tracked.
    #[serde(default)]
    pub occlusions_per_minute: f64,
    /// Probability per marker and frame of a single-frame outlier (a jump
    /// of 2–8 cm).
    #[serde(default)]
    pub outlier_probability: f64,
    /// Probability per utterance of a narration mistake: a wrong reference
    /// object or a skipped utterance (half each).
    #[serde(default)]
    pub misnarration_rate: f64,
}

fn default_drift_time() -> f64 {
    5.0
}

/// Shortest and longest occlusion gap (s).
pub const OCCLUSION_SECONDS: (f64, f64) = (0.1, 1.0);
/// Smallest and largest jump of a single-frame outlier (m).
pub const OUTLIER_JUMP: (f64, f64) = (0.02, 0.08);

impl Default for NoiseParams {
    /// About 1 mm and 0.5° of white noise on every pose, a drifting bias of
    /// 0.3 mm (5 s correlation), 2 occlusion gaps per marker per minute,
    /// one outlier per marker every 20 s, 1 % dropped frames, 100 Hz
    /// sampling, 0.6 s of per-utterance onset jitter, no narration mistakes.
    fn default() -> Self {
        NoiseParams {
            position_sd: 0.001,
            rotation_sd: 0.5f64.to_radians(),
            drop_probability: 0.01,
            rate_hz: 100.0,
            narration_jitter: 0.6,
            drift_sd: 0.0003,
            drift_time: default_drift_time(),
            occlusions_per_minute: 2.0,
            outlier_probability: 0.0005,
            misnarration_rate: 0.0,
        }
    }
}

impl NoiseParams {
    /// No noise at all, sampled at `rate_hz` (robot episodes, imports).
    pub fn none(rate_hz: f64) -> Self {
        NoiseParams {
            position_sd: 0.0,
            rotation_sd: 0.0,
            drop_probability: 0.0,
            rate_hz,
            narration_jitter: 0.0,
            drift_sd: 0.0,
            drift_time: default_drift_time(),
            occlusions_per_minute: 0.0,
            outlier_probability: 0.0,
            misnarration_rate: 0.0,
        }
    }

    /// The defaults without tracker failures (drift, occlusions, outliers,
    /// dropped frames): white noise only.
    pub fn white_only() -> Self {
        NoiseParams { drop_probability: 0.0, drift_sd: 0.0, occlusions_per_minute: 0.0, outlier_probability: 0.0, ..NoiseParams::default() }
    }
}

/// Metadata of a recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoMeta {
    /// Kind of recording.
    pub kind: RecordKind,
    /// Plan name (`main1`, a file name, `moves:base-absolute`, ...).
    pub plan: String,
    /// The plan's primitives, in order.
    pub steps: Vec<PrimitiveCall>,
    /// Who demonstrated (`user 3`, `youbot`, `agent`).
    pub user: String,
    /// The user's style parameters, by name.
    pub user_style: BTreeMap<String, f64>,
    /// The seed everything random in this recording came from.
    pub seed: u64,
    /// Noise settings.
    pub noise: NoiseParams,
    /// Scene name.
    pub scene: String,
    /// Generator name and version, e.g. `slhap 0.1.0`.
    pub generator: String,
    /// Anything else worth keeping (environment arguments, counters).
    pub extra: BTreeMap<String, String>,
}

/// One motion-capture frame: the pose of every tracked frame at `time`, or
/// `None` where a marker was lost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MocapFrame {
    /// Simulation time (s).
    pub time: f64,
    /// Poses in the world frame, aligned with [`Demonstration::frame_names`].
    pub poses: Vec<Option<Isometry3<f64>>>,
}

/// One narrated utterance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Utterance {
    /// What was said.
    pub text: String,
    /// What it means (the primitive and its arguments).
    pub call: PrimitiveCall,
    /// When speech began (s).
    pub onset: f64,
    /// How long it lasted (s).
    pub duration: f64,
}

/// Ground truth of one primitive occurrence (DESIGN.md section 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrimitiveSpan {
    /// Position in the plan.
    pub index: usize,
    /// The primitive and its arguments.
    pub call: PrimitiveCall,
    /// Start of the primitive's core (s): after the transition.
    pub start: f64,
    /// End of the core (s): before the next transition.
    pub end: f64,
    /// Times an expert coder would accept as the start (s, s).
    pub start_band: [f64; 2],
    /// Times an expert coder would accept as the end (s, s).
    pub end_band: [f64; 2],
    /// The part a viable trajectory must contain (s, s): the insertion,
    /// the extraction, the lift or the placing.
    pub essential: [f64; 2],
    /// Corrections the demonstrator needed (jams noticed and fixed).
    pub corrections: u32,
    /// When the hand set off for this primitive (s): the transition's start.
    #[serde(default)]
    pub transition_start: f64,
    /// False starts in the transition: the hand headed for a wrong object,
    /// stopped and turned back.
    #[serde(default)]
    pub false_starts: u32,
    /// Regrasps in the core: a part grasped, let go and grasped again.
    #[serde(default)]
    pub regrasps: u32,
    /// Hesitations inside the core: a motion stopped part way and resumed.
    #[serde(default)]
    pub hesitations: u32,
    /// What the narration of this primitive said.
    #[serde(default)]
    pub narration: NarrationTruth,
}

/// Whether a primitive was narrated as performed (ground truth).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum NarrationTruth {
    /// Its utterance names the primitive and its objects.
    #[default]
    Spoken,
    /// Its utterance names this reference object instead of the true one.
    WrongReference {
        /// The object named.
        said: String,
    },
    /// The person said nothing for it.
    Skipped,
}

/// Start or end of a move demonstration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SnapshotPhase {
    /// The state before the move.
    Start,
    /// The state after the move.
    End,
}

/// How far from 1 the norm of a snapshot's orientation quaternion (`<frame>_ox.._ow`) may
/// be: a recorder's rounding, not a zero or unnormalised quaternion.
pub const QUATERNION_NORM_TOLERANCE: f64 = 0.1;

/// The suffixes of a frame's seven snapshot features, as the original teleoperation recorder
/// named them: `<frame>_x`, `_y`, `_z` (position), then `_ox`, `_oy`, `_oz`, `_ow` (quaternion).
pub const POSE_SUFFIXES: [&str; 7] = ["x", "y", "z", "ox", "oy", "oz", "ow"];

/// A feature snapshot: named numbers, `None` for a lost marker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeatureSnapshot {
    /// Which demonstration of the file it belongs to.
    pub demo: usize,
    /// Start or end.
    pub phase: SnapshotPhase,
    /// Simulation time (s).
    pub time: f64,
    /// Features by name (`base_link_x`, `arm_joint_3`, ...).
    pub features: BTreeMap<String, Option<f64>>,
    /// Non-numeric fields by name, as text (an imported file's `state = "initial"`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub labels: BTreeMap<String, String>,
}

/// The robot's joints at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointStateSample {
    /// Simulation time (s).
    pub time: f64,
    /// Joint names.
    pub names: Vec<String>,
    /// Positions (rad or m).
    pub positions: Vec<f64>,
    /// Velocities (rad/s or m/s).
    pub velocities: Vec<f64>,
    /// Efforts (N·m or N).
    pub efforts: Vec<f64>,
}

/// A primitive shape for drawing the scene (`/scene`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum VisualKind {
    /// A box of this size (m).
    Cube {
        /// Extent along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder along z.
    Cylinder {
        /// Diameter (m).
        diameter: f64,
        /// Height (m).
        height: f64,
    },
    /// A sphere centred at the shape's pose.
    Sphere {
        /// Diameter (m).
        diameter: f64,
    },
}

/// A shape attached to a tracked frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VisualShape {
    /// The frame it moves with.
    pub frame: String,
    /// A unique id.
    pub id: String,
    /// The shape.
    pub kind: VisualKind,
    /// Its pose in the frame (centre of the shape).
    pub pose: Isometry3<f64>,
    /// RGBA colour in [0, 1].
    pub color: [f32; 4],
}

/// A whole recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Demonstration {
    /// Metadata.
    pub meta: DemoMeta,
    /// Names of the tracked frames (`hand`, object names, robot links).
    pub frame_names: Vec<String>,
    /// Motion-capture frames, in time order.
    pub frames: Vec<MocapFrame>,
    /// Narration, in time order.
    pub narration: Vec<Utterance>,
    /// Ground truth per primitive occurrence.
    pub ground_truth: Vec<PrimitiveSpan>,
    /// Feature snapshots (move demonstrations).
    pub snapshots: Vec<FeatureSnapshot>,
    /// Joint states (robot episodes).
    pub joint_states: Vec<JointStateSample>,
    /// Shapes to draw.
    pub visuals: Vec<VisualShape>,
    /// The scene file's name and text (an attachment, so a file is
    /// self-contained).
    pub scene_file: (String, String),
    /// The URDF's name and text, if the scene has a robot.
    pub urdf_file: Option<(String, String)>,
}

impl Demonstration {
    /// Index of the tracked frame named `name`.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frame_names.iter().position(|n| n == name)
    }

    /// Duration (s) from the first to the last frame.
    pub fn duration(&self) -> f64 {
        match (self.frames.first(), self.frames.last()) {
            (Some(a), Some(b)) => b.time - a.time,
            _ => 0.0,
        }
    }

    /// The scene the recording carries (its attached scene file and URDF); `label` names the
    /// recording in errors.
    pub fn attached_scene(&self, label: &str) -> Result<crate::Scene, crate::scene::SceneError> {
        let (name, text) = &self.scene_file;
        let files: Vec<(String, String)> = self.urdf_file.iter().cloned().collect();
        crate::Scene::from_memory(text, &format!("{label} (attached {name})"), &files)
    }

    /// The recorded track of frame `name`: (time, pose) where present.
    pub fn track(&self, name: &str) -> Vec<(f64, Isometry3<f64>)> {
        let Some(i) = self.frame_index(name) else {
            return Vec::new();
        };
        self.frames.iter().filter_map(|f| f.poses.get(i).copied().flatten().map(|p| (f.time, p))).collect()
    }
}

/// One user's recordings: identification runs for each user independently (seed 001).
#[derive(Debug, Clone)]
pub struct UserRecordings {
    /// The user's name as recorded.
    pub user: String,
    /// Their demonstrations, in plan order (main1, main2, nut, tire, others).
    pub demos: Vec<Demonstration>,
    /// The files, for error messages.
    pub labels: Vec<String>,
}
