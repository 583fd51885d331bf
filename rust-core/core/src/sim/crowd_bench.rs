//! The crowd benchmark (`stride bench sim`, `RawCrowdBench` in the page): a seeded random
//! square of the paper's obstacles (boxes and cylinders in three sizes each) with N agents of
//! one character, every agent an obstacle to the others and each with its own goal, run for a
//! fixed number of steps of the real [`World`] (perception, fuzzy planner, policy, cross-faded
//! animation). An agent that reaches its goal, or gets stuck, is given a new seeded goal at once,
//! and one that collides is put down again at a free place with a new goal, so all N agents
//! keep walking however long the run (the counts of each are reported).
//!
//! The core has no clock (WebAssembly has none of its own): [`CrowdBench::run`] takes one, so
//! the CLI and the browser time the same loop.

use std::sync::Arc;

use glam::DVec2;

use super::character::Character;
use super::world::{SimSettings, World};
use crate::geometry::Shape;
use crate::io::json_writer::JsonWriter;
use crate::planner::fuzzy_planner::FuzzyPlanner;
use crate::scene::document::{AgentSpec, Obstacle, Scene, MAX_AGENTS, MAX_OBSTACLES};
use crate::scene::generator::{paper_obstacle, MIN_GAP};
use crate::scene::outcome::Outcome;
use crate::scene::rng::Rng;

/// Ground each agent gets on average, m² (a 3 m x 3 m square: a busy but walkable crowd).
const AREA_PER_AGENT_M2: f64 = 9.0;
/// Ground each obstacle gets on average, m² (the paper's cluttered layout has about 14).
const AREA_PER_OBSTACLE_M2: f64 = 14.0;
/// The smallest square, m (the paper's 20 m x 20 m).
const MIN_SIDE_M: f64 = 20.0;
/// Free space between an agent's start or goal and any obstacle surface, m.
const OBSTACLE_CLEARANCE_M: f64 = 1.0;
/// Distance between two agents' starts, m.
const START_SPACING_M: f64 = 1.2;
/// Shortest and longest walk to a new goal, m.
const MIN_WALK_M: f64 = 6.0;
const MAX_WALK_M: f64 = 18.0;
/// Random placements tried per obstacle or agent before the square is declared too full.
const PLACEMENT_TRIES: usize = 200;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrowdBenchConfig {
    pub agents: usize,
    pub obstacles: usize,
    pub seed: u64,
    /// Foot-skate measurement (forward kinematics of both legs every step): a metric, not
    /// something the walk needs, so the benchmark is run with it on and off.
    pub measure_feet: bool,
}

impl Default for CrowdBenchConfig {
    fn default() -> Self {
        CrowdBenchConfig {
            agents: 1000,
            obstacles: 50,
            seed: 1,
            measure_feet: true,
        }
    }
}

/// What a run of [`CrowdBench::run`] measured and how the agents fared.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrowdBenchReport {
    pub agents: usize,
    pub obstacles: usize,
    pub steps: u64,
    pub measure_feet: bool,
    pub side_m: f64,
    /// Wall time of the steps (the goal re-draws included), s.
    pub wall_s: f64,
    /// `wall_s` over agents x steps, ns.
    pub ns_per_agent_step: f64,
    /// Agent-steps in which the agent was walking (no outcome at the step's start; every
    /// agent walks again from the next step, so this is nearly agents x steps).
    pub walking_agent_steps: u64,
    /// `wall_s` over the walking agent-steps, ns.
    pub ns_per_walking_agent_step: f64,
    /// Planner + policy decisions made (interval ends).
    pub decisions: u64,
    pub goals_reached: u64,
    pub stuck: u64,
    /// Collisions (each followed by a respawn).
    pub collisions: u64,
    /// [`CrowdBench::state_hash`] at the end of the run.
    pub state_hash: u64,
}

impl CrowdBenchReport {
    pub fn to_json(&self) -> String {
        let mut w = JsonWriter::compact();
        w.begin_object();
        w.field("agents", &self.agents);
        w.field("obstacles", &self.obstacles);
        w.field("steps", &self.steps);
        w.field("measure_feet", &self.measure_feet);
        w.field("side_m", &self.side_m);
        w.field("wall_s", &self.wall_s);
        w.field("ns_per_agent_step", &self.ns_per_agent_step);
        w.field("walking_agent_steps", &self.walking_agent_steps);
        w.field("ns_per_walking_agent_step", &self.ns_per_walking_agent_step);
        w.field("decisions", &self.decisions);
        w.field("goals_reached", &self.goals_reached);
        w.field("stuck", &self.stuck);
        w.field("collisions", &self.collisions);
        // Hex text: a u64 does not survive JavaScript's numbers.
        w.field("state_hash", &format!("{:016x}", self.state_hash));
        w.end_object();
        w.finish()
    }
}

