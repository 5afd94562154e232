//! `slhap`: narrated robot demonstrations from a physics simulation — the
//! command line that ties the crates together.

mod args;
mod commands;
mod htn_planner;
mod interrupt;
mod output;
mod pipeline;
mod plots;
mod progress;
mod python_bridge;
mod scene_arg;
mod text;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// slhap: turn a physics simulation into narrated robot demonstrations,
/// learn task hierarchies and motion primitives from them, and execute what
/// was learned in the same simulation.
#[derive(Parser)]
#[command(name = "slhap", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check scene files.
    Scene {
        #[command(subcommand)]
        command: commands::scene::SceneCommand,
    },
    /// Render a scene to a PNG image with the CPU ray caster.
    Render(commands::render::RenderArgs),
    /// Step a scene's physics and print the final poses and the speed.
    Sim(commands::sim::SimArgs),
    /// The main job: check the default scene, generate and record the default
    /// dataset, learn from it, execute what was learned, and report each stage.
    Pipeline(args::PipelineArgs),
    /// The pipeline's report as an HTML page in --out, with every figure of
    /// the earlier commands and links to the recordings.
    Report(commands::report::ReportArgs),
    /// Generate narrated demonstrations of plans by synthetic users, one MCAP
    /// file per user and plan.
    Generate(commands::generate::GenerateArgs),
    /// Record youBot move demonstrations (seed 002 sec. 5.5) in the work arena.
    GenerateMoves(commands::generate::GenerateMovesArgs),
    /// Print what a recording holds: topics, counts, plan, user, transcript.
    Inspect(commands::inspect::InspectArgs),
    /// Import the original teleoperation recorder's start/end snapshot files.
    ImportSnapshots(commands::import::ImportArgs),
    /// Identify each primitive's reusable trajectory in narrated recordings
    /// and score it against their ground truth (Table I; Table II with
    /// --compare-variants).
    Identify(commands::identify::IdentifyArgs),
    /// Table II on fresh datasets of several seeds, per seed and pooled.
    IdentifySeeds(commands::identify_seeds::IdentifySeedsArgs),
    /// Learn the TSR chain of a passage primitive from one demonstration.
    LearnTsr(commands::tsr::LearnTsrArgs),
    /// Table 1 of seed 000: planning the passage primitives with and without
    /// learned TSRs.
    PlanBench(commands::tsr::PlanBenchArgs),
    /// The youBot executes the learned nut and wheel primitives in the scene and in seeded
    /// perturbations, and optionally main1 and a taught command; success per primitive with
    /// failure classes.
    Validate(commands::validate::ValidateArgs),
    /// The simulated hierarchy-teaching study (seed 000 sec. 4.2) with
    /// simulated teachers: measures, hypotheses 1–4, Fig. 3.
    Study(commands::study::StudyArgs),
    /// Teach the robot a task hierarchy in a terminal dialogue.
    Teach(commands::teach::TeachArgs),
    /// Learned task hierarchies: learn with a simulated teacher, show, export
    /// to HDDL.
    Htn {
        #[command(subcommand)]
        command: commands::htn::HtnCommand,
    },
    /// Export recordings to the formats robot-learning code loads (a LeRobot dataset).
    Export {
        #[command(subcommand)]
        command: commands::export::ExportCommand,
    },
    /// Rank the relevance templates of move demonstrations (seed 002); with
    /// --experiments, the four experiments of its section 5.5.
    Recommend(commands::recommend::RecommendArgs),
    /// Figures.
    Plot {
        #[command(subcommand)]
        command: commands::plot::PlotCommand,
    },
    /// Benchmarks.
    Bench {
        #[command(subcommand)]
        command: commands::bench::BenchCommand,
    },
}

/// An error in what the user gave us (exit code 2), as opposed to a failure
/// while running (exit code 1).
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// `command` and every subcommand below it take a negative number as a value, so
/// `--users -1` is refused as an invalid number of users, not as an unknown argument `-1`.
fn negative_numbers_are_values(command: clap::Command) -> clap::Command {
    let names: Vec<String> = command.get_subcommands().map(|c| c.get_name().to_string()).collect();
    names.iter().fold(command.allow_negative_numbers(true), |c, n| c.mut_subcommand(n, negative_numbers_are_values))
}

/// The parsed command line; a usage error exits with clap's message and status 2.
fn parse_arguments() -> Cli {
    use clap::{CommandFactory, FromArgMatches};
    let matches = negative_numbers_are_values(Cli::command()).get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

fn main() -> ExitCode {
    // Die quietly when stdout is a closed pipe (`slhap inspect … | head`)
    // instead of panicking on the failed print.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread
    // starts has no other effect.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // A failed print (a full disk behind `> file`, a closed terminal) is an error of the
    // command, not a crash: Rust's print macros panic on it, so the hook turns that one
    // panic into a clear message and exit status 1. Every other panic keeps the default hook.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(why) = text.strip_prefix("failed printing to stdout: ") {
            eprintln!("error: cannot write to standard output: {why}");
            std::process::exit(1);
        }
        default_hook(info);
    }));
    let cli = parse_arguments();
    let result = match cli.command {
        Command::Scene { command } => commands::scene::run(command),
        Command::Render(a) => commands::render::run(a),
        Command::Sim(a) => commands::sim::run(a),
        Command::Pipeline(a) => commands::pipeline::run(a),
        Command::Report(a) => commands::report::run(a),
        Command::Generate(a) => commands::generate::run(a),
        Command::GenerateMoves(a) => commands::generate::run_moves(a),
        Command::Inspect(a) => commands::inspect::run(a),
        Command::ImportSnapshots(a) => commands::import::run(a),
        Command::Identify(a) => commands::identify::run(a),
        Command::IdentifySeeds(a) => commands::identify_seeds::run(a),
        Command::LearnTsr(a) => commands::tsr::run_learn(a),
        Command::PlanBench(a) => commands::tsr::run_bench(a),
        Command::Validate(a) => commands::validate::run(a),
        Command::Study(a) => commands::study::run(a),
        Command::Teach(a) => commands::teach::run(a),
        Command::Htn { command } => commands::htn::run(command),
        Command::Export { command } => commands::export::run(command),
        Command::Recommend(a) => commands::recommend::run(a),
        Command::Plot { command } => commands::plot::run(command),
        Command::Bench { command } => commands::bench::run(command),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<UsageError>().is_some() || e.downcast_ref::<slhap_sim::SceneError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
