//! What an animation set lacks, made from what it has: turning variants of its straight forward
//! cycles by progressive rotation of the root (trajectory warping), so a character that owns a
//! walk and a run but no turn can still follow the planner's turn commands.
//!
//! A variant turns the root's heading at a constant rate and bends its path with it: the
//! displacement of every frame is the original one turned by the heading reached so far, the
//! root's rotation is turned the same way, and everything below the root is the original pose.
//! The feet then slide a little against the ground (the legs still step straight); the run
//! time's foot lock pins each planted foot for its contact, so what is drawn does not slide.
//!
//! Which rates: the planner's turning layers were made for a character that turns at 30 and 60
//! deg/s each way (the default character's clips). A rate is made for the straight cycles only
//! when no kept clip of the set turns within 15 deg/s of it, so a set with turns of its own keeps
//! them and is not changed (the default character's database is byte for byte the same). That a
//! set turns at some speed is taken as enough: a set with turning walks but no turning run gets
//! no run turns (matching speeds as well would add sprint turns to the default character and
//! change its shipped database; left for a change that regenerates it). Rates above 60 deg/s
//! are not made: at a walk's 1.3 m/s that is a circle of 1.2 m radius, about one leg length,
//! where the straight steps of the original stop looking like a turn (a cap chosen, not yet
//! measured against the foot lock's reach).

use glam::Vec3;
use serde::Serialize;

use super::clip::Clip;
use super::types::Interval;

/// The turn rates made for a straight cycle, deg/s (positive = left).
pub const TURN_RATES_DEG: [f64; 4] = [-60.0, -30.0, 30.0, 60.0];
/// A cycle is straight when its intervals turn less than this on average, deg/s.
pub const STRAIGHT_DEG: f64 = 10.0;
/// A kept clip covers a rate when it turns within this of it, deg/s.
pub const COVERED_DEG: f64 = 15.0;

/// How a clip of the database was made from another of the same source clip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Synthesized {
    /// The turn rate added to the source clip's root, deg/s (positive = left).
    pub turn_rate_deg: f64,
}

impl crate::io::json_reader::FromJson for Synthesized {
    fn from_json(value: &serde_json::Value, at: &crate::io::json_path::JsonPath) -> crate::Result<Self> {
        let o = crate::io::json_reader::JsonObject::new(value, at)?;
        let turn_rate_deg: f64 = o.field("turn_rate_deg")?;
        if !(turn_rate_deg.is_finite() && turn_rate_deg.abs() <= 720.0) {
            crate::bail!("{at}.turn_rate_deg: {turn_rate_deg} must be a turn rate of at most 720 deg/s");
        }
        Ok(Synthesized { turn_rate_deg })
    }
}

impl crate::io::json_writer::ToJson for Synthesized {
    fn write_json(&self, w: &mut crate::io::json_writer::JsonWriter) {
        w.begin_object();
        w.field("turn_rate_deg", &self.turn_rate_deg);
        w.end_object();
    }
}

/// `clip` with its root turned at `rate_deg` deg/s about the vertical, its path bent to match.
pub fn turn_warp(clip: &Clip, rate_deg: f64) -> Clip {
    let mut out = clip.clone();
    let jc = clip.joint_count;
    if clip.frames == 0 || jc == 0 {
        return out;
    }
    let dt = 1.0 / f64::from(clip.fps);
    let rate = rate_deg.to_radians();
    let p0 = clip.translation(0, 0);
    let mut ground = Vec3::new(p0.x, 0.0, p0.z);
    for f in 0..clip.frames {
        let turn = crate::motion::rotation::yaw((rate * f as f64 * dt) as f32);
        let p = clip.translation(f, 0);
        out.translations[f * jc] = Vec3::new(ground.x, p.y, ground.z);
        out.rotations[f * jc] = (turn * clip.rotation(f, 0)).normalize();
        if f + 1 < clip.frames {
            // This frame's step, turned by the heading at the middle of the step (second-order
            // accurate: a constant-speed cycle closes its circle).
            let step = clip.translation(f + 1, 0) - p;
            let mid = crate::motion::rotation::yaw((rate * (f as f64 + 0.5) * dt) as f32);
            let turned: Vec3 = mid * Vec3::new(step.x, 0.0, step.z);
            ground += turned;
        }
    }
    out.name = format!("{} (turn {:+.0} deg/s)", clip.name, rate_deg);
    out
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
