//! The run report of one agent, as the CLI and the page read it: outcome, time, distances,
//! clearance, foot-skate, transitions, and the planner's and the controller's last decision.

use super::world::World;
use crate::io::json_writer::JsonWriter;
use crate::scene::outcome::Outcome;
use crate::sim::world::Agent;

impl World {
    /// Agent `i`'s measurements and what its planner and animation controller last did, as a
    /// JSON object (the page's metrics, planner and controller panels read it each frame).
    pub fn report(&self, i: usize) -> Option<String> {
        let a = self.agents.get(i)?;
        let m = &a.metrics;
        let mut w = JsonWriter::compact();
        w.begin_object();
        w.field("outcome", &a.outcome.map(Outcome::as_str));
        w.field("time_s", &self.time);
        w.field("path_length_m", &m.path_length_m);
        w.field("collisions", &m.collisions);
        w.field(
            "min_clearance_m",
            &m.min_clearance_m.is_finite().then_some(m.min_clearance_m),
        );
        w.field("transitions", &m.transitions);
        w.field("transition_cost", &m.mean_transition_cost());
        w.field("foot_skate_mm_per_frame", &m.foot_skate_mm_per_frame());
        w.key("command");
        w.begin_object();
        w.field("turn_deg", &a.command.turn_deg);
        w.field("speed_mps", &a.command.speed_mps);
        w.end_object();
        w.key("planner");
        self.write_planner_report(a, &mut w);
        w.key("playing");
        w.begin_object();
        let playing = a.player.current();
        w.field("interval", &playing.interval);
        w.field("time_s", &playing.time);
        w.field("fading", &a.player.fading().map(|f| f.interval));
        w.field("weight", &a.player.current_weight());
        w.end_object();
        w.key("decision");
        self.write_decision_report(a, &mut w);
        w.end_object();
        Some(w.finish())
    }

    /// The planner's inputs and layers at the agent's last decision.
    pub(super) fn write_planner_report(&self, a: &Agent, w: &mut JsonWriter) {
        let trace = a.planner.trace();
        let engine = a.planner.engine();
        w.begin_object();
        w.key("inputs");
        w.begin_array();
        for k in 0..engine.input_count() {
            w.f64(engine.input_value(k));
        }
        w.end_array();
        w.field("goal_angle_deg", &trace.goal_angle_deg);
        w.field("obstacle_distance_m", &trace.obstacle_distance);
        w.field("obstacle_bearing_deg", &trace.obstacle_bearing_deg);
        w.field("goal_turn_deg", &trace.goal_turn_deg);
        w.field("avoid_turn_deg", &trace.avoid_turn_deg);
        w.field("mask", &trace.mask.is_finite().then_some(trace.mask));
        w.field("aim", &[a.aim.x, a.aim.y]);
        w.field("wall_following", &trace.wall_following);
        w.end_object();
    }

    /// The animation controller's last choice: the interval it left, its K neighbours with
    /// their weights (eq. 3) and Q-values, the one the chooser picked, the one played and the
    /// reason they differ; `null` before the first.
    pub(super) fn write_decision_report(&self, a: &Agent, w: &mut JsonWriter) {
        let Some(d) = a.last_decision else {
            w.null();
            return;
        };
        w.begin_object();
        w.field("from", &d.from);
        // What the chooser picked, what was played and why they differ (`policy` when the
        // pick is played).
        w.field("policy_choice", &d.policy_choice);
        w.field("chosen", &d.chosen);
        w.field("reason", &d.reason.name());
        w.field("speed_error_mps", &d.state.speed_error_mps);
        w.field("heading_error_deg", &d.state.heading_error_deg);
        w.key("neighbors");
        w.begin_array();
        for (k, n) in self.character.db.intervals[d.from].neighbors.iter().enumerate() {
            w.begin_object();
            w.field("id", &n.id);
            w.field("cost", &n.cost);
            w.field("weight", &n.weight);
            w.field(
                "q",
                &d.policy_state.and_then(|s| self.character.policy.q_value(s, k)),
            );
            w.end_object();
        }
        w.end_array();
        w.end_object();
    }
}
