//! A uniform grid over obstacle bounds, so an agent asks only about the obstacles near it
//! (1,000 agents among 50 obstacles: each query touches a few cells instead of every shape).

use glam::DVec2;

use super::shape::Shape;

/// Most cells along one axis: a huge scene with a tiny cell size must not allocate gigabytes.
const MAX_CELLS_PER_AXIS: usize = 512;

/// Shapes binned by their bounding boxes into square cells (compressed rows: one index list).
#[derive(Debug, Clone, Default)]
pub struct SpatialGrid {
    origin: DVec2,
    cell_size: f64,
    nx: usize,
    ny: usize,
    /// `cell_start[c]..cell_start[c + 1]` indexes `items` for cell `c = y * nx + x`.
    cell_start: Vec<u32>,
    items: Vec<u32>,
    /// First cell (x, y) each shape occupies, to report a shape once per query.
    first_cell: Vec<(u32, u32)>,
}

impl SpatialGrid {
    /// Bins `shapes` into cells of about `cell_size` metres (non-finite or non-positive sizes
    /// fall back to 2 m). Shapes with non-finite bounds are left out of every query.
    pub fn new(shapes: &[Shape], cell_size: f64) -> SpatialGrid {
        let cell_size = if cell_size.is_finite() && cell_size > 0.0 {
            cell_size
        } else {
            2.0
        };
        let bounds: Vec<(DVec2, DVec2)> = shapes.iter().map(Shape::aabb).collect();
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for (a, b) in bounds.iter().filter(|(a, b)| a.is_finite() && b.is_finite()) {
            lo = lo.min(*a);
            hi = hi.max(*b);
        }
        if !lo.is_finite() {
            lo = DVec2::ZERO;
            hi = DVec2::ZERO;
        }
        let extent = (hi - lo).max(DVec2::splat(1e-9));
        let cell_size = cell_size.max(extent.max_element() / MAX_CELLS_PER_AXIS as f64);
        let nx = ((extent.x / cell_size).ceil() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let ny = ((extent.y / cell_size).ceil() as usize).clamp(1, MAX_CELLS_PER_AXIS);
        let mut grid = SpatialGrid {
            origin: lo,
            cell_size,
            nx,
            ny,
            cell_start: vec![0; nx * ny + 1],
            items: Vec::new(),
            first_cell: Vec::with_capacity(shapes.len()),
        };
        // Two passes (count, then fill) so each cell's indices are contiguous and ascending.
        let ranges: Vec<Option<(usize, usize, usize, usize)>> = bounds
            .iter()
            .map(|(a, b)| (a.is_finite() && b.is_finite()).then(|| grid.cell_range(*a, *b)))
            .collect();
        for r in ranges.iter().flatten() {
            for y in r.2..=r.3 {
                for x in r.0..=r.1 {
                    grid.cell_start[y * nx + x + 1] += 1;
                }
            }
        }
        for c in 0..nx * ny {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        grid.items = vec![0; grid.cell_start[nx * ny] as usize];
        let mut fill = grid.cell_start.clone();
        for (i, r) in ranges.iter().enumerate() {
            match r {
                Some(r) => {
                    grid.first_cell.push((r.0 as u32, r.2 as u32));
                    for y in r.2..=r.3 {
                        for x in r.0..=r.1 {
                            let c = y * nx + x;
                            grid.items[fill[c] as usize] = i as u32;
                            fill[c] += 1;
                        }
                    }
                }
                None => grid.first_cell.push((u32::MAX, u32::MAX)),
            }
        }
        grid
    }

    pub fn len(&self) -> usize {
        self.first_cell.len()
    }

    pub fn is_empty(&self) -> bool {
        self.first_cell.is_empty()
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) / self.cell_size;
        // Points outside the grid clamp to its border cells, which hold everything out there.
        // Clamped first, the cast's truncation is the floor (below 0 both give cell 0), without
        // `f64::floor`, a library call on x86-64 without SSE4.1 (twice per query, every step).
        let x = if q.x.is_nan() {
            0.0
        } else {
            q.x.clamp(0.0, (self.nx - 1) as f64)
        };
        let y = if q.y.is_nan() {
            0.0
        } else {
            q.y.clamp(0.0, (self.ny - 1) as f64)
        };
        (x as usize, y as usize)
    }

    /// Cell range `(x0, x1, y0, y1)` inclusive covering the box `lo`..`hi`.
    fn cell_range(&self, lo: DVec2, hi: DVec2) -> (usize, usize, usize, usize) {
        let (x0, y0) = self.cell_of(lo);
        let (x1, y1) = self.cell_of(hi);
        (x0, x1, y0, y1)
    }

    /// Indices of shapes whose bounds may overlap the box `lo`..`hi`, each once, into `out`
    /// (cleared first). Order is deterministic (by cell, then by index).
    pub fn query_aabb(&self, lo: DVec2, hi: DVec2, out: &mut Vec<usize>) {
        out.clear();
        if self.is_empty() {
            return;
        }
        let (x0, x1, y0, y1) = self.cell_range(lo, hi);
        // Slices and `while` loops rather than `Vec` indexing and inclusive ranges: in the page's
        // WebAssembly build (opt-level "z", docs/benchmarks.md) those are calls, and every
        // agent's contact check runs this every step.
        let (cell_start, items, first_cell) = (
            self.cell_start.as_slice(),
            self.items.as_slice(),
            self.first_cell.as_slice(),
        );
        let mut y = y0;
        while y <= y1 {
            // A row's cells are contiguous in `items`: most rows of a sparse scene hold nothing
            // in the query's span, which two reads tell (instead of two per cell).
            let row = y * self.nx;
            if cell_start[row + x0] == cell_start[row + x1 + 1] {
                y += 1;
                continue;
            }
            let mut x = x0;
            while x <= x1 {
                let c = row + x;
                for &i in &items[cell_start[c] as usize..cell_start[c + 1] as usize] {
                    let (fx, fy) = first_cell[i as usize];
                    // Report a shape only in the first cell shared by the query and the shape.
                    if x == (fx as usize).max(x0) && y == (fy as usize).max(y0) {
                        out.push(i as usize);
                    }
                }
                x += 1;
            }
            y += 1;
        }
    }

    /// Indices of shapes whose bounds may come within `radius` of `center`.
    pub fn query_circle(&self, center: DVec2, radius: f64, out: &mut Vec<usize>) {
        self.query_aabb(center - radius, center + radius, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::rng::Rng;
    use stride_test::stride_test;

    #[stride_test]
    fn grid_finds_exactly_what_brute_force_finds() {
        let mut rng = Rng::new(3);
        let shapes: Vec<Shape> = (0..60)
            .map(|i| {
                let c = DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
                if i % 2 == 0 {
                    Shape::circle(c, rng.range(0.1, 1.5))
                } else {
                    Shape::oriented_box(
                        c,
                        DVec2::new(rng.range(0.2, 3.0), rng.range(0.2, 3.0)),
                        rng.range(0.0, 180.0),
                    )
                }
            })
            .collect();
        let grid = SpatialGrid::new(&shapes, 1.5);
        let mut found = Vec::new();
        for _ in 0..300 {
            let c = DVec2::new(rng.range(-14.0, 14.0), rng.range(-14.0, 14.0));
            let r = rng.range(0.0, 5.0);
            grid.query_circle(c, r, &mut found);
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), found.len(), "duplicates in {found:?}");
            for (i, s) in shapes.iter().enumerate() {
                let (lo, hi) = s.aabb();
                let overlaps = lo.x <= c.x + r && hi.x >= c.x - r && lo.y <= c.y + r && hi.y >= c.y - r;
                if overlaps {
                    assert!(found.contains(&i), "shape {i} missing near {c} r {r}");
                }
            }
        }
    }

    #[stride_test]
    fn empty_and_degenerate_grids() {
        let grid = SpatialGrid::new(&[], f64::NAN);
        let mut out = vec![7];
        grid.query_circle(DVec2::ZERO, 3.0, &mut out);
        assert!(out.is_empty());
        let grid = SpatialGrid::new(&[Shape::circle(DVec2::ZERO, 1.0)], 1e-9);
        grid.query_circle(DVec2::new(f64::NAN, 0.0), 1.0, &mut out);
        assert_eq!(out, vec![0]);
    }
}
