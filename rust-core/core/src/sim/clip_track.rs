//! A clip's root trajectory and pose, prepared once so that the simulation can sample them at
//! any time without allocating: the ground track and heading of the root, the hips offset and
//! rotation relative to that heading frame, and which feet are planted.

use glam::{DVec2, Quat, Vec3};

use crate::motion::database::MotionDb;
use crate::motion::rotation::{acos_approx, yaw};

/// Root motion over one simulation step, in the heading frame at the step's start.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RootDelta {
    /// Metres along the facing direction.
    pub forward: f64,
    /// Metres to the left.
    pub left: f64,
    /// Heading change, radians, positive = left.
    pub yaw: f64,
}

impl RootDelta {
    /// The ground displacement of this step for a root heading whose sine and cosine are
    /// `sin` and `cos`: what the simulation adds to an agent's position, and what the
    /// look-ahead adds along a predicted path (one expression, so both round alike).
    #[inline]
    pub fn on_ground(self, sin: f64, cos: f64) -> DVec2 {
        DVec2::new(cos, sin) * self.forward + DVec2::new(-sin, cos) * self.left
    }

    /// `self * (1 - w) + other * w`.
    pub fn blend(self, other: RootDelta, w: f64) -> RootDelta {
        RootDelta {
            forward: self.forward + (other.forward - self.forward) * w,
            left: self.left + (other.left - self.left) * w,
            yaw: self.yaw + (other.yaw - self.yaw) * w,
        }
    }
}

#[derive(Debug, Clone)]
pub struct ClipTrack {
    fps: f64,
    frames: usize,
    /// Root ground position per frame, clip coordinates `(x, z)`.
    ground: Vec<[f64; 2]>,
    /// Root heading per frame, radians, 0 = facing +Z, positive = left, unwrapped.
    heading: Vec<f64>,
    /// Hips position relative to the root, in the root's heading frame (x left, y up, z forward).
    hips_offset: Vec<Vec3>,
    /// Hips rotation relative to the root's heading frame.
    hips_rotation: Vec<Quat>,
    /// `[left, right]` foot planted per frame.
    contacts: Vec<[bool; 2]>,
}

impl ClipTrack {
    /// Prepares clip `clip` of a database whose clips are attached.
    pub fn new(db: &MotionDb, clip: usize) -> crate::Result<ClipTrack> {
        let c = db
            .clips
            .get(clip)
            .ok_or_else(|| crate::Error::new(format!("clip {clip} has no samples attached")))?;
        let analysis = db
            .analysis(clip)
            .ok_or_else(|| crate::Error::new(format!("clip '{}' has no analysis attached", c.name)))?;
        if analysis.ground.len() != c.frames
            || analysis.heading.len() != c.frames
            || analysis.contacts.len() != c.frames
            || c.frames == 0
        {
            crate::bail!("clip '{}': trajectory, contacts and frames disagree", c.name);
        }
        let mut hips_offset = Vec::with_capacity(c.frames);
        let mut hips_rotation = Vec::with_capacity(c.frames);
        for f in 0..c.frames {
            let (g, h) = (analysis.ground[f], analysis.heading[f]);
            let to_local = yaw(-h as f32);
            let hips = c.translation(f, 0);
            let rel = Vec3::new(hips.x - g[0] as f32, hips.y, hips.z - g[1] as f32);
            hips_offset.push(to_local * rel);
            hips_rotation.push((to_local * c.rotation(f, 0)).normalize());
        }
        Ok(ClipTrack {
            fps: f64::from(c.fps),
            frames: c.frames,
            ground: analysis.ground.clone(),
            heading: analysis.heading.clone(),
            hips_offset,
            hips_rotation,
            contacts: analysis.contacts.clone(),
        })
    }

    pub fn duration(&self) -> f64 {
        (self.frames.saturating_sub(1)) as f64 / self.fps
    }

