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
        for y in (cy - span).max(0)..=(cy + span).min(self.rows as isize - 1) {
            for x in (cx - span).max(0)..=(cx + span).min(self.cols as isize - 1) {
                let cell = y as usize * self.cols + x as usize;
                for &i in &self.items[self.starts[cell]..self.starts[cell + 1]] {
                    f(i);
                }
            }
        }
    }

    /// The least squared distance from `p` to the agents [`Self::for_each_near`] lists for
    /// `radius` (at the positions `position_of` gives, `None` for an agent not to count;
    /// infinite when none counts): the same value to the bit, but a cell is skipped when even
    /// its nearest point is farther than the nearest agent found so far. `p`'s own cell goes
    /// first, to find a near agent early. `drift` bounds how far any agent has moved since
    /// [`Self::rebuild`] binned it (m; a cell's agents may have walked out of it by that much).
    pub fn nearest_squared(
        &self,
        p: DVec2,
        radius: f64,
        drift: f64,
        mut position_of: impl FnMut(usize) -> Option<DVec2>,
    ) -> f64 {
        let mut nearest = f64::INFINITY;
        if self.cols == 0 {
            return nearest;
        }
        let mut visit = |cell: usize, nearest: &mut f64| {
            for &i in &self.items[self.starts[cell]..self.starts[cell + 1]] {
                if let Some(q) = position_of(i) {
                    let d = (q - p).length_squared();
                    // `<`, not `f64::min`: the same for every number (NaN never wins either
                    // way) without min's NaN handling on the loop's critical path.
                    if d < *nearest {
                        *nearest = d;
                    }
                }
            }
        };
        let own = self.cell_index(p);
        visit(own, &mut nearest);
        let span = (radius / self.cell).ceil() as isize;
        let (cx, cy) = ((own % self.cols) as isize, (own / self.cols) as isize);
        for y in (cy - span).max(0)..=(cy + span).min(self.rows as isize - 1) {
            for x in (cx - span).max(0)..=(cx + span).min(self.cols as isize - 1) {
                let cell = y as usize * self.cols + x as usize;
                if cell == own {
                    continue;
                }
                // Nearest point of the cell, less the drift and a micrometre for the rounding
                // of these bounds; skipped only if every agent in it must be farther (with a
                // relative margin for the rounding of the squares).
                let (x0, y0) = (
                    self.origin.x + x as f64 * self.cell,
                    self.origin.y + y as f64 * self.cell,
                );
                let gap_x = (x0 - p.x).max(p.x - (x0 + self.cell)).max(0.0);
                let gap_y = (y0 - p.y).max(p.y - (y0 + self.cell)).max(0.0);
                let bound = (gap_x * gap_x + gap_y * gap_y).sqrt() - drift - 1e-6;
                if bound > 0.0 && bound * bound > nearest * (1.0 + 1e-9) {
                    continue;
                }
                visit(cell, &mut nearest);
            }
        }
        nearest
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::rng::Rng;
    #[cfg(target_family = "wasm")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
    fn the_nearest_is_the_least_over_every_listed_agent_to_the_bit() {
        let mut rng = Rng::new(11);
        let mut grid = AgentGrid::default();
        let mut checked_near = 0;
        for round in 0..60 {
            let n = 1 + round * 7;
            let side = 5.0 + round as f64;
            let binned: Vec<DVec2> = (0..n)
                .map(|_| DVec2::new(rng.range(-side, side), rng.range(-side, side)))
                .collect();
            grid.rebuild(&binned, 6.0);
            // Agents walk on after the rebuild, up to `drift` each; some are left out.
            let drift = rng.range(0.0, 0.3);
            let moved: Vec<DVec2> = binned
                .iter()
                .map(|b| *b + DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).clamp_length_max(drift))
                .collect();
            let counted: Vec<bool> = (0..n).map(|_| rng.next_f64() > 0.2).collect();
            for _ in 0..40 {
                let p = DVec2::new(
                    rng.range(-side - 3.0, side + 3.0),
                    rng.range(-side - 3.0, side + 3.0),
                );
                let radius = rng.range(0.5, 9.0);
                let mut brute = f64::INFINITY;
                grid.for_each_near(p, radius, |j| {
                    if counted[j] {
                        brute = brute.min((moved[j] - p).length_squared());
                    }
                });
                let fast = grid.nearest_squared(p, radius, drift, |j| counted[j].then_some(moved[j]));
                assert_eq!(
                    fast.to_bits(),
                    brute.to_bits(),
                    "p {p} radius {radius}: {fast} vs {brute}"
                );
                checked_near += usize::from(brute < 4.0);
            }
        }
        assert!(checked_near > 300, "{checked_near}");
        assert_eq!(
            AgentGrid::default().nearest_squared(DVec2::ZERO, 3.0, 0.0, |_| None),
            f64::INFINITY
        );
    }
}
