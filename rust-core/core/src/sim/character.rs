//! Everything about one kind of character that the agents share: the motion database with
//! its clips attached, the prepared clip tracks, the animation policy, and the leg chains for
//! measuring foot-skate.

use glam::{Quat, Vec3};

use super::animation_player::PoseSample;
use super::clip_track::ClipTrack;
use super::lookahead::Lookahead;
use crate::motion::abilities::Abilities;
use crate::motion::database::MotionDb;
use crate::motion::humanoid::{HumanoidMap, LegChain};
use crate::policy::lookup::PolicyLookup;

/// The speed of the interval an agent starts in, m/s (a normal walk).
const START_SPEED_MPS: f64 = 1.3;

#[derive(Debug, Clone)]
pub struct Character {
    pub db: MotionDb,
    pub tracks: Vec<ClipTrack>,
    pub policy: PolicyLookup,
    /// The legs the lock turns and the foot-skate is measured on: `[left, right]`.
    foot_chains: [LegChain; 2],
    /// Each foot that is an IK control bone outside its leg (`LegChain::foot` is `None`, the
    /// leg has a thigh and a shin): the lock places it at the leg's ankle.
    control_feet: [Option<usize>; 2],
    /// The joints (ascending, none of them joint 0) whose local translation the pose carries:
    /// those some clip moves from the bind pose, and the control feet.
    translated: Vec<usize>,
    /// For each joint, its index in `translated`.
    translation_slots: Vec<Option<usize>>,
    /// The interval that follows each one in its own clip.
    successors: Vec<Option<usize>>,
    start_interval: usize,
    /// What its intervals let it do: speeds, turn rates, how often it decides.
    abilities: Abilities,
    /// The standing intervals an agent may start in when its start is blocked: slower than a
    /// resting pace, in the motion graph's largest strongly connected part, those that turn
    /// least first (a plain stand, then turns on the spot), then by id.
    standing_starts: Vec<usize>,
    /// Whether the start interval can be reached again from each interval, through the
    /// transitions the simulation plays (neighbour, then its continuation). Motion graphs keep
    /// to their largest strongly connected part for this reason (Kovar et al. 2002): the
    /// default database has a closed set of sprint intervals from which no walk is reachable.
    can_return: Vec<bool>,
    lookahead: Lookahead,
}

impl Character {
    /// `db` must have its clips attached (`MotionDb::load`).
    pub fn new(db: MotionDb, policy: PolicyLookup) -> crate::Result<Character> {
        if db.intervals.is_empty() {
            crate::bail!("the motion database has no intervals");
        }
        let tracks = (0..db.clips.len())
            .map(|c| ClipTrack::new(&db, c))
            .collect::<crate::Result<Vec<_>>>()?;
        let map = HumanoidMap::find(&db.skeleton)?;
        let foot_chains = map.leg_chains(&db.skeleton);
        let control_feet = [map.left_foot, map.right_foot].map(Some);
        let control_feet = [0, 1].map(|side| {
            let leg = &foot_chains[side];
            control_feet[side].filter(|&f| leg.foot.is_none() && leg.has_thigh_and_shin() && f != 0)
        });
        let translated = translated_joints(&db, control_feet);
        let mut translation_slots = vec![None; db.skeleton.len()];
        for (k, &j) in translated.iter().enumerate() {
            translation_slots[j] = Some(k);
        }
        let successors = db.successors();
        let played = db.played_transitions(&successors);
        let incoming = reversed(&played);
        // The start is chosen in the motion graph's largest strongly connected part: the
        // intervals that can return to it are then all those that can reach that part.
        let core = largest_strongly_connected(&played, &incoming);
        let start_interval = db
            .intervals
            .iter()
            .filter(|it| !it.neighbors.is_empty() && core.get(it.id).copied().unwrap_or(false))
            .min_by(|a, b| start_score(a.speed, a.turn_rate).total_cmp(&start_score(b.speed, b.turn_rate)))
            .map_or(0, |it| it.id);
        let abilities = Abilities::measure_played(&db, &played);
        let mut standing_starts: Vec<usize> = db
            .intervals
            .iter()
            .filter(|it| {
                it.speed < crate::motion::abilities::RESTING_SPEED_MPS
                    && !it.neighbors.is_empty()
                    && core.get(it.id).copied().unwrap_or(false)
            })
            .map(|it| it.id)
            .collect();
        crate::geometry::sort::sort_by(&mut standing_starts, |&a, &b| {
            let turn = |id: usize| db.intervals[id].turn_rate.abs();
            turn(a).total_cmp(&turn(b)).then(a.cmp(&b))
        });
        let can_return = returning_intervals(&incoming, start_interval);
        let lookahead = Lookahead::new(
            &db,
            &tracks,
            |id| {
                played[id]
                    .iter()
                    .copied()
                    .filter(|&next| can_return.get(next).copied().unwrap_or(false))
                    .collect()
            },
            db.transition_time,
            super::world::STEP_S,
        );
        Ok(Character {
            db,
            tracks,
            policy,
            foot_chains,
            control_feet,
            translated,
            translation_slots,
            successors,
            start_interval,
            abilities,
            standing_starts,
            can_return,
            lookahead,
        })
    }

