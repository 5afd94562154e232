//! `slhap pipeline`: the main job, in timed stages: check the default
//! scene's initial state, then generate and record the default dataset
//! (nine users × main1, main2, nut, tire), learn the HTN, identify the
//! primitives, learn their TSRs and plan with them (Table 1), execute the
//! nut primitives with the youBot, and pick the move templates.

use clap::Args;
use slhap_sim::demonstration::DemoConfig;
use slhap_sim::query::Exclusions;
use slhap_sim::task::Plan;
use slhap_sim::{ObjectId, ObjectKind, World};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Trials per cell of the pipeline's Table 1 (`slhap plan-bench` runs 50).
const PIPELINE_TRIALS: usize = 5;
/// Perturbed scenes the pipeline executes the nut primitives in, besides the default one.
const PIPELINE_PERTURBED: usize = 3;
/// Time limit per trial of the pipeline's Table 1 (s).
const PIPELINE_TIME_LIMIT: f64 = 2.0;

/// Arguments of `slhap pipeline`.
#[derive(Args)]
pub struct PipelineArgs {
    /// Scene file or `builtin:<name>` (default: the built-in tire mockup).
    #[arg(long)]
    scene: Option<String>,
    /// Seconds to let the scene settle before checking.
    #[arg(long, default_value_t = 1.0)]
    settle: f64,
    /// Output folder for the dataset and reports.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Users of the dataset.
    #[arg(long, default_value_t = 9)]
    users: usize,
    /// Seed of the dataset.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// One checked fact about the initial state.
#[derive(serde::Serialize)]
struct Check {
    predicate: String,
    expected: bool,
    holds: bool,
    detail: String,
}

/// What stage 1 found.
#[derive(serde::Serialize)]
struct InitialState {
    scene: String,
    objects: usize,
    settled_seconds: f64,
    checks: Vec<Check>,
    failures: usize,
    deepest_interpenetration_m: f64,
    robot: Option<serde_json::Value>,
}

/// One titled part of the pipeline's report, as printed.
#[derive(serde::Serialize)]
pub struct Section {
    /// The stage's heading.
    pub title: String,
    /// What the stage printed.
    pub text: String,
}

/// A figure written for the HTML report.
#[derive(serde::Serialize)]
pub struct Figure {
    /// What it shows.
    pub caption: String,
    /// Its file, relative to the output folder.
    pub file: PathBuf,
}

/// Everything one run of the pipeline produced.
pub struct Outcome {
    /// The printed report, stage by stage.
    pub sections: Vec<Section>,
    /// Wall time per stage (s).
    pub stages: Vec<(String, f64)>,
    /// Figures (only when asked for).
    pub figures: Vec<Figure>,
    /// The recordings written, relative to the output folder.
    pub recordings: Vec<PathBuf>,
    /// The whole result as JSON.
    pub json: serde_json::Value,
}

/// Collects the sections, printing each as it is complete unless the output is JSON.
struct Sections {
    list: Vec<Section>,
    echo: bool,
}

impl Sections {
    fn push(&mut self, title: String, text: String) {
        if self.echo {
            println!();
            println!("stage: {title}");
            print!("{text}");
        }
        self.list.push(Section { title, text });
    }
}

/// Collects the figures of the HTML report under `out/figures`.
struct Figures {
    pub out: PathBuf,
    list: Vec<Figure>,
}

impl Figures {
    /// The path to write `name` to, recorded with its caption.
    fn add(&mut self, name: &str, caption: String) -> anyhow::Result<PathBuf> {
        let rel = Path::new("figures").join(name);
        let path = self.out.join(&rel);
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).map_err(|e| anyhow::anyhow!("{}: {e}", d.display()))?;
        }
        self.list.push(Figure { caption, file: rel });
        Ok(path)
    }
}

/// Runs `slhap pipeline`.
pub fn run(a: PipelineArgs) -> anyhow::Result<()> {
    let outcome = execute(&a, false)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&outcome.json)?);
    }
    Ok(())
}

