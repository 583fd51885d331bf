//! Judging a policy against baselines on held-out command sequences.
//!
//! Every controller drives the same sequences (same start intervals, same planner-like
//! commands, drawn from a stream training never uses) and is scored per decision on
//! - `heading_error_deg`: mean |turn still to make| after the move,
//! - `speed_error_mps`: mean |commanded − current speed| after the move,
//! - `transition_cost`: mean equation (2) cost of the switches made,
//! - `score = heading_error_deg / 30 + speed_error_mps / 0.5 + transition_cost / c̄`, with c̄
//!   the database's mean neighbour cost. Lower is better (docs/policy.md).

use serde::Serialize;

use super::command::CommandSampler;
use super::environment::TaskEnv;
use super::lookup::PolicyLookup;
use super::mdp::{check_db, mean_neighbor_cost, TaskState};
use crate::io::json_writer::{JsonWriter, ToJson};
use crate::motion::database::MotionDb;
use crate::scene::rng::PolicyRng;

/// Units of the score's error terms.
pub const SCORE_HEADING_DEG: f64 = 30.0;
pub const SCORE_SPEED_MPS: f64 = 0.5;
/// Seed of the held-out sequences: a label no training stream uses.
pub const EVAL_SEED: u64 = 0x5EED_E7A1_0000_0001;
const LABEL_COMMANDS: u64 = 101;
const LABEL_STARTS: u64 = 102;
const LABEL_RANDOM: u64 = 103;

/// How the held-out sequences are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalConfig {
    pub seed: u64,
    pub sequences: u32,
    pub steps_per_sequence: u32,
    pub hold_min: u32,
    pub hold_max: u32,
}

impl Default for EvalConfig {
    fn default() -> Self {
        Self {
            seed: EVAL_SEED,
            sequences: 400,
            steps_per_sequence: 48,
            hold_min: 2,
            hold_max: 8,
        }
    }
}

/// Who picks the next interval.
#[derive(Debug, Clone, Copy)]
pub enum Controller<'a> {
    Policy(&'a PolicyLookup),
    /// A uniformly random neighbour.
    Random,
    /// The most similar neighbour (lowest equation (2) cost).
    GreedySimilarity,
    /// The neighbour whose motion brings speed and heading closest to the command in one move.
    GreedyTask,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    pub score: f64,
    pub heading_error_deg: f64,
    pub speed_error_mps: f64,
    pub transition_cost: f64,
    /// Decisions evaluated.
    pub decisions: u64,
}

/// The policy and the three baselines on the same sequences.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvalReport {
    pub policy: Metrics,
    pub random: Metrics,
    pub greedy_similarity: Metrics,
    pub greedy_task: Metrics,
}

impl EvalReport {
    pub fn run(db: &MotionDb, policy: &PolicyLookup, config: EvalConfig) -> crate::Result<Self> {
        Ok(Self {
            policy: evaluate(db, Controller::Policy(policy), config)?,
            random: evaluate(db, Controller::Random, config)?,
            greedy_similarity: evaluate(db, Controller::GreedySimilarity, config)?,
            greedy_task: evaluate(db, Controller::GreedyTask, config)?,
        })
    }

