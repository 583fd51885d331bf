//! The page's crowd control in the core: [`with_crowd`] gives a scene more agents exactly as
//! `withCrowd` of `web/scene-doc/crowd-layout.ts` does (the same seeded generator, the same
//! draws in the same order, the same roundings), so `stride crowd-bench --scenario
//! preset-sparse --agents 50 --seed 1` walks the very crowd the page shows for the sparse
//! preset with a crowd of 49 and seed 1. `tests/unit/crowd-scenarios.test.ts` checks the
//! committed `public/scenes/preset-*-50.json` files (written by this) against `withCrowd`.

use super::document::{AgentSpec, Obstacle, Scene};

/// Most agents the page's crowd control adds (`MAX_CROWD`).
pub const MAX_CROWD: usize = 200;
/// Free space kept around every start and goal: to obstacles' bounding circles and to other
/// starts (twice this), m (`CLEARANCE_M`).
const CLEARANCE_M: f64 = 0.9;
/// Starts and goals sit in a square of at least this half side around the scene's middle, m.
const MIN_HALF_AREA_M: f64 = 10.0;
/// A goal is at least this far from its start, m.
const MIN_TRIP_M: f64 = 6.0;
/// Random draws per point before a smaller crowd is accepted.
const TRIES_PER_POINT: usize = 400;

/// mulberry32, the page's seeded generator (`seededRandom`): 32-bit state, uniform in [0, 1).
#[derive(Debug, Clone)]
pub struct Mulberry32 {
    state: u32,
}

impl Mulberry32 {
    pub fn new(seed: u32) -> Mulberry32 {
        Mulberry32 { state: seed }
    }

    pub fn next_f64(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x6d2b_79f5);
        let mut t = self.state;
        t = (t ^ (t >> 15)).wrapping_mul(t | 1);
        t ^= t.wrapping_add((t ^ (t >> 7)).wrapping_mul(t | 61));
        f64::from(t ^ (t >> 14)) / 4_294_967_296.0
    }
}

/// The scene with `n` extra agents (at most [`MAX_CROWD`]; fewer when the scene has no room for
/// more), spread with `seed` as the page's `withCrowd(doc, n, seed)`: each start and goal clear
/// of the obstacles' bounding circles, the starts clear of each other and of agent 0's start,
/// the goals of each other, every goal [`MIN_TRIP_M`] from its start, each agent facing its
/// goal (whole degrees). Any agents the scene had are replaced.
pub fn with_crowd(scene: &Scene, n: usize, seed: u32) -> Scene {
    let mut next = scene.clone();
    next.agents.clear();
    let count = n.min(MAX_CROWD);
    let mut random = Mulberry32::new(seed);
    let (cx, cy, half) = area(scene);
    let circles: Vec<([f64; 2], f64)> = scene.obstacles.iter().map(bounding_circle).collect();
    let mut starts = vec![scene.agent.position];
    let mut goals = vec![scene.goal];
    while next.agents.len() < count {
        let Some(position) = draw(&mut random, (cx, cy, half), &circles, &starts, None) else {
            break;
        };
        let Some(goal) = draw(&mut random, (cx, cy, half), &circles, &goals, Some(position)) else {
            break;
        };
        starts.push(position);
        goals.push(goal);
        let bearing = libm::atan2(goal[1] - position[1], goal[0] - position[0]);
        // `+ 0.0`: JavaScript writes -0 as 0, and the documents must read back equal.
        let heading_deg = js_round(bearing * 180.0 / std::f64::consts::PI) + 0.0;
        next.agents.push(AgentSpec {
            position,
            heading_deg,
            goal,
        });
    }
    next
}

/// One free point, or none after [`TRIES_PER_POINT`] draws (`draw` in `withCrowd`).
fn draw(
    random: &mut Mulberry32,
    (cx, cy, half): (f64, f64, f64),
    circles: &[([f64; 2], f64)],
    taken: &[[f64; 2]],
    away: Option<[f64; 2]>,
) -> Option<[f64; 2]> {
    for _ in 0..TRIES_PER_POINT {
        // Two draws, x first: JavaScript evaluates an array literal left to right.
        let x = round_cm(cx + (2.0 * random.next_f64() - 1.0) * half);
        let y = round_cm(cy + (2.0 * random.next_f64() - 1.0) * half);
        let p = [x, y];
        if away.is_some_and(|a| js_hypot(p[0] - a[0], p[1] - a[1]) < MIN_TRIP_M) {
            continue;
        }
        let clear_of_obstacles = circles
            .iter()
            .all(|(c, r)| js_hypot(p[0] - c[0], p[1] - c[1]) > r + CLEARANCE_M);
        let clear_of_taken = taken
            .iter()
            .all(|q| js_hypot(p[0] - q[0], p[1] - q[1]) > 2.0 * CLEARANCE_M);
        if clear_of_obstacles && clear_of_taken {
            return Some(p);
        }
    }
    None
}

