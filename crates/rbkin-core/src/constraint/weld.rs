//! Weld: two bodies move as one. Point P of body i and point Q of body j coincide and the
//! relative angle stays θ₀.
//!
//! Φ₁,₂ = d = 0                         (as in a pin)
//! Φ₃ = φ_i − φ_j − θ₀ = 0

use super::terms::{angle, projection, DirOn, Pair};
use super::{ReactionFrame, Row};
use crate::math::Vec2;
use crate::model::{Frame, PointRef};

/// Rigid joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Weld {
    /// Point on the first body.
    pub a: PointRef,
    /// Point on the second body (same world position as `a` when drawn).
    pub b: PointRef,
    /// Relative angle held, rad.
    pub theta0: f64,
}

impl Weld {
    /// Writes the three rows.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (i, j) = (self.a.body, self.b.body);
        let (fi, fj) = (&f[i.0], &f[j.0]);
        let p = Pair::new(fi, self.a.local, fj, self.b.local);
        for axis in [Vec2::x(), Vec2::y()] {
            out.push(Row::joint(i, j, projection(&p, axis, DirOn::World, fj), 0.0));
        }
        out.push(Row::joint(i, j, angle(fi, fj), self.theta0));
    }
}

impl Weld {
    /// A weld as drawn: θ₀ is the drawn angle between the two bodies.
    pub fn drawn(a: PointRef, b: PointRef, f: &[Frame]) -> Weld {
        Weld { a, b, theta0: f[a.body.0].phi - f[b.body.0].phi }
    }

    /// The reaction (a force and a couple) acts at the weld point; no preferred frame.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        ReactionFrame { point: f[self.a.body.0].pos(self.a.local), n: None, t: None }
    }
}
