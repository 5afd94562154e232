//! `slhap htn`: learn an HTN with a simulated teacher (from a recording's
//! narration, or the four-hub tire rotation), show it as a tree (text, SVG,
//! Graphviz DOT), export it as HDDL and have an HTN planner (Aries) solve the export.

use crate::UsageError;
use anyhow::Context;
use clap::{Args, Subcommand};
use rand::SeedableRng;
use slhap_learning::hierarchy::{
    GoalConfig, HddlExport, HddlOptions, HddlProfile, Htn, NarratedSession, ObjectCatalog, Plan, SceneState, TaskNetwork,
    TeacherPopulation, TireRotation, demonstrated, from_command, learn_narrated, scene_state, teach, to_dot, to_hddl,
};
use slhap_sim::Scene;
use std::path::{Path, PathBuf};

/// `slhap htn …`.
#[derive(Subcommand)]
pub enum HtnCommand {
    /// Learn an HTN with a simulated teacher and save it as JSON.
    Learn(LearnArgs),
    /// Print an HTN as a tree and draw it (SVG, optionally DOT).
    Show(ShowArgs),
    /// Export an HTN as an HDDL domain and problem.
    Hddl(HddlArgs),
    /// Export an HTN as HDDL, solve it with an HTN planner (Aries, through
    /// `python -m slhap.htn_plan`) and print the primitive plan beside the HTN's own expansion.
    Plan(PlanArgs),
}

/// Arguments of `slhap htn learn`.
#[derive(Args)]
pub struct LearnArgs {
    /// A recording whose narration the simulated teacher speaks.
    #[arg(long, conflicts_with = "rotation")]
    from: Option<PathBuf>,
    /// Instead: one simulated teacher of the study teaches the tire rotation
    /// on the built-in four-hub car.
    #[arg(long)]
    rotation: bool,
    /// With --rotation: the robot makes no suggestions.
    #[arg(long)]
    no_suggestions: bool,
    /// With --from: the probability that the teacher accepts a grouping.
    #[arg(long, default_value_t = 1.0)]
    accept: f64,
    /// Seed of the teacher.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Where to save the HTN (JSON).
    #[arg(long)]
    out: PathBuf,
    /// Print the dialogue.
    #[arg(long)]
    transcript: bool,
}

/// Arguments of `slhap htn show`.
#[derive(Args)]
pub struct ShowArgs {
    /// The HTN (JSON, as `slhap teach` or `slhap htn learn` save it).
    file: PathBuf,
    /// The scene whose objects it names (file or `builtin:<name>`; default:
    /// the first built-in scene that has them).
    #[arg(long)]
    scene: Option<String>,
    /// Draw the tree to this SVG.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write Graphviz DOT here.
    #[arg(long)]
    dot: Option<PathBuf>,
    /// Show each task's arguments in the drawing.
    #[arg(long)]
    args: bool,
}

/// What `hddl` and `plan` export.
#[derive(Args)]
pub struct ExportArgs {
    /// The HTN (JSON).
    file: PathBuf,
    /// The scene (as for `show`). On the built-in four-hub car the demonstrated plan's
    /// problem has the tire rotation's goal configuration as its goal.
    #[arg(long)]
    scene: Option<String>,
    /// The problem's task network: this command to a learned task, e.g. "add three nuts to
    /// right hub" (default: the task instances the HTN was learned from, in order).
    #[arg(long)]
    task: Option<String>,
    /// `ipc` (what the IPC 2020 HTN track's planners accept: no universal or disjunctive
    /// conditions, the expansion's choices pinned down) or `full` (the learned model as it is).
    #[arg(long, default_value = "ipc", value_parser = parse_profile)]
    profile: HddlProfile,
}

/// Arguments of `slhap htn hddl`.
#[derive(Args)]
pub struct HddlArgs {
    #[command(flatten)]
    export: ExportArgs,
    /// Folder for `domain.hddl` and `problem.hddl`.
    #[arg(long)]
    out: PathBuf,
}

