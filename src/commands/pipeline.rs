//! `slhap pipeline`: the main job on the default scene, stage by stage (see [`crate::pipeline`]).

use crate::args::PipelineArgs;

/// Runs `slhap pipeline`.
pub fn run(a: PipelineArgs) -> anyhow::Result<()> {
    let outcome = crate::pipeline::run_pipeline(&a, false)?;
    if a.common.json {
        println!("{}", serde_json::to_string_pretty(&outcome.json)?);
    }
    Ok(())
}
