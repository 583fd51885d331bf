//! One module per subcommand.

pub mod args;
pub mod fuzzy;
pub mod sim;

pub use args::CliError;
