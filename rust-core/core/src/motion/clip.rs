//! Animation clips resampled at a fixed frame rate: every importer (glTF with LINEAR, STEP or
//! CUBICSPLINE keys, BVH) and the synthesiser produce this one form, so the database and the
//! simulation never deal with key formats.

use glam::{Quat, Vec3};
use serde::Serialize;

/// A clip of `frames` poses sampled every `1 / fps` seconds. Joint data is row-major:
/// frame `f`, joint `j` is at index `f * joint_count + j`. Joint 0's translation carries the
/// root motion (world-space displacement of the hips), as in glTF.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// A clip read from a file (glTF or BVH): it plays once (that a take loops is found out
    /// later), and its sizes and numbers are checked ([`Clip::validate`]).
    pub fn imported(
        name: String,
        fps: f32,
        frames: usize,
        joint_count: usize,
        rotations: Vec<Quat>,
        translations: Vec<Vec3>,
    ) -> crate::Result<Clip> {
        let clip = Clip {
            name,
            fps,
            frames,
            joint_count,
            rotations,
            translations,
            looping: false,
        };
        clip.validate()?;
        Ok(clip)
    }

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

    /// Frame pair and blend factor for time `t` seconds, clamped to the clip.
    pub fn frame_at(&self, t: f64) -> (usize, usize, f32) {
        if self.frames < 2 || !t.is_finite() {
            return (0, 0, 0.0);
        }
        let x = (t * self.fps as f64).clamp(0.0, (self.frames - 1) as f64);
        // `x` is finite and not negative, so the cast's truncation is its floor (without
        // SSE4.1, `f64::floor` is a library call; the simulation samples clips every step).
        let f0 = (x as usize).min(self.frames - 2);
        (f0, f0 + 1, (x - f0 as f64) as f32)
    }

    /// Local rotation of `joint` at time `t` (seconds), interpolated along the shortest arc.
    pub fn sample_rotation(&self, t: f64, joint: usize) -> Quat {
        let (a, b, s) = self.frame_at(t);
        crate::motion::rotation::slerp(self.rotation(a, joint), self.rotation(b, joint), s).normalize()
    }

    /// Local translation of `joint` at time `t` (seconds), linearly interpolated.
    pub fn sample_translation(&self, t: f64, joint: usize) -> Vec3 {
        let (a, b, s) = self.frame_at(t);
        self.translation(a, joint).lerp(self.translation(b, joint), s)
    }

    /// A looping clip played twice in a row, with the root motion of the second cycle
    /// continuing from where the first ends (the root's last-frame transform relative to its
    /// first). Interval detection runs on this form so a step across the loop point is found
    /// whole; the sample at frame `frames - 1` is the loop seam.
    pub fn unrolled_twice(&self) -> Clip {
        if self.frames < 2 {
            return self.clone();
        }
        let n = self.frames;
        let j = self.joint_count;
        let last = n - 1;
        // Cycle transform C with root(last) = C * root(0); yaw only, so the second cycle stays
        // upright even when the first and last root tilts differ slightly.
        let r0 = self.rotation(0, 0);
        let r1 = self.rotation(last, 0);
        let yaw = crate::motion::heading::yaw_of(r1 * r0.inverse());
        let c_rot = crate::motion::rotation::yaw(yaw);
        let t0 = self.translation(0, 0);
        let t1 = self.translation(last, 0);
        let mut rotations = Vec::with_capacity((2 * last + 1) * j);
        let mut translations = Vec::with_capacity((2 * last + 1) * j);
        rotations.extend_from_slice(&self.rotations);
        translations.extend_from_slice(&self.translations);
        for f in 1..n {
            for k in 0..j {
                if k == 0 {
                    let t = self.translation(f, 0);
                    let rel = c_rot * Vec3::new(t.x - t0.x, 0.0, t.z - t0.z);
                    translations.push(Vec3::new(t1.x + rel.x, t.y, t1.z + rel.z));
                    rotations.push((c_rot * self.rotation(f, 0)).normalize());
                } else {
                    translations.push(self.translation(f, k));
                    rotations.push(self.rotation(f, k));
                }
            }
        }
        Clip {
            name: self.name.clone(),
            fps: self.fps,
            frames: 2 * last + 1,
            joint_count: j,
            rotations,
            translations,
            looping: self.looping,
        }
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
