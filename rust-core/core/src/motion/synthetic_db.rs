//! A synthetic motion database for tests and benchmarks of the controller, independent of any
//! importer: a grid of intervals over speeds 0.8-6 m/s and turn rates −90..90 deg/s, each
//! linked to its K cheapest successors with equation (2)-like costs that grow with the
//! difference in speed, turn rate and foot contact, plus noise, and equation (3) weights.

use crate::motion::database::{ContactPhase, MotionDb, Neighbor, MOTION_DB_FORMAT, MOTION_DB_VERSION};
use crate::motion::knn::weighted_neighbors;
use crate::scene::rng::PolicyRng;

/// An interval as this module builds it; turned into the database's JSON form at the end.
#[derive(Debug, Clone, serde::Serialize)]
struct Interval {
    id: usize,
    clip: usize,
    start: f64,
    end: f64,
    duration: f64,
    contact: ContactPhase,
    speed: f64,
    turn_rate: f64,
    heading_change: f64,
    neighbors: Vec<Neighbor>,
}

/// `speeds x turns` grid points, two intervals each (left and right stance), `k` neighbours.
pub fn synthetic_db(speeds: usize, turns: usize, k: usize, seed: u64) -> MotionDb {
    let mut rng = PolicyRng::new(seed);
    let mut intervals = Vec::new();
    for si in 0..speeds {
        for ti in 0..turns {
            let speed = lerp(0.8, 6.0, si, speeds);
            let turn_rate = lerp(-90.0, 90.0, ti, turns);
            // Faster gaits have shorter steps, as real ones do.
            let duration = 0.55 - 0.04 * speed + rng.range(-0.03, 0.03);
            for (phase, contact) in [ContactPhase::LeftStance, ContactPhase::RightStance]
                .into_iter()
                .enumerate()
            {
                let id = intervals.len();
                let start = phase as f64 * duration;
                intervals.push(Interval {
                    id,
                    clip: si * turns + ti,
                    start,
                    end: start + duration,
                    duration,
                    contact,
                    speed: speed + rng.range(-0.05, 0.05),
                    turn_rate,
                    heading_change: turn_rate * duration,
                    neighbors: Vec::new(),
                });
            }
        }
    }
    let n = intervals.len();
    let k = k.min(n.saturating_sub(1));
    for i in 0..n {
        let mut candidates: Vec<(f64, usize)> = (0..n)
            .filter(|&j| j != i)
            .map(|j| {
                let (a, b) = (&intervals[i], &intervals[j]);
                // A step onto the same foot is what makes a switch look wrong.
                let contact = if a.contact == b.contact { 1.5 } else { 0.0 };
                let cost = (a.speed - b.speed).abs() / 0.6
                    + (a.turn_rate - b.turn_rate).abs() / 30.0
                    + contact
                    + 0.3 * rng.next_f64()
                    + 0.05;
                (cost, j)
            })
            .collect();
        crate::geometry::sort::sort_by(&mut candidates, |x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        candidates.truncate(k);
        intervals[i].neighbors = weighted_neighbors(&candidates);
    }
    assemble(k, intervals)
}

/// A database shaped like one built from clips: `clips` looping clips of `per_clip` intervals,
/// each clip at its own speed (0-6 m/s) and turn rate (−90..90 deg/s). An interval's first
/// neighbour is its natural successor in the clip (nearly free); the other `k − 1` are the
/// cheapest intervals of other clips on the opposite foot, costing more the more the motion
/// differs.
pub fn clip_db(clips: usize, per_clip: usize, k: usize, seed: u64) -> MotionDb {
    let mut rng = PolicyRng::new(seed);
    let per_clip = per_clip.max(2);
    let mut intervals = Vec::new();
    for clip in 0..clips {
        let speed = if clip == 0 { 0.0 } else { rng.range(0.5, 6.0) };
        let turn_rate = if clip % 3 == 0 {
            0.0
        } else {
            rng.range(-90.0, 90.0)
        };
        let duration = 0.55 - 0.04 * speed;
        for f in 0..per_clip {
            let id = intervals.len();
            intervals.push(Interval {
                id,
                clip,
                start: f as f64 * duration,
                end: (f + 1) as f64 * duration,
                duration,
                contact: if f % 2 == 0 {
                    ContactPhase::LeftStance
                } else {
                    ContactPhase::RightStance
                },
                speed,
                turn_rate,
                heading_change: turn_rate * duration,
                neighbors: Vec::new(),
            });
        }
    }
    let n = intervals.len();
    for i in 0..n {
        let a = &intervals[i];
        let successor = a.clip * per_clip + (i - a.clip * per_clip + 1) % per_clip;
        let mut candidates: Vec<(f64, usize)> = (0..n)
            .filter(|&j| intervals[j].clip != a.clip && intervals[j].contact != a.contact)
            .map(|j| {
                let b = &intervals[j];
                let cost = (a.speed - b.speed).abs() / 0.6
                    + (a.turn_rate - b.turn_rate).abs() / 30.0
                    + 0.5
                    + 0.3 * rng.next_f64();
                (cost, j)
            })
            .collect();
        crate::geometry::sort::sort_by(&mut candidates, |x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        candidates.truncate(k.saturating_sub(1));
        candidates.insert(0, (0.05 + 0.1 * rng.next_f64(), successor));
        intervals[i].neighbors = weighted_neighbors(&candidates);
    }
    assemble(k, intervals)
}

/// Builds the database through its JSON form, so this module depends only on the documented
/// fields of `stride-motion-db` and not on how the struct is laid out in memory.
fn assemble(k: usize, intervals: Vec<Interval>) -> MotionDb {
    // One clip description per clip index, long enough to hold its intervals.
    let clip_count = intervals.iter().map(|i| i.clip + 1).max().unwrap_or(0);
    let clips: Vec<serde_json::Value> = (0..clip_count)
        .map(|c| {
            let end = intervals
                .iter()
                .filter(|i| i.clip == c)
                .map(|i| i.end)
                .fold(0.0, f64::max);
            serde_json::json!({
                "name": format!("synthetic_{c}"), "source_index": c, "fps": 30.0,
                "frames": (end * 30.0).ceil() as usize + 2, "duration": end, "looping": true,
                "root_motion": "given"
            })
        })
        .collect();
    let doc = serde_json::json!({
        "format": MOTION_DB_FORMAT,
        "version": MOTION_DB_VERSION,
        "source": { "file": "synthetic.glb", "kind": "glb", "fps": 30.0 },
        "skeleton": { "joints": [{
            "name": "hips", "parent": null,
            "bind_translation": [0.0, 0.9, 0.0], "bind_rotation": [0.0, 0.0, 0.0, 1.0]
        }] },
        "clips": clips,
        "k": k,
        "samples": 8,
        "transition_time": 0.2,
        "root_weight": 1.0,
        "joint_weights": [1.0],
        "intervals": intervals,
    });
    // The document is built right here from plain numbers; failing to read it back would be a
    // bug in this function, not bad input.
    <MotionDb as crate::io::json_reader::FromJson>::from_json(
        &doc,
        &crate::io::json_path::JsonPath::root("synthetic database"),
    )
    .expect("synthetic motion database matches the stride-motion-db format")
}

fn lerp(lo: f64, hi: f64, i: usize, n: usize) -> f64 {
    if n <= 1 {
        (lo + hi) / 2.0
    } else {
        lo + (hi - lo) * i as f64 / (n - 1) as f64
    }
}
