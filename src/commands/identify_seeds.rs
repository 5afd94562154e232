//! `slhap identify-seeds`: Table II on freshly generated datasets of several
//! seeds, per seed and pooled (issue 14: figures come from seeds other than
//! the ones the defaults were chosen on; see learning/README.md).

use crate::UsageError;
use crate::args::NoiseArgs;
use crate::text::identification::variant_rows_text;
use clap::Args;
use slhap_learning::identify::{
    IdentifyConfig, Method, Variant, VariantRow, all_evaluations, demonstrate_default, identify_users, variant_table,
};
use slhap_sim::demonstration::DemoConfig;

/// Arguments of `slhap identify-seeds`.
#[derive(Args)]
pub struct IdentifySeedsArgs {
    /// Dataset seeds (held out: the defaults were chosen on seeds 1 and 2).
    #[arg(long, value_delimiter = ',', default_values_t = [101u64, 102, 103, 104, 105])]
    seeds: Vec<u64>,
    /// Users per dataset (each demonstrates main1, main2, nut and tire).
    #[arg(long, default_value_t = 9)]
    users: usize,
    #[command(flatten)]
    noise: NoiseArgs,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Table II of one seed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SeedTable {
    /// The dataset seed.
    pub seed: u64,
    /// Every method's row.
    pub rows: Vec<VariantRow>,
    /// Narrations left out as unreconciled with the plans.
    pub unreconciled: usize,
}

fn row(rows: &[VariantRow], m: Method) -> Option<&VariantRow> {
    rows.iter().find(|r| r.method == m)
}

/// Runs `slhap identify-seeds`.
pub fn run(a: IdentifySeedsArgs) -> anyhow::Result<()> {
    if a.seeds.is_empty() {
        return Err(UsageError("--seeds: expected at least one seed".into()).into());
    }
    if a.users == 0 || a.users > 100 {
        return Err(UsageError(format!("--users {}: expected 1 to 100", a.users)).into());
    }
    let config = DemoConfig { noise: a.noise.params()?, ..DemoConfig::default() };
    let mut tables = Vec::new();
    let mut pooled = Vec::new();
    for &seed in &a.seeds {
        let bar = crate::progress::Bar::new(!a.json);
        let users = demonstrate_default(a.users, seed, &config, &|p| bar.report(p))?;
        drop(bar);
        let results = identify_users(&users, &IdentifyConfig::default(), &Variant::ALL, true)?;
        let evals = all_evaluations(&results);
        tables.push(SeedTable { seed, rows: variant_table(&evals), unreconciled: results.iter().map(|r| r.unreconciled.len()).sum() });
        pooled.extend(evals);
    }
    let pooled = variant_table(&pooled);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"seeds": tables, "pooled": pooled, "users": a.users}))?);
        return Ok(());
    }
    println!("Table II on {} held-out seeds, {} users each (main1, main2, nut, tire)", a.seeds.len(), a.users);
    for t in &tables {
        println!(
            "\nseed {}{}",
            t.seed,
            if t.unreconciled > 0 { format!(" ({} narrations left out)", t.unreconciled) } else { String::new() }
        );
        print!("{}", variant_rows_text(&t.rows)?);
    }
    println!("\npooled");
    print!("{}", variant_rows_text(&pooled)?);
    let e = Method::Variant(Variant::AbcdeDensity);
    println!("\n{:<6} {:>15} {:>8} {:>15} {:>8} {:>7}", "seed", "abcde viable", "error", "narr.-only", "error", "ratio");
    let mut lines: Vec<(String, &[VariantRow])> = tables.iter().map(|t| (t.seed.to_string(), &t.rows[..])).collect();
    lines.push(("pooled".into(), &pooled[..]));
    for (name, rows) in lines {
        if let (Some(x), Some(n)) = (row(rows, e), row(rows, Method::NarrationOnly)) {
            println!(
                "{name:<6} {:>6.1} % ({:>2}/{:>2}) {:>8.3} {:>14.1} % {:>8.3} {:>7.2}",
                100.0 * x.all.viable_fraction(),
                x.all.viable,
                x.all.total,
                x.all.error_mean,
                100.0 * n.all.viable_fraction(),
                n.all.error_mean,
                if n.all.error_mean > 0.0 { x.all.error_mean / n.all.error_mean } else { f64::NAN }
            );
        }
    }
    Ok(())
}
