//! The decision at the end of an interval: what plays next. Every way of choosing goes through
//! [`World::decide`]: the paper's system (the fuzzy planner's command, then the learned policy
//! among the ended interval's K neighbours, then the look-ahead that keeps the walk clear) or
//! the pure-RL baseline (its own state and Q-table, no planner). Both end in the same
//! bookkeeping ([`World::play_transition`]): the transition's equation (2) cost, the count, the
//! cross-fade into the chosen interval's continuation.

use std::sync::Arc;

use super::agent::Decision;
use super::character::Character;
use super::settings::Guidance;
use super::world::World;
use crate::planner::pure_rl::planner::PureRlPlanner;
use crate::policy::mdp::TaskState;

/// Who chooses the next interval.
#[derive(Debug, Clone, Default)]
pub enum Chooser {
    /// The paper's fuzzy + RL system: the planner commands a turn and a speed, the policy picks
    /// the neighbour, the look-ahead (when on) checks it.
    #[default]
    FuzzyPolicy,
    /// The paper's pure-RL baseline: its state grows with the obstacles it sees.
    PureRl(Arc<PureRlPlanner>),
}

impl Chooser {
    /// The pure-RL baseline sees no navigation field or route: its state is the paper's, built
    /// from the goal and the obstacles it perceives.
    pub fn is_pure_rl(&self) -> bool {
        matches!(self, Chooser::PureRl(_))
    }
}

impl World {
    /// Agent `i`'s interval has ended: perceive, choose what plays next and start it.
    pub(super) fn decide(&mut self, i: usize) {
        // Cloned only here (an atomic count, twice per agent-step if done every step): the
        // decision calls `&mut self` methods while it reads the character.
        let character = Arc::clone(&self.character);
        self.perceive(i);
        let current = self.agents[i].player.current().interval;
        let next = match &self.chooser {
            Chooser::PureRl(pure) => {
                let agent = &self.agents[i];
                pure.choose_next(&character.db, current, &agent.perception, &self.obstacles)
            }
            Chooser::FuzzyPolicy => {
                self.command(i, &character);
                self.fuzzy_policy_choice(i, current, &character)
            }
        };
        self.play_transition(i, current, next, &character);
    }

    /// The fuzzy planner's command for agent `i`, limited to the speeds the character can turn
    /// and stop at: the paper's planner, plus slowing to arrive and, with field or route
    /// guidance (whose goal angle is to a point on the way), to turn onto the goal itself.
    fn command(&mut self, i: usize, character: &Character) {
        let guidance = self.settings.guidance;
        let agent = &mut self.agents[i];
        agent.command = agent.planner.plan(&agent.perception);
        agent.command.speed_mps = super::speed_limits::reachable_speed(
            agent.command.speed_mps,
            agent.perception.goal_distance,
            agent.perception.goal_angle_deg,
            character.max_turn_rate(),
        );
        let to_goal = agent.goal - agent.position;
        let goal_bearing =
            crate::geometry::angles::bearing_deg(agent.position, agent.heading.to_degrees(), agent.goal);
        agent.command.speed_mps =
            super::speed_limits::arrival_speed(agent.command.speed_mps, to_goal.length());
        if guidance != Guidance::Direct {
            agent.command.speed_mps = super::speed_limits::reachable_speed(
                agent.command.speed_mps,
                to_goal.length(),
                goal_bearing,
                character.max_turn_rate(),
            );
        }
    }

    /// The policy's choice for the command in the task state it makes, kept out of dead ends of
    /// the motion graph and (with the look-ahead on) checked by [`World::keep_clear`]; recorded
    /// as the agent's last decision.
    fn fuzzy_policy_choice(&mut self, i: usize, current: usize, character: &Character) -> usize {
        let settings = self.settings;
        let db = &character.db;
        let agent = &self.agents[i];
        let interval = &db.intervals[current];
        let state = TaskState::from_command(agent.command.turn_deg, agent.command.speed_mps, interval);
        let policy_state = character.policy.nearest_state(current, state);
        let mut next = character
            .policy
            .choose_next(current, state)
            .or_else(|| interval.neighbors.first().map(|n| n.id))
            .unwrap_or(current);
        // Never into a part of the motion graph with no way back (a sprint with no
        // transition to any walk): the most valuable neighbour that keeps the way open.
        if !character.can_return(character.continuation(next)) {
            let q = |k: usize| {
                policy_state
                    .and_then(|s| character.policy.q_value(s, k))
                    .unwrap_or(f64::NEG_INFINITY)
            };
            if let Some((_, n)) = interval
                .neighbors
                .iter()
                .enumerate()
                .filter(|(_, n)| character.can_return(character.continuation(n.id)))
                .max_by(|(a, _), (b, _)| q(*a).total_cmp(&q(*b)))
            {
                next = n.id;
            }
        }
        if settings.lookahead_depth > 0 {
            next = self.keep_clear(i, current, next, state);
        }
        let agent = &mut self.agents[i];
        agent.last_decision = Some(Decision {
            from: current,
            state,
            policy_state,
            chosen: next,
        });
        if settings.trajectory_every > 0 {
            let n = &db.intervals[next];
            agent.decisions.push([
                self.time,
                agent.position.x,
                agent.position.y,
                agent.heading.to_degrees(),
                agent.command.turn_deg,
                agent.command.speed_mps,
                next as f64,
                n.speed,
                n.turn_rate,
            ]);
        }
        next
    }

    /// Every chooser's bookkeeping: the transition `current -> next`'s cost (when `next` is
    /// one of its neighbours), the count, and the cross-fade into what `next` continues with.
    fn play_transition(&mut self, i: usize, current: usize, next: usize, character: &Character) {
        let agent = &mut self.agents[i];
        if let Some(n) = character.db.intervals[current]
            .neighbors
            .iter()
            .find(|n| n.id == next)
        {
            agent.metrics.transition_cost_sum += n.cost;
        }
        agent.metrics.transitions += 1;
        agent.player.start(character.continuation(next));
    }
}
