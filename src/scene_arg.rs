//! The `--scene` argument: a scene file, `builtin:<name>`, or the built-in
//! default scene when absent.

use slhap_sim::Scene;

/// Loads the scene named by a `--scene` argument.
pub fn load_scene(arg: Option<&str>) -> anyhow::Result<Scene> {
    Ok(Scene::from_argument(arg)?)
}
