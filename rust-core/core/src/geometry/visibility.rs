//! Shortest collision-free path for a disk among convex obstacles: a visibility graph over the
//! obstacles grown by the disk's radius, searched with A*. This is the denominator of
//! `path_length_ratio` (walked length over shortest collision-free length).
//!
//! The grown outlines are polygons that *contain* the exact grown shapes (a circle becomes a
//! circumscribed regular polygon, a box or polygon the Minkowski sum with a circumscribed
//! polygon), so every path found is truly collision-free, and its length overestimates the
//! exact shortest length by at most about `1/cos(pi/n) - 1` of the detour (2% for n = 16).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::DVec2;

use super::convex_polygon::{aabb, clip_segment, convex_hull, signed_distance};
use super::shape::Shape;

/// Sides of the polygon that replaces each circle (and each rounded box corner).
pub const OUTLINE_SEGMENTS: usize = 16;

/// How far a segment may run inside an outline and still count as touching its boundary, m.
/// Edges along a grown outline lie exactly on it; round-off must not block them.
const BOUNDARY_EPS: f64 = 1e-9;

/// A counter-clockwise convex polygon containing `shape` grown by `radius`.
pub fn inflated_outline(shape: &Shape, radius: f64) -> Vec<DVec2> {
    inflated_outline_with(shape, radius, OUTLINE_SEGMENTS)
}

fn inflated_outline_with(shape: &Shape, radius: f64, segments: usize) -> Vec<DVec2> {
    let segments = segments.max(3);
    let radius = radius.max(0.0);
    // A regular n-gon of circumradius r / cos(pi / n) has inradius r: it contains the circle.
    let circumscribe = 1.0 / libm::cos(std::f64::consts::PI / segments as f64);
    let ring = |center: DVec2, r: f64| -> Vec<DVec2> {
        (0..segments)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / segments as f64;
                center + DVec2::new(libm::cos(a), libm::sin(a)) * (r * circumscribe)
            })
            .collect()
    };
    match shape {
        Shape::Circle { center, radius: r } => ring(*center, r + radius),
        Shape::Box(b) => minkowski_with_ring(&b.corners(), &ring(DVec2::ZERO, radius), radius),
        Shape::Polygon(p) => minkowski_with_ring(p.vertices(), &ring(DVec2::ZERO, radius), radius),
    }
}

fn minkowski_with_ring(vertices: &[DVec2], ring: &[DVec2], radius: f64) -> Vec<DVec2> {
    if radius == 0.0 {
        return vertices.to_vec();
    }
    let mut points = Vec::with_capacity(vertices.len() * ring.len());
    for &v in vertices {
        points.extend(ring.iter().map(|&q| v + q));
    }
    convex_hull(&points)
}

/// Length of the shortest path for a disk of `agent_radius` from `start` to `goal` among
/// `shapes`; `None` when start or goal is inside a grown obstacle or no path exists.
pub fn shortest_path_length(start: DVec2, goal: DVec2, shapes: &[Shape], agent_radius: f64) -> Option<f64> {
    shortest_path(start, goal, shapes, agent_radius)
        .map(|path| path.windows(2).map(|w| (w[1] - w[0]).length()).sum())
}

/// The shortest path itself (start, outline vertices, goal), see [`shortest_path_length`].
pub fn shortest_path(start: DVec2, goal: DVec2, shapes: &[Shape], agent_radius: f64) -> Option<Vec<DVec2>> {
    shortest_path_with(start, goal, shapes, agent_radius, OUTLINE_SEGMENTS)
}

