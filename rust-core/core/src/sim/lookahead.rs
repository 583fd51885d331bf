//! A short look ahead through the motion graph: whether playing an interval keeps the
//! character clear of the obstacles, and leaves a way to go on clear at the next decisions.
//!
//! Why: the fuzzy planner reacts to what it sees now, and was shaped on a point agent that
//! turns at 180 deg/s and stops at once. A character can only do what its clips do: turns of
//! at most ~60 deg/s, a stop that takes a step, and at each foot plant a choice among the K
//! neighbours of the interval that just ended (a right turn is not a neighbour of a left turn).
//! So the animation controller checks, before it commits to the policy's choice, that the
//! root path of the chosen interval and of at least one sequence of choices after it (the
//! depth) stays clear; when it does not, the most valuable choice that does is played instead.
//! Intervals that end standing (a stop, a turn on the spot) end a sequence safely.
//!
//! The paths are the clips' own root motion, sampled a few times per interval; the cross-fade
//! that starts each interval bends the real path a little, which the margin covers.

use glam::DVec2;

use super::clip_track::{ClipTrack, RootDelta};
use crate::motion::database::MotionDb;

/// Root poses sampled along each interval (at 1/n, 2/n, ... n/n of it).
const PATH_SAMPLES: usize = 4;
/// Intervals slower than this end a look-ahead sequence: the character can stand there, m/s.
const RESTING_SPEED_MPS: f64 = 0.25;

/// A root pose on the ground: position and heading (radians from +x, positive = left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundPose {
    pub position: DVec2,
    pub heading: f64,
}

impl GroundPose {
    /// This pose moved by a root delta given in its own heading frame.
    fn moved(self, d: RootDelta) -> GroundPose {
        let (sin, cos) = libm::sincos(self.heading);
        let forward = DVec2::new(cos, sin);
        let left = DVec2::new(-sin, cos);
        GroundPose {
            position: self.position + forward * d.forward + left * d.left,
            heading: self.heading + d.yaw,
        }
    }
}

/// Where a walk ends well: within `radius` of `center`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalDisk {
    pub center: DVec2,
    pub radius: f64,
}

/// The clearance a predicted path must keep, m: more while moving (the cross-fade into a
/// moving interval bends its path by a few centimetres per m/s), less standing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    pub moving_m: f64,
    pub resting_m: f64,
}

impl Margins {
    /// Neither margin above `most` (an agent already that close may not get closer).
    pub fn at_most(self, most: f64) -> Margins {
        Margins {
            moving_m: self.moving_m.min(most),
            resting_m: self.resting_m.min(most),
        }
    }
}

#[derive(Debug, Clone)]
pub struct Lookahead {
    /// Per interval: the root pose at each sample, relative to the interval's start.
    paths: Vec<[RootDelta; PATH_SAMPLES]>,
    /// Per interval: what can play after it (the continuations of its neighbours that keep
    /// the way back open), in the database's nearest-first order.
    options: Vec<Vec<usize>>,
    resting: Vec<bool>,
    /// The farthest any interval's root gets from where it started, m.
    step_reach_m: f64,
}

impl Lookahead {
    /// `options(id)` lists what the simulation may play when interval `id` ends.
    pub fn new(db: &MotionDb, tracks: &[ClipTrack], options: impl Fn(usize) -> Vec<usize>) -> Lookahead {
        let paths: Vec<[RootDelta; PATH_SAMPLES]> = db
            .intervals
            .iter()
            .map(|it| {
                let track = &tracks[it.clip];
                std::array::from_fn(|k| {
                    let t = it.start + it.duration() * (k + 1) as f64 / PATH_SAMPLES as f64;
                    track.delta(it.start, t)
                })
            })
            .collect();
        let step_reach_m = paths
            .iter()
            .flat_map(|p| p.iter().map(|d| libm::hypot(d.forward, d.left)))
            .fold(0.0, f64::max);
        Lookahead {
            paths,
            options: (0..db.intervals.len()).map(options).collect(),
            resting: db
                .intervals
                .iter()
                .map(|it| it.speed < RESTING_SPEED_MPS)
                .collect(),
            step_reach_m,
        }
    }

    /// How far from its position a sequence of `depth` intervals can take the root, m: beyond
    /// this no obstacle matters to [`Self::keeps_clear`].
    pub fn reach_m(&self, depth: u32) -> f64 {
        self.step_reach_m * f64::from(depth)
    }

    /// The smallest clearance along `interval` played from `from`, and where it ends.
    pub fn walk(
        &self,
        interval: usize,
        from: GroundPose,
        clearance: &impl Fn(DVec2) -> f64,
    ) -> (f64, GroundPose) {
        let Some(path) = self.paths.get(interval) else {
            return (f64::NEG_INFINITY, from);
        };
        let mut least = f64::INFINITY;
        for d in path {
            let c = clearance(from.moved(*d).position);
            if c.is_nan() {
                // `min` would skip a NaN: an unknown clearance is no clearance.
                return (f64::NAN, from);
            }
            least = least.min(c);
        }
        (least, from.moved(path[PATH_SAMPLES - 1]))
    }

    /// Whether `interval` ends standing, and the clearance its path must keep for that.
    fn margin_of(&self, interval: usize, margin: Margins) -> (bool, f64) {
        let resting = self.resting.get(interval).copied().unwrap_or(false);
        (
            resting,
            if resting {
                margin.resting_m
            } else {
                margin.moving_m
            },
        )
    }

