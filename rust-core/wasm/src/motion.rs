use stride_core::io::import::SourceFile;
use stride_core::io::json_writer::JsonWriter;
use stride_core::motion::build::{BuildOptions, BuildReport};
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
pub struct RawMotionDb(MotionDb, Option<String>);

/// The files of a set as the core takes them: `names[i]` owns `bytes[offsets[i]..offsets[i + 1]]`.
pub(crate) fn source_files<'a>(
    names: &'a [String],
    bytes: &'a [u8],
    lengths: &[u32],
) -> Result<Vec<SourceFile<'a>>, JsError> {
    if names.len() != lengths.len() {
        return Err(JsError::new(&format!(
            "{} file names for {} files",
            names.len(),
            lengths.len()
        )));
    }
    let mut files = Vec::with_capacity(names.len());
    let mut at = 0usize;
    for (name, &len) in names.iter().zip(lengths) {
        let end = at.checked_add(len as usize).filter(|&e| e <= bytes.len());
        let Some(end) = end else {
            return Err(JsError::new(&format!(
                "{name}: {len} bytes past the end of the set's {} bytes",
                bytes.len()
            )));
        };
        files.push(SourceFile {
            name,
            bytes: &bytes[at..end],
            base_dir: None,
        });
        at = end;
    }
    Ok(files)
}

/// The build report with the database's synthesized clips, as the page's summary shows it
/// (written with the core's JSON writer, already in the module).
fn report_json(db: &MotionDb, report: &BuildReport) -> String {
    let mut w = JsonWriter::compact();
    w.begin_object();
    w.key("clips");
    w.begin_array();
    for o in &report.clips {
        let in_db = db.clip_info.iter().position(|c| c.name == o.name);
        w.begin_object();
        w.field("name", &o.name);
        let intervals = in_db.map_or(o.intervals, |i| {
            db.intervals.iter().filter(|it| it.clip == i).count()
        });
        w.field("intervals", &intervals);
        w.field("reason", &o.reason);
        w.field("off_direction", &o.off_direction);
        w.key("classification");
        match &o.classification {
            Some(c) => {
                w.begin_object();
                w.field("class", c.class.name());
                w.field("travel", c.measures.travel.name());
                w.field("direction_deg", &c.measures.direction_deg);
                w.field("speed", &c.measures.speed);
                w.field("turn_rate", &c.measures.turn_rate);
                w.field("why", &c.why);
                w.end_object();
            }
            None => w.null(),
        }
        w.key("synthesized");
        let info = in_db.map(|i| &db.clip_info[i]);
        match info.and_then(|info| Some((info, info.synthesized.as_ref()?))) {
            Some((info, s)) => {
                // The report lists the file's clips first, in file order (a turn on the spot
                // comes from an idle, which is not in the database).
                let name_of = |i: usize| report.clips.get(i).map_or("", |c| c.name.as_str());
                w.begin_object();
                w.field("from", name_of(info.source_index));
                w.field("kind", s.kind.name());
                w.field("turn_rate_deg", &s.turn_rate_deg);
                w.field("speed_scale", &s.speed_scale);
                w.field("idle", &s.idle_index.map(name_of));
                w.field("what", &s.describe());
                w.end_object();
            }
            None => w.null(),
        }
        w.end_object();
    }
    w.end_array();
    w.field("notes", &report.notes);
    w.end_object();
    w.finish()
}

