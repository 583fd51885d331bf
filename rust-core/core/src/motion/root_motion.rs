//! Root motion for clips that do not carry it. Most game packs animate in place: the hips
//! bob but never travel. Two ways to put the travel back into joint 0's translation:
//! - from the planted feet: at every frame the lower foot is the stance foot and must not
//!   move in the world, so the root moves by minus that foot's horizontal motion;
//! - from a given speed and turn rate (manifest or glTF `extras`): straight or circular
//!   travel at a constant rate.

use glam::Vec3;
use serde::Serialize;

use super::clip::Clip;
use super::humanoid::HumanoidMap;
use super::kinematics::joint_tracks;
use super::skeleton::Skeleton;

/// Where a clip's root motion came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RootMotionSource {
    /// The clip moves its root itself.
    Clip,
    /// Inferred from the planted feet.
    Feet,
    /// Given speed / turn rate (manifest or glTF extras).
    Given,
}

impl crate::io::json_reader::FromJson for RootMotionSource {
    fn from_json(value: &serde_json::Value, at: &crate::io::json_path::JsonPath) -> crate::Result<Self> {
        let all = [
            RootMotionSource::Clip,
            RootMotionSource::Feet,
            RootMotionSource::Given,
        ];
        Ok(all[crate::io::json_reader::variant_index(value, at, &["clip", "feet", "given"])?])
    }
}

/// A clip whose root travels less than this (metres) from its first position, and whose root
/// ends turned by less than [`IN_PLACE_MAX_TURN_DEG`] from where it started, is "in place".
/// (The turn is the yaw of the rotation from the first to the last frame, so a pelvis that
/// swings within the cycle, or a joint whose own axes are not upright, does not count.)
pub const IN_PLACE_MAX_TRAVEL_M: f32 = 0.05;
pub const IN_PLACE_MAX_TURN_DEG: f32 = 5.0;

pub fn is_in_place(clip: &Clip) -> bool {
    if clip.frames < 2 {
        return true;
    }
    let p0 = clip.translation(0, 0);
    let travel_ok = (0..clip.frames).all(|f| {
        let d = clip.translation(f, 0) - p0;
        (d.x * d.x + d.z * d.z).sqrt() < IN_PLACE_MAX_TRAVEL_M
    });
    let turn = clip.rotation(clip.frames - 1, 0) * clip.rotation(0, 0).inverse();
    travel_ok && super::heading::yaw_of(turn).to_degrees().abs() < IN_PLACE_MAX_TURN_DEG
}

/// How far a landing foot may still move forward in a frame, as a share of the clip's mean
/// travel per frame, and be taken as the stance foot at once. Measured (`--runs 60 --seed 1`,
/// docs/walk.md section 9): at 0.25 RobotExpressive's path-length ratio fell to 1.15 / 1.33 /
/// 1.46, but KayKit's walks, whose landing feet creep forward by up to a frame's travel, changed
/// speed by up to 11%, lost their speed variants, and their trained policy no longer beat the
/// greedy baseline; at 1.0 KayKit's clips are inferred as before.
const SWING_SHARE: f32 = 1.0;

/// Adds to joint 0 the travel that keeps the stance foot still. The stance foot is the lower
/// ankle, switching only when the other one is lower by more than 1 cm (hysteresis, so two
/// nearly level feet in double support do not flicker) and no longer moving the way the
/// character travels; in flight (both ankles well above the ground) the last travel continues.
///
/// Why the second condition: a foot that lands still swinging forward (a stylised walk, feet
/// that are IK targets), while the other still pushes back, is the lower one before it bears
/// the weight, and taking it as the stance carried the root back by up to 0.24 m within a step
/// (RobotExpressive's walk, Quaternius' and CesiumMan's): the character was seen to jump back at
/// every step. The way it travels is what the lower-foot rule alone infers over the whole clip;
/// a clip that ends where it began (a turn, a shuffle) keeps that rule's result. The stance foot
/// is still planted exactly, so contacts and cuts are found as before.
pub fn infer_from_feet(skeleton: &Skeleton, map: &HumanoidMap, clip: &Clip) -> Clip {
    let tracks = joint_tracks(skeleton, clip, &[map.left_foot, map.right_foot]);
    let lower_only = stance_travel(skeleton, map, clip, &tracks, None);
    let total = lower_only.iter().fold(Vec3::ZERO, |a, &s| a + s);
    let per_frame = total.length() / clip.frames.max(2) as f32;
    // Travel of under a millimetre a frame has no direction to keep to.
    let steps = if per_frame > 1e-3 {
        // A landing foot that creeps forward by less than a frame's mean travel is taken as it
        // lands, as before: only a swing carries the root back.
        let dir = total / total.length();
        stance_travel(skeleton, map, clip, &tracks, Some((dir, SWING_SHARE * per_frame)))
    } else {
        lower_only
    };
    with_travel(clip, &steps)
}

/// [`infer_from_feet`] with the inferred travel averaged over [`SMOOTHING_S`] each way:
/// `(played, exact)`, the clip to play and the one whose stance foot is planted exactly, on
/// which contacts are found (`motion/prepare.rs`).
///
/// Why: frame by frame the lower foot is not always the one bearing the weight, and each
/// switch of the stance foot makes the root surge and stop: KayKit MovementAdvanced's walk,
/// inferred exactly, moved its root at up to 2.7 m/s and back by 4 cm in 0.1 s within a
/// 0.7 m/s walk, and a walk through a sparse layout covered 24.9 m where its path averaged over
/// 1 s is 19.4 m. Averaged, the travel keeps its sum (exactly round a loop; a take that does not
/// loop averages over fewer steps at its ends) and its pace within the step; a planted foot
/// then slides a little under the averaged root, which is what the foot lock holds
/// (`sim/foot_lock.rs`).
pub fn infer_from_feet_smoothed(skeleton: &Skeleton, map: &HumanoidMap, clip: &Clip) -> (Clip, Clip) {
    let exact = infer_from_feet(skeleton, map, clip);
    let steps: Vec<Vec3> = (1..clip.frames)
        .map(|f| {
            let i = f * clip.joint_count;
            let step = (exact.translations[i] - clip.translations[i])
                - (exact.translations[i - clip.joint_count] - clip.translations[i - clip.joint_count]);
            Vec3::new(step.x, 0.0, step.z)
        })
        .collect();
    let half = (SMOOTHING_S * clip.fps).round() as usize;
    let played = with_travel(clip, &smoothed(&steps, half, clip.looping));
    (played, exact)
}

