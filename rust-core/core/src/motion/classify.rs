//! What a clip is, measured rather than read from its name: standing, locomotion (its speed and
//! its direction of travel relative to the facing), turning (in place or while walking, its
//! rate), a fall (the hips drop and stay down) or another action (a jump, an attack, a dance, a
//! roll: the feet do not take turns, or the body travels without them).
//!
//! Every threshold is relative to the skeleton's leg length (hips height above the lower foot in
//! the bind pose), so the same rule serves a 0.5 m cartoon and a 0.9 m mocap actor. The figures
//! that chose them are in `docs/motion.md` ("Clip classes").

use std::fmt;

use serde::Serialize;
use serde_json::Value;

use super::analysis::{ClipAnalysis, LEFT, RIGHT};
use super::clip::Clip;
use super::heading::yaw_of;
use super::humanoid::HumanoidMap;
use super::kinematics::joint_tracks;
use super::skeleton::Skeleton;
use super::types::Travel;
use crate::geometry::angles::wrap_pi;
use crate::io::json_path::JsonPath;
use crate::io::json_reader::{variant_index, FromJson};
use crate::io::json_writer::{JsonWriter, ToJson};

/// Below this ground speed (leg lengths per second) a clip or an interval stands still: 0.1 m/s
/// for a 0.9 m leg. Idles and emotes measure 0.00-0.02 leg/s, the slowest locomotion 0.19 (CMU
/// 131_02, mostly standing), walks 0.84 and more (`docs/motion.md`).
pub const STILL_SPEED_FACTOR: f64 = 0.12;
/// Below this turn rate (deg/s) a clip does not turn: straight clips measure 1.6 deg/s at most,
/// the default character's turning clips 10-60 deg/s (its 10 deg/s sprints stay locomotion).
pub const TURN_RATE_DEG_S: f64 = 15.0;
/// A clip whose hips end lower than they started by this many leg lengths is a fall (a
/// death): deaths drop 0.54-0.95, walks 0.00, starts and stops 0.04; crouched walks start low and
/// do not drop.
pub const FALL_DROP_FACTOR: f64 = 0.35;
/// The lower ankle must be lower than the other by this many leg lengths to take over as the
/// stance foot; a change of stance foot is a step.
pub const STANCE_SWITCH_FACTOR: f32 = 0.03;
/// Both ankles this many leg lengths above the clip's ground: the character is in the air.
pub const FLIGHT_FACTOR: f32 = 0.15;
/// In the air this long (s) without taking turns on the feet, or without travelling: a jump.
/// Standing clips measure 0 s in the air.
pub const MIN_FLIGHT_S: f64 = 0.1;
/// The share of the root's travel, over the frames with a foot in contact, that the planted
/// foot slides along with it, above which the root travels without the feet (a slide, a
/// knock-back, a root-driven dodge). Planted walks and runs measure 0-0.19, the shuffling start
/// and stop of CMU 131_02 0.44, dodges 0.83-1.
pub const UNMATCHED_TRAVEL_SHARE: f64 = 0.5;
/// Within this many degrees of the way the character looks a step is forward; within
/// [`BACKWARD_CONE_DEG`] of straight back it is backward; otherwise sideways (a strafe).
pub const FORWARD_CONE_DEG: f64 = 30.0;
pub const BACKWARD_CONE_DEG: f64 = 60.0;

/// The class of a clip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClipClass {
    /// Standing: neither travels nor turns.
    Idle,
    /// Walking or running straight, in some direction.
    Locomotion,
    /// Turning, in place or while walking.
    Turn,
    /// The hips drop and stay down (deaths, falls, lying down).
    Fall,
    /// Not stepping: jumps, attacks, dances, rolls.
    Action,
}

impl ClipClass {
    pub const NAMES: [&'static str; 5] = ["idle", "locomotion", "turn", "fall", "action"];

    pub fn name(self) -> &'static str {
        ClipClass::NAMES[self as usize]
    }

    /// Whether the class is kept in the database without a manifest's say.
    pub fn is_locomotion(self) -> bool {
        matches!(self, ClipClass::Locomotion | ClipClass::Turn)
    }
}

impl FromJson for ClipClass {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let all = [
            ClipClass::Idle,
            ClipClass::Locomotion,
            ClipClass::Turn,
            ClipClass::Fall,
            ClipClass::Action,
        ];
        Ok(all[variant_index(value, at, &ClipClass::NAMES)?])
    }
}

impl ToJson for ClipClass {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(self.name());
    }
}

