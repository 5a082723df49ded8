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
    if m > 0.0 && m.is_finite() { p / m } else { p }
}
