//! Skeletons, clips, poses and the motion database of animation intervals.

pub mod clip;
pub mod database;
pub mod skeleton;
pub mod synth;