/// What was measured on a clip (over one cycle for a loop).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClipMeasures {
    /// Seconds measured.
    pub duration: f64,
    pub leg_length: f64,
    /// Net ground travel in the facing frame / duration, m/s.
    pub speed: f64,
    /// Its components along the hips' heading and to its left, m/s.
    pub forward_mps: f64,
    pub left_mps: f64,
    /// Mean yaw of the head relative to the hips (each against its bind pose), degrees: where
    /// the character looks, relative to the heading the controller steers.
    pub look_offset_deg: f64,
    /// Direction of the travel relative to where the character looks, degrees (0 forward,
    /// 90 left, ±180 back), and its class.
    pub direction_deg: f64,
    pub travel: Travel,
    /// Heading change / duration, deg/s, positive = left.
    pub turn_rate: f64,
    /// Hips height at the start minus at the end, metres (positive = lower at the end).
    pub hips_drop: f64,
    /// Lowest height of the head above the hips, in leg lengths (negative: the body turns
    /// over, as in a roll or a dive); `None` without a head joint.
    pub head_over_hips: Option<f64>,
    /// Changes of stance foot (the lower ankle), over the whole analysed clip.
    pub steps: usize,
    /// Seconds with both ankles off the ground, over the whole analysed clip.
    pub flight_s: f64,
    /// Over the frames with a foot in contact and the root moving faster than the still speed,
    /// the share of the root's travel that the planted foot slides along; `None` when no such
    /// frame exists (standing, or no foot ever planted by the contact rule).
    pub unmatched_travel: Option<f64>,
}

/// A clip's class, what it was measured from, and why, in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Classification {
    pub class: ClipClass,
    pub measures: ClipMeasures,
    /// Why the measurement gave this class ("fall: the hips drop 0.71 m (0.56 leg lengths)").
    pub why: String,
}

impl Classification {
    /// Whether the clip is kept without a manifest's say: straight or turning locomotion that
    /// travels forward (a backward or sideways clip would be played as forward by a controller
    /// that commands a forward speed).
    pub fn kept_by_default(&self) -> bool {
        self.class.is_locomotion() && self.measures.travel == Travel::Forward
    }

    /// One line for `stride motion inspect`: class, speed, direction, turn rate.
    pub fn summary(&self) -> String {
        let m = &self.measures;
        format!(
            "{:<10} {:.2} m/s {} ({:+.0} deg), turns {:+.1} deg/s",
            self.class.name(),
            m.speed,
            m.travel.name(),
            m.direction_deg,
            m.turn_rate
        )
    }
}

impl fmt::Display for Classification {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.summary())
    }
}

/// The direction of a ground displacement `[dx, dz]` (world x, z) seen from a character facing
/// `facing` (radians, 0 = +Z, positive = left): degrees from the facing (+ = left) and its
/// travel class. Displacements shorter than `still` metres count as forward (turning in place).
pub fn direction_of(d: [f64; 2], facing: f64, still: f64) -> (f64, Travel) {
    let (sin, cos) = libm::sincos(facing);
    let forward = d[0] * sin + d[1] * cos;
    let left = d[0] * cos - d[1] * sin;
    if libm::hypot(forward, left) < still {
        return (0.0, Travel::Forward);
    }
    let deg = libm::atan2(left, forward).to_degrees();
    let travel = if deg.abs() <= FORWARD_CONE_DEG {
        Travel::Forward
    } else if deg.abs() >= 180.0 - BACKWARD_CONE_DEG {
        Travel::Backward
    } else if deg > 0.0 {
        Travel::Left
    } else {
        Travel::Right
    };
    (deg, travel)
}

/// The travel direction of the part of a clip between `start` and `end` seconds: its root
/// displacement against the heading half-way through (a turning step travels along it) turned
/// by `look_offset` (radians, [`ClipMeasures::look_offset_deg`]). A step slower than the
/// still speed is forward.
pub fn interval_travel(analysis: &ClipAnalysis, fps: f32, start: f64, end: f64, look_offset: f64) -> Travel {
    let n = analysis.frames();
    if n == 0 {
        return Travel::Forward;
    }
    // Linear interpolation between frames (as `intervals::interpolate`, which imports this).
    let at = |t: f64| {
        let x = (t * fps as f64).clamp(0.0, (n - 1) as f64);
        let a = (x.floor() as usize).min(n - 1);
        let b = (a + 1).min(n - 1);
        let s = x - a as f64;
        let (p, q) = (analysis.ground[a], analysis.ground[b]);
        let heading = analysis.heading[a] * (1.0 - s) + analysis.heading[b] * s;
        (
            [p[0] * (1.0 - s) + q[0] * s, p[1] * (1.0 - s) + q[1] * s],
            heading,
        )
    };
    let ((a, _), (b, _), (_, heading)) = (at(start), at(end), at(0.5 * (start + end)));
    let still = STILL_SPEED_FACTOR * analysis.leg_length as f64 * (end - start).max(0.0);
    direction_of([b[0] - a[0], b[1] - a[1]], heading + look_offset, still).1
}

