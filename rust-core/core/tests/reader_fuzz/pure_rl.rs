//! The pure-RL planner reader, `PureRlPlanner::from_json` (`planner::pure_rl`).
//!
//! Seeds: the planners scripts/build-planners.sh trains into public/planners (generated, not in
//! git: scripts/test.sh makes them before the Rust tests), their tables cut to 200 rows, and
//! in any case an untrained planner written by the project for the shipped database with rows
//! added for a spread of intervals (so the run needs nothing generated). Mutations: the
//! document's tree (numbers made huge, negative, fractional or strings, arrays emptied or made
//! huge, objects nested 10,000 deep, wrong types, keys dropped or doubled) and its raw text.

use serde_json::{json, Value};
use stride_core::motion::database::MotionDb;
use stride_core::planner::pure_rl::{PureRlConfig, PureRlPlanner};
use stride_core::scene::generator::Density;

use crate::policy::shipped_db;
use crate::support::{case_count, json_mutant, repo_file, run_cases, text, to_text, within_limit};

/// Keys per slot of the state encoding (`planner::pure_rl::encoding`): 5 clearances x 8 bearings
/// x 9 shape classes x 4 orientations; the goal adds 12 bearings x 4 distances.
const SLOT_RADIX: u64 = 5 * 8 * 9 * 4;
const GOAL_KEYS: u64 = 12 * 4;

/// An untrained planner for `density`, with a few rows for every seventh interval.
fn written_planner(db: &MotionDb, density: Density) -> Value {
    let planner =
        PureRlPlanner::untrained(db, density, &PureRlConfig::default()).expect("an untrained planner");
    let mut doc: Value = serde_json::from_str(&planner.to_json()).expect("JSON");
    let slots = doc["encoding"]["slots"].as_u64().expect("slots") as u32;
    let per_interval = GOAL_KEYS * SLOT_RADIX.pow(slots);
    let mut rows = Vec::new();
    for (i, interval) in db.intervals.iter().enumerate().step_by(7) {
        for offset in [0, 17, per_interval - 1] {
            let q: Vec<f64> = (0..interval.neighbors.len())
                .map(|n| n as f64 * 0.25 - 1.0)
                .collect();
            rows.push(json!({"key": i as u64 * per_interval + offset, "q": q}));
        }
    }
    doc["table"] = json!(rows);
    doc
}

fn seeds(db: &MotionDb) -> Vec<(String, Value)> {
    let mut seeds = vec![
        (
            "untrained sparse planner".to_string(),
            written_planner(db, Density::Sparse),
        ),
        (
            "untrained cluttered planner".to_string(),
            written_planner(db, Density::Cluttered),
        ),
    ];
    for density in ["sparse", "semi-cluttered", "cluttered"] {
        let path = repo_file(&format!("public/planners/pure-rl-{density}.json"));
        match std::fs::read_to_string(&path) {
            Ok(text) => {
                let mut doc: Value = serde_json::from_str(&text).expect("a generated planner is JSON");
                if let Some(rows) = doc["table"].as_array_mut() {
                    rows.truncate(200);
                }
                seeds.push((format!("pure-rl-{density}.json (200 rows)"), doc));
            }
            Err(_) => eprintln!("{}: absent (scripts/build-planners.sh makes it)", path.display()),
        }
    }
    seeds
}

fn read(bytes: &[u8], db: &MotionDb) -> Result<(), String> {
    PureRlPlanner::from_json(&text(bytes), db)
        .map(|_| ())
        .map_err(|e| e.message().to_string())
}

#[test]
#[ignore = "release: scripts/test.sh runs it with --ignored"]
fn pure_rl_reader_fuzz() {
    let db = shipped_db();
    let seeds = seeds(&db);
    for (name, doc) in &seeds {
        read(to_text(doc).as_bytes(), &db).unwrap_or_else(|e| panic!("seed {name} does not read: {e}"));
    }
    run_cases(
        "pure-RL planner",
        case_count(10_000),
        |rng| {
            let (name, doc) = rng.pick(&seeds);
            json_mutant(doc, name, rng)
        },
        |bytes| read(bytes, &db),
    );
}

#[test]
fn pure_rl_seed_reads() {
    let db = shipped_db();
    let doc = to_text(&written_planner(&db, Density::SemiCluttered));
    within_limit("written planner", doc.len(), || read(doc.as_bytes(), &db)).unwrap();
}
