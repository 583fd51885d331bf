//! The interval-level kinematic model the pure-RL planner is trained and evaluated in: playing
//! an interval moves the agent along an arc at the interval's mean speed, turning by its
//! heading change evenly over its duration, with its disk checked against the obstacle shapes
//! every [`SUBSTEP_M`] of travel. Deterministic: plain `f64` arithmetic, no randomness.
//!
//! It stands in for the full simulation (crossfades, root motion from the clips) during
//! training, which is what makes tens of thousands of episodes cheap.

use glam::DVec2;

use crate::geometry::convex_polygon::nearest_on_segment;
use crate::geometry::Shape;
use crate::motion::database::{Interval, MotionDb};

/// Longest straight piece of an interval's arc between collision checks, m.
pub const SUBSTEP_M: f64 = 0.1;
/// Most pieces per interval (a 6 m/s interval of 1 s still checks every 0.1 m).
const MAX_SUBSTEPS: usize = 64;
/// The walking speed the episodes start at, m/s.
pub const START_SPEED_MPS: f64 = 1.4;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: DVec2,
    pub heading_deg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MoveOutcome {
    /// Played the whole interval without touching anything or reaching the goal.
    Moving,
    Reached,
    Collision,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    /// Where the move ended (the contact point's pose for a collision).
    pub pose: Pose,
    pub outcome: MoveOutcome,
    /// Ground distance walked, m.
    pub walked: f64,
}

/// Plays `interval` from `pose`.
pub fn play_interval(
    pose: Pose,
    interval: &Interval,
    goal: DVec2,
    shapes: &[Shape],
    agent_radius: f64,
    goal_radius: f64,
) -> Move {
    let duration = interval.duration().max(0.0);
    let travel = (interval.speed.max(0.0) * duration).max(0.0);
    let travel = if travel.is_finite() { travel } else { 0.0 };
    let turn = if interval.heading_change.is_finite() {
        interval.heading_change
    } else {
        0.0
    };
    let n = ((travel / SUBSTEP_M).ceil() as usize).clamp(1, MAX_SUBSTEPS);
    let piece = travel / n as f64;
    let mut points = [DVec2::ZERO; MAX_SUBSTEPS + 1];
    let mut headings = [0.0; MAX_SUBSTEPS + 1];
    points[0] = pose.position;
    headings[0] = pose.heading_deg;
    for s in 0..n {
        // Each straight piece follows the heading at its middle: the chord of the arc.
        let mid = pose.heading_deg + turn * (s as f64 + 0.5) / n as f64;
        points[s + 1] = points[s] + unit(mid) * piece;
        headings[s + 1] = pose.heading_deg + turn * (s + 1) as f64 / n as f64;
    }
    // The first piece end at which any shape touches the disk (0 = already touching).
    let mut first_hit = usize::MAX;
    for shape in shapes {
        let d0 = shape.signed_distance(pose.position);
        // A shape farther than the whole travel cannot be reached during this interval.
        if d0.is_nan() || d0 - agent_radius > travel {
            continue;
        }
        if d0 < agent_radius {
            first_hit = 0;
            break;
        }
        if let Some(s) = (1..=n.min(first_hit)).find(|&s| shape.collides_with_circle(points[s], agent_radius))
        {
            first_hit = first_hit.min(s);
        }
    }
    if first_hit == 0 {
        return Move {
            pose,
            outcome: MoveOutcome::Collision,
            walked: 0.0,
        };
    }
    for s in 1..=n {
        if s == first_hit {
            return Move {
                pose: Pose {
                    position: points[s],
                    heading_deg: crate::geometry::wrap_deg(headings[s]),
                },
                outcome: MoveOutcome::Collision,
                walked: piece * s as f64,
            };
        }
        if (nearest_on_segment(points[s - 1], points[s], goal) - goal).length() <= goal_radius {
            return Move {
                pose: Pose {
                    position: points[s],
                    heading_deg: crate::geometry::wrap_deg(headings[s]),
                },
                outcome: MoveOutcome::Reached,
                walked: piece * s as f64,
            };
        }
    }
    Move {
        pose: Pose {
            position: points[n],
            heading_deg: crate::geometry::wrap_deg(headings[n]),
        },
        outcome: MoveOutcome::Moving,
        walked: travel,
    }
}

