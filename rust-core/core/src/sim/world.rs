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
use super::field_cache::FieldCache;
use super::foot_lock::{turns_both_legs, FootLock};
use super::foot_skate::FootSkate;
use crate::geometry::angles::wrap_pi;
use crate::geometry::perception::PerceptionSettings;
use crate::geometry::shape::Shape;
use crate::geometry::spatial_grid::SpatialGrid;
use crate::planner::fuzzy_planner::{Command, FuzzyPlanner};
use crate::planner::pure_rl::planner::PureRlPlanner;
use crate::scene::document::Scene;
use crate::scene::outcome::Outcome;
use crate::scene::rng::Rng;
use crate::sim::perceive::agent_reach;

/// Mixed into the scene's seed for `Chooser::FuzzyRandom`'s generator, so its draws are not the
/// layout generator's.
const RANDOM_CHOOSER_LABEL: u64 = 0x5EED_C405_E000_0001;

pub use super::agent::{Agent, Decision, Reason};
pub use super::decision::Chooser;
use super::planner_choice::chooser_kind;
pub use super::scene_change::SceneChange;
pub use super::settings::{Guidance, SimSettings, STEP_S};

/// Centre to centre, m: an agent without progress with another walking agent this near is
/// waiting for it, not stuck (two disks of 0.3 m with 0.9 m between them).
pub const WAITING_RANGE_M: f64 = 1.5;

#[derive(Debug, Clone)]
pub struct World {
    pub(super) scene: Scene,
    pub(super) character: Arc<Character>,
    pub(super) settings: SimSettings,
    pub(super) perception_settings: PerceptionSettings,
    pub(super) obstacles: Vec<Shape>,
    pub(super) grid: SpatialGrid,
    pub(super) agents: Vec<Agent>,
    pub(super) agent_grid: AgentGrid,
    /// Every agent's position and whether it has reached its goal, kept equal to `agents`
    /// (refreshed after each agent's step and on every goal change): the neighbour queries of
    /// a crowd read these 24 bytes per agent instead of touching each large `Agent`, which
    /// made them cache-bound with a thousand agents.
    pub(super) crowd_view: Vec<(DVec2, bool)>,
    /// The longest move of an agent in the step under way, m: how far an agent may be from
    /// where `agent_grid` binned it (for [`AgentGrid::nearest_squared`]'s cell bounds).
    pub(super) step_drift_m: f64,
    pub(super) time: f64,
    pub(super) steps: u64,
    /// The earliest time another stale field may be rebuilt (see [`FIELD_REBUILD_INTERVAL_S`]).
    pub(super) next_field_rebuild_s: f64,
    /// The navigation fields, shared by the agents with one goal (or goal tile).
    pub(super) fields: FieldCache,
    pub(super) near_buffer: Vec<usize>,
    /// Set while an agent's first decision is made at its first step ([`World::step`]): the
    /// look-ahead then plays the choices from rest ([`super::lookahead::Lookahead::FROM_REST`]), not as the
    /// start interval's end cross-fades into them.
    pub(super) deciding_at_start: bool,
    /// Scratch for [`World::avoid_agents`]: the neighbours' disks and their ORCA lines.
    pub(super) neighbour_buffer: Vec<crate::geometry::orca::Neighbour>,
    pub(super) line_buffer: Vec<crate::geometry::orca::Line>,
    pub(super) path_buffer: Vec<DVec2>,
    /// Who chooses the next interval (`sim/decision.rs`).
    pub(super) chooser: Chooser,
    /// The generator of `Chooser::FuzzyRandom`'s draws, seeded from the scene's seed (no
    /// other chooser draws from it).
    pub(super) rng: Rng,
    /// The planner and settings the world was built with, to build it again from an edited
    /// scene ([`World::apply_scene`]).
    planner: FuzzyPlanner,
    base_settings: SimSettings,
}

impl World {
    /// Builds the world; `planner` is cloned for every agent (each keeps its own hysteresis).
    /// The scene's planner choice (`scene.planner`: Stride's walk without one, which keeps
    /// `settings`) gives the chooser and the walk's settings (`sim/planner_choice.rs`).
    pub fn new(
        scene: Scene,
        character: Arc<Character>,
        planner: &FuzzyPlanner,
        settings: SimSettings,
    ) -> crate::Result<World> {
        let chooser = scene.planner_choice().chooser();
        World::with_chooser(scene, character, planner, settings, chooser)
    }