/// Arguments of `slhap htn plan`.
#[derive(Args)]
pub struct PlanArgs {
    #[command(flatten)]
    export: ExportArgs,
    /// Folder for `domain.hddl`, `problem.hddl` and the plan, `plan.json` (which
    /// `slhap validate --plan` executes).
    #[arg(long)]
    out: PathBuf,
    /// The Python interpreter with the `slhap` package, `unified-planning` and `up-aries`.
    #[arg(long, default_value = "python3")]
    python: PathBuf,
    /// The planner, a unified-planning engine name.
    #[arg(long, default_value = "aries")]
    planner: String,
    /// The planner's time limit (s).
    #[arg(long, default_value_t = 60.0)]
    timeout: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

fn parse_profile(s: &str) -> Result<HddlProfile, String> {
    HddlProfile::parse(s).ok_or_else(|| format!("expected `ipc` or `full`, found `{s}`"))
}

/// Runs `slhap htn …`.
pub fn run(c: HtnCommand) -> anyhow::Result<()> {
    match c {
        HtnCommand::Learn(a) => run_learn(a),
        HtnCommand::Show(a) => run_show(a),
        HtnCommand::Hddl(a) => run_hddl(a),
        HtnCommand::Plan(a) => run_plan(a),
    }
}

/// Learns the HTN of a recording's narration with a simulated teacher.
fn learn_recording(path: &Path, accept: f64, seed: u64) -> anyhow::Result<NarratedSession> {
    if !(0.0..=1.0).contains(&accept) {
        return Err(UsageError(format!("--accept {accept}: expected a probability in [0, 1]")).into());
    }
    let rec = slhap_recorder::read::read_recording(path)?;
    Ok(learn_narrated(&rec.demonstration, &path.display().to_string(), accept, seed)?.1)
}

fn run_learn(a: LearnArgs) -> anyhow::Result<()> {
    let htn = match (&a.from, a.rotation) {
        (Some(path), _) => {
            let s = learn_recording(path, a.accept, a.seed)?;
            if a.transcript {
                for e in &s.transcript {
                    println!("{:>8}: {}", e.speaker, e.text);
                }
            }
            println!(
                "learned from {} narrated primitives (simulated teacher): {} suggestions, {} accepted",
                s.primitives, s.stats.suggestions, s.stats.accepted
            );
            s.htn
        }
        (None, true) => {
            let task = TireRotation::four_hub_car();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(a.seed);
            let style = TeacherPopulation::default().sample(&mut rng)?;
            let s = teach(&task, &style, !a.no_suggestions, &mut rng)?;
            println!(
                "simulated teacher (seed {}): {} commands, {} suggestions accepted of {}, {} non-primitives",
                a.seed,
                s.effort,
                s.stats.accepted,
                s.stats.suggestions,
                s.htn.count_compound()
            );
            s.htn
        }
        (None, false) => return Err(UsageError("expected --from FILE.mcap or --rotation".into()).into()),
    };
    for line in htn.outline() {
        println!("  {line}");
    }
    crate::output::write_file("--out", &a.out, htn.to_json())?;
    println!("wrote {}", a.out.display());
    Ok(())
}

/// Loads an HTN file and the scene whose objects it names.
fn load_htn(file: &Path, scene: Option<&str>) -> anyhow::Result<(Htn, Scene, ObjectCatalog)> {
    let text = std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
    let candidates: Vec<Scene> = match scene {
        Some(s) => vec![crate::scene_arg::load_scene(Some(s))?],
        None => ["tire_mockup", "car_four_hubs", "work_arena"].iter().map(|n| Scene::builtin(n)).collect::<Result<_, _>>()?,
    };
    let mut errors = Vec::new();
    for s in candidates {
        let catalog = ObjectCatalog::from_scene(&s);
        match Htn::from_json(&text, &catalog) {
            Ok(h) => return Ok((h, s, catalog)),
            Err(e) => errors.push(format!("scene `{}`: {e}", s.name)),
        }
    }
    anyhow::bail!("{}: not an HTN of {}", file.display(), errors.join("; "))
}

fn run_show(a: ShowArgs) -> anyhow::Result<()> {
    let (htn, scene, _) = load_htn(&a.file, a.scene.as_deref())?;
    println!(
        "{} ({} learned tasks, {} non-primitive nodes; scene `{}`)",
        a.file.display(),
        htn.tasks.len(),
        htn.count_compound(),
        scene.name
    );
    for line in htn.outline() {
        println!("  {line}");
    }
    if let Some(out) = &a.out {
        let title = a.file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        crate::plots::htn_tree::draw(&htn, &title, a.args, out)?;
        println!("wrote {}", out.display());
    }
    if let Some(dot) = &a.dot {
        crate::output::write_file("--dot", dot, to_dot(&htn, a.args))?;
        println!("wrote {}", dot.display());
    }
    Ok(())
}

/// The HTN's HDDL export as `a` asks, with the task network it poses.
fn export(a: &ExportArgs) -> anyhow::Result<(HddlExport, TaskNetwork)> {
    let (htn, scene, catalog) = load_htn(&a.file, a.scene.as_deref())?;
    let (initial, goal): (SceneState, Option<GoalConfig>) = if scene.name == "car_four_hubs" {
        let task = TireRotation::four_hub_car();
        (task.initial.clone(), Some(task.goal.clone()))
    } else {
        (scene_state(&scene, &catalog).with_context(|| format!("scene `{}`", scene.name))?, None)
    };
    let (network, goal) = match &a.task {
        Some(command) => (from_command(&htn, &catalog, &initial, command).map_err(|e| UsageError(format!("--task: {e}")))?, None),
        None => {
            (demonstrated(&htn, &catalog, &initial).with_context(|| format!("{}: the learned task instances", a.file.display()))?, goal)
        }
    };
    let stem = a.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "slhap".into());
    let options = HddlOptions { name: format!("slhap {stem}"), profile: a.profile };
    let ex = to_hddl(&htn, &catalog, &initial, &network.tasks, goal.as_ref(), &options)?;
    Ok((ex, network))
}

