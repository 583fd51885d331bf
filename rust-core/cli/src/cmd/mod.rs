//! One module per subcommand.

pub mod args;
pub mod assets;
pub mod bench;
pub mod bench_sim;
pub mod crowd_bench;
pub mod defaults;
pub mod eval_policy;
pub mod experiment;
pub mod fuzzy;
pub mod motion;
pub mod perception_bench;
pub mod planner_eval;
pub mod plot_curve;
pub mod scene_gen;
pub mod sim;
pub mod sources;
pub mod train;
pub mod train_pure_rl;

pub use args::CliError;
