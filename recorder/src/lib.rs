//! slhap-recorder: the MCAP layout of slhap demonstrations and episodes (see the crate README).
#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod bounds;
mod chunk;
pub mod dataset;
pub mod episode;
pub mod generate;
mod json_messages;
pub mod layout;
mod meta;
pub mod read;
pub mod recover;
pub mod sample;
mod scene;
pub mod snapshot_import;
mod tf;
pub mod time;
pub mod write;

pub use dataset::{DEFAULT_PLANS, DatasetError, load_users, load_users_at, recording_files, scene_objects};
pub use episode::{AgentAction, AgentObservation, AgentReward, Episode, EpisodeWriter, read_episode, read_episode_bytes};
pub use generate::{Dataset, GenerateError, Generated, file_name, generate, generate_default, generate_in_memory};
pub use meta::{RecordingStatus, TopicCounts};
pub use read::{ReadError, ReadErrorKind, Recording, read_demonstration, read_recording, read_recording_bytes};
pub use recover::{RecoveredFile, RecoveryReport, recover_bytes, recover_file};
pub use snapshot_import::{ImportError, ImportReport, Lost, MissingValue, SnapshotJson, import_snapshot_files, import_snapshots};
pub use write::{
    DemoHeader, DemoWriter, FileSink, WriteError, WriteErrorKind, WriteSettings, WriteStats, temporary_path, write_demonstration,
    write_demonstration_to, write_demonstration_with, write_partial_demonstration,
};
