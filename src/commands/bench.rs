//! `slhap bench`: physics steps per second of the default scene, idle and with the
//! youBot's arm moving (single thread, median of runs); demonstration generation; and the
//! scene check of many objects beside its all-pairs baseline.

use clap::Subcommand;
use indicatif::{ProgressBar, ProgressStyle};
use slhap_sim::World;
use slhap_sim::robot::CANDLE;

/// Benchmarks.
#[derive(Subcommand)]
pub enum BenchCommand {
    /// Physics steps per second of a scene, idle and with the arm moving.
    Physics {
        /// Scene file or `builtin:<name>` (default: the built-in tire mockup).
        #[arg(long)]
        scene: Option<String>,
        /// Runs per case (the median is reported).
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Simulated seconds per run.
        #[arg(long, default_value_t = 5.0)]
        seconds: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Demonstration generation plus recording, in multiples of real time
    /// on one thread and on every core, and MCAP write throughput.
    Generation {
        /// Users of the dataset (× main1, main2, nut, tire).
        #[arg(long, default_value_t = 9)]
        users: usize,
        /// Seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// `scene check` of a grid of N nuts: the sort-and-sweep overlap check beside the
    /// all-pairs check it replaced, in the same process.
    SceneCheck {
        /// Nuts in the grid.
        #[arg(long, default_value_t = 2000)]
        nuts: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Runs a benchmark.
pub fn run(cmd: BenchCommand) -> anyhow::Result<()> {
    match cmd {
        BenchCommand::Physics { scene, runs, seconds, json } => {
            physics(scene.as_deref(), runs.clamp(1, 50), seconds.clamp(0.1, 120.0), json)
        }
        BenchCommand::Generation { users, seed, json } => generation(users.clamp(1, 100), seed, json),
        BenchCommand::SceneCheck { nuts, json } => scene_check(nuts.clamp(1, 100_000), json),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn physics(scene: Option<&str>, runs: usize, seconds: f64, json: bool) -> anyhow::Result<()> {
    let scene = crate::scene_arg::load_scene(scene)?;
    let bar = ProgressBar::new((2 * runs) as u64).with_style(ProgressStyle::with_template("{msg} {bar:30} {pos}/{len}")?);
    bar.set_message("bench physics");
    let mut results = Vec::new();
    for case in ["idle", "arm moving"] {
        let mut rates = Vec::new();
        for _ in 0..runs {
            let mut w = World::new(&scene)?;
            let moving = case == "arm moving" && w.youbot().is_some();
            if moving {
                w.youbot_mut().map(|r| r.move_arm_to(&CANDLE, 1.0));
                w.step_for(1.0);
            } else {
                w.step_for(1.0);
            }
            let n = (seconds / w.dt()) as u64;
            let t = std::time::Instant::now();
            for k in 0..n {
                if moving && k % 48 == 0 {
                    // A new target every 0.1 s: sinusoids of 0.3–0.7 Hz.
                    let time = w.time();
                    let mut q = CANDLE;
                    for (j, f) in [0.3, 0.4, 0.5, 0.6, 0.7].iter().enumerate() {
                        q[j] += 0.3 * (std::f64::consts::TAU * f * time).sin();
                    }
                    w.youbot_mut().map(|r| r.move_arm_to(&q, 0.1));
                }
                w.step();
            }
            rates.push(n as f64 / t.elapsed().as_secs_f64());
            bar.inc(1);
            w.check_finite()?;
        }
        results.push((case, median(rates.clone()), rates));
    }
    bar.finish_and_clear();
    let dt = World::new(&scene)?.dt();
    if json {
        let v: Vec<_> = results.iter().map(|(c, m, r)| serde_json::json!({"case": c, "median_steps_per_second": m, "runs": r})).collect();
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"scene": scene.name, "dt": dt, "results": v}))?);
    } else {
        println!(
            "physics steps per second, scene `{}`, dt = 1/{:.0} s, single thread, median of {runs} runs of {seconds} s",
            scene.name,
            1.0 / dt
        );
        for (case, m, r) in &results {
            let spread = r.iter().cloned().fold(f64::MAX, f64::min)..=r.iter().cloned().fold(0.0, f64::max);
            println!("  {case:<11} {m:>9.0} steps/s ({:.1}× real time; runs {:.0}–{:.0})", m * dt, spread.start(), spread.end());
        }
        if results.len() == 2 {
            println!("  ratio arm moving / idle: {:.2}", results[1].1 / results[0].1);
        }
    }
    Ok(())
}

fn generation(users: usize, seed: u64, json: bool) -> anyhow::Result<()> {
    use slhap_sim::demonstration::{DemoConfig, demonstrate_as_user};
    let (scene, plans) = slhap_recorder::generate::default_plans()?;
    let dir = std::env::temp_dir().join(format!("slhap-bench-{}", std::process::id()));
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let mut rows = Vec::new();
    for threads in [1, cores] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let bar = crate::progress::Bar::new(!json);
        let ds =
            pool.install(|| slhap_recorder::generate(&scene, &plans, users, seed, &DemoConfig::default(), &dir, None, &|p| bar.report(p)))?;
        drop(bar);
        let _ = std::fs::remove_dir_all(&dir);
        let x = ds.seconds() / ds.wall_seconds;
        rows.push(serde_json::json!({"threads": threads, "demonstration_seconds": ds.seconds(), "wall_seconds": ds.wall_seconds,
            "times_real_time": x, "times_real_time_per_thread": x / threads as f64, "bytes": ds.bytes()}));
    }
    // Write throughput: the same demonstrations written again from memory.
    let demos: Vec<_> = (0..2)
        .flat_map(|u| plans.iter().map(move |p| (u, p)))
        .map(|(u, p)| demonstrate_as_user(&scene, p, seed, u, &DemoConfig::default(), None))
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&dir)?;
    let t = std::time::Instant::now();
    let mut bytes = 0;
    for (i, d) in demos.iter().enumerate() {
        bytes += slhap_recorder::write::write_demonstration(dir.join(format!("{i}.mcap")), d)?.bytes;
    }
    let wall = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    let write = serde_json::json!({"files": demos.len(), "bytes": bytes, "wall_seconds": wall, "mb_per_second": bytes as f64 / 1e6 / wall});
    if json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"generation": rows, "write": write}))?);
        return Ok(());
    }
    println!("generation + recording of {users} users × {}, contact-faithful step (1/480 s):", slhap_sim::task::DEFAULT_PLANS.join(", "));
    for r in &rows {
        println!(
            "  {} thread(s): {:.0} s of demonstration in {:.1} s = {:.0}× real time ({:.0}× per thread)",
            r["threads"],
            r["demonstration_seconds"].as_f64().unwrap_or(0.0),
            r["wall_seconds"].as_f64().unwrap_or(0.0),
            r["times_real_time"].as_f64().unwrap_or(0.0),
            r["times_real_time_per_thread"].as_f64().unwrap_or(0.0)
        );
    }
    if rows.len() == 2 {
        let s = rows[1]["times_real_time"].as_f64().unwrap_or(0.0) / rows[0]["times_real_time"].as_f64().unwrap_or(1.0);
        println!("  speed-up of {cores} threads over 1: {s:.2}");
    }
    println!("MCAP writing: {} files, {:.1} MB in {:.2} s = {:.0} MB/s", demos.len(), bytes as f64 / 1e6, wall, bytes as f64 / 1e6 / wall);
    Ok(())
}

