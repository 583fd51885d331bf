//! The paper's experiments (§4, Fig. 2, Table 1): many seeded random layouts of each density,
//! every planner walked through the same layouts, aggregated into honest figures.

use std::sync::Arc;

use glam::DVec2;
use serde::Serialize;

use super::character::Character;
use super::world::{SimSettings, World};
use crate::geometry::visibility::shortest_path_length;
use crate::planner::fuzzy_planner::FuzzyPlanner;
use crate::planner::pure_rl::planner::PureRlPlanner;
use crate::scene::document::Scene;
use crate::scene::generator::{generate, Density};
use crate::scene::outcome::Outcome;

/// One walk through one layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    pub seed: u64,
    pub outcome: Outcome,
    pub time_s: f64,
    pub path_length_m: f64,
    /// Walked over shortest collision-free path; `None` unless the goal was reached.
    pub path_length_ratio: Option<f64>,
    pub collisions: u32,
    pub foot_skate_mm_per_frame: f64,
    pub transition_cost: f64,
    pub trajectory: Vec<[f64; 4]>,
}

/// Aggregates over the runs of one planner in one density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub runs: usize,
    /// Reached the goal without any collision, fraction of runs.
    pub success_rate: f64,
    /// Runs that ended in a collision.
    pub collisions: usize,
    pub stuck: usize,
    pub timeouts: usize,
    /// Mean over the successful runs.
    pub mean_time_s: Option<f64>,
    /// Mean over the successful runs.
    pub path_length_ratio: Option<f64>,
    pub foot_skate_mm_per_frame: f64,
    pub transition_cost: f64,
}

/// Walks the fuzzy + RL character through one scene.
pub fn run_fuzzy_rl(
    scene: &Scene,
    character: &Arc<Character>,
    planner: &FuzzyPlanner,
    settings: SimSettings,
) -> crate::Result<RunResult> {
    run(scene, character, planner, None, settings)
}

/// Walks the character through one scene with the pure-RL baseline choosing the intervals.
pub fn run_pure_rl(
    scene: &Scene,
    character: &Arc<Character>,
    pure: &Arc<PureRlPlanner>,
    settings: SimSettings,
) -> crate::Result<RunResult> {
    run(scene, character, &FuzzyPlanner::default(), Some(pure), settings)
}

fn run(
    scene: &Scene,
    character: &Arc<Character>,
    planner: &FuzzyPlanner,
    pure: Option<&Arc<PureRlPlanner>>,
    settings: SimSettings,
) -> crate::Result<RunResult> {
    let mut world = World::new(scene.clone(), Arc::clone(character), planner, settings)?;
    if let Some(p) = pure {
        world.use_pure_rl(Arc::clone(p));
    }
    while !world.finished() {
        world.step();
    }
    let agent = &world.agents()[0];
    let outcome = agent.outcome().unwrap_or(Outcome::Timeout);
    let m = &agent.metrics;
    let shortest = shortest_path_length(
        DVec2::from(scene.agent.position),
        DVec2::from(scene.goal),
        world.obstacles(),
        settings.agent_radius_m,
    );
    let path_length_ratio = match (outcome, shortest) {
        (Outcome::Reached, Some(s)) if s > 1e-9 => Some(m.path_length_m / s),
        _ => None,
    };
    Ok(RunResult {
        seed: scene.seed,
        outcome,
        time_s: agent.trajectory.last().map_or(world.time(), |p| p[0]),
        path_length_m: m.path_length_m,
        path_length_ratio,
        collisions: m.collisions,
        foot_skate_mm_per_frame: m.foot_skate_mm_per_frame(),
        transition_cost: m.mean_transition_cost(),
        trajectory: agent.trajectory.clone(),
    })
}

/// The layouts of one density: seeds `seed, seed + 1, …`.
pub fn layouts(density: Density, runs: usize, seed: u64) -> Vec<Scene> {
    (0..runs as u64)
        .map(|k| generate(density, seed.wrapping_add(k)))
        .collect()
}

pub fn summarize(results: &[RunResult]) -> Summary {
    let n = results.len();
    let count = |o: Outcome| results.iter().filter(|r| r.outcome == o).count();
    let ok: Vec<&RunResult> = results
        .iter()
        .filter(|r| r.outcome == Outcome::Reached && r.collisions == 0)
        .collect();
    let mean = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let all_mean = |f: fn(&RunResult) -> f64| {
        if n == 0 {
            0.0
        } else {
            results.iter().map(f).sum::<f64>() / n as f64
        }
    };
    Summary {
        runs: n,
        success_rate: if n == 0 { 0.0 } else { ok.len() as f64 / n as f64 },
        collisions: count(Outcome::Collision),
        stuck: count(Outcome::Stuck),
        timeouts: count(Outcome::Timeout),
        mean_time_s: mean(ok.iter().map(|r| r.time_s).collect()),
        path_length_ratio: mean(ok.iter().filter_map(|r| r.path_length_ratio).collect()),
        foot_skate_mm_per_frame: all_mean(|r| r.foot_skate_mm_per_frame),
        transition_cost: all_mean(|r| r.transition_cost),
    }
}

/// Trajectories of two planners over one layout as an SVG picture (like the paper's Fig. 2):
/// obstacles grey, fuzzy + RL blue, pure RL orange, start and goal marked.
pub fn trajectory_svg(scene: &Scene, runs: &[(&str, &RunResult)]) -> String {
    use std::fmt::Write as _;
    let (mut lo, mut hi) = (
        DVec2::from(scene.agent.position).min(DVec2::from(scene.goal)),
        DVec2::from(scene.agent.position).max(DVec2::from(scene.goal)),
    );
    let shapes: Vec<_> = scene.obstacles.iter().filter_map(|o| o.shape().ok()).collect();
    for s in &shapes {
        let (a, b) = s.aabb();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    for (_, r) in runs {
        for p in &r.trajectory {
            lo = lo.min(DVec2::new(p[1], p[2]));
            hi = hi.max(DVec2::new(p[1], p[2]));
        }
    }
    let (lo, hi) = (lo - DVec2::splat(1.0), hi + DVec2::splat(1.0));
    let scale = 600.0 / (hi - lo).max_element().max(1e-6);
    let size = (hi - lo) * scale;
    // Ground y points up: the picture's y is flipped.
    let xy = |p: DVec2| ((p.x - lo.x) * scale, (hi.y - p.y) * scale);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.0} {:.0}"><rect width="100%" height="100%" fill="white"/>"#,
        size.x, size.y, size.x, size.y
    );
    for s in &shapes {
        let points: Vec<String> = crate::geometry::visibility::inflated_outline(s, 0.0)
            .iter()
            .map(|p| {
                let (x, y) = xy(*p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="#9aa0a6"/>"##,
            points.join(" ")
        );
    }
    for ((name, r), colour) in runs.iter().zip(["#1f77b4", "#ff7f0e", "#2ca02c"]) {
        let points: Vec<String> = r
            .trajectory
            .iter()
            .map(|p| {
                let (x, y) = xy(DVec2::new(p[1], p[2]));
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"><title>{name}: {}</title></polyline>"#,
            points.join(" "),
            r.outcome.as_str()
        );
    }
    for (p, colour) in [
        (DVec2::from(scene.agent.position), "#333"),
        (DVec2::from(scene.goal), "#2ca02c"),
    ] {
        let (x, y) = xy(p);
        let _ = writeln!(out, r#"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{colour}"/>"#);
    }
    out.push_str("</svg>\n");
    out
}
