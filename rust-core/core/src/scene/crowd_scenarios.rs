//! The crowd literature's test scenes (issue #17), as pure functions of a [`ScenarioSpec`]:
//! the circle swap, two crossing flows, a bottleneck, and the paper's three presets with a
//! seeded crowd. `stride crowd-bench` walks them; `public/scenes/` holds the ones the page lists
//! (written by `stride crowd-bench --write-scene`, checked by the CLI's tests).
//!
//! Agent 0 is the scene's `agent` and the others are `agents`, so a scenario of N agents is a
//! scene with N - 1 extra agents. Coordinates are rounded to millimetres (centimetres in the
//! presets, as the page's crowd control writes them), so the files read back exactly.

use std::f64::consts::{PI, TAU};

use super::crowd_layout::{with_crowd, MAX_CROWD};
use super::document::{AgentSpec, Obstacle, Scene, MAX_AGENTS};
use super::generator::{round_to, Density};
use super::rng::Rng;

/// Most agents a scenario holds: the scene's agent and [`MAX_AGENTS`] more.
pub const MAX_SCENARIO_AGENTS: usize = MAX_AGENTS + 1;
/// Most agents a preset scenario holds: the preset's agent and the page's crowd control's most.
pub const MAX_PRESET_AGENTS: usize = MAX_CROWD + 1;

/// The circle's radius for up to [`CIRCLE_BASE_AGENTS`] agents, m (24 agents on 10 m, the
/// literature's usual circle).
pub const CIRCLE_BASE_RADIUS_M: f64 = 10.0;
const CIRCLE_BASE_AGENTS: usize = 34;
/// Arc between neighbours on a larger circle, m: 48 agents on a 14 m circle
/// (2 pi 14 / 48 = 1.833 m); the radius grows to keep it, so 48 agents get 14 m exactly.
pub const CIRCLE_ARC_M: f64 = TAU * 14.0 / 48.0;
/// The four cylinders of `--obstacles` inside the circle: radius, m, and their centres'
/// distance from the middle as a fraction of the circle's radius (on the diagonals).
pub const CIRCLE_CYLINDER_RADIUS_M: f64 = 1.0;
pub const CIRCLE_CYLINDER_OFFSET: f64 = 0.4;

/// Spacing of the agents in the crossing flows' and the bottleneck room's blocks, m.
pub const BLOCK_SPACING_M: f64 = 1.2;
/// Largest seeded jitter of a block agent's start along each axis, m (the blocks are not
/// perfect lattices, so ties between agents are not all broken the same way).
pub const JITTER_M: f64 = 0.1;
/// Distance from the crossing point to each flow's front row (at least), m.
const CROSSING_FRONT_M: f64 = 8.0;

/// The bottleneck's door: clear width, m (the 1.5 m).
pub const DOOR_WIDTH_M: f64 = 1.5;
/// Thickness of the room's walls, m.
pub const WALL_THICKNESS_M: f64 = 0.3;
/// Gap between the room's walls and the block of agents, m (sides and back).
const ROOM_MARGIN_M: f64 = 1.0;
/// Distance from the door wall to the block's front column, m.
const ROOM_FRONT_M: f64 = 2.0;

/// Mixed into the seed for each scenario's draws, so that seed 1 is not the same jitter twice.
const CROSSING_LABEL: u64 = 0xC205_5100_0000_0001;
const BOTTLENECK_LABEL: u64 = 0xB077_1E00_0000_0001;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// Agents evenly on a circle, each walking to the antipode: every path crosses the middle.
    Circle,
    /// Two perpendicular flows of N/2, crossing in the middle.
    Crossing,
    /// N agents in a room leaving through a 1.5 m door.
    Bottleneck,
    /// The obstacles of `public/scenes/<density>.json` and a seeded crowd of the page's kind.
    Preset(Density),
}

impl Scenario {
    pub const ALL: [Scenario; 6] = [
        Scenario::Circle,
        Scenario::Crossing,
        Scenario::Bottleneck,
        Scenario::Preset(Density::Sparse),
        Scenario::Preset(Density::SemiCluttered),
        Scenario::Preset(Density::Cluttered),
    ];

