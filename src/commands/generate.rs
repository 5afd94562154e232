//! `slhap generate` and `slhap generate-moves`: narrated demonstrations and
//! youBot move demonstrations, recorded to MCAP.

use crate::UsageError;
use crate::args::NoiseArgs;
use clap::Args;
use slhap_sim::demonstration::{DemoConfig, MoveExperiment, demonstrate_moves};
use slhap_sim::task::Plan;
use std::path::PathBuf;

/// Arguments of `slhap generate`.
#[derive(Args)]
pub struct GenerateArgs {
    /// Plans to demonstrate: built-in names (main1, main2, nut, tire, rotate4)
    /// or .toml/.json plan files; repeat or separate with commas.
    #[arg(long, value_delimiter = ',', default_values_t = ["main1".to_string()])]
    plan: Vec<String>,
    /// Number of synthetic users.
    #[arg(long, default_value_t = 9)]
    users: usize,
    /// Output folder (one file per user and plan).
    #[arg(long)]
    out: PathBuf,
    /// Scene file or `builtin:<name>` (default: the plan's own scene).
    #[arg(long)]
    scene: Option<String>,
    #[command(flatten)]
    noise: NoiseArgs,
    /// Seed of the whole dataset, and JSON output.
    #[command(flatten)]
    common: crate::args::Common,
}

/// Runs `slhap generate`.
pub fn run(a: GenerateArgs) -> anyhow::Result<()> {
    if a.users == 0 || a.users > 1000 {
        return Err(UsageError(format!("--users {}: expected 1 to 1000", a.users)).into());
    }
    let plans: Vec<Plan> = a.plan.iter().map(|p| Plan::load(p).map_err(|e| UsageError(e.to_string()))).collect::<Result<_, _>>()?;
    let scene_arg = a.scene.clone().or_else(|| plans[0].scene.as_ref().map(|s| format!("builtin:{s}")));
    let scene = crate::scene_arg::load_scene(scene_arg.as_deref())?;
    for p in &plans {
        p.check(&scene).map_err(|e| UsageError(e.to_string()))?;
    }
    let config = DemoConfig { noise: a.noise.params()?, ..DemoConfig::default() };
    let bar = crate::progress::Bar::new(!a.common.json);
    let stop = crate::interrupt::flag();
    let ds = slhap_recorder::generate(&scene, &plans, a.users, a.common.seed, &config, &a.out, Some(&stop), &|p| bar.report(p))?;
    drop(bar);
    print_dataset(&ds, a.common.json)
}

/// Arguments of `slhap generate-moves`.
#[derive(Args)]
pub struct GenerateMovesArgs {
    /// The experiment: base-absolute, base-relative, arm-absolute or arm-relative.
    #[arg(long)]
    experiment: String,
    /// Number of demonstrations.
    #[arg(long, default_value_t = 12)]
    demos: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output file (default: moves_<experiment>.mcap).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Scene file or `builtin:<name>` (default: the work arena).
    #[arg(long)]
    scene: Option<String>,
    #[command(flatten)]
    noise: NoiseArgs,
}

/// Runs `slhap generate-moves`.
pub fn run_moves(a: GenerateMovesArgs) -> anyhow::Result<()> {
    let e = MoveExperiment::parse(&a.experiment).ok_or_else(|| {
        UsageError(format!("--experiment `{}`: expected one of {}", a.experiment, MoveExperiment::ALL.map(|e| e.name()).join(", ")))
    })?;
    if a.demos < 1 || a.demos > 500 {
        return Err(UsageError(format!("--demos {}: expected 1 to 500", a.demos)).into());
    }
    let scene = crate::scene_arg::load_scene(Some(a.scene.as_deref().unwrap_or("builtin:work_arena")))?;
    let t = std::time::Instant::now();
    let demo = demonstrate_moves(&scene, e, a.demos, a.seed, &a.noise.params()?)?;
    let out = a.out.unwrap_or_else(|| PathBuf::from(format!("moves_{}.mcap", e.name())));
    let stats = slhap_recorder::write::write_demonstration(&out, &demo)?;
    println!(
        "wrote {}: {} demonstrations of {} ({} snapshots, {} bytes) in {:.1} s",
        out.display(),
        a.demos,
        e.name(),
        demo.snapshots.len(),
        stats.bytes,
        t.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Prints a dataset report: files, sizes, corrections, speed.
fn print_dataset(ds: &slhap_recorder::Dataset, json: bool) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(ds)?);
        return Ok(());
    }
    println!("{:<28} {:>5} {:>8} {:>6} {:>6} {:>10}", "file", "user", "seconds", "prims", "corr", "bytes");
    for f in &ds.files {
        let name = f.path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        println!(
            "{name:<28} {:>5} {:>8.1} {:>6} {:>6} {:>10}{}",
            f.user,
            f.seconds,
            f.primitives,
            f.corrections,
            f.bytes,
            if f.complete { "" } else { "  (partial)" }
        );
    }
    let per_core = ds.seconds() / ds.wall_seconds / ds.threads.max(1) as f64;
    println!(
        "{} files, {:.1} min of demonstration, {:.1} MB, {} corrections; {:.1} s wall on {} threads = {:.0}x real time ({:.0}x per thread)",
        ds.files.len(),
        ds.seconds() / 60.0,
        ds.bytes() as f64 / 1e6,
        ds.corrections(),
        ds.wall_seconds,
        ds.threads,
        ds.seconds() / ds.wall_seconds,
        per_core
    );
    Ok(())
}
