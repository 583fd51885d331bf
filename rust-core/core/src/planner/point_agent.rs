//! A point agent (unicycle) that follows the planner's commands with a human's limits: it
//! cannot turn faster than a running person, nor speed up or brake instantly. The planner's
//! tests and evaluation drive it; the animation controller replaces it in the full simulation.

use glam::DVec2;

use super::fuzzy_planner::Command;
use crate::geometry::{angles::heading_vector, wrap_deg};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointAgentLimits {
    /// Fastest turn, deg/s.
    pub max_turn_rate_deg: f64,
    /// Largest sideways (centripetal) acceleration, m/s^2: running fast, turns widen.
    pub max_lateral_accel: f64,
    /// Time to take up a commanded turn, s (turn rate = turn / this, then limited).
    pub turn_time: f64,
    pub max_accel: f64,
    pub max_decel: f64,
    pub max_speed: f64,
}

impl Default for PointAgentLimits {
    fn default() -> Self {
        PointAgentLimits {
            max_turn_rate_deg: 180.0,
            max_lateral_accel: 8.0,
            turn_time: 0.4,
            max_accel: 3.0,
            max_decel: 6.0,
            max_speed: 6.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct PointAgent {
    pub position: DVec2,
    pub heading_deg: f64,
    pub speed: f64,
    pub limits: PointAgentLimits,
}

impl PointAgent {
    pub fn new(position: DVec2, heading_deg: f64) -> PointAgent {
        PointAgent {
            position,
            heading_deg: wrap_deg(heading_deg),
            speed: 0.0,
            limits: PointAgentLimits::default(),
        }
    }

    /// Follows `command` for `dt` seconds (non-finite commands are treated as "stop, straight";
    /// non-positive or non-finite `dt` does nothing). Returns the distance moved.
    pub fn step(&mut self, command: &Command, dt: f64) -> f64 {
        if !(dt.is_finite() && dt > 0.0) {
            return 0.0;
        }
        let l = &self.limits;
        let wanted_speed = if command.speed_mps.is_finite() {
            command.speed_mps.clamp(0.0, l.max_speed)
        } else {
            0.0
        };
        let turn = if command.turn_deg.is_finite() {
            command.turn_deg
        } else {
            0.0
        };
        let dv = (wanted_speed - self.speed).clamp(-l.max_decel * dt, l.max_accel * dt);
        self.speed += dv;
        // omega <= a_lat / v: the faster the agent, the wider its tightest turn.
        let lateral_limit = if self.speed > 1e-6 {
            (l.max_lateral_accel / self.speed).to_degrees()
        } else {
            f64::INFINITY
        };
        let max_rate = l.max_turn_rate_deg.min(lateral_limit);
        let rate = (turn / l.turn_time).clamp(-max_rate, max_rate);
        // Move along the mid-step heading (second-order accurate for a constant turn rate).
        let mid_heading = self.heading_deg + 0.5 * rate * dt;
        let moved = self.speed * dt;
        self.position += heading_vector(mid_heading) * moved;
        self.heading_deg = wrap_deg(self.heading_deg + rate * dt);
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn respects_limits() {
        let mut agent = PointAgent::new(DVec2::ZERO, 0.0);
        let sprint = Command {
            turn_deg: 0.0,
            speed_mps: 9.0,
        };
        agent.step(&sprint, 0.5);
        crate::assert_approx!(agent.speed, 1.5, 1e-12);
        for _ in 0..100 {
            agent.step(&sprint, 0.1);
        }
        crate::assert_approx!(agent.speed, 6.0, 1e-12);
        // At 6 m/s the turn rate is limited to 8/6 rad/s.
        let before = agent.heading_deg;
        agent.step(
            &Command {
                turn_deg: 90.0,
                speed_mps: 6.0,
            },
            0.1,
        );
        crate::assert_approx!(
            agent.heading_deg - before,
            (8.0f64 / 6.0).to_degrees() * 0.1,
            1e-9
        );
        agent.step(
            &Command {
                turn_deg: f64::NAN,
                speed_mps: f64::NAN,
            },
            0.1,
        );
        crate::assert_approx!(agent.speed, 5.4, 1e-9);
        assert!(agent.position.is_finite());
        assert_eq!(agent.step(&sprint, f64::NAN), 0.0);
    }
}
