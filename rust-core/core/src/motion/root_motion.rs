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

/// Adds to joint 0 the travel that keeps the stance foot still. The stance foot is the lower
/// ankle, switching only when the other one is lower by more than 1 cm (hysteresis, so two
/// nearly level feet in double support do not flicker); in flight (both ankles well above the
/// ground) the last travel continues.
pub fn infer_from_feet(skeleton: &Skeleton, map: &HumanoidMap, clip: &Clip) -> Clip {
    const SWITCH_M: f32 = 0.01;
    let tracks = joint_tracks(skeleton, clip, &[map.left_foot, map.right_foot]);
    let ground = tracks
        .iter()
        .flat_map(|t| [t[0].1.y, t[1].1.y])
        .fold(f32::INFINITY, f32::min);
    let flight = 0.15 * map.leg_length(skeleton);
    let mut out = clip.clone();
    let mut stance = if tracks.first().is_some_and(|t| t[0].1.y <= t[1].1.y) {
        0
    } else {
        1
    };
    let mut offset = Vec3::ZERO;
    let mut last_step = Vec3::ZERO;
    for f in 1..clip.frames {
        let other = 1 - stance;
        if tracks[f][other].1.y + SWITCH_M < tracks[f][stance].1.y {
            stance = other;
        }
        let in_flight = tracks[f][0].1.y - ground > flight && tracks[f][1].1.y - ground > flight;
        let step = if in_flight {
            last_step
        } else {
            let d = tracks[f - 1][stance].1 - tracks[f][stance].1;
            Vec3::new(d.x, 0.0, d.z)
        };
        last_step = step;
        offset += step;
        let i = f * clip.joint_count;
        out.translations[i] += offset;
    }
    out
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
