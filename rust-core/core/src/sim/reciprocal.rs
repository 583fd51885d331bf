//! Agents that pass each other: the fuzzy planner's command, made reciprocal with the other
//! agents nearby by ORCA ([`crate::geometry::orca`]) before the animation controller follows it.
//!
//! The planner (the paper's) steers round the obstacles and towards the goal; its command is
//! the velocity the agent would like, `speed` along `heading + turn`. Every other walking agent
//! within reach bounds that velocity by a half-plane, each taking half of the avoidance (an
//! agent that stands, stuck or fallen, is avoided wholly by the other), and the command becomes
//! the permitted velocity nearest the wish: its direction the turn, its length the speed. Agents
//! that reached their goal have left the scene (as they have for perception and contact).
//!
//! ORCA's guarantee is for agents that take the velocities they choose. A character takes a
//! new one only at a foot plant, and only as fast as its clips turn, so the disks are grown by
//! [`AvoidanceSettings::margin_m`] and the look-ahead (`sim/keep_clear.rs`) still checks the
//! intervals played against where the others will be.
//!
//! Symmetry: two disks exactly head-on see each other's cone edge-on, and both take the right
//! leg (RVO2's tie rule, from `det(p, w) <= 0`), so in ORCA alone they pass right side by right
//! side; an exactly symmetric circle swap, though, stops half-way (`geometry::orca`'s tests).
//! So [`AvoidanceSettings::keep_right_deg`] turns the wish of an agent that has another ahead on
//! a collision course a few degrees to its right, and every meeting resolves the same way. (In
//! the walk the look-ahead's first clear choice may make it the left, for both alike.)
//!
//! Off by default: on the crowd scenarios it did not do better than the walk without it
//! (`docs/crowds.md`, "Reciprocal avoidance"): a character cannot take the velocity it is given
//! between foot plants, nor walk slower than its slowest walk without stopping.

use glam::DVec2;

use super::decision::Chooser;
use super::perceive::predicted_velocity;
use super::world::World;
use crate::geometry::orca::{orca_velocity, Neighbour, OrcaAgent};

/// How the command is made reciprocal among agents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvoidanceSettings {
    /// Make the command reciprocal (false: the planner's command as it is, other agents seen
    /// by the planner as obstacles, as before issue #17).
    pub enabled: bool,
    /// The time over which velocities are kept clear, s.
    pub time_horizon_s: f64,
    /// Added to each agent's radius in the velocity obstacles, m: what a character cannot
    /// follow between foot plants.
    pub margin_m: f64,
    /// How far off another agent is taken into account, m.
    pub range_m: f64,
    /// The turn to the right given to a wish that heads for another agent, deg.
    pub keep_right_deg: f64,
    /// Right of way: an agent takes on this much more than half of the avoidance of an
    /// agent listed before it in the scene, and as much less of one listed after (0: ORCA's
    /// even shares).
    pub priority_share: f64,
    /// A reciprocal speed below this fraction of the character's slowest walk is a stop.
    pub stop_fraction: f64,
    /// The fuzzy planner also sees the nearest agent as an obstacle (as before issue #17).
    pub planner_sees_agents: bool,
}

impl Default for AvoidanceSettings {
    fn default() -> Self {
        AvoidanceSettings {
            enabled: false,
            time_horizon_s: 3.0,
            margin_m: 0.15,
            range_m: 6.0,
            keep_right_deg: 10.0,
            planner_sees_agents: false,
            stop_fraction: 0.0,
            priority_share: 0.0,
        }
    }
}

impl World {
    /// Whether the fuzzy planner's commands are made reciprocal here: avoidance on, other
    /// agents, and a chooser that follows the planner's command (the pure-RL baseline, plain or
    /// assisted, has no command). Then, and only then, the planner does not see the other
    /// agents (unless `planner_sees_agents`) and the look-ahead's ways out among them are no
    /// faster than the command.
    pub(super) fn avoids_reciprocally(&self) -> bool {
        self.settings.avoidance.enabled
            && self.agents.len() > 1
            && !matches!(self.chooser, Chooser::PureRl(_) | Chooser::PureRlAssisted(_))
    }

