//! The top floor: agents walking through a scene, each with a character, the fuzzy planner and
//! the animation policy (or the pure-RL planner), and the measurements of their walks.

pub mod agent_grid;
pub mod animation_player;
pub mod character;
pub mod clip_track;
pub mod crowd_bench;
pub mod experiment;
pub mod field_aim;
pub mod foot_skate;
pub mod lookahead;
pub mod point_agent_world;
pub mod route;
pub mod speed_limits;
pub mod world;

#[cfg(test)]
mod trajectory_golden_tests;
