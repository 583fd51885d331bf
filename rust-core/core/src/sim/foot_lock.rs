//! Foot locking: a planted foot stays where it landed for the length of its contact, in the pose
//! that is drawn, the way motion-matching demos and game engines' foot-placement nodes do it.
//!
//! The rule, per foot, from the blended player's contacts (so it holds through cross-fades):
//! - **Contact begins**: the foot is anchored at the ground point (x, z) where it was drawn at
//!   the step before, the last one it was not planted (as animated, or, when it was still being
//!   released from a contact just before, where the release had carried it): it touched down
//!   between those two steps, and the drawn foot does not move in the step it lands (the
//!   contact detector lets a landing foot still move up to 0.54 m/s, `docs/motion.md`).
//! - **Planted**: the leg's two-bone IK (`motion::two_bone_ik`: thigh and shin, bone lengths
//!   kept, the knee in the plane it bends in in the animation) brings the ankle to the anchor
//!   over the ground; its height is the animation's (heel and toe roll stay as animated). Where
//!   the leg cannot reach, the hips come down (at most [`HIPS_DROP_MAX`] of the leg's length;
//!   free legs are then turned to their animated ankles so the swing foot keeps its place).
//!   Beyond that the leg straightens towards the anchor, and the foot slides as far as the
//!   straight leg's end really moves.
//! - **Contact ends**: the target glides from the anchor back to the animated foot over
//!   [`RELEASE_S`] (smoothstep), then the leg is the animation's again.
//! - **Foot orientation**: the foot keeps its animated orientation in the character's root
//!   frame (the shin turns under it, the foot does not), so the toes roll and point as the
//!   clip has them; the ankle, not the toe, is what is pinned.
//!
//! The world's step ([`FootLock::step`]) updates the anchors and keeps each leg's target for the
//! step in the root frame; [`FootLock::apply`] turns a full pose with those targets. Both pose
//! the legs the same way ([`LegPose`], the same bits), and the feet the step measures foot-skate
//! on are the IK's ends for those legs and targets: the drawn pose's ankles to within a
//! micrometre (its forward kinematics runs through `f32` rotations), at the cost of no
//! rotations. The legs are [`HumanoidMap::leg_chains`]: from joint 0 (the pose's hips) down to
//! the shin, and the ankle at the shin's end; where the foot is an IK control bone outside the
//! leg (RobotExpressive, Quaternius), the deforming leg it rests on, the control bone's own
//! rotation left as animated. A foot with no thigh and shin to turn is left as animated, and
//! `sim/foot_skate.rs` measures such a rig.
//!
//! [`HumanoidMap::leg_chains`]: crate::motion::humanoid::HumanoidMap::leg_chains

use glam::{DQuat, DVec2, DVec3, Quat, Vec3};

use super::animation_player::AnimationPlayer;
use super::character::Character;
use crate::motion::humanoid::LegChain;
use crate::motion::two_bone_ik;
use crate::scene::outcome::AgentMetrics;

/// How long a foot takes to return from its anchor to the animation after its contact ends, s
/// (7 steps of 1/60 s: long enough that the swing does not pop, short enough that the lifting
/// foot leaves the ground with the animation).
pub const RELEASE_S: f64 = 0.12;

/// The hips come down at most this fraction of a leg's length (thigh + shin) so that a
/// planted leg reaches its anchor (a pelvis offset, as engines' foot-placement nodes have;
/// the root's path does not change). Beyond it the leg straightens and the foot slides.
pub const HIPS_DROP_MAX: f64 = 0.1;

/// A leg the hips come down for keeps this much short of full extension, m.
const REACH_SLACK_M: f64 = 1e-4;

/// Where one foot is in its contact cycle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
enum Phase {
    /// Drawn as animated.
    #[default]
    Free,
    /// Held at the anchor.
    Planted,
    /// Gliding back to the animation, `elapsed` seconds after its contact ended.
    Releasing { elapsed: f64 },
}

/// One foot's lock: its phase and its anchor (world ground point).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Foot {
    phase: Phase,
    anchor: DVec2,
}

/// What one leg is turned to at one step, in the root frame (x left, y up, z forward): the
/// anchor's ground point and how far the target has returned to the animated foot (0: at the
/// anchor, 1: the animation's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegTarget {
    pub anchor: DVec2,
    pub release: f64,
}

/// A per-agent foot lock.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FootLock {
    feet: [Foot; 2],
    /// The targets of the step last taken (`None`: that leg as animated).
    targets: [Option<LegTarget>; 2],
    /// The step before, to pose a foot as it was drawn then when it lands now.
    previous: Option<Moment>,
    /// The turned feet at the step before (world ground points), while measuring.
    previous_drawn: [Option<DVec2>; 2],
}

/// One step as the lock drew it: enough to pose a leg of it afterwards.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Moment {
    player: AnimationPlayer,
    position: DVec2,
    heading_sincos: (f64, f64),
    targets: [Option<LegTarget>; 2],
}

impl Moment {
    /// Where foot `side` was drawn at this step (world ground point): the IK's end when the
    /// leg was turned, the animated ankle otherwise.
    fn drawn_foot(&self, character: &Character, side: usize) -> Option<DVec2> {
        let sample = self.player.sample(&character.db, &character.tracks);
        let local = |j: usize| sample.rotation(j, Quat::IDENTITY);
        let offset = |j: usize| character.sampled_translation(j, &sample);
        let hips = sample.hips();
        let (legs, drop) = lock_legs(character, hips, local, offset, self.targets, true);
        let ankle = match legs[side] {
            Some((leg, target)) => leg.reached_ankle(target, drop),
            None => LegPose::new(character.foot_chain(side), hips, local, offset)?
                .ankle
                .as_dvec3(),
        };
        Some(ground(ankle, self.position, self.heading_sincos))
    }
}

