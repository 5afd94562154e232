//! `slhap validate`: the youBot executes the primitives learned from the default dataset's
//! identified trajectories: the nut episode (PickUpNut, Screw, Unscrew, PutDownNut) and the
//! wheel episode (PickUpTire, Hang, Unhang, PutDownTire) in the scene and in seeded
//! perturbations of it, and optionally the plan main1 and the taught command "add three nuts
//! to the right hub"; the physics' predicates decide; success per primitive with the failure
//! classes.

use crate::UsageError;
use crate::commands::tsr::CaseArgs;
use crate::validation::scenario::{SceneRun, Skill, learn_skills, perturbation, run_nut_episode, run_tire_episode};
use crate::validation::verdict::FailureClass;
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use slhap_sim::task::Primitive;
use std::fmt::Write as _;

/// Arguments of `slhap validate`.
#[derive(Args)]
pub struct ValidateArgs {
    #[command(flatten)]
    cases: CaseArgs,
    /// The scene to execute in: a file or `builtin:<name>` (default: the built-in mockup).
    #[arg(long)]
    scene: Option<String>,
    /// Seeded perturbations to run besides the scene itself (hub moved up to 15 cm and turned
    /// up to 60°, a box beside it in half of them, the table with the nuts and the wheel moved
    /// up to 5 cm).
    #[arg(long, default_value_t = 0)]
    perturb: usize,
    /// Seed of the perturbations and the planners.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Also execute the learned command `add three nuts to the right hub` (taught in the
    /// hierarchy learner's dialogue) with the youBot on the unperturbed scene, with this many
    /// planner seeds (from --seed on).
    #[arg(long, default_value_t = 0)]
    command: usize,
    /// Also execute the whole plan main1 ("mount the wheel with one nut, move it to the other
    /// hub, unmount"), as the hierarchy learned from the user's narration of it expands it, with
    /// the youBot on the unperturbed scene, with this many planner seeds.
    #[arg(long, default_value_t = 0)]
    main1: usize,
    /// Record each execution of the command and of main1 as an episode MCAP file in this folder
    /// (`add_three_nuts_seed<S>.mcap`, `main1_seed<S>.mcap`).
    #[arg(long)]
    record: Option<std::path::PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Successes and failure classes of one primitive over all scenes.
#[derive(Debug, Clone, Serialize)]
pub struct PrimitiveSummary {
    /// The primitive.
    pub primitive: String,
    /// Scenes in which it was attempted.
    pub attempted: usize,
    /// Scenes in which its predicate held.
    pub successes: usize,
    /// Failures per class.
    pub failures: Vec<(FailureClass, usize)>,
    /// Median position error of the successes (mm).
    pub median_position_error_mm: Option<f64>,
    /// Largest position error of the successes (mm).
    pub max_position_error_mm: Option<f64>,
}

/// Summarises the runs per primitive, in execution order.
pub fn summarise(runs: &[SceneRun]) -> Vec<PrimitiveSummary> {
    let order = [
        Primitive::PickUpNut,
        Primitive::Screw,
        Primitive::Unscrew,
        Primitive::PutDownNut,
        Primitive::PickUpTire,
        Primitive::Hang,
        Primitive::Unhang,
        Primitive::PutDownTire,
    ];
    order
        .iter()
        .filter(|p| runs.iter().flat_map(|r| r.results.iter()).any(|r| r.primitive == p.name()))
        .map(|p| {
            let rs: Vec<_> = runs.iter().flat_map(|r| r.results.iter()).filter(|r| r.primitive == p.name()).collect();
            let mut errs: Vec<f64> = rs.iter().filter(|r| r.success).filter_map(|r| r.position_error_mm).collect();
            errs.sort_by(f64::total_cmp);
            PrimitiveSummary {
                primitive: p.name().to_string(),
                attempted: rs.len(),
                successes: rs.iter().filter(|r| r.success).count(),
                failures: FailureClass::ALL
                    .iter()
                    .map(|c| (*c, rs.iter().filter(|r| r.failure == Some(*c)).count()))
                    .filter(|(_, n)| *n > 0)
                    .collect(),
                median_position_error_mm: errs.get(errs.len() / 2).copied(),
                max_position_error_mm: errs.last().copied(),
            }
        })
        .collect()
}

/// Executes the nut episode (PickUpNut, Screw, Unscrew, PutDownNut with `skills`' Screw and
/// Unscrew) and the wheel episode (PickUpTire, Hang, Unhang, PutDownTire) in `scenes` scenes:
/// `scene` itself and seeded perturbations of it, each episode in its own world, in parallel.
/// A scene's run lists the nut episode's primitives, then the wheel's.
pub fn execute(scene: &slhap_sim::Scene, skills: &[Skill], scenes: usize, seed: u64, progress: bool) -> anyhow::Result<Vec<SceneRun>> {
    let bar = if progress { indicatif::ProgressBar::new(2 * scenes as u64) } else { indicatif::ProgressBar::hidden() };
    bar.set_style(indicatif::ProgressStyle::with_template("executing {bar:40} {pos}/{len} episodes [{elapsed_precise}]")?);
    let episodes: Vec<anyhow::Result<SceneRun>> = (0..2 * scenes)
        .into_par_iter()
        .map(|j| {
            let (i, wheel) = (j / 2, j % 2 == 1);
            let (p, s) = (perturbation(seed, i), seed.wrapping_add(i as u64));
            let out = if wheel { run_tire_episode(scene, skills, i, &p, s) } else { run_nut_episode(scene, skills, i, &p, s) };
            bar.inc(1);
            out
        })
        .collect();
    bar.finish_and_clear();
    let mut runs: Vec<SceneRun> = Vec::new();
    for e in episodes {
        let e = e?;
        match runs.last_mut() {
            Some(r) if r.index == e.index => {
                r.results.extend(e.results);
                r.skipped.extend(e.skipped);
                r.wall_seconds += e.wall_seconds;
            }
            _ => runs.push(e),
        }
    }
    Ok(runs)
}

/// Prints the per-primitive table of `summary`.
pub fn summary_text(summary: &[PrimitiveSummary]) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    writeln!(
        out,
        "{:<12} {:>9} {:>10}  failures   (goal mm: median distance of the object from its goal: the end of its planned path, the lifted or the put-down pose)",
        "primitive", "successes", "goal mm"
    )?;
    for s in summary {
        let f: Vec<String> = s.failures.iter().map(|(c, k)| format!("{} {k}", c.name())).collect();
        writeln!(
            out,
            "{:<12} {:>9} {:>10}  {}",
            s.primitive,
            format!("{}/{}", s.successes, s.attempted),
            s.median_position_error_mm.map(|e| format!("{e:.2}")).unwrap_or_else(|| "-".into()),
            if f.is_empty() { "-".to_string() } else { f.join(", ") }
        )?;
    }
    Ok(out)
}