/// A floor and `nuts` nuts 30 mm apart on a square grid, none touching.
fn nut_grid(nuts: usize) -> String {
    let side = (nuts as f64).sqrt().ceil() as usize;
    let mut text = String::from("name = \"nut grid\"\n[[object]]\nname = \"floor\"\nkind = \"floor\"\nsize = [4.0, 4.0]\n");
    for k in 0..nuts {
        let (x, y) = ((k % side) as f64 * 0.03 - 1.5, (k / side) as f64 * 0.03 - 1.5);
        text.push_str(&format!(
            "[[object]]\nname = \"nut {}\"\nkind = \"nut\"\npose = {{ xyz = [{x:.3}, {y:.3}, 0.0] }}\n\
             across_flats = 0.017\nheight = 0.020\nbore = 0.014\nchamfer = 0.001\nmass = 0.005\n",
            k + 1
        ));
    }
    text
}

fn scene_check(nuts: usize, json: bool) -> anyhow::Result<()> {
    use slhap_sim::geometry::collider_parts;
    use slhap_sim::query::penetration_between;
    let text = nut_grid(nuts);
    let t = std::time::Instant::now();
    let scene = slhap_sim::Scene::from_toml(&text, "nut grid", std::path::Path::new("."))?;
    let load = t.elapsed().as_secs_f64();
    // Every 50th nut moved 5 mm from its neighbour, so both checks have overlaps to find.
    let mut scene = scene;
    for k in (2..scene.objects.len()).step_by(50) {
        let mut pose = scene.objects[k - 1].pose;
        pose.translation.vector.x += 0.005;
        scene.objects[k].pose = pose;
    }
    // The baseline: every pair through penetration_between, as the check did before.
    let t = std::time::Instant::now();
    let parts: Vec<_> = scene.objects.iter().map(|o| collider_parts(&o.shape)).collect();
    let mut touching = 0usize;
    for i in 0..parts.len() {
        for j in i + 1..parts.len() {
            if penetration_between(&parts[i], &scene.objects[i].pose, &parts[j], &scene.objects[j].pose) > 0.0 {
                touching += 1;
            }
        }
    }
    let all_pairs = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let placed: Vec<_> = scene.objects.iter().zip(&parts).map(|(o, p)| (p.as_slice(), &o.pose)).collect();
    let swept = slhap_sim::query::penetrating_pairs(&placed).len();
    let sweep = t.elapsed().as_secs_f64();
    anyhow::ensure!(swept == touching, "the sweep found {swept} penetrating pairs, all pairs {touching}");
    if json {
        println!(
            "{}",
            serde_json::json!({"nuts": nuts, "load_seconds": load, "all_pairs_seconds": all_pairs, "sweep_seconds": sweep,
                "speed_up": all_pairs / sweep, "penetrating_pairs": swept})
        );
    } else {
        println!("scene check of {nuts} nuts: load and check {load:.3} s");
        println!(
            "  overlap check: all pairs {all_pairs:.3} s, sort and sweep {sweep:.4} s ({:.0}x); {swept} penetrating pairs found by both",
            all_pairs / sweep
        );
    }
    Ok(())
}
