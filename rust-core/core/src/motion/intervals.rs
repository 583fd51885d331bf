//! Automatic interval detection (paper §3.2: the authors cut intervals by hand).
//!
//! An interval runs from one foot plant to the next: a cut is placed at every frame where a
//! foot's contact flag turns on (touch-down), plus the first / last frame of a clip that starts
//! / ends in double support (a start or a stop from standing). Cuts closer than
//! [`MIN_INTERVAL_S`] are merged. Intervals that neither travel nor turn
//! ([`MIN_SPEED`], [`MIN_TURN_RATE`]) are not locomotion and are dropped.

use super::analysis::{ClipAnalysis, LEFT, RIGHT};
use super::classify::interval_travel;
use super::types::{ContactPhase, Interval};
use crate::geometry::angles::wrap_pi;

pub const MIN_INTERVAL_S: f64 = 0.2;
/// Below both of these an interval is standing still (m/s, deg/s).
pub const MIN_SPEED: f64 = 0.1;
pub const MIN_TURN_RATE: f64 = 15.0;

/// Linear interpolation of a per-frame series at time `t`.
pub fn interpolate(series: &[f64], fps: f32, t: f64) -> f64 {
    let n = series.len();
    if n == 0 {
        return 0.0;
    }
    let x = (t * fps as f64).clamp(0.0, (n - 1) as f64);
    let a = (x.floor() as usize).min(n - 1);
    let b = (a + 1).min(n - 1);
    let s = x - a as f64;
    series[a] * (1.0 - s) + series[b] * s
}

pub fn contact_phase(flags: [bool; 2]) -> ContactPhase {
    match (flags[LEFT], flags[RIGHT]) {
        (true, true) => ContactPhase::DoubleSupport,
        (true, false) => ContactPhase::LeftStance,
        (false, true) => ContactPhase::RightStance,
        (false, false) => ContactPhase::Flight,
    }
}

/// Describes the part of a clip between `start` and `end` seconds: an interval candidate,
/// whose id, clip and neighbours the database sets when it keeps it (0, 0 and none until then).
pub fn describe(analysis: &ClipAnalysis, fps: f32, start: f64, end: f64) -> Interval {
    let duration = (end - start).max(1e-9);
    let xs: Vec<f64> = analysis.ground.iter().map(|g| g[0]).collect();
    let zs: Vec<f64> = analysis.ground.iter().map(|g| g[1]).collect();
    let dx = interpolate(&xs, fps, end) - interpolate(&xs, fps, start);
    let dz = interpolate(&zs, fps, end) - interpolate(&zs, fps, start);
    let heading_change =
        (interpolate(&analysis.heading, fps, end) - interpolate(&analysis.heading, fps, start)).to_degrees();
    let frame = ((start * fps as f64).round() as usize).min(analysis.frames().saturating_sub(1));
    let travel = interval_travel(analysis, fps, start, end, 0.0);
    Interval {
        id: 0,
        clip: 0,
        start,
        end,
        contact: analysis
            .contacts
            .get(frame)
            .map_or(ContactPhase::Flight, |&c| contact_phase(c)),
        speed: (dx * dx + dz * dz).sqrt() / duration,
        turn_rate: heading_change / duration,
        heading_change,
        travel,
        neighbors: Vec::new(),
    }
}

/// Cut times (seconds) at foot plants. `period` is the original clip length for a clip that
/// was unrolled to two cycles: only intervals starting in the first cycle are kept.
/// For a looping clip only touch-downs cut: its first and last frames are not a start or a stop.
pub fn detect_cuts(analysis: &ClipAnalysis, fps: f32, looping: bool) -> Vec<f64> {
    let n = analysis.frames();
    if n < 2 {
        return Vec::new();
    }
    let c = &analysis.contacts;
    let mut frames: Vec<usize> = Vec::new();
    if !looping && c[0][LEFT] && c[0][RIGHT] {
        frames.push(0);
    }
    for f in 1..n {
        if (c[f][LEFT] && !c[f - 1][LEFT]) || (c[f][RIGHT] && !c[f - 1][RIGHT]) {
            frames.push(f);
        }
    }
    if !looping && c[n - 1][LEFT] && c[n - 1][RIGHT] && frames.last() != Some(&(n - 1)) {
        frames.push(n - 1);
    }
    // Merge cuts that are too close: keep the earlier one.
    let min_frames = (MIN_INTERVAL_S * fps as f64).ceil() as usize;
    let mut kept: Vec<usize> = Vec::new();
    for f in frames {
        match kept.last() {
            Some(&last) if f - last < min_frames => {
                // The clip's last frame ends a stop: prefer it over a plant just before.
                if f == n - 1 && kept.len() > 1 {
                    kept.pop();
                    kept.push(f);
                }
            }
            _ => kept.push(f),
        }
    }
    kept.into_iter().map(|f| f as f64 / fps as f64).collect()
}

/// Interval candidates ([`describe`]) between consecutive cuts. With `period = Some(p)` (unrolled looping clip) only
/// segments starting before `p` are kept, so each step of the cycle appears once.
pub fn segments(analysis: &ClipAnalysis, fps: f32, cuts: &[f64], period: Option<f64>) -> Vec<Interval> {
    cuts.windows(2)
        .filter(|w| match period {
            Some(p) => w[0] < p - 1e-9,
            None => true,
        })
        .map(|w| describe(analysis, fps, w[0], w[1]))
        .collect()
}

/// Whether an interval is locomotion (travels or turns).
pub fn is_locomotion(s: &Interval) -> bool {
    s.speed >= MIN_SPEED || s.turn_rate.abs() >= MIN_TURN_RATE
}

/// Heading change between two headings in radians, wrapped, in degrees.
pub fn heading_delta_deg(a: f64, b: f64) -> f64 {
    wrap_pi(b - a).to_degrees()
}
