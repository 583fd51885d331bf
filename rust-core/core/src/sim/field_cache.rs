//! The world's navigation fields, shared: one field per goal (or, in a large crowd, per goal
//! tile), held by `Arc` by every agent walking to it, rebuilt once when the obstacles move
//! however many agents hold it, and dropped when no agent has used it for a while.
//!
//! Deterministic: the fields live in a `BTreeMap` (no hash order), and what is evicted is
//! decided by the keys the agents hold, the step each field was last used at and then its key,
//! all of which follow from the scene and the seed alone (not the `Arc` counts, which a clone of
//! the world would change).

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use glam::DVec2;

use crate::geometry::nav_field::{NavField, NavFieldSettings};
use crate::geometry::shape::Shape;

/// Which of a goal's fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FieldKind {
    /// The guiding field: walking distance, keeping room where there is room.
    Guide,
    /// The guiding field through tight gaps too (for an agent the roomy one does not reach).
    Tight,
    /// The stuck monitor's: walking distance with no preference for room.
    Progress,
    /// A large crowd's field of a goal tile (guidance and progress both).
    Tile,
}

/// What a field is of. Point goals are keyed by their exact bits (`-0.0` read as `0.0`, the
/// one pair of equal coordinates with different bits): agents share a field when their goals
/// are the same point, as the page's crowds and scenario scenes that send many agents to one
/// place have them. Tiles are keyed by their lattice index, and by the settings they were
/// built with (`settings` mixes every bit of the `NavFieldSettings`, the cell size among them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FieldKey {
    pub kind: FieldKind,
    pub x: u64,
    pub y: u64,
    pub settings: u64,
}

impl FieldKey {
    pub fn of_goal(kind: FieldKind, goal: DVec2, settings: &NavFieldSettings) -> FieldKey {
        FieldKey {
            kind,
            x: (goal.x + 0.0).to_bits(),
            y: (goal.y + 0.0).to_bits(),
            settings: fingerprint(settings),
        }
    }

    pub fn of_tile(tile: (i64, i64), settings: &NavFieldSettings) -> FieldKey {
        FieldKey {
            kind: FieldKind::Tile,
            x: tile.0 as u64,
            y: tile.1 as u64,
            settings: fingerprint(settings),
        }
    }
}

/// Every bit of `settings`, mixed (FNV-1a over the fields' bits).
fn fingerprint(s: &NavFieldSettings) -> u64 {
    let words = [
        s.cell_m.to_bits(),
        s.comfort_m.to_bits(),
        s.crowding_cost.to_bits(),
        s.min_clearance_m.to_bits(),
        s.border_m.to_bits(),
        s.max_cells as u64,
    ];
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

#[derive(Debug, Clone)]
struct Entry {
    field: Arc<NavField>,
    /// The obstacle version the field was built for (or found untouched by every change since).
    version: u64,
    /// The world step it was last handed out at.
    last_used: u64,
    /// The ground it was asked to cover (besides the obstacles and goal, for a point goal's
    /// field; its whole grid, for a tile's): what a larger field must cover too.
    cover: (DVec2, DVec2),
}

/// How many fields were built, for tests and reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FieldCacheCounts {
    /// Fields built for a key the cache did not have (or had evicted).
    pub built: u64,
    /// Stale fields built again after the obstacles moved.
    pub rebuilt: u64,
    /// Fields built again larger, for an agent standing off the grid.
    pub grown: u64,
    /// Stale tile fields found clear of every moved obstacle and kept as they are.
    pub kept: u64,
    pub evicted: u64,
}

#[derive(Debug, Clone)]
pub struct FieldCache {
    entries: BTreeMap<FieldKey, Entry>,
    /// Bumped at every change of the obstacles.
    version: u64,
    capacity: usize,
    pub(super) counts: FieldCacheCounts,
    /// Large-crowd mode: fields of goal tiles instead of goals.
    tiles: bool,
    /// Cells of stale tile fields still to be rebuilt in the step `rebuild_step`.
    rebuild_cells_left: usize,
    rebuild_step: u64,
    /// The tile settings last keyed and their fingerprint: asked for every agent every step.
    tile_fingerprint: Option<(NavFieldSettings, u64)>,
}

