//! One walking agent: where it is, what it plays, what its planner last saw and commanded,
//! how its walk is going, and the animation controller's last choice.

use std::sync::Arc;

use glam::DVec2;

use super::animation_player::AnimationPlayer;
use super::character::Character;
use super::field_cache::FieldKey;
use super::foot_lock::FootLock;
use super::foot_skate::FootSkate;
use super::route::Route;
use crate::geometry::nav_field::{CellStart, NavField};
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
    /// The world's cache keys of `field` and `progress_field` (`sim/field_cache.rs`): which
    /// shared fields they are, to take the new ones when another agent has rebuilt them.
    pub(super) field_key: Option<FieldKey>,
    pub(super) progress_key: Option<FieldKey>,
    /// In a large crowd, the walking distance of the cell the agent stands in, down its tile
    /// field, and the tile's corners: the stuck monitor's measure every step without reading
    /// the shared field (megabytes for a thousand agents: a cache miss per agent-step).
    pub(super) progress_cell: Option<(CellStart, (DVec2, DVec2))>,
    pub(super) player: AnimationPlayer,
    pub(super) planner: FuzzyPlanner,
    pub(super) perception: Perception,
    /// Where the goal-seeking layer aimed at the last decision: the goal itself, or a point
    /// on the way to it with field or route guidance.
    pub(super) aim: DVec2,
    pub(super) command: Command,
    /// The simulation time of the planner's last decision (its last engine evaluation), s;
    /// NaN before the first one (and for the pure-RL baseline, which has no fuzzy planner).
    pub(super) planned_at_s: f64,
    pub(super) outcome: Option<Outcome>,
    /// The simulation time at the end of the step that gave `outcome`, s; NaN while walking.
    pub(super) ended_at_s: f64,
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
    /// Whether its first step has been played: the start interval is checked then
    /// ([`super::world::World::start_keeps_clear`]).
    pub(super) started: bool,
    /// How many of this agent's decisions each [`Reason`] settled (indexed by
    /// [`Reason::index`]): how often the chooser's own pick was the interval played.
    pub reasons: [u32; Reason::COUNT],
    /// With `Chooser::Learning`: every decision played, `(interval ended, task state, index
    /// of the neighbour played, task state after it)`, for the closed-loop learner.
    pub played: Vec<(usize, TaskState, usize, TaskState)>,
    /// With `Chooser::Learning` and feet measured: the foot-skate of each decision in
    /// `played` over the interval it played, mm/frame (the last one's is filled in by
    /// [`Agent::close_played`]).
    pub played_skate: Vec<f64>,
    /// `(skate_sum_m, skate_samples)` at the last logged decision.
    pub(super) skate_mark: (f64, u64),
    /// What the agent plays until its next decision, for the others' look-ahead
    /// (`sim/plans.rs`).
    pub(super) plan: super::plans::Plan,
}

/// The animation controller's last choice: from which interval, in which task state, what
/// the chooser (the policy, or what stands in for it) picked and what was played.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    pub from: usize,
    pub state: TaskState,
    /// Index of the policy's nearest sampled state (for its Q-values), if the table has one.
    pub policy_state: Option<usize>,
    /// The interval the chooser itself picked, before any override.
    pub policy_choice: usize,
    /// The interval played: `policy_choice` unless `reason` says why not.
    pub chosen: usize,
    pub reason: Reason,
}

/// Why the interval played is the one it is: the chooser's own pick, or which override
/// replaced it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reason {
    /// The chooser's own pick is played.
    Policy,
    /// The look-ahead found the pick runs into something (or every way was blocked) and
    /// played a clear neighbour instead.
    Safety,
    /// After a while without progress, the neighbour leading furthest down the field.
    Progress,
    /// The goal within the look-ahead's reach: the neighbour that reaches it soonest.
    Arrival,
    /// The pick led into a part of the motion graph with no way back.
    DeadEnd,
}

impl Reason {
    pub const COUNT: usize = 5;
    pub const ALL: [Reason; Reason::COUNT] = [
        Reason::Policy,
        Reason::Safety,
        Reason::Progress,
        Reason::Arrival,
        Reason::DeadEnd,
    ];

    pub fn index(self) -> usize {
        match self {
            Reason::Policy => 0,
            Reason::Safety => 1,
            Reason::Progress => 2,
            Reason::Arrival => 3,
            Reason::DeadEnd => 4,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Reason::Policy => "policy",
            Reason::Safety => "safety",
            Reason::Progress => "progress",
            Reason::Arrival => "arrival",
            Reason::DeadEnd => "dead_end",
        }
    }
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
            field_key: None,
            progress_key: None,
            progress_cell: None,
            player: AnimationPlayer::new(character.start_interval(), character.db.transition_time),
            planner,
            perception: Perception::default(),
            aim: goal,
            command: Command::default(),
            planned_at_s: f64::NAN,
            outcome: None,
            ended_at_s: f64::NAN,
            metrics: AgentMetrics::new(),
            best_goal_distance: f64::INFINITY,
            last_progress_time: 0.0,
            feet: FootSkate::default(),
            foot_lock: FootLock::default(),
            trajectory: Vec::new(),
            decisions: Vec::new(),
            last_decision: None,
            started: false,
            reasons: [0; Reason::COUNT],
            played: Vec::new(),
            played_skate: Vec::new(),
            skate_mark: (0.0, 0),
            plan: super::plans::Plan {
                start_s: 0.0,
                from: super::lookahead::GroundPose {
                    position,
                    heading: heading_deg.to_radians(),
                },
                previous: super::lookahead::Lookahead::FROM_REST,
                interval: character.start_interval(),
            },
        }
    }

    /// Lets go of the agent's fields (they are fetched again, from the world's cache, when
    /// next asked).
    pub(super) fn drop_fields(&mut self) {
        self.field = None;
        self.progress_field = None;
        self.field_key = None;
        self.progress_key = None;
        self.progress_cell = None;
        self.fields_stale = false;
    }

    /// Ends the foot-skate measure of the decision last logged in `played` (at a new decision,
    /// or when the walk is over).
    pub fn close_played(&mut self) {
        if self.played_skate.len() < self.played.len() {
            let (sum, samples) = (self.metrics.skate_sum_m, self.metrics.skate_samples);
            let n = samples.saturating_sub(self.skate_mark.1);
            let skate = if n == 0 {
                0.0
            } else {
                1000.0 * (sum - self.skate_mark.0) / n as f64
            };
            self.played_skate.push(skate);
        }
        self.skate_mark = (self.metrics.skate_sum_m, self.metrics.skate_samples);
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

    /// When the walk ended (the end of the step that gave the outcome), simulation s; NaN
    /// while it walks.
    pub fn ended_at_s(&self) -> f64 {
        // An edit that sets the agent off again takes the outcome back at once.
        if self.outcome.is_some() {
            self.ended_at_s
        } else {
            f64::NAN
        }
    }

    /// When the planner last decided (evaluated its engine), simulation s; NaN before it has.
    pub fn planned_at_s(&self) -> f64 {
        self.planned_at_s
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

    /// Where the agent stands and faces, for the look-ahead.
    pub(super) fn ground_pose(&self) -> super::lookahead::GroundPose {
        super::lookahead::GroundPose {
            position: self.position,
            heading: self.heading,
        }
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
