//! `stride sim SCENE.json [--planner fuzzy-rl|pure-rl] [--json]`

use glam::DVec2;
use stride_core::geometry::visibility::shortest_path_length;
use stride_core::planner::fuzzy_planner::FuzzyPlanner;
use stride_core::scene::document::Scene;
use stride_core::sim::lookahead::Margins;
use stride_core::sim::world::{Guidance, SimSettings, World};

use super::args::{read_text, Args, CliError, CliResult};
use super::defaults::{load_character, CHARACTER_FLAGS};

const USAGE: &str = "\
usage: stride sim SCENE.json [--planner fuzzy-rl|pure-rl] [--json] [--time-limit S]
                  [--db DB.json --source FILE|DIR ... --policy POLICY.json]
                  [--pure-rl PLANNER.json | --train-density sparse|semi-cluttered|cluttered]
                  [--lookahead N] [--distance-scale F] [--planning-margin M] [--guidance field|direct|route]
                  [--stop-margin M] [--progress-after S] [--foot-lock on|off]
                  [--agent-avoidance on|off] [--avoid-horizon S] [--avoid-margin M] [--keep-right DEG]
                  [--right-of-way F] [--avoid-stop F] [--planner-sees-agents on|off]
                  [--agent-plans on|off] [--plan-horizon S] [--plan-margin M] [--longest-clear on|off]
                  [--plan-keep-right DEG]
  --planner pure-rl       the paper's baseline: a planner from `stride train-pure-rl` (--pure-rl),
                          or one trained now on --train-density (default sparse, a few seconds)
  --lookahead N           intervals the animation controller looks ahead (0: the paper's as is; 3)
  --distance-scale F      the fuzzy planner reads obstacle distances ahead divided by F (2.0)
  --planning-margin M     metres added to the agent's radius in what the planner perceives (0)
  --guidance G            the goal-seeking layer aims down the navigation field of the goal (field,
                          the default), at the goal itself (direct, the paper) or at the next
                          corner of the shortest route to it (route)
  --stop-margin M         clearance a look-ahead sequence that ends standing must keep, m (0.2)
  --progress-after S      seconds without progress after which the animation controller chooses
                          by the navigation field instead of the policy (3; `inf`: never)
  --foot-lock on|off      hold planted feet where they landed in the drawn pose by leg IK (on);
                          foot-skate is measured on the drawn pose
  --agent-avoidance on|off  make the planner's command reciprocal with the other agents by ORCA
                          (off; docs/crowds.md, \"Reciprocal avoidance\"); with it on:
  --avoid-horizon S       seconds over which velocities are kept clear (3)
  --avoid-margin M        metres added to each agent's radius in the velocity obstacles (0.15)
  --keep-right DEG        degrees to the right a wish that heads for another agent is turned (10)
  --right-of-way F        share of the avoidance taken on beyond half for agents listed earlier (0)
  --avoid-stop F          a reciprocal speed below F x the slowest walk is a stop (0: never)
  --planner-sees-agents on|off  the fuzzy planner also sees the nearest agent as an obstacle (off)
  --agent-plans on|off    the look-ahead sees other agents along their committed intervals' root
                          paths (on; off: walking on at their speed for 1 s, the walk before;
                          docs/crowds.md; never with --agent-avoidance on); with it on:
  --plan-horizon S        seconds from now another agent walks on beyond its committed interval (1)
  --plan-margin M         metres kept from another agent's committed path beyond the margins (0)
  --longest-clear on|off  with no way clear, the neighbour that stays clear the longest (on)
  --plan-keep-right DEG   degrees added to the right of the turn with another agent ahead coming
                          nearer (10)";

pub fn run(args: &[String]) -> CliResult {
    let mut value_flags = vec!["--planner", "--pure-rl", "--train-density"];
    value_flags.extend(WALK_FLAGS);
    value_flags.extend(CHARACTER_FLAGS);
    let args = Args::parse(args, &value_flags, &["--json", "--help"])?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let [path] = args.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let pure_rl = match args.value("--planner").unwrap_or("fuzzy-rl") {
        "fuzzy-rl" => false,
        "pure-rl" => true,
        other => {
            return Err(CliError::Usage(format!(
                "--planner {other}: expected fuzzy-rl or pure-rl"
            )))
        }
    };
    let scene = Scene::from_json(&read_text(path)?).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    let settings = sim_settings(&args)?;
    let character = load_character(&args)?;
    let planner = match scene.planner.as_ref().and_then(|p| p.engine_fll.as_deref()) {
        Some(fll) => {
            FuzzyPlanner::new(fll).map_err(|e| CliError::Failed(format!("scene.planner.engine_fll: {e}")))?
        }
        None => FuzzyPlanner::default(),
    };
    let baseline = if pure_rl {
        Some(std::sync::Arc::new(pure_rl_planner(&args, &character.db)?))
    } else {
        None
    };
    let mut world = World::new(scene.clone(), character, &planner, settings)?;
    if let Some(baseline) = baseline {
        world.use_pure_rl(baseline);
    }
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
        (Some(stride_core::scene::outcome::Outcome::Reached), Some(s)) if s > 1e-9 => {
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
            "crowd": crowd_summary(&world),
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
        if world.agents().len() > 1 {
            let c = crowd_summary(&world);
            crate::out!(
                "crowd of {}: {} reached, {} collisions ({} with another agent), {} stuck, {} timeouts",
                c["agents"],
                c["reached"],
                c["collision"],
                c["agent_collisions"],
                c["stuck"],
                c["timeout"]
            );
        }
    }
    Ok(())
}

/// Every agent's outcome, counted (agent 0 included): what a crowd scene did as a whole. A
/// collision is counted as with another agent when the nearest other agent was closer than the
/// nearest obstacle at the end.
fn crowd_summary(world: &World) -> serde_json::Value {
    use stride_core::scene::outcome::Outcome;
    let agents = world.agents();
    let count = |o: Option<Outcome>| agents.iter().filter(|a| a.outcome() == o).count();
    let agent_collisions = (0..agents.len())
        .filter(|&i| agents[i].outcome() == Some(Outcome::Collision) && world.nearest_is_agent(i))
        .count();
    serde_json::json!({
        "agents": agents.len(),
        "reached": count(Some(Outcome::Reached)),
        "collision": count(Some(Outcome::Collision)),
        "agent_collisions": agent_collisions,
        "stuck": count(Some(Outcome::Stuck)),
        "timeout": agents.len() - count(Some(Outcome::Reached)) - count(Some(Outcome::Collision)) - count(Some(Outcome::Stuck)),
    })
}

/// The pure-RL baseline: read from `--pure-rl`, or trained now on `--train-density`.
fn pure_rl_planner(
    args: &Args,
    db: &stride_core::motion::database::MotionDb,
) -> CliResult<stride_core::planner::pure_rl::PureRlPlanner> {
    use stride_core::planner::pure_rl::{PureRlConfig, PureRlPlanner};
    use stride_core::scene::generator::Density;
    if let Some(path) = args.value("--pure-rl") {
        return PureRlPlanner::from_json(&read_text(path)?, db)
            .map_err(|e| CliError::Failed(format!("{path}: {e}")));
    }
    let density = Density::from_name(args.value("--train-density").unwrap_or("sparse"))
        .map_err(|e| CliError::Usage(format!("--train-density: {e}")))?;
    eprintln!(
        "stride sim: training the pure-RL planner on {} layouts (pass --pure-rl FILE to reuse one)",
        density.name()
    );
    let (planner, _) = PureRlPlanner::train(db, density, &PureRlConfig::default(), 1)?;
    Ok(planner)
}

/// The walk's tuning flags shared by `sim` and `experiment` (see [`WALK_FLAGS`]).
pub fn sim_settings(args: &Args) -> CliResult<SimSettings> {
    let defaults = SimSettings::default();
    let settings = SimSettings {
        time_limit_s: args.parsed("--time-limit", defaults.time_limit_s)?,
        lookahead_depth: args.parsed("--lookahead", defaults.lookahead_depth)?,
        obstacle_distance_scale: args.parsed("--distance-scale", defaults.obstacle_distance_scale)?,
        planning_margin_m: args.parsed("--planning-margin", defaults.planning_margin_m)?,
        lookahead_margins: Margins {
            resting_m: args.parsed("--stop-margin", defaults.lookahead_margins.resting_m)?,
            ..defaults.lookahead_margins
        },
        progress_after_s: args.parsed("--progress-after", defaults.progress_after_s)?,
        foot_lock: match args.value("--foot-lock") {
            None | Some("on") => true,
            Some("off") => false,
            Some(other) => {
                return Err(CliError::Usage(format!(
                    "--foot-lock {other}: expected on or off"
                )))
            }
        },
        avoidance: stride_core::sim::reciprocal::AvoidanceSettings {
            enabled: on_off(args, "--agent-avoidance", defaults.avoidance.enabled)?,
            time_horizon_s: args.parsed("--avoid-horizon", defaults.avoidance.time_horizon_s)?,
            margin_m: args.parsed("--avoid-margin", defaults.avoidance.margin_m)?,
            keep_right_deg: args.parsed("--keep-right", defaults.avoidance.keep_right_deg)?,
            planner_sees_agents: on_off(
                args,
                "--planner-sees-agents",
                defaults.avoidance.planner_sees_agents,
            )?,
            priority_share: args.parsed("--right-of-way", defaults.avoidance.priority_share)?,
            stop_fraction: args.parsed("--avoid-stop", defaults.avoidance.stop_fraction)?,
            ..defaults.avoidance
        },
        plans: stride_core::sim::plans::PlanSettings {
            enabled: on_off(args, "--agent-plans", defaults.plans.enabled)?,
            horizon_s: args.parsed("--plan-horizon", defaults.plans.horizon_s)?,
            committed_margin_m: args.parsed("--plan-margin", defaults.plans.committed_margin_m)?,
            longest_clear: on_off(args, "--longest-clear", defaults.plans.longest_clear)?,
            keep_right_deg: args.parsed("--plan-keep-right", defaults.plans.keep_right_deg)?,
        },
        guidance: match args.value("--guidance") {
            Some(name) => {
                Guidance::from_name(name).map_err(|e| CliError::Usage(format!("--guidance: {e}")))?
            }
            None => defaults.guidance,
        },
        ..defaults
    };
    if !(settings.time_limit_s.is_finite() && settings.time_limit_s > 0.0) {
        return Err(CliError::Usage(
            "--time-limit must be a positive number of seconds".into(),
        ));
    }
    if settings.lookahead_depth > 5 {
        return Err(CliError::Usage(format!(
            "--lookahead {}: at most 5 (the search grows as K^depth)",
            settings.lookahead_depth
        )));
    }
    if !(settings.obstacle_distance_scale.is_finite() && settings.obstacle_distance_scale > 0.0) {
        return Err(CliError::Usage(
            "--distance-scale must be a positive number".into(),
        ));
    }
    if !(settings.planning_margin_m.is_finite() && (0.0..=5.0).contains(&settings.planning_margin_m)) {
        return Err(CliError::Usage(
            "--planning-margin must be between 0 and 5 m".into(),
        ));
    }
    let stop = settings.lookahead_margins.resting_m;
    if !(stop.is_finite() && (0.0..=2.0).contains(&stop)) {
        return Err(CliError::Usage("--stop-margin must be between 0 and 2 m".into()));
    }
    if settings.progress_after_s.is_nan() || settings.progress_after_s < 0.0 {
        return Err(CliError::Usage(
            "--progress-after must be a non-negative number of seconds (or inf)".into(),
        ));
    }
    let a = settings.avoidance;
    if !(a.time_horizon_s.is_finite() && (0.1..=20.0).contains(&a.time_horizon_s)) {
        return Err(CliError::Usage(
            "--avoid-horizon must be between 0.1 and 20 s".into(),
        ));
    }
    if !(a.margin_m.is_finite() && (0.0..=2.0).contains(&a.margin_m)) {
        return Err(CliError::Usage("--avoid-margin must be between 0 and 2 m".into()));
    }
    if !(a.keep_right_deg.is_finite() && (-45.0..=45.0).contains(&a.keep_right_deg)) {
        return Err(CliError::Usage(
            "--keep-right must be between -45 and 45 degrees".into(),
        ));
    }
    let p = settings.plans;
    if !(p.horizon_s.is_finite() && (0.0..=10.0).contains(&p.horizon_s)) {
        return Err(CliError::Usage(
            "--plan-horizon must be between 0 and 10 s".into(),
        ));
    }
    if !(p.committed_margin_m.is_finite() && (0.0..=2.0).contains(&p.committed_margin_m)) {
        return Err(CliError::Usage("--plan-margin must be between 0 and 2 m".into()));
    }
    if !(p.keep_right_deg.is_finite() && (-45.0..=45.0).contains(&p.keep_right_deg)) {
        return Err(CliError::Usage(
            "--plan-keep-right must be between -45 and 45 degrees".into(),
        ));
    }
    Ok(settings)
}

/// `on` or `off` for `flag` (absent: `default`).
fn on_off(args: &Args, flag: &str, default: bool) -> CliResult<bool> {
    match args.value(flag) {
        None => Ok(default),
        Some("on") => Ok(true),
        Some("off") => Ok(false),
        Some(other) => Err(CliError::Usage(format!("{flag} {other}: expected on or off"))),
    }
}

/// Value flags read by [`sim_settings`].
pub const WALK_FLAGS: [&str; 20] = [
    "--agent-plans",
    "--plan-horizon",
    "--plan-margin",
    "--longest-clear",
    "--plan-keep-right",
    "--right-of-way",
    "--avoid-stop",
    "--agent-avoidance",
    "--avoid-horizon",
    "--avoid-margin",
    "--keep-right",
    "--planner-sees-agents",
    "--time-limit",
    "--lookahead",
    "--distance-scale",
    "--planning-margin",
    "--guidance",
    "--stop-margin",
    "--progress-after",
    "--foot-lock",
];

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(flags: &[&str]) -> CliResult<SimSettings> {
        let flags: Vec<String> = flags.iter().map(|s| s.to_string()).collect();
        sim_settings(&Args::parse(&flags, &WALK_FLAGS, &[])?)
    }

    #[test]
    fn walk_flags_set_the_settings_and_bad_values_are_usage_errors() {
        let s = settings(&["--stop-margin", "0.1", "--progress-after", "inf"]).unwrap();
        assert_eq!(s.lookahead_margins.resting_m, 0.1);
        assert_eq!(
            s.lookahead_margins.moving_m,
            SimSettings::default().lookahead_margins.moving_m
        );
        assert!(s.progress_after_s.is_infinite());
        assert!(!settings(&["--foot-lock", "off"]).unwrap().foot_lock);
        assert!(settings(&["--foot-lock", "on"]).unwrap().foot_lock);
        assert_eq!(settings(&[]).unwrap(), SimSettings::default());
        for bad in [
            &["--stop-margin", "-1"][..],
            &["--stop-margin", "nan"],
            &["--progress-after", "-2"],
            &["--progress-after", "soon"],
            &["--lookahead", "9"],
            &["--foot-lock", "yes"],
            &["--agent-avoidance", "yes"],
            &["--avoid-horizon", "0"],
            &["--avoid-margin", "nan"],
            &["--keep-right", "90"],
            &["--planner-sees-agents", "1"],
        ] {
            let e = settings(bad).expect_err("refused");
            assert!(matches!(e, CliError::Usage(_)), "{bad:?}: {e:?}");
        }
    }

    #[test]
    fn the_avoidance_flags_set_the_reciprocal_settings() {
        let s = settings(&[
            "--agent-avoidance",
            "on",
            "--avoid-horizon",
            "5",
            "--keep-right",
            "-5",
        ])
        .unwrap();
        assert!(s.avoidance.enabled);
        assert_eq!(s.avoidance.time_horizon_s, 5.0);
        assert_eq!(s.avoidance.keep_right_deg, -5.0);
        assert!(!settings(&[]).unwrap().avoidance.enabled, "off by default");
    }
}
