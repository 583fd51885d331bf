//! Walks a crowd scenario (`scene::crowd_scenarios`, `stride crowd-bench`) to its end and
//! measures it as the crowd literature does: how many reached their goals, how often agents
//! touched each other and the obstacles, how many were stuck, how long the walks took, and what
//! a step cost.
//!
//! The walk is the real [`World`] with `settings` as given (the CLI passes the defaults of
//! `stride sim`, trajectories off), stepped until every agent has an outcome. The time limit is
//! the scene's own ([`time_limit_s`]): long enough for the slowest sensible walk, short enough
//! that a deadlocked crowd ends. The core has no clock: [`run`] takes one, and times the world's
//! steps alone (not the contact counting).

use std::sync::Arc;

use glam::DVec2;

use super::character::Character;
use super::pair_contacts::PairContacts;
use super::settings::SimSettings;
use super::world::World;
use crate::geometry::spatial_grid::SpatialGrid;
use crate::geometry::Shape;
use crate::io::json_writer::JsonWriter;
use crate::planner::fuzzy_planner::FuzzyPlanner;
use crate::scene::document::Scene;
use crate::scene::outcome::Outcome;

/// The time limit's allowance for the start, s.
const TIME_LIMIT_BASE_S: f64 = 30.0;
/// The time limit's speed: the longest straight walk of the scene at this average, m/s (the
/// default character crosses an empty 20 m in 7.2 s, 2.8 m/s; a sixth of that leaves room to
/// wait, queue and detour).
const TIME_LIMIT_SPEED_MPS: f64 = 0.5;

/// What a crowd's walk came to. Every count is over the whole walk.
#[derive(Debug, Clone, PartialEq)]
pub struct CrowdScenarioReport {
    pub scenario: String,
    pub agents: usize,
    pub obstacles: usize,
    pub seed: u64,
    /// Agents whose walk ended `Outcome::Reached`.
    pub reached: usize,
    /// `reached / agents`.
    pub reached_rate: f64,
    /// Contacts between agents' disks ([`PairContacts`]): each pair once per contact. Agents
    /// that have reached their goals have left the crowd (the world no longer sees them either).
    pub agent_collisions: u64,
    /// Contacts of an agent's disk with the obstacles: once per agent each time it starts to
    /// overlap any obstacle (a wall of several boxes touched at a joint counts once).
    pub obstacle_collisions: u64,
    /// Agents whose walk the world ended `Outcome::Collision` (at their first contact).
    pub collided: usize,
    /// Agents that did not reach their goal nor collide: `Outcome::Stuck` and timeouts.
    pub stuck: usize,
    /// Of `stuck`, the agents still walking at the time limit.
    pub timeouts: usize,
    /// Mean time to the goal of the agents that reached it, s (none when none did).
    pub mean_time_s: Option<f64>,
    pub time_limit_s: f64,
    /// Simulated time at the end, s, and steps taken.
    pub sim_time_s: f64,
    pub steps: u64,
    /// Agent-steps in which the agent walked (had no outcome at the step's start).
    pub walking_agent_steps: u64,
    /// Wall time of the world's steps, s.
    pub wall_s: f64,
    /// `wall_s` over the walking agent-steps, ns: finished agents cost a step nothing.
    pub ns_per_agent_step: f64,
}

impl CrowdScenarioReport {
    /// One JSON object: the keys first, then the rest.
    pub fn to_json(&self) -> String {
        let mut w = JsonWriter::compact();
        w.begin_object();
        w.field("scenario", &self.scenario);
        w.field("agents", &self.agents);
        w.field("reached_rate", &self.reached_rate);
        w.field("agent_collisions", &self.agent_collisions);
        w.field("obstacle_collisions", &self.obstacle_collisions);
        w.field("stuck", &self.stuck);
        w.field("mean_time_s", &self.mean_time_s);
        w.field("ns_per_agent_step", &self.ns_per_agent_step);
        w.field("reached", &self.reached);
        w.field("collided", &self.collided);
        w.field("timeouts", &self.timeouts);
        w.field("obstacles", &self.obstacles);
        w.field("seed", &self.seed);
        w.field("time_limit_s", &self.time_limit_s);
        w.field("sim_time_s", &self.sim_time_s);
        w.field("steps", &self.steps);
        w.field("walking_agent_steps", &self.walking_agent_steps);
        w.field("wall_s", &self.wall_s);
        w.end_object();
        w.finish()
    }
}

