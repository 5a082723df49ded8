//! Slider (prismatic joint): point P of body i stays on a line of body j and the two bodies
//! keep their relative angle θ₀ (the one they were drawn with).
//!
//! Φ₁ = n · d = 0                       (as in a pin-in-slot; n = A_j k×u')
//! Φ₂ = φ_i − φ_j − θ₀ = 0              (Φq = [0 0 1 | 0 0 −1], γ = 0)

use super::terms::{angle, projection, DirOn, Pair};
use super::Row;
use crate::math::perp;
use crate::model::{Frame, LineRef, PointRef};

/// Prismatic joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Slider {
    /// The point of the sliding body.
    pub point: PointRef,
    /// The guide line.
    pub line: LineRef,
    /// Relative angle φ_i − φ_j held, rad.
    pub theta0: f64,
}

impl Slider {
    /// Writes the two rows.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (i, j) = (self.point.body, self.line.body);
        let (fi, fj) = (&f[i.0], &f[j.0]);
        let p = Pair::new(fi, self.point.local, fj, self.line.local);
        out.push(Row::joint(i, j, projection(&p, perp(self.line.dir), DirOn::BodyJ, fj), 0.0));
        out.push(Row::joint(i, j, angle(fi, fj), self.theta0));
    }
}
