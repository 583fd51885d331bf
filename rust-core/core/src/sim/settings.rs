//! The simulation's settings: the time step, the planner's guidance, the look-ahead, the
//! progress and stuck rules, and how a crowd's fields are sized.

use crate::geometry::nav_field::NavFieldSettings;

/// The simulation's default time step, s; the look-ahead's cross-faded paths are played with
/// it (`Character` prepares them once for every world).
pub const STEP_S: f64 = 1.0 / 60.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSettings {
    /// The fixed time step, s.
    pub dt: f64,
    pub goal_radius_m: f64,
    pub agent_radius_m: f64,
    pub time_limit_s: f64,
    /// An agent whose best distance to its goal has not shrunk by `stuck_progress_m` within
    /// this long is stuck.
    pub stuck_after_s: f64,
    pub stuck_progress_m: f64,
    /// Measure foot-skate (forward kinematics of both legs every step).
    pub measure_feet: bool,
    /// Hold planted feet where they landed in the drawn pose, by two-bone leg IK
    /// (`sim/foot_lock.rs`); foot-skate is measured on that pose. Off: the animation as blended.
    pub foot_lock: bool,
    /// Record `[t, x, y, heading_deg]` of every agent every `trajectory_every` steps (0: never).
    pub trajectory_every: u32,
    /// Added to the agent's radius in what the planner perceives, m: a character turns far
    /// more slowly than the point agent the planner's sets were tuned on (its clips turn at
    /// 60 deg/s at most), so it must start avoiding earlier. Collisions use the true radius.
    pub planning_margin_m: f64,
    /// Each agent's planner reads obstacle distances divided by this
    /// ([`crate::planner::fuzzy_planner::PlannerConfig::obstacle_distance_scale`]): the
    /// characters turn at a third of the point agent's rate, so they avoid from farther off.
    /// 2.0 by default, measured best with `Guidance::Field` (with `Guidance::Direct`, 3.0 is:
    /// without a field to lead it round them, the planner must see obstacles sooner).
    pub obstacle_distance_scale: f64,
    /// Where the goal-seeking layer aims (see [`super::route`] and [`Guidance::Field`]).
    pub guidance: Guidance,
    /// The navigation field's cells and the room it prefers (`Guidance::Field`).
    pub field: NavFieldSettings,
    /// With more agents than this, `Guidance::Field` builds coarser fields (`crowd_field_cell_m`):
    /// a field per agent is built at every goal or obstacle change (a few milliseconds each).
    pub field_max_agents: usize,
    /// With more agents than this, `Guidance::Field` guides with goal tiles instead of a field
    /// per goal: a field per goal costs too much for a crowd that large, whose goals change at
    /// every arrival (`sim/field_cache.rs`).
    pub crowd_field_max_agents: usize,
    /// The cell edge of the fields of a crowd of more than `field_max_agents`, m.
    pub crowd_field_cell_m: f64,
    /// The edge of a goal tile, m: in a crowd of more than `crowd_field_max_agents`, every
    /// agent whose goal falls in one tile (of a square lattice from the origin) walks down the
    /// same field of that tile, and aims at its own goal once it is in the tile or in sight.
    pub field_tile_m: f64,
    /// The cell edge of the tile fields, m.
    pub tile_field_cell_m: f64,
    /// Ground a tile field covers around its tile, m (more where an agent walking to the tile
    /// stands farther off).
    pub tile_field_reach_m: f64,
    /// How many fields a world keeps for reuse: beyond this, the least recently used of those
    /// no agent holds are dropped.
    pub field_cache_capacity: usize,
    /// After obstacles moved, at most this many cells of stale tile fields are rebuilt per
    /// step (at least one field): the cost of a drag spread over steps, whatever the crowd.
    pub tile_rebuild_cells_per_step: usize,
    /// How many intervals the animation controller looks ahead before it commits to the
    /// policy's choice (0: never, the paper's controller as it is; see [`super::lookahead`]).
    pub lookahead_depth: u32,
    /// The clearance the look-ahead keeps along the predicted root path, m: while moving, and
    /// where a sequence ends standing (enough to turn on the spot from there: the in-place
    /// turns' root sways by a few millimetres, and a character stopped against an obstacle,
    /// facing it, could not turn away).
    pub lookahead_margins: super::lookahead::Margins,
    /// After this long without progress (the stuck monitor's measure), the animation
    /// controller plays the neighbour whose clear sequence leads furthest down the navigation
    /// field instead of the policy's choice, until progress resumes, s.
    pub progress_after_s: f64,
    /// How many intervals that progress choice looks ahead (more than the look-ahead's own
    /// check: a way out of a pocket often starts with turns on the spot that lead nowhere
    /// within three intervals, and a shallow search turned left, then right, for ever).
    pub progress_depth: u32,
    /// The look-ahead replaces a policy choice that runs into something (true). Off, only the
    /// arrival and progress choices remain (an ablation: `stride experiment`'s `no-lookahead`).
    pub safety_override: bool,
    /// Reciprocal avoidance between agents (`sim/reciprocal.rs`).
    pub avoidance: super::reciprocal::AvoidanceSettings,
    /// How the look-ahead sees other agents: along their committed plans, or (off, the
    /// default) walking on as they walk now (`sim/plans.rs`).
    pub plans: super::plans::PlanSettings,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            dt: STEP_S,
            goal_radius_m: 0.5,
            agent_radius_m: 0.3,
            time_limit_s: 120.0,
            stuck_after_s: 15.0,
            stuck_progress_m: 0.5,
            measure_feet: true,
            foot_lock: true,
            trajectory_every: 6,
            planning_margin_m: 0.0,
            obstacle_distance_scale: 2.0,
            guidance: Guidance::Field,
            field: NavFieldSettings {
                comfort_m: 1.5,
                min_clearance_m: 0.2,
                ..NavFieldSettings::default()
            },
            field_max_agents: 16,
            // Measured (docs/walk.md, section 8): in crowds of 31 and 50, 0.3 m cells reach as
            // many goals as 0.15 m ones (61.9%, against 44.0% aiming directly) at a quarter of
            // the cost, about 2.5 ms per agent natively; 0.45 m cells no better.
            crowd_field_max_agents: 64,
            crowd_field_cell_m: 0.3,
            // Measured (docs/walk.md, section 7, "Fields in crowds"): the 1,000-agent benchmark.
            field_tile_m: 4.0,
            tile_field_cell_m: 1.0,
            tile_field_reach_m: 24.0,
            field_cache_capacity: 1024,
            tile_rebuild_cells_per_step: 4_000,
            lookahead_depth: 3,
            lookahead_margins: super::lookahead::Margins {
                moving_m: 0.15,
                resting_m: 0.2,
            },
            progress_after_s: 3.0,
            progress_depth: 5,
            safety_override: true,
            avoidance: super::reciprocal::AvoidanceSettings::default(),
            plans: super::plans::PlanSettings::default(),
        }
    }
}

/// What the planner's goal angle is measured to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Guidance {
    /// The goal itself, as in the paper.
    Direct,
    /// The next corner of the shortest collision-free route to the goal.
    Route,
    /// A point a little way down the navigation field of the goal (walking distance round
    /// the obstacles, keeping room where there is room; see [`crate::geometry::nav_field`]).
    Field,
}

impl Guidance {
    pub fn from_name(name: &str) -> crate::Result<Guidance> {
        match name {
            "direct" => Ok(Guidance::Direct),
            "route" => Ok(Guidance::Route),
            "field" => Ok(Guidance::Field),
            other => crate::bail!("unknown guidance {other:?} (direct, route, field)"),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Guidance::Direct => "direct",
            Guidance::Route => "route",
            Guidance::Field => "field",
        }
    }
}
