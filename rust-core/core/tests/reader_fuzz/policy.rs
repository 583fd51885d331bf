//! The policy reader, `PolicyLookup::from_json` (`policy::policy_file` checks the document
//! against the database, `policy::lookup` indexes its tables).
//!
//! Seed: the shipped `public/policies/default-policy.json` for the shipped database cut down to
//! four clips (`motion_db.rs`): the kept intervals' tables, their first three sampled states but
//! the first table's 30 (so that the grid index of tables over 24 states is built too), the Q
//! values of the kept neighbours, and the cut-down database's fingerprint: a case reads 4 KB
//! instead of 1.1 MB. A few cases mutate the whole shipped policy (for the whole database). Mutations: the document's tree (numbers
//! made huge, negative, fractional or strings, arrays emptied or made huge, objects nested
//! 10,000 deep, wrong types, keys dropped or doubled) and its raw text.

use serde_json::{json, Value};
use stride_core::motion::database::MotionDb;
use stride_core::policy::fingerprint::db_fingerprint;
use stride_core::policy::lookup::PolicyLookup;
use stride_core::policy::mdp::TaskState;

use crate::motion_db::cut_down_db;
use crate::support::{case_count, json_mutant, repo_file, run_cases, text, to_text, within_limit};

/// The shipped database with its clips (the policy and pure-RL readers check against it).
pub(crate) fn shipped_db() -> MotionDb {
    let json = std::fs::read_to_string(repo_file("public/motion/default-db.json")).expect("default-db.json");
    let glb = std::fs::read(repo_file("public/models/character.glb")).expect("character.glb");
    MotionDb::load(&json, &glb).expect("the shipped database loads")
}

/// The shipped policy for the database cut down to four clips ([`crate::motion_db::seed`]):
/// the tables of the intervals kept, their first three sampled states (the first table keeps
/// 30), Q values of the neighbours kept; and the whole shipped policy.
fn seeds() -> (MotionDb, Value, MotionDb, Value) {
    let text = std::fs::read_to_string(repo_file("public/policies/default-policy.json"))
        .expect("default-policy.json");
    let whole: Value = serde_json::from_str(&text).expect("JSON");
    let shipped = shipped_db();
    let (cut_json, cut_glb, new_id) = cut_down_db();
    let cut = MotionDb::load(&to_text(&cut_json), &cut_glb).expect("the cut-down database loads");
    let mut small = whole.clone();
    let mut tables = Vec::new();
    for (old, table) in whole["tables"].as_array().expect("tables").iter().enumerate() {
        let Some(id) = new_id[old] else { continue };
        let keep = if id == 0 { 30 } else { 3 };
        let kept_actions: Vec<usize> = (0..shipped.intervals[old].neighbors.len())
            .filter(|&j| new_id[shipped.intervals[old].neighbors[j].id].is_some())
            .collect();
        let mut t = table.clone();
        t["interval"] = json!(id);
        t["states"] = json!(table["states"].as_array().expect("states")[..keep]);
        let q: Vec<Value> = table["q"].as_array().expect("q")[..keep]
            .iter()
            .map(|row| json!(kept_actions.iter().map(|&j| row[j].clone()).collect::<Vec<_>>()))
            .collect();
        t["q"] = json!(q);
        tables.push(t);
    }
    small["tables"] = json!(tables);
    small["database"] = json!({
        "fingerprint": db_fingerprint(&cut),
        "intervals": cut.intervals.len(),
        "k": cut.k,
    });
    (cut, small, shipped, whole)
}

fn read(bytes: &[u8], db: &MotionDb) -> Result<(), String> {
    let lookup = PolicyLookup::from_json(&text(bytes), db).map_err(|e| e.message().to_string())?;
    // What reads must answer queries, whatever the state (NaN and infinities included).
    for interval in [0, 1, db.intervals.len() - 1, db.intervals.len()] {
        for (v, h) in [
            (0.0, 0.0),
            (1e300, -1e300),
            (f64::NAN, 3.0),
            (f64::INFINITY, 0.0),
            (-2.0, 179.0),
        ] {
            let state = TaskState {
                speed_error_mps: v,
                heading_error_deg: h,
            };
            let _ = lookup.choose_next(interval, state);
        }
    }
    Ok(())
}

#[test]
#[ignore = "release: scripts/test.sh runs it with --ignored"]
fn policy_reader_fuzz() {
    let (cut, small, shipped, whole) = seeds();
    read(to_text(&small).as_bytes(), &cut).expect("the cut-down policy reads");
    read(to_text(&whole).as_bytes(), &shipped).expect("the shipped policy reads");
    // A case says which database it is for in its first byte (W: the shipped one).
    run_cases(
        "policy",
        case_count(10_000),
        |rng| {
            let (mut m, tag) = if rng.chance(0.002) {
                (json_mutant(&whole, "default-policy.json (whole)", rng), b'W')
            } else {
                (
                    json_mutant(&small, "default-policy.json (4 clips, 3 states a table)", rng),
                    b' ',
                )
            };
            m.bytes.insert(0, tag);
            m
        },
        |bytes| match bytes.split_first() {
            Some((b'W', doc)) => read(doc, &shipped),
            Some((_, doc)) => read(doc, &cut),
            None => unreachable!("a case has its tag"),
        },
    );
}

#[test]
fn policy_seed_reads() {
    let (cut, small, _, _) = seeds();
    let text = to_text(&small);
    within_limit("cut-down policy", text.len(), || read(text.as_bytes(), &cut)).unwrap();
}
