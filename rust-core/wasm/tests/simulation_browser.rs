//! The full simulation as WebAssembly in headless Chromium: the shipped character walks.
//! The pure-RL test builds in `public/planners/pure-rl-sparse.json`, which is generated: run
//! `scripts/build-planners.sh` first (`npm test` does).
#![cfg(target_family = "wasm")]

use stride_wasm::{generate_scene, RawCharacter, RawPureRlPlanner, RawSimulation};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn character() -> RawCharacter {
    RawCharacter::new(
        include_str!("../../../public/motion/default-db.json"),
        include_bytes!("../../../public/models/character.glb"),
        include_str!("../../../public/policies/default-policy.json"),
    )
    .unwrap()
}

#[wasm_bindgen_test]
fn the_character_walks_to_an_open_goal_and_poses_every_joint() {
    let c = character();
    let mut sim = RawSimulation::new(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,2]}"#,
        &c,
        None,
    )
    .unwrap();
    for _ in 0..1200 {
        sim.step(1.0 / 60.0);
    }
    assert_eq!(sim.outcome(0), "reached");
    let joints = sim.joint_names().len();
    assert_eq!(sim.pose(0).length() as usize, 4 * joints + 3);
    assert!(sim.controller_state(0).length() >= 3);
}

#[wasm_bindgen_test]
fn bad_scenes_and_policies_are_errors_not_panics() {
    let c = character();
    assert!(RawSimulation::new(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[1e999,0]}"#,
        &c,
        None
    )
    .is_err());
    assert!(c.with_policy("{\"format\":\"stride-policy\"").is_err());
    let mut sim = RawSimulation::new(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[3,0]}"#,
        &c,
        None,
    )
    .unwrap();
    assert!(sim
        .set_scene(r#"{"version":1,"agent":{"position":[0,0]},"goal":[3,0],"obstacles":[{"shape":"cone"}]}"#)
        .is_err());
    assert!(generate_scene("dense", 1).is_err());
    assert!(generate_scene("cluttered", 1).unwrap().contains("\"obstacles\""));
}

#[wasm_bindgen_test]
fn a_crowd_poses_in_one_copy_and_the_page_gets_paths_and_perceived_obstacles() {
    let c = character();
    let mut sim = RawSimulation::new(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,0],
            "obstacles":[{"shape":"box","center":[5,0],"size":[1,4]}],
            "agents":[{"position":[10,7],"heading_deg":180,"goal":[0,7]},
                      {"position":[0,-7],"goal":[10,-7]}]}"#,
        &c,
        None,
    )
    .unwrap();
    for _ in 0..90 {
        sim.step(1.0 / 60.0);
    }
    let stride = 4 * sim.joint_names().len() + 3;
    let all = sim.poses(99).to_vec();
    assert_eq!(all.len(), 3 * stride);
    assert_eq!(&all[stride..2 * stride], sim.pose(1).to_vec().as_slice());
    // Around the 4 m wall: longer than the straight 10 m, shorter than a wide detour.
    let shortest = sim.shortest_path_length(0.0, 0.0, 10.0, 0.0);
    assert!(shortest > 10.0 && shortest < 12.0, "{shortest}");
    assert!(sim.shortest_path_length(5.0, 0.0, 10.0, 0.0).is_nan());
    let seen = sim.perceived_obstacle(0).to_vec();
    assert_eq!(seen.len(), 5, "the wall ahead is perceived: {seen:?}");
    assert_eq!(seen[0], 0.0);
    assert!(
        (seen[1] - 4.5).abs() < 1e-9 && (seen[4] - 2.0).abs() < 1e-9,
        "{seen:?}"
    );
    assert!(sim.perceived_obstacle(7).to_vec().is_empty());
}

#[wasm_bindgen_test]
fn the_shipped_pure_rl_baseline_walks_the_character_and_a_broken_one_is_refused() {
    let c = character();
    let planner =
        RawPureRlPlanner::new(include_str!("../../../public/planners/pure-rl-sparse.json"), &c).unwrap();
    assert_eq!(planner.density(), "sparse");
    assert_eq!(planner.state_parameters(), 11);
    let mut sim = RawSimulation::new(
        r#"{"version":1,"agent":{"position":[0,0]},"goal":[8,0]}"#,
        &c,
        None,
    )
    .unwrap();
    sim.use_pure_rl(&planner).unwrap();
    for _ in 0..240 {
        sim.step(1.0 / 60.0);
    }
    let report = sim.metrics(0);
    assert!(report.contains("\"transitions\""), "{report}");
    assert!(planner.fallback_rate() <= 1.0);
    assert!(RawPureRlPlanner::new(r#"{"format":"stride-pure-rl","version":1,"table":["#, &c).is_err());
}

#[wasm_bindgen_test]
fn an_engine_set_during_the_walk_steers_it_and_a_bad_one_is_refused_keeping_the_one_in_force() {
    let c = character();
    let scene = r#"{"version":1,"agent":{"position":[0,0]},"goal":[12,3],
        "obstacles":[{"shape":"cylinder","center":[5,2.5],"radius":0.6}]}"#;
    let shipped = stride_wasm::default_planner_engine();
    let edited = shipped.replace(
        "term: walk   Triangle  0.900 1.300 1.700",
        "term: walk   Triangle  0.300 0.500 0.700",
    );
    assert_ne!(edited, shipped);
    let walk = |change: &dyn Fn(&mut RawSimulation)| {
        let mut sim = RawSimulation::new(scene, &c, None).unwrap();
        sim.step_fixed(60);
        change(&mut sim);
        assert!(sim.time() > 0.99, "not restarted");
        sim.step_fixed(480);
        sim.agent_states().to_vec()
    };
    let unchanged = walk(&|_| {});
    let refused = walk(&|sim| {
        assert!(sim
            .set_engine("Engine: x\nInputVariable: goal_angle\n  range: 0 z\n")
            .is_err());
        assert!(sim.set_engine(&edited.replace("speed", "pace")).is_err());
        assert!(stride_wasm::check_planner_engine(&edited.replace("mask", "blend")).is_err());
    });
    assert_eq!(refused, unchanged, "a refused engine leaves the one in force");
    let steered = walk(&|sim| sim.set_engine(&edited).unwrap());
    assert_ne!(steered, unchanged, "the edited engine steers");
    assert!(stride_wasm::check_planner_engine(&edited).is_ok());
}
