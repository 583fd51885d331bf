//! `stride crowd-bench --scenario S --agents N [--obstacles] [--seed S] [--json]
//! [--write-scene FILE]`: one of the crowd literature's scenarios (`scene::crowd_scenarios`)
//! walked to its end by the real world, and what it came to (`sim::crowd_scenario`): the share
//! of agents that reached their goals, contacts between agents and with obstacles, stuck
//! agents, the mean time to the goal and the cost of a step. `docs/crowds.md` says what each
//! scenario is and quotes the baseline.

use std::time::Instant;

use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::scene::crowd_scenarios::{Scenario, ScenarioSpec};
use stride_core::scene::document::Scene;
use stride_core::scene::generator::Density;
use stride_core::sim::crowd_scenario::{self, CrowdScenarioReport};
use stride_core::sim::settings::SimSettings;

use super::args::{Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};
use super::sim::{sim_settings, WALK_FLAGS};

const USAGE: &str = "\
usage: stride crowd-bench --scenario circle|crossing|bottleneck|preset-sparse|preset-semi|preset-cluttered
                          --agents N [--obstacles] [--seed S] [--json] [--write-scene FILE]
                          [--time-limit S] [--db DB.json --source FILE|DIR ... --policy POLICY.json]
                          [the walk's flags of `stride sim`: --guidance, --lookahead, --foot-lock, ...]
  --scenario S        circle: N agents on a circle (10 m radius up to 34 agents, then 1.83 m apart
                      along it: 48 on 14 m), each walking to the antipode; crossing: two
                      perpendicular flows of N/2; bottleneck: N agents leaving a room by a 1.5 m
                      door; preset-*: the page's preset (public/scenes/) with N - 1 more agents of
                      its crowd control (at most 201 agents)
  --agents N          agents in all, the scene's own agent included (1 to 2001)
  --obstacles         four cylinders inside the circle (circle only)
  --seed S            every random choice: the jitter of the blocks, the presets' crowds (0 to
                      4294967295, the page's crowd seeds; default 1)
  --write-scene FILE  write the scenario's scene JSON to FILE (public/scenes/ holds some); with
                      --write-scene alone, nothing is walked unless --json or --run is given too
  --time-limit S      end the walk after S simulated seconds (default: 30 s plus the longest
                      straight walk at 0.5 m/s)
  --guidance, --lookahead, --distance-scale, --planning-margin, --stop-margin, --progress-after,
  --foot-lock         the walk's settings, as `stride sim --help` says (default: its defaults)
  --json              one JSON object: scenario, agents, reached_rate, agent_collisions,
                      obstacle_collisions, stuck, mean_time_s, ns_per_agent_step, and more";

/// The page's presets, built in so the command works from any directory.
const SPARSE_JSON: &str = include_str!("../../../../public/scenes/sparse.json");
const SEMI_CLUTTERED_JSON: &str = include_str!("../../../../public/scenes/semi-cluttered.json");
const CLUTTERED_JSON: &str = include_str!("../../../../public/scenes/cluttered.json");

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec!["--scenario", "--agents", "--seed", "--write-scene"];
    value_flags.extend(CHARACTER_FLAGS);
    value_flags.extend(WALK_FLAGS);
    let args = Args::parse(args, &value_flags, &["--obstacles", "--json", "--run", "--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    if !args.positional.is_empty() {
        return Err(CliError::Usage(format!(
            "unexpected argument '{}'\n{USAGE}",
            args.positional[0]
        )));
    }
    let spec = spec(&args)?;
    let settings = SimSettings {
        trajectory_every: 0,
        ..sim_settings(&args)?
    };
    // The scenario's own limit unless one is given (`sim_settings` has checked it).
    let time_limit = args.value("--time-limit").map(|_| settings.time_limit_s);
    let scene = spec.scene(&preset)?;
    if let Some(path) = args.value("--write-scene") {
        std::fs::write(path, scene.to_json_pretty() + "\n")
            .map_err(|e| CliError::Failed(format!("cannot write {path}: {e}")))?;
        if !args.has("--json") && !args.has("--run") {
            crate::out!(
                "wrote {path}: {} with {} agents, {} obstacles",
                spec.scenario.name(),
                spec.agents,
                scene.obstacles.len()
            );
            return Ok(());
        }
    }
    let character = load_character(&args)?;
    let origin = Instant::now();
    let mut clock = || origin.elapsed().as_secs_f64();
    let report = crowd_scenario::run(
        spec.scenario.name(),
        scene,
        character,
        &FuzzyPlanner::default(),
        settings,
        time_limit,
        &mut clock,
    )?;
    if args.has("--json") {
        crate::out!("{}", report.to_json());
    } else {
        crate::out!("{}", summary(&report, spec.obstacles));
    }
    Ok(())
}

/// The scenario asked for, checked (unknown names, sizes and seeds are usage errors).
fn spec(args: &Args) -> CliResult<ScenarioSpec> {
    let Some(name) = args.value("--scenario") else {
        return Err(CliError::Usage(format!("--scenario is required\n{USAGE}")));
    };
    let scenario = Scenario::from_name(name).map_err(|e| CliError::Usage(format!("--scenario: {e}")))?;
    let Some(agents) = args.value("--agents") else {
        return Err(CliError::Usage(format!("--agents is required\n{USAGE}")));
    };
    let agents: usize = agents.parse().map_err(|_| {
        CliError::Usage(format!(
            "--agents {agents}: expected a whole number from 1 to {}",
            scenario.max_agents()
        ))
    })?;
    let seed = match args.value("--seed") {
        None => 1,
        Some(text) => text.parse::<u32>().map(u64::from).map_err(|_| {
            CliError::Usage(format!(
                "--seed {text}: expected a whole number from 0 to {}",
                u32::MAX
            ))
        })?,
    };
    let spec = ScenarioSpec {
        scenario,
        agents,
        obstacles: args.has("--obstacles"),
        seed,
    };
    spec.validate().map_err(|e| CliError::Usage(format!("{e}")))?;
    Ok(spec)
}

/// The page's preset of `density` (`public/scenes/`).
fn preset(density: Density) -> stride_core::Result<Scene> {
    let text = match density {
        Density::Sparse => SPARSE_JSON,
        Density::SemiCluttered => SEMI_CLUTTERED_JSON,
        Density::Cluttered => CLUTTERED_JSON,
    };
    Scene::from_json(text).map_err(|e| e.context(format!("public/scenes/{}.json", density.name())))
}

/// The human summary: one line of outcomes, one of contacts and cost.
fn summary(r: &CrowdScenarioReport, cylinders: bool) -> String {
    let mean = r
        .mean_time_s
        .map_or_else(|| "none reached".to_string(), |t| format!("mean time {t:.2} s"));
    format!(
        "{}{} with {} agents (seed {}): {}/{} reached ({:.1}%), {mean}; {} stuck ({} at the {:.0} s limit), {} ended by a collision\n\
         contacts: {} between agents, {} with obstacles; {:.0} ns per agent-step ({} walking agent-steps, {:.1} s simulated)",
        r.scenario,
        if cylinders { " + 4 cylinders" } else { "" },
        r.agents,
        r.seed,
        r.reached,
        r.agents,
        100.0 * r.reached_rate,
        r.stuck,
        r.timeouts,
        r.time_limit_s,
        r.collided,
        r.agent_collisions,
        r.obstacle_collisions,
        r.ns_per_agent_step,
        r.walking_agent_steps,
        r.sim_time_s,
    )
}