/// What [`FieldCache::get`] found.
#[derive(Debug)]
pub enum Lookup {
    /// A field built for the obstacles as they are.
    Current(Arc<NavField>),
    /// A field built before the obstacles last moved.
    Stale(Arc<NavField>),
    Missing,
}

impl FieldCache {
    pub fn new(capacity: usize, tiles: bool) -> FieldCache {
        FieldCache {
            entries: BTreeMap::new(),
            version: 0,
            capacity,
            counts: FieldCacheCounts::default(),
            tiles,
            rebuild_cells_left: 0,
            rebuild_step: u64::MAX,
            tile_fingerprint: None,
        }
    }

    /// [`FieldKey::of_tile`], the settings' fingerprint remembered.
    pub fn tile_key(&mut self, tile: (i64, i64), settings: &NavFieldSettings) -> FieldKey {
        let fp = match self.tile_fingerprint {
            Some((s, fp)) if s == *settings => fp,
            _ => {
                let fp = fingerprint(settings);
                self.tile_fingerprint = Some((*settings, fp));
                fp
            }
        };
        FieldKey {
            kind: FieldKind::Tile,
            x: tile.0 as u64,
            y: tile.1 as u64,
            settings: fp,
        }
    }

    /// Whether the world guides with tile fields (a crowd beyond `crowd_field_max_agents`).
    pub fn tiles(&self) -> bool {
        self.tiles
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    pub fn counts(&self) -> FieldCacheCounts {
        self.counts
    }

    /// The field of `key`, marked used at `step`.
    pub fn get(&mut self, key: &FieldKey, step: u64) -> Lookup {
        match self.entries.get_mut(key) {
            Some(e) => {
                e.last_used = step;
                if e.version == self.version {
                    Lookup::Current(Arc::clone(&e.field))
                } else {
                    Lookup::Stale(Arc::clone(&e.field))
                }
            }
            None => Lookup::Missing,
        }
    }

    /// Whether `key`'s field is built for the obstacles as they are.
    pub fn is_current(&self, key: &FieldKey) -> bool {
        self.entries.get(key).is_some_and(|e| e.version == self.version)
    }

    /// The ground `key`'s field was asked to cover, if it is stored.
    pub fn cover(&self, key: &FieldKey) -> Option<(DVec2, DVec2)> {
        self.entries.get(key).map(|e| e.cover)
    }

    /// Stores `field` as `key`'s, current, built to cover `cover`, and returns it shared. The
    /// caller then calls [`Self::evict`] if [`Self::over_capacity`].
    pub fn insert(
        &mut self,
        key: FieldKey,
        field: NavField,
        cover: (DVec2, DVec2),
        step: u64,
    ) -> Arc<NavField> {
        let field = Arc::new(field);
        let entry = Entry {
            field: Arc::clone(&field),
            version: self.version,
            last_used: step,
            cover,
        };
        self.entries.insert(key, entry);
        field
    }

    pub fn over_capacity(&self) -> bool {
        self.entries.len() > self.capacity
    }

    /// Drops the least recently used fields whose keys are not in `held` (the keys the
    /// agents hold), oldest first and then by key, until at most `capacity` remain. Held
    /// fields are never dropped, so the cache holds at most `capacity` fields plus what the
    /// agents hold (two each). Told which are held rather than reading the `Arc` counts: a
    /// clone of the world holds the same `Arc`s, and must not change what this world drops.
    pub fn evict(&mut self, held: &BTreeSet<FieldKey>) {
        if !self.over_capacity() {
            return;
        }
        let mut unheld: Vec<(u64, FieldKey)> = self
            .entries
            .iter()
            .filter(|(k, _)| !held.contains(k))
            .map(|(k, e)| (e.last_used, *k))
            .collect();
        unheld.sort_unstable();
        let excess = self.entries.len() - self.capacity;
        for (_, k) in unheld.into_iter().take(excess) {
            self.entries.remove(&k);
            self.counts.evicted += 1;
        }
    }

    /// The obstacles changed from `old` to `new`: every field is stale, except tile fields
    /// (whose grid covers only their window) that no changed obstacle comes near, in its old
    /// place or its new one: those are the same field to the bit, and are kept current.
    /// `reach` is how far from an obstacle's bounding box a field's clearance is measured
    /// (the agent's radius and the comfort), to which each field's cell edge is added.
    pub fn obstacles_changed(&mut self, old: &[Shape], new: &[Shape], reach: f64) {
        let previous = self.version;
        self.version += 1;
        // The boxes of every obstacle that moved, appeared or went.
        let mut touched: Vec<(DVec2, DVec2)> = Vec::new();
        for k in 0..old.len().max(new.len()) {
            let (a, b) = (old.get(k), new.get(k));
            if a == b {
                continue;
            }
            for s in [a, b].into_iter().flatten() {
                touched.push(s.aabb());
            }
        }
        let version = self.version;
        for (key, e) in &mut self.entries {
            if key.kind != FieldKind::Tile || e.version != previous {
                continue;
            }
            let (lo, hi) = e.field.bounds();
            let margin = DVec2::splat(reach + e.field.dimensions().2);
            let (lo, hi) = (lo - margin, hi + margin);
            let clear = touched
                .iter()
                .all(|(a, b)| a.x > hi.x || b.x < lo.x || a.y > hi.y || b.y < lo.y);
            if clear {
                e.version = version;
                self.counts.kept += 1;
            }
        }
    }

    /// Whether a stale tile field of `cells` cells may be rebuilt in step `step`: at most
    /// `per_step` cells a step, but always the first field of a step.
    pub fn take_tile_rebuild(&mut self, cells: usize, step: u64, per_step: usize) -> bool {
        if self.rebuild_step != step {
            self.rebuild_step = step;
            self.rebuild_cells_left = per_step;
            self.rebuild_cells_left = self.rebuild_cells_left.saturating_sub(cells);
            return true;
        }
        if self.rebuild_cells_left >= cells {
            self.rebuild_cells_left -= cells;
            return true;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn field_at(x: f64) -> NavField {
        NavField::build(
            DVec2::new(x, 0.0),
            DVec2::ZERO,
            &[],
            0.3,
            &NavFieldSettings::default(),
        )
    }

    #[stride_test]
    fn keys_are_exact_goals_and_settings() {
        let s = NavFieldSettings::default();
        let a = FieldKey::of_goal(FieldKind::Guide, DVec2::new(1.0, -0.0), &s);
        let b = FieldKey::of_goal(FieldKind::Guide, DVec2::new(1.0, 0.0), &s);
        assert_eq!(a, b, "-0.0 and 0.0 are one goal");
        let c = FieldKey::of_goal(FieldKind::Guide, DVec2::new(1.0 + 1e-12, 0.0), &s);
        assert_ne!(a, c);
        let coarse = NavFieldSettings { cell_m: 0.3, ..s };
        assert_ne!(
            a,
            FieldKey::of_goal(FieldKind::Guide, DVec2::new(1.0, 0.0), &coarse)
        );
        assert_ne!(
            a,
            FieldKey::of_goal(FieldKind::Progress, DVec2::new(1.0, 0.0), &s)
        );
    }

    #[stride_test]
    fn unheld_fields_are_evicted_least_recently_used_first() {
        let s = NavFieldSettings::default();
        let key = |x: f64| FieldKey::of_goal(FieldKind::Guide, DVec2::new(x, 0.0), &s);
        let none = (DVec2::ZERO, DVec2::ZERO);
        let mut cache = FieldCache::new(2, false);
        let mut held = BTreeSet::from([key(1.0)]);
        for (step, x) in [1.0, 2.0, 3.0].into_iter().enumerate() {
            drop(cache.insert(key(x), field_at(x), none, step as u64));
        }
        held.insert(key(3.0));
        cache.evict(&held);
        // Three over a capacity of two: 2.0 is the one not held.
        assert_eq!(cache.len(), 2);
        assert!(matches!(cache.get(&key(1.0), 3), Lookup::Current(_)));
        assert!(matches!(cache.get(&key(2.0), 3), Lookup::Missing));
        assert!(matches!(cache.get(&key(3.0), 3), Lookup::Current(_)));
        // Now only 4.0 is held; 1.0 and 3.0 were both last used at step 3, so the key decides.
        drop(cache.insert(key(4.0), field_at(4.0), none, 4));
        cache.evict(&BTreeSet::from([key(4.0)]));
        assert!(matches!(cache.get(&key(1.0), 5), Lookup::Missing));
        assert!(matches!(cache.get(&key(3.0), 5), Lookup::Current(_)));
        assert_eq!(cache.counts().evicted, 2);
        // An Arc held elsewhere (a clone of the world) does not keep a field.
        let elsewhere = match cache.get(&key(3.0), 6) {
            Lookup::Current(f) => f,
            _ => unreachable!(),
        };
        drop(cache.insert(key(5.0), field_at(5.0), none, 7));
        cache.evict(&BTreeSet::from([key(4.0), key(5.0)]));
        assert!(matches!(cache.get(&key(3.0), 8), Lookup::Missing));
        drop(elsewhere);
    }

    #[stride_test]
    fn moved_obstacles_make_fields_stale_but_tiles_far_off_stay_current() {
        let s = NavFieldSettings {
            cell_m: 1.0,
            ..NavFieldSettings::default()
        };
        let obstacle = |x: f64| Shape::oriented_box(DVec2::new(x, 0.0), DVec2::new(1.0, 1.0), 0.0);
        let near = NavField::build_region(
            (DVec2::new(-10.0, -10.0), DVec2::new(10.0, 10.0)),
            (DVec2::ZERO, DVec2::splat(4.0)),
            &[obstacle(5.0)],
            0.3,
            &s,
        );
        let far = NavField::build_region(
            (DVec2::new(90.0, -10.0), DVec2::new(110.0, 10.0)),
            (DVec2::new(100.0, 0.0), DVec2::new(104.0, 4.0)),
            &[obstacle(5.0)],
            0.3,
            &s,
        );
        let mut cache = FieldCache::new(8, true);
        let (kn, kf) = (FieldKey::of_tile((0, 0), &s), FieldKey::of_tile((25, 0), &s));
        let point = FieldKey::of_goal(FieldKind::Guide, DVec2::new(100.0, 0.0), &s);
        drop(cache.insert(kn, near, (DVec2::ZERO, DVec2::ZERO), 0));
        drop(cache.insert(kf, far, (DVec2::ZERO, DVec2::ZERO), 0));
        drop(cache.insert(point, field_at(100.0), (DVec2::ZERO, DVec2::ZERO), 0));
        cache.obstacles_changed(&[obstacle(5.0)], &[obstacle(6.0)], 1.0);
        assert!(
            !cache.is_current(&kn),
            "the moved obstacle is on the near tile's grid"
        );
        assert!(cache.is_current(&kf), "nothing moved near the far tile");
        assert!(
            !cache.is_current(&point),
            "a point goal's grid covers every obstacle"
        );
        assert_eq!(cache.counts().kept, 1);
    }

    #[stride_test]
    fn tile_rebuilds_are_spread_over_steps() {
        let mut cache = FieldCache::new(8, true);
        assert!(
            cache.take_tile_rebuild(3000, 7, 5000),
            "the first of a step always"
        );
        assert!(!cache.take_tile_rebuild(3000, 7, 5000), "5000 cells a step");
        assert!(cache.take_tile_rebuild(2000, 7, 5000));
        assert!(cache.take_tile_rebuild(9000, 8, 5000), "a new step");
    }
}
