//! The binding exercised as WebAssembly in headless Chromium (`wasm-pack test --headless --chrome`).
#![cfg(target_family = "wasm")]

use stride_wasm::{RawMotionDb, RawWorld};
use wasm_bindgen::{JsCast, JsError};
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
    let message = String::from(
        wasm_bindgen::JsValue::from(e)
            .dyn_into::<js_sys::Error>()
            .unwrap()
            .message(),
    );
    // The page's module reads BVH (issue #15): a truncated file is the reader's error.
    assert!(message.contains("BVH: file ends early"), "{message}");
    assert!(RawMotionDb::from_json("{\"format\":\"other\"}", b"").is_err());
}

#[wasm_bindgen_test]
fn bad_sets_are_errors_not_panics() {
    let bvh = |root: &str| {
        format!(
            "HIERARCHY\nROOT {root}\n{{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n End Site\n {{\n  OFFSET 0 1 0\n }}\n}}\nMOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0 0 0 0\n0 0 0 0 0 0\n"
        )
    };
    let message = |e: JsError| {
        String::from(
            wasm_bindgen::JsValue::from(e)
                .dyn_into::<js_sys::Error>()
                .unwrap()
                .message(),
        )
    };
    let (a, b) = (bvh("Hips"), bvh("Pelvis"));
    let bytes = [a.as_bytes(), b.as_bytes()].concat();
    let names = vec!["a.bvh".to_string(), "b.bvh".to_string()];
    let lengths = [a.len() as u32, b.len() as u32];
    let e = RawMotionDb::build_set(names.clone(), &bytes, &lengths, 0, 0).unwrap_err();
    assert!(message(e).contains("b.bvh: its skeleton differs from a.bvh's"));
    // Lengths past the bytes, or not one per name, are refused before any file is read.
    let e = RawMotionDb::build_set(names.clone(), &bytes, &[a.len() as u32, b.len() as u32 + 1], 0, 0)
        .unwrap_err();
    assert!(message(e).contains("b.bvh"));
    assert!(RawMotionDb::build_set(names, &bytes, &lengths[..1], 0, 0).is_err());
}
