//! The scalar building blocks every constraint is made of.
//!
//! A [`Term`] is a scalar function f(q) of the coordinates of two bodies i and j, with
//! its gradient with respect to each body's [x, y, φ] and its *bias*: the part of f̈ that
//! does not contain q̈, so that f̈ = ∇f · q̈ + bias. A constraint row Φ = f − c then has
//! Φq = ∇f and γ = −bias (drivers add their own time terms).
//!
//! Notation (all vectors in world axes): body i has origin r_i, angle φ_i, rate ω_i; a
//! point P of body i sits at r_P = r_i + ρ_P with ρ_P = A(φ_i) s_P. The same for Q on j.
//! d = r_P − r_Q, ḋ = v_P − v_Q, and the q̈-free part of d̈ is d̈₀ = −ω_i² ρ_P + ω_j² ρ_Q.
//! ∂d/∂(x, y, φ)_i = [I, k×ρ_P] and ∂d/∂(x, y, φ)_j = −[I, k×ρ_Q], so a term whose
//! gradient with respect to d is g has body gradients [g, g·(k×ρ_P)] and −[g, g·(k×ρ_Q)].

use crate::math::{cross, perp, Vec2};
use crate::model::Frame;

/// A scalar function of two bodies' coordinates, its gradients and its bias.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Term {
    /// f(q).
    pub value: f64,
    /// ∂f/∂(x, y, φ) of body i.
    pub ga: [f64; 3],
    /// ∂f/∂(x, y, φ) of body j.
    pub gb: [f64; 3],
    /// f̈ − ∇f · q̈.
    pub bias: f64,
}

impl Term {
    /// `self + k · other` (both over the same pair of bodies).
    pub fn plus(self, k: f64, o: Term) -> Term {
        let mut t = self;
        t.value += k * o.value;
        for c in 0..3 {
            t.ga[c] += k * o.ga[c];
            t.gb[c] += k * o.gb[c];
        }
        t.bias += k * o.bias;
        t
    }
}

/// Relative geometry of point P (body i) and point Q (body j).
#[derive(Clone, Copy, Debug)]
pub struct Pair {
    /// ρ_P = A_i s_P.
    pub rho_p: Vec2,
    /// ρ_Q = A_j s_Q.
    pub rho_q: Vec2,
    /// d = r_P − r_Q.
    pub d: Vec2,
    /// ḋ.
    pub dd: Vec2,
    /// q̈-free part of d̈.
    pub ddd0: Vec2,
}

impl Pair {
    /// Builds the pair from two frames and two body points.
    #[inline]
    pub fn new(fi: &Frame, sp: Vec2, fj: &Frame, sq: Vec2) -> Pair {
        let rho_p = fi.rotate(sp);
        let rho_q = fj.rotate(sq);
        Pair {
            rho_p,
            rho_q,
            d: fi.r + rho_p - fj.r - rho_q,
            dd: fi.v + perp(rho_p) * fi.omega - fj.v - perp(rho_q) * fj.omega,
            ddd0: -rho_p * (fi.omega * fi.omega) + rho_q * (fj.omega * fj.omega),
        }
    }

    /// Body gradients of a term whose gradient with respect to d is `g`.
    fn grads(&self, g: Vec2) -> ([f64; 3], [f64; 3]) {
        ([g.x, g.y, g.dot(&perp(self.rho_p))], [-g.x, -g.y, -g.dot(&perp(self.rho_q))])
    }
}

/// Where the direction of a projection is fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirOn {
    /// Fixed in the world (ground).
    World,
    /// Fixed in body j (the body of Q).
    BodyJ,
}

/// f = w · d, the component of d along a unit vector w.
///
/// w = A_k w' is fixed in the world or in body j (k ∈ {ground, j}):
/// ∂f/∂d = w, and if w turns with j, ∂f/∂φ_j gains (k×w)·d.
/// ẇ = ω_k k×w and the q̈-free ẅ is −ω_k² w, so
/// bias = w·d̈₀ + 2 ω_k (k×w)·ḋ − ω_k² w·d.
#[inline]
pub fn projection(p: &Pair, w_local: Vec2, on: DirOn, fj: &Frame) -> Term {
    let (w, wk) = match on {
        DirOn::World => (w_local, 0.0),
        DirOn::BodyJ => (fj.rotate(w_local), fj.omega),
    };
    let (ga, mut gb) = p.grads(w);
    if on == DirOn::BodyJ {
        gb[2] += perp(w).dot(&p.d);
    }
    Term { value: w.dot(&p.d), ga, gb, bias: w.dot(&p.ddd0) + 2.0 * wk * perp(w).dot(&p.dd) - wk * wk * w.dot(&p.d) }
}

/// f = φ_i − φ_j (no bias: it is linear in q).
pub fn angle(fi: &Frame, fj: &Frame) -> Term {
    Term { value: fi.phi - fj.phi, ga: [0.0, 0.0, 1.0], gb: [0.0, 0.0, -1.0], bias: 0.0 }
}

/// f = |d|, L = |d|, e = d / L.
///
/// ∂f/∂d = e; L̇ = e·ḋ; bias = e·d̈₀ + (|ḋ|² − (e·ḋ)²) / L.
/// Returns `None` when P and Q coincide (the distance is not differentiable there).
pub fn distance(p: &Pair) -> Option<Term> {
    let l = p.d.norm();
    if !(l > 1e-12) {
        return None;
    }
    let e = p.d / l;
    let (ga, gb) = p.grads(e);
    let ed = e.dot(&p.dd);
    Some(Term { value: l, ga, gb, bias: e.dot(&p.ddd0) + (p.dd.norm_squared() - ed * ed) / l })
}

/// f = θ = atan2(d_y, d_x), the bearing of P seen from Q.
///
/// ∂θ/∂d = (k×d) / L²; θ̇ = (d × ḋ) / L²;
/// bias = (d × d̈₀) / L² − 2 (d × ḋ)(d · ḋ) / L⁴.
/// Returns `None` when P and Q coincide.
pub fn bearing(p: &Pair) -> Option<Term> {
    let l2 = p.d.norm_squared();
    if !(l2 > 1e-24) {
        return None;
    }
    let (ga, gb) = p.grads(perp(p.d) / l2);
    Some(Term { value: p.d.y.atan2(p.d.x), ga, gb, bias: cross(p.d, p.ddd0) / l2 - 2.0 * cross(p.d, p.dd) * p.d.dot(&p.dd) / (l2 * l2) })
}
