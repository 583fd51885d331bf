//! The scene reader, `Scene::from_json` (CLI files, the page's share links).

use stride_core::scene::document::Scene;

use crate::support::{case_count, json_mutant, repo_file, run_cases, text, within_limit};

/// The shipped scenes, and the cluttered one with a planner choice (`planner`'s system,
/// helpers and chooser).
fn seeds() -> Vec<(String, serde_json::Value)> {
    let mut seeds = shipped();
    let mut chosen = seeds[2].1.clone();
    chosen["planner"] = serde_json::json!({
        "system": "paper",
        "navigation_field": true,
        "lookahead": false,
        "progress_choice": true,
        "chooser": "greedy",
    });
    seeds.push(("cluttered.json with a planner choice".to_string(), chosen));
    seeds
}

fn shipped() -> Vec<(String, serde_json::Value)> {
    ["sparse", "semi-cluttered", "cluttered"]
        .iter()
        .map(|name| {
            let path = repo_file(&format!("public/scenes/{name}.json"));
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (
                format!("{name}.json"),
                serde_json::from_str(&text).expect("a shipped scene is JSON"),
            )
        })
        .collect()
}

fn read(bytes: &[u8]) -> Result<(), String> {
    let scene = Scene::from_json(&text(bytes)).map_err(|e| e.message().to_string())?;
    // What reads must write a scene that reads back the same.
    let again =
        Scene::from_json(&scene.to_json()).map_err(|e| format!("written scene does not read back: {e}"));
    match again {
        Ok(s) if s == scene => Ok(()),
        Ok(_) => panic!("written scene reads back different"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
#[ignore = "release: scripts/test.sh runs it with --ignored"]
fn scene_reader_fuzz() {
    let seeds = seeds();
    for (_, seed) in &seeds {
        assert!(Scene::from_json(&seed.to_string()).is_ok(), "seed scene reads");
    }
    run_cases(
        "scene",
        case_count(10_000),
        |rng| {
            let (name, seed) = rng.pick(&seeds);
            json_mutant(seed, name, rng)
        },
        read,
    );
}

#[test]
fn scene_deep_nesting_is_refused() {
    let deep = format!("{}1{}", "[".repeat(100_000), "]".repeat(100_000));
    let e = within_limit("deep scene", deep.len(), || Scene::from_json(&deep)).unwrap_err();
    assert!(e.message().contains("recursion limit"), "{e}");
}
