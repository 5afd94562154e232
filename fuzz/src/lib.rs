//! Fuzz targets of slhap's readers of outside input. Each target takes arbitrary bytes and
//! must return without panicking, whatever the bytes; where a reader accepts its input,
//! the target also uses the result the way the program does (a scene is built into a
//! physics world and stepped, a recovered recording is read back).
//!
//! The same functions are driven two ways: by `tests/bounded.rs` under `cargo test` (the
//! seed corpus in `fuzz/corpus/` plus seeded mutations of it, on stable Rust), and by
//! libFuzzer through `cargo fuzz` in `fuzz/libfuzzer/` (coverage-guided, nightly Rust).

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
