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
use crate::model::{BodyId, Frame, Model, PointRef};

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
    /// The load in words with its SI values, as the loader took them (`rbkin check`).
    pub fn describe(&self) -> String {
        let time = |s: &Option<MotionLaw>| if s.is_some() { ", times its time factor" } else { "" };
        match &self.kind {
            LoadKind::Force { vector, body_fixed, scale, .. } => {
                format!("force ({}, {}) N{}{}", vector.x, vector.y, if *body_fixed { " in the body's axes" } else { "" }, time(scale))
            }
            LoadKind::Couple { moment, scale, .. } => format!("couple {moment} N·m{}", time(scale)),
            LoadKind::Spring { k, l0, .. } => format!("spring {k} N/m, free length {l0} m"),
            LoadKind::TorsionSpring { k, theta0, .. } => format!("torsion spring {k} N·m/rad, free angle {theta0} rad"),
            LoadKind::Damper { c, .. } => format!("damper {c} N·s/m"),
            LoadKind::RotaryDamper { c, .. } => format!("rotary damper {c} N·m·s/rad"),
        }
    }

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
        self.each_force(f, t, |body, rho, force, moment| {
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
        });
        let (force, moment) = first.unwrap_or((Vec2::zeros(), 0.0));
        (power, force, moment)
    }

    /// Visits every force and couple this load puts on a body (the ground included), first
    /// body first: `visit(body, ρ, F, M)` with ρ the offset of the point of application from
    /// the body's origin (world axes, m), F the force (world axes, N) and M a couple (N·m).
    /// A couple or a torsion spring acts at the origin (ρ = 0, F = 0); a spring or damper
    /// whose ends coincide puts nothing on either body.
    pub fn each_force(&self, f: &[Frame], t: f64, mut visit: impl FnMut(BodyId, Vec2, Vec2, f64)) {
        let factor = |s: &Option<MotionLaw>| s.as_ref().map(|l| l.eval(t)[0]).unwrap_or(1.0);
        match &self.kind {
            LoadKind::Force { body, at, vector, body_fixed, scale } => {
                let fr = &f[body.0];
                let force = if *body_fixed { fr.rotate(*vector) } else { *vector } * factor(scale);
                let rho = match at {
                    Application::Material(s) => fr.rotate(*s),
                    Application::Offset(o) => *o,
                };
                visit(*body, rho, force, 0.0);
            }
            LoadKind::Couple { body, moment, scale } => visit(*body, Vec2::zeros(), Vec2::zeros(), moment * factor(scale)),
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
                    visit(a.body, ra, -e * tension, 0.0);
                    visit(b.body, rb, e * tension, 0.0);
                }
            }
            LoadKind::TorsionSpring { a, b, k, theta0 } => {
                let m = -k * (f[a.0].phi - f[b.0].phi - theta0);
                visit(*a, Vec2::zeros(), Vec2::zeros(), m);
                visit(*b, Vec2::zeros(), Vec2::zeros(), -m);
            }
            LoadKind::RotaryDamper { a, b, c } => {
                let m = -c * (f[a.0].omega - f[b.0].omega);
                visit(*a, Vec2::zeros(), Vec2::zeros(), m);
                visit(*b, Vec2::zeros(), Vec2::zeros(), -m);
            }
        }
    }

    /// The scene's name of this load's type: `force`, `couple`, `spring`, `torsion_spring`,
    /// `damper` or `rotary_damper`.
    pub fn type_name(&self) -> &'static str {
        match self.kind {
            LoadKind::Force { .. } => "force",
            LoadKind::Couple { .. } => "couple",
            LoadKind::Spring { .. } => "spring",
            LoadKind::TorsionSpring { .. } => "torsion_spring",
            LoadKind::Damper { .. } => "damper",
            LoadKind::RotaryDamper { .. } => "rotary_damper",
        }
    }
}

/// Frequency of the pull of a dragged point, Hz: the mechanism's whole mass on the pull
/// spring would oscillate at this rate.
pub const PULL_HZ: f64 = 2.0;
/// Damping ratio of the pull.
pub const PULL_DAMPING: f64 = 0.7;

impl Model {
    /// This model with body point `p` pulled toward the world point `target` (a running
    /// simulation's drag): a zero-length spring k from the target to the point and a damper
    /// c beside it, with the scene's total mass M on it in mind,
    ///
    ///   k = M (2π f)²,   c = 2 ζ √(k M),   f = [`PULL_HZ`], ζ = [`PULL_DAMPING`],
    ///
    /// stiff enough to follow a pointer and damped so it does not ring.
    pub fn with_pull(&self, p: PointRef, target: Vec2) -> Model {
        let mass: f64 = self.bodies.iter().filter_map(|b| b.mass.map(|mp| mp.mass)).sum::<f64>().max(1e-6);
        let k = mass * (2.0 * std::f64::consts::PI * PULL_HZ).powi(2);
        let c = 2.0 * PULL_DAMPING * (k * mass).sqrt();
        let anchor = PointRef { body: BodyId::GROUND, local: target };
        let mut m = self.clone();
        m.loads.push(Load { name: "drag spring".into(), kind: LoadKind::Spring { a: anchor, b: p, k, l0: 0.0 } });
        m.loads.push(Load { name: "drag damper".into(), kind: LoadKind::Damper { a: anchor, b: p, c } });
        m.simulated = self.simulated.as_ref().map(|s| Box::new(s.with_pull(p, target)));
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A free 3 kg disk, gravity off, pulled at its centre from 0.1 m away: x(t) is the
    /// damped oscillation x₀ e^(−ζωt) (cos ω_d t + ζ/√(1 − ζ²) sin ω_d t), ω = 2π f,
    /// ω_d = ω √(1 − ζ²), whatever the mass.
    #[test]
    fn a_pulled_free_body_follows_the_damped_oscillation_of_the_pull() {
        let text = r#"{ "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
          "bodies": [ { "name": "disk", "position": [0.1, 0], "points": { "G": [0.1, 0] },
                        "mass_properties": { "type": "disk", "mass": 3, "radius": 0.05 } } ],
          "simulation": { "until": 1 } }"#;
        let scene = crate::load(text).expect("loads");
        let m = &scene.model;
        let g = m.point_ref("disk.G").expect("G");
        let pulled = m.with_pull(g, Vec2::zeros());
        assert_eq!(pulled.loads.len(), m.loads.len() + 2);
        let (w, z) = (2.0 * std::f64::consts::PI * PULL_HZ, PULL_DAMPING);
        let wd = w * (1.0 - z * z).sqrt();
        let (samples, _) = crate::simulate::run(&pulled, 0.5, 0.05, Default::default()).expect("simulates");
        for s in &samples {
            let x = 0.1 * (-z * w * s.t).exp() * ((wd * s.t).cos() + z / (1.0 - z * z).sqrt() * (wd * s.t).sin());
            assert!((s.q[0] - x).abs() < 1e-7, "t = {}: x = {} vs {x}", s.t, s.q[0]);
            assert!(s.q[1].abs() < 1e-12 && s.q[2].abs() < 1e-12, "the pull is central");
        }
    }
}
