//! One module per subcommand.

pub mod args;
pub mod motion;
pub mod sim;

pub use args::CliError;
