//! Slider (prismatic joint): point P of body i stays on a line of body j and the two bodies
//! keep their relative angle θ₀ (the one they were drawn with).
//!
//! Φ₁ = n · d = 0                       (as in a pin-in-slot; n = A_j k×u')
//! Φ₂ = φ_i − φ_j − θ₀ = 0              (Φq = [0 0 1 | 0 0 −1], γ = 0)

use super::terms::{angle, projection, DirOn, Pair};
use super::{Glyph, Primary, ReactionFrame, Row};
use crate::math::{perp, Homogeneous};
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
    /// Travel of the sliding point along the guide (the bodies do not turn relative to each
    /// other, so there is no relative angle).
    pub fn motion(&self, f: &[Frame], drawn: &[Frame]) -> super::JointMotion {
        super::JointMotion { sliding: Some(super::sliding(&self.point, &self.line, f, drawn)), ..Default::default() }
    }

    /// Writes the two rows.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (i, j) = (self.point.body, self.line.body);
        let (fi, fj) = (&f[i.0], &f[j.0]);
        let p = Pair::new(fi, self.point.local, fj, self.line.local);
        out.push(Row::joint(i, j, projection(&p, perp(self.line.dir), DirOn::BodyJ, fj), 0.0));
        out.push(Row::joint(i, j, angle(fi, fj), self.theta0));
    }
}

impl Slider {
    /// A slider as drawn: θ₀ is the drawn angle between the two bodies.
    pub fn drawn(point: PointRef, line: LineRef, f: &[Frame]) -> Slider {
        Slider { point, line, theta0: f[point.body.0].phi - f[line.body.0].phi }
    }

    /// The reaction acts at the sliding point, n normal to the line and t along it.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        let u = f[self.line.body.0].rotate(self.line.dir);
        ReactionFrame { point: f[self.point.body.0].pos(self.point.local), n: Some(perp(u)), t: Some(u) }
    }

    /// The bodies translate relative to each other along the line: their centre lies at
    /// infinity, normal to it.
    pub fn primary_centre(&self, f: &[Frame]) -> Primary {
        let n = perp(f[self.line.body.0].rotate(self.line.dir));
        Primary::Centre(Homogeneous::new(n.x, n.y, 0.0))
    }

    /// A ring at the sliding point, on its guide line.
    pub fn glyph(&self, f: &[Frame]) -> Glyph {
        let p = f[self.point.body.0].pos(self.point.local);
        Glyph { ring: Some(p), guide: Some((self.line, p)), ..Glyph::default() }
    }
}
