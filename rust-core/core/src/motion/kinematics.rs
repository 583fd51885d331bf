//! Forward kinematics: world transforms of every joint of a clip frame.

use glam::{Quat, Vec3};

use super::clip::Clip;
use super::skeleton::Skeleton;

/// World rotation and position of each joint at `frame`, written into `out` (resized).
/// Joint 0's clip translation and rotation are already world-space (root motion).
pub fn world_pose(skeleton: &Skeleton, clip: &Clip, frame: usize, out: &mut Vec<(Quat, Vec3)>) {
    out.clear();
    for (j, joint) in skeleton.joints.iter().enumerate() {
        let r = clip.rotation(frame, j);
        let t = clip.translation(frame, j);
        let w = match joint.parent {
            Some(p) => {
                let (pr, pt) = out[p];
                ((pr * r).normalize(), pt + pr * t)
            }
            None => (r, t),
        };
        out.push(w);
    }
}

/// World positions of the listed joints at every frame: `result[f][k]` is joint `joints[k]`.
pub fn joint_tracks(skeleton: &Skeleton, clip: &Clip, joints: &[usize]) -> Vec<Vec<(Quat, Vec3)>> {
    let mut pose = Vec::with_capacity(skeleton.len());
    (0..clip.frames)
        .map(|f| {
            world_pose(skeleton, clip, f, &mut pose);
            joints.iter().map(|&j| pose[j]).collect()
        })
        .collect()
}
