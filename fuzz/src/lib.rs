//! slhap-fuzz: fuzz targets of slhap's readers of outside input (see the crate README).
#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod corpus;
pub mod mcap;
pub mod mutate;
pub mod narration;
pub mod scene;
pub mod snapshot;
pub mod urdf;

/// A fuzz target: takes any bytes, must not panic.
pub type Target = fn(&[u8]);

/// Every target by name; the name is also its corpus folder and its libFuzzer binary.
pub const TARGETS: &[(&str, Target)] = &[
    ("scene_toml", scene::scene_toml),
    ("urdf", urdf::urdf),
    ("mcap", mcap::mcap),
    ("snapshot", snapshot::snapshot),
    ("narration", narration::narration),
];