/// The target of a leg drawn as animated (the goal is the animated ankle itself): what a free
/// leg is turned to while the hips are lowered, so that its foot keeps its place.
const ANIMATED: LegTarget = LegTarget {
    anchor: DVec2::ZERO,
    release: 1.0,
};

/// The legs of a pose (hips, local rotations and translations) as the lock draws them with
/// `targets`: each turned leg posed with its target (with `free`, a free one too, to the
/// animation, when the hips come down), and how far the hips come down, m (the most any turned
/// leg needs, [`LegPose::drop_needed`]).
fn lock_legs(
    character: &Character,
    hips: (Vec3, Quat),
    local: impl Fn(usize) -> Quat + Copy,
    offset: impl Fn(usize) -> Vec3 + Copy,
    targets: [Option<LegTarget>; 2],
    free: bool,
) -> ([Option<(LegPose, LegTarget)>; 2], f64) {
    let pose = |side: usize| LegPose::new(character.foot_chain(side), hips, local, offset);
    let mut legs = [0, 1].map(|side| targets[side].and_then(|t| pose(side).map(|leg| (leg, t))));
    let drop = legs
        .iter()
        .flatten()
        .map(|(leg, t)| leg.drop_needed(*t))
        .fold(0.0, f64::max);
    if free && drop > 0.0 {
        for (side, leg) in legs.iter_mut().enumerate() {
            if leg.is_none() {
                *leg = pose(side).map(|l| (l, ANIMATED));
            }
        }
    }
    (legs, drop)
}

/// The world ground point of root-frame point `p` (`f64`).
fn ground(p: DVec3, position: DVec2, (sin, cos): (f64, f64)) -> DVec2 {
    let (forward, left) = (DVec2::new(cos, sin), DVec2::new(-sin, cos));
    position + forward * p.z + left * p.x
}

/// The root-frame point of world ground point `p` for an agent at `position` facing the heading
/// whose sine and cosine are `(sin, cos)`: `(x left, z forward)`.
fn to_root(p: DVec2, position: DVec2, (sin, cos): (f64, f64)) -> DVec2 {
    let d = p - position;
    DVec2::new(d.x * -sin + d.y * cos, d.x * cos + d.y * sin)
}

/// The world ground point of root-frame `(x, z)`, as `sim/foot_skate.rs` places feet.
fn to_world(x: f32, z: f32, position: DVec2, (sin, cos): (f64, f64)) -> DVec2 {
    let (forward, left) = (DVec2::new(cos, sin), DVec2::new(-sin, cos));
    position + forward * f64::from(z) + left * f64::from(x)
}

/// Smoothstep of `elapsed / RELEASE_S`: how far a release has returned to the animation.
fn release_weight(elapsed: f64) -> f64 {
    let x = (elapsed / RELEASE_S).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// One leg of a pose, by forward kinematics from the hips (root frame): the hip, knee and ankle
/// joints' positions, the world rotation above the thigh, and the thigh's and shin's local and
/// world rotations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPose {
    pub hip: Vec3,
    pub knee: Vec3,
    pub ankle: Vec3,
    above: Quat,
    world_thigh: Quat,
    world_shin: Quat,
    shin_bind: Vec3,
    foot_bind: Vec3,
    /// Thigh and shin lengths, m.
    lengths: (f64, f64),
}

/// A leg turned by [`LegPose::turn`]: the thigh's and shin's new local rotations, the ankle in
/// the pose with them (root frame), and the shin's world rotation before and after.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnedLeg {
    pub thigh: Quat,
    pub shin: Quat,
    pub ankle: Vec3,
    world_shin: DQuat,
    new_world_shin: DQuat,
}

impl TurnedLeg {
    /// The foot's local rotation that keeps its animated orientation in the root frame, from
    /// its animated local rotation.
    pub fn foot(&self, animated: Quat) -> Quat {
        (self.new_world_shin.inverse() * self.world_shin * animated.as_dquat())
            .normalize()
            .as_quat()
    }
}

impl LegPose {
    /// The leg `chain` (joints from joint 0, exclusive, to the shin, and the ankle in the
    /// shin's frame) of a pose given by its hips `(offset, rotation)`, its joints' local
    /// rotations (`local`) and local translations (`offset`: the bind pose's, or the pose's for
    /// a translated joint, [`Character::local_translation`]), asked for the chain's joints.
    /// `None` for a chain without a thigh and a shin. The same operations as
    /// [`Character::feet_in_root_frame`]: `ankle` is what it gives.
    pub fn new(
        chain: &LegChain,
        hips: (Vec3, Quat),
        local: impl Fn(usize) -> Quat,
        offset: impl Fn(usize) -> Vec3,
    ) -> Option<LegPose> {
        let n = chain.joints.len();
        if n < 2 {
            return None;
        }
        let (thigh, shin) = (chain.joints[n - 2], chain.joints[n - 1]);
        let (mut position, mut rotation) = hips;
        for &j in &chain.joints[..n - 2] {
            position += rotation * offset(j);
            rotation *= local(j);
        }
        let hip = position + rotation * offset(thigh);
        let world_thigh = rotation * local(thigh);
        let (shin_bind, foot_bind) = (offset(shin), chain.ankle);
        let knee = hip + world_thigh * shin_bind;
        let world_shin = world_thigh * local(shin);
        let ankle = knee + world_shin * foot_bind;
        let (a, b, c) = (hip.as_dvec3(), knee.as_dvec3(), ankle.as_dvec3());
        Some(LegPose {
            hip,
            knee,
            ankle,
            above: rotation,
            world_thigh,
            world_shin,
            shin_bind,
            foot_bind,
            lengths: ((b - a).length(), (c - b).length()),
        })
    }

