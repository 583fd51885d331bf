//! Measurements of a locomotion clip taken from its poses alone (forward kinematics of the
//! clip's data, nothing from the synthesiser): root speed, turn rate, and foot-skate, the
//! horizontal drift of a foot's contact point while it is on the ground.

use glam::{Quat, Vec3};

use super::humanoid::{world_transforms, Side, HEEL_FROM_ANKLE};
use crate::geometry::angles::wrap_pi;
use crate::motion::clip::Clip;
use crate::motion::skeleton::Skeleton;

/// A contact point counts as on the ground within this height of its flat-foot height (m).
pub const CONTACT_TOLERANCE: f32 = 1e-3;

/// What [`ClipMetrics::measure`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClipMetrics {
    /// Mean horizontal speed of the hips (path length / duration), m/s.
    pub speed: f32,
    /// Heading change of the hips per second, deg/s, positive = left.
    pub turn_rate: f32,
    /// Total heading change first to last frame, degrees.
    pub heading_change: f32,
    /// Largest horizontal drift of a contact point over one contact, m.
    pub max_skate: f32,
    /// Number of contacts (heel or ball on the ground for two frames or more) measured.
    pub contacts: usize,
}

/// Heading (rad about +Y, 0 = +Z) of a rotation's forward axis projected on the ground.
pub fn heading_of(rotation: Quat) -> f32 {
    let f = rotation * Vec3::Z;
    libm::atan2f(f.x, f.z)
}

impl ClipMetrics {
    /// Measures `clip` of a skeleton with `left_foot`/`right_foot`, `left_toes`/`right_toes`
    /// joints (the default character's layout: [`Side`] indices).
    pub fn measure(skeleton: &Skeleton, clip: &Clip) -> ClipMetrics {
        let n = clip.joint_count;
        let mut path = 0.0f32;
        let mut unwrapped = 0.0f32;
        let mut previous: Option<(Vec3, f32)> = None;
        // Per side and pivot (heel, ball): the contact's first position and the drift so far.
        let mut open: [[Option<(Vec3, f32, usize)>; 2]; 2] = [[None; 2]; 2];
        let mut max_skate = 0.0f32;
        let mut contacts = 0usize;
        let ball_rest = skeleton_rest_height(skeleton, Side::Left);
        for f in 0..clip.frames {
            let world = world_transforms(
                skeleton,
                &clip.rotations[f * n..(f + 1) * n],
                &clip.translations[f * n..(f + 1) * n],
            );
            let (root, root_rot) = world[0];
            let heading = heading_of(root_rot);
            if let Some((p, h)) = previous {
                path += Vec3::new(root.x - p.x, 0.0, root.z - p.z).length();
                // Frame-to-frame heading steps are small: wrap each to (-pi, pi].
                unwrapped += wrap_pi(f64::from(heading - h)) as f32;
            }
            previous = Some((root, heading));
            for side in Side::BOTH {
                let (ankle, foot_rot) = world[side.foot()];
                let heel = ankle + foot_rot * HEEL_FROM_ANKLE.as_vec3();
                let ball = world[side.toes()].0;
                for (k, (point, rest)) in [(heel, 0.0), (ball, ball_rest)].into_iter().enumerate() {
                    let slot = &mut open[side as usize][k];
                    if point.y <= rest + CONTACT_TOLERANCE {
                        let flat = Vec3::new(point.x, 0.0, point.z);
                        match slot {
                            Some((start, drift, frames)) => {
                                *drift = drift.max((flat - *start).length());
                                *frames += 1;
                            }
                            None => *slot = Some((flat, 0.0, 1)),
                        }
                    } else if let Some((_, drift, frames)) = slot.take() {
                        if frames >= 2 {
                            contacts += 1;
                            max_skate = max_skate.max(drift);
                        }
                    }
                }
            }
        }
        for slot in open.iter().flatten().flatten() {
            if slot.2 >= 2 {
                contacts += 1;
                max_skate = max_skate.max(slot.1);
            }
        }
        let duration = clip.duration().max(f32::EPSILON);
        ClipMetrics {
            speed: path / duration,
            turn_rate: unwrapped.to_degrees() / duration,
            heading_change: unwrapped.to_degrees(),
            max_skate,
            contacts,
        }
    }
}

/// Height of the toes joint above the ground with the foot flat in the bind pose (m).
fn skeleton_rest_height(skeleton: &Skeleton, side: Side) -> f32 {
    let rotations: Vec<Quat> = skeleton.joints.iter().map(|j| j.bind_rotation).collect();
    let translations: Vec<Vec3> = skeleton.joints.iter().map(|j| j.bind_translation).collect();
    world_transforms(skeleton, &rotations, &translations)[side.toes()]
        .0
        .y
}