/// Prints each primitive of a run with its verdict, and the ones skipped.
pub fn run_text(r: &SceneRun) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    for x in &r.results {
        let err = x.position_error_mm.map(|e| format!(", error {e:.2} mm")).unwrap_or_default();
        match x.failure {
            None => writeln!(out, "  ok    {} — {}: {}{err}", x.call, x.predicate, x.detail)?,
            Some(c) => writeln!(out, "  FAIL  {} — {} [{}]: {}{err}", x.call, x.predicate, c.name(), x.detail)?,
        }
    }
    for s in &r.skipped {
        writeln!(out, "  skip  {s}")?;
    }
    Ok(out)
}

/// Prints an executed command: the robot's narration with each primitive's verdict after it.
pub fn command_text(c: &crate::validation::command::CommandRun) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    writeln!(out, "command: {} — the robot says and does:", c.command)?;
    for said in &c.narration {
        let indent = "  ".repeat(said.depth + 1);
        writeln!(out, "{indent}{}", said.text)?;
        if let Some(x) = said.result.and_then(|i| c.results.get(i)) {
            writeln!(out, "{indent}  -> {} {}: {}", if x.success { "ok  " } else { "FAIL" }, x.predicate, x.detail)?;
        }
    }
    for s in &c.skipped {
        writeln!(out, "  skip  {s}")?;
    }
    let ok = c.results.iter().filter(|x| x.success).count();
    write!(out, "{ok} of {} primitives succeeded", c.results.len() + c.skipped.len())?;
    if c.studs > 0 {
        write!(out, ", {} of {} studs with a nut seated", c.seated.len(), c.studs)?;
    }
    writeln!(out, " ({:.1} s)", c.wall_seconds)?;
    if let Some(f) = &c.recording {
        writeln!(out, "recorded to {f}")?;
    }
    Ok(out)
}

