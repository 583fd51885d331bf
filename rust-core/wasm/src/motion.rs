use stride_core::motion::build::BuildOptions;
use stride_core::motion::database::{ContactPhase, MotionDb, DEFAULT_K};
use stride_core::motion::knn::Search;
use stride_core::motion::manifest::Manifest;
use stride_core::motion::similarity::DEFAULT_SAMPLES;
use wasm_bindgen::prelude::*;

use crate::js_error;

/// Values per interval in [`RawMotionDb::intervals`].
const INTERVAL_STRIDE: usize = 7;

/// A motion database with its clips attached, built in the browser from GLB bytes or loaded
/// from a `stride-motion-db` JSON document plus the GLB it was built from.
#[wasm_bindgen]
#[derive(Debug)]
pub struct RawMotionDb(MotionDb);

#[wasm_bindgen]
impl RawMotionDb {
    /// Builds from a `.glb` or `.gltf` (by `file_name`'s extension; this build has no BVH
    /// import) with an optional manifest JSON; `k` and `samples` of 0 mean the defaults (6 and 8). Single-threaded in wasm.
    pub fn build(
        bytes: &[u8],
        file_name: &str,
        manifest_json: Option<String>,
        k: usize,
        samples: usize,
    ) -> Result<RawMotionDb, JsError> {
        let manifest = match manifest_json {
            Some(text) => Manifest::from_json(&text).map_err(js_error)?,
            None => Manifest::default(),
        };
        let options = BuildOptions {
            k: if k == 0 { DEFAULT_K } else { k },
            samples: if samples == 0 { DEFAULT_SAMPLES } else { samples },
            manifest,
            search: Search::Pruned { threads: 1 },
            ..BuildOptions::default()
        };
        let (db, _) = MotionDb::build_from_bytes(bytes, file_name, None, &options).map_err(js_error)?;
        Ok(RawMotionDb(db))
    }

    /// Parses and validates the JSON, then re-imports the clips from `source_bytes`.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(json: &str, source_bytes: &[u8]) -> Result<RawMotionDb, JsError> {
        Ok(RawMotionDb(MotionDb::load(json, source_bytes).map_err(js_error)?))
    }

    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> String {
        self.0.to_json()
    }

    #[wasm_bindgen(js_name = intervalCount)]
    pub fn interval_count(&self) -> usize {
        self.0.intervals.len()
    }

    pub fn k(&self) -> usize {
        self.0.k
    }

    #[wasm_bindgen(js_name = transitionTime)]
    pub fn transition_time(&self) -> f64 {
        self.0.transition_time
    }

    #[wasm_bindgen(js_name = jointNames)]
    pub fn joint_names(&self) -> Vec<String> {
        self.0.skeleton.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Parent index of every joint, -1 for the root.
    #[wasm_bindgen(js_name = jointParents)]
    pub fn joint_parents(&self) -> Vec<i32> {
        self.0
            .skeleton
            .joints
            .iter()
            .map(|j| j.parent.map_or(-1, |p| p as i32))
            .collect()
    }

    #[wasm_bindgen(js_name = clipNames)]
    pub fn clip_names(&self) -> Vec<String> {
        self.0.clip_info.iter().map(|c| c.name.clone()).collect()
    }

    /// Per interval, 7 numbers: clip, start s, end s, speed m/s, turn rate deg/s, heading
    /// change deg, contact (0 left stance, 1 right stance, 2 double support, 3 flight).
    pub fn intervals(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.0.intervals.len() * INTERVAL_STRIDE);
        for it in &self.0.intervals {
            let contact = match it.contact {
                ContactPhase::LeftStance => 0.0,
                ContactPhase::RightStance => 1.0,
                ContactPhase::DoubleSupport => 2.0,
                ContactPhase::Flight => 3.0,
            };
            out.extend_from_slice(&[
                it.clip as f64,
                it.start,
                it.end,
                it.speed,
                it.turn_rate,
                it.heading_change,
                contact,
            ]);
        }
        out
    }

    /// `k` neighbour ids per interval, nearest first (row-major).
    #[wasm_bindgen(js_name = neighborIds)]
    pub fn neighbor_ids(&self) -> Vec<u32> {
        self.0
            .intervals
            .iter()
            .flat_map(|i| i.neighbors.iter().map(|n| n.id as u32))
            .collect()
    }

    /// Equation (2) costs, same layout as `neighborIds`.
    #[wasm_bindgen(js_name = neighborCosts)]
    pub fn neighbor_costs(&self) -> Vec<f64> {
        self.0
            .intervals
            .iter()
            .flat_map(|i| i.neighbors.iter().map(|n| n.cost))
            .collect()
    }

    /// Equation (3) weights, same layout as `neighborIds`.
    #[wasm_bindgen(js_name = neighborWeights)]
    pub fn neighbor_weights(&self) -> Vec<f64> {
        self.0
            .intervals
            .iter()
            .flat_map(|i| i.neighbors.iter().map(|n| n.weight))
            .collect()
    }

    /// The pose `t` seconds into `interval`: `4 * joints` local rotation components
    /// (x, y, z, w; joint 0 relative to the interval's start heading frame), then the root
    /// position in that frame (x left, y up, z forward, metres) and the heading change since the
    /// interval start (degrees, positive = left): `4 * joints + 4` numbers.
    #[wasm_bindgen(js_name = samplePose)]
    pub fn sample_pose(&self, interval: usize, t: f64) -> Result<Vec<f32>, JsError> {
        let pose = self.0.interval_pose(interval, t).map_err(js_error)?;
        let mut out = Vec::with_capacity(pose.rotations.len() * 4 + 4);
        for q in &pose.rotations {
            out.extend_from_slice(&[q.x, q.y, q.z, q.w]);
        }
        let p = pose.root_position;
        out.extend_from_slice(&[p.x, p.y, p.z, pose.heading_delta_deg as f32]);
        Ok(out)
    }
}
