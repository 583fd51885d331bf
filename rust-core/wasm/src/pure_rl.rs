//! The pure-RL baseline for the page's planner selection and compare mode: a `stride-pure-rl`
//! document (made by `stride train-pure-rl`) checked against the character it is to drive.

use std::sync::Arc;

use stride_core::planner::pure_rl::PureRlPlanner;
use stride_core::policy::fingerprint::db_fingerprint;
use wasm_bindgen::prelude::*;

use crate::character::RawCharacter;
use crate::js_error;

/// A pure-RL planner trained on one density, for one character's motion database.
#[wasm_bindgen]
#[derive(Debug, Clone)]
pub struct RawPureRlPlanner {
    pub(crate) planner: Arc<PureRlPlanner>,
    /// The database it was checked against: a simulation of another character refuses it.
    pub(crate) fingerprint: String,
}

#[wasm_bindgen]
impl RawPureRlPlanner {
    /// Parses `planner_json` and checks it was trained on `character`'s motion database; a
    /// malformed, truncated or mismatched document throws an `Error` saying what is wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(planner_json: &str, character: &RawCharacter) -> Result<RawPureRlPlanner, JsError> {
        let db = &character.character().db;
        let planner = PureRlPlanner::from_json(planner_json, db).map_err(js_error)?;
        Ok(RawPureRlPlanner {
            planner: Arc::new(planner),
            fingerprint: db_fingerprint(db),
        })
    }

    /// `sparse`, `semi-cluttered` or `cluttered`: the environment it was trained in.
    pub fn density(&self) -> String {
        self.planner.density().name().to_string()
    }

    /// Rows of its Q table.
    #[wasm_bindgen(js_name = tableEntries)]
    pub fn table_entries(&self) -> usize {
        self.planner.table_entries()
    }

    /// Parameters of its state (grows with the density).
    #[wasm_bindgen(js_name = stateParameters)]
    pub fn state_parameters(&self) -> usize {
        self.planner.state_parameters()
    }

    /// Share of its decisions so far that the table did not know (the fallback rule chose).
    #[wasm_bindgen(js_name = fallbackRate)]
    pub fn fallback_rate(&self) -> f64 {
        self.planner.fallback_rate()
    }
}

/// Trains a pure-RL planner for `density` (`sparse`, `semi-cluttered`, `cluttered`) on a
/// `stride-motion-db` document, as `stride train-pure-rl DB.json --density D --episodes N
/// --seed S` does (the same bytes for the same inputs), and returns its JSON. For the page's
/// Web Worker, when no shipped planner fits the walking character's database. At most
/// 1,000,000 episodes (0: the core's default).
#[wasm_bindgen(js_name = trainPureRl)]
pub fn train_pure_rl(db_json: &str, density: &str, episodes: u32, seed: u64) -> Result<String, JsError> {
    use stride_core::motion::database::MotionDb;
    use stride_core::planner::pure_rl::PureRlConfig;
    use stride_core::scene::generator::Density;
    let density = Density::from_name(density).map_err(js_error)?;
    let db = MotionDb::from_json(db_json).map_err(|e| js_error(e.context("motion database")))?;
    let defaults = PureRlConfig::default();
    let config = PureRlConfig {
        episodes: if episodes == 0 {
            defaults.episodes
        } else {
            episodes.min(1_000_000)
        },
        ..defaults
    };
    let (planner, _) = PureRlPlanner::train(&db, density, &config, seed).map_err(js_error)?;
    Ok(planner.to_json())
}