#[derive(Debug, Clone)]
pub struct CrowdBench {
    world: World,
    rng: Rng,
    config: CrowdBenchConfig,
    side_m: f64,
    /// The static obstacles, for placing new goals clear of them.
    shapes: Vec<Shape>,
    goals_reached: u64,
    stuck: u64,
    collisions: u64,
}

impl CrowdBench {
    /// Builds the scene and the world (trajectory recording off, no time limit).
    pub fn new(
        character: Arc<Character>,
        planner: &FuzzyPlanner,
        config: CrowdBenchConfig,
    ) -> crate::Result<CrowdBench> {
        if config.agents == 0 || config.agents > MAX_AGENTS + 1 {
            crate::bail!(
                "crowd bench: agents {} must be between 1 and {}",
                config.agents,
                MAX_AGENTS + 1
            );
        }
        if config.obstacles > MAX_OBSTACLES {
            crate::bail!(
                "crowd bench: obstacles {} is more than the maximum {MAX_OBSTACLES}",
                config.obstacles
            );
        }
        let mut rng = Rng::new(config.seed ^ 0xC0FF_EE00_BE4C_4001);
        let side_m = side_for(config.agents, config.obstacles);
        let (obstacles, shapes) = place_obstacles(&mut rng, config.obstacles, side_m)?;
        let starts = place_starts(&mut rng, &shapes, config.agents, side_m)?;
        let mut specs = Vec::with_capacity(config.agents);
        for &(position, heading_deg) in &starts {
            let goal = draw_goal(&mut rng, &shapes, side_m, position);
            specs.push(AgentSpec {
                position: position.into(),
                heading_deg,
                goal: goal.into(),
            });
        }
        let scene = Scene::of_agents(specs, obstacles, config.seed);
        let settings = SimSettings {
            time_limit_s: f64::INFINITY,
            trajectory_every: 0,
            measure_feet: config.measure_feet,
            ..SimSettings::default()
        };
        let world = World::new(scene, character, planner, settings)?;
        Ok(CrowdBench {
            world,
            rng,
            config,
            side_m,
            shapes,
            goals_reached: 0,
            stuck: 0,
            collisions: 0,
        })
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn config(&self) -> &CrowdBenchConfig {
        &self.config
    }

    /// Side of the square the scene fills, centred on the origin, m.
    pub fn side_m(&self) -> f64 {
        self.side_m
    }

    pub fn goals_reached(&self) -> u64 {
        self.goals_reached
    }

    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// One step of the world, then a new goal for every agent that reached its own or got
    /// stuck, and a new place for every one that collided. Returns how many agents were
    /// walking during the step.
    pub fn step(&mut self) -> usize {
        let walking = self
            .world
            .agents()
            .iter()
            .filter(|a| a.outcome().is_none())
            .count();
        self.world.step();
        for i in 0..self.world.agents().len() {
            let agent = &self.world.agents()[i];
            let from = agent.position;
            match agent.outcome() {
                None => {}
                Some(Outcome::Collision) => {
                    self.collisions += 1;
                    let (position, heading_deg) = self.free_place(i);
                    let goal = draw_goal(&mut self.rng, &self.shapes, self.side_m, position);
                    self.world.respawn(i, position.into(), heading_deg, goal.into());
                }
                Some(outcome) => {
                    if outcome == Outcome::Reached {
                        self.goals_reached += 1;
                    } else {
                        self.stuck += 1;
                    }
                    let goal = draw_goal(&mut self.rng, &self.shapes, self.side_m, from);
                    self.world.set_goal(i, goal.into());
                }
            }
        }
        walking
    }

    /// A place clear of the obstacles and of every other agent for agent `i`, with a random
    /// heading (after many failed tries, the last one drawn: a packed square).
    fn free_place(&mut self, i: usize) -> (DVec2, f64) {
        let half = self.side_m / 2.0 - 0.5;
        let mut p = DVec2::ZERO;
        for _ in 0..PLACEMENT_TRIES {
            p = DVec2::new(self.rng.range(-half, half), self.rng.range(-half, half));
            let clear_of_obstacles = self
                .shapes
                .iter()
                .all(|s| s.signed_distance(p) >= OBSTACLE_CLEARANCE_M);
            if clear_of_obstacles
                && self
                    .world
                    .agents()
                    .iter()
                    .enumerate()
                    .all(|(j, a)| j == i || a.position.distance(p) >= START_SPACING_M)
            {
                break;
            }
        }
        (p, self.rng.range(-180.0, 180.0))
    }

    /// Runs `steps` steps timed by `clock` (seconds, any origin: `performance.now() / 1000`
    /// in the browser, an `Instant` natively).
    pub fn run(&mut self, steps: u64, clock: &mut dyn FnMut() -> f64) -> CrowdBenchReport {
        let decisions_before = self.decisions();
        let (reached_before, stuck_before, collisions_before) =
            (self.goals_reached, self.stuck, self.collisions);
        let mut walking_agent_steps = 0u64;
        let start = clock();
        for _ in 0..steps {
            walking_agent_steps += self.step() as u64;
        }
        let wall_s = (clock() - start).max(0.0);
        let agents = self.world.agents().len();
        let per = |n: u64| if n == 0 { 0.0 } else { wall_s * 1e9 / n as f64 };
        CrowdBenchReport {
            agents,
            obstacles: self.shapes.len(),
            steps,
            measure_feet: self.config.measure_feet,
            side_m: self.side_m,
            wall_s,
            ns_per_agent_step: per(agents as u64 * steps),
            walking_agent_steps,
            ns_per_walking_agent_step: per(walking_agent_steps),
            decisions: self.decisions() - decisions_before,
            goals_reached: self.goals_reached - reached_before,
            stuck: self.stuck - stuck_before,
            collisions: self.collisions - collisions_before,
            state_hash: self.state_hash(),
        }
    }

    /// FNV-1a over the bits of every agent's position, heading, path length and foot-skate
    /// sum: equal hashes mean the same walk to the last bit (a cheap determinism check between
    /// runs, builds and targets).
    pub fn state_hash(&self) -> u64 {
        let mut hash = 0xcbf2_9ce4_8422_2325u64;
        for a in self.world.agents() {
            for v in [
                a.position.x,
                a.position.y,
                a.heading,
                a.metrics.path_length_m,
                a.metrics.skate_sum_m,
            ] {
                for byte in v.to_bits().to_le_bytes() {
                    hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
        hash
    }

    fn decisions(&self) -> u64 {
        self.world
            .agents()
            .iter()
            .map(|a| u64::from(a.metrics.transitions))
            .sum()
    }
}

/// Side of the square for `agents` agents and `obstacles` obstacles, m.
fn side_for(agents: usize, obstacles: usize) -> f64 {
    (agents as f64 * AREA_PER_AGENT_M2 + obstacles as f64 * AREA_PER_OBSTACLE_M2)
        .sqrt()
        .max(MIN_SIDE_M)
}

/// The paper's obstacle kinds and sizes at random places, at least [`MIN_GAP`] apart.
fn place_obstacles(rng: &mut Rng, count: usize, side: f64) -> crate::Result<(Vec<Obstacle>, Vec<Shape>)> {
    let half = side / 2.0 - 1.0;
    let mut obstacles = Vec::with_capacity(count);
    let mut shapes: Vec<Shape> = Vec::with_capacity(count);
    while obstacles.len() < count {
        let placed = (0..PLACEMENT_TRIES).find_map(|_| {
            let center = [rng.range(-half, half), rng.range(-half, half)];
            let obstacle = paper_obstacle(rng, center, |deg| deg);
            let shape = obstacle.shape().ok()?;
            (!shapes.iter().any(|s| s.distance_to(&shape) < MIN_GAP)).then_some((obstacle, shape))
        });
        let Some((obstacle, shape)) = placed else {
            crate::bail!(
                "crowd bench: no room for obstacle {} in a {side:.0} m square",
                obstacles.len()
            );
        };
        obstacles.push(obstacle);
        shapes.push(shape);
    }
    Ok((obstacles, shapes))
}

/// Start positions clear of the obstacles and [`START_SPACING_M`] apart, random headings.
fn place_starts(
    rng: &mut Rng,
    shapes: &[Shape],
    count: usize,
    side: f64,
) -> crate::Result<Vec<(DVec2, f64)>> {
    let half = side / 2.0 - 0.5;
    let mut starts: Vec<(DVec2, f64)> = Vec::with_capacity(count);
    while starts.len() < count {
        let placed = (0..PLACEMENT_TRIES).find_map(|_| {
            let p = DVec2::new(rng.range(-half, half), rng.range(-half, half));
            let free = shapes
                .iter()
                .all(|s| s.signed_distance(p) >= OBSTACLE_CLEARANCE_M)
                && starts.iter().all(|(q, _)| q.distance(p) >= START_SPACING_M);
            free.then(|| (p, rng.range(-180.0, 180.0)))
        });
        let Some(start) = placed else {
            crate::bail!(
                "crowd bench: no room for agent {} in a {side:.0} m square",
                starts.len()
            );
        };
        starts.push(start);
    }
    Ok(starts)
}

/// A new goal clear of the obstacles, a walk of [`MIN_WALK_M`] to [`MAX_WALK_M`] from `from` in
/// a random direction (kept inside the square), so goals keep being reached in a large crowd.
/// Gives up on the clearance after many tries rather than loop for ever (a square packed with
/// obstacles): the agent then walks towards a goal it may not reach, and is soon stuck.
fn draw_goal(rng: &mut Rng, shapes: &[Shape], side: f64, from: DVec2) -> DVec2 {
    let half = side / 2.0 - 1.0;
    let max_walk = MAX_WALK_M.min(half);
    let min_walk = MIN_WALK_M.min(max_walk / 2.0);
    let mut goal = DVec2::ZERO;
    for _ in 0..PLACEMENT_TRIES {
        let (sin, cos) = libm::sincos(rng.range(-std::f64::consts::PI, std::f64::consts::PI));
        let walk = rng.range(min_walk, max_walk);
        goal = (from + DVec2::new(cos, sin) * walk).clamp(DVec2::splat(-half), DVec2::splat(half));
        if goal.distance(from) >= min_walk
            && shapes
                .iter()
                .all(|s| s.signed_distance(goal) >= OBSTACLE_CLEARANCE_M)
        {
            break;
        }
    }
    goal
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_character;
    use stride_test::stride_test;

    #[stride_test]
    fn a_small_crowd_walks_reaches_goals_and_gets_new_ones() {
        let config = CrowdBenchConfig {
            agents: 8,
            obstacles: 10,
            seed: 3,
            measure_feet: true,
        };
        let mut bench = CrowdBench::new(default_character(), &FuzzyPlanner::default(), config).unwrap();
        assert_eq!(bench.world().agents().len(), 8);
        assert_eq!(bench.world().obstacles().len(), 10);
        let mut ticks = 0.0;
        let report = bench.run(700, &mut || {
            ticks += 1.0;
            ticks
        });
        assert_eq!(report.wall_s, 1.0, "one tick of the fake clock");
        assert_eq!(report.steps, 700);
        assert!(report.decisions > 8 * 10, "{report:?}");
        // The walk's success rate is not this test's business: only that every ending
        // (reached, stuck, collided) is followed by a new walk, which the next line checks.
        assert!(
            report.goals_reached + report.stuck + report.collisions >= 3,
            "{report:?}"
        );
        assert_eq!(
            report.walking_agent_steps,
            8 * 700,
            "every agent walks every step"
        );
        crate::assert_approx!(report.ns_per_agent_step, 1e9 / (8.0 * 700.0), 1e-6);
        for a in bench.world().agents() {
            assert!(a.position.is_finite() && a.position.abs().max_element() < bench.side_m());
            assert!(a.outcome().is_none());
        }
    }

    #[stride_test]
    fn posing_only_the_legs_gives_the_feet_of_the_full_pose_bit_for_bit() {
        let character = default_character();
        let config = CrowdBenchConfig {
            agents: 10,
            obstacles: 5,
            seed: 4,
            measure_feet: true,
        };
        let mut bench = CrowdBench::new(Arc::clone(&character), &FuzzyPlanner::default(), config).unwrap();
        let n = character.joint_count();
        let mut full = vec![glam::Quat::IDENTITY; n];
        let mut fading_seen = 0;
        for _ in 0..25 {
            bench.run(7, &mut || 0.0);
            for a in bench.world().agents() {
                let player = a.player();
                fading_seen += usize::from(player.fading().is_some());
                let offset = player.pose(&character.db, &character.tracks, &mut full);
                let sample = player.sample(&character.db, &character.tracks);
                let hips = sample.hips();
                assert_eq!(hips, (offset, full[0]));
                for (j, rotation) in full.iter().enumerate().skip(1) {
                    assert_eq!(sample.rotation(j, glam::Quat::NAN), *rotation, "joint {j}");
                }
                let feet = character.feet_in_root_frame(offset, &full, &[]);
                for (side, foot) in feet.iter().enumerate() {
                    assert_eq!(character.foot_in_root_frame(hips, &sample, side), *foot);
                }
            }
        }
        assert!(fading_seen > 10, "cross-fades covered: {fading_seen}");
    }

    #[stride_test]
    fn same_seed_same_crowd_and_bad_sizes_are_refused() {
        let character = default_character();
        let config = CrowdBenchConfig {
            agents: 5,
            obstacles: 8,
            seed: 9,
            measure_feet: false,
        };
        let run = |config| {
            let mut b = CrowdBench::new(Arc::clone(&character), &FuzzyPlanner::default(), config).unwrap();
            b.run(200, &mut || 0.0);
            b.world()
                .agents()
                .iter()
                .map(|a| (a.position, a.heading))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(config), run(config));
        assert_ne!(run(config), run(CrowdBenchConfig { seed: 10, ..config }));
        let planner = FuzzyPlanner::default();
        for bad in [
            CrowdBenchConfig { agents: 0, ..config },
            CrowdBenchConfig {
                obstacles: MAX_OBSTACLES + 1,
                ..config
            },
        ] {
            let err = CrowdBench::new(Arc::clone(&character), &planner, bad).unwrap_err();
            assert!(err.message().contains("crowd bench"), "{err}");
        }
    }
}
