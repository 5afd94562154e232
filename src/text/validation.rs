//! Execution verdicts, as printed: per primitive, per scene, and a command's narration.

use slhap_execute::scenario::SceneRun;
use slhap_execute::tasks::CommandRun;
use slhap_execute::validate::PrimitiveSummary;
use std::fmt::Write as _;

/// Prints the per-primitive table of `summary`.
pub fn summary_text(summary: &[PrimitiveSummary]) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    writeln!(
        out,
        "{:<12} {:>9} {:>13} {:>10}  failures   (successes of scheduled, a primitive skipped after an earlier failure counting as failed; 95 % Wilson interval; goal mm: median distance of the object from its goal: the end of its planned path, the lifted or the put-down pose)",
        "primitive", "successes", "95 % interval", "goal mm"
    )?;
    for s in summary {
        let mut f: Vec<String> = s.failures.iter().map(|(c, k)| format!("{} {k}", c.name())).collect();
        if s.skipped > 0 {
            f.push(format!("skipped {}", s.skipped));
        }
        writeln!(
            out,
            "{:<12} {:>9} {:>13} {:>10}  {}",
            s.primitive,
            format!("{}/{}", s.successes, s.scheduled),
            format!("{:.0}–{:.0} %", 100.0 * s.wilson.low, 100.0 * s.wilson.high),
            s.median_position_error_mm.map(|e| format!("{e:.2}")).unwrap_or_else(|| "-".into()),
            if f.is_empty() { "-".to_string() } else { f.join(", ") }
        )?;
    }
    Ok(out)
}

/// Prints each primitive of a run with its verdict, and the ones skipped.
pub fn run_text(r: &SceneRun) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    for x in &r.results {
        let err = x.position_error_mm.map(|e| format!(", error {e:.2} mm")).unwrap_or_default();
        match x.failure {
            None => writeln!(out, "  ok    {} — {}: {}{err}", x.call, x.predicate, x.detail)?,
            Some(c) => writeln!(out, "  FAIL  {} — {} [{}]: {}{err}", x.call, x.predicate, c.name(), x.detail)?,
        }
    }
    for s in &r.skipped {
        writeln!(out, "  skip  {s}")?;
    }
    Ok(out)
}

/// Prints an executed command: the robot's narration with each primitive's verdict after it.
pub fn command_text(c: &CommandRun) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    writeln!(out, "command: {} — the robot says and does:", c.command)?;
    for said in &c.narration {
        let indent = "  ".repeat(said.depth + 1);
        writeln!(out, "{indent}{}", said.text)?;
        if let Some(x) = said.result.and_then(|i| c.results.get(i)) {
            writeln!(out, "{indent}  -> {} {}: {}", if x.success { "ok  " } else { "FAIL" }, x.predicate, x.detail)?;
        }
    }
    for s in &c.skipped {
        writeln!(out, "  skip  {s}")?;
    }
    let ok = c.results.iter().filter(|x| x.success).count();
    write!(out, "{ok} of {} primitives succeeded", c.results.len() + c.skipped.len())?;
    if c.studs > 0 {
        write!(out, ", {} of {} studs with a nut seated", c.seated.len(), c.studs)?;
    }
    writeln!(out, " ({:.1} s)", c.wall_seconds)?;
    if let Some(f) = &c.recording {
        writeln!(out, "recorded to {f}")?;
    }
    Ok(out)
}