    /// What plays when the controller picks neighbour `chosen`. Equation (2) neighbours are
    /// alike as whole intervals: `chosen` could have played *instead of* the interval that just
    /// ended, so what comes after it in its own clip is what follows that interval's end in
    /// phase (starting `chosen` itself would replay the step just taken; the database's
    /// `stride motion inspect` measures the foot-skate of both).
    pub fn continuation(&self, chosen: usize) -> usize {
        self.successors.get(chosen).copied().flatten().unwrap_or(chosen)
    }

    /// Whether playing `interval` keeps the way back to the start interval open.
    pub fn can_return(&self, interval: usize) -> bool {
        self.can_return.get(interval).copied().unwrap_or(false)
    }

    /// The root paths of the intervals and what can follow each, for looking ahead.
    pub fn lookahead(&self) -> &Lookahead {
        &self.lookahead
    }

    /// What the character can do, measured on its intervals (`motion/abilities.rs`).
    pub fn abilities(&self) -> &Abilities {
        &self.abilities
    }

    /// The fastest turn the clips can make while moving, rad/s.
    pub fn max_turn_rate(&self) -> f64 {
        // The largest of the degrees, then converted: the same bits as the largest of the
        // converted rates (a product by a constant keeps the order).
        self.abilities.max_turn_rate_deg_s.to_radians()
    }

    /// The slowest the clips walk forward, m/s (infinite when none does): below it a
    /// character can only stop or stand.
    pub fn slowest_walk_mps(&self) -> f64 {
        self.abilities.slowest_walk_mps
    }

    /// Where an agent whose start is blocked may stand instead (`World::standing_start`).
    pub fn standing_starts(&self) -> &[usize] {
        &self.standing_starts
    }

    pub fn start_interval(&self) -> usize {
        self.start_interval
    }

    pub fn joint_count(&self) -> usize {
        self.db.skeleton.len()
    }

    /// Leg `side` (0 left, 1 right): the joints from joint 0 (exclusive) down to the shin and
    /// the ankle in the shin's frame ([`HumanoidMap::leg_chains`]).
    pub fn foot_chain(&self, side: usize) -> &LegChain {
        const NONE: &LegChain = &LegChain {
            joints: Vec::new(),
            ankle: Vec3::ZERO,
            foot: None,
        };
        self.foot_chains.get(side).unwrap_or(NONE)
    }

    /// The joints whose local translation the pose carries ([`crate::sim::world::World::pose`]),
    /// ascending: those whose clips move them from the bind pose (RobotExpressive's and
    /// Quaternius' `Body` and foot control bones) and the feet that are control bones outside
    /// their legs ([`Self::control_foot`]). Empty for the default character: its pose is
    /// rotations and the hips.
    pub fn translated_joints(&self) -> &[usize] {
        &self.translated
    }

    /// Where joint `j`'s translation is among [`Self::translated_joints`].
    pub fn translation_slot(&self, j: usize) -> Option<usize> {
        self.translation_slots.get(j).copied().flatten()
    }

    /// Joint `j`'s local translation in a pose whose translated joints have `translations`
    /// (laid out as [`Self::translated_joints`]): its bind translation when the pose does not
    /// carry it.
    pub fn local_translation(&self, j: usize, translations: &[Vec3]) -> Vec3 {
        match self.translation_slot(j).and_then(|k| translations.get(k)) {
            Some(t) => *t,
            None => self.db.skeleton.joints[j].bind_translation,
        }
    }

    /// Foot `side`'s joint when it is an IK control bone outside the leg the lock turns (the
    /// lock puts it at that leg's ankle, `sim/foot_lock.rs`).
    pub fn control_foot(&self, side: usize) -> Option<usize> {
        self.control_feet.get(side).copied().flatten()
    }