#[wasm_bindgen]
impl RawMotionDb {
    /// Builds from a `.glb`, `.gltf` or `.bvh` (by `file_name`'s extension) with an optional
    /// manifest JSON; `k` and `samples` of 0 mean the defaults (6 and 8). Single-threaded in wasm.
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
        Ok(RawMotionDb(db, None))
    }

    /// Builds one database from a set of files of one skeleton (`MotionDb::build_from_files`:
    /// a GLB/glTF, a GLB plus clip files of its rig, or BVH files): `names[i]` is the file of
    /// `lengths[i]` bytes of `bytes`, in order. Defaults as in [`RawMotionDb::build`]; the
    /// build report is kept for [`RawMotionDb::report_json`].
    #[wasm_bindgen(js_name = buildSet)]
    pub fn build_set(
        names: Vec<String>,
        bytes: &[u8],
        lengths: &[u32],
        k: usize,
        samples: usize,
    ) -> Result<RawMotionDb, JsError> {
        let files = source_files(&names, bytes, lengths)?;
        let options = BuildOptions {
            k: if k == 0 { DEFAULT_K } else { k },
            samples: if samples == 0 { DEFAULT_SAMPLES } else { samples },
            search: Search::Pruned { threads: 1 },
            ..BuildOptions::default()
        };
        let (db, report) = MotionDb::build_from_files(&files, &options).map_err(js_error)?;
        let json = report_json(&db, &report);
        Ok(RawMotionDb(db, Some(json)))
    }

    /// What the build made of every clip (after [`RawMotionDb::build_set`]; `undefined` for a
    /// database loaded from JSON): `{"clips": [{"name", "intervals", "reason" (left out: why),
    /// "classification" ({"class", "travel", "direction_deg", "speed", "turn_rate", "why"} or
    /// null), "off_direction", "synthesized" ({"from", "kind", "turn_rate_deg", "speed_scale", "idle", "what"} or null)}], "notes"}`.
    #[wasm_bindgen(js_name = reportJson)]
    pub fn report_json(&self) -> Option<String> {
        self.1.clone()
    }

    /// Bind translation of every joint relative to its parent, 3 numbers a joint (metres,
    /// glTF axes): the bone figure of a character without a mesh.
    #[wasm_bindgen(js_name = jointOffsets)]
    pub fn joint_offsets(&self) -> Vec<f32> {
        self.0
            .skeleton
            .joints
            .iter()
            .flat_map(|j| [j.bind_translation.x, j.bind_translation.y, j.bind_translation.z])
            .collect()
    }

    /// Bind rotation of every joint, `[x, y, z, w]` a joint.
    #[wasm_bindgen(js_name = jointRestRotations)]
    pub fn joint_rest_rotations(&self) -> Vec<f32> {
        self.0
            .skeleton
            .joints
            .iter()
            .flat_map(|j| {
                [
                    j.bind_rotation.x,
                    j.bind_rotation.y,
                    j.bind_rotation.z,
                    j.bind_rotation.w,
                ]
            })
            .collect()
    }

    /// Parses and validates the JSON, then re-imports the clips from `source_bytes`.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(json: &str, source_bytes: &[u8]) -> Result<RawMotionDb, JsError> {
        Ok(RawMotionDb(
            MotionDb::load(json, source_bytes).map_err(js_error)?,
            None,
        ))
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

#[cfg(all(test, not(target_family = "wasm")))]
mod tests {
    use super::*;

    /// The page's summary of a real pack (native only: it reads `../shared`): every clip, those
    /// left out with the core's reason, the used ones with their class, the synthesized turns with
    /// the clip they came from, and interval counts that add up to the database's.
    #[test]
    fn report_of_a_real_pack_names_reasons_classes_and_sources() {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(
            "../../../shared/motion-data/kaykit-character-animations-cc0/Rig_Medium_MovementAdvanced.glb",
        );
        let Ok(bytes) = std::fs::read(&path) else {
            eprintln!("skipping: ../shared (reference data) is absent");
            return;
        };
        let files = [SourceFile {
            name: "Rig_Medium_MovementAdvanced.glb",
            bytes: &bytes,
            base_dir: None,
        }];
        let options = BuildOptions {
            search: Search::Pruned { threads: 1 },
            ..BuildOptions::default()
        };
        let (db, report) = MotionDb::build_from_files(&files, &options).unwrap();
        let json: serde_json::Value = serde_json::from_str(&report_json(&db, &report)).unwrap();
        let clips = json["clips"].as_array().unwrap();
        assert_eq!(clips.len(), report.clips.len());
        let left: Vec<_> = clips.iter().filter(|c| c["intervals"] == 0).collect();
        assert!(
            !left.is_empty()
                && left
                    .iter()
                    .all(|c| c["reason"].as_str().is_some_and(|r| !r.is_empty()))
        );
        let synthesized: Vec<_> = clips.iter().filter(|c| !c["synthesized"].is_null()).collect();
        assert!(!synthesized.is_empty());
        for s in &synthesized {
            let from = s["synthesized"]["from"].as_str().unwrap();
            assert!(
                clips
                    .iter()
                    .any(|c| c["name"] == from && c["classification"]["class"] == "locomotion"),
                "{from}"
            );
            let kind = s["synthesized"]["kind"].as_str().unwrap();
            if kind == "turn" {
                assert!(s["synthesized"]["turn_rate_deg"].as_f64().unwrap().abs() > 1.0);
            } else {
                assert_eq!(
                    kind, "speed",
                    "MovementAdvanced has no idle: only turns and speeds"
                );
                assert!(s["synthesized"]["what"]
                    .as_str()
                    .unwrap()
                    .contains("% of its speed"));
            }
        }
        let total: u64 = clips.iter().map(|c| c["intervals"].as_u64().unwrap()).sum();
        assert_eq!(total as usize, db.intervals.len());
    }
}
