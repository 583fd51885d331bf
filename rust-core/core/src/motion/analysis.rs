//! Per-frame facts about a clip that locomotion needs: the root's ground trajectory and
//! heading, and which foot touches the ground.
//!
//! Contact rule (documented in `docs/motion.md`): a foot (its ankle joint) is in contact at a
//! frame when its height is within [`CONTACT_HEIGHT_FACTOR`] leg lengths of the clip's ground
//! (the lowest ankle height of the clip) and its horizontal speed is below
//! [`CONTACT_SPEED_FACTOR`] leg lengths per second; isolated one-frame flips are then removed.

use glam::Vec3;

use super::clip::Clip;
use super::heading::{smooth, unwrap, yaw_of};
use super::humanoid::HumanoidMap;
use super::kinematics::joint_tracks;
use super::skeleton::Skeleton;

/// Height band above the clip's ground, in leg lengths (0.07 x 0.9 m leg = 6.3 cm).
pub const CONTACT_HEIGHT_FACTOR: f32 = 0.07;
/// Horizontal speed limit of a planted foot, in leg lengths per second (0.9 m leg: 0.54 m/s).
pub const CONTACT_SPEED_FACTOR: f32 = 0.6;
/// Half-width of the moving average that removes the pelvis' yaw swing from the heading, s.
pub const HEADING_SMOOTHING_S: f64 = 0.5;

/// Index of the left and right foot in per-foot arrays.
pub const LEFT: usize = 0;
pub const RIGHT: usize = 1;

/// The analysed clip: one entry per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipAnalysis {
    /// Root (joint 0) ground position `[x, z]` (world x and z), metres.
    pub ground: Vec<[f64; 2]>,
    /// Smoothed heading of the hips, radians, unwrapped (continuous), positive = left.
    pub heading: Vec<f64>,
    /// World positions of the left and right ankle.
    pub feet: Vec<[Vec3; 2]>,
    /// Foot contact flags `[left, right]`.
    pub contacts: Vec<[bool; 2]>,
    /// The clip's ground height (lowest ankle), metres.
    pub ground_height: f32,
    pub leg_length: f32,
}

impl ClipAnalysis {
    pub fn new(skeleton: &Skeleton, map: &HumanoidMap, clip: &Clip) -> ClipAnalysis {
        let leg = map.leg_length(skeleton).max(1e-3);
        let tracks = joint_tracks(skeleton, clip, &[0, map.hips, map.left_foot, map.right_foot]);
        let bind = skeleton.bind_world();
        // Heading: hips yaw relative to the bind pose, plus the way the bind pose faces.
        let bind_hips_inv = bind[map.hips].0.inverse();
        let mut raw: Vec<f64> = tracks
            .iter()
            .map(|t| (yaw_of(t[1].0 * bind_hips_inv) + map.facing) as f64)
            .collect();
        unwrap(&mut raw);
        let half = (HEADING_SMOOTHING_S * clip.fps as f64).round() as usize;
        let heading = smooth(&raw, half);
        let ground = tracks
            .iter()
            .map(|t| [t[0].1.x as f64, t[0].1.z as f64])
            .collect();
        let feet: Vec<[Vec3; 2]> = tracks.iter().map(|t| [t[2].1, t[3].1]).collect();
        let ground_height = feet
            .iter()
            .flat_map(|f| [f[0].y, f[1].y])
            .fold(f32::INFINITY, f32::min);
        let contacts = detect_contacts(&feet, clip.fps, ground_height, leg);
        ClipAnalysis {
            ground,
            heading,
            feet,
            contacts,
            ground_height: if ground_height.is_finite() {
                ground_height
            } else {
                0.0
            },
            leg_length: leg,
        }
    }

    pub fn frames(&self) -> usize {
        self.ground.len()
    }
}

/// Horizontal speed of a track at frame `f` by central differences (one-sided at the ends).
pub fn horizontal_speed(track: &[Vec3], f: usize, fps: f32) -> f32 {
    let n = track.len();
    if n < 2 {
        return 0.0;
    }
    let (a, b) = (f.saturating_sub(1), (f + 1).min(n - 1));
    let d = track[b] - track[a];
    (d.x * d.x + d.z * d.z).sqrt() * fps / (b - a) as f32
}

fn detect_contacts(feet: &[[Vec3; 2]], fps: f32, ground: f32, leg: f32) -> Vec<[bool; 2]> {
    let n = feet.len();
    let mut contacts = vec![[false; 2]; n];
    for side in [LEFT, RIGHT] {
        let track: Vec<Vec3> = feet.iter().map(|f| f[side]).collect();
        let mut flags: Vec<bool> = (0..n)
            .map(|f| {
                track[f].y - ground < CONTACT_HEIGHT_FACTOR * leg
                    && horizontal_speed(&track, f, fps) < CONTACT_SPEED_FACTOR * leg
            })
            .collect();
        // One-frame flips are detection noise, not steps.
        for f in 1..n.saturating_sub(1) {
            if flags[f - 1] == flags[f + 1] && flags[f] != flags[f - 1] {
                flags[f] = flags[f - 1];
            }
        }
        for f in 0..n {
            contacts[f][side] = flags[f];
        }
    }
    contacts
}
