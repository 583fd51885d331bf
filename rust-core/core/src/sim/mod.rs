//! Scenes and the simulation of agents walking through them.

pub mod agent_grid;
pub mod animation_player;
pub mod character;
pub mod clip_track;
pub mod crowd_bench;
pub mod experiment;
pub mod field_aim;
pub mod foot_skate;
pub mod lookahead;
pub mod outcome;
pub mod point_agent_world;
pub mod rng;
pub mod route;
pub mod scene;
pub mod scene_gen;
pub mod speed_limits;
pub mod world;

#[cfg(test)]
mod trajectory_golden_tests;
