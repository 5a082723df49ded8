//! No-slip contact of two circles: gears, friction wheels, a disk rolling on a disk.
//! Circle a (body i: centre C, radius R_a) and circle b (body j: centre D, radius R_b).
//! Only the no-slip condition is imposed; the centres are held by other joints (axles,
//! or the contact row of [`super::rolling::RollingCircle`]).
//!
//! With d = r_C − r_D and θ = atan2(d) (the bearing of a's centre seen from b's):
//!
//! external: Φ = R_a φ_a + R_b φ_b − (R_a + R_b) θ − c₀ = 0
//! internal (a inside b): Φ = R_a φ_a − R_b φ_b + (R_b − R_a) θ − c₀ = 0
//!
//! Derivation (external): in b's frame the contact point of a is C − R_a e, e = d/|d|, and
//! its velocity (R_a + R_b) θ̇' k×e − R_a ω_a' k×e must vanish, where primes are relative
//! to b (ω_a' = ω_a − ω_b, θ' = θ − φ_b). Integrating gives the row above. On fixed axles
//! θ is constant and the row reads R_a ω_a = −R_b ω_b: the wheels turn in opposite senses.
//! Internal: the contact point is C + R_a e and (R_b − R_a) θ̇' = −R_a ω_a'.
//!
//! Writing Φ = R_a φ_a + s R_b φ_b − K θ − c₀ (s = +1, K = R_a + R_b external;
//! s = −1, K = R_a − R_b internal), Φq = [R_a on φ_a, s R_b on φ_b] − K ∂θ/∂q and
//! γ = K · bias(θ) (see [`super::terms::bearing`]). θ is defined modulo 2π, so the residual
//! is wrapped into (−π|K|, π|K|].

use super::terms::{bearing, Pair, Term};
use super::{point_h, Degenerate, Primary, ReactionFrame, Row};
use crate::math::{perp, Vec2};
use crate::model::{CircleRef, Frame};

/// Which sides of the circles touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mesh {
    /// The circles touch from outside (spur gears: opposite senses).
    External,
    /// The first circle is inside the second (ring gear: same sense).
    Internal,
}

/// A no-slip contact between two circles.
#[derive(Clone, Debug, PartialEq)]
pub struct Gear {
    /// First circle.
    pub a: CircleRef,
    /// Second circle.
    pub b: CircleRef,
    /// Contact side.
    pub mesh: Mesh,
    /// Constant from the drawn pose.
    pub c0: f64,
}

impl Gear {
    /// Writes the row.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) -> Result<(), Degenerate> {
        out.push(no_slip(&self.a, &self.b, self.mesh, self.c0, f)?);
        Ok(())
    }
}

/// The no-slip row shared by gears and circle-on-circle rolling, before subtracting `c0`
/// when `c0` is `None` (used to measure the constant of a drawn pose).
pub fn no_slip_value(a: &CircleRef, b: &CircleRef, mesh: Mesh, f: &[Frame]) -> Result<Term, Degenerate> {
    let (fi, fj) = (&f[a.body.0], &f[b.body.0]);
    let p = Pair::new(fi, a.center, fj, b.center);
    let theta = bearing(&p).ok_or(Degenerate)?;
    let (s, k) = match mesh {
        Mesh::External => (1.0, a.radius + b.radius),
        Mesh::Internal => (-1.0, a.radius - b.radius),
    };
    let spin = Term { value: a.radius * fi.phi + s * b.radius * fj.phi, ga: [0.0, 0.0, a.radius], gb: [0.0, 0.0, s * b.radius], bias: 0.0 };
    Ok(spin.plus(-k, theta))
}

/// The period 2π|K| of the no-slip row's residual (θ is defined modulo 2π).
pub fn no_slip_period(a: &CircleRef, b: &CircleRef, mesh: Mesh) -> f64 {
    std::f64::consts::TAU
        * match mesh {
            Mesh::External => a.radius + b.radius,
            Mesh::Internal => (a.radius - b.radius).abs(),
        }
}

/// The no-slip row with its residual wrapped modulo 2π|K|.
pub fn no_slip(a: &CircleRef, b: &CircleRef, mesh: Mesh, c0: f64, f: &[Frame]) -> Result<Row, Degenerate> {
    let t = no_slip_value(a, b, mesh, f)?;
    let mut row = Row::joint(a.body, b.body, t, c0);
    row.phi = wrap(row.phi, no_slip_period(a, b, mesh));
    Ok(row)
}

/// `phi` wrapped into (−period/2, period/2] (unchanged for a period of 0).
pub fn wrap(phi: f64, period: f64) -> f64 {
    if period > 0.0 {
        phi - period * (phi / period).round()
    } else {
        phi
    }
}

impl Gear {
    /// The pitch point, the first gear's pitch-line velocity there and the slip (zero).
    pub fn motion(&self, f: &[Frame]) -> super::JointMotion {
        super::JointMotion { contact: super::contact(self.a.body, self.b.body, &self.reaction_frame(f), f), ..Default::default() }
    }

    /// The tooth force acts at the contact on circle `b`'s pitch circle, n along the line
    /// of centres (from b toward a), t ⟂ n.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        let (ca, cb) = (f[self.a.body.0].pos(self.a.center), f[self.b.body.0].pos(self.b.center));
        let e = (ca - cb).try_normalize(0.0).unwrap_or_else(Vec2::x);
        ReactionFrame { point: cb + e * self.b.radius, n: Some(e), t: Some(perp(e)) }
    }

    /// The pitch point, on the line of centres at R_b/(R_a ± R_b) of the way from b's
    /// centre (none where the centres coincide or an internal pair has equal radii).
    pub fn primary_centre(&self, f: &[Frame]) -> Primary {
        let (ca, cb) = (f[self.a.body.0].pos(self.a.center), f[self.b.body.0].pos(self.b.center));
        let denom = match self.mesh {
            Mesh::External => self.a.radius + self.b.radius,
            Mesh::Internal => self.b.radius - self.a.radius,
        };
        if denom.abs() > 0.0 {
            Primary::Centre(point_h(cb + (ca - cb) * (self.b.radius / denom)))
        } else {
            Primary::None
        }
    }
}
