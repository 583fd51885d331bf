//! A synthetic motion database for tests and benchmarks of the controller, independent of any
//! importer: a grid of intervals over speeds 0.8-6 m/s and turn rates −90..90 deg/s, each
//! linked to its K cheapest successors with equation (2)-like costs that grow with the
//! difference in speed, turn rate and foot contact, plus noise, and equation (3) weights.

use super::rng::PolicyRng;
use crate::motion::database::{
    ContactPhase, Interval, MotionDb, Neighbor, MOTION_DB_FORMAT, MOTION_DB_VERSION,
};
use crate::motion::skeleton::{Joint, Skeleton};

/// `speeds x turns` grid points, two intervals each (left and right stance), `k` neighbours.
pub fn synthetic_db(speeds: usize, turns: usize, k: usize, seed: u64) -> MotionDb {
    let mut rng = PolicyRng::new(seed);
    let mut intervals = Vec::new();
    for si in 0..speeds {
        for ti in 0..turns {
            let speed = lerp(0.8, 6.0, si, speeds);
            let turn_rate = lerp(-90.0, 90.0, ti, turns);
            // Faster gaits have shorter steps, as real ones do.
            let duration = 0.55 - 0.04 * speed + rng.uniform(-0.03, 0.03);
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
                    contact,
                    speed: speed + rng.uniform(-0.05, 0.05),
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
        candidates.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        candidates.truncate(k);
        let total: f64 = candidates.iter().map(|c| c.0).sum();
        intervals[i].neighbors = candidates
            .iter()
            .map(|&(cost, id)| Neighbor {
                id,
                cost,
                weight: 1.0 - cost / total,
            })
            .collect();
    }
    MotionDb {
        format: MOTION_DB_FORMAT.to_string(),
        version: MOTION_DB_VERSION,
        skeleton: Skeleton {
            joints: vec![Joint {
                name: "hips".to_string(),
                parent: None,
                bind_translation: glam::Vec3::ZERO,
                bind_rotation: glam::Quat::IDENTITY,
            }],
        },
        clips: Vec::new(),
        k,
        samples: 8,
        transition_time: 0.2,
        intervals,
    }
}

fn lerp(lo: f64, hi: f64, i: usize, n: usize) -> f64 {
    if n <= 1 {
        (lo + hi) / 2.0
    } else {
        lo + (hi - lo) * i as f64 / (n - 1) as f64
    }
}
