//! The scene TOML loader: any text either is refused with an error or loads, builds a
//! physics world and steps (what `scene check` accepts must run).

use slhap_sim::scene::BUILTIN;
use slhap_sim::{Scene, World};

/// Loads `data` as a scene file whose folder holds the built-in youBot URDF; a scene that
/// loads is built into a world and stepped twice.
pub fn scene_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let files: Vec<(String, String)> =
        BUILTIN.iter().filter(|(n, _)| n.ends_with(".urdf")).map(|(n, t)| (n.to_string(), t.to_string())).collect();
    if let Ok(scene) = Scene::from_memory(text, "fuzz.toml", &files) {
        run(&scene);
    }
}

/// Builds `scene` into a world and steps it: a scene the loader accepted must build.
pub(crate) fn run(scene: &Scene) {
    match World::new(scene) {
        Ok(mut world) => {
            world.step();
            world.step();
        }
        Err(e) => panic!("the loader accepted a scene that does not build: {e}"),
    }
}
