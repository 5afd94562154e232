//! libFuzzer binary of the `scene_toml` target (see slhap_fuzz).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| slhap_fuzz::scene::scene_toml(data));
