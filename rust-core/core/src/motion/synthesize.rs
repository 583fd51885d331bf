//! What an animation set lacks, made from what it has, each clip marked `synthesized` with the
//! file clip it came from and what was done ([`Synthesized`], a recipe: attaching the source
//! makes the clip again from it). Made only where the set lacks it, so the default character,
//! whose set has turns, several speeds, a start, a stop and turns on the spot, gets nothing and
//! its database is byte for byte the same.
//!
//! **Sources**: the straight forward cycles (looping, turning less than 10 deg/s, faster than
//! 0.2 m/s) and, of a take that does not loop (CMU 131: start, walk, stop), its steadiest
//! straight part ([`steady_run`]: the longest run of at least 2 consecutive forward steps, each
//! straight, speeds within a factor 1.5), cut at the take's own foot plants.
//!
//! - **Turns** (`turn`, [`turn_warp_planted`]): the root's heading turned at a constant rate and
//!   the path bent with it, each frame's turn made about the foot planted through it, so in
//!   single stance a planted foot does not move at all (in double support the foot about to
//!   lift drags by the turn times the feet's distance; in flight the turn is about the root).
//!   The rates are ±30 and ±60 deg/s (the planner's turning layers were made for a character
//!   that turns at those, the default's), each made when no kept *walking* interval (at least
//!   0.5 leg lengths a second) turns within 15 deg/s of it: a set's standing shuffles do not
//!   count (CMU 131's turn 15-23 deg/s at 0.05-0.11 m/s). That a set turns at some speed is
//!   enough: matching speeds as well would add sprint turns to the default character.
//! - **Speeds** (`speed`, [`time_scale`]): when the set's sources travel at fewer than 4
//!   distinct speeds (20% apart), each source played 0.8 and 1.2 times as fast, unless a kept
//!   straight step is within 10% of that speed. Time-scaling, not stride warping: the same
//!   strides at 0.8 / 1.2 times the cadence, every joint and the root resampled together, so a
//!   planted foot stays planted exactly (stride length would need the legs solved again). A
//!   speed variant is one neighbour group with its source: the three are the same poses and
//!   filled a straight step's row, leaving its turns out.
//! - **Start and stop** (`start`, `stop`): when no kept clip starts (stops) from standing (its
//!   root slower than 0.12 leg lengths a second over 0.2 s at that end) and the set has an idle
//!   (class `idle`; the stillest, by joint rotation per frame, so a standing idle and not an
//!   emote), one start into and one stop out of the slowest source: a crossfade from the idle's
//!   first pose into the step's first (easing in from standing) holding the hind foot, then the
//!   step played from half the walk's rate up to it; a stop the mirror, holding the front foot,
//!   then standing 0.5 s in its last pose, an interval of its own ([`STOP_HOLD_S`]).
//!   One each: a start and a stop for every walk and run filled each other's rows (they all
//!   begin or end standing) and Quaternius went from stop to stop.
//! - **Turn on the spot** (`turn_in_place`): when no kept interval slower than the still speed
//!   turns, the stillest idle's first 2 s with its root turned at ±45 and ±90 deg/s about the
//!   hips, cut into 1 s intervals. Both feet stay in contact and pivot about the hips, sliding
//!   the turn times their distance from them (KayKit-sized 0.1 m: 5 mm/frame at 90 deg/s at 30
//!   fps); the run time's foot lock holds each planted foot while its leg reaches, so what is
//!   drawn is a body turning over planted feet that are let go and re-planted when they reach
//!   too far, not steps.
//!
//! **The cap on turn rates, measured** (`turn_rate_cap_measured_on_the_shared_cycles`, an
//! ignored test that prints the table; `docs/motion.md`): turned about the planted foot, no
//! shared cycle's planted feet slide more than in the source at any rate up to 150 deg/s, so
//! foot-skate sets no cap. What does is the turn each step makes while one foot is planted: the
//! planted foot spins on the spot by it, and the swing foot lands where the straight step puts
//! it. At 60 deg/s the shared walks turn 30-64° a step (KayKit `Sneaking` 64°, CesiumMan 60°;
//! the runs 24-30°); at 90 deg/s 45-96° (the runs 36-45°), on circles of 0.5-2.0 leg lengths'
//! radius for the walks. ±90 deg/s is not made: it would spin every walk's planted foot 45° or
//! more each step, and the default character's runs, which turn at most 60 deg/s, would get it
//! and change the shipped database.

use glam::Vec3;
use serde::Serialize;

use super::analysis::ClipAnalysis;
use super::clip::Clip;
use super::humanoid::HumanoidMap;
use super::kinematics::joint_tracks;
use super::rotation::slerp;
use super::skeleton::Skeleton;
use super::types::Interval;

