//! The animation controller for the page: load a policy against a database and choose the
//! next interval ([`RawPolicy`]), or train one in slices from a Web Worker with a progress bar
//! ([`RawTrainer`]); the same seed gives the same policy as `stride train`.

use stride_core::io::json_writer::JsonWriter;
use stride_core::motion::database::MotionDb;
use stride_core::policy::evaluation::{EvalConfig, EvalReport};
use stride_core::policy::hyperparameters::{Algorithm, Hyperparameters};
use stride_core::policy::lookup::PolicyLookup;
use stride_core::policy::mdp::{check_db, TaskState};
use stride_core::policy::trainer::Trainer;
use wasm_bindgen::prelude::*;

use crate::js_error;

/// Values per learning-curve point in [`RawTrainer::curve`]: episode, mean reward, heading
/// error (deg), speed error (m/s), transition cost, epsilon, sampled states.
const CURVE_COLUMNS: usize = 7;

/// Parses and validates a `stride-motion-db` document.
fn parse_db(db_json: &str) -> Result<MotionDb, stride_core::Error> {
    let db = MotionDb::from_json(db_json)?;
    check_db(&db)?;
    Ok(db)
}

/// A trained policy ready to drive agents.
#[wasm_bindgen]
#[derive(Debug)]
pub struct RawPolicy {
    db: MotionDb,
    lookup: PolicyLookup,
}

#[wasm_bindgen]
impl RawPolicy {
    /// Parses the database and the policy and checks they belong together; a malformed or
    /// mismatched policy throws an `Error` saying what is wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(db_json: &str, policy_json: &str) -> Result<RawPolicy, JsError> {
        let db = parse_db(db_json).map_err(js_error)?;
        let lookup = PolicyLookup::from_json(policy_json, &db).map_err(js_error)?;
        Ok(RawPolicy { db, lookup })
    }

    /// The interval to play after `interval` given the speed error (commanded − current,
    /// m/s) and heading error (turn still to make, deg, + = left); −1 when there is none.
    #[wasm_bindgen(js_name = chooseNext)]
    pub fn choose_next(&self, interval: usize, speed_error_mps: f64, heading_error_deg: f64) -> i32 {
        let state = TaskState {
            speed_error_mps,
            heading_error_deg,
        };
        self.lookup
            .choose_next(interval, state)
            .map_or(-1, |i| i32::try_from(i).unwrap_or(-1))
    }

    /// The policy and the three baselines on `sequences` held-out command sequences, as the
    /// JSON `stride eval-policy --json` prints.
    pub fn evaluate(&self, sequences: u32) -> Result<String, JsError> {
        let config = EvalConfig {
            sequences: sequences.max(1),
            ..EvalConfig::default()
        };
        let report = EvalReport::run(&self.db, &self.lookup, config).map_err(js_error)?;
        Ok(JsonWriter::to_string(&report))
    }

    pub fn intervals(&self) -> usize {
        self.lookup.intervals()
    }
}

/// Training in slices, so a Web Worker can post progress between them.
#[wasm_bindgen]
#[derive(Debug)]
pub struct RawTrainer(Trainer);

#[wasm_bindgen]
impl RawTrainer {
    /// `algorithm` is `"sarsa"` (the paper's eq. 5, the core's default) or `"q"` (the max target); `episodes` 0
    /// means the default number.
    #[wasm_bindgen(constructor)]
    pub fn new(db_json: &str, seed: u64, episodes: u32, algorithm: &str) -> Result<RawTrainer, JsError> {
        let db = parse_db(db_json).map_err(js_error)?;
        let mut hp = Hyperparameters::defaults_for_k(db.k);
        hp.seed = seed;
        if episodes > 0 {
            hp.episodes = episodes;
        }
        hp.algorithm = Algorithm::parse(algorithm).map_err(js_error)?;
        Ok(RawTrainer(Trainer::new(db, hp).map_err(js_error)?))
    }

    /// Runs up to `n` more episodes; returns the fraction done in `[0, 1]`.
    #[wasm_bindgen(js_name = trainEpisodes)]
    pub fn train_episodes(&mut self, n: u32) -> f64 {
        self.0.train_episodes(n)
    }

    #[wasm_bindgen(js_name = isDone)]
    pub fn is_done(&self) -> bool {
        self.0.is_done()
    }

    #[wasm_bindgen(js_name = episodesDone)]
    pub fn episodes_done(&self) -> u32 {
        self.0.episodes_done()
    }

    #[wasm_bindgen(js_name = episodesTotal)]
    pub fn episodes_total(&self) -> u32 {
        self.0.hyperparameters().episodes
    }

    /// Values per point of [`RawTrainer::curve`].
    #[wasm_bindgen(js_name = curveColumns)]
    pub fn curve_columns() -> usize {
        CURVE_COLUMNS
    }

    /// The learning-curve points so far, flattened, `curveColumns()` values each: episode,
    /// mean reward, heading error (deg), speed error (m/s), transition cost, epsilon,
    /// sampled states.
    pub fn curve(&self) -> Vec<f64> {
        self.0
            .curve()
            .iter()
            .flat_map(|p| {
                [
                    f64::from(p.episode),
                    p.mean_reward,
                    p.heading_error_deg,
                    p.speed_error_mps,
                    p.transition_cost,
                    p.epsilon,
                    p.sampled_states as f64,
                ]
            })
            .collect()
    }

    /// The learning curve as the CSV `stride train` writes.
    #[wasm_bindgen(js_name = curveCsv)]
    pub fn curve_csv(&self) -> String {
        self.0.curve_csv()
    }

    /// The policy document learned so far (what `stride train` writes for the same seed).
    #[wasm_bindgen(js_name = policyJson)]
    pub fn policy_json(&self) -> String {
        self.0.to_policy().to_json()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_core::motion::synthetic_db::synthetic_db;
    use stride_test::stride_test;
    #[cfg(target_family = "wasm")]
    wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

    #[stride_test]
    fn train_in_slices_then_drive_with_the_result() {
        let db_json = serde_json::to_string(&synthetic_db(3, 3, 3, 2)).unwrap();
        let mut trainer = RawTrainer::new(&db_json, 5, 120, "q").unwrap();
        let mut progress = 0.0;
        while !trainer.is_done() {
            progress = trainer.train_episodes(25);
        }
        assert_eq!(progress, 1.0);
        assert_eq!(trainer.episodes_done(), 120);
        assert_eq!(trainer.curve().len() % RawTrainer::curve_columns(), 0);
        let policy = RawPolicy::new(&db_json, &trainer.policy_json()).unwrap();
        assert_eq!(policy.intervals(), 18);
        let next = policy.choose_next(0, 0.5, 10.0);
        assert!((0..18).contains(&next), "{next}");
        assert_eq!(policy.choose_next(99, 0.0, 0.0), -1);
        let report: serde_json::Value = serde_json::from_str(&policy.evaluate(5).unwrap()).unwrap();
        assert!(report["greedy_task"]["score"].is_f64());
    }
}
