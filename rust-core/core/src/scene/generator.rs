//! Seeded random scenes of the paper's environments (Fig. 2): boxes and cylinders, each in
//! three sizes, in a 20 m x 20 m area at three densities, with a collision-free path from start
//! to goal guaranteed (checked with the visibility graph).
//!
//! | density        | obstacles |
//! |----------------|-----------|
//! | sparse         | 8         |
//! | semi-cluttered | 16        |
//! | cluttered      | 28        |
//!
//! Sizes: cylinders of radius 0.3 / 0.6 / 1.0 m; boxes of 0.6 x 0.6 / 1.2 x 0.8 / 2.0 x 1.2 m
//! at a random rotation. Start on the left side (x = -9), goal on the right (x = +9), both with
//! at least 1.5 m of free space; obstacles keep a gap of at least 1.0 m between them so that
//! every passage fits a 0.6 m-wide agent with margin.

use glam::DVec2;

use super::document::{AgentStart, Obstacle, Scene, SCENE_VERSION};
use super::rng::Rng;
use crate::geometry::visibility::shortest_path_with;
use crate::geometry::Shape;

/// Half the side of the square area, m.
pub const HALF_AREA: f64 = 10.0;
/// Obstacle centres stay this far inside the area, m.
const CENTER_MARGIN: f64 = 1.5;
/// Free space around start and goal (surface distance), m.
pub const ENDPOINT_CLEARANCE: f64 = 1.5;
/// Smallest gap between two obstacles, m.
pub const MIN_GAP: f64 = 1.0;
/// Agent radius used for the path-existence check, m.
pub const CHECK_RADIUS: f64 = 0.3;
/// Cylinder radii, small / medium / large, m.
pub const CYLINDER_RADII: [f64; 3] = [0.3, 0.6, 1.0];
/// Box full sizes, small / medium / large, m.
pub const BOX_SIZES: [[f64; 2]; 3] = [[0.6, 0.6], [1.2, 0.8], [2.0, 1.2]];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Density {
    Sparse,
    SemiCluttered,
    Cluttered,
}

impl Density {
    pub const ALL: [Density; 3] = [Density::Sparse, Density::SemiCluttered, Density::Cluttered];

    pub fn name(self) -> &'static str {
        match self {
            Density::Sparse => "sparse",
            Density::SemiCluttered => "semi-cluttered",
            Density::Cluttered => "cluttered",
        }
    }

    pub fn from_name(name: &str) -> crate::Result<Density> {
        Density::ALL
            .into_iter()
            .find(|d| d.name() == name)
            .ok_or_else(|| {
                crate::Error::new(format!(
                    "unknown density {name:?} (sparse, semi-cluttered, cluttered)"
                ))
            })
    }

    pub fn obstacle_count(self) -> usize {
        match self {
            Density::Sparse => 8,
            Density::SemiCluttered => 16,
            Density::Cluttered => 28,
        }
    }
}

/// One of the paper's obstacles at `center`: a box or a cylinder in one of three sizes, a box
/// at a random rotation (passed through `rotation`, e.g. to round it). The draws come in a
/// fixed order (size, kind, rotation) so that a seed always gives the same obstacle.
pub(crate) fn paper_obstacle(rng: &mut Rng, center: [f64; 2], rotation: impl Fn(f64) -> f64) -> Obstacle {
    let size = rng.below(3);
    if rng.below(2) == 0 {
        Obstacle::Cylinder {
            center,
            radius: CYLINDER_RADII[size],
        }
    } else {
        Obstacle::Box {
            center,
            size: BOX_SIZES[size],
            rotation_deg: rotation(rng.range(0.0, 180.0)),
        }
    }
}

/// A random scene of `density`; the same seed always gives the same scene.
pub fn generate(density: Density, seed: u64) -> Scene {
    // Mixing the density into the stream keeps "seed 5" different across densities.
    let mut rng = Rng::new(seed ^ (density as u64 + 1).wrapping_mul(0xA076_1D64_78BD_642F));
    loop {
        if let Some(scene) = attempt(density, seed, &mut rng) {
            return scene;
        }
    }
}

