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

use super::database::Neighbor;
use super::similarity::{interval_cost, CostWeights, IntervalFeatures};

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

/// Keeps the `k` best `(cost, id)` in ascending order.
#[derive(Debug)]
struct Best {
    k: usize,
    items: Vec<(f64, usize)>,
}

impl Best {
    fn new(k: usize) -> Best {
        Best {
            k,
            items: Vec::with_capacity(k + 1),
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

fn to_neighbors(best: Best) -> Vec<Neighbor> {
    let costs: Vec<f64> = best.items.iter().map(|x| x.0).collect();
    let w = weights(&costs);
    best.items
        .iter()
        .zip(w)
        .map(|(&(cost, id), weight)| Neighbor { id, cost, weight })
        .collect()
}

/// The `k` nearest neighbours of every interval (never itself), nearest first.
pub fn neighbors(
    features: &IntervalFeatures,
    w: &CostWeights,
    k: usize,
    search: Search,
) -> (Vec<Vec<Neighbor>>, SearchStats) {
    let n = features.len();
    let k = k.min(n.saturating_sub(1));
    match search {
        Search::BruteForce => {
            let mut evaluations = 0u64;
            let rows = (0..n)
                .map(|i| {
                    let mut best = Best::new(k);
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
        Search::Pruned { threads } => pruned(features, w, k, threads.max(1)),
    }
}

fn pruned(
    features: &IntervalFeatures,
    w: &CostWeights,
    k: usize,
    threads: usize,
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
    let results = parallel_map(n, threads, |i| {
        let pi = &rows_pd[i * pc..(i + 1) * pc];
        let mut bounds: Vec<(f64, usize)> = (0..n)
            .filter(|&j| j != i)
            .map(|j| {
                let pj = &rows_pd[j * pc..(j + 1) * pc];
                let mut lb = 0.0f64;
                for (a, b) in pi.iter().zip(pj) {
                    lb = lb.max((a - b).abs());
                }
                // Rounding in D(i,p) and D(j,p) could make the bound a hair too large.
                let slack = BOUND_SLACK * (pi.iter().zip(pj).map(|(a, b)| a.max(*b)).fold(0.0, f64::max));
                (lb - slack, j)
            })
            .collect();
        let mut best = Best::new(k);
        let mut evals = 0u64;
        // Visit candidates by increasing bound: sorting a prefix is enough, since the search
        // stops at the first bound above the K-th cost.
        let mut start = 0;
        let mut chunk = (4 * k).max(32);
        while start < bounds.len() {
            let end = (start + chunk).min(bounds.len());
            if end < bounds.len() {
                bounds[start..]
                    .select_nth_unstable_by(end - start - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            }
            bounds[start..end].sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(lb, j) in &bounds[start..end] {
                let worst = best.worst();
                if lb > worst {
                    return (to_neighbors(best), evals);
                }
                evals += 1;
                let c = interval_cost(features, i, j, w, worst);
                if c <= worst {
                    best.offer(c, j);
                }
            }
            start = end;
            chunk *= 4;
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
