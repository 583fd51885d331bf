//! The pose layout the page reads, owned here on the Rust side of the binding (its TypeScript
//! twin is `web/bridge/pose-buffer.ts`): for each agent, every joint's local rotation
//! `[x, y, z, w]` (joint 0: the hips relative to the character's root frame), then the hips
//! position `[x, y, z]` in that frame (x left, y up, z forward), then the local translation
//! `[x, y, z]` of each of the character's translated joints (`Character::translated_joints`,
//! in that order; none for the default character): `4 * joints + 3 + 3 * translated` floats.

use glam::{Quat, Vec3};
use js_sys::Float32Array;
use stride_core::sim::world::World;

#[derive(Debug)]
pub(crate) struct PoseBuffer {
    rotations: Vec<Quat>,
    translations: Vec<Vec3>,
    floats: Vec<f32>,
}

impl PoseBuffer {
    /// For a character of `joints` joints, `translated` of which the pose carries translations for.
    pub(crate) fn new(joints: usize, translated: usize) -> PoseBuffer {
        PoseBuffer {
            rotations: vec![Quat::IDENTITY; joints],
            translations: vec![Vec3::ZERO; translated],
            floats: Vec::new(),
        }
    }

    /// Floats per agent.
    pub(crate) fn stride(&self) -> usize {
        4 * self.rotations.len() + 3 + 3 * self.translations.len()
    }

    /// The poses of agents `0..count` of `world`, one after the other; empty when one of them
    /// has no pose (an agent index out of range, a skeleton of another size).
    pub(crate) fn poses(&mut self, world: &World, agents: std::ops::Range<usize>) -> Float32Array {
        self.floats.clear();
        self.floats.reserve(agents.len() * self.stride());
        let mut hips = Vec3::ZERO;
        for i in agents {
            if !world.pose(i, &mut hips, &mut self.rotations, &mut self.translations) {
                return Float32Array::new_with_length(0);
            }
            for q in &self.rotations {
                self.floats.extend(q.to_array());
            }
            self.floats.extend(hips.to_array());
            for t in &self.translations {
                self.floats.extend(t.to_array());
            }
        }
        Float32Array::from(self.floats.as_slice())
    }
}