    /// Whether `interval`, played from `from`, keeps its margin of clearance and either ends
    /// standing or is followed, within `depth` intervals in all, by a sequence that does.
    pub fn keeps_clear(
        &self,
        interval: usize,
        from: GroundPose,
        depth: u32,
        margin: Margins,
        clearance: &impl Fn(DVec2) -> f64,
    ) -> bool {
        let (least, end) = self.walk(interval, from, clearance);
        let (resting, needed) = self.margin_of(interval, margin);
        if least.is_nan() || least < needed {
            return false;
        }
        if depth <= 1 || resting {
            return true;
        }
        self.options[interval]
            .iter()
            .any(|&next| self.keeps_clear(next, end, depth - 1, margin, clearance))
    }

    /// How many intervals, `interval` first and at most `depth` in all, it takes a clear
    /// sequence played from `from` to bring the root into `goal` (the first sample inside
    /// counts: the walk ends there), or `None` if none does.
    pub fn intervals_to_reach(
        &self,
        interval: usize,
        from: GroundPose,
        depth: u32,
        goal: GoalDisk,
        margin: Margins,
        clearance: &impl Fn(DVec2) -> f64,
    ) -> Option<u32> {
        let path = self.paths.get(interval)?;
        let (_, needed) = self.margin_of(interval, margin);
        for d in path {
            let p = from.moved(*d).position;
            let c = clearance(p);
            if c.is_nan() || c < needed {
                return None;
            }
            if p.distance(goal.center) <= goal.radius {
                return Some(1);
            }
        }
        if depth <= 1 {
            return None;
        }
        let end = from.moved(path[PATH_SAMPLES - 1]);
        self.options[interval]
            .iter()
            .filter_map(|&next| self.intervals_to_reach(next, end, depth - 1, goal, margin, clearance))
            .min()
            .map(|n| n + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_character;
    #[cfg(target_family = "wasm")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn a_wall_close_ahead_is_seen_and_open_ground_is_clear() {
        let c = default_character();
        let look = c.lookahead();
        let start = c.start_interval();
        let at = GroundPose {
            position: DVec2::ZERO,
            heading: 0.0,
        };
        let open = |_: DVec2| f64::INFINITY;
        let m = Margins {
            moving_m: 0.05,
            resting_m: 0.02,
        };
        assert!(look.keeps_clear(start, at, 3, m, &open));
        // A wall 0.3 m ahead across the whole way: the first step already runs into it.
        let wall = |p: DVec2| 0.3 - p.x;
        assert!(!look.keeps_clear(start, at, 3, m, &wall));
        // The walk's step goes forward as far as the interval's speed says.
        let (_, end) = look.walk(start, at, &open);
        let it = &c.db.intervals[start];
        let expected = it.speed * it.duration();
        assert!(
            (end.position.length() - expected).abs() < 0.15 * expected,
            "walked {} m, speed x duration = {expected} m",
            end.position.length()
        );
        assert!(look.reach_m(2) > 2.0 * 0.5 && look.reach_m(2).is_finite());
        // Depth 1 only checks the interval itself; a wall 4 m ahead does not stop it.
        let far_wall = |p: DVec2| 4.0 - p.x;
        assert!(look.keeps_clear(start, at, 1, m, &far_wall));
        // Bad input never panics: an unknown interval is simply not clear.
        assert!(!look.keeps_clear(usize::MAX, at, 3, m, &open));
        let nan = |_: DVec2| f64::NAN;
        assert!(!look.keeps_clear(start, at, 3, m, &nan));
    }

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn a_goal_within_a_few_steps_is_found_and_one_behind_a_wall_is_not() {
        let c = default_character();
        let look = c.lookahead();
        let start = c.start_interval();
        let at = GroundPose {
            position: DVec2::ZERO,
            heading: 0.0,
        };
        let m = Margins {
            moving_m: 0.05,
            resting_m: 0.0,
        };
        let open = |_: DVec2| f64::INFINITY;
        let step = look.walk(start, at, &open).1.position.length();
        // A goal at the end of the first step is reached by it; one three steps out takes more.
        assert_eq!(
            look.intervals_to_reach(
                start,
                at,
                3,
                GoalDisk {
                    center: DVec2::new(step, 0.0),
                    radius: 0.3
                },
                m,
                &open
            ),
            Some(1)
        );
        let far = look.intervals_to_reach(
            start,
            at,
            3,
            GoalDisk {
                center: DVec2::new(2.5 * step, 0.0),
                radius: 0.3,
            },
            m,
            &open,
        );
        assert!(far.is_some_and(|n| n > 1), "{far:?}");
        // Out of reach, or behind a wall across the way: none.
        assert_eq!(
            look.intervals_to_reach(
                start,
                at,
                3,
                GoalDisk {
                    center: DVec2::new(100.0, 0.0),
                    radius: 0.3
                },
                m,
                &open
            ),
            None
        );
        let wall = |p: DVec2| (0.5 * step - p.x).abs() - 0.1;
        assert_eq!(
            look.intervals_to_reach(
                start,
                at,
                3,
                GoalDisk {
                    center: DVec2::new(step, 0.0),
                    radius: 0.3
                },
                m,
                &wall
            ),
            None
        );
        assert_eq!(
            look.intervals_to_reach(
                usize::MAX,
                at,
                3,
                GoalDisk {
                    center: DVec2::ZERO,
                    radius: 0.3
                },
                m,
                &open
            ),
            None
        );
    }
}
