//! `stride experiment [--runs N] [--seed S] -o DIR`: the paper's comparison over random layouts
//! of each density, written as `DIR/results.json` and `DIR/report.md`.

use std::fmt::Write as _;
use std::time::Instant;

use std::sync::Arc;
use stride_core::planner::fuzzy_planner::FuzzyPlanner;

use stride_core::planner::pure_rl::planner::PureRlPlanner;
use stride_core::planner::pure_rl::PureRlConfig;
use stride_core::scene::generator::Density;
use stride_core::sim::experiment::{layouts, run_fuzzy_rl, run_pure_rl, summarize, trajectory_svg, Summary};
use stride_core::sim::world::SimSettings;

use super::args::{Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};

const USAGE: &str =
    "usage: stride experiment [--runs N] [--seed S] [--density D] [--pure-rl-episodes N] -o DIR
       [--lookahead N] [--distance-scale F] [--planning-margin M] [--guidance field|direct|route] [--time-limit S]
       [--stop-margin M] [--progress-after S] [--foot-lock on|off]
       (the walk's tuning flags as in `stride sim --help`)";

/// The fuzzy + RL state: the playing interval, the speed error and the heading error.
const FUZZY_RL_STATE_PARAMETERS: usize = 3;

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec!["--runs", "--seed", "-o", "--density", "--pure-rl-episodes"];
    value_flags.extend(CHARACTER_FLAGS);
    value_flags.extend(super::sim::WALK_FLAGS);
    let args = Args::parse(args, &value_flags, &["--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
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
    let settings: SimSettings = super::sim::sim_settings(&args)?;

    let episodes: Option<u32> = match args.value("--pure-rl-episodes") {
        Some(v) => Some(
            v.parse()
                .map_err(|e| CliError::Usage(format!("--pure-rl-episodes {v}: {e}")))?,
        ),
        None => None,
    };
    let mut pure_config = PureRlConfig::default();
    if let Some(e) = episodes {
        pure_config.episodes = e;
    }

    // Pure RL is trained per environment, as the paper says such planners must be.
    let mut trained = Vec::new();
    for &density in &densities {
        let started = Instant::now();
        let (pure, training) = PureRlPlanner::train(&character.db, density, &pure_config, seed)?;
        let seconds = started.elapsed().as_secs_f64();
        eprintln!(
            "{:>15}: pure-rl trained in {seconds:.1} s, {} table entries",
            density.name(),
            training.table_entries
        );
        trained.push((density, Arc::new(pure), seconds));
    }

    let mut scenarios = serde_json::Map::new();
    let mut cross = serde_json::Map::new();
    let mut rows = Vec::new();
    for &density in &densities {
        let scenes = layouts(density, runs, seed.wrapping_add(1_000_000));
        let fuzzy = scenes
            .iter()
            .map(|scene| run_fuzzy_rl(scene, &character, &planner, settings))
            .collect::<Result<Vec<_>, _>>()?;
        let (_, own, seconds) = trained
            .iter()
            .find(|(d, _, _)| *d == density)
            .expect("trained for every density");
        let pure = scenes
            .iter()
            .map(|scene| run_pure_rl(scene, &character, own, settings))
            .collect::<Result<Vec<_>, _>>()?;
        let (fs, ps) = (summarize(&fuzzy), summarize(&pure));
        eprintln!(
            "{:>15}: fuzzy-rl {:.1}%, pure-rl {:.1}% reached without collision ({runs} layouts)",
            density.name(),
            100.0 * fs.success_rate,
            100.0 * ps.success_rate
        );
        scenarios.insert(
            density.name().to_string(),
            serde_json::json!({
                "fuzzy-rl": entry(&fs, FUZZY_RL_STATE_PARAMETERS, None, character.policy.table_entries()),
                "pure-rl": entry(&ps, own.state_parameters(), Some(*seconds), own.table_entries()),
            }),
        );
        // The cross-environment result the paper only claims: every trained pure-RL planner here.
        for (trained_on, p, _) in &trained {
            let results = if *trained_on == density {
                pure.clone()
            } else {
                scenes
                    .iter()
                    .map(|scene| run_pure_rl(scene, &character, p, settings))
                    .collect::<Result<Vec<_>, _>>()?
            };
            let row = cross
                .entry(trained_on.name().to_string())
                .or_insert_with(|| serde_json::json!({}));
            row[density.name()] = serde_json::json!(summarize(&results).success_rate);
        }
        let picture = trajectory_svg(&scenes[0], &[("fuzzy-rl", &fuzzy[0]), ("pure-rl", &pure[0])]);
        let path = format!("{dir}/trajectories-{}.svg", density.name());
        std::fs::write(&path, picture).map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
        rows.push((density, fs, ps, own.state_parameters()));
    }
    let results =
        serde_json::json!({ "runs": runs, "seed": seed, "scenarios": scenarios, "cross_environment": cross });
    let path = format!("{dir}/results.json");
    std::fs::write(&path, serde_json::to_string_pretty(&results).unwrap_or_default())
        .map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
    let report = report(&rows, &cross, runs, seed);
    let path = format!("{dir}/report.md");
    std::fs::write(&path, report).map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
    crate::out!("wrote {dir}/results.json, {dir}/report.md and the trajectory pictures");
    Ok(())
}

fn entry(
    s: &Summary,
    state_parameters: usize,
    training_seconds: Option<f64>,
    table_entries: usize,
) -> serde_json::Value {
    serde_json::json!({
        "success_rate": s.success_rate,
        "collisions": s.collisions,
        "stuck": s.stuck,
        "timeouts": s.timeouts,
        "state_parameters": state_parameters,
        "mean_time_s": s.mean_time_s,
        "path_length_ratio": s.path_length_ratio,
        "foot_skate_mm_per_frame": s.foot_skate_mm_per_frame,
        "transition_cost": s.transition_cost,
        // Fuzzy + RL is trained once, offline, for every environment (`stride train`): null.
        "training_seconds": training_seconds,
        "table_entries": table_entries,
    })
}

/// The paper's Table 1 state parameters of pure RL per environment.
fn paper_pure_rl_parameters(density: Density) -> usize {
    match density {
        Density::Sparse => 4,
        Density::SemiCluttered => 10,
        Density::Cluttered => 16,
    }
}

fn report(
    rows: &[(Density, Summary, Summary, usize)],
    cross: &serde_json::Map<String, serde_json::Value>,
    runs: usize,
    seed: u64,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Experiments: fuzzy + RL against pure RL\n");
    let _ = writeln!(out, "{runs} seeded random layouts per environment (`stride experiment --runs {runs} --seed {seed}`); pure RL trained per environment on other layouts.\n");
    let _ = writeln!(out, "## Table 1, beside our measurements\n");
    let _ = writeln!(out, "| environment | planner | state parameters (paper) | state parameters (ours) | success | collisions | stuck | mean time (s) | path-length ratio | foot-skate (mm/frame) | transition cost |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|");
    let cell = |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |x| format!("{x:.digits$}"));
    for (density, f, p, pure_params) in rows {
        for (name, s, paper, ours) in [
            ("fuzzy + RL", f, 3, FUZZY_RL_STATE_PARAMETERS),
            ("pure RL", p, paper_pure_rl_parameters(*density), *pure_params),
        ] {
            let _ = writeln!(
                out,
                "| {} | {name} | {paper} | {ours} | {:.1}% | {} | {} | {} | {} | {:.2} | {:.3} |",
                density.name(),
                100.0 * s.success_rate,
                s.collisions,
                s.stuck,
                cell(s.mean_time_s, 1),
                cell(s.path_length_ratio, 3),
                s.foot_skate_mm_per_frame,
                s.transition_cost
            );
        }
    }
    let _ = writeln!(
        out,
        "\n## Pure RL trained in one environment, run in the others (success rate)\n"
    );
    let names: Vec<&str> = rows.iter().map(|(d, ..)| d.name()).collect();
    let _ = writeln!(out, "| trained on | {} |", names.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(names.len()));
    for (trained_on, row) in cross {
        let cells: Vec<String> = names
            .iter()
            .map(|n| {
                row.get(*n)
                    .and_then(|v| v.as_f64())
                    .map_or("-".into(), |v| format!("{:.1}%", 100.0 * v))
            })
            .collect();
        let _ = writeln!(out, "| {trained_on} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        out,
        "\nFuzzy + RL is trained once (`stride train`) and runs unchanged in every environment.\n"
    );
    for name in &names {
        let _ = writeln!(out, "![{name}](trajectories-{name}.svg)");
    }
    out
}
