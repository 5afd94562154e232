//! Table 1 of seed 000, as printed.

use slhap_execute::skill::TSR_PRIMITIVES;
use slhap_execute::table1::{Cell, variant_name};
use slhap_learning::plan::Variant as PlanVariant;
use std::fmt::Write as _;

/// Prints Table 1.
pub fn table1_text(cells: &[Cell], timings: &[(String, f64)], title: &str) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    if !title.is_empty() {
        writeln!(out, "{title}")?;
    }
    let prims: Vec<String> =
        TSR_PRIMITIVES.iter().map(|p| p.name().to_string()).filter(|p| cells.iter().any(|c| &c.primitive == p)).collect();
    write!(out, "{:<24}", "planner")?;
    for p in &prims {
        write!(out, " {:>18}", p)?;
    }
    writeln!(out)?;
    for v in PlanVariant::TABLE.into_iter().filter(|v| cells.iter().any(|c| c.variant == variant_name(*v))) {
        write!(out, "{:<24}", variant_name(v))?;
        for p in &prims {
            if let Some(c) = cells.iter().find(|c| &c.primitive == p && c.variant == variant_name(v)) {
                write!(out, " {:>18}", format!("{}/{} {:.2}s", c.successes, c.trials, c.median_seconds))?;
            }
        }
        writeln!(out)?;
    }
    writeln!(
        out,
        "(successes/trials, median wall time of a trial; a success is re-checked every 0.2 mm and 0.5° with no penetration over 0.1 mm)"
    )?;
    let worst = cells.iter().map(|c| c.worst_recheck_depth).fold(0.0, f64::max);
    writeln!(out, "deepest penetration on any successful path: {:.3} mm", worst * 1e3)?;
    for (p, s) in timings {
        writeln!(out, "TSR learning of {p}: {s:.2} s")?;
    }
    for c in cells {
        if c.successes > 0 || c.variant.starts_with("CBiRRT") {
            writeln!(
                out,
                "  {:<8} {:<24} median {:.3} s, 90th percentile {:.3} s",
                c.primitive, c.variant, c.median_seconds, c.p90_seconds
            )?;
        }
    }
    Ok(out)
}
