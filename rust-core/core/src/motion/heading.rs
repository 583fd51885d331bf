//! Headings on the ground plane: yaw about +Y (radians inside, degrees at interfaces),
//! 0 = facing +Z (glTF forward), positive = turning left (counter-clockwise seen from above,
//! towards +X, which is a +Z-facing character's left).

use glam::{Quat, Vec3};

use crate::geometry::angles::wrap_pi;

/// Yaw of a rotation: the angle of its forward (+Z) axis projected on the ground plane.
/// When the forward axis is (nearly) vertical the up axis tilts the other way, so the
/// projected -Y (forward-leaning) or +Y axis is used instead to stay defined.
///
/// `libm::atan2f`, not `f32::atan2`: natively the standard library calls the system's C
/// library, in WebAssembly a port of musl's; they differ in the last bit for some angles, and
/// every clip's root heading goes through here when a database is loaded, so a crowd of a
/// thousand walked apart natively and in WebAssembly from its first step.
pub fn yaw_of(rotation: Quat) -> f32 {
    let forward = rotation * Vec3::Z;
    let horizontal = forward.x * forward.x + forward.z * forward.z;
    if horizontal > 1e-6 {
        return libm::atan2f(forward.x, forward.z);
    }
    let up = rotation * Vec3::Y;
    let dir = if forward.y > 0.0 { -up } else { up };
    libm::atan2f(dir.x, dir.z)
}

/// Removes 2*pi jumps so that consecutive angles differ by less than pi.
pub fn unwrap(angles: &mut [f64]) {
    for i in 1..angles.len() {
        let d = wrap_pi(angles[i] - angles[i - 1]);
        angles[i] = angles[i - 1] + d;
    }
}

/// Centred moving average over `half_window` frames each side, shrinking the window at the
/// ends (rather than padding) so a clip's first and last frames keep their own heading.
/// Used to remove the pelvis' yaw swing within a gait cycle from the heading.
pub fn smooth(values: &[f64], half_window: usize) -> Vec<f64> {
    let n = values.len();
    let mut prefix = vec![0.0f64; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + values[i];
    }
    (0..n)
        .map(|i| {
            let h = half_window.min(i).min(n - 1 - i);
            let (a, b) = (i - h, i + h + 1);
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn yaw_is_positive_to_the_left() {
        let q = Quat::from_rotation_y(0.5);
        crate::assert_approx!(yaw_of(q), 0.5, 1e-6);
        // A +Z-facing character's left is +X.
        crate::assert_approx!((q * Vec3::Z).x, 0.5f32.sin(), 1e-6);
    }

    #[stride_test]
    fn unwrap_removes_jumps_and_smooth_keeps_ramps() {
        let mut a = vec![3.0, -3.0, -2.5];
        unwrap(&mut a);
        assert!((a[1] - (std::f64::consts::TAU - 3.0)).abs() < 1e-9);
        let ramp: Vec<f64> = (0..10).map(|i| i as f64).collect();
        assert_eq!(smooth(&ramp, 3), ramp);
    }
}
