//! `slhap learn-tsr` and `slhap plan-bench`: TSR constraints learned from
//! one demonstration per primitive, and Table 1 of seed 000 (planning
//! through the 1 mm passages with and without them).

use crate::UsageError;
use crate::primitive_tsr::{self as pt, Case, Perturbation, Source, TSR_PRIMITIVES};
use clap::Args;
use rayon::prelude::*;
use slhap_learning::plan::Variant as PlanVariant;
use slhap_learning::tsr::LearnParams;
use slhap_sim::task::Primitive;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments shared by the TSR commands: where the demonstrations come from.
#[derive(Args, Clone)]
pub struct CaseArgs {
    /// Recordings (files or folders); default: a fresh default dataset's user 1.
    pub paths: Vec<PathBuf>,
    /// How the demonstrated interval is chosen: identified (by primitive
    /// identification, no ground truth) or ground-truth.
    #[arg(long, default_value = "identified")]
    pub from: String,
    /// Which user's demonstrations (default: the first).
    #[arg(long)]
    pub user: Option<String>,
}

impl CaseArgs {
    /// The cases of `primitives`.
    pub fn cases(&self, primitives: &[Primitive]) -> anyhow::Result<Vec<Case>> {
        pt::cases_for_user(&self.user_data()?, primitives, self.source()?)
    }

    /// How the demonstrated interval is chosen (`--from`).
    pub fn source(&self) -> anyhow::Result<Source> {
        Ok(Source::parse(&self.from).ok_or_else(|| UsageError(format!("--from `{}`: expected identified or ground-truth", self.from)))?)
    }

    /// The chosen user's demonstrations: from the recordings given, or from a fresh default
    /// dataset's user 1 (generated in a temporary folder that is removed once read).
    pub fn user_data(&self) -> anyhow::Result<crate::identification::UserData> {
        let mut users = if self.paths.is_empty() {
            let tmp = std::env::temp_dir().join(format!("slhap-tsr-{}", std::process::id()));
            crate::dataset::generate_default(1, 1, &slhap_sim::demonstration::DemoConfig::default(), &tmp, false)?;
            let users = crate::identification::load_users(&crate::identification::mcap_files(std::slice::from_ref(&tmp))?);
            // Best effort: a leftover temporary folder does no harm.
            let _ = std::fs::remove_dir_all(&tmp);
            users?
        } else {
            crate::identification::load_users(&crate::identification::mcap_files(&self.paths)?)?
        };
        if let Some(u) = &self.user {
            users.retain(|x| &x.user == u);
        }
        Ok(users.into_iter().next().ok_or_else(|| UsageError(format!("no recordings by {}", self.user.as_deref().unwrap_or("anyone"))))?)
    }
}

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

/// Parses one of the four passage primitives.
pub fn parse_primitive(s: &str) -> Result<Primitive, UsageError> {
    Primitive::parse(s)
        .filter(|p| TSR_PRIMITIVES.contains(p))
        .ok_or_else(|| UsageError(format!("--primitive `{s}`: expected Screw, Unscrew, Hang or Unhang")))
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
    std::fs::write(&a.out, serde_json::to_string_pretty(&json)?).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", a.out.display()))?;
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
    /// Planner variants to run: rrt-connect, bridge, guiding, pose-guiding
    /// (default: all four).
    #[arg(long, value_delimiter = ',')]
    variants: Option<Vec<String>>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Parses a planner variant name.
pub fn parse_plan_variant(s: &str) -> Result<PlanVariant, UsageError> {
    Ok(match s {
        "rrt-connect" => PlanVariant::RrtConnect,
        "bridge" => PlanVariant::BridgeSampling,
        "guiding" => PlanVariant::Guiding,
        "pose-guiding" => PlanVariant::PoseAndGuiding,
        other => return Err(UsageError(format!("variant `{other}`: expected rrt-connect, bridge, guiding or pose-guiding"))),
    })
}

/// The name of a planner variant in Table 1.
pub fn variant_name(v: PlanVariant) -> &'static str {
    match v {
        PlanVariant::RrtConnect => "RRT-Connect",
        PlanVariant::BridgeSampling => "bridge sampling",
        PlanVariant::Guiding => "CBiRRT guiding",
        PlanVariant::PoseAndGuiding => "CBiRRT pose+guiding",
    }
}

/// One cell of Table 1.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Cell {
    /// Primitive.
    pub primitive: String,
    /// Planner variant.
    pub variant: String,
    /// Successful trials.
    pub successes: usize,
    /// Trials.
    pub trials: usize,
    /// Median wall time of all trials (s).
    pub median_seconds: f64,
    /// Median planner iterations of all trials.
    pub median_iterations: f64,
    /// 90th percentile wall time (s).
    pub p90_seconds: f64,
    /// Deepest penetration any successful path showed in the fine re-check (m).
    pub worst_recheck_depth: f64,
    /// How the trials ended (planner status, and `deep` for a solved path
    /// that failed the fine re-check), with counts.
    pub outcomes: Vec<(String, usize)>,
}

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Learns the TSRs of every case with the default parameters.
pub fn learn_cases(cases: &[Case]) -> anyhow::Result<Vec<pt::Learned>> {
    cases.iter().map(|c| pt::learn(c, &LearnParams::default())).collect()
}

