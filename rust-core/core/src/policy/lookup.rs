//! The run-time controller (paper §3.2.3): take the table of the playing interval, find the
//! sampled state nearest to the current one (Euclidean distance over the errors divided by
//! the policy's task scales) and play its most valuable neighbour.
//!
//! This runs at every interval switch of every agent, so everything is laid out at load time:
//! one flat array of normalized states, the best action of each precomputed, and per table a
//! uniform grid (compressed rows) that a query searches ring by ring outward from its cell,
//! stopping as soon as no unvisited ring can hold a closer state. A query allocates nothing.

use super::mdp::TaskState;
use super::policy_file::PolicyFile;
use super::q_table::argmax;
use crate::motion::database::MotionDb;

/// Tables this small are scanned directly; a grid would cost more than it saves.
const LINEAR_SCAN_MAX: usize = 24;
/// Roughly this many states per grid cell.
const STATES_PER_CELL: f64 = 2.0;
/// Grid cells per axis at most (bounds memory for pathological, very spread tables).
const MAX_CELLS_PER_AXIS: usize = 256;

#[derive(Debug, Clone)]
struct TableIndex {
    /// Range of this table's states in the flat arrays.
    first: u32,
    len: u32,
    /// Grid (unused when `cells_x == 0`, i.e. scanned linearly).
    origin: [f64; 2],
    cell: f64,
    cells_x: u32,
    cells_y: u32,
    /// Offset of this table's `cells_x * cells_y + 1` row starts in `cell_starts`.
    cell_starts_at: u32,
}

#[derive(Debug, Clone)]
pub struct PolicyLookup {
    inv_scale: [f64; 2],
    tables: Vec<TableIndex>,
    /// Normalized states of all tables, table by table.
    states: Vec<[f64; 2]>,
    /// Best neighbour (index into the interval's neighbour list) of each state.
    best: Vec<u16>,
    /// Q-values of every state's actions, state by state (`q_starts[s]..q_starts[s + 1]`),
    /// kept for inspection (the page shows them beside the neighbours).
    q_values: Vec<f64>,
    q_starts: Vec<u32>,
    /// Neighbour ids of each interval, copied so a lookup needs no database.
    neighbor_ids: Vec<Vec<usize>>,
    /// Per grid cell, where its states start in `cell_items` (global indices into `states`).
    cell_starts: Vec<u32>,
    cell_items: Vec<u32>,
}

impl PolicyLookup {
    /// Builds the run-time tables from a policy already validated against `db`.
    pub fn new(policy: &PolicyFile, db: &MotionDb) -> crate::Result<Self> {
        policy.validate_against(db)?;
        let hp = &policy.hyperparameters;
        let inv_scale = [1.0 / hp.speed_scale_mps, 1.0 / hp.heading_scale_deg];
        let mut lookup = Self {
            inv_scale,
            tables: Vec::with_capacity(policy.tables.len()),
            states: Vec::new(),
            best: Vec::new(),
            q_values: Vec::new(),
            q_starts: vec![0],
            neighbor_ids: db
                .intervals
                .iter()
                .map(|i| i.neighbors.iter().map(|n| n.id).collect())
                .collect(),
            cell_starts: Vec::new(),
            cell_items: Vec::new(),
        };
        for table in &policy.tables {
            if db.intervals[table.interval].neighbors.len() > usize::from(u16::MAX) {
                crate::bail!("interval {} has too many neighbours", table.interval);
            }
            let first = lookup.states.len();
            for (state, q) in table.states.iter().zip(&table.q) {
                lookup
                    .states
                    .push([state[0] * inv_scale[0], state[1] * inv_scale[1]]);
                lookup.best.push(argmax(q).unwrap_or(0) as u16);
                lookup.q_values.extend_from_slice(q);
                lookup.q_starts.push(lookup.q_values.len() as u32);
            }
            let index = lookup.index_table(first, table.states.len());
            lookup.tables.push(index);
        }
        Ok(lookup)
    }

    /// Parses, validates and indexes a policy document in one go.
    pub fn from_json(text: &str, db: &MotionDb) -> crate::Result<Self> {
        Self::new(&PolicyFile::from_json(text, db)?, db)
    }

