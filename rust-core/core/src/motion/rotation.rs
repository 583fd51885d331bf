//! The two quaternion operations of glam that take a sine, `Quat::from_rotation_y` and
//! `Quat::slerp`, written over `libm`: the same arithmetic as glam's, step for step.
//!
//! Why not glam's own: natively glam is built with its `libm` feature (rust-core/core/Cargo.toml),
//! so these are exactly glam's results there; in WebAssembly glam calls std's `f32::sin`, which
//! is a second copy of the same `sinf`/`cosf` code (compiler_builtins' `libm`) beside the `libm`
//! crate's, 7.9 KB of the page's module (issue #7, docs/benchmarks.md). glam cannot take `libm`
//! in WebAssembly: its `sqrt` would then be `libm`'s software square root, not the instruction.
//! The hot per-step slerp of the simulation is `sim::clip_track::slerp`, a polynomial one.

use glam::Quat;

/// A rotation by `angle` radians about +Y (glam's `Quat::from_rotation_y`).
#[inline]
pub fn yaw(angle: f32) -> Quat {
    let (s, c) = libm::sincosf(angle * 0.5);
    Quat::from_xyzw(0.0, s, 0.0, c)
}

/// A rotation by `angle` radians about the X (`axis` 0), Y (1) or Z (2) axis (glam's
/// `Quat::from_rotation_x` / `_y` / `_z`, the same arithmetic over `libm`).
#[inline]
pub fn about_axis(axis: usize, angle: f32) -> Quat {
    let (s, c) = libm::sincosf(angle * 0.5);
    match axis {
        0 => Quat::from_xyzw(s, 0.0, 0.0, c),
        1 => Quat::from_xyzw(0.0, s, 0.0, c),
        _ => Quat::from_xyzw(0.0, 0.0, s, c),
    }
}

/// Spherical linear interpolation from `a` (at `s = 0`) to `b` (at `s = 1`) along the shorter
/// arc (glam's `Quat::slerp`, the same operations in the same order).
pub fn slerp(a: Quat, mut b: Quat, s: f32) -> Quat {
    let mut dot = a.dot(b);
    // q and -q are the same rotation: take the end in the start's hemisphere.
    if dot < 0.0 {
        b = -b;
        dot = -dot;
    }
    // Nearly equal rotations: sin(theta) would be ~0; the normalized blend is exact enough.
    if dot > 1.0 - f32::EPSILON {
        return (a * (1.0 - s) + b * s).normalize();
    }
    let theta = acos_approx(dot);
    let scale1 = libm::sinf(theta * (1.0 - s));
    let scale2 = libm::sinf(theta * s);
    let theta_sin = libm::sinf(theta);
    ((a * scale1) + (b * scale2)) * (1.0 / theta_sin)
}

/// `acos(x)` for `x` in [0, 1] (DirectXMath's `XMScalarAcos` 7th-degree minimax polynomial,
/// as glam uses; absolute error below 1e-6 rad).
pub fn acos_approx(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    let root = (1.0 - x).sqrt();
    #[allow(clippy::approx_constant)]
    let p = ((((((-0.001_262_491_1 * x + 0.006_670_09) * x - 0.017_088_126) * x + 0.030_891_88) * x
        - 0.050_174_303)
        * x
        + 0.088_978_99)
        * x
        - 0.214_598_8)
        * x
        + 1.570_796_3;
    p * root
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::rng::Rng;
    use stride_test::stride_test;

    fn random_rotation(rng: &mut Rng) -> Quat {
        let axis = glam::Vec3::new(
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
        );
        Quat::from_axis_angle(axis.normalize_or(glam::Vec3::Y), rng.range(-3.2, 3.2) as f32)
    }

    /// 500 random cases. Natively glam runs on `libm` too, so these must be glam's results to the bit; in
    /// WebAssembly std's `sinf` is the same algorithm, so they agree there as well.
    #[stride_test]
    fn yaw_and_slerp_are_glams_to_the_bit() {
        let mut rng = Rng::new(7);
        for _ in 0..500 {
            let angle = rng.range(-7.0, 7.0) as f32;
            assert_eq!(
                yaw(angle).to_array().map(f32::to_bits),
                Quat::from_rotation_y(angle).to_array().map(f32::to_bits),
                "yaw({angle})"
            );
            let (a, b) = (random_rotation(&mut rng), random_rotation(&mut rng));
            let s = rng.range(0.0, 1.0) as f32;
            assert_eq!(
                slerp(a, b, s).to_array().map(f32::to_bits),
                a.slerp(b, s).to_array().map(f32::to_bits),
                "slerp({a}, {b}, {s})"
            );
        }
        // The nearly-equal branch.
        let a = Quat::from_rotation_y(0.3);
        assert_eq!(slerp(a, a, 0.4), a.slerp(a, 0.4));
        assert_eq!(slerp(a, -a, 0.4), a.slerp(-a, 0.4));
    }
}
