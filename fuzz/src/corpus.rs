//! The seed corpus: `fuzz/corpus/<target>/`, one input per file, in the repository.

use std::path::{Path, PathBuf};

/// The corpus folder of `target`.
pub fn folder(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus").join(target)
}

/// Every input of `target`'s corpus, sorted by file name so runs are repeatable.
pub fn inputs(target: &str) -> std::io::Result<Vec<(String, Vec<u8>)>> {
    let dir = folder(target);
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>()?;
    names.sort();
    names
        .into_iter()
        .filter(|p| p.is_file())
        .map(|p| Ok((p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(), std::fs::read(&p)?)))
        .collect()
}
