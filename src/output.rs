//! A command's output file, written under its temporary name (`<name>.part`) and renamed
//! into place only when whole: a full disk leaves neither a 0-byte nor a half file under the
//! name asked for, and the temporary file is removed.

use anyhow::Context as _;
use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path` whole or not at all; `what` names the argument (`--out`) in
/// errors. A folder given as `path` is refused before anything is written.
pub fn write_file(what: &str, path: &Path, bytes: impl AsRef<[u8]>) -> anyhow::Result<()> {
    if path.is_dir() {
        anyhow::bail!("{what} {}: is a folder; expected a file name", path.display());
    }
    let temp = slhap_recorder::write::temporary_path(path).with_context(|| format!("{what} {}: expected a file name", path.display()))?;
    let written = (|| -> std::io::Result<()> {
        let mut file = std::fs::File::create(&temp)?;
        file.write_all(bytes.as_ref())?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temp);
        anyhow::bail!("cannot write {} ({what}): {e}; nothing was left behind", path.display());
    }
    Ok(())
}
