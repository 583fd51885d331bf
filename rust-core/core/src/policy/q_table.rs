//! The Q tables learned during training (paper §3.2.3): one table per interval, holding the
//! states sampled while learning and one Q value per neighbour action for each.
//!
//! Visited states are sampled on a regular grid of the continuous parameters (speed error x
//! heading error): the first visit to a cell creates a sampled state at the cell's centre.
//! Because the Voronoi cells of a rectangular lattice are its rectangles, the nearest sampled
//! state of a query (the run-time rule) is its own cell's whenever that cell was visited.

use super::mdp::TaskState;
use super::policy_file::PolicyTable;
use crate::motion::database::MotionDb;

/// Speed errors beyond this are clamped into the edge cells (commands are at most 6 m/s).
pub const SPEED_ERROR_LIMIT_MPS: f64 = 8.0;
const HEADING_ERROR_LIMIT_DEG: f64 = 180.0;
const EMPTY: u32 = u32::MAX;

#[derive(Debug, Clone)]
pub struct QTables {
    cell_mps: f64,
    cell_deg: f64,
    cells_v: usize,
    cells_h: usize,
    /// For interval `i` and cell `c`: the sample index at `i * cells + c`, or `EMPTY`.
    slots: Vec<u32>,
    tables: Vec<IntervalTable>,
}

#[derive(Debug, Clone)]
struct IntervalTable {
    actions: usize,
    /// Cell of each sample, in creation order.
    cells: Vec<u32>,
    /// `cells.len() * actions` values, row-major.
    q: Vec<f64>,
}

impl QTables {
    pub fn new(db: &MotionDb, cell_mps: f64, cell_deg: f64) -> Self {
        let cells_v = ((2.0 * SPEED_ERROR_LIMIT_MPS / cell_mps).ceil() as usize).max(1);
        let cells_h = ((2.0 * HEADING_ERROR_LIMIT_DEG / cell_deg).ceil() as usize).max(1);
        Self {
            cell_mps,
            cell_deg,
            cells_v,
            cells_h,
            slots: vec![EMPTY; db.intervals.len() * cells_v * cells_h],
            tables: db
                .intervals
                .iter()
                .map(|i| IntervalTable {
                    actions: i.neighbors.len(),
                    cells: Vec::new(),
                    q: Vec::new(),
                })
                .collect(),
        }
    }

    fn cell_of(&self, state: TaskState) -> usize {
        let v = (state.speed_error_mps + SPEED_ERROR_LIMIT_MPS) / self.cell_mps;
        let h = (state.heading_error_deg + HEADING_ERROR_LIMIT_DEG) / self.cell_deg;
        floor_within(v, self.cells_v) * self.cells_h + floor_within(h, self.cells_h)
    }

    fn centre_of(&self, cell: usize) -> [f64; 2] {
        let (v, h) = (cell / self.cells_h, cell % self.cells_h);
        [
            -SPEED_ERROR_LIMIT_MPS + (v as f64 + 0.5) * self.cell_mps,
            -HEADING_ERROR_LIMIT_DEG + (h as f64 + 0.5) * self.cell_deg,
        ]
    }

    /// The sampled state of `interval` whose cell holds `state`, and whether it was created
    /// just now (with Q = 0, for the caller to initialize).
    pub fn sample(&mut self, interval: usize, state: TaskState) -> (usize, bool) {
        let cell = self.cell_of(state);
        let slot = interval * self.cells_v * self.cells_h + cell;
        if self.slots[slot] != EMPTY {
            return (self.slots[slot] as usize, false);
        }
        let table = &mut self.tables[interval];
        let index = table.cells.len();
        table.cells.push(cell as u32);
        table.q.resize(table.q.len() + table.actions, 0.0);
        self.slots[slot] = index as u32;
        (index, true)
    }

    /// The sampled state (its cell centre) of a sample.
    pub fn state_of(&self, interval: usize, sample: usize) -> TaskState {
        let [speed_error_mps, heading_error_deg] =
            self.centre_of(self.tables[interval].cells[sample] as usize);
        TaskState {
            speed_error_mps,
            heading_error_deg,
        }
    }

    #[inline(always)]
    pub fn q(&self, interval: usize, sample: usize) -> &[f64] {
        let t = &self.tables[interval];
        &t.q[sample * t.actions..(sample + 1) * t.actions]
    }

    #[inline(always)]
    pub fn q_mut(&mut self, interval: usize, sample: usize) -> &mut [f64] {
        let t = &mut self.tables[interval];
        &mut t.q[sample * t.actions..(sample + 1) * t.actions]
    }

    pub fn sampled_states(&self) -> usize {
        self.tables.iter().map(|t| t.cells.len()).sum()
    }

    /// The tables as stored in a policy file: states at their cell centres, sorted by cell so
    /// the file does not depend on visiting order; Q rounded to `decimals` places.
    pub fn to_policy_tables(&self, decimals: i32) -> Vec<PolicyTable> {
        let scale = libm::pow(10.0, f64::from(decimals));
        self.tables
            .iter()
            .enumerate()
            .map(|(interval, t)| {
                let order =
                    crate::geometry::sort::stable_order(t.cells.len(), &|a, b| t.cells[a].cmp(&t.cells[b]));
                PolicyTable {
                    interval,
                    states: order
                        .iter()
                        .map(|&s| self.centre_of(t.cells[s] as usize))
                        .collect(),
                    q: order
                        .iter()
                        .map(|&s| {
                            t.q[s * t.actions..(s + 1) * t.actions]
                                .iter()
                                // +0.0 turns a rounded -0 into 0 so the JSON never says "-0.0".
                                .map(|&x| (x * scale).round() / scale + 0.0)
                                .collect()
                        })
                        .collect(),
                }
            })
            .collect()
    }
}

/// `x.floor().clamp(0.0, (n - 1) as f64) as usize` (out-of-range values land on an edge, NaN
/// on 0) without calling `floor`, a library function on baseline x86-64: a value in
/// `(0, n - 1)` truncates to its floor, and `floor(x) >= n - 1` exactly when `x >= n - 1`.
#[inline]
fn floor_within(x: f64, n: usize) -> usize {
    let last = n - 1;
    if x >= last as f64 {
        last
    } else if x > 0.0 {
        x as usize
    } else {
        0
    }
}

/// Index of the largest value, the lowest index on ties (neighbours are sorted by cost, so a
/// tie goes to the most similar one). `None` for an empty slice.
#[inline(always)]
pub fn argmax(values: &[f64]) -> Option<usize> {
    let (&first, rest) = values.split_first()?;
    // The best value is kept beside its index (not read back from the slice each time), so
    // the compiler can select instead of branching on each comparison, which it mispredicts.
    let (mut best, mut best_value) = (0, first);
    for (i, &v) in rest.iter().enumerate() {
        // A value replaces the best unless it is `<=` it: so a NaN is taken, as it always was.
        if v > best_value || v.is_nan() || best_value.is_nan() {
            best = i + 1;
            best_value = v;
        }
    }
    Some(best)
}
