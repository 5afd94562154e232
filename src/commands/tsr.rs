//! `slhap learn-tsr` and `slhap plan-bench`: TSR constraints learned from
//! one demonstration per primitive, and Table 1 of seed 000 (planning
//! through the 1 mm passages with and without them).

use crate::UsageError;
use crate::args::{CaseArgs, parse_perturb, parse_plan_variant, parse_primitive, parse_step};
use clap::Args;
use slhap_execute::planning::Step;
use slhap_execute::skill::{self as pt, TSR_PRIMITIVES, learn_cases};
use slhap_execute::table1::table1;
use slhap_learning::plan::Variant as PlanVariant;
use slhap_learning::tsr::LearnParams;
use std::path::PathBuf;

/// Arguments of `slhap learn-tsr`.
#[derive(Args)]
pub struct LearnTsrArgs {
    #[command(flatten)]
    cases: CaseArgs,
    /// The primitive: Screw, Unscrew, Hang or Unhang.
    #[arg(long)]
    primitive: String,
    /// Output JSON file.
    #[arg(long)]
    out: PathBuf,
    /// Seed of the learning.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

/// Runs `slhap learn-tsr`.
pub fn run_learn(a: LearnTsrArgs) -> anyhow::Result<()> {
    let p = parse_primitive(&a.primitive)?;
    let case = a.cases.cases(&[p])?.remove(0);
    let params = LearnParams { seed: a.seed, ..LearnParams::default() };
    let l = pt::learn(&case, &params)?;
    let json = serde_json::json!({
        "primitive": p.name(), "call": case.call, "source": case.source, "frame": format!("{} (reference object)", case.call.reference),
        "poses": case.trajectory.len(), "learning_seconds": l.seconds, "ratios": l.ratios, "tsr": l.tsr,
    });
    crate::output::write_file("--out", &a.out, serde_json::to_string_pretty(&json)?)?;
    println!("{} from {} ({} poses): learned in {:.2} s", case.call, case.source, case.trajectory.len(), l.seconds);
    println!("  pose constraint: free axes (roll, pitch, yaw) = {:?}", l.tsr.pose.free);
    for g in &l.tsr.guiding {
        println!(
            "  segment poses {:>4}–{:<4} feasible ratio {:.2} {}",
            g.start,
            g.end,
            g.ratio,
            if g.unbounded {
                "unbounded".to_string()
            } else {
                format!("bounded, {} samples removed, box ratio {:.2}", g.removed, g.box_ratio)
            }
        );
    }
    println!("wrote {}", a.out.display());
    Ok(())
}

/// Arguments of `slhap plan-bench`.
#[derive(Args)]
pub struct PlanBenchArgs {
    #[command(flatten)]
    cases: CaseArgs,
    /// Trials per primitive and variant.
    #[arg(long, default_value_t = 50)]
    trials: usize,
    /// Wall-clock limit per trial (s).
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Scene change: none, moved (hub 10 cm, 30°), obstacle (a box beside the
    /// hub) or both.
    #[arg(long, default_value = "none")]
    perturb: String,
    /// Iteration budget per trial besides the time limit (deterministic
    /// whatever the machine's load; default: none).
    #[arg(long)]
    max_iterations: Option<usize>,
    /// Planner variants to run: seed 000's rrt-connect, bridge, guiding, pose-guiding and the
    /// ablations rrt-connect-waypoints, guiding-one-leg, pose-guiding-one-leg (default: all
    /// seven).
    #[arg(long, value_delimiter = ',')]
    variants: Option<Vec<String>>,
    /// Extension step of every variant (m and weighted rad), or `ompl` for OMPL's default
    /// RRT-Connect range (a fifth of each query's space) (default: CBiRRT's, 0.05).
    #[arg(long)]
    step: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `slhap plan-bench`.
pub fn run_bench(a: PlanBenchArgs) -> anyhow::Result<()> {
    if a.trials == 0 || a.trials > 1000 {
        return Err(UsageError(format!("--trials {}: expected 1 to 1000", a.trials)).into());
    }
    if !(a.time_limit > 0.0 && a.time_limit <= 600.0) {
        return Err(UsageError(format!("--time-limit {}: expected more than 0 and at most 600 s", a.time_limit)).into());
    }
    let perturb = parse_perturb(&a.perturb)?;
    let step = a.step.as_deref().map(parse_step).transpose()?.unwrap_or_default();
    let variants: Vec<PlanVariant> = match &a.variants {
        Some(v) => v.iter().map(|s| parse_plan_variant(s)).collect::<Result<_, _>>()?,
        None => PlanVariant::TABLE.to_vec(),
    };
    let cases = a.cases.cases(&TSR_PRIMITIVES)?;
    let learned = learn_cases(&cases)?;
    let bar = crate::progress::Bar::new(!a.json);
    let (cells, timings) =
        table1(&cases, &learned, &variants, step, a.trials, a.time_limit, a.max_iterations, &perturb, &|p| bar.report(p))?;
    drop(bar);
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({"perturbation": perturb, "step": step, "time_limit": a.time_limit, "cells": cells, "learning_seconds": timings})
            )?
        );
        return Ok(());
    }
    let step_text = match step {
        Step::Fixed(s) => format!("{s}"),
        Step::OmplRange => "OMPL's default range".into(),
    };
    let title = format!("Table 1: {} trials, {} s limit, step {step_text}, scene perturbation: {}", a.trials, a.time_limit, a.perturb);
    print!("{}", crate::text::planning::table1_text(&cells, &timings, &title)?);
    Ok(())
}
