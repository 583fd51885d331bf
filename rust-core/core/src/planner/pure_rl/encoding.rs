//! The pure-RL state: the playing interval, the goal (bearing, distance) and, for the `slots`
//! nearest obstacles by clearance within the sensing range, their clearance, bearing in the
//! agent's frame, shape-and-size class and (for boxes) orientation relative to the agent's
//! heading, each discretized into bins and packed into one `u64` key (mixed radix).
//!
//! Counted the way the paper's Table 1 counts (one per state variable):
//! `3 + 4·slots` = interval, goal bearing, goal distance, and per obstacle slot its clearance,
//! bearing, class and orientation.

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

use crate::geometry::{wrap_deg, Perception, Shape};

/// Most obstacle slots a state may hold: with the bins below, `intervals · 48 · 1440^4` keys
/// fit a `u64` for up to 89 000 intervals.
pub const MAX_SLOTS: usize = 4;
/// Goal bearing: 12 sectors of 30°, the first centred straight ahead.
pub const GOAL_BEARING_BINS: u64 = 12;
/// Goal distance edges, m: `[0, 1) [1, 3) [3, 6) [6, ∞)`.
pub const GOAL_DISTANCE_EDGES: [f64; 3] = [1.0, 3.0, 6.0];
/// Obstacle clearance edges, m: `[.., 0.4) [0.4, 1) [1, 2) [2, range]`, plus "no obstacle".
pub const CLEARANCE_EDGES: [f64; 3] = [0.4, 1.0, 2.0];
/// Obstacle bearing: 8 sectors of 45°, the first centred straight ahead.
pub const OBSTACLE_BEARING_BINS: u64 = 8;
/// Shape kind (cylinder, box, polygon) x size (small, medium, large).
pub const SHAPE_CLASSES: u64 = 9;
/// Box long-axis direction relative to the heading, modulo 180°: 4 sectors of 45°.
pub const ORIENTATION_BINS: u64 = 4;
/// Size class edges on the shape's characteristic radius (circle radius, box half diagonal,
/// polygon's farthest vertex from its centroid), m. The generator's cylinders (0.3 / 0.6 /
/// 1.0 m) and boxes (half diagonals 0.42 / 0.72 / 1.17 m) fall into small / medium / large.
pub const SIZE_EDGES: [f64; 2] = [0.5, 0.9];

const GOAL_DISTANCE_BINS: u64 = GOAL_DISTANCE_EDGES.len() as u64 + 1;
/// The clearance bins plus one for an empty slot.
const CLEARANCE_VALUES: u64 = CLEARANCE_EDGES.len() as u64 + 2;
const ABSENT: u64 = CLEARANCE_VALUES - 1;
const SLOT_RADIX: u64 = CLEARANCE_VALUES * OBSTACLE_BEARING_BINS * SHAPE_CLASSES * ORIENTATION_BINS;

/// How perceptions become table keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateEncoder {
    /// Obstacle slots (the N nearest obstacles).
    pub slots: usize,
    /// Obstacles farther than this (clearance) are not part of the state, m.
    pub sensing_range: f64,
    /// Intervals of the database (the radix of the interval variable).
    pub intervals: usize,
}

impl FromJson for StateEncoder {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["slots", "sensing_range", "intervals"])?;
        Ok(StateEncoder {
            slots: o.field("slots")?,
            sensing_range: o.field("sensing_range")?,
            intervals: o.field("intervals")?,
        })
    }
}

impl StateEncoder {
    pub fn new(slots: usize, sensing_range: f64, intervals: usize) -> crate::Result<Self> {
        let encoder = StateEncoder {
            slots,
            sensing_range,
            intervals,
        };
        encoder.validate()?;
        Ok(encoder)
    }

