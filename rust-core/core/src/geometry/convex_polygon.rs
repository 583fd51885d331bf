//! Convex polygons (counter-clockwise vertices) and the convex hull of a point set.
//!
//! The free functions work on any counter-clockwise convex vertex slice, so oriented boxes
//! reuse them through their four corners without allocating.

use glam::DVec2;

/// Relative tolerance for convexity and collinearity tests, scaled by the polygon's size so
/// that centimetre and kilometre polygons behave alike.
const REL_EPS: f64 = 1e-12;

/// A convex polygon with counter-clockwise vertices, no repeated or collinear vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<DVec2>,
}

impl ConvexPolygon {
    /// Builds a polygon from vertices in either winding; errors when fewer than three
    /// distinct points, non-finite, zero area, or not convex (the message says which vertex).
    pub fn new(points: &[DVec2]) -> crate::Result<ConvexPolygon> {
        if points.iter().any(|p| !p.is_finite()) {
            crate::bail!("polygon has a non-finite vertex");
        }
        // Drop consecutive duplicates (including last == first, a common closed-ring habit).
        let mut v: Vec<DVec2> = Vec::with_capacity(points.len());
        for &p in points {
            if v.last() != Some(&p) {
                v.push(p);
            }
        }
        while v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            crate::bail!("polygon needs at least 3 distinct vertices, got {}", v.len());
        }
        let area2 = signed_area2(&v);
        let scale = extent(&v);
        if area2.abs() <= REL_EPS * scale * scale {
            crate::bail!("polygon has zero area");
        }
        if area2 < 0.0 {
            v.reverse();
        }
        let n = v.len();
        // Remove collinear vertices, then require every turn to be a left turn.
        let mut kept: Vec<DVec2> = Vec::with_capacity(n);
        for i in 0..n {
            let prev = v[(i + n - 1) % n];
            let next = v[(i + 1) % n];
            let turn = (v[i] - prev).perp_dot(next - v[i]);
            if turn.abs() <= REL_EPS * scale * scale {
                continue;
            }
            if turn < 0.0 {
                crate::bail!("polygon is not convex at vertex {i}");
            }
            kept.push(v[i]);
        }
        // A star-shaped loop that winds twice has only left turns; total turning catches it.
        let mut turning = 0.0;
        let m = kept.len();
        for i in 0..m {
            let a = kept[(i + 1) % m] - kept[i];
            let b = kept[(i + 2) % m] - kept[(i + 1) % m];
            turning += libm::atan2(a.perp_dot(b), a.dot(b));
        }
        if (turning - std::f64::consts::TAU).abs() > 1e-6 {
            crate::bail!("polygon is not simple (its edges wind more than once)");
        }
        Ok(ConvexPolygon { vertices: kept })
    }

    /// The convex hull of `points` as a polygon (errors when the points are collinear).
    pub fn hull(points: &[DVec2]) -> crate::Result<ConvexPolygon> {
        ConvexPolygon::new(&convex_hull(points))
    }

    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    pub fn signed_distance(&self, p: DVec2) -> f64 {
        signed_distance(&self.vertices, p)
    }

    pub fn nearest_surface_point(&self, p: DVec2) -> DVec2 {
        nearest_surface_point(&self.vertices, p)
    }

    pub fn ray_cast(&self, origin: DVec2, dir: DVec2, max_t: f64) -> Option<f64> {
        ray_cast(&self.vertices, origin, dir, max_t)
    }

    pub fn aabb(&self) -> (DVec2, DVec2) {
        aabb(&self.vertices)
    }
}

/// Twice the signed area (positive for counter-clockwise).
pub fn signed_area2(v: &[DVec2]) -> f64 {
    let n = v.len();
    (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum()
}

fn extent(v: &[DVec2]) -> f64 {
    let (lo, hi) = aabb(v);
    (hi - lo).max_element().max(1e-300)
}

pub fn aabb(v: &[DVec2]) -> (DVec2, DVec2) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for &p in v {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo, hi)
}

/// Nearest point of segment `a`-`b` to `p`.
pub fn nearest_on_segment(a: DVec2, b: DVec2, p: DVec2) -> DVec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    a + ab * t
}

/// Signed distance from `p` to a counter-clockwise convex polygon (negative inside).
pub fn signed_distance(v: &[DVec2], p: DVec2) -> f64 {
    let n = v.len();
    let mut inside = true;
    let mut best2 = f64::INFINITY;
    // Inside: the distance is the smallest edge-line distance (all are <= 0 in a convex shape).
    let mut max_plane = f64::NEG_INFINITY;
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        let edge = b - a;
        let len = edge.length();
        // Outward normal of a counter-clockwise edge is the edge rotated clockwise.
        let plane = -(edge.perp_dot(p - a) / len);
        if plane > 0.0 {
            inside = false;
        }
        max_plane = max_plane.max(plane);
        let q = nearest_on_segment(a, b, p);
        best2 = best2.min((p - q).length_squared());
    }
    if inside {
        max_plane
    } else {
        best2.sqrt()
    }
}