    pub fn name(self) -> &'static str {
        match self {
            Scenario::Circle => "circle",
            Scenario::Crossing => "crossing",
            Scenario::Bottleneck => "bottleneck",
            Scenario::Preset(Density::Sparse) => "preset-sparse",
            Scenario::Preset(Density::SemiCluttered) => "preset-semi",
            Scenario::Preset(Density::Cluttered) => "preset-cluttered",
        }
    }

    pub fn from_name(name: &str) -> crate::Result<Scenario> {
        Scenario::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
                crate::Error::new(format!("unknown scenario {name:?} (one of {})", names.join(", ")))
            })
    }

    /// The most agents this scenario holds.
    pub fn max_agents(self) -> usize {
        match self {
            Scenario::Preset(_) => MAX_PRESET_AGENTS,
            _ => MAX_SCENARIO_AGENTS,
        }
    }
}

/// What to build: the scenario, how many agents in all, the circle's cylinders, the seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScenarioSpec {
    pub scenario: Scenario,
    pub agents: usize,
    /// Four cylinders inside the circle (only the circle has them).
    pub obstacles: bool,
    /// Drives every random choice (the crossing's and the bottleneck's jitter, the presets'
    /// crowds); the circle has none. At most `u32::MAX`: the page's crowd seeds are 32-bit.
    pub seed: u64,
}

impl ScenarioSpec {
    /// Refuses what no scene can be made of, saying what would do.
    pub fn validate(&self) -> crate::Result<()> {
        let max = self.scenario.max_agents();
        if !(1..=max).contains(&self.agents) {
            crate::bail!(
                "{}: agents {} must be between 1 and {max}",
                self.scenario.name(),
                self.agents
            );
        }
        if self.obstacles && self.scenario != Scenario::Circle {
            crate::bail!(
                "{}: the four cylinders are for the circle only (the other scenarios have their own obstacles)",
                self.scenario.name()
            );
        }
        if u32::try_from(self.seed).is_err() {
            crate::bail!(
                "seed {} is more than {} (the page's crowd seeds are 32-bit)",
                self.seed,
                u32::MAX
            );
        }
        Ok(())
    }

    /// The scene. `preset` gives the paper's layout of a density (`public/scenes/`, which the
    /// core does not read itself); only the preset scenarios call it.
    pub fn scene(&self, preset: &dyn Fn(Density) -> crate::Result<Scene>) -> crate::Result<Scene> {
        self.validate()?;
        let scene = match self.scenario {
            Scenario::Circle => circle(self.agents, self.obstacles, self.seed),
            Scenario::Crossing => crossing(self.agents, self.seed),
            Scenario::Bottleneck => bottleneck(self.agents, self.seed),
            Scenario::Preset(density) => preset_crowd(&preset(density)?, self.agents, self.seed)?,
        };
        scene.validate()?;
        Ok(scene)
    }
}

/// The circle's radius for `agents` agents: [`CIRCLE_BASE_RADIUS_M`] for up to 34, then
/// large enough that neighbours are [`CIRCLE_ARC_M`] apart along it (48: 14 m).
pub fn circle_radius(agents: usize) -> f64 {
    if agents <= CIRCLE_BASE_AGENTS {
        CIRCLE_BASE_RADIUS_M
    } else {
        round_to(agents as f64 * CIRCLE_ARC_M / TAU, 1e-3)
    }
}

/// Agent k at angle 2 pi k / N on the circle, facing the middle, its goal the antipode (the
/// start negated, exactly). With `cylinders`, four cylinders of [`CIRCLE_CYLINDER_RADIUS_M`] on
/// the diagonals, [`CIRCLE_CYLINDER_OFFSET`] of the radius from the middle.
pub fn circle(agents: usize, cylinders: bool, seed: u64) -> Scene {
    let radius = circle_radius(agents);
    let specs = (0..agents)
        .map(|k| {
            let angle = TAU * k as f64 / agents as f64;
            let (sin, cos) = libm::sincos(angle);
            // `+ 0.0`: no -0 in the files (the quarter points round to zero from either side).
            let position = [
                round_to(radius * cos, 1e-3) + 0.0,
                round_to(radius * sin, 1e-3) + 0.0,
            ];
            let heading_deg = round_to(crate::geometry::angles::wrap_deg((angle + PI).to_degrees()), 1e-3);
            AgentSpec {
                position,
                heading_deg,
                goal: [-position[0] + 0.0, -position[1] + 0.0],
            }
        })
        .collect();
    let obstacles = if cylinders {
        let d = round_to(
            CIRCLE_CYLINDER_OFFSET * radius * std::f64::consts::FRAC_1_SQRT_2,
            1e-3,
        );
        [[d, d], [-d, d], [-d, -d], [d, -d]]
            .into_iter()
            .map(|center| Obstacle::Cylinder {
                center,
                radius: CIRCLE_CYLINDER_RADIUS_M,
            })
            .collect()
    } else {
        Vec::new()
    };
    Scene::of_agents(specs, obstacles, seed)
}

