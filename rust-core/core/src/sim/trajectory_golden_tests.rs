//! Native and WebAssembly walk the same: fixed scenes are simulated and their trajectories
//! compared, within 1e-6 m, with one committed reference (`golden/trajectories.json`), by the
//! same test body natively and in headless Chromium (`wasm-pack test`), so both targets are
//! checked against one set of numbers. A larger crowd, where a walk that differs in its last bit
//! soon branches elsewhere, is compared to the bit: the state hash of its agents after a while
//! must equal the reference's on both targets.
//!
//! The reference changes whenever the walk does (a new motion database, policy or planner):
//! regenerate it natively with
//!
//! ```text
//! STRIDE_BLESS=1 cargo test --manifest-path rust-core/Cargo.toml -p stride-core --lib trajectory_golden
//! ```
//!
//! then run the tests again (natively and with `wasm-pack test`) and commit the file.

use std::sync::Arc;

use super::crowd_bench::{CrowdBench, CrowdBenchConfig};
use super::world::{SimSettings, World};
use crate::planner::fuzzy_planner::FuzzyPlanner;
use crate::scene::document::Scene;
use crate::test_support::default_character;
use stride_test::stride_test;

const GOLDEN: &str = include_str!("golden/trajectories.json");
#[cfg(not(target_family = "wasm"))]
const GOLDEN_PATH: &str = "src/sim/golden/trajectories.json";
const BLESS: &str =
    "STRIDE_BLESS=1 cargo test --manifest-path rust-core/Cargo.toml -p stride-core --lib trajectory_golden";
/// The agreement asked between targets and with the reference, m.
const TOLERANCE: f64 = 1e-6;
/// The same for headings, degrees.
const HEADING_TOLERANCE_DEG: f64 = 1e-4;
/// The crowd compared to the bit: enough agents among enough obstacles that they meet, turn
/// aside and reach goals within the steps run.
const HASHED_CROWD: CrowdBenchConfig = CrowdBenchConfig {
    agents: 120,
    obstacles: 30,
    seed: 5,
    measure_feet: true,
};
const HASHED_CROWD_STEPS: u32 = 240;

/// `[step, agent, x, y, heading_deg]` rows of each fixed scene.
fn simulate() -> Vec<(String, Vec<[f64; 5]>)> {
    let character = default_character();
    let mut out = Vec::new();

    // One agent through the preset semi-cluttered layout, to its end or for 12 s. (Kept short:
    // a debug WebAssembly test that runs for tens of seconds blocks the page past the test
    // runner's webdriver timeout.)
    let scene = Scene::from_json(include_str!("../../../../public/scenes/semi-cluttered.json"))
        .expect("preset scene");
    let settings = SimSettings {
        trajectory_every: 0,
        ..SimSettings::default()
    };
    let mut world =
        World::new(scene, Arc::clone(&character), &FuzzyPlanner::default(), settings).expect("world");
    let mut rows = Vec::new();
    for step in 0..720u32 {
        if world.finished() {
            break;
        }
        world.step();
        if step % 30 == 29 {
            let a = &world.agents()[0];
            rows.push([
                f64::from(step + 1),
                0.0,
                a.position.x,
                a.position.y,
                a.heading_deg(),
            ]);
        }
    }
    out.push(("semi-cluttered preset, one agent".to_string(), rows));

    // A small crowd of the benchmark: agents in each other's way, new goals, respawns.
    let config = CrowdBenchConfig {
        agents: 4,
        obstacles: 8,
        seed: 11,
        measure_feet: true,
    };
    let mut bench = CrowdBench::new(character, &FuzzyPlanner::default(), config).expect("crowd");
    let mut rows = Vec::new();
    for step in 0..600u32 {
        bench.step();
        if step % 60 == 59 {
            for (k, a) in bench.world().agents().iter().enumerate() {
                rows.push([
                    f64::from(step + 1),
                    k as f64,
                    a.position.x,
                    a.position.y,
                    a.heading_deg(),
                ]);
            }
        }
    }
    out.push(("crowd bench, 4 agents, 8 obstacles, seed 11".to_string(), rows));
    out
}

/// [`CrowdBench::state_hash`] of [`HASHED_CROWD`] after [`HASHED_CROWD_STEPS`] steps.
fn hashed_crowd_state() -> u64 {
    let mut bench =
        CrowdBench::new(default_character(), &FuzzyPlanner::default(), HASHED_CROWD).expect("crowd");
    for _ in 0..HASHED_CROWD_STEPS {
        bench.step();
    }
    bench.state_hash()
}