/// As [`shortest_path`] with coarser or finer outlines (coarser is more conservative: a path
/// found with 8 sides exists with 16 too).
pub(crate) fn shortest_path_with(
    start: DVec2,
    goal: DVec2,
    shapes: &[Shape],
    agent_radius: f64,
    segments: usize,
) -> Option<Vec<DVec2>> {
    if !(start.is_finite() && goal.is_finite() && agent_radius.is_finite()) {
        return None;
    }
    let outlines: Vec<Outline> = shapes
        .iter()
        .map(|s| {
            let vertices = inflated_outline_with(s, agent_radius, segments);
            let (lo, hi) = aabb(&vertices);
            Outline { vertices, lo, hi }
        })
        .collect();
    let strictly_inside = |p: DVec2| outlines.iter().any(|o| o.contains_strictly(p));
    if strictly_inside(start) || strictly_inside(goal) {
        return None;
    }
    // Nodes: 0 = start, 1 = goal, then outline vertices not buried in another outline.
    let mut nodes = vec![
        Node {
            p: start,
            outline: usize::MAX,
            prev: start,
            next: start,
        },
        Node {
            p: goal,
            outline: usize::MAX,
            prev: goal,
            next: goal,
        },
    ];
    for (k, o) in outlines.iter().enumerate() {
        let n = o.vertices.len();
        for i in 0..n {
            let p = o.vertices[i];
            if outlines
                .iter()
                .enumerate()
                .any(|(j, other)| j != k && other.contains_strictly(p))
            {
                continue;
            }
            nodes.push(Node {
                p,
                outline: k,
                prev: o.vertices[(i + n - 1) % n],
                next: o.vertices[(i + 1) % n],
            });
        }
    }
    let visible = |a: usize, b: usize| -> bool {
        let (pa, pb) = (nodes[a].p, nodes[b].p);
        if !nodes[a].tangent_towards(pb) || !nodes[b].tangent_towards(pa) {
            return false;
        }
        let lo = pa.min(pb);
        let hi = pa.max(pb);
        outlines.iter().all(|o| !o.overlaps(lo, hi) || !o.blocks(pa, pb))
    };

    // A* with the straight-line distance to the goal (admissible and consistent).
    let n = nodes.len();
    let mut cost = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut done = vec![false; n];
    let mut open = BinaryHeap::new();
    cost[0] = 0.0;
    open.push(Open {
        f: (goal - start).length(),
        node: 0,
    });
    while let Some(Open { node: u, .. }) = open.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        if u == 1 {
            let mut path = vec![goal];
            let mut v = 1;
            while v != 0 {
                v = parent[v];
                path.push(nodes[v].p);
            }
            path.reverse();
            return Some(path);
        }
        for v in 1..n {
            if done[v] || v == u {
                continue;
            }
            let g = cost[u] + (nodes[v].p - nodes[u].p).length();
            if g >= cost[v] || !visible(u, v) {
                continue;
            }
            cost[v] = g;
            parent[v] = u;
            open.push(Open {
                f: g + (goal - nodes[v].p).length(),
                node: v,
            });
        }
    }
    None
}

struct Outline {
    vertices: Vec<DVec2>,
    lo: DVec2,
    hi: DVec2,
}

impl Outline {
    fn contains_strictly(&self, p: DVec2) -> bool {
        p.cmpge(self.lo).all() && p.cmple(self.hi).all() && signed_distance(&self.vertices, p) < -BOUNDARY_EPS
    }

    fn overlaps(&self, lo: DVec2, hi: DVec2) -> bool {
        lo.cmple(self.hi).all() && hi.cmpge(self.lo).all()
    }

    /// Does the segment pass through the interior (not just along the boundary)?
    fn blocks(&self, a: DVec2, b: DVec2) -> bool {
        match clip_segment(&self.vertices, a, b - a, 0.0, 1.0, BOUNDARY_EPS) {
            Some((t0, t1)) => (t1 - t0) * (b - a).length() > BOUNDARY_EPS,
            None => false,
        }
    }
}

struct Node {
    p: DVec2,
    /// The outline the vertex belongs to (`usize::MAX` for start and goal).
    outline: usize,
    prev: DVec2,
    next: DVec2,
}

impl Node {
    /// A taut shortest path only leaves a convex vertex along a line that keeps both of the
    /// vertex's neighbours on one side; other edges can never be on it, so skip testing them.
    fn tangent_towards(&self, target: DVec2) -> bool {
        if self.outline == usize::MAX {
            return true;
        }
        let d = target - self.p;
        let a = d.perp_dot(self.prev - self.p);
        let b = d.perp_dot(self.next - self.p);
        // Relative tolerance: collinear neighbours (an edge along the line) are fine.
        let tol = 1e-12 * d.length() * (self.next - self.prev).length();
        !(a > tol && b < -tol || a < -tol && b > tol)
    }
}

#[derive(PartialEq)]
struct Open {
    f: f64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on f; ties by node index so the search is deterministic.
        other.f.total_cmp(&self.f).then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx;
    use stride_test::stride_test;

    #[stride_test]
    fn free_space_is_a_straight_line() {
        let len = shortest_path_length(DVec2::ZERO, DVec2::new(3.0, 4.0), &[], 0.3).unwrap();
        assert_approx!(len, 5.0, 1e-12);
    }

