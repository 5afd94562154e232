//! `slhap export lerobot`: recordings as a LeRobot dataset, written by the `slhap` Python
//! package's `slhap.lerobot` (pyarrow and pandas write the parquet files) through `--python`.

use crate::UsageError;
use anyhow::Context;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use std::process::Command;

/// `slhap export …`.
#[derive(Subcommand)]
pub enum ExportCommand {
    /// Write robot executions, Gymnasium episodes or human demonstrations as a LeRobot
    /// dataset (format v3.0: meta/info.json, stats.json, tasks, subtasks, episodes, data
    /// parquet files).
    Lerobot(LerobotArgs),
}

/// Arguments of `slhap export lerobot`.
#[derive(Args)]
pub struct LerobotArgs {
    /// Recordings: MCAP files or folders of them, all of one kind.
    #[arg(required = true)]
    sources: Vec<PathBuf>,
    /// The dataset's folder (new or empty).
    #[arg(long)]
    out: PathBuf,
    /// info.json's robot_type (default: kuka_youbot, or human_demonstrator for demonstrations).
    #[arg(long)]
    robot_type: Option<String>,
    /// The Python interpreter with the `slhap` package, pyarrow and pandas.
    #[arg(long, default_value = "python3")]
    python: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `slhap export …`.
pub fn run(c: ExportCommand) -> anyhow::Result<()> {
    match c {
        ExportCommand::Lerobot(a) => lerobot(a),
    }
}

fn lerobot(a: LerobotArgs) -> anyhow::Result<()> {
    for s in &a.sources {
        if !s.exists() {
            return Err(UsageError(format!("{}: no such file or folder (expected an MCAP file or a folder of them)", s.display())).into());
        }
    }
    let mut cmd = Command::new(&a.python);
    cmd.args(["-m", "slhap.lerobot"]).args(&a.sources).arg("--out").arg(&a.out);
    if let Some(r) = &a.robot_type {
        cmd.args(["--robot-type", r]);
    }
    if a.json {
        cmd.arg("--json");
    }
    let out = cmd.output().with_context(|| format!("--python {}: cannot run it (expected a Python interpreter)", a.python.display()))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if crate::python_bridge::lacks_slhap(&stderr) {
        return Err(UsageError(format!(
            "--python {} has no `slhap` package (install it: pip install './env_py[lerobot]')",
            a.python.display()
        ))
        .into());
    }
    if !out.status.success() {
        let message = stderr.trim().strip_prefix("error: ").unwrap_or(stderr.trim()).to_string();
        return Err(UsageError(message).into());
    }
    print!("{}", String::from_utf8_lossy(&out.stdout));
    Ok(())
}