/// Nearest point on the boundary of a counter-clockwise convex polygon.
pub fn nearest_surface_point(v: &[DVec2], p: DVec2) -> DVec2 {
    let n = v.len();
    let mut best = v[0];
    let mut best2 = f64::INFINITY;
    for i in 0..n {
        let q = nearest_on_segment(v[i], v[(i + 1) % n], p);
        let d2 = (p - q).length_squared();
        if d2 < best2 {
            best2 = d2;
            best = q;
        }
    }
    best
}

/// First `t` in `[0, max_t]` where `origin + t * dir` enters the polygon (0 when it starts
/// inside), by Cyrus-Beck clipping against each edge's half-plane.
pub fn ray_cast(v: &[DVec2], origin: DVec2, dir: DVec2, max_t: f64) -> Option<f64> {
    let (t_in, t_out) = clip_segment(v, origin, dir, 0.0, max_t, 0.0)?;
    if t_in <= t_out {
        Some(t_in)
    } else {
        None
    }
}

/// Clips the parameter interval `[t0, t1]` of `origin + t * dir` to the polygon shrunk by
/// `shrink` metres; `None` when the line misses it.
pub fn clip_segment(
    v: &[DVec2],
    origin: DVec2,
    dir: DVec2,
    t0: f64,
    t1: f64,
    shrink: f64,
) -> Option<(f64, f64)> {
    let n = v.len();
    let (mut lo, mut hi) = (t0, t1);
    for i in 0..n {
        let a = v[i];
        let edge = v[(i + 1) % n] - a;
        let len = edge.length();
        if len == 0.0 {
            continue;
        }
        let normal = DVec2::new(edge.y, -edge.x) / len;
        // Inside the half-plane where normal . (x - a) <= -shrink.
        let dist = normal.dot(origin - a) + shrink;
        let rate = normal.dot(dir);
        if rate == 0.0 {
            if dist > 0.0 {
                return None;
            }
            continue;
        }
        let t = -dist / rate;
        if rate < 0.0 {
            lo = lo.max(t);
        } else {
            hi = hi.min(t);
        }
        if lo > hi {
            return None;
        }
    }
    Some((lo, hi))
}

/// First `t` in `[0, max_t]` where a disk of `radius` moving along `origin + t * dir` (unit
/// `dir`) touches the polygon: the ray against the polygon grown by the disk, i.e. the edges
/// pushed out by `radius` and a circle at each vertex (exact, not approximated).
pub fn sweep_circle(v: &[DVec2], origin: DVec2, dir: DVec2, radius: f64, max_t: f64) -> Option<f64> {
    if signed_distance(v, origin) <= radius {
        return Some(0.0);
    }
    let n = v.len();
    let mut best: Option<f64> = None;
    let mut keep = |t: f64| {
        if (0.0..=max_t).contains(&t) && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    };
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        let edge = b - a;
        let len = edge.length();
        if len > 0.0 {
            let normal = DVec2::new(edge.y, -edge.x) / len;
            let rate = normal.dot(dir);
            if rate < 0.0 {
                // Approaching the pushed-out edge line from outside.
                let t = (normal.dot(origin - a) - radius) / -rate;
                let hit = origin + dir * t - normal * radius;
                let s = (hit - a).dot(edge) / (len * len);
                if (0.0..=1.0).contains(&s) {
                    keep(t);
                }
            }
        }
        if let Some(t) = ray_circle(origin, dir, a, radius) {
            keep(t);
        }
    }
    best
}

/// First non-negative `t` where `origin + t * dir` (unit `dir`) meets a circle; 0 inside.
pub fn ray_circle(origin: DVec2, dir: DVec2, center: DVec2, radius: f64) -> Option<f64> {
    let m = origin - center;
    let c = m.length_squared() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = m.dot(dir);
    if b >= 0.0 {
        return None;
    }
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    // -b - sqrt(disc) loses precision when b^2 >> c; c / (-b + sqrt(disc)) does not.
    Some(c / (-b + disc.sqrt()))
}

/// Convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
/// Non-finite points are ignored. Fewer than three distinct points come back as they are.
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut pts: Vec<DVec2> = points.iter().copied().filter(|p| p.is_finite()).collect();
    super::sort::sort_by(&mut pts, |a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<DVec2> = Vec::with_capacity(pts.len() + 1);
    // Lower chain left to right, then upper chain right to left; pop while the last turn is
    // not strictly left. The upper chain never pops into the finished lower chain.
    for &p in &pts {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower_len = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower_len && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop(); // the first point is repeated at the end
    hull
}
