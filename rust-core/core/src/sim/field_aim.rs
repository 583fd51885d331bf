//! Where the goal-seeking layer aims with `Guidance::Field`: a point down the navigation field
//! of the goal, the field's path pulled tight to what the agent can walk to in a straight line.

use glam::DVec2;

use crate::geometry::nav_field::NavField;
use crate::geometry::shape::Shape;

/// How far down the navigation field the goal-seeking layer looks, m (`Guidance::Field`).
const FIELD_AIM_AHEAD_M: f64 = 8.0;
/// Room the straight line to the aim keeps from the obstacles beyond the agent's radius, m.
const FIELD_AIM_MARGIN_M: f64 = 0.15;
/// The aim is never nearer than this along the field's path, m, even when a corner hides
/// what lies beyond (so the agent does not circle a point it has just overshot).
const FIELD_AIM_MIN_M: f64 = 1.5;

/// Where the goal-seeking layer aims with `Guidance::Field`: the farthest point of the
/// field's downhill path within [`FIELD_AIM_AHEAD_M`] that the agent's disk can walk to in a
/// straight line (the path's corners pulled tight), at least [`FIELD_AIM_MIN_M`] along it.
pub fn field_aim(
    field: &NavField,
    from: DVec2,
    obstacles: &[Shape],
    radius: f64,
    path: &mut Vec<DVec2>,
) -> Option<DVec2> {
    field.downhill_path(from, FIELD_AIM_AHEAD_M, path);
    if path.is_empty() {
        return None;
    }
    // The index of the first point at least FIELD_AIM_MIN_M along (the last if none is).
    let mut walked = 0.0;
    let mut previous = from;
    let mut nearest = path.len() - 1;
    for (k, &p) in path.iter().enumerate() {
        walked += (p - previous).length();
        previous = p;
        if walked >= FIELD_AIM_MIN_M {
            nearest = k;
            break;
        }
    }
    // From the far end back, every few cells: the first point in plain sight.
    let mut k = path.len() - 1;
    while k > nearest {
        if super::route::in_sight(from, path[k], obstacles, radius + FIELD_AIM_MARGIN_M) {
            return Some(path[k]);
        }
        k = k.saturating_sub(3).max(nearest);
    }
    Some(path[nearest])
}