    /// Where `target` asks the ankle to be: over the target's ground point at the animated
    /// ankle's height.
    fn goal(&self, target: LegTarget) -> DVec3 {
        let c = self.ankle.as_dvec3();
        let (anchor, r) = (target.anchor, target.release);
        DVec3::new(
            anchor.x + (c.x - anchor.x) * r,
            c.y,
            anchor.y + (c.z - anchor.y) * r,
        )
    }

    /// Thigh and shin, end to end, m.
    fn length(&self) -> f64 {
        self.lengths.0 + self.lengths.1
    }

    /// How far the hips must come down for this leg to reach `target` with the knee a little
    /// bent ([`REACH_SLACK_M`]), m: 0 when it reaches, at most [`HIPS_DROP_MAX`] of the leg's
    /// length (further, the foot slides).
    pub fn drop_needed(&self, target: LegTarget) -> f64 {
        let (goal, hip, length) = (self.goal(target), self.hip.as_dvec3(), self.length());
        let r = length - REACH_SLACK_M;
        let most = HIPS_DROP_MAX * length;
        let (dx, dz) = (goal.x - hip.x, goal.z - hip.z);
        let across = dx * dx + dz * dz;
        let need = if across < r * r {
            (hip.y - goal.y) - (r * r - across).sqrt()
        } else {
            most
        };
        need.clamp(0.0, most)
    }

    /// The chain's joints with the hips `drop` metres lower.
    fn lowered(&self, drop: f64) -> (DVec3, DVec3, DVec3) {
        let down = DVec3::new(0.0, drop, 0.0);
        (
            self.hip.as_dvec3() - down,
            self.knee.as_dvec3() - down,
            self.ankle.as_dvec3() - down,
        )
    }

    /// Where the ankle of [`Self::turn`] is, root frame: the IK's end, without the rotations
    /// (the drawn pose's forward kinematics, through `f32` rotations, puts it within a
    /// micrometre of this).
    pub fn reached_ankle(&self, target: LegTarget, drop: f64) -> DVec3 {
        let (a, _, c) = self.lowered(drop);
        two_bone_ik::reach(a, self.goal(target), self.lengths).map_or(c, |(end, _, _)| end)
    }

    /// The leg turned by two-bone IK towards `target` (the ankle's height stays the
    /// animation's) with the hips `drop` metres lower.
    pub fn turn(&self, target: LegTarget, drop: f64) -> TurnedLeg {
        let (a, b, c) = self.lowered(drop);
        let turn = two_bone_ik::solve_with(a, b, c, self.goal(target), DVec3::Z, self.lengths);
        let world_shin = self.world_shin.as_dquat();
        let new_world_thigh = turn.upper * self.world_thigh.as_dquat();
        let new_world_shin = turn.lower * turn.upper * world_shin;
        let thigh = (self.above.as_dquat().inverse() * new_world_thigh)
            .normalize()
            .as_quat();
        let shin = (new_world_thigh.inverse() * new_world_shin).normalize().as_quat();
        // The ankle as the pose's forward kinematics will place it with the new rotations.
        let world_thigh = self.above * thigh;
        let knee = (self.hip - Vec3::new(0.0, drop as f32, 0.0)) + world_thigh * self.shin_bind;
        let ankle = knee + (world_thigh * shin) * self.foot_bind;
        TurnedLeg {
            thigh,
            shin,
            ankle,
            world_shin,
            new_world_shin,
        }
    }
}

/// Whether the lock can turn both legs of `character` (each chain has a thigh and a shin): then
/// it measures foot-skate itself ([`FootLock::step`]).
pub fn turns_both_legs(character: &Character) -> bool {
    (0..2).all(|side| character.foot_chain(side).has_thigh_and_shin())
}

impl FootLock {
    /// The targets of the step last taken, `[left, right]`.
    pub fn targets(&self) -> [Option<LegTarget>; 2] {
        self.targets
    }

