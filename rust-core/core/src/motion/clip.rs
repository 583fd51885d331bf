//! Animation clips resampled at a fixed frame rate: every importer (glTF with LINEAR, STEP or
//! CUBICSPLINE keys, BVH) and the synthesiser produce this one form, so the database and the
//! simulation never deal with key formats.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// A clip of `frames` poses sampled every `1 / fps` seconds. Joint data is row-major:
/// frame `f`, joint `j` is at index `f * joint_count + j`. Joint 0's translation carries the
/// root motion (world-space displacement of the hips), as in glTF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clip {
    pub name: String,
    pub fps: f32,
    pub frames: usize,
    pub joint_count: usize,
    /// Local rotation of every joint at every frame.
    pub rotations: Vec<Quat>,
    /// Local translation of every joint at every frame.
    pub translations: Vec<Vec3>,
    /// Whether the clip is meant to loop (walk cycles) or to play once (start, stop).
    pub looping: bool,
}

impl Clip {
    pub fn duration(&self) -> f32 {
        if self.frames < 2 {
            0.0
        } else {
            (self.frames - 1) as f32 / self.fps
        }
    }

    pub fn rotation(&self, frame: usize, joint: usize) -> Quat {
        self.rotations[frame * self.joint_count + joint]
    }

    pub fn translation(&self, frame: usize, joint: usize) -> Vec3 {
        self.translations[frame * self.joint_count + joint]
    }

    /// Checks sizes and finiteness so that later indexing cannot fail.
    pub fn validate(&self) -> crate::Result<()> {
        let n = self.frames * self.joint_count;
        if !(self.fps.is_finite() && self.fps > 0.0) {
            crate::bail!(
                "clip '{}': frame rate {} is not a positive number",
                self.name,
                self.fps
            );
        }
        if self.rotations.len() != n || self.translations.len() != n {
            crate::bail!(
                "clip '{}': expected {n} samples ({} frames x {} joints), found {} rotations and {} translations",
                self.name,
                self.frames,
                self.joint_count,
                self.rotations.len(),
                self.translations.len()
            );
        }
        if self.rotations.iter().any(|q| !q.is_finite()) || self.translations.iter().any(|t| !t.is_finite()) {
            crate::bail!("clip '{}': contains a non-finite value", self.name);
        }
        Ok(())
    }
}
