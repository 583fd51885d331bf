//! The pure-RL baseline planner the paper compares against (Massoudi & Bagheri, §4, Table 1):
//! tabular Q-learning of the whole task over the motion database's intervals, with a state that
//! holds the goal and the nearest obstacles (distance, bearing, shape and size, orientation), so
//! it grows with the clutter of the environment and is trained per environment.
//! See `docs/pure-rl.md`.

pub mod config;
pub mod encoding;
pub mod evaluation;
pub mod kinematics;
pub mod layout;
pub mod planner;
pub mod q_table;
pub mod survey;
pub mod trainer;

pub use config::PureRlConfig;
pub use encoding::StateEncoder;
pub use evaluation::{evaluate, EvalSummary};
pub use planner::PureRlPlanner;
pub use trainer::{PureRlCurvePoint, PureRlTraining};
