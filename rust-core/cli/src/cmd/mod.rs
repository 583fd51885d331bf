//! One module per subcommand.

pub mod args;
pub mod fuzzy;
pub mod scene_gen;
pub mod sim;

pub use args::CliError;
