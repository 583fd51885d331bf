//! `stride scene-gen DENSITY [--seed S] [-o FILE]`: a seeded random scene of the paper's
//! environments (sparse, semi-cluttered, cluttered) as scene JSON v1.

use stride_core::scene::generator::{generate, Density};

use super::args::{Args, CliError, CliResult};

const USAGE: &str = "usage: stride scene-gen sparse|semi-cluttered|cluttered [--seed S] [-o FILE]";

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(args, &["--seed", "-o"], &["--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let [density] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let density = Density::from_name(density).map_err(|e| CliError::Usage(e.to_string()))?;
    let seed: u64 = args.parsed("--seed", 0)?;
    let text = generate(density, seed).to_json_pretty() + "\n";
    match args.value("-o") {
        Some(path) => {
            std::fs::write(path, text).map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?
        }
        None => print!("{text}"),
    }
    Ok(())
}
