//! Generating a dataset of narrated demonstrations: users × plans, one MCAP file each, in
//! parallel on every core. A stop flag (set by the caller's Ctrl-C handler) finishes the
//! files in progress with what is complete; progress goes to a callback.

use crate::write::{WriteError, write_demonstration, write_demonstration_to, write_partial_demonstration};
use rayon::prelude::*;
use slhap_sim::Scene;
use slhap_sim::demonstration::{DemoConfig, DemoError, Demonstration, demonstrate_as_user, user_name};
use slhap_sim::progress::{Counter, ProgressFn};
use slhap_sim::task::Plan;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// Why a dataset could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The output folder cannot be created.
    #[error("cannot create {}: {source}", .path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The demonstrator failed.
    #[error("{plan} by {user}: {message}")]
    Demonstration {
        /// Plan name.
        plan: String,
        /// The user.
        user: String,
        /// What the demonstrator said.
        message: String,
    },
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The default scene or plans could not be built.
    #[error("{0}")]
    Setup(String),
    /// The stop flag was set before every file was written.
    #[error("interrupted: {written} of {total} files written ({complete} complete)")]
    Interrupted {
        /// Files written (complete or partial).
        written: usize,
        /// Files asked for.
        total: usize,
        /// Complete files among them.
        complete: usize,
    },
}

/// One demonstration of the dataset.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Generated {
    /// The file written.
    pub path: PathBuf,
    /// Plan name.
    pub plan: String,
    /// 1-based user number.
    pub user: usize,
    /// Demonstration length (s of simulation).
    pub seconds: f64,
    /// Corrections the demonstrator needed.
    pub corrections: u32,
    /// Primitives performed.
    pub primitives: usize,
    /// File size (bytes).
    pub bytes: u64,
    /// Whether the file is complete (false: cut short by the stop flag).
    pub complete: bool,
}

/// A generated dataset.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Dataset {
    /// Every file, by plan then user.
    pub files: Vec<Generated>,
    /// Wall time (s).
    pub wall_seconds: f64,
    /// Threads used.
    pub threads: usize,
}

impl Dataset {
    /// Total simulated seconds.
    pub fn seconds(&self) -> f64 {
        self.files.iter().map(|f| f.seconds).sum()
    }

    /// Total bytes.
    pub fn bytes(&self) -> u64 {
        self.files.iter().map(|f| f.bytes).sum()
    }

    /// Total corrections.
    pub fn corrections(&self) -> u32 {
        self.files.iter().map(|f| f.corrections).sum()
    }
}

/// The file name of one demonstration.
pub fn file_name(plan: &str, user: usize) -> String {
    let stem: String = plan.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    format!("{stem}_user{user}.mcap")
}

/// The jobs of a dataset of `plans` × `users`: (plan index, 0-based user), by plan then user.
pub fn jobs(plans: usize, users: usize) -> Vec<(usize, usize)> {
    (0..plans).flat_map(|p| (0..users).map(move |u| (p, u))).collect()
}

/// One file of a dataset made in memory: `plan` demonstrated by user `user` (0-based) of the
/// dataset seeded `seed`, recorded to the bytes [`generate`] writes to
/// `file_name(&plan.name, user + 1)` (a distributed driver ships them and writes the file).
pub fn generate_in_memory(
    scene: &Scene,
    plan: &Plan,
    seed: u64,
    user: usize,
    config: &DemoConfig,
) -> Result<(Generated, Vec<u8>), GenerateError> {
    let path = PathBuf::from(file_name(&plan.name, user + 1));
    let demo = demonstrate_as_user(scene, plan, seed, user, config, None).map_err(|e| GenerateError::Demonstration {
        plan: plan.name.clone(),
        user: user_name(user),
        message: e.to_string(),
    })?;
    let (stats, sink) = write_demonstration_to(std::io::Cursor::new(Vec::new()), &path, &demo)?;
    Ok((Generated::of(path, plan, user, &demo, stats.bytes, true), sink.into_inner()))
}

impl Generated {
    /// The report of `demo`, user `user` (0-based) of `plan`, written to `path` in `bytes`.
    fn of(path: PathBuf, plan: &Plan, user: usize, demo: &Demonstration, bytes: u64, complete: bool) -> Generated {
        Generated {
            path,
            plan: plan.name.clone(),
            user: user + 1,
            seconds: demo.duration(),
            corrections: demo.ground_truth.iter().map(|g| g.corrections).sum(),
            primitives: demo.ground_truth.len(),
            bytes,
            complete,
        }
    }
}

/// Generates `users` demonstrations of each plan into `out`. When `stop` is set, the files in
/// progress are finished as partial recordings and [`GenerateError::Interrupted`] is returned.
#[allow(clippy::too_many_arguments)]
pub fn generate(
    scene: &Scene,
    plans: &[Plan],
    users: usize,
    seed: u64,
    config: &DemoConfig,
    out: &Path,
    stop: Option<&AtomicBool>,
    progress: ProgressFn,
) -> Result<Dataset, GenerateError> {
    std::fs::create_dir_all(out).map_err(|source| GenerateError::Folder { path: out.to_path_buf(), source })?;
    let jobs = jobs(plans.len(), users);
    let never = AtomicBool::new(false);
    let stop = stop.unwrap_or(&never);
    let counter = Counter::new("generating demonstrations", jobs.len(), progress);
    let t0 = std::time::Instant::now();
    let results: Vec<Result<Option<Generated>, GenerateError>> = jobs
        .par_iter()
        .map(|&(p, u)| {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let plan = &plans[p];
            let path = out.join(file_name(&plan.name, u + 1));
            let (demo, complete) = match demonstrate_as_user(scene, plan, seed, u, config, Some(stop)) {
                Ok(d) => (d, true),
                Err(DemoError::Stopped(partial)) => (*partial, false),
                Err(e) => {
                    return Err(GenerateError::Demonstration { plan: plan.name.clone(), user: user_name(u), message: e.to_string() });
                }
            };
            let stats = if complete {
                write_demonstration(&path, &demo)?
            } else {
                write_partial_demonstration(&path, &demo, "interrupted (Ctrl-C)")?
            };
            counter.inc();
            Ok(Some(Generated::of(path, plan, u, &demo, stats.bytes, complete)))
        })
        .collect();
    let mut files = Vec::new();
    for r in results {
        if let Some(g) = r? {
            files.push(g);
        }
    }
    if stop.load(Ordering::Relaxed) {
        return Err(GenerateError::Interrupted {
            written: files.len(),
            total: jobs.len(),
            complete: files.iter().filter(|f| f.complete).count(),
        });
    }
    Ok(Dataset { files, wall_seconds: t0.elapsed().as_secs_f64(), threads: rayon::current_num_threads() })
}

/// The default scene and plans (main1, main2, nut, tire).
pub fn default_plans() -> Result<(Scene, Vec<Plan>), GenerateError> {
    let scene = Scene::default_scene().map_err(|e| GenerateError::Setup(e.to_string()))?;
    let plans = Plan::default_plans().map_err(|e| GenerateError::Setup(e.to_string()))?;
    Ok((scene, plans))
}

/// Generates the default dataset (`users` × main1, main2, nut, tire on the default scene)
/// with `config` into `out`.
pub fn generate_default(
    users: usize,
    seed: u64,
    config: &DemoConfig,
    out: &Path,
    stop: Option<&AtomicBool>,
    progress: ProgressFn,
) -> Result<Dataset, GenerateError> {
    let (scene, plans) = default_plans()?;
    generate(&scene, &plans, users, seed, config, out, stop, progress)
}
