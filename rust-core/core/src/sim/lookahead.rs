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
//! The paths are the root motion the simulation itself will play, sampled a few times per
//! interval: each interval of a sequence starts with the paper's cross-fade out of the one
//! before it, which bends its path (a stop out of a walk slides on by a good part of a step), so
//! a path is prepared for every pair of an interval and what may follow it, by playing the pair
//! with the simulation's own [`AnimationPlayer`] and time step. The margin covers what is not
//! predicted: the path between samples and the other agents' moves.

use glam::DVec2;

use super::animation_player::AnimationPlayer;
use super::clip_track::{ClipTrack, RootDelta};
use crate::motion::database::MotionDb;

/// Root poses sampled along each interval (at 1/n, 2/n, ... n/n of it): at least this many.
const PATH_SAMPLES: usize = 4;
/// And no farther apart than this along the interval's root path, m. Between two samples the
/// check sees nothing: an obstacle the straight chord between them touches at its middle is
/// at most `sqrt(r² + (s/2)²)` from both, which for the agent's radius `r` = 0.3 m stays
/// under `r` plus the moving margin (0.15 m) while the spacing `s` is below 0.67 m. Four
/// samples cover a default walk's interval (about 0.6 m) well inside that; a character that
/// walks 3 m per interval (a tall robot at 3-5 m/s deciding every 0.8 s) needs a dozen, and
/// with four it walked into the posts between them (RobotExpressive: 16 collisions in 30
/// cluttered layouts, 11 with samples every 0.6 m and before the start interval was checked).
const SAMPLE_SPACING_M: f64 = 0.3;
/// No more than this many samples per interval, whatever its length.
const MAX_PATH_SAMPLES: usize = 64;
// Intervals slower than the resting pace (the one a character's abilities are measured with)
// end a look-ahead sequence: the character can stand there.
use crate::motion::abilities::RESTING_SPEED_MPS;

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

/// The root pose at each sample of an interval, relative to where it started.
type Path = Box<[RootDelta]>;

#[derive(Debug, Clone)]
pub struct Lookahead {
    /// Per interval: the root pose at each sample, relative to the interval's start, played
    /// on its own (no cross-fade): for a pair that was not prepared.
    paths: Vec<Path>,
    /// Per interval: what can play after it (the continuations of its neighbours that keep
    /// the way back open), in the database's nearest-first order.
    options: Vec<Vec<usize>>,
    /// Per interval `a`, in the order of `options[a]`: the path of each option started as `a`
    /// ends, cross-fading out of it, relative to the pose where `a` ended.
    after: Vec<Vec<Path>>,
    resting: Vec<bool>,
    /// Per interval: how long it plays, s (when each sample is reached, for moving obstacles).
    durations: Vec<f64>,
    /// The farthest any interval's root gets from where it started, m.
    step_reach_m: f64,
    /// The fastest interval's speed, m/s.
    top_speed_mps: f64,
}

impl Lookahead {
    /// As the `previous` of a sequence: nothing played before its first interval, which plays
    /// its own path (an agent's first step).
    pub const FROM_REST: usize = usize::MAX;

    /// `options(id)` lists what the simulation may play when interval `id` ends; the pairs are
    /// played as the simulation plays them, with cross-fades of `fade_duration` s and steps of
    /// `dt` s.
    pub fn new(
        db: &MotionDb,
        tracks: &[ClipTrack],
        options: impl Fn(usize) -> Vec<usize>,
        fade_duration: f64,
        dt: f64,
    ) -> Lookahead {
        let samples: Vec<usize> = db
            .intervals
            .iter()
            .map(|it| sample_count(it.speed * it.duration()))
            .collect();
        let paths: Vec<Path> = db
            .intervals
            .iter()
            .zip(&samples)
            .map(|(it, &n)| {
                let track = &tracks[it.clip];
                (0..n)
                    .map(|k| {
                        let t = it.start + it.duration() * (k + 1) as f64 / n as f64;
                        track.delta(it.start, t)
                    })
                    .collect()
            })
            .collect();
        let options: Vec<Vec<usize>> = (0..db.intervals.len()).map(options).collect();
        let after = options
            .iter()
            .enumerate()
            .map(|(a, next)| {
                played_after(db, tracks, a, next, &samples, fade_duration, dt).unwrap_or_default()
            })
            .collect();
        let step_reach_m = paths
            .iter()
            .flat_map(|p| p.iter().map(|d| libm::hypot(d.forward, d.left)))
            .fold(0.0, f64::max);
        Lookahead {
            paths,
            options,
            after,
            resting: db
                .intervals
                .iter()
                .map(|it| it.speed < RESTING_SPEED_MPS)
                .collect(),
            durations: db.intervals.iter().map(|it| it.duration()).collect(),
            step_reach_m,
            top_speed_mps: db.intervals.iter().map(|it| it.speed).fold(0.0, f64::max),
        }
    }

