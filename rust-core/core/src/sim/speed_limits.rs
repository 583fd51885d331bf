//! Caps on the planner's commanded speed for a character that turns slowly and decides only at
//! foot plants: arrive rather than run past the goal, and never so fast that the goal (or the
//! aim point) cannot be turned onto.

/// Time to the goal under which the character slows down, s: an interval is decided for
/// about half a second, and a run's clip cannot turn back onto a goal it has overshot.
const ARRIVAL_TIME_S: f64 = 1.5;

/// Caps the speed so the character arrives rather than runs past: at most the goal's
/// (true, not the aim point's) distance over [`ARRIVAL_TIME_S`], never under a slow walk.
pub fn arrival_speed(speed: f64, goal_distance: f64) -> f64 {
    if !(speed.is_finite() && goal_distance.is_finite()) {
        return speed;
    }
    speed.min((goal_distance / ARRIVAL_TIME_S).max(MIN_COMMAND_SPEED_MPS))
}

/// The slowest speed the planner may ask for, m/s (a slow walk).
const MIN_COMMAND_SPEED_MPS: f64 = 0.8;

/// Caps the planner's speed so that the goal can be reached at all with the character's
/// turning. The planner's sets were tuned on a point agent that turns at 180 deg/s; the clips
/// turn at about 60 deg/s, and at run speed with the goal well to one side the character would
/// circle the goal for ever. The circle through the agent, tangent to its heading, through the
/// goal has radius `d / (2 sin|angle|)`; walking it needs `speed <= max turn rate * radius`.
pub fn reachable_speed(speed: f64, goal_distance: f64, goal_angle_deg: f64, max_turn_rate: f64) -> f64 {
    if !(speed.is_finite() && max_turn_rate > 0.0) {
        return speed;
    }
    // Behind: the circle through it grows without bound as it comes to lie straight behind,
    // but the way there is a U-turn, made tightest at a slow walk.
    if goal_angle_deg.abs() > 90.0 {
        return speed.min(MIN_COMMAND_SPEED_MPS);
    }
    let sin = libm::sin(goal_angle_deg.to_radians()).abs();
    if sin < 1e-6 {
        return speed;
    }
    let radius = goal_distance / (2.0 * sin);
    speed.min((max_turn_rate * radius).max(MIN_COMMAND_SPEED_MPS))
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn the_caps_slow_down_near_the_goal_to_the_side_and_behind_but_never_below_a_slow_walk() {
        // Far off: no cap; 3 m away: 2 m/s; on top of it: a slow walk, not a stop.
        assert_eq!(arrival_speed(5.0, 100.0), 5.0);
        assert_eq!(arrival_speed(5.0, 3.0), 2.0);
        assert_eq!(arrival_speed(5.0, 0.1), MIN_COMMAND_SPEED_MPS);
        assert_eq!(arrival_speed(0.5, 0.1), 0.5);
        // Straight ahead: no cap; 60 degrees off at 2 m at ~60 deg/s: radius 1.15 m, ~1.2 m/s.
        let turn = 60f64.to_radians();
        assert_eq!(reachable_speed(5.0, 2.0, 0.0, turn), 5.0);
        let side = reachable_speed(5.0, 2.0, 60.0, turn);
        crate::assert_approx!(side, turn * 2.0 / (2.0 * 60f64.to_radians().sin()), 1e-12);
        // Behind, however far: a U-turn at a slow walk.
        assert_eq!(reachable_speed(5.0, 50.0, 170.0, turn), MIN_COMMAND_SPEED_MPS);
        assert_eq!(reachable_speed(5.0, 50.0, -91.0, turn), MIN_COMMAND_SPEED_MPS);
        // Nothing to cap with: the speed as it was (NaN stays NaN for the caller to refuse).
        assert_eq!(reachable_speed(5.0, 2.0, 60.0, 0.0), 5.0);
        assert!(arrival_speed(f64::NAN, 2.0).is_nan());
    }
}
