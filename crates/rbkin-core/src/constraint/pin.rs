//! Pin (revolute) joint: point P of body i and point Q of body j coincide.
//!
//! Φ = r_i + A_i s_P − r_j − A_j s_Q = d = 0                (2 rows: x, y)
//! Φq = [I, k×ρ_P | −I, −k×ρ_Q]
//! γ = ω_i² ρ_P − ω_j² ρ_Q  (= −d̈₀)
//! ∂²Φ/∂φ_i² = −ρ_P,  ∂²Φ/∂φ_j² = ρ_Q  (the angle curvatures of the geometric stiffness)
//!
//! Each row is the projection of d on a world axis ([`super::terms::projection`] with a world
//! direction), which gives exactly these blocks.

use super::terms::{projection, DirOn, Pair};
use super::Row;
use crate::math::Vec2;
use crate::model::{Frame, PointRef};

/// Revolute joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Pin {
    /// The point on the first body.
    pub a: PointRef,
    /// The point on the second body.
    pub b: PointRef,
}

impl Pin {
    /// Writes the two rows.
    #[inline]
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (fi, fj) = (&f[self.a.body.0], &f[self.b.body.0]);
        let p = Pair::new(fi, self.a.local, fj, self.b.local);
        for axis in [Vec2::x(), Vec2::y()] {
            out.push(Row::joint(self.a.body, self.b.body, projection(&p, axis, DirOn::World, fj), 0.0));
        }
    }

    /// Writes [∂²Φ/∂φ_i², ∂²Φ/∂φ_j²] of the two rows.
    pub fn angle_curvatures(&self, f: &[Frame], out: &mut Vec<[f64; 2]>) {
        let rho_p = f[self.a.body.0].rotate(self.a.local);
        let rho_q = f[self.b.body.0].rotate(self.b.local);
        out.push([-rho_p.x, rho_q.x]);
        out.push([-rho_p.y, rho_q.y]);
    }
}
