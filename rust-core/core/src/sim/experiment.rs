//! The paper's experiments (§4, Fig. 2, Table 1): many seeded random layouts of each density,
//! every planner walked through the same layouts, aggregated into honest figures.

use std::sync::Arc;

use glam::DVec2;
use serde::Serialize;

use super::character::Character;
use super::outcome::Outcome;
use super::scene::Scene;
use super::scene_gen::{generate, Density};
use super::world::{SimSettings, World};
use crate::geometry::visibility::shortest_path_length;
use crate::planner::fuzzy_planner::FuzzyPlanner;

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
    let mut world = World::new(scene.clone(), Arc::clone(character), planner, settings)?;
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