/// Two flows crossing at the origin: the first ⌈N/2⌉ walk +x, the others +y, each a block of
/// lanes [`BLOCK_SPACING_M`] apart, front row at least 8 m from the middle (farther for wide
/// blocks, so the two never overlap), starts jittered by up to [`JITTER_M`]. Each goal is the
/// start mirrored across the other flow's axis, so the back rows walk farthest and no goal is
/// in front of a later one.
pub fn crossing(agents: usize, seed: u64) -> Scene {
    let mut rng = Rng::new(seed ^ CROSSING_LABEL);
    let first = agents.div_ceil(2);
    let widest = block_shape(first).0;
    let front = CROSSING_FRONT_M.max((widest - 1) as f64 * BLOCK_SPACING_M / 2.0 + 2.0);
    let mut specs = Vec::with_capacity(agents);
    for (flow, count) in [(0, first), (1, agents - first)] {
        for (lane, rank) in block_cells(count) {
            let across = lane_offset(lane, block_shape(count).0) + jitter(&mut rng);
            let along = -(front + rank as f64 * BLOCK_SPACING_M) + jitter(&mut rng);
            let (along, across) = (round_to(along, 1e-3), round_to(across, 1e-3));
            // Flow 0 along +x (lanes across y), flow 1 along +y (lanes across x).
            let (position, goal, heading_deg) = if flow == 0 {
                ([along, across], [-along, across], 0.0)
            } else {
                ([across, along], [across, -along], 90.0)
            };
            specs.push(AgentSpec {
                position,
                heading_deg,
                goal,
            });
        }
    }
    Scene::of_agents(specs, Vec::new(), seed)
}

/// N agents in a walled room on the -x side of a wall along x = 0 with a door of
/// [`DOOR_WIDTH_M`] in its middle; each goal is its start mirrored through the wall, so all of
/// them must pass the door. The block is lanes across y and columns along x,
/// [`BLOCK_SPACING_M`] apart, jittered by up to [`JITTER_M`]; the room is closed on its three
/// other sides (walls of boxes, [`WALL_THICKNESS_M`] thick).
pub fn bottleneck(agents: usize, seed: u64) -> Scene {
    let mut rng = Rng::new(seed ^ BOTTLENECK_LABEL);
    let (lanes, columns) = block_shape(agents);
    let mut specs = Vec::with_capacity(agents);
    for (lane, column) in block_cells(agents) {
        let x = round_to(
            -(ROOM_FRONT_M + column as f64 * BLOCK_SPACING_M) + jitter(&mut rng),
            1e-3,
        );
        let y = round_to(lane_offset(lane, lanes) + jitter(&mut rng), 1e-3);
        specs.push(AgentSpec {
            position: [x, y],
            heading_deg: 0.0,
            goal: [-x, y],
        });
    }
    let (half, depth) = room_size(lanes, columns);
    Scene::of_agents(specs, room_walls(half, depth), seed)
}

/// The inside of the bottleneck's room for a block of `lanes` x `columns`: half its width
/// (along y) and its depth (along -x), m.
fn room_size(lanes: usize, columns: usize) -> (f64, f64) {
    let half = (lanes - 1) as f64 * BLOCK_SPACING_M / 2.0 + JITTER_M + ROOM_MARGIN_M;
    let depth = ROOM_FRONT_M + (columns - 1) as f64 * BLOCK_SPACING_M + JITTER_M + ROOM_MARGIN_M;
    (round_to(half, 1e-3), round_to(depth, 1e-3))
}

