//! The pipeline, the main job, in timed stages (`slhap pipeline` prints it, `slhap report`
//! makes a page of it): check the default
//! scene's initial state, then generate and record the default dataset
//! (nine users × main1, main2, nut, tire), learn the HTN, identify the
//! primitives, learn their TSRs and plan with them (Table 1), execute the
//! nut primitives with the youBot, and pick the move templates.

use crate::args::PipelineArgs;
use slhap_execute::skill::{HANDLED_ONLY, Source, TSR_PRIMITIVES, learn_cases};
use slhap_learning::identify::{IdentifyConfig, Variant, all_evaluations, evaluations, identify_users, table, variant_table};
use slhap_sim::demonstration::{DemoConfig, NoiseKind};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Trials per cell of the pipeline's Table 1 (`slhap plan-bench` runs 50).
const PIPELINE_TRIALS: usize = 5;
/// Time limit per trial of the pipeline's Table 1 (s).
const PIPELINE_TIME_LIMIT: f64 = 2.0;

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

/// Runs the pipeline's stages; with `figures`, also draws every figure of the
/// earlier commands into `a.out/figures` (a few more stages: the Table II
/// variants, the study, the noise sweep).
pub fn run_pipeline(a: &PipelineArgs, figures: bool) -> anyhow::Result<Outcome> {
    let t_all = std::time::Instant::now();
    let mut stages: Vec<(String, f64)> = Vec::new();
    let (seed, json) = (a.common.seed, a.common.json);
    let mut sections = Sections { list: Vec::new(), echo: !json };
    let mut figs = Figures { out: a.out.clone(), list: Vec::new() };
    let mut recordings: Vec<PathBuf> = Vec::new();
    let progress = !json;
    crate::args::at_most_runs("--perturb", a.perturb)?;
    let scene = crate::scene_arg::load_scene(a.scene.as_deref())?;
    let rel = |p: &Path| p.strip_prefix(&a.out).unwrap_or(p).to_path_buf();

    let t = std::time::Instant::now();
    let (initial, settled) = slhap_execute::initial_state::check_initial_state(&scene, a.settle)?;
    if figures {
        let png = figs.add("scene.png", format!("the scene `{}` after {:.1} s of physics (CPU ray caster)", scene.name, a.settle))?;
        let frame = slhap_sim::render::render(&settled, &slhap_sim::render::Camera::default());
        crate::output::write_file("the pipeline's frame", &png, frame.image.encode_png()?)?;
    }
    stages.push(("initial state".into(), t.elapsed().as_secs_f64()));
    if !json {
        println!("slhap pipeline — scene `{}` ({} objects)", initial.scene, initial.objects);
    }
    sections.push(
        format!("initial state (settled {:.2} s of physics; {} predicates)", initial.settled_seconds, initial.checks.len()),
        crate::text::initial::initial_text(&initial)?,
    );
    if initial.failures > 0 {
        anyhow::bail!("{} initial-state checks failed", initial.failures);
    }

    let t = std::time::Instant::now();
    let (_, plans) = slhap_recorder::generate::default_plans()?;
    let dir = a.out.join("dataset");
    let bar = crate::progress::Bar::new(progress);
    let stop = crate::interrupt::flag();
    let ds = slhap_recorder::generate(&scene, &plans, a.users, seed, &DemoConfig::default(), &dir, Some(&stop), &|p| bar.report(p))?;
    drop(bar);
    recordings.extend(ds.files.iter().map(|f| rel(&f.path)));
    // The dataset is read from disk once, as a user of the files would read it; every later
    // stage learns from what was read.
    let users = slhap_recorder::load_users_at(std::slice::from_ref(&dir))?;
    let user = users.first().ok_or_else(|| anyhow::anyhow!("the dataset has no users"))?;
    let main1 = dir.join("main1_user1.mcap");
    let main1_label = main1.display().to_string();
    let main1_demo = user
        .demos
        .iter()
        .zip(&user.labels)
        .find(|(_, l)| **l == main1_label)
        .map(|(d, _)| d)
        .ok_or_else(|| anyhow::anyhow!("{main1_label}: not among the recordings read"))?;
    if figures {
        let reference = "left hub stud 1";
        let svg =
            figs.add("signal.svg", format!("hand-to-`{reference}` distance of user 1's main1 with the narration and the ground truth"))?;
        crate::plots::signal::draw(main1_demo, reference, &svg)?;
    }
    stages.push(("demonstrations".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!("demonstrations ({} users × {})", a.users, slhap_sim::task::DEFAULT_PLANS.join(", ")),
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
    let (main1_catalog, session) = slhap_learning::hierarchy::learn_narrated(main1_demo, &main1_label, 1.0, seed)?;
    let htn_file = a.out.join("main1.htn.json");
    crate::output::write_file("the pipeline's HTN", &htn_file, session.htn.to_json())?;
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
    let variant = Variant::AbcdeDensity;
    let variants = if figures { Variant::ALL.to_vec() } else { vec![variant] };
    let k = variants.iter().position(|v| *v == variant).unwrap_or(0);
    let demo_seconds: f64 = users.iter().flat_map(|u| u.demos.iter()).map(|d| d.duration()).sum();
    let results = identify_users(&users, &IdentifyConfig::default(), &variants, false)?;
    let id_wall = t.elapsed().as_secs_f64();
    let table = table(&evaluations(&results, k));
    let mut text = table.to_string();
    let all_rows = variant_table(&all_evaluations(&results));
    text.push_str(&crate::text::identification::baseline_text(&all_rows)?);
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
    // One identification: the passage primitives' occurrences (the first of each is what its
    // TSR chain is learned from) and the pick-ups' and put-downs'.
    let handled: Vec<_> = TSR_PRIMITIVES.iter().chain(&HANDLED_ONLY).copied().collect();
    let occurrences = slhap_execute::skill::occurrences(user, &handled, Source::Identified)?;
    let cases: Vec<_> = occurrences[..TSR_PRIMITIVES.len()].iter().map(|o| o[0].clone()).collect();
    let learned = learn_cases(&cases)?;
    let bar = crate::progress::Bar::new(progress);
    let (cells, timings) = slhap_execute::table1::table1(
        &cases,
        &learned,
        &slhap_learning::plan::Variant::ALL,
        slhap_execute::planning::Step::default(),
        PIPELINE_TRIALS,
        PIPELINE_TIME_LIMIT,
        None,
        &slhap_execute::feasibility::Perturbation::default(),
        &|p| bar.report(p),
    )?;
    drop(bar);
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
        crate::text::planning::table1_text(&cells, &timings, "")?,
    );

    // Execution: the youBot executes the nut primitives, Screw and Unscrew
    // with the TSR chains learned above from user 1's identified
    // trajectories, in the default scene and `--perturb` seeded perturbations.
    let t = std::time::Instant::now();
    // Pick-ups and put-downs are learned from their identified occurrences (the hand's
    // approach, the lift, the descent, the release and the retreat).
    let skills = slhap_execute::scenario::skills_of(&occurrences, &learned)?;
    let bar = crate::progress::Bar::new(progress);
    let perception = slhap_sim::perception::PerceptionParams::default();
    let runs =
        slhap_execute::validate::run_scenes(&scene, &skills, &(0..=a.perturb).collect::<Vec<_>>(), seed, &perception, &|p| bar.report(p))?;
    drop(bar);
    let execution = slhap_execute::validate::summarise(&runs);
    // The learned command "add three nuts to the right hub" (taught in the
    // dialogue), executed and recorded as an episode for Foxglove.
    let exec_dir = a.out.join("execution");
    std::fs::create_dir_all(&exec_dir).map_err(|e| anyhow::anyhow!("{}: {e}", exec_dir.display()))?;
    let (taught, catalog) = slhap_execute::tasks::teach_add_three_nuts(&scene)?;
    let episode = exec_dir.join("add_three_nuts.mcap");
    let command = slhap_execute::tasks::run_command(
        &scene,
        &taught,
        &catalog,
        "add three nuts",
        &["right hub".to_string()],
        &skills,
        &slhap_execute::tasks::RunOptions { seed, perception, record: Some(&episode) },
    )?;
    recordings.push(rel(&episode));
    // The plan main1 as the hierarchy learned above expands it, every primitive with the skills
    // learned above, recorded as an episode too.
    let main1_episode = exec_dir.join("main1.mcap");
    let main1_run = slhap_execute::tasks::run_learned_plan(
        &scene,
        &session.htn,
        &main1_catalog,
        "main1",
        &skills,
        &slhap_execute::tasks::RunOptions { seed, perception, record: Some(&main1_episode) },
    )?;
    recordings.push(rel(&main1_episode));
    stages.push(("execution".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!(
            "execution (the youBot executes the nut's and the wheel's primitives learned from user 1's identified trajectories in the default scene and {} perturbed ones, the taught command and the plan main1 from the learned hierarchy)",
            a.perturb
        ),
        crate::text::validation::summary_text(&execution)?
            + &crate::text::validation::command_text(&command)?
            + &crate::text::validation::command_text(&main1_run)?,
    );

    // Relevance templates (seed 002): the four move experiments with three
    // fresh demonstrations each, the winning template under both measures;
    // the report also draws the nDCG bars and the template grid.
    let t = std::time::Instant::now();
    let demos = PIPELINE_DEMOS;
    let (kb, labels) = crate::args::load_kb_and_labels(None, None)?;
    let relevance = slhap_execute::experiments::quick_winners(&kb, &labels, demos, seed)?;
    if figures {
        let bars =
            figs.add("relevance_ndcg.svg", "nDCG@1/@3 of the relevance recommender per experiment and demonstration count".into())?;
        let grid = figs.add("relevance_grid.svg", "the template selected per experiment and demonstration count".into())?;
        let spec = slhap_execute::experiments::ExperimentsSpec::new(12, 50, seed)?;
        crate::plots::relevance::draw_experiment_plots(&bars, Some(&grid), &spec, progress)?;
    }
    stages.push(("relevance".into(), t.elapsed().as_secs_f64()));
    sections.push(
        format!("relevance templates (seed 002 sec. 5.5: four move experiments, {demos} fresh demonstrations each)"),
        crate::text::relevance::quick_winners_text(&relevance, demos)?,
    );

    if figures {
        // The figures no other stage makes: the simulated teaching study's
        // Fig. 3 and identification against mocap noise.
        let t = std::time::Instant::now();
        use slhap_learning::hierarchy::study::{StudyConfig, run_study};
        let config = StudyConfig { teachers: 32, no_suggestions: 15, seed, ..StudyConfig::default() };
        let study = run_study(&slhap_learning::hierarchy::TireRotation::four_hub_car(), &config)?;
        let svg = figs.add("study_fig3.svg", "Fig. 3 of the simulated teaching study".into())?;
        crate::plots::study::draw(&study, &svg)?;
        let mut points = Vec::new();
        for kind in REPORT_NOISE {
            let bar = crate::progress::Bar::new(progress);
            points.extend(slhap_learning::identify::noise_sweep(kind, kind.default_levels(), a.users, seed, &|p| bar.report(p))?);
        }
        let svg = figs.add(
            "noise.svg",
            format!("viability and boundary error against mocap noise, drift and occlusions ({} users per level)", a.users),
        )?;
        crate::plots::identification::noise_curve(&points, &svg)?;
        let mut text = crate::text::study::study_text(&study)?;
        text.push_str(&crate::text::identification::noise_text(&points)?);
        stages.push(("figures".into(), t.elapsed().as_secs_f64()));
        sections.push("figures (the simulated teaching study; identification against mocap noise)".into(), text);
    }

    let mut text = String::new();
    for (name, secs) in &stages {
        writeln!(text, "  {name:<16} {secs:>7.2} s")?;
    }
    writeln!(text, "  {:<16} {:>7.2} s", "total", t_all.elapsed().as_secs_f64())?;
    if !json {
        println!();
        println!("stages:");
        print!("{text}");
    }
    sections.list.push(Section { title: "wall time per stage".into(), text });
    let json = serde_json::json!({"initial_state": initial, "dataset": ds, "identification": table, "hierarchy": session.htn, "table1": cells, "relevance": relevance, "tsr_learning_seconds": timings, "execution": execution, "execution_runs": runs, "command": command, "main1": main1_run, "stages": stages, "figures": figs.list});
    Ok(Outcome { sections: sections.list, stages, figures: figs.list, recordings, json })
}

/// The noise kinds the report sweeps (each at `slhap plot noise`'s default levels).
const REPORT_NOISE: [NoiseKind; 3] = [NoiseKind::Position, NoiseKind::Drift, NoiseKind::Occlusion];
/// Demonstrations per experiment in the relevance stage (the seed's "three demonstrations").
const PIPELINE_DEMOS: usize = 3;