    /// Updates the lock after the step just taken (`player` in its new state, the agent at
    /// `position` facing the heading whose sine and cosine are `heading_sincos`). With
    /// `measure`, returns the ground positions of the feet it turns this step (`None`: drawn
    /// as animated) and, given `metrics`, adds the slide of every planted foot it turns (from
    /// the step before; nothing at the first) to them; without `measure`, poses a leg only when
    /// its foot lands. (For a rig whose legs cannot all be turned, `sim/foot_skate.rs` measures
    /// instead, from the returned feet.)
    pub fn step(
        &mut self,
        character: &Character,
        player: &AnimationPlayer,
        (position, heading_sincos): (DVec2, (f64, f64)),
        dt: f64,
        measure: bool,
        metrics: Option<&mut AgentMetrics>,
    ) -> [Option<DVec2>; 2] {
        let planted = player.contacts(&character.db, &character.tracks);
        // Phases first: which legs are turned this step, and with what release.
        let mut landing = [false; 2];
        for side in 0..2 {
            let foot = &mut self.feet[side];
            foot.phase = match (foot.phase, planted[side]) {
                (Phase::Planted, true) => Phase::Planted,
                (phase, true) => {
                    landing[side] = true;
                    phase
                }
                (Phase::Planted, false) => Phase::Releasing { elapsed: dt },
                (Phase::Releasing { elapsed }, false) if elapsed + dt < RELEASE_S => Phase::Releasing {
                    elapsed: elapsed + dt,
                },
                (_, false) => Phase::Free,
            };
        }
        let mut targets = [None; 2];
        for side in 0..2 {
            let foot = self.feet[side];
            let release = match foot.phase {
                _ if landing[side] => 0.0,
                Phase::Free => continue,
                Phase::Planted => 0.0,
                Phase::Releasing { elapsed } => release_weight(elapsed),
            };
            if !character.foot_chain(side).has_thigh_and_shin() {
                self.feet[side].phase = Phase::Free;
                continue;
            }
            if landing[side] {
                // Anchored where the foot was drawn at the step before, the last it was not
                // planted (as animated, or where a release under way had carried it): it
                // touched down between the two. (At a walk's first step, where it is.)
                let anchor = self
                    .previous
                    .and_then(|m| m.drawn_foot(character, side))
                    .or_else(|| {
                        let sample = player.sample(&character.db, &character.tracks);
                        let local = |j: usize| sample.rotation(j, Quat::IDENTITY);
                        let offset = |j: usize| character.sampled_translation(j, &sample);
                        let chain = character.foot_chain(side);
                        let leg = LegPose::new(chain, sample.hips(), local, offset)?;
                        Some(to_world(leg.ankle.x, leg.ankle.z, position, heading_sincos))
                    });
                let Some(anchor) = anchor else { continue };
                self.feet[side] = Foot {
                    phase: Phase::Planted,
                    anchor,
                };
            }
            targets[side] = Some(LegTarget {
                anchor: to_root(self.feet[side].anchor, position, heading_sincos),
                release,
            });
        }
        self.targets = targets;
        let mut drawn = [None; 2];
        if measure && targets.iter().any(Option::is_some) {
            let sample = player.sample(&character.db, &character.tracks);
            let local = |j: usize| sample.rotation(j, Quat::IDENTITY);
            let offset = |j: usize| character.sampled_translation(j, &sample);
            let (legs, drop) = lock_legs(character, sample.hips(), local, offset, targets, false);
            drawn = legs
                .map(|leg| leg.map(|(leg, t)| ground(leg.reached_ankle(t, drop), position, heading_sincos)));
        }
        if let (Some(metrics), true) = (metrics, self.previous.is_some()) {
            // The slide of every planted foot since the step before; a landing foot was drawn
            // at its anchor then.
            for side in (0..2).filter(|&side| planted[side]) {
                let before = if landing[side] {
                    Some(self.feet[side].anchor)
                } else {
                    self.previous_drawn[side]
                };
                if let (Some(now), Some(before)) = (drawn[side], before) {
                    metrics.skate_sum_m += (now - before).length();
                    metrics.skate_samples += 1;
                }
            }
        }
        self.previous_drawn = drawn;
        self.previous = Some(Moment {
            player: *player,
            position,
            heading_sincos,
            targets: self.targets,
        });
        drawn
    }

