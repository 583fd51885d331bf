//! Scenes and the simulation of agents walking through them.

pub mod scene;
pub mod world;
