//! One obstacle outline: a circle (cylinder seen from above), an oriented box or a convex
//! polygon, with the queries perception, collision and path search need.

use glam::DVec2;

use super::convex_polygon::{self, ConvexPolygon};
use super::oriented_box::OrientedBox;

#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Circle { center: DVec2, radius: f64 },
    Box(OrientedBox),
    Polygon(ConvexPolygon),
}

impl Shape {
    pub fn circle(center: DVec2, radius: f64) -> Shape {
        Shape::Circle { center, radius }
    }

    /// `size` is the full extent along the box's own axes, `rotation_deg` counter-clockwise.
    pub fn oriented_box(center: DVec2, size: DVec2, rotation_deg: f64) -> Shape {
        Shape::Box(OrientedBox::new(center, size, rotation_deg))
    }

    /// Signed distance from `p` to the outline: positive outside, negative inside.
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        match self {
            Shape::Circle { center, radius } => (p - *center).length() - radius,
            Shape::Box(b) => b.signed_distance(p),
            Shape::Polygon(poly) => poly.signed_distance(p),
        }
    }

    /// The point of the outline nearest to `p` (from inside too).
    pub fn nearest_surface_point(&self, p: DVec2) -> DVec2 {
        match self {
            Shape::Circle { center, radius } => {
                let d = p - *center;
                let len = d.length();
                // At the exact centre every boundary point is nearest; pick +x deterministically.
                let dir = if len > 0.0 { d / len } else { DVec2::X };
                *center + dir * *radius
            }
            Shape::Box(b) => b.nearest_surface_point(p),
            Shape::Polygon(poly) => poly.nearest_surface_point(p),
        }
    }

    /// Does a disk (the agent's capsule seen from above) of `radius` at `p` touch the shape?
    pub fn collides_with_circle(&self, p: DVec2, radius: f64) -> bool {
        self.signed_distance(p) < radius
    }

    /// First distance along the ray `origin + t * dir` (`dir` unit) that hits the shape,
    /// within `max_t`; 0 when the origin is inside.
    pub fn ray_cast(&self, origin: DVec2, dir: DVec2, max_t: f64) -> Option<f64> {
        let t = match self {
            Shape::Circle { center, radius } => convex_polygon::ray_circle(origin, dir, *center, *radius),
            Shape::Box(b) => b.ray_cast(origin, dir, max_t),
            Shape::Polygon(poly) => poly.ray_cast(origin, dir, max_t),
        }?;
        (t <= max_t).then_some(t)
    }

    /// First distance a disk of `radius` can move along `dir` (unit) before touching the
    /// shape, within `max_t`; 0 when it already touches.
    pub fn sweep_circle(&self, origin: DVec2, dir: DVec2, radius: f64, max_t: f64) -> Option<f64> {
        let t = match self {
            Shape::Circle { center, radius: r } => {
                convex_polygon::ray_circle(origin, dir, *center, r + radius)
            }
            Shape::Box(b) => b.sweep_circle(origin, dir, radius, max_t),
            Shape::Polygon(poly) => convex_polygon::sweep_circle(poly.vertices(), origin, dir, radius, max_t),
        }?;
        (t <= max_t).then_some(t)
    }

    /// Axis-aligned bounds `(min, max)`.
    pub fn aabb(&self) -> (DVec2, DVec2) {
        match self {
            Shape::Circle { center, radius } => (*center - *radius, *center + *radius),
            Shape::Box(b) => b.aabb(),
            Shape::Polygon(poly) => poly.aabb(),
        }
    }

    /// Distance between the outlines of two shapes, 0 when they touch or overlap.
    pub fn distance_to(&self, other: &Shape) -> f64 {
        match (self, other) {
            // Exact for a circle against anything: the other's distance from the centre.
            (Shape::Circle { center, radius }, o) | (o, Shape::Circle { center, radius }) => {
                (o.signed_distance(*center) - radius).max(0.0)
            }
            _ => {
                // Two convex polygons: apart, the gap is reached at a vertex of one of them;
                // overlapping, a vertex lies inside or two edges cross (the "plus" case).
                let (a, b) = (self.outline(), other.outline());
                if edges_cross(&a, &b) {
                    return 0.0;
                }
                let ab = a
                    .iter()
                    .map(|&v| other.signed_distance(v))
                    .fold(f64::INFINITY, f64::min);
                let ba = b
                    .iter()
                    .map(|&v| self.signed_distance(v))
                    .fold(f64::INFINITY, f64::min);
                ab.min(ba).max(0.0)
            }
        }
    }

    /// The polygon outline (a circle gives its 16-gon inscribed vertices).
    fn outline(&self) -> Vec<DVec2> {
        match self {
            Shape::Circle { center, radius } => (0..16)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 16.0;
                    *center + DVec2::new(libm::cos(a), libm::sin(a)) * *radius
                })
                .collect(),
            Shape::Box(b) => b.corners().to_vec(),
            Shape::Polygon(p) => p.vertices().to_vec(),
        }
    }

    /// A point inside the shape (its centre, or the vertex centroid for a polygon).
    pub fn centroid(&self) -> DVec2 {
        match self {
            Shape::Circle { center, .. } => *center,
            Shape::Box(b) => b.center,
            Shape::Polygon(poly) => {
                let v = poly.vertices();
                v.iter().copied().sum::<DVec2>() / v.len() as f64
            }
        }
    }
}

