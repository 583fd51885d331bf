//! K nearest neighbours of every interval under equation (2), and the equation (3) weights.
//!
//! Brute force is quadratic in full equation (2) evaluations. The fast search is exact too:
//! equation (2) is a metric, so for any pivot interval p the triangle inequality gives the
//! lower bound `D(i, j) >= |D(i, p) - D(j, p)|`. With `P` pivots (chosen farthest-first) each
//! pair costs `P` subtractions; a pair is evaluated in full only when its best lower bound
//! does not exceed the current K-th best cost of row i, and the full evaluation stops as soon
//! as its partial sum passes that K-th cost. Rows are split over threads with
//! `std::thread::scope`. Ties are broken by the lower id, in both searches, so both return
//! the same lists; a relative margin covers the rounding of the bound.
//!
//! With groups (the database passes each interval's clip) a row holds at most one interval of
//! each group, the nearest of it: a looping clip repeats the same step every cycle, and its
//! copies would otherwise fill the K slots with one motion (in the default database the six
//! nearest of a straight walk were all straight walks, so the character could not turn). The
//! bounds stay exact: a candidate costlier than the current K-th can neither enter nor displace
//! a member of its own group, which is by then cheaper still.

use super::similarity::{interval_cost, CostWeights, IntervalFeatures};
use super::types::Neighbor;

/// Pivots for the lower bound.
pub const PIVOTS: usize = 16;
/// Relative slack on the lower bound for floating-point rounding in the triangle inequality.
const BOUND_SLACK: f64 = 1e-9;

/// Which search to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Search {
    BruteForce,
    Pruned { threads: usize },
}

/// Statistics of one search, for benchmarks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SearchStats {
    /// Full or early-stopped equation (2) evaluations.
    pub evaluations: u64,
    pub pairs: u64,
}

/// `(cost, id)` ordering: lower cost first, then lower id.
fn better(a: (f64, usize), b: (f64, usize)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// Keeps the `k` best `(cost, id)` in ascending order, at most one of each group.
#[derive(Debug)]
struct Best<'a> {
    k: usize,
    items: Vec<(f64, usize)>,
    groups: Option<&'a [usize]>,
}

