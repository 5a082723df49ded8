//! Events: named conditions located in time by root finding.
//!
//! An event is the first time after t₀ at which a measured [`Quantity`] crosses a value.
//! For a driven (kinematic) scene [`find`] scans forward with the kinematic solver and
//! refines each sign change by bisection-safeguarded secant steps (Illinois) to 1e-12 s.

use crate::math::Vec2;
use crate::model::{BodyId, Frame, PointRef};

/// Something measurable at an instant (SI).
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// t.
    Time,
    /// φ of a body.
    Angle(BodyId),
    /// ω of a body.
    Omega(BodyId),
    /// w · r_P.
    Position { point: PointRef, axis: Vec2 },
    /// w · (v_P − v_Q).
    Velocity { point: PointRef, axis: Vec2, relative_to: Option<PointRef> },
    /// w · (V_b(X) − V_c(Y)): the velocity fields of bodies at the current places X, Y of
    /// two points, V_b(X) = v_b + ω_b k×(X − r_b).
    VelocityAt { body: BodyId, at: PointRef, axis: Vec2, minus: Option<(BodyId, PointRef)> },
    /// |r_P − r_Q|.
    Distance { a: PointRef, b: PointRef },
}

impl Quantity {
    /// Evaluates the quantity from body frames (with velocities) at time t.
    pub fn measure(&self, f: &[Frame], t: f64) -> f64 {
        match self {
            Quantity::Time => t,
            Quantity::Angle(b) => f[b.0].phi,
            Quantity::Omega(b) => f[b.0].omega,
            Quantity::Position { point, axis } => axis.dot(&f[point.body.0].pos(point.local)),
            Quantity::Velocity { point, axis, relative_to } => {
                let v = f[point.body.0].vel(point.local);
                let w = relative_to.map(|q| f[q.body.0].vel(q.local)).unwrap_or_else(Vec2::zeros);
                axis.dot(&(v - w))
            }
            Quantity::VelocityAt { body, at, axis, minus } => {
                let field = |b: &BodyId, p: &PointRef| {
                    let fb = &f[b.0];
                    fb.v + crate::math::perp(f[p.body.0].pos(p.local) - fb.r) * fb.omega
                };
                let w = minus.as_ref().map(|(b, p)| field(b, p)).unwrap_or_else(Vec2::zeros);
                axis.dot(&(field(body, at) - w))
            }
            Quantity::Distance { a, b } => (f[a.body.0].pos(a.local) - f[b.body.0].pos(b.local)).norm(),
        }
    }
}

/// A named event of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Name.
    pub name: String,
    /// What is measured.
    pub quantity: Quantity,
    /// The value it crosses (SI).
    pub equals: f64,
    /// Which crossings count.
    pub direction: crate::spec::Crossing,
    /// What it does in a simulation.
    pub actions: Vec<Action>,
}

/// What an event does in a simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// End the run.
    Stop,
    /// New mass properties, velocities kept.
    SetMass {
        /// Body.
        body: BodyId,
        /// kg.
        mass: f64,
        /// kg·m².
        inertia: f64,
    },
    /// Impact of a point on a fixed surface.
    Impact {
        /// The striking point.
        point: PointRef,
        /// Unit surface normal.
        normal: Vec2,
        /// Coefficient of restitution.
        restitution: f64,
        /// The struck body (the ground for a fixed surface).
        surface: BodyId,
    },
}

/// The first root of `g` in (t0, t1], scanning with `steps` equal intervals and refining a
/// sign change to `tol` seconds. `g` may fail (an unsolvable instant); the error is passed on.
pub fn find<E>(mut g: impl FnMut(f64) -> Result<f64, E>, t0: f64, t1: f64, steps: usize, tol: f64) -> Result<Option<f64>, E> {
    let steps = steps.max(1);
    let h = (t1 - t0) / steps as f64;
    let mut a = t0;
    let mut ga = g(a)?;
    for k in 1..=steps {
        let b = t0 + h * k as f64;
        let gb = g(b)?;
        if gb == 0.0 {
            return Ok(Some(b));
        }
        if ga != 0.0 && ga.signum() != gb.signum() {
            return refine(&mut g, a, ga, b, gb, tol).map(Some);
        }
        a = b;
        ga = gb;
    }
    Ok(None)
}

/// Illinois (modified regula falsi) on a bracket [a, b] with g(a)·g(b) < 0.
fn refine<E>(g: &mut impl FnMut(f64) -> Result<f64, E>, mut a: f64, mut ga: f64, mut b: f64, mut gb: f64, tol: f64) -> Result<f64, E> {
    let mut side = 0i8;
    for _ in 0..200 {
        let c = (a * gb - b * ga) / (gb - ga);
        let c = if c.is_finite() && c > a.min(b) && c < a.max(b) { c } else { 0.5 * (a + b) };
        let gc = g(c)?;
        if gc == 0.0 || (b - a).abs() < tol {
            return Ok(c);
        }
        if gc.signum() == gb.signum() {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
        if (b - a).abs() < tol {
            return Ok(0.5 * (a + b));
        }
    }
    Ok(0.5 * (a + b))
}
