//! Foot-skate of a walking agent, measured every step on the pose that is drawn: how far each
//! planted foot moved since the step before (the sum and count go to [`AgentMetrics`]).
//!
//! A foot's position is needed only at the steps where it is planted and at the step before
//! each of those, and forward kinematics of the legs is most of the measurement's cost. So a
//! step poses a leg only while its foot is planted, and keeps what the step was (the player's
//! state, where the agent stood and faced): when a foot lands, its position at the step before
//! is posed then from that record. Posing a record gives the very bits posing at the time
//! would have (the pose is a function of the player's state alone), so the sums are those of
//! posing both legs every step.
//!
//! With foot locking on (`sim/foot_lock.rs`) the lock measures the feet it turns itself; this
//! measures a rig whose legs the lock cannot all turn, given the ground positions of the feet
//! the lock did turn (as the drawn pose has them) for the steps it turned them, and the
//! animation's everywhere else (where the lock draws the foot as animated).

use glam::DVec2;

use super::animation_player::AnimationPlayer;
use super::character::Character;
use crate::scene::outcome::AgentMetrics;

/// One step as the feet were then: enough to pose them afterwards.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Moment {
    player: AnimationPlayer,
    position: DVec2,
    /// Sine and cosine of the heading (radians from +x, positive = left).
    heading_sincos: (f64, f64),
}

impl Moment {
    /// Ground positions of the feet asked for in `sides` (`[left, right]`).
    fn feet(&self, character: &Character, sides: [bool; 2]) -> [Option<DVec2>; 2] {
        if !sides[0] && !sides[1] {
            return [None; 2];
        }
        let sample = self.player.sample(&character.db, &character.tracks);
        let hips = sample.hips();
        let (sin, cos) = self.heading_sincos;
        let (forward, left) = (DVec2::new(cos, sin), DVec2::new(-sin, cos));
        [0, 1].map(|side| {
            sides[side].then(|| {
                let f = character.foot_in_root_frame(hips, &sample, side);
                self.position + forward * f64::from(f.z) + left * f64::from(f.x)
            })
        })
    }
}

/// The foot-skate measurement's memory of the previous step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FootSkate {
    /// The previous measured step (none before the first, and after a restart).
    previous: Option<Moment>,
    /// The feet posed at the previous step (those that were planted or drawn by the lock).
    previous_feet: [Option<DVec2>; 2],
}

impl FootSkate {
    /// Measures the step just taken: the agent stands at `position` facing the heading whose
    /// sine and cosine are `heading_sincos`, with `player` in its new state; `drawn` are the
    /// ground positions of the feet the foot lock turned this step (`None`: drawn as animated).
    /// Adds the slide of every foot planted now to `metrics` (left, then right); nothing at the
    /// first step.
    pub fn step(
        &mut self,
        character: &Character,
        player: &AnimationPlayer,
        position: DVec2,
        heading_sincos: (f64, f64),
        drawn: [Option<DVec2>; 2],
        metrics: &mut AgentMetrics,
    ) {
        let now = Moment {
            player: *player,
            position,
            heading_sincos,
        };
        let mut feet_now = drawn;
        if let Some(previous) = &self.previous {
            let planted = player.contacts(&character.db, &character.tracks);
            let landed = [0, 1].map(|side| planted[side] && self.previous_feet[side].is_none());
            let landed_from = previous.feet(character, landed);
            let animated = now.feet(
                character,
                [0, 1].map(|side| planted[side] && drawn[side].is_none()),
            );
            for side in 0..2 {
                feet_now[side] = drawn[side].or(animated[side]);
            }
            for side in 0..2 {
                if !planted[side] {
                    continue;
                }
                if let (Some(after), Some(before)) =
                    (feet_now[side], self.previous_feet[side].or(landed_from[side]))
                {
                    metrics.skate_sum_m += (after - before).length();
                    metrics.skate_samples += 1;
                }
            }
        }
        self.previous = Some(now);
        self.previous_feet = feet_now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_character;
    use stride_test::stride_test;

    #[stride_test]
    fn posing_only_planted_legs_sums_the_slides_of_posing_both_every_step() {
        // A walk through the motion graph (each interval followed by the continuation of one
        // of its neighbours, in turn), measured lazily and, as a reference, by posing the
        // whole skeleton at every step and keeping both feet.
        let character = default_character();
        let (db, tracks) = (&character.db, &character.tracks);
        let dt = 1.0 / 60.0;
        let mut player = AnimationPlayer::new(character.start_interval(), db.transition_time);
        let (mut position, mut heading) = (DVec2::new(1.0, -2.0), 0.3_f64);
        let mut lazy = FootSkate::default();
        let mut metrics = AgentMetrics::new();
        let (mut reference_sum, mut reference_samples) = (0.0_f64, 0_u64);
        let mut reference_previous: Option<[DVec2; 2]> = None;
        let mut rotations = vec![glam::Quat::IDENTITY; character.joint_count()];
        let (mut decisions, mut landings) = (0_usize, 0_usize);
        let mut was_planted = [false; 2];
        for _ in 0..1500 {
            let played = player.step(db, tracks, dt);
            let (sin, cos) = libm::sincos(heading);
            position += DVec2::new(cos, sin) * played.root.forward + DVec2::new(-sin, cos) * played.root.left;
            heading += played.root.yaw;
            if played.interval_ended {
                let neighbors = &db.intervals[player.current().interval].neighbors;
                let next = neighbors
                    .get(decisions % neighbors.len().max(1))
                    .map_or(0, |n| n.id);
                player.start(character.continuation(next));
                decisions += 1;
            }
            lazy.step(
                &character,
                &player,
                position,
                libm::sincos(heading),
                [None; 2],
                &mut metrics,
            );

            let offset = player.pose(db, tracks, &mut rotations);
            let (sin, cos) = libm::sincos(heading);
            let (forward, left) = (DVec2::new(cos, sin), DVec2::new(-sin, cos));
            let feet = character
                .feet_in_root_frame(offset, &rotations, &[])
                .map(|f| position + forward * f64::from(f.z) + left * f64::from(f.x));
            let planted = player.contacts(db, tracks);
            if let Some(previous) = reference_previous {
                for side in 0..2 {
                    if planted[side] {
                        reference_sum += (feet[side] - previous[side]).length();
                        reference_samples += 1;
                        landings += usize::from(!was_planted[side]);
                    }
                }
            }
            was_planted = planted;
            reference_previous = Some(feet);
        }
        assert!(
            decisions > 20 && landings > 20,
            "{decisions} decisions, {landings} landings"
        );
        assert_eq!(metrics.skate_samples, reference_samples);
        assert_eq!(
            metrics.skate_sum_m.to_bits(),
            reference_sum.to_bits(),
            "{} vs {reference_sum}",
            metrics.skate_sum_m
        );
        assert!(reference_sum > 0.0);
    }
}
