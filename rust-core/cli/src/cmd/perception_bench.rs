//! `stride perception-bench [--agents N] [--obstacles M] [--steps S] [--range R] [--no-sightings] [--json]`: the cost of one
//! agent's perception (grid query, nearest surface points, goal sweep) among M random
//! obstacles, and of a perception plus a fuzzy planner decision, in nanoseconds per agent-step.

use std::time::Instant;

use glam::DVec2;
use stride_core::geometry::perception::Viewer;
use stride_core::geometry::{perceive_into, Perception, PerceptionSettings, Shape, SpatialGrid};
use stride_core::planner::FuzzyPlanner;
use stride_core::scene::rng::Rng;

use super::args::{Args, CliError, CliResult};

const USAGE: &str =
    "usage: stride perception-bench [--agents N] [--obstacles M] [--steps S] [--range R] [--no-sightings] [--json]";

pub fn run(args: &[String]) -> CliResult {
    let args = Args::parse(
        args,
        &["--agents", "--obstacles", "--steps", "--range"],
        &["--json", "--no-sightings", "--help"],
    )?;
    if args.has("--help") {
        crate::out!("{USAGE}");
        return Ok(());
    }
    let agents: usize = args.parsed("--agents", 1000)?;
    let obstacles: usize = args.parsed("--obstacles", 50)?;
    let steps: usize = args.parsed("--steps", 20)?;
    if agents == 0 || steps == 0 {
        return Err(CliError::Usage(format!(
            "--agents and --steps must be positive\n{USAGE}"
        )));
    }
    let mut rng = Rng::new(7);
    let shapes: Vec<Shape> = (0..obstacles)
        .map(|i| {
            let c = DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            if i % 2 == 0 {
                Shape::circle(c, rng.range(0.3, 1.0))
            } else {
                Shape::oriented_box(
                    c,
                    DVec2::new(rng.range(0.6, 2.0), rng.range(0.6, 1.2)),
                    rng.range(0.0, 180.0),
                )
            }
        })
        .collect();
    let grid = SpatialGrid::new(&shapes, 2.0);
    let defaults = PerceptionSettings::default();
    let settings = PerceptionSettings {
        sensing_range: args.parsed("--range", defaults.sensing_range)?,
        record_sightings: !args.has("--no-sightings"),
        ..defaults
    };
    let viewers: Vec<Viewer> = (0..agents)
        .map(|_| Viewer {
            position: DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)),
            heading_deg: rng.range(-180.0, 180.0),
            goal: DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)),
            skip: None,
        })
        .collect();
    let mut seen: Vec<Perception> = vec![Perception::default(); agents];
    let mut planners: Vec<FuzzyPlanner> = vec![FuzzyPlanner::default(); agents.min(64)];
    let mut sink = 0.0;
    // Warm-up (buffers reach their size), then timed steps.
    for (v, p) in viewers.iter().zip(seen.iter_mut()) {
        perceive_into(v, &shapes, Some(&grid), &settings, p);
    }
    let t0 = Instant::now();
    for _ in 0..steps {
        for (v, p) in viewers.iter().zip(seen.iter_mut()) {
            perceive_into(v, &shapes, Some(&grid), &settings, p);
            sink += p.goal_path_free;
        }
    }
    let perception_ns = t0.elapsed().as_nanos() as f64 / (agents * steps) as f64;
    let t1 = Instant::now();
    for _ in 0..steps {
        for (k, (v, p)) in viewers.iter().zip(seen.iter_mut()).enumerate() {
            perceive_into(v, &shapes, Some(&grid), &settings, p);
            let n = planners.len();
            sink += planners[k % n].plan(p).turn_deg;
        }
    }
    let planned_ns = t1.elapsed().as_nanos() as f64 / (agents * steps) as f64;
    if args.has("--json") {
        crate::out!(
            "{}",
            serde_json::json!({"agents": agents, "obstacles": obstacles, "steps": steps,
                "ns_per_perception": perception_ns, "ns_per_perception_and_plan": planned_ns, "checksum": sink})
        );
    } else {
        crate::out!(
            "{agents} agents, {obstacles} obstacles, {steps} steps: perception {perception_ns:.0} ns, \
perception + fuzzy decision {planned_ns:.0} ns per agent-step (checksum {sink:.3})"
        );
    }
    Ok(())
}
