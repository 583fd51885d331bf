//! Skeletons, clips, poses and the motion database of animation intervals.

pub mod abilities;
pub mod analysis;
pub mod build;
pub mod classify;
pub mod clip;
pub mod database;
#[cfg(all(test, not(target_family = "wasm")))]
mod database_tests;
pub mod footskate;
pub mod heading;
pub mod humanoid;
pub mod intervals;
pub mod kinematics;
pub mod knn;
pub mod knn_bench;
pub mod manifest;
pub mod prepare;
pub mod root_motion;
pub mod rotation;
pub mod similarity;
pub mod skeleton;
pub mod source;
pub mod synth;
pub mod synthesize;
#[cfg(all(test, not(target_family = "wasm")))]
mod synthesize_tests;
pub mod synthetic_db;
pub mod two_bone_ik;
pub mod types;
