//! Plays animation intervals one after another with the paper's cross-fade: when a new
//! interval starts, the one it replaces keeps playing while its weight falls from 1 to 0 and the
//! new one's rises from 0 to 1 over the database's transition time. Root motion and pose are
//! both taken from the blend, so what is drawn is what moves.

use glam::{Quat, Vec3};

use super::clip_track::{nlerp, sample_rotation, ClipTrack, RootDelta};
use crate::motion::database::MotionDb;

/// One interval being played: which, and how far into it (seconds since its start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Playback {
    pub interval: usize,
    pub time: f64,
}

#[derive(Debug, Clone, PartialEq)]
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
        joints: impl Iterator<Item = usize> + Clone,
    ) -> Vec3 {
        let (offset, hips) = sample_pose(db, tracks, self.current, rotations, joints.clone());
        let Some(out) = self.fading else {
            if let Some(r) = rotations.first_mut() {
                *r = hips;
            }
            return offset;
        };
        let w = self.current_weight() as f32;
        let it = &db.intervals[out.interval];
        let clip = &db.clips[it.clip];
        let t = clip_time(it.start, out.time, f64::from(clip.duration()));
        let count = rotations.len();
        for j in joints.take_while(|&j| j < count).filter(|&j| j >= 1) {
            rotations[j] = nlerp(sample_rotation(clip, t, j), rotations[j], w);
        }
        let (old_offset, old_hips) = tracks[it.clip].hips_at(t);
        if let Some(r) = rotations.first_mut() {
            *r = nlerp(old_hips, hips, w);
        }
        old_offset.lerp(offset, w)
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

fn sample_pose(
    db: &MotionDb,
    tracks: &[ClipTrack],
    p: Playback,
    rotations: &mut [Quat],
    joints: impl Iterator<Item = usize>,
) -> (Vec3, Quat) {
    let it = &db.intervals[p.interval];
    let clip = &db.clips[it.clip];
    let t = clip_time(it.start, p.time, f64::from(clip.duration()));
    let count = rotations.len().min(clip.joint_count);
    for j in joints.take_while(|&j| j < count).filter(|&j| j >= 1) {
        rotations[j] = sample_rotation(clip, t, j);
    }
    tracks[it.clip].hips_at(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_family = "wasm")]
    use wasm_bindgen_test::wasm_bindgen_test;

    #[cfg_attr(not(target_family = "wasm"), test)]
    #[cfg_attr(target_family = "wasm", wasm_bindgen_test)]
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
