//! One module per subcommand.

pub mod args;
pub mod assets;
pub mod sim;

pub use args::CliError;
