//! The MCAP readers: a recording, an episode, and recovery of a damaged file, whose
//! result is read back as a recording.

use slhap_recorder::{read_episode_bytes, read_recording_bytes, recover_bytes};

/// Reads `data` as a demonstration recording and as an agent episode, then recovers it
/// and reads what was recovered.
pub fn mcap(data: &[u8]) {
    let _ = read_recording_bytes("fuzz.mcap", data);
    let _ = read_episode_bytes("fuzz.mcap", data);
    let recovered = recover_bytes("fuzz.mcap", data);
    let _ = recovered.to_recording();
}
