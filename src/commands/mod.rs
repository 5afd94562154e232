//! One module per subcommand.

pub mod bench;
pub mod export;
pub mod generate;
pub mod htn;
pub mod identify;
pub mod identify_seeds;
pub mod import;
pub mod inspect;
pub mod pipeline;
pub mod plot;
pub mod recommend;
pub mod recommend_draws;
pub mod render;
pub mod report;
pub mod scene;
pub mod sim;
pub mod study;
pub mod teach;
pub mod tsr;
pub mod validate;
