//! The URDF loader, inside the default scene: any text is either refused or loads as the
//! youBot's description, builds and steps.

use slhap_sim::Scene;
use slhap_sim::scene::BUILTIN;

/// Loads the built-in tire mockup with `data` as its robot's URDF file.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Some((_, scene)) = BUILTIN.iter().find(|(n, _)| *n == "tire_mockup.toml") else { panic!("the built-in tire mockup is missing") };
    let files = vec![("youbot.urdf".to_string(), text.to_string())];
    if let Ok(scene) = Scene::from_memory(scene, "tire_mockup.toml", &files) {
        crate::scene::run(&scene);
    }
}
