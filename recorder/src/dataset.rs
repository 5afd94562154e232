//! A folder of recordings as the learners take it: the MCAP files of the arguments, read in
//! parallel and grouped by user (seed 001 ran identification for each user independently),
//! each user's in plan order; and the scene a recording carries, rebuilt from its attachment.

use crate::read::{ReadError, read_recording};
use rayon::prelude::*;
use slhap_sim::ObjectKind;
use slhap_sim::demonstration::{Demonstration, UserRecordings};
use std::path::PathBuf;

pub use slhap_sim::task::DEFAULT_PLANS;

/// Why a folder of recordings cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// A folder could not be listed.
    #[error("cannot read folder {}: {source}", .path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// No `.mcap` file among the arguments.
    #[error("no .mcap files given")]
    Empty,
    /// A recording could not be read.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The scene a recording carries cannot be loaded.
    #[error("{label}: the attached scene: {message}")]
    Scene {
        /// The recording.
        label: String,
        /// What the scene loader said.
        message: String,
    },
}

/// The MCAP files of the arguments (files, or folders of files, each folder's sorted by name).
pub fn recording_files(args: &[PathBuf]) -> Result<Vec<PathBuf>, DatasetError> {
    let mut files = Vec::new();
    for a in args {
        if a.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(a)
                .map_err(|source| DatasetError::Folder { path: a.clone(), source })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
                .collect();
            v.sort();
            files.extend(v);
        } else {
            files.push(a.clone());
        }
    }
    if files.is_empty() {
        return Err(DatasetError::Empty);
    }
    Ok(files)
}

fn plan_rank(plan: &str) -> usize {
    DEFAULT_PLANS.iter().position(|p| *p == plan).unwrap_or(DEFAULT_PLANS.len())
}

/// Reads `files` (in parallel) and groups them by user: users in the order of their number,
/// each user's recordings in plan order.
pub fn load_users(files: &[PathBuf]) -> Result<Vec<UserRecordings>, DatasetError> {
    let read: Vec<Result<(PathBuf, Demonstration), ReadError>> =
        files.par_iter().map(|f| Ok((f.clone(), read_recording(f)?.demonstration))).collect();
    let mut users: Vec<UserRecordings> = Vec::new();
    for r in read {
        let (path, demo) = r?;
        let label = path.display().to_string();
        match users.iter_mut().find(|u| u.user == demo.meta.user) {
            Some(u) => {
                u.demos.push(demo);
                u.labels.push(label);
            }
            None => users.push(UserRecordings { user: demo.meta.user.clone(), demos: vec![demo], labels: vec![label] }),
        }
    }
    for u in &mut users {
        let mut idx: Vec<usize> = (0..u.demos.len()).collect();
        idx.sort_by_key(|&i| (plan_rank(&u.demos[i].meta.plan), u.labels[i].clone()));
        u.demos = idx.iter().map(|&i| u.demos[i].clone()).collect();
        u.labels = idx.iter().map(|&i| u.labels[i].clone()).collect();
    }
    users.sort_by_key(|u| (u.user.split_whitespace().last().and_then(|n| n.parse::<usize>().ok()).unwrap_or(usize::MAX), u.user.clone()));
    Ok(users)
}

/// Reads the recordings under `paths` (files or folders) grouped by user.
pub fn load_users_at(paths: &[PathBuf]) -> Result<Vec<UserRecordings>, DatasetError> {
    load_users(&recording_files(paths)?)
}

/// The objects (names and kinds) of the scene attached to a recording, for the narration grammar.
pub fn scene_objects(demo: &Demonstration, label: &str) -> Result<Vec<(String, ObjectKind)>, DatasetError> {
    let scene = demo.attached_scene(label).map_err(|e| DatasetError::Scene { label: label.to_string(), message: e.to_string() })?;
    Ok(scene.names_and_kinds())
}
