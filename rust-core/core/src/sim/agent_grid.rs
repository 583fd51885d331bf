//! A uniform grid over the agents, rebuilt every step (counting sort into flat arrays, so it
//! allocates nothing once warm and lists neighbours in a fixed order), for the "each agent is
//! an obstacle to the others" queries of a crowd.

use glam::DVec2;

#[derive(Debug, Clone, Default)]
pub struct AgentGrid {
    cell: f64,
    origin: DVec2,
    cols: usize,
    rows: usize,
    /// `starts[c]..starts[c + 1]` indexes `items` for cell `c`.
    starts: Vec<usize>,
    items: Vec<usize>,
    cell_of: Vec<usize>,
    fill: Vec<usize>,
}

/// Cells along one axis at most; a crowd spread wider gets larger cells instead.
const MAX_CELLS_PER_AXIS: usize = 512;

impl AgentGrid {
    pub fn rebuild(&mut self, positions: &[DVec2], cell: f64) {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in positions {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if positions.is_empty() || !lo.is_finite() || !hi.is_finite() {
            lo = DVec2::ZERO;
            hi = DVec2::ZERO;
        }
        let extent = (hi - lo).max_element();
        self.cell = cell.max(extent / MAX_CELLS_PER_AXIS as f64).max(1e-3);
        self.origin = lo;
        self.cols = ((hi.x - lo.x) / self.cell) as usize + 1;
        self.rows = ((hi.y - lo.y) / self.cell) as usize + 1;
        let cells = self.cols * self.rows;
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in positions {
            let c = self.cell_index(*p);
            self.cell_of.push(c);
            self.starts[c + 1] += 1;
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        self.items.clear();
        self.items.resize(positions.len(), 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.starts);
        for (i, &c) in self.cell_of.iter().enumerate() {
            self.items[self.fill[c]] = i;
            self.fill[c] += 1;
        }
    }

    fn cell_index(&self, p: DVec2) -> usize {
        let x = (((p.x - self.origin.x) / self.cell).max(0.0) as usize).min(self.cols - 1);
        let y = (((p.y - self.origin.y) / self.cell).max(0.0) as usize).min(self.rows - 1);
        y * self.cols + x
    }

    /// Calls `f` with every agent whose cell lies within `radius` of `p` (a superset of the
    /// agents within `radius`), in a fixed order.
    pub fn for_each_near(&self, p: DVec2, radius: f64, mut f: impl FnMut(usize)) {
        if self.cols == 0 {
            return;
        }
        let span = (radius / self.cell).ceil() as isize;
        let c = self.cell_index(p);
        let (cx, cy) = ((c % self.cols) as isize, (c / self.cols) as isize);
        // Slices and `while` loops rather than `Vec` indexing and inclusive ranges: in the page's
        // WebAssembly build (opt-level "z", docs/benchmarks.md) those are calls, and this runs
        // for every agent every step (the crowd was 1.3-1.7x slower with them).
        let (starts, items) = (self.starts.as_slice(), self.items.as_slice());
        let (x_last, y_last) = (
            (cx + span).min(self.cols as isize - 1),
            (cy + span).min(self.rows as isize - 1),
        );
        let mut y = (cy - span).max(0);
        while y <= y_last {
            let mut x = (cx - span).max(0);
            while x <= x_last {
                let cell = y as usize * self.cols + x as usize;
                for &i in &items[starts[cell]..starts[cell + 1]] {
                    f(i);
                }
                x += 1;
            }
            y += 1;
        }
    }
}
