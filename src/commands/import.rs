//! `slhap import-snapshots INITIAL.json FINAL.json --out moves.mcap`: the
//! original teleoperation recorder's start/end snapshots into the slhap
//! layout. Every missing or null value is reported.

use clap::Args;
use std::path::PathBuf;

/// Arguments of `slhap import-snapshots`.
#[derive(Args)]
pub struct ImportArgs {
    /// The initial-states JSON file (a list, one object per demonstration).
    initial: PathBuf,
    /// The final-states JSON file.
    final_states: PathBuf,
    /// Output MCAP file.
    #[arg(long)]
    out: PathBuf,
    /// The scene the snapshots were taken in (file or `builtin:<name>`), to
    /// attach to the recording; the original files do not say.
    #[arg(long)]
    scene: Option<String>,
}

/// Runs `slhap import-snapshots`.
pub fn run(a: ImportArgs) -> anyhow::Result<()> {
    let (mut demo, report) = slhap_recorder::snapshot_import::import_snapshot_files(&a.initial, &a.final_states)
        .map_err(|e| crate::UsageError(e.to_string()))?;
    if let Some(s) = &a.scene {
        let scene = crate::scene_arg::load_scene(Some(s))?;
        demo.meta.scene = scene.name.clone();
        demo.scene_file = (format!("{}.toml", scene.name), scene.text.clone());
        demo.urdf_file = scene.robot.as_ref().map(|r| (r.urdf_file.clone(), r.urdf_text.clone()));
        demo.visuals = slhap_sim::demonstration::scene_visuals(&scene);
    }
    let stats = slhap_recorder::write::write_demonstration(&a.out, &demo)?;
    let n = demo.snapshots.len() / 2;
    println!("wrote {}: {n} demonstrations, {} snapshots, {} bytes", a.out.display(), demo.snapshots.len(), stats.bytes);
    println!("frames: {}", if report.frames.is_empty() { "none".to_string() } else { report.frames.join(", ") });
    if !report.labels.is_empty() {
        println!("kept as labels (not numbers): {}", report.labels.join(", "));
    }
    if !report.unrecognised.is_empty() {
        println!("other numeric features (kept as they are): {}", report.unrecognised.join(", "));
    }
    if report.missing.is_empty() {
        println!("no missing values");
    } else {
        // Per feature: how many snapshots lack it, and where.
        let mut by_feature: std::collections::BTreeMap<&str, Vec<String>> = std::collections::BTreeMap::new();
        for m in &report.missing {
            by_feature.entry(m.feature.as_str()).or_default().push(format!("{} {:?}", m.demo, m.phase).to_lowercase());
        }
        println!(
            "{} missing values in {} features (kept as missing in the snapshots; demonstrations numbered from 0, their place in the lists):",
            report.missing.len(),
            by_feature.len()
        );
        for (feature, at) in &by_feature {
            let shown: Vec<&str> = at.iter().take(6).map(String::as_str).collect();
            let more = if at.len() > 6 { format!(", and {} more", at.len() - 6) } else { String::new() };
            println!("  {feature}: {} of {} snapshots (demonstration {}{more})", at.len(), demo.snapshots.len(), shown.join(", "));
        }
    }
    // What the move knowledge base can use: each role's frame, found or not.
    let kb = slhap_learning::relevance::KnowledgeBase::move_default()?;
    let roles = kb.roles_named_like_frames(&Default::default(), report.frames.iter().map(String::as_str));
    for r in &kb.roles {
        let line = match kb.resolve_role(&r.name, &roles, "") {
            Ok(f) if report.frames.contains(&f) => format!("recorded as `{f}`"),
            Ok(f) => format!("`{f}` is not recorded: give --role {}=FRAME to recommend", r.name),
            Err(_) => format!("no frame named `{}`: give --role {}=FRAME to recommend", r.name, r.name),
        };
        println!("knowledge-base role {}: {line}", r.name);
    }
    Ok(())
}
