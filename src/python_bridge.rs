//! What the commands that run the `slhap` Python package (`htn plan`, `export lerobot`) share:
//! telling from Python's error output that the interpreter lacks the package.

/// True when `stderr` of `python -m slhap.…` says the `slhap` package is not installed.
pub fn lacks_slhap(stderr: &str) -> bool {
    stderr.contains("No module named slhap") || stderr.contains("No module named 'slhap'")
}
