//! What an agent perceives on the ground plane: distance and bearing to the nearest surface
//! point of each obstacle near it, the nearest obstacle within its forward sector, the angle and
//! distance to the goal, and how far it can walk straight at the goal.

use glam::DVec2;

use super::angles::{bearing_deg, heading_vector};
use super::shape::Shape;
use super::spatial_grid::SpatialGrid;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerceptionSettings {
    /// Radius of the agent's disk (its capsule seen from above), m.
    pub agent_radius: f64,
    /// Obstacles with |bearing| up to this count as "in front", degrees.
    pub sector_half_angle_deg: f64,
    /// Obstacles farther than this (surface distance) are not seen, m.
    pub sensing_range: f64,
    /// Fill `Perception::sightings` with every obstacle in range (the nearest ones are always
    /// computed). Crowds that only need the planner's inputs can turn this off: it saves an
    /// `atan2` per obstacle.
    pub record_sightings: bool,
}

impl Default for PerceptionSettings {
    fn default() -> Self {
        PerceptionSettings {
            agent_radius: 0.3,
            sector_half_angle_deg: 100.0,
            sensing_range: 10.0,
            record_sightings: true,
        }
    }
}

/// One obstacle as the agent sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// Index of the shape in the slice given to [`perceive`].
    pub index: usize,
    /// Nearest surface point.
    pub point: DVec2,
    /// Distance from the agent's centre to that point (negative when inside), m.
    pub distance: f64,
    /// `distance` minus the agent's radius: the gap between the agent's disk and the obstacle.
    pub clearance: f64,
    /// Bearing of the surface point, degrees in (-180, 180], positive to the left.
    pub bearing_deg: f64,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Perception {
    pub position: DVec2,
    pub heading_deg: f64,
    pub goal: DVec2,
    /// Bearing of the goal, degrees in (-180, 180], positive to the left.
    pub goal_angle_deg: f64,
    pub goal_distance: f64,
    /// The nearest obstacle (by clearance) with |bearing| <= the sector half angle.
    pub nearest_in_sector: Option<Sighting>,
    /// The nearest obstacle in any direction.
    pub nearest: Option<Sighting>,
    /// How far the agent's disk can move straight towards the goal before touching an obstacle,
    /// m; `goal_distance` (or the sensing range, if smaller) when the way is free.
    pub goal_path_free: f64,
    /// Every obstacle within the sensing range, in ascending shape index.
    pub sightings: Vec<Sighting>,
    /// Shapes the grid offered last time (a buffer reused between calls; its contents are
    /// informative only).
    pub candidates: Vec<usize>,
}

/// The agent doing the perceiving.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewer {
    pub position: DVec2,
    pub heading_deg: f64,
    pub goal: DVec2,
    /// A shape to ignore (the agent's own disk when agents are obstacles to each other).
    pub skip: Option<usize>,
}

/// Perceives `shapes` (through `grid` when given, which must be built from the same slice).
pub fn perceive(
    viewer: &Viewer,
    shapes: &[Shape],
    grid: Option<&SpatialGrid>,
    settings: &PerceptionSettings,
) -> Perception {
    let mut out = Perception::default();
    perceive_into(viewer, shapes, grid, settings, &mut out);
    out
}

