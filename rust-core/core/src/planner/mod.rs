//! Locomotion planners that turn what an agent perceives into what it plays next.

pub mod pure_rl;