/// The turn rates made for a straight cycle, deg/s (positive = left).
pub const TURN_RATES_DEG: [f64; 4] = [-60.0, -30.0, 30.0, 60.0];
/// A cycle is straight when its intervals turn less than this on average, deg/s.
pub const STRAIGHT_DEG: f64 = 10.0;
/// A kept clip covers a rate when it turns within this of it, deg/s.
pub const COVERED_DEG: f64 = 15.0;
/// The speed scales made of a straight cycle when the set has few speeds.
pub const SPEED_SCALES: [f64; 2] = [0.8, 1.2];
/// A set has "several speeds" when its straight forward walks and runs travel at this many
/// speeds or more, each more than [`DISTINCT_SPEED`] apart (the default character has six).
pub const SEVERAL_SPEEDS: usize = 4;
/// Two speeds are distinct when the faster is more than this factor of the slower.
pub const DISTINCT_SPEED: f64 = 1.2;
/// A kept interval covers a scaled speed when it is within this share of it.
pub const COVERED_SPEED: f64 = 0.1;
/// The in-place turn rates made from an idle, deg/s.
pub const TURN_IN_PLACE_DEG: [f64; 4] = [-90.0, -45.0, 45.0, 90.0];
/// The part of the idle an in-place turn plays, s, cut into intervals of about [`IN_PLACE_INTERVAL_S`].
pub const TURN_IN_PLACE_S: f64 = 2.0;
pub const IN_PLACE_INTERVAL_S: f64 = 1.0;
/// How long a start or stop crossfades between the idle's pose and the walk's, at least and at
/// most, s (within these, as long as moving the body into the step at the ramp's speed takes).
pub const BLEND_MIN_S: f64 = 0.3;
pub const BLEND_MAX_S: f64 = 1.2;
/// The playback rate a start begins its step at and a stop ends it at (of the walk's).
pub const RAMP_FROM: f64 = 0.5;
/// At most this many synthesized clips per clip of the file (checked when a database loads).
pub const MAX_VARIANTS_PER_CLIP: usize = 16;

/// What was done to make a synthesized clip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SynthKind {
    /// The root's heading turned at `turn_rate_deg`, its path bent with it.
    Turn,
    /// The playback time-scaled by `speed_scale` (the stride kept, the cadence scaled).
    Speed,
    /// From the idle `idle_index`'s pose to the first step of the walk, its playback ramped up.
    Start,
    /// The walk's step with its playback ramped down, then to the idle's pose.
    Stop,
    /// The idle `source_index` with its root turned at `turn_rate_deg`.
    TurnInPlace,
}

impl SynthKind {
    pub const NAMES: [&'static str; 5] = ["turn", "speed", "start", "stop", "turn_in_place"];
    pub const ALL: [SynthKind; 5] = [
        SynthKind::Turn,
        SynthKind::Speed,
        SynthKind::Start,
        SynthKind::Stop,
        SynthKind::TurnInPlace,
    ];
    pub fn name(self) -> &'static str {
        SynthKind::NAMES[self as usize]
    }
}

/// How a clip of the database was made from the file's clip `source_index` (a recipe: the
/// build writes it, attaching the source makes the clip again from it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Synthesized {
    /// What was done (`turn` when a database written before the other kinds omits it).
    pub kind: SynthKind,
    /// The turn rate added to the source clip's root, deg/s (positive = left); 0 for speed,
    /// start and stop.
    pub turn_rate_deg: f64,
    /// The playback rate of a `speed` variant (1 for the other kinds).
    pub speed_scale: f64,
    /// The part of the source clip used, seconds (`None`: the whole clip): the straight steps
    /// of a take that starts and stops, the step a start or stop plays, the part of an idle.
    pub span: Option<[f64; 2]>,
    /// For a start or a stop: the file clip index of the idle whose pose it starts or ends in.
    pub idle_index: Option<usize>,
}

impl Synthesized {
    pub fn turn(turn_rate_deg: f64, span: Option<[f64; 2]>) -> Synthesized {
        Synthesized {
            kind: SynthKind::Turn,
            turn_rate_deg,
            speed_scale: 1.0,
            span,
            idle_index: None,
        }
    }
    pub fn speed(speed_scale: f64, span: Option<[f64; 2]>) -> Synthesized {
        Synthesized {
            kind: SynthKind::Speed,
            speed_scale,
            ..Synthesized::turn(0.0, span)
        }
    }
    pub fn start_or_stop(kind: SynthKind, step: [f64; 2], idle_index: usize) -> Synthesized {
        Synthesized {
            kind,
            idle_index: Some(idle_index),
            ..Synthesized::turn(0.0, Some(step))
        }
    }
    pub fn turn_in_place(turn_rate_deg: f64, span: [f64; 2]) -> Synthesized {
        Synthesized {
            kind: SynthKind::TurnInPlace,
            ..Synthesized::turn(turn_rate_deg, Some(span))
        }
    }

