//! Scenes and the simulation of agents walking through them.

pub mod rng;
pub mod scene;
pub mod scene_gen;
pub mod world;
