//! Other agents seen along their committed plans (`--agent-plans on`, off by default).
//!
//! A character changes what it plays only at a foot plant, so between two of its decisions its
//! walk is known: the root path of the interval it plays, cross-faded out of the one before, as
//! the look-ahead itself plays it ([`super::lookahead::Lookahead::committed_path`]). Agents
//! decide in a fixed order within a step (the scene's), so an agent deciding after another in
//! the same step sees that one's new interval from its first sample: a deterministic right of
//! way. Beyond the end of a committed interval the agent is taken to walk on at that interval's
//! speed along the heading it ends with (nothing for an interval that ends standing) until
//! [`PlanSettings::horizon_s`] from now, then to stand.
//!
//! Without this (the default) another agent is seen walking on at its playing interval's speed
//! along its heading for [`super::perceive::AGENT_PREDICTION_S`] (docs/walk.md, section 7).
//! A world with one agent never reads a plan: it walks exactly as without them.

use glam::DVec2;

use super::lookahead::GroundPose;

/// How the look-ahead predicts other agents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSettings {
    /// See the others along their committed plans (false: constant velocity for 1 s, as before).
    pub enabled: bool,
    /// How far ahead, s from now, another agent is taken to walk on beyond its committed
    /// interval (at least to the end of that interval).
    pub horizon_s: f64,
    /// Room kept from another agent's committed path beyond the look-ahead's margins, m (its
    /// extrapolation beyond keeps [`super::perceive::AGENT_MARGIN_M`]).
    pub committed_margin_m: f64,
    /// In the look-ahead's last resort (no way keeps clear), the neighbour whose sequence stays
    /// clear the longest instead of the one whose first step keeps the most clearance.
    pub longest_clear: bool,
    /// Degrees to the right the planner's turn is given when another walking agent is ahead
    /// within [`KEEP_RIGHT_RANGE_M`] and coming nearer (0: none).
    pub keep_right_deg: f64,
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            enabled: false,
            horizon_s: 1.0,
            committed_margin_m: 0.0,
            longest_clear: true,
            keep_right_deg: 10.0,
        }
    }
}

/// How far ahead another agent makes the keep-right bias turn, m.
pub const KEEP_RIGHT_RANGE_M: f64 = 4.0;
/// Within this many degrees either side of the heading another agent counts as ahead.
pub const KEEP_RIGHT_CONE_DEG: f64 = 30.0;

/// What an agent has committed to: `interval` played from `from` as `previous` ends (or
/// [`super::lookahead::Lookahead::FROM_REST`]), from `start_s` (simulated time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    pub start_s: f64,
    pub from: GroundPose,
    pub previous: usize,
    pub interval: usize,
}

/// One other agent's predicted track: `points[first..end]` (time from now, s; position), then
/// walking on at `after` (m/s) until `stop_s` from now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    pub first: usize,
    pub end: usize,
    pub after: DVec2,
    pub stop_s: f64,
}

/// The tracks of the agents a decision's look-ahead could meet, their points in one buffer.
#[derive(Debug, Clone, Default)]
pub struct Tracks {
    pub points: Vec<(f64, DVec2)>,
    pub tracks: Vec<Track>,
}

impl Tracks {
    pub fn is_empty(&self) -> bool {
        self.tracks.is_empty()
    }

    /// Where `track` is `t` s from now, and whether that is on its committed path (false:
    /// extrapolated beyond it).
    pub fn at(&self, track: &Track, t: f64) -> (DVec2, bool) {
        let points = &self.points[track.first..track.end];
        let Some(&(t0, p0)) = points.first() else {
            return (DVec2::ZERO, false);
        };
        if t <= t0 {
            return (p0, true);
        }
        for w in points.windows(2) {
            let ((ta, pa), (tb, pb)) = (w[0], w[1]);
            if t <= tb {
                let f = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
                return (pa + (pb - pa) * f, true);
            }
        }
        let (te, pe) = points[points.len() - 1];
        let walked = (t.min(track.stop_s) - te).max(0.0);
        (pe + track.after * walked, false)
    }

    /// The least distance from `p` to anything on `track` (its points and its walk beyond).
    pub fn nearest_distance(&self, track: &Track, p: DVec2) -> f64 {
        let points = &self.points[track.first..track.end];
        let mut best = f64::INFINITY;
        for &(_, q) in points {
            best = best.min((q - p).length());
        }
        if let Some(&(te, pe)) = points.last() {
            let end = pe + track.after * (track.stop_s - te).max(0.0);
            let on = crate::geometry::convex_polygon::nearest_on_segment(pe, end, p);
            best = best.min((on - p).length());
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn a_track_is_its_points_then_a_walk_on_then_a_stand() {
        let tracks = Tracks {
            points: vec![(-0.1, DVec2::ZERO), (0.4, DVec2::new(0.5, 0.0)), (0.9, DVec2::new(0.5, 0.5))],
            tracks: vec![Track {
                first: 0,
                end: 3,
                after: DVec2::new(0.0, 1.0),
                stop_s: 1.4,
            }],
        };
        let t = tracks.tracks[0];
        assert_eq!(tracks.at(&t, -1.0), (DVec2::ZERO, true));
        assert_eq!(tracks.at(&t, 0.4), (DVec2::new(0.5, 0.0), true));
        let (mid, committed) = tracks.at(&t, 0.65);
        assert!(committed && (mid - DVec2::new(0.5, 0.25)).length() < 1e-12);
        let (beyond, committed) = tracks.at(&t, 1.1);
        assert!(!committed && (beyond - DVec2::new(0.5, 0.7)).length() < 1e-12);
        assert!((tracks.at(&t, 9.0).0 - DVec2::new(0.5, 1.0)).length() < 1e-12);
        assert!((tracks.nearest_distance(&t, DVec2::new(1.5, 1.0)) - 1.0).abs() < 1e-12);
    }
}