    /// Frame pair and blend factor at clip time `t`, clamped to the clip.
    fn frame_at(&self, t: f64) -> (usize, usize, f64) {
        if self.frames < 2 || !t.is_finite() {
            return (0, 0, 0.0);
        }
        let x = (t * self.fps).clamp(0.0, (self.frames - 1) as f64);
        // `x` is finite and not negative, so the cast's truncation is its floor (without
        // SSE4.1, `f64::floor` is a library call, and this runs several times per agent-step).
        let f0 = (x as usize).min(self.frames - 2);
        (f0, f0 + 1, x - f0 as f64)
    }

    /// Root position and heading at clip time `t`. Past the end of the clip the last frame's
    /// velocity continues, so that an interval fading out at the very end of a clip keeps
    /// moving instead of freezing.
    fn root_at(&self, t: f64) -> ([f64; 2], f64) {
        let end = self.duration();
        if t > end && self.frames >= 2 {
            let (a, b) = (self.frames - 2, self.frames - 1);
            let over = (t - end) * self.fps;
            let g = [
                self.ground[b][0] + (self.ground[b][0] - self.ground[a][0]) * over,
                self.ground[b][1] + (self.ground[b][1] - self.ground[a][1]) * over,
            ];
            return (g, self.heading[b] + (self.heading[b] - self.heading[a]) * over);
        }
        let (a, b, s) = self.frame_at(t);
        let g = [
            self.ground[a][0] + (self.ground[b][0] - self.ground[a][0]) * s,
            self.ground[a][1] + (self.ground[b][1] - self.ground[a][1]) * s,
        ];
        (g, self.heading[a] + (self.heading[b] - self.heading[a]) * s)
    }

    /// Root motion from clip time `t0` to `t1`, in the heading frame at `t0`.
    pub fn delta(&self, t0: f64, t1: f64) -> RootDelta {
        let (g0, h0) = self.root_at(t0);
        let (g1, h1) = self.root_at(t1);
        let (dx, dz) = (g1[0] - g0[0], g1[1] - g0[1]);
        // Facing at heading h is (sin h, cos h) in (x, z); the left of it is (cos h, -sin h).
        let (sin, cos) = libm::sincos(h0);
        RootDelta {
            forward: dx * sin + dz * cos,
            left: dx * cos - dz * sin,
            yaw: h1 - h0,
        }
    }

    /// Hips offset and rotation relative to the root frame at clip time `t`.
    pub fn hips_at(&self, t: f64) -> (Vec3, Quat) {
        let (a, b, s) = self.frame_at(t);
        self.hips_between(a, b, s as f32)
    }

    /// Hips offset and rotation relative to the root frame between frames `a` and `b` (blend
    /// factor `s`), as [`crate::motion::clip::Clip::frame_at`] gives them for the same clip.
    pub fn hips_between(&self, a: usize, b: usize, s: f32) -> (Vec3, Quat) {
        let (a, b) = (a.min(self.frames - 1), b.min(self.frames - 1));
        let offset = self.hips_offset[a].lerp(self.hips_offset[b], s);
        (offset, nlerp(self.hips_rotation[a], self.hips_rotation[b], s))
    }

    /// Planted feet at clip time `t` (nearest frame).
    pub fn contacts_at(&self, t: f64) -> [bool; 2] {
        let (a, b, s) = self.frame_at(t);
        self.contacts[if s < 0.5 { a } else { b }]
    }
}

/// Normalized linear interpolation along the shorter arc: `q` and `-q` are the same rotation,
/// so the second is flipped when the two lie in opposite hemispheres (otherwise the blend
/// would swing the long way round through a near-zero quaternion).
pub fn nlerp(a: Quat, b: Quat, t: f32) -> Quat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    let q = a * (1.0 - t) + b * t;
    let len = q.length();
    if len > 1e-6 {
        q / len
    } else {
        a
    }
}

