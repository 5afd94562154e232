//! How identification degrades with each kind of recording imperfection: the default dataset
//! generated in memory at each level of one kind (the others at their defaults), identified
//! with ABCDE-density and scored beside the narration-only baseline on the same data.

use super::{IdentifyConfig, IdentifyError, Variant, identify_users, table};
use rayon::prelude::*;
use slhap_sim::Scene;
use slhap_sim::demonstration::{DemoConfig, NoiseKind, UserRecordings, demonstrate_as_user, user_name};
use slhap_sim::progress::{Counter, ProgressFn};
use slhap_sim::task::Plan;

/// One noise level's result.
#[derive(Debug, Clone, serde::Serialize)]
pub struct NoisePoint {
    /// What was varied.
    pub kind: NoiseKind,
    /// Its level (in the kind's unit).
    pub level: f64,
    /// ABCDE-density's viable fraction (0–1).
    pub viable: f64,
    /// ABCDE-density's mean boundary error.
    pub error: f64,
    /// The narration-only baseline's viable fraction on the same data.
    pub narration_only_viable: f64,
    /// The narration-only baseline's mean boundary error.
    pub narration_only_error: f64,
    /// Narrations left out as unreconciled with the plan.
    pub unreconciled: usize,
}

/// The default dataset (`users` × main1, main2, nut, tire on the default scene, seeded as
/// `slhap generate` seeds it) demonstrated in memory, grouped by user.
pub fn demonstrate_default(
    users: usize,
    seed: u64,
    config: &DemoConfig,
    progress: ProgressFn,
) -> Result<Vec<UserRecordings>, IdentifyError> {
    let setup = |problem: String| IdentifyError::User { user: "(dataset)".into(), problem };
    let scene = Scene::default_scene().map_err(|e| setup(e.to_string()))?;
    let plans = Plan::default_plans().map_err(|e| setup(e.to_string()))?;
    let counter = Counter::new("demonstrating", users * plans.len(), progress);
    (0..users)
        .into_par_iter()
        .map(|u| {
            let name = user_name(u);
            let mut demos = Vec::new();
            let mut labels = Vec::new();
            for plan in &plans {
                let d = demonstrate_as_user(&scene, plan, seed, u, config, None)
                    .map_err(|e| IdentifyError::User { user: name.clone(), problem: format!("{}: {e}", plan.name) })?;
                demos.push(d);
                labels.push(format!("{} by {name}", plan.name));
                counter.inc();
            }
            Ok(UserRecordings { user: name, demos, labels })
        })
        .collect()
}

/// Demonstrates the default dataset at each level of `kind` and scores ABCDE-density and the
/// narration-only baseline on it.
pub fn noise_sweep(
    kind: NoiseKind,
    levels: &[f64],
    users: usize,
    seed: u64,
    progress: ProgressFn,
) -> Result<Vec<NoisePoint>, IdentifyError> {
    let mut points = Vec::new();
    for &level in levels {
        let noise = kind.params(level).map_err(|e| IdentifyError::Config { field: "noise level".into(), expected: e.to_string() })?;
        let data = demonstrate_default(users, seed, &DemoConfig { noise, ..DemoConfig::default() }, progress)?;
        let results = identify_users(&data, &IdentifyConfig::default(), &[Variant::AbcdeDensity], false)?;
        let t = table(&super::evaluations(&results, 0));
        let baseline = table(&results.iter().flat_map(|r| r.baselines.first().cloned()).collect::<Vec<_>>());
        points.push(NoisePoint {
            kind,
            level,
            viable: t.all.viable_fraction(),
            error: t.all.error_mean,
            narration_only_viable: baseline.all.viable_fraction(),
            narration_only_error: baseline.all.error_mean,
            unreconciled: results.iter().map(|r| r.unreconciled.len()).sum(),
        });
    }
    Ok(points)
}
