//! Angles in degrees, positive to the left (counter-clockwise seen from above).

use glam::DVec2;

/// Wraps an angle in degrees to (-180, 180].
pub fn wrap_deg(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    let r = a.rem_euclid(360.0);
    // rem_euclid can return exactly 360.0 for tiny negative inputs (rounding), hence `>=`.
    if r > 180.0 {
        r - 360.0
    } else if r <= -180.0 {
        r + 360.0
    } else {
        r
    }
}

/// Wraps an angle in radians to (-pi, pi].
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut x = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    // Adding pi rounds, so an input just above -pi can come out at exactly -pi.
    if x <= -std::f64::consts::PI {
        x += two_pi;
    }
    x
}

/// Bearing of `target` seen from `origin` facing `heading_deg`: degrees in (-180, 180],
/// positive when the target is to the left. A target at the origin has bearing 0.
pub fn bearing_deg(origin: DVec2, heading_deg: f64, target: DVec2) -> f64 {
    let d = target - origin;
    if d.length_squared() == 0.0 {
        return 0.0;
    }
    wrap_deg(libm::atan2(d.y, d.x).to_degrees() - heading_deg)
}

/// Unit vector of a heading in degrees.
pub fn heading_vector(heading_deg: f64) -> DVec2 {
    let (s, c) = libm::sincos(heading_deg.to_radians());
    DVec2::new(c, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn wrap_is_half_open() {
        crate::assert_approx!(wrap_deg(180.0), 180.0, 0.0);
        crate::assert_approx!(wrap_deg(-180.0), 180.0, 0.0);
        crate::assert_approx!(wrap_deg(540.0), 180.0, 0.0);
        crate::assert_approx!(wrap_deg(-190.0), 170.0, 1e-12);
        crate::assert_approx!(wrap_deg(359.0), -1.0, 1e-12);
        crate::assert_approx!(wrap_deg(730.0), 10.0, 1e-12);
        // rem_euclid rounds a tiny negative angle up to exactly 360.
        crate::assert_approx!(wrap_deg(-1e-300), 0.0, 0.0);
        for k in -50..50 {
            let a = wrap_deg(k as f64 * 37.3);
            assert!(a > -180.0 && a <= 180.0, "{a}");
        }
    }

    #[stride_test]
    fn wrap_pi_is_half_open() {
        use std::f64::consts::PI;
        crate::assert_approx!(wrap_pi(PI), PI, 0.0);
        crate::assert_approx!(wrap_pi(-PI), PI, 0.0);
        crate::assert_approx!(wrap_pi(3.0 * PI), PI, 1e-12);
        crate::assert_approx!(wrap_pi(-0.5), -0.5, 1e-15);
        crate::assert_approx!(wrap_pi(2.0 * PI - 0.25), -0.25, 1e-12);
        for k in -50..50 {
            let a = wrap_pi(k as f64 * 0.73);
            assert!(a > -PI && a <= PI, "{a}");
        }
    }

    #[stride_test]
    fn bearing_is_positive_left() {
        let o = DVec2::ZERO;
        crate::assert_approx!(bearing_deg(o, 0.0, DVec2::new(0.0, 1.0)), 90.0, 1e-12);
        crate::assert_approx!(bearing_deg(o, 0.0, DVec2::new(0.0, -1.0)), -90.0, 1e-12);
        crate::assert_approx!(bearing_deg(o, 90.0, DVec2::new(1.0, 0.0)), -90.0, 1e-12);
        crate::assert_approx!(bearing_deg(o, 0.0, DVec2::new(-1.0, 0.0)), 180.0, 1e-12);
        crate::assert_approx!(bearing_deg(o, 45.0, o), 0.0, 0.0);
    }
}
