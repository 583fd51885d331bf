//! Keeping clear: the look-ahead plays the policy's choice forward through its cross-fades
//! and keeps it when the walk stays clear of obstacles and of other agents where they will be;
//! else, or after a while without progress, the neighbour whose clear sequence leads furthest
//! down the field, with relaxed margins before giving up.

use std::sync::Arc;

use glam::DVec2;

use super::agent::Reason;
use super::lookahead::{GroundPose, Lookahead, Margins};
use super::perceive::{predicted_velocity, AGENT_MARGIN_M, AGENT_PREDICTION_S};
use super::plans::{Track, Tracks};
use super::world::World;
use crate::geometry::convex_polygon::nearest_on_segment;
use crate::policy::mdp::TaskState;
use crate::scene::outcome::Outcome;

/// The look-ahead aims to bring the root this far inside the goal radius (the cross-fade
/// bends the real path by a few centimetres).
const GOAL_APPROACH_FRACTION: f64 = 0.8;
/// The lesser margins the look-ahead asks, in turn, when no neighbour keeps the full ones: a
/// way out a few centimetres closer to an obstacle beats walking into it, m.
const RELAXED_MARGINS_M: [f64; 2] = [0.05, 0.0];
/// How much faster than the command (or than it walks now) an agent among others may take a
/// way out, m/s.
const CROWD_SPEED_ALLOWANCE_MPS: f64 = 0.3;
/// How far ahead of a sequence's end pose its progress is read from the field, m.
const PROGRESS_NOSE_M: f64 = 0.3;

/// Room for the spacing of a track's points in that gathering, m.
const PLAN_GATHER_SLACK_M: f64 = 0.3;

/// The other agents a look-ahead could meet: walking on at a velocity (position, velocity), or
/// along their committed plans (`sim/plans.rs`, with [`super::plans::PlanSettings::enabled`]).
#[derive(Debug, Default)]
struct Others {
    velocity: Vec<(DVec2, DVec2)>,
    tracks: Tracks,
}

impl Others {
    fn is_empty(&self) -> bool {
        self.velocity.is_empty() && self.tracks.is_empty()
    }
}

impl World {
    /// The policy's choice `preferred` among the neighbours of `ended` if the look-ahead finds
    /// that it keeps agent `i` clear. Else, or when the agent has made no progress for
    /// [`SimSettings::progress_after_s`], the neighbour whose clear sequence ends nearest the
    /// goal along its navigation field (without a field: the clear neighbour nearest the
    /// command, `state`), asking less clearance ([`RELAXED_MARGINS_M`]) before giving up;
    /// else, with every way blocked, the one whose own step keeps the most clearance.
    /// Says which rule settled it ([`Reason`]: `Policy` when `preferred` was kept as clear,
    /// `Arrival`, `Progress` or `Safety`); the reason only labels the choice, it never
    /// changes it.
    pub(super) fn keep_clear(
        &mut self,
        i: usize,
        ended: usize,
        preferred: usize,
        state: TaskState,
    ) -> (usize, Reason) {
        let mut near = std::mem::take(&mut self.near_buffer);
        // Decided at the end of the step's play (at an agent's first step, before it).
        let now_s = if self.deciding_at_start {
            self.time
        } else {
            self.time + self.settings.dt
        };
        let others = self.surroundings(i, &mut near, now_s);
        let choice = self.keep_clear_among(i, ended, preferred, state, &near, &others);
        self.near_buffer = near;
        choice
    }

    /// Whether agent `i`'s start interval, played from where it stands, keeps clear as
    /// [`Self::keep_clear`] asks of a choice. The first interval is no one's choice: without
    /// this check a character whose start walks two metres (a start out of an idle, at a tall
    /// robot's pace) walked into an obstacle beside its start before its first decision.
    pub(super) fn start_keeps_clear(&mut self, i: usize) -> bool {
        let start = self.character.start_interval();
        self.keeps_clear_from_rest(i, start)
    }