/// [`perceive`] into an existing `Perception`, reusing its buffers (no allocation once warm).
pub fn perceive_into(
    viewer: &Viewer,
    shapes: &[Shape],
    grid: Option<&SpatialGrid>,
    settings: &PerceptionSettings,
    out: &mut Perception,
) {
    let p = viewer.position;
    out.position = p;
    out.heading_deg = viewer.heading_deg;
    out.goal = viewer.goal;
    out.goal_angle_deg = bearing_deg(p, viewer.heading_deg, viewer.goal);
    out.goal_distance = (viewer.goal - p).length();
    out.nearest = None;
    out.nearest_in_sector = None;
    out.sightings.clear();
    let range = if settings.sensing_range.is_nan() {
        0.0
    } else {
        settings.sensing_range.max(0.0)
    };
    let radius = settings.agent_radius;

    let mut candidates = std::mem::take(&mut out.candidates);
    match grid {
        Some(grid) => {
            grid.query_circle(p, range, &mut candidates);
            // The grid reports by cell; sightings are promised in index order.
            super::sort::sort_ord(&mut candidates);
        }
        None => {
            candidates.clear();
            candidates.extend(0..shapes.len());
        }
    }
    let goal_dir = (viewer.goal - p).normalize_or_zero();
    let goal_reach = out.goal_distance.min(range);
    let mut goal_free = goal_reach;
    let forward = heading_vector(viewer.heading_deg);
    // |bearing| <= half angle  <=>  cos(bearing) >= cos(half angle): no atan2 per obstacle.
    let sector_cos = libm::cos(settings.sector_half_angle_deg.clamp(0.0, 180.0).to_radians());
    let in_sector = |point: DVec2| {
        let d = point - p;
        let len = d.length();
        len == 0.0 || d.dot(forward) >= sector_cos * len
    };
    let sighting_of = |index: usize, point: DVec2, distance: f64| Sighting {
        index,
        point,
        distance,
        clearance: distance - radius,
        bearing_deg: bearing_deg(p, viewer.heading_deg, point),
    };
    // (index, point, distance) of the nearest overall and in the sector; bearings at the end.
    let mut nearest: Option<(usize, DVec2, f64)> = None;
    let mut nearest_front: Option<(usize, DVec2, f64)> = None;
    for &index in &candidates {
        if Some(index) == viewer.skip {
            continue;
        }
        let Some(shape) = shapes.get(index) else { continue };
        let distance = shape.signed_distance(p);
        // NaN distances (a degenerate shape) are never seen.
        if distance.is_nan() || distance > range {
            continue;
        }
        let point = shape.nearest_surface_point(p);
        if settings.record_sightings {
            out.sightings.push(sighting_of(index, point, distance));
        }
        // Strictly nearer replaces: ties keep the lower index, whatever the query order.
        if nearest.is_none_or(|n| distance < n.2) {
            nearest = Some((index, point, distance));
        }
        if in_sector(point) && nearest_front.is_none_or(|n| distance < n.2) {
            nearest_front = Some((index, point, distance));
        }
        if goal_dir != DVec2::ZERO
            && distance - radius < goal_free
            && could_block(shape, p, goal_dir, radius, goal_free)
        {
            if let Some(t) = shape.sweep_circle(p, goal_dir, radius, goal_free) {
                goal_free = goal_free.min(t);
            }
        }
    }
    out.nearest = nearest.map(|(i, q, d)| sighting_of(i, q, d));
    out.nearest_in_sector = nearest_front.map(|(i, q, d)| sighting_of(i, q, d));
    out.goal_path_free = goal_free;
    out.candidates = candidates;
}

