//! Where a scene's files come from: a folder on disk, or the scenes compiled
//! into the binary. A scene may name other files (its URDF) only inside its
//! own folder.

use super::SceneError;
use std::path::{Component, Path, PathBuf};

/// The scenes compiled into the binary, so `slhap` needs no files to run.
pub const BUILTIN: &[(&str, &str)] = &[
    ("tire_mockup.toml", include_str!("../../../scenes/tire_mockup.toml")),
    ("car_four_hubs.toml", include_str!("../../../scenes/car_four_hubs.toml")),
    ("work_arena.toml", include_str!("../../../scenes/work_arena.toml")),
    ("youbot.urdf", include_str!("../../../scenes/youbot.urdf")),
];

/// A place scene files are read from.
#[derive(Debug, Clone)]
pub(crate) enum Source {
    /// A folder on disk.
    Dir(PathBuf),
    /// The compiled-in scenes.
    Builtin,
    /// Files held in memory (the attachments of a recording), by name.
    Memory(Vec<(String, String)>),
}

impl Source {
    /// Reads `reference` (as written in field `field` of `file`, at `line`),
    /// refusing anything that would read outside the scene's folder.
    pub fn read(&self, file: &str, line: Option<usize>, field: &str, reference: &str) -> Result<String, SceneError> {
        check_reference(file, line, field, reference)?;
        match self {
            Source::Dir(dir) => read_inside(dir, reference).map_err(|e| SceneError::new(file, line, field, e)),
            Source::Builtin => BUILTIN
                .iter()
                .find(|(n, _)| *n == reference)
                .map(|(_, t)| t.to_string())
                .ok_or_else(|| SceneError::new(file, line, field, format!("no built-in file `{reference}`"))),
            Source::Memory(files) => files
                .iter()
                .find(|(n, _)| n == reference)
                .map(|(_, t)| t.clone())
                .ok_or_else(|| SceneError::new(file, line, field, format!("`{reference}` is not among the files given"))),
        }
    }
}

/// The largest file a scene may read (bytes): the youBot's URDF is 30 kB.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Reads `reference` in `dir` after resolving every link: refused without reading a byte if
/// the resolved file lies outside `dir` (a symbolic link out of the folder, or a linked
/// folder), is not a regular file (a FIFO, a device such as `/dev/zero`), or is larger than
/// [`MAX_FILE_BYTES`].
fn read_inside(dir: &Path, reference: &str) -> Result<String, String> {
    let cannot = |e: std::io::Error| format!("cannot read `{reference}` next to the scene: {e}");
    let root = dir.canonicalize().map_err(cannot)?;
    let path = dir.join(reference).canonicalize().map_err(cannot)?;
    if !path.starts_with(&root) {
        return Err(format!(
            "file reference `{reference}` resolves to {} outside the scene's folder {} (through a symbolic link); expected a file inside it",
            path.display(),
            root.display()
        ));
    }
    read_regular(&path, reference)
}

/// Reads a regular file of at most [`MAX_FILE_BYTES`], refusing anything else before reading.
pub(crate) fn read_regular(path: &Path, name: &str) -> Result<String, String> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read `{name}`: {e}"))?;
    if !meta.is_file() {
        return Err(format!("`{name}` is not a regular file (a FIFO, a device or a folder); expected a text file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(format!("`{name}` has {} bytes; expected at most {MAX_FILE_BYTES}", meta.len()));
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_string(&mut text))
        .map_err(|e| format!("cannot read `{name}`: {e}"))?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(format!("`{name}` grew past {MAX_FILE_BYTES} bytes while read; expected at most that"));
    }
    Ok(text)
}

/// Checks that a file reference stays inside the scene's folder: no URL or
/// `package://` scheme, no absolute path, no `..`.
pub(crate) fn check_reference(file: &str, line: Option<usize>, field: &str, reference: &str) -> Result<(), SceneError> {
    let bad = |why: &str| {
        Err(SceneError::new(
            file,
            line,
            field,
            format!("file reference `{reference}` {why}; expected a plain relative path inside the scene's folder"),
        ))
    };
    if reference.is_empty() {
        return bad("is empty");
    }
    if reference.contains("://") {
        return bad("is a URL or package:// path");
    }
    let p = Path::new(reference);
    if p.is_absolute() || reference.starts_with('/') || reference.starts_with('\\') {
        return bad("is absolute");
    }
    if p.components().any(|c| matches!(c, Component::ParentDir | Component::Prefix(_) | Component::RootDir)) {
        return bad("leaves the scene's folder");
    }
    Ok(())
}
