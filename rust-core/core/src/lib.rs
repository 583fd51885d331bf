//! Stride core: the numeric heart of the locomotion simulator, in plain Rust.
//!
//! Nothing here knows about WebAssembly or the browser; the `stride-wasm` crate is a thin
//! binding over these types and the `stride` CLI drives them natively.
//!
//! Conventions (see `docs/conventions.md`): metres, seconds and degrees at every interface;
//! ground-plane coordinates `[x, y]`; angles positive to the left (counter-clockwise seen from
//! above); characters are glTF-style, +Y up and +Z forward.

// Tests may use std's float functions (expected values, test fixtures); the library itself calls
// `libm` (rust-core/clippy.toml says why).
#![cfg_attr(test, allow(clippy::disallowed_methods))]

// The error type and the fuzzy engine are crates of their own (rust-core/error, rust-core/fuzzy:
// the engine is compiled for speed in the page's size-optimised build); their paths stay the same.
pub use stride_error as error;
pub use stride_fuzzy as fuzzy;
pub mod geometry;
pub mod io;
pub mod motion;
pub mod planner;
pub mod policy;
pub mod scene;
pub mod sim;

// Every document the core writes, byte for byte what serde_json writes: a test over all the
// layers, so it sits at the top.
#[cfg(test)]
mod document_writer_tests;
#[cfg(test)]
pub(crate) mod test_support;

pub use error::{bail, Error, Result};

#[cfg(all(test, target_family = "wasm"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
