//! Guidance: where each agent's goal-seeking layer aims. With `Guidance::Field`, down a
//! navigation field of its goal (shared by every agent with that goal through the world's
//! [`FieldCache`], coarser in a crowd, a field of its goal's tile in a large crowd, rebuilt once
//! per field, spread over steps, after obstacles move); with `Guidance::Route`, at the next
//! corner of a shortest path; with `Guidance::Direct`, at the goal itself (the paper's goal
//! angle). Also the walking distance still to go, which the stuck monitor reads.

use std::collections::BTreeSet;
use std::sync::Arc;

use glam::DVec2;

use super::field_cache::{FieldKey, FieldKind, Lookup};
use super::settings::Guidance;
use super::world::World;
use crate::geometry::nav_field::NavField;
use crate::geometry::nav_field::NavFieldSettings;
use crate::sim::route::Route;

/// After obstacles moved, stale fields of goals are rebuilt one at a time, at most one every
/// this many seconds (every third step).
const FIELD_REBUILD_INTERVAL_S: f64 = 0.05;
/// Room the straight line to a large crowd's own goal keeps from the obstacles beyond the
/// agent's radius before the agent leaves its tile's field for the goal itself, m (as the
/// field's aim keeps, `sim/field_aim.rs`).
const GOAL_SIGHT_MARGIN_M: f64 = 0.15;

impl World {
    /// Agent `i`'s route to its goal, planned anew from where it stands, after its goal moved.
    pub(super) fn plan_route(&mut self, i: usize) {
        self.plan_route_after(i, false);
    }

    /// As [`Self::plan_route`]; when only the obstacles moved (`obstacles_moved`), the fields
    /// the agent has are kept as stale ones rather than dropped.
    pub(super) fn plan_route_after(&mut self, i: usize, obstacles_moved: bool) {
        let radius = self.perception_settings.agent_radius;
        let a = &mut self.agents[i];
        a.route = match self.settings.guidance {
            Guidance::Route => Route::plan(a.position, a.goal, &self.obstacles, radius),
            Guidance::Direct | Guidance::Field => Route::default(),
        };
        // The field is built when the agent next decides, not here: a goal or an obstacle
        // dragged in the page changes many times between two decisions, and a crowd's
        // fields are then built one at a time, as each agent reaches a foot plant. After an
        // obstacle moved, the old fields guide on until their turn to be rebuilt comes:
        // every agent of a crowd rebuilding at its next decision, for every move of a drag,
        // tripled the page's frame time (docs/walk.md, section 8). The look-ahead keeps clear
        // of the obstacles as they are; the field only says which way on.
        if obstacles_moved && (a.field.is_some() || a.progress_field.is_some()) {
            a.fields_stale = true;
        } else {
            a.drop_fields();
        }
    }

    /// Drops agent `i`'s stale fields of point goals when newer ones are in the cache (another
    /// agent with the same goal rebuilt them), or when its turn has come: at most one rebuild
    /// every [`FIELD_REBUILD_INTERVAL_S`], so a drag costs the page a field now and then,
    /// whatever the crowd. The fields are fetched again (and the stale ones in the cache
    /// rebuilt, once for all their agents) when next asked.
    pub(super) fn refresh_stale_fields(&mut self, i: usize) {
        let a = &self.agents[i];
        if !a.fields_stale {
            return;
        }
        let rebuilt_by_another = [a.field_key, a.progress_key]
            .iter()
            .all(|k| k.is_none_or(|k| self.fields.is_current(&k)));
        if rebuilt_by_another {
            self.agents[i].drop_fields();
        } else if self.time >= self.next_field_rebuild_s {
            self.agents[i].drop_fields();
            self.next_field_rebuild_s = self.time + FIELD_REBUILD_INTERVAL_S;
        }
    }

