//! Plays animation intervals one after another with the paper's cross-fade: when a new
//! interval starts, the one it replaces keeps playing while its weight falls from 1 to 0 and the
//! new one's rises from 0 to 1 over the database's transition time. Root motion and pose are
//! both taken from the blend, so what is drawn is what moves.

use glam::{Quat, Vec3};

use super::clip_track::{nlerp, slerp, ClipTrack, RootDelta};
use crate::motion::clip::Clip;
use crate::motion::database::MotionDb;

/// One interval being played: which, and how far into it (seconds since its start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Playback {
    pub interval: usize,
    pub time: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationPlayer {
    current: Playback,
    /// The interval fading out, if a cross-fade is under way.
    fading: Option<Playback>,
    fade_elapsed: f64,
    fade_duration: f64,
}

/// What one step of playback did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaybackStep {
    pub root: RootDelta,
    /// The current interval has played to its end: time to choose the next one.
    pub interval_ended: bool,
}

impl AnimationPlayer {
    pub fn new(interval: usize, fade_duration: f64) -> AnimationPlayer {
        AnimationPlayer {
            current: Playback { interval, time: 0.0 },
            fading: None,
            fade_elapsed: 0.0,
            fade_duration: fade_duration.max(0.0),
        }
    }

    pub fn current(&self) -> Playback {
        self.current
    }

    pub fn fading(&self) -> Option<Playback> {
        self.fading
    }

    /// Weight of the current interval in the blend, 0..1 (smoothstep, so that the root
    /// velocity changes without a kink at either end of the fade).
    pub fn current_weight(&self) -> f64 {
        match self.fading {
            None => 1.0,
            Some(_) if self.fade_duration <= 0.0 => 1.0,
            Some(_) => {
                let x = (self.fade_elapsed / self.fade_duration).clamp(0.0, 1.0);
                x * x * (3.0 - 2.0 * x)
            }
        }
    }

    /// Starts `next`, fading out whatever plays now (a fade in progress is cut short: only
    /// two intervals blend at a time).
    pub fn start(&mut self, next: usize) {
        self.fading = if self.fade_duration > 0.0 {
            Some(self.current)
        } else {
            None
        };
        self.current = Playback {
            interval: next,
            time: 0.0,
        };
        self.fade_elapsed = 0.0;
    }

    /// Advances by `dt` and returns the blended root motion.
    pub fn step(&mut self, db: &MotionDb, tracks: &[ClipTrack], dt: f64) -> PlaybackStep {
        let w = self.current_weight();
        let mut root = advance(db, tracks, &mut self.current, dt);
        if let Some(mut out) = self.fading {
            let old = advance(db, tracks, &mut out, dt);
            root = old.blend(root, w);
            self.fade_elapsed += dt;
            self.fading = (self.fade_elapsed < self.fade_duration).then_some(out);
        }
        let duration = db.intervals[self.current.interval].duration();
        PlaybackStep {
            root,
            interval_ended: self.current.time >= duration,
        }
    }

    /// The blended pose: hips offset and rotation in the character's root frame (x left,
    /// y up, z forward) and every joint's local rotation (joint 0's slot holds the hips
    /// rotation relative to the root frame).
    pub fn pose(&self, db: &MotionDb, tracks: &[ClipTrack], rotations: &mut [Quat]) -> Vec3 {
        self.blend(db, tracks, rotations, 1..usize::MAX)
    }

    /// The blended local translations of `joints` (the character's translated joints,
    /// [`crate::sim::character::Character::translated_joints`]) into `out`, one per joint in
    /// that order: each clip's translation lerped between its frames, the two intervals of a
    /// cross-fade lerped by the current one's weight, as rotations blend; a joint a clip lacks
    /// keeps its bind translation.
    pub fn translations(&self, db: &MotionDb, tracks: &[ClipTrack], joints: &[usize], out: &mut [Vec3]) {
        if joints.is_empty() {
            return;
        }
        let sample = self.sample(db, tracks);
        let bind = &db.skeleton.joints;
        for (t, &j) in out.iter_mut().zip(joints) {
            *t = sample.translation(j, bind.get(j).map_or(Vec3::ZERO, |b| b.bind_translation));
        }
    }

    /// [`Self::pose`] for the hips and the listed joints only (ascending, each at least 1);
    /// the other slots of `rotations` are left as they are. The listed joints get exactly the
    /// rotations `pose` gives them (same operations), so forward kinematics of a few chains,
    /// the feet for foot-skate, costs a few joints' interpolation instead of the skeleton's.
    pub fn pose_joints(
        &self,
        db: &MotionDb,
        tracks: &[ClipTrack],
        joints: &[usize],
        rotations: &mut [Quat],
    ) -> Vec3 {
        self.blend(db, tracks, rotations, joints.iter().copied())
    }

    /// The blend of the current and the fading interval for the hips and the `joints` that
    /// exist in `rotations` (and, for the current interval's sample, in its clip).
    fn blend(
        &self,
        db: &MotionDb,
        tracks: &[ClipTrack],
        rotations: &mut [Quat],
        joints: impl Iterator<Item = usize>,
    ) -> Vec3 {
        let sample = self.sample(db, tracks);
        let count = rotations.len();
        for j in joints.take_while(|&j| j < count).filter(|&j| j >= 1) {
            rotations[j] = sample.rotation(j, rotations[j]);
        }
        let (offset, hips) = sample.hips();
        if let Some(r) = rotations.first_mut() {
            *r = hips;
        }
        offset
    }