/// `clip` with `steps` (the root's travel at each frame from 1 on) added to joint 0.
fn with_travel(clip: &Clip, steps: &[Vec3]) -> Clip {
    let mut out = clip.clone();
    let mut offset = Vec3::ZERO;
    for (f, step) in (1..clip.frames).zip(steps) {
        offset += *step;
        out.translations[f * clip.joint_count] += offset;
    }
    out
}

/// Half the width of the window the inferred travel is averaged over, s.
pub const SMOOTHING_S: f32 = 0.05;

/// `steps` averaged over `half` steps each way: round the loop when `looping` (so the sum is
/// kept), else over the steps there are at the ends.
fn smoothed(steps: &[Vec3], half: usize, looping: bool) -> Vec<Vec3> {
    let n = steps.len();
    if n == 0 || half == 0 {
        return steps.to_vec();
    }
    (0..n)
        .map(|k| {
            let mut sum = Vec3::ZERO;
            let mut count = 0.0f32;
            for d in 0..=2 * half {
                let j = k as isize + d as isize - half as isize;
                let j = if looping {
                    j.rem_euclid(n as isize) as usize
                } else if j < 0 || j >= n as isize {
                    continue;
                } else {
                    j as usize
                };
                sum += steps[j];
                count += 1.0;
            }
            sum / count
        })
        .collect()
}

/// The root's step at each frame from 1 on, keeping the stance foot still (see
/// [`infer_from_feet`]); with `travel`, the direction the character travels and a distance, a
/// switch to a foot still moving that way by more than the distance in a frame waits.
fn stance_travel(
    skeleton: &Skeleton,
    map: &HumanoidMap,
    clip: &Clip,
    tracks: &[Vec<(glam::Quat, Vec3)>],
    travel: Option<(Vec3, f32)>,
) -> Vec<Vec3> {
    const SWITCH_M: f32 = 0.01;
    let ground = tracks
        .iter()
        .flat_map(|t| [t[0].1.y, t[1].1.y])
        .fold(f32::INFINITY, f32::min);
    let flight = 0.15 * map.leg_length(skeleton);
    let mut stance = if tracks.first().is_some_and(|t| t[0].1.y <= t[1].1.y) {
        0
    } else {
        1
    };
    let step_of = |f: usize, foot: usize| {
        let d = tracks[f - 1][foot].1 - tracks[f][foot].1;
        Vec3::new(d.x, 0.0, d.z)
    };
    let mut last_step = Vec3::ZERO;
    let mut steps = Vec::with_capacity(clip.frames.saturating_sub(1));
    for (f, now) in tracks.iter().enumerate().take(clip.frames).skip(1) {
        let other = 1 - stance;
        let lower = now[other].1.y + SWITCH_M < now[stance].1.y;
        // Standing on it would move the root against the travel: it is not bearing weight yet.
        let swinging = travel.is_some_and(|(dir, least)| step_of(f, other).dot(dir) < -least);
        if lower && !swinging {
            stance = other;
        }
        let in_flight = now[0].1.y - ground > flight && now[1].1.y - ground > flight;
        let step = if in_flight { last_step } else { step_of(f, stance) };
        last_step = step;
        steps.push(step);
    }
    steps
}

/// Replaces the root's travel by motion at `speed` m/s along the clip's initial heading,
/// turning at `turn_rate_deg` deg/s (positive = left) about the vertical.
pub fn apply_speed(clip: &Clip, heading0: f32, speed: f64, turn_rate_deg: f64) -> Clip {
    let mut out = clip.clone();
    let p0 = clip.translation(0, 0);
    let mut pos = Vec3::new(p0.x, 0.0, p0.z);
    let dt = 1.0 / clip.fps as f64;
    for f in 0..clip.frames {
        let t = f as f64 * dt;
        let yaw = (turn_rate_deg.to_radians() * t) as f32;
        let turn = crate::motion::rotation::yaw(yaw);
        let i = f * clip.joint_count;
        let local = clip.translations[i] - Vec3::new(p0.x, 0.0, p0.z);
        // The in-place sway (around the start point) turns with the character.
        let sway = turn * Vec3::new(local.x, 0.0, local.z);
        out.translations[i] = Vec3::new(pos.x + sway.x, local.y, pos.z + sway.z);
        out.rotations[i] = (turn * clip.rotations[i]).normalize();
        // Midpoint heading over the next frame keeps circles closed to second order.
        let mid = heading0 as f64 + turn_rate_deg.to_radians() * (t + 0.5 * dt);
        let (sin, cos) = libm::sincos(mid);
        pos += Vec3::new(sin as f32, 0.0, cos as f32) * (speed * dt) as f32;
    }
    out
}

impl crate::io::json_writer::ToJson for RootMotionSource {
    fn write_json(&self, w: &mut crate::io::json_writer::JsonWriter) {
        w.str(match self {
            RootMotionSource::Clip => "clip",
            RootMotionSource::Feet => "feet",
            RootMotionSource::Given => "given",
        });
    }
}
