//! Analytic two-bone IK (in f64: glam's f64 types are scalar on every target, so the result
//! is bit-identical natively and in WebAssembly) for a leg (thigh + shin) whose bones point down (-Y) in the bind pose
//! with the knee's bending direction forward (+Z), as in the default character.

use glam::{DMat3, DQuat, DVec3};

/// World rotations of the two bones and where the chain's end really is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBoneSolution {
    pub upper: DQuat,
    pub lower: DQuat,
    pub knee: DVec3,
    pub end: DVec3,
}

/// Below this a direction is treated as degenerate (metres or unit-vector components).
const EPS: f64 = 1e-9;

/// A unit vector perpendicular to `axis`, as close to `hint` as possible; when `hint` is
/// (nearly) parallel to `axis`, some perpendicular is chosen so the result is always finite.
fn perpendicular_towards(axis: DVec3, hint: DVec3) -> DVec3 {
    let p = hint - axis * hint.dot(axis);
    if p.length_squared() > EPS {
        p.normalize()
    } else {
        axis.any_orthonormal_vector()
    }
}

/// The rotation that takes a bind bone (pointing -Y, knee side +Z) to point along `down` with
/// its +Z as close to `forward` as possible.
pub fn bone_rotation(down: DVec3, forward: DVec3) -> DQuat {
    let y = -down.normalize_or(DVec3::NEG_Y);
    let z = perpendicular_towards(y, forward);
    let x = y.cross(z);
    DQuat::from_mat3(&DMat3::from_cols(x, y, z)).normalize()
}

/// Places the knee in the plane of hip, target and `pole` (the direction the knee should
/// point, e.g. the foot's forward), on the pole's side. Targets out of reach are approached
/// along the hip-target line (the leg then straight, `end` short of `target`).
pub fn solve_two_bone(
    hip: DVec3,
    target: DVec3,
    pole: DVec3,
    upper_len: f64,
    lower_len: f64,
) -> TwoBoneSolution {
    let to_target = target - hip;
    let distance = to_target.length();
    let along = if distance > EPS {
        to_target / distance
    } else {
        DVec3::NEG_Y
    };
    // Keep the triangle valid: a tiny margin below full extension avoids acos(>1) and a
    // knee direction that flips with rounding.
    let reach_max = upper_len + lower_len - 1e-5;
    let reach_min = (upper_len - lower_len).abs() + 1e-5;
    let d = distance.clamp(reach_min, reach_max);
    let cos_hip =
        ((upper_len * upper_len + d * d - lower_len * lower_len) / (2.0 * upper_len * d)).clamp(-1.0, 1.0);
    let sin_hip = (1.0 - cos_hip * cos_hip).max(0.0).sqrt();
    let bend = perpendicular_towards(along, pole);
    let knee = hip + upper_len * (cos_hip * along + sin_hip * bend);
    let end = hip + along * d;
    TwoBoneSolution {
        upper: bone_rotation(knee - hip, pole),
        lower: bone_rotation(end - knee, pole),
        knee,
        end,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn reachable_targets_are_hit_exactly_with_the_knee_forward() {
        let hip = DVec3::new(0.1, 0.9, 0.0);
        for target in [
            DVec3::new(0.1, 0.15, 0.3),
            DVec3::new(0.15, 0.3, -0.2),
            DVec3::new(0.0, 0.5, 0.1),
        ] {
            let s = solve_two_bone(hip, target, DVec3::Z, 0.42, 0.42);
            // Forward kinematics of the bind bones through the solved rotations.
            let knee = hip + s.upper * DVec3::new(0.0, -0.42, 0.0);
            let end = knee + s.lower * DVec3::new(0.0, -0.42, 0.0);
            assert!((end - target).length() < 1e-5, "{end} vs {target}");
            assert!((knee - s.knee).length() < 1e-5);
            let mid = (hip + target) * 0.5;
            assert!(knee.z > mid.z, "knee should bend forward");
        }
    }

    #[stride_test]
    fn unreachable_and_degenerate_targets_stay_finite() {
        let hip = DVec3::new(0.0, 0.9, 0.0);
        let far = solve_two_bone(hip, DVec3::new(0.0, -2.0, 0.0), DVec3::Z, 0.42, 0.42);
        assert!(far.upper.is_finite() && far.lower.is_finite());
        assert!((far.end - hip).length() <= 0.84 + 1e-4);
        let same = solve_two_bone(hip, hip, DVec3::NEG_Y, 0.42, 0.42);
        assert!(same.upper.is_finite() && same.lower.is_finite());
    }
}
