//! The full simulation as WebAssembly in headless Chromium: the shipped character walks.
#![cfg(target_family = "wasm")]

use stride_wasm::{generate_scene, RawCharacter, RawSimulation};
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
