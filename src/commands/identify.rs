//! `slhap identify`: primitive identification over recorded demonstrations,
//! scored against their ground truth: Table I of seed 001, or Table II with
//! `--compare-variants`.

use crate::UsageError;
use crate::args::parse_variant;
use crate::text::identification::variant_rows_text;
use clap::Args;
use slhap_learning::identify::{IdentifyConfig, UserResult, Variant, all_evaluations, evaluations, identify_users, table, variant_table};
use std::path::PathBuf;

/// Arguments of `slhap identify`.
#[derive(Args)]
pub struct IdentifyArgs {
    /// Recordings: MCAP files, or folders of them (grouped by user).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// The variant: abc-length, abcd-length, abcd-density or abcde-density.
    #[arg(long, default_value = "abcde-density")]
    variant: String,
    /// Run the four variants and print Table II.
    #[arg(long)]
    compare_variants: bool,
    /// The seed's algorithm as published (no slhap refinements).
    #[arg(long)]
    as_published: bool,
    /// SAX window lengths of the sweep, in samples (default 30,45,60,80,100,125,150).
    #[arg(long, value_delimiter = ',')]
    windows: Option<Vec<usize>>,
    /// PAA sizes of the sweep (default 3..7).
    #[arg(long, value_delimiter = ',')]
    paa: Option<Vec<usize>>,
    /// Alphabet sizes of the sweep (default 3..7).
    #[arg(long, value_delimiter = ',')]
    alphabet: Option<Vec<usize>>,
    /// How rule occurrences become intervals: common-runs or grammarviz
    /// (default).
    #[arg(long)]
    intervals: Option<String>,
    /// Z-normalisation threshold of SAX (m; default 0.01).
    #[arg(long)]
    threshold: Option<f64>,
    /// Best-ranked candidates per primitive that enter step D (default 200; 0 = all).
    #[arg(long)]
    max_candidates: Option<usize>,
    /// Node budget of step D's branch and bound (default 2000000).
    #[arg(long)]
    node_budget: Option<u64>,
    /// Step D excludes only overlaps, not occurrences out of the narration's order.
    #[arg(long)]
    unordered: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Parses a variant name.
/// Runs `slhap identify`.
pub fn run(a: IdentifyArgs) -> anyhow::Result<()> {
    let mut config = if a.as_published { IdentifyConfig::seed() } else { IdentifyConfig::default() };
    if let Some(w) = &a.windows {
        config.sweep.windows = w.clone();
    }
    if let Some(p) = &a.paa {
        config.sweep.paa_sizes = p.clone();
    }
    if let Some(al) = &a.alphabet {
        config.sweep.alphabet_sizes = al.clone();
    }
    if let Some(t) = a.threshold {
        if !(t.is_finite() && t > 0.0) {
            return Err(UsageError(format!("--threshold {t}: expected a positive number of metres")).into());
        }
        config.sweep.threshold = t;
    }
    if let Some(m) = a.max_candidates {
        config.max_candidates = m;
    }
    if let Some(n) = a.node_budget {
        config.selection.node_budget = n;
    }
    if a.unordered {
        config.keep_order = false;
    }
    match a.intervals.as_deref() {
        None => {}
        Some("grammarviz") => config.sweep.intervals = slhap_learning::identify::rules::IntervalConvention::GrammarViz,
        Some("common-runs") => config.sweep.intervals = slhap_learning::identify::rules::IntervalConvention::CommonRuns,
        Some(other) => return Err(UsageError(format!("--intervals `{other}`: expected common-runs or grammarviz")).into()),
    }
    let variants: Vec<Variant> = if a.compare_variants { Variant::ALL.to_vec() } else { vec![parse_variant(&a.variant)?] };
    let users = slhap_recorder::load_users_at(&a.paths)?;
    let demo_seconds: f64 = users.iter().flat_map(|u| u.demos.iter()).map(|d| d.duration()).sum();
    let t = std::time::Instant::now();
    let results = identify_users(&users, &config, &variants, a.compare_variants)?;
    let wall = t.elapsed().as_secs_f64();
    let unreconciled: Vec<&slhap_learning::identify::Unreconciled> = results.iter().flat_map(|r| &r.unreconciled).collect();
    let methods: Vec<String> = results
        .iter()
        .flat_map(|r| {
            r.results
                .iter()
                .map(|(id, _)| format!("{:?}{}", id.selection.method, if id.selection.proven_optimal { "" } else { " (bounded)" }))
        })
        .collect();
    if a.compare_variants {
        let rows = variant_table(&all_evaluations(&results));
        if a.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({"variants": rows, "unreconciled": unreconciled,
                    "wall_seconds": wall, "demonstration_seconds": demo_seconds}))?
            );
            return Ok(());
        }
        println!("Table II: primitive identification by variant, {} users, with the two baselines", results.len());
        print!("{}", variant_rows_text(&rows)?);
    } else {
        let t = table(&evaluations(&results, 0));
        if a.json {
            let sel: Vec<_> = results
                .iter()
                .map(|r| {
                    let (id, ev) = &r.results[0];
                    serde_json::json!({"user": r.user, "identification": id.primitives.iter().map(|p| serde_json::json!({
                        "primitive": p.primitive, "selected": p.selected, "valid_motifs": p.valid_motifs, "candidates": p.candidates})).collect::<Vec<_>>(), "selection": id.selection, "evaluation": ev})
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({"variant": variants[0].name(), "table": t, "users": sel,
                    "unreconciled": unreconciled, "wall_seconds": wall}))?
            );
            return Ok(());
        }
        println!("Table I: {} on {} users", variants[0].name(), results.len());
        print!("{t}");
    }
    if !unreconciled.is_empty() {
        println!("{} narrations the plans do not confirm were left out:", unreconciled.len());
        for u in &unreconciled {
            println!("  {}", u.message);
        }
    }
    print_queries(&results);
    let mut counts: Vec<(String, usize)> = Vec::new();
    for m in methods {
        match counts.iter_mut().find(|(k, _)| *k == m) {
            Some((_, n)) => *n += 1,
            None => counts.push((m, 1)),
        }
    }
    let summary: Vec<String> = counts.iter().map(|(m, n)| format!("{m} ×{n}")).collect();
    println!("step D search: {}", summary.join(", "));
    println!(
        "{:.1} min of demonstration identified in {:.2} s ({:.2} s per demonstration minute, {:.0}× faster than real time)",
        demo_seconds / 60.0,
        wall,
        wall / (demo_seconds / 60.0),
        demo_seconds / wall
    );
    Ok(())
}

