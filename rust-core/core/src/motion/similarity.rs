//! Pose and interval similarity, paper §3.2.1.
//!
//! Equation (1), the difference of two poses P and P' expressed in the character's own heading
//! frame (the heading at the start of each interval, so where a clip happens to face does not
//! count):
//!
//! `d(P, P') = w_root |p_root - p'_root| + sum_i w_i angle(q_i q'_i^-1)`,
//! `angle(q) = 2 acos(min(1, |q.w|))` (the rotation angle in radians, sign-independent).
//!
//! Equation (2), the cost of two intervals A and B:
//! `D(A, B) = sum_{s=0}^{n-1} d(A(s / (n-1)), B(s / (n-1)))` over `n` normalized-time samples.
//!
//! Both are metrics (the rotation angle is the geodesic distance on SO(3), the root term is
//! Euclidean, a weighted sum of metrics is a metric), which the neighbour search relies on.

use glam::{Quat, Vec3};

use super::analysis::ClipAnalysis;
use super::clip::Clip;
use super::intervals::interpolate;
use super::skeleton::Skeleton;

/// Default number of normalized-time samples per interval for equation (2).
pub const DEFAULT_SAMPLES: usize = 8;
/// Default weight of the root position term, per metre: one metre of root offset costs as much
/// as one radian of weighted joint rotation.
pub const DEFAULT_ROOT_WEIGHT: f64 = 1.0;

/// Joint weights `w_i` of equation (1), from hierarchy depth and bone length:
///
/// `raw_i = (L_i + l_i / 2) / (1 + d_i)`, `w_i = raw_i / sum_j raw_j`,
///
/// where `d_i` is the joint's depth (root = 0), `l_i` the length of its own bone (parent to
/// joint) and `L_i` the total bone length of its descendants (what its rotation swings). A
/// joint near the root that moves a long chain weighs most; fingers and end joints little.
pub fn joint_weights(skeleton: &Skeleton) -> Vec<f64> {
    let lengths = skeleton.bone_lengths();
    let depths = skeleton.depths();
    let n = skeleton.len();
    let mut below = vec![0.0f64; n];
    // Children come after parents, so a reverse sweep accumulates whole subtrees.
    for i in (1..n).rev() {
        if let Some(p) = skeleton.joints[i].parent {
            below[p] += below[i] + lengths[i] as f64;
        }
    }
    let raw: Vec<f64> = (0..n)
        .map(|i| (below[i] + 0.5 * lengths[i] as f64) / (1.0 + depths[i] as f64))
        .collect();
    let sum: f64 = raw.iter().sum();
    if sum > 0.0 && sum.is_finite() {
        raw.iter().map(|r| r / sum).collect()
    } else {
        vec![1.0 / n.max(1) as f64; n]
    }
}

/// The `n` poses of every interval, flattened for fast equation (2) evaluation: per sample
/// `3` root position values then `4` quaternion components per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalFeatures {
    pub samples: usize,
    pub joints: usize,
    /// `intervals x samples x (3 + 4 * joints)`, f64 so that identical poses cost (almost)
    /// exactly zero: acos is ill-conditioned next to 1, and f32 unit quaternions are only
    /// unit to 1e-7, which acos would turn into 5e-4 rad.
    pub data: Vec<f64>,
}

impl IntervalFeatures {
    pub fn stride(&self) -> usize {
        self.samples * (3 + 4 * self.joints)
    }

    pub fn len(&self) -> usize {
        self.data.len() / self.stride().max(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn interval(&self, i: usize) -> &[f64] {
        let s = self.stride();
        &self.data[i * s..(i + 1) * s]
    }

    pub fn new(samples: usize, joints: usize) -> IntervalFeatures {
        IntervalFeatures {
            samples,
            joints,
            data: Vec::new(),
        }
    }

    /// Appends the sampled poses of `clip` between `start` and `end` seconds.
    pub fn push(&mut self, clip: &Clip, analysis: &ClipAnalysis, start: f64, end: f64) {
        let frame = StartFrame::at(analysis, clip.fps, start);
        for s in 0..self.samples {
            let u = if self.samples > 1 {
                s as f64 / (self.samples - 1) as f64
            } else {
                0.0
            };
            let t = start + u * (end - start);
            let p = frame.root_position(clip.sample_translation(t, 0)).as_dvec3();
            self.data.extend_from_slice(&[p.x, p.y, p.z]);
            for j in 0..self.joints {
                let mut q = clip.sample_rotation(t, j);
                if j == 0 {
                    q = frame.root_rotation(q);
                }
                // Canonical sign (w >= 0) is not needed for |dot| but keeps the data tidy.
                if q.w < 0.0 {
                    q = -q;
                }
                let q = glam::DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64).normalize();
                self.data.extend_from_slice(&[q.x, q.y, q.z, q.w]);
            }
        }
    }
}

/// The heading frame at an interval's start: ground point and heading.
#[derive(Debug, Clone, Copy)]
pub struct StartFrame {
    pub origin: Vec3,
    pub inverse_yaw: Quat,
    pub heading: f64,
}

impl StartFrame {
    pub fn at(analysis: &ClipAnalysis, fps: f32, t: f64) -> StartFrame {
        let xs: Vec<f64> = analysis.ground.iter().map(|g| g[0]).collect();
        let zs: Vec<f64> = analysis.ground.iter().map(|g| g[1]).collect();
        let heading = interpolate(&analysis.heading, fps, t);
        StartFrame {
            origin: Vec3::new(
                interpolate(&xs, fps, t) as f32,
                0.0,
                interpolate(&zs, fps, t) as f32,
            ),
            inverse_yaw: crate::motion::rotation::yaw(-heading as f32),
            heading,
        }
    }

