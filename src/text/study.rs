//! The simulated teaching study's measures and hypothesis tests, as printed.

use slhap_learning::hierarchy::study::StudyResult;
use slhap_learning::hierarchy::{Condition, HypothesisTest};
use std::fmt::Write as _;

/// The measures and the hypothesis tests, as printed.
pub fn study_text(r: &StudyResult) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    writeln!(
        out,
        "Hierarchy study with {} {} (seed {}): tire rotation on the four-hub car, measures of seed 000 sec. 4.2.1",
        r.teachers.len(),
        r.population,
        r.config.seed
    )?;
    writeln!(
        out,
        "\n{:<16} {:>9} {:>9} {:>18} {:>18} {:>18}",
        "condition", "teachers", "correct", "effort (commands)", "quality (tasks)", "efficiency"
    )?;
    for c in &r.conditions {
        let name = match c.condition {
            Condition::NoSuggestions => "No-Suggestions",
            Condition::Suggestions => "Suggestions",
        };
        writeln!(
            out,
            "{:<16} {:>9} {:>9} {:>18} {:>18} {:>18}",
            name,
            c.teachers,
            c.correct,
            format!("{:.1} ± {:.1}", c.effort.mean, c.effort.sd),
            format!("{:.1} ± {:.1}", c.quality.mean, c.quality.sd),
            format!("{:.3} ± {:.3}", c.efficiency.mean, c.efficiency.sd)
        )?;
    }
    writeln!(out, "\nHypotheses ({}):", r.population)?;
    for h in &r.hypotheses {
        let verdict = if h.supported { "supported" } else { "not supported" };
        match &h.test {
            HypothesisTest::Welch(w) => writeln!(
                out,
                "  {} {verdict}: Welch's t = {:.2}, df = {:.1}, p = {:.2e} (No-Suggestions {:.2}, Suggestions {:.2})\n     {}",
                h.id, w.t, w.df, w.p_two_sided, w.mean_a, w.mean_b, h.statement
            )?,
            HypothesisTest::Regressions { effort, quality } => writeln!(
                out,
                "  {} {verdict}: effort = {:.2} {:+.2}·accepted (p = {:.2e}), quality = {:.2} {:+.2}·accepted (p = {:.2e}), n = {}\n     {}",
                h.id, effort.intercept, effort.slope, effort.p, quality.intercept, quality.slope, quality.p, effort.n, h.statement
            )?,
        }
    }
    Ok(out)
}