    /// As [`World::new`] with `chooser` choosing. A chooser no scene selects (pure RL, a
    /// policy being learned) walks with `settings` as they are: the scene's planner choice is
    /// the fuzzy + RL walk's (as in `stride experiment`, whose pure-RL rows take the base).
    fn with_chooser(
        scene: Scene,
        character: Arc<Character>,
        planner: &FuzzyPlanner,
        settings: SimSettings,
        chooser: Chooser,
    ) -> crate::Result<World> {
        let template = planner.clone();
        let base_settings = settings;
        scene.validate()?;
        let settings = match chooser_kind(&chooser) {
            Some(_) => scene.planner_choice().settings(settings),
            None => settings,
        };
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
        // A field per goal up to `crowd_field_max_agents` agents (coarser beyond
        // `field_max_agents`), then fields of goal tiles (`sim/guidance.rs`).
        let tiles = settings.guidance == Guidance::Field && count > settings.crowd_field_max_agents;
        if settings.guidance == Guidance::Field && count > settings.field_max_agents && !tiles {
            settings.field.cell_m = settings.field.cell_m.max(settings.crowd_field_cell_m);
            settings.field_max_agents = settings.crowd_field_max_agents;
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
                let mut planner = agent_planner(planner, &settings);
                planner.reset();
                Agent::new(position, heading_deg, goal, planner, &character)
            })
            .collect();
        let scene_seed = scene.seed;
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
            fields: FieldCache::new(settings.field_cache_capacity, tiles),
            near_buffer: Vec::new(),
            deciding_at_start: false,
            neighbour_buffer: Vec::new(),
            line_buffer: Vec::new(),
            path_buffer: Vec::new(),
            chooser,
            rng: Rng::new(scene_seed ^ RANDOM_CHOOSER_LABEL),
            planner: template,
            base_settings,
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