/// The room of [`bottleneck`]: inside, x in [-depth, 0] and y in [-half, half]; the door wall's
/// inner face on x = 0 with the door centred on y = 0; the other walls outside the room.
fn room_walls(half: f64, depth: f64) -> Vec<Obstacle> {
    let t = WALL_THICKNESS_M;
    let door_half = DOOR_WIDTH_M / 2.0;
    let piece = half + t - door_half;
    let wall = |center: [f64; 2], size: [f64; 2]| Obstacle::Box {
        center: center.map(|v| round_to(v, 1e-3)),
        size: size.map(|v| round_to(v, 1e-3)),
        rotation_deg: 0.0,
    };
    let long = depth + 2.0 * t;
    vec![
        // The door wall, in two pieces either side of the door.
        wall([t / 2.0, door_half + piece / 2.0], [t, piece]),
        wall([t / 2.0, -(door_half + piece / 2.0)], [t, piece]),
        // Back, then the two sides.
        wall([-depth - t / 2.0, 0.0], [t, 2.0 * (half + t)]),
        wall([-depth / 2.0, half + t / 2.0], [long, t]),
        wall([-depth / 2.0, -(half + t / 2.0)], [long, t]),
    ]
}

/// The paper's preset `base` with N - 1 more agents of the page's crowd control
/// ([`with_crowd`]); refused when the preset has no room for them all.
pub fn preset_crowd(base: &Scene, agents: usize, seed: u64) -> crate::Result<Scene> {
    let seed32 = u32::try_from(seed).map_err(|_| crate::Error::new(format!("seed {seed} is not 32-bit")))?;
    let scene = with_crowd(base, agents - 1, seed32);
    if scene.agents.len() + 1 < agents {
        crate::bail!(
            "the preset has room for {} agents with seed {seed}, not {agents}",
            scene.agents.len() + 1
        );
    }
    Ok(scene)
}

/// Lanes across and rows along of a block of `count`: as square as can be, lanes first.
fn block_shape(count: usize) -> (usize, usize) {
    let lanes = (1..=count.max(1)).find(|l| l * l >= count).unwrap_or(1);
    (lanes, count.div_ceil(lanes).max(1))
}

/// `(lane, row)` of each of `count` agents, front row first, lane by lane.
fn block_cells(count: usize) -> impl Iterator<Item = (usize, usize)> {
    let lanes = block_shape(count).0;
    (0..count).map(move |k| (k % lanes, k / lanes))
}

/// The offset of `lane` of `lanes` from the block's middle line, m.
fn lane_offset(lane: usize, lanes: usize) -> f64 {
    (lane as f64 - (lanes - 1) as f64 / 2.0) * BLOCK_SPACING_M
}

