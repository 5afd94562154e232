//! Ctrl-C: the first press sets a flag that long work checks, so the files in progress are
//! finished with what is complete instead of being cut.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Installs the Ctrl-C handler once and returns the flag it sets.
pub fn flag() -> Arc<AtomicBool> {
    static FLAG: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
    FLAG.get_or_init(|| {
        let f = Arc::new(AtomicBool::new(false));
        let g = f.clone();
        // If a handler cannot be installed, Ctrl-C simply kills the process;
        // finished files are already renamed into place.
        let _ = ctrlc::set_handler(move || g.store(true, std::sync::atomic::Ordering::SeqCst));
        f
    })
    .clone()
}