impl<'a> Best<'a> {
    fn new(k: usize, groups: Option<&'a [usize]>) -> Best<'a> {
        Best {
            k,
            items: Vec::with_capacity(k + 1),
            groups,
        }
    }
    fn worst(&self) -> f64 {
        if self.items.len() < self.k {
            f64::INFINITY
        } else {
            self.items.last().map_or(f64::INFINITY, |x| x.0)
        }
    }
    fn offer(&mut self, cost: f64, id: usize) {
        if self.k == 0 {
            return;
        }
        if let Some(groups) = self.groups {
            let group = groups[id];
            if let Some(at) = self.items.iter().position(|x| groups[x.1] == group) {
                if !better((cost, id), self.items[at]) {
                    return;
                }
                // A nearer member of the same group takes its place: the row keeps its size.
                self.items.remove(at);
                let pos = self.items.partition_point(|&x| better(x, (cost, id)));
                self.items.insert(pos, (cost, id));
                return;
            }
        }
        if self.items.len() == self.k {
            let last = self.items[self.k - 1];
            if !better((cost, id), last) {
                return;
            }
            self.items.pop();
        }
        let pos = self.items.partition_point(|&x| better(x, (cost, id)));
        self.items.insert(pos, (cost, id));
    }
}

/// Equation (3): `W_n = 1 - cost_n / sum_i cost_i`, summing to `K - 1`. When every cost is
/// zero (identical intervals) the weights are equal.
pub fn weights(costs: &[f64]) -> Vec<f64> {
    let sum: f64 = costs.iter().sum();
    if sum > 0.0 && sum.is_finite() {
        costs.iter().map(|c| 1.0 - c / sum).collect()
    } else {
        let k = costs.len() as f64;
        costs.iter().map(|_| 1.0 - 1.0 / k).collect()
    }
}

/// Neighbour entries from `(cost, interval id)` pairs, in their order, weighted by
/// equation (3) over those pairs.
pub fn weighted_neighbors(candidates: &[(f64, usize)]) -> Vec<Neighbor> {
    let costs: Vec<f64> = candidates.iter().map(|x| x.0).collect();
    candidates
        .iter()
        .zip(weights(&costs))
        .map(|(&(cost, id), weight)| Neighbor { id, cost, weight })
        .collect()
}

fn to_neighbors(best: Best) -> Vec<Neighbor> {
    weighted_neighbors(&best.items)
}

/// The `k` nearest neighbours of every interval (never itself), nearest first; with `groups`
/// (one entry per interval) at most one of each group, so rows may be shorter than `k` when
/// there are fewer groups.
pub fn neighbors(
    features: &IntervalFeatures,
    w: &CostWeights,
    k: usize,
    search: Search,
    groups: Option<&[usize]>,
) -> (Vec<Vec<Neighbor>>, SearchStats) {
    let n = features.len();
    let k = k.min(n.saturating_sub(1));
    // A short or mismatched group list would index out of bounds: treat it as no groups.
    let groups = groups.filter(|g| g.len() == n);
    match search {
        Search::BruteForce => {
            let mut evaluations = 0u64;
            let rows = (0..n)
                .map(|i| {
                    let mut best = Best::new(k, groups);
                    for j in (0..n).filter(|&j| j != i) {
                        best.offer(interval_cost(features, i, j, w, f64::INFINITY), j);
                        evaluations += 1;
                    }
                    to_neighbors(best)
                })
                .collect();
            (
                rows,
                SearchStats {
                    evaluations,
                    pairs: evaluations,
                },
            )
        }
        Search::Pruned { threads } => pruned(features, w, k, threads.max(1), groups),
    }
}

fn pruned(
    features: &IntervalFeatures,
    w: &CostWeights,
    k: usize,
    threads: usize,
    groups: Option<&[usize]>,
) -> (Vec<Vec<Neighbor>>, SearchStats) {
    let n = features.len();
    if n == 0 {
        return (Vec::new(), SearchStats::default());
    }
    // Farthest-first pivots from interval 0: spread out pivots give tight bounds.
    let p_count = PIVOTS.min(n);
    let mut pivots = vec![0usize];
    let mut table: Vec<Vec<f64>> = Vec::with_capacity(p_count); // table[p][i] = D(i, pivot p)
    let mut nearest_pivot = vec![f64::INFINITY; n];
    let mut evaluations = 0u64;
    while table.len() < p_count {
        let p = pivots[table.len()];
        let column = parallel_map(n, threads, |i| interval_cost(features, i, p, w, f64::INFINITY));
        evaluations += n as u64;
        for i in 0..n {
            nearest_pivot[i] = nearest_pivot[i].min(column[i]);
        }
        table.push(column);
        if table.len() < p_count {
            let mut far = 0;
            for i in 0..n {
                if nearest_pivot[i] > nearest_pivot[far] {
                    far = i;
                }
            }
            if nearest_pivot[far] == 0.0 {
                break; // every interval coincides with a pivot: more pivots add nothing
            }
            pivots.push(far);
        }
    }
    // Row-major pivot distances: row i holds D(i, p) for every pivot, contiguous.
    let pc = table.len();
    let mut rows_pd = vec![0.0f64; n * pc];
    for (p, column) in table.iter().enumerate() {
        for i in 0..n {
            rows_pd[i * pc + p] = column[i];
        }
    }
    // Rounding in D(i,p) and D(j,p) could make a bound a hair too large: one slack for all.
    let slack = BOUND_SLACK * rows_pd.iter().copied().fold(0.0, f64::max);
    let seed_pivots = pc.min(4);
    let results = parallel_map(n, threads, |i| {
        let pi = &rows_pd[i * pc..(i + 1) * pc];
        let bound = |j: usize, upto: usize| {
            let pj = &rows_pd[j * pc..j * pc + upto];
            let mut lb = 0.0f64;
            for (a, b) in pi.iter().zip(pj) {
                let d = (a - b).abs();
                lb = if d > lb { d } else { lb };
            }
            lb - slack
        };
        let mut best = Best::new(k, groups);
        let mut evals = 0u64;
        let offer = |j: usize, best: &mut Best, evals: &mut u64| {
            let worst = best.worst();
            *evals += 1;
            let c = interval_cost(features, i, j, w, worst);
            if c <= worst {
                best.offer(c, j);
            }
        };
        // 1. Seed the K best with the candidates of smallest bound over a few pivots.
        let mut seeds: Vec<(f64, usize)> = (0..n)
            .filter(|&j| j != i)
            .map(|j| (bound(j, seed_pivots), j))
            .collect();
        let m = (2 * k).max(8).min(seeds.len());
        if m > 0 && m < seeds.len() {
            seeds.select_nth_unstable_by(m - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        }
        seeds.truncate(m);
        for &(_, j) in &seeds {
            offer(j, &mut best, &mut evals);
        }
        // 2. Every other candidate whose bound over all pivots does not exceed the K-th cost;
        //    the bound grows pivot by pivot, so most are rejected after one or two.
        let worst = best.worst();
        let mut survivors: Vec<(f64, usize)> = Vec::new();
        'candidates: for j in 0..n {
            if j == i || seeds.iter().any(|s| s.1 == j) {
                continue;
            }
            let pj = &rows_pd[j * pc..(j + 1) * pc];
            let mut lb = 0.0f64;
            for (a, b) in pi.iter().zip(pj) {
                let d = (a - b).abs();
                if d > lb {
                    lb = d;
                    if lb - slack > worst {
                        continue 'candidates;
                    }
                }
            }
            survivors.push((lb - slack, j));
        }
        // 3. Exact costs by increasing bound, stopping at the first bound above the K-th cost.
        crate::geometry::sort::sort_unstable_by(&mut survivors, |a, b| {
            a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
        });
        for &(lb, j) in &survivors {
            if lb > best.worst() {
                break;
            }
            offer(j, &mut best, &mut evals);
        }
        (to_neighbors(best), evals)
    });
    let mut rows = Vec::with_capacity(n);
    for (row, e) in results {
        evaluations += e;
        rows.push(row);
    }
    let pairs = (n as u64) * (n as u64 - 1);
    (rows, SearchStats { evaluations, pairs })
}

/// `f(0..n)` computed on `threads` scoped threads (interleaved rows balance the work), results
/// in index order.
fn parallel_map<T: Send, F: Fn(usize) -> T + Sync>(n: usize, threads: usize, f: F) -> Vec<T> {
    if threads <= 1 || n < 2 || cfg!(target_family = "wasm") {
        return (0..n).map(f).collect();
    }
    let threads = threads.min(n);
    let f = &f;
    let mut parts: Vec<Vec<(usize, T)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| scope.spawn(move || (t..n).step_by(threads).map(|i| (i, f(i))).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    for part in parts.iter_mut() {
        for (i, v) in part.drain(..) {
            out[i] = Some(v);
        }
    }
    out.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    /// Deterministic pseudo-random features: `n` intervals that form clusters (as steps of
    /// similar clips do), so pruning has something to prune and ties are possible.
    fn features(n: usize, samples: usize, joints: usize) -> IntervalFeatures {
        let mut f = IntervalFeatures::new(samples, joints);
        let mut x = 0.5f64;
        let mut next = || {
            x = (x * 3.987_654 + 0.123_456).fract();
            x as f32
        };
        for i in 0..n {
            let cluster = (i % 7) as f32;
            for _ in 0..samples {
                f.data.extend_from_slice(&[
                    (0.1 * cluster + 0.05 * next()) as f64,
                    0.9,
                    (0.3 * next()) as f64,
                ]);
                for _ in 0..joints {
                    let q = glam::Quat::from_euler(
                        glam::EulerRot::XYZ,
                        0.3 * cluster + 0.2 * next(),
                        0.2 * next(),
                        0.1 * next(),
                    );
                    let q =
                        glam::DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64).normalize();
                    f.data.extend_from_slice(&[q.x, q.y, q.z, q.w]);
                }
            }
        }
        // Two exact duplicates: equal costs must be ordered by id in both searches.
        if n > 10 {
            let copy = f.interval(3).to_vec();
            let s = f.stride();
            f.data[10 * s..11 * s].copy_from_slice(&copy);
        }
        f
    }

    fn weights(joints: usize) -> CostWeights {
        CostWeights {
            root: 1.0,
            joints: (0..joints).map(|j| 1.0 / (1.0 + j as f64)).collect(),
        }
    }

    #[stride_test]
    fn pruned_search_equals_brute_force() {
        let f = features(300, 6, 9);
        let w = weights(9);
        let (brute, bs) = neighbors(&f, &w, 6, Search::BruteForce, None);
        let (fast, fs) = neighbors(&f, &w, 6, Search::Pruned { threads: 2 }, None);
        assert_eq!(brute, fast);
        assert!(
            fs.evaluations < bs.evaluations,
            "pruning evaluated {} of {}",
            fs.evaluations,
            bs.evaluations
        );
        for (i, row) in fast.iter().enumerate() {
            assert_eq!(row.len(), 6);
            assert!(row.iter().all(|n| n.id != i), "interval {i} is its own neighbour");
            assert!(
                row.windows(2).all(|p| p[0].cost <= p[1].cost),
                "row {i} not nearest first"
            );
            let sum: f64 = row.iter().map(|n| n.weight).sum();
            crate::assert_approx!(sum, 5.0, 1e-9);
        }
        // The duplicate of 3 is 10, at cost 0, and vice versa.
        assert_eq!(fast[3][0].id, 10);
        assert_eq!(fast[10][0].id, 3);
        assert!(fast[3][0].cost < 1e-6, "duplicate costs {}", fast[3][0].cost);
    }

    #[stride_test]
    fn equation_3_weights() {
        let w = super::weights(&[1.0, 2.0, 3.0, 4.0]);
        crate::assert_approx!(w[0], 0.9, 1e-12);
        crate::assert_approx!(w[3], 0.6, 1e-12);
        crate::assert_approx!(w.iter().sum::<f64>(), 3.0, 1e-12);
        // All-zero costs (identical intervals): equal weights, still summing to K - 1.
        let z = super::weights(&[0.0, 0.0, 0.0]);
        assert!(z.iter().all(|x| (*x - 2.0 / 3.0).abs() < 1e-12));
    }

    #[stride_test]
    fn k_is_limited_by_the_interval_count() {
        let f = features(4, 3, 2);
        let (rows, _) = neighbors(&f, &weights(2), 6, Search::Pruned { threads: 2 }, None);
        assert!(rows.iter().all(|r| r.len() == 3));
    }

    #[stride_test]
    fn one_neighbour_per_group_in_both_searches() {
        let f = features(300, 6, 9);
        let w = weights(9);
        // Groups like clips: runs of 10 consecutive intervals.
        let groups: Vec<usize> = (0..300).map(|i| i / 10).collect();
        let (brute, _) = neighbors(&f, &w, 6, Search::BruteForce, Some(&groups));
        let (fast, _) = neighbors(&f, &w, 6, Search::Pruned { threads: 2 }, Some(&groups));
        assert_eq!(brute, fast);
        let (plain, _) = neighbors(&f, &w, 6, Search::BruteForce, None);
        let mut differs = 0;
        for (i, row) in fast.iter().enumerate() {
            assert_eq!(row.len(), 6);
            let mut seen: Vec<usize> = row.iter().map(|n| groups[n.id]).collect();
            seen.sort_unstable();
            seen.dedup();
            assert_eq!(seen.len(), 6, "row {i} repeats a group: {row:?}");
            // Each entry is the nearest of its group (checked against brute force by hand).
            for nb in row {
                let nearest = (0..300)
                    .filter(|&j| j != i && groups[j] == groups[nb.id])
                    .map(|j| (interval_cost(&f, i, j, &w, f64::INFINITY), j))
                    .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
                    .unwrap();
                assert_eq!(nearest.1, nb.id, "row {i}");
            }
            differs += usize::from(row.iter().map(|n| n.id).ne(plain[i].iter().map(|n| n.id)));
        }
        assert!(differs > 0, "the groups changed no row: the test proves nothing");
        // Fewer groups than K: shorter rows.
        let two: Vec<usize> = (0..300).map(|i| i % 2).collect();
        let (rows, _) = neighbors(&f, &w, 6, Search::Pruned { threads: 2 }, Some(&two));
        assert!(rows.iter().all(|r| r.len() == 2));
    }
}
