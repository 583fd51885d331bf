//! Foot-skate: how far a foot that should be planted slides, in millimetres per frame.
//!
//! - Per clip: the horizontal displacement between consecutive frames of an ankle that is in
//!   contact at both frames.
//! - Per transition A -> B: B's start is placed on A's end (same ground point and heading, as
//!   the controller does); each foot in contact at both A's end and B's start is then off by a
//!   horizontal distance `delta`, which the crossfade spreads over its frames:
//!   `delta / (transition_time * fps)` per frame.

use glam::Vec3;

use super::analysis::ClipAnalysis;
use super::clip::Clip;
use super::similarity::StartFrame;

/// Mean and maximum of a set of per-frame slides, mm per frame, and how many were measured.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SkateStats {
    pub mean_mm: f64,
    pub max_mm: f64,
    pub count: usize,
}

impl SkateStats {
    pub fn from_values(values: &[f64]) -> SkateStats {
        if values.is_empty() {
            return SkateStats::default();
        }
        SkateStats {
            mean_mm: values.iter().sum::<f64>() / values.len() as f64,
            max_mm: values.iter().copied().fold(0.0, f64::max),
            count: values.len(),
        }
    }
}

/// Slides of planted ankles in a clip between `start` and `end` seconds.
pub fn clip_slides(analysis: &ClipAnalysis, fps: f32, start: f64, end: f64) -> Vec<f64> {
    let n = analysis.frames();
    let a = ((start * fps as f64).round() as usize).min(n);
    let b = ((end * fps as f64).round() as usize).min(n.saturating_sub(1));
    let mut out = Vec::new();
    for f in a..b {
        for side in 0..2 {
            if analysis.contacts[f][side] && analysis.contacts[f + 1][side] {
                let d = analysis.feet[f + 1][side] - analysis.feet[f][side];
                out.push(((d.x * d.x + d.z * d.z) as f64).sqrt() * 1000.0);
            }
        }
    }
    out
}

/// A foot's ground position in a heading frame.
fn foot_in_frame(analysis: &ClipAnalysis, clip: &Clip, t: f64, side: usize) -> (Vec3, bool) {
    let frame = StartFrame::at(analysis, clip.fps, t);
    let f = ((t * clip.fps as f64).round() as usize).min(analysis.frames().saturating_sub(1));
    let p = frame.root_position(analysis.feet[f][side]);
    (Vec3::new(p.x, 0.0, p.z), analysis.contacts[f][side])
}

/// Per-frame slide of the transition from the end of one interval to the start of another.
/// `None` when no foot is planted on both sides of the switch.
#[allow(clippy::too_many_arguments)]
pub fn transition_slide(
    from: (&Clip, &ClipAnalysis, f64),
    to: (&Clip, &ClipAnalysis, f64),
    transition_time: f64,
) -> Option<f64> {
    let frames = (transition_time * from.0.fps as f64).max(1.0);
    let mut worst: Option<f64> = None;
    for side in 0..2 {
        let (pa, ca) = foot_in_frame(from.1, from.0, from.2, side);
        let (pb, cb) = foot_in_frame(to.1, to.0, to.2, side);
        if ca && cb {
            let d = (pa - pb).length() as f64 * 1000.0 / frames;
            worst = Some(worst.map_or(d, |w: f64| w.max(d)));
        }
    }
    worst
}