    /// Turns the legs of a full pose (hips offset, local rotations with slot 0 the hips
    /// relative to the root frame, the translations of [`Character::translated_joints`]) as the
    /// step last taken decided, lowering the hips where a planted leg needs it. A foot that is
    /// a control bone outside its leg ([`Character::control_foot`]) is put at that leg's ankle
    /// as drawn, at every step (planted, released or free): its local translation is set so that
    /// it sits there; its rotation stays the animation's (its parent, which the lock does not
    /// turn, keeps it oriented as animated in the root frame). The animated control bone is
    /// not quite there: a few millimetres within a clip, up to 4 cm in a cross-fade, where its
    /// translation is blended in a straight line and the ankle by the blended rotations.
    pub fn apply(
        &self,
        character: &Character,
        hips_offset: &mut Vec3,
        rotations: &mut [Quat],
        translations: &mut [Vec3],
    ) {
        if rotations.len() < character.joint_count() || rotations.is_empty() {
            return;
        }
        let controlled = (0..2).any(|side| character.control_foot(side).is_some());
        if self.targets.iter().any(Option::is_some) {
            let hips = (*hips_offset, rotations[0]);
            let offset = |j: usize| character.local_translation(j, translations);
            let (legs, drop) = lock_legs(character, hips, |j| rotations[j], offset, self.targets, true);
            let turned = legs.map(|leg| leg.map(|(leg, target)| leg.turn(target, drop)));
            for (side, turned) in turned.iter().enumerate() {
                let Some(turned) = turned else { continue };
                let chain = character.foot_chain(side);
                let n = chain.joints.len();
                if let Some(foot) = chain.foot {
                    rotations[foot] = turned.foot(rotations[foot]);
                }
                rotations[chain.joints[n - 2]] = turned.thigh;
                rotations[chain.joints[n - 1]] = turned.shin;
            }
            hips_offset.y -= drop as f32;
        }
        if !controlled {
            return;
        }
        // Each control foot at its leg's ankle as drawn (its parent is not in the leg).
        let ankles = character.feet_in_root_frame(*hips_offset, rotations, translations);
        for (side, ankle) in ankles.into_iter().enumerate() {
            let Some(foot) = character.control_foot(side) else {
                continue;
            };
            let (Some(slot), Some(parent)) = (
                character.translation_slot(foot),
                character.db.skeleton.joints[foot].parent,
            ) else {
                continue;
            };
            let (p, r) = character.joint_in_root_frame(parent, *hips_offset, rotations, translations);
            if let Some(t) = translations.get_mut(slot) {
                *t = r.inverse() * (ankle - p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::outcome::AgentMetrics;
    use crate::sim::animation_player::Playback;
    use crate::sim::foot_skate::FootSkate;
    use crate::test_support::default_character;
    use stride_test::stride_test;

    /// One step of a walk through the motion graph (each interval followed by the continuation
    /// of one of its neighbours in turn, cross-faded as the world does).
    struct Walk {
        character: std::sync::Arc<Character>,
        player: AnimationPlayer,
        position: DVec2,
        heading: f64,
        decisions: usize,
        lock: FootLock,
        rotations: Vec<Quat>,
        translations: Vec<Vec3>,
        metrics: AgentMetrics,
    }

    impl Walk {
        fn new() -> Walk {
            Walk::of(default_character())
        }

        fn of(character: std::sync::Arc<Character>) -> Walk {
            let player = AnimationPlayer::new(character.start_interval(), character.db.transition_time);
            let rotations = vec![Quat::IDENTITY; character.joint_count()];
            let translations = vec![Vec3::ZERO; character.translated_joints().len()];
            Walk {
                character,
                player,
                position: DVec2::new(1.0, -2.0),
                heading: 0.3,
                decisions: 0,
                lock: FootLock::default(),
                rotations,
                translations,
                metrics: AgentMetrics::new(),
            }
        }

        /// Steps, and returns the feet the lock turned.
        fn step(&mut self) -> [Option<DVec2>; 2] {
            let dt = 1.0 / 60.0;
            let (db, tracks) = (&self.character.db, &self.character.tracks);
            let played = self.player.step(db, tracks, dt);
            let (sin, cos) = libm::sincos(self.heading);
            self.position += played.root.on_ground(sin, cos);
            self.heading += played.root.yaw;
            if played.interval_ended {
                let neighbors = &db.intervals[self.player.current().interval].neighbors;
                let next = neighbors
                    .get(self.decisions % neighbors.len().max(1))
                    .map_or(0, |n| n.id);
                self.player.start(self.character.continuation(next));
                self.decisions += 1;
            }
            self.lock.step(
                &self.character,
                &self.player,
                (self.position, libm::sincos(self.heading)),
                dt,
                true,
                Some(&mut self.metrics),
            )
        }

        /// The drawn pose's feet on the ground (world), and its hips offset.
        fn drawn_feet(&mut self) -> ([DVec2; 2], Vec3) {
            let (db, tracks) = (&self.character.db, &self.character.tracks);
            let mut hips = self.player.pose(db, tracks, &mut self.rotations);
            let translated = self.character.translated_joints();
            self.player
                .translations(db, tracks, translated, &mut self.translations);
            (self.lock).apply(
                &self.character,
                &mut hips,
                &mut self.rotations,
                &mut self.translations,
            );
            let sincos = libm::sincos(self.heading);
            let feet = self
                .character
                .feet_in_root_frame(hips, &self.rotations, &self.translations)
                .map(|f| to_world(f.x, f.z, self.position, sincos));
            (feet, hips)
        }

        fn planted(&self) -> [bool; 2] {
            self.player.contacts(&self.character.db, &self.character.tracks)
        }
    }

    #[stride_test]
    fn a_planted_foot_stays_within_a_millimetre_of_its_anchor_through_cross_fades() {
        // Every planted step whose anchor the leg can reach keeps the drawn ankle within 1 mm
        // of where it landed; contacts that span a cross-fade are counted. (Beyond reach the
        // leg is straight and the foot slides: measured, not hidden.)
        let mut walk = Walk::new();
        let mut anchors: [Option<DVec2>; 2] = [None; 2];
        let mut faded = [false; 2];
        let mut reachable = [true; 2];
        let (mut contacts, mut held_through_fades, mut out_of_reach_steps) = (0_usize, 0_usize, 0_usize);
        let mut worst_in_reach = 0.0_f64;
        let c = std::sync::Arc::clone(&walk.character);
        let mut animated = vec![Quat::IDENTITY; c.joint_count()];
        for _ in 0..1500 {
            walk.step();
            let (feet, _) = walk.drawn_feet();
            let planted = walk.planted();
            let fading = walk.player.fading().is_some();
            let hips = walk.player.pose(&c.db, &c.tracks, &mut animated);
            for side in 0..2 {
                if !planted[side] {
                    if anchors[side].take().is_some() {
                        contacts += 1;
                        held_through_fades += usize::from(faded[side] && reachable[side]);
                    }
                    (faded[side], reachable[side]) = (false, true);
                    continue;
                }
                let anchor = *anchors[side].get_or_insert(feet[side]);
                faded[side] |= fading;
                let offset = |j: usize| c.local_translation(j, &[]);
                let leg =
                    LegPose::new(c.foot_chain(side), (hips, animated[0]), |j| animated[j], offset).unwrap();
                let target = walk.lock.targets()[side].expect("a planted foot is locked");
                let goal = Vec3::new(target.anchor.x as f32, leg.ankle.y, target.anchor.y as f32);
                let reach = (leg.knee - leg.hip).length() + (leg.ankle - leg.knee).length();
                let drift = (feet[side] - anchor).length();
                if (goal - leg.hip).length() < reach - 1e-4 {
                    worst_in_reach = worst_in_reach.max(drift);
                } else {
                    reachable[side] = false;
                    out_of_reach_steps += 1;
                }
            }
        }
        assert!(
            contacts > 40 && held_through_fades > 15,
            "{contacts} contacts, {held_through_fades} held through a cross-fade"
        );
        assert!(
            worst_in_reach <= 1e-3,
            "worst drift within reach {worst_in_reach} m"
        );
        assert!(out_of_reach_steps > 0, "the walk should try the reach too");
    }

    #[stride_test]
    fn the_measured_feet_are_the_drawn_pose_s() {
        // The lock's foot-skate measurement against posing the drawn skeleton whole at every
        // step and keeping both feet: the same feet within a micrometre (the IK's end against
        // its forward kinematics through f32 rotations), the same samples.
        let mut walk = Walk::new();
        let (mut reference_sum, mut reference_samples) = (0.0_f64, 0_u64);
        let mut previous: Option<[DVec2; 2]> = None;
        for _ in 0..1500 {
            let drawn = walk.step();
            let (feet, _) = walk.drawn_feet();
            let planted = walk.planted();
            for side in 0..2 {
                if let Some(d) = drawn[side] {
                    assert!((d - feet[side]).length() < 1e-6, "{d} vs {}", feet[side]);
                }
            }
            if let Some(previous) = previous {
                for side in (0..2).filter(|&s| planted[s]) {
                    reference_sum += (feet[side] - previous[side]).length();
                    reference_samples += 1;
                }
            }
            previous = Some(feet);
        }
        let metrics = &walk.metrics;
        assert_eq!(metrics.skate_samples, reference_samples);
        let mean_difference = (metrics.skate_sum_m - reference_sum).abs() / reference_samples as f64;
        assert!(
            mean_difference < 1e-6,
            "{} vs {reference_sum}",
            metrics.skate_sum_m
        );
        let mm_per_frame = reference_sum / reference_samples as f64 * 1000.0;
        assert!(mm_per_frame < 2.0, "{mm_per_frame} mm/frame");
        // The foot-skate measurement of a rig the lock cannot turn whole, fed the turned feet,
        // measures the same.
        let mut walk = Walk::new();
        let mut lazy = FootSkate::default();
        let mut lazy_metrics = AgentMetrics::new();
        for _ in 0..1500 {
            let drawn = walk.step();
            let sincos = libm::sincos(walk.heading);
            lazy.step(
                &walk.character,
                &walk.player,
                walk.position,
                sincos,
                drawn,
                &mut lazy_metrics,
            );
        }
        assert_eq!(lazy_metrics.skate_samples, walk.metrics.skate_samples);
        let difference = (lazy_metrics.skate_sum_m - walk.metrics.skate_sum_m).abs();
        assert!(difference / reference_samples as f64 <= 1e-6, "{difference}");
    }

    #[stride_test]
    fn the_turned_leg_keeps_its_bone_lengths_and_the_foot_its_orientation() {
        let character = default_character();
        let joints = &character.db.skeleton.joints;
        let mut walk = Walk::new();
        let mut turned = 0;
        for _ in 0..600 {
            walk.step();
            let (db, tracks) = (&character.db, &character.tracks);
            let mut animated = vec![Quat::IDENTITY; character.joint_count()];
            let hips = walk.player.pose(db, tracks, &mut animated);
            let mut drawn = animated.clone();
            let mut drawn_hips = hips;
            walk.lock.apply(&character, &mut drawn_hips, &mut drawn, &mut []);
            for side in 0..2 {
                if walk.lock.targets()[side].is_none() {
                    continue;
                }
                turned += 1;
                let leg = character.foot_chain(side);
                let foot = leg
                    .foot
                    .expect("the default character's feet hang from the shins");
                let chain: Vec<usize> = leg.joints.iter().copied().chain([foot]).collect();
                // World positions and rotations down the chain, both poses.
                let fk = |hips: Vec3, rotations: &[Quat]| {
                    let (mut p, mut r) = (hips, rotations[0]);
                    let mut out = Vec::new();
                    for &j in &chain {
                        p += r * joints[j].bind_translation;
                        r *= rotations[j];
                        out.push((p, r));
                    }
                    out
                };
                let (a, d) = (fk(hips, &animated), fk(drawn_hips, &drawn));
                for k in 1..chain.len() {
                    let bone = |v: &[(Vec3, Quat)]| (v[k].0 - v[k - 1].0).length();
                    assert!(
                        (bone(&a) - bone(&d)).abs() < 1e-5,
                        "bone {k}: {} vs {}",
                        bone(&a),
                        bone(&d)
                    );
                }
                let (foot_a, foot_d) = (a.last().unwrap().1, d.last().unwrap().1);
                assert!(foot_a.dot(foot_d).abs() > 1.0 - 1e-6, "{foot_a} vs {foot_d}");
                assert!(drawn
                    .iter()
                    .all(|q| q.is_finite() && (q.length() - 1.0).abs() < 1e-5));
            }
        }
        assert!(turned > 300, "{turned}");
    }

    /// The default character with its left foot made an IK control bone, as RobotExpressive's
    /// and Quaternius' `Foot.L` are: a child of joint 0 placed where the foot is in the bind
    /// pose, so that no thigh and shin lie above it (its toes stay its children).
    fn with_a_left_foot_control_bone() -> std::sync::Arc<Character> {
        let character = default_character();
        let mut db = character.db.clone();
        let foot = crate::motion::humanoid::HumanoidMap::find(&db.skeleton)
            .unwrap()
            .left_foot;
        let world = db.skeleton.bind_world();
        let (r0, t0) = world[0];
        // Its clips move it by translation where the foot is, relative to joint 0 (the leg's
        // forward kinematics, as the simulation poses it), and turn it as the foot turns.
        let chain = character.foot_chain(0).clone();
        let joints = db.skeleton.joints.clone();
        for clip in &mut db.clips {
            for f in 0..clip.frames {
                let (mut p, mut r) = (Vec3::ZERO, Quat::IDENTITY);
                for &j in &chain.joints {
                    p += r * joints[j].bind_translation;
                    r *= clip.rotation(f, j);
                }
                let at = f * clip.joint_count + foot;
                clip.translations[at] = p + r * joints[foot].bind_translation;
                clip.rotations[at] = (r * clip.rotations[at]).normalize();
            }
        }
        let joint = &mut db.skeleton.joints[foot];
        joint.parent = Some(0);
        joint.bind_translation = r0.inverse() * (world[foot].1 - t0);
        joint.bind_rotation = (r0.inverse() * world[foot].0).normalize();
        std::sync::Arc::new(Character::new(db, character.policy.clone()).unwrap())
    }

    #[stride_test]
    fn a_foot_control_bone_outside_the_leg_is_held_by_the_leg_it_rests_on() {
        // The lock turns the deforming leg (thigh, shin, the ankle at the shin's end) of a foot
        // that is a control bone, and holds it as it holds the default character's own foot:
        // the same drawn ankles and the same foot-skate on the same walk. (Before, the chain of
        // such a foot had no thigh and shin: the leg was left as animated and the foot-skate
        // measured on the control bone, which the pose carries with the root.)
        let (default, control) = (default_character(), with_a_left_foot_control_bone());
        let (own, leg) = (default.foot_chain(0), control.foot_chain(0));
        assert_eq!(leg.foot, None);
        assert_eq!(leg.joints, own.joints);
        assert!(
            (leg.ankle - own.ankle).length() < 1e-6,
            "{} vs {}",
            leg.ankle,
            own.ankle
        );
        assert!(turns_both_legs(&control));
        let (mut a, mut b) = (Walk::new(), Walk::of(std::sync::Arc::clone(&control)));
        let foot = own.foot.unwrap();
        let mut locked = 0;
        for _ in 0..1500 {
            let (da, db) = (a.step(), b.step());
            for side in 0..2 {
                match (da[side], db[side]) {
                    (Some(x), Some(y)) => assert!((x - y).length() < 1e-5, "{x} vs {y}"),
                    (x, y) => assert_eq!(x.is_some(), y.is_some()),
                }
            }
            locked += usize::from(db[0].is_some());
            let (mut ra, mut rb) = (a.rotations.clone(), b.rotations.clone());
            let mut ha = a.player.pose(&default.db, &default.tracks, &mut ra);
            let mut hb = b.player.pose(&control.db, &control.tracks, &mut rb);
            let animated_foot = rb[foot];
            let mut tb = vec![Vec3::ZERO; control.translated_joints().len()];
            (b.player).translations(&control.db, &control.tracks, control.translated_joints(), &mut tb);
            a.lock.apply(&default, &mut ha, &mut ra, &mut []);
            b.lock.apply(&control, &mut hb, &mut rb, &mut tb);
            assert!((ha - hb).length() < 1e-5);
            for &j in &own.joints {
                assert!(
                    ra[j].dot(rb[j]).abs() > 1.0 - 1e-6,
                    "joint {j}: {} vs {}",
                    ra[j],
                    rb[j]
                );
            }
            // The control bone is not the shin's child: its rotation stays the animation's.
            assert_eq!(rb[foot], animated_foot);
        }
        assert!(locked > 300, "{locked}");
        let (ma, mb) = (&a.metrics, &b.metrics);
        assert_eq!(ma.skate_samples, mb.skate_samples);
        let per_frame = |m: &AgentMetrics| m.skate_sum_m / m.skate_samples as f64;
        assert!((per_frame(ma) - per_frame(mb)).abs() < 1e-6);
        assert!(per_frame(mb) < 2e-3, "{} mm/frame", per_frame(mb) * 1e3);
    }

    /// Joint `j`'s local translation in interval playback `p`, sampled from its clip by hand
    /// (lerped between the frames at its clip time).
    fn playback_translation(character: &Character, p: Playback, j: usize) -> Vec3 {
        let it = &character.db.intervals[p.interval];
        let clip = &character.db.clips[it.clip];
        let (from, to, s) = clip.frame_at((it.start + p.time).min(f64::from(clip.duration())));
        clip.translation(from, j).lerp(clip.translation(to, j), s)
    }

    /// Joint `j`'s local translation in `player`'s blend, by hand: the fading interval's and the
    /// current one's lerped by the current one's weight.
    fn clip_translation(character: &Character, player: &AnimationPlayer, j: usize) -> Vec3 {
        let current = playback_translation(character, player.current(), j);
        match player.fading() {
            Some(out) => {
                playback_translation(character, out, j).lerp(current, player.current_weight() as f32)
            }
            None => current,
        }
    }

    #[stride_test]
    fn a_foot_control_bone_is_drawn_at_the_locked_ankle_and_translations_follow_the_clips() {
        // The pose carries the control bone's translation: as its clips have it (through
        // cross-fades, blended as rotations are), and, drawn, moved to its leg's ankle: the
        // locked ankle while planted, the turned or animated one otherwise. The default
        // character's pose has no translated joints.
        assert!(default_character().translated_joints().is_empty());
        let character = with_a_left_foot_control_bone();
        let foot = character
            .control_foot(0)
            .expect("the left foot is a control bone");
        assert_eq!(character.control_foot(1), None);
        assert_eq!(character.translated_joints(), &[foot]);
        let slot = character.translation_slot(foot).unwrap();
        let mut walk = Walk::of(std::sync::Arc::clone(&character));
        let (db, tracks) = (&character.db, &character.tracks);
        let n = character.translated_joints().len();
        let (mut planted, mut released, mut blended) = (0, 0, 0);
        let (mut worst, mut animated_off) = (0.0_f32, 0.0_f32);
        let (mut lowest, mut highest) = (f32::INFINITY, f32::NEG_INFINITY);
        for _ in 0..1500 {
            walk.step();
            // The animated pose: the translation is the clips'.
            let mut rotations = vec![Quat::IDENTITY; character.joint_count()];
            let mut translations = vec![Vec3::NAN; n];
            let hips = walk.player.pose(db, tracks, &mut rotations);
            walk.player
                .translations(db, tracks, character.translated_joints(), &mut translations);
            let by_hand = clip_translation(&character, &walk.player, foot);
            assert!(
                (translations[slot] - by_hand).length() < 1e-6,
                "{} vs {by_hand}",
                translations[slot]
            );
            let current_only = playback_translation(&character, walk.player.current(), foot);
            let w = walk.player.current_weight();
            if walk.player.fading().is_some()
                && w > 0.2
                && w < 0.8
                && (by_hand - current_only).length() > 1e-3
            {
                blended += 1;
            }
            lowest = lowest.min(translations[slot].y);
            highest = highest.max(translations[slot].y);
            let animated_foot = character
                .joint_in_root_frame(foot, hips, &rotations, &translations)
                .0;
            // The drawn pose.
            let mut drawn_hips = hips;
            walk.lock
                .apply(&character, &mut drawn_hips, &mut rotations, &mut translations);
            let drawn_foot = character
                .joint_in_root_frame(foot, drawn_hips, &rotations, &translations)
                .0;
            let drawn_ankle = character.feet_in_root_frame(drawn_hips, &rotations, &translations)[0];
            worst = worst.max((drawn_foot - drawn_ankle).length());
            match walk.lock.targets()[0].map(|t| t.release) {
                Some(0.0) => {
                    planted += 1;
                    animated_off = animated_off.max((animated_foot - drawn_ankle).length());
                }
                Some(_) => released += 1,
                None => {}
            }
        }
        assert!(
            planted > 300 && released > 20,
            "{planted} planted, {released} released steps"
        );
        assert!(
            worst < 1e-5,
            "a drawn control foot {worst} m from its leg's ankle"
        );
        // Left where the animation has it, the control foot would not be at the locked ankle.
        assert!(animated_off > 2e-3, "{animated_off}");
        // The clips move it (the foot rises and falls in the root frame), and cross-fades blend it.
        assert!(highest - lowest > 0.05, "{lowest}..{highest}");
        assert!(
            blended > 10,
            "{blended} steps of a cross-fade that moves the translation"
        );
    }

    #[stride_test]
    fn a_target_out_of_reach_straightens_the_leg_without_nan() {
        let character = default_character();
        let (db, tracks) = (&character.db, &character.tracks);
        let joints = &db.skeleton.joints;
        let player = AnimationPlayer::new(character.start_interval(), db.transition_time);
        let mut rotations = vec![Quat::IDENTITY; character.joint_count()];
        let hips = player.pose(db, tracks, &mut rotations);
        let chain = character.foot_chain(0);
        let offset = |j: usize| joints[j].bind_translation;
        let leg = LegPose::new(chain, (hips, rotations[0]), |j| rotations[j], offset).unwrap();
        let reach = f64::from((leg.knee - leg.hip).length() + (leg.ankle - leg.knee).length());
        for anchor in [DVec2::new(3.0, 2.0), DVec2::new(0.0, -1.5), DVec2::new(1e6, -1e6)] {
            let turned = leg.turn(LegTarget { anchor, release: 0.0 }, 0.0);
            assert!(turned.thigh.is_finite() && turned.shin.is_finite() && turned.ankle.is_finite());
            let span = f64::from((turned.ankle - leg.hip).length());
            assert!((span - reach).abs() < 1e-4, "{span} vs {reach}");
            // Towards the target over the ground.
            let to = DVec2::new(
                f64::from(turned.ankle.x - leg.hip.x),
                f64::from(turned.ankle.z - leg.hip.z),
            );
            let want = anchor - DVec2::new(f64::from(leg.hip.x), f64::from(leg.hip.z));
            assert!(to.normalize().dot(want.normalize()) > 0.999, "{to} vs {want}");
        }
        // A target just beyond reach is reached with the hips lowered, by no more than the most.
        let hip_ground = DVec2::new(f64::from(leg.hip.x), f64::from(leg.hip.z));
        let height = f64::from(leg.hip.y - leg.ankle.y);
        let across = (reach * reach - height * height).max(0.0).sqrt() + 0.03;
        let beyond = LegTarget {
            anchor: hip_ground + DVec2::new(0.0, across),
            release: 0.0,
        };
        let drop = leg.drop_needed(beyond);
        assert!(drop > 0.0 && drop <= HIPS_DROP_MAX * reach + 1e-9, "{drop}");
        let reached = leg.reached_ankle(beyond, drop);
        assert!(
            (DVec2::new(reached.x, reached.z) - beyond.anchor).length() < 1e-6,
            "{reached}"
        );
        let lowered = leg.turn(beyond, drop);
        assert!((lowered.ankle.as_dvec3() - reached).length() < 1e-5);
        // The chain's own ankle as the target turns (almost) nothing.
        let at = DVec2::new(f64::from(leg.ankle.x), f64::from(leg.ankle.z));
        let same = leg.turn(
            LegTarget {
                anchor: at,
                release: 0.0,
            },
            0.0,
        );
        assert!((same.ankle - leg.ankle).length() < 1e-5);
        assert!(
            same.thigh
                .angle_between(rotations[chain.joints[chain.joints.len() - 2]])
                < 1e-3
        );
    }

    #[stride_test]
    fn the_same_walk_gives_the_same_pose_bits_twice() {
        use crate::planner::fuzzy_planner::FuzzyPlanner;
        use crate::scene::document::Scene;
        use crate::sim::world::{SimSettings, World};
        let character = default_character();
        let scene = Scene::from_json(include_str!("../../../../public/scenes/semi-cluttered.json")).unwrap();
        let world = || {
            World::new(
                scene.clone(),
                std::sync::Arc::clone(&character),
                &FuzzyPlanner::default(),
                SimSettings::default(),
            )
            .unwrap()
        };
        let (mut a, mut b) = (world(), world());
        let n = character.joint_count();
        let (mut ra, mut rb) = (vec![Quat::IDENTITY; n], vec![Quat::IDENTITY; n]);
        let (mut ha, mut hb) = (Vec3::ZERO, Vec3::ZERO);
        let mut locked = 0;
        for _ in 0..300 {
            a.step();
            b.step();
            assert!(a.pose(0, &mut ha, &mut ra, &mut []) && b.pose(0, &mut hb, &mut rb, &mut []));
            let bits = |h: Vec3, r: &[Quat]| {
                let mut v: Vec<u32> = h.to_array().map(f32::to_bits).to_vec();
                v.extend(r.iter().flat_map(|q| q.to_array().map(f32::to_bits)));
                v
            };
            assert_eq!(bits(ha, &ra), bits(hb, &rb));
            locked += a.agents()[0].foot_lock.targets().iter().flatten().count();
        }
        assert!(locked > 100, "{locked}");
    }
}