    pub fn validate(&self) -> crate::Result<()> {
        if self.slots > MAX_SLOTS {
            crate::bail!(
                "state encoding: {} obstacle slots, at most {MAX_SLOTS} allowed",
                self.slots
            );
        }
        if !(self.sensing_range.is_finite() && self.sensing_range > 0.0) {
            crate::bail!(
                "state encoding: sensing_range = {} must be a positive number",
                self.sensing_range
            );
        }
        if self.intervals == 0 {
            crate::bail!("state encoding: the database has no intervals");
        }
        if self.key_space().is_none() {
            crate::bail!(
                "state encoding: {} intervals x {} slots do not fit a 64-bit key",
                self.intervals,
                self.slots
            );
        }
        Ok(())
    }

    /// Number of distinct keys, when it fits a `u64`.
    pub fn key_space(&self) -> Option<u64> {
        let mut space = (self.intervals as u64).checked_mul(GOAL_BEARING_BINS * GOAL_DISTANCE_BINS)?;
        for _ in 0..self.slots {
            space = space.checked_mul(SLOT_RADIX)?;
        }
        Some(space)
    }

    /// State variables counted like the paper's Table 1.
    pub fn state_parameters(&self) -> usize {
        3 + 4 * self.slots
    }

    /// The key of the state "`current` is playing and the agent perceives `perception`";
    /// `perception.sightings` index into `obstacles`. Allocation-free.
    pub fn encode(&self, current: usize, perception: &Perception, obstacles: &[Shape]) -> u64 {
        let mut key = current.min(self.intervals.saturating_sub(1)) as u64;
        key = key * GOAL_BEARING_BINS + sector(perception.goal_angle_deg, GOAL_BEARING_BINS);
        key = key * GOAL_DISTANCE_BINS + bin(perception.goal_distance, &GOAL_DISTANCE_EDGES);

        // The `slots` nearest by clearance, ties to the lower shape index (as perception does).
        let mut nearest = [(f64::INFINITY, usize::MAX, 0usize); MAX_SLOTS];
        let slots = self.slots.min(MAX_SLOTS);
        for (s, sighting) in perception.sightings.iter().enumerate() {
            let c = sighting.clearance;
            // NaN clearances (degenerate shapes) and shapes not in `obstacles` are ignored.
            if c.is_nan() || c > self.sensing_range || sighting.index >= obstacles.len() {
                continue;
            }
            let candidate = (c, sighting.index, s);
            let mut i = slots;
            while i > 0 && is_nearer(candidate, nearest[i - 1]) {
                if i < slots {
                    nearest[i] = nearest[i - 1];
                }
                i -= 1;
            }
            if i < slots {
                nearest[i] = candidate;
            }
        }
        for &(clearance, index, s) in &nearest[..slots] {
            let (d, b, class, orientation) = if index == usize::MAX {
                (ABSENT, 0, 0, 0)
            } else {
                let sighting = &perception.sightings[s];
                let shape = &obstacles[index];
                (
                    bin(clearance, &CLEARANCE_EDGES),
                    sector(sighting.bearing_deg, OBSTACLE_BEARING_BINS),
                    shape_class(shape),
                    orientation_bin(shape, perception.heading_deg),
                )
            };
            key = ((key * CLEARANCE_VALUES + d) * OBSTACLE_BEARING_BINS + b) * SHAPE_CLASSES + class;
            key = key * ORIENTATION_BINS + orientation;
        }
        key
    }

    /// The playing interval a key was made with.
    pub fn interval_of(&self, key: u64) -> usize {
        let mut rest = key / (GOAL_BEARING_BINS * GOAL_DISTANCE_BINS);
        for _ in 0..self.slots {
            rest /= SLOT_RADIX;
        }
        rest as usize
    }
}