    /// The first of the character's standing intervals
    /// ([`crate::sim::character::Character::standing_starts`]) that keeps agent `i` clear,
    /// played from where it stands, if any: where the start decision finds no walk out that
    /// keeps clear, the character stands (and turns on the spot, or starts, at the next
    /// decision). RobotExpressive, whose walks cover 1.5-3 m per interval, walked into what
    /// stood beside its start within 1.5 s in 4 of 60 cluttered layouts (1 with this).
    pub(super) fn standing_start(&mut self, i: usize) -> Option<usize> {
        let character = Arc::clone(&self.character);
        character
            .standing_starts()
            .iter()
            .copied()
            .find(|&s| self.keeps_clear_from_rest(i, s))
    }

    /// Whether `interval`, played from agent `i`'s pose as nothing before it (the start), keeps
    /// clear as [`Self::keep_clear`] asks of a choice.
    pub(super) fn keeps_clear_from_rest(&mut self, i: usize, interval: usize) -> bool {
        let mut near = std::mem::take(&mut self.near_buffer);
        // Only at an agent's first step, before it plays.
        let others = self.surroundings(i, &mut near, self.time);
        let character = Arc::clone(&self.character);
        let from = self.agents[i].ground_pose();
        let clear = {
            let clearance = self.clearance_among(&near, &others);
            let margin = self
                .settings
                .lookahead_margins
                .at_most((clearance(from.position, 0.0) - 0.01).max(0.0));
            let open = near.is_empty() && others.is_empty();
            open || character.lookahead().keeps_clear(
                Lookahead::FROM_REST,
                interval,
                from,
                0.0,
                self.settings.lookahead_depth,
                margin,
                &clearance,
            )
        };
        self.near_buffer = near;
        clear
    }

    /// The obstacles (into `near`) and the other agents (position and velocity, returned) that
    /// a look-ahead sequence of agent `i` could touch.
    fn surroundings(&self, i: usize, near: &mut Vec<usize>, now_s: f64) -> Others {
        let character = &*self.character;
        let look = character.lookahead();
        let settings = self.settings;
        let radius = self.perception_settings.agent_radius;
        let from = self.agents[i].position;
        let reach = look.reach_m(settings.lookahead_depth) + settings.lookahead_margins.moving_m;
        // Everything the sequences could touch, gathered once: a few obstacles and agents
        // (those that can walk into reach within the prediction, below).
        self.grid.query_circle(from, reach + radius, near);
        let mut others = Others::default();
        if self.sees_plans() {
            self.plan_tracks(i, reach, now_s, &mut others.tracks);
        } else if self.agents.len() > 1 {
            let agents = &self.agents;
            let db = &character.db;
            // Within reach of the sequences, with room for the agent's own size and margin: an
            // agent whose predicted track never comes that near cannot touch them.
            let touch = reach + 2.0 * radius + AGENT_MARGIN_M;
            let gather = touch + look.top_speed_mps() * AGENT_PREDICTION_S;
            self.agent_grid.for_each_near(from, gather, |j| {
                let other = &agents[j];
                if j == i || other.outcome == Some(Outcome::Reached) {
                    return;
                }
                let velocity = predicted_velocity(other, db);
                let track_end = other.position + velocity * AGENT_PREDICTION_S;
                if (nearest_on_segment(other.position, track_end, from) - from).length() <= touch {
                    others.velocity.push((other.position, velocity));
                }
            });
        }
        others
    }

