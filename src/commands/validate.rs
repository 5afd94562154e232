//! `slhap validate`: the youBot executes the primitives learned from the default dataset's
//! identified trajectories: the nut episode (PickUpNut, Screw, Unscrew, PutDownNut) and the
//! wheel episode (PickUpTire, Hang, Unhang, PutDownTire) in the scene and in seeded
//! perturbations of it, and optionally the plan main1 and the taught command "add three nuts
//! to the right hub"; the physics' predicates decide; success per primitive with the failure
//! classes.

use crate::UsageError;
use crate::args::CaseArgs;
use crate::text::validation::{command_text, run_text, summary_text};
use clap::Args;
use slhap_execute::skill::TSR_PRIMITIVES;
use slhap_execute::validate::{ValidateSpec, validate};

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
    /// Only these scenes, by the index the report gives them (0 the scene itself, up to
    /// --perturb): to run a failure again. Default: all.
    #[arg(long, value_delimiter = ',', value_name = "I,J,...")]
    scenes: Vec<usize>,
    /// Seed of the perturbations and the planners.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Also execute the learned command `add three nuts to the right hub` (taught in the
    /// hierarchy learner's dialogue) with the youBot on the unperturbed scene, with this many
    /// planner seeds (from --seed on).
    #[arg(long, default_value_t = 0)]
    command: usize,
    /// With --command N: execute this plan file instead of the taught command (as `slhap htn
    /// plan` writes it, e.g. Aries's plan of "add three nuts to right hub").
    #[arg(long, value_name = "PLAN.json")]
    plan: Option<std::path::PathBuf>,
    /// Also execute the whole plan main1 ("mount the wheel with one nut, move it to the other
    /// hub, unmount"), as the hierarchy learned from the user's narration of it expands it, with
    /// the youBot on the unperturbed scene, with this many planner seeds.
    #[arg(long, default_value_t = 0)]
    main1: usize,
    /// Record each execution of the command and of main1 as an episode MCAP file in this folder
    /// (`add_three_nuts_seed<S>.mcap` or with --plan `plan_seed<S>.mcap`, `main1_seed<S>.mcap`).
    #[arg(long)]
    record: Option<std::path::PathBuf>,
    /// Perception noise of every execution, as a multiple of the default (1: the demonstrations'
    /// 1 mm / 0.5° mocap noise per look, their 0.3 mm marker drift and 0.25° as a bias per rigid
    /// body, 5 % of looks occluded; 0: exact poses). The robot plans in the scene as it
    /// perceives it; the verdicts stay the physics'.
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    perception: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// `--perception K`: exact poses for 0, else the defaults scaled by K.
fn perception_of(k: f64) -> Result<slhap_sim::perception::PerceptionParams, UsageError> {
    slhap_sim::perception::PerceptionParams::multiple(k).map_err(|e| UsageError(format!("--perception {k}: {e}")))
}

/// Runs `slhap validate`.
pub fn run(a: ValidateArgs) -> anyhow::Result<()> {
    for (name, n) in [("--perturb", a.perturb), ("--command", a.command), ("--main1", a.main1)] {
        crate::args::at_most_runs(name, n)?;
    }
    slhap_execute::validate::scene_indices(a.perturb, &a.scenes).map_err(|e| UsageError(format!("--scenes {e}")))?;
    if let Some(d) = &a.record {
        if a.command == 0 && a.main1 == 0 {
            return Err(UsageError("--record: expected --command N or --main1 N too (it records their executions)".into()).into());
        }
        std::fs::create_dir_all(d).map_err(|e| anyhow::anyhow!("--record {}: {e}", d.display()))?;
    }
    let plan = match &a.plan {
        Some(_) if a.command == 0 => {
            return Err(UsageError("--plan: expected --command N too (the number of planner seeds to execute it with)".into()).into());
        }
        Some(p) => Some(slhap_learning::hierarchy::Plan::read(p).map_err(|e| UsageError(format!("--plan: {e}")))?),
        None => None,
    };
    let scene = crate::scene_arg::load_scene(a.scene.as_deref())?;
    if scene.robot.is_none() {
        return Err(UsageError(format!("--scene {}: the scene has no robot to execute with", scene.file)).into());
    }
    let user = a.cases.user_recordings()?;
    if a.main1 > 0 && !user.demos.iter().any(|d| d.meta.plan == "main1") {
        return Err(UsageError(format!("--main1: {} has no recording of main1 to learn its hierarchy from", user.user)).into());
    }
    let spec = ValidateSpec {
        source: Some(a.cases.source()?),
        perturb: a.perturb,
        only: a.scenes.clone(),
        seed: a.seed,
        command: a.command,
        main1: a.main1,
        plan,
        record: a.record.clone(),
        perception: perception_of(a.perception)?,
    };
    let bar = crate::progress::Bar::new(!a.json);
    let report = validate(&scene, &user, &spec, &|p| bar.report(p))?;
    drop(bar);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    let (n, runs, summary, plans, commands) = (report.scenes, &report.runs, &report.summary, &report.main1, &report.commands);
    println!("learned from identified demonstrations in {:.1} s:", report.learning_seconds);
    for s in &report.learned {
        let passage = match &s.passage {
            Some(p) => format!(
                "passage {:.1} mm{} along ({:+.3}, {:+.3}, {:+.3})",
                p.length_mm,
                if p.open { "" } else { ", demonstration ends in it" },
                p.axis[0],
                p.axis[1],
                p.axis[2]
            ),
            None if TSR_PRIMITIVES.iter().any(|p| s.call.starts_with(p.name())) => "no passage".to_string(),
            None => String::new(),
        };
        let hand =
            [s.handling.chosen.describe(), s.handling.describe_goal()].into_iter().filter(|d| !d.is_empty()).collect::<Vec<_>>().join("; ");
        let sep = if passage.is_empty() || hand.is_empty() { "" } else { "; " };
        println!("  {} from {}: {passage}{sep}{hand}", s.call, s.source);
        if !hand.is_empty() {
            for o in &s.handling.occurrences {
                let what = o.handling.as_ref().map(|h| h.describe()).or(o.error.clone()).unwrap_or_default();
                println!("      occurrence {}: {what}", o.source);
            }
        }
    }
    println!("executed in {} scene(s) of {} (scene 0 unperturbed), seed {}:", n, scene.name, a.seed);
    for r in runs {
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
    print!("{}", summary_text(summary)?);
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
        println!("{}: all studs seated in {full} of {} planner seeds", c.command, commands.len());
    }
    println!("wall time {:.1} s", report.wall_seconds);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perception_flag_is_a_checked_multiple_of_the_default() {
        assert_eq!(perception_of(0.0).unwrap(), slhap_sim::perception::PerceptionParams::exact());
        let p = perception_of(2.0).unwrap();
        assert_eq!(p.position_sd, 2.0 * slhap_sim::perception::PerceptionParams::default().position_sd);
        assert_eq!(perception_of(-1.0).unwrap_err().0, "--perception -1: expected a multiple of the default noise from 0 to 10");
        assert!(perception_of(f64::NAN).is_err());
    }
}
