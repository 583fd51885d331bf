//! The decision at the end of an interval: what plays next. Every way of choosing goes through
//! [`World::decide`]: the paper's system (the fuzzy planner's command, then the learned policy
//! among the ended interval's K neighbours, then the look-ahead that keeps the walk clear), the
//! same with the policy replaced (the greedy task choice, a seeded random neighbour, a policy
//! being learned in the walk), the pure-RL baseline (its own state and Q-table, no planner) or
//! pure RL given the full walk's help. Every decision but the plain pure-RL baseline's records
//! the chooser's own pick, the interval played and the [`Reason`] they differ; all end in the
//! same bookkeeping ([`World::play_transition`]): the transition's equation (2) cost, the count,
//! the cross-fade into the chosen interval's continuation.

use std::sync::Arc;

use super::agent::{Decision, Reason};
use super::character::Character;
use super::settings::Guidance;
use super::world::World;
use crate::planner::pure_rl::planner::PureRlPlanner;
use crate::policy::lookup::PolicyLookup;
use crate::policy::mdp::TaskState;

/// Who chooses the next interval.
#[derive(Debug, Clone, Default)]
pub enum Chooser {
    /// The paper's fuzzy + RL system: the planner commands a turn and a speed, the policy picks
    /// the neighbour, the look-ahead (when on) checks it.
    #[default]
    FuzzyPolicy,
    /// As `FuzzyPolicy` with the policy replaced by the greedy task choice: the neighbour whose
    /// step leaves the least task error (the MDP's `|e_v|/σ_v + |e_h|/σ_h`) for the command.
    FuzzyGreedy,
    /// As `FuzzyPolicy` with the policy replaced by a neighbour drawn uniformly from the
    /// world's seeded generator (the scene's seed: the same walk every time).
    FuzzyRandom,
    /// The paper's pure-RL baseline: its state grows with the obstacles it sees.
    PureRl(Arc<PureRlPlanner>),
    /// As `FuzzyPolicy` with a policy being learned in the walk (`sim::closed_loop`): its
    /// choice, or with probability `epsilon` a random neighbour; every decision played is
    /// logged for the learner.
    Learning(Arc<Learner>),
    /// The pure-RL baseline given the full walk's help: the field's waypoint as its goal, its
    /// choice through the same dead-end, safety, progress and arrival choices.
    PureRlAssisted(Arc<PureRlPlanner>),
}

/// The policy a closed-loop episode walks with, and its exploration.
#[derive(Debug, Clone)]
pub struct Learner {
    pub policy: PolicyLookup,
    pub epsilon: f64,
}

impl Chooser {
    /// The pure-RL baseline sees no navigation field or route: its state is the paper's, built
    /// from the goal and the obstacles it perceives.
    pub fn is_pure_rl(&self) -> bool {
        matches!(self, Chooser::PureRl(_))
    }
}