    /// `(name, metrics)` in the order of the JSON output.
    pub fn rows(&self) -> [(&'static str, Metrics); 4] {
        [
            ("policy", self.policy),
            ("random", self.random),
            ("greedy_similarity", self.greedy_similarity),
            ("greedy_task", self.greedy_task),
        ]
    }
}

/// Runs `controller` over the held-out sequences of `config`.
pub fn evaluate(db: &MotionDb, controller: Controller<'_>, config: EvalConfig) -> crate::Result<Metrics> {
    check_db(db)?;
    let mut env = TaskEnv::new(
        CommandSampler::new(
            PolicyRng::derived(config.seed, LABEL_COMMANDS),
            config.hold_min,
            config.hold_max,
        ),
        PolicyRng::derived(config.seed, LABEL_STARTS),
    );
    let mut random = PolicyRng::derived(config.seed, LABEL_RANDOM);
    let (mut heading, mut speed, mut cost, mut decisions) = (0.0, 0.0, 0.0, 0u64);
    for _ in 0..config.sequences {
        env.reset(db);
        for _ in 0..config.steps_per_sequence {
            let (interval, state) = env.observe(db);
            let neighbors = &db.intervals[interval].neighbors;
            if neighbors.is_empty() {
                break;
            }
            let action = match controller {
                Controller::Policy(lookup) => lookup.best_action(interval, state).unwrap_or(0),
                Controller::Random => random.below(neighbors.len()),
                Controller::GreedySimilarity => lowest_cost(db, interval),
                Controller::GreedyTask => best_one_step(db, interval, state),
            };
            let Some(mv) = env.step(db, action) else { break };
            heading += mv.after.heading_error_deg.abs();
            speed += mv.after.speed_error_mps.abs();
            cost += mv.cost;
            decisions += 1;
        }
    }
    let n = decisions.max(1) as f64;
    let (heading, speed, cost) = (heading / n, speed / n, cost / n);
    Ok(Metrics {
        score: heading / SCORE_HEADING_DEG + speed / SCORE_SPEED_MPS + cost / mean_neighbor_cost(db),
        heading_error_deg: heading,
        speed_error_mps: speed,
        transition_cost: cost,
        decisions,
    })
}

fn lowest_cost(db: &MotionDb, interval: usize) -> usize {
    let neighbors = &db.intervals[interval].neighbors;
    (0..neighbors.len())
        .min_by(|&a, &b| neighbors[a].cost.total_cmp(&neighbors[b].cost))
        .unwrap_or(0)
}

fn best_one_step(db: &MotionDb, interval: usize, state: TaskState) -> usize {
    let from = &db.intervals[interval];
    let error = |a: usize| {
        let after = state.after(from, &db.intervals[from.neighbors[a].id]);
        after.speed_error_mps.abs() / SCORE_SPEED_MPS + after.heading_error_deg.abs() / SCORE_HEADING_DEG
    };
    (0..from.neighbors.len())
        .min_by(|&a, &b| error(a).total_cmp(&error(b)))
        .unwrap_or(0)
}

impl ToJson for Metrics {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("score", &self.score);
        w.field("heading_error_deg", &self.heading_error_deg);
        w.field("speed_error_mps", &self.speed_error_mps);
        w.field("transition_cost", &self.transition_cost);
        w.field("decisions", &self.decisions);
        w.end_object();
    }
}

impl ToJson for EvalReport {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("policy", &self.policy);
        w.field("random", &self.random);
        w.field("greedy_similarity", &self.greedy_similarity);
        w.field("greedy_task", &self.greedy_task);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::{clip_db, synthetic_db};
    use crate::policy::hyperparameters::Hyperparameters;
    use crate::policy::trainer::Trainer;
    use stride_test::stride_test;

    #[stride_test]
    fn trained_policy_beats_every_baseline_on_a_synthetic_db() {
        beats_every_baseline(synthetic_db(5, 5, 4, 11), 10_000);
    }

    #[stride_test]
    fn trained_policy_beats_every_baseline_on_a_clip_shaped_db() {
        beats_every_baseline(clip_db(12, 6, 5, 11), 10_000);
    }

    #[stride_test]
    fn every_controller_sees_the_same_sequences() {
        let db = clip_db(4, 3, 3, 1);
        let config = EvalConfig {
            sequences: 10,
            ..EvalConfig::default()
        };
        let a = evaluate(&db, Controller::GreedyTask, config).unwrap();
        assert_eq!(a, evaluate(&db, Controller::GreedyTask, config).unwrap());
        assert_eq!(a.decisions, 10 * 48);
        // greedy_task minimizes the one-move task error, so no controller beats it on that
        // for the first move; over whole sequences random is far worse.
        let r = evaluate(&db, Controller::Random, config).unwrap();
        assert!(r.speed_error_mps > a.speed_error_mps);
        let s = evaluate(&db, Controller::GreedySimilarity, config).unwrap();
        assert!(s.transition_cost < r.transition_cost);
    }

    fn beats_every_baseline(db: MotionDb, episodes: u32) {
        let mut hp = Hyperparameters::defaults_for_k(db.k);
        hp.episodes = episodes;
        let mut trainer = Trainer::new(db.clone(), hp).unwrap();
        trainer.train_all();
        let policy = trainer.to_policy();
        let lookup = PolicyLookup::new(&policy, &db).unwrap();
        let report = EvalReport::run(&db, &lookup, EvalConfig::default()).unwrap();
        for (name, m) in report.rows() {
            eprintln!(
                "{name:18} score {:.3} heading {:.2} speed {:.3} cost {:.3}",
                m.score, m.heading_error_deg, m.speed_error_mps, m.transition_cost
            );
        }
        for (name, m) in &report.rows()[1..] {
            assert!(
                report.policy.score < m.score,
                "policy {:?} vs {name} {:?}",
                report.policy,
                m
            );
        }
    }
}
