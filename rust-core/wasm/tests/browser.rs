//! The binding exercised as WebAssembly in headless Chromium (`wasm-pack test --headless --chrome`).
#![cfg(target_family = "wasm")]

use stride_wasm::{RawMotionDb, RawWorld};
use wasm_bindgen::JsCast;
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

#[wasm_bindgen_test]
fn bad_motion_files_are_errors_not_panics() {
    assert!(RawMotionDb::build(b"glTF\x02\x00\x00\x00", "x.glb", None, 0, 0).is_err());
    let e = RawMotionDb::build(b"HIERARCHY\nROOT", "x.bvh", None, 6, 8).unwrap_err();
    let message = wasm_bindgen::JsValue::from(e)
        .dyn_into::<js_sys::Error>()
        .unwrap()
        .message();
    assert!(String::from(message).contains("BVH import is not part of this build"));
    assert!(RawMotionDb::from_json("{\"format\":\"other\"}", b"").is_err());
}