/// The time limit of `scene`: [`TIME_LIMIT_BASE_S`] plus its longest straight start-to-goal
/// distance at [`TIME_LIMIT_SPEED_MPS`] (circle of 24: 70 s; of 48: 86 s).
pub fn time_limit_s(scene: &Scene) -> f64 {
    let longest = std::iter::once((scene.agent.position, scene.goal))
        .chain(scene.agents.iter().map(|a| (a.position, a.goal)))
        .map(|(p, g)| DVec2::from(p).distance(DVec2::from(g)))
        .fold(0.0, f64::max);
    TIME_LIMIT_BASE_S + longest / TIME_LIMIT_SPEED_MPS
}

/// Counts the agents' contacts with the obstacles (see
/// [`CrowdScenarioReport::obstacle_collisions`]).
#[derive(Debug, Clone)]
struct ObstacleContacts {
    grid: SpatialGrid,
    shapes: Vec<Shape>,
    radius_m: f64,
    touching: Vec<bool>,
    near: Vec<usize>,
    contacts: u64,
}

impl ObstacleContacts {
    fn new(shapes: &[Shape], agents: usize, radius_m: f64) -> ObstacleContacts {
        ObstacleContacts {
            grid: SpatialGrid::new(shapes, 2.0),
            shapes: shapes.to_vec(),
            radius_m,
            touching: vec![false; agents],
            near: Vec::new(),
            contacts: 0,
        }
    }

    fn update(&mut self, disks: &[Option<DVec2>]) {
        for (i, disk) in disks.iter().enumerate() {
            let overlapping = disk.is_some_and(|p| {
                self.grid.query_circle(p, self.radius_m, &mut self.near);
                let shapes = &self.shapes;
                self.near
                    .iter()
                    .any(|&k| shapes[k].signed_distance(p) < self.radius_m)
            });
            if overlapping && !self.touching[i] {
                self.contacts += 1;
            }
            self.touching[i] = overlapping;
        }
    }
}

/// Walks `scene` named `scenario` to its end with `character`, `planner` and `settings` (its
/// time limit replaced by `time_limit`, or by [`time_limit_s`] when none is given), timing the
/// world's steps with `clock` (seconds, any origin).
pub fn run(
    scenario: &str,
    scene: Scene,
    character: Arc<Character>,
    planner: &FuzzyPlanner,
    settings: SimSettings,
    time_limit: Option<f64>,
    clock: &mut dyn FnMut() -> f64,
) -> crate::Result<CrowdScenarioReport> {
    let limit = time_limit.unwrap_or_else(|| time_limit_s(&scene));
    let seed = scene.seed;
    let settings = SimSettings {
        time_limit_s: limit,
        ..settings
    };
    let mut world = World::new(scene, character, planner, settings)?;
    let mut tally = Tally::new(&world);
    while !world.finished() {
        tally.step(&mut world, clock);
    }
    Ok(tally.report(&world, scenario, seed))
}

/// What [`run`] counts while the world walks: contacts, walking agent-steps, the steps' time.
#[derive(Debug, Clone)]
struct Tally {
    pairs: PairContacts,
    obstacles: ObstacleContacts,
    /// Every agent's disk at the last count (`None`: reached, out of the crowd; reused).
    disks: Vec<Option<DVec2>>,
    wall_s: f64,
    walking_agent_steps: u64,
}

