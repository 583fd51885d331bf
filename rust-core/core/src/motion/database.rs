//! The motion database: animation intervals cut from clips, each with its K most similar
//! successors (paper §3.2.1, eqs. 1-3). Serialized as `stride-motion-db` v1
//! (schema: `docs/schemas/stride-motion-db.schema.json`).

use serde::{Deserialize, Serialize};

use super::clip::Clip;
use super::skeleton::Skeleton;

pub const MOTION_DB_FORMAT: &str = "stride-motion-db";
pub const MOTION_DB_VERSION: u32 = 1;

/// Which feet are on the ground at the start of an interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPhase {
    LeftStance,
    RightStance,
    DoubleSupport,
    Flight,
}

/// A possible successor of an interval: its id, the equation (2) cost of the switch and the
/// equation (3) weight `W_n = 1 - cost_n / sum_i cost_i`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Neighbor {
    pub id: usize,
    pub cost: f64,
    pub weight: f64,
}

/// A short segment of a clip between two foot plants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    pub id: usize,
    /// Index into [`MotionDb::clips`].
    pub clip: usize,
    /// Start and end in seconds within the clip.
    pub start: f64,
    pub end: f64,
    pub contact: ContactPhase,
    /// Mean ground speed over the interval, m/s.
    pub speed: f64,
    /// Mean turn rate, deg/s, positive = left.
    pub turn_rate: f64,
    /// Heading change from start to end, degrees, positive = left.
    pub heading_change: f64,
    /// Successors, nearest (lowest cost) first; never the interval itself.
    pub neighbors: Vec<Neighbor>,
}

impl Interval {
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// Everything the animation controller needs at run time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionDb {
    pub format: String,
    pub version: u32,
    pub skeleton: Skeleton,
    pub clips: Vec<Clip>,
    pub k: usize,
    /// Normalized-time samples per interval used by equation (2).
    pub samples: usize,
    /// Crossfade duration between two intervals, seconds.
    pub transition_time: f64,
    pub intervals: Vec<Interval>,
}