/// Writes the export's two files into `out`; their paths.
fn write_export(ex: &HddlExport, out: &Path) -> anyhow::Result<[PathBuf; 2]> {
    std::fs::create_dir_all(out).with_context(|| format!("--out {}: cannot create the folder", out.display()))?;
    let paths = [out.join("domain.hddl"), out.join("problem.hddl")];
    for (p, text) in paths.iter().zip([&ex.domain, &ex.problem]) {
        crate::output::write_file("--out", p, text)?;
    }
    Ok(paths)
}

fn run_hddl(a: HddlArgs) -> anyhow::Result<()> {
    let (ex, network) = export(&a.export)?;
    for p in write_export(&ex, &a.out)? {
        println!("wrote {}", p.display());
    }
    println!(
        "profile {}; task network: {} ({} primitives when the HTN expands it)",
        a.export.profile.as_str(),
        network.label,
        network.calls().len()
    );
    Ok(())
}

fn run_plan(a: PlanArgs) -> anyhow::Result<()> {
    if !(a.timeout > 0.0 && a.timeout.is_finite()) {
        return Err(UsageError(format!("--timeout {}: expected a positive number of seconds", a.timeout)).into());
    }
    let (ex, network) = export(&a.export)?;
    let [domain, problem] = write_export(&ex, &a.out)?;
    let solved = crate::htn_planner::solve(&a.python, &a.planner, &domain, &problem, a.timeout)?;
    let calls = ex.calls(&solved.plan).with_context(|| format!("the plan {} returned for {}", a.planner, problem.display()))?;
    let expected = network.calls();
    let first_difference =
        calls.iter().zip(&expected).position(|(a, b)| a != b).or((calls.len() != expected.len()).then(|| calls.len().min(expected.len())));
    let plan = Plan { label: network.label.clone(), named: network.named.clone(), planner: a.planner.clone(), calls };
    let plan_file = a.out.join("plan.json");
    crate::output::write_file("--out", &plan_file, serde_json::to_string_pretty(&plan)?)?;
    if a.json {
        let out = serde_json::json!({
            "task": network.label,
            "profile": a.export.profile.as_str(),
            "planner": a.planner,
            "status": solved.status,
            "seconds": solved.seconds,
            "plan": plan.calls,
            "expansion": expected,
            "equals_expansion": first_difference.is_none(),
            "domain": domain,
            "problem": problem,
            "plan_file": plan_file,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("{}: {} ({}) in {:.2} s, {} primitives:", network.label, a.planner, solved.status, solved.seconds, plan.calls.len());
    for (i, c) in plan.calls.iter().enumerate() {
        println!("  {:>3}  {c}", i + 1);
    }
    match first_difference {
        None => println!("the plan is the HTN's own expansion: the same {} primitives, arguments and order", expected.len()),
        Some(k) => println!(
            "the plan differs from the HTN's own expansion ({} primitives) from step {}: {} against {}",
            expected.len(),
            k + 1,
            plan.calls.get(k).map_or("nothing".into(), |c| c.to_string()),
            expected.get(k).map_or("nothing".into(), |c| c.to_string())
        ),
    }
    println!(
        "wrote {}, {} and {} (slhap validate --plan {} --command 1 executes it)",
        domain.display(),
        problem.display(),
        plan_file.display(),
        plan_file.display()
    );
    Ok(())
}