    fn index_table(&mut self, first: usize, len: usize) -> TableIndex {
        let mut index = TableIndex {
            first: first as u32,
            len: len as u32,
            origin: [0.0, 0.0],
            cell: 1.0,
            cells_x: 0,
            cells_y: 0,
            cell_starts_at: self.cell_starts.len() as u32,
        };
        if len <= LINEAR_SCAN_MAX {
            return index;
        }
        let points = &self.states[first..first + len];
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        let extent = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
        // Square cells holding about STATES_PER_CELL states each if the states were uniform.
        let mut cell = (extent[0] * extent[1] * STATES_PER_CELL / len as f64).sqrt();
        cell = cell
            .max(extent[0].max(extent[1]) / MAX_CELLS_PER_AXIS as f64)
            .max(1e-9);
        let cells_x = ((extent[0] / cell).floor() as usize + 1).min(MAX_CELLS_PER_AXIS);
        let cells_y = ((extent[1] / cell).floor() as usize + 1).min(MAX_CELLS_PER_AXIS);
        index.origin = lo;
        index.cell = cell;
        index.cells_x = cells_x as u32;
        index.cells_y = cells_y as u32;
        // Counting sort of the states into cells (compressed rows).
        let cell_of = |p: &[f64; 2]| grid_cell(p, lo, cell, cells_x, cells_y);
        let mut counts = vec![0u32; cells_x * cells_y + 1];
        for p in points {
            let (cx, cy) = cell_of(p);
            counts[cy * cells_x + cx + 1] += 1;
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let base = self.cell_items.len();
        self.cell_items.resize(base + len, 0);
        let mut fill = counts.clone();
        for (offset, p) in points.iter().enumerate() {
            let (cx, cy) = cell_of(p);
            let slot = &mut fill[cy * cells_x + cx];
            self.cell_items[base + *slot as usize] = (first + offset) as u32;
            *slot += 1;
        }
        self.cell_starts.extend(counts.iter().map(|&c| base as u32 + c));
        index
    }

    /// Index (into the flat state arrays) of the sampled state of `interval` nearest to
    /// `state`; ties go to the state listed first. `None` for an unknown interval or an empty
    /// table.
    pub fn nearest_state(&self, interval: usize, state: TaskState) -> Option<usize> {
        let t = self.tables.get(interval)?;
        if t.len == 0 {
            return None;
        }
        let q = [
            state.speed_error_mps * self.inv_scale[0],
            state.heading_error_deg * self.inv_scale[1],
        ];
        if !(q[0].is_finite() && q[1].is_finite()) {
            return None;
        }
        let mut best = (f64::INFINITY, usize::MAX);
        let consider = |i: usize, best: &mut (f64, usize)| {
            let p = self.states[i];
            let d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
            if d < best.0 || (d == best.0 && i < best.1) {
                *best = (d, i);
            }
        };
        if t.cells_x == 0 {
            for i in t.first as usize..(t.first + t.len) as usize {
                consider(i, &mut best);
            }
            return Some(best.1);
        }
        let (nx, ny) = (t.cells_x as usize, t.cells_y as usize);
        let (cx, cy) = grid_cell(&q, t.origin, t.cell, nx, ny);
        let starts = &self.cell_starts[t.cell_starts_at as usize..];
        for ring in 0..nx.max(ny) {
            let (y0, y1) = (cy as isize - ring as isize, cy as isize + ring as isize);
            let (x0, x1) = (cx as isize - ring as isize, cx as isize + ring as isize);
            let visit = |x: isize, y: isize, best: &mut (f64, usize)| {
                if x < 0 || x >= nx as isize {
                    return;
                }
                let c = y as usize * nx + x as usize;
                for &i in &self.cell_items[starts[c] as usize..starts[c + 1] as usize] {
                    consider(i as usize, best);
                }
            };
            for y in y0.max(0)..=y1.min(ny as isize - 1) {
                if y == y0 || y == y1 {
                    for x in x0..=x1 {
                        visit(x, y, &mut best);
                    }
                } else {
                    // Inside the ring's rows only its left and right columns are new cells.
                    visit(x0, y, &mut best);
                    if x1 != x0 {
                        visit(x1, y, &mut best);
                    }
                }
            }
            // States in rings beyond this one are at least `ring * cell` away: the query's
            // projection into the grid lies in the centre cell, and projecting onto a convex
            // box never lengthens distances to points inside it.
            let bound = ring as f64 * t.cell;
            if best.1 != usize::MAX && best.0 < bound * bound {
                break;
            }
        }
        Some(best.1)
    }

    /// Index into the playing interval's neighbour list of the action to play, or `None` when
    /// the interval has no table states or no neighbours.
    pub fn best_action(&self, interval: usize, state: TaskState) -> Option<usize> {
        let i = self.nearest_state(interval, state)?;
        let action = usize::from(self.best[i]);
        (action < self.neighbor_ids.get(interval)?.len()).then_some(action)
    }

    /// The interval to play after `interval`, or `None` (no table entry or no neighbours).
    pub fn choose_next(&self, interval: usize, state: TaskState) -> Option<usize> {
        let action = self.best_action(interval, state)?;
        Some(self.neighbor_ids[interval][action])
    }

    /// Sampled states over all tables (each holds one Q-value per neighbour).
    pub fn table_entries(&self) -> usize {
        self.states.len()
    }

    /// The Q-value of action `action` (index into the interval's neighbour list) at the
    /// sampled state with flat index `state` (as [`Self::nearest_state`] returns it).
    /// The scales of the task error the policy was trained with.
    pub fn task_scales(&self) -> crate::policy::mdp::TaskScales {
        crate::policy::mdp::TaskScales {
            speed_mps: 1.0 / self.inv_scale[0],
            heading_deg: 1.0 / self.inv_scale[1],
        }
    }

    pub fn q_value(&self, state: usize, action: usize) -> Option<f64> {
        let start = *self.q_starts.get(state)? as usize;
        let end = *self.q_starts.get(state + 1)? as usize;
        self.q_values[start..end].get(action).copied()
    }

    /// The sampled state at a flat index, in physical units (for tests and inspection).
    pub fn state_at(&self, index: usize) -> Option<TaskState> {
        let p = self.states.get(index)?;
        Some(TaskState {
            speed_error_mps: p[0] / self.inv_scale[0],
            heading_error_deg: p[1] / self.inv_scale[1],
        })
    }

    /// Range of flat state indices belonging to `interval`'s table.
    pub fn table_range(&self, interval: usize) -> Option<std::ops::Range<usize>> {
        let t = self.tables.get(interval)?;
        Some(t.first as usize..(t.first + t.len) as usize)
    }

    pub fn intervals(&self) -> usize {
        self.tables.len()
    }
}

/// The grid cell holding `p`, clamped into the grid (so also the cell of `p`'s projection
/// onto the grid's box).
fn grid_cell(p: &[f64; 2], origin: [f64; 2], cell: f64, nx: usize, ny: usize) -> (usize, usize) {
    let fx = ((p[0] - origin[0]) / cell).floor().clamp(0.0, (nx - 1) as f64);
    let fy = ((p[1] - origin[1]) / cell).floor().clamp(0.0, (ny - 1) as f64);
    (fx as usize, fy as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::synthetic_db;
    use crate::policy::fingerprint::db_fingerprint;
    use crate::policy::hyperparameters::Hyperparameters;
    use crate::policy::policy_file::{
        DatabaseRef, PolicyTable, TrainingSummary, POLICY_FORMAT, POLICY_VERSION,
    };
    use crate::scene::rng::PolicyRng;
    use stride_test::stride_test;

    /// A policy over `db` whose tables hold random states: some uniform, some clustered,
    /// some on a lattice (exact ties), of sizes from 0 to a few thousand.
    fn random_policy(db: &MotionDb, rng: &mut PolicyRng) -> PolicyFile {
        let tables = db
            .intervals
            .iter()
            .map(|interval| {
                let n = match interval.id % 5 {
                    0 => 0,
                    1 => 1 + rng.below(LINEAR_SCAN_MAX),
                    2 => 200 + rng.below(3000),
                    _ => 30 + rng.below(300),
                };
                let states: Vec<[f64; 2]> = (0..n)
                    .map(|i| match interval.id % 3 {
                        0 => [rng.range(-7.0, 7.0), rng.range(-180.0, 180.0)],
                        1 => [rng.range(-0.3, 0.4) + (i % 3) as f64, rng.range(-5.0, 5.0) * 0.5],
                        _ => [
                            (rng.below(20) as f64) * 0.5 - 5.0,
                            (rng.below(18) as f64) * 20.0 - 170.0,
                        ],
                    })
                    .collect();
                let k = interval.neighbors.len();
                let q = states
                    .iter()
                    .map(|_| (0..k).map(|_| rng.range(-1.0, 1.0)).collect())
                    .collect();
                PolicyTable {
                    interval: interval.id,
                    states,
                    q,
                }
            })
            .collect();
        PolicyFile {
            format: POLICY_FORMAT.into(),
            version: POLICY_VERSION,
            database: DatabaseRef {
                fingerprint: db_fingerprint(db),
                intervals: db.intervals.len(),
                k: db.k,
            },
            hyperparameters: Hyperparameters::defaults_for_k(db.k),
            training: TrainingSummary {
                steps: 0,
                sampled_states: 0,
            },
            tables,
        }
    }

    fn brute_force(policy: &PolicyFile, interval: usize, s: TaskState) -> Option<usize> {
        let hp = &policy.hyperparameters;
        let table = &policy.tables[interval];
        let mut best: Option<(f64, usize)> = None;
        for (i, p) in table.states.iter().enumerate() {
            let d = ((p[0] - s.speed_error_mps) / hp.speed_scale_mps).powi(2)
                + ((p[1] - s.heading_error_deg) / hp.heading_scale_deg).powi(2);
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, i));
            }
        }
        best.map(|b| b.1)
    }

    #[stride_test]
    fn grid_lookup_equals_brute_force_nearest_state() {
        let db = synthetic_db(3, 5, 4, 8);
        let mut rng = PolicyRng::new(99);
        let policy = random_policy(&db, &mut rng);
        let lookup = PolicyLookup::new(&policy, &db).unwrap();
        let mut gridded = 0;
        for interval in 0..db.intervals.len() {
            gridded += usize::from(lookup.tables[interval].cells_x > 0);
            let range = lookup.table_range(interval).unwrap();
            for _ in 0..300 {
                // Inside the tables' span, far outside it, and exactly on sampled states.
                let s = match rng.below(3) {
                    0 => TaskState {
                        speed_error_mps: rng.range(-8.0, 8.0),
                        heading_error_deg: rng.range(-180.0, 180.0),
                    },
                    1 => TaskState {
                        speed_error_mps: rng.range(-60.0, 60.0),
                        heading_error_deg: rng.range(-900.0, 900.0),
                    },
                    _ if !range.is_empty() => {
                        let p = policy.tables[interval].states[rng.below(range.len())];
                        TaskState {
                            speed_error_mps: p[0],
                            heading_error_deg: p[1],
                        }
                    }
                    _ => TaskState {
                        speed_error_mps: 0.0,
                        heading_error_deg: 0.0,
                    },
                };
                let expected = brute_force(&policy, interval, s);
                let got = lookup.nearest_state(interval, s).map(|i| i - range.start);
                assert_eq!(got, expected, "interval {interval}, query {s:?}");
                // And the action is that state's most valuable neighbour.
                if let Some(i) = expected {
                    let q = &policy.tables[interval].q[i];
                    assert_eq!(lookup.best_action(interval, s), argmax(q));
                    let next = lookup.choose_next(interval, s).unwrap();
                    assert_eq!(next, db.intervals[interval].neighbors[argmax(q).unwrap()].id);
                    // The kept Q-values are the file's, action by action.
                    let flat = range.start + i;
                    for (action, value) in q.iter().enumerate() {
                        assert_eq!(lookup.q_value(flat, action), Some(*value));
                    }
                    assert_eq!(lookup.q_value(flat, q.len()), None);
                }
            }
        }
        assert!(gridded >= 10, "only {gridded} tables used the grid");
    }

    #[stride_test]
    fn unknown_intervals_empty_tables_and_nan_give_none() {
        let db = synthetic_db(2, 3, 3, 8);
        let policy = random_policy(&db, &mut PolicyRng::new(1));
        let lookup = PolicyLookup::new(&policy, &db).unwrap();
        let s = TaskState {
            speed_error_mps: 0.0,
            heading_error_deg: 0.0,
        };
        assert_eq!(lookup.choose_next(db.intervals.len(), s), None);
        assert_eq!(lookup.choose_next(0, s), None, "table 0 is empty");
        let nan = TaskState {
            speed_error_mps: f64::NAN,
            heading_error_deg: 0.0,
        };
        assert_eq!(lookup.choose_next(1, nan), None);
        assert!(lookup.choose_next(1, s).is_some());
    }
}