fn jitter(rng: &mut Rng) -> f64 {
    rng.range(-JITTER_M, JITTER_M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use glam::DVec2;
    use stride_test::stride_test;

    /// Every agent of a scene as `(start, goal)`, agent 0 first.
    fn walks(scene: &Scene) -> Vec<(DVec2, DVec2)> {
        std::iter::once((scene.agent.position, scene.goal))
            .chain(scene.agents.iter().map(|a| (a.position, a.goal)))
            .map(|(p, g)| (DVec2::from(p), DVec2::from(g)))
            .collect()
    }

    fn shapes(scene: &Scene) -> Vec<Shape> {
        scene.obstacles.iter().map(|o| o.shape().unwrap()).collect()
    }

    fn spec(scenario: Scenario, agents: usize, seed: u64) -> ScenarioSpec {
        ScenarioSpec {
            scenario,
            agents,
            obstacles: false,
            seed,
        }
    }

    fn no_preset(_: Density) -> crate::Result<Scene> {
        panic!("not a preset scenario")
    }

    fn min_spacing(points: &[DVec2]) -> f64 {
        let mut best = f64::INFINITY;
        for (i, p) in points.iter().enumerate() {
            for q in &points[i + 1..] {
                best = best.min(p.distance(*q));
            }
        }
        best
    }

    #[stride_test]
    fn the_circle_puts_every_agent_opposite_its_goal() {
        for (n, radius) in [(24, 10.0), (48, 14.0), (1, 10.0), (34, 10.0), (100, 29.167)] {
            let scene = circle(n, false, 0);
            let w = walks(&scene);
            assert_eq!(w.len(), n);
            assert_eq!(circle_radius(n), radius);
            for (start, goal) in &w {
                assert_eq!(*goal, -*start, "the antipode, exactly");
                crate::assert_approx!(start.length(), radius, 1e-3);
            }
            let facing = DVec2::from_angle(scene.agent.heading_deg.to_radians());
            crate::assert_approx!(facing.dot(-w[0].0.normalize()), 1.0, 1e-9);
            if n > 1 {
                let arc = TAU * radius / n as f64;
                crate::assert_approx!(
                    min_spacing(&w.iter().map(|p| p.0).collect::<Vec<_>>()),
                    2.0 * radius * (arc / radius / 2.0).sin(),
                    2e-3
                );
            }
            assert!(scene.obstacles.is_empty());
        }
    }

    #[stride_test]
    fn the_circles_cylinders_stand_inside_clear_of_the_starts() {
        let scene = circle(24, true, 0);
        assert_eq!(scene.obstacles.len(), 4);
        let shapes = shapes(&scene);
        for (start, _) in walks(&scene) {
            for s in &shapes {
                assert!(s.signed_distance(start) > 4.0, "{start}");
            }
        }
        for o in &scene.obstacles {
            let Obstacle::Cylinder { center, radius } = o else {
                panic!("{o:?}")
            };
            assert_eq!(*radius, CIRCLE_CYLINDER_RADIUS_M);
            crate::assert_approx!(DVec2::from(*center).length(), 4.0, 1e-3);
        }
        // The middle itself stays open: the cylinders block some diameters, not all.
        assert!(shapes.iter().all(|s| s.signed_distance(DVec2::ZERO) > 2.0));
    }

    #[stride_test]
    fn crossing_flows_are_perpendicular_halves_that_meet_in_the_middle() {
        for n in [40, 7, 1, 2] {
            let scene = crossing(n, 3);
            let w = walks(&scene);
            assert_eq!(w.len(), n);
            let along_x = w
                .iter()
                .filter(|(s, g)| (g - s).y.abs() < 1e-9 && g.x > s.x)
                .count();
            let along_y = w
                .iter()
                .filter(|(s, g)| (g - s).x.abs() < 1e-9 && g.y > s.y)
                .count();
            assert_eq!(along_x, n.div_ceil(2), "n = {n}");
            assert_eq!(along_y, n / 2, "n = {n}");
            let lanes = block_shape(n.div_ceil(2)).0;
            let block_half = (lanes - 1) as f64 * BLOCK_SPACING_M / 2.0 + JITTER_M;
            for (s, g) in &w {
                // Every walk crosses the other flow's axis within the blocks' width: through
                // the middle.
                assert!(((s + g) / 2.0).length() <= block_half + 1e-9, "{s} -> {g}");
                assert!(s.distance(*g) >= 16.0 - 2.0 * JITTER_M, "{s} -> {g}");
            }
            if n > 1 {
                let starts: Vec<DVec2> = w.iter().map(|p| p.0).collect();
                assert!(min_spacing(&starts) >= BLOCK_SPACING_M - 2.0 * JITTER_M * 2f64.sqrt());
            }
        }
        assert_eq!(crossing(40, 3), crossing(40, 3));
        assert_ne!(crossing(40, 3), crossing(40, 4), "the seed moves the jitter");
    }

    #[stride_test]
    fn the_bottleneck_room_opens_only_through_its_door() {
        let scene = bottleneck(20, 1);
        let w = walks(&scene);
        assert_eq!(w.len(), 20);
        let shapes = shapes(&scene);
        assert_eq!(shapes.len(), 5);
        // The door: 1.5 m between the two pieces of the door wall, wider than an agent's disk
        // (0.6 m) with room to spare on either side of its path.
        crate::assert_approx!(shapes[0].distance_to(&shapes[1]), DOOR_WIDTH_M, 1e-9);
        // An agent (radius 0.3 m) in the middle of the door keeps 0.45 m to either side: more
        // than the look-ahead's 0.15 m moving margin.
        let agent_radius = 0.3;
        let door = DVec2::new(WALL_THICKNESS_M / 2.0, 0.0);
        for s in &shapes {
            assert!(s.signed_distance(door) - agent_radius >= 0.45 - 1e-9);
        }
        for (start, goal) in &w {
            assert!(
                start.x < 0.0 && goal.x > 0.0 && goal.y == start.y,
                "{start} -> {goal}"
            );
            for s in &shapes {
                assert!(s.signed_distance(*start) >= 0.8, "start {start} against a wall");
                assert!(s.signed_distance(*goal) >= 0.3, "goal {goal} in a wall");
            }
        }
        // Closed elsewhere: points on the room's outline other than the door are in walls.
        let (half, depth) = room_size(5, 4);
        assert!(w.iter().all(|p| p.0.y.abs() < half - 0.8 && -p.0.x < depth - 0.8));
        for probe in [
            DVec2::new(0.1, half),
            DVec2::new(0.1, -DOOR_WIDTH_M / 2.0 - 0.05),
            DVec2::new(-depth - 0.15, 0.0),
            DVec2::new(-depth - 0.1, half + 0.1),
            DVec2::new(-depth / 2.0, half + 0.15),
            DVec2::new(-depth / 2.0, -half - 0.15),
        ] {
            assert!(
                shapes.iter().any(|s| s.signed_distance(probe) <= 0.0),
                "gap at {probe}"
            );
        }
        assert_eq!(bottleneck(20, 1), bottleneck(20, 1));
        assert_ne!(bottleneck(20, 1).agents, bottleneck(20, 2).agents);
        assert_eq!(bottleneck(1, 1).agents.len(), 0);
    }

    #[stride_test]
    fn names_sizes_and_seeds_are_checked() {
        for s in Scenario::ALL {
            assert_eq!(Scenario::from_name(s.name()).unwrap(), s);
        }
        let e = Scenario::from_name("swirl").unwrap_err().to_string();
        assert!(e.contains("swirl") && e.contains("preset-cluttered"), "{e}");
        let bad = [
            spec(Scenario::Circle, 0, 1),
            spec(Scenario::Circle, MAX_SCENARIO_AGENTS + 1, 1),
            spec(Scenario::Preset(Density::Sparse), MAX_PRESET_AGENTS + 1, 1),
            spec(Scenario::Crossing, 4, u64::from(u32::MAX) + 1),
            ScenarioSpec {
                obstacles: true,
                ..spec(Scenario::Bottleneck, 4, 1)
            },
        ];
        for b in bad {
            let e = b.scene(&no_preset).unwrap_err().to_string();
            assert!(!e.is_empty(), "{b:?}");
        }
        let e = spec(Scenario::Circle, 0, 1).validate().unwrap_err().to_string();
        assert_eq!(e, "circle: agents 0 must be between 1 and 2001");
        let big = spec(Scenario::Circle, MAX_SCENARIO_AGENTS, 1)
            .scene(&no_preset)
            .unwrap();
        assert_eq!(big.agents.len(), MAX_AGENTS);
    }

    #[stride_test]
    fn a_preset_scenario_is_the_preset_with_a_seeded_crowd() {
        let base = crate::scene::generator::generate(Density::Sparse, 2);
        let preset = |d: Density| {
            assert_eq!(d, Density::Sparse);
            Ok(base.clone())
        };
        let s = spec(Scenario::Preset(Density::Sparse), 12, 5);
        let scene = s.scene(&preset).unwrap();
        assert_eq!(scene.agents.len(), 11);
        assert_eq!(scene.obstacles, base.obstacles);
        assert_eq!((scene.agent.clone(), scene.goal), (base.agent.clone(), base.goal));
        assert_eq!(scene, with_crowd(&base, 11, 5));
        assert_ne!(
            spec(Scenario::Preset(Density::Sparse), 12, 6)
                .scene(&preset)
                .unwrap(),
            scene
        );
        // A scene too full for the crowd is refused, not silently smaller.
        let mut full = base.clone();
        full.obstacles = vec![Obstacle::Cylinder {
            center: [0.0, 0.0],
            radius: 9.5,
        }];
        let e = preset_crowd(&full, 150, 1).unwrap_err().to_string();
        assert!(e.contains("has room for"), "{e}");
    }
}
