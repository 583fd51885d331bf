//! Other agents seen along their committed plans (`--agent-plans on|off`, on by default; not
//! with `--agent-avoidance on`, whose ORCA keeps the prediction it was measured with).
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
//! With no way clear, the look-ahead's last resort is the neighbour whose sequence stays clear of
//! contact the longest ([`PlanSettings::longest_clear`]), and an agent with another walking
//! agent ahead coming nearer turns a little to its right ([`PlanSettings::keep_right_deg`]), so
//! head-on pairs and circle swaps break their symmetry the same way.
//!
//! Without plans (`--agent-plans off`, the walk before issue #17's work) another agent is seen
//! walking on at its playing interval's speed along its heading for
//! [`super::perceive::AGENT_PREDICTION_S`] (docs/walk.md, section 7). Measured on the crowd
//! scenarios in `docs/crowds.md`, "Committed plans".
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
            enabled: true,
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
    /// A circle holding every place on the track ([`Tracks::bound`]): a point farther from it
    /// than the best clearance so far needs no look along the track.
    pub centre: DVec2,
    pub radius: f64,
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

    /// `track` with its bounding circle set: centred between the extremes of its points and
    /// the end of its walk on, through the farthest of them.
    pub fn bound(&self, mut track: Track) -> Track {
        let points = &self.points[track.first..track.end];
        let Some(&(te, pe)) = points.last() else {
            return track;
        };
        let end = pe + track.after * (track.stop_s - te).max(0.0);
        let (mut lo, mut hi) = (end, end);
        for &(_, q) in points {
            lo = lo.min(q);
            hi = hi.max(q);
        }
        let centre = (lo + hi) * 0.5;
        let mut radius = (end - centre).length();
        for &(_, q) in points {
            radius = radius.max((q - centre).length());
        }
        track.centre = centre;
        track.radius = radius;
        track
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
    use crate::planner::FuzzyPlanner;
    use crate::scene::document::Scene;
    use crate::scene::outcome::Outcome;
    use crate::sim::settings::SimSettings;
    use crate::sim::world::World;
    use crate::test_support::{circle_swap, default_character, trajectory_hash};
    use stride_test::stride_test;

    fn with_plans(enabled: bool) -> SimSettings {
        let mut settings = SimSettings::default();
        settings.plans.enabled = enabled;
        settings
    }

    fn run(scene: &str, settings: SimSettings) -> World {
        let scene = Scene::from_json(scene).unwrap();
        let mut w = World::new(scene, default_character(), &FuzzyPlanner::default(), settings).unwrap();
        while !w.finished() {
            w.step();
        }
        w
    }

    #[stride_test]
    fn alone_an_agent_walks_as_without_plans() {
        let scene = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[9,3]}"#;
        let on = run(scene, with_plans(true));
        let off = run(scene, with_plans(false));
        assert_eq!(on.agents()[0].trajectory, off.agents()[0].trajectory);
    }

    #[stride_test]
    fn a_head_on_pair_passes_without_touching() {
        let scene = r#"{"version":1,"agent":{"position":[-4,0],"heading_deg":0},"goal":[8,0],
            "agents":[{"position":[4,0],"heading_deg":180,"goal":[-8,0]}]}"#;
        let w = run(scene, with_plans(true));
        for a in w.agents() {
            assert_eq!(a.outcome(), Some(Outcome::Reached), "ended at {}", a.position);
            assert!(a.metrics.min_clearance_m > 0.0, "{}", a.metrics.min_clearance_m);
        }
    }

    #[stride_test]
    fn a_circle_swap_with_plans_walks_the_same_natively_and_in_webassembly() {
        // The hash was taken natively; in Chromium the same walk must give it to the bit.
        let mut settings = with_plans(true);
        settings.time_limit_s = 30.0;
        let scene = circle_swap(8, 4.0);
        let w = run(&scene, settings);
        let again = run(&scene, settings);
        assert_eq!(trajectory_hash(&w), trajectory_hash(&again));
        assert_eq!(format!("{:016x}", trajectory_hash(&w)), "5b387564c3b83d39");
    }

    #[stride_test]
    fn a_track_is_its_points_then_a_walk_on_then_a_stand() {
        let tracks = Tracks {
            points: vec![
                (-0.1, DVec2::ZERO),
                (0.4, DVec2::new(0.5, 0.0)),
                (0.9, DVec2::new(0.5, 0.5)),
            ],
            tracks: vec![Track {
                first: 0,
                end: 3,
                after: DVec2::new(0.0, 1.0),
                stop_s: 1.4,
                centre: DVec2::ZERO,
                radius: f64::INFINITY,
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
        // The bounding circle holds every place on the track.
        let b = tracks.bound(t);
        for k in 0..60 {
            let (q, _) = tracks.at(&b, -0.5 + 0.05 * f64::from(k));
            assert!((q - b.centre).length() <= b.radius + 1e-12, "{q:?}");
        }
    }
}
