//! Hysteresis for an obstacle dead ahead. Left alone, "obstacle slightly left: turn right" and
//! "slightly right: turn left" cancel in the centroid when the obstacle is straight in front,
//! and the choice flips with every small wobble. Once the obstacle enters the dead-ahead cone
//! we commit to one side and feed the engine a bearing on the other side until the obstacle
//! has clearly moved away or another obstacle becomes the nearest.

use crate::geometry::{wrap_deg, Sighting};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadAheadSettings {
    /// |bearing| below this counts as dead ahead, degrees; also the smallest |bearing| fed.
    pub cone_deg: f64,
    /// The commitment lasts while the obstacle stays within this |bearing|, degrees, so that
    /// wobbles in and out of the cone keep the same side. Outside the cone the true bearing is
    /// fed: mirroring an obstacle that really is off to one side would steer into it.
    pub hold_deg: f64,
    /// The commitment ends beyond this clearance, m.
    pub release_clearance: f64,
}

impl Default for DeadAheadSettings {
    fn default() -> Self {
        DeadAheadSettings {
            cone_deg: 8.0,
            hold_deg: 30.0,
            release_clearance: 2.5,
        }
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct DeadAheadTieBreak {
    /// +1 = pass by turning left, -1 = by turning right; with the obstacle's shape index.
    committed: Option<(f64, usize)>,
}

impl DeadAheadTieBreak {
    pub fn reset(&mut self) {
        self.committed = None;
    }

    /// The side committed to (+1 left, -1 right), if any.
    pub fn committed_side(&self) -> Option<f64> {
        self.committed.map(|(side, _)| side)
    }

    /// The obstacle bearing to feed the engine for `sighting` (the nearest obstacle in front),
    /// with the goal at `goal_angle_deg`.
    pub fn bearing_to_feed(
        &mut self,
        sighting: Option<&Sighting>,
        goal_angle_deg: f64,
        settings: &DeadAheadSettings,
    ) -> f64 {
        let Some(s) = sighting else {
            self.committed = None;
            return 0.0;
        };
        let b = s.bearing_deg;
        if let Some((_, index)) = self.committed {
            if index != s.index || b.abs() > settings.hold_deg || s.clearance > settings.release_clearance {
                self.committed = None;
            }
        }
        if self.committed.is_none() && b.abs() < settings.cone_deg {
            // Pass on the goal's side of the obstacle; exactly behind it, pass on the left
            // (a fixed convention keeps the run deterministic).
            let goal_side = wrap_deg(goal_angle_deg - b);
            let side = if goal_side < -1.0 { -1.0 } else { 1.0 };
            self.committed = Some((side, s.index));
        }
        match self.committed {
            // Turning to `side`, the obstacle must appear on the other side.
            Some((side, _)) if b.abs() < settings.cone_deg => -side * settings.cone_deg,
            _ => b,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use stride_test::stride_test;

    fn seen(index: usize, bearing_deg: f64, clearance: f64) -> Sighting {
        Sighting {
            index,
            point: DVec2::ZERO,
            distance: clearance + 0.3,
            clearance,
            bearing_deg,
        }
    }

    #[stride_test]
    fn commits_to_the_goal_side_and_holds_through_wobble() {
        let settings = DeadAheadSettings::default();
        let mut tie = DeadAheadTieBreak::default();
        // Far off the cone: untouched.
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(0, 20.0, 1.0)), 0.0, &settings),
            20.0
        );
        assert_eq!(tie.committed_side(), None);
        // Dead ahead with the goal slightly to the right: commit right, obstacle fed on the left.
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(0, 2.0, 1.0)), -10.0, &settings),
            8.0
        );
        assert_eq!(tie.committed_side(), Some(-1.0));
        // Wobbles to the other side of zero: still fed on the left even though the goal is now
        // to the left; out of the cone the true bearing, and the side is kept for a return.
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(0, -3.0, 0.9)), 10.0, &settings),
            8.0
        );
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(0, -15.0, 0.9)), 10.0, &settings),
            -15.0
        );
        assert_eq!(tie.committed_side(), Some(-1.0));
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(0, -1.0, 0.9)), 10.0, &settings),
            8.0
        );
        // Moved well aside: released, the true bearing again.
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(0, 40.0, 0.9)), 10.0, &settings),
            40.0
        );
        assert_eq!(tie.committed_side(), None);
        // Another obstacle dead ahead, goal exactly behind it: the left by convention.
        assert_eq!(
            tie.bearing_to_feed(Some(&seen(1, 0.0, 0.5)), 0.0, &settings),
            -8.0
        );
        assert_eq!(tie.committed_side(), Some(1.0));
        assert_eq!(tie.bearing_to_feed(None, 0.0, &settings), 0.0);
        assert_eq!(tie.committed_side(), None);
    }
}