/// Which chooser picks among the neighbours in [`World::checked_choice`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pick {
    Policy,
    /// The policy's choice, or with this probability a random neighbour.
    Explore(f64),
    Greedy,
    Random,
    /// Already picked (pure RL): kept as it is.
    Given(usize),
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
                let agent = &mut self.agents[i];
                let next = pure.choose_next(&character.db, current, &agent.perception, &self.obstacles);
                agent.reasons[Reason::Policy.index()] += 1;
                next
            }
            Chooser::PureRlAssisted(pure) => {
                let pure = Arc::clone(pure);
                let agent = &self.agents[i];
                let pick = pure.choose_next(&character.db, current, &agent.perception, &self.obstacles);
                // No fuzzy command: the task state the pick itself meets exactly, so that the
                // overrides rank the other neighbours by how near they come to it.
                let from = &character.db.intervals[current];
                let to = &character.db.intervals[character.continuation(pick)];
                let state = TaskState {
                    speed_error_mps: to.speed - from.speed,
                    heading_error_deg: to.heading_change,
                };
                self.checked_choice(i, current, state, Pick::Given(pick), &character)
            }
            Chooser::FuzzyPolicy | Chooser::FuzzyGreedy | Chooser::FuzzyRandom | Chooser::Learning(_) => {
                let pick = match &self.chooser {
                    Chooser::FuzzyGreedy => Pick::Greedy,
                    Chooser::FuzzyRandom => Pick::Random,
                    Chooser::Learning(l) => Pick::Explore(l.epsilon),
                    _ => Pick::Policy,
                };
                self.command(i, &character);
                self.avoid_agents(i);
                self.keep_right(i);
                let agent = &self.agents[i];
                let state = TaskState::from_command(
                    agent.command.turn_deg,
                    agent.command.speed_mps,
                    &character.db.intervals[current],
                );
                self.checked_choice(i, current, state, pick, &character)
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
        agent.planned_at_s = self.time;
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

    /// With plans on and a keep-right bias (`sim/plans.rs`): agent `i`'s commanded turn given
    /// [`super::plans::PlanSettings::keep_right_deg`] more to the right when another walking
    /// agent is ahead (within [`super::plans::KEEP_RIGHT_RANGE_M`] and
    /// [`super::plans::KEEP_RIGHT_CONE_DEG`] of the heading) and coming nearer: two agents
    /// head-on then both step to their right, and a circle of them turns one way round.
    fn keep_right(&mut self, i: usize) {
        let plans = self.settings.plans;
        if !self.sees_plans() || plans.keep_right_deg == 0.0 {
            return;
        }
        let db = &self.character.db;
        let me = &self.agents[i];
        let (position, facing) = (me.position, me.facing());
        let velocity = super::perceive::predicted_velocity(me, db);
        let cos_cone = libm::cos(super::plans::KEEP_RIGHT_CONE_DEG.to_radians());
        let range = super::plans::KEEP_RIGHT_RANGE_M;
        let agents = &self.agents;
        let mut ahead = false;
        self.agent_grid
            .for_each_near(position, range + self.step_drift_m, |j| {
                let other = &agents[j];
                if ahead || j == i || other.outcome.is_some() {
                    return;
                }
                let to = other.position - position;
                let d = to.length();
                if d > range || d <= 1e-9 || to.dot(facing) < d * cos_cone {
                    return;
                }
                let closing = (super::perceive::predicted_velocity(other, db) - velocity).dot(to);
                ahead = closing < 0.0;
            });
        if ahead {
            self.agents[i].command.turn_deg -= plans.keep_right_deg;
        }
    }

    /// The chooser's pick for the task state `state` (the policy's for the command, the
    /// greedy task choice, a random neighbour, or pure RL's, `Given`), kept out of dead ends of
    /// the motion graph and (with the look-ahead on) checked by [`World::keep_clear`];
    /// recorded as the agent's last decision, with the reason the interval played is not the
    /// pick when it is not.
    fn checked_choice(
        &mut self,
        i: usize,
        current: usize,
        state: TaskState,
        pick: Pick,
        character: &Character,
    ) -> usize {
        let settings = self.settings;
        let db = &character.db;
        let interval = &db.intervals[current];
        let learner = match &self.chooser {
            Chooser::Learning(l) => Some(Arc::clone(l)),
            _ => None,
        };
        let policy = learner.as_ref().map_or(&character.policy, |l| &l.policy);
        let policy_state = policy.nearest_state(current, state);
        let scales = character.policy.task_scales();
        let error = |id: usize| {
            state
                .after(interval, &db.intervals[character.continuation(id)])
                .task_error(scales)
        };
        let fallback = || interval.neighbors.first().map(|n| n.id).unwrap_or(current);
        let policy_choice = match pick {
            Pick::Policy => policy.choose_next(current, state).unwrap_or_else(fallback),
            Pick::Explore(epsilon) => {
                let k = interval.neighbors.len();
                if k > 0 && self.rng.next_f64() < epsilon {
                    interval.neighbors[self.rng.below(k)].id
                } else {
                    policy.choose_next(current, state).unwrap_or_else(fallback)
                }
            }
            // The database's nearest-first order breaks ties.
            Pick::Greedy => interval
                .neighbors
                .iter()
                .map(|n| n.id)
                .fold(None, |best: Option<(f64, usize)>, id| {
                    let e = error(id);
                    match best {
                        Some(b) if b.0 <= e => Some(b),
                        _ => Some((e, id)),
                    }
                })
                .map_or_else(fallback, |(_, id)| id),
            Pick::Random => match interval.neighbors.len() {
                0 => current,
                k => interval.neighbors[self.rng.below(k)].id,
            },
            Pick::Given(id) => id,
        };
        let mut next = policy_choice;
        let mut reason = Reason::Policy;
        // Never into a part of the motion graph with no way back (a sprint with no
        // transition to any walk): the policy's most valuable neighbour that keeps the way
        // open (for the other choosers, the one whose step leaves the least task error).
        if !character.can_return(character.continuation(next)) {
            let q = |k: usize| {
                policy_state
                    .and_then(|s| policy.q_value(s, k))
                    .unwrap_or(f64::NEG_INFINITY)
            };
            let open = interval
                .neighbors
                .iter()
                .enumerate()
                .filter(|(_, n)| character.can_return(character.continuation(n.id)));
            let best = if matches!(pick, Pick::Policy | Pick::Explore(_)) {
                open.max_by(|(a, _), (b, _)| q(*a).total_cmp(&q(*b)))
            } else {
                open.min_by(|(_, a), (_, b)| error(a.id).total_cmp(&error(b.id)))
            };
            if let Some((_, n)) = best {
                next = n.id;
                reason = Reason::DeadEnd;
            }
        }
        if settings.lookahead_depth > 0 {
            let (kept, why) = self.keep_clear(i, current, next, state);
            if kept != next {
                reason = why;
            }
            next = kept;
        }
        if next == policy_choice {
            reason = Reason::Policy;
        }
        let agent = &mut self.agents[i];
        agent.reasons[reason.index()] += 1;
        if learner.is_some() {
            if let Some(action) = interval.neighbors.iter().position(|n| n.id == next) {
                let after = state.after(interval, &db.intervals[character.continuation(next)]);
                agent.close_played();
                agent.played.push((current, state, action, after));
            }
        }
        agent.last_decision = Some(Decision {
            from: current,
            state,
            policy_state,
            policy_choice,
            chosen: next,
            reason,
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
        let playing = character.continuation(next);
        agent.player.start(playing);
        // Decided at the end of the step's play (or, at an agent's first step, before it).
        let start_s = if self.deciding_at_start {
            self.time
        } else {
            self.time + self.settings.dt
        };
        agent.plan = super::plans::Plan {
            start_s,
            from: agent.ground_pose(),
            previous: current,
            interval: playing,
        };
    }
}
