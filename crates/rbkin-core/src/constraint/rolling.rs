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
//!
//! # The contact, for the kinetics
//! Both kinds (and a one-sided pin in a slot) describe their contact the same way
//! ([`ContactGeometry`]): the contact point X on the wheel, the surface's unit normal n
//! toward the wheel, the tangent t along which slip and friction are measured, the gap
//! along n, and how the rows' multipliers give the normal force N (along n, on the wheel)
//! and the friction F (along t, on the wheel). The reaction on the wheel is −Φqᵀλ; its
//! translational part from row k is −λₖ ∂Φₖ/∂r_C.
//!
//! - On a line, ∂Φ₁/∂r_C = σ n_line = n and ∂Φ₂/∂r_C = u = t: N = −λ₁, F = −λ₂;
//!   X = C − R n, gap = σ n_line·d − R.
//! - On a circle, e = d/L: ∂Φ₁/∂r_C = e and ∂Φ₂/∂r_C = −K k×e / L (K of the no-slip row).
//!   External: n = e, t = k×e, K = L: N = −λ₁, F = λ₂; gap = L − (R_j + R).
//!   Internal: n = −e, t = k×n = −k×e, K = −L: N = λ₁, F = λ₂; gap = (R_j − R) − L.
//!   In both X = C − R n and ∂Φ₂/∂(r_C, φ_i) = −(t, −R): a unit force along t at X has
//!   the moment (−R n) × t = −R about C, so −λ₂ ∂Φ₂/∂(r_C, φ_i) is the force λ₂ t at X.
//!
//! The slip is t·(V_i(X) − V_j(X)), and the rate of the gap n·(V_i(X) − V_j(X)) (the
//! normal component of either body's rotation about its circle's centre is zero at X).

use super::gear::{no_slip, Mesh};
use super::terms::{angle, distance, projection, DirOn, Pair};
use super::{field_velocity, point_h, Degenerate, Glyph, Primary, ReactionFrame, Row};
use crate::math::{perp, Vec2};
use crate::model::{BodyId, CircleRef, Frame, LineRef};

/// What a contact's law allows (its friction, whether it may open, whether it has a
/// no-slip row) and how the multipliers of its rows give the forces on the wheel (see the
/// module's opening): the same at every pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// Coulomb friction, if the contact may slip.
    pub friction: Option<Friction>,
    /// One-sided: the restitution of a new contact.
    pub restitution: Option<f64>,
    /// The contact's second row is a no-slip row (rolling contacts; without `friction`
    /// they never slip). A one-sided pin in a slot has none.
    pub no_slip: bool,
    /// N (along n, on the wheel) = `normal_sign` · λ of the contact's first row.
    pub normal_sign: f64,
    /// F (along t, on the wheel) = `tangent_sign` · λ of the no-slip row (0 without one).
    pub tangent_sign: f64,
}

impl ContactLaw {
    /// True when the contact changes during a simulation (regimes, opening, closing).
    pub fn has_events(&self) -> bool {
        self.friction.is_some() || self.restitution.is_some()
    }

    /// The normal force N on the wheel from the multipliers `lambda` of its rows, which
    /// start at row `o`.
    pub fn normal(&self, lambda: &[f64], o: usize) -> f64 {
        self.normal_sign * lambda[o]
    }

    /// The friction force F along t on the wheel from the no-slip row's multiplier (0
    /// without one).
    pub fn friction_force(&self, lambda: &[f64], o: usize) -> f64 {
        if self.no_slip {
            self.tangent_sign * lambda[o + 1]
        } else {
            0.0
        }
    }
}

/// A contact at a pose: where it is, its directions and its gap (see the module's opening).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactGeometry {
    /// The body that touches (the wheel, the pin's body).
    pub body: BodyId,
    /// The body whose surface it touches.
    pub surface: BodyId,
    /// Contact point on `body`, world, m.
    pub point: Vec2,
    /// Unit normal of the surface toward `body` (the sense the surface pushes it).
    pub n: Vec2,
    /// Unit tangent, along which slip and friction are measured.
    pub t: Vec2,
    /// Distance from the surface along n, m (positive: clear of it).
    pub gap: f64,
    /// The wheel's radius (0 for a point), m: with the body's rate, a speed scale.
    pub radius: f64,
    /// The surface's radius of curvature, m (infinite for a line): a body may pass through
    /// a curved surface between two looks at its gap, never through a line without its
    /// normal velocity reversing.
    pub surface_radius: f64,
}