/// Unit vector of a heading in degrees, with `libm` so that native and WebAssembly builds move
/// the agent identically (platform `sin`/`cos` may differ in the last bit).
fn unit(heading_deg: f64) -> DVec2 {
    let r = heading_deg.to_radians();
    DVec2::new(libm::cos(r), libm::sin(r))
}

/// The interval episodes start with: among those with successors, the one nearest to a
/// straight walk at [`START_SPEED_MPS`] (ties to the lower id).
pub fn start_interval(db: &MotionDb) -> usize {
    let score = |i: &Interval| (i.speed - START_SPEED_MPS).abs() + i.heading_change.abs() / 10.0;
    db.intervals
        .iter()
        .filter(|i| !i.neighbors.is_empty())
        .min_by(|a, b| score(a).total_cmp(&score(b)).then(a.id.cmp(&b.id)))
        .map_or(0, |i| i.id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx;
    use crate::motion::database::ContactPhase;
    use stride_test::stride_test;

    fn interval(speed: f64, heading_change: f64, duration: f64) -> Interval {
        Interval {
            id: 0,
            clip: 0,
            start: 0.0,
            end: duration,
            contact: ContactPhase::LeftStance,
            speed,
            turn_rate: heading_change / duration,
            heading_change,
            travel: Default::default(),
            neighbors: vec![],
        }
    }

    const START: Pose = Pose {
        position: DVec2::ZERO,
        heading_deg: 0.0,
    };

    #[stride_test]
    fn straight_and_turning_moves() {
        let far_goal = DVec2::new(100.0, 0.0);
        let m = play_interval(START, &interval(1.5, 0.0, 0.5), far_goal, &[], 0.3, 0.5);
        assert_eq!(m.outcome, MoveOutcome::Moving);
        assert_approx!(m.pose.position.x, 0.75, 1e-12);
        assert_approx!(m.pose.position.y, 0.0, 1e-12);
        assert_approx!(m.walked, 0.75, 1e-12);
        // A 90° turn over an arc of length L ends at (R, R) with R = 2L/π (chords: close to it).
        let m = play_interval(START, &interval(2.0, 90.0, 0.5), far_goal, &[], 0.3, 0.5);
        assert_approx!(m.pose.heading_deg, 90.0, 1e-9);
        let r = 2.0 * 1.0 / std::f64::consts::PI;
        assert_approx!(m.pose.position.x, r, 2e-3);
        assert_approx!(m.pose.position.y, r, 2e-3);
    }

    #[stride_test]
    fn collisions_and_reaching() {
        let wall = [Shape::oriented_box(
            DVec2::new(1.0, 0.0),
            DVec2::new(0.2, 4.0),
            0.0,
        )];
        let m = play_interval(
            START,
            &interval(2.0, 0.0, 1.0),
            DVec2::new(9.0, 0.0),
            &wall,
            0.3,
            0.5,
        );
        assert_eq!(m.outcome, MoveOutcome::Collision);
        // The disk's edge meets the wall's face at x = 0.9, so the centre passes 0.6.
        assert!(m.pose.position.x >= 0.6 && m.pose.position.x <= 0.6 + SUBSTEP_M + 1e-9);
        let m = play_interval(
            START,
            &interval(2.0, 0.0, 1.0),
            DVec2::new(1.0, 0.4),
            &[],
            0.3,
            0.5,
        );
        assert_eq!(m.outcome, MoveOutcome::Reached);
        // Already touching: a collision without moving.
        let inside = [Shape::circle(DVec2::new(0.2, 0.0), 0.2)];
        let m = play_interval(
            START,
            &interval(1.0, 0.0, 0.5),
            DVec2::new(9.0, 0.0),
            &inside,
            0.3,
            0.5,
        );
        assert_eq!(m.outcome, MoveOutcome::Collision);
        assert_eq!(m.walked, 0.0);
        // Nonsense numbers do not move the agent nor panic.
        let m = play_interval(
            START,
            &interval(f64::NAN, f64::INFINITY, 0.5),
            DVec2::new(9.0, 0.0),
            &[],
            0.3,
            0.5,
        );
        assert_eq!(m.pose.position, DVec2::ZERO);
    }

    #[stride_test]
    fn episodes_start_with_a_straight_walk() {
        let db = crate::motion::synthetic_db::synthetic_db(3, 5, 4, 1);
        let i = &db.intervals[start_interval(&db)];
        assert_approx!(i.turn_rate, 0.0, 1e-12);
        assert!(i.speed < 1.0, "{}", i.speed);
    }
}
