//! Pin (revolute) joint: point P of body i and point Q of body j coincide.
//!
//! Φ = r_i + A_i s_P − r_j − A_j s_Q = d = 0                (2 rows: x, y)
//! Φq = [I, k×ρ_P | −I, −k×ρ_Q]
//! γ = ω_i² ρ_P − ω_j² ρ_Q  (= −d̈₀)
//! ∂²Φ/∂φ_i² = −ρ_P,  ∂²Φ/∂φ_j² = ρ_Q  (the angle curvatures of the geometric stiffness)
//!
//! Each row is the projection of d on a world axis ([`super::terms::projection`] with a world
//! direction), which gives exactly these blocks.

use super::Row;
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
    /// Writes the two rows, from the formulas above (the projections of d on the world
    /// axes written out: the same numbers as the general term for a fraction of the work,
    /// and pins are most of the rows a simulation evaluates; a test holds the two equal).
    #[inline]
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (fi, fj) = (&f[self.a.body.0], &f[self.b.body.0]);
        let (rp, rq) = (fi.rotate(self.a.local), fj.rotate(self.b.local));
        let d = fi.r + rp - fj.r - rq;
        let gamma = rp * (fi.omega * fi.omega) - rq * (fj.omega * fj.omega);
        let (a, b) = (self.a.body, self.b.body);
        out.extend_from_slice(&[
            Row { a, b, phi: d.x, ja: [1.0, 0.0, -rp.y], jb: [-1.0, 0.0, rq.y], phi_t: 0.0, gamma: gamma.x },
            Row { a, b, phi: d.y, ja: [0.0, 1.0, rp.x], jb: [0.0, -1.0, -rq.x], phi_t: 0.0, gamma: gamma.y },
        ]);
    }

    /// Writes [∂²Φ/∂φ_i², ∂²Φ/∂φ_j²] of the two rows.
    pub fn angle_curvatures(&self, f: &[Frame], out: &mut Vec<[f64; 2]>) {
        let rho_p = f[self.a.body.0].rotate(self.a.local);
        let rho_q = f[self.b.body.0].rotate(self.b.local);
        out.push([-rho_p.x, rho_q.x]);
        out.push([-rho_p.y, rho_q.y]);
    }
}

#[cfg(test)]
mod tests {
    use super::super::terms::{projection, DirOn, Pair};
    use super::*;
    use crate::math::Vec2;
    use crate::model::BodyId;

    /// The two rows as projections of d on the world axes (the general term every
    /// point-on-point constraint is built from), which [`Pin::eval`] must agree with.
    fn eval_by_projection(pin: &Pin, f: &[Frame], out: &mut Vec<Row>) {
        let (fi, fj) = (&f[pin.a.body.0], &f[pin.b.body.0]);
        let p = Pair::new(fi, pin.a.local, fj, pin.b.local);
        for axis in [Vec2::x(), Vec2::y()] {
            out.push(Row::joint(pin.a.body, pin.b.body, projection(&p, axis, DirOn::World, fj), 0.0));
        }
    }

    /// The written-out rows equal the projections, on moving and ground frames.
    #[test]
    fn eval_matches_the_projections() {
        let frame = |phi: f64, x: f64, y: f64, vx: f64, vy: f64, omega: f64| Frame {
            r: Vec2::new(x, y),
            phi,
            cs: (phi.cos(), phi.sin()),
            v: Vec2::new(vx, vy),
            omega,
            ..Frame::GROUND
        };
        let frames = [Frame::GROUND, frame(0.7, 0.3, -1.2, 2.0, -0.5, 3.1), frame(-2.4, 1.1, 0.4, -0.3, 0.8, -7.5)];
        for (ia, ib) in [(1, 2), (2, 1), (1, 0), (0, 2)] {
            let pin = Pin {
                a: PointRef { body: BodyId(ia), local: Vec2::new(0.25, -0.4) },
                b: PointRef { body: BodyId(ib), local: Vec2::new(-0.6, 0.15) },
            };
            let (mut fast, mut slow) = (Vec::new(), Vec::new());
            pin.eval(&frames, &mut fast);
            eval_by_projection(&pin, &frames, &mut slow);
            assert_eq!(fast.len(), 2);
            for (x, y) in fast.iter().zip(&slow) {
                let close = |p: f64, q: f64| (p - q).abs() <= 1e-15 * (1.0 + q.abs());
                assert!(x.a == y.a && x.b == y.b, "{x:?} {y:?}");
                assert!(close(x.phi, y.phi) && close(x.phi_t, y.phi_t) && close(x.gamma, y.gamma), "{x:?}\n{y:?}");
                assert!((0..3).all(|k| close(x.ja[k], y.ja[k]) && close(x.jb[k], y.jb[k])), "{x:?}\n{y:?}");
            }
        }
    }
}
