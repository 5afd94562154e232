//! `slhap study`: the simulated teaching study of seed 000 sec. 4.2 — 32
//! simulated teachers (15 No-Suggestions, 17 Suggestions) teach the tire
//! rotation on the four-hub car; the measures, hypotheses 1–4 and Fig. 3.

use crate::UsageError;
use clap::Args;
use slhap_learning::hierarchy::study::{POPULATION_LABEL, StudyConfig, StudyResult, run_study};
use slhap_learning::hierarchy::{Condition, HypothesisTest, TireRotation};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `slhap study`.
#[derive(Args)]
pub struct StudyArgs {
    /// Simulated teachers in all.
    #[arg(long, default_value_t = 32)]
    teachers: usize,
    /// How many of them are in No-Suggestions (default: 15 of 32, scaled).
    #[arg(long)]
    no_suggestions: Option<usize>,
    /// Seed of the teachers' styles, conditions and sessions.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print the whole result as JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Where to draw Fig. 3 (SVG); its folder is made if missing.
    #[arg(long, default_value = "out/study_fig3.svg")]
    plot: PathBuf,
}

/// Runs `slhap study`.
pub fn run(a: StudyArgs) -> anyhow::Result<()> {
    // The hypothesis tests need three teachers per condition.
    if a.teachers < 6 {
        return Err(UsageError(format!("--teachers {}: expected at least 6 (three per condition)", a.teachers)).into());
    }
    let no_suggestions = a.no_suggestions.unwrap_or((a.teachers * 15 + 16) / 32);
    if no_suggestions < 3 || no_suggestions + 3 > a.teachers {
        return Err(UsageError(format!(
            "--no-suggestions {no_suggestions}: expected between 3 and {} so each condition has three teachers",
            a.teachers - 3
        ))
        .into());
    }
    let config = StudyConfig { teachers: a.teachers, no_suggestions, seed: a.seed, ..StudyConfig::default() };
    let t = std::time::Instant::now();
    let r = run_study(&TireRotation::four_hub_car(), &config)?;
    let seconds = t.elapsed().as_secs_f64();
    if let Some(dir) = a.plot.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| UsageError(format!("--plot {}: cannot make its folder: {e}", a.plot.display())))?;
    }
    crate::plots::study::draw(&r, &a.plot)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", study_text(&r)?);
        println!("\nFig. 3 ({POPULATION_LABEL}): {}", a.plot.display());
        println!("{} sessions in {seconds:.2} s", r.teachers.len());
    }
    Ok(())
}

/// The study with the default 32 teachers (15 No-Suggestions) under `seed`, as `slhap study --seed`.
pub fn default_study(seed: u64) -> anyhow::Result<StudyResult> {
    Ok(run_study(&TireRotation::four_hub_car(), &StudyConfig { teachers: 32, no_suggestions: 15, seed, ..StudyConfig::default() })?)
}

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