    /// What was done, in words, for `stride motion inspect` and the page's summary.
    pub fn describe(&self) -> String {
        let part = match self.span {
            Some([a, b]) => format!(" (its {a:.2}-{b:.2} s)"),
            None => String::new(),
        };
        match self.kind {
            SynthKind::Turn => format!("turning {:+.0} deg/s{part}", self.turn_rate_deg),
            SynthKind::Speed => format!(
                "{:.0}% of its speed, played {:.2}x as fast{part}",
                100.0 * self.speed_scale,
                self.speed_scale
            ),
            SynthKind::Start => format!("a start from standing into its step{part}"),
            SynthKind::Stop => format!("a stop to standing after its step{part}"),
            SynthKind::TurnInPlace => format!("a turn on the spot at {:+.0} deg/s{part}", self.turn_rate_deg),
        }
    }

    /// A key that tells two recipes of one source clip apart (bit patterns, totally ordered).
    pub fn key(&self) -> (usize, u64, u64, u64, u64, usize) {
        let [a, b] = self.span.unwrap_or([-1.0, -1.0]);
        (
            self.kind as usize,
            self.turn_rate_deg.to_bits(),
            self.speed_scale.to_bits(),
            a.to_bits(),
            b.to_bits(),
            self.idle_index.map_or(usize::MAX, |i| i),
        )
    }

    /// The clip this recipe makes from `source` (the prepared file clip `source_index`) and,
    /// for a start or a stop, the prepared idle `idle`. The same at build and attach time.
    pub fn make(
        &self,
        source: &Clip,
        idle: Option<&Clip>,
        skeleton: &Skeleton,
        map: &HumanoidMap,
    ) -> crate::Result<Clip> {
        let part = match self.span {
            Some([a, b]) => excerpt(source, a, b),
            None => source.clone(),
        };
        let span_name = match self.span {
            Some([a, b]) => format!("{} {a:.2}-{b:.2} s", source.name),
            None => source.name.clone(),
        };
        let mut clip = match self.kind {
            SynthKind::Turn => {
                let analysis = ClipAnalysis::new(skeleton, map, &part);
                turn_warp_planted(&part, self.turn_rate_deg, &analysis)
            }
            SynthKind::TurnInPlace => turn_warp(&part, self.turn_rate_deg),
            SynthKind::Speed => time_scale(&part, self.speed_scale),
            SynthKind::Start | SynthKind::Stop => {
                let Some(idle) = idle else {
                    crate::bail!("{}: a {} needs its idle clip", source.name, self.kind.name());
                };
                let clip = start_or_stop(&part, idle, self.kind == SynthKind::Start, skeleton, map);
                clip.validate()?;
                clip
            }
        };
        clip.name = match self.kind {
            SynthKind::Turn => format!("{span_name} (turn {:+.0} deg/s)", self.turn_rate_deg),
            SynthKind::Speed => format!("{span_name} (speed x{:.2})", self.speed_scale),
            SynthKind::Start => format!(
                "{span_name} (start from {})",
                idle.map_or("", |c| c.name.as_str())
            ),
            SynthKind::Stop => format!("{span_name} (stop to {})", idle.map_or("", |c| c.name.as_str())),
            SynthKind::TurnInPlace => format!("{span_name} (turn in place {:+.0} deg/s)", self.turn_rate_deg),
        };
        Ok(clip)
    }
}

impl crate::io::json_reader::FromJson for SynthKind {
    fn from_json(value: &serde_json::Value, at: &crate::io::json_path::JsonPath) -> crate::Result<Self> {
        Ok(SynthKind::ALL[crate::io::json_reader::variant_index(value, at, &SynthKind::NAMES)?])
    }
}

impl crate::io::json_writer::ToJson for SynthKind {
    fn write_json(&self, w: &mut crate::io::json_writer::JsonWriter) {
        w.str(self.name());
    }
}

