//! The Markov decision process of the animation controller (paper §3.2.2).
//!
//! - State `S_t = (animation interval, current speed, current direction)`, expressed relative
//!   to the command: the playing interval plus the speed error (commanded minus current speed,
//!   m/s) and the heading error (the turn still to make, degrees, positive = left).
//! - Actions: the K neighbours of the playing interval. Transitions are deterministic: playing
//!   neighbour `j` sets the current speed to `j`'s speed and turns by `j`'s heading change.
//! - Reward, equation (4): `R(s, a_i) = β·w_i + δ·T(s')`, `w_i` the neighbour weight of
//!   equation (3), `T(s')` the task success: how much the normalized task error shrank.

use crate::geometry::wrap_deg;
use crate::motion::database::{Interval, MotionDb};

/// The continuous part of the state: how far the character is from the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskState {
    /// Commanded minus current ground speed, m/s.
    pub speed_error_mps: f64,
    /// Turn still to make to face the commanded heading, degrees in `(-180, 180]`, + = left.
    pub heading_error_deg: f64,
}

/// The scales that make speed and heading errors comparable: an error of one scale unit in
/// either counts as 1 in the task error, the reward and the evaluation score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskScales {
    pub speed_mps: f64,
    pub heading_deg: f64,
}

impl TaskState {
    /// The state right after the planner issues `turn_deg`/`speed_mps` while `current` plays.
    /// Speeds are the intervals' speeds the way the character faces
    /// ([`Interval::forward_speed`]): a backward step is a negative speed, a strafe none, so a
    /// forward command is never met by one (databases keep them only when a manifest asks).
    pub fn from_command(turn_deg: f64, speed_mps: f64, current: &Interval) -> Self {
        Self {
            speed_error_mps: speed_mps - current.forward_speed(),
            heading_error_deg: wrap_near_deg(turn_deg),
        }
    }

    /// The deterministic transition: `next` plays, so the character moves at its speed and
    /// turns by its heading change; the command is unchanged.
    #[inline(always)]
    pub fn after(self, current: &Interval, next: &Interval) -> Self {
        Self {
            speed_error_mps: self.speed_error_mps + current.forward_speed() - next.forward_speed(),
            heading_error_deg: wrap_near_deg(self.heading_error_deg - next.heading_change),
        }
    }

    /// Normalized task error `|e_v|/σ_v + |e_h|/σ_h` (0 = the command is met).
    #[inline(always)]
    pub fn task_error(self, scales: TaskScales) -> f64 {
        self.speed_error_mps.abs() / scales.speed_mps + self.heading_error_deg.abs() / scales.heading_deg
    }
}

/// [`wrap_deg`], bit for bit, without its floating-point remainder when `|a| < 360` (every
/// angle training wraps: a heading error in (-180, 180] less one interval's heading change).
/// There `a % 360` is `a` itself (the remainder is exact), so `rem_euclid` is `a + 360` for a
/// negative `a` and `a` otherwise; the rest is `wrap_deg`'s. The remainder is a software
/// routine natively and in WebAssembly, about 5% of training time.
#[inline(always)]
pub fn wrap_near_deg(a: f64) -> f64 {
    if a.abs() < 360.0 {
        let r = if a < 0.0 { a + 360.0 } else { a };
        if r > 180.0 {
            r - 360.0
        } else if r <= -180.0 {
            r + 360.0
        } else {
            r
        }
    } else {
        // Larger angles, NaN and the infinities.
        wrap_deg(a)
    }
}

/// Task success `T(s')` of a move from `before` to `after`: how much closer speed and heading
/// came to the command, `E(s) − E(s')` in normalized units (negative when the move drifted
/// away).
pub fn task_success(before: TaskState, after: TaskState, scales: TaskScales) -> f64 {
    before.task_error(scales) - after.task_error(scales)
}

/// Equation (4): `R(s, a_i) = β·w_i + δ·T(s')`.
#[inline(always)]
pub fn reward(beta: f64, weight: f64, delta: f64, task_success: f64) -> f64 {
    beta * weight + delta * task_success
}

/// Checks that a database is usable by the controller: ids match positions, neighbours point
/// at existing intervals, and every number the MDP reads is finite. Intervals without
/// neighbours are allowed (they end an episode).
pub fn check_db(db: &MotionDb) -> crate::Result<()> {
    if db.intervals.is_empty() {
        crate::bail!("motion database has no intervals");
    }
    let n = db.intervals.len();
    for (index, interval) in db.intervals.iter().enumerate() {
        let place = format!("motion database: intervals[{index}]");
        if interval.id != index {
            crate::bail!("{place}: id is {}, expected {index}", interval.id);
        }
        if !(interval.speed.is_finite()
            && interval.heading_change.is_finite()
            && interval.turn_rate.is_finite())
        {
            crate::bail!("{place}: speed, turn rate or heading change is not a finite number");
        }
        for (k, neighbor) in interval.neighbors.iter().enumerate() {
            if neighbor.id >= n {
                crate::bail!(
                    "{place}.neighbors[{k}]: id {} is not an interval (there are {n})",
                    neighbor.id
                );
            }
            if !(neighbor.cost.is_finite() && neighbor.cost >= 0.0 && neighbor.weight.is_finite()) {
                crate::bail!("{place}.neighbors[{k}]: cost and weight must be finite, cost >= 0");
            }
        }
    }
    Ok(())
}

