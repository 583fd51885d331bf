//! Every knob of pure-RL training, recorded in the planner file so that training again with the
//! same values, database, density and seed reproduces the file byte for byte.

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

use crate::error::check_within;

/// Hyperparameters of the pure-RL planner: the Q-learning machinery (α, γ, ε as in the
/// animation controller's equation (5)), the reward terms and the episode settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PureRlConfig {
    /// Training episodes (one start-to-goal attempt each).
    pub episodes: u32,
    /// Distinct seeded layouts the episodes cycle through (`scene_gen::generate`).
    pub layouts: u32,
    /// Decisions (interval switches) before an episode times out.
    pub max_steps: u32,
    /// Learning rate α of the update `Q ← (1 − α)·Q + α·(R + γ·max Q')`.
    pub alpha: f64,
    /// Discount γ.
    pub gamma: f64,
    /// ε of ε-greedy exploration, decayed linearly over the episodes.
    pub epsilon_start: f64,
    pub epsilon_end: f64,
    /// β of the smoothness term `β·w_i` (w_i the equation (3) weight of the chosen neighbour),
    /// as in equation (4).
    pub beta: f64,
    /// Reward per metre of progress towards the goal (negative when moving away).
    pub progress_reward: f64,
    /// Reward of a collision (ends the episode); negative.
    pub collision_penalty: f64,
    /// Reward of reaching the goal (ends the episode).
    pub reach_bonus: f64,
    /// The goal counts as reached when the agent's centre passes within this distance, m.
    pub goal_radius: f64,
    /// Radius of the agent's disk for collision and clearance, m.
    pub agent_radius: f64,
    /// Obstacles whose clearance exceeds this are not part of the state, m.
    pub sensing_range: f64,
    /// Most states the table may hold; states met beyond it are not learned (they fall back).
    pub max_table_entries: u32,
}

impl Default for PureRlConfig {
    fn default() -> Self {
        PureRlConfig {
            episodes: 100_000,
            layouts: 1000,
            max_steps: 150,
            alpha: 0.2,
            gamma: 0.95,
            epsilon_start: 0.3,
            epsilon_end: 0.02,
            beta: 0.2,
            progress_reward: 1.0,
            collision_penalty: -20.0,
            reach_bonus: 20.0,
            goal_radius: 0.5,
            agent_radius: 0.3,
            sensing_range: 2.5,
            max_table_entries: 2_000_000,
        }
    }
}

/// Largest table a planner file may hold (keeps documents and memory bounded).
pub const MAX_TABLE_ENTRIES: u32 = 4_000_000;

impl FromJson for PureRlConfig {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "episodes",
                "layouts",
                "max_steps",
                "alpha",
                "gamma",
                "epsilon_start",
                "epsilon_end",
                "beta",
                "progress_reward",
                "collision_penalty",
                "reach_bonus",
                "goal_radius",
                "agent_radius",
                "sensing_range",
                "max_table_entries",
            ],
        )?;
        Ok(PureRlConfig {
            episodes: o.field("episodes")?,
            layouts: o.field("layouts")?,
            max_steps: o.field("max_steps")?,
            alpha: o.field("alpha")?,
            gamma: o.field("gamma")?,
            epsilon_start: o.field("epsilon_start")?,
            epsilon_end: o.field("epsilon_end")?,
            beta: o.field("beta")?,
            progress_reward: o.field("progress_reward")?,
            collision_penalty: o.field("collision_penalty")?,
            reach_bonus: o.field("reach_bonus")?,
            goal_radius: o.field("goal_radius")?,
            agent_radius: o.field("agent_radius")?,
            sensing_range: o.field("sensing_range")?,
            max_table_entries: o.field("max_table_entries")?,
        })
    }
}

impl PureRlConfig {
    /// Refuses values that make training meaningless or unbounded, naming the field.
    pub fn validate(&self) -> crate::Result<()> {
        let within = |name, v, lo, hi| check_within("pure-RL config", name, v, lo, hi);
        within("alpha", self.alpha, 1e-9, 1.0)?;
        within("gamma", self.gamma, 0.0, 0.999_999)?;
        within("epsilon_start", self.epsilon_start, 0.0, 1.0)?;
        within("epsilon_end", self.epsilon_end, 0.0, 1.0)?;
        within("beta", self.beta, -1e6, 1e6)?;
        within("progress_reward", self.progress_reward, -1e6, 1e6)?;
        within("collision_penalty", self.collision_penalty, -1e6, 0.0)?;
        within("reach_bonus", self.reach_bonus, 0.0, 1e6)?;
        within("goal_radius", self.goal_radius, 0.01, 100.0)?;
        within("agent_radius", self.agent_radius, 0.0, 10.0)?;
        within("sensing_range", self.sensing_range, 0.1, 100.0)?;
        if self.layouts == 0 {
            crate::bail!("pure-RL config layouts = 0: need at least one training layout");
        }
        if self.max_steps == 0 || self.max_steps > 100_000 {
            crate::bail!(
                "pure-RL config max_steps = {} is outside [1, 100000]",
                self.max_steps
            );
        }
        if self.max_table_entries > MAX_TABLE_ENTRIES {
            crate::bail!(
                "pure-RL config max_table_entries = {} is more than the {MAX_TABLE_ENTRIES} allowed",
                self.max_table_entries
            );
        }
        Ok(())
    }
}

impl ToJson for PureRlConfig {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("episodes", &self.episodes);
        w.field("layouts", &self.layouts);
        w.field("max_steps", &self.max_steps);
        w.field("alpha", &self.alpha);
        w.field("gamma", &self.gamma);
        w.field("epsilon_start", &self.epsilon_start);
        w.field("epsilon_end", &self.epsilon_end);
        w.field("beta", &self.beta);
        w.field("progress_reward", &self.progress_reward);
        w.field("collision_penalty", &self.collision_penalty);
        w.field("reach_bonus", &self.reach_bonus);
        w.field("goal_radius", &self.goal_radius);
        w.field("agent_radius", &self.agent_radius);
        w.field("sensing_range", &self.sensing_range);
        w.field("max_table_entries", &self.max_table_entries);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn defaults_are_valid_and_bad_values_are_named() {
        PureRlConfig::default().validate().unwrap();
        let bad = PureRlConfig {
            gamma: 1.0,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().message().contains("gamma"));
        let bad = PureRlConfig {
            alpha: f64::NAN,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().message().contains("alpha"));
        let bad = PureRlConfig {
            layouts: 0,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().message().contains("layouts"));
        let bad = PureRlConfig {
            collision_penalty: 5.0,
            ..Default::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .message()
            .contains("collision_penalty"));
    }
}