    /// The other agents whose committed plans (`sim/plans.rs`) come within `reach` (plus room
    /// for both disks and the margin) of agent `i`, as tracks from `now_s` (simulated time).
    fn plan_tracks(&self, i: usize, reach: f64, now_s: f64, out: &mut Tracks) {
        let character = &*self.character;
        let look = character.lookahead();
        let plans = self.settings.plans;
        let radius = self.perception_settings.agent_radius;
        let from = self.agents[i].position;
        let touch = reach + 2.0 * radius + AGENT_MARGIN_M.max(plans.committed_margin_m);
        // A committed path stays within a step's reach of where it started, which is within a
        // step's reach of where the agent is; beyond it, the walk on ends at the horizon.
        let step = look.step_reach_m();
        let walk_on = look.top_speed_mps() * plans.horizon_s.max(0.0);
        let gather = touch + 2.0 * step + walk_on + PLAN_GATHER_SLACK_M;
        let agents = &self.agents;
        let db = &character.db;
        self.agent_grid.for_each_near(from, gather, |j| {
            let other = &agents[j];
            if j == i || other.outcome == Some(Outcome::Reached) {
                return;
            }
            if other.outcome.is_none() {
                // Too far for its plan to come within touch: skipped before its path is built.
                let speed = db.intervals.get(other.plan.interval).map_or(0.0, |it| it.speed);
                let bound = touch + step + speed * plans.horizon_s.max(0.0) + PLAN_GATHER_SLACK_M;
                if other.plan.from.position.distance_squared(from) > bound * bound {
                    return;
                }
            }
            let first = out.points.len();
            let track = if other.outcome.is_some() {
                out.points.push((0.0, other.position));
                Track {
                    first,
                    end: first + 1,
                    after: DVec2::ZERO,
                    stop_s: 0.0,
                    centre: other.position,
                    radius: 0.0,
                }
            } else {
                let plan = other.plan;
                match look.committed_path(plan.previous, plan.interval, plan.from, &mut out.points) {
                    Some((end, resting)) => {
                        let offset = plan.start_s - now_s;
                        for p in &mut out.points[first..] {
                            p.0 += offset;
                        }
                        let speed = if resting {
                            0.0
                        } else {
                            db.intervals.get(plan.interval).map_or(0.0, |it| it.speed)
                        };
                        let (sin, cos) = libm::sincos(end.heading);
                        let end_s = out.points[out.points.len() - 1].0;
                        out.bound(Track {
                            first,
                            end: out.points.len(),
                            after: DVec2::new(cos, sin) * speed,
                            stop_s: end_s.max(plans.horizon_s),
                            centre: DVec2::ZERO,
                            radius: 0.0,
                        })
                    }
                    None => {
                        out.points.push((0.0, other.position));
                        out.bound(Track {
                            first,
                            end: first + 1,
                            after: predicted_velocity(other, db),
                            stop_s: AGENT_PREDICTION_S,
                            centre: DVec2::ZERO,
                            radius: 0.0,
                        })
                    }
                }
            };
            if out.nearest_distance(&track, from) <= touch + PLAN_GATHER_SLACK_M {
                out.tracks.push(track);
            } else {
                out.points.truncate(first);
            }
        });
        // Nearest first: the clearance's least distance falls soonest and the tracks farther
        // off are passed over by their bounding circles (the least is the same in any order).
        let key = |t: &Track| (t.centre - from).length() - t.radius;
        crate::geometry::sort::sort_by(&mut out.tracks, |a, b| {
            key(a).total_cmp(&key(b)).then(a.first.cmp(&b.first))
        });
    }

