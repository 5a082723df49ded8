//! Events: named conditions located in time by root finding.
//!
//! An event is a time at which a measured [`Quantity`] crosses a value in a given
//! [`Crossing`] direction: the `occurrence`-th such crossing after time `after` (by default
//! the first after t = 0). For a driven (kinematic) scene [`scan`] steps forward with the
//! kinematic solver, its steps sized by the caller from the motion, and refines each sign
//! change by bisection-safeguarded secant steps (Illinois) to 1e-12 s.
//!
//! What counts as a crossing, on every path (the scan here and the simulator's watch):
//! with g = quantity − value, a rising crossing is g going from below zero to zero or above
//! it, a falling one from above zero to zero or below it. A quantity that starts exactly at
//! its value (g(t₀) = 0) has not crossed at t₀, and its departure does not count: its first
//! crossing is its first return to the value. A touch (g reaching zero and turning back)
//! counts once, in the direction it came from.

use crate::math::Vec2;
use crate::model::{BodyId, Frame, PointRef};
use crate::spec::Crossing;

/// Something measurable at an instant (SI).
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// t.
    Time,
    /// φ of a body.
    Angle(BodyId),
    /// ω of a body.
    Omega(BodyId),
    /// α of a body.
    Alpha(BodyId),
    /// w · a_P.
    Acceleration { point: PointRef, axis: Vec2 },
    /// A number of the report, by path ([`crate::path`]); measured on the report of the
    /// instant, not on the frames.
    Report(String),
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
    /// True when the quantity is read from the report of the instant ([`Quantity::Report`]).
    pub fn needs_report(&self) -> bool {
        matches!(self, Quantity::Report(_))
    }

    /// Evaluates the quantity from body frames (with velocities, and accelerations for
    /// [`Quantity::Alpha`] and [`Quantity::Acceleration`]) at time t; `report` gives the JSON
    /// report of the instant for [`Quantity::Report`] (called only then).
    pub fn measure_with<E: From<crate::path::PathError>>(&self, f: &[Frame], t: f64, report: impl FnOnce() -> Result<serde_json::Value, E>) -> Result<f64, E> {
        match self {
            Quantity::Report(path) => Ok(crate::path::value(&report()?, path)?),
            q => Ok(q.measure(f, t)),
        }
    }

    /// Evaluates the quantity from body frames (with velocities) at time t. A
    /// [`Quantity::Report`] reads as NaN here: use [`Quantity::measure_with`].
    pub fn measure(&self, f: &[Frame], t: f64) -> f64 {
        match self {
            Quantity::Time => t,
            Quantity::Angle(b) => f[b.0].phi,
            Quantity::Omega(b) => f[b.0].omega,
            Quantity::Alpha(b) => f[b.0].alpha,
            Quantity::Acceleration { point, axis } => axis.dot(&f[point.body.0].acc(point.local)),
            Quantity::Report(_) => f64::NAN,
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
    pub direction: Crossing,
    /// The counted crossing that is the event (1: the first); in a simulation it acts at
    /// this one and every later one.
    pub occurrence: u32,
    /// Crossings at or before this time do not count, s.
    pub after: f64,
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
        /// Friction during the impulse.
        friction: crate::impact::ImpactFriction,
    },
    /// Switch constraint `joint` (an index into the simulated model's constraints) on,
    /// placed at the pose of the instant, with a plastic closure.
    AddJoint {
        /// Constraint index.
        joint: usize,
    },
    /// Switch constraint `joint` off.
    RemoveJoint {
        /// Constraint index.
        joint: usize,
    },
    /// New velocity of a body's frame origin and/or angular velocity (SI), then projected
    /// onto the joints in the mass metric.
    SetVelocity {
        /// Body.
        body: BodyId,
        /// m/s.
        velocity: Option<Vec2>,
        /// rad/s.
        omega: Option<f64>,
    },
}

/// True when g going from `a` to `b` is a crossing in direction `dir` (see the module
/// documentation).
pub fn crosses(dir: Crossing, a: f64, b: f64) -> bool {
    match dir {
        Crossing::Any => (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0),
        Crossing::Rising => a < 0.0 && b >= 0.0,
        Crossing::Falling => a > 0.0 && b <= 0.0,
    }
}

/// What a [`scan`] saw: the crossings it located (time, and `Rising` or `Falling`), and the
/// range of g over the instants it evaluated.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scan {
    /// Located crossings in time order.
    pub crossings: Vec<(f64, Crossing)>,
    /// Least g seen.
    pub min: f64,
    /// Greatest g seen.
    pub max: f64,
    /// Where the scan ended (t1, or the crossing it stopped at).
    pub end: f64,
}

/// Scans g over (t0, t1] with steps `step(t)` (the caller sizes them from the motion at t),
/// locating every crossing in direction `dir` to `tol` seconds; after each one `stop(t, d)`
/// says whether to end the scan there. `g` may fail (an unsolvable instant); the error is
/// passed on.
pub fn scan<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    mut step: impl FnMut(f64) -> f64,
    t0: f64,
    t1: f64,
    dir: Crossing,
    tol: f64,
    mut stop: impl FnMut(f64, Crossing) -> bool,
) -> Result<Scan, E> {
    let mut a = t0;
    let mut ga = g(a)?;
    let mut out = Scan { crossings: Vec::new(), min: ga, max: ga, end: t1 };
    let span = t1 - t0;
    while a < t1 {
        // At least 1e-6 of the window a step, so a scan always ends.
        let h = step(a).clamp(span * 1e-6, span);
        let b = if a + h >= t1 - 1e-9 * h { t1 } else { a + h };
        let gb = g(b)?;
        out.min = out.min.min(gb);
        out.max = out.max.max(gb);
        if crosses(dir, ga, gb) {
            let sense = if ga < 0.0 { Crossing::Rising } else { Crossing::Falling };
            let tc = if gb == 0.0 { b } else { refine(&mut g, a, ga, b, gb, tol)? };
            out.crossings.push((tc, sense));
            if stop(tc, sense) {
                out.end = tc;
                return Ok(out);
            }
        }
        a = b;
        ga = gb;
    }
    Ok(out)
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
