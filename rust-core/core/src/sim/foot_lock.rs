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
#[path = "foot_lock_tests.rs"]
mod tests;