impl ContactGeometry {
    /// The slip velocity t·(V_body(X) − V_surface(X)), m/s.
    pub fn slip(&self, f: &[Frame]) -> f64 {
        self.t.dot(&(field_velocity(&f[self.body.0], self.point) - field_velocity(&f[self.surface.0], self.point)))
    }
}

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
    /// One-sided: the restitution of a new contact, and whether it is open in the drawn
    /// pose, if the wheel may leave the circle.
    pub unilateral: Option<(f64, bool)>,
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

impl RollingLine {
    /// The wheel centre's travel along the line, and the contact with its slip velocity.
    pub fn motion(&self, f: &[Frame], drawn: &[Frame]) -> super::JointMotion {
        let centre = crate::model::PointRef { body: self.wheel.body, local: self.wheel.center };
        super::JointMotion {
            sliding: Some(super::sliding(&centre, &self.line, f, drawn)),
            turn: None,
            contact: super::contact(self.wheel.body, self.line.body, &self.reaction_frame(f), f),
        }
    }

    /// A wheel rolling on a line as drawn: the side σ the wheel lies on, c₀ from the drawn
    /// pose, and the contact's gap σ n·d − R (0 for a wheel drawn touching, negative for
    /// one drawn overlapping the line). `unilateral` is the restitution of a one-sided
    /// contact, which starts open where the wheel is drawn clear of the line.
    pub fn drawn(wheel: CircleRef, line: LineRef, friction: Option<Friction>, unilateral: Option<f64>, f: &[Frame]) -> (RollingLine, f64) {
        let (fi, fj) = (&f[wheel.body.0], &f[line.body.0]);
        let d = fi.pos(wheel.center) - fj.pos(line.local);
        let u = fj.rotate(line.dir);
        let side = if perp(u).dot(&d) >= 0.0 { 1.0 } else { -1.0 };
        let c0 = u.dot(&d) + side * wheel.radius * (fi.phi - fj.phi);
        let gap = side * perp(u).dot(&d) - wheel.radius;
        let unilateral = unilateral.map(|e| (e, gap > 1e-9));
        (RollingLine { wheel, line, side, c0, friction, unilateral }, gap)
    }

    /// The contact point of the wheel, n the line's normal toward the wheel, t along the
    /// line.
    fn contact(&self, f: &[Frame]) -> (Vec2, Vec2, Vec2) {
        let u = f[self.line.body.0].rotate(self.line.dir);
        let n = perp(u) * self.side;
        (f[self.wheel.body.0].pos(self.wheel.center) - n * self.wheel.radius, n, u)
    }

    /// The contact: X = C − R n, n = σ k×u, t = u, gap σ n_line·d − R.
    pub fn geometry(&self, f: &[Frame]) -> ContactGeometry {
        let (fi, fj) = (&f[self.wheel.body.0], &f[self.line.body.0]);
        let u = fj.rotate(self.line.dir);
        let n = perp(u) * self.side;
        let c = fi.pos(self.wheel.center);
        ContactGeometry {
            body: self.wheel.body,
            surface: self.line.body,
            point: c - n * self.wheel.radius,
            n,
            t: u,
            gap: n.dot(&(c - fj.pos(self.line.local))) - self.wheel.radius,
            radius: self.wheel.radius,
            surface_radius: f64::INFINITY,
        }
    }

    /// The contact's law: N = −λ₁, F = −λ₂.
    pub fn law(&self) -> ContactLaw {
        ContactLaw { friction: self.friction, restitution: self.unilateral.map(|u| u.0), no_slip: true, normal_sign: -1.0, tangent_sign: -1.0 }
    }

