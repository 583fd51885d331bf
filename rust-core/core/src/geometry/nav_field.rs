//! A navigation field: the walking distance from every cell of a ground grid to one goal,
//! around the obstacles inflated by the agent's radius (Dijkstra on an 8-connected grid).
//!
//! Why a field and not only the visibility graph's shortest route: the route hugs the
//! inflated obstacles and its corners change whenever the agent is pushed off it, while a
//! field answers "which way is downhill from here" for any point, has no local minima (the
//! pockets a reactive planner walks into) and can prefer room to spare: each step costs more
//! the nearer it passes an obstacle (`comfort_m`), so its paths keep to the middle of a gap
//! when the gap is wide enough and squeeze through only when there is no other way.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::DVec2;

use super::shape::Shape;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavFieldSettings {
    /// Cell edge, m.
    pub cell_m: f64,
    /// Clearance (beyond the agent's radius) under which a step costs extra, m.
    pub comfort_m: f64,
    /// Extra cost of a step that touches an inflated obstacle, relative to its length: a
    /// step at clearance 0 costs `1 + crowding_cost` times its length.
    pub crowding_cost: f64,
    /// Cells with less clearance than this (beyond the agent's radius) are not walked, m:
    /// the margin the animation controller keeps while moving, so the field does not lead
    /// into a gap the controller will not walk through.
    pub min_clearance_m: f64,
    /// Ground around the obstacles, start and goal that the grid covers, m.
    pub border_m: f64,
    /// The grid is never more than this many cells (a scene spread very wide gets coarser
    /// cells instead), so building stays within a few milliseconds.
    pub max_cells: usize,
}