    /// The clearance of an agent's disk at `p`, `t` s from now, from the obstacles `near` and
    /// the agents `others`.
    fn clearance_among<'a>(
        &'a self,
        near: &'a [usize],
        others: &'a Others,
    ) -> impl Fn(DVec2, f64) -> f64 + 'a {
        let obstacles = &self.obstacles;
        let radius = self.perception_settings.agent_radius;
        let committed_margin = self.settings.plans.committed_margin_m;
        // Other agents where they will be `t` s from now if they keep walking as they walk
        // now (at most [`AGENT_PREDICTION_S`] ahead): two agents walking into each other's
        // path then both see it coming, where agents seen standing still walked into each
        // other (docs/walk.md, section 8).
        move |p: DVec2, t: f64| {
            let mut best = f64::INFINITY;
            for &k in near.iter() {
                best = best.min(obstacles[k].signed_distance(p) - radius);
            }
            let ahead = t.min(AGENT_PREDICTION_S);
            // The least squared distance, then one square root: the same value to the bit
            // (sqrt and the subtraction are monotonic), without a root per agent per sample.
            let mut nearest_squared = f64::INFINITY;
            for (o, v) in &others.velocity {
                let d = (*o + *v * ahead - p).length_squared();
                nearest_squared = if d < nearest_squared { d } else { nearest_squared };
            }
            best = best.min(nearest_squared.sqrt() - 2.0 * radius - AGENT_MARGIN_M);
            for track in &others.tracks.tracks {
                // Nowhere on the track is nearer than its bounding circle allows.
                let far = best + 2.0 * radius + committed_margin.max(AGENT_MARGIN_M) + track.radius;
                if far > 0.0 && (track.centre - p).length_squared() >= far * far {
                    continue;
                }
                let (q, committed) = others.tracks.at(track, t);
                let margin = if committed {
                    committed_margin
                } else {
                    AGENT_MARGIN_M
                };
                // A root only where it could beat the best so far.
                let d2 = (q - p).length_squared();
                let beat = best + 2.0 * radius + margin;
                if beat > 0.0 && d2 >= beat * beat {
                    continue;
                }
                best = best.min(d2.sqrt() - 2.0 * radius - margin);
            }
            best
        }
    }

    /// [`Self::keep_clear`] among the obstacles `near` and the agents `others`.
    fn keep_clear_among(
        &self,
        i: usize,
        ended: usize,
        preferred: usize,
        state: TaskState,
        near: &[usize],
        others: &Others,
    ) -> (usize, Reason) {
        let character = Arc::clone(&self.character);
        let look = character.lookahead();
        let settings = self.settings;
        let depth = settings.lookahead_depth;
        let agent = &self.agents[i];
        let from = agent.ground_pose();
        // What the sequences' first paths cross-fade out of: `ended`, or nothing at the start.
        let after = if self.deciding_at_start {
            Lookahead::FROM_REST
        } else {
            ended
        };
        let reach = look.reach_m(depth) + settings.lookahead_margins.moving_m;
        let clearance = self.clearance_among(near, others);
        // Already closer than the margin (the cross-fade bends the path a little): ask only
        // that it gets no closer, else every way out looks blocked.
        let margin = settings
            .lookahead_margins
            .at_most((clearance(from.position, 0.0) - 0.01).max(0.0));
        let keeps = |id: usize, margin: Margins| {
            look.keeps_clear(
                after,
                character.continuation(id),
                from,
                0.0,
                depth,
                margin,
                &clearance,
            )
        };
        // The goal within a few steps: the way that reaches it soonest (the policy's if it is
        // among the soonest). Without this a character circles a goal it passes within a
        // metre of, its slow turns being too wide and a stop not among their neighbours.
        let goal = agent.goal;
        let goal_radius = settings.goal_radius_m * GOAL_APPROACH_FRACTION;
        let arrival = if from.position.distance(goal) <= reach + goal_radius {
            let soonest = |id: usize| {
                look.intervals_to_reach(
                    after,
                    character.continuation(id),
                    from,
                    0.0,
                    depth,
                    super::lookahead::GoalDisk {
                        center: goal,
                        radius: goal_radius,
                    },
                    margin,
                    &clearance,
                )
            };
            let preferred_arrival = soonest(preferred);
            let best = character.db.intervals[ended]
                .neighbors
                .iter()
                .filter(|n| character.can_return(character.continuation(n.id)))
                .filter_map(|n| soonest(n.id).map(|t| (t, n.id)))
                .min_by_key(|&(t, _)| t);
            match (preferred_arrival, best) {
                (Some(p), Some((b, _))) if p <= b => Some(preferred),
                (_, Some((_, id))) => Some(id),
                _ => None,
            }
        } else {
            None
        };
        let field = self.agents[i].field.clone();
        let dithering =
            field.is_some() && self.time - self.agents[i].last_progress_time > settings.progress_after_s;
        let open = near.is_empty() && others.is_empty();
        // Without the safety check (an ablation) the policy's choice is kept whenever it
        // is not dithering, clear or not.
        let check = settings.safety_override;
        let (choice, reason) = if let Some(id) = arrival {
            (id, Reason::Arrival)
        } else if !dithering && (open || !check || keeps(preferred, margin)) {
            (preferred, Reason::Policy)
        } else {
            let reason = if dithering {
                Reason::Progress
            } else {
                Reason::Safety
            };
            let db = &character.db;
            // The neighbours that keep the way back open, the policy's choice first, then
            // nearest the command. (Not by the policy's Q-values: near its best action they
            // rank the others poorly, turning on the spot to the left, then to the right, for
            // ever. The task error after the step says which follows the command best.)
            let scales = character.policy.task_scales();
            let error = |id: usize| {
                let next = &db.intervals[character.continuation(id)];
                state.after(&db.intervals[ended], next).task_error(scales)
            };
            // Among other agents, no way out faster than the command asks (or than the agent
            // walks now): their places are a guess beyond their next foot plant, and the way
            // that led furthest down the field was a sprint into the middle of a crowd.
            let speed_cap = (!others.is_empty() && self.avoids_reciprocally()).then(|| {
                self.agents[i].command.speed_mps.max(db.intervals[ended].speed) + CROWD_SPEED_ALLOWANCE_MPS
            });
            let mut candidates: Vec<(usize, usize)> = db.intervals[ended]
                .neighbors
                .iter()
                .enumerate()
                .filter(|(_, n)| n.id != preferred && character.can_return(character.continuation(n.id)))
                .filter(|(_, n)| {
                    speed_cap.is_none_or(|cap| db.intervals[character.continuation(n.id)].speed <= cap)
                })
                .map(|(k, n)| (k, n.id))
                .collect();
            // The database's nearest-first order breaks ties.
            crate::geometry::sort::sort_by(&mut candidates, |a, b| {
                error(a.1).total_cmp(&error(b.1)).then(a.0.cmp(&b.0))
            });
            let candidates: Vec<usize> = std::iter::once(preferred)
                .chain(candidates.into_iter().map(|(_, id)| id))
                .collect();
            let choose = |margin: Margins| -> Option<usize> {
                match &field {
                    // Progress: where each clear sequence ends, scored by the field's walking
                    // distance from a point just ahead of the end pose, so that of two ends
                    // side by side the one facing the way on is better (a turn on the spot
                    // towards the way out is progress; a creep towards a wall is not).
                    Some(f) => {
                        let ahead = |p: GroundPose| {
                            let (sin, cos) = libm::sincos(p.heading);
                            f.walking_distance(p.position + DVec2::new(cos, sin) * PROGRESS_NOSE_M)
                        };
                        candidates
                            .iter()
                            .filter_map(|&id| {
                                look.best_end(
                                    after,
                                    character.continuation(id),
                                    from,
                                    0.0,
                                    if dithering {
                                        settings.progress_depth.max(depth)
                                    } else {
                                        depth
                                    },
                                    margin,
                                    &clearance,
                                    &ahead,
                                )
                                .map(|s| (s, id))
                            })
                            .fold(None, |best: Option<(f64, usize)>, c| match best {
                                Some(b) if b.0 <= c.0 => Some(b),
                                _ => Some(c),
                            })
                            .map(|(_, id)| id)
                    }
                    None => candidates[1..].iter().copied().find(|&id| keeps(id, margin)),
                }
            };
            let choice = std::iter::once(margin)
                .chain(RELAXED_MARGINS_M.iter().map(|&m| margin.at_most(m)))
                .find_map(choose)
                .or_else(|| {
                    // Among committed plans (`sim/plans.rs`): the way that stays clear of
                    // contact the longest (a stand among them), most room first at a tie.
                    let longest = self.sees_plans() && settings.plans.longest_clear && !others.is_empty();
                    longest.then(|| {
                        candidates
                            .iter()
                            .map(|&id| {
                                let (t, least) = look.clear_time(
                                    after,
                                    character.continuation(id),
                                    from,
                                    0.0,
                                    depth,
                                    0.0,
                                    &clearance,
                                );
                                (t, least, id)
                            })
                            .fold((f64::NEG_INFINITY, f64::NEG_INFINITY, preferred), |best, c| {
                                if c.0 > best.0 || (c.0 == best.0 && c.1 > best.1) {
                                    c
                                } else {
                                    best
                                }
                            })
                            .2
                    })
                })
                .unwrap_or_else(|| {
                    candidates
                        .iter()
                        .map(|&id| {
                            (
                                look.walk(after, character.continuation(id), from, 0.0, &clearance)
                                    .0,
                                id,
                            )
                        })
                        .fold((f64::NEG_INFINITY, preferred), |best, c| {
                            if c.0 > best.0 {
                                c
                            } else {
                                best
                            }
                        })
                        .1
                });
            (choice, reason)
        };
        (choice, reason)
    }
}
