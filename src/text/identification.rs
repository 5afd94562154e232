//! Tables I and II, the baselines beside them, and the noise sweep, as printed.

use slhap_learning::identify::{Method, NoisePoint, VariantRow};
use std::fmt::Write as _;

/// Prints Table II's rows: method, steps, viable, error, and GrammarViz's false-positive rate.
pub fn variant_rows_text(rows: &[VariantRow]) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    writeln!(out, "{:<17} {:<10} {:>13} {:>8} {:>16}  {}", "method", "steps", "viable", "", "error mean (sd)", "false positives")?;
    for r in rows {
        writeln!(
            out,
            "{:<17} {:<10} {:>6} / {:<4} {:>6.1} %   {:.3} ({:.3})   {}",
            r.method.name(),
            r.steps,
            r.all.viable,
            r.all.total,
            100.0 * r.all.viable_fraction(),
            r.all.error_mean,
            r.all.error_sd,
            r.false_positive_rate.map(|f| format!("{:.0} %", 100.0 * f)).unwrap_or_else(|| "-".into())
        )?;
    }
    Ok(out)
}

/// The baseline lines printed beside Table I: narration-only (and GrammarViz alone when run).
pub fn baseline_text(rows: &[VariantRow]) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    for r in rows.iter().filter(|r| matches!(r.method, Method::NarrationOnly | Method::GrammarVizAlone)) {
        writeln!(
            out,
            "baseline {:<17} {:>4} / {:<4} {:>6.1} %   {:.3} ({:.3}){}",
            r.method.name(),
            r.all.viable,
            r.all.total,
            100.0 * r.all.viable_fraction(),
            r.all.error_mean,
            r.all.error_sd,
            r.false_positive_rate.map(|f| format!("   {:.0} % of its motif occurrences false positives", 100.0 * f)).unwrap_or_default()
        )?;
    }
    Ok(out)
}

/// One line per noise level: ABCDE-density beside the narration-only baseline.
pub fn noise_text(points: &[NoisePoint]) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    for p in points {
        writeln!(
            out,
            "{:<13} {:>8} ({}): abcde-density {:>5.1} % viable, error {:.3}; narration-only {:>5.1} %, {:.3}{}",
            p.kind.name(),
            p.level,
            p.kind.unit(),
            100.0 * p.viable,
            p.error,
            100.0 * p.narration_only_viable,
            p.narration_only_error,
            if p.unreconciled > 0 { format!("; {} narrations left out", p.unreconciled) } else { String::new() }
        )?;
    }
    Ok(out)
}