    /// The blend at this moment, to be read joint by joint ([`PoseSample`]).
    pub fn sample<'a>(&self, db: &'a MotionDb, tracks: &'a [ClipTrack]) -> PoseSample<'a> {
        let fading = self
            .fading
            .map(|out| (FrameSample::new(db, tracks, out), self.current_weight() as f32));
        PoseSample {
            current: FrameSample::new(db, tracks, self.current),
            fading,
        }
    }

    /// Planted feet of the dominant interval of the blend.
    pub fn contacts(&self, db: &MotionDb, tracks: &[ClipTrack]) -> [bool; 2] {
        let p = match self.fading {
            Some(out) if self.current_weight() < 0.5 => out,
            _ => self.current,
        };
        let it = &db.intervals[p.interval];
        tracks[it.clip].contacts_at(it.start + p.time)
    }
}

/// Clip time of a playback, held at the clip's end for display (root motion extrapolates).
fn clip_time(start: f64, local: f64, clip_duration: f64) -> f64 {
    (start + local).min(clip_duration)
}

fn advance(db: &MotionDb, tracks: &[ClipTrack], p: &mut Playback, dt: f64) -> RootDelta {
    let it = &db.intervals[p.interval];
    let t0 = it.start + p.time;
    p.time += dt;
    tracks[it.clip].delta(t0, t0 + dt)
}

/// One playing interval at one moment: its clip and track, and the frame pair and blend factor
/// at its clip time, found once for all the joints read from it.
#[derive(Debug, Clone, Copy)]
struct FrameSample<'a> {
    clip: &'a Clip,
    track: &'a ClipTrack,
    from: usize,
    to: usize,
    s: f32,
}

impl<'a> FrameSample<'a> {
    fn new(db: &'a MotionDb, tracks: &'a [ClipTrack], p: Playback) -> FrameSample<'a> {
        let it = &db.intervals[p.interval];
        let clip = &db.clips[it.clip];
        let t = clip_time(it.start, p.time, f64::from(clip.duration()));
        let (from, to, s) = clip.frame_at(t);
        FrameSample {
            clip,
            track: &tracks[it.clip],
            from,
            to,
            s,
        }
    }

    /// Joint `j`'s local rotation, if the clip has that joint.
    fn rotation(&self, j: usize) -> Option<Quat> {
        (j < self.clip.joint_count).then(|| {
            slerp(
                self.clip.rotation(self.from, j),
                self.clip.rotation(self.to, j),
                self.s,
            )
        })
    }

    /// Joint `j`'s local translation, if the clip has that joint (lerped between the frames).
    fn translation(&self, j: usize) -> Option<Vec3> {
        (j < self.clip.joint_count).then(|| {
            self.clip
                .translation(self.from, j)
                .lerp(self.clip.translation(self.to, j), self.s)
        })
    }
}

/// An [`AnimationPlayer`]'s blend at one moment, read one joint at a time: what
/// [`AnimationPlayer::pose`] writes for a joint, computed for only the joints asked for (the
/// feet's forward kinematics needs a few of the skeleton's joints, and only while a foot is
/// planted). Every value is bit for bit the full pose's: the same operations in the same order.
#[derive(Debug, Clone, Copy)]
pub struct PoseSample<'a> {
    current: FrameSample<'a>,
    /// The interval fading out and the current interval's weight in the blend.
    fading: Option<(FrameSample<'a>, f32)>,
}

impl PoseSample<'_> {
    /// Hips offset and rotation in the root frame (x left, y up, z forward).
    pub fn hips(&self) -> (Vec3, Quat) {
        let c = &self.current;
        let (offset, rotation) = c.track.hips_between(c.from, c.to, c.s);
        match &self.fading {
            None => (offset, rotation),
            Some((out, w)) => {
                let (old_offset, old_rotation) = out.track.hips_between(out.from, out.to, out.s);
                (old_offset.lerp(offset, *w), nlerp(old_rotation, rotation, *w))
            }
        }
    }

    /// Joint `j`'s local rotation (`j` at least 1); `otherwise` where a clip lacks the joint
    /// (the value the pose buffer held, as [`AnimationPlayer::pose`] leaves it).
    pub fn rotation(&self, j: usize, otherwise: Quat) -> Quat {
        let current = self.current.rotation(j).unwrap_or(otherwise);
        match &self.fading {
            None => current,
            Some((out, w)) => out.rotation(j).map_or(current, |old| nlerp(old, current, *w)),
        }
    }

    /// Joint `j`'s local translation (`j` at least 1); `otherwise` where a clip lacks the joint.
    /// The fading interval's and the current one's are lerped by the current one's weight.
    pub fn translation(&self, j: usize, otherwise: Vec3) -> Vec3 {
        let current = self.current.translation(j).unwrap_or(otherwise);
        match &self.fading {
            None => current,
            Some((out, w)) => out.translation(j).map_or(current, |old| old.lerp(current, *w)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn the_cross_fade_rises_smoothly_from_zero_to_one() {
        let mut player = AnimationPlayer::new(0, 0.2);
        assert_eq!(player.current_weight(), 1.0);
        player.start(1);
        let mut last = player.current_weight();
        assert!(
            last.abs() < 1e-12,
            "the new interval starts at weight 0, got {last}"
        );
        for _ in 0..12 {
            player.fade_elapsed += 1.0 / 60.0;
            let w = player.current_weight();
            assert!(w >= last && w <= 1.0, "{w} after {last}");
            last = w;
        }
        assert!((last - 1.0).abs() < 1e-9, "{last}");
        let mut instant = AnimationPlayer::new(0, 0.0);
        instant.start(3);
        assert_eq!(
            (
                instant.current().interval,
                instant.fading(),
                instant.current_weight()
            ),
            (3, None, 1.0)
        );
    }
}