impl crate::io::json_reader::FromJson for Synthesized {
    /// A database written before speed, start, stop and in-place turns holds only
    /// `turn_rate_deg`: it reads as a turn of the whole clip.
    fn from_json(value: &serde_json::Value, at: &crate::io::json_path::JsonPath) -> crate::Result<Self> {
        let o = crate::io::json_reader::JsonObject::new(value, at)?;
        let kind: SynthKind = o.field_or("kind", SynthKind::Turn)?;
        let turn_rate_deg: f64 = o.field_or("turn_rate_deg", 0.0)?;
        if !(turn_rate_deg.is_finite() && turn_rate_deg.abs() <= 720.0) {
            crate::bail!("{at}.turn_rate_deg: {turn_rate_deg} must be a turn rate of at most 720 deg/s");
        }
        let speed_scale: f64 = o.field_or("speed_scale", 1.0)?;
        if !(speed_scale.is_finite() && (0.25..=4.0).contains(&speed_scale)) {
            crate::bail!("{at}.speed_scale: {speed_scale} must be between 0.25 and 4");
        }
        let span: Option<[f64; 2]> = o.field_or_default("span")?;
        if let Some([a, b]) = span {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a) {
                crate::bail!("{at}.span: [{a}, {b}] must be a part of the clip, start before end");
            }
        }
        let idle_index: Option<usize> = o.field_or_default("idle_index")?;
        let needs_idle = matches!(kind, SynthKind::Start | SynthKind::Stop);
        if needs_idle != idle_index.is_some() {
            crate::bail!(
                "{at}: a {} {} an idle_index",
                kind.name(),
                if needs_idle { "needs" } else { "has no" }
            );
        }
        if needs_idle && span.is_none() {
            crate::bail!("{at}: a {} needs the span of its step", kind.name());
        }
        Ok(Synthesized {
            kind,
            turn_rate_deg,
            speed_scale,
            span,
            idle_index,
        })
    }
}

impl crate::io::json_writer::ToJson for Synthesized {
    fn write_json(&self, w: &mut crate::io::json_writer::JsonWriter) {
        w.begin_object();
        // A whole-clip turn is written as before the other kinds existed.
        if self.kind != SynthKind::Turn {
            w.field("kind", &self.kind);
        }
        w.field("turn_rate_deg", &self.turn_rate_deg);
        if self.speed_scale != 1.0 {
            w.field("speed_scale", &self.speed_scale);
        }
        w.field_if_some("span", &self.span);
        w.field_if_some("idle_index", &self.idle_index);
        w.end_object();
    }
}

/// `clip` with its root turned at `rate_deg` deg/s about the vertical, its path bent to match,
/// each frame's turn made about the root (a turn on the spot: both feet pivot about the hips).
pub fn turn_warp(clip: &Clip, rate_deg: f64) -> Clip {
    warp(clip, rate_deg, None)
}

/// `clip` turned at `rate_deg` deg/s with each frame's turn made about the foot planted
/// through it (`analysis`: the clip's contacts), so that foot stays where it is: in single
/// stance a planted foot does not move at all; in double support the turn is made about the
/// foot that stays planted longer and the other, about to lift, slides by the turn times the
/// distance between the feet; in flight about the root.
pub fn turn_warp_planted(clip: &Clip, rate_deg: f64, analysis: &ClipAnalysis) -> Clip {
    warp(clip, rate_deg, Some(analysis))
}

fn warp(clip: &Clip, rate_deg: f64, planted: Option<&ClipAnalysis>) -> Clip {
    let mut out = clip.clone();
    let jc = clip.joint_count;
    if clip.frames == 0 || jc == 0 {
        return out;
    }
    let dt = 1.0 / f64::from(clip.fps);
    let rate = rate_deg.to_radians();
    match planted {
        None => {
            let p0 = clip.translation(0, 0);
            let mut ground = Vec3::new(p0.x, 0.0, p0.z);
            for f in 0..clip.frames {
                let turn = crate::motion::rotation::yaw((rate * f as f64 * dt) as f32);
                let p = clip.translation(f, 0);
                out.translations[f * jc] = Vec3::new(ground.x, p.y, ground.z);
                out.rotations[f * jc] = (turn * clip.rotation(f, 0)).normalize();
                if f + 1 < clip.frames {
                    // This frame's step, turned by the heading at the middle of the step
                    // (second-order accurate: a constant-speed cycle closes its circle).
                    let step = clip.translation(f + 1, 0) - p;
                    let mid = crate::motion::rotation::yaw((rate * (f as f64 + 0.5) * dt) as f32);
                    let turned: Vec3 = mid * Vec3::new(step.x, 0.0, step.z);
                    ground += turned;
                }
            }
        }
        Some(a) => {
            // Frame f is placed by the rigid motion x -> R(theta_f) x + o_f of the ground plane;
            // from f to f + 1 it turns by the frame's angle about the pivot P (source
            // coordinates): o_{f+1} = o_f + R(theta_f) (P - R(d) P).
            let step_turn = crate::motion::rotation::yaw((rate * dt) as f32);
            let mut offset = Vec3::ZERO;
            for f in 0..clip.frames {
                let turn = crate::motion::rotation::yaw((rate * f as f64 * dt) as f32);
                let p = clip.translation(f, 0);
                let placed = turn * Vec3::new(p.x, 0.0, p.z) + offset;
                out.translations[f * jc] = Vec3::new(placed.x, p.y, placed.z);
                out.rotations[f * jc] = (turn * clip.rotation(f, 0)).normalize();
                if f + 1 < clip.frames {
                    let pivot = match pivot_foot(a, f) {
                        Some(side) => a.feet[f][side],
                        None => p,
                    };
                    let pivot = Vec3::new(pivot.x, 0.0, pivot.z);
                    offset += turn * (pivot - step_turn * pivot);
                }
            }
        }
    }
    out.name = format!("{} (turn {:+.0} deg/s)", clip.name, rate_deg);
    out
}

