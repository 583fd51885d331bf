//! Fuzzy inference with fuzzylite's semantics, read from and written to FLL.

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

#[cfg(all(test, not(target_family = "wasm")))]
mod golden_tests;

#[cfg(test)]
mod fll_tests;
