//! The top floor: agents walking through a scene, each with a character, the fuzzy planner and
//! the animation policy (or the pure-RL planner), and the measurements of their walks.

pub mod agent;
pub mod agent_grid;
pub mod animation_player;
pub mod character;
pub mod clip_track;
pub mod closed_loop;
pub mod crowd_bench;
pub mod crowd_scenario;
pub mod decision;
pub mod experiment;
pub mod field_aim;
pub mod field_cache;
pub mod foot_lock;
pub mod foot_skate;
pub mod guidance;
#[cfg(test)]
mod guidance_tests;
mod keep_clear;
pub mod lookahead;
pub mod pair_contacts;
mod perceive;
pub mod planner_choice;
pub mod plans;
pub mod point_agent_world;
pub mod reciprocal;
mod report;
pub mod route;
pub mod scene_change;
pub mod settings;
pub mod speed_limits;
pub mod world;
#[cfg(test)]
mod world_tests;

#[cfg(test)]
mod trajectory_golden_tests;