/// The foot planted from frame `f` to `f + 1` to turn about: the one in contact at both, or of
/// two the one whose contact lasts longer from `f`; `None` in flight.
fn pivot_foot(a: &ClipAnalysis, f: usize) -> Option<usize> {
    let n = a.contacts.len();
    let held = |side: usize| f + 1 < n && a.contacts[f][side] && a.contacts[f + 1][side];
    let lasts = |side: usize| (f..n).take_while(|&g| a.contacts[g][side]).count();
    match (held(0), held(1)) {
        (true, true) => Some(if lasts(1) > lasts(0) { 1 } else { 0 }),
        (true, false) => Some(0),
        (false, true) => Some(1),
        (false, false) => None,
    }
}

/// The frames of `clip` from `a` to `b` seconds (rounded to frames), as a clip that does not loop.
pub fn excerpt(clip: &Clip, a: f64, b: f64) -> Clip {
    let fps = f64::from(clip.fps);
    let last = clip.frames.saturating_sub(1);
    let f0 = ((a * fps).round() as usize).min(last);
    let f1 = ((b * fps).round() as usize).clamp(f0, last);
    let jc = clip.joint_count;
    Clip {
        name: clip.name.clone(),
        fps: clip.fps,
        frames: f1 - f0 + 1,
        joint_count: jc,
        rotations: clip.rotations[f0 * jc..(f1 + 1) * jc].to_vec(),
        translations: clip.translations[f0 * jc..(f1 + 1) * jc].to_vec(),
        looping: false,
    }
}

/// `frames` frames of `clip`, frame `f` sampled at `source_time(f)` seconds (every joint, the
/// root included: a time warp keeps a planted foot where it is).
fn resample(clip: &Clip, frames: usize, source_time: impl Fn(usize) -> f64) -> Clip {
    let jc = clip.joint_count;
    let mut rotations = Vec::with_capacity(frames * jc);
    let mut translations = Vec::with_capacity(frames * jc);
    for f in 0..frames {
        let t = source_time(f);
        for j in 0..jc {
            rotations.push(clip.sample_rotation(t, j));
            translations.push(clip.sample_translation(t, j));
        }
    }
    Clip {
        name: clip.name.clone(),
        fps: clip.fps,
        frames,
        joint_count: jc,
        rotations,
        translations,
        looping: clip.looping,
    }
}

/// `clip` played `scale` times as fast: the same strides at `scale` times the cadence, so
/// `scale` times the speed, and a planted foot stays planted (its contact just lasts `1 /
/// scale` as long). Stride length is not changed: that would need the legs solved again.
pub fn time_scale(clip: &Clip, scale: f64) -> Clip {
    if clip.frames < 2 || scale.is_nan() || scale <= 0.0 {
        return clip.clone();
    }
    let fps = f64::from(clip.fps);
    let frames = ((clip.frames - 1) as f64 / scale + 1e-9).floor() as usize + 1;
    resample(clip, frames, |f| f as f64 * scale / fps)
}

/// Source time reached after `t` s of a playback whose rate goes linearly from `from` to `to`
/// over `total` s.
fn ramped(t: f64, from: f64, to: f64, total: f64) -> f64 {
    from * t + (to - from) * t * t / (2.0 * total)
}

