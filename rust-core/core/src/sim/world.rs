//! The simulated world: agents walking through a scene, each steered by the layered fuzzy
//! planner and animated by the learned interval policy (paper §3, Fig. 1).
//!
//! One fixed time step for everything. Each agent plays its interval; at the interval's end the
//! planner reads the scene and gives a command (turn, speed), the policy picks the next of the
//! interval's K neighbours, and the two cross-fade. Root motion comes from the blend, so the
//! trajectory and the feet measured are the ones drawn. Same scene, same walk: no clock, no
//! unordered iteration, no randomness outside the scene's seed.

use std::sync::Arc;

use glam::{DVec2, Quat, Vec3};

use super::agent_grid::AgentGrid;
use super::animation_player::AnimationPlayer;
use super::character::Character;
use super::foot_skate::FootSkate;
use super::lookahead::{GroundPose, Margins};
use super::route::Route;
use crate::geometry::angles::wrap_pi;
use crate::geometry::convex_polygon::nearest_on_segment;
use crate::geometry::nav_field::{NavField, NavFieldSettings};
use crate::geometry::perception::{perceive_into, Perception, PerceptionSettings, Sighting, Viewer};
use crate::geometry::shape::Shape;
use crate::geometry::spatial_grid::SpatialGrid;
use crate::io::json_writer::JsonWriter;
use crate::planner::fuzzy_planner::{Command, FuzzyPlanner};
use crate::planner::pure_rl::planner::PureRlPlanner;
use crate::policy::mdp::TaskState;
use crate::scene::document::Scene;
use crate::scene::outcome::{AgentMetrics, Outcome};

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
    /// With more agents than this, `Guidance::Field` aims at the goal directly: even coarse
    /// fields cost too much for a crowd that large.
    pub crowd_field_max_agents: usize,
    /// The cell edge of the fields of a crowd of more than `field_max_agents`, m.
    pub crowd_field_cell_m: f64,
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
            lookahead_depth: 3,
            lookahead_margins: super::lookahead::Margins {
                moving_m: 0.15,
                resting_m: 0.2,
            },
            progress_after_s: 3.0,
            progress_depth: 5,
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

#[derive(Debug, Clone)]
pub struct Agent {
    pub position: DVec2,
    /// Radians from +x, positive = left.
    pub heading: f64,
    /// `(heading, sin, cos)` for the heading last asked ([`Agent::heading_sincos`]).
    heading_trig: (f64, f64, f64),
    pub goal: DVec2,
    route: Route,
    field: Option<Arc<NavField>>,
    /// The walking distance to the goal round the obstacles (no preference for room), for
    /// the stuck monitor: progress is measured along it, so a detour round a row of obstacles
    /// is progress and circling in a pocket is not.
    progress_field: Option<Arc<NavField>>,
    /// The obstacles moved since `field` and `progress_field` were built: they still guide
    /// until this agent's turn to rebuild comes (`World::next_field_rebuild_s`).
    fields_stale: bool,
    player: AnimationPlayer,
    planner: FuzzyPlanner,
    perception: Perception,
    /// Where the goal-seeking layer aimed at the last decision: the goal itself, or a point
    /// on the way to it with field or route guidance.
    aim: DVec2,
    command: Command,
    outcome: Option<Outcome>,
    pub metrics: AgentMetrics,
    best_goal_distance: f64,
    last_progress_time: f64,
    feet: FootSkate,
    pub trajectory: Vec<[f64; 4]>,
    /// Every decision `[t, x, y, heading_deg, command turn_deg, command speed_mps, chosen
    /// interval, its speed m/s, its turn rate deg/s]`, kept while trajectories are recorded.
    pub decisions: Vec<[f64; 9]>,
    last_decision: Option<Decision>,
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
    fn heading_sincos(&mut self) -> (f64, f64) {
        if self.heading_trig.0.to_bits() != self.heading.to_bits() {
            let (sin, cos) = libm::sincos(self.heading);
            self.heading_trig = (self.heading, sin, cos);
        }
        (self.heading_trig.1, self.heading_trig.2)
    }

    /// The unit vector of the heading, from the cache when it is fresh (the same bits either
    /// way), for readers that cannot update it.
    fn facing(&self) -> DVec2 {
        let (sin, cos) = if self.heading_trig.0.to_bits() == self.heading.to_bits() {
            (self.heading_trig.1, self.heading_trig.2)
        } else {
            libm::sincos(self.heading)
        };
        DVec2::new(cos, sin)
    }
}

#[derive(Debug, Clone)]
pub struct World {
    scene: Scene,
    character: Arc<Character>,
    settings: SimSettings,
    perception_settings: PerceptionSettings,
    obstacles: Vec<Shape>,
    grid: SpatialGrid,
    agents: Vec<Agent>,
    agent_grid: AgentGrid,
    /// Every agent's position and whether it has reached its goal, kept equal to `agents`
    /// (refreshed after each agent's step and on every goal change): the neighbour queries of
    /// a crowd read these 24 bytes per agent instead of touching each large `Agent`, which
    /// made them cache-bound with a thousand agents.
    crowd_view: Vec<(DVec2, bool)>,
    /// The longest move of an agent in the step under way, m: how far an agent may be from
    /// where `agent_grid` binned it (for [`AgentGrid::nearest_squared`]'s cell bounds).
    step_drift_m: f64,
    time: f64,
    steps: u64,
    /// The earliest time another stale field may be rebuilt (see [`FIELD_REBUILD_INTERVAL_S`]).
    next_field_rebuild_s: f64,
    near_buffer: Vec<usize>,
    path_buffer: Vec<DVec2>,
    /// When set, the paper's baseline chooses the intervals instead of planner + policy.
    pure_rl: Option<Arc<PureRlPlanner>>,
}

/// How far around an agent the every-step contact check looks, m (the minimum clearance
/// metric is only exact below this).
const CLEARANCE_RANGE_M: f64 = 2.0;

