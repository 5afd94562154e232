//! The snapshot importer (the original recorder's JSON files): the bytes are split into an
//! initial-states file and a final-states file at the first NUL byte.

use slhap_recorder::{SnapshotJson, import_snapshots};

/// Imports the two halves of `data` (split at the first NUL; without one, the same text is
/// both files).
pub fn snapshot(data: &[u8]) {
    let (a, b) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, data),
    };
    let (Ok(initial), Ok(final_states)) = (std::str::from_utf8(a), std::str::from_utf8(b)) else { return };
    let _ =
        import_snapshots(&SnapshotJson { name: "initial.json", text: initial }, &SnapshotJson { name: "final.json", text: final_states });
}
