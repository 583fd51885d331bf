//! `stride sim SCENE.json [--planner fuzzy-rl|pure-rl] [--json]`

use glam::DVec2;
use stride_core::geometry::visibility::shortest_path_length;
use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::sim::scene::Scene;
use stride_core::sim::world::{SimSettings, World};

use super::args::{read_text, Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};

const USAGE: &str = "usage: stride sim SCENE.json [--planner fuzzy-rl] [--json] [--time-limit S] [--db DB.json --source FILE --policy POLICY.json]";

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec!["--planner", "--time-limit"];
    value_flags.extend(CHARACTER_FLAGS);
    let args = Args::parse(args, &value_flags, &["--json", "--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let [path] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    match args.value("--planner").unwrap_or("fuzzy-rl") {
        "fuzzy-rl" => {}
        other => return Err(CliError::Usage(format!("--planner {other}: expected fuzzy-rl"))),
    }
    let scene = Scene::from_json(&read_text(path)?).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    let settings = SimSettings {
        time_limit_s: args.parsed("--time-limit", SimSettings::default().time_limit_s)?,
        ..SimSettings::default()
    };
    if !(settings.time_limit_s.is_finite() && settings.time_limit_s > 0.0) {
        return Err(CliError::Usage(
            "--time-limit must be a positive number of seconds".into(),
        ));
    }
    let character = load_character(&args)?;
    let planner = match scene.planner.as_ref().and_then(|p| p.engine_fll.as_deref()) {
        Some(fll) => {
            FuzzyPlanner::new(fll).map_err(|e| CliError::Failed(format!("scene.planner.engine_fll: {e}")))?
        }
        None => FuzzyPlanner::default(),
    };
    let mut world = World::new(scene.clone(), character, &planner, settings)?;
    while !world.finished() {
        world.step();
    }
    let agent = &world.agents()[0];
    let outcome = agent.outcome().map_or("timeout", |o| o.as_str());
    let shortest = shortest_path_length(
        DVec2::from(scene.agent.position),
        DVec2::from(scene.goal),
        world.obstacles(),
        settings.agent_radius_m,
    );
    let ratio = match (agent.outcome(), shortest) {
        (Some(stride_core::sim::outcome::Outcome::Reached), Some(s)) if s > 1e-9 => {
            Some(agent.metrics.path_length_m / s)
        }
        _ => None,
    };
    let m = &agent.metrics;
    let time_s = agent.trajectory.last().map_or(world.time(), |p| p[0]);
    if args.has("--json") {
        let out = serde_json::json!({
            "outcome": outcome,
            "time_s": time_s,
            "path_length_m": m.path_length_m,
            "path_length_ratio": ratio,
            "collisions": m.collisions,
            "min_clearance_m": if m.min_clearance_m.is_finite() { Some(m.min_clearance_m) } else { None },
            "foot_skate_mm_per_frame": m.foot_skate_mm_per_frame(),
            "transitions": m.transitions,
            "transition_cost": m.mean_transition_cost(),
            "trajectory": agent.trajectory,
            "decisions": agent.decisions,
        });
        crate::out!("{out}");
    } else {
        crate::out!("{outcome} in {time_s:.2} s: walked {:.2} m{}, {} transitions (mean cost {:.3}), min clearance {:.2} m, foot-skate {:.2} mm/frame",
            m.path_length_m,
            ratio.map_or(String::new(), |r| format!(" ({r:.2}x the shortest path)")),
            m.transitions,
            m.mean_transition_cost(),
            m.min_clearance_m,
            m.foot_skate_mm_per_frame());
    }
    Ok(())
}