/// Prints the supplemental demonstration queries (seed 001 sec. V) for the
/// first user's main plans: primitives whose occurrences all share their
/// neighbours, and short plans that give them new contexts.
fn print_queries(results: &[UserResult]) {
    let Some(first) = results.first() else { return };
    let plans: Vec<Vec<String>> = first.plans.iter().filter(|p| p.len() > 2).cloned().collect();
    if plans.is_empty() {
        return;
    }
    let q = slhap_learning::identify::propose_queries(&plans);
    let fmt = |b: &slhap_learning::identify::contexts::Boundary| {
        let name = slhap_sim::task::Primitive::parse(&b.primitive).map(|p| p.name()).unwrap_or(&b.primitive);
        format!("{name} {}", format!("{:?}", b.side).to_lowercase())
    };
    if q.unresolved.is_empty() {
        println!("contexts: every primitive of the main plans appears in more than one context");
    } else {
        println!(
            "contexts: in the main plans these boundaries always have the same neighbour: {}",
            q.unresolved.iter().map(fmt).collect::<Vec<_>>().join(", ")
        );
        for p in &q.queries {
            println!(
                "  supplemental demonstration proposed: {} (resolves {})",
                p.plan.join(" → "),
                p.resolves.iter().map(fmt).collect::<Vec<_>>().join(", ")
            );
        }
    }
}
