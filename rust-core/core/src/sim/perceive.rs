//! What each agent senses: the every-step contact gap to the nearest obstacle or agent, and
//! at decisions the full perception the fuzzy planner reads (static obstacles through their
//! grid, other agents as moving disks).

use glam::DVec2;

use super::agent::Agent;
use super::settings::Guidance;
use super::world::World;
use crate::geometry::perception::{perceive_into, Sighting, Viewer};

/// How far around an agent the every-step contact check looks, m (the minimum clearance
/// metric is only exact below this).
const CLEARANCE_RANGE_M: f64 = 2.0;

/// How far ahead the look-ahead extrapolates another agent's walk, s: about two steps (beyond
/// that it will have chosen again, and a straight line is a guess).
pub(super) const AGENT_PREDICTION_S: f64 = 1.0;
/// Room the look-ahead keeps from other agents beyond its margins, m: their predicted place
/// is a guess (they choose again at every foot plant).
pub(super) const AGENT_MARGIN_M: f64 = 0.1;
/// Where agent `a` is heading and how fast, m/s: its playing interval's speed along its
/// heading (nothing when it has stopped for good).
pub(super) fn predicted_velocity(a: &Agent, db: &crate::motion::database::MotionDb) -> DVec2 {
    if a.outcome.is_some() {
        return DVec2::ZERO;
    }
    let speed = db
        .intervals
        .get(a.player.current().interval)
        .map_or(0.0, |it| it.speed);
    a.facing() * speed
}

/// How far an agent looks for other agents, m: its sensing range, but at most 3 m (others
/// farther off will have moved by the time they matter) and at least 0.5 m.
pub(super) fn agent_reach(sensing_range: f64) -> f64 {
    if sensing_range.is_finite() {
        sensing_range.clamp(0.5, 3.0)
    } else {
        3.0
    }
}

impl World {
    /// The gap between agent `i`'s disk and the nearest obstacle or other walking agent within
    /// [`CLEARANCE_RANGE_M`] (infinite when none is that close); negative when they overlap.
    pub(super) fn clearance(&mut self, i: usize) -> f64 {
        let p = self.agents[i].position;
        let radius = self.perception_settings.agent_radius;
        let mut best = f64::INFINITY;
        let mut near = std::mem::take(&mut self.near_buffer);
        self.grid.query_circle(p, CLEARANCE_RANGE_M + radius, &mut near);
        for &k in &near {
            best = best.min(self.obstacles[k].signed_distance(p) - radius);
        }
        self.near_buffer = near;
        if self.agents.len() > 1 {
            let nearest_squared =
                self.agent_grid
                    .nearest_squared(p, CLEARANCE_RANGE_M + 2.0 * radius, self.step_drift_m, i);
            // One square root instead of one per neighbour: sqrt and the subtraction are
            // monotonic (correctly rounded), so this is the least `length() - 2r` to the bit.
            best = best.min(nearest_squared.sqrt() - 2.0 * radius);
        }
        best
    }

    /// Fills agent `i`'s perception: the static obstacles through their grid, then the other
    /// agents (disks of the agent radius) as moving obstacles.
    pub(super) fn perceive(&mut self, i: usize) {
        if self.settings.guidance == Guidance::Route {
            let radius = self.perception_settings.agent_radius;
            if !self.agents[i]
                .route
                .is_in_sight(self.agents[i].position, &self.obstacles, radius)
            {
                // Pushed off the route (avoiding, or by other agents): a new one from here.
                self.plan_route(i);
            }
        }
        let radius = self.perception_settings.agent_radius;
        let field = self.field(i);
        // The pure-RL baseline's state holds the goal itself, as in the paper: no guidance.
        let guidance = if self.chooser.is_pure_rl() {
            Guidance::Direct
        } else {
            self.settings.guidance
        };
        let viewer = {
            let a = &mut self.agents[i];
            let aim = match guidance {
                Guidance::Route => a.route.target(a.position, a.goal, &self.obstacles, radius),
                Guidance::Field => field
                    .as_deref()
                    .and_then(|f| {
                        super::field_aim::field_aim(
                            f,
                            a.position,
                            &self.obstacles,
                            radius,
                            &mut self.path_buffer,
                        )
                    })
                    .unwrap_or(a.goal),
                Guidance::Direct => a.goal,
            };
            a.aim = aim;
            Viewer {
                position: a.position,
                heading_deg: a.heading.to_degrees(),
                goal: aim,
                skip: None,
            }
        };
        let mut settings = self.perception_settings;
        settings.agent_radius += self.settings.planning_margin_m;
        let mut perception = std::mem::take(&mut self.agents[i].perception);
        perceive_into(
            &viewer,
            &self.obstacles,
            Some(&self.grid),
            &settings,
            &mut perception,
        );
        let planner_sees_agents = !self.avoids_reciprocally() || self.settings.avoidance.planner_sees_agents;
        if self.agents.len() > 1 && planner_sees_agents {
            let radius = settings.agent_radius;
            let reach = agent_reach(settings.sensing_range);
            let crowd = &self.crowd_view;
            let base = self.obstacles.len();
            self.agent_grid.for_each_near(viewer.position, reach, |j| {
                let (other, reached) = crowd[j];
                if j == i || reached {
                    return;
                }
                let to = other - viewer.position;
                let centre_distance = to.length();
                if centre_distance > reach + radius || centre_distance <= 1e-9 {
                    return;
                }
                let point = viewer.position + to * ((centre_distance - radius) / centre_distance);
                let distance = centre_distance - radius;
                let sighting = Sighting {
                    index: base + j,
                    point,
                    distance,
                    clearance: distance - radius,
                    bearing_deg: crate::geometry::angles::bearing_deg(
                        viewer.position,
                        viewer.heading_deg,
                        point,
                    ),
                };
                if perception
                    .nearest
                    .is_none_or(|n| sighting.clearance < n.clearance)
                {
                    perception.nearest = Some(sighting);
                }
                if sighting.bearing_deg.abs() <= settings.sector_half_angle_deg
                    && perception
                        .nearest_in_sector
                        .is_none_or(|n| sighting.clearance < n.clearance)
                {
                    perception.nearest_in_sector = Some(sighting);
                }
            });
        }
        self.agents[i].perception = perception;
    }
}
