//! `stride bench sim|perception`: the measured benchmarks of the simulation.

use super::args::{CliError, CliResult};

const USAGE: &str = "\
usage: stride bench sim [--agents N] [--obstacles M] [--steps S] [--seed X] [--feet on|off|both] [--rounds R] [--json]
       stride bench perception [--agents N] [--obstacles M] [--steps S] [--range R] [--no-sightings] [--json]

sim         the crowd benchmark: N agents of the default character among M obstacles, S steps of
            the full simulation per round; nanoseconds per agent-step (median of the rounds)
perception  one agent's perception and fuzzy decision alone (also `stride perception-bench`)";

pub fn run(args: &[String]) -> CliResult {
    let Some((sub, rest)) = args.split_first() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    match sub.as_str() {
        "sim" => super::bench_sim::run(rest),
        "perception" => super::perception_bench::run(rest),
        "--help" | "-h" | "help" => {
            crate::out!("{USAGE}");
            Ok(())
        }
        other => Err(CliError::Usage(format!(
            "unknown bench subcommand '{other}'\n\n{USAGE}"
        ))),
    }
}
