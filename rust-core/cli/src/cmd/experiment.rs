//! `stride experiment [--range development|report | --seed S] [--runs N] -o DIR`: every
//! configuration (the paper's two systems, Stride's full walk and its ablations) over the same
//! random layouts of each density, written as `DIR/results.json` and `DIR/report.md`.

use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::planner::pure_rl::planner::PureRlPlanner;
use stride_core::planner::pure_rl::PureRlConfig;
use stride_core::scene::generator::Density;
use stride_core::sim::experiment::{
    common_successes, layouts, run_with, summarize, trajectory_svg, wilson_ci95, Configuration, Means,
    RunResult, Summary, DEVELOPMENT_SEED, LAYOUT_SEED_OFFSET, REPORT_SEED,
};
use stride_core::sim::world::{Reason, SimSettings};

use super::args::{Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};

const USAGE: &str = "\
usage: stride experiment -o DIR [--range development|report | --seed S] [--runs N] [--density D]
       [--config NAME,NAME,…] [--jobs N] [--pure-rl-episodes N]
       [--lookahead N] [--distance-scale F] [--planning-margin M] [--guidance field|direct|route]
       [--time-limit S] [--stop-margin M] [--progress-after S] [--foot-lock on|off]
  --range R     development: --seed 1 (layouts 1000001…, where the settings were tuned);
                report: --seed 500000 (layouts 1500000…, no setting chosen on them)
  --config      the configurations to run (default all): paper-fuzzy-rl, pure-rl, fuzzy-rl,
                pure-rl-assisted, fuzzy-greedy, fuzzy-random, no-field, no-lookahead, no-progress
  --jobs N      walk the layouts on N threads (default 1; the figures are the same for any N)
  The walk's tuning flags (as in `stride sim --help`) set the full walk (`fuzzy-rl`) that the
  ablations start from; `paper-fuzzy-rl` overrides them with the paper's settings.";

/// The fuzzy + RL state: the playing interval, the speed error and the heading error.
const FUZZY_RL_STATE_PARAMETERS: usize = 3;
/// `results.json`'s format version (2: every configuration, intervals, decisions).
const RESULTS_VERSION: u32 = 2;