/// Table 1 of a set of cases, with their `learned` TSRs ([`learn_cases`]), under a
/// perturbation; and the learning time per primitive.
#[allow(clippy::too_many_arguments)]
pub fn table1(
    cases: &[Case],
    learned: &[pt::Learned],
    variants: &[PlanVariant],
    trials: usize,
    time_limit: f64,
    max_iterations: Option<usize>,
    perturb: &Perturbation,
    progress: bool,
) -> anyhow::Result<(Vec<Cell>, Vec<(String, f64)>)> {
    anyhow::ensure!(learned.len() == cases.len(), "{} cases but {} learned TSR chains", cases.len(), learned.len());
    let timings: Vec<(String, f64)> = cases.iter().zip(learned).map(|(c, l)| (c.primitive().name().to_string(), l.seconds)).collect();
    let mut worlds = Vec::new();
    for c in cases {
        let (w, r, target) = pt::planning_world(c, perturb)?;
        worlds.push((pt::feasibility(&w, target)?, r));
    }
    let jobs: Vec<(usize, PlanVariant, usize)> =
        (0..cases.len()).flat_map(|c| variants.iter().flat_map(move |&v| (0..trials).map(move |t| (c, v, t)))).collect();
    let bar = if progress { indicatif::ProgressBar::new(jobs.len() as u64) } else { indicatif::ProgressBar::hidden() };
    bar.set_style(indicatif::ProgressStyle::with_template("planning {bar:40} {pos}/{len} trials [{elapsed_precise}]")?);
    let results: Vec<anyhow::Result<pt::Trial>> = jobs
        .par_iter()
        .map(|&(c, v, t)| {
            let (f, r) = &worlds[c];
            let out = pt::trial(f, &learned[c].tsr, r, v, time_limit, max_iterations, 1000 + t as u64);
            bar.inc(1);
            out
        })
        .collect();
    bar.finish_and_clear();
    let mut cells = Vec::new();
    for (ci, c) in cases.iter().enumerate() {
        for &v in variants {
            let rs: Vec<&pt::Trial> =
                jobs.iter().zip(&results).filter(|((cc, vv, _), _)| *cc == ci && *vv == v).filter_map(|(_, r)| r.as_ref().ok()).collect();
            if let Some(Err(e)) = jobs.iter().zip(&results).find(|((cc, vv, _), r)| *cc == ci && *vv == v && r.is_err()).map(|(_, r)| r) {
                anyhow::bail!("{} {}: {e}", c.primitive().name(), variant_name(v));
            }
            let times: Vec<f64> = rs.iter().map(|t| t.seconds).collect();
            cells.push(Cell {
                primitive: c.primitive().name().into(),
                variant: variant_name(v).into(),
                successes: rs.iter().filter(|t| t.success).count(),
                trials: rs.len(),
                median_iterations: quantile(rs.iter().map(|t| t.iterations as f64).collect(), 0.5),
                median_seconds: quantile(times.clone(), 0.5),
                p90_seconds: quantile(times, 0.9),
                worst_recheck_depth: rs.iter().filter(|t| t.success).map(|t| t.recheck_depth).fold(0.0, f64::max),
                outcomes: {
                    let mut o: Vec<(String, usize)> = Vec::new();
                    for t in &rs {
                        let k = if t.status == "Solved" && !t.success {
                            format!("Solved but {:.3} mm deep", t.recheck_depth * 1e3)
                        } else {
                            t.status.clone()
                        };
                        match o.iter_mut().find(|(x, _)| *x == k) {
                            Some((_, n)) => *n += 1,
                            None => o.push((k, 1)),
                        }
                    }
                    o
                },
            });
        }
    }
    Ok((cells, timings))
}

/// Prints Table 1.
pub fn table1_text(cells: &[Cell], timings: &[(String, f64)], title: &str) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    if !title.is_empty() {
        writeln!(out, "{title}")?;
    }
    let prims: Vec<String> =
        TSR_PRIMITIVES.iter().map(|p| p.name().to_string()).filter(|p| cells.iter().any(|c| &c.primitive == p)).collect();
    write!(out, "{:<21}", "planner")?;
    for p in &prims {
        write!(out, " {:>18}", p)?;
    }
    writeln!(out)?;
    for v in PlanVariant::ALL.into_iter().filter(|v| cells.iter().any(|c| c.variant == variant_name(*v))) {
        write!(out, "{:<21}", variant_name(v))?;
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
                "  {:<8} {:<20} median {:.3} s, 90th percentile {:.3} s",
                c.primitive, c.variant, c.median_seconds, c.p90_seconds
            )?;
        }
    }
    Ok(out)
}

/// Parses `--perturb`.
pub fn parse_perturb(s: &str) -> Result<Perturbation, UsageError> {
    let moved = Perturbation { hub_shift: 0.10, hub_turn: 30f64.to_radians(), ..Perturbation::default() };
    Ok(match s {
        "none" => Perturbation::default(),
        "moved" => moved,
        "obstacle" => Perturbation { obstacle: true, ..Perturbation::default() },
        "both" => Perturbation { obstacle: true, ..moved },
        other => return Err(UsageError(format!("--perturb `{other}`: expected none, moved, obstacle or both"))),
    })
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
    let cases = a.cases.cases(&TSR_PRIMITIVES)?;
    let variants: Vec<PlanVariant> = match &a.variants {
        Some(v) => v.iter().map(|s| parse_plan_variant(s)).collect::<Result<_, _>>()?,
        None => PlanVariant::ALL.to_vec(),
    };
    let learned = learn_cases(&cases)?;
    let (cells, timings) = table1(&cases, &learned, &variants, a.trials, a.time_limit, a.max_iterations, &perturb, !a.json)?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({"perturbation": perturb, "cells": cells, "learning_seconds": timings}))?
        );
        return Ok(());
    }
    let title = format!("Table 1: {} trials, {} s limit, scene perturbation: {}", a.trials, a.time_limit, a.perturb);
    print!("{}", table1_text(&cells, &timings, &title)?);
    Ok(())
}