    /// Positions of the two ankles in the character's root frame (x left, y up, z forward) for
    /// a pose given as hips offset plus local rotations (slot 0 = hips relative to the root)
    /// and the translations of [`Self::translated_joints`].
    pub fn feet_in_root_frame(
        &self,
        hips_offset: Vec3,
        rotations: &[Quat],
        translations: &[Vec3],
    ) -> [Vec3; 2] {
        self.foot_chains.each_ref().map(|leg| {
            let mut position = hips_offset;
            let mut rotation = rotations[0];
            for &j in &leg.joints {
                position += rotation * self.local_translation(j, translations);
                rotation *= rotations[j];
            }
            position + rotation * leg.ankle
        })
    }

    /// Joint `j`'s position and rotation in the root frame, by forward kinematics from joint 0
    /// of a full pose (hips offset, local rotations, the translated joints' translations).
    pub fn joint_in_root_frame(
        &self,
        j: usize,
        hips_offset: Vec3,
        rotations: &[Quat],
        translations: &[Vec3],
    ) -> (Vec3, Quat) {
        let joints = &self.db.skeleton.joints;
        let mut path = Vec::new();
        let mut at = Some(j);
        while let Some(i) = at.filter(|&i| i != 0) {
            path.push(i);
            at = joints[i].parent;
        }
        let (mut position, mut rotation) = (hips_offset, rotations[0]);
        for &i in path.iter().rev() {
            position += rotation * self.local_translation(i, translations);
            rotation *= rotations[i];
        }
        (position, rotation)
    }

    /// Position of ankle `side` (0 left, 1 right) in the root frame, from a pose `sample` and
    /// its `hips` ([`PoseSample::hips`]): bit for bit [`Self::feet_in_root_frame`] of the full
    /// pose, sampling only the chain's joints (the foot's own rotation turns what lies below
    /// the ankle, not the ankle).
    pub fn foot_in_root_frame(&self, hips: (Vec3, Quat), sample: &PoseSample<'_>, side: usize) -> Vec3 {
        let leg = self.foot_chain(side);
        let (mut position, mut rotation) = hips;
        for &j in &leg.joints {
            position += rotation * self.sampled_translation(j, sample);
            rotation *= sample.rotation(j, Quat::IDENTITY);
        }
        position + rotation * leg.ankle
    }

    /// Joint `j`'s local translation as the pose of `sample` has it: the blend's for a
    /// translated joint, the bind pose's otherwise (bit for bit what
    /// [`crate::sim::animation_player::AnimationPlayer::translations`] gives).
    pub fn sampled_translation(&self, j: usize, sample: &PoseSample<'_>) -> Vec3 {
        let bind = self.db.skeleton.joints[j].bind_translation;
        match self.translation_slot(j) {
            Some(_) => sample.translation(j, bind),
            None => bind,
        }
    }
}

/// A clip translation this far (m, in any axis) from the bind pose's moves the joint.
const TRANSLATED_M: f32 = 1e-5;

/// The joints other than joint 0 that some clip of `db` moves from their bind translation by
/// more than [`TRANSLATED_M`], and the control feet, ascending.
fn translated_joints(db: &MotionDb, control_feet: [Option<usize>; 2]) -> Vec<usize> {
    let joints = &db.skeleton.joints;
    let mut moved = vec![false; joints.len()];
    for clip in &db.clips {
        let n = clip.joint_count.min(joints.len());
        for f in 0..clip.frames {
            for (j, m) in moved.iter_mut().enumerate().take(n).skip(1) {
                if !*m {
                    let d = clip.translation(f, j) - joints[j].bind_translation;
                    *m = d.abs().max_element() > TRANSLATED_M;
                }
            }
        }
    }
    for f in control_feet.into_iter().flatten() {
        moved[f] = true;
    }
    (1..joints.len()).filter(|&j| moved[j]).collect()
}

/// The transitions into each interval, from `outgoing`'s.
fn reversed(outgoing: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let mut incoming: Vec<Vec<usize>> = vec![Vec::new(); outgoing.len()];
    for (from, tos) in outgoing.iter().enumerate() {
        for &to in tos {
            incoming[to].push(from);
        }
    }
    incoming
}