    /// How far agent `i` still has to walk, for the stuck monitor: along the obstacles (the
    /// walking distance of its progress field, or of its goal tile's field in a large crowd),
    /// the straight-line distance where the field finds no way or once in the goal's tile.
    pub(super) fn distance_to_go(&mut self, i: usize) -> f64 {
        let straight = (self.agents[i].goal - self.agents[i].position).length();
        if self.fields.tiles() {
            if self.settings.guidance != Guidance::Field {
                return straight;
            }
            let a = &self.agents[i];
            // Fresh and in the same cell as last asked: the agent's own copy of the measure.
            if let (Some((start, tile)), false) = (&a.progress_cell, a.fields_stale) {
                if let Some(walking) = start.walking_distance(a.position) {
                    return tile_distance(a.position, a.goal, walking, *tile);
                }
            }
            let Some(field) = self.tile_field(i) else {
                return straight;
            };
            let tile = self.tile_rect(self.agents[i].goal);
            let a = &mut self.agents[i];
            let start = field.cell_start(a.position);
            a.progress_cell = start.map(|s| (s, tile));
            let walking = start.and_then(|s| s.walking_distance(a.position));
            return walking.map_or(straight, |w| tile_distance(a.position, a.goal, w, tile));
        }
        if self.agents.len() > self.settings.field_max_agents {
            return straight;
        }
        self.refresh_stale_fields(i);
        if self.agents[i].progress_field.is_none() {
            let settings = NavFieldSettings {
                comfort_m: 0.0,
                crowding_cost: 0.0,
                ..self.settings.field
            };
            let (field, key) = self.point_field(i, FieldKind::Progress, &settings);
            let a = &mut self.agents[i];
            a.progress_field = Some(field);
            a.progress_key = Some(key);
        }
        let a = &self.agents[i];
        let walking = a
            .progress_field
            .as_ref()
            .map_or(f64::INFINITY, |f| f.walking_distance(a.position));
        if walking.is_finite() {
            walking
        } else {
            straight
        }
    }

    /// Agent `i`'s navigation field, built now (or taken from the cache) if its goal or the
    /// obstacles changed since. In a large crowd, its goal tile's field, or `None` once the
    /// agent is in the tile or sees its goal: the final approach aims at the goal itself.
    pub(super) fn field(&mut self, i: usize) -> Option<Arc<NavField>> {
        if self.settings.guidance != Guidance::Field || self.chooser.is_pure_rl() {
            return None;
        }
        if self.fields.tiles() {
            let field = self.tile_field(i)?;
            let a = &self.agents[i];
            let radius = self.perception_settings.agent_radius;
            let (from, goal) = (a.position, a.goal);
            let approach = in_box(from, self.tile_rect(goal))
                || self.in_sight_near(from, goal, radius + GOAL_SIGHT_MARGIN_M);
            return (!approach).then_some(field);
        }
        self.refresh_stale_fields(i);
        if let Some(field) = &self.agents[i].field {
            return Some(Arc::clone(field));
        }
        let (roomy, key) = self.point_field(i, FieldKind::Guide, &self.settings.field.clone());
        let position = self.agents[i].position;
        let (field, key) = if roomy.reaches(position) || self.settings.field.min_clearance_m <= 0.0 {
            (roomy, key)
        } else {
            // Only tight gaps lead there: a field through them, the controller may yet pass.
            let tight = NavFieldSettings {
                min_clearance_m: 0.0,
                ..self.settings.field
            };
            self.point_field(i, FieldKind::Tight, &tight)
        };
        let a = &mut self.agents[i];
        a.field = Some(Arc::clone(&field));
        a.field_key = Some(key);
        Some(field)
    }

    /// The `kind` field of agent `i`'s goal from the cache, built (covering where the agent
    /// stands, the obstacles and the goal, as a field of its own would) when the cache has
    /// none, has a stale one (this agent's turn to rebuild has come, or it had none), or has
    /// one whose grid the agent stands off (built again covering both).
    fn point_field(
        &mut self,
        i: usize,
        kind: FieldKind,
        settings: &NavFieldSettings,
    ) -> (Arc<NavField>, FieldKey) {
        let a = &self.agents[i];
        let (goal, position) = (a.goal, a.position);
        let key = FieldKey::of_goal(kind, goal, settings);
        let mut cover = (position, position);
        match self.fields.get(&key, self.steps) {
            Lookup::Current(field) if field.contains(position) => return (field, key),
            Lookup::Current(_) => {
                let old = self.fields.cover(&key).unwrap_or(cover);
                cover = (old.0.min(position), old.1.max(position));
                self.fields.counts.grown += 1;
            }
            Lookup::Stale(_) => self.fields.counts.rebuilt += 1,
            Lookup::Missing => self.fields.counts.built += 1,
        }
        let radius = self.perception_settings.agent_radius;
        let field = NavField::build_covering(goal, cover, &self.obstacles, radius, settings);
        (self.insert_field(key, field, cover), key)
    }