    /// How far from its position a sequence of `depth` intervals can take the root, m: beyond
    /// this no obstacle matters to [`Self::keeps_clear`].
    pub fn reach_m(&self, depth: u32) -> f64 {
        self.step_reach_m * f64::from(depth)
    }

    /// The farthest any interval's root gets from where it started, m.
    pub fn step_reach_m(&self) -> f64 {
        self.step_reach_m
    }

    /// The fastest any interval walks, m/s: how far another agent can come in a given time.
    pub fn top_speed_mps(&self) -> f64 {
        self.top_speed_mps
    }

    /// The path of `interval` started as `previous` ends: the cross-faded one when `interval`
    /// is among `previous`'s options, else (and for [`Self::FROM_REST`]) its own.
    fn path(&self, previous: usize, interval: usize) -> Option<&Path> {
        let prepared = self.options.get(previous).and_then(|options| {
            let k = options.iter().position(|&o| o == interval)?;
            self.after[previous].get(k)
        });
        prepared.or_else(|| self.paths.get(interval))
    }

    /// The smallest clearance along `interval` played from `from` as `previous` ends, `from_s`
    /// seconds from now, and where it ends. `clearance(point, t)` is the clearance at `point`
    /// `t` seconds from now (other agents move).
    pub fn walk(
        &self,
        previous: usize,
        interval: usize,
        from: GroundPose,
        from_s: f64,
        clearance: &impl Fn(DVec2, f64) -> f64,
    ) -> (f64, GroundPose) {
        let Some(path) = self.path(previous, interval) else {
            return (f64::NEG_INFINITY, from);
        };
        let duration = self.duration(interval);
        let mut least = f64::INFINITY;
        for (k, d) in path.iter().enumerate() {
            let c = clearance(
                from.moved(*d).position,
                from_s + sample_time(duration, k, path.len()),
            );
            if c.is_nan() {
                // `min` would skip a NaN: an unknown clearance is no clearance.
                return (f64::NAN, from);
            }
            least = least.min(c);
        }
        (least, from.moved(path[path.len() - 1]))
    }

    /// The root positions of `interval` played from `from` as `previous` ends, into `out`:
    /// `(s after its start, position)`, the start itself first. Returns where it ends and
    /// whether it ends standing; `None` (and nothing written) for an unknown interval.
    pub fn committed_path(
        &self,
        previous: usize,
        interval: usize,
        from: GroundPose,
        out: &mut Vec<(f64, DVec2)>,
    ) -> Option<(GroundPose, bool)> {
        let path = self.path(previous, interval)?;
        let duration = self.duration(interval);
        out.push((0.0, from.position));
        let (sin, cos) = libm::sincos(from.heading);
        let (forward, left) = (DVec2::new(cos, sin), DVec2::new(-sin, cos));
        for (k, d) in path.iter().enumerate() {
            // As `from.moved(d).position`, the heading's sine and cosine found once.
            let p = from.position + forward * d.forward + left * d.left;
            out.push((sample_time(duration, k, path.len()), p));
        }
        let resting = self.resting.get(interval).copied().unwrap_or(false);
        Some((from.moved(path[path.len() - 1]), resting))
    }

    /// How long a sequence that starts with `interval` (played from `from` as `previous` ends,
    /// `from_s` s from now, at most `depth` intervals) keeps clearance `needed`: the time of
    /// its first sample closer than that, the best over the sequences (infinite when one keeps
    /// it to its end or to a stand), and the least clearance before it.
    #[allow(clippy::too_many_arguments)] // the search's state, as in best_end
    pub fn clear_time(
        &self,
        previous: usize,
        interval: usize,
        from: GroundPose,
        from_s: f64,
        depth: u32,
        needed: f64,
        clearance: &impl Fn(DVec2, f64) -> f64,
    ) -> (f64, f64) {
        let Some(path) = self.path(previous, interval) else {
            return (from_s, f64::NEG_INFINITY);
        };
        let duration = self.duration(interval);
        let mut least = f64::INFINITY;
        for (k, d) in path.iter().enumerate() {
            let t = from_s + sample_time(duration, k, path.len());
            let c = clearance(from.moved(*d).position, t);
            if c.is_nan() || c < needed {
                return (t, least);
            }
            least = least.min(c);
        }
        let resting = self.resting.get(interval).copied().unwrap_or(false);
        if depth <= 1 || resting {
            return (f64::INFINITY, least);
        }
        let end = from.moved(path[path.len() - 1]);
        let end_s = from_s + duration;
        self.options[interval]
            .iter()
            .map(|&next| {
                let (t, l) = self.clear_time(interval, next, end, end_s, depth - 1, needed, clearance);
                (t, l.min(least))
            })
            .fold((end_s, least), |best, c| {
                if c.0 > best.0 || (c.0 == best.0 && c.1 > best.1) {
                    c
                } else {
                    best
                }
            })
    }