impl World {
    /// Builds the world; `planner` is cloned for every agent (each keeps its own hysteresis).
    pub fn new(
        scene: Scene,
        character: Arc<Character>,
        planner: &FuzzyPlanner,
        settings: SimSettings,
    ) -> crate::Result<World> {
        scene.validate()?;
        let obstacles = scene
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| o.shape().map_err(|e| e.context(format!("scene.obstacles[{i}]"))))
            .collect::<crate::Result<Vec<_>>>()?;
        let grid = SpatialGrid::new(&obstacles, 2.0);
        let mut perception_settings = PerceptionSettings {
            agent_radius: settings.agent_radius_m,
            ..PerceptionSettings::default()
        };
        if let Some(p) = &scene.planner {
            if let Some(r) = p.sector_half_angle_deg {
                perception_settings.sector_half_angle_deg = r;
            }
            if let Some(r) = p.sensing_range {
                perception_settings.sensing_range = r;
            }
            if let Some(r) = p.agent_radius {
                perception_settings.agent_radius = r;
            }
        }
        let mut settings = settings;
        settings.agent_radius_m = perception_settings.agent_radius;
        let count = 1 + scene.agents.len();
        if settings.guidance == Guidance::Field && count > settings.field_max_agents {
            if count <= settings.crowd_field_max_agents {
                settings.field.cell_m = settings.field.cell_m.max(settings.crowd_field_cell_m);
                settings.field_max_agents = settings.crowd_field_max_agents;
            } else {
                settings.guidance = Guidance::Direct;
            }
        }
        let mut starts = vec![(
            DVec2::from(scene.agent.position),
            scene.agent.heading_deg,
            DVec2::from(scene.goal),
        )];
        starts.extend(
            scene
                .agents
                .iter()
                .map(|a| (DVec2::from(a.position), a.heading_deg, DVec2::from(a.goal))),
        );
        let agents = starts
            .into_iter()
            .map(|(position, heading_deg, goal)| {
                let mut planner = planner.clone();
                planner.config.obstacle_distance_scale = settings.obstacle_distance_scale;
                if settings.guidance == Guidance::Field {
                    // The field has no pockets to escape from, and the escape's progress
                    // monitor would watch the aim point, which moves ahead with the agent.
                    planner.config.disable_escape = true;
                }
                planner.reset();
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
                    trajectory: Vec::new(),
                    decisions: Vec::new(),
                    last_decision: None,
                }
            })
            .collect();
        let mut world = World {
            scene,
            character,
            settings,
            perception_settings,
            obstacles,
            grid,
            agents,
            agent_grid: AgentGrid::default(),
            crowd_view: Vec::new(),
            step_drift_m: 0.0,
            time: 0.0,
            steps: 0,
            next_field_rebuild_s: 0.0,
            near_buffer: Vec::new(),
            path_buffer: Vec::new(),
            pure_rl: None,
        };
        world.crowd_view = (0..world.agents.len()).map(|i| world.crowd_entry(i)).collect();
        for i in 0..world.agents.len() {
            world.plan_route(i);
        }
        world.record_trajectories();
        Ok(world)
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn character(&self) -> &Character {
        &self.character
    }

    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }

    pub fn obstacles(&self) -> &[Shape] {
        &self.obstacles
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Whether the nearest thing to agent `i` is another agent rather than an obstacle: what a
    /// collision was with, for reports (all pairs: not for every step).
    pub fn nearest_is_agent(&self, i: usize) -> bool {
        let Some(a) = self.agents.get(i) else {
            return false;
        };
        let r = self.perception_settings.agent_radius;
        let to_obstacle = self
            .obstacles
            .iter()
            .map(|o| o.signed_distance(a.position) - r)
            .fold(f64::INFINITY, f64::min);
        let to_agent = (self.agents.iter().enumerate())
            .filter(|&(k, _)| k != i)
            .map(|(_, b)| (b.position - a.position).length() - 2.0 * r)
            .fold(f64::INFINITY, f64::min);
        to_agent < to_obstacle
    }

    /// Whether every agent has an outcome.
    pub fn finished(&self) -> bool {
        self.agents.iter().all(|a| a.outcome.is_some())
    }

    /// Moves agent `i`'s goal; a finished agent sets off again.
    pub fn set_goal(&mut self, i: usize, goal: [f64; 2]) {
        if let Some(a) = self.agents.get_mut(i) {
            if !(goal[0].is_finite() && goal[1].is_finite()) {
                return;
            }
            a.goal = DVec2::from(goal);
            if a.outcome == Some(Outcome::Reached)
                || a.outcome == Some(Outcome::Stuck)
                || a.outcome == Some(Outcome::Timeout)
            {
                a.outcome = None;
            }
            a.best_goal_distance = f64::INFINITY;
            a.last_progress_time = self.time;
            if i == 0 {
                self.scene.goal = goal;
            }
            self.crowd_view[i] = self.crowd_entry(i);
            self.plan_route(i);
        }
    }

    fn crowd_entry(&self, i: usize) -> (DVec2, bool) {
        let a = &self.agents[i];
        (a.position, a.outcome == Some(Outcome::Reached))
    }

    /// Puts agent `i` down afresh at `position` facing `heading_deg` with a new goal, whatever
    /// its outcome (the crowd benchmark's way to keep a collided agent walking): it restarts
    /// its walk from the start interval, keeping its metrics. Non-finite input is ignored.
    pub fn respawn(&mut self, i: usize, position: [f64; 2], heading_deg: f64, goal: [f64; 2]) {
        let finite = position.iter().chain(goal.iter()).all(|v| v.is_finite()) && heading_deg.is_finite();
        let (Some(a), true) = (self.agents.get_mut(i), finite) else {
            return;
        };
        a.position = DVec2::from(position);
        a.heading = wrap_pi(heading_deg.to_radians());
        a.player = AnimationPlayer::new(self.character.start_interval(), self.character.db.transition_time);
        a.planner.reset();
        a.outcome = None;
        a.feet = FootSkate::default();
        a.last_decision = None;
        a.command = Command::default();
        self.set_goal(i, goal);
    }

    /// Agent `i`'s route to its goal, planned anew from where it stands, after its goal moved.
    fn plan_route(&mut self, i: usize) {
        self.plan_route_after(i, false);
    }

    /// As [`Self::plan_route`]; when only the obstacles moved (`obstacles_moved`), the fields
    /// the agent has are kept as stale ones rather than dropped.
    fn plan_route_after(&mut self, i: usize, obstacles_moved: bool) {
        let radius = self.perception_settings.agent_radius;
        let a = &mut self.agents[i];
        a.route = match self.settings.guidance {
            Guidance::Route => Route::plan(a.position, a.goal, &self.obstacles, radius),
            Guidance::Direct | Guidance::Field => Route::default(),
        };
        // The field is built when the agent next decides, not here: a goal or an obstacle
        // dragged in the page changes many times between two decisions, and a crowd's
        // fields are then built one agent at a time, as each reaches a foot plant. After an
        // obstacle moved, the old fields guide on until the agent's turn to rebuild comes:
        // every agent of a crowd rebuilding at its next decision, for every move of a drag,
        // tripled the page's frame time (docs/walk.md, section 8). The look-ahead keeps clear
        // of the obstacles as they are; the field only says which way on.
        if obstacles_moved && (a.field.is_some() || a.progress_field.is_some()) {
            a.fields_stale = true;
        } else {
            a.field = None;
            a.progress_field = None;
            a.fields_stale = false;
        }
    }

    /// Drops agent `i`'s stale fields when its turn has come: at most one agent's every
    /// [`FIELD_REBUILD_INTERVAL_S`], so a drag costs the page a field now and then, whatever
    /// the crowd.
    fn refresh_stale_fields(&mut self, i: usize) {
        if self.agents[i].fields_stale && self.time >= self.next_field_rebuild_s {
            let a = &mut self.agents[i];
            a.field = None;
            a.progress_field = None;
            a.fields_stale = false;
            self.next_field_rebuild_s = self.time + FIELD_REBUILD_INTERVAL_S;
        }
    }

    /// How far agent `i` still has to walk, for the stuck monitor: along the obstacles (the
    /// walking distance of its progress field, built when first asked after a goal or
    /// obstacle change) in worlds that have fields (at most `crowd_field_max_agents`
    /// agents), the straight-line distance in larger crowds or where the field finds no way.
    fn distance_to_go(&mut self, i: usize) -> f64 {
        let straight = (self.agents[i].goal - self.agents[i].position).length();
        if self.agents.len() > self.settings.field_max_agents {
            return straight;
        }
        self.refresh_stale_fields(i);
        let radius = self.perception_settings.agent_radius;
        let a = &mut self.agents[i];
        let field = a.progress_field.get_or_insert_with(|| {
            Arc::new(NavField::build(
                a.goal,
                a.position,
                &self.obstacles,
                radius,
                &NavFieldSettings {
                    comfort_m: 0.0,
                    crowding_cost: 0.0,
                    ..self.settings.field
                },
            ))
        });
        let walking = field.walking_distance(a.position);
        if walking.is_finite() {
            walking
        } else {
            straight
        }
    }

    /// Agent `i`'s navigation field, built now if its goal or the obstacles changed since.
    fn field(&mut self, i: usize) -> Option<Arc<NavField>> {
        if self.settings.guidance != Guidance::Field || self.pure_rl.is_some() {
            return None;
        }
        self.refresh_stale_fields(i);
        let radius = self.perception_settings.agent_radius;
        let a = &mut self.agents[i];
        let field = a.field.get_or_insert_with(|| {
            let roomy = NavField::build(a.goal, a.position, &self.obstacles, radius, &self.settings.field);
            if roomy.reaches(a.position) || self.settings.field.min_clearance_m <= 0.0 {
                return Arc::new(roomy);
            }
            // Only tight gaps lead there: a field through them, the controller may yet pass.
            let tight = NavFieldSettings {
                min_clearance_m: 0.0,
                ..self.settings.field
            };
            Arc::new(NavField::build(
                a.goal,
                a.position,
                &self.obstacles,
                radius,
                &tight,
            ))
        });
        Some(Arc::clone(field))
    }

    /// The corners agent `i` is steering along (empty when it aims at the goal directly).
    pub fn route(&self, i: usize) -> &[DVec2] {
        self.agents.get(i).map_or(&[], |a| a.route.corners())
    }

    /// Lets the pure-RL baseline choose every agent's intervals from now on (the paper's
    /// comparison): its own state of goal and nearby obstacles instead of the fuzzy command.
    pub fn use_pure_rl(&mut self, planner: Arc<PureRlPlanner>) {
        self.pure_rl = Some(planner);
    }

    /// Replaces the static obstacles while the agents keep walking (the page's editor).
    pub fn set_obstacles(&mut self, obstacles: Vec<crate::scene::document::Obstacle>) -> crate::Result<()> {
        let mut scene = self.scene.clone();
        scene.obstacles = obstacles;
        scene.validate()?;
        let shapes = scene
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| o.shape().map_err(|e| e.context(format!("scene.obstacles[{i}]"))))
            .collect::<crate::Result<Vec<_>>>()?;
        self.grid = SpatialGrid::new(&shapes, 2.0);
        self.obstacles = shapes;
        self.scene = scene;
        let time = self.time;
        for i in 0..self.agents.len() {
            // Another layout is another chance: a stuck agent sets off again, and every agent's
            // stuck monitor starts afresh (progress is measured along the new obstacles).
            let a = &mut self.agents[i];
            if a.outcome == Some(Outcome::Stuck) || a.outcome == Some(Outcome::Timeout) {
                a.outcome = None;
            }
            a.best_goal_distance = f64::INFINITY;
            a.last_progress_time = time;
            self.plan_route_after(i, true);
        }
        Ok(())
    }

    /// Agent `i`'s measurements and what its planner and animation controller last did, as a
    /// JSON object (the page's metrics, planner and controller panels read it each frame).
    pub fn report(&self, i: usize) -> Option<String> {
        let a = self.agents.get(i)?;
        let m = &a.metrics;
        let mut w = JsonWriter::compact();
        w.begin_object();
        w.field("outcome", &a.outcome.map(Outcome::as_str));
        w.field("time_s", &self.time);
        w.field("path_length_m", &m.path_length_m);
        w.field("collisions", &m.collisions);
        w.field(
            "min_clearance_m",
            &m.min_clearance_m.is_finite().then_some(m.min_clearance_m),
        );
        w.field("transitions", &m.transitions);
        w.field("transition_cost", &m.mean_transition_cost());
        w.field("foot_skate_mm_per_frame", &m.foot_skate_mm_per_frame());
        w.key("command");
        w.begin_object();
        w.field("turn_deg", &a.command.turn_deg);
        w.field("speed_mps", &a.command.speed_mps);
        w.end_object();
        w.key("planner");
        self.write_planner_report(a, &mut w);
        w.key("playing");
        w.begin_object();
        let playing = a.player.current();
        w.field("interval", &playing.interval);
        w.field("time_s", &playing.time);
        w.field("fading", &a.player.fading().map(|f| f.interval));
        w.field("weight", &a.player.current_weight());
        w.end_object();
        w.key("decision");
        self.write_decision_report(a, &mut w);
        w.end_object();
        Some(w.finish())
    }

    /// The planner's inputs and layers at the agent's last decision.
    fn write_planner_report(&self, a: &Agent, w: &mut JsonWriter) {
        let trace = a.planner.trace();
        let engine = a.planner.engine();
        w.begin_object();
        w.key("inputs");
        w.begin_array();
        for k in 0..engine.input_count() {
            w.f64(engine.input_value(k));
        }
        w.end_array();
        w.field("goal_angle_deg", &trace.goal_angle_deg);
        w.field("obstacle_distance_m", &trace.obstacle_distance);
        w.field("obstacle_bearing_deg", &trace.obstacle_bearing_deg);
        w.field("goal_turn_deg", &trace.goal_turn_deg);
        w.field("avoid_turn_deg", &trace.avoid_turn_deg);
        w.field("mask", &trace.mask.is_finite().then_some(trace.mask));
        w.field("aim", &[a.aim.x, a.aim.y]);
        w.field("wall_following", &trace.wall_following);
        w.end_object();
    }

    /// The animation controller's last choice: the interval it left, its K neighbours with
    /// their weights (eq. 3) and Q-values, and the one chosen; `null` before the first.
    fn write_decision_report(&self, a: &Agent, w: &mut JsonWriter) {
        let Some(d) = a.last_decision else {
            w.null();
            return;
        };
        w.begin_object();
        w.field("from", &d.from);
        w.field("chosen", &d.chosen);
        w.field("speed_error_mps", &d.state.speed_error_mps);
        w.field("heading_error_deg", &d.state.heading_error_deg);
        w.key("neighbors");
        w.begin_array();
        for (k, n) in self.character.db.intervals[d.from].neighbors.iter().enumerate() {
            w.begin_object();
            w.field("id", &n.id);
            w.field("cost", &n.cost);
            w.field("weight", &n.weight);
            w.field(
                "q",
                &d.policy_state.and_then(|s| self.character.policy.q_value(s, k)),
            );
            w.end_object();
        }
        w.end_array();
        w.end_object();
    }

    /// One fixed step of every agent.
    pub fn step(&mut self) {
        let dt = self.settings.dt;
        self.agent_grid.rebuild(
            &self.crowd_view,
            2.0 * agent_reach(self.perception_settings.sensing_range),
        );
        self.step_drift_m = 0.0;
        for i in 0..self.agents.len() {
            self.step_agent(i, dt);
            let entry = self.crowd_entry(i);
            self.crowd_view[i] = entry;
            self.agent_grid.update(i, entry);
        }
        self.time += dt;
        self.steps += 1;
        if self.settings.trajectory_every > 0
            && self
                .steps
                .is_multiple_of(u64::from(self.settings.trajectory_every))
        {
            self.record_trajectories();
        }
    }

    fn record_trajectories(&mut self) {
        if self.settings.trajectory_every == 0 {
            return;
        }
        let t = self.time;
        for a in self
            .agents
            .iter_mut()
            .filter(|a| a.outcome.is_none() || a.trajectory.is_empty())
        {
            a.trajectory
                .push([t, a.position.x, a.position.y, a.heading.to_degrees()]);
        }
    }

    fn step_agent(&mut self, i: usize, dt: f64) {
        let settings = self.settings;
        if self.agents[i].outcome.is_some() {
            return;
        }

        // 1. Play: root motion from the blended intervals.
        let agent = &mut self.agents[i];
        let played = agent.player.step(&self.character.db, &self.character.tracks, dt);
        let (sin, cos) = agent.heading_sincos();
        let moved = played.root.on_ground(sin, cos);
        agent.position += moved;
        agent.heading = wrap_pi(agent.heading + played.root.yaw);
        let moved_m = moved.length();
        agent.metrics.path_length_m += moved_m;
        self.step_drift_m = self.step_drift_m.max(moved_m);

        // 2. Contact: the gap to the nearest obstacle or agent nearby (cheap: a small grid
        //    query every step; the full perception runs only when the planner decides).
        let clearance = self.clearance(i);
        let agent = &mut self.agents[i];
        agent.metrics.min_clearance_m = agent.metrics.min_clearance_m.min(clearance);
        if clearance < 0.0 {
            agent.metrics.collisions += 1;
            agent.outcome = Some(Outcome::Collision);
        }

        // 3. At the end of the interval: perceive and plan, then let the policy choose what
        //    plays next among the interval's K neighbours.
        if played.interval_ended && agent.outcome.is_none() {
            // Cloned only here (an atomic count, twice per agent-step if done every step): the
            // decision calls `&mut self` methods while it reads the character.
            let character = Arc::clone(&self.character);
            let db = &character.db;
            self.perceive(i);
            if let Some(pure) = self.pure_rl.clone() {
                let agent = &mut self.agents[i];
                let current = agent.player.current().interval;
                let next = pure.choose_next(db, current, &agent.perception, &self.obstacles);
                if let Some(n) = db.intervals[current].neighbors.iter().find(|n| n.id == next) {
                    agent.metrics.transition_cost_sum += n.cost;
                }
                agent.metrics.transitions += 1;
                agent.player.start(character.continuation(next));
                return self.finish_step(i, dt);
            }
            let agent = &mut self.agents[i];
            agent.command = agent.planner.plan(&agent.perception);
            agent.command.speed_mps = super::speed_limits::reachable_speed(
                agent.command.speed_mps,
                agent.perception.goal_distance,
                agent.perception.goal_angle_deg,
                character.max_turn_rate(),
            );
            // Slow down to arrive, and to turn onto the goal itself: with field or route
            // guidance the planner's goal angle is to a point on the way, not to the goal.
            let to_goal = agent.goal - agent.position;
            let goal_bearing =
                crate::geometry::angles::bearing_deg(agent.position, agent.heading.to_degrees(), agent.goal);
            agent.command.speed_mps =
                super::speed_limits::arrival_speed(agent.command.speed_mps, to_goal.length());
            if settings.guidance != Guidance::Direct {
                agent.command.speed_mps = super::speed_limits::reachable_speed(
                    agent.command.speed_mps,
                    to_goal.length(),
                    goal_bearing,
                    character.max_turn_rate(),
                );
            }
            let current = agent.player.current().interval;
            let interval = &db.intervals[current];
            let state = TaskState::from_command(agent.command.turn_deg, agent.command.speed_mps, interval);
            let policy_state = character.policy.nearest_state(current, state);
            let mut next = character
                .policy
                .choose_next(current, state)
                .or_else(|| interval.neighbors.first().map(|n| n.id))
                .unwrap_or(current);
            // Never into a part of the motion graph with no way back (a sprint with no
            // transition to any walk): the most valuable neighbour that keeps the way open.
            if !character.can_return(character.continuation(next)) {
                let q = |k: usize| {
                    policy_state
                        .and_then(|s| character.policy.q_value(s, k))
                        .unwrap_or(f64::NEG_INFINITY)
                };
                if let Some((_, n)) = interval
                    .neighbors
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| character.can_return(character.continuation(n.id)))
                    .max_by(|(a, _), (b, _)| q(*a).total_cmp(&q(*b)))
                {
                    next = n.id;
                }
            }
            if settings.lookahead_depth > 0 {
                next = self.keep_clear(i, current, next, state);
            }
            let agent = &mut self.agents[i];
            agent.last_decision = Some(Decision {
                from: current,
                state,
                policy_state,
                chosen: next,
            });
            if settings.trajectory_every > 0 {
                let n = &db.intervals[next];
                agent.decisions.push([
                    self.time,
                    agent.position.x,
                    agent.position.y,
                    agent.heading.to_degrees(),
                    agent.command.turn_deg,
                    agent.command.speed_mps,
                    next as f64,
                    n.speed,
                    n.turn_rate,
                ]);
            }
            if let Some(n) = interval.neighbors.iter().find(|n| n.id == next) {
                agent.metrics.transition_cost_sum += n.cost;
            }
            agent.metrics.transitions += 1;
            agent.player.start(character.continuation(next));
        }
        self.finish_step(i, dt);
    }

    /// Steps 4 and 5 of [`Self::step_agent`]: foot-skate and the outcome.
    fn finish_step(&mut self, i: usize, dt: f64) {
        let settings = self.settings;
        let character = &*self.character;
        let agent = &mut self.agents[i];

        // 4. Feet: how far a planted foot slid this step.
        if settings.measure_feet {
            let heading_sincos = agent.heading_sincos();
            agent.feet.step(
                character,
                &agent.player,
                agent.position,
                heading_sincos,
                &mut agent.metrics,
            );
        }

        // 5. Outcome.
        let d = (agent.goal - agent.position).length();
        if agent.outcome.is_none() && d <= settings.goal_radius_m {
            agent.outcome = Some(Outcome::Reached);
        }
        let to_go = self.distance_to_go(i);
        let agent = &mut self.agents[i];
        if to_go < agent.best_goal_distance - settings.stuck_progress_m {
            agent.best_goal_distance = to_go;
            agent.last_progress_time = self.time;
        }
        if agent.outcome.is_none() && self.time - agent.last_progress_time > settings.stuck_after_s {
            agent.outcome = Some(Outcome::Stuck);
        }
        if agent.outcome.is_none() && self.time + dt >= settings.time_limit_s {
            agent.outcome = Some(Outcome::Timeout);
        }
        if agent.outcome.is_some() && settings.trajectory_every > 0 {
            agent.trajectory.push([
                self.time + dt,
                agent.position.x,
                agent.position.y,
                agent.heading.to_degrees(),
            ]);
        }
    }

    /// The policy's choice `preferred` among the neighbours of `ended` if the look-ahead finds
    /// that it keeps agent `i` clear. Else, or when the agent has made no progress for
    /// [`SimSettings::progress_after_s`], the neighbour whose clear sequence ends nearest the
    /// goal along its navigation field (without a field: the clear neighbour nearest the
    /// command, `state`), asking less clearance ([`RELAXED_MARGINS_M`]) before giving up;
    /// else, with every way blocked, the one whose own step keeps the most clearance.
    fn keep_clear(&mut self, i: usize, ended: usize, preferred: usize, state: TaskState) -> usize {
        let character = Arc::clone(&self.character);
        let look = character.lookahead();
        let settings = self.settings;
        let depth = settings.lookahead_depth;
        let radius = self.perception_settings.agent_radius;
        let agent = &self.agents[i];
        let from = GroundPose {
            position: agent.position,
            heading: agent.heading,
        };
        let reach = look.reach_m(depth) + settings.lookahead_margins.moving_m;
        // Everything the sequences could touch, gathered once: a few obstacles and agents
        // (those that can walk into reach within the prediction, below).
        let mut near = std::mem::take(&mut self.near_buffer);
        self.grid.query_circle(from.position, reach + radius, &mut near);
        let mut others: Vec<(DVec2, DVec2)> = Vec::new();
        if self.agents.len() > 1 {
            let agents = &self.agents;
            let db = &character.db;
            // Within reach of the sequences, with room for the agent's own size and margin: an
            // agent whose predicted track never comes that near cannot touch them.
            let touch = reach + 2.0 * radius + AGENT_MARGIN_M;
            let gather = touch + look.top_speed_mps() * AGENT_PREDICTION_S;
            self.agent_grid.for_each_near(from.position, gather, |j| {
                let other = &agents[j];
                if j == i || other.outcome == Some(Outcome::Reached) {
                    return;
                }
                let velocity = predicted_velocity(other, db);
                let track_end = other.position + velocity * AGENT_PREDICTION_S;
                if (nearest_on_segment(other.position, track_end, from.position) - from.position).length()
                    <= touch
                {
                    others.push((other.position, velocity));
                }
            });
        }
        let obstacles = &self.obstacles;
        // Other agents where they will be `t` s from now if they keep walking as they walk
        // now (at most [`AGENT_PREDICTION_S`] ahead): two agents walking into each other's
        // path then both see it coming, where agents seen standing still walked into each
        // other (docs/walk.md, section 8).
        let clearance = |p: DVec2, t: f64| {
            let mut best = f64::INFINITY;
            for &k in near.iter() {
                best = best.min(obstacles[k].signed_distance(p) - radius);
            }
            let ahead = t.min(AGENT_PREDICTION_S);
            // The least squared distance, then one square root: the same value to the bit
            // (sqrt and the subtraction are monotonic), without a root per agent per sample.
            let mut nearest_squared = f64::INFINITY;
            for (o, v) in &others {
                let d = (*o + *v * ahead - p).length_squared();
                nearest_squared = if d < nearest_squared { d } else { nearest_squared };
            }
            best.min(nearest_squared.sqrt() - 2.0 * radius - AGENT_MARGIN_M)
        };
        // Already closer than the margin (the cross-fade bends the path a little): ask only
        // that it gets no closer, else every way out looks blocked.
        let margin = settings
            .lookahead_margins
            .at_most((clearance(from.position, 0.0) - 0.01).max(0.0));
        let keeps = |id: usize, margin: Margins| {
            look.keeps_clear(
                ended,
                character.continuation(id),
                from,
                0.0,
                depth,
                margin,
                &clearance,
            )
        };
        // The goal within a few steps: the way that reaches it soonest (the policy's if it is
        // among the soonest). Without this a character circles a goal it passes within a
        // metre of, its slow turns being too wide and a stop not among their neighbours.
        let goal = agent.goal;
        let goal_radius = settings.goal_radius_m * GOAL_APPROACH_FRACTION;
        let arrival = if from.position.distance(goal) <= reach + goal_radius {
            let soonest = |id: usize| {
                look.intervals_to_reach(
                    ended,
                    character.continuation(id),
                    from,
                    0.0,
                    depth,
                    super::lookahead::GoalDisk {
                        center: goal,
                        radius: goal_radius,
                    },
                    margin,
                    &clearance,
                )
            };
            let preferred_arrival = soonest(preferred);
            let best = character.db.intervals[ended]
                .neighbors
                .iter()
                .filter(|n| character.can_return(character.continuation(n.id)))
                .filter_map(|n| soonest(n.id).map(|t| (t, n.id)))
                .min_by_key(|&(t, _)| t);
            match (preferred_arrival, best) {
                (Some(p), Some((b, _))) if p <= b => Some(preferred),
                (_, Some((_, id))) => Some(id),
                _ => None,
            }
        } else {
            None
        };
        let field = self.agents[i].field.clone();
        let dithering =
            field.is_some() && self.time - self.agents[i].last_progress_time > settings.progress_after_s;
        let open = near.is_empty() && others.is_empty();
        let choice = if let Some(id) = arrival {
            id
        } else if !dithering && (open || keeps(preferred, margin)) {
            preferred
        } else {
            let db = &character.db;
            // The neighbours that keep the way back open, the policy's choice first, then
            // nearest the command. (Not by the policy's Q-values: near its best action they
            // rank the others poorly, turning on the spot to the left, then to the right, for
            // ever. The task error after the step says which follows the command best.)
            let scales = character.policy.task_scales();
            let error = |id: usize| {
                let next = &db.intervals[character.continuation(id)];
                state.after(&db.intervals[ended], next).task_error(scales)
            };
            let mut candidates: Vec<(usize, usize)> = db.intervals[ended]
                .neighbors
                .iter()
                .enumerate()
                .filter(|(_, n)| n.id != preferred && character.can_return(character.continuation(n.id)))
                .map(|(k, n)| (k, n.id))
                .collect();
            // The database's nearest-first order breaks ties.
            candidates.sort_by(|a, b| error(a.1).total_cmp(&error(b.1)).then(a.0.cmp(&b.0)));
            let candidates: Vec<usize> = std::iter::once(preferred)
                .chain(candidates.into_iter().map(|(_, id)| id))
                .collect();
            let choose = |margin: Margins| -> Option<usize> {
                match &field {
                    // Progress: where each clear sequence ends, scored by the field's walking
                    // distance from a point just ahead of the end pose, so that of two ends
                    // side by side the one facing the way on is better (a turn on the spot
                    // towards the way out is progress; a creep towards a wall is not).
                    Some(f) => {
                        let ahead = |p: GroundPose| {
                            let (sin, cos) = libm::sincos(p.heading);
                            f.walking_distance(p.position + DVec2::new(cos, sin) * PROGRESS_NOSE_M)
                        };
                        candidates
                            .iter()
                            .filter_map(|&id| {
                                look.best_end(
                                    ended,
                                    character.continuation(id),
                                    from,
                                    0.0,
                                    if dithering {
                                        settings.progress_depth.max(depth)
                                    } else {
                                        depth
                                    },
                                    margin,
                                    &clearance,
                                    &ahead,
                                )
                                .map(|s| (s, id))
                            })
                            .fold(None, |best: Option<(f64, usize)>, c| match best {
                                Some(b) if b.0 <= c.0 => Some(b),
                                _ => Some(c),
                            })
                            .map(|(_, id)| id)
                    }
                    None => candidates[1..].iter().copied().find(|&id| keeps(id, margin)),
                }
            };
            std::iter::once(margin)
                .chain(RELAXED_MARGINS_M.iter().map(|&m| margin.at_most(m)))
                .find_map(choose)
                .unwrap_or_else(|| {
                    candidates
                        .iter()
                        .map(|&id| {
                            (
                                look.walk(ended, character.continuation(id), from, 0.0, &clearance)
                                    .0,
                                id,
                            )
                        })
                        .fold((f64::NEG_INFINITY, preferred), |best, c| {
                            if c.0 > best.0 {
                                c
                            } else {
                                best
                            }
                        })
                        .1
                })
        };
        self.near_buffer = near;
        choice
    }

    /// The gap between agent `i`'s disk and the nearest obstacle or other walking agent within
    /// [`CLEARANCE_RANGE_M`] (infinite when none is that close); negative when they overlap.
    fn clearance(&mut self, i: usize) -> f64 {
        let p = self.agents[i].position;
        let radius = self.perception_settings.agent_radius;
        let mut best = f64::INFINITY;
        let mut near = std::mem::take(&mut self.near_buffer);
        self.grid.query_circle(p, CLEARANCE_RANGE_M + radius, &mut near);
        for &k in &near {
            best = best.min(self.obstacles[k].signed_distance(p) - radius);
        }
        self.near_buffer = near;
        if self.agents.len() > 1 {
            let nearest_squared =
                self.agent_grid
                    .nearest_squared(p, CLEARANCE_RANGE_M + 2.0 * radius, self.step_drift_m, i);
            // One square root instead of one per neighbour: sqrt and the subtraction are
            // monotonic (correctly rounded), so this is the least `length() - 2r` to the bit.
            best = best.min(nearest_squared.sqrt() - 2.0 * radius);
        }
        best
    }

    /// Fills agent `i`'s perception: the static obstacles through their grid, then the other
    /// agents (disks of the agent radius) as moving obstacles.
    fn perceive(&mut self, i: usize) {
        if self.settings.guidance == Guidance::Route {
            let radius = self.perception_settings.agent_radius;
            if !self.agents[i]
                .route
                .is_in_sight(self.agents[i].position, &self.obstacles, radius)
            {
                // Pushed off the route (avoiding, or by other agents): a new one from here.
                self.plan_route(i);
            }
        }
        let radius = self.perception_settings.agent_radius;
        let field = self.field(i);
        // The pure-RL baseline's state holds the goal itself, as in the paper: no guidance.
        let guidance = if self.pure_rl.is_some() {
            Guidance::Direct
        } else {
            self.settings.guidance
        };
        let viewer = {
            let a = &mut self.agents[i];
            let aim = match guidance {
                Guidance::Route => a.route.target(a.position, a.goal, &self.obstacles, radius),
                Guidance::Field => field
                    .as_deref()
                    .and_then(|f| {
                        super::field_aim::field_aim(
                            f,
                            a.position,
                            &self.obstacles,
                            radius,
                            &mut self.path_buffer,
                        )
                    })
                    .unwrap_or(a.goal),
                Guidance::Direct => a.goal,
            };
            a.aim = aim;
            Viewer {
                position: a.position,
                heading_deg: a.heading.to_degrees(),
                goal: aim,
                skip: None,
            }
        };
        let mut settings = self.perception_settings;
        settings.agent_radius += self.settings.planning_margin_m;
        let mut perception = std::mem::take(&mut self.agents[i].perception);
        perceive_into(
            &viewer,
            &self.obstacles,
            Some(&self.grid),
            &settings,
            &mut perception,
        );
        if self.agents.len() > 1 {
            let radius = settings.agent_radius;
            let reach = agent_reach(settings.sensing_range);
            let crowd = &self.crowd_view;
            let base = self.obstacles.len();
            self.agent_grid.for_each_near(viewer.position, reach, |j| {
                let (other, reached) = crowd[j];
                if j == i || reached {
                    return;
                }
                let to = other - viewer.position;
                let centre_distance = to.length();
                if centre_distance > reach + radius || centre_distance <= 1e-9 {
                    return;
                }
                let point = viewer.position + to * ((centre_distance - radius) / centre_distance);
                let distance = centre_distance - radius;
                let sighting = Sighting {
                    index: base + j,
                    point,
                    distance,
                    clearance: distance - radius,
                    bearing_deg: crate::geometry::angles::bearing_deg(
                        viewer.position,
                        viewer.heading_deg,
                        point,
                    ),
                };
                if perception
                    .nearest
                    .is_none_or(|n| sighting.clearance < n.clearance)
                {
                    perception.nearest = Some(sighting);
                }
                if sighting.bearing_deg.abs() <= settings.sector_half_angle_deg
                    && perception
                        .nearest_in_sector
                        .is_none_or(|n| sighting.clearance < n.clearance)
                {
                    perception.nearest_in_sector = Some(sighting);
                }
            });
        }
        self.agents[i].perception = perception;
    }

    /// The pose of agent `i` for drawing: writes the hips offset (root frame: x left, y up,
    /// z forward) into `hips` and every joint's local rotation into `rotations` (slot 0: the
    /// hips relative to the root frame).
    pub fn pose(&self, i: usize, hips: &mut Vec3, rotations: &mut [Quat]) -> bool {
        let Some(a) = self.agents.get(i) else { return false };
        if rotations.len() < self.character.joint_count() {
            return false;
        }
        *hips = a
            .player
            .pose(&self.character.db, &self.character.tracks, rotations);
        true
    }
}

