//! Pin (revolute) joint: point P of body i and point Q of body j coincide.
//!
//! Φ = r_i + A_i s_P − r_j − A_j s_Q = d = 0                (2 rows: x, y)
//! Φq = [I, k×ρ_P | −I, −k×ρ_Q]
//! γ = ω_i² ρ_P − ω_j² ρ_Q  (= −d̈₀)
//! ∂²Φ/∂φ_i² = −ρ_P,  ∂²Φ/∂φ_j² = ρ_Q  (the angle curvatures of the geometric stiffness)
//!
//! Each row is the projection of d on a world axis ([`super::terms::projection`] with a world
//! direction), which gives exactly these blocks.
//!
//! # Discrete gradient (for the midpoint method)
//! Over a step from q₀ to q₁ a body turns by Δφ, and for any local vector s
//! A(φ₁) s − A(φ₀) s = 2 sin(Δφ/2) k × A(φ̄) s, with φ̄ = (φ₀ + φ₁)/2. So with
//! ρ̄ = A(φ̄) s (the point's arm at the mean angle) and σ(Δφ) = 2 sin(Δφ/2)/Δφ, the rows
//!
//! ```text
//! Φ̄ = [I, σ_i k×ρ̄_P | −I, −σ_j k×ρ̄_Q]
//! ```
//!
//! meet Φ(q₁) − Φ(q₀) = Φ̄ Δq exactly, at any Δφ: a discrete gradient in closed form (it
//! tends to Φq at φ̄ as Δφ → 0). Its angle columns depend only on their own body's Δφ,
//! through dρ̄/dΔφ = ½ k×ρ̄ and σ′ = (cos(Δφ/2) − σ)/Δφ:
//!
//! ```text
//! ∂(σ k×ρ̄)/∂Δφ = σ′ k×ρ̄ − (σ/2) ρ̄
//! ```
//!
//! so the Newton matrix of the midpoint method, which needs ∂(Φ̄ᵀλ)/∂Δq, stays diagonal
//! in each body's angle and is exact for pins.

use super::{point_h, Glyph, Primary, ReactionFrame, Row};
use crate::math::{perp, rotate_cs};
use crate::model::{Frame, PointRef};

/// A body's turn over a step, for [`Pin::discrete_gradient`]: the rotation (cos, sin) at
/// the mean angle φ̄, σ(Δφ) = 2 sin(Δφ/2)/Δφ and σ′(Δφ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// cos φ̄, sin φ̄.
    pub cs: (f64, f64),
    /// σ(Δφ).
    pub sigma: f64,
    /// dσ/dΔφ.
    pub dsigma: f64,
}

impl Turn {
    /// No turn, at angle 0 (the ground).
    pub const NONE: Turn = Turn { cs: (1.0, 0.0), sigma: 1.0, dsigma: 0.0 };