/// A start (`start`) or a stop made from one step of a walk and an idle:
/// - start: a crossfade from the idle's first pose to the step's first, then the step with its
///   playback rising from [`RAMP_FROM`] to the walk's own rate;
/// - stop: the step with its playback falling from the walk's rate to [`RAMP_FROM`], then a
///   crossfade from its last pose to the idle's first.
///
/// During the crossfade the root is placed so that one foot stays where it is (the hind foot
/// of a start, the front foot of a stop: [`held_foot`]); the other foot moves between the
/// idle's stance and the walk's, close to the ground (the crossfade does not lift it). The
/// crossfade's weight eases in from standing (`x^2`; a stop eases out), and it lasts as long
/// as the body then reaches the ramp's speed where it meets the step (`2 D / T = RAMP_FROM v`,
/// D the root's travel in it), within [`BLEND_MIN_S`]-[`BLEND_MAX_S`]: the root's speed goes
/// from 0 through the ramp to the walk's, with no stop between.
fn start_or_stop(step: &Clip, idle: &Clip, start: bool, skeleton: &Skeleton, map: &HumanoidMap) -> Clip {
    let fps = f64::from(step.fps);
    let jc = step.joint_count;
    let len = (step.frames.saturating_sub(1)) as f64 / fps;
    let ramp_total = 2.0 * len / (1.0 + RAMP_FROM);
    let ramp_frames = (ramp_total * fps).round().max(1.0) as usize;
    let ramp = if start {
        resample(step, ramp_frames + 1, |f| {
            ramped(f as f64 / fps, RAMP_FROM, 1.0, ramp_total).min(len)
        })
    } else {
        resample(step, ramp_frames + 1, |f| {
            ramped(f as f64 / fps, 1.0, RAMP_FROM, ramp_total).min(len)
        })
    };
    // The walk's frame next to the crossfade and the foot held there.
    let edge = if start { 0 } else { ramp.frames - 1 };
    let feet = joint_tracks(skeleton, &ramp, &[map.left_foot, map.right_foot]);
    let held = held_foot(&feet, &ramp, edge, start);
    let target = feet[edge][held].1;
    // The idle's first pose turned to the walk's heading there.
    let walk_root = ramp.rotation(edge, 0);
    let turn = crate::motion::rotation::yaw(
        crate::motion::heading::yaw_of(walk_root) - crate::motion::heading::yaw_of(idle.rotation(0, 0)),
    );
    // The pose at crossfade weight w (1 = the walk's), its root placed to hold the foot.
    let pose = |w: f32, rotations: &mut Vec<glam::Quat>, translations: &mut Vec<Vec3>| {
        for j in 0..jc {
            let (idle_r, idle_t) = if j == 0 {
                let t = idle.translation(0, 0);
                let e = ramp.translation(edge, 0);
                ((turn * idle.rotation(0, 0)).normalize(), Vec3::new(e.x, t.y, e.z))
            } else {
                (idle.rotation(0, j), idle.translation(0, j))
            };
            rotations.push(slerp(idle_r, ramp.rotation(edge, j), w).normalize());
            translations.push(idle_t.lerp(ramp.translation(edge, j), w));
        }
    };
    let blended = |weights: &[f32]| {
        let mut c = Clip {
            name: step.name.clone(),
            fps: step.fps,
            frames: weights.len(),
            joint_count: jc,
            rotations: Vec::with_capacity(weights.len() * jc),
            translations: Vec::with_capacity(weights.len() * jc),
            looping: false,
        };
        for &w in weights {
            pose(w, &mut c.rotations, &mut c.translations);
        }
        let tracks = joint_tracks(skeleton, &c, &[map.left_foot, map.right_foot]);
        for (k, f) in tracks.iter().enumerate() {
            let d = target - f[held].1;
            c.translations[k * jc] += Vec3::new(d.x, 0.0, d.z);
        }
        c
    };
    // The root's travel through the crossfade and the walk's speed where it meets it.
    let ends = blended(&[0.0, 1.0]);
    let travel = f64::from(
        (ends.translation(1, 0) - ends.translation(0, 0))
            .with_y(0.0)
            .length(),
    );
    let k = (0.1 * fps).round().max(1.0) as usize;
    let (a, b) = if start {
        (0, k.min(step.frames - 1))
    } else {
        (step.frames - 1 - k.min(step.frames - 1), step.frames - 1)
    };
    let v = f64::from(
        (step.translation(b, 0) - step.translation(a, 0))
            .with_y(0.0)
            .length(),
    ) * fps
        / (b - a).max(1) as f64;
    let blend_s = if v > 1e-6 {
        (2.0 * travel / (RAMP_FROM * v)).clamp(BLEND_MIN_S, BLEND_MAX_S)
    } else {
        BLEND_MIN_S
    };
    let blend_frames = (blend_s * fps).round().max(1.0) as usize;
    // Start: k = 0 is the idle, the walk's frame follows the last; stop: the walk's frame
    // precedes k = 0, the last is the idle.
    let weights: Vec<f32> = (0..blend_frames)
        .map(|k| {
            let x = if start {
                k as f64 / blend_frames as f64
            } else {
                1.0 - (k + 1) as f64 / blend_frames as f64
            };
            (x * x) as f32
        })
        .collect();
    let blend = blended(&weights);
    let (first, second) = if start { (&blend, &ramp) } else { (&ramp, &blend) };
    let mut rotations = first.rotations.clone();
    rotations.extend_from_slice(&second.rotations);
    let mut translations = first.translations.clone();
    translations.extend_from_slice(&second.translations);
    let mut frames = first.frames + second.frames;
    if !start {
        // A stop ends standing for a while, its last pose held: that standing is an
        // interval of the stop's own clip, so what follows the stop in its clip is standing,
        // and standing's neighbours are the set's other standing intervals (its turns on the
        // spot, its start). Ended at the crossfade's last frame, the stop was one walking
        // interval whose neighbours were walks and runs: of RobotExpressive's 22 moving
        // intervals, one (a -60 deg/s turn) had a standing neighbour.
        let hold = (STOP_HOLD_S * fps).round() as usize;
        let last = (frames - 1) * jc;
        for _ in 0..hold {
            rotations.extend_from_within(last..last + jc);
            translations.extend_from_within(last..last + jc);
        }
        frames += hold;
    }
    Clip {
        name: step.name.clone(),
        fps: step.fps,
        frames,
        joint_count: jc,
        rotations,
        translations,
        looping: false,
    }
}