/// Runs `slhap validate`.
pub fn run(a: ValidateArgs) -> anyhow::Result<()> {
    for (name, n) in [("--perturb", a.perturb), ("--command", a.command), ("--main1", a.main1)] {
        if n > 1000 {
            return Err(UsageError(format!("{name} {n}: expected at most 1000")).into());
        }
    }
    if let Some(d) = &a.record {
        if a.command == 0 && a.main1 == 0 {
            return Err(UsageError("--record: expected --command N or --main1 N too (it records their executions)".into()).into());
        }
        std::fs::create_dir_all(d).map_err(|e| anyhow::anyhow!("--record {}: {e}", d.display()))?;
    }
    let scene = crate::scene_arg::load_scene(a.scene.as_deref())?;
    if scene.robot.is_none() {
        return Err(UsageError(format!("--scene {}: the scene has no robot to execute with", scene.file)).into());
    }
    let t = std::time::Instant::now();
    let user = a.cases.user_data()?;
    let cases = crate::primitive_tsr::cases_for_user(&user, &crate::primitive_tsr::TSR_PRIMITIVES, a.cases.source()?)?;
    let skills = learn_skills(&cases)?;
    // main1 as the hierarchy learned from the user's narration of it executes it.
    let main1_htn = if a.main1 > 0 {
        let k = user
            .demos
            .iter()
            .position(|d| d.meta.plan == "main1")
            .ok_or_else(|| UsageError(format!("--main1: {} has no recording of main1 to learn its hierarchy from", user.user)))?;
        let (catalog, session) = crate::commands::htn::learn_narrated(&user.demos[k], &user.labels[k], 1.0, a.seed)?;
        Some((catalog, session.htn))
    } else {
        None
    };
    let learn_seconds = t.elapsed().as_secs_f64();
    let n = a.perturb + 1;
    let runs = execute(&scene, &skills, n, a.seed, !a.json)?;
    let summary = summarise(&runs);
    let commands: Vec<crate::validation::command::CommandRun> = if a.command > 0 {
        let (htn, catalog) = crate::validation::command::teach_add_three_nuts(&scene)?;
        let hub = ["right hub".to_string()];
        (0..a.command)
            .into_par_iter()
            .map(|k| {
                let seed = a.seed.wrapping_add(k as u64);
                let file = a.record.as_ref().map(|d| d.join(format!("add_three_nuts_seed{seed}.mcap")));
                crate::validation::command::run_command(&scene, &htn, &catalog, "add three nuts", &hub, &skills, seed, file.as_deref())
            })
            .collect::<anyhow::Result<_>>()?
    } else {
        Vec::new()
    };
    let plans: Vec<crate::validation::command::CommandRun> = match &main1_htn {
        Some((catalog, htn)) => (0..a.main1)
            .into_par_iter()
            .map(|k| {
                let seed = a.seed.wrapping_add(k as u64);
                let file = a.record.as_ref().map(|d| d.join(format!("main1_seed{seed}.mcap")));
                crate::validation::command::run_learned_plan(&scene, htn, catalog, "main1", &skills, seed, file.as_deref())
            })
            .collect::<anyhow::Result<_>>()?,
        None => Vec::new(),
    };
    let wall = t.elapsed().as_secs_f64();
    if a.json {
        let learned: Vec<_> =
            skills.iter().map(|s| serde_json::json!({"call": s.call.to_string(), "source": s.source, "seconds": s.seconds})).collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "scene": scene.name, "seed": a.seed, "scenes": n, "learned": learned, "learning_seconds": learn_seconds,
                "summary": summary, "runs": runs, "commands": commands, "main1": plans, "wall_seconds": wall,
            }))?
        );
        return Ok(());
    }
    println!("learned from identified demonstrations in {learn_seconds:.1} s:");
    for s in &skills {
        println!("  {} from {}", s.call, s.source);
    }
    println!("executed in {} scene(s) of {} (scene 0 unperturbed), seed {}:", n, scene.name, a.seed);
    for r in &runs {
        let p = &r.perturbation;
        println!(
            "scene {:>3} (hub {:+.3} m, {:+.1}°{}, table {:+.3} m, {:+.3} m) {:.1} s",
            r.index,
            p.hub_shift,
            p.hub_turn.to_degrees(),
            if p.obstacle { ", box" } else { "" },
            p.table_shift[0],
            p.table_shift[1],
            r.wall_seconds
        );
        print!("{}", run_text(r)?);
    }
    print!("{}", summary_text(&summary)?);
    for (k, r) in plans.iter().enumerate() {
        println!("main1 from the learned hierarchy, planner seed {}:", a.seed.wrapping_add(k as u64));
        print!("{}", command_text(r)?);
    }
    if !plans.is_empty() {
        let full = plans.iter().filter(|r| r.end_to_end()).count();
        println!("main1 end to end: {full} of {} planner seeds", plans.len());
    }
    if let Some(c) = commands.first() {
        print!("{}", command_text(c)?);
        let full = commands.iter().filter(|c| c.seated.len() == c.studs).count();
        println!("add three nuts to the right hub: all studs seated in {full} of {} planner seeds", commands.len());
    }
    println!("wall time {wall:.1} s");
    Ok(())
}
