//! libFuzzer binary of the `narration` target (see slhap_fuzz).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| slhap_fuzz::narration::narration(data));
