//! `stride planner-eval [--runs N] [--seed S] [--density D] [--no-escape] [--no-tie-break]
//! [--engine FILE.fll] [--json]`: the fuzzy planner alone, driving a point agent through N
//! seeded random scenes of each density; prints success rates and path length ratios.

use stride_core::planner::{evaluate_density, FuzzyPlanner, TrialSettings};
use stride_core::scene::generator::Density;

use super::args::{read_text, Args, CliResult};

const USAGE: &str = "usage: stride planner-eval [--runs N] [--seed S] [--density D] [--engine FILE.fll] \
[--no-escape] [--no-tie-break] [--json]";

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &["--runs", "--seed", "--density", "--engine"],
        &["--json", "--no-escape", "--no-tie-break", "--help"],
    )?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let runs: usize = args.parsed("--runs", 100)?;
    let seed: u64 = args.parsed("--seed", 0)?;
    let densities = match args.value("--density") {
        Some(name) => vec![Density::from_name(name).map_err(|e| super::CliError::Usage(e.to_string()))?],
        None => Density::ALL.to_vec(),
    };
    let mut planner = match args.value("--engine") {
        Some(path) => FuzzyPlanner::new(&read_text(path)?)
            .map_err(|e| super::CliError::Failed(format!("{path}: {e}")))?,
        None => FuzzyPlanner::default(),
    };
    planner.config.disable_escape = args.has("--no-escape");
    planner.config.disable_tie_break = args.has("--no-tie-break");
    let mut report = serde_json::Map::new();
    for density in densities {
        let s = evaluate_density(density, runs, seed, &mut planner, &TrialSettings::default())?;
        if args.has("--json") {
            report.insert(
                density.name().into(),
                serde_json::json!({
                    "runs": s.runs, "reached": s.reached, "success_rate": s.success_rate(),
                    "collisions": s.collisions, "stuck": s.stuck, "timeouts": s.timeouts,
                    "path_length_ratio": s.mean_path_length_ratio, "mean_time_s": s.mean_time_s,
                    "failures": s.failures.iter().map(|(seed, o)| serde_json::json!([seed, o])).collect::<Vec<_>>(),
                }),
            );
        } else {
            crate::out!("{:<15} {s}", density.name());
            if !s.failures.is_empty() {
                crate::out!("                failures (seed, outcome): {:?}", s.failures);
            }
        }
    }
    if args.has("--json") {
        crate::out!("{}", serde_json::Value::Object(report));
    }
    Ok(())
}