    /// The turn that ended at `end` (the frame at φ₁) after turning by `dphi`.
    #[inline]
    pub fn new(end: &Frame, dphi: f64) -> Turn {
        let x = 0.5 * dphi;
        // σ = sin(x)/x, and σ′ = (cos x − σ)/Δφ.
        let (sh, ch, sigma) = crate::math::sin_cos_sinc_small(x);
        let (c1, s1) = end.cs;
        // A(φ̄) = A(φ₁) A(−Δφ/2).
        let cs = (c1 * ch + s1 * sh, s1 * ch - c1 * sh);
        // Up to |x| = 0.1, where the quotient would cancel, σ′'s series
        // −(x/6) (1 − x²/10 + x⁴/280 − x⁶/15120) (truncation under 1e-14 relative; σ′
        // only enters the Newton matrix).
        let x2 = x * x;
        let dsigma = if x2 <= 0.01 {
            -x * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 10.0) * (1.0 - x2 * (1.0 / 28.0) * (1.0 - x2 * (1.0 / 54.0))))
        } else {
            (ch - sigma) * (0.5 / x)
        };
        Turn { cs, sigma, dsigma }
    }
}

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

    /// γ of the two rows from the rows themselves (as [`Pin::eval`] wrote them, at any
    /// velocities) and the two bodies' angular velocities: the arms ρ_P and ρ_Q are read
    /// back from the rows' angle columns (−ρ_P,y and ρ_P,x on the first body, ρ_Q,y and
    /// −ρ_Q,x on the second), so a pin's γ needs no second evaluation.
    #[inline]
    pub fn gamma_from_rows(rows: &[Row], omega_a: f64, omega_b: f64) -> [f64; 2] {
        let (x, y) = (&rows[0], &rows[1]);
        let (rp, rq) = ((y.ja[2], -x.ja[2]), (-y.jb[2], x.jb[2]));
        let (wa, wb) = (omega_a * omega_a, omega_b * omega_b);
        [rp.0 * wa - rq.0 * wb, rp.1 * wa - rq.1 * wb]
    }

    /// The discrete gradient Φ̄ of the two rows over a step (module docs), from the turns of
    /// the bodies (indexed by body): the blocks (ja, jb) of each row, and
    /// [∂Φ̄_φi/∂Δφ_i, ∂Φ̄_φj/∂Δφ_j] of each.
    #[inline]
    pub fn discrete_gradient(&self, turns: &[Turn]) -> [([f64; 3], [f64; 3], [f64; 2]); 2] {
        let (ti, tj) = (&turns[self.a.body.0], &turns[self.b.body.0]);
        let (rp, rq) = (rotate_cs(ti.cs, self.a.local), rotate_cs(tj.cs, self.b.local));
        let (sp, sq) = (ti.sigma, tj.sigma);
        let (dp, dq) = (ti.dsigma, tj.dsigma);
        [
            ([1.0, 0.0, -sp * rp.y], [-1.0, 0.0, sq * rq.y], [-(dp * rp.y + 0.5 * sp * rp.x), dq * rq.y + 0.5 * sq * rq.x]),
            ([0.0, 1.0, sp * rp.x], [0.0, -1.0, -sq * rq.x], [dp * rp.x - 0.5 * sp * rp.y, 0.5 * sq * rq.y - dq * rq.x]),
        ]
    }

    /// Writes [∂²Φ/∂φ_i², ∂²Φ/∂φ_j²] of the two rows.
    pub fn angle_curvatures(&self, f: &[Frame], out: &mut Vec<[f64; 2]>) {
        let rho_p = f[self.a.body.0].rotate(self.a.local);
        let rho_q = f[self.b.body.0].rotate(self.b.local);
        out.push([-rho_p.x, rho_q.x]);
        out.push([-rho_p.y, rho_q.y]);
    }
}

impl Pin {
    /// The relative turn of the first body to the second from the drawn pose, its rate and
    /// acceleration.
    pub fn motion(&self, f: &[Frame], drawn: &[Frame]) -> super::JointMotion {
        super::JointMotion { turn: Some(super::turn(self.a.body, self.b.body, f, drawn)), ..Default::default() }
    }

    /// The reaction acts at the pin. Its frame follows the pin's path: t along the pin's
    /// velocity (at rest, along its acceleration), n normal to it on the side of the
    /// acceleration (toward the centre of curvature); none where the pin is still.
    pub fn reaction_frame(&self, f: &[Frame]) -> ReactionFrame {
        let fi = &f[self.a.body.0];
        let (p, v, acc) = (fi.pos(self.a.local), fi.vel(self.a.local), fi.acc(self.a.local));
        let dir = if v.norm() > 1e-12 {
            Some(v.normalize())
        } else if acc.norm() > 1e-12 {
            Some(acc.normalize())
        } else {
            None
        };
        let nt = dir.map(|t| {
            let n = perp(t);
            (if n.dot(&acc) < 0.0 { -n } else { n }, t)
        });
        ReactionFrame { point: p, n: nt.map(|x| x.0), t: nt.map(|x| x.1) }
    }

    /// The pin is the centre of its two bodies.
    pub fn primary_centre(&self, f: &[Frame]) -> Primary {
        Primary::Centre(point_h(f[self.a.body.0].pos(self.a.local)))
    }

