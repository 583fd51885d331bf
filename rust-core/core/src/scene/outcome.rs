//! How a walk ended, and the numbers that say how well it went.

use serde::Serialize;

/// How a walk ended: of the character in the [`super::world::World`], or of the planner's point
/// agent in a trial ([`crate::planner::trial`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Reached,
    Collision,
    /// No progress towards the goal for [`super::world::SimSettings::stuck_after_s`] (in a trial,
    /// [`crate::planner::trial::TrialSettings::stuck_time`]).
    Stuck,
    Timeout,
}

impl Outcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Collision => "collision",
            Outcome::Stuck => "stuck",
            Outcome::Timeout => "timeout",
        }
    }
}

/// Running measurements of one agent.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AgentMetrics {
    pub path_length_m: f64,
    pub collisions: u32,
    /// Smallest gap between the agent's disk and any obstacle, m (infinite when none seen).
    pub min_clearance_m: f64,
    pub transitions: u32,
    /// Sum of the equation (2) costs of the switches made.
    pub transition_cost_sum: f64,
    /// Sum over steps of the horizontal displacement of planted feet, m, and the number of
    /// foot-steps counted.
    pub skate_sum_m: f64,
    pub skate_samples: u64,
}

impl AgentMetrics {
    pub fn new() -> AgentMetrics {
        AgentMetrics {
            min_clearance_m: f64::INFINITY,
            ..AgentMetrics::default()
        }
    }

    /// Mean horizontal slide of a planted foot per simulation frame, millimetres.
    pub fn foot_skate_mm_per_frame(&self) -> f64 {
        if self.skate_samples == 0 {
            0.0
        } else {
            1000.0 * self.skate_sum_m / self.skate_samples as f64
        }
    }

    /// Mean equation (2) cost per switch.
    pub fn mean_transition_cost(&self) -> f64 {
        if self.transitions == 0 {
            0.0
        } else {
            self.transition_cost_sum / f64::from(self.transitions)
        }
    }
}
