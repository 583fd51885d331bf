//! Every knob of training, recorded in the policy file so that a policy says how it was made
//! and `stride train` with the same values reproduces it byte for byte.

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{variant_index, FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

use super::mdp::TaskScales;
use crate::error::check_within;

/// Which value equation (5) bootstraps from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// `Q(s_t, a_t)` with `a_t` the action actually taken next (on-policy SARSA).
    Sarsa,
    /// `max_a Q(s_t, a)`: what the paper's equation (5) writes (off-policy Q-learning).
    Q,
}

impl Algorithm {
    pub fn parse(name: &str) -> crate::Result<Self> {
        match name {
            "sarsa" => Ok(Algorithm::Sarsa),
            "q" => Ok(Algorithm::Q),
            other => crate::bail!("unknown algorithm '{other}' (expected 'sarsa' or 'q')"),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Sarsa => "sarsa",
            Algorithm::Q => "q",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Hyperparameters {
    pub algorithm: Algorithm,
    pub seed: u64,
    pub episodes: u32,
    /// Decisions (interval switches) per episode.
    pub steps_per_episode: u32,
    /// A command is held for `hold_min..=hold_max` decisions, then changed.
    pub hold_min: u32,
    pub hold_max: u32,
    /// Learning rate α of equation (5).
    pub alpha: f64,
    /// Discount γ of equation (5).
    pub gamma: f64,
    /// ε of ε-greedy exploration, decayed linearly from `epsilon_start` to `epsilon_end`.
    pub epsilon_start: f64,
    pub epsilon_end: f64,
    /// β and δ of equation (4).
    pub beta: f64,
    pub delta: f64,
    /// Error that counts as one unit in the task error (reward and score).
    pub speed_scale_mps: f64,
    pub heading_scale_deg: f64,
    /// Size of the cells in which visited states are sampled: one sampled state per cell.
    pub state_cell_mps: f64,
    pub state_cell_deg: f64,
    /// Start each new sampled state's Q values from the one-move model value (reward of the
    /// move plus the discounted value of average weights thereafter) instead of 0.
    pub model_prior: bool,
}

impl FromJson for Algorithm {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        Ok([Algorithm::Sarsa, Algorithm::Q][variant_index(value, at, &["sarsa", "q"])?])
    }
}

impl FromJson for Hyperparameters {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "algorithm",
                "seed",
                "episodes",
                "steps_per_episode",
                "hold_min",
                "hold_max",
                "alpha",
                "gamma",
                "epsilon_start",
                "epsilon_end",
                "beta",
                "delta",
                "speed_scale_mps",
                "heading_scale_deg",
                "state_cell_mps",
                "state_cell_deg",
                "model_prior",
            ],
        )?;
        Ok(Hyperparameters {
            algorithm: o.field("algorithm")?,
            seed: o.field("seed")?,
            episodes: o.field("episodes")?,
            steps_per_episode: o.field("steps_per_episode")?,
            hold_min: o.field("hold_min")?,
            hold_max: o.field("hold_max")?,
            alpha: o.field("alpha")?,
            gamma: o.field("gamma")?,
            epsilon_start: o.field("epsilon_start")?,
            epsilon_end: o.field("epsilon_end")?,
            beta: o.field("beta")?,
            delta: o.field("delta")?,
            speed_scale_mps: o.field("speed_scale_mps")?,
            heading_scale_deg: o.field("heading_scale_deg")?,
            state_cell_mps: o.field("state_cell_mps")?,
            state_cell_deg: o.field("state_cell_deg")?,
            model_prior: o.field("model_prior")?,
        })
    }
}

impl Hyperparameters {
    /// The defaults. `δ` is chosen so that, with the improvement-shaped task success, the
    /// expected return weighs a unit of task error against a switch of average cost the way
    /// the evaluation score does (docs/policy.md, "Choosing β and δ").
    pub fn defaults_for_k(k: usize) -> Self {
        let gamma = 0.8;
        let k = k.max(1) as f64;
        Self {
            // The paper's equation (5) as the paper names it (the shipped default policy was
            // trained with `Algorithm::Q`: docs/policy.md).
            algorithm: Algorithm::Sarsa,
            seed: 1,
            episodes: 100_000,
            steps_per_episode: 48,
            hold_min: 2,
            hold_max: 8,
            alpha: 0.2,
            gamma,
            epsilon_start: 0.3,
            epsilon_end: 0.02,
            beta: 1.0,
            delta: gamma / ((1.0 - gamma) * k),
            speed_scale_mps: 0.5,
            heading_scale_deg: 30.0,
            state_cell_mps: 0.5,
            state_cell_deg: 20.0,
            model_prior: true,
        }
    }

    pub fn scales(&self) -> TaskScales {
        TaskScales {
            speed_mps: self.speed_scale_mps,
            heading_deg: self.heading_scale_deg,
        }
    }

    /// Refuses values that would make training meaningless or unbounded.
    pub fn validate(&self) -> crate::Result<()> {
        let unit = |name, v, lo, hi| check_within("hyperparameter", name, v, lo, hi);
        unit("alpha", self.alpha, 1e-9, 1.0)?;
        unit("gamma", self.gamma, 0.0, 0.999_999)?;
        unit("epsilon_start", self.epsilon_start, 0.0, 1.0)?;
        unit("epsilon_end", self.epsilon_end, 0.0, 1.0)?;
        unit("beta", self.beta, -1e6, 1e6)?;
        unit("delta", self.delta, -1e6, 1e6)?;
        unit("speed_scale_mps", self.speed_scale_mps, 1e-6, 1e3)?;
        unit("heading_scale_deg", self.heading_scale_deg, 1e-6, 1e3)?;
        unit("state_cell_mps", self.state_cell_mps, 0.01, 10.0)?;
        unit("state_cell_deg", self.state_cell_deg, 0.1, 360.0)?;
        if self.steps_per_episode == 0 || self.steps_per_episode > 100_000 {
            crate::bail!(
                "hyperparameter steps_per_episode = {} is outside [1, 100000]",
                self.steps_per_episode
            );
        }
        if self.hold_min == 0 || self.hold_max < self.hold_min {
            crate::bail!(
                "hyperparameters hold_min = {}, hold_max = {}: need 1 <= hold_min <= hold_max",
                self.hold_min,
                self.hold_max
            );
        }
        Ok(())
    }
}

impl ToJson for Algorithm {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(match self {
            Algorithm::Sarsa => "sarsa",
            Algorithm::Q => "q",
        });
    }
}

impl ToJson for Hyperparameters {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("algorithm", &self.algorithm);
        w.field("seed", &self.seed);
        w.field("episodes", &self.episodes);
        w.field("steps_per_episode", &self.steps_per_episode);
        w.field("hold_min", &self.hold_min);
        w.field("hold_max", &self.hold_max);
        w.field("alpha", &self.alpha);
        w.field("gamma", &self.gamma);
        w.field("epsilon_start", &self.epsilon_start);
        w.field("epsilon_end", &self.epsilon_end);
        w.field("beta", &self.beta);
        w.field("delta", &self.delta);
        w.field("speed_scale_mps", &self.speed_scale_mps);
        w.field("heading_scale_deg", &self.heading_scale_deg);
        w.field("state_cell_mps", &self.state_cell_mps);
        w.field("state_cell_deg", &self.state_cell_deg);
        w.field("model_prior", &self.model_prior);
        w.end_object();
    }
}
