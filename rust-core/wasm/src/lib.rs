//! WebAssembly binding of `stride-core`: thin newtypes that copy plain numbers and typed arrays
//! out. Errors cross as JavaScript `Error`s carrying the core's message; nothing here panics on
//! bad input. The TypeScript bridge (`web/bridge/`) owns freeing these objects.

mod character;
// The crowd benchmark (and `RawEngine::bench`) only in the module `scripts/build-wasm.sh
// --bench` builds (`npm run bench:sim-wasm`, `bench:fuzzy-wasm`), not the page's (issue #7).
#[cfg(feature = "bench")]
mod crowd_bench;
mod fuzzy;
mod motion;
mod policy;
mod pose_buffer;
mod pure_rl;
mod simulation;
mod world;

pub use character::RawCharacter;
#[cfg(feature = "bench")]
pub use crowd_bench::RawCrowdBench;
pub use fuzzy::RawEngine;
pub use motion::RawMotionDb;
pub use policy::{RawPolicy, RawTrainer};
pub use pure_rl::{train_pure_rl, RawPureRlPlanner};
pub use simulation::{check_planner_engine, default_planner_engine, generate_scene, RawSimulation};
pub use world::RawWorld;

use wasm_bindgen::prelude::*;

/// Converts a core error into a JavaScript `Error` with the same message.
pub(crate) fn js_error(e: stride_core::Error) -> JsError {
    JsError::new(e.message())
}

/// The version of the core, for the page's about box and for checking the bridge matches.
#[wasm_bindgen(js_name = coreVersion)]
pub fn core_version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
