//! Where the planner's goal-seeking layer aims: the goal itself (the paper), or the next corner
//! of the shortest collision-free route to it (a visibility-graph search over the obstacles).
//!
//! Why a route: the layered fuzzy planner is local. It turns towards the goal and away from
//! the obstacle in front, and among many obstacles that can walk a character into a pocket
//! and round it for ever (the "stuck" outcomes of cluttered scenes). Aiming at the route's next
//! visible corner keeps the same three planner inputs and the same rules, only the goal angle
//! is measured to a nearer point; the avoidance layer still does all the avoiding. The
//! experiments report both, so the paper's direct goal is measured as well.

use glam::DVec2;

use crate::geometry::shape::Shape;
use crate::geometry::visibility::shortest_path;

/// Extra clearance the route keeps from the obstacles beyond the agent's radius, m, tried in
/// this order: the roomy route if there is one, else the tight one through narrow gaps.
const ROUTE_CLEARANCES_M: [f64; 2] = [0.25, 0.05];
/// A corner this close counts as passed, m.
const CORNER_REACHED_M: f64 = 0.8;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Route {
    /// Corners after the start, the goal last; empty: aim at the goal directly.
    corners: Vec<DVec2>,
    next: usize,
}

impl Route {
    /// The shortest route from `start` to `goal` for a disk of `radius`; with no such route
    /// (the goal walled in, a start inside an obstacle) the goal itself.
    pub fn plan(start: DVec2, goal: DVec2, obstacles: &[Shape], radius: f64) -> Route {
        for extra in ROUTE_CLEARANCES_M {
            if let Some(path) = shortest_path(start, goal, obstacles, radius + extra) {
                return Route {
                    corners: path.into_iter().skip(1).collect(),
                    next: 0,
                };
            }
        }
        Route {
            corners: vec![goal],
            next: 0,
        }
    }

    /// The point to aim at from `position`: the route's next corner, skipping every corner
    /// already passed or cut short (the one after it is in plain sight for the disk).
    pub fn target(&mut self, position: DVec2, goal: DVec2, obstacles: &[Shape], radius: f64) -> DVec2 {
        while self.next + 1 < self.corners.len()
            && (position.distance(self.corners[self.next]) < CORNER_REACHED_M
                || in_sight(position, self.corners[self.next + 1], obstacles, radius))
        {
            self.next += 1;
        }
        self.corners.get(self.next).copied().unwrap_or(goal)
    }

    /// Whether the corner aimed at can still be walked to in a straight line (the agent may
    /// have been pushed off the route by the avoidance layer or by other agents).
    pub fn is_in_sight(&self, position: DVec2, obstacles: &[Shape], radius: f64) -> bool {
        self.corners
            .get(self.next)
            .is_none_or(|&c| in_sight(position, c, obstacles, radius))
    }

    pub fn corners(&self) -> &[DVec2] {
        &self.corners
    }
}

/// Whether a disk of `radius` can move straight from `from` to `to` without touching any
/// obstacle.
pub(crate) fn in_sight(from: DVec2, to: DVec2, obstacles: &[Shape], radius: f64) -> bool {
    let d = to - from;
    let length = d.length();
    if length.is_nan() || length <= 1e-9 {
        return true;
    }
    let dir = d / length;
    obstacles
        .iter()
        .all(|o| o.sweep_circle(from, dir, radius, length).is_none())
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn the_route_goes_round_a_wall_and_its_corners_are_skipped_once_passed() {
        let wall = [Shape::oriented_box(
            DVec2::new(5.0, 0.0),
            DVec2::new(0.4, 6.0),
            0.0,
        )];
        let goal = DVec2::new(10.0, 0.0);
        let mut route = Route::plan(DVec2::ZERO, goal, &wall, 0.3);
        assert!(route.corners().len() >= 3, "{:?}", route.corners());
        assert_eq!(*route.corners().last().unwrap(), goal);
        // From the start the goal is hidden: aim at a corner past the wall's end (|y| > 3).
        let first = route.target(DVec2::ZERO, goal, &wall, 0.3);
        assert!(first.y.abs() > 3.0 && first != goal, "{first}");
        // Past the wall, the goal is in sight: aim at it.
        let past = DVec2::new(7.0, 3.6_f64.copysign(first.y));
        assert_eq!(route.target(past, goal, &wall, 0.3), goal);
        assert!(route.is_in_sight(past, &wall, 0.3));
        // Open ground: the route is the goal.
        let mut open = Route::plan(DVec2::ZERO, goal, &[], 0.3);
        assert_eq!(open.corners(), &[goal]);
        assert_eq!(open.target(DVec2::ZERO, goal, &[], 0.3), goal);
    }

    #[stride_test]
    fn a_goal_walled_in_or_a_bad_point_falls_back_to_the_goal() {
        let (ring, goal) = crate::test_support::walled_in_goal();
        let mut route = Route::plan(DVec2::ZERO, goal, &ring, 0.3);
        assert_eq!(route.corners(), &[goal]);
        assert_eq!(route.target(DVec2::ZERO, goal, &ring, 0.3), goal);
        let nan = Route::plan(DVec2::new(f64::NAN, 0.0), goal, &ring, 0.3);
        assert_eq!(nan.corners(), &[goal]);
    }
}
