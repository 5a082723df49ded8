//! Cord wound on a drum: an inextensible cord leaves a drum (body i: centre C, radius R)
//! tangentially along a fixed world direction u and is tied to point P of body j. Its
//! length is fixed, so what unwinds from the drum is what the end moves along u.
//!
//! The cord leaves from the side n of the drum (n ⟂ u, fixed by the drawn pose); the
//! drum's material point there moves along u at ω R (k×n)·u. With d = r_P − r_C and
//! s = (k×n)·u = ±1:
//!
//! Φ = u·d − s R φ_i − c₀ = 0                       (1 row)
//! Φq = [uᵀ, u·(k×ρ_P)] on j, [−uᵀ, −u·(k×ρ_C) − s R] on i,   γ = −u·d̈₀
//!
//! Hanging collars on a pulley (Ex. 9.2: y_A + 0.12 φ = const on the left, y_B − 0.18 φ =
//! const on the right) and a hanging mass on a drum (Ex. 10.2) are this joint. The cord
//! direction is fixed in the world, which is exact while the drum's centre does not move
//! across the cord (fixed axles); a drum that travels along its cord (Ex. 8.6) is a
//! rolling joint on the cord's line instead.

use super::terms::{projection, DirOn, Pair};
use super::{Glyph, ReactionFrame, Row};
use crate::math::{perp, Vec2};
use crate::model::{CircleRef, Frame, PointRef};

/// A cord from a drum to a point.
#[derive(Clone, Debug, PartialEq)]
pub struct Cord {
    /// The drum.
    pub drum: CircleRef,
    /// The tied point.
    pub end: PointRef,
    /// Unit world direction from the drum to the end.
    pub dir: Vec2,
    /// s = (k×n)·u, ±1.
    pub side: f64,
    /// Constant from the drawn pose.
    pub c0: f64,
}

impl Cord {
    /// Writes the row.
    pub fn eval(&self, f: &[Frame], out: &mut Vec<Row>) {
        let (j, i) = (self.end.body, self.drum.body);
        let (fj, fi) = (&f[j.0], &f[i.0]);
        let p = Pair::new(fj, self.end.local, fi, self.drum.center);
        let mut t = projection(&p, self.dir, DirOn::World, fi);
        t.value -= self.side * self.drum.radius * fi.phi;
        t.gb[2] -= self.side * self.drum.radius;
        out.push(Row::joint(j, i, t, self.c0));
    }
}

impl Cord {
    /// A cord as drawn, leaving the drum along the world direction `dir` toward its end;
    /// `None` where the end lies on the drum's axis line (the side it leaves from is not
    /// defined).
    pub fn drawn(drum: CircleRef, end: PointRef, dir: Vec2, f: &[Frame]) -> Option<Cord> {
        let (fc, fe) = (&f[drum.body.0], &f[end.body.0]);
        let d = fe.pos(end.local) - fc.pos(drum.center);
        let across = d - dir * dir.dot(&d);
        if !(across.norm() > 1e-9) {
            return None;
        }
        let side = perp(across.normalize()).dot(&dir).signum();
        Some(Cord { drum, end, dir, side, c0: dir.dot(&d) - side * drum.radius * fc.phi })
    }

    /// The tension acts at the tied point, along the cord.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        ReactionFrame { point: f[self.end.body.0].pos(self.end.local), n: None, t: Some(self.dir) }
    }

    /// The straight strand from where the cord leaves the drum to its end.
    pub fn glyph(&self, f: &[Frame]) -> Glyph {
        let centre = f[self.drum.body.0].pos(self.drum.center);
        let end = f[self.end.body.0].pos(self.end.local);
        let n = perp(self.dir);
        let side = if n.dot(&(end - centre)) >= 0.0 { 1.0 } else { -1.0 };
        let leave = centre + n * (side * self.drum.radius);
        let finite = (end - leave).norm().is_finite();
        Glyph { strand: finite.then_some((leave, end)), ..Glyph::default() }
    }
}
