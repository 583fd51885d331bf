//! One start-to-goal task for the kinematic model: obstacle shapes, the agent's start pose and
//! the goal, from a scene or from the seeded generator. Seeds of training, evaluation and the
//! obstacle survey come from disjoint ranges, so held-out layouts are never trained on.

use glam::DVec2;

use super::kinematics::Pose;
use crate::geometry::Shape;
use crate::scene::document::Scene;
use crate::scene::generator::{generate, Density};

/// Most training layouts (their index takes 24 bits of the generator seed).
pub const MAX_TRAINING_LAYOUTS: u32 = 1 << 24;
/// Held-out evaluation layouts use generator seeds `EVAL_SEED_BASE + i`.
pub const EVAL_SEED_BASE: u64 = 0x4000_0000_0000_0000;
const TRAIN_SEED_BASE: u64 = 0x8000_0000_0000_0000;

#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub shapes: Vec<Shape>,
    pub start: Pose,
    pub goal: DVec2,
}

impl Layout {
    /// The main agent's task in `scene` (extra agents are ignored).
    pub fn from_scene(scene: &Scene) -> crate::Result<Layout> {
        let shapes = scene
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| o.shape().map_err(|e| e.context(format!("obstacles[{i}]"))))
            .collect::<crate::Result<Vec<_>>>()?;
        Ok(Layout {
            shapes,
            start: Pose {
                position: DVec2::from(scene.agent.position),
                heading_deg: scene.agent.heading_deg,
            },
            goal: DVec2::from(scene.goal),
        })
    }

    /// Generator seed of training layout `index` for training seed `seed`.
    pub fn training_seed(seed: u64, index: u32) -> u64 {
        TRAIN_SEED_BASE | ((seed & 0xFFFF_FFFF) << 24) | u64::from(index % MAX_TRAINING_LAYOUTS)
    }

    /// Training layout `index` of `density` for training seed `seed`.
    pub fn training(density: Density, seed: u64, index: u32) -> Layout {
        Self::generated(density, Self::training_seed(seed, index))
    }

    /// Held-out evaluation layout `index` of `density`.
    pub fn held_out(density: Density, index: u64) -> Layout {
        Self::generated(density, EVAL_SEED_BASE + index)
    }

    fn generated(density: Density, seed: u64) -> Layout {
        let scene = generate(density, seed);
        // Generated obstacles are boxes and cylinders, which always have an outline.
        let shapes = scene.obstacles.iter().filter_map(|o| o.shape().ok()).collect();
        Layout {
            shapes,
            start: Pose {
                position: DVec2::from(scene.agent.position),
                heading_deg: scene.agent.heading_deg,
            },
            goal: DVec2::from(scene.goal),
        }
    }
}
