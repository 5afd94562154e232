//! `slhap inspect FILE`: what a recording holds — topics and counts,
//! duration, plan, user, and the narration transcript with times. A cut
//! file is recovered and what was lost is reported.

use clap::Args;
use std::path::PathBuf;

/// Arguments of `slhap inspect`.
#[derive(Args)]
pub struct InspectArgs {
    /// The MCAP file.
    file: PathBuf,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `slhap inspect`.
pub fn run(a: InspectArgs) -> anyhow::Result<()> {
    let (rec, note) = crate::args::load_recording(&a.file)?;
    let d = &rec.demonstration;
    if a.json {
        let transcript: Vec<_> = d
            .narration
            .iter()
            .map(|u| serde_json::json!({"onset": u.onset, "duration": u.duration, "utterance": u.text, "primitive": u.call.primitive.name(), "target": u.call.target, "reference": u.call.reference}))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "file": a.file, "kind": d.meta.kind, "plan": d.meta.plan, "user": d.meta.user, "seed": d.meta.seed,
                "scene": d.meta.scene, "duration": d.duration(), "status": rec.status, "counts": rec.counts,
                "frames": d.frame_names, "transcript": transcript, "ground_truth": d.ground_truth, "recovered": note,
            }))?
        );
        return Ok(());
    }
    println!("{}", a.file.display());
    if let Some(n) = &note {
        println!("  damaged: {n}");
    }
    println!(
        "  kind {:?}, plan {}, user {}, seed {}, scene {}, generator {}",
        d.meta.kind, d.meta.plan, d.meta.user, d.meta.seed, d.meta.scene, d.meta.generator
    );
    println!("  status {:?}, duration {:.2} s, {} tracked frames", rec.status, d.duration(), d.frame_names.len());
    let c = rec.counts;
    println!("  topics:");
    for (topic, n) in [
        ("/tf", c.frames),
        ("/scene", 1),
        ("/narration", c.utterances),
        ("/narration/log", c.utterances),
        ("/ground_truth/primitives", c.spans),
        ("/youbot/joint_states", c.joint_states),
        ("/snapshots", c.snapshots),
    ] {
        println!("    {topic:<26} {n:>7}");
    }
    if !d.narration.is_empty() {
        println!("  transcript:");
        for (i, u) in d.narration.iter().enumerate() {
            let gt = d
                .ground_truth
                .iter()
                .find(|g| g.call == u.call && g.index >= i.saturating_sub(0))
                .map(|g| format!("core {:7.2}–{:7.2} s", g.start, g.end))
                .unwrap_or_default();
            println!("    {:>2}. {:7.2} s  (+{:.2} s)  {:<46} {}", i + 1, u.onset, u.duration, u.text, gt);
        }
    }
    let mistakes: Vec<String> = d
        .ground_truth
        .iter()
        .filter_map(|g| match &g.narration {
            slhap_sim::demonstration::NarrationTruth::Spoken => None,
            slhap_sim::demonstration::NarrationTruth::Skipped => Some(format!("step {} ({}) not narrated", g.index + 1, g.call)),
            slhap_sim::demonstration::NarrationTruth::WrongReference { said } => {
                Some(format!("step {} ({}) narrated with `{said}`", g.index + 1, g.call))
            }
        })
        .collect();
    if !mistakes.is_empty() {
        println!("  narration mistakes (ground truth): {}", mistakes.join("; "));
    }
    if !d.snapshots.is_empty() {
        println!("  snapshots: {} ({} features each)", d.snapshots.len(), d.snapshots[0].features.len());
    }
    Ok(())
}
