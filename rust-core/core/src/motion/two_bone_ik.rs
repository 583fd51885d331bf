//! Analytic two-bone IK for any rig: a chain hip -> knee -> end as it stands in the current pose
//! is turned so its end reaches a target. Nothing is assumed about the bones' bind directions:
//! the solver reads the joints' positions, keeps the bone lengths they have, keeps the knee in
//! the plane it bends in now (its offset from the hip-target line), and returns the two world
//! rotations to apply to the upper and the lower bone. When the target is the chain's end the
//! rotations are the identity (to rounding), so blending a target back onto the animation ends
//! without a pop.
//!
//! In `f64` with no trigonometry (a law-of-cosines cosine, square roots and shortest-arc
//! quaternions): the same bits natively and in WebAssembly.

use glam::{DQuat, DVec3};

/// The turns that bring a chain's end to (or towards) its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBoneTurn {
    /// World rotation to pre-multiply onto the upper bone (it carries the lower one along).
    pub upper: DQuat,
    /// World rotation to pre-multiply onto the lower bone after `upper`.
    pub lower: DQuat,
    /// Where the knee and the end are after the turns.
    pub knee: DVec3,
    pub end: DVec3,
}

impl TwoBoneTurn {
    /// No turn: the chain as it is.
    pub fn none(knee: DVec3, end: DVec3) -> TwoBoneTurn {
        TwoBoneTurn {
            upper: DQuat::IDENTITY,
            lower: DQuat::IDENTITY,
            knee,
            end,
        }
    }
}

/// The target stays this far inside full extension (and outside full folding), m: a triangle
/// that is never quite flat keeps its knee direction when rounding changes the distance.
pub const REACH_MARGIN_M: f64 = 1e-6;
/// Below this offset of the knee from the hip-target line, m, the bending plane leans towards
/// `forward` (by the offset's shortfall: continuous, and all of it when the animated leg is
/// straight and the plane undefined); above it the knee's own offset alone gives the plane.
const FORWARD_LEAN_M: f64 = 1e-3;
/// Shorter than this, a vector has no direction (m, or components of unit vectors).
const EPS: f64 = 1e-12;

/// The shortest-arc rotation from unit vector `from` to unit vector `to`, in arithmetic and
/// one square root only (glam's `from_rotation_arc` turns opposite vectors with a sine).
pub fn rotation_arc(from: DVec3, to: DVec3) -> DQuat {
    let dot = from.dot(to);
    if dot > 1.0 - 4.0 * f64::EPSILON {
        return DQuat::IDENTITY;
    }
    if dot < -1.0 + 4.0 * f64::EPSILON {
        // Half a turn about any axis at right angles: (axis, cos 90°).
        let axis = from.any_orthonormal_vector();
        return DQuat::from_xyzw(axis.x, axis.y, axis.z, 0.0);
    }
    let c = from.cross(to);
    DQuat::from_xyzw(c.x, c.y, c.z, 1.0 + dot).normalize()
}

/// Where the end of a chain from `hip` with bones `lengths` (upper, lower) goes for `target`,
/// and the unit direction and distance from the hip that put it there (`None` for a degenerate
/// chain: a bone of no length, a target on the hip): the target itself when the leg reaches
/// it, else the point of the hip-target line at full extension (or full folding).
/// [`solve_with`]'s `end` is exactly this.
pub fn reach(hip: DVec3, target: DVec3, (upper_len, lower_len): (f64, f64)) -> Option<(DVec3, DVec3, f64)> {
    let to_target = target - hip;
    let distance = to_target.length();
    if upper_len < EPS || lower_len < EPS || distance < EPS {
        return None;
    }
    let along = to_target * (1.0 / distance);
    let reach_max = upper_len + lower_len - REACH_MARGIN_M;
    let reach_min = ((upper_len - lower_len).abs() + REACH_MARGIN_M).min(reach_max);
    let d = distance.clamp(reach_min, reach_max);
    Some((hip + along * d, along, d))
}

/// Solves the chain `hip -> knee -> end` for `target`. `forward` (a unit vector) is where a
/// knee bends when the chain is straight. A target out of reach is approached along the
/// hip-target line with the leg straight (`end` then short of `target`); a degenerate chain
/// (a bone of no length, a target on the hip) is left as it is.
pub fn solve(hip: DVec3, knee: DVec3, end: DVec3, target: DVec3, forward: DVec3) -> TwoBoneTurn {
    let lengths = ((knee - hip).length(), (end - knee).length());
    solve_with(hip, knee, end, target, forward, lengths)
}