/// Measures and classifies a prepared clip (root motion in place, loops unrolled). `period` is
/// the cycle length of an unrolled loop: speed, direction and turn rate are measured over one
/// cycle, the steps and the time in the air over the whole analysed clip.
pub fn classify(
    skeleton: &Skeleton,
    map: &HumanoidMap,
    clip: &Clip,
    analysis: &ClipAnalysis,
    period: Option<f64>,
) -> Classification {
    let measures = measure(skeleton, map, clip, analysis, period);
    let (class, why) = decide(&measures);
    Classification { class, measures, why }
}

fn measure(
    skeleton: &Skeleton,
    map: &HumanoidMap,
    clip: &Clip,
    analysis: &ClipAnalysis,
    period: Option<f64>,
) -> ClipMeasures {
    let n = analysis.frames();
    let fps = clip.fps as f64;
    let leg = analysis.leg_length as f64;
    // A loop is measured over one cycle from its middle to the middle of the second (unrolled)
    // cycle: the heading is smoothed over +-0.5 s, and at the clip's ends the window shrinks,
    // so a heading read at frame 0 still swings with the pelvis (a 6 m/s sprint showed a
    // 11 deg/s "turn" from frame 0 to the end of the first cycle).
    let (first, last) = match period {
        Some(p) => {
            let cycle = (p * fps).round() as usize;
            let first = cycle / 2;
            (
                first.min(n.saturating_sub(1)),
                (first + cycle).min(n.saturating_sub(1)),
            )
        }
        None => (0, n.saturating_sub(1)),
    };
    let duration = ((last - first) as f64 / fps).max(1e-9);
    let head = map.head.unwrap_or(map.hips);
    let tracks = joint_tracks(skeleton, clip, &[map.hips, head]);
    // Where the head looks, relative to the hips: a strafe whose hips turn into the run while
    // the head keeps looking ahead is measured against the head.
    let bind = skeleton.bind_world();
    let (hips_bind, head_bind) = (bind[map.hips].0.inverse(), bind[head].0.inverse());
    let look_offset = if n > 0 {
        (first..=last)
            .map(|f| {
                let hips = yaw_of(tracks[f][0].0 * hips_bind) as f64;
                let head = yaw_of(tracks[f][1].0 * head_bind) as f64;
                wrap_pi(head - hips)
            })
            .sum::<f64>()
            / (last - first + 1) as f64
    } else {
        0.0
    };
    // Travel summed in the heading frame of each frame: a circle walked forward stays forward.
    let (mut forward, mut left) = (0.0, 0.0);
    for f in first + 1..=last {
        let (a, b) = (analysis.ground[f - 1], analysis.ground[f]);
        let h = 0.5 * (analysis.heading[f - 1] + analysis.heading[f]);
        let (sin, cos) = libm::sincos(h);
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        forward += dx * sin + dz * cos;
        left += dx * cos - dz * sin;
    }
    let speed = libm::hypot(forward, left) / duration;
    let (direction_deg, travel) = if speed < STILL_SPEED_FACTOR * leg {
        (0.0, Travel::Forward)
    } else {
        // In the heading frame world x is the left, z the forward component.
        direction_of([left, forward], look_offset, 0.0)
    };
    let turn_rate = if n > 0 {
        (analysis.heading[last] - analysis.heading[first]).to_degrees() / duration
    } else {
        0.0
    };
    let hips: Vec<f64> = tracks.iter().map(|t| t[0].1.y as f64).collect();
    let h0 = hips.first().copied().unwrap_or(0.0);
    let hips_drop = h0 - hips.last().copied().unwrap_or(h0);
    let head_over_hips = map.head.map(|_| {
        tracks
            .iter()
            .map(|t| (t[1].1.y - t[0].1.y) as f64 / leg)
            .fold(f64::INFINITY, f64::min)
    });
    let (steps, flight_frames, unmatched) =
        feet_measures(analysis, STILL_SPEED_FACTOR * leg / fps, leg as f32);
    ClipMeasures {
        duration,
        leg_length: leg,
        speed,
        forward_mps: forward / duration,
        left_mps: left / duration,
        look_offset_deg: look_offset.to_degrees(),
        direction_deg,
        travel,
        turn_rate,
        hips_drop,
        head_over_hips,
        steps,
        flight_s: flight_frames as f64 / fps,
        unmatched_travel: unmatched,
    }
}