/// After obstacles moved, stale fields are rebuilt one agent at a time, at most one every this
/// many seconds (every third step).
const FIELD_REBUILD_INTERVAL_S: f64 = 0.05;

/// How far ahead the look-ahead extrapolates another agent's walk, s: about two steps (beyond
/// that it will have chosen again, and a straight line is a guess).
const AGENT_PREDICTION_S: f64 = 1.0;

/// Room the look-ahead keeps from other agents beyond its margins, m: their predicted place
/// is a guess (they choose again at every foot plant).
const AGENT_MARGIN_M: f64 = 0.1;

/// Where agent `a` is heading and how fast, m/s: its playing interval's speed along its
/// heading (nothing when it has stopped for good).
fn predicted_velocity(a: &Agent, db: &crate::motion::database::MotionDb) -> DVec2 {
    if a.outcome.is_some() {
        return DVec2::ZERO;
    }
    let speed = db
        .intervals
        .get(a.player.current().interval)
        .map_or(0.0, |it| it.speed);
    a.facing() * speed
}

/// How far an agent looks for other agents, m: its sensing range, but at most 3 m (others
/// farther off will have moved by the time they matter) and at least 0.5 m.
fn agent_reach(sensing_range: f64) -> f64 {
    if sensing_range.is_finite() {
        sensing_range.clamp(0.5, 3.0)
    } else {
        3.0
    }
}

