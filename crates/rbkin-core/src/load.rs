//! Applied loads and their generalized forces Q = Σ [F, ρ×F] per body, with their power
//! and potential energy (for the energy ledger).
//!
//! For a force F at a point with offset ρ from body i's origin (the mass centre):
//! Q_i += [F_x, F_y, ρ × F]. Gravity adds [m g, 0] to every body with a mass.
//! A spring between P (body i) and Q (body j) with d = r_P − r_Q, L = |d|, e = d/L pulls
//! with tension T = k (L − L₀): −T e at P, +T e at Q; V = ½ k (L − L₀)².
//! A damper has T = c L̇ with L̇ = e·ḋ. A torsion spring puts −k(φ_i − φ_j − θ₀) on i and the
//! opposite on j; V = ½ k (φ_i − φ_j − θ₀)². A rotary damper puts −c(ω_i − ω_j) on i.

use crate::constraint::MotionLaw;
use crate::math::{cross, Vec2};
use crate::model::{BodyId, Frame, PointRef};

/// Where a force acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Application {
    /// At a material point (body coordinates).
    Material(Vec2),
    /// At a place offset from the mass centre by a fixed world vector (it translates with the
    /// centre and does not turn).
    Offset(Vec2),
}

/// A load of the model (SI).
#[derive(Clone, Debug, PartialEq)]
pub enum LoadKind {
    /// A force.
    Force {
        /// Body.
        body: BodyId,
        /// Where.
        at: Application,
        /// Force, N: world axes, or body axes when `body_fixed`.
        vector: Vec2,
        /// Turns with the body.
        body_fixed: bool,
        /// Time factor.
        scale: Option<MotionLaw>,
    },
    /// A couple.
    Couple {
        /// Body.
        body: BodyId,
        /// N·m.
        moment: f64,
        /// Time factor.
        scale: Option<MotionLaw>,
    },
    /// A linear spring.
    Spring {
        /// First end.
        a: PointRef,
        /// Second end.
        b: PointRef,
        /// N/m.
        k: f64,
        /// Free length, m.
        l0: f64,
    },
    /// A torsion spring.
    TorsionSpring {
        /// Body a.
        a: BodyId,
        /// Body b (may be the ground).
        b: BodyId,
        /// N·m/rad.
        k: f64,
        /// Free relative angle, rad.
        theta0: f64,
    },
    /// A linear damper.
    Damper {
        /// First end.
        a: PointRef,
        /// Second end.
        b: PointRef,
        /// N·s/m.
        c: f64,
    },
    /// A rotary damper.
    RotaryDamper {
        /// Body a.
        a: BodyId,
        /// Body b.
        b: BodyId,
        /// N·m·s/rad.
        c: f64,
    },
}

/// A named load.
#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    /// Name in the ledger.
    pub name: String,
    /// What it is.
    pub kind: LoadKind,
}

impl Load {
    /// True for loads with a potential energy (springs); their work is counted as −ΔV.
    pub fn is_conservative(&self) -> bool {
        matches!(self.kind, LoadKind::Spring { .. } | LoadKind::TorsionSpring { .. })
    }

    /// Potential energy (J); 0 for non-conservative loads.
    pub fn potential(&self, f: &[Frame]) -> f64 {
        match &self.kind {
            LoadKind::Spring { a, b, k, l0 } => {
                let l = (f[a.body.0].pos(a.local) - f[b.body.0].pos(b.local)).norm();
                0.5 * k * (l - l0) * (l - l0)
            }
            LoadKind::TorsionSpring { a, b, k, theta0 } => {
                let x = f[a.0].phi - f[b.0].phi - theta0;
                0.5 * k * x * x
            }
            _ => 0.0,
        }
    }

    /// Adds this load's generalized force to `q` (3 per moving body) and returns its power
    /// Q·q̇ (W).
    pub fn apply(&self, f: &[Frame], t: f64, q: &mut [f64]) -> f64 {
        self.apply_full(f, t, q).0
    }

    /// As [`Load::apply`], also returning the force this load puts on its first body and
    /// that force's moment (with any couple) about the origin: the rates of its linear and
    /// angular impulse.
    pub fn apply_full(&self, f: &[Frame], t: f64, q: &mut [f64]) -> (f64, Vec2, f64) {
        let mut power = 0.0;
        let mut first: Option<(Vec2, f64)> = None;
        let mut add = |q: &mut [f64], body: BodyId, rho: Vec2, force: Vec2, moment: f64| {
            if first.is_none() {
                first = Some((force, moment + cross(f[body.0].r + rho, force)));
            }
            if let Some(c) = body.col() {
                let m = moment + cross(rho, force);
                q[c] += force.x;
                q[c + 1] += force.y;
                q[c + 2] += m;
                let fr = &f[body.0];
                power += force.dot(&fr.v) + m * fr.omega;
            }
        };
        let factor = |s: &Option<MotionLaw>| s.as_ref().map(|l| l.eval(t)[0]).unwrap_or(1.0);
        match &self.kind {
            LoadKind::Force { body, at, vector, body_fixed, scale } => {
                let fr = &f[body.0];
                let force = if *body_fixed { fr.rotate(*vector) } else { *vector } * factor(scale);
                let rho = match at {
                    Application::Material(s) => fr.rotate(*s),
                    Application::Offset(o) => *o,
                };
                add(q, *body, rho, force, 0.0);
            }
            LoadKind::Couple { body, moment, scale } => add(q, *body, Vec2::zeros(), Vec2::zeros(), moment * factor(scale)),
            LoadKind::Spring { a, b, .. } | LoadKind::Damper { a, b, .. } => {
                let (fa, fb) = (&f[a.body.0], &f[b.body.0]);
                let (ra, rb) = (fa.rotate(a.local), fb.rotate(b.local));
                let d = fa.r + ra - fb.r - rb;
                let l = d.norm();
                if l > 0.0 {
                    let e = d / l;
                    let tension = match &self.kind {
                        LoadKind::Spring { k, l0, .. } => k * (l - l0),
                        LoadKind::Damper { c, .. } => c * e.dot(&(fa.vel(a.local) - fb.vel(b.local))),
                        _ => 0.0,
                    };
                    add(q, a.body, ra, -e * tension, 0.0);
                    add(q, b.body, rb, e * tension, 0.0);
                }
            }
            LoadKind::TorsionSpring { a, b, k, theta0 } => {
                let m = -k * (f[a.0].phi - f[b.0].phi - theta0);
                add(q, *a, Vec2::zeros(), Vec2::zeros(), m);
                add(q, *b, Vec2::zeros(), Vec2::zeros(), -m);
            }
            LoadKind::RotaryDamper { a, b, c } => {
                let m = -c * (f[a.0].omega - f[b.0].omega);
                add(q, *a, Vec2::zeros(), Vec2::zeros(), m);
                add(q, *b, Vec2::zeros(), Vec2::zeros(), -m);
            }
        }
        let (force, moment) = first.unwrap_or((Vec2::zeros(), 0.0));
        (power, force, moment)
    }
}