    /// How long `interval` plays, s (0 for one that does not exist).
    fn duration(&self, interval: usize) -> f64 {
        self.durations.get(interval).copied().unwrap_or(0.0)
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

    /// Whether `interval`, played from `from` as `previous` ends (`from_s` seconds from now),
    /// keeps its margin of clearance and either ends standing or is followed, within `depth`
    /// intervals in all, by a sequence that does.
    #[allow(clippy::too_many_arguments)] // the search's state, as in best_end
    pub fn keeps_clear(
        &self,
        previous: usize,
        interval: usize,
        from: GroundPose,
        from_s: f64,
        depth: u32,
        margin: Margins,
        clearance: &impl Fn(DVec2, f64) -> f64,
    ) -> bool {
        let (least, end) = self.walk(previous, interval, from, from_s, clearance);
        let (resting, needed) = self.margin_of(interval, margin);
        if least.is_nan() || least < needed {
            return false;
        }
        if depth <= 1 || resting {
            return true;
        }
        self.options[interval].iter().any(|&next| {
            let end_s = from_s + self.duration(interval);
            self.keeps_clear(interval, next, end, end_s, depth - 1, margin, clearance)
        })
    }

    /// The least `score` of where a sequence that [`Self::keeps_clear`] ends (`interval`
    /// first, played from `from` as `previous` ends, at most `depth` intervals), or `None`
    /// when no sequence keeps clear. What the controller falls back on to make progress: the
    /// score is the navigation field's cost to the goal.
    #[allow(clippy::too_many_arguments)] // the search's state: what ended, what plays, from where, how deep, what to keep clear of
    pub fn best_end(
        &self,
        previous: usize,
        interval: usize,
        from: GroundPose,
        from_s: f64,
        depth: u32,
        margin: Margins,
        clearance: &impl Fn(DVec2, f64) -> f64,
        score: &impl Fn(GroundPose) -> f64,
    ) -> Option<f64> {
        let (least, end) = self.walk(previous, interval, from, from_s, clearance);
        let (resting, needed) = self.margin_of(interval, margin);
        if least.is_nan() || least < needed {
            return None;
        }
        let here = score(end);
        if depth <= 1 {
            return Some(here);
        }
        let onward = self.options[interval]
            .iter()
            .filter_map(|&next| {
                let end_s = from_s + self.duration(interval);
                self.best_end(interval, next, end, end_s, depth - 1, margin, clearance, score)
            })
            .fold(None, |best: Option<f64>, s| Some(best.map_or(s, |b| b.min(s))));
        match (onward, resting) {
            (Some(s), true) => Some(s.min(here)),
            (Some(s), false) => Some(s),
            (None, true) => Some(here),
            (None, false) => None,
        }
    }

    /// How many intervals, `interval` first (played as `previous` ends) and at most `depth` in
    /// all, it takes a clear sequence played from `from` to bring the root into `goal` (the first sample inside
    /// counts: the walk ends there), or `None` if none does.
    #[allow(clippy::too_many_arguments)] // the search's state, as in best_end
    pub fn intervals_to_reach(
        &self,
        previous: usize,
        interval: usize,
        from: GroundPose,
        from_s: f64,
        depth: u32,
        goal: GoalDisk,
        margin: Margins,
        clearance: &impl Fn(DVec2, f64) -> f64,
    ) -> Option<u32> {
        let path = self.path(previous, interval)?;
        let (_, needed) = self.margin_of(interval, margin);
        let duration = self.duration(interval);
        for (k, d) in path.iter().enumerate() {
            let p = from.moved(*d).position;
            let c = clearance(p, from_s + sample_time(duration, k, path.len()));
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
        let end = from.moved(path[path.len() - 1]);
        self.options[interval]
            .iter()
            .filter_map(|&next| {
                let end_s = from_s + duration;
                self.intervals_to_reach(interval, next, end, end_s, depth - 1, goal, margin, clearance)
            })
            .min()
            .map(|n| n + 1)
    }
}

/// When sample `k` of the `n` of an interval playing `duration` s is reached, s after its
/// start (the samples are at 1/n, 2/n, ... n/n of it).
fn sample_time(duration: f64, k: usize, n: usize) -> f64 {
    duration * (k + 1) as f64 / n as f64
}

/// How many samples an interval whose root travels `length_m` gets: [`PATH_SAMPLES`], or
/// more where they would be farther apart than [`SAMPLE_SPACING_M`].
fn sample_count(length_m: f64) -> usize {
    let needed = (length_m / SAMPLE_SPACING_M).ceil();
    if needed.is_nan() || needed <= PATH_SAMPLES as f64 {
        PATH_SAMPLES
    } else {
        (needed as usize).min(MAX_PATH_SAMPLES)
    }
}

/// The paths of `next[k]` each started as interval `a` ends, relative to the root pose where
/// `a` ended: the simulation's own player plays `a` from its start to its end, then each of
/// them, and the root is integrated step by step as [`super::world::World`] does; interval `n` is
/// sampled `samples[n]` times. `None` when
/// an interval does not exist or never ends (a non-positive step).
fn played_after(
    db: &MotionDb,
    tracks: &[ClipTrack],
    a: usize,
    next: &[usize],
    samples: &[usize],
    fade_duration: f64,
    dt: f64,
) -> Option<Vec<Path>> {
    if dt.is_nan() || dt <= 0.0 || a >= db.intervals.len() || next.iter().any(|&n| n >= db.intervals.len()) {
        return None;
    }
    let mut ended = AnimationPlayer::new(a, fade_duration);
    while !ended.step(db, tracks, dt).interval_ended {}
    let paths = next
        .iter()
        .map(|&n| {
            let mut player = ended;
            player.start(n);
            let mut played = Vec::new();
            let (mut position, mut heading) = (DVec2::ZERO, 0.0f64);
            loop {
                let step = player.step(db, tracks, dt);
                let (sin, cos) = libm::sincos(heading);
                position += step.root.on_ground(sin, cos);
                heading += step.root.yaw;
                played.push(RootDelta {
                    forward: position.x,
                    left: position.y,
                    yaw: heading,
                });
                if step.interval_ended {
                    break;
                }
            }
            let (steps, count) = (played.len(), samples[n]);
            (0..count)
                .map(|k| played[((k + 1) * steps).div_ceil(count) - 1])
                .collect()
        })
        .collect();
    Some(paths)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_character;
    use stride_test::stride_test;

    /// Where the tests start: the origin, facing +x.
    const ORIGIN: GroundPose = GroundPose {
        position: DVec2::ZERO,
        heading: 0.0,
    };

    /// Another agent is asked about where it will be when each sample is reached: one
    /// standing 5 m ahead leaves the way clear; the same agent walking this way at 1.5 m/s
    /// comes nearer along the interval, and nearer still when the interval starts later.
    #[stride_test]
    fn a_walker_coming_the_other_way_is_seen_where_it_will_be() {
        let c = default_character();
        let look = c.lookahead();
        let start = c.start_interval();
        let at = ORIGIN;
        let m = Margins {
            moving_m: 0.15,
            resting_m: 0.1,
        };
        let standing = |p: DVec2, _: f64| (p - DVec2::new(5.0, 0.0)).length() - 0.6;
        let coming = |p: DVec2, t: f64| (p - DVec2::new(5.0 - 1.5 * t, 0.0)).length() - 0.6;
        assert!(look.keeps_clear(start, start, at, 0.0, 1, m, &standing));
        let (still, _) = look.walk(start, start, at, 0.0, &standing);
        let (now, _) = look.walk(start, start, at, 0.0, &coming);
        let (later, _) = look.walk(start, start, at, 2.0, &coming);
        assert!(
            now < still - 0.3,
            "the walker comes nearer: {now} against {still}"
        );
        assert!(
            later < now - 1.0,
            "2 s later it is nearer still: {later} against {now}"
        );
        // Three seconds on, it stands where the character is.
        assert!(!look.keeps_clear(start, start, at, 3.0, 1, m, &coming));
    }

    #[stride_test]
    fn a_wall_close_ahead_is_seen_and_open_ground_is_clear() {
        let c = default_character();
        let look = c.lookahead();
        let start = c.start_interval();
        let at = ORIGIN;
        let open = |_: DVec2, _: f64| f64::INFINITY;
        let m = Margins {
            moving_m: 0.05,
            resting_m: 0.02,
        };
        assert!(look.keeps_clear(start, start, at, 0.0, 3, m, &open));
        // A wall 0.3 m ahead across the whole way: the first step already runs into it.
        let wall = |p: DVec2, _: f64| 0.3 - p.x;
        assert!(!look.keeps_clear(start, start, at, 0.0, 3, m, &wall));
        // The walk's step goes forward as far as the interval's speed says.
        let (_, end) = look.walk(start, start, at, 0.0, &open);
        let it = &c.db.intervals[start];
        let expected = it.speed * it.duration();
        assert!(
            (end.position.length() - expected).abs() < 0.15 * expected,
            "walked {} m, speed x duration = {expected} m",
            end.position.length()
        );
        assert!(look.reach_m(2) > 2.0 * 0.5 && look.reach_m(2).is_finite());
        // Depth 1 only checks the interval itself; a wall 4 m ahead does not stop it.
        let far_wall = |p: DVec2, _: f64| 4.0 - p.x;
        assert!(look.keeps_clear(start, start, at, 0.0, 1, m, &far_wall));
        // Bad input never panics: an unknown interval is simply not clear.
        assert!(!look.keeps_clear(start, usize::MAX, at, 0.0, 3, m, &open));
        let nan = |_: DVec2, _: f64| f64::NAN;
        assert!(!look.keeps_clear(start, start, at, 0.0, 3, m, &nan));
    }

    #[stride_test]
    fn a_goal_within_a_few_steps_is_found_and_one_behind_a_wall_is_not() {
        let c = default_character();
        let look = c.lookahead();
        let start = c.start_interval();
        let at = ORIGIN;
        let m = Margins {
            moving_m: 0.05,
            resting_m: 0.0,
        };
        let open = |_: DVec2, _: f64| f64::INFINITY;
        let step = look.walk(start, start, at, 0.0, &open).1.position.length();
        // A goal at the end of the first step is reached by it; one three steps out takes more.
        assert_eq!(
            look.intervals_to_reach(
                start,
                start,
                at,
                0.0,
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
            start,
            at,
            0.0,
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
                start,
                at,
                0.0,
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
        let wall = |p: DVec2, _: f64| (0.5 * step - p.x).abs() - 0.1;
        assert_eq!(
            look.intervals_to_reach(
                start,
                start,
                at,
                0.0,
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
                start,
                usize::MAX,
                at,
                0.0,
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

    #[stride_test]
    fn the_best_end_is_the_clear_one_furthest_along_and_a_stop_leaves_room_to_turn() {
        let c = default_character();
        let look = c.lookahead();
        let start = c.start_interval();
        let at = ORIGIN;
        let m = Margins {
            moving_m: 0.05,
            resting_m: 0.2,
        };
        let open = |_: DVec2, _: f64| f64::INFINITY;
        let east = |p: GroundPose| -p.position.x;
        // In the open the best end of three walking intervals is further east than one step.
        let one = look
            .best_end(start, start, at, 0.0, 1, m, &open, &east)
            .expect("clear");
        let three = look
            .best_end(start, start, at, 0.0, 3, m, &open, &east)
            .expect("clear");
        assert!(three < one && one < 0.0, "{three} < {one} < 0");
        // A wall across the way close ahead: no sequence keeps clear.
        let wall = |p: DVec2, _: f64| 0.3 - p.x;
        assert_eq!(look.best_end(start, start, at, 0.0, 3, m, &wall, &east), None);
        // A stop must leave its resting margin: one that would end 0.1 m from a wall is not
        // a safe end, one ending 0.3 m from it is.
        let stops: Vec<usize> = look.options[start]
            .iter()
            .copied()
            .filter(|&n| look.resting[n])
            .collect();
        assert!(!stops.is_empty(), "a stop follows the start interval");
        for stop in stops {
            let (_, end) = look.walk(start, stop, at, 0.0, &open);
            let wall_at = |gap: f64| move |p: DVec2, _: f64| end.position.x + gap - p.x;
            assert!(!look.keeps_clear(start, stop, at, 0.0, 1, m, &wall_at(0.1)));
            assert!(look.keeps_clear(start, stop, at, 0.0, 1, m, &wall_at(0.3)));
        }
        // The cross-fade matters: a stop out of a walk slides further than the stop alone.
        let stop = look.options[start]
            .iter()
            .copied()
            .find(|&n| look.resting[n])
            .unwrap();
        let faded = look.walk(start, stop, at, 0.0, &open).1.position.x;
        let alone = look.walk(usize::MAX, stop, at, 0.0, &open).1.position.x;
        assert!(faded > alone + 0.05, "faded {faded} m, alone {alone} m");
    }
}
