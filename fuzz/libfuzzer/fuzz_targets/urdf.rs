//! libFuzzer binary of the `urdf` target (see slhap_fuzz).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| slhap_fuzz::urdf::urdf(data));