/// Stance changes, frames in the air, and the share of the travel the feet do not explain: over
/// the frames with a foot in contact ([`ClipAnalysis::contacts`]) whose root step is longer
/// than `still_step` metres (standing sway is noise), the planted foot's own sliding (the least
/// of the feet in contact) over the root's travel.
fn feet_measures(analysis: &ClipAnalysis, still_step: f64, leg: f32) -> (usize, usize, Option<f64>) {
    let feet = &analysis.feet;
    let ground = analysis.ground_height;
    let Some(first) = feet.first() else {
        return (0, 0, None);
    };
    let mut stance = if first[LEFT].y <= first[RIGHT].y {
        LEFT
    } else {
        RIGHT
    };
    let (mut steps, mut flight) = (0, 0);
    let (mut planted, mut slid) = (0.0f64, 0.0f64);
    for f in 1..feet.len() {
        let other = 1 - stance;
        if feet[f][other].y + STANCE_SWITCH_FACTOR * leg < feet[f][stance].y {
            stance = other;
            steps += 1;
        }
        if feet[f][LEFT].y - ground > FLIGHT_FACTOR * leg && feet[f][RIGHT].y - ground > FLIGHT_FACTOR * leg {
            flight += 1;
        }
        let (a, b) = (analysis.ground[f - 1], analysis.ground[f]);
        let root = libm::hypot(b[0] - a[0], b[1] - a[1]);
        if root < still_step {
            continue;
        }
        let slide = [LEFT, RIGHT]
            .into_iter()
            .filter(|&side| analysis.contacts[f][side])
            .map(|side| {
                let d = feet[f][side] - feet[f - 1][side];
                libm::hypot(d.x as f64, d.z as f64)
            })
            .fold(f64::INFINITY, f64::min);
        if slide.is_finite() {
            planted += root;
            slid += slide.min(root);
        }
    }
    (steps, flight, (planted > 0.0).then(|| slid / planted))
}

/// The class from the measures, in a fixed order: a fall first (a death may also spin), then
/// jumps and dips, then standing still, then clips whose feet do not step or do not carry the
/// body, then turns and straight locomotion.
fn decide(m: &ClipMeasures) -> (ClipClass, String) {
    let leg = m.leg_length;
    let legs = |x: f64| x / leg;
    if m.hips_drop > FALL_DROP_FACTOR * leg {
        return (
            ClipClass::Fall,
            format!(
                "fall: the hips drop {:.2} m ({:.2} leg lengths)",
                m.hips_drop,
                legs(m.hips_drop)
            ),
        );
    }
    let still = m.speed < STILL_SPEED_FACTOR * leg;
    let turning = m.turn_rate.abs() >= TURN_RATE_DEG_S;
    if m.flight_s >= MIN_FLIGHT_S && (m.steps < 2 || still) {
        return (
            ClipClass::Action,
            format!(
                "a jump: both feet leave the ground together ({:.2} s in the air, {} change(s) of stance foot, travels {:.2} m/s)",
                m.flight_s, m.steps, m.speed
            ),
        );
    }
    if still && !turning {
        return (
            ClipClass::Idle,
            format!(
                "idle: the root travels {:.2} m/s and turns {:+.1} deg/s",
                m.speed, m.turn_rate
            ),
        );
    }
    if let Some(low) = m.head_over_hips.filter(|&h| h < 0.0) {
        return (
            ClipClass::Action,
            format!(
                "the body turns over: the head goes {:.2} leg lengths below the hips (a roll, a dive)",
                -low
            ),
        );
    }
    if m.steps < 2 {
        return (
            ClipClass::Action,
            format!(
                "no alternating foot contacts ({} change(s) of stance foot)",
                m.steps
            ),
        );
    }
    if let Some(share) = m.unmatched_travel.filter(|&u| u > UNMATCHED_TRAVEL_SHARE) {
        return (
            ClipClass::Action,
            format!(
                "travel does not match the feet: the planted foot slides along {:.0}% of the root's travel",
                100.0 * share
            ),
        );
    }
    let moving = format!("{:.2} m/s {}", m.speed, m.travel.name());
    if turning {
        let how = if still {
            "in place".to_string()
        } else {
            format!("while walking {moving}")
        };
        return (ClipClass::Turn, format!("turns {:+.1} deg/s {how}", m.turn_rate));
    }
    (ClipClass::Locomotion, format!("travels {moving}"))
}

#[cfg(test)]
#[path = "classify_tests.rs"]
pub(crate) mod tests;
