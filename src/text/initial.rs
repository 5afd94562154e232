//! The initial-state check, as printed.

use slhap_execute::initial_state::InitialState;
use std::fmt::Write as _;

/// The initial-state check, as printed.
pub fn initial_text(s: &InitialState) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    for c in &s.checks {
        let mark = if c.holds == c.expected { "ok  " } else { "FAIL" };
        writeln!(out, "  {mark} {:<38} {:<5} {}", c.predicate, c.holds, c.detail)?;
    }
    writeln!(out, "  deepest interpenetration of a movable object: {:.3} mm", s.deepest_interpenetration_m * 1e3)?;
    if let Some(r) = &s.robot {
        writeln!(out, "  youBot {r}")?;
    }
    writeln!(out, "  {} of {} checks as expected", s.checks.len() - s.failures, s.checks.len())?;
    Ok(out)
}
