//! One walking agent: where it is, what it plays, what its planner last saw and commanded,
//! how its walk is going, and the animation controller's last choice.

use std::sync::Arc;

use glam::DVec2;

use super::animation_player::AnimationPlayer;
use super::character::Character;
use super::foot_lock::FootLock;
use super::foot_skate::FootSkate;
use super::route::Route;
use crate::geometry::nav_field::NavField;
use crate::geometry::perception::Perception;
use crate::planner::fuzzy_planner::{Command, FuzzyPlanner};
use crate::policy::mdp::TaskState;
use crate::scene::outcome::{AgentMetrics, Outcome};

#[derive(Debug, Clone)]
pub struct Agent {
    pub position: DVec2,
    /// Radians from +x, positive = left.
    pub heading: f64,
    /// `(heading, sin, cos)` for the heading last asked ([`Agent::heading_sincos`]).
    pub(super) heading_trig: (f64, f64, f64),
    pub goal: DVec2,
    pub(super) route: Route,
    pub(super) field: Option<Arc<NavField>>,
    /// The walking distance to the goal round the obstacles (no preference for room), for
    /// the stuck monitor: progress is measured along it, so a detour round a row of obstacles
    /// is progress and circling in a pocket is not.
    pub(super) progress_field: Option<Arc<NavField>>,
    /// The obstacles moved since `field` and `progress_field` were built: they still guide
    /// until this agent's turn to rebuild comes (`World::next_field_rebuild_s`).
    pub(super) fields_stale: bool,
    pub(super) player: AnimationPlayer,
    pub(super) planner: FuzzyPlanner,
    pub(super) perception: Perception,
    /// Where the goal-seeking layer aimed at the last decision: the goal itself, or a point
    /// on the way to it with field or route guidance.
    pub(super) aim: DVec2,
    pub(super) command: Command,
    pub(super) outcome: Option<Outcome>,
    pub metrics: AgentMetrics,
    pub(super) best_goal_distance: f64,
    pub(super) last_progress_time: f64,
    pub(super) feet: FootSkate,
    /// Where the planted feet are held in the drawn pose (`sim/foot_lock.rs`).
    pub(super) foot_lock: FootLock,
    pub trajectory: Vec<[f64; 4]>,
    /// Every decision `[t, x, y, heading_deg, command turn_deg, command speed_mps, chosen
    /// interval, its speed m/s, its turn rate deg/s]`, kept while trajectories are recorded.
    pub decisions: Vec<[f64; 9]>,
    pub(super) last_decision: Option<Decision>,
}

/// The animation controller's last choice: from which interval, in which task state, what.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    pub from: usize,
    pub state: TaskState,
    /// Index of the policy's nearest sampled state (for its Q-values), if the table has one.
    pub policy_state: Option<usize>,
    pub chosen: usize,
}

impl Agent {
    /// An agent standing at its start with the character's start interval queued; `planner`
    /// is its own (each keeps its own hysteresis).
    pub(super) fn new(
        position: DVec2,
        heading_deg: f64,
        goal: DVec2,
        planner: FuzzyPlanner,
        character: &Character,
    ) -> Agent {
        Agent {
            position,
            heading: heading_deg.to_radians(),
            heading_trig: (f64::NAN, f64::NAN, f64::NAN),
            goal,
            route: Route::default(),
            field: None,
            progress_field: None,
            fields_stale: false,
            player: AnimationPlayer::new(character.start_interval(), character.db.transition_time),
            planner,
            perception: Perception::default(),
            aim: goal,
            command: Command::default(),
            outcome: None,
            metrics: AgentMetrics::new(),
            best_goal_distance: f64::INFINITY,
            last_progress_time: 0.0,
            feet: FootSkate::default(),
            foot_lock: FootLock::default(),
            trajectory: Vec::new(),
            decisions: Vec::new(),
            last_decision: None,
        }
    }

    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    pub fn command(&self) -> Command {
        self.command
    }

    pub fn player(&self) -> &AnimationPlayer {
        &self.player
    }

    pub fn planner(&self) -> &FuzzyPlanner {
        &self.planner
    }

    pub fn perception(&self) -> &Perception {
        &self.perception
    }

    pub fn heading_deg(&self) -> f64 {
        self.heading.to_degrees()
    }

    pub fn last_decision(&self) -> Option<Decision> {
        self.last_decision
    }

    /// Sine and cosine of the heading, computed once per heading: the feet at the end of a
    /// step and the root motion of the next both need the same ones (and `libm::sincos` was a
    /// few percent of a step). Checked against the heading's bits, so a heading set anywhere
    /// else is never paired with a stale value.
    pub(super) fn heading_sincos(&mut self) -> (f64, f64) {
        if self.heading_trig.0.to_bits() != self.heading.to_bits() {
            let (sin, cos) = libm::sincos(self.heading);
            self.heading_trig = (self.heading, sin, cos);
        }
        (self.heading_trig.1, self.heading_trig.2)
    }

    /// The unit vector of the heading, from the cache when it is fresh (the same bits either
    /// way), for readers that cannot update it.
    pub(super) fn facing(&self) -> DVec2 {
        let (sin, cos) = if self.heading_trig.0.to_bits() == self.heading.to_bits() {
            (self.heading_trig.1, self.heading_trig.2)
        } else {
            libm::sincos(self.heading)
        };
        DVec2::new(cos, sin)
    }
}