/// The look-ahead aims to bring the root this far inside the goal radius (the cross-fade
/// bends the real path by a few centimetres).
const GOAL_APPROACH_FRACTION: f64 = 0.8;
/// The lesser margins the look-ahead asks, in turn, when no neighbour keeps the full ones: a
/// way out a few centimetres closer to an obstacle beats walking into it, m.
const RELAXED_MARGINS_M: [f64; 2] = [0.05, 0.0];
/// How far ahead of a sequence's end pose its progress is read from the field, m.
const PROGRESS_NOSE_M: f64 = 0.3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_character;
    use stride_test::stride_test;

    fn walk(scene: &str, character: &Arc<Character>) -> World {
        let scene = Scene::from_json(scene).unwrap();
        let mut world = World::new(
            scene,
            Arc::clone(character),
            &FuzzyPlanner::default(),
            SimSettings::default(),
        )
        .unwrap();
        while !world.finished() {
            world.step();
        }
        world
    }

    #[stride_test]
    fn walks_to_a_goal_in_the_open_and_the_same_scene_gives_the_same_walk() {
        let character = default_character();
        let scene = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[10,2]}"#;
        let a = walk(scene, &character);
        let agent = &a.agents()[0];
        assert_eq!(
            agent.outcome(),
            Some(Outcome::Reached),
            "ended at {:?}",
            agent.position
        );
        assert!(agent.metrics.transitions > 5);
        assert!(agent.metrics.foot_skate_mm_per_frame().is_finite());
        let b = walk(scene, &character);
        assert_eq!(
            agent.trajectory,
            b.agents()[0].trajectory,
            "same scene, same walk, bit for bit"
        );
    }

    #[stride_test]
    fn a_wall_across_the_way_is_a_collision_or_a_detour_never_a_pass_through() {
        let character = default_character();
        let scene = r#"{"version":1,"agent":{"position":[0,0]},"goal":[8,0],
            "obstacles":[{"shape":"box","center":[4,0],"size":[0.4,12]}]}"#;
        let world = walk(scene, &character);
        let agent = &world.agents()[0];
        // The wall is 12 m long: either the walk ends against it or goes round it.
        let crossed_inside = agent
            .trajectory
            .iter()
            .any(|p| (p[1] - 4.0).abs() < 0.2 && p[2].abs() < 6.0);
        assert!(
            !crossed_inside || agent.outcome() == Some(Outcome::Collision),
            "{:?}",
            agent.outcome()
        );
        assert!(agent.metrics.min_clearance_m < 2.0);
    }

    /// How agent 0 of `scene` ends with `settings` (no trajectory, no feet: only the outcome).
    fn outcome_of(scene: &Scene, character: &Arc<Character>, settings: SimSettings) -> Option<Outcome> {
        let settings = SimSettings {
            trajectory_every: 0,
            measure_feet: false,
            ..settings
        };
        let mut world = World::new(
            scene.clone(),
            Arc::clone(character),
            &FuzzyPlanner::default(),
            settings,
        )
        .unwrap();
        while !world.finished() {
            world.step();
        }
        world.agents()[0].outcome()
    }

    #[stride_test]
    fn the_look_ahead_turns_a_collision_into_a_walk_to_the_goal() {
        // Sparse layout 3: without looking ahead the character walks into an obstacle; with it,
        // the same planner and policy reach the goal.
        let character = default_character();
        let scene = crate::scene::generator::generate(crate::scene::generator::Density::Sparse, 3);
        let run = |lookahead_depth: u32| {
            let settings = SimSettings {
                lookahead_depth,
                ..SimSettings::default()
            };
            outcome_of(&scene, &character, settings)
        };
        assert_eq!(run(0), Some(Outcome::Collision));
        assert_eq!(run(3), Some(Outcome::Reached));
    }

    #[stride_test]
    fn the_navigation_field_leads_out_of_the_pocket_the_direct_goal_angle_gets_stuck_in() {
        // Cluttered layout 13: aiming at the goal itself, avoidance pushes the character north
        // into a pocket and it is stuck; aiming down the field it reaches the goal.
        let character = default_character();
        let scene = crate::scene::generator::generate(crate::scene::generator::Density::Cluttered, 13);
        let run = |guidance: Guidance, obstacle_distance_scale: f64| {
            let settings = SimSettings {
                guidance,
                obstacle_distance_scale,
                ..SimSettings::default()
            };
            outcome_of(&scene, &character, settings)
        };
        assert_eq!(run(Guidance::Direct, 3.0), Some(Outcome::Stuck));
        assert_eq!(run(Guidance::Field, 2.0), Some(Outcome::Reached));
    }

    #[stride_test]
    fn the_report_says_where_the_planner_aims() {
        // A wall between start and goal: the field aims round its end, within 8 m; aiming
        // directly, at the goal.
        let character = default_character();
        let scene = Scene::from_json(
            r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[10,0],
                "obstacles":[{"shape":"box","center":[4,0],"size":[0.4,6],"rotation_deg":0}]}"#,
        )
        .unwrap();
        let aim_after_first_decision = |guidance: Guidance| {
            let settings = SimSettings {
                guidance,
                ..SimSettings::default()
            };
            let mut world = World::new(
                scene.clone(),
                Arc::clone(&character),
                &FuzzyPlanner::default(),
                settings,
            )
            .unwrap();
            while world.agents()[0].metrics.transitions == 0 {
                world.step();
            }
            let report: serde_json::Value = serde_json::from_str(&world.report(0).unwrap()).unwrap();
            let aim = &report["planner"]["aim"];
            DVec2::new(aim[0].as_f64().unwrap(), aim[1].as_f64().unwrap())
        };
        let direct = aim_after_first_decision(Guidance::Direct);
        assert_eq!(direct, DVec2::new(10.0, 0.0));
        let field = aim_after_first_decision(Guidance::Field);
        assert!(field.y.abs() > 3.0 && field.length() <= 8.5, "aim {field}");
    }

    #[stride_test]
    fn after_an_obstacle_moves_a_crowd_rebuilds_its_fields_one_agent_at_a_time() {
        let character = default_character();
        let agents: Vec<String> = (0..5)
            .map(|k| format!(r#"{{"position":[{},6],"goal":[{},-6]}}"#, 2 * k, 2 * k))
            .collect();
        let scene = format!(
            r#"{{"version":1,"agent":{{"position":[0,0]}},"goal":[10,0],"obstacles":[{{"shape":"box","center":[5,0],"size":[1,1]}}],"agents":[{}]}}"#,
            agents.join(",")
        );
        let scene = Scene::from_json(&scene).unwrap();
        let mut world =
            World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
        for _ in 0..90 {
            world.step();
        }
        assert!(
            world.agents().iter().all(|a| a.field.is_some()),
            "every agent has its field"
        );
        let moved = vec![crate::scene::document::Obstacle::Box {
            center: [5.0, 1.0],
            size: [1.0, 1.0],
            rotation_deg: 0.0,
        }];
        world.set_obstacles(moved).unwrap();
        let stale = |w: &World| w.agents().iter().filter(|a| a.fields_stale).count();
        assert_eq!(stale(&world), 6);
        // One step rebuilds at most one agent's fields; a second, 1/60 s later, none.
        world.step();
        assert!(stale(&world) >= 5, "{} stale after one step", stale(&world));
        world.step();
        assert!(stale(&world) >= 5, "{} stale after two steps", stale(&world));
        // Every one is rebuilt in time (at most one every 0.05 s, and only at a decision).
        for _ in 0..120 {
            world.step();
        }
        assert_eq!(stale(&world), 0);
        // A stuck agent tries again when the obstacles change.
        world.agents[3].outcome = Some(Outcome::Stuck);
        world.set_obstacles(Vec::new()).unwrap();
        assert_eq!(world.agents()[3].outcome(), None);
    }

    #[stride_test]
    fn a_crowd_gets_coarser_fields_and_a_large_one_aims_at_its_goals_directly() {
        let character = default_character();
        let world_of = |extra: usize| {
            let agents: Vec<String> = (0..extra)
                .map(|k| {
                    format!(
                        r#"{{"position":[{},{}],"goal":[{},-5]}}"#,
                        k % 40,
                        5 + k / 40,
                        k % 40
                    )
                })
                .collect();
            let scene = format!(
                r#"{{"version":1,"agent":{{"position":[0,0]}},"goal":[10,0],"agents":[{}]}}"#,
                agents.join(",")
            );
            let scene = Scene::from_json(&scene).unwrap();
            World::new(
                scene,
                Arc::clone(&character),
                &FuzzyPlanner::default(),
                SimSettings::default(),
            )
            .unwrap()
        };
        let defaults = SimSettings::default();
        let small = world_of(defaults.field_max_agents - 1);
        assert_eq!(small.settings().guidance, Guidance::Field);
        assert_eq!(small.settings().field.cell_m, defaults.field.cell_m);
        let crowd = world_of(defaults.field_max_agents);
        assert_eq!(crowd.agents().len(), defaults.field_max_agents + 1);
        assert_eq!(crowd.settings().guidance, Guidance::Field);
        assert_eq!(crowd.settings().field.cell_m, defaults.crowd_field_cell_m);
        let large = world_of(defaults.crowd_field_max_agents);
        assert_eq!(large.agents().len(), defaults.crowd_field_max_agents + 1);
        assert_eq!(large.settings().guidance, Guidance::Direct);
    }

    #[stride_test]
    fn crowd_agents_see_each_other_and_bad_edits_are_refused() {
        let character = default_character();
        let scene = Scene::from_json(
            r#"{"version":1,"agent":{"position":[0,0]},"goal":[10,0],
                "agents":[{"position":[10,0.1],"heading_deg":180,"goal":[0,0]}]}"#,
        )
        .unwrap();
        let mut world =
            World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
        for _ in 0..60 {
            world.step();
        }
        assert_eq!(world.agents().len(), 2);
        assert!(world.agents().iter().all(|a| a.metrics.min_clearance_m < 10.0));
        let err = world
            .set_obstacles(vec![crate::scene::document::Obstacle::Cylinder {
                center: [1.0, 1.0],
                radius: -1.0,
            }])
            .unwrap_err();
        assert!(err.message().contains("obstacles[0].radius"), "{err}");
        let mut hips = Vec3::ZERO;
        let mut rotations = vec![Quat::IDENTITY; world.character().joint_count()];
        assert!(world.pose(0, &mut hips, &mut rotations));
        assert!(hips.y > 0.5 && hips.y < 1.3, "hips height {}", hips.y);
        assert!(rotations.iter().all(|q| (q.length() - 1.0).abs() < 1e-3));
    }

    #[stride_test]
    fn the_pure_rl_baseline_drives_the_same_character() {
        use crate::planner::pure_rl::{planner::PureRlPlanner, PureRlConfig};
        use crate::scene::generator::Density;
        let character = default_character();
        let pure =
            PureRlPlanner::untrained(&character.db, Density::Sparse, &PureRlConfig::default()).unwrap();
        let scene = Scene::from_json(r#"{"version":1,"agent":{"position":[0,0]},"goal":[6,0]}"#).unwrap();
        let mut world =
            World::new(scene, character, &FuzzyPlanner::default(), SimSettings::default()).unwrap();
        world.use_pure_rl(Arc::new(pure));
        while !world.finished() {
            world.step();
        }
        let agent = &world.agents()[0];
        assert!(agent.metrics.transitions > 2, "{:?}", agent.metrics);
        assert!(agent.outcome().is_some());
        assert!(agent.position.is_finite());
    }

    #[stride_test]
    fn dead_ends_of_the_motion_graph_are_known() {
        let character = default_character();
        let db = &character.db;
        assert!(character.can_return(character.start_interval()));
        // One neighbour per clip links every interval back to the walk in the default database.
        let dead: Vec<usize> = (0..db.intervals.len())
            .filter(|&i| !character.can_return(i))
            .collect();
        assert!(dead.is_empty(), "dead ends {dead:?}");
        // The paper's plain K nearest left the sprints linked only to sprints: make that graph
        // again and the sprints, and only they, are found to be a dead end.
        let mut closed = db.clone();
        let sprints: Vec<usize> = closed
            .intervals
            .iter()
            .filter(|it| closed.clips[it.clip].name.starts_with("sprint"))
            .map(|it| it.id)
            .collect();
        assert!(sprints.len() > 2);
        for &id in &sprints {
            let others: Vec<usize> = sprints.iter().copied().filter(|&s| s != id).collect();
            for (n, target) in closed.intervals[id]
                .neighbors
                .iter_mut()
                .zip(others.iter().cycle())
            {
                n.id = *target;
            }
        }
        let closed = Character::new(closed, character.policy.clone()).expect("character");
        let dead: Vec<usize> = (0..db.intervals.len())
            .filter(|&i| !closed.can_return(i))
            .collect();
        assert_eq!(dead, sprints);
    }

    // Native only: two long walks through a cluttered layout take more than the browser test
    // runner's 30 s per test in a debug WebAssembly build (the golden tests hold the two
    // targets to the same walk).
    #[cfg(not(target_family = "wasm"))]
    #[test]
    fn after_a_while_without_progress_the_controller_walks_down_the_field() {
        // Cluttered layout 16: following the command alone, the character ends facing a
        // cylinder it cannot get round and is stuck; choosing by the field once it has made
        // no progress for 3 s, it gets out and reaches the goal.
        let character = default_character();
        let scene = crate::scene::generator::generate(crate::scene::generator::Density::Cluttered, 16);
        let run = |progress_after_s: f64| {
            let settings = SimSettings {
                progress_after_s,
                ..SimSettings::default()
            };
            outcome_of(&scene, &character, settings)
        };
        assert_eq!(run(f64::INFINITY), Some(Outcome::Stuck));
        assert_eq!(run(3.0), Some(Outcome::Reached));
    }

    #[stride_test]
    fn the_look_ahead_predicts_the_walk_through_its_cross_fades() {
        // In the open, every interval the world plays ends where the look-ahead said it
        // would when it was chosen: the prepared paths are the simulation's own cross-faded
        // root motion, not the clips' alone.
        let character = default_character();
        let scene = Scene::from_json(
            r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[-6,9],"obstacles":[]}"#,
        )
        .unwrap();
        let mut world = World::new(
            scene,
            Arc::clone(&character),
            &FuzzyPlanner::default(),
            SimSettings::default(),
        )
        .unwrap();
        let look = character.lookahead();
        let open = |_: DVec2, _: f64| f64::INFINITY;
        let mut predicted: Option<GroundPose> = None;
        let mut checked = 0;
        let mut last = None;
        while !world.finished() && world.time() < 12.0 {
            world.step();
            let a = &world.agents()[0];
            let decision = a.last_decision();
            if decision != last {
                if let Some(p) = predicted {
                    let off = (a.position - p.position).length();
                    let turn = wrap_pi(a.heading - p.heading).abs();
                    assert!(
                        off < 1e-9 && turn < 1e-9,
                        "{off} m, {turn} rad off the prediction"
                    );
                    checked += 1;
                }
                let d = decision.expect("a decision");
                let from = GroundPose {
                    position: a.position,
                    heading: a.heading,
                };
                predicted = Some(
                    look.walk(d.from, character.continuation(d.chosen), from, 0.0, &open)
                        .1,
                );
                last = decision;
            }
        }
        assert!(checked >= 8, "{checked} intervals checked");
    }
}
