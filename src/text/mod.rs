//! What the commands print: tables and reports as text, one module per part of the system.

pub mod identification;
pub mod initial;
pub mod planning;
pub mod relevance;
pub mod study;
pub mod validation;