fn is_nearer(a: (f64, usize, usize), b: (f64, usize, usize)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// Which of `edges.len() + 1` bins `x` falls in (NaN in the first).
fn bin(x: f64, edges: &[f64]) -> u64 {
    edges.iter().take_while(|&&e| x >= e).count() as u64
}

/// Which of `n` equal angular sectors, the first centred on 0°, holds `angle_deg`.
fn sector(angle_deg: f64, n: u64) -> u64 {
    if !angle_deg.is_finite() {
        return 0;
    }
    let width = 360.0 / n as f64;
    let a = (angle_deg + width / 2.0).rem_euclid(360.0);
    // rem_euclid may round to exactly 360 for tiny negative inputs; `% n` folds it to sector 0.
    ((a / width) as u64) % n
}

/// Kind (cylinder 0, box 1, polygon 2) x 3 + size (small 0, medium 1, large 2).
pub fn shape_class(shape: &Shape) -> u64 {
    let (kind, radius) = match shape {
        Shape::Circle { radius, .. } => (0, *radius),
        Shape::Box(b) => (1, b.half_extents.length()),
        Shape::Polygon(p) => {
            let c = shape.centroid();
            let r = p.vertices().iter().map(|v| (*v - c).length()).fold(0.0, f64::max);
            (2, r)
        }
    };
    kind * 3 + bin(radius, &SIZE_EDGES)
}

/// For a box, the direction of its long axis relative to `heading_deg`, modulo 180°, in one of
/// four 45° sectors (the first centred on "parallel to the heading"); 0 for other shapes, whose
/// outline the class describes well enough.
pub fn orientation_bin(shape: &Shape, heading_deg: f64) -> u64 {
    let Shape::Box(b) = shape else { return 0 };
    let long = if b.half_extents.x >= b.half_extents.y {
        b.axis
    } else {
        b.axis.perp()
    };
    // libm: the same bits natively and in WebAssembly.
    let relative = wrap_deg(libm::atan2(long.y, long.x).to_degrees() - heading_deg);
    if !relative.is_finite() {
        return 0;
    }
    let width = 180.0 / ORIENTATION_BINS as f64;
    let a = (relative + width / 2.0).rem_euclid(180.0);
    ((a / width) as u64) % ORIENTATION_BINS
}

impl ToJson for StateEncoder {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("slots", &self.slots);
        w.field("sensing_range", &self.sensing_range);
        w.field("intervals", &self.intervals);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::perception::Viewer;
    use crate::geometry::{perceive, PerceptionSettings};
    use glam::DVec2;
    use stride_test::stride_test;

    fn seen(shapes: &[Shape], heading_deg: f64) -> Perception {
        let viewer = Viewer {
            position: DVec2::ZERO,
            heading_deg,
            goal: DVec2::new(5.0, 0.0),
            skip: None,
        };
        perceive(&viewer, shapes, None, &PerceptionSettings::default())
    }

    #[stride_test]
    fn bins_and_sectors() {
        assert_eq!(bin(0.5, &GOAL_DISTANCE_EDGES), 0);
        assert_eq!(bin(1.0, &GOAL_DISTANCE_EDGES), 1);
        assert_eq!(bin(7.0, &GOAL_DISTANCE_EDGES), 3);
        assert_eq!(bin(f64::NAN, &GOAL_DISTANCE_EDGES), 0);
        assert_eq!(sector(0.0, 12), 0);
        assert_eq!(sector(14.9, 12), 0);
        assert_eq!(sector(-14.9, 12), 0);
        assert_eq!(sector(15.0, 12), 1);
        assert_eq!(sector(-15.1, 12), 11);
        assert_eq!(sector(180.0, 12), 6);
        assert_eq!(sector(-1e-300, 12), 0);
        assert_eq!(sector(f64::NAN, 8), 0);
    }

    #[stride_test]
    fn classes_match_the_generator_sizes() {
        use crate::scene::generator::{BOX_SIZES, CYLINDER_RADII};
        for (size, r) in CYLINDER_RADII.iter().enumerate() {
            assert_eq!(shape_class(&Shape::circle(DVec2::ZERO, *r)), size as u64);
        }
        for (size, s) in BOX_SIZES.iter().enumerate() {
            let b = Shape::oriented_box(DVec2::ZERO, DVec2::from(*s), 30.0);
            assert_eq!(shape_class(&b), 3 + size as u64);
        }
        let tri = Shape::Polygon(
            crate::geometry::ConvexPolygon::new(&[
                DVec2::new(0.0, 0.0),
                DVec2::new(3.0, 0.0),
                DVec2::new(0.0, 3.0),
            ])
            .unwrap(),
        );
        assert_eq!(shape_class(&tri), 8);
        // A box along the heading, across it, and at 45°; the long axis decides, modulo 180°.
        let along = Shape::oriented_box(DVec2::ZERO, DVec2::new(2.0, 1.0), 180.0);
        let across = Shape::oriented_box(DVec2::ZERO, DVec2::new(1.0, 2.0), 0.0);
        let diagonal = Shape::oriented_box(DVec2::ZERO, DVec2::new(2.0, 1.0), 40.0);
        assert_eq!(orientation_bin(&along, 0.0), 0);
        assert_eq!(orientation_bin(&across, 0.0), 2);
        assert_eq!(orientation_bin(&across, 90.0), 0);
        assert_eq!(orientation_bin(&diagonal, 0.0), 1);
        assert_eq!(orientation_bin(&Shape::circle(DVec2::ZERO, 1.0), 33.0), 0);
    }

    #[stride_test]
    fn keys_tell_apart_what_the_state_holds() {
        let enc = StateEncoder::new(2, 3.0, 10).unwrap();
        assert_eq!(enc.state_parameters(), 11);
        let near_left = vec![Shape::circle(DVec2::new(0.0, 1.5), 0.6)];
        let near_right = vec![Shape::circle(DVec2::new(0.0, -1.5), 0.6)];
        let near_box = vec![Shape::oriented_box(
            DVec2::new(0.0, 1.5),
            DVec2::new(1.2, 0.8),
            0.0,
        )];
        let far = vec![Shape::circle(DVec2::new(0.0, 8.0), 0.6)];
        let keys: Vec<u64> = [&near_left, &near_right, &near_box, &far, &vec![]]
            .iter()
            .map(|s| enc.encode(3, &seen(s, 0.0), s))
            .collect();
        for i in 0..4 {
            for j in i + 1..4 {
                assert_ne!(keys[i], keys[j], "states {i} and {j}");
            }
        }
        // Beyond the sensing range is the same as nothing at all.
        assert_eq!(keys[3], keys[4]);
        assert_eq!(enc.interval_of(keys[0]), 3);
        assert_eq!(enc.interval_of(enc.encode(9, &seen(&far, 0.0), &far)), 9);
        // An out-of-range interval is clamped, never a key of another database's size.
        assert_eq!(enc.interval_of(enc.encode(99, &seen(&far, 0.0), &far)), 9);
        assert!(enc.key_space().unwrap() > keys.iter().copied().max().unwrap());
    }

    #[stride_test]
    fn slots_hold_the_nearest_in_order() {
        let enc1 = StateEncoder::new(1, 3.0, 4).unwrap();
        let near = Shape::circle(DVec2::new(1.5, 0.0), 0.3);
        let farther = Shape::oriented_box(DVec2::new(0.0, 2.8), DVec2::new(2.0, 1.2), 0.0);
        let a = vec![near.clone(), farther.clone()];
        let b = vec![farther, near.clone()];
        // The order of the shapes does not matter, only their clearance.
        assert_eq!(
            enc1.encode(1, &seen(&a, 0.0), &a),
            enc1.encode(1, &seen(&b, 0.0), &b)
        );
        let only = vec![near];
        assert_eq!(
            enc1.encode(1, &seen(&a, 0.0), &a),
            enc1.encode(1, &seen(&only, 0.0), &only)
        );
        let enc2 = StateEncoder::new(2, 3.0, 4).unwrap();
        assert_ne!(
            enc2.encode(1, &seen(&a, 0.0), &a),
            enc2.encode(1, &seen(&only, 0.0), &only)
        );
    }

    #[stride_test]
    fn bad_encodings_are_refused() {
        assert!(StateEncoder::new(MAX_SLOTS + 1, 3.0, 4).is_err());
        assert!(StateEncoder::new(1, f64::NAN, 4).is_err());
        assert!(StateEncoder::new(1, 3.0, 0).is_err());
        let m = StateEncoder::new(4, 3.0, 100_000).unwrap_err();
        assert!(m.message().contains("64-bit key"), "{m}");
    }
}
