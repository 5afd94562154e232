//! The panic guard of the PyO3 boundary: a Rust panic inside a call becomes an error with its
//! message (Python `RuntimeError`), never a crash of the interpreter.

use crate::error::EnvError;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The text of a panic's payload.
pub(crate) fn payload_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// The message of a caught panic.
pub(crate) fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    payload_text(p.as_ref())
}

/// Runs `f`, turning a panic into [`EnvError::Panic`].
pub(crate) fn guarded<T>(f: impl FnOnce() -> Result<T, EnvError>) -> Result<T, EnvError> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => Err(EnvError::Panic(panic_message(p))),
    }
}
