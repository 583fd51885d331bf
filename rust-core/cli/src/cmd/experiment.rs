//! `stride experiment [--runs N] [--seed S] -o DIR`: the paper's comparison over random layouts
//! of each density, written as `DIR/results.json` and `DIR/report.md`.

use std::fmt::Write as _;
use std::time::Instant;

use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::sim::experiment::{layouts, run_fuzzy_rl, summarize, Summary};
use stride_core::sim::scene_gen::Density;
use stride_core::sim::world::SimSettings;

use super::args::{Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};

const USAGE: &str = "usage: stride experiment [--runs N] [--seed S] [--density D] -o DIR";

/// The fuzzy + RL state: the playing interval, the speed error and the heading error.
const FUZZY_RL_STATE_PARAMETERS: usize = 3;

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec!["--runs", "--seed", "-o", "--density"];
    value_flags.extend(CHARACTER_FLAGS);
    let args = Args::parse(args, &value_flags, &["--help"])?;
    if args.has("--help") {
        println!("{USAGE}");
        return Ok(());
    }
    let runs: usize = args.parsed("--runs", 50)?;
    let seed: u64 = args.parsed("--seed", 1)?;
    let Some(dir) = args.value("-o") else {
        return Err(CliError::Usage(USAGE.into()));
    };
    if runs == 0 || runs > 100_000 {
        return Err(CliError::Usage("--runs must be between 1 and 100000".into()));
    }
    let densities = match args.value("--density") {
        Some(name) => vec![Density::from_name(name)?],
        None => Density::ALL.to_vec(),
    };
    std::fs::create_dir_all(dir).map_err(|e| CliError::Failed(format!("cannot create {dir}: {e}")))?;
    let character = load_character(&args)?;
    let planner = FuzzyPlanner::default();
    let settings = SimSettings {
        planning_margin_m: std::env::var("STRIDE_MARGIN")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(SimSettings::default().planning_margin_m),
        ..SimSettings::default()
    };

    let mut scenarios = serde_json::Map::new();
    let mut rows = Vec::new();
    for density in densities {
        let started = Instant::now();
        let results = layouts(density, runs, seed)
            .iter()
            .map(|scene| run_fuzzy_rl(scene, &character, &planner, settings))
            .collect::<Result<Vec<_>, _>>()?;
        let summary = summarize(&results);
        eprintln!(
            "{:>15}: fuzzy-rl {:.1}% reached without collision ({} runs, {:.1} s)",
            density.name(),
            100.0 * summary.success_rate,
            runs,
            started.elapsed().as_secs_f64()
        );
        let entry = fuzzy_rl_entry(&summary, character.policy.table_entries());
        scenarios.insert(
            density.name().to_string(),
            serde_json::json!({ "fuzzy-rl": entry }),
        );
        rows.push((density, summary));
    }
    let results = serde_json::json!({ "runs": runs, "seed": seed, "scenarios": scenarios });
    let path = format!("{dir}/results.json");
    std::fs::write(&path, serde_json::to_string_pretty(&results).unwrap_or_default())
        .map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
    let report = report(&rows, runs, seed);
    let path = format!("{dir}/report.md");
    std::fs::write(&path, report).map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
    println!("wrote {dir}/results.json and {dir}/report.md");
    Ok(())
}

fn fuzzy_rl_entry(s: &Summary, table_entries: usize) -> serde_json::Value {
    serde_json::json!({
        "success_rate": s.success_rate,
        "collisions": s.collisions,
        "stuck": s.stuck,
        "timeouts": s.timeouts,
        "state_parameters": FUZZY_RL_STATE_PARAMETERS,
        "mean_time_s": s.mean_time_s,
        "path_length_ratio": s.path_length_ratio,
        "foot_skate_mm_per_frame": s.foot_skate_mm_per_frame,
        "transition_cost": s.transition_cost,
        // Trained once, offline, for every environment (`stride train`); not per environment.
        "training_seconds": serde_json::Value::Null,
        "table_entries": table_entries,
    })
}

fn report(rows: &[(Density, Summary)], runs: usize, seed: u64) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Experiments: fuzzy + RL\n");
    let _ = writeln!(
        out,
        "{runs} seeded random layouts per density (seeds {seed}..{}), `stride experiment`.\n",
        seed + runs as u64 - 1
    );
    let _ = writeln!(out, "| environment | paper: state parameters (fuzzy+RL) | state parameters | success | collisions | stuck | timeouts | mean time (s) | path-length ratio | foot-skate (mm/frame) | transition cost |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|");
    for (density, s) in rows {
        let _ = writeln!(
            out,
            "| {} | 3 | {FUZZY_RL_STATE_PARAMETERS} | {:.1}% | {} | {} | {} | {} | {} | {:.2} | {:.3} |",
            density.name(),
            100.0 * s.success_rate,
            s.collisions,
            s.stuck,
            s.timeouts,
            s.mean_time_s.map_or("-".into(), |t| format!("{t:.1}")),
            s.path_length_ratio.map_or("-".into(), |r| format!("{r:.3}")),
            s.foot_skate_mm_per_frame,
            s.transition_cost
        );
    }
    out
}