fn attempt(density: Density, seed: u64, rng: &mut Rng) -> Option<Scene> {
    let start = DVec2::new(-HALF_AREA + 1.0, round_to(rng.range(-7.0, 7.0), 1e-3));
    let goal = DVec2::new(HALF_AREA - 1.0, round_to(rng.range(-7.0, 7.0), 1e-3));
    let to_goal = libm::atan2((goal - start).y, (goal - start).x).to_degrees();
    let heading_deg = round_to(to_goal + rng.range(-45.0, 45.0), 1e-3);
    let mut shapes: Vec<Shape> = Vec::new();
    let mut obstacles: Vec<Obstacle> = Vec::new();
    let wanted = density.obstacle_count();
    let mut tries = 0;
    while obstacles.len() < wanted && tries < 2000 {
        tries += 1;
        let lim = HALF_AREA - CENTER_MARGIN;
        // Coordinates rounded to millimetres so the preset files read cleanly and re-parse exactly.
        let center = [
            round_to(rng.range(-lim, lim), 1e-3),
            round_to(rng.range(-lim, lim), 1e-3),
        ];
        let obstacle = paper_obstacle(rng, center, |deg| round_to(deg, 0.1));
        let shape = obstacle.shape().ok()?;
        if shape.signed_distance(start) < ENDPOINT_CLEARANCE
            || shape.signed_distance(goal) < ENDPOINT_CLEARANCE
        {
            continue;
        }
        if shapes.iter().any(|s| s.distance_to(&shape) < MIN_GAP) {
            continue;
        }
        shapes.push(shape);
        obstacles.push(obstacle);
    }
    if obstacles.len() < wanted {
        return None;
    }
    // Coarse 8-sided outlines are more conservative than the 16 used for path_length_ratio.
    shortest_path_with(start, goal, &shapes, CHECK_RADIUS, 8)?;
    Some(Scene {
        version: SCENE_VERSION,
        seed,
        agent: AgentStart {
            position: start.into(),
            heading_deg,
        },
        goal: goal.into(),
        obstacles,
        agents: Vec::new(),
        planner: None,
    })
}

/// `v` rounded to a multiple of `step` (a power of ten below 1), as the nearest double to the
/// decimal, so files read cleanly and re-parse exactly.
pub(crate) fn round_to(v: f64, step: f64) -> f64 {
    // Divide by the inverse step: k / 1000 rounds to the double nearest the decimal k/1000.
    (v / step).round() / (1.0 / step).round()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shortest_path_length;
    use stride_test::stride_test;

    #[stride_test]
    fn scenes_are_valid_deterministic_and_passable() {
        for density in Density::ALL {
            for seed in 0..6 {
                let scene = generate(density, seed);
                assert_eq!(scene, generate(density, seed));
                scene.validate().unwrap();
                assert_eq!(scene.obstacles.len(), density.obstacle_count());
                let again = Scene::from_json(&scene.to_json()).unwrap();
                assert_eq!(again, scene, "JSON round trip");
                let shapes: Vec<Shape> = scene.obstacles.iter().map(|o| o.shape().unwrap()).collect();
                let start = DVec2::from(scene.agent.position);
                let goal = DVec2::from(scene.goal);
                for s in &shapes {
                    assert!(s.signed_distance(start) >= ENDPOINT_CLEARANCE);
                    assert!(s.signed_distance(goal) >= ENDPOINT_CLEARANCE);
                }
                let len = shortest_path_length(start, goal, &shapes, CHECK_RADIUS).unwrap();
                assert!(len >= (goal - start).length() - 1e-9);
            }
        }
        assert_ne!(generate(Density::Sparse, 1), generate(Density::Sparse, 2));
        assert_ne!(
            generate(Density::Sparse, 1).obstacles,
            generate(Density::Cluttered, 1).obstacles
        );
    }

    #[cfg(not(target_family = "wasm"))]
    #[test]
    fn preset_scene_files_are_the_generator_at_seed_2026() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public/scenes");
        for density in Density::ALL {
            let path = dir.join(format!("{}.json", density.name()));
            let text = std::fs::read_to_string(&path).unwrap();
            let scene = Scene::from_json(&text).unwrap();
            assert_eq!(
                scene,
                generate(density, 2026),
                "{} is stale: regenerate with `stride scene-gen`",
                path.display()
            );
        }
    }

    #[stride_test]
    fn density_names() {
        for d in Density::ALL {
            assert_eq!(Density::from_name(d.name()).unwrap(), d);
        }
        assert!(Density::from_name("dense").is_err());
    }
}
