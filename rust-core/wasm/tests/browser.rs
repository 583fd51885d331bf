//! The binding exercised as WebAssembly in headless Chromium (`wasm-pack test --headless --chrome`).
#![cfg(target_family = "wasm")]

use stride_wasm::RawWorld;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn world_walks_to_the_goal() {
    let mut world = RawWorld::new(r#"{"version":1,"agent":{"position":[0,0]},"goal":[3,0]}"#).unwrap();
    for _ in 0..600 {
        world.step(1.0 / 60.0);
    }
    assert!(world.reached());
}

#[wasm_bindgen_test]
fn bad_scene_is_an_error_not_a_panic() {
    let err = RawWorld::new(r#"{"version":1,"agent":{"position":[0,"x"]},"goal":[3,0]}"#);
    assert!(err.is_err());
}
