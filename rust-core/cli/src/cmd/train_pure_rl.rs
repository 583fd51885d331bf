//! `stride train-pure-rl DB.json --density D -o PLANNER.json [--episodes N] [--seed S]
//! [--layouts L] [--eval-runs R] [--json]`
//!
//! Trains the pure-RL baseline planner on seeded layouts of one density, writes it (and its
//! learning curve `PLANNER.curve.csv` beside it), then evaluates it in the kinematic model on
//! held-out layouts of every density, beside the untrained table (the fallback rule alone).
//! Same database and options, same bytes.

use std::path::Path;

use stride_core::planner::pure_rl::evaluation::{evaluate_layouts, held_out_layouts, EvalSummary};
use stride_core::planner::pure_rl::{PureRlConfig, PureRlPlanner};
use stride_core::scene::generator::Density;

use super::args::{Args, CliError, CliResult};
use super::train::{curve_path, load_db, write_text};

const USAGE: &str =
    "usage: stride train-pure-rl DB.json --density sparse|semi-cluttered|cluttered -o PLANNER.json \
[--episodes N] [--seed S] [--layouts L] [--eval-runs R] [--json]";

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &[
            "-o",
            "--density",
            "--episodes",
            "--seed",
            "--layouts",
            "--eval-runs",
        ],
        &["--json", "--help"],
    )?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let ([db_path], Some(out), Some(density)) = (
        args.positional.as_slice(),
        args.value("-o"),
        args.value("--density"),
    ) else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let density = Density::from_name(density).map_err(|e| CliError::Usage(e.to_string()))?;
    let defaults = PureRlConfig::default();
    let config = PureRlConfig {
        episodes: args.parsed("--episodes", defaults.episodes)?,
        layouts: args.parsed("--layouts", defaults.layouts)?,
        ..defaults
    };
    config.validate().map_err(|e| CliError::Usage(e.to_string()))?;
    let seed: u64 = args.parsed("--seed", 1)?;
    let eval_runs: usize = args.parsed("--eval-runs", 100)?;
    if eval_runs > 100_000 {
        return Err(CliError::Usage(format!(
            "--eval-runs {eval_runs}: at most 100000"
        )));
    }
    let db = load_db(db_path)?;
    let (planner, training) = PureRlPlanner::train(&db, density, &config, seed)
        .map_err(|e| CliError::Failed(format!("{db_path}: {e}")))?;
    write_text(Path::new(out), &planner.to_json())?;
    let curve = curve_path(Path::new(out));
    write_text(&curve, &training.curve_csv())?;
    let untrained = PureRlPlanner::untrained(&db, density, &config)?;
    let mut rows = Vec::new();
    for target in Density::ALL {
        let layouts = held_out_layouts(target, eval_runs);
        rows.push((
            target,
            evaluate_layouts(&planner, &db, &layouts),
            evaluate_layouts(&untrained, &db, &layouts),
        ));
    }
    if args.has("--json") {
        let mut evaluation = serde_json::Map::new();
        for (target, trained, fallback) in &rows {
            evaluation.insert(
                target.name().to_string(),
                serde_json::json!({ "trained": summary_json(trained), "untrained": summary_json(fallback) }),
            );
        }
        let report = serde_json::json!({
            "trained_on": density.name(),
            "state_parameters": planner.state_parameters(),
            "obstacle_slots": planner.encoder().slots,
            "table_entries": planner.table_entries(),
            "training_seconds": training.seconds,
            "episodes": training.episodes,
            "steps": training.steps,
            "seed": seed,
            "evaluation": evaluation,
        });
        crate::out!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
        return Ok(());
    }
    crate::out!(
        "trained on {}: {} episodes ({} decisions) on {} layouts in {:.2} s",
        density.name(),
        training.episodes,
        training.steps,
        config.layouts.min(config.episodes.max(1)),
        training.seconds
    );
    crate::out!(
        "state parameters {} (obstacle slots {}), table entries {}",
        planner.state_parameters(),
        planner.encoder().slots,
        planner.table_entries()
    );
    crate::out!("planner -> {out}\nlearning curve -> {}", curve.display());
    crate::out!("\nheld-out layouts ({eval_runs} per density), kinematic model:");
    crate::out!(
        "{:<16} {:>8} {:>10} {:>9} {:>9} {:>14}",
        "density",
        "planner",
        "success",
        "collide",
        "timeout",
        "fallback rate"
    );
    for (target, trained, fallback) in &rows {
        for (name, s) in [("trained", trained), ("untrained", fallback)] {
            crate::out!(
                "{:<16} {:>8} {:>9.1}% {:>9} {:>9} {:>13.1}%",
                target.name(),
                name,
                100.0 * s.success_rate,
                s.collisions,
                s.timeouts,
                100.0 * s.fallback_rate
            );
        }
    }
    Ok(())
}

fn summary_json(s: &EvalSummary) -> serde_json::Value {
    serde_json::json!({
        "runs": s.runs,
        "success_rate": s.success_rate,
        "collisions": s.collisions,
        "timeouts": s.timeouts,
        "fallback_rate": s.fallback_rate,
        "mean_time_s": s.mean_time_s,
        "mean_path_m": s.mean_path_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_core::motion::synthetic_db::synthetic_db;

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn trains_byte_identically_and_refuses_bad_arguments() {
        let dir = std::env::temp_dir().join(format!("stride-pure-rl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let db = dir.join("db.json");
        std::fs::write(&db, serde_json::to_string(&synthetic_db(2, 5, 4, 1)).unwrap()).unwrap();
        let db = db.to_str().unwrap();
        let (a, b) = (dir.join("a.json"), dir.join("b.json"));
        for out in [&a, &b] {
            run(&strings(&[
                db,
                "--density",
                "sparse",
                "--episodes",
                "20",
                "--layouts",
                "3",
                "--eval-runs",
                "2",
                "-o",
                out.to_str().unwrap(),
            ]))
            .unwrap();
        }
        let text = std::fs::read_to_string(&a).unwrap();
        assert_eq!(text, std::fs::read_to_string(&b).unwrap());
        assert!(text.starts_with(r#"{"format":"stride-pure-rl","version":1"#));
        assert!(dir.join("a.curve.csv").exists());
        let usage = |args: &[&str]| matches!(run(&strings(args)), Err(CliError::Usage(_)));
        assert!(usage(&[db, "-o", "x.json"]), "no density");
        assert!(usage(&[db, "--density", "dense", "-o", "x.json"]));
        assert!(usage(&[
            db,
            "--density",
            "sparse",
            "--episodes",
            "many",
            "-o",
            "x.json"
        ]));
        assert!(usage(&[
            db,
            "--density",
            "sparse",
            "--layouts",
            "0",
            "-o",
            "x.json"
        ]));
        let failed = run(&strings(&["missing.json", "--density", "sparse", "-o", "x.json"]));
        assert!(matches!(failed, Err(CliError::Failed(m)) if m.contains("missing.json")));
        std::fs::remove_dir_all(&dir).ok();
    }
}
