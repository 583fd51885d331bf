//! Guidance: where each agent's goal-seeking layer aims. With `Guidance::Field`, down a
//! navigation field of its goal (shared, coarser in a crowd, rebuilt one agent at a time after
//! obstacles move); with `Guidance::Route`, at the next corner of a shortest path; with
//! `Guidance::Direct`, at the goal itself (the paper's goal angle). Also the walking distance
//! still to go, which the stuck monitor reads.

use std::sync::Arc;

use glam::DVec2;

use super::settings::Guidance;
use super::world::World;
use crate::geometry::nav_field::NavField;
use crate::geometry::nav_field::NavFieldSettings;
use crate::sim::route::Route;

/// After obstacles moved, stale fields are rebuilt one agent at a time, at most one every this
/// many seconds (every third step).
const FIELD_REBUILD_INTERVAL_S: f64 = 0.05;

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
        // fields are then built one agent at a time, as each reaches a foot plant. After an
        // obstacle moved, the old fields guide on until the agent's turn to rebuild comes:
        // every agent of a crowd rebuilding at its next decision, for every move of a drag,
        // tripled the page's frame time (docs/walk.md, section 8). The look-ahead keeps clear
        // of the obstacles as they are; the field only says which way on.
        if obstacles_moved && (a.field.is_some() || a.progress_field.is_some()) {
            a.fields_stale = true;
        } else {
            a.field = None;
            a.progress_field = None;
            a.fields_stale = false;
        }
    }

    /// Drops agent `i`'s stale fields when its turn has come: at most one agent's every
    /// [`FIELD_REBUILD_INTERVAL_S`], so a drag costs the page a field now and then, whatever
    /// the crowd.
    pub(super) fn refresh_stale_fields(&mut self, i: usize) {
        if self.agents[i].fields_stale && self.time >= self.next_field_rebuild_s {
            let a = &mut self.agents[i];
            a.field = None;
            a.progress_field = None;
            a.fields_stale = false;
            self.next_field_rebuild_s = self.time + FIELD_REBUILD_INTERVAL_S;
        }
    }

    /// How far agent `i` still has to walk, for the stuck monitor: along the obstacles (the
    /// walking distance of its progress field, built when first asked after a goal or
    /// obstacle change) in worlds that have fields (at most `crowd_field_max_agents`
    /// agents), the straight-line distance in larger crowds or where the field finds no way.
    pub(super) fn distance_to_go(&mut self, i: usize) -> f64 {
        let straight = (self.agents[i].goal - self.agents[i].position).length();
        if self.agents.len() > self.settings.field_max_agents {
            return straight;
        }
        self.refresh_stale_fields(i);
        let radius = self.perception_settings.agent_radius;
        let a = &mut self.agents[i];
        let field = a.progress_field.get_or_insert_with(|| {
            Arc::new(NavField::build(
                a.goal,
                a.position,
                &self.obstacles,
                radius,
                &NavFieldSettings {
                    comfort_m: 0.0,
                    crowding_cost: 0.0,
                    ..self.settings.field
                },
            ))
        });
        let walking = field.walking_distance(a.position);
        if walking.is_finite() {
            walking
        } else {
            straight
        }
    }

    /// Agent `i`'s navigation field, built now if its goal or the obstacles changed since.
    pub(super) fn field(&mut self, i: usize) -> Option<Arc<NavField>> {
        if self.settings.guidance != Guidance::Field || self.chooser.is_pure_rl() {
            return None;
        }
        self.refresh_stale_fields(i);
        let radius = self.perception_settings.agent_radius;
        let a = &mut self.agents[i];
        let field = a.field.get_or_insert_with(|| {
            let roomy = NavField::build(a.goal, a.position, &self.obstacles, radius, &self.settings.field);
            if roomy.reaches(a.position) || self.settings.field.min_clearance_m <= 0.0 {
                return Arc::new(roomy);
            }
            // Only tight gaps lead there: a field through them, the controller may yet pass.
            let tight = NavFieldSettings {
                min_clearance_m: 0.0,
                ..self.settings.field
            };
            Arc::new(NavField::build(
                a.goal,
                a.position,
                &self.obstacles,
                radius,
                &tight,
            ))
        });
        Some(Arc::clone(field))
    }

    /// The corners agent `i` is steering along (empty when it aims at the goal directly).
    pub fn route(&self, i: usize) -> &[DVec2] {
        self.agents.get(i).map_or(&[], |a| a.route.corners())
    }
}