/// One density's runs, one list per configuration (in `configs`' order), over the same layouts.
struct DensityRuns {
    density: Density,
    runs: Vec<Vec<RunResult>>,
}

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec![
        "--runs",
        "--seed",
        "--range",
        "-o",
        "--density",
        "--config",
        "--jobs",
        "--pure-rl-episodes",
    ];
    value_flags.extend(CHARACTER_FLAGS);
    value_flags.extend(super::sim::WALK_FLAGS);
    let parsed = Args::parse(args, &value_flags, &["--help"])?;
    let args_text = args.join(" ");
    let args = parsed;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let runs: usize = args.parsed("--runs", 50)?;
    let seed: u64 = match (args.value("--range"), args.value("--seed")) {
        (Some(_), Some(_)) => return Err(CliError::Usage("give --range or --seed, not both".into())),
        (Some("development"), None) => DEVELOPMENT_SEED,
        (Some("report"), None) => REPORT_SEED,
        (Some(other), None) => {
            return Err(CliError::Usage(format!(
                "--range {other}: expected development or report"
            )))
        }
        (None, _) => args.parsed("--seed", DEVELOPMENT_SEED)?,
    };
    let jobs: usize = args.parsed("--jobs", 1)?;
    let Some(dir) = args.value("-o") else {
        return Err(CliError::Usage(USAGE.into()));
    };
    if runs == 0 || runs > 100_000 {
        return Err(CliError::Usage("--runs must be between 1 and 100000".into()));
    }
    if jobs == 0 || jobs > 64 {
        return Err(CliError::Usage("--jobs must be between 1 and 64".into()));
    }
    let densities = match args.value("--density") {
        Some(name) => vec![Density::from_name(name)?],
        None => Density::ALL.to_vec(),
    };
    let configs: Vec<Configuration> = match args.value("--config") {
        Some(list) => list
            .split(',')
            .map(Configuration::from_name)
            .collect::<Result<_, _>>()
            .map_err(|e| CliError::Usage(format!("--config: {e}")))?,
        None => Configuration::ALL.to_vec(),
    };
    std::fs::create_dir_all(dir).map_err(|e| CliError::Failed(format!("cannot create {dir}: {e}")))?;
    let character = load_character(&args)?;
    let planner = FuzzyPlanner::default();
    let settings: SimSettings = super::sim::sim_settings(&args)?;

    let mut pure_config = PureRlConfig::default();
    if let Some(v) = args.value("--pure-rl-episodes") {
        pure_config.episodes = v
            .parse()
            .map_err(|e| CliError::Usage(format!("--pure-rl-episodes {v}: {e}")))?;
    }

    // Before anything is written (the report's own files would make the tree look dirty).
    let commit = git_commit();
    let started_all = Instant::now();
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
    let pure_for = |density: Density| {
        trained
            .iter()
            .find(|(d, _, _)| *d == density)
            .expect("trained for every density")
    };

    // Every (density, configuration) over the same layouts; the cross-environment runs of
    // pure RL (trained in one density, run in another) after them.
    let first_seed = seed.wrapping_add(LAYOUT_SEED_OFFSET);
    let scenes: Vec<_> = densities.iter().map(|&d| layouts(d, runs, first_seed)).collect();
    struct Job {
        density: usize,
        config: Configuration,
        planner_density: usize,
    }
    let mut work = Vec::new();
    for d in 0..densities.len() {
        for &config in &configs {
            work.push(Job {
                density: d,
                config,
                planner_density: d,
            });
        }
    }

    if configs.contains(&Configuration::PureRl) {
        for d in 0..densities.len() {
            for t in (0..densities.len()).filter(|&t| t != d) {
                work.push(Job {
                    density: d,
                    config: Configuration::PureRl,
                    planner_density: t,
                });
            }
        }
    }
    let run_job = |job: &Job| -> CliResult<Vec<RunResult>> {
        let (_, pure, _) = pure_for(densities[job.planner_density]);
        let walk = job.config.settings(settings);
        let results = scenes[job.density]
            .iter()
            .map(|scene| run_with(scene, &character, &planner, job.config.chooser(pure), walk))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(results)
    };
    // Jobs handed out in turn to `jobs` threads, each result stored in its job's slot: the
    // same figures for any number of threads.
    let slots: Vec<Mutex<Option<CliResult<Vec<RunResult>>>>> =
        work.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(work.len()) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = work.get(k) else { break };
                let result = run_job(job);
                if let Ok(mut slot) = slots[k].lock() {
                    *slot = Some(result);
                }
            });
        }
    });
    let mut results = Vec::with_capacity(work.len());
    for slot in slots {
        let result = slot
            .into_inner()
            .map_err(|_| CliError::Failed("a walking thread panicked".into()))?
            .ok_or_else(|| CliError::Failed("a job did not run".into()))?;
        results.push(result?);
    }
    let walk_seconds = started_all.elapsed().as_secs_f64();

    let mut per_density: Vec<DensityRuns> = densities
        .iter()
        .map(|&density| DensityRuns {
            density,
            runs: Vec::new(),
        })
        .collect();
    // The cross-environment result the paper only claims: each density's pure-RL planner in
    // every density (its own from the main runs).
    let mut cross = serde_json::Map::new();
    for (job, result) in work.iter().zip(results) {
        if job.config == Configuration::PureRl {
            let row = cross
                .entry(densities[job.planner_density].name().to_string())
                .or_insert_with(|| serde_json::json!({}));
            let ok = result.iter().filter(|r| r.succeeded()).count();
            row[densities[job.density].name()] = serde_json::json!(ok as f64 / result.len().max(1) as f64);
        }
        if job.planner_density == job.density {
            per_density[job.density].runs.push(result);
        }
    }

    let mut scenarios = serde_json::Map::new();
    let mut tables = Vec::new();
    for dr in &per_density {
        let density = dr.density;
        // The compared layouts: those every one of Stride's rows reached (the paper's two
        // fail most layouts; over the layouts every row reached there would be one or none).
        // The paper's rows are measured over those of them they reached.
        let lists: Vec<&[RunResult]> = configs
            .iter()
            .zip(&dr.runs)
            .filter(|(c, _)| !c.is_paper())
            .map(|(_, r)| r.as_slice())
            .collect();
        let common = common_successes(&lists);
        let mut row = serde_json::Map::new();
        let mut summaries = Vec::new();
        for (config, list) in configs.iter().zip(&dr.runs) {
            let s = summarize(list, &common);
            let (_, pure, seconds) = pure_for(density);
            let (parameters, training, entries) = if config.is_pure_rl() {
                (pure.state_parameters(), Some(*seconds), pure.table_entries())
            } else {
                (FUZZY_RL_STATE_PARAMETERS, None, character.policy.table_entries())
            };
            row.insert(
                config.name().to_string(),
                entry(&s, parameters, training, entries),
            );
            summaries.push((*config, s, parameters));
        }
        eprintln!(
            "{:>15}: {} ({runs} layouts, {} compared: reached by every one of Stride's rows)",
            density.name(),
            summaries
                .iter()
                .map(|(c, s, _)| format!("{} {:.0}%", c.name(), 100.0 * s.success_rate))
                .collect::<Vec<_>>()
                .join(", "),
            common.len()
        );
        scenarios.insert(density.name().to_string(), serde_json::Value::Object(row));
        let pictured: Vec<(&str, &RunResult)> = [
            Configuration::FuzzyRl,
            Configuration::PureRl,
            Configuration::PaperFuzzyRl,
        ]
        .iter()
        .filter_map(|c| {
            let k = configs.iter().position(|x| x == c)?;
            Some((c.name(), &dr.runs[k][0]))
        })
        .collect();
        let picture = trajectory_svg(
            &scenes[densities.iter().position(|d| *d == density).unwrap_or(0)][0],
            &pictured,
        );
        let path = format!("{dir}/trajectories-{}.svg", density.name());
        std::fs::write(&path, picture).map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
        let pair = pairwise(
            &configs,
            &dr.runs,
            Configuration::FuzzyRl,
            Configuration::FuzzyGreedy,
        );
        tables.push((density, summaries, common.len(), pair));
    }
    let command = format!("stride experiment {args_text}");
    let results = serde_json::json!({
        "format": "stride-experiment",
        "version": RESULTS_VERSION,
        "commit": commit,
        "command": command,
        "layouts": { "first_seed": first_seed, "runs": runs },
        "scenarios": scenarios,
        "cross_environment": cross,
    });
    let path = format!("{dir}/results.json");
    std::fs::write(
        &path,
        serde_json::to_string_pretty(&results).unwrap_or_default() + "\n",
    )
    .map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
    let report = report(
        &tables,
        &cross,
        &command,
        commit.as_deref(),
        runs,
        first_seed,
        seed,
    );
    let path = format!("{dir}/report.md");
    std::fs::write(&path, report).map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
    eprintln!("walked in {walk_seconds:.1} s");
    crate::out!("wrote {dir}/results.json, {dir}/report.md and the trajectory pictures");
    Ok(())
}