    /// How many navigation fields the world has built, rebuilt, grown and dropped so far.
    pub fn field_counts(&self) -> super::field_cache::FieldCacheCounts {
        self.fields.counts()
    }

    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }

    /// For readers that take what an agent logged (`sim::closed_loop`).
    pub(super) fn agents_mut(&mut self) -> &mut [Agent] {
        &mut self.agents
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
            } else if let Some(spec) = self.scene.agents.get_mut(i - 1) {
                spec.goal = goal;
            }
            self.crowd_view[i] = self.crowd_entry(i);
            self.plan_route(i);
        }
    }

    fn crowd_entry(&self, i: usize) -> (DVec2, bool) {
        let a = &self.agents[i];
        (a.position, a.outcome == Some(Outcome::Reached))
    }

    /// Whether agent `i`, without progress for the stuck rule's time, is waiting for others
    /// rather than stuck: another agent still walking (no outcome) stands within
    /// [`WAITING_RANGE_M`] of it, so the way may open when that one moves on. Checked only when
    /// the rule would end the walk, so a crowd's step costs no more; a world with one agent is
    /// never waiting. A crowd that never unjams ends at the time limit (`Outcome::Timeout`).
    pub(super) fn waiting_for_others(&self, i: usize) -> bool {
        let p = self.agents[i].position;
        let mut waiting = false;
        self.agent_grid
            .for_each_near(p, WAITING_RANGE_M + self.step_drift_m, |j| {
                let other = &self.agents[j];
                if j != i
                    && other.outcome.is_none()
                    && (other.position - p).length_squared() <= WAITING_RANGE_M * WAITING_RANGE_M
                {
                    waiting = true;
                }
            });
        waiting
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
        a.foot_lock = FootLock::default();
        a.last_decision = None;
        a.started = false;
        a.command = Command::default();
        a.planned_at_s = f64::NAN;
        a.plan = super::plans::Plan {
            start_s: self.time,
            from: a.ground_pose(),
            previous: super::lookahead::Lookahead::FROM_REST,
            interval: self.character.start_interval(),
        };
        self.set_goal(i, goal);
    }

    /// Takes an edited scene and says what it changed ([`SceneChange`]): the one place that
    /// decides what an edit means. A scene that does not validate is refused and nothing
    /// changes.
    pub fn apply_scene(&mut self, scene: &Scene) -> crate::Result<SceneChange> {
        scene.validate()?;
        let old = &self.scene;
        let same_starts = scene.agent == old.agent
            && scene.agents.len() == old.agents.len()
            && (scene.agents.iter().zip(&old.agents))
                .all(|(a, b)| a.position == b.position && a.heading_deg == b.heading_deg);
        if !same_starts
            || scene.seed != old.seed
            || scene.version != old.version
            || scene.planner != old.planner
        {
            // The scene's chooser, unless one no scene selects walks (pure RL, a policy
            // being learned): that one walks on.
            let chooser = match chooser_kind(&self.chooser) {
                Some(_) => scene.planner_choice().chooser(),
                None => self.chooser.clone(),
            };
            *self = World::with_chooser(
                scene.clone(),
                Arc::clone(&self.character),
                &self.planner,
                self.base_settings,
                chooser,
            )?;
            return Ok(SceneChange::Restart);
        }
        let obstacles_changed = scene.obstacles != old.obstacles;
        if obstacles_changed {
            self.set_obstacles(scene.obstacles.clone())?;
        }
        // Only the goals that moved: a goal set again, even where it was, drops the agent's
        // navigation fields and restarts its stuck monitor, and the page sends the whole scene
        // at every move of an obstacle drag.
        let goals = std::iter::once(scene.goal).chain(scene.agents.iter().map(|a| a.goal));
        let mut goals_moved = false;
        for (k, goal) in goals.enumerate() {
            if self.agents.get(k).is_some_and(|a| a.goal.to_array() != goal) {
                self.set_goal(k, goal);
                goals_moved = true;
            }
        }
        Ok(if obstacles_changed {
            SceneChange::Obstacles
        } else if goals_moved {
            SceneChange::Goals
        } else {
            SceneChange::Unchanged
        })
    }

    /// Gives every agent `planner`'s engine and settings from its next decision on, without
    /// restarting the walk: each keeps where it is, what it plays and its planner's hysteresis
    /// (the dead-ahead commitment, the wall follower). The world keeps `planner` too, so a
    /// restart by [`World::apply_scene`] walks with it. The same engine again changes nothing.
    pub fn set_planner(&mut self, planner: &FuzzyPlanner) {
        let configured = agent_planner(planner, &self.settings);
        for a in &mut self.agents {
            a.planner = a.planner.with_engine_of(&configured);
        }
        self.planner = planner.clone();
    }

    /// The planner the world was built with (or last given by [`World::set_planner`]).
    pub fn planner(&self) -> &FuzzyPlanner {
        &self.planner
    }

    /// Lets the pure-RL baseline choose every agent's intervals from now on (the paper's
    /// comparison): its own state of goal and nearby obstacles instead of the fuzzy command.
    pub fn use_pure_rl(&mut self, planner: Arc<PureRlPlanner>) {
        self.use_chooser(Chooser::PureRl(planner));
    }

    /// Lets `chooser` choose every agent's intervals from now on (`sim/decision.rs`). When the
    /// scene's planner choice changes the walk's settings and `chooser` is one no scene
    /// selects (pure RL, a policy being learned) where the world's was (or the other way
    /// round), the walk starts again with the settings of the new chooser
    /// ([`World::with_chooser`]).
    pub fn use_chooser(&mut self, chooser: Chooser) {
        let settings_change = chooser_kind(&chooser).is_some() != chooser_kind(&self.chooser).is_some()
            && self.scene.planner_choice().settings(self.base_settings) != self.base_settings;
        if settings_change {
            if let Ok(world) = World::with_chooser(
                self.scene.clone(),
                Arc::clone(&self.character),
                &self.planner,
                self.base_settings,
                chooser.clone(),
            ) {
                *self = world;
                return;
            }
        }
        self.chooser = chooser;
    }

    pub fn chooser(&self) -> &Chooser {
        &self.chooser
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
        // What a field's clearance reads round an obstacle: the agent's radius and the comfort.
        let reach = self.perception_settings.agent_radius + self.settings.field.comfort_m.max(0.0);
        self.fields.obstacles_changed(&self.obstacles, &shapes, reach);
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
        // When each walk ended, in the core's own time (the page reports it the same at any
        // speed or frame rate); an outcome taken back by an edit takes the time back too.
        for a in &mut self.agents {
            if a.outcome.is_none() {
                a.ended_at_s = f64::NAN;
            } else if a.ended_at_s.is_nan() {
                a.ended_at_s = self.time;
            }
        }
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
        if self.agents[i].outcome.is_some() {
            return;
        }

        // 0. The first step: the start interval is no one's choice, so it is checked as a
        //    choice would be, and a decision is made at once if it would run into something
        //    (the choosers the look-ahead checks; the paper's pure RL is left as it is).
        if !self.agents[i].started {
            self.agents[i].started = true;
            let checked = self.settings.lookahead_depth > 0
                && self.settings.safety_override
                && !self.chooser.is_pure_rl();
            if checked && !self.start_keeps_clear(i) {
                self.deciding_at_start = true;
                self.decide(i);
                self.deciding_at_start = false;
                // Nothing has played yet: what starts plays as it is, with no cross-fade out
                // of the start interval (its path is its own, as the look-ahead played it).
                // Where even the decision's choice runs into something, the character stands.
                let chosen = self.agents[i].player.current().interval;
                let first = if self.keeps_clear_from_rest(i, chosen) {
                    chosen
                } else {
                    self.standing_start(i).unwrap_or(chosen)
                };
                let fade = self.character.db.transition_time;
                self.agents[i].player = super::animation_player::AnimationPlayer::new(first, fade);
                self.agents[i].plan = super::plans::Plan {
                    start_s: self.time,
                    from: self.agents[i].ground_pose(),
                    previous: super::lookahead::Lookahead::FROM_REST,
                    interval: first,
                };
            }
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

        // 3. At the end of the interval: perceive and choose what plays next among the
        //    interval's K neighbours (`sim/decision.rs`).
        if played.interval_ended && agent.outcome.is_none() {
            self.decide(i);
        }
        self.finish_step(i, dt);
    }

    /// Steps 4 and 5 of [`Self::step_agent`]: the feet and the outcome.
    fn finish_step(&mut self, i: usize, dt: f64) {
        let settings = self.settings;
        let character = &*self.character;
        let agent = &mut self.agents[i];

        // 4. Feet: where the drawn pose holds the planted feet (`sim/foot_lock.rs`), and how
        //    far a planted foot of that pose slid this step.
        let heading_sincos = agent.heading_sincos();
        // The lock measures the feet it turns itself; otherwise the measure reads the drawn feet.
        let mut drawn = [None; 2];
        let mut measured_by_lock = false;
        if settings.foot_lock {
            measured_by_lock = settings.measure_feet && turns_both_legs(character);
            drawn = agent.foot_lock.step(
                character,
                &agent.player,
                (agent.position, heading_sincos),
                dt,
                settings.measure_feet,
                measured_by_lock.then_some(&mut agent.metrics),
            );
        }
        if settings.measure_feet && !measured_by_lock {
            let (player, position) = (&agent.player, agent.position);
            (agent.feet).step(
                character,
                player,
                position,
                heading_sincos,
                drawn,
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
        if agent.outcome.is_none()
            && self.time - agent.last_progress_time > settings.stuck_after_s
            && !self.waiting_for_others(i)
        {
            self.agents[i].outcome = Some(Outcome::Stuck);
        }
        let agent = &mut self.agents[i];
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

    /// The pose of agent `i` for drawing: writes the hips offset (root frame: x left, y up,
    /// z forward) into `hips`, every joint's local rotation into `rotations` (slot 0: the
    /// hips relative to the root frame) and the local translation of each of the character's
    /// translated joints ([`Character::translated_joints`], in that order; none for the default
    /// character) into `translations`. With foot locking on, the legs of planted feet are
    /// turned as the last step decided, and a foot control bone is put at its leg's ankle
    /// (`sim/foot_lock.rs`). `false` (and nothing written) when there is no agent `i` or a
    /// buffer is too short.
    pub fn pose(&self, i: usize, hips: &mut Vec3, rotations: &mut [Quat], translations: &mut [Vec3]) -> bool {
        let Some(a) = self.agents.get(i) else { return false };
        let character = &*self.character;
        let translated = character.translated_joints();
        if rotations.len() < character.joint_count() || translations.len() < translated.len() {
            return false;
        }
        *hips = a.player.pose(&character.db, &character.tracks, rotations);
        a.player
            .translations(&character.db, &character.tracks, translated, translations);
        if self.settings.foot_lock {
            a.foot_lock.apply(character, hips, rotations, translations);
        }
        true
    }
}

/// `planner` set up for an agent of a world with `settings` (each agent gets its own copy).
fn agent_planner(planner: &FuzzyPlanner, settings: &SimSettings) -> FuzzyPlanner {
    let mut planner = planner.clone();
    planner.config.obstacle_distance_scale = settings.obstacle_distance_scale;
    if settings.guidance == Guidance::Field {
        // The field has no pockets to escape from, and the escape's progress monitor would
        // watch the aim point, which moves ahead with the agent.
        planner.config.disable_escape = true;
    }
    planner
}