fn edges_cross(a: &[DVec2], b: &[DVec2]) -> bool {
    let cross = |o: DVec2, p: DVec2, q: DVec2| (p - o).perp_dot(q - o);
    for i in 0..a.len() {
        let (p1, p2) = (a[i], a[(i + 1) % a.len()]);
        for j in 0..b.len() {
            let (q1, q2) = (b[j], b[(j + 1) % b.len()]);
            let d1 = cross(q1, q2, p1);
            let d2 = cross(q1, q2, p2);
            let d3 = cross(p1, p2, q1);
            let d4 = cross(p1, p2, q2);
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx;
    use stride_test::stride_test;

    fn shapes() -> Vec<Shape> {
        vec![
            Shape::circle(DVec2::new(1.0, 2.0), 0.5),
            Shape::oriented_box(DVec2::new(-1.0, 0.5), DVec2::new(2.0, 1.0), 30.0),
            Shape::Polygon(
                ConvexPolygon::new(&[DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(1.0, 1.5)])
                    .unwrap(),
            ),
        ]
    }

    #[stride_test]
    fn box_distance_matches_its_polygon() {
        // A rotated box and the polygon of its corners must agree everywhere.
        let b = OrientedBox::new(DVec2::new(0.3, -0.2), DVec2::new(1.5, 0.7), 37.0);
        let poly = ConvexPolygon::new(&b.corners()).unwrap();
        for i in 0..200 {
            let p = DVec2::new((i as f64 * 0.731).sin() * 3.0, (i as f64 * 1.37).cos() * 3.0);
            assert_approx!(b.signed_distance(p), poly.signed_distance(p), 1e-12);
            let q1 = b.nearest_surface_point(p);
            let q2 = poly.nearest_surface_point(p);
            assert!(
                (q1 - q2).length() < 1e-9 || poly.signed_distance(p) < 0.0,
                "{p} {q1} {q2}"
            );
            let dir = DVec2::new((i as f64).cos(), (i as f64).sin());
            let (a, c) = (b.ray_cast(p, dir, 10.0), poly.ray_cast(p, dir, 10.0));
            match (a, c) {
                (Some(a), Some(c)) => assert_approx!(a, c, 1e-9),
                (None, None) => {}
                other => panic!("ray from {p} dir {dir}: {other:?}"),
            }
        }
    }

    #[stride_test]
    fn nearest_point_is_on_surface_at_the_signed_distance() {
        for shape in shapes() {
            for i in 0..100 {
                let p = DVec2::new((i as f64 * 0.37).sin() * 4.0, (i as f64 * 0.91).cos() * 4.0);
                let q = shape.nearest_surface_point(p);
                assert_approx!(shape.signed_distance(q), 0.0, 1e-9);
                assert_approx!((p - q).length(), shape.signed_distance(p).abs(), 1e-9);
            }
        }
    }

    #[stride_test]
    fn sweep_matches_marching_the_disk() {
        // The exact swept-disk cast against small steps of the disk along the ray.
        let radius = 0.3;
        for shape in shapes() {
            for i in 0..60 {
                let origin = DVec2::new(-4.0 + (i as f64 * 0.13).sin(), -3.0 + (i % 7) as f64);
                let dir = (DVec2::new(1.0, 0.8 * (i as f64 * 0.7).cos())).normalize();
                let swept = shape.sweep_circle(origin, dir, radius, 12.0);
                let mut marched = None;
                let step = 1e-3;
                let mut t = 0.0;
                while t <= 12.0 {
                    if shape.signed_distance(origin + dir * t) <= radius {
                        marched = Some(t);
                        break;
                    }
                    t += step;
                }
                match (swept, marched) {
                    (Some(a), Some(b)) => assert!((a - b).abs() <= 2.0 * step, "{a} vs {b}"),
                    (None, None) => {}
                    other => panic!("{shape:?} from {origin} along {dir}: {other:?}"),
                }
            }
        }
    }

    #[stride_test]
    fn distance_between_shapes() {
        let c = Shape::circle(DVec2::ZERO, 1.0);
        let c2 = Shape::circle(DVec2::new(3.0, 0.0), 0.5);
        assert_approx!(c.distance_to(&c2), 1.5, 1e-12);
        let b = Shape::oriented_box(DVec2::new(0.0, 3.0), DVec2::new(2.0, 2.0), 0.0);
        assert_approx!(c.distance_to(&b), 1.0, 1e-12);
        assert_approx!(b.distance_to(&c), 1.0, 1e-12);
        let b2 = Shape::oriented_box(DVec2::new(3.0, 3.0), DVec2::new(2.0, 2.0), 45.0);
        assert_approx!(b.distance_to(&b2), 2.0 - 2f64.sqrt(), 1e-12);
        // A plus sign: no vertex inside the other, edges cross.
        let h = Shape::oriented_box(DVec2::ZERO, DVec2::new(4.0, 0.5), 0.0);
        let v = Shape::oriented_box(DVec2::ZERO, DVec2::new(0.5, 4.0), 0.0);
        assert_eq!(h.distance_to(&v), 0.0);
    }

    #[stride_test]
    fn collision_and_aabb() {
        let c = Shape::circle(DVec2::ZERO, 1.0);
        assert!(c.collides_with_circle(DVec2::new(1.25, 0.0), 0.3));
        assert!(!c.collides_with_circle(DVec2::new(1.35, 0.0), 0.3));
        let b = Shape::oriented_box(DVec2::ZERO, DVec2::new(2.0, 2.0), 45.0);
        let (lo, hi) = b.aabb();
        assert_approx!(hi.x, 2f64.sqrt(), 1e-12);
        assert_approx!(lo.y, -(2f64.sqrt()), 1e-12);
        // Corner of the 45-degree box points along +x.
        assert!(b.collides_with_circle(DVec2::new(1.6, 0.0), 0.3));
        assert!(!b.collides_with_circle(DVec2::new(1.6, 0.0), 0.1));
        assert_eq!(c.ray_cast(DVec2::new(-3.0, 0.0), DVec2::X, 10.0), Some(2.0));
        assert_eq!(c.ray_cast(DVec2::new(-3.0, 0.0), DVec2::X, 1.0), None);
    }

    #[stride_test]
    fn polygons_validate_and_hull() {
        let square = [
            DVec2::new(0.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
        ];
        let p = ConvexPolygon::new(&square).unwrap(); // clockwise input is reversed
        assert!(super::convex_polygon::signed_area2(p.vertices()) > 0.0);
        let dart = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(0.5, 1.0),
        ];
        let err = ConvexPolygon::new(&dart).unwrap_err();
        assert!(err.message().contains("not convex"), "{err}");
        assert!(ConvexPolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::X * 2.0]).is_err());
        assert!(ConvexPolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]).is_err());
        let mut cloud = vec![DVec2::new(0.5, 0.5), DVec2::new(0.2, 0.7)];
        cloud.extend_from_slice(&square);
        cloud.push(DVec2::new(0.5, 0.0)); // collinear on an edge: dropped
        let hull = super::convex_polygon::convex_hull(&cloud);
        assert_eq!(hull.len(), 4, "{hull:?}");
        assert!(super::convex_polygon::signed_area2(&hull) > 0.0);
    }
}
