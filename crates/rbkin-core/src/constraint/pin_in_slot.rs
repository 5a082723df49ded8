//! Pin-in-slot (point on a line): point P of body i stays on a line of body j; rotation free.
//! Plungers pressing on a rod end (Ex. 8.4), ends of a bar on a wall and a floor (Ex. 9.3),
//! the pin of a quick-return mechanism in its slotted arm.
//!
//! The line passes through Q (body j) with unit direction u = A_j u'; its normal is
//! n = k×u. With d = r_P − r_Q:
//!
//! Φ = n · d = 0                                              (1 row)
//! ∂Φ/∂(r, φ)_i = [nᵀ, n·(k×ρ_P)],  ∂Φ/∂(r, φ)_j = [−nᵀ, −n·(k×ρ_Q) + (k×n)·d]
//! γ = −[n·d̈₀ + 2ω_j (k×n)·ḋ − ω_j² n·d]
//!
//! (the projection of [`super::terms::projection`] with w = n turning with body j).

use super::terms::{projection, DirOn, Pair};
use super::{Glyph, Primary, ReactionFrame, Row};
use crate::math::{perp, Homogeneous};
use crate::model::{Frame, LineRef, PointRef};

/// A point held on a line.
#[derive(Clone, Debug, PartialEq)]
pub struct PinInSlot {
    /// The sliding point.
    pub point: PointRef,
    /// The line (slot, guide, wall, plunger face).
    pub line: LineRef,
    /// One-sided contact: the side of the line the point's body is on (±1, along k×u), the
    /// restitution of a new contact, and whether it is open in the drawn pose.
    pub unilateral: Option<(f64, f64, bool)>,
}

impl PinInSlot {
    /// Writes the row.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (fi, fj) = (&f[self.point.body.0], &f[self.line.body.0]);
        let p = Pair::new(fi, self.point.local, fj, self.line.local);
        let t = projection(&p, perp(self.line.dir), DirOn::BodyJ, fj);
        out.push(Row::joint(self.point.body, self.line.body, t, 0.0));
    }
}

impl PinInSlot {
    /// The pin's travel along the slot and the relative turn of its body to the slot's.
    pub fn motion(&self, f: &[Frame], drawn: &[Frame]) -> super::JointMotion {
        super::JointMotion {
            sliding: Some(super::sliding(&self.point, &self.line, f, drawn)),
            turn: Some(super::turn(self.point.body, self.line.body, f, drawn)),
            contact: None,
        }
    }

    /// For a one-sided contact as drawn: `side`, the normal distance of the point's body's
    /// mass centre (frame origin) from the line, whose sign says which side the contact
    /// pushes toward (0: undefined), and `gap`, the point's distance from the line measured
    /// toward that side (negative: drawn on the wrong side).
    pub fn drawn_side(point: PointRef, line: LineRef, f: &[Frame]) -> (f64, f64) {
        let (fi, fj) = (&f[point.body.0], &f[line.body.0]);
        let n = perp(fj.rotate(line.dir));
        let side = n.dot(&(fi.r - fj.pos(line.local)));
        (side, side.signum() * n.dot(&(fi.pos(point.local) - fj.pos(line.local))))
    }

    /// A one-sided contact's geometry: X the pin, n = side · k×u toward the body, t = u,
    /// gap n·d. `None` for a two-sided slot.
    pub fn geometry(&self, f: &[Frame]) -> Option<super::ContactGeometry> {
        let (side, _, _) = self.unilateral?;
        let (fi, fj) = (&f[self.point.body.0], &f[self.line.body.0]);
        let u = fj.rotate(self.line.dir);
        let n = perp(u) * side;
        let x = fi.pos(self.point.local);
        Some(super::ContactGeometry {
            body: self.point.body,
            surface: self.line.body,
            point: x,
            n,
            t: u,
            gap: n.dot(&(x - fj.pos(self.line.local))),
            radius: 0.0,
            surface_radius: f64::INFINITY,
        })
    }

    /// A one-sided contact's law (no friction; N = −side λ): `None` for a two-sided slot.
    pub fn law(&self) -> Option<super::ContactLaw> {
        self.unilateral.map(|(side, e, _)| super::ContactLaw { friction: None, restitution: Some(e), no_slip: false, normal_sign: -side, tangent_sign: 0.0 })
    }

    /// The reaction acts at the pin, n normal to the slot and t along it.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        let u = f[self.line.body.0].rotate(self.line.dir);
        ReactionFrame { point: f[self.point.body.0].pos(self.point.local), n: Some(perp(u)), t: Some(u) }
    }

    /// The pin's velocity relative to the slot is along the slot, so the centre lies on
    /// the slot's normal through the pin: the points X with u·(X − P) = 0, the line
    /// [u, −u·P].
    pub fn primary_centre(&self, f: &[Frame]) -> Primary {
        let u = f[self.line.body.0].rotate(self.line.dir);
        let p = f[self.point.body.0].pos(self.point.local);
        Primary::Line(Homogeneous::new(u.x, u.y, -u.dot(&p)))
    }

    /// A ring at the pin, on its slot's line (the hatched side away from the body).
    pub fn glyph(&self, f: &[Frame]) -> Glyph {
        let fi = &f[self.point.body.0];
        Glyph { ring: Some(fi.pos(self.point.local)), guide: Some((self.line, fi.r)), ..Glyph::default() }
    }
}