    /// Stores `field` in the cache as `key`'s, then drops the least recently used of the
    /// fields no agent holds beyond the cache's capacity (the new one is about to be held).
    fn insert_field(&mut self, key: FieldKey, field: NavField, cover: (DVec2, DVec2)) -> Arc<NavField> {
        let field = self.fields.insert(key, field, cover, self.steps);
        if self.fields.over_capacity() {
            let mut held: BTreeSet<FieldKey> = (self.agents.iter())
                .flat_map(|a| [a.field_key, a.progress_key])
                .flatten()
                .collect();
            held.insert(key);
            self.fields.evict(&held);
        }
        field
    }

    /// The goal tile `goal` falls in, of the lattice of `field_tile_m` squares from the origin.
    fn tile_of(&self, goal: DVec2) -> (i64, i64) {
        let t = (goal / self.settings.field_tile_m).floor();
        (t.x as i64, t.y as i64)
    }

    /// The low and high corners of the tile `goal` falls in.
    pub(super) fn tile_rect(&self, goal: DVec2) -> (DVec2, DVec2) {
        let (x, y) = self.tile_of(goal);
        let edge = self.settings.field_tile_m;
        let lo = DVec2::new(x as f64, y as f64) * edge;
        (lo, lo + DVec2::splat(edge))
    }

    fn tile_settings(&self) -> NavFieldSettings {
        NavFieldSettings {
            cell_m: self.settings.tile_field_cell_m,
            ..self.settings.field
        }
    }

    /// Agent `i`'s goal tile's field in a large crowd (kept in `Agent::progress_field`): shared by every
    /// agent whose goal is in the tile, covering the tile and `tile_field_reach_m` around it
    /// (more when an agent walking there stands farther off). After obstacles moved, a stale
    /// tile field is rebuilt once, by the first agent to ask while the step still has cells of
    /// `tile_rebuild_cells_per_step` to spend; until then its agents walk by the old one.
    /// `None` only where no field could be had.
    pub(super) fn tile_field(&mut self, i: usize) -> Option<Arc<NavField>> {
        let settings = self.tile_settings();
        let a = &self.agents[i];
        let (goal, position) = (a.goal, a.position);
        // Held and fresh: the field of this goal's tile (a new goal drops the agent's fields,
        // `plan_route`), asked for every agent every step, so no key is made.
        if let (Some(field), Some(_), false) = (&a.progress_field, a.progress_key, a.fields_stale) {
            if field.contains(position) {
                return Some(Arc::clone(field));
            }
        }
        let key = self.fields.tile_key(self.tile_of(goal), &settings);
        let held = a.progress_field.clone().filter(|_| a.progress_key == Some(key));
        let radius = self.perception_settings.agent_radius;
        let around = settings.border_m.max(0.0) + radius;
        let tile = self.tile_rect(goal);
        let window = match self.fields.get(&key, self.steps) {
            Lookup::Current(field) if field.contains(position) => {
                self.hold_tile_field(i, &field, key, false);
                return Some(field);
            }
            Lookup::Current(field) => {
                self.fields.counts.grown += 1;
                grow(field.bounds(), position, around)
            }
            Lookup::Stale(field) => {
                let cells = field.cells();
                let turn = self.fields.take_tile_rebuild(
                    cells,
                    self.steps,
                    self.settings.tile_rebuild_cells_per_step,
                );
                if !turn {
                    // The old field guides on; the agent keeps asking until its turn.
                    let old = held.unwrap_or(field);
                    self.hold_tile_field(i, &old, key, true);
                    return Some(old);
                }
                self.fields.counts.rebuilt += 1;
                if field.contains(position) {
                    field.bounds()
                } else {
                    grow(field.bounds(), position, around)
                }
            }
            Lookup::Missing => {
                self.fields.counts.built += 1;
                let reach = DVec2::splat(self.settings.tile_field_reach_m.max(0.0));
                grow((tile.0 - reach, tile.1 + reach), position, around)
            }
        };
        let window = align(window, settings.cell_m);
        let field = NavField::build_region(window, tile, &self.obstacles, radius, &settings);
        let field = self.insert_field(key, field, window);
        self.hold_tile_field(i, &field, key, false);
        Some(field)
    }