/// The commit the code was built from, if `git` can say (`-dirty` with uncommitted changes).
fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["describe", "--always", "--dirty", "--abbrev=12"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        .filter(|s| !s.is_empty())
}

/// `a` against `b` over the layouts both succeeded on: `(layouts, a's means, b's means)`.
fn pairwise(
    configs: &[Configuration],
    runs: &[Vec<RunResult>],
    a: Configuration,
    b: Configuration,
) -> Option<(usize, Means, Means)> {
    let ka = configs.iter().position(|c| *c == a)?;
    let kb = configs.iter().position(|c| *c == b)?;
    let both = common_successes(&[&runs[ka], &runs[kb]]);
    Some((
        both.len(),
        Means::at(&runs[ka], &both),
        Means::at(&runs[kb], &both),
    ))
}

fn means_json(m: &Means) -> serde_json::Value {
    serde_json::json!({
        "layouts": m.layouts,
        "mean_time_s": m.mean_time_s,
        "path_length_ratio": m.path_length_ratio,
        "foot_skate_mm_per_frame": m.foot_skate_mm_per_frame,
        "transition_cost": m.transition_cost,
    })
}

fn entry(
    s: &Summary,
    state_parameters: usize,
    training_seconds: Option<f64>,
    table_entries: usize,
) -> serde_json::Value {
    let mut decisions = serde_json::Map::new();
    for reason in Reason::ALL {
        decisions.insert(
            reason.name().to_string(),
            serde_json::json!(s.decisions[reason.index()]),
        );
    }
    serde_json::json!({
        "success_rate": s.success_rate,
        "success_ci95": s.success_ci95,
        "collisions": s.collisions,
        "stuck": s.stuck,
        "timeouts": s.timeouts,
        "state_parameters": state_parameters,
        // Over the compared layouts (those every one of Stride's rows reached without
        // collision) this row reached: `common_layouts` of them, all for Stride's rows, so
        // that short failed runs flatter no row.
        "common_layouts": s.common.layouts,
        "mean_time_s": s.common.mean_time_s,
        "path_length_ratio": s.common.path_length_ratio,
        "foot_skate_mm_per_frame": s.common.foot_skate_mm_per_frame,
        "transition_cost": s.common.transition_cost,
        // The same over this configuration's own successful runs.
        "own_successes": means_json(&s.own),
        // The fraction of decisions settled by the chooser's own pick and by each override.
        "decisions": decisions,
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

type Table = (
    Density,
    Vec<(Configuration, Summary, usize)>,
    usize,
    Option<(usize, Means, Means)>,
);

fn report(
    tables: &[Table],
    cross: &serde_json::Map<String, serde_json::Value>,
    command: &str,
    commit: Option<&str>,
    runs: usize,
    first_seed: u64,
    seed: u64,
) -> String {
    let mut out = String::new();
    let range = match seed {
        REPORT_SEED => "the report range (no setting was chosen on these layouts)",
        DEVELOPMENT_SEED => {
            "the development range (the layouts the settings were tuned on: not for publication)"
        }
        _ => "a range of your choosing",
    };
    let _ = writeln!(
        out,
        "# Experiments: the paper's systems, Stride's walk, and what each part adds\n"
    );
    let _ = writeln!(
        out,
        "Made by `{command}` (commit {}): {runs} seeded random layouts per environment, seeds {first_seed}–{}, {range}. Every row walks the same layouts; pure RL is trained per environment on other seeds.\n",
        commit.unwrap_or("unknown"),
        first_seed + runs as u64 - 1
    );
    let _ = writeln!(out, "Rows:\n");
    for c in Configuration::ALL {
        let kind = if c.is_paper() {
            "**the paper's**"
        } else {
            "Stride's"
        };
        let _ = writeln!(out, "- `{}` ({kind}): {}.", c.name(), c.description());
    }
    let _ = writeln!(
        out,
        "\nSuccess: reached the goal without a collision, with its Wilson 95% interval. Time, path-length ratio, foot-skate and transition cost are means over the *compared layouts*, those every one of Stride's rows reached (their number is given per environment), so short failed runs flatter no row; the paper's two rows, which fail most layouts, are measured over the compared layouts they reached (how many is in brackets after their time). `results.json` also has every row's means over its own successes (`own_successes`). Decisions: the share of interval choices settled by the chooser's own pick (the policy, or the greedy / random / pure-RL pick standing in for it), by the look-ahead's safety override, by the progress choice, by the arrival choice and by the dead-end rule. A decision counts as the pick's whenever the interval played is the pick, whichever rule confirmed it (an arrival or progress choice that lands on the pick counts as the pick's; counted by the rule that ran, the arrival and progress shares would be larger).\n"
    );
    let cell = |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |x| format!("{x:.digits$}"));
    let pct = |v: f64| format!("{:.0}%", 100.0 * v);
    for (density, summaries, common, pair) in tables {
        let _ = writeln!(
            out,
            "## {} ({common} compared layouts: reached by every one of Stride's rows)\n",
            density.name()
        );
        let _ = writeln!(out, "| configuration | state parameters | success [95% CI] | collisions | stuck | timeouts | time (s) | path-length ratio | foot-skate (mm/frame) | transition cost | policy | safety | progress | arrival | dead end |");
        let _ = writeln!(
            out,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for (c, s, parameters) in summaries {
            let name = if c.is_paper() {
                format!("**{}** (paper)", c.name())
            } else {
                format!("`{}`", c.name())
            };
            let parameters = if *c == Configuration::PureRl {
                format!("{parameters} (paper {})", paper_pure_rl_parameters(*density))
            } else {
                parameters.to_string()
            };
            let d = |r: Reason| pct(s.decisions[r.index()]);
            let _ = writeln!(
                out,
                "| {name} | {parameters} | {:.1}% [{:.1}, {:.1}] | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                100.0 * s.success_rate,
                100.0 * s.success_ci95[0],
                100.0 * s.success_ci95[1],
                s.collisions,
                s.stuck,
                s.timeouts,
                if c.is_paper() {
                    format!("{} ({})", cell(s.common.mean_time_s, 1), s.common.layouts)
                } else {
                    cell(s.common.mean_time_s, 1)
                },
                cell(s.common.path_length_ratio, 3),
                cell(s.common.foot_skate_mm_per_frame, 2),
                cell(s.common.transition_cost, 3),
                d(Reason::Policy),
                d(Reason::Safety),
                d(Reason::Progress),
                d(Reason::Arrival),
                d(Reason::DeadEnd),
            );
        }
        if let Some((n, a, b)) = pair {
            let _ = writeln!(
                out,
                "\nThe policy against the greedy task choice over the {n} layouts both reached: `fuzzy-rl` {} s, transition cost {}, foot-skate {} mm/frame; `fuzzy-greedy` {} s, {}, {} mm/frame.\n",
                cell(a.mean_time_s, 1),
                cell(a.transition_cost, 3),
                cell(a.foot_skate_mm_per_frame, 2),
                cell(b.mean_time_s, 1),
                cell(b.transition_cost, 3),
                cell(b.foot_skate_mm_per_frame, 2),
            );
        } else {
            let _ = writeln!(out);
        }
    }
    let _ = writeln!(out, "## Does the policy earn its place?\n");
    let _ = writeln!(out, "The targets (issue #16): the policy's own choice played in at least 80% of decisions in every environment; `fuzzy-rl` reaching the goal at least as often as `fuzzy-greedy` (within the interval) in no more time, with lower transition cost and foot-skate.\n");
    for (density, summaries, _, pair) in tables {
        let find = |c: Configuration| summaries.iter().find(|(x, ..)| *x == c).map(|(_, s, _)| s);
        let (Some(f), Some(g)) = (find(Configuration::FuzzyRl), find(Configuration::FuzzyGreedy)) else {
            continue;
        };
        let own = f.decisions[Reason::Policy.index()];
        let as_often = f.success_ci95[1] >= g.success_rate;
        let mut verdicts = vec![format!(
            "policy's own choice {} ({})",
            pct(own),
            if own >= 0.8 { "met" } else { "missed" }
        )];
        verdicts.push(format!(
            "success {:.0}% against greedy {:.0}% ({})",
            100.0 * f.success_rate,
            100.0 * g.success_rate,
            if as_often { "met" } else { "missed" }
        ));
        if let Some((_, a, b)) = pair {
            let le = |x: Option<f64>, y: Option<f64>, strict: bool| match (x, y) {
                (Some(x), Some(y)) if strict => x < y,
                (Some(x), Some(y)) => x <= y,
                _ => false,
            };
            let mark = |ok: bool| if ok { "met" } else { "missed" };
            verdicts.push(format!(
                "time {} ({})",
                cell(a.mean_time_s, 1),
                mark(le(a.mean_time_s, b.mean_time_s, false))
            ));
            verdicts.push(format!(
                "transition cost {} ({})",
                cell(a.transition_cost, 3),
                mark(le(a.transition_cost, b.transition_cost, true))
            ));
            verdicts.push(format!(
                "foot-skate {} ({})",
                cell(a.foot_skate_mm_per_frame, 2),
                mark(le(a.foot_skate_mm_per_frame, b.foot_skate_mm_per_frame, true))
            ));
        }
        let _ = writeln!(out, "- {}: {}.", density.name(), verdicts.join("; "));
    }
    let skate_missed = tables.iter().any(|(_, _, _, pair)| {
        pair.as_ref().is_some_and(|(_, a, b)| {
            matches!((a.foot_skate_mm_per_frame, b.foot_skate_mm_per_frame), (Some(x), Some(y)) if x >= y)
        })
    });
    let _ = writeln!(out);
    if skate_missed {
        let _ = writeln!(
        out,
        "Foot-skate is not in equation (4)'s reward: the policy learns cheaper switches (lower transition cost), not planted feet, and where it skates more than the greedy task choice that is why. `docs/policy.md` (\"Training in the walk\") measures a policy trained in the walk with a foot-skate term.\n"
    );
    }
    if !cross.is_empty() {
        let _ = writeln!(
            out,
            "## Pure RL trained in one environment, run in the others (success rate)\n"
        );
        let names: Vec<&str> = tables.iter().map(|(d, ..)| d.name()).collect();
        let _ = writeln!(out, "| trained on | {} |", names.join(" | "));
        let _ = writeln!(out, "|---|{}", "---|".repeat(names.len()));
        for (trained_on, row) in cross {
            let cells: Vec<String> = names
                .iter()
                .map(|n| {
                    row.get(*n)
                        .and_then(|v| v.as_f64())
                        .map_or("-".into(), |v| format!("{:.0}%", 100.0 * v))
                })
                .collect();
            let _ = writeln!(out, "| {trained_on} | {} |", cells.join(" | "));
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(
        out,
        "Fuzzy + RL is trained once (`stride train`) and runs unchanged in every environment; pure RL is trained per environment. Success intervals: Wilson 95% over {runs} layouts (a {:.0}-point-wide interval at 50%).\n",
        100.0 * (wilson_ci95(runs / 2, runs)[1] - wilson_ci95(runs / 2, runs)[0])
    );
    for (density, ..) in tables {
        let name = density.name();
        let _ = writeln!(out, "![{name}](trajectories-{name}.svg)");
    }
    out
}