/// [`solve`] with the bones' `lengths` (upper, lower) given (the rig's: they are the joints'
/// distances to rounding).
pub fn solve_with(
    hip: DVec3,
    knee: DVec3,
    end: DVec3,
    target: DVec3,
    forward: DVec3,
    lengths: (f64, f64),
) -> TwoBoneTurn {
    let Some((new_end, along, d)) = reach(hip, target, lengths) else {
        return TwoBoneTurn::none(knee, end);
    };
    let (upper_bone, lower_bone) = (knee - hip, end - knee);
    let (upper_len, lower_len) = lengths;
    let cos_hip =
        ((upper_len * upper_len + d * d - lower_len * lower_len) / (2.0 * upper_len * d)).clamp(-1.0, 1.0);
    let sin_hip = (1.0 - cos_hip * cos_hip).max(0.0).sqrt();
    // The knee's offset from the hip-target line: the plane the leg bends in now.
    let offset = upper_bone - along * upper_bone.dot(along);
    let shortfall = FORWARD_LEAN_M - offset.length();
    let lean = if shortfall > 0.0 {
        let lean = offset + forward * shortfall;
        lean - along * lean.dot(along)
    } else {
        offset
    };
    let bend = if lean.length_squared() > EPS * EPS {
        lean.normalize()
    } else {
        along.any_orthonormal_vector()
    };
    let new_knee = hip + (along * cos_hip + bend * sin_hip) * upper_len;
    let upper = rotation_arc(upper_bone / upper_len, (new_knee - hip) / upper_len);
    // The lower bone as the upper turn carries it, then onto the new end.
    let carried = upper * lower_bone;
    let wanted = new_end - new_knee;
    let lower = rotation_arc(carried.normalize_or_zero(), wanted.normalize_or_zero());
    TwoBoneTurn {
        upper,
        lower,
        knee: new_knee,
        end: new_end,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    /// The bent leg of [`turned`]: hip and knee.
    const HIP: DVec3 = DVec3::new(0.1, 0.9, 0.0);

    fn knee_before() -> DVec3 {
        HIP + DVec3::new(0.0, -0.40, 0.12).normalize() * 0.42
    }

    /// A bent leg of 0.42 + 0.40 m turned to target `t`: the turned bones, end to end.
    fn turned(t: DVec3) -> (DVec3, DVec3, DVec3, TwoBoneTurn) {
        let hip = HIP;
        let knee = knee_before();
        let end = knee + DVec3::new(0.0, -0.40, -0.05).normalize() * 0.40;
        let s = solve(hip, knee, end, t, DVec3::Z);
        let k = hip + s.upper * (knee - hip);
        let e = k + s.lower * (s.upper * (end - knee));
        (hip, k, e, s)
    }

    #[stride_test]
    fn reachable_targets_are_hit_with_the_bone_lengths_kept() {
        for t in [
            DVec3::new(0.1, 0.15, 0.3),
            DVec3::new(0.15, 0.3, -0.2),
            DVec3::new(0.0, 0.5, 0.1),
            DVec3::new(0.12, 0.12, 0.05),
        ] {
            let (hip, k, e, s) = turned(t);
            assert!((e - t).length() < 1e-9, "{e} vs {t}");
            assert!((k - s.knee).length() < 1e-9 && (e - s.end).length() < 1e-9);
            assert!(((k - hip).length() - 0.42).abs() < 1e-12);
            assert!(((e - k).length() - 0.40).abs() < 1e-12);
            // The knee stays on the side of the hip-target line it bent to.
            let along = (t - hip).normalize();
            let side = |p: DVec3| (p - hip) - along * (p - hip).dot(along);
            assert!(side(k).dot(side(knee_before())) > 0.0, "{k}");
        }
    }

    #[stride_test]
    fn the_chain_end_as_target_turns_nothing() {
        let hip = DVec3::new(0.1, 0.9, 0.0);
        let knee = hip + DVec3::new(0.02, -0.40, 0.12).normalize() * 0.42;
        let end = knee + DVec3::new(0.0, -0.40, -0.05).normalize() * 0.40;
        let s = solve(hip, knee, end, end, DVec3::Z);
        assert!(s.upper.angle_between(DQuat::IDENTITY) < 1e-7, "{}", s.upper);
        assert!(s.lower.angle_between(DQuat::IDENTITY) < 1e-7, "{}", s.lower);
    }

    #[stride_test]
    fn targets_out_of_reach_straighten_the_leg_towards_them_and_stay_finite() {
        for t in [
            DVec3::new(0.1, -2.0, 0.0),
            DVec3::new(0.6, 0.1, 0.9),
            DVec3::new(0.1, 0.9, 0.0),
        ] {
            let (hip, k, e, s) = turned(t);
            assert!(s.upper.is_finite() && s.lower.is_finite() && e.is_finite());
            if (t - hip).length() > 0.82 {
                assert!(((e - hip).length() - 0.82).abs() < 1e-5, "{}", (e - hip).length());
                // Straight: the knee on the hip-end line (within a millimetre).
                let along = (e - hip).normalize();
                let off = (k - hip) - along * (k - hip).dot(along);
                assert!(off.length() < 1e-3, "{}", off.length());
                // Towards the target.
                assert!(along.dot((t - hip).normalize()) > 1.0 - 1e-9);
            }
        }
        // A straight animated leg bends forward.
        let hip = DVec3::new(0.0, 0.9, 0.0);
        let s = solve(
            hip,
            DVec3::new(0.0, 0.48, 0.0),
            DVec3::new(0.0, 0.06, 0.0),
            DVec3::new(0.0, 0.3, 0.0),
            DVec3::Z,
        );
        assert!(s.knee.z > 0.1, "{}", s.knee);
        assert!((s.end - DVec3::new(0.0, 0.3, 0.0)).length() < 1e-9);
        // Opposite vectors: half a turn, finite.
        let half = rotation_arc(DVec3::X, DVec3::NEG_X);
        assert!((half * DVec3::X - DVec3::NEG_X).length() < 1e-12);
    }
}