    /// Agent `i` walks by `field`, kept as its progress field: not as `Agent::field`, which
    /// would turn on the animation controller's progress choice (`sim/keep_clear.rs`), a
    /// five-interval search at every decision of an agent held up for 3 s, and in a dense
    /// crowd many are: it cost the 1,000-agent benchmark 7 µs per agent-step (docs/walk.md,
    /// section 7).
    /// [`super::route::in_sight`] among the obstacles the grid finds near the segment (the
    /// same answer: the others' bounds are farther than `radius` from it).
    fn in_sight_near(&mut self, from: DVec2, to: DVec2, radius: f64) -> bool {
        let mut near = std::mem::take(&mut self.near_buffer);
        let pad = DVec2::splat(radius);
        self.grid
            .query_aabb(from.min(to) - pad, from.max(to) + pad, &mut near);
        let d = to - from;
        let length = d.length();
        let clear = length.is_nan()
            || length <= 1e-9
            || near.iter().all(|&k| {
                self.obstacles[k]
                    .sweep_circle(from, d / length, radius, length)
                    .is_none()
            });
        self.near_buffer = near;
        clear
    }

    fn hold_tile_field(&mut self, i: usize, field: &Arc<NavField>, key: FieldKey, stale: bool) {
        let a = &mut self.agents[i];
        if !a.progress_field.as_ref().is_some_and(|f| Arc::ptr_eq(f, field)) {
            a.progress_cell = None;
        }
        a.progress_field = Some(Arc::clone(field));
        a.progress_key = Some(key);
        a.fields_stale = stale;
    }

    /// The corners agent `i` is steering along (empty when it aims at the goal directly).
    pub fn route(&self, i: usize) -> &[DVec2] {
        self.agents.get(i).map_or(&[], |a| a.route.corners())
    }
}

/// The stuck monitor's measure in a large crowd, `walking` being the tile field's walking
/// distance of `p`: inside the goal's tile the straight distance to the goal; outside, the walk
/// to the tile then across it to the goal from its middle (the same wherever the tile is
/// entered, so entering it is no step back or forward).
fn tile_distance(p: DVec2, goal: DVec2, walking: f64, tile: (DVec2, DVec2)) -> f64 {
    if in_box(p, tile) {
        (goal - p).length()
    } else {
        walking + (goal - 0.5 * (tile.0 + tile.1)).length()
    }
}

/// Whether `p` is in the half-open box `[lo, hi)`.
fn in_box(p: DVec2, (lo, hi): (DVec2, DVec2)) -> bool {
    p.cmpge(lo).all() && p.cmplt(hi).all()
}

/// The box `b` grown to hold `p` with `around` to spare on every side.
fn grow(b: (DVec2, DVec2), p: DVec2, around: f64) -> (DVec2, DVec2) {
    (
        b.0.min(p - DVec2::splat(around)),
        b.1.max(p + DVec2::splat(around)),
    )
}

/// The box `b` grown out to the lattice of `cell` squares from the origin, so the cells of
/// every tile field lie on one lattice (and the tiles' edges on cell edges, when the tile
/// edge is a multiple of the cell's).
fn align(b: (DVec2, DVec2), cell: f64) -> (DVec2, DVec2) {
    let cell = cell.max(1e-3);
    ((b.0 / cell).floor() * cell, (b.1 / cell).ceil() * cell)
}
