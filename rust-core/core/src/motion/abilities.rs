//! What a character can do, measured from its motion database: how slowly and how fast it
//! walks, how sharply it turns while walking, how often it can decide, how far it walks before
//! it stands. The planner's settings are made for the character from these
//! (docs/walk.md, "The planner adapts to the character"), so no character is
//! tuned by hand.

use super::database::MotionDb;

/// Intervals slower than this are turns on the spot or standing, not walking, m/s.
pub const MOVING_SPEED_MPS: f64 = 0.5;
/// Intervals slower than this are standing: a sequence can end there, m/s.
pub const RESTING_SPEED_MPS: f64 = 0.25;
/// A standing interval that turns faster than this is a turn on the spot, deg/s.
const SPOT_TURN_DEG_S: f64 = 20.0;
/// How many intervals the stopping distance looks through after a walk ends.
const STOP_SEARCH_DEPTH: usize = 4;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Abilities {
    /// The slowest forward speed of a walking interval, m/s (infinite when none walks).
    pub slowest_walk_mps: f64,
    /// The median forward speed of the walking intervals, m/s (0 when none walks).
    pub typical_walk_mps: f64,
    /// The fastest forward speed of any interval, m/s.
    pub top_speed_mps: f64,
    /// The fastest turn of a walking interval, deg/s.
    pub max_turn_rate_deg_s: f64,
    /// Whether it can turn on the spot.
    pub turns_on_the_spot: bool,
    /// The median length of a walking interval, s: how often it can change what it does.
    pub decision_interval_s: f64,
    /// How far the root travels, at best, from the end of a walking interval to the end of a
    /// standing one (through the transitions the simulation plays: a neighbour's
    /// continuation), m;
    /// `None` when no walk leads to standing within a few intervals.
    pub stopping_distance_m: Option<f64>,
}

impl Abilities {
    pub fn measure(db: &MotionDb) -> Abilities {
        Abilities::measure_played(db, &db.played_transitions(&db.successors()))
    }

    /// [`Self::measure`] with the database's played transitions
    /// ([`MotionDb::played_transitions`]) already found.
    pub fn measure_played(db: &MotionDb, played: &[Vec<usize>]) -> Abilities {
        let walking: Vec<&crate::motion::types::Interval> = db
            .intervals
            .iter()
            .filter(|it| it.forward_speed() >= MOVING_SPEED_MPS)
            .collect();
        let mut speeds: Vec<f64> = walking.iter().map(|it| it.forward_speed()).collect();
        let mut durations: Vec<f64> = walking.iter().map(|it| it.duration()).collect();
        Abilities {
            slowest_walk_mps: speeds.iter().copied().fold(f64::INFINITY, f64::min),
            typical_walk_mps: median(&mut speeds),
            top_speed_mps: db
                .intervals
                .iter()
                .map(|it| it.forward_speed())
                .fold(0.0, f64::max),
            max_turn_rate_deg_s: db
                .intervals
                .iter()
                .filter(|it| it.speed >= MOVING_SPEED_MPS)
                .map(|it| it.turn_rate.abs())
                .fold(0.0, f64::max),
            turns_on_the_spot: db
                .intervals
                .iter()
                .any(|it| it.speed < RESTING_SPEED_MPS && it.turn_rate.abs() >= SPOT_TURN_DEG_S),
            decision_interval_s: median(&mut durations),
            stopping_distance_m: stopping_distance(db, played),
        }
    }

    /// The radius of its tightest turn at its slowest walk, m (infinite when it cannot turn
    /// while walking).
    pub fn turn_radius_m(&self) -> f64 {
        if self.max_turn_rate_deg_s > 0.0 && self.slowest_walk_mps.is_finite() {
            self.slowest_walk_mps / self.max_turn_rate_deg_s.to_radians()
        } else {
            f64::INFINITY
        }
    }

    /// How far it walks, at its typical pace, before it can change what it does: one decision
    /// interval, m.
    pub fn committed_m(&self) -> f64 {
        self.typical_walk_mps * self.decision_interval_s
    }
}

/// The median of `values` (0 for none); sorts them.
fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    crate::geometry::sort::sort_by(values, |a, b| a.total_cmp(b));
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The least root travel from the end of a walking interval to the end of a standing one,
/// over at most [`STOP_SEARCH_DEPTH`] intervals played in between.
fn stopping_distance(db: &MotionDb, played: &[Vec<usize>]) -> Option<f64> {
    let n = db.intervals.len();
    let next_of = |id: usize| played[id].iter().copied();
    let travel = |id: usize| db.intervals[id].speed * db.intervals[id].duration();
    let resting = |id: usize| db.intervals[id].speed < RESTING_SPEED_MPS;
    // Bellman-Ford by rounds: `best[i]` = least travel from a walk's end to the start of `i`.
    let mut best = vec![f64::INFINITY; n];
    for (id, it) in db.intervals.iter().enumerate() {
        if it.forward_speed() >= MOVING_SPEED_MPS {
            for c in next_of(id) {
                best[c] = best[c].min(0.0);
            }
        }
    }
    let mut answer = f64::INFINITY;
    for _ in 0..=STOP_SEARCH_DEPTH {
        let mut next = best.clone();
        for (id, &so_far) in best.iter().enumerate() {
            if !so_far.is_finite() {
                continue;
            }
            if resting(id) {
                // The stop itself still travels a little: to its end, where it stands.
                answer = answer.min(so_far + travel(id));
                continue;
            }
            let reached = so_far + travel(id);
            for c in next_of(id) {
                next[c] = next[c].min(reached);
            }
        }
        best = next;
    }
    answer.is_finite().then_some(answer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_character;
    use stride_test::stride_test;

    #[stride_test]
    fn the_default_character_walks_turns_and_stops_as_its_clips_do() {
        let c = default_character();
        let a = Abilities::measure(&c.db);
        // Its clips: walks from 0.8 m/s, a sprint at 6, turns of up to 60-72 deg/s while
        // walking, turns on the spot, steps of about half a second, a stop out of a walk.
        assert!((0.7..0.9).contains(&a.slowest_walk_mps), "{a:?}");
        assert!((5.5..6.5).contains(&a.top_speed_mps), "{a:?}");
        assert!((55.0..80.0).contains(&a.max_turn_rate_deg_s), "{a:?}");
        assert!(a.turns_on_the_spot, "{a:?}");
        assert!((0.3..0.7).contains(&a.decision_interval_s), "{a:?}");
        let stop = a.stopping_distance_m.expect("it can stop");
        assert!((0.0..2.0).contains(&stop), "{a:?}");
        assert!(a.turn_radius_m() > 0.3 && a.turn_radius_m() < 1.5, "{a:?}");
    }

    #[stride_test]
    fn a_set_without_a_stop_has_no_stopping_distance() {
        let mut db = default_character().db.clone();
        // Only the intervals that walk: nothing leads to standing.
        for it in &mut db.intervals {
            if it.speed < RESTING_SPEED_MPS {
                it.speed = 1.0;
            }
        }
        let a = Abilities::measure(&db);
        assert_eq!(a.stopping_distance_m, None);
        assert!(!a.turns_on_the_spot);
    }
}
