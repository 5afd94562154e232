//! A command's output file, written whole or not at all by the recorder's file sink
//! (`slhap_recorder::write::write_file`: under `<name>.part`, renamed into place when whole),
//! so a full disk leaves neither a 0-byte nor a half file under the name asked for.

use std::path::Path;

/// Writes `bytes` to `path` whole or not at all; `what` names the argument (`--out`) in
/// errors. A folder given as `path` is refused before anything is written.
pub fn write_file(what: &str, path: &Path, bytes: impl AsRef<[u8]>) -> anyhow::Result<()> {
    slhap_recorder::write::write_file(path, bytes.as_ref()).map_err(|e| anyhow::anyhow!("{what}: {e}"))?;
    Ok(())
}
