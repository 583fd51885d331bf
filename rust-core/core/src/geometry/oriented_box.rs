//! Boxes of any rotation on the ground plane.

use glam::DVec2;

use super::convex_polygon;

/// A rectangle with centre, half extents along its own axes and a rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedBox {
    pub center: DVec2,
    pub half_extents: DVec2,
    /// Unit vector of the box's own x axis (cos, sin of the rotation).
    pub axis: DVec2,
}

impl OrientedBox {
    /// `size` is the full extent along the box's x and y axes, `rotation_deg` counter-clockwise.
    pub fn new(center: DVec2, size: DVec2, rotation_deg: f64) -> OrientedBox {
        let (s, c) = libm::sincos(rotation_deg.to_radians());
        OrientedBox {
            center,
            half_extents: size * 0.5,
            axis: DVec2::new(c, s),
        }
    }

    fn to_local(self, p: DVec2) -> DVec2 {
        let d = p - self.center;
        DVec2::new(d.dot(self.axis), d.dot(self.axis.perp()))
    }

    fn to_world(self, q: DVec2) -> DVec2 {
        self.center + self.axis * q.x + self.axis.perp() * q.y
    }

    /// Corners counter-clockwise.
    pub fn corners(&self) -> [DVec2; 4] {
        let h = self.half_extents;
        [
            self.to_world(DVec2::new(-h.x, -h.y)),
            self.to_world(DVec2::new(h.x, -h.y)),
            self.to_world(DVec2::new(h.x, h.y)),
            self.to_world(DVec2::new(-h.x, h.y)),
        ]
    }

    /// Exact signed distance (negative inside), the classic box SDF in the box's frame.
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        let q = self.to_local(p).abs() - self.half_extents;
        q.max(DVec2::ZERO).length() + q.x.max(q.y).min(0.0)
    }

    pub fn nearest_surface_point(&self, p: DVec2) -> DVec2 {
        let local = self.to_local(p);
        let h = self.half_extents;
        let clamped = local.clamp(-h, h);
        if clamped != local {
            return self.to_world(clamped);
        }
        // Inside: push out through the nearest face.
        let gap = h - local.abs();
        let mut q = local;
        if gap.x < gap.y {
            q.x = h.x.copysign(local.x);
        } else {
            q.y = h.y.copysign(local.y);
        }
        self.to_world(q)
    }

    /// Slab test in the box frame: first `t` in `[0, max_t]` (0 when starting inside).
    pub fn ray_cast(&self, origin: DVec2, dir: DVec2, max_t: f64) -> Option<f64> {
        let o = self.to_local(origin);
        let d = self.to_local(origin + dir) - o;
        let h = self.half_extents;
        let (mut lo, mut hi) = (0.0_f64, max_t);
        for axis in 0..2 {
            let (oa, da, ha) = (o[axis], d[axis], h[axis]);
            if da == 0.0 {
                if oa.abs() > ha {
                    return None;
                }
                continue;
            }
            let (mut t0, mut t1) = ((-ha - oa) / da, (ha - oa) / da);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            lo = lo.max(t0);
            hi = hi.min(t1);
            if lo > hi {
                return None;
            }
        }
        Some(lo)
    }

    pub fn sweep_circle(&self, origin: DVec2, dir: DVec2, radius: f64, max_t: f64) -> Option<f64> {
        convex_polygon::sweep_circle(&self.corners(), origin, dir, radius, max_t)
    }

    pub fn aabb(&self) -> (DVec2, DVec2) {
        let h = self.half_extents;
        let ex = DVec2::new(
            self.axis.x.abs() * h.x + self.axis.y.abs() * h.y,
            self.axis.y.abs() * h.x + self.axis.x.abs() * h.y,
        );
        (self.center - ex, self.center + ex)
    }
}