/// Mean equation (2) cost over every neighbour link of the database: the unit of the
/// transition-cost term of the evaluation score. 1 when the database has no positive cost.
pub fn mean_neighbor_cost(db: &MotionDb) -> f64 {
    let (sum, count) = db
        .intervals
        .iter()
        .flat_map(|i| i.neighbors.iter())
        .fold((0.0, 0usize), |(s, c), nb| (s + nb.cost, c + 1));
    let mean = if count == 0 { 0.0 } else { sum / count as f64 };
    if mean > 1e-12 {
        mean
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx;
    use stride_test::stride_test;

    fn interval(id: usize, speed: f64, heading_change: f64) -> Interval {
        // Through JSON, so the test only depends on the documented fields.
        let json = serde_json::json!({
            "id": id, "clip": 0, "start": 0.0, "end": 0.5, "duration": 0.5,
            "contact": "left_stance", "speed": speed, "turn_rate": heading_change / 0.5,
            "heading_change": heading_change, "neighbors": []
        });
        <Interval as crate::io::json_reader::FromJson>::from_json(
            &json,
            &crate::io::json_path::JsonPath::root("interval"),
        )
        .unwrap()
    }

    const SCALES: TaskScales = TaskScales {
        speed_mps: 0.5,
        heading_deg: 30.0,
    };

    #[stride_test]
    fn equation_4_on_a_hand_computed_move() {
        // Walking at 1.2 m/s, the planner asks for 2.0 m/s and a 40 degree left turn.
        let walk = interval(0, 1.2, 0.0);
        let faster_left = interval(1, 1.8, 25.0);
        let s = TaskState::from_command(40.0, 2.0, &walk);
        assert_approx!(s.speed_error_mps, 0.8, 1e-12);
        assert_approx!(s.heading_error_deg, 40.0, 1e-12);
        let s2 = s.after(&walk, &faster_left);
        assert_approx!(s2.speed_error_mps, 0.2, 1e-12);
        assert_approx!(s2.heading_error_deg, 15.0, 1e-12);
        // E(s) = 0.8/0.5 + 40/30 = 2.9333; E(s') = 0.2/0.5 + 15/30 = 0.9; T = 2.0333.
        let t = task_success(s, s2, SCALES);
        assert_approx!(t, 0.6 / 0.5 + 25.0 / 30.0, 1e-12);
        // β = 0.5, w = 0.75, δ = 2: R = 0.375 + 4.0667 = 4.4417.
        assert_approx!(
            reward(0.5, 0.75, 2.0, t),
            0.375 + 2.0 * (1.2 + 25.0 / 30.0),
            1e-12
        );
    }

    #[stride_test]
    fn wrap_near_deg_is_wrap_deg_bit_for_bit() {
        let edges = [
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            -5e-324,
            -1e-20,
            179.99999999999997,
            180.0,
            180.00000000000003,
            -180.0,
            -179.99999999999997,
            -180.00000000000003,
            359.99999999999994,
            -359.99999999999994,
            360.0,
            -360.0,
            540.0,
            -540.0,
            1e9,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut rng = crate::scene::rng::PolicyRng::new(11);
        let random = (0..200_000).map(|i| match i % 3 {
            0 => rng.range(-400.0, 400.0),
            1 => rng.range(-1.0, 1.0) * 1e-6,
            _ => rng.range(-180.5, -179.5) * if i % 2 == 0 { 1.0 } else { -1.0 },
        });
        for a in edges.into_iter().chain(random) {
            assert_eq!(wrap_near_deg(a).to_bits(), wrap_deg(a).to_bits(), "{a:e}");
        }
    }

    #[stride_test]
    fn overshooting_is_negative_task_success() {
        let walk = interval(0, 1.0, 0.0);
        let sharp_left = interval(1, 1.0, 50.0);
        let s = TaskState::from_command(10.0, 1.0, &walk);
        let s2 = s.after(&walk, &sharp_left);
        assert_approx!(s2.heading_error_deg, -40.0, 1e-12);
        assert_approx!(task_success(s, s2, SCALES), (10.0 - 40.0) / 30.0, 1e-12);
    }
}
