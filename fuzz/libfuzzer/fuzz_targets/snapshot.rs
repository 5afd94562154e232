//! libFuzzer binary of the `snapshot` target (see slhap_fuzz).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| slhap_fuzz::snapshot::snapshot(data));
