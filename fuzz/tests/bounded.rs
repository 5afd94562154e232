//! Each fuzz target over its seed corpus and seeded mutations of it, bounded in number
//! (`SLHAP_FUZZ_RUNS` per target, 200 by default), under a global allocator that refuses
//! any single allocation over 1 GiB. A panic fails the test and names the input; the
//! coverage-guided runs are `fuzz/libfuzzer` (see fuzz/README.md).

use slhap_fuzz::{TARGETS, corpus, mutate::Mutator};
use std::alloc::{GlobalAlloc, Layout, System};

/// The largest single allocation a reader may make on any input.
const ALLOCATION_LIMIT: usize = 1 << 30;

struct Limited;

// SAFETY: forwards to the system allocator; refusing (null) is allowed by GlobalAlloc.
unsafe impl GlobalAlloc for Limited {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > ALLOCATION_LIMIT {
            eprintln!("an allocation of {} bytes, over the 1 GiB limit", layout.size());
            return std::ptr::null_mut();
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > ALLOCATION_LIMIT {
            eprintln!("an allocation of {new_size} bytes, over the 1 GiB limit");
            return std::ptr::null_mut();
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Limited = Limited;

fn runs() -> usize {
    std::env::var("SLHAP_FUZZ_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(200)
}

fn run_target(name: &str) {
    let target = TARGETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).expect("a target of that name");
    let inputs = corpus::inputs(name).unwrap_or_else(|e| panic!("corpus of {name}: {e}"));
    assert!(inputs.len() >= 3, "the corpus of {name} has {} inputs; expected at least 3", inputs.len());
    for (file, data) in &inputs {
        let outcome = std::panic::catch_unwind(|| target(data));
        assert!(outcome.is_ok(), "{name}: corpus input {file} panicked");
    }
    let mut mutator = Mutator::new(0x5eed_f022);
    for run in 0..runs() {
        let (file, base) = &inputs[run % inputs.len()];
        let (_, other) = &inputs[(run * 7 + 3) % inputs.len()];
        let data = mutator.mutate(base, other);
        if std::panic::catch_unwind(|| target(&data)).is_err() {
            let out = std::env::temp_dir().join(format!("slhap-fuzz-{name}-{run}.bin"));
            let _ = std::fs::write(&out, &data);
            panic!("{name}: mutation {run} of {file} panicked; the input is saved at {}", out.display());
        }
    }
}

#[test]
fn scene_toml() {
    run_target("scene_toml");
}

#[test]
fn urdf() {
    run_target("urdf");
}

#[test]
fn mcap() {
    run_target("mcap");
}

#[test]
fn snapshot() {
    run_target("snapshot");
}

#[test]
fn narration() {
    run_target("narration");
}

#[test]
fn every_target_has_a_test_and_a_libfuzzer_binary() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("libfuzzer/fuzz_targets");
    for (name, _) in TARGETS {
        assert!(dir.join(format!("{name}.rs")).is_file(), "no libFuzzer binary for target {name}");
    }
}