/// How long a synthesized stop stands at its end, s (at least the shortest interval, 0.2 s).
pub const STOP_HOLD_S: f64 = 0.5;

/// The foot held through a crossfade at frame `edge` of `step`: for a start (`start`) the
/// hind foot (along the step's travel), which stays while the body moves over it and the other
/// foot comes forward into the step's first stance; for a stop the front foot, which the step
/// has just put down and the body comes to stand over.
fn held_foot(feet: &[Vec<(glam::Quat, Vec3)>], step: &Clip, edge: usize, start: bool) -> usize {
    let a = step.translation(0, 0);
    let b = step.translation(step.frames - 1, 0);
    let along = |side: usize| {
        let p = feet[edge][side].1;
        (p.x - a.x) * (b.x - a.x) + (p.z - a.z) * (b.z - a.z)
    };
    let left_ahead = along(0) >= along(1);
    // left = 0, right = 1
    usize::from(left_ahead == start)
}

/// The rates to make for the straight cycles: those no kept interval turns at.
/// `kept`: the turn rate of every kept interval of the set, deg/s.
pub fn missing_rates(kept: &[f64]) -> Vec<f64> {
    TURN_RATES_DEG
        .iter()
        .copied()
        .filter(|&rate| !kept.iter().any(|&t| (t - rate).abs() <= COVERED_DEG))
        .collect()
}

/// The in-place rates a set lacks: those no kept interval slower than `still` m/s turns at.
/// `kept`: `(speed, turn rate)` of every kept interval.
pub fn missing_in_place_rates(kept: &[(f64, f64)], still: f64) -> Vec<f64> {
    let turns: Vec<f64> = kept.iter().filter(|k| k.0 < still).map(|k| k.1).collect();
    TURN_IN_PLACE_DEG
        .iter()
        .copied()
        .filter(|&rate| {
            !turns
                .iter()
                .any(|&t| t.signum() == rate.signum() && t.abs() >= MIN_IN_PLACE_DEG)
        })
        .collect()
}

/// A kept interval slower than the still speed turning at least this is a turn on the spot.
pub const MIN_IN_PLACE_DEG: f64 = 15.0;

/// Whether a set whose straight forward cycles travel at `speeds` m/s has several speeds
/// ([`SEVERAL_SPEEDS`] distinct ones): then no speed variants are made.
pub fn has_several_speeds(speeds: &[f64]) -> bool {
    let mut sorted: Vec<f64> = speeds.iter().copied().filter(|s| *s > 0.0).collect();
    sorted.sort_by(f64::total_cmp);
    let mut distinct = 0;
    let mut last = f64::NEG_INFINITY;
    for s in sorted {
        if s > last * DISTINCT_SPEED {
            distinct += 1;
            last = s;
        }
    }
    distinct >= SEVERAL_SPEEDS
}

/// The scales to make of a straight cycle at `speed`: those no kept straight forward
/// interval (`kept` speeds) is within [`COVERED_SPEED`] of.
pub fn missing_scales(speed: f64, kept: &[f64]) -> Vec<f64> {
    SPEED_SCALES
        .iter()
        .copied()
        .filter(|&s| {
            !kept
                .iter()
                .any(|&k| (k - s * speed).abs() <= COVERED_SPEED * s * speed)
        })
        .collect()
}

/// Mean speed and turn rate of a clip's intervals, or None when it has none.
pub fn mean_motion(intervals: &[Interval]) -> Option<(f64, f64)> {
    if intervals.is_empty() {
        return None;
    }
    let n = intervals.len() as f64;
    let speed = intervals.iter().map(|i| i.speed).sum::<f64>() / n;
    let turn = intervals.iter().map(|i| i.turn_rate).sum::<f64>() / n;
    Some((speed, turn))
}

/// Whether a clip of this mean motion is a straight forward cycle to make turns of.
pub fn is_straight_cycle(clip: &Clip, speed: f64, turn: f64) -> bool {
    clip.looping && speed > 0.2 && turn.abs() < STRAIGHT_DEG
}