    #[stride_test]
    fn detour_round_a_circle_is_close_to_the_exact_one() {
        // Exact: tangent, arc, tangent around a circle of radius R = 1 + 0.3 centred between.
        let (r_obs, r_agent, half) = (1.0, 0.3, 5.0);
        let shapes = [Shape::circle(DVec2::ZERO, r_obs)];
        let len =
            shortest_path_length(DVec2::new(-half, 0.0), DVec2::new(half, 0.0), &shapes, r_agent).unwrap();
        let big_r: f64 = r_obs + r_agent;
        let tangent = (half * half - big_r * big_r).sqrt();
        let arc = big_r * (std::f64::consts::PI - 2.0 * (big_r / half).acos());
        let exact = 2.0 * tangent + arc;
        assert!(len >= exact - 1e-9, "{len} < exact {exact}");
        assert!(len <= exact * 1.01, "{len} much longer than exact {exact}");
    }

    #[stride_test]
    fn path_round_a_wall_and_through_a_gap() {
        // A wall from y=-5 to 5 at x=0, thickness 0.2: around its end.
        let wall = Shape::oriented_box(DVec2::ZERO, DVec2::new(0.2, 10.0), 0.0);
        let path = shortest_path(
            DVec2::new(-2.0, 0.0),
            DVec2::new(2.0, 0.0),
            std::slice::from_ref(&wall),
            0.3,
        )
        .unwrap();
        let len: f64 = path.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        // Exact: tangent from the start to the 0.3 m circle at corner (-0.1, 5), arc to level,
        // across the 0.2 m top, and the mirror image down to the goal.
        let corner = DVec2::new(-0.1, 5.0) - DVec2::new(-2.0, 0.0);
        let d = corner.length();
        let tangent = (d * d - 0.09).sqrt();
        let arc = 0.3 * (corner.y.atan2(corner.x) + (0.3 / d).asin());
        let exact = 2.0 * (tangent + arc) + 0.2;
        assert!(
            len >= exact - 1e-9 && len <= exact * 1.01,
            "{len} vs exact {exact}"
        );
        for p in &path {
            assert!(wall.signed_distance(*p) >= 0.3 - 1e-9, "{p} too close");
        }
        // Two boxes leaving a 1 m gap at y in (-0.5, 0.5): the disk of radius 0.3 fits.
        let halves = [
            Shape::oriented_box(DVec2::new(0.0, 5.5), DVec2::new(0.2, 10.0), 0.0),
            Shape::oriented_box(DVec2::new(0.0, -5.5), DVec2::new(0.2, 10.0), 0.0),
        ];
        let len = shortest_path_length(DVec2::new(-2.0, 0.0), DVec2::new(2.0, 0.0), &halves, 0.3).unwrap();
        assert_approx!(len, 4.0, 1e-9);
        // A 0.5 m gap does not fit a 0.6 m disk: the way round is long.
        let narrow = [
            Shape::oriented_box(DVec2::new(0.0, 5.25), DVec2::new(0.2, 10.0), 0.0),
            Shape::oriented_box(DVec2::new(0.0, -5.25), DVec2::new(0.2, 10.0), 0.0),
        ];
        let len = shortest_path_length(DVec2::new(-2.0, 0.0), DVec2::new(2.0, 0.0), &narrow, 0.3).unwrap();
        assert!(len > 20.0, "{len}");
    }

    #[stride_test]
    fn no_path_when_enclosed_or_starting_inside() {
        let ring: Vec<Shape> = (0..12)
            .map(|k| {
                let a = k as f64 * 30.0;
                let c = DVec2::new(a.to_radians().cos(), a.to_radians().sin()) * 3.0;
                Shape::oriented_box(c, DVec2::new(0.3, 2.0), a)
            })
            .collect();
        assert!(shortest_path_length(DVec2::ZERO, DVec2::new(10.0, 0.0), &ring, 0.3).is_none());
        let inside = [Shape::circle(DVec2::ZERO, 1.0)];
        assert!(shortest_path_length(DVec2::new(0.5, 0.0), DVec2::new(5.0, 0.0), &inside, 0.3).is_none());
        assert!(shortest_path_length(DVec2::new(f64::NAN, 0.0), DVec2::new(5.0, 0.0), &[], 0.3).is_none());
    }
}
