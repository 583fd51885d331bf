//! Escape from local minima (U-shaped traps, pockets between obstacles) by wall following.
//!
//! A purely reactive planner can circle forever inside a U: every way out first leads away
//! from the goal. A progress monitor watches the best distance to the goal reached so far; when
//! the agent has walked `trap_travel` metres without beating it, the planner follows the
//! boundary of the nearest obstacle (keeping it on one side, whichever obstacle that is, so a
//! U made of several boxes is followed as one wall) until, as in the Bug algorithms, it is
//! nearer the goal than where it started following and the straight way to the goal is free.

use glam::DVec2;

use crate::geometry::{wrap_deg, Perception};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrapEscapeSettings {
    /// Walking this far without getting `progress_step` nearer the goal means trapped, m.
    pub trap_travel: f64,
    /// Improvement of the best goal distance that counts as progress, m.
    pub progress_step: f64,
    /// Clearance kept from the wall while following it, m.
    pub wall_clearance: f64,
    /// Turn per metre of clearance error, degrees per metre.
    pub clearance_gain: f64,
    /// Leave once this much nearer the goal than at the start of following, m...
    pub leave_margin: f64,
    /// ... and the straight way to the goal is free for at least this far (or to the goal), m.
    pub leave_free: f64,
    /// Give up following on one side after this far and try the other side, m.
    pub max_follow_travel: f64,
    /// Speed while following, m/s.
    pub speed: f64,
}

