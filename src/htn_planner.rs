//! The bridge to an HTN planner: `slhap htn plan` runs `python -m slhap.htn_plan` (the
//! `slhap` Python package, with unified-planning and its Aries engine) on an exported
//! domain and problem and reads back the plan it prints as JSON.

use anyhow::Context;
use serde::Deserialize;
use std::path::Path;
use std::process::Command;

/// What the planner returned.
#[derive(Debug, Deserialize)]
pub struct Solved {
    /// unified-planning's status, e.g. `SOLVED_SATISFICING`.
    pub status: String,
    /// The planner's wall time (s).
    pub seconds: f64,
    /// The plan's steps: HDDL action names and their arguments.
    pub plan: Vec<(String, Vec<String>)>,
}

/// The JSON `slhap.htn_plan --json` prints.
#[derive(Deserialize)]
struct Printed {
    status: String,
    seconds: f64,
    plan: Option<Vec<Vec<String>>>,
}

/// Solves `domain` and `problem` with `planner` within `timeout` seconds through `python`.
pub fn solve(python: &Path, planner: &str, domain: &Path, problem: &Path, timeout: f64) -> anyhow::Result<Solved> {
    let mut cmd = Command::new(python);
    cmd.args(["-m", "slhap.htn_plan"])
        .arg(domain)
        .arg(problem)
        .args(["--planner", planner, "--timeout"])
        .arg(timeout.to_string())
        .arg("--json");
    let shown = format!("{} -m slhap.htn_plan {} {} --planner {planner}", python.display(), domain.display(), problem.display());
    let out = cmd.output().with_context(|| format!("--python {}: cannot run it (expected a Python interpreter)", python.display()))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stderr = stderr.trim();
    if crate::python_bridge::lacks_slhap(stderr) {
        anyhow::bail!(
            "`{shown}`: --python {} has no `slhap` package (install it: pip install ./env_py unified-planning up-aries)",
            python.display()
        );
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let printed: Option<Printed> = serde_json::from_str(text.trim()).ok();
    match printed {
        Some(Printed { status, seconds, plan: Some(steps) }) => {
            let mut plan = Vec::with_capacity(steps.len());
            for (i, step) in steps.into_iter().enumerate() {
                let mut it = step.into_iter();
                let action = it.next().with_context(|| format!("`{shown}`: plan step {} is empty", i + 1))?;
                plan.push((action, it.collect()));
            }
            Ok(Solved { status, seconds, plan })
        }
        Some(Printed { status, seconds, plan: None }) => {
            anyhow::bail!("`{shown}`: {planner} found no plan ({status} after {seconds:.1} s of {timeout} s)")
        }
        None => anyhow::bail!("`{shown}` failed ({}): {}", out.status, if stderr.is_empty() { text.trim() } else { stderr }),
    }
}