    /// Whether the look-ahead sees the other agents along their committed plans
    /// (`sim/plans.rs`): plans on, other agents, and no reciprocal avoidance (which keeps the
    /// prediction it was measured with, walking on for 1 s).
    pub(super) fn sees_plans(&self) -> bool {
        self.settings.plans.enabled && self.agents.len() > 1 && !self.avoids_reciprocally()
    }

    /// Agent `i`'s command (just planned), made reciprocal with the walking agents within
    /// [`AvoidanceSettings::range_m`]; unchanged when there are none.
    pub(super) fn avoid_agents(&mut self, i: usize) {
        let avoidance = self.settings.avoidance;
        if !self.avoids_reciprocally() {
            return;
        }
        let db = &self.character.db;
        let radius = self.perception_settings.agent_radius + avoidance.margin_m;
        let me = &self.agents[i];
        let heading = me.heading;
        let velocity = predicted_velocity(me, db);
        let mut neighbours = std::mem::take(&mut self.neighbour_buffer);
        neighbours.clear();
        let agents = &self.agents;
        let crowd = &self.crowd_view;
        let position = me.position;
        self.agent_grid
            .for_each_near(position, avoidance.range_m + self.step_drift_m, |j| {
                let (at, reached) = crowd[j];
                if j == i || reached || at.distance_squared(position) > avoidance.range_m * avoidance.range_m
                {
                    return;
                }
                let other = &agents[j];
                neighbours.push(Neighbour {
                    position: other.position,
                    velocity: predicted_velocity(other, db),
                    radius,
                    responsibility: if other.outcome.is_none() {
                        if j < i {
                            0.5 + avoidance.priority_share
                        } else {
                            0.5 - avoidance.priority_share
                        }
                    } else {
                        1.0
                    },
                });
            });
        if neighbours.is_empty() {
            self.neighbour_buffer = neighbours;
            return;
        }
        let command = self.agents[i].command;
        let wish_heading = heading + command.turn_deg.to_radians();
        let (sin, cos) = libm::sincos(wish_heading);
        let speed = command.speed_mps;
        let mut wish = DVec2::new(cos, sin) * speed;
        if avoidance.keep_right_deg != 0.0 && heads_for_another(position, wish, radius, &neighbours) {
            let (s, c) = libm::sincos(-avoidance.keep_right_deg.to_radians());
            wish = DVec2::new(wish.x * c - wish.y * s, wish.x * s + wish.y * c);
        }
        let agent = OrcaAgent {
            position,
            velocity,
            preferred_velocity: wish,
            radius,
            max_speed: speed,
            time_horizon_s: avoidance.time_horizon_s,
            step_s: self.character.db.intervals[self.agents[i].player.current().interval]
                .duration()
                .max(self.settings.dt),
        };
        let mut lines = std::mem::take(&mut self.line_buffer);
        let v = orca_velocity(&agent, &neighbours, &mut lines);
        self.line_buffer = lines;
        self.neighbour_buffer = neighbours;
        // A speed the clips cannot walk: well below the slowest walk, stop (the policy would
        // otherwise round it up to that walk, and the slowing ORCA asked for would be lost).
        let stop_below = self.character.slowest_walk_mps() * avoidance.stop_fraction;
        let a = &mut self.agents[i];
        a.command.speed_mps = if v.length() < stop_below { 0.0 } else { v.length() };
        // Standing still has no direction: the planner's turn stands (a turn on the spot).
        if a.command.speed_mps > 1e-6 {
            a.command.turn_deg =
                crate::geometry::angles::wrap_deg((libm::atan2(v.y, v.x) - heading).to_degrees());
        }
    }
}

/// Whether walking at `wish` from `position` brings the agent's disk into another's within a
/// few seconds (each walking on as it walks now).
fn heads_for_another(position: DVec2, wish: DVec2, radius: f64, neighbours: &[Neighbour]) -> bool {
    const WITHIN_S: f64 = 3.0;
    neighbours.iter().any(|n| {
        let p = n.position - position;
        let v = wish - n.velocity;
        let vv = v.length_squared();
        if vv <= 1e-12 {
            return false;
        }
        // Time of closest approach, within the window ahead.
        let t = (p.dot(v) / vv).clamp(0.0, WITHIN_S);
        (p - v * t).length_squared() < (2.0 * radius) * (2.0 * radius)
    })
}

