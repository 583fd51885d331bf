//! Skeletons, clips, poses and the motion database of animation intervals.

pub mod analysis;
pub mod clip;
pub mod database;
pub mod footskate;
pub mod heading;
pub mod humanoid;
pub mod intervals;
pub mod kinematics;
pub mod knn;
pub mod knn_bench;
pub mod manifest;
pub mod root_motion;
pub mod rotation;
pub mod similarity;
pub mod skeleton;
pub mod source;
pub mod synth;