    /// A ring at the pin; an end on the ground is a fixed pivot.
    pub fn glyph(&self, f: &[Frame]) -> Glyph {
        let on_ground = |p: PointRef| p.body.is_ground().then(|| f[0].pos(p.local));
        Glyph { ring: Some(f[self.a.body.0].pos(self.a.local)), pivots: [on_ground(self.a), on_ground(self.b)], ..Glyph::default() }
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

    fn moving(phi: f64, x: f64, y: f64) -> Frame {
        Frame { r: Vec2::new(x, y), phi, cs: (phi.cos(), phi.sin()), ..Frame::GROUND }
    }

    /// Φ(q₁) − Φ(q₀) = Φ̄ Δq to rounding, for small and large turns (up to 3 rad, and
    /// none), between moving bodies and to the ground; and the slopes match central
    /// differences of Φ̄'s angle columns in Δφ.
    #[test]
    fn discrete_gradient_is_exact_and_its_slopes_are_right() {
        let pin = |ia: usize, ib: usize| Pin {
            a: PointRef { body: BodyId(ia), local: Vec2::new(0.25, -0.4) },
            b: PointRef { body: BodyId(ib), local: Vec2::new(-0.6, 0.15) },
        };
        let q0 = [(0.7, 0.3, -1.2), (-2.4, 1.1, 0.4)];
        for dphi in [[0.0, 0.0], [3e-9, -7e-6], [2e-4, -1e-3], [0.8, -0.3], [3.0, -2.9]] {
            let dr = [(0.05, -0.02), (-0.11, 0.07)];
            let frames_at = |s: f64, dphi: [f64; 2]| -> Vec<Frame> {
                let mut f = vec![Frame::GROUND];
                for k in 0..2 {
                    f.push(moving(q0[k].0 + s * dphi[k], q0[k].1 + s * dr[k].0, q0[k].2 + s * dr[k].1));
                }
                f
            };
            let turns_for = |dphi: [f64; 2]| {
                let f1 = frames_at(1.0, dphi);
                vec![Turn::NONE, Turn::new(&f1[1], dphi[0]), Turn::new(&f1[2], dphi[1])]
            };
            let turns = turns_for(dphi);
            for (ia, ib) in [(1, 2), (2, 1), (1, 0), (0, 2)] {
                let p = pin(ia, ib);
                let (mut r0, mut r1) = (Vec::new(), Vec::new());
                p.eval(&frames_at(0.0, dphi), &mut r0);
                p.eval(&frames_at(1.0, dphi), &mut r1);
                let dz = |body: usize| if body == 0 { [0.0; 3] } else { [dr[body - 1].0, dr[body - 1].1, dphi[body - 1]] };
                let bar = p.discrete_gradient(&turns);
                for (k, (ja, jb, _)) in bar.iter().enumerate() {
                    let (za, zb) = (dz(ia), dz(ib));
                    let lin: f64 = (0..3).map(|c| ja[c] * za[c] + if ib == 0 { 0.0 } else { jb[c] * zb[c] }).sum();
                    let delta = r1[k].phi - r0[k].phi;
                    assert!((delta - lin).abs() <= 1.6e-15, "Δφ {dphi:?} pin {ia}-{ib} row {k}: ΔΦ {delta} against Φ̄Δz {lin}");
                }
                // Slopes by central differences of the angle columns.
                let eps = 1e-6;
                for (side, body) in [(0usize, ia), (1, ib)] {
                    if body == 0 {
                        continue;
                    }
                    let (mut up, mut down) = (dphi, dphi);
                    up[body - 1] += eps;
                    down[body - 1] -= eps;
                    let (bu, bd) = (p.discrete_gradient(&turns_for(up)), p.discrete_gradient(&turns_for(down)));
                    for k in 0..2 {
                        let col = |b: &[([f64; 3], [f64; 3], [f64; 2]); 2]| if side == 0 { b[k].0[2] } else { b[k].1[2] };
                        let fd = (col(&bu) - col(&bd)) / (2.0 * eps);
                        assert!((fd - bar[k].2[side]).abs() <= 1e-8, "Δφ {dphi:?} pin {ia}-{ib} row {k} side {side}: slope {} against {fd}", bar[k].2[side]);
                    }
                }
            }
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
            let pin = Pin { a: PointRef { body: BodyId(ia), local: Vec2::new(0.25, -0.4) }, b: PointRef { body: BodyId(ib), local: Vec2::new(-0.6, 0.15) } };
            let (mut fast, mut slow) = (Vec::new(), Vec::new());
            pin.eval(&frames, &mut fast);
            eval_by_projection(&pin, &frames, &mut slow);
            assert_eq!(fast.len(), 2);
            // γ read back from the rows and the angular velocities.
            let g = Pin::gamma_from_rows(&slow, frames[ia].omega, frames[ib].omega);
            for (k, row) in slow.iter().enumerate() {
                assert!((g[k] - row.gamma).abs() <= 1e-14 * (1.0 + row.gamma.abs()), "γ {} against {}", g[k], row.gamma);
            }
            for (x, y) in fast.iter().zip(&slow) {
                let close = |p: f64, q: f64| (p - q).abs() <= 1e-15 * (1.0 + q.abs());
                assert!(x.a == y.a && x.b == y.b, "{x:?} {y:?}");
                assert!(close(x.phi, y.phi) && close(x.phi_t, y.phi_t) && close(x.gamma, y.gamma), "{x:?}\n{y:?}");
                assert!((0..3).all(|k| close(x.ja[k], y.ja[k]) && close(x.jb[k], y.jb[k])), "{x:?}\n{y:?}");
            }
        }
    }
}
