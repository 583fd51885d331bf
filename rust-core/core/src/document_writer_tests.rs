//! `io::json_writer` against serde_json: every document the project writes must come out byte
//! for byte as serde_json wrote it from the derived `Serialize` (the files in `public/`, share
//! links and policies made before the writer must not change).

use std::collections::BTreeMap;

use glam::{Quat, Vec3};
use serde::Serialize;

use crate::io::json_writer::{JsonWriter, ToJson};
use crate::motion::database::MotionDb;
use crate::motion::synthetic_db::synthetic_db;
use crate::policy::evaluation::{EvalReport, Metrics};
use crate::policy::hyperparameters::Hyperparameters;
use crate::policy::policy_file::PolicyFile;
use crate::policy::trainer::Trainer;
use crate::scene::document::{AgentSpec, PlannerSettings, Scene};
use crate::scene::generator::{generate, Density};
use stride_test::stride_test;

/// Both writers, compact and pretty, must agree; on failure the first difference is shown.
fn assert_as_serde<T: ToJson + Serialize>(value: &T) {
    for (ours, theirs) in [
        (
            JsonWriter::to_string(value),
            serde_json::to_string(value).unwrap(),
        ),
        (
            JsonWriter::to_string_pretty(value),
            serde_json::to_string_pretty(value).unwrap(),
        ),
    ] {
        if ours != theirs {
            let at = ours
                .bytes()
                .zip(theirs.bytes())
                .position(|(a, b)| a != b)
                .unwrap_or(ours.len().min(theirs.len()));
            let from = at.saturating_sub(60);
            panic!(
                "differs at byte {at}:\n ours:  {:?}\n serde: {:?}",
                &ours[from..(at + 60).min(ours.len())],
                &theirs[from..(at + 60).min(theirs.len())]
            );
        }
    }
}

/// Every kind of token the documents use, with the edge cases of each.
#[derive(Serialize)]
struct Everything {
    text: String,
    empty_text: String,
    f64s: Vec<f64>,
    f32s: Vec<f32>,
    u64s: Vec<u64>,
    flags: [bool; 2],
    none: Option<f64>,
    some: Option<Vec<f64>>,
    empty: Vec<f64>,
    nested_empty: Vec<Vec<f64>>,
    empty_map: BTreeMap<String, f64>,
    map: BTreeMap<String, Vec<u32>>,
    vector: Vec3,
    rotation: Quat,
}

impl ToJson for Everything {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("text", &self.text);
        w.field("empty_text", &self.empty_text);
        w.field("f64s", &self.f64s);
        w.field("f32s", &self.f32s);
        w.field("u64s", &self.u64s);
        w.field("flags", &self.flags);
        w.field("none", &self.none);
        w.field("some", &self.some);
        w.field("empty", &self.empty);
        w.field("nested_empty", &self.nested_empty);
        w.field("empty_map", &self.empty_map);
        w.field("map", &self.map);
        w.field("vector", &self.vector);
        w.field("rotation", &self.rotation);
        w.end_object();
    }
}

#[stride_test]
fn every_token_is_written_as_serde_json_writes_it() {
    let controls: String = (0u8..0x20).map(char::from).collect();
    let value = Everything {
        text: format!("{controls} \"quoted\" back\\slash / é 日本 \u{7f} \u{2028} end"),
        empty_text: String::new(),
        f64s: vec![
            0.0,
            -0.0,
            1.0,
            -1.5,
            0.1,
            1.0 / 3.0,
            1e21,
            1e22,
            1.5e-7,
            123_456_789.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        f32s: vec![0.0, -0.0, 0.1, 30.0, 1.0 / 3.0, f32::MAX, 1e-45, f32::NAN],
        u64s: vec![0, 7, u64::MAX],
        flags: [true, false],
        none: None,
        some: Some(vec![2.5]),
        empty: vec![],
        nested_empty: vec![vec![], vec![1.0]],
        empty_map: BTreeMap::new(),
        map: BTreeMap::from([("b".to_string(), vec![1, 2]), ("a\"".to_string(), vec![])]),
        vector: Vec3::new(1.0, -2.25, 3.0e-9),
        rotation: Quat::from_xyzw(0.0, 0.707_106_77, 0.0, 0.707_106_77),
    };
    assert_as_serde(&value);
}

#[stride_test]
fn scenes_are_written_as_serde_json_writes_them() {
    for density in [Density::Sparse, Density::SemiCluttered, Density::Cluttered] {
        for seed in 1..=10 {
            assert_as_serde(&generate(density, seed));
        }
    }
    // The optional parts: a crowd, planner settings with an engine text (newlines, quotes).
    let mut scene: Scene = generate(Density::Cluttered, 3);
    scene.agents = vec![AgentSpec {
        position: [1.0, -2.0],
        heading_deg: 90.0,
        goal: [3.5, 4.0],
    }];
    scene.planner = Some(PlannerSettings {
        agent_radius: Some(0.3),
        sector_half_angle_deg: None,
        sensing_range: Some(4.0),
        engine_fll: Some("Engine: \"x\"\n\tInputVariable: a\n".to_string()),
        system: Some(crate::scene::planner_choice::PlannerSystem::Paper),
        navigation_field: Some(true),
        lookahead: None,
        progress_choice: Some(false),
        chooser: Some(crate::scene::planner_choice::ChooserKind::Greedy),
    });
    assert_as_serde(&scene);
    scene.planner = Some(PlannerSettings::default());
    assert_as_serde(&scene);
}

#[stride_test]
fn databases_and_policies_are_written_as_serde_json_writes_them() {
    let db = synthetic_db(3, 3, 3, 6);
    assert_as_serde(&db);
    assert_eq!(db.to_json(), serde_json::to_string_pretty(&db).unwrap());
    let mut hp = Hyperparameters::defaults_for_k(db.k);
    hp.episodes = 30;
    let mut trainer = Trainer::new(db, hp).unwrap();
    trainer.train_all();
    let policy = trainer.to_policy();
    assert_as_serde(&policy);
    assert_eq!(policy.to_json(), serde_json::to_string(&policy).unwrap() + "\n");
    let metrics = Metrics {
        score: 2.5,
        heading_error_deg: 12.25,
        speed_error_mps: 0.1,
        transition_cost: f64::NAN,
        decisions: 40,
    };
    assert_as_serde(&EvalReport {
        policy: metrics,
        random: metrics,
        greedy_similarity: metrics,
        greedy_task: metrics,
    });
}

/// The committed default database and policy (real documents with a manifest, a skeleton and
/// thousands of numbers): written again, they are the files as they are.
#[test]
#[cfg(not(target_family = "wasm"))]
fn the_committed_database_and_policy_are_rewritten_identically() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public");
    let db_text = std::fs::read_to_string(root.join("motion/default-db.json")).unwrap();
    let db = MotionDb::from_json(&db_text).unwrap();
    assert_as_serde(&db);
    assert_eq!(db.to_json().trim_end(), db_text.trim_end());
    let policy_text = std::fs::read_to_string(root.join("policies/default-policy.json")).unwrap();
    let policy = PolicyFile::from_json(&policy_text, &db).unwrap();
    assert_as_serde(&policy);
    assert_eq!(policy.to_json(), policy_text);
}
