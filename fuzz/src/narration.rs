//! The narration grammar: any utterance is parsed against the default scene's objects.

use slhap_sim::Scene;
use slhap_sim::task::parse_narration;
use std::sync::OnceLock;

/// The default scene's objects (name, kind), built once.
fn objects() -> &'static [(String, slhap_sim::ObjectKind)] {
    static OBJECTS: OnceLock<Vec<(String, slhap_sim::ObjectKind)>> = OnceLock::new();
    OBJECTS.get_or_init(|| match Scene::default_scene() {
        Ok(scene) => scene.names_and_kinds(),
        Err(e) => panic!("the built-in default scene does not load: {e}"),
    })
}

/// Parses `data` (as UTF-8, lossily) as one utterance.
pub fn narration(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let _ = parse_narration(&text, objects());
}
