//! `slhap plot ...`: figures.

use clap::Subcommand;
use std::path::PathBuf;

/// Figures.
#[derive(Subcommand)]
pub enum PlotCommand {
    /// The hand-to-reference distance over time with the narration marks and
    /// the ground-truth spans (Fig. 1 of seed 001).
    Signal {
        /// The demonstration (MCAP).
        file: PathBuf,
        /// The reference object, e.g. "left hub stud 1".
        #[arg(long)]
        reference: String,
        /// Output SVG file.
        #[arg(long)]
        out: PathBuf,
    },
    /// One primitive's concatenated enclosing sections with the chosen
    /// motif's occurrences shaded and the ground truth marked (Figs. 4–5 of
    /// seed 001).
    Motifs {
        /// Recordings (files or folders); one user's are identified together.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// The primitive, e.g. Screw.
        #[arg(long)]
        primitive: String,
        /// Which user (default: the first).
        #[arg(long)]
        user: Option<String>,
        /// The variant.
        #[arg(long, default_value = "abcde-density")]
        variant: String,
        /// Output SVG file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Radar chart of viable identifications per primitive for the four
    /// variants (Fig. 6 of seed 000).
    Variants {
        /// Recordings (files or folders); default: a fresh default dataset.
        paths: Vec<PathBuf>,
        /// Output SVG file.
        #[arg(long)]
        out: PathBuf,
    },
    /// The TSR learning of a passage primitive: ratio series, denoised
    /// series, staircase and the learned boxes (Fig. 8 of seed 000).
    Tsr {
        #[command(flatten)]
        cases: crate::args::CaseArgs,
        /// The primitive: Screw, Unscrew, Hang or Unhang.
        #[arg(long)]
        primitive: String,
        /// Output SVG file.
        #[arg(long)]
        out: PathBuf,
    },
    /// The relevance recommender's nDCG@1/@3 bars per experiment and
    /// demonstration count (Figs. 22–23 of seed 002), from fresh move
    /// demonstrations; with --grid, the selected-template grid (Figs. 16–21).
    /// With --recording, the curve of `recommend FILE --counts --draws`
    /// instead: how often each template wins per demonstration count.
    Relevance {
        /// Output SVG file of the nDCG bars (or of the recording's curve).
        #[arg(long)]
        out: PathBuf,
        /// Output SVG file of the grid.
        #[arg(long, conflicts_with = "recording")]
        grid: Option<PathBuf>,
        /// A move recording (from `generate-moves` or `import-snapshots`) to draw the win curve of.
        #[arg(long)]
        recording: Option<PathBuf>,
        /// With --recording: the demonstration counts (default 2..12, up to the file's).
        #[arg(long, requires = "recording")]
        counts: Option<String>,
        /// With --recording: the experiment whose labels name the expected template
        /// (default: the file's metadata).
        #[arg(long, requires = "recording")]
        experiment: Option<String>,
        #[command(flatten)]
        experiments: crate::args::ExperimentArgs,
    },
    /// Viability and boundary error of ABCDE-density, beside the
    /// narration-only baseline, against one kind of recording imperfection
    /// (or all): a dataset is generated at each level, the rest of the noise
    /// at its default.
    Noise {
        /// What to sweep: position (mm; rotation noise half as many degrees,
        /// narration jitter 0.6 s per mm), drift (mm), occlusion (gaps per
        /// marker per minute), outliers (per marker and frame), misnarration
        /// (per utterance), or all (one panel each, default levels).
        #[arg(long, default_value = "position")]
        kind: String,
        /// Levels (default per kind: position 0.5,1,2,4; drift 0,0.3,1,3;
        /// occlusion 0,2,6,12; outliers 0,0.0005,0.002,0.01; misnarration
        /// 0,0.05,0.1,0.2).
        #[arg(long, value_delimiter = ',')]
        levels: Option<Vec<f64>>,
        /// Users per dataset.
        #[arg(long, default_value_t = 9)]
        users: usize,
        /// Seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output SVG file.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs a plot subcommand.
pub fn run(cmd: PlotCommand) -> anyhow::Result<()> {
    match cmd {
        PlotCommand::Signal { file, reference, out } => {
            let (rec, _) = crate::args::load_recording(&file)?;
            crate::plots::signal::draw(&rec.demonstration, &reference, &out)
                .map_err(|e| crate::UsageError(format!("{}: {e}", file.display())))?;
            println!("wrote {}", out.display());
            Ok(())
        }
        PlotCommand::Motifs { paths, primitive, user, variant, out } => {
            let variant = crate::args::parse_variant(&variant)?;
            let p = slhap_sim::task::Primitive::parse(&primitive)
                .ok_or_else(|| crate::UsageError(format!("--primitive `{primitive}`: not a primitive of the domain")))?;
            let mut users = slhap_recorder::load_users_at(&paths)?;
            if let Some(u) = &user {
                users.retain(|x| &x.user == u);
                if users.is_empty() {
                    anyhow::bail!(crate::UsageError(format!("--user `{u}`: no recording by that user")));
                }
            }
            users.truncate(1);
            let results =
                slhap_learning::identify::identify_users(&users, &slhap_learning::identify::IdentifyConfig::default(), &[variant], false)?;
            let r = &results[0];
            let (id, _) = &r.results[0];
            let pr = id.primitive(p.name()).ok_or_else(|| crate::UsageError(format!("{} never narrates {}", r.user, p.name())))?;
            let truth = r.truth.iter().find(|t| t.primitive == p.name());
            let title = format!("{} of {}: {} occurrences, {}", p.name(), r.user, pr.plot.sections.len(), variant.name());
            crate::plots::motifs::draw(pr, truth, &title, &out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
        PlotCommand::Variants { paths, out } => {
            use slhap_learning::identify::{IdentifyConfig, Variant, all_evaluations, demonstrate_default, identify_users, variant_table};
            let users = if paths.is_empty() {
                let bar = crate::progress::Bar::new(true);
                demonstrate_default(9, 1, &slhap_sim::demonstration::DemoConfig::default(), &|p| bar.report(p))?
            } else {
                slhap_recorder::load_users_at(&paths)?
            };
            let results = identify_users(&users, &IdentifyConfig::default(), &Variant::ALL, true)?;
            let rows = variant_table(&all_evaluations(&results));
            crate::plots::identification::radar(&rows, &out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
        PlotCommand::Tsr { cases, primitive, out } => {
            let p = crate::args::parse_primitive(&primitive)?;
            let case = cases.cases(&[p])?.remove(0);
            let l = slhap_execute::skill::learn(&case, &slhap_learning::tsr::LearnParams::default())?;
            let title = format!("{}: TSRs learned from {}", case.call, case.source);
            crate::plots::tsr::draw(&l.tsr, &case.trajectory, &title, &out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
        PlotCommand::Relevance { out, recording: Some(file), counts, experiment, experiments, .. } => {
            let (kb, labels) = crate::args::load_kb_and_labels(None, None)?;
            let input = crate::commands::recommend::FileInput::load(&kb, &file, None, &[], experiment.as_deref())?;
            let pool = input.demos.len();
            let counts =
                crate::commands::recommend_draws::parse_counts(counts.as_deref().unwrap_or(&format!("2..{}", pool.min(12))), pool)?;
            let spec = experiments.spec()?;
            let config = slhap_learning::relevance::RelevanceConfig::default();
            let draws =
                crate::commands::recommend_draws::file_draws(&kb, input.labels(&labels)?, &input, &config, counts, spec.draws, spec.seed)?;
            print!("{}", crate::commands::recommend_draws::draws_text(&kb, &draws));
            crate::plots::relevance::file_curve(&draws, &kb, &out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
        PlotCommand::Relevance { out, grid, experiments, .. } => relevance(&out, grid.as_deref(), &experiments),
        PlotCommand::Noise { kind, levels, users, seed, out } => {
            use slhap_sim::demonstration::NoiseKind;
            let kinds: Vec<NoiseKind> = match kind.as_str() {
                "all" => NoiseKind::ALL.to_vec(),
                k => vec![NoiseKind::parse(k).ok_or_else(|| {
                    crate::UsageError(format!("--kind `{k}`: expected all or one of {}", NoiseKind::ALL.map(|k| k.name()).join(", ")))
                })?],
            };
            if levels.is_some() && kinds.len() > 1 {
                anyhow::bail!(crate::UsageError("--levels goes with one --kind, not all".into()));
            }
            let mut points = Vec::new();
            for k in kinds {
                let levels = levels.clone().unwrap_or_else(|| k.default_levels().to_vec());
                let bar = crate::progress::Bar::new(true);
                points.extend(slhap_learning::identify::noise_sweep(k, &levels, users, seed, &|p| bar.report(p))?);
            }
            print!("{}", crate::text::identification::noise_text(&points)?);
            crate::plots::identification::noise_curve(&points, &out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
    }
}

/// `slhap plot relevance`: runs the experiments and draws the nDCG bars (and the grid).
fn relevance(out: &std::path::Path, grid: Option<&std::path::Path>, experiments: &crate::args::ExperimentArgs) -> anyhow::Result<()> {
    use slhap_learning::relevance::Measure;
    let spec = experiments.spec()?;
    let outcomes = crate::plots::relevance::draw_experiment_plots(out, grid, &spec, true)?;
    println!("wrote {}", out.display());
    if let Some(g) = grid {
        println!("wrote {}", g.display());
    }
    for o in &outcomes {
        let n3: Vec<String> =
            spec.counts.iter().filter_map(|&n| o.row(n, Measure::Entropy)).map(|r| format!("{:.2}", r.mean_ndcg_at_3)).collect();
        println!(
            "  {:<14} nDCG@3 (entropy) for {}..{} demos: {}",
            o.experiment,
            spec.counts[0],
            spec.counts[spec.counts.len() - 1],
            n3.join(" ")
        );
    }
    Ok(())
}