/// For every interval, whether `start` is reachable from it over the played transitions
/// (`incoming`, [`reversed`] [`MotionDb::played_transitions`]): a backwards search from `start`.
fn returning_intervals(incoming: &[Vec<usize>], start: usize) -> Vec<bool> {
    let n = incoming.len();
    let mut can = vec![false; n];
    let mut stack = vec![start.min(n.saturating_sub(1))];
    while let Some(x) = stack.pop() {
        if n == 0 || can[x] {
            continue;
        }
        can[x] = true;
        stack.extend(incoming[x].iter().copied().filter(|&y| !can[y]));
    }
    can
}

/// Which intervals belong to the largest strongly connected part of the graph of played
/// transitions (an interval to the continuation of each of its neighbours), of equal parts the
/// one holding the lowest interval. Started anywhere else, `can_return` would hold only for
/// the few intervals that lead back there: a CesiumMan database whose straight walk has a
/// short first interval, reached only as its clip loops round, started there, and every other
/// neighbour was "no way back" to the look-ahead, which had nothing left to avoid obstacles
/// with. Kosaraju's two passes, without recursion.
fn largest_strongly_connected(outgoing: &[Vec<usize>], incoming: &[Vec<usize>]) -> Vec<bool> {
    let n = outgoing.len();
    // Pass 1: the order in which depth-first searches along the transitions finish.
    let mut finished = Vec::with_capacity(n);
    let mut seen = vec![false; n];
    for root in 0..n {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut stack = vec![(root, 0usize)];
        while let Some(top) = stack.last_mut() {
            let (x, next) = *top;
            if let Some(&y) = outgoing[x].get(next) {
                top.1 += 1;
                if !seen[y] {
                    seen[y] = true;
                    stack.push((y, 0));
                }
            } else {
                finished.push(x);
                stack.pop();
            }
        }
    }
    // Pass 2: against the transitions, the last finished first; each search is one part.
    let mut part = vec![usize::MAX; n];
    let mut sizes: Vec<usize> = Vec::new();
    for &root in finished.iter().rev() {
        if part[root] != usize::MAX {
            continue;
        }
        let label = sizes.len();
        let mut size = 0;
        part[root] = label;
        let mut stack = vec![root];
        while let Some(x) = stack.pop() {
            size += 1;
            for &y in &incoming[x] {
                if part[y] == usize::MAX {
                    part[y] = label;
                    stack.push(y);
                }
            }
        }
        sizes.push(size);
    }
    // The largest part; of equal ones, the one the lowest interval is in.
    let mut best: Option<usize> = None;
    for &label in &part {
        if best.is_none_or(|b| sizes[label] > sizes[b]) {
            best = Some(label);
        }
    }
    part.iter().map(|&l| Some(l) == best).collect()
}

/// Lower is a better interval to start in: a straight walk at the usual speed.
fn start_score(speed: f64, turn_rate: f64) -> f64 {
    (speed - START_SPEED_MPS).abs() + turn_rate.abs() / 90.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::clip_db;
    use stride_test::stride_test;

    /// Two intervals that only lead to each other, and that nothing else leads to, are a part
    /// of their own: the largest part is the rest, and every interval but the pair can return
    /// into it.
    #[stride_test]
    fn the_largest_strongly_connected_part_leaves_out_a_closed_pair() {
        let mut db = clip_db(3, 4, 3, 7);
        let n = db.intervals.len();
        let successors = db.successors();
        // Picking a neighbour plays what follows it in its clip.
        let plays = |id: usize| successors[id].unwrap_or(id);
        let leading_to = |target: usize| (0..n).find(|&j| plays(j) == target).expect("a way in");
        let (into_0, into_1) = (leading_to(0), leading_to(1));
        for it in db.intervals.iter_mut() {
            if it.id < 2 {
                it.neighbors.truncate(1);
                it.neighbors[0].id = if it.id == 0 { into_1 } else { into_0 };
            } else {
                it.neighbors.retain(|nb| plays(nb.id) >= 2);
            }
        }
        let played = db.played_transitions(&successors);
        let incoming = reversed(&played);
        let core = largest_strongly_connected(&played, &incoming);
        assert_eq!(core.len(), n);
        assert!(!core[0] && !core[1], "{core:?}");
        let members = core.iter().filter(|&&c| c).count();
        assert!(members > 2, "bigger than the pair: {members} of {n}: {core:?}");
        let start = (0..n).find(|&id| core[id]).expect("a member");
        let can = returning_intervals(&incoming, start);
        assert!(!can[0] && !can[1], "the pair has no way out: {can:?}");
        assert!((2..n).filter(|&id| core[id]).all(|id| can[id]), "{can:?}");
    }
}
