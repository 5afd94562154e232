//! `slhap study`: the simulated teaching study of seed 000 sec. 4.2 — 32
//! simulated teachers (15 No-Suggestions, 17 Suggestions) teach the tire
//! rotation on the four-hub car; the measures, hypotheses 1–4 and Fig. 3.

use crate::UsageError;
use clap::Args;
use slhap_learning::hierarchy::TireRotation;
use slhap_learning::hierarchy::study::{POPULATION_LABEL, StudyConfig, run_study};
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
        print!("{}", crate::text::study::study_text(&r)?);
        println!("\nFig. 3 ({POPULATION_LABEL}): {}", a.plot.display());
        println!("{} sessions in {seconds:.2} s", r.teachers.len());
    }
    Ok(())
}
