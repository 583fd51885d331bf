//! Fuzzy inference with fuzzylite's semantics, read from and written to FLL.
//!
//! A crate of its own (re-exported by stride-core as `stride_core::fuzzy`) so that the page's
//! WebAssembly build compiles the engine for speed and the rest of the core for size.
//!
//! Only evaluation (`Engine::process` and what it calls) is hot. Reading, checking and writing
//! engines (the FLL reader and writer, rule parsing, `Engine::new`) is `#[inline]`: an
//! `#[inline]` function is compiled in the crate that calls it, at that crate's opt-level, so in
//! the page's build this cold code is compiled for size (at opt-level 2 it was 14 KB more). Each
//! crate that calls it gets its own copy, so callers outside stride-core go through
//! `stride_core::io::fll` (docs/benchmarks.md, "Step 4").

// Tests may use std's float functions (expected values, test fixtures); the library itself calls
// `libm` (rust-core/clippy.toml says why).
#![cfg_attr(test, allow(clippy::disallowed_methods))]

pub mod defuzzifier;
pub mod engine;
pub mod fll_parser;
pub mod fll_writer;
pub mod hedge;
pub mod norm;
pub mod number;
pub mod number_format;
pub mod rule;
pub mod term;
pub mod variable;

pub use engine::Engine;

use stride_error::{bail, Error, Result};

#[cfg(test)]
pub(crate) mod test_support;
#[cfg(test)]
pub(crate) use test_support::assert_approx;

#[cfg(all(test, not(target_family = "wasm")))]
mod golden_tests;

#[cfg(test)]
mod fll_tests;

#[cfg(all(test, target_family = "wasm"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
