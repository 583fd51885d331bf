//! `stride eval-policy DB.json POLICY.json [--json] [--sequences N]`
//!
//! Runs held-out command sequences with the policy and the three baselines and prints their
//! score (lower is better), heading error, speed error and transition cost.

use stride_core::policy::evaluation::{EvalConfig, EvalReport};
use stride_core::policy::lookup::PolicyLookup;

use super::args::{read_text, Args, CliError, CliResult};
use super::train::load_db;

const USAGE: &str = "usage: stride eval-policy DB.json POLICY.json [--json] [--sequences N]";

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(args, &["--sequences"], &["--json", "--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let [db_path, policy_path] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let mut config = EvalConfig::default();
    config.sequences = args.parsed("--sequences", config.sequences)?;
    if config.sequences == 0 {
        return Err(CliError::Usage("--sequences must be at least 1".into()));
    }
    let db = load_db(db_path)?;
    let lookup = PolicyLookup::from_json(&read_text(policy_path)?, &db)
        .map_err(|e| CliError::Failed(format!("{policy_path}: {e}")))?;
    let report = EvalReport::run(&db, &lookup, config)?;
    if args.has("--json") {
        // Written by hand so the keys keep the documented order (policy first).
        let mut fields = Vec::new();
        for (name, m) in report.rows() {
            let metrics = serde_json::to_string(&m).map_err(|e| CliError::Failed(e.to_string()))?;
            fields.push(format!("\"{name}\":{metrics}"));
        }
        crate::out!("{{{}}}", fields.join(","));
    } else {
        crate::out!(
            "{} held-out sequences x {} decisions (lower score is better)",
            config.sequences,
            config.steps_per_sequence
        );
        crate::out!(
            "{:<18} {:>8} {:>12} {:>12} {:>12}",
            "controller",
            "score",
            "heading deg",
            "speed m/s",
            "transition"
        );
        for (name, m) in report.rows() {
            crate::out!(
                "{name:<18} {:>8.4} {:>12.3} {:>12.4} {:>12.4}",
                m.score,
                m.heading_error_deg,
                m.speed_error_mps,
                m.transition_cost
            );
        }
    }
    Ok(())
}
