//! Rolling without slip of a circle (body i: centre C = r_i + A_i s_C, radius R).
//!
//! # On a line
//! Line of body j through Q with unit direction u = A_j u' and normal n = k×u. The wheel
//! lies on side σ = ±1 of the line (fixed when the scene is drawn). With d = r_C − r_Q:
//!
//! Φ₁ = σ n·d − R = 0                              (contact: the centre is R from the line)
//! Φ₂ = u·d + σ R (φ_i − φ_j) − c₀ = 0            (no slip, measured in body j's frame)
//!
//! Φ₂ says the centre advances along the line by exactly the arc it unrolls: on the ground
//! with the wheel above (σ = +1), moving right (u·ḋ > 0) needs ω < 0, clockwise. A cord
//! wound on a drum is the same constraint with the cord's line as the line (Ex. 8.6).
//! Both rows are projections of d ([`super::terms::projection`]) plus a multiple of
//! φ_i − φ_j, so their Jacobians and γ come from those terms.
//!
//! # On a circle
//! Circle of body j with centre D and radius R_j; external contact (the circles touch from
//! outside) or internal (circle i rolls inside circle j). With d = r_C − r_D, L = |d| and
//! θ = atan2(d):
//!
//! Φ₁ = L − (R_j + R) = 0   (external)        Φ₁ = L − (R_j − R) = 0   (internal)
//! Φ₂ = the no-slip row of [`super::gear`].

use super::gear::{no_slip, Mesh};
use super::terms::{angle, distance, projection, DirOn, Pair};
use super::{Degenerate, Row};
use crate::math::perp;
use crate::model::{CircleRef, Frame, LineRef};

/// A circle rolling on a line.
#[derive(Clone, Debug, PartialEq)]
pub struct RollingLine {
    /// The rolling circle.
    pub wheel: CircleRef,
    /// The line it rolls on.
    pub line: LineRef,
    /// Side of the line the centre is on: +1 along n = k×u, −1 against.
    pub side: f64,
    /// Constant of the no-slip row (from the drawn pose).
    pub c0: f64,
    /// Coulomb friction, if the contact may slip (kinetics).
    pub friction: Option<Friction>,
    /// One-sided: the restitution of a new contact, and whether it is open in the drawn
    /// pose, if the wheel may leave the line.
    pub unilateral: Option<(f64, bool)>,
}

/// Coulomb friction coefficients of a contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// μs.
    pub mu_static: f64,
    /// μk.
    pub mu_kinetic: f64,
}

impl RollingLine {
    /// Writes the two rows.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (i, j) = (self.wheel.body, self.line.body);
        let (fi, fj) = (&f[i.0], &f[j.0]);
        let p = Pair::new(fi, self.wheel.center, fj, self.line.local);
        let normal = projection(&p, perp(self.line.dir), DirOn::BodyJ, fj);
        let along = projection(&p, self.line.dir, DirOn::BodyJ, fj);
        let s = self.side;
        let r = self.wheel.radius;
        let contact = super::terms::Term::default().plus(s, normal);
        out.push(Row::joint(i, j, contact, r));
        out.push(Row::joint(i, j, along.plus(s * r, angle(fi, fj)), self.c0));
    }
}

/// A circle rolling on another circle.
#[derive(Clone, Debug, PartialEq)]
pub struct RollingCircle {
    /// The rolling circle (body i).
    pub wheel: CircleRef,
    /// The circle it rolls on (body j).
    pub on: CircleRef,
    /// Inside (`Internal`) or outside (`External`) of `on`.
    pub mesh: Mesh,
    /// Constant of the no-slip row.
    pub c0: f64,
    /// Coulomb friction, if the contact may slip (kinetics).
    pub friction: Option<Friction>,
}

impl RollingCircle {
    /// Writes the two rows.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) -> Result<(), Degenerate> {
        let (i, j) = (self.wheel.body, self.on.body);
        let p = Pair::new(&f[i.0], self.wheel.center, &f[j.0], self.on.center);
        let dist = distance(&p).ok_or(Degenerate)?;
        let l0 = match self.mesh {
            Mesh::External => self.on.radius + self.wheel.radius,
            Mesh::Internal => self.on.radius - self.wheel.radius,
        };
        out.push(Row::joint(i, j, dist, l0));
        out.push(no_slip(&self.wheel, &self.on, self.mesh, self.c0, f)?);
        Ok(())
    }
}
