//! The bottom floor with `geometry`: the scene document (start, goal, obstacles, crowd), the
//! seeded layout generator and its densities, how a walk ends, and the seeded random numbers
//! every stochastic part of the core draws from. Nothing here knows about motion, planning or
//! the simulation.

pub mod crowd_layout;
pub mod crowd_scenarios;
pub mod document;
pub mod generator;
pub mod outcome;
pub mod planner_choice;
pub mod rng;
