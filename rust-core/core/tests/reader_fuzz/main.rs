//! Fuzz runs of every reader of outside data: structure-aware mutations of real files (the
//! repository's shipped character, database, policy, scenes and planners, and `../shared`'s
//! characters and BVH takes when present) must each end in `Ok` or an `Err` with a message:
//! no panic, no case over 1 s, no allocation beyond the case's cap (`support.rs`).
//!
//! The runs take a few seconds in release and minutes in debug, so they are `#[ignore]`d and
//! scripts/test.sh runs them with `cargo test --release --test reader_fuzz -- --ignored`; the
//! named regression cases (inputs the runs once found) run in every `cargo test`. A run is
//! repeatable: its seed is `STRIDE_FUZZ_SEED` (else `PROPTEST_RNG_SEED`, else fixed), a failing
//! case prints the seed and case number to rerun it alone (`STRIDE_FUZZ_CASE`), and
//! `STRIDE_FUZZ_CASES` changes the number of cases.
#![cfg(not(target_family = "wasm"))] // native only: a global allocator, files

mod support;

mod bvh;
mod gltf;
mod motion_db;
mod policy;
mod pure_rl;
mod scene;