impl Tally {
    /// Counts the contacts the agents start with (put down overlapping).
    fn new(world: &World) -> Tally {
        let agents = world.agents().len();
        let radius = world.settings().agent_radius_m;
        let mut tally = Tally {
            pairs: PairContacts::new(radius),
            obstacles: ObstacleContacts::new(world.obstacles(), agents, radius),
            disks: Vec::with_capacity(agents),
            wall_s: 0.0,
            walking_agent_steps: 0,
        };
        tally.count(world);
        tally
    }

    /// One step of the world, timed, then the contacts it made.
    fn step(&mut self, world: &mut World, clock: &mut dyn FnMut() -> f64) {
        let walking = world.agents().iter().filter(|a| a.outcome().is_none()).count();
        self.walking_agent_steps += walking as u64;
        let start = clock();
        world.step();
        self.wall_s += (clock() - start).max(0.0);
        self.count(world);
    }

    fn count(&mut self, world: &World) {
        self.disks.clear();
        self.disks.extend(
            world
                .agents()
                .iter()
                .map(|a| (a.outcome() != Some(Outcome::Reached)).then_some(a.position)),
        );
        self.pairs.update(&self.disks);
        self.obstacles.update(&self.disks);
    }

    /// The report of the walk `world` has finished.
    fn report(&self, world: &World, scenario: &str, seed: u64) -> CrowdScenarioReport {
        let agents = world.agents().len();
        let with = |o: Outcome| world.agents().iter().filter(|a| a.outcome() == Some(o)).count();
        let reached_times: Vec<f64> = (world.agents().iter())
            .filter(|a| a.outcome() == Some(Outcome::Reached))
            .map(|a| a.ended_at_s())
            .collect();
        let reached = reached_times.len();
        let collided = with(Outcome::Collision);
        let walking = self.walking_agent_steps;
        CrowdScenarioReport {
            scenario: scenario.to_string(),
            agents,
            obstacles: world.obstacles().len(),
            seed,
            reached,
            reached_rate: reached as f64 / agents as f64,
            agent_collisions: self.pairs.contacts(),
            obstacle_collisions: self.obstacles.contacts,
            collided,
            stuck: agents - reached - collided,
            timeouts: with(Outcome::Timeout),
            mean_time_s: (reached > 0).then(|| reached_times.iter().sum::<f64>() / reached as f64),
            time_limit_s: world.settings().time_limit_s,
            sim_time_s: world.time(),
            steps: (world.time() / world.settings().dt).round() as u64,
            walking_agent_steps: walking,
            wall_s: self.wall_s,
            ns_per_agent_step: if walking == 0 {
                0.0
            } else {
                self.wall_s * 1e9 / walking as f64
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::crowd_scenarios::{circle, crossing};
    use crate::scene::document::{AgentSpec, AgentStart, Obstacle, SCENE_VERSION};
    use crate::test_support::default_character;
    use stride_test::stride_test;

    fn quick() -> SimSettings {
        SimSettings {
            trajectory_every: 0,
            measure_feet: false,
            ..SimSettings::default()
        }
    }

    fn ticking() -> impl FnMut() -> f64 {
        let mut t = 0.0;
        move || {
            t += 1.0;
            t
        }
    }

    #[stride_test]
    fn a_lone_agent_reaches_its_antipode_and_the_report_adds_up() {
        let scene = circle(1, false, 0);
        let report = run(
            "circle",
            scene.clone(),
            default_character(),
            &FuzzyPlanner::default(),
            quick(),
            None,
            &mut ticking(),
        )
        .unwrap();
        assert_eq!(report.agents, 1);
        assert_eq!(report.reached, 1, "{report:?}");
        assert_eq!(report.reached_rate, 1.0);
        assert_eq!(
            (report.agent_collisions, report.obstacle_collisions, report.stuck),
            (0, 0, 0)
        );
        let t = report.mean_time_s.unwrap();
        // 20 m at the default character's pace (7.2 s alone, as `stride sim`).
        assert!((5.0..15.0).contains(&t), "{t}");
        assert!(t <= report.sim_time_s);
        assert_eq!(report.time_limit_s, 70.0);
        // One tick of the fake clock per step, each step one walking agent.
        assert_eq!(report.wall_s, report.steps as f64);
        assert_eq!(report.walking_agent_steps, report.steps);
        crate::assert_approx!(report.ns_per_agent_step, 1e9, 1e-6);
        let json: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
        assert_eq!(json["scenario"], "circle");
        assert_eq!(json["reached_rate"], 1.0);
    }

    /// Two agents put down overlapping: the world ends both walks at once (collision), and the
    /// counter says one contact.
    #[stride_test]
    fn two_overlapping_agents_are_one_contact_and_two_collided_agents() {
        let scene = Scene {
            version: SCENE_VERSION,
            seed: 0,
            agent: AgentStart {
                position: [-0.2, 0.0],
                heading_deg: 0.0,
            },
            goal: [8.0, 0.0],
            obstacles: vec![Obstacle::Cylinder {
                center: [0.0, 3.0],
                radius: 0.5,
            }],
            agents: vec![AgentSpec {
                position: [0.2, 0.0],
                heading_deg: 180.0,
                goal: [-8.0, 0.0],
            }],
            planner: None,
        };
        let report = run(
            "two",
            scene,
            default_character(),
            &FuzzyPlanner::default(),
            quick(),
            Some(5.0),
            &mut ticking(),
        )
        .unwrap();
        assert_eq!(report.agents, 2);
        assert_eq!(report.obstacles, 1);
        assert_eq!(report.collided, 2, "{report:?}");
        assert_eq!(report.agent_collisions, 1, "{report:?}");
        assert_eq!(report.obstacle_collisions, 0);
        assert_eq!(report.reached, 0);
        assert_eq!(report.mean_time_s, None);
        assert_eq!(report.stuck, 0);
    }

    #[stride_test]
    fn an_agent_against_a_wall_of_two_boxes_is_one_obstacle_contact() {
        let scene = Scene {
            version: SCENE_VERSION,
            seed: 0,
            agent: AgentStart {
                position: [0.0, 0.0],
                heading_deg: 0.0,
            },
            goal: [6.0, 0.0],
            // Two boxes meeting at y = 0, their faces 0.1 m into the agent's disk: one contact.
            obstacles: vec![
                Obstacle::Box {
                    center: [0.4, 0.5],
                    size: [0.4, 1.0],
                    rotation_deg: 0.0,
                },
                Obstacle::Box {
                    center: [0.4, -0.5],
                    size: [0.4, 1.0],
                    rotation_deg: 0.0,
                },
            ],
            agents: Vec::new(),
            planner: None,
        };
        let report = run(
            "wall",
            scene,
            default_character(),
            &FuzzyPlanner::default(),
            quick(),
            Some(5.0),
            &mut ticking(),
        )
        .unwrap();
        assert_eq!(report.collided, 1, "{report:?}");
        assert_eq!(report.obstacle_collisions, 1, "{report:?}");
        assert_eq!(report.agent_collisions, 0);
    }

    #[stride_test]
    fn the_same_scenario_walks_the_same() {
        let scene = crossing(4, 2);
        let go = || {
            let mut r = run(
                "crossing",
                scene.clone(),
                default_character(),
                &FuzzyPlanner::default(),
                quick(),
                Some(4.0),
                &mut || 0.0,
            )
            .unwrap();
            r.wall_s = 0.0;
            r
        };
        let a = go();
        assert_eq!(a, go());
        assert_eq!(a.agents, 4);
        assert_eq!(a.reached + a.collided + a.stuck, 4);
        assert_eq!(a.time_limit_s, 4.0);
    }
}
