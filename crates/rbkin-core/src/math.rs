//! Small planar helpers over nalgebra.
//!
//! Conventions: x right, y up, angles counter-clockwise positive, radians.
//! `perp(v)` is `k × v`, the vector turned a quarter turn counter-clockwise.

use nalgebra::{Matrix2, Vector2};

/// A planar vector (or a point given by its position vector), SI units.
pub type Vec2 = Vector2<f64>;

/// `k × v`: `v` turned +90°.
#[inline]
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// The scalar cross product `a × b = a_x b_y − a_y b_x` (the k component).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The rotation matrix A(φ).
#[inline]
pub fn rot(phi: f64) -> Matrix2<f64> {
    let (s, c) = phi.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// `s` turned by the angle whose (cos, sin) is `cs`.
#[inline]
pub fn rotate_cs(cs: (f64, f64), s: Vec2) -> Vec2 {
    let (c, sn) = cs;
    Vec2::new(c * s.x - sn * s.y, sn * s.x + c * s.y)
}

/// (sin x, cos x) of a small angle: their Taylor series to x⁹ and x¹⁰ where |x| ≤ 0.1, to
/// x⁵ and x⁶ where |x| ≤ 1e-3 (truncation under 3e-19, so the same to rounding as libm),
/// and libm's `sin_cos` beyond: for a body's turn over a step or between Newton iterates,
/// which is mostly that small, at a fraction of the cost.
#[inline]
pub fn sin_cos_small(x: f64) -> (f64, f64) {
    let (s, c, _) = sin_cos_sinc_small(x);
    (s, c)
}

/// [`sin_cos_small`] and sin x / x (1 at 0), which the series give without a division
/// (sin x = x times it).
#[inline]
pub fn sin_cos_sinc_small(x: f64) -> (f64, f64, f64) {
    // Nested Horner forms with the factorials' reciprocals as constants (no divisions).
    const S: [f64; 4] = [1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0];
    const C: [f64; 5] = [1.0 / 2.0, 1.0 / 12.0, 1.0 / 30.0, 1.0 / 56.0, 1.0 / 90.0];
    let x2 = x * x;
    if x2 <= 1e-6 {
        // |x| ≤ 1e-3, two terms fewer suffice.
        let sinc = 1.0 - x2 * S[0] * (1.0 - x2 * S[1]);
        (x * sinc, 1.0 - x2 * C[0] * (1.0 - x2 * C[1] * (1.0 - x2 * C[2])), sinc)
    } else if x2 <= 0.01 {
        let sinc = 1.0 - x2 * S[0] * (1.0 - x2 * S[1] * (1.0 - x2 * S[2] * (1.0 - x2 * S[3])));
        let c = 1.0 - x2 * C[0] * (1.0 - x2 * C[1] * (1.0 - x2 * C[2] * (1.0 - x2 * C[3] * (1.0 - x2 * C[4]))));
        (x * sinc, c, sinc)
    } else {
        let (s, c) = x.sin_cos();
        (s, c, s / x)
    }
}

/// `a` wrapped into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let mut w = a % tau;
    if w <= -std::f64::consts::PI {
        w += tau;
    } else if w > std::f64::consts::PI {
        w -= tau;
    }
    w
}

/// A point of the projective plane: `[x, y, w]`. `w = 0` is a direction at infinity.
/// Instantaneous centres use it so that pure translation needs no special case.
pub type Homogeneous = nalgebra::Vector3<f64>;

/// The line through two projective points, or the meet of two lines (both are the cross product).
#[inline]
pub fn join(a: &Homogeneous, b: &Homogeneous) -> Homogeneous {
    a.cross(b)
}

/// Scales a projective point so that its largest component has magnitude 1 (keeps the
/// arithmetic of repeated joins in range).
pub fn normalize_h(p: Homogeneous) -> Homogeneous {
    let m = p.amax();
    if m > 0.0 && m.is_finite() {
        p / m
    } else {
        p
    }
}

#[cfg(test)]
mod tests {
    /// The series agree with libm to rounding on both sides of where they hand over.
    #[test]
    fn small_angle_sin_cos_matches_libm() {
        for x in [0.0, 1e-9, -3e-4, 1e-3, -1.0001e-3, 0.01, -0.05, 0.0999, 0.1, -0.1, 0.1001, 0.7, -2.5] {
            let (s, c) = super::sin_cos_small(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 1.2e-17 + 2.3e-16 * s0.abs() && (c - c0).abs() <= 2.3e-16, "x {x}: ({s}, {c}) against ({s0}, {c0})");
            let sinc = super::sin_cos_sinc_small(x).2;
            let sinc0 = if x == 0.0 { 1.0 } else { s0 / x };
            assert!((sinc - sinc0).abs() <= 3.4e-16, "x {x}: sin x / x {sinc} against {sinc0}");
        }
    }
}
