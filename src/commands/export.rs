//! `slhap export lerobot`: recordings as a LeRobot dataset, written by the `slhap` Python
//! package's `slhap.lerobot` (pyarrow and pandas write the parquet files) through `--python`.

use crate::UsageError;
use anyhow::Context;
use clap::{Args, Subcommand};
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};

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
    /// Also render every frame (the CPU ray caster, the envs' camera) and write the videos as
    /// `observation.images.scene` (AV1 through PyAV, as LeRobot encodes).
    #[arg(long)]
    video: bool,
    /// Size of the rendered frames, WIDTHxHEIGHT (even numbers).
    #[arg(long, default_value = "320x240")]
    video_size: String,
    /// The Python interpreter with the `slhap` package, pyarrow and pandas (and PyAV for --video).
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
    if a.video {
        cmd.arg("--video");
    }
    cmd.args(["--video-size", &a.video_size]);
    if a.json {
        cmd.arg("--json");
    }
    // stderr is passed through as it comes (the rendering's progress bar) and kept for the
    // error message.
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("--python {}: cannot run it (expected a Python interpreter)", a.python.display()))?;
    let mut err_pipe = child.stderr.take().context("the exporter's stderr")?;
    let relay = std::thread::spawn(move || {
        let mut kept = Vec::new();
        let mut buf = [0u8; 4096];
        let mut to = std::io::stderr();
        while let Ok(n) = err_pipe.read(&mut buf) {
            if n == 0 {
                break;
            }
            let _ = to.write_all(&buf[..n]);
            kept.extend_from_slice(&buf[..n]);
        }
        kept
    });
    let out = child.wait_with_output().context("waiting for the exporter")?;
    let kept = relay.join().unwrap_or_default();
    let stderr = String::from_utf8_lossy(&kept);
    if crate::python_bridge::lacks_slhap(&stderr) {
        return Err(UsageError(format!(
            "--python {} has no `slhap` package (install it: pip install './env_py[lerobot]')",
            a.python.display()
        ))
        .into());
    }
    if !out.status.success() {
        // Its own message (naming the file or argument) has been passed through above.
        return Err(UsageError(format!("python -m slhap.lerobot stopped ({}): its message is above", out.status)).into());
    }
    print!("{}", String::from_utf8_lossy(&out.stdout));
    Ok(())
}
