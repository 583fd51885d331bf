//! Fuzzy inference with fuzzylite's semantics, read from and written to FLL.
//!
//! A crate of its own (re-exported by stride-core as `stride_core::fuzzy`) so that the page's
//! WebAssembly build compiles the engine for speed and the rest of the core for size.

// Tests may use std's float functions (expected values, test fixtures); the library itself calls
// `libm` (rust-core/clippy.toml says why).
#![cfg_attr(test, allow(clippy::disallowed_methods))]

pub mod defuzzifier;
pub mod engine;
pub mod fll_parser;
pub mod fll_writer;
pub mod hedge;
pub mod norm;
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
