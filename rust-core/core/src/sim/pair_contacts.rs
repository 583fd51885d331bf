//! Contacts between agents' disks, counted as the crowd literature counts collisions: a pair
//! (i, j) counts once when their disks start to overlap, and again only after they have come
//! apart. The world ends an agent's walk at its first contact (`Outcome::Collision`), which
//! says how many agents collided but not how often the crowd touched; this counter watches the
//! positions alone, step by step, so it says the same whatever the world does about a contact.
//!
//! Sort and sweep along x: the disks sorted by their centre's x, each compared with the ones
//! after it until the gap in x reaches a diameter. With a thousand agents that is a sort and a
//! few comparisons per agent each step, nothing like the world's own step.

use glam::DVec2;

#[derive(Debug, Clone, Default)]
pub struct PairContacts {
    radius_m: f64,
    /// The disks in the crowd at the last update, `(x, index)`, sorted (reused).
    order: Vec<(f64, u32)>,
    /// The pairs overlapping at the last update, `(i, j)` with `i < j`, sorted.
    touching: Vec<(u32, u32)>,
    next: Vec<(u32, u32)>,
    contacts: u64,
}

impl PairContacts {
    /// A counter for disks of `radius_m` (two overlap when their centres are less than two radii
    /// apart, as the world's collision test: touching exactly is not a contact).
    pub fn new(radius_m: f64) -> PairContacts {
        PairContacts {
            radius_m,
            ..PairContacts::default()
        }
    }

    /// Takes every agent's disk now (`None`: out of the crowd, as an agent that has reached its
    /// goal is for the world) and returns how many pairs started to overlap since the last
    /// update.
    pub fn update(&mut self, disks: &[Option<DVec2>]) -> u64 {
        let diameter = 2.0 * self.radius_m;
        self.order.clear();
        self.order.extend(
            disks
                .iter()
                .enumerate()
                .filter_map(|(i, d)| d.map(|p| (p.x, i as u32))),
        );
        self.order
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        self.next.clear();
        for (k, &(x, i)) in self.order.iter().enumerate() {
            let p = disks[i as usize].unwrap_or_default();
            for &(x_other, j) in &self.order[k + 1..] {
                if x_other - x >= diameter {
                    break;
                }
                let q = disks[j as usize].unwrap_or_default();
                if p.distance_squared(q) < diameter * diameter {
                    self.next.push((i.min(j), i.max(j)));
                }
            }
        }
        self.next.sort_unstable();
        let started = count_not_in(&self.next, &self.touching);
        std::mem::swap(&mut self.touching, &mut self.next);
        self.contacts += started;
        started
    }

    /// Contacts counted so far.
    pub fn contacts(&self) -> u64 {
        self.contacts
    }

    /// The pairs overlapping at the last update, `(i, j)` with `i < j`, sorted.
    pub fn touching(&self) -> &[(u32, u32)] {
        &self.touching
    }
}

/// How many of sorted `now` are not in sorted `before` (one merge pass).
fn count_not_in(now: &[(u32, u32)], before: &[(u32, u32)]) -> u64 {
    let mut k = 0;
    let mut count = 0;
    for pair in now {
        while k < before.len() && before[k] < *pair {
            k += 1;
        }
        if before.get(k) != Some(pair) {
            count += 1;
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn at(x: f64, y: f64) -> Option<DVec2> {
        Some(DVec2::new(x, y))
    }

    #[stride_test]
    fn two_disks_passing_through_each_other_count_once() {
        let mut c = PairContacts::new(0.3);
        let mut per_step = Vec::new();
        for k in 0..=40 {
            let x = -2.0 + 0.1 * f64::from(k);
            per_step.push(c.update(&[at(x, 0.0), at(-x, 0.05)]));
        }
        assert_eq!(c.contacts(), 1, "{per_step:?}");
        assert!(c.touching().is_empty(), "apart again at the end");
    }

    #[stride_test]
    fn touching_twice_with_a_gap_between_counts_twice() {
        let mut c = PairContacts::new(0.3);
        // Apart, overlapping for three steps, apart, overlapping again, apart.
        for gap in [1.0, 0.5, 0.4, 0.5, 0.7, 0.55, 1.0] {
            c.update(&[at(0.0, 0.0), at(gap, 0.0)]);
        }
        assert_eq!(c.contacts(), 2);
        // Exactly two radii apart is touching, not overlapping.
        let mut edge = PairContacts::new(0.3);
        edge.update(&[at(0.0, 0.0), at(0.6, 0.0)]);
        assert_eq!(edge.contacts(), 0);
    }

    #[stride_test]
    fn agents_out_of_the_crowd_are_left_out_and_every_pair_is_its_own() {
        let mut c = PairContacts::new(0.3);
        // Three disks on top of each other: three pairs.
        assert_eq!(c.update(&[at(0.0, 0.0), at(0.1, 0.0), at(0.0, 0.1)]), 3);
        assert_eq!(c.touching(), &[(0, 1), (0, 2), (1, 2)]);
        // The same three still overlapping: nothing new.
        assert_eq!(c.update(&[at(0.0, 0.0), at(0.1, 0.0), at(0.0, 0.1)]), 0);
        // One leaves the crowd, then comes back where it was: its two pairs start again.
        assert_eq!(c.update(&[at(0.0, 0.0), None, at(0.0, 0.1)]), 0);
        assert_eq!(c.update(&[at(0.0, 0.0), at(0.1, 0.0), at(0.0, 0.1)]), 2);
        assert_eq!(c.contacts(), 5);
        // Far apart in y though close in x: no contact.
        let mut d = PairContacts::new(0.3);
        assert_eq!(d.update(&[at(0.0, 0.0), at(0.0, 5.0), at(0.2, 10.0)]), 0);
    }

    #[stride_test]
    fn the_sweep_finds_what_all_pairs_find() {
        let mut rng = crate::scene::rng::Rng::new(11);
        let mut c = PairContacts::new(0.3);
        for _ in 0..10 {
            let disks: Vec<Option<DVec2>> = (0..200)
                .map(|_| {
                    (rng.next_f64() > 0.1).then(|| DVec2::new(rng.range(0.0, 10.0), rng.range(0.0, 10.0)))
                })
                .collect();
            c.update(&disks);
            let mut all = Vec::new();
            for i in 0..disks.len() {
                for j in i + 1..disks.len() {
                    if let (Some(p), Some(q)) = (disks[i], disks[j]) {
                        if p.distance(q) < 0.6 {
                            all.push((i as u32, j as u32));
                        }
                    }
                }
            }
            assert!(!all.is_empty());
            assert_eq!(c.touching(), all.as_slice());
        }
    }
}
