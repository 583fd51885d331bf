//! `RawCharacter`: a character ready to walk (its motion database with clips attached, and its
//! policy), shared by every simulation and planner of that character.

use std::sync::Arc;

use js_sys::Float64Array;
use stride_core::motion::database::MotionDb;
use stride_core::policy::lookup::PolicyLookup;
use stride_core::sim::character::Character;
use wasm_bindgen::prelude::*;

use crate::js_error;

/// A character ready to walk: its motion database with clips attached, and its policy.
/// Built once and shared by every simulation of that character.
#[wasm_bindgen]
#[derive(Debug, Clone)]
pub struct RawCharacter(pub(crate) Arc<Character>);

#[wasm_bindgen]
impl RawCharacter {
    /// `db_json`: a `stride-motion-db` document; `source`: the bytes of the glTF/GLB/BVH file it
    /// was built from; `policy_json`: a `stride-policy` document trained on that database.
    #[wasm_bindgen(constructor)]
    pub fn new(db_json: &str, source: &[u8], policy_json: &str) -> Result<RawCharacter, JsError> {
        let db = MotionDb::load(db_json, source).map_err(|e| js_error(e.context("motion database")))?;
        let policy = PolicyLookup::from_json(policy_json, &db).map_err(|e| js_error(e.context("policy")))?;
        Ok(RawCharacter(Arc::new(
            Character::new(db, policy).map_err(js_error)?,
        )))
    }

    /// [`RawCharacter::new`] for a database built from a set of files (`MotionDb::load_set`):
    /// `names[i]` is the file of `lengths[i]` bytes of `bytes`, in order.
    #[wasm_bindgen(js_name = fromSet)]
    pub fn from_set(
        db_json: &str,
        names: Vec<String>,
        bytes: &[u8],
        lengths: &[u32],
        policy_json: &str,
    ) -> Result<RawCharacter, JsError> {
        let files = crate::motion::source_files(&names, bytes, lengths)?;
        let db = MotionDb::load_set(db_json, &files).map_err(|e| js_error(e.context("motion database")))?;
        let policy = PolicyLookup::from_json(policy_json, &db).map_err(|e| js_error(e.context("policy")))?;
        Ok(RawCharacter(Arc::new(
            Character::new(db, policy).map_err(js_error)?,
        )))
    }

    /// The same character with another policy (refused, leaving this one as it is, when the
    /// policy is malformed or was trained on another database).
    #[wasm_bindgen(js_name = withPolicy)]
    pub fn with_policy(&self, policy_json: &str) -> Result<RawCharacter, JsError> {
        let db = self.0.db.clone();
        let policy = PolicyLookup::from_json(policy_json, &db).map_err(|e| js_error(e.context("policy")))?;
        Ok(RawCharacter(Arc::new(
            Character::new(db, policy).map_err(js_error)?,
        )))
    }

    #[wasm_bindgen(js_name = jointNames)]
    pub fn joint_names(&self) -> Vec<String> {
        self.0.db.skeleton.joints.iter().map(|j| j.name.clone()).collect()
    }

    #[wasm_bindgen(js_name = intervalCount)]
    pub fn interval_count(&self) -> usize {
        self.0.db.intervals.len()
    }

    /// `[clip index, start s, end s, speed m/s, turn rate deg/s]` of interval `id`.
    #[wasm_bindgen(js_name = intervalInfo)]
    pub fn interval_info(&self, id: usize) -> Float64Array {
        let v = self.0.db.intervals.get(id).map_or_else(Vec::new, |it| {
            vec![it.clip as f64, it.start, it.end, it.speed, it.turn_rate]
        });
        Float64Array::from(v.as_slice())
    }

    #[wasm_bindgen(js_name = clipName)]
    pub fn clip_name(&self, clip: usize) -> Option<String> {
        self.0.db.clips.get(clip).map(|c| c.name.clone())
    }

    /// Its motion database as a `stride-motion-db` document (to train a planner for it).
    #[wasm_bindgen(js_name = databaseJson)]
    pub fn database_json(&self) -> String {
        self.0.db.to_json()
    }
}

impl RawCharacter {
    pub(crate) fn character(&self) -> &Character {
        &self.0
    }
}