#[cfg(test)]
mod tests {

    use stride_test::stride_test;

    use super::*;
    use crate::planner::FuzzyPlanner;
    use crate::scene::document::Scene;
    use crate::scene::outcome::Outcome;
    use crate::sim::settings::SimSettings;
    use crate::test_support::{circle_swap, default_character, trajectory_hash};

    fn with_avoidance(enabled: bool) -> SimSettings {
        let mut settings = SimSettings::default();
        settings.avoidance.enabled = enabled;
        settings
    }

    fn world(scene: &str, settings: SimSettings) -> World {
        let scene = Scene::from_json(scene).unwrap();
        World::new(scene, default_character(), &FuzzyPlanner::default(), settings).unwrap()
    }

    fn run(mut w: World) -> World {
        while !w.finished() {
            w.step();
        }
        w
    }

    const HEAD_ON: &str = r#"{"version":1,"agent":{"position":[-3,0],"heading_deg":0},"goal":[8,0],
        "agents":[{"position":[3,0],"heading_deg":180,"goal":[-8,0]}]}"#;

    #[stride_test]
    fn alone_an_agent_walks_as_without_avoidance() {
        let scene = r#"{"version":1,"agent":{"position":[0,0],"heading_deg":0},"goal":[9,3]}"#;
        let on = run(world(scene, with_avoidance(true)));
        let off = run(world(scene, with_avoidance(false)));
        assert_eq!(on.agents()[0].trajectory, off.agents()[0].trajectory);
    }

    #[stride_test]
    fn a_head_on_pair_passes_each_on_the_same_side() {
        let mut w = world(HEAD_ON, with_avoidance(true));
        let mut least = f64::INFINITY;
        let mut sides = [0.0f64; 2];
        while !w.finished() {
            w.step();
            let [a, b] = [&w.agents()[0], &w.agents()[1]];
            let gap = a.position.distance(b.position);
            if gap < least {
                least = gap;
                // Agent 0 faces +x, so its right is -y; agent 1 faces -x, its right +y.
                sides = [a.position.y, b.position.y];
            }
        }
        for a in w.agents() {
            assert_eq!(a.outcome(), Some(Outcome::Reached), "ended at {}", a.position);
        }
        assert!(
            least > 0.6,
            "centres {least} m apart at the closest, disks of 0.3 m"
        );
        // Opposite sides of the line they started on: each passed the other on the same hand
        // (the right in ORCA alone, `geometry::orca`; here the look-ahead's first clear
        // choice can make it the left, for both alike).
        assert!(sides[0] * sides[1] < 0.0, "sides when they passed: {sides:?}");
    }

    #[stride_test]
    fn the_reciprocal_command_differs_from_the_planner_s_when_another_agent_is_in_the_way() {
        // The same first decision with and without avoidance: agent 0 sees agent 1 coming
        // straight at it 6 m ahead, and the reciprocal command turns (right) or slows.
        let decide = |enabled: bool| {
            let mut w = world(HEAD_ON, with_avoidance(enabled));
            while w.agents()[0].planned_at_s().is_nan() {
                w.step();
            }
            w.agents()[0].command()
        };
        let (on, off) = (decide(true), decide(false));
        assert!(
            on.turn_deg < off.turn_deg - 1.0 || on.speed_mps < off.speed_mps - 0.05,
            "with avoidance {on:?}, without {off:?}"
        );
    }

    #[stride_test]
    fn a_crowd_with_avoidance_walks_the_same_natively_and_in_webassembly() {
        // A small circle swap: every agent goes to the opposite point. The hash was taken
        // natively; in Chromium the same walk must give it to the bit.
        let scene = circle_swap(6, 4.0);
        let mut settings = with_avoidance(true);
        settings.time_limit_s = 30.0;
        let w = run(world(&scene, settings));
        let again = run(world(&scene, settings));
        assert_eq!(trajectory_hash(&w), trajectory_hash(&again));
        assert_eq!(format!("{:016x}", trajectory_hash(&w)), "7b661ccaadf18aeb");
    }
}