/// The steadiest straight part of a clip that does not loop (a take that starts, walks and
/// stops): the longest run of consecutive forward steps (`intervals`, in clip order, each
/// starting where the last ended) that each turn less than [`STRAIGHT_DEG`], travel faster
/// than 0.2 m/s, and whose speeds stay within [`STEADY_SPEED`] of each other; at least
/// [`MIN_STEADY_STEPS`] steps. Returns the indices of its first and last step.
pub fn steady_run(intervals: &[Interval]) -> Option<(usize, usize)> {
    let ok = |i: &Interval| i.travel.is_forward() && i.turn_rate.abs() < STRAIGHT_DEG && i.speed > 0.2;
    let mut best: Option<(usize, usize)> = None;
    for a in 0..intervals.len() {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for b in a..intervals.len() {
            let it = &intervals[b];
            if !ok(it) || (b > a && (it.start - intervals[b - 1].end).abs() > 1e-6) {
                break;
            }
            lo = lo.min(it.speed);
            hi = hi.max(it.speed);
            if hi > lo * STEADY_SPEED {
                break;
            }
            let long = |(s, e): (usize, usize)| intervals[e].end - intervals[s].start;
            if b + 1 - a >= MIN_STEADY_STEPS && best.is_none_or(|x| long((a, b)) > long(x) + 1e-9) {
                best = Some((a, b));
            }
        }
    }
    best
}
/// Speeds of the steps of a steady run differ by at most this factor.
pub const STEADY_SPEED: f64 = 1.5;
/// A steady run has at least this many steps.
pub const MIN_STEADY_STEPS: usize = 2;

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;
    use stride_test::stride_test;

    /// A root walking straight along +Z at 1.2 m/s with a sideways sway, one joint below.
    fn straight(frames: usize) -> Clip {
        let fps = 30.0;
        let mut rotations = Vec::new();
        let mut translations = Vec::new();
        for f in 0..frames {
            let t = f as f32 / fps;
            rotations.push(Quat::IDENTITY);
            translations.push(Vec3::new(0.03 * libm::sinf(t * 6.0), 0.9, 1.2 * t));
            rotations.push(Quat::from_rotation_x(0.2 * libm::sinf(t * 6.0)));
            translations.push(Vec3::new(0.1, -0.4, 0.0));
        }
        let mut c = Clip::imported("walk".into(), fps, frames, 2, rotations, translations).unwrap();
        c.looping = true;
        c
    }

    #[stride_test]
    fn a_warped_cycle_turns_at_its_rate_on_a_circle_of_its_speed() {
        let clip = straight(91); // 3 s
        let warped = turn_warp(&clip, 60.0);
        // The heading after 3 s: 180 degrees to the left.
        let yaw = crate::motion::heading::yaw_of(warped.rotation(90, 0)) as f64;
        assert!(
            (yaw.abs().to_degrees() - 180.0).abs() < 0.5,
            "{}",
            yaw.to_degrees()
        );
        // Half a circle of radius v / w = 1.2 / (pi / 3): the root ends 2 r to the side.
        let r = 1.2 / 60f64.to_radians();
        let end = warped.translation(90, 0);
        let start = warped.translation(0, 0);
        let across = ((end.x - start.x) as f64).hypot((end.z - start.z) as f64);
        assert!((across - 2.0 * r).abs() < 0.05, "{across} against {}", 2.0 * r);
        // Height, pose below the root and the clip's length unchanged.
        assert_eq!(warped.frames, clip.frames);
        for f in 0..clip.frames {
            assert_eq!(warped.translation(f, 0).y, clip.translation(f, 0).y);
            assert_eq!(warped.rotation(f, 1), clip.rotation(f, 1));
            assert_eq!(warped.translation(f, 1), clip.translation(f, 1));
        }
        assert!(warped.validate().is_ok());
    }

    #[stride_test]
    fn no_turn_is_the_clip_itself() {
        let clip = straight(31);
        let warped = turn_warp(&clip, 0.0);
        for f in 0..clip.frames {
            assert!((warped.translation(f, 0) - clip.translation(f, 0)).length() < 1e-5);
        }
    }

    #[stride_test]
    fn only_rates_the_set_lacks_are_made() {
        assert_eq!(missing_rates(&[0.0, 2.0]), TURN_RATES_DEG.to_vec());
        // A walk turning 28 deg/s left covers +30, one turning 50 deg/s right covers -60.
        assert_eq!(missing_rates(&[0.0, 28.0, -50.0]), vec![-30.0, 60.0]);
        assert!(missing_rates(&TURN_RATES_DEG).is_empty());
    }
}