/// Runs the pipeline's stages; with `figures`, also draws every figure of the
/// earlier commands into `a.out/figures` (a few more stages: the Table II
/// variants, the study, the noise sweep).
pub fn execute(a: &PipelineArgs, figures: bool) -> anyhow::Result<Outcome> {
    let t_all = std::time::Instant::now();
    let mut stages: Vec<(String, f64)> = Vec::new();
    let mut sections = Sections { list: Vec::new(), echo: !a.json };
    let mut figs = Figures { out: a.out.clone(), list: Vec::new() };
    let mut recordings: Vec<PathBuf> = Vec::new();
    let progress = !a.json;
    let scene = crate::scene_arg::load_scene(a.scene.as_deref())?;
    let rel = |p: &Path| p.strip_prefix(&a.out).unwrap_or(p).to_path_buf();

    let t = std::time::Instant::now();
    let (initial, settled) = check_initial_state(&scene, a.settle)?;
    if figures {
        let png = figs.add("scene.png", format!("the scene `{}` after {:.1} s of physics (CPU ray caster)", scene.name, a.settle))?;
        let frame = slhap_sim::render::render(&settled, &slhap_sim::render::Camera::default());
        std::fs::write(&png, frame.image.encode_png()?).map_err(|e| anyhow::anyhow!("{}: {e}", png.display()))?;
    }
    stages.push(("initial state".into(), t.elapsed().as_secs_f64()));
    if !a.json {
        println!("slhap pipeline — scene `{}` ({} objects)", initial.scene, initial.objects);
    }
    sections.push(
        format!("initial state (settled {:.2} s of physics; {} predicates)", initial.settled_seconds, initial.checks.len()),
        initial_text(&initial)?,
    );
    if initial.failures > 0 {
        anyhow::bail!("{} initial-state checks failed", initial.failures);
    }

    let t = std::time::Instant::now();
    let plans: Vec<Plan> = crate::dataset::DEFAULT_PLANS.iter().map(|p| Plan::builtin(p)).collect::<Result<_, _>>()?;
    let dir = a.out.join("dataset");
    let ds = crate::dataset::generate(&scene, &plans, a.users, a.seed, &DemoConfig::default(), &dir, progress)?;
    recordings.extend(ds.files.iter().map(|f| rel(&f.path)));
    let main1 = dir.join("main1_user1.mcap");
    if figures {
        let reference = "left hub stud 1";
        let svg =
            figs.add("signal.svg", format!("hand-to-`{reference}` distance of user 1's main1 with the narration and the ground truth"))?;
        let (rec, _) = crate::commands::inspect::load(&main1)?;
        crate::plots::signal::draw(&rec.demonstration, reference, &svg)?;
    }
    stages.push(("demonstrations".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!("demonstrations ({} users × {})", a.users, crate::dataset::DEFAULT_PLANS.join(", ")),
        format!(
            "  {} files in {}: {:.1} min of demonstration, {:.1} MB, {} corrections, {:.0}× real time\n",
            ds.files.len(),
            dir.display(),
            ds.seconds() / 60.0,
            ds.bytes() as f64 / 1e6,
            ds.corrections(),
            ds.seconds() / ds.wall_seconds
        ),
    );

    // The task hierarchy of the default plan, learned from user 1's
    // narration of main1 with a simulated teacher who accepts every
    // suggestion.
    let t = std::time::Instant::now();
    let (main1_catalog, session) = crate::commands::htn::learn_recording(&main1, 1.0, a.seed)?;
    let htn_file = a.out.join("main1.htn.json");
    std::fs::write(&htn_file, session.htn.to_json()).map_err(|e| anyhow::anyhow!("{}: {e}", htn_file.display()))?;
    let tree_svg = a.out.join("main1_htn.svg");
    crate::plots::htn_tree::draw(&session.htn, "main1, learned from user 1's narration (simulated teacher)", false, &tree_svg)?;
    if figures {
        figs.list.push(Figure { caption: "main1's HTN learned from user 1's narration".into(), file: rel(&tree_svg) });
    }
    stages.push(("hierarchy".into(), t.elapsed().as_secs_f64()));
    let mut text = String::new();
    for line in session.htn.outline() {
        writeln!(text, "  {line}")?;
    }
    writeln!(text, "  wrote {} and {}", htn_file.display(), tree_svg.display())?;
    sections.push(
        format!(
            "hierarchy (main1 from {}'s narration, simulated teacher accepting every suggestion: {} suggestions)",
            main1.display(),
            session.stats.suggestions
        ),
        text,
    );

    // Primitive identification from the narration, scored against the
    // ground truth the recordings carry; the report also runs the other
    // three variants (Table II).
    let t = std::time::Instant::now();
    let variant = slhap_learning::identify::Variant::AbcdeDensity;
    let variants = if figures { slhap_learning::identify::Variant::ALL.to_vec() } else { vec![variant] };
    let k = variants.iter().position(|v| *v == variant).unwrap_or(0);
    let (results, id_wall, demo_seconds) = crate::identification::identify_paths(
        std::slice::from_ref(&dir),
        &slhap_learning::identify::IdentifyConfig::default(),
        &variants,
        false,
    )?;
    let table = slhap_learning::identify::table(&crate::identification::evaluations(&results, k));
    let mut text = crate::commands::identify::table_text(&table)?;
    let all_rows = slhap_learning::identify::variant_table(&crate::identification::all_evaluations(&results));
    text.push_str(&crate::commands::identify::baseline_text(&all_rows)?);
    writeln!(
        text,
        "  {:.1} min of demonstration identified in {:.2} s ({:.0}× faster than real time{})",
        demo_seconds / 60.0,
        id_wall,
        demo_seconds / id_wall,
        if figures { ", all four variants" } else { "" }
    )?;
    if figures {
        let rows = all_rows;
        let svg = figs.add("variants.svg", "viable identifications per primitive for the four variants (Table II)".into())?;
        crate::plots::identification::radar(&rows, &svg)?;
        if let Some(r) = results.first() {
            let (id, _) = &r.results[k];
            for truth in &r.truth {
                if let Some(pr) = id.primitive(&truth.primitive) {
                    let svg = figs.add(
                        &format!("motifs_{}.svg", truth.primitive),
                        format!("{} of {}: the enclosing sections and the motif's occurrences", truth.primitive, r.user),
                    )?;
                    let title = format!("{} of {}: {} occurrences, {}", truth.primitive, r.user, pr.plot.sections.len(), variant.name());
                    crate::plots::motifs::draw(pr, Some(truth), &title, &svg)?;
                }
            }
        }
    }
    stages.push(("identification".into(), t.elapsed().as_secs_f64()));
    sections.push(format!("identification (Table I, {}, {} users)", variant.name(), results.len()), text);

    // TSR constraints of the four passage primitives from user 1's
    // identified trajectories, and Table 1 with a few trials.
    let t = std::time::Instant::now();
    let files = crate::identification::mcap_files(std::slice::from_ref(&dir))?;
    let users = crate::identification::load_users(&files)?;
    let user = users.first().ok_or_else(|| anyhow::anyhow!("the dataset has no users"))?;
    let cases =
        crate::primitive_tsr::cases_for_user(user, &crate::primitive_tsr::TSR_PRIMITIVES, crate::primitive_tsr::Source::Identified)?;
    let learned = crate::commands::tsr::learn_cases(&cases)?;
    let (cells, timings) = crate::commands::tsr::table1(
        &cases,
        &learned,
        &slhap_learning::plan::Variant::ALL,
        PIPELINE_TRIALS,
        PIPELINE_TIME_LIMIT,
        None,
        &crate::primitive_tsr::Perturbation::default(),
        progress,
    )?;
    if figures {
        for (case, l) in cases.iter().zip(&learned) {
            let svg = figs.add(
                &format!("tsr_{}.svg", case.call.primitive.name()),
                format!("{}: ratio series, denoised series, staircase and learned boxes", case.call),
            )?;
            crate::plots::tsr::draw(&l.tsr, &case.trajectory, &format!("{}: TSRs learned from {}", case.call, case.source), &svg)?;
        }
    }
    stages.push(("TSR planning".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!("TSR planning (Table 1 from user 1's identified trajectories, {PIPELINE_TRIALS} trials, {PIPELINE_TIME_LIMIT} s limit)"),
        crate::commands::tsr::table1_text(&cells, &timings, "")?,
    );

    // Execution: the youBot executes the nut primitives, Screw and Unscrew
    // with the TSR chains learned above from user 1's identified
    // trajectories, in the default scene and PIPELINE_PERTURBED seeded
    // perturbations.
    let t = std::time::Instant::now();
    let skills = crate::validation::scenario::skills_of(&cases, &learned);
    let runs = crate::commands::validate::execute(&scene, &skills, PIPELINE_PERTURBED + 1, a.seed, progress)?;
    let execution = crate::commands::validate::summarise(&runs);
    // The learned command "add three nuts to the right hub" (taught in the
    // dialogue), executed and recorded as an episode for Foxglove.
    let exec_dir = a.out.join("execution");
    std::fs::create_dir_all(&exec_dir).map_err(|e| anyhow::anyhow!("{}: {e}", exec_dir.display()))?;
    let (taught, catalog) = crate::validation::command::teach_add_three_nuts(&scene)?;
    let episode = exec_dir.join("add_three_nuts.mcap");
    let command = crate::validation::command::run_command(
        &scene,
        &taught,
        &catalog,
        "add three nuts",
        &["right hub".to_string()],
        &skills,
        a.seed,
        Some(&episode),
    )?;
    recordings.push(rel(&episode));
    // The plan main1 as the hierarchy learned above expands it, every primitive with the skills
    // learned above, recorded as an episode too.
    let main1_episode = exec_dir.join("main1.mcap");
    let main1_run =
        crate::validation::command::run_learned_plan(&scene, &session.htn, &main1_catalog, "main1", &skills, a.seed, Some(&main1_episode))?;
    recordings.push(rel(&main1_episode));
    stages.push(("execution".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!(
            "execution (the youBot executes the nut's and the wheel's primitives learned from user 1's identified trajectories in the default scene and {PIPELINE_PERTURBED} perturbed ones, the taught command and the plan main1 from the learned hierarchy)"
        ),
        crate::commands::validate::summary_text(&execution)?
            + &crate::commands::validate::command_text(&command)?
            + &crate::commands::validate::command_text(&main1_run)?,
    );

    // Relevance templates (seed 002): the four move experiments with three
    // fresh demonstrations each, the winning template under both measures;
    // the report also draws the nDCG bars and the template grid.
    let t = std::time::Instant::now();
    let demos = crate::commands::recommend::PIPELINE_DEMOS;
    let relevance = crate::commands::recommend::quick_winners(demos, a.seed)?;
    if figures {
        let bars =
            figs.add("relevance_ndcg.svg", "nDCG@1/@3 of the relevance recommender per experiment and demonstration count".into())?;
        let grid = figs.add("relevance_grid.svg", "the template selected per experiment and demonstration count".into())?;
        let spec = crate::commands::recommend::ExperimentsSpec::new(&crate::commands::recommend::ExperimentArgs {
            draws: 50,
            pool: 12,
            seed: a.seed,
        })?;
        crate::commands::recommend::draw_experiment_plots(&bars, Some(&grid), &spec, progress)?;
    }
    stages.push(("relevance".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!("relevance templates (seed 002 sec. 5.5: four move experiments, {demos} fresh demonstrations each)"),
        crate::commands::recommend::quick_winners_text(&relevance, demos)?,
    );

    if figures {
        // The figures no other stage makes: the simulated teaching study's
        // Fig. 3 and identification against mocap noise.
        let t = std::time::Instant::now();
        let study = crate::commands::study::default_study(a.seed)?;
        let svg = figs.add("study_fig3.svg", "Fig. 3 of the simulated teaching study".into())?;
        crate::plots::study::draw(&study, &svg)?;
        let mut points = Vec::new();
        for kind in REPORT_NOISE {
            points.extend(crate::identification::noise_sweep(kind, kind.default_levels(), a.users, a.seed)?);
        }
        let svg = figs.add(
            "noise.svg",
            format!("viability and boundary error against mocap noise, drift and occlusions ({} users per level)", a.users),
        )?;
        crate::plots::identification::noise_curve(&points, &svg)?;
        let mut text = crate::commands::study::study_text(&study)?;
        text.push_str(&crate::commands::plot::noise_text(&points)?);
        stages.push(("figures".into(), t.elapsed().as_secs_f64()));
        sections.push("figures (the simulated teaching study; identification against mocap noise)".into(), text);
    }

    let mut text = String::new();
    for (name, secs) in &stages {
        writeln!(text, "  {name:<16} {secs:>7.2} s")?;
    }
    writeln!(text, "  {:<16} {:>7.2} s", "total", t_all.elapsed().as_secs_f64())?;
    if !a.json {
        println!();
        println!("stages:");
        print!("{text}");
    }
    sections.list.push(Section { title: "wall time per stage".into(), text });
    let json = serde_json::json!({"initial_state": initial, "dataset": ds, "identification": table, "hierarchy": session.htn, "table1": cells, "relevance": relevance, "tsr_learning_seconds": timings, "execution": execution, "execution_runs": runs, "command": command, "main1": main1_run, "stages": stages, "figures": figs.list});
    Ok(Outcome { sections: sections.list, stages, figures: figs.list, recordings, json })
}

/// The noise kinds the report sweeps (each at `slhap plot noise`'s default levels).
const REPORT_NOISE: [crate::identification::NoiseKind; 3] =
    [crate::identification::NoiseKind::Position, crate::identification::NoiseKind::Drift, crate::identification::NoiseKind::Occlusion];

/// Stage 1: the scene settles and every initial-state predicate is as
/// expected (nuts and tire resting where the file puts them, nothing held,
/// no interpenetration, the robot within its limits); and the settled world.
fn check_initial_state(scene: &slhap_sim::Scene, settle: f64) -> anyhow::Result<(InitialState, World)> {
    let mut world = World::new(scene)?;
    world.step_for(settle.clamp(0.0, 60.0));
    world.check_finite()?;
    let mut checks = Vec::new();
    let mut add = |predicate: String, expected: bool, v: slhap_sim::predicates::Verdict| {
        checks.push(Check { predicate, expected, holds: v.holds, detail: v.detail });
    };
    let table = scene.of_kind(ObjectKind::Table).first().copied();
    let name = |id: ObjectId| scene.get(id).name.clone();
    let studs = scene.of_kind(ObjectKind::Stud);
    let hubs = scene.of_kind(ObjectKind::Hub);
    for nut in scene.of_kind(ObjectKind::Nut) {
        let mut on_stud = false;
        for &s in &studs {
            let v = world.nut_seated(nut, s)?;
            if v.holds {
                on_stud = true;
                add(format!("nut_seated({}, {})", name(nut), name(s)), true, v);
            }
        }
        if let (false, Some(t)) = (on_stud, table) {
            add(format!("resting_on({}, {})", name(nut), name(t)), true, world.resting_on(nut, t)?);
        }
        add(format!("held({})", name(nut)), false, world.held(nut)?);
    }
    for tire in scene.of_kind(ObjectKind::Tire) {
        let mut hung = false;
        for &h in &hubs {
            let v = world.tire_hung(tire, h)?;
            hung |= v.holds;
            let expect = v.holds;
            add(format!("tire_hung({}, {})", name(tire), name(h)), expect, v);
        }
        if let (false, Some(t)) = (hung, table) {
            add(format!("resting_on({}, {})", name(tire), name(t)), true, world.resting_on(tire, t)?);
        }
        add(format!("held({})", name(tire)), false, world.held(tire)?);
    }
    let mut deepest = 0.0f64;
    for (i, o) in scene.objects.iter().enumerate() {
        if o.is_dynamic() {
            let cs = world.collision_scene(ObjectId(i), &Exclusions::default())?;
            if let Some(h) = cs.collision(&world.object_pose(ObjectId(i))) {
                deepest = deepest.max(h.depth);
            }
        }
    }
    let failures = checks.iter().filter(|c| c.holds != c.expected).count();
    let robot = world.youbot().map(|r| {
        let s = r.state();
        serde_json::json!({"base": s.base, "arm": s.arm, "within_limits": r.model.within_limits(&s.arm, 1e-3)})
    });
    let state = InitialState {
        scene: scene.name.clone(),
        objects: scene.objects.len(),
        settled_seconds: world.time(),
        checks,
        failures,
        deepest_interpenetration_m: deepest,
        robot,
    };
    Ok((state, world))
}

fn initial_text(s: &InitialState) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    for c in &s.checks {
        let mark = if c.holds == c.expected { "ok  " } else { "FAIL" };
        writeln!(out, "  {mark} {:<38} {:<5} {}", c.predicate, c.holds, c.detail)?;
    }
    writeln!(out, "  deepest interpenetration of a movable object: {:.3} mm", s.deepest_interpenetration_m * 1e3)?;
    if let Some(r) = &s.robot {
        writeln!(out, "  youBot {r}")?;
    }
    writeln!(out, "  {} of {} checks as expected", s.checks.len() - s.failures, s.checks.len())?;
    Ok(out)
}