impl Default for NavFieldSettings {
    fn default() -> Self {
        NavFieldSettings {
            cell_m: 0.15,
            comfort_m: 0.6,
            crowding_cost: 4.0,
            min_clearance_m: 0.0,
            border_m: 3.0,
            max_cells: 160_000,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct NavField {
    origin: DVec2,
    cell: f64,
    width: usize,
    height: usize,
    /// Walking cost from each cell's centre to the goal; infinite where the goal cannot be
    /// reached (inside an inflated obstacle, or walled off).
    cost: Vec<f64>,
    /// Each cell's [`NavField::start_cell`] ([`NO_START`]: none), empty until flooded.
    start: Vec<u32>,
    goal: DVec2,
}

/// One cell's [`NavField::walking_distance`], kept by whoever asks it every step (a crowd's stuck
/// monitor) so the field, shared and large, is not read again while they stay in the cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellStart {
    origin: DVec2,
    cell: f64,
    at: (i64, i64),
    cost: f64,
    centre: DVec2,
}

impl CellStart {
    /// The field's [`NavField::walking_distance`] of `p`, to the bit, if `p` is in the cell
    /// this was found for (the same cell arithmetic as the field's).
    pub fn walking_distance(&self, p: DVec2) -> Option<f64> {
        (p.is_finite() && cell_of(self.origin, self.cell, p) == self.at)
            .then(|| self.cost + (p - self.centre).length())
    }
}

/// No cell reaching the goal is near ([`NavField::start_cell`]).
const NO_START: u32 = u32::MAX;

/// Heap entry, cheapest first; ties by cell index so the order is the same everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    cost: f64,
    cell: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The 8 neighbour offsets and their lengths in cells.
const NEIGHBOURS: [(i64, i64, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
];

impl NavField {
    /// The field of `goal` for a disk of `radius` among `obstacles`, covering them, `start`
    /// and the goal. Non-finite input gives a field where nothing reaches the goal.
    pub fn build(
        goal: DVec2,
        start: DVec2,
        obstacles: &[Shape],
        radius: f64,
        settings: &NavFieldSettings,
    ) -> NavField {
        NavField::build_covering(goal, (start, start), obstacles, radius, settings)
    }

    /// As [`Self::build`], the grid covering the box `cover` (its low and high corners)
    /// instead of one start: a field shared by the agents walking to one goal covers them
    /// all. `build(goal, start, ..)` is `build_covering(goal, (start, start), ..)` to the bit.
    pub fn build_covering(
        goal: DVec2,
        cover: (DVec2, DVec2),
        obstacles: &[Shape],
        radius: f64,
        settings: &NavFieldSettings,
    ) -> NavField {
        let mut lo = goal.min(cover.0);
        let mut hi = goal.max(cover.1);
        for o in obstacles {
            let (a, b) = o.aabb();
            lo = lo.min(a);
            hi = hi.max(b);
        }
        let finite = lo.is_finite() && hi.is_finite() && radius.is_finite();
        let border = settings.border_m.max(0.0) + radius.max(0.0);
        let (lo, hi) = if finite {
            (lo - DVec2::splat(border), hi + DVec2::splat(border))
        } else {
            (DVec2::ZERO, DVec2::ONE)
        };
        let mut field = NavField::grid(lo, hi, goal, settings);
        if finite {
            let clearance = field.clearance(obstacles, radius, settings);
            let sources: Vec<usize> = field.index_of(goal).into_iter().collect();
            field.flood(&clearance, &sources, settings);
        }
        field
    }

    /// A field of a goal region rather than a point: the grid covers exactly the box
    /// `window` (its cells of `settings.cell_m` from `window.0`), and every free cell whose
    /// centre lies in the box `region` is a goal (cost 0). Its cost is then the walking
    /// distance to the nearest part of the region, whichever goal in the region an agent
    /// walks to: one field serves every goal of a crowd that falls in the region.
    /// [`Self::goal`] is the region's centre. Obstacles off the window are skipped (their
    /// bounding boxes are read, no more). Non-finite input reaches nothing.
    pub fn build_region(
        window: (DVec2, DVec2),
        region: (DVec2, DVec2),
        obstacles: &[Shape],
        radius: f64,
        settings: &NavFieldSettings,
    ) -> NavField {
        let finite = window.0.is_finite()
            && window.1.is_finite()
            && region.0.is_finite()
            && region.1.is_finite()
            && radius.is_finite();
        let (lo, hi) = if finite {
            (window.0, window.1.max(window.0))
        } else {
            (DVec2::ZERO, DVec2::ONE)
        };
        let mut field = NavField::grid(lo, hi, 0.5 * (region.0 + region.1), settings);
        if finite {
            let clearance = field.clearance(obstacles, radius, settings);
            let blocked = settings.min_clearance_m.max(0.0);
            let (x0, y0) = cell_of(field.origin, field.cell, region.0);
            let (x1, y1) = cell_of(field.origin, field.cell, region.1);
            let mut sources = Vec::new();
            for y in y0.max(0)..=y1.min(field.height as i64 - 1) {
                for x in x0.max(0)..=x1.min(field.width as i64 - 1) {
                    let c = centre(field.origin, field.cell, x as usize, y as usize);
                    let k = y as usize * field.width + x as usize;
                    let inside = c.cmpge(region.0).all() && c.cmplt(region.1).all();
                    if inside && clearance[k] >= blocked {
                        sources.push(k);
                    }
                }
            }
            field.flood(&clearance, &sources, settings);
        }
        field
    }

    /// An empty grid over `lo`..`hi` (nothing reaches `goal` yet): cells of `cell_m`, or
    /// coarser when the box would need more than `max_cells` of them.
    fn grid(lo: DVec2, hi: DVec2, goal: DVec2, settings: &NavFieldSettings) -> NavField {
        let span = hi - lo;
        // Coarser cells for a very wide scene: cell^2 * max_cells >= area.
        let min_cell = (span.x * span.y / settings.max_cells.max(1) as f64).sqrt();
        let cell = settings.cell_m.max(min_cell).max(1e-3);
        let width = ((span.x / cell).ceil() as usize).max(1);
        let height = ((span.y / cell).ceil() as usize).max(1);
        NavField {
            origin: lo,
            cell,
            width,
            height,
            cost: vec![f64::INFINITY; width * height],
            start: Vec::new(),
            goal,
        }
    }

    /// Clearance of each cell's centre beyond `radius`, m, capped at `comfort_m` (only the
    /// cells near an obstacle are measured). Not kept in the field once it is flooded: the
    /// paths read only the cost, and a crowd holds hundreds of fields.
    fn clearance(&self, obstacles: &[Shape], radius: f64, settings: &NavFieldSettings) -> Vec<f64> {
        let (lo, cell, width, height) = (self.origin, self.cell, self.width, self.height);
        let comfort = settings.comfort_m.max(0.0);
        let mut clearance = vec![comfort; width * height];
        for o in obstacles {
            let (a, b) = o.aabb();
            let reach = radius + comfort + cell;
            let (x0, y0) = cell_of(lo, cell, a - DVec2::splat(reach));
            let (x1, y1) = cell_of(lo, cell, b + DVec2::splat(reach));
            for y in y0.max(0)..=y1.min(height as i64 - 1) {
                for x in x0.max(0)..=x1.min(width as i64 - 1) {
                    let k = y as usize * width + x as usize;
                    let c = centre(lo, cell, x as usize, y as usize);
                    let gap = o.signed_distance(c) - radius;
                    if gap < clearance[k] {
                        clearance[k] = gap;
                    }
                }
            }
        }
        clearance
    }

    /// Dijkstra from the `sources` cells (cost 0; the free ones) over the free cells.
    fn flood(&mut self, clearance: &[f64], sources: &[usize], settings: &NavFieldSettings) {
        let blocked = settings.min_clearance_m.max(0.0);
        let comfort = settings.comfort_m;
        let crowding = settings.crowding_cost.max(0.0);
        // Cost factor of standing in a cell: 1 with room to spare, up to 1 + crowding at
        // the inflated obstacle's edge (quadratic, so a gap just wider than the comfort is
        // crossed at its middle without a detour).
        let factor = |c: f64| {
            if comfort <= 0.0 {
                return 1.0;
            }
            let near = 1.0 - (c / comfort).clamp(0.0, 1.0);
            let t = near * near;
            1.0 + crowding * t
        };
        // Each cell's factor, NaN where it is blocked: computed once, not at each of the eight
        // steps into it (the same values, so the same field to the bit).
        let f: Vec<f64> = clearance
            .iter()
            .map(|&c| if c < blocked { f64::NAN } else { factor(c) })
            .collect();
        let (w, h, edge) = (self.width as i64, self.height as i64, self.cell);
        let mut heap = BinaryHeap::new();
        for &k in sources {
            if !f[k].is_nan() && self.cost[k] != 0.0 {
                self.cost[k] = 0.0;
                heap.push(Open { cost: 0.0, cell: k });
            }
        }
        while let Some(Open { cost, cell }) = heap.pop() {
            if cost > self.cost[cell] {
                continue;
            }
            let (x, y) = ((cell % self.width) as i64, (cell / self.width) as i64);
            let here = f[cell];
            for (dx, dy, len) in NEIGHBOURS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                let next = (ny * w + nx) as usize;
                if f[next].is_nan() {
                    continue;
                }
                // A diagonal step may not cut the corner of a blocked cell.
                if dx != 0 && dy != 0 {
                    let side_a = (y * w + nx) as usize;
                    let side_b = (ny * w + x) as usize;
                    if f[side_a].is_nan() || f[side_b].is_nan() {
                        continue;
                    }
                }
                let step = len * edge * 0.5 * (here + f[next]);
                let total = cost + step;
                if total < self.cost[next] {
                    self.cost[next] = total;
                    heap.push(Open {
                        cost: total,
                        cell: next,
                    });
                }
            }
        }
        self.find_starts();
    }

    pub fn goal(&self) -> DVec2 {
        self.goal
    }

    /// Walking cost from `p` to the goal (infinite when off the grid or cut off).
    pub fn cost_at(&self, p: DVec2) -> f64 {
        self.index_of(p).map_or(f64::INFINITY, |k| self.cost[k])
    }

    /// The cost of walking from `p` to the goal: its cell's, or (standing where the
    /// inflated obstacles cover the ground, as an agent brushing one does) that of the
    /// cheapest reaching cell beside it plus the step to it. Infinite when cut off.
    pub fn walking_distance(&self, p: DVec2) -> f64 {
        match self.start_cell(p) {
            Some(k) => {
                let c = centre(self.origin, self.cell, k % self.width, k / self.width);
                self.cost[k] + (p - c).length()
            }
            None => f64::INFINITY,
        }
    }

    /// Where walking from `p`'s cell starts, to answer [`Self::walking_distance`] for any
    /// point of that cell without reading the field again ([`CellStart`]). `None` where
    /// [`Self::walking_distance`] is infinite.
    pub fn cell_start(&self, p: DVec2) -> Option<CellStart> {
        let k = self.start_cell(p)?;
        Some(CellStart {
            origin: self.origin,
            cell: self.cell,
            at: cell_of(self.origin, self.cell, p),
            cost: self.cost[k],
            centre: centre(self.origin, self.cell, k % self.width, k / self.width),
        })
    }

    /// Whether the goal can be reached from `p`'s cell or one next to it.
    pub fn reaches(&self, p: DVec2) -> bool {
        self.start_cell(p).is_some()
    }

    /// The cell centres met walking down the field from `p` (each cell's cheapest
    /// neighbour next) for up to `ahead_m`, into `out` (cleared first); the goal last if it
    /// is reached within that. Empty when `p` is off the grid or the goal cannot be reached
    /// from it or the cells beside it.
    pub fn downhill_path(&self, p: DVec2, ahead_m: f64, out: &mut Vec<DVec2>) {
        out.clear();
        let Some(mut k) = self.start_cell(p) else {
            return;
        };
        let goal_cell = self.index_of(self.goal);
        let mut walked = 0.0;
        while walked < ahead_m {
            if Some(k) == goal_cell {
                out.push(self.goal);
                return;
            }
            let (x, y) = ((k % self.width) as i64, (k / self.width) as i64);
            let mut best = (self.cost[k], k, 0.0);
            for (dx, dy, len) in NEIGHBOURS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= self.width as i64 || ny >= self.height as i64 {
                    continue;
                }
                let next = ny as usize * self.width + nx as usize;
                if self.cost[next] < best.0 {
                    best = (self.cost[next], next, len);
                }
            }
            if best.1 == k {
                return;
            }
            k = best.1;
            walked += best.2 * self.cell;
            out.push(centre(self.origin, self.cell, k % self.width, k / self.width));
        }
    }

    /// The point `ahead_m` of walking down the field from `p`, or the goal if it is nearer
    /// along the way; `None` where [`Self::downhill_path`] is empty.
    pub fn downhill_point(&self, p: DVec2, ahead_m: f64) -> Option<DVec2> {
        let mut path = Vec::new();
        self.downhill_path(p, ahead_m, &mut path);
        path.last().copied()
    }

    /// `p`'s cell if the goal is reached from it, else the cheapest reaching cell beside it
    /// (an agent brushing an obstacle stands in a cell the inflated obstacle covers).
    fn start_cell(&self, p: DVec2) -> Option<usize> {
        let k = self.index_of(p)?;
        let start = *self.start.get(k)?;
        (start != NO_START).then_some(start as usize)
    }

    /// Every cell's [`Self::start_cell`], found once when the field is built: a crowd's
    /// agents brush obstacles often, and the stuck monitor asks where each stands every step.
    /// A cell the goal is not reached from takes the cheapest reaching cell within 3 cells
    /// (about half a metre at the default cell size), the first in row order among equals:
    /// found as a row pass then a column pass over the row minima (the first minimum of the
    /// rows' first minima is the first minimum of the square, in the same order).
    fn find_starts(&mut self) {
        const R: i64 = 3;
        let (w, h) = (self.width as i64, self.height as i64);
        let n = self.cost.len();
        // Each cell's cheapest finite cell within R along its row.
        let mut row_best = vec![(f64::INFINITY, NO_START); n];
        for y in 0..h {
            for x in 0..w {
                let mut best = (f64::INFINITY, NO_START);
                for nx in (x - R).max(0)..=(x + R).min(w - 1) {
                    let k = (y * w + nx) as usize;
                    let c = self.cost[k];
                    if c.is_finite() && c < best.0 {
                        best = (c, u32::try_from(k).unwrap_or(NO_START));
                    }
                }
                row_best[(y * w + x) as usize] = best;
            }
        }
        let mut start = vec![NO_START; n];
        for y in 0..h {
            for x in 0..w {
                let k = (y * w + x) as usize;
                if self.cost[k].is_finite() {
                    start[k] = u32::try_from(k).unwrap_or(NO_START);
                    continue;
                }
                let mut best = (f64::INFINITY, NO_START);
                for ny in (y - R).max(0)..=(y + R).min(h - 1) {
                    let b = row_best[(ny * w + x) as usize];
                    if b.1 != NO_START && b.0 < best.0 {
                        best = b;
                    }
                }
                start[k] = best.1;
            }
        }
        self.start = start;
    }

    fn index_of(&self, p: DVec2) -> Option<usize> {
        if !p.is_finite() {
            return None;
        }
        let (x, y) = cell_of(self.origin, self.cell, p);
        (x >= 0 && y >= 0 && x < self.width as i64 && y < self.height as i64)
            .then(|| y as usize * self.width + x as usize)
    }

    /// Whether `p` is on the grid.
    pub fn contains(&self, p: DVec2) -> bool {
        self.index_of(p).is_some()
    }

    /// The ground the grid covers: its low and high corners, m.
    pub fn bounds(&self) -> (DVec2, DVec2) {
        let size = DVec2::new(self.width as f64, self.height as f64) * self.cell;
        (self.origin, self.origin + size)
    }

    /// How many cells the grid has (what building it costs, about).
    pub fn cells(&self) -> usize {
        self.cost.len()
    }

    /// Grid size in cells (width, height) and the cell edge, m.
    pub fn dimensions(&self) -> (usize, usize, f64) {
        (self.width, self.height, self.cell)
    }
}

fn cell_of(origin: DVec2, cell: f64, p: DVec2) -> (i64, i64) {
    let q = (p - origin) / cell;
    (q.x.floor() as i64, q.y.floor() as i64)
}

fn centre(origin: DVec2, cell: f64, x: usize, y: usize) -> DVec2 {
    origin + DVec2::new(x as f64 + 0.5, y as f64 + 0.5) * cell
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn open_ground_costs_the_straight_distance_and_points_at_the_goal() {
        let goal = DVec2::new(6.0, 2.0);
        let field = NavField::build(goal, DVec2::ZERO, &[], 0.3, &NavFieldSettings::default());
        // 8-connected steps overestimate a straight line by at most 8%.
        let c = field.cost_at(DVec2::ZERO);
        let d = goal.length();
        assert!(c >= d - 0.3 && c <= d * 1.09, "{c} vs {d}");
        // Walking down the field ends at the goal, by a path no longer than the cost says.
        let mut path = Vec::new();
        field.downhill_path(DVec2::ZERO, 20.0, &mut path);
        assert_eq!(path.last(), Some(&goal));
        let mut length = 0.0;
        let mut previous = DVec2::ZERO;
        for p in &path {
            length += (*p - previous).length();
            previous = *p;
        }
        assert!(length <= d * 1.09 + 0.2, "{length} vs {d}");
        // Each step heads roughly at the goal (an 8-connected grid: within 45 degrees).
        let first = path[0];
        let angle = (first.y.atan2(first.x) - goal.y.atan2(goal.x)).to_degrees().abs();
        assert!(angle <= 45.0 + 1e-9, "{angle}");
    }

    #[stride_test]
    fn the_field_goes_round_a_wall_and_out_of_a_pocket() {
        // A cup open to the left, the agent inside it, the goal to the right behind it:
        // straight at the goal is a dead end, downhill leads out of the open side.
        let cup = [
            Shape::oriented_box(DVec2::new(2.0, 0.0), DVec2::new(0.4, 4.0), 0.0),
            Shape::oriented_box(DVec2::new(0.0, 2.0), DVec2::new(4.0, 0.4), 0.0),
            Shape::oriented_box(DVec2::new(0.0, -2.0), DVec2::new(4.0, 0.4), 0.0),
        ];
        let goal = DVec2::new(6.0, 0.0);
        let field = NavField::build(goal, DVec2::ZERO, &cup, 0.3, &NavFieldSettings::default());
        assert!(field.reaches(DVec2::ZERO));
        let p = field.downhill_point(DVec2::ZERO, 1.0).unwrap();
        assert!(
            p.x < -0.5,
            "downhill from inside the cup leads out of its open side: {p}"
        );
        // The walk round is longer than the straight line through the wall.
        assert!(
            field.cost_at(DVec2::ZERO) > 10.0,
            "{}",
            field.cost_at(DVec2::ZERO)
        );
    }

    #[stride_test]
    fn the_start_cells_found_at_build_are_the_first_cheapest_within_three_cells() {
        let cup = [
            Shape::oriented_box(DVec2::new(2.0, 0.0), DVec2::new(0.4, 4.0), 0.0),
            Shape::circle(DVec2::new(-1.0, 1.0), 0.8),
        ];
        let settings = NavFieldSettings {
            min_clearance_m: 0.2,
            ..NavFieldSettings::default()
        };
        let field = NavField::build(DVec2::new(6.0, 0.0), DVec2::ZERO, &cup, 0.3, &settings);
        let (w, h) = (field.width as i64, field.height as i64);
        let mut covered = 0;
        for k in 0..field.cost.len() {
            let (x, y) = ((k % field.width) as i64, (k / field.width) as i64);
            let mut best: Option<(f64, usize)> = None;
            for dy in -3..=3_i64 {
                for dx in -3..=3_i64 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= w || ny >= h {
                        continue;
                    }
                    let next = (ny * w + nx) as usize;
                    let c = field.cost[next];
                    if c.is_finite() && best.is_none_or(|(b, _)| c < b) {
                        best = Some((c, next));
                    }
                }
            }
            let expected = if field.cost[k].is_finite() {
                Some(k)
            } else {
                best.map(|(_, b)| b)
            };
            let c = centre(field.origin, field.cell, x as usize, y as usize);
            assert_eq!(field.start_cell(c), expected, "cell {k}");
            covered += usize::from(!field.cost[k].is_finite() && expected.is_some());
        }
        assert!(covered > 50, "{covered} blocked cells beside reaching ones");
    }

    #[stride_test]
    fn a_walled_in_goal_or_bad_input_reaches_nothing() {
        let (ring, goal) = crate::test_support::walled_in_goal();
        let field = NavField::build(goal, DVec2::ZERO, &ring, 0.3, &NavFieldSettings::default());
        assert!(!field.reaches(DVec2::ZERO));
        assert_eq!(field.downhill_point(DVec2::ZERO, 1.0), None);
        let nan = NavField::build(
            DVec2::new(f64::NAN, 0.0),
            DVec2::ZERO,
            &ring,
            0.3,
            &NavFieldSettings::default(),
        );
        assert!(!nan.reaches(DVec2::ZERO));
        assert_eq!(nan.cost_at(DVec2::new(f64::NAN, 1.0)), f64::INFINITY);
    }
}
