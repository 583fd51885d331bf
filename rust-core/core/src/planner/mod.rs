//! The layered fuzzy motion planner (paper section 3.1): perception in, a desired turn and
//! speed out. Goal seeking is masked by obstacle avoidance, a speed layer picks walk, run or
//! sprint, a hysteresis breaks the dead-ahead tie and a wall follower escapes U-shaped traps.
//! See `docs/planner.md`.

pub mod dead_ahead;
pub mod evaluation;
pub mod fuzzy_planner;
pub mod point_agent;
pub mod pure_rl;
pub mod trap_escape;
pub mod trial;

#[cfg(test)]
mod scenario_tests;

pub use evaluation::{evaluate_density, EvaluationSummary};
pub use fuzzy_planner::{Command, FuzzyPlanner, PlanTrace, PlannerConfig, DEFAULT_ENGINE_FLL};
pub use point_agent::{PointAgent, PointAgentLimits};
pub use trial::{run_trial, Outcome, TrialResult, TrialSettings};
