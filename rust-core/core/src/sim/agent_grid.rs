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
    /// Each agent's entry (position now, left out of [`Self::nearest_squared`]) in the order
    /// of `items`, so that a cell's agents are read from one run of memory; kept current by
    /// [`Self::update`] while the agents move.
    slots: Vec<Slot>,
    /// Where each agent's entry is in `slots`.
    slot_of: Vec<usize>,
    cell_of: Vec<usize>,
    fill: Vec<usize>,
}

/// An agent's entry in a cell: its position now, and its index, or none when left out of
/// [`AgentGrid::nearest_squared`] (so a query reads one array, 24 bytes per agent).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Slot {
    position: DVec2,
    agent: Option<u32>,
}

impl Slot {
    fn new(i: usize, (position, left_out): (DVec2, bool)) -> Slot {
        Slot {
            position,
            agent: u32::try_from(i).ok().filter(|_| !left_out),
        }
    }
}

/// Cells along one axis at most; a crowd spread wider gets larger cells instead.
const MAX_CELLS_PER_AXIS: usize = 512;

impl AgentGrid {
    /// Bins the agents by position into cells of `cell` metres at least; each entry is an
    /// agent's position and whether [`Self::nearest_squared`] leaves it out.
    pub fn rebuild(&mut self, entries: &[(DVec2, bool)], cell: f64) {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for (p, _) in entries {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if entries.is_empty() || !lo.is_finite() || !hi.is_finite() {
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
        for (p, _) in entries {
            let c = self.cell_index(*p);
            self.cell_of.push(c);
            self.starts[c + 1] += 1;
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        self.items.clear();
        self.items.resize(entries.len(), 0);
        self.slots.clear();
        self.slots.resize(
            entries.len(),
            Slot {
                position: DVec2::ZERO,
                agent: None,
            },
        );
        self.slot_of.clear();
        self.slot_of.resize(entries.len(), 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.starts);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = self.fill[c];
            self.items[slot] = i;
            self.slots[slot] = Slot::new(i, entries[i]);
            self.slot_of[i] = slot;
            self.fill[c] += 1;
        }
    }

    /// Agent `i` has moved (or reached its goal) since the rebuild: its entry now. It stays in
    /// the cell it was binned in (pass [`Self::nearest_squared`] how far agents have moved).
    pub fn update(&mut self, i: usize, entry: (DVec2, bool)) {
        if let Some(&slot) = self.slot_of.get(i) {
            self.slots[slot] = Slot::new(i, entry);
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

    /// The least squared distance from `p` to the agents [`Self::for_each_near`] lists for
    /// `radius`, at their entries' positions, except agent `skip` and those whose entry says
    /// to leave them out (infinite when none is left): the same value to the bit as the least
    /// over that list, but a cell is skipped when even its nearest point is farther than the
    /// nearest agent found so far. `p`'s own cell goes first, to find a near agent early.
    /// `drift` bounds how far any agent has moved since [`Self::rebuild`] binned it (m; a
    /// cell's agents may have walked out of it by that much).
    pub fn nearest_squared(&self, p: DVec2, radius: f64, drift: f64, skip: usize) -> f64 {
        let mut nearest = f64::INFINITY;
        if self.cols == 0 {
            return nearest;
        }
        // Slices, `while` loops and plain functions rather than `Vec` indexing, inclusive ranges
        // and closures: at the page's WebAssembly opt-level "z" those can stay calls, and this
        // runs for every agent every step.
        let (starts, slots) = (self.starts.as_slice(), self.slots.as_slice());
        let own = self.cell_index(p);
        nearest = nearest_in(&slots[starts[own]..starts[own + 1]], p, skip, nearest);
        let mut within = reach_squared(nearest, drift);
        let span = (radius / self.cell).ceil() as isize;
        let (cx, cy) = ((own % self.cols) as isize, (own / self.cols) as isize);
        let (x_last, y_last) = (
            (cx + span).min(self.cols as isize - 1),
            (cy + span).min(self.rows as isize - 1),
        );
        let mut y = (cy - span).max(0);
        while y <= y_last {
            let gap_y = gap(p.y, self.origin.y + y as f64 * self.cell, self.cell);
            let mut x = (cx - span).max(0);
            while x <= x_last {
                let cell = y as usize * self.cols + x as usize;
                let gap_x = gap(p.x, self.origin.x + x as f64 * self.cell, self.cell);
                if cell != own && gap_x * gap_x + gap_y * gap_y <= within {
                    let before = nearest;
                    nearest = nearest_in(&slots[starts[cell]..starts[cell + 1]], p, skip, nearest);
                    if nearest < before {
                        within = reach_squared(nearest, drift);
                    }
                }
                x += 1;
            }
            y += 1;
        }
        nearest
    }
}

/// The least of `nearest` and the squared distances from `p` to the counted agents of `slots`
/// (every one but `skip` and those left out).
#[inline(always)]
fn nearest_in(slots: &[Slot], p: DVec2, skip: usize, mut nearest: f64) -> f64 {
    for slot in slots {
        let counted = slot.agent.is_some_and(|i| i as usize != skip);
        let d = if counted {
            (slot.position - p).length_squared()
        } else {
            f64::INFINITY
        };
        // A select, not `f64::min` or a branch: the same for every number (NaN never wins
        // either way), one `minsd`, and no misprediction on which agent is nearer.
        nearest = if d < nearest { d } else { nearest };
    }
    nearest
}

/// A cell can hold an agent nearer than `nearest` (squared) only if its nearest point is within
/// this squared distance: the nearest so far, widened by the `drift`, by a micrometre for the
/// rounding of the cell bounds and by a relative 1e-9 for that of the squares.
#[inline(always)]
fn reach_squared(nearest: f64, drift: f64) -> f64 {
    let reach = nearest.sqrt() + drift + 1e-6;
    reach * reach * (1.0 + 1e-9)
}

/// How far `v` lies outside `lo..lo + cell` (0 inside; 0 for NaN too, which never skips a
/// cell); comparisons rather than `f64::max`, whose NaN rules cost more here.
#[inline(always)]
fn gap(v: f64, lo: f64, cell: f64) -> f64 {
    if v < lo {
        lo - v
    } else if v > lo + cell {
        v - (lo + cell)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::rng::Rng;
    use stride_test::stride_test;

    #[stride_test]
    fn the_nearest_is_the_least_over_every_listed_agent_to_the_bit() {
        let mut rng = Rng::new(11);
        let mut grid = AgentGrid::default();
        let mut checked_near = 0;
        for round in 0..60 {
            let n = 1 + round * 7;
            let side = 5.0 + round as f64;
            let binned: Vec<(DVec2, bool)> = (0..n)
                .map(|_| (DVec2::new(rng.range(-side, side), rng.range(-side, side)), false))
                .collect();
            grid.rebuild(&binned, 6.0);
            // Agents walk on after the rebuild, up to `drift` each; some are left out.
            let drift = rng.range(0.0, 0.3);
            let moved: Vec<DVec2> = binned
                .iter()
                .map(|b| b.0 + DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).clamp_length_max(drift))
                .collect();
            let counted: Vec<bool> = (0..n).map(|_| rng.next_f64() > 0.2).collect();
            for j in 0..n {
                grid.update(j, (moved[j], !counted[j]));
            }
            let skip = n / 2;
            for _ in 0..40 {
                let p = DVec2::new(
                    rng.range(-side - 3.0, side + 3.0),
                    rng.range(-side - 3.0, side + 3.0),
                );
                let radius = rng.range(0.5, 9.0);
                let mut brute = f64::INFINITY;
                grid.for_each_near(p, radius, |j| {
                    if counted[j] && j != skip {
                        brute = brute.min((moved[j] - p).length_squared());
                    }
                });
                let fast = grid.nearest_squared(p, radius, drift, skip);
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
            AgentGrid::default().nearest_squared(DVec2::ZERO, 3.0, 0.0, 0),
            f64::INFINITY
        );
    }
}