/// The reference file: JSON with one sample row per line, so that a regenerated file reads as
/// a diff of the samples that moved.
#[cfg(not(target_family = "wasm"))]
fn to_json(scenes: &[(String, Vec<[f64; 5]>)], crowd_hash: u64) -> String {
    let json = |v: &dyn erased::Json| v.text();
    let mut out = String::from("{\n");
    out += &format!("  \"about\": {},\n", json(&"[step, agent, x m, y m, heading deg] of fixed scenes with the default character (sim/trajectory_golden_tests.rs)"));
    out += &format!("  \"regenerate\": {},\n", json(&BLESS));
    out += "  \"scenes\": [\n";
    for (k, (name, rows)) in scenes.iter().enumerate() {
        out += &format!("    {{\"name\": {}, \"rows\": [\n", json(name));
        let lines: Vec<String> = rows
            .iter()
            .map(|r| format!("      {}", json(&r.to_vec())))
            .collect();
        out += &lines.join(",\n");
        out += if k + 1 < scenes.len() {
            "\n    ]},\n"
        } else {
            "\n    ]}\n"
        };
    }
    out += "  ],\n";
    out += &format!(
        "  \"crowd_state_hash\": {}\n}}\n",
        json(&format!("{crowd_hash:016x}"))
    );
    out
}

#[cfg(not(target_family = "wasm"))]
mod erased {
    /// Anything serde can write, as compact JSON text.
    pub trait Json {
        fn text(&self) -> String;
    }
    impl<T: serde::Serialize + ?Sized> Json for T {
        fn text(&self) -> String {
            serde_json::to_string(self).unwrap_or_default()
        }
    }
}

#[stride_test]
fn trajectory_golden_native_and_wasm_walk_as_the_reference() {
    let scenes = simulate();
    #[cfg(not(target_family = "wasm"))]
    if std::env::var("STRIDE_BLESS").is_ok_and(|v| v == "1") {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN_PATH);
        let text = to_json(&scenes, hashed_crowd_state());
        std::fs::write(&path, text).expect("write the golden trajectories");
        eprintln!("blessed {}", path.display());
        return;
    }
    let golden: serde_json::Value = serde_json::from_str(GOLDEN).expect("golden file is JSON");
    let golden_scenes = golden["scenes"].as_array().expect("golden scenes");
    assert_eq!(
        golden_scenes.len(),
        scenes.len(),
        "scenes in the golden file; regenerate: {BLESS}"
    );
    for ((name, rows), reference) in scenes.iter().zip(golden_scenes) {
        assert_eq!(
            reference["name"].as_str(),
            Some(name.as_str()),
            "regenerate: {BLESS}"
        );
        let reference: Vec<[f64; 5]> =
            serde_json::from_value(reference["rows"].clone()).expect("golden rows are [f64; 5]");
        assert_eq!(
            rows.len(),
            reference.len(),
            "{name}: {} samples, the reference has {} (the walk changed? regenerate: {BLESS})",
            rows.len(),
            reference.len()
        );
        assert!(rows.len() > 10, "{name}: too short to say anything");
        for (row, want) in rows.iter().zip(&reference) {
            assert_eq!(row[..2], want[..2], "{name}: sample order");
            let off = (row[2] - want[2]).hypot(row[3] - want[3]);
            let heading = (row[4] - want[4]).abs();
            assert!(
                off <= TOLERANCE && heading <= HEADING_TOLERANCE_DEG,
                "{name}: step {} agent {}: at ({}, {}) heading {} deg, the reference says ({}, {}) {} deg \
                 ({off:e} m off). If the walk was meant to change, regenerate: {BLESS}",
                row[0],
                row[1],
                row[2],
                row[3],
                row[4],
                want[2],
                want[3],
                want[4]
            );
        }
    }
}

/// Bit-identical walks natively and in WebAssembly, not only within a tolerance. What it takes
/// (rust-core/clippy.toml, the workspace Cargo.toml): the core's float functions from `libm` on
/// both targets, and glam's scalar code, since its SSE2 and simd128 paths round differently.
#[stride_test]
fn trajectory_golden_crowd_walks_to_the_bit() {
    #[cfg(not(target_family = "wasm"))]
    if std::env::var("STRIDE_BLESS").is_ok_and(|v| v == "1") {
        return; // written with the trajectories
    }
    let golden: serde_json::Value = serde_json::from_str(GOLDEN).expect("golden file is JSON");
    let want = golden["crowd_state_hash"]
        .as_str()
        .expect("golden crowd_state_hash");
    let got = format!("{:016x}", hashed_crowd_state());
    assert_eq!(
        got, want,
        "{} agents, {} obstacles, seed {}: state hash after {HASHED_CROWD_STEPS} steps. If the walk \
         was meant to change, regenerate: {BLESS}",
        HASHED_CROWD.agents, HASHED_CROWD.obstacles, HASHED_CROWD.seed
    );
}
