//! A dataset's file made in memory (for a distributed driver) has the bytes `generate` writes,
//! and a scene file shipped as text (with its URDF) gives the same bytes as the file itself.

use slhap_recorder::{file_name, generate, generate_in_memory};
use slhap_sim::Scene;
use slhap_sim::demonstration::DemoConfig;
use slhap_sim::task::Plan;
use std::path::Path;

#[test]
fn a_file_made_in_memory_has_the_bytes_generate_writes_and_a_shipped_scene_too() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/tire_mockup.toml");
    let scene = Scene::load(&path).expect("scene");
    let plan = Plan::builtin("nut").expect("plan");
    let out = std::env::temp_dir().join(format!("slhap-generate-in-memory-{}", std::process::id()));
    let config = DemoConfig::default();
    let ds = generate(&scene, std::slice::from_ref(&plan), 2, 7, &config, &out, None, &|_| {}).expect("generate");
    assert_eq!(ds.files.len(), 2);
    let files: Vec<(String, String)> = scene.urdf_attachment().into_iter().collect();
    assert!(!files.is_empty(), "the scene references the youBot's URDF");
    let shipped = Scene::from_memory(&scene.text, &scene.file, &files).expect("scene from memory");
    for user in 0..2 {
        let on_disk = std::fs::read(out.join(file_name(&plan.name, user + 1))).expect("file");
        let (g, bytes) = generate_in_memory(&scene, &plan, 7, user, &config).expect("in memory");
        assert_eq!(g.path, Path::new(&file_name(&plan.name, user + 1)));
        assert_eq!(g.bytes as usize, bytes.len());
        assert!(bytes == on_disk, "user {user}: the bytes made in memory differ from the file's");
        let (_, again) = generate_in_memory(&shipped, &plan, 7, user, &config).expect("shipped scene");
        assert!(again == on_disk, "user {user}: the scene shipped as text gives other bytes");
    }
    let (_, other) = generate_in_memory(&scene, &plan, 8, 0, &config).expect("other seed");
    assert!(other != std::fs::read(out.join(file_name(&plan.name, 1))).expect("file"), "another seed, other bytes");
    std::fs::remove_dir_all(&out).ok();
}