    /// A world root position in this frame (height kept).
    pub fn root_position(&self, p: Vec3) -> Vec3 {
        self.inverse_yaw * (p - self.origin)
    }

    pub fn root_rotation(&self, q: Quat) -> Quat {
        (self.inverse_yaw * q).normalize()
    }
}

/// Weights of equation (1) in the flattened form used by [`interval_cost`].
#[derive(Debug, Clone, PartialEq)]
pub struct CostWeights {
    pub root: f64,
    pub joints: Vec<f64>,
}

/// Equation (1) for one pose pair, in flattened form.
#[inline]
fn pose_cost(a: &[f64], b: &[f64], w: &CostWeights) -> f64 {
    let dx = a[0] - b[0];
    let dy = a[1] - b[1];
    let dz = a[2] - b[2];
    let mut cost = w.root * (dx * dx + dy * dy + dz * dz).sqrt();
    for (j, wj) in w.joints.iter().enumerate() {
        if *wj == 0.0 {
            continue;
        }
        let k = 3 + 4 * j;
        let dot = a[k] * b[k] + a[k + 1] * b[k + 1] + a[k + 2] * b[k + 2] + a[k + 3] * b[k + 3];
        // |dot| handles q ~ -q; clamping keeps acos defined when rounding pushes |dot| past 1.
        cost += wj * 2.0 * libm::acos(dot.abs().min(1.0));
    }
    cost
}

/// Equation (2): the sum of equation (1) over the samples of two intervals. Stops early and
/// returns a value above `bound` as soon as the partial sum exceeds `bound` (the terms are
/// non-negative); with `bound = f64::INFINITY` it is the full sum. The summation order is
/// fixed, so the value is the same for (a, b) and (b, a) and for every caller.
pub fn interval_cost(features: &IntervalFeatures, a: usize, b: usize, w: &CostWeights, bound: f64) -> f64 {
    let per = 3 + 4 * features.joints;
    let fa = features.interval(a);
    let fb = features.interval(b);
    let mut sum = 0.0;
    for s in 0..features.samples {
        sum += pose_cost(&fa[s * per..(s + 1) * per], &fb[s * per..(s + 1) * per], w);
        if sum > bound {
            return sum;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::skeleton::Joint;
    use stride_test::stride_test;

    fn pose(root: [f64; 3], qs: &[Quat]) -> Vec<f64> {
        let mut v = root.to_vec();
        for q in qs {
            v.extend_from_slice(&[q.x as f64, q.y as f64, q.z as f64, q.w as f64]);
        }
        v
    }

    #[stride_test]
    fn equation_1_terms() {
        let w = CostWeights {
            root: 2.0,
            joints: vec![1.0, 0.5],
        };
        let q = Quat::from_rotation_x(0.4);
        let a = pose([0.0, 1.0, 0.0], &[Quat::IDENTITY, q]);
        // q and -q are the same rotation: no cost.
        let b = pose([0.0, 1.0, 0.0], &[Quat::IDENTITY, -q]);
        crate::assert_approx!(pose_cost(&a, &b, &w), 0.0, 1e-6);
        // 0.3 m root offset and a 90 degree turn of joint 0.
        let c = pose(
            [0.3, 1.0, 0.0],
            &[Quat::from_rotation_y(std::f32::consts::FRAC_PI_2), q],
        );
        crate::assert_approx!(
            pose_cost(&a, &c, &w),
            2.0 * 0.3 + std::f64::consts::FRAC_PI_2,
            1e-5
        );
        // Symmetric to the last bit (the neighbour search relies on it).
        assert_eq!(pose_cost(&a, &c, &w), pose_cost(&c, &a, &w));
    }

    #[stride_test]
    fn joint_weights_follow_depth_and_length() {
        let joint = |name: &str, parent: Option<usize>, y: f32| Joint {
            name: name.into(),
            parent,
            bind_translation: Vec3::new(0.0, y, 0.0),
            bind_rotation: Quat::IDENTITY,
        };
        // hips -> thigh (0.4) -> shin (0.4) -> foot (0.1)
        let sk = Skeleton {
            joints: vec![
                joint("hips", None, 1.0),
                joint("thigh", Some(0), -0.1),
                joint("shin", Some(1), -0.4),
                joint("foot", Some(2), -0.4),
            ],
        };
        let w = joint_weights(&sk);
        crate::assert_approx!(w.iter().sum::<f64>(), 1.0, 1e-12);
        assert!(w[0] > w[1] && w[1] > w[2] && w[2] > w[3], "{w:?}");
        // raw = (below + own/2) / (1 + depth): hips 0.9, thigh (0.8 + 0.05)/2, shin 0.6/3, foot 0.2/4
        let raw = [0.9, 0.425, 0.2, 0.05];
        let total: f64 = raw.iter().sum();
        crate::assert_approx!(w[2], 0.2 / total, 1e-6);
    }
}