impl Default for TrapEscapeSettings {
    fn default() -> Self {
        TrapEscapeSettings {
            trap_travel: 8.0,
            progress_step: 0.3,
            wall_clearance: 0.6,
            clearance_gain: 60.0,
            leave_margin: 0.5,
            leave_free: 2.5,
            max_follow_travel: 60.0,
            speed: 1.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EscapeState {
    /// Watching progress towards the goal.
    Watching { best_goal_distance: f64, travel: f64 },
    /// Following a wall kept on the right (`side` = +1, circling counter-clockwise) or on the
    /// left (`side` = -1).
    Following {
        side: f64,
        entry_goal_distance: f64,
        travel: f64,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct TrapEscape {
    state: EscapeState,
    last_position: Option<DVec2>,
    /// Traps escaped or attempted so far (each new attempt starts on the other side).
    attempts: u32,
}

impl Default for TrapEscape {
    fn default() -> Self {
        TrapEscape {
            state: EscapeState::Watching {
                best_goal_distance: f64::INFINITY,
                travel: 0.0,
            },
            last_position: None,
            attempts: 0,
        }
    }
}

impl TrapEscape {
    pub fn reset(&mut self) {
        *self = TrapEscape::default();
    }

    pub fn state(&self) -> EscapeState {
        self.state
    }

    pub fn is_following(&self) -> bool {
        matches!(self.state, EscapeState::Following { .. })
    }

    /// Starts following the wall now, keeping it on the right (`side` = +1) or left (-1); used
    /// when the agent is boxed in (obstacles close on both sides ahead), where waiting for
    /// the progress monitor would mean touching one of them.
    pub fn start_following(&mut self, p: &Perception, side: f64) {
        if !self.is_following() {
            self.attempts += 1;
            self.state = EscapeState::Following {
                side: if side < 0.0 { -1.0 } else { 1.0 },
                entry_goal_distance: p.goal_distance,
                travel: 0.0,
            };
        }
    }

    /// Updates the monitor with a new perception; returns the wall-following turn and speed
    /// while following. `preferred_side` (+1 left, -1 right) is the side avoidance was already
    /// turning to, used for the first attempt.
    pub fn update(
        &mut self,
        p: &Perception,
        preferred_side: Option<f64>,
        settings: &TrapEscapeSettings,
    ) -> Option<(f64, f64)> {
        let step = match self.last_position {
            Some(last) if p.position.is_finite() => (p.position - last).length(),
            _ => 0.0,
        };
        self.last_position = p.position.is_finite().then_some(p.position);
        match &mut self.state {
            EscapeState::Watching {
                best_goal_distance,
                travel,
            } => {
                *travel += step;
                if p.goal_distance < *best_goal_distance - settings.progress_step
                    || !best_goal_distance.is_finite()
                {
                    *best_goal_distance = p.goal_distance;
                    *travel = 0.0;
                }
                if *travel > settings.trap_travel && p.nearest.is_some() {
                    // Alternate sides between attempts; the first follows avoidance's choice,
                    // or keeps the nearest obstacle on the side it already is.
                    let first = preferred_side.unwrap_or(match p.nearest {
                        Some(s) if s.bearing_deg > 0.0 => -1.0,
                        _ => 1.0,
                    });
                    let side = if self.attempts.is_multiple_of(2) {
                        first
                    } else {
                        -first
                    };
                    self.attempts += 1;
                    self.state = EscapeState::Following {
                        side,
                        entry_goal_distance: p.goal_distance,
                        travel: 0.0,
                    };
                } else {
                    return None;
                }
            }
            EscapeState::Following { travel, .. } => *travel += step,
        }
        let EscapeState::Following {
            side,
            entry_goal_distance,
            travel,
        } = self.state
        else {
            return None;
        };
        let free_needed = settings.leave_free.min(p.goal_distance);
        let nearer = p.goal_distance < entry_goal_distance - settings.leave_margin;
        let lost_wall = p.nearest.is_none();
        if (nearer && p.goal_path_free >= free_needed - 1e-9) || lost_wall {
            self.state = EscapeState::Watching {
                best_goal_distance: p.goal_distance,
                travel: 0.0,
            };
            return None;
        }
        if travel > settings.max_follow_travel {
            // Followed a long way without getting nearer: try the other side.
            self.attempts += 1;
            self.state = EscapeState::Following {
                side: -side,
                entry_goal_distance,
                travel: 0.0,
            };
        }
        let EscapeState::Following { side, .. } = self.state else {
            return None;
        };
        let wall = p.nearest?;
        // Keep the wall abeam (bearing -90 for a wall on the right) at the wanted clearance:
        // facing into the wall turns away from it, drifting off it turns back towards it.
        let target_bearing = -side * 90.0;
        let heading_error = wrap_deg(wall.bearing_deg - target_bearing);
        let clearance_error = settings.wall_clearance - wall.clearance;
        let turn = (heading_error + side * settings.clearance_gain * clearance_error).clamp(-90.0, 90.0);
        // Slower when squeezed, so the turn rate can take the corner.
        let speed = settings.speed * (wall.clearance / settings.wall_clearance).clamp(0.5, 1.0);
        Some((turn, speed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sighting;
    use stride_test::stride_test;

    fn perception(position: DVec2, goal_distance: f64, wall_bearing: f64, wall_clearance: f64) -> Perception {
        let wall = Sighting {
            index: 0,
            point: position,
            distance: wall_clearance + 0.3,
            clearance: wall_clearance,
            bearing_deg: wall_bearing,
        };
        Perception {
            position,
            goal_distance,
            nearest: Some(wall),
            nearest_in_sector: Some(wall),
            goal_path_free: 0.0,
            ..Default::default()
        }
    }

    #[stride_test]
    fn detects_a_trap_follows_and_leaves() {
        let settings = TrapEscapeSettings::default();
        let mut escape = TrapEscape::default();
        // Walking in a circle of radius 1 m at 5 m from the goal: no progress.
        let mut k = 0;
        let mut out = None;
        while out.is_none() && k < 1000 {
            let a = k as f64 * 0.1;
            let p = perception(DVec2::new(a.cos(), a.sin()), 5.0, -90.0, 0.6);
            out = escape.update(&p, None, &settings);
            k += 1;
        }
        let walked = (k - 1) as f64 * 0.1;
        assert!(
            walked > settings.trap_travel && walked < settings.trap_travel + 0.5,
            "{walked}"
        );
        assert!(escape.is_following());
        // Wall exactly abeam on the right at the wanted clearance: straight on.
        let (turn, speed) = out.unwrap();
        crate::assert_approx!(turn, 0.0, 1e-9);
        crate::assert_approx!(speed, settings.speed, 0.0);
        // Wall ahead-right: turn left (away); too far from the wall: turn right (towards it).
        let (turn, _) = escape
            .update(&perception(DVec2::ZERO, 5.0, -45.0, 0.6), None, &settings)
            .unwrap();
        assert!(turn > 40.0, "{turn}");
        let (turn, _) = escape
            .update(&perception(DVec2::ZERO, 5.0, -90.0, 1.2), None, &settings)
            .unwrap();
        assert!(turn < -20.0, "{turn}");
        // Nearer than at entry but the way is blocked: keep following; free: leave.
        assert!(escape
            .update(&perception(DVec2::ZERO, 4.0, -90.0, 0.6), None, &settings)
            .is_some());
        let mut free = perception(DVec2::ZERO, 4.0, -90.0, 0.6);
        free.goal_path_free = 4.0;
        assert!(escape.update(&free, None, &settings).is_none());
        assert!(!escape.is_following());
    }
}
