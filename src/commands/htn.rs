//! `slhap htn`: learn an HTN with a simulated teacher (from a recording's
//! narration, or the four-hub tire rotation), show it as a tree (text, SVG,
//! Graphviz DOT) and export it as HDDL.

use crate::UsageError;
use anyhow::Context;
use clap::{Args, Subcommand};
use rand::SeedableRng;
use slhap_learning::hierarchy::{
    HddlOptions, Htn, NarratedSession, ObjectCatalog, TeacherPopulation, TireRotation, learn_narrated, scene_state, teach, to_dot, to_hddl,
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

/// Arguments of `slhap htn hddl`.
#[derive(Args)]
pub struct HddlArgs {
    /// The HTN (JSON).
    file: PathBuf,
    /// The scene (as for `show`). On the built-in four-hub car the problem's
    /// goal is the tire rotation's goal configuration.
    #[arg(long)]
    scene: Option<String>,
    /// Folder for `domain.hddl` and `problem.hddl`.
    #[arg(long)]
    out: PathBuf,
    /// Leave out "nuts block tires" (needs :universal-preconditions, which
    /// some planners lack): a relaxed domain.
    #[arg(long)]
    relaxed: bool,
}

/// Runs `slhap htn …`.
pub fn run(c: HtnCommand) -> anyhow::Result<()> {
    match c {
        HtnCommand::Learn(a) => run_learn(a),
        HtnCommand::Show(a) => run_show(a),
        HtnCommand::Hddl(a) => run_hddl(a),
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

fn run_hddl(a: HddlArgs) -> anyhow::Result<()> {
    let (htn, scene, catalog) = load_htn(&a.file, a.scene.as_deref())?;
    let (initial, goal) = if scene.name == "car_four_hubs" {
        let task = TireRotation::four_hub_car();
        (task.initial.clone(), Some(task.goal.clone()))
    } else {
        (scene_state(&scene, &catalog).with_context(|| format!("scene `{}`", scene.name))?, None)
    };
    let stem = a.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "slhap".into());
    let ex =
        to_hddl(&htn, &catalog, &initial, goal.as_ref(), &HddlOptions { name: format!("slhap {stem}"), nuts_block_tires: !a.relaxed })?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    for (name, text) in [("domain.hddl", &ex.domain), ("problem.hddl", &ex.problem)] {
        let p = a.out.join(name);
        crate::output::write_file("--out", &p, text)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}