/// Spherical linear interpolation along the shorter arc, normalized, in plain scalar `f32`
/// arithmetic. glam's `Quat::slerp` takes the sine from SSE2 code natively but from `libm`'s
/// `sinf` in WebAssembly: slower there (three library calls per joint) and not the same bits
/// as natively. Here the arc cosine is glam's DirectXMath polynomial and the sines a Taylor
/// polynomial, both only additions, multiplications and one square root, which IEEE 754 rounds
/// the same on every target (Rust never fuses them), so poses agree to the bit natively and in
/// the browser.
pub fn slerp(a: Quat, b: Quat, s: f32) -> Quat {
    let [ax, ay, az, aw] = a.to_array();
    let [mut bx, mut by, mut bz, mut bw] = b.to_array();
    let mut dot = ax * bx + ay * by + az * bz + aw * bw;
    // q and -q are the same rotation: take the end in the start's hemisphere.
    if dot < 0.0 {
        (bx, by, bz, bw, dot) = (-bx, -by, -bz, -bw, -dot);
    }
    // Nearly equal rotations: sin(theta) would be ~0, and the linear blend is exact enough.
    let (wa, wb) = if dot > 1.0 - f32::EPSILON {
        (1.0 - s, s)
    } else {
        let theta = acos_approx(dot);
        let inv = 1.0 / sin_approx(theta);
        (sin_approx((1.0 - s) * theta) * inv, sin_approx(s * theta) * inv)
    };
    let (x, y, z, w) = (
        ax * wa + bx * wb,
        ay * wa + by * wb,
        az * wa + bz * wb,
        aw * wa + bw * wb,
    );
    let len = (x * x + y * y + z * z + w * w).sqrt();
    if len > 1e-6 {
        Quat::from_xyzw(x / len, y / len, z / len, w / len)
    } else {
        a
    }
}

/// `sin(x)` for `x` in [0, pi/2]: the Taylor series to x^11 (truncation error below 6e-8 there,
/// under an `f32`'s rounding), evaluated in x^2 by Horner's rule. Always inlined: at the page's
/// opt-level "z" it was a call, three per joint and step (docs/benchmarks.md).
#[inline(always)]
fn sin_approx(x: f32) -> f32 {
    const C3: f32 = -1.0 / 6.0;
    const C5: f32 = 1.0 / 120.0;
    const C7: f32 = -1.0 / 5040.0;
    const C9: f32 = 1.0 / 362_880.0;
    const C11: f32 = -1.0 / 39_916_800.0;
    let x2 = x * x;
    x * (1.0 + x2 * (C3 + x2 * (C5 + x2 * (C7 + x2 * (C9 + x2 * C11)))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::rng::Rng;
    use stride_test::stride_test;

    fn random_rotation(rng: &mut Rng) -> Quat {
        let axis = Vec3::new(
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
        );
        Quat::from_axis_angle(axis.normalize_or(Vec3::Y), rng.range(-3.2, 3.2) as f32)
    }

    #[stride_test]
    fn scalar_slerp_matches_glam_and_keeps_unit_length() {
        let mut rng = Rng::new(17);
        for k in 0..5000 {
            let a = random_rotation(&mut rng);
            // Near pairs (adjacent frames) and far pairs, both hemispheres.
            let b = if k % 2 == 0 {
                (a * Quat::from_rotation_x(rng.range(-0.3, 0.3) as f32)).normalize()
            } else {
                random_rotation(&mut rng)
            };
            let b = if k % 3 == 0 { -b } else { b };
            let s = rng.next_f64() as f32;
            let ours = slerp(a, b, s);
            let glam = a.slerp(b, s).normalize();
            assert!((ours.length() - 1.0).abs() < 1e-6, "{ours}");
            // Same rotation (q and -q alike) within a few f32 roundings.
            assert!(ours.dot(glam).abs() > 1.0 - 1e-6, "{a} {b} {s}: {ours} vs {glam}");
        }
        assert_eq!(slerp(Quat::IDENTITY, Quat::IDENTITY, 0.3), Quat::IDENTITY);
        let quarter = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
        let half = slerp(Quat::IDENTITY, quarter, 0.5);
        assert!(half.angle_between(Quat::from_rotation_y(std::f32::consts::FRAC_PI_4)) < 1e-5);
    }
}