/// Can the disk moving from `p` along `dir` for `reach` metres touch `shape` at all? A cheap
/// bounding-circle test that saves the exact sweep for shapes off to the side.
fn could_block(shape: &Shape, p: DVec2, dir: DVec2, radius: f64, reach: f64) -> bool {
    let (lo, hi) = shape.aabb();
    let center = (lo + hi) * 0.5;
    let bound = (hi - lo).length() * 0.5 + radius;
    let rel = center - p;
    let along = rel.dot(dir);
    if along < -bound || along > reach + bound {
        return false;
    }
    rel.perp_dot(dir).abs() <= bound
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx;
    use crate::scene::rng::Rng;
    use stride_test::stride_test;

    #[stride_test]
    fn sees_distance_bearing_and_goal() {
        let shapes = vec![
            Shape::circle(DVec2::new(3.0, 0.0), 1.0),
            Shape::oriented_box(DVec2::new(0.0, 2.0), DVec2::new(1.0, 1.0), 0.0),
            Shape::circle(DVec2::new(-2.0, 0.0), 0.5),
        ];
        let viewer = Viewer {
            position: DVec2::ZERO,
            heading_deg: 0.0,
            goal: DVec2::new(10.0, 10.0),
            skip: None,
        };
        let settings = PerceptionSettings::default();
        let seen = perceive(&viewer, &shapes, None, &settings);
        assert_approx!(seen.goal_angle_deg, 45.0, 1e-12);
        assert_approx!(seen.goal_distance, 200f64.sqrt(), 1e-12);
        assert_eq!(seen.sightings.len(), 3);
        // Nearest overall: the box face 1.5 m to the left; the cylinder behind is 1.5 m too but
        // the tie keeps the lower index.
        let nearest = seen.nearest.unwrap();
        assert_eq!(nearest.index, 1);
        assert_approx!(nearest.distance, 1.5, 1e-12);
        assert_approx!(nearest.clearance, 1.2, 1e-12);
        assert_approx!(nearest.bearing_deg, 90.0, 1e-12);
        let behind = seen.sightings[2];
        assert_approx!(behind.bearing_deg, 180.0, 1e-12);
        // In the forward sector (|bearing| <= 100): the box (1.5 m) beats the cylinder ahead (2 m).
        assert_eq!(seen.nearest_in_sector.unwrap().index, 1);
        let narrow = PerceptionSettings {
            sector_half_angle_deg: 30.0,
            ..settings
        };
        let ahead = perceive(&viewer, &shapes, None, &narrow)
            .nearest_in_sector
            .unwrap();
        assert_eq!(ahead.index, 0);
        assert_approx!(ahead.bearing_deg, 0.0, 1e-12);
        // The way at 45 degrees passes the box's corner (0.5, 1.5) at 0.707 m: more than 0.3 m.
        assert_approx!(seen.goal_path_free, 10.0, 1e-12);
    }

    #[stride_test]
    fn goal_path_stops_at_the_first_obstacle() {
        let shapes = vec![Shape::circle(DVec2::new(5.0, 0.0), 1.0)];
        let viewer = Viewer {
            position: DVec2::ZERO,
            heading_deg: 90.0,
            goal: DVec2::new(8.0, 0.0),
            skip: None,
        };
        let seen = perceive(&viewer, &shapes, None, &PerceptionSettings::default());
        assert_approx!(seen.goal_path_free, 5.0 - 1.0 - 0.3, 1e-12);
        assert_approx!(seen.goal_angle_deg, -90.0, 1e-12);
        let skipping = Viewer {
            skip: Some(0),
            ..viewer
        };
        let seen = perceive(&skipping, &shapes, None, &PerceptionSettings::default());
        assert!(seen.nearest.is_none());
        assert_approx!(seen.goal_path_free, 8.0, 1e-12);
    }

    #[stride_test]
    fn grid_and_brute_force_agree() {
        let mut rng = Rng::new(11);
        let shapes: Vec<Shape> = (0..50)
            .map(|_| {
                Shape::circle(
                    DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)),
                    rng.range(0.2, 1.0),
                )
            })
            .collect();
        let grid = SpatialGrid::new(&shapes, 2.0);
        let settings = PerceptionSettings {
            sensing_range: 4.0,
            ..Default::default()
        };
        let mut with_grid = Perception::default();
        for _ in 0..200 {
            let viewer = Viewer {
                position: DVec2::new(rng.range(-12.0, 12.0), rng.range(-12.0, 12.0)),
                heading_deg: rng.range(-180.0, 180.0),
                goal: DVec2::new(rng.range(-12.0, 12.0), rng.range(-12.0, 12.0)),
                skip: None,
            };
            perceive_into(&viewer, &shapes, Some(&grid), &settings, &mut with_grid);
            let brute = perceive(&viewer, &shapes, None, &settings);
            assert_eq!(with_grid.sightings, brute.sightings);
            assert_eq!(with_grid.nearest_in_sector, brute.nearest_in_sector);
            assert_eq!(with_grid.goal_path_free, brute.goal_path_free);
        }
    }
}
