//! `stride crowd-bench` as a user runs it: the JSON report's keys and types, the summary, the
//! scene files of `public/scenes/` it wrote (each must still be what it writes, so they never
//! drift from the generators), and bad input refused with a message and exit 2.

use std::path::PathBuf;
use std::process::{Command, Output};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stride(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stride"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("stride runs")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The committed scenario files and the command line that wrote each.
const FILES: [(&str, &[&str]); 8] = [
    ("circle-24", &["--scenario", "circle", "--agents", "24"]),
    ("circle-48", &["--scenario", "circle", "--agents", "48"]),
    (
        "circle-24-obstacles",
        &["--scenario", "circle", "--agents", "24", "--obstacles"],
    ),
    ("crossing-40", &["--scenario", "crossing", "--agents", "40"]),
    ("bottleneck-20", &["--scenario", "bottleneck", "--agents", "20"]),
    (
        "preset-sparse-50",
        &["--scenario", "preset-sparse", "--agents", "50"],
    ),
    ("preset-semi-50", &["--scenario", "preset-semi", "--agents", "50"]),
    (
        "preset-cluttered-50",
        &["--scenario", "preset-cluttered", "--agents", "50"],
    ),
];

#[test]
fn the_committed_scene_files_are_what_the_command_writes() {
    let dir = std::env::temp_dir().join(format!("stride-crowd-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, flags) in FILES {
        let path = dir.join(format!("{name}.json"));
        let mut args = vec!["crowd-bench"];
        args.extend(flags);
        args.extend(["--write-scene", path.to_str().unwrap()]);
        let out = stride(&args);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
        assert!(
            stdout(&out).starts_with("wrote "),
            "{name}: walked instead of only writing"
        );
        let written = std::fs::read_to_string(&path).unwrap();
        let committed = std::fs::read_to_string(repo().join(format!("public/scenes/{name}.json")))
            .unwrap_or_else(|e| panic!("public/scenes/{name}.json: {e}"));
        assert!(
            written == committed,
            "public/scenes/{name}.json differs from what `stride crowd-bench {}` writes: write it again with --write-scene",
            flags.join(" ")
        );
        let doc: serde_json::Value = serde_json::from_str(&written).unwrap();
        let agents = 1 + doc["agents"].as_array().map_or(0, Vec::len);
        let wanted: usize = flags[3].parse().unwrap();
        assert_eq!(agents, wanted, "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn json_has_the_issues_keys_with_their_types() {
    let out = stride(&[
        "crowd-bench",
        "--scenario",
        "crossing",
        "--agents",
        "4",
        "--seed",
        "3",
        "--time-limit",
        "4",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(stdout(&out).trim()).expect("one JSON object");
    assert_eq!(v["scenario"], "crossing");
    assert_eq!(v["agents"], 4);
    let rate = v["reached_rate"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&rate));
    for key in [
        "agent_collisions",
        "obstacle_collisions",
        "stuck",
        "reached",
        "collided",
        "timeouts",
    ] {
        assert!(v[key].is_u64(), "{key}: {}", v[key]);
    }
    assert!(v["mean_time_s"].is_f64() || v["mean_time_s"].is_null());
    assert!(v["ns_per_agent_step"].as_f64().unwrap() > 0.0);
    assert_eq!(v["time_limit_s"], 4.0);
    assert_eq!(v["seed"], 3);
    // Every agent has one ending: reached, ended by a collision, or stuck (timeouts included).
    let sum = v["reached"].as_u64().unwrap() + v["collided"].as_u64().unwrap() + v["stuck"].as_u64().unwrap();
    assert_eq!(sum, 4);
    assert!(v["timeouts"].as_u64().unwrap() <= v["stuck"].as_u64().unwrap());
}

#[test]
fn the_summary_says_what_happened() {
    let out = stride(&[
        "crowd-bench",
        "--scenario",
        "circle",
        "--agents",
        "2",
        "--time-limit",
        "3",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.starts_with("circle with 2 agents (seed 1): "), "{text}");
    assert!(
        text.contains("contacts: ") && text.contains("ns per agent-step"),
        "{text}"
    );
}

#[test]
fn bad_input_is_refused_with_a_message_and_exit_2() {
    for (args, says) in [
        (
            &["--scenario", "swirl", "--agents", "4"][..],
            "unknown scenario \"swirl\"",
        ),
        (
            &["--scenario", "circle", "--agents", "0"],
            "agents 0 must be between 1 and 2001",
        ),
        (
            &["--scenario", "circle", "--agents", "1000000"],
            "must be between 1 and 2001",
        ),
        (
            &["--scenario", "preset-sparse", "--agents", "300"],
            "must be between 1 and 201",
        ),
        (
            &["--scenario", "circle", "--agents", "-3"],
            "--agents -3: expected a whole number from 1 to 2001",
        ),
        (
            &["--scenario", "circle", "--agents", "many"],
            "--agents many: expected a whole number",
        ),
        (
            &["--scenario", "circle", "--agents", "4", "--seed", "x"],
            "--seed x: expected a whole number",
        ),
        (
            &["--scenario", "circle", "--agents", "4", "--seed", "4294967296"],
            "from 0 to 4294967295",
        ),
        (
            &["--scenario", "bottleneck", "--agents", "4", "--obstacles"],
            "for the circle only",
        ),
        (
            &["--scenario", "circle", "--agents", "4", "--time-limit", "0"],
            "--time-limit",
        ),
        (
            &["--scenario", "circle", "--agents", "4", "--guidance", "nope"],
            "--guidance: unknown guidance",
        ),
        (&["--agents", "4"], "--scenario is required"),
        (&["--scenario", "circle"], "--agents is required"),
        (
            &["--scenario", "circle", "--agents", "4", "extra"],
            "unexpected argument",
        ),
    ] {
        let mut full = vec!["crowd-bench"];
        full.extend(args);
        let out = stride(&full);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"), "{args:?}");
    }
}

#[test]
fn help_lists_the_command() {
    let out = stride(&["help"]);
    assert!(stdout(&out).contains("crowd-bench --scenario circle|crossing|bottleneck"));
    let out = stride(&["crowd-bench", "--help"]);
    assert!(out.status.success() && stdout(&out).contains("--write-scene FILE"));
}
