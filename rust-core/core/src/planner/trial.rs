//! One scene walked by a point agent steered by the planner alone: the planner's own
//! measurement (success, collision, path length against the shortest collision-free path).

use glam::DVec2;

use super::fuzzy_planner::FuzzyPlanner;
use super::point_agent::PointAgent;
use crate::geometry::perception::Viewer;
use crate::geometry::{
    perceive_into, shortest_path_length, Perception, PerceptionSettings, Shape, SpatialGrid,
};
use crate::scene::document::Scene;
pub use crate::scene::outcome::Outcome;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialSettings {
    pub dt: f64,
    /// Give up after this long, s.
    pub time_limit: f64,
    /// Reached within this distance of the goal, m.
    pub goal_radius: f64,
    /// `stuck` when the agent moved less than `stuck_distance` in `stuck_time` seconds.
    pub stuck_time: f64,
    pub stuck_distance: f64,
    pub perception: PerceptionSettings,
}

impl Default for TrialSettings {
    fn default() -> Self {
        TrialSettings {
            dt: 1.0 / 30.0,
            time_limit: 120.0,
            goal_radius: 0.5,
            stuck_time: 10.0,
            stuck_distance: 0.5,
            perception: PerceptionSettings::default(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    pub outcome: Outcome,
    pub time_s: f64,
    pub path_length_m: f64,
    /// Distance left to the goal at the end, m (at most the goal radius when reached).
    pub remaining_m: f64,
    /// Shortest collision-free path for the agent's disk (visibility graph), m.
    pub shortest_path_m: Option<f64>,
    /// Smallest gap between the agent's disk and any obstacle, m.
    pub min_clearance_m: f64,
    /// Time spent wall following, s.
    pub wall_following_s: f64,
    /// `[t, x, y, heading_deg]` every `record_every` steps (empty when 0).
    pub trajectory: Vec<[f64; 4]>,
}

impl TrialResult {
    /// Path walked over the shortest collision-free path (NaN when that is unknown). The walk
    /// ends within the goal radius; the straight remainder is added so that a perfect walk
    /// scores 1 rather than slightly less.
    pub fn path_length_ratio(&self) -> f64 {
        match self.shortest_path_m {
            Some(s) if s > 0.0 => (self.path_length_m + self.remaining_m) / s,
            _ => f64::NAN,
        }
    }
}

/// Walks the scene's main agent to its goal with `planner` (reset first).
pub fn run_trial(
    scene: &Scene,
    planner: &mut FuzzyPlanner,
    settings: &TrialSettings,
    record_every: usize,
) -> crate::Result<TrialResult> {
    let shapes = scene
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| o.shape().map_err(|e| e.context(format!("scene.obstacles[{i}]"))))
        .collect::<crate::Result<Vec<Shape>>>()?;
    let grid = SpatialGrid::new(&shapes, 2.0);
    let radius = settings.perception.agent_radius;
    let start = DVec2::from(scene.agent.position);
    let goal = DVec2::from(scene.goal);
    let mut agent = PointAgent::new(start, scene.agent.heading_deg);
    planner.reset();
    let mut seen = Perception::default();
    let mut result = TrialResult {
        outcome: Outcome::Timeout,
        time_s: 0.0,
        path_length_m: 0.0,
        remaining_m: (goal - start).length(),
        shortest_path_m: shortest_path_length(start, goal, &shapes, radius),
        min_clearance_m: f64::INFINITY,
        wall_following_s: 0.0,
        trajectory: Vec::new(),
    };
    let steps = (settings.time_limit / settings.dt).ceil() as usize;
    let stuck_steps = (settings.stuck_time / settings.dt).ceil().max(1.0) as usize;
    let mut stuck_anchor = (0usize, start);
    for step in 0..=steps {
        let t = step as f64 * settings.dt;
        if record_every > 0 && step % record_every == 0 {
            result
                .trajectory
                .push([t, agent.position.x, agent.position.y, agent.heading_deg]);
        }
        let viewer = Viewer {
            position: agent.position,
            heading_deg: agent.heading_deg,
            goal,
            skip: None,
        };
        perceive_into(&viewer, &shapes, Some(&grid), &settings.perception, &mut seen);
        result.remaining_m = seen.goal_distance;
        if let Some(n) = seen.nearest {
            result.min_clearance_m = result.min_clearance_m.min(n.clearance);
            if n.clearance < 0.0 {
                result.outcome = Outcome::Collision;
                result.time_s = t;
                return Ok(result);
            }
        }
        if seen.goal_distance <= settings.goal_radius {
            result.outcome = Outcome::Reached;
            result.time_s = t;
            return Ok(result);
        }
        if step >= stuck_anchor.0 + stuck_steps {
            if (agent.position - stuck_anchor.1).length() < settings.stuck_distance {
                result.outcome = Outcome::Stuck;
                result.time_s = t;
                return Ok(result);
            }
            stuck_anchor = (step, agent.position);
        }
        if step == steps {
            break;
        }
        let command = planner.plan(&seen);
        if planner.trace().wall_following {
            result.wall_following_s += settings.dt;
        }
        result.path_length_m += agent.step(&command, settings.dt);
    }
    result.time_s = steps as f64 * settings.dt;
    Ok(result)
}
