//! The motion-database reader, `MotionDb::load`: the document, then the source file it
//! re-imports and checks against the document.
//!
//! Seed: the shipped `public/motion/default-db.json` with `public/models/character.glb`, cut
//! down to four of its clips (their intervals renumbered, neighbours outside them dropped) and
//! the character to those clips' animations without the mesh: the same document and file
//! structure, but a case reads 10 KB and imports four clips instead of 130 KB and 35.
//! Mutations: the document's tree (numbers made huge, negative, fractional or strings, arrays
//! emptied or made huge, objects nested 10,000 deep, wrong types, keys dropped or doubled) and
//! its raw text. A few cases mutate the whole shipped database (with the whole character).

use serde_json::{json, Value};
use stride_core::motion::database::MotionDb;

use crate::gltf::{cut_down, glb_bytes, split};
use crate::support::{case_count, json_mutant, repo_file, run_cases, text, to_text, within_limit};

/// Clips kept: two walks, a jog and a start.
const KEEP: &[&str] = &["walk_1.3", "walk_1.3_turn_left_30", "jog_2.5", "start_walk"];

/// The shipped database and character cut down to the clips [`KEEP`].
pub(crate) fn seed() -> (Value, Vec<u8>) {
    let (db, glb, _) = cut_down_db();
    (db, glb)
}

/// [`seed`], and for each interval of the shipped database its id in the cut-down one.
pub(crate) fn cut_down_db() -> (Value, Vec<u8>, Vec<Option<usize>>) {
    let json = std::fs::read_to_string(repo_file("public/motion/default-db.json")).expect("default-db.json");
    let glb = std::fs::read(repo_file("public/models/character.glb")).expect("character.glb");
    let mut db: Value = serde_json::from_str(&json).expect("JSON");
    let clips = db["clips"].as_array().expect("clips").clone();
    let kept: Vec<usize> = (0..clips.len())
        .filter(|&c| KEEP.contains(&clips[c]["name"].as_str().unwrap_or("")))
        .collect();
    let animations: Vec<usize> = kept
        .iter()
        .map(|&c| clips[c]["source_index"].as_u64().expect("source_index") as usize)
        .collect();
    let mut new_clips = Vec::new();
    for (i, &c) in kept.iter().enumerate() {
        let mut clip = clips[c].clone();
        clip["source_index"] = json!(i);
        new_clips.push(clip);
    }
    let intervals = db["intervals"].as_array().expect("intervals").clone();
    let new_id: Vec<Option<usize>> = {
        let mut next = 0;
        intervals
            .iter()
            .map(|it| {
                let clip = it["clip"].as_u64().expect("clip") as usize;
                kept.contains(&clip).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect()
    };
    let mut new_intervals = Vec::new();
    for (old, it) in intervals.iter().enumerate() {
        let Some(id) = new_id[old] else { continue };
        let mut it = it.clone();
        it["id"] = json!(id);
        let clip = it["clip"].as_u64().expect("clip") as usize;
        it["clip"] = json!(kept.iter().position(|&k| k == clip).expect("kept"));
        let neighbours: Vec<Value> = it["neighbors"]
            .as_array()
            .expect("neighbors")
            .iter()
            .filter_map(|n| {
                let to = new_id[n["id"].as_u64()? as usize]?;
                let mut n = n.clone();
                n["id"] = json!(to);
                Some(n)
            })
            .collect();
        it["neighbors"] = json!(neighbours);
        new_intervals.push(it);
    }
    db["clips"] = json!(new_clips);
    db["intervals"] = json!(new_intervals);
    let cut = cut_down(&split(&glb), &animations);
    (db, glb_bytes(&to_text(&cut.json), &cut.bin), new_id)
}

fn read(bytes: &[u8], source: &[u8]) -> Result<(), String> {
    MotionDb::load(&text(bytes), source)
        .map(|_| ())
        .map_err(|e| e.message().to_string())
}

#[test]
#[ignore = "release: scripts/test.sh runs it with --ignored"]
fn motion_db_reader_fuzz() {
    let (db, source) = seed();
    let whole_text =
        std::fs::read_to_string(repo_file("public/motion/default-db.json")).expect("default-db.json");
    let whole: Value = serde_json::from_str(&whole_text).expect("JSON");
    let character = std::fs::read(repo_file("public/models/character.glb")).expect("character.glb");
    // A case says which source file it is for in its first byte (W: the whole character).
    run_cases(
        "motion database",
        case_count(10_000),
        |rng| {
            let (mut m, tag) = if rng.chance(0.002) {
                (json_mutant(&whole, "default-db.json (whole)", rng), b'W')
            } else {
                (json_mutant(&db, "default-db.json (4 clips)", rng), b' ')
            };
            m.bytes.insert(0, tag);
            m
        },
        |bytes| match bytes.split_first() {
            Some((b'W', doc)) => read(doc, &character),
            Some((_, doc)) => read(doc, &source),
            None => unreachable!("a case has its tag"),
        },
    );
}

#[test]
fn motion_db_seed_loads() {
    // The run mutates a working database, not a broken one.
    let (db, source) = seed();
    let text = to_text(&db);
    within_limit("cut-down database", text.len(), || read(text.as_bytes(), &source)).unwrap();
    let loaded = MotionDb::load(&text, &source).unwrap();
    assert_eq!(loaded.clips.len(), KEEP.len());
    assert!(loaded.intervals.len() >= KEEP.len());
}

/// Found by the run: the clips list grown to thousands of copies of one entry (one source clip
/// listed again and again) made `attach_source` copy that clip's samples once per entry:
/// 30,000 entries took 2.4 s and 2.5 GB.
#[test]
fn motion_db_clip_listed_many_times() {
    let (mut db, source) = seed();
    let first = db["clips"][0].clone();
    db["clips"].as_array_mut().unwrap().resize(3_000, first);
    let text = to_text(&db);
    let e = within_limit("one clip 3000 times", text.len(), || {
        read(text.as_bytes(), &source)
    })
    .unwrap_err();
    assert!(e.contains("clips[4]") && e.contains("listed once"), "{e}");
}