    /// The reaction acts at the contact point: the normal force along n, friction along t.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        let (p, n, u) = self.contact(f);
        ReactionFrame { point: p, n: Some(n), t: Some(u) }
    }

    /// Rolling without slip: the contact point is the centre of the wheel and the line's body.
    pub fn primary_centre(&self, f: &[Frame]) -> Primary {
        Primary::Centre(point_h(self.contact(f).0))
    }

    /// The line the wheel rolls on (hatched away from the wheel's centre).
    pub fn glyph(&self, f: &[Frame]) -> Glyph {
        Glyph { guide: Some((self.line, f[self.wheel.body.0].pos(self.wheel.center))), ..Glyph::default() }
    }
}

impl RollingCircle {
    /// The contact of the two circles with its slip velocity.
    pub fn motion(&self, f: &[Frame]) -> super::JointMotion {
        super::JointMotion { contact: super::contact(self.wheel.body, self.on.body, &self.reaction_frame(f), f), ..Default::default() }
    }

    /// The gap of a circle as drawn on (or inside) circle `on`: 0 for a wheel drawn
    /// touching, positive for one drawn clear of the rim (a one-sided contact starts
    /// open), negative for one drawn overlapping it.
    pub fn drawn_gap(wheel: &CircleRef, on: &CircleRef, mesh: Mesh, f: &[Frame]) -> f64 {
        let l = (f[wheel.body.0].pos(wheel.center) - f[on.body.0].pos(on.center)).norm();
        match mesh {
            Mesh::External => l - (on.radius + wheel.radius),
            Mesh::Internal => (on.radius - wheel.radius) - l,
        }
    }

    /// The contact: e = d/L from `on`'s centre to the wheel's, n = e outside (n = −e
    /// inside), t = k×n, X = C − R n.
    pub fn geometry(&self, f: &[Frame]) -> ContactGeometry {
        let (ci, cj) = (f[self.wheel.body.0].pos(self.wheel.center), f[self.on.body.0].pos(self.on.center));
        let d = ci - cj;
        let l = d.norm();
        let e = d.try_normalize(0.0).unwrap_or_else(Vec2::x);
        let (n, gap) = match self.mesh {
            Mesh::External => (e, l - (self.on.radius + self.wheel.radius)),
            Mesh::Internal => (-e, (self.on.radius - self.wheel.radius) - l),
        };
        ContactGeometry {
            body: self.wheel.body,
            surface: self.on.body,
            point: ci - n * self.wheel.radius,
            n,
            t: perp(n),
            gap,
            radius: self.wheel.radius,
            surface_radius: self.on.radius,
        }
    }

    /// The contact's law: N = −λ₁ outside, λ₁ inside; F = λ₂.
    pub fn law(&self) -> ContactLaw {
        let normal_sign = if self.mesh == Mesh::External { -1.0 } else { 1.0 };
        ContactLaw { friction: self.friction, restitution: self.unilateral.map(|u| u.0), no_slip: true, normal_sign, tangent_sign: 1.0 }
    }

    /// The reaction acts at the contact point on the circle `on`; n points from the contact
    /// into the wheel (outward from `on` for external contact, inward for internal), t ⟂ n.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        let (ci, cj) = (f[self.wheel.body.0].pos(self.wheel.center), f[self.on.body.0].pos(self.on.center));
        let e = (ci - cj).try_normalize(0.0).unwrap_or_else(Vec2::x);
        let n = if self.mesh == Mesh::External { e } else { -e };
        ReactionFrame { point: cj + e * self.on.radius, n: Some(n), t: Some(perp(n)) }
    }

    /// The contact point is the centre of the two bodies (none where the centres coincide).
    pub fn primary_centre(&self, f: &[Frame]) -> Primary {
        let (ci, cj) = (f[self.wheel.body.0].pos(self.wheel.center), f[self.on.body.0].pos(self.on.center));
        let d = ci - cj;
        let l = d.norm();
        if l > 0.0 {
            Primary::Centre(point_h(cj + d * (self.on.radius / l)))
        } else {
            Primary::None
        }
    }
}