/// The square the crowd is spread over: centre and half side (`area` in `withCrowd`).
fn area(scene: &Scene) -> (f64, f64, f64) {
    let mut xs = vec![scene.agent.position[0], scene.goal[0]];
    let mut ys = vec![scene.agent.position[1], scene.goal[1]];
    for o in &scene.obstacles {
        let [x, y] = obstacle_center(o);
        xs.push(x);
        ys.push(y);
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (x0, x1, y0, y1) = (min(&xs), max(&xs), min(&ys), max(&ys));
    let half = MIN_HALF_AREA_M.max((x1 - x0) / 2.0).max((y1 - y0) / 2.0);
    ((x0 + x1) / 2.0, (y0 + y1) / 2.0, half)
}

/// `obstacleCenter` of `web/share/scene-doc.ts`: a polygon's is the mean of its vertices.
fn obstacle_center(o: &Obstacle) -> [f64; 2] {
    match o {
        Obstacle::Box { center, .. } | Obstacle::Cylinder { center, .. } => *center,
        Obstacle::Polygon { points } => {
            let (mut x, mut y) = (0.0, 0.0);
            for p in points {
                x += p[0];
                y += p[1];
            }
            let n = points.len().max(1) as f64;
            [x / n, y / n]
        }
    }
}

/// A circle that holds the obstacle (`boundingCircle`).
fn bounding_circle(o: &Obstacle) -> ([f64; 2], f64) {
    match o {
        Obstacle::Cylinder { center, radius } => (*center, *radius),
        Obstacle::Box { center, size, .. } => (*center, js_hypot(size[0], size[1]) / 2.0),
        Obstacle::Polygon { points } => {
            let c = obstacle_center(o);
            let r = points
                .iter()
                .map(|p| js_hypot(p[0] - c[0], p[1] - c[1]))
                .fold(0.0, f64::max);
            (c, r)
        }
    }
}

/// `Math.round(v * 100) / 100`.
fn round_cm(v: f64) -> f64 {
    js_round(v * 100.0) / 100.0
}

/// JavaScript's `Math.round`: halves round up (towards +infinity), unlike `f64::round`.
fn js_round(v: f64) -> f64 {
    let floor = v.floor();
    if v - floor >= 0.5 {
        floor + 1.0
    } else {
        floor
    }
}

/// V8's `Math.hypot` of two numbers, step for step (scaled by the larger, a compensated sum of
/// squares), so that a distance compared with a clearance is the page's to the last bit.
fn js_hypot(a: f64, b: f64) -> f64 {
    let max = a.abs().max(b.abs());
    if max == 0.0 {
        return 0.0;
    }
    let (mut sum, mut compensation) = (0.0_f64, 0.0_f64);
    for v in [a, b] {
        let n = v.abs() / max;
        let summand = n * n - compensation;
        let preliminary = sum + summand;
        compensation = (preliminary - sum) - summand;
        sum = preliminary;
    }
    sum.sqrt() * max
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::document::{AgentStart, SCENE_VERSION};
    use stride_test::stride_test;

    fn scene() -> Scene {
        Scene {
            version: SCENE_VERSION,
            seed: 0,
            agent: AgentStart {
                position: [-9.0, 0.0],
                heading_deg: 0.0,
            },
            goal: [9.0, 0.0],
            obstacles: vec![Obstacle::Cylinder {
                center: [0.0, 0.0],
                radius: 1.0,
            }],
            agents: Vec::new(),
            planner: None,
        }
    }

    #[stride_test]
    fn mulberry32_gives_the_pages_numbers() {
        // seededRandom(1) in Node: the first three draws.
        let mut r = Mulberry32::new(1);
        let first: Vec<f64> = (0..3).map(|_| r.next_f64()).collect();
        assert_eq!(
            first,
            [0.6270739405881613, 0.002735721180215478, 0.5274470399599522]
        );
    }

    #[stride_test]
    fn javascript_rounding_and_hypot() {
        assert_eq!(js_round(2.5), 3.0);
        assert_eq!(js_round(-2.5), -2.0);
        assert_eq!(js_round(0.49999999999999994), 0.0);
        assert_eq!(js_hypot(3.0, 4.0), 5.0);
        assert_eq!(js_hypot(0.0, -2.0), 2.0);
        assert_eq!(js_hypot(0.0, 0.0), 0.0);
    }

    #[stride_test]
    fn a_crowd_keeps_its_clearances_and_the_seed_decides_it() {
        let base = scene();
        let a = with_crowd(&base, 30, 7);
        assert_eq!(a.agents.len(), 30);
        assert_eq!(with_crowd(&base, 30, 7), a);
        assert_ne!(with_crowd(&base, 30, 8).agents, a.agents);
        for (i, s) in a.agents.iter().enumerate() {
            assert!(js_hypot(s.position[0], s.position[1]) > 1.9, "{s:?}");
            assert!(js_hypot(s.goal[0] - s.position[0], s.goal[1] - s.position[1]) >= MIN_TRIP_M);
            for t in &a.agents[i + 1..] {
                assert!(js_hypot(s.position[0] - t.position[0], s.position[1] - t.position[1]) > 1.8);
            }
            assert_eq!(s.heading_deg, s.heading_deg.round());
        }
        // A 20 m square holds fewer than the most: as many as there is room for.
        let packed = with_crowd(&base, 10_000, 1).agents.len();
        assert!((50..MAX_CROWD).contains(&packed), "{packed}");
        assert!(with_crowd(&a, 0, 1).agents.is_empty());
    }
}
