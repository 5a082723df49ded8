//! Drivers: a coordinate g(q) prescribed as a function of time, Φ = g(q) − f(t) = 0.
//!
//! Φq = ∂g/∂q, Φt = −f'(t), γ = −bias(g) + f''(t) (Φqt = 0 because g has no t).
//!
//! Targets g:
//! - body angle: g = φ_i;
//! - relative angle at a joint: g = φ_i − φ_j;
//! - slider distance: g = u·(r_P − r_Q), P on the sliding body, Q and u on the guide's body;
//! - point coordinate: g = w·r_P, the component of a point's position along a fixed world
//!   direction w (x, y, or any unit vector).
//!
//! Laws f(t) are data, so scenes round-trip: constant, constant rate, constant
//! acceleration, polynomial, harmonic.

use super::terms::{angle, projection, DirOn, Pair, Term};
use super::Row;
use crate::math::Vec2;
use crate::model::{BodyId, Frame, LineRef, PointRef};
use schemars::JsonSchema;
use serde::Serialize;

/// What a driver prescribes.
#[derive(Clone, Debug, PartialEq)]
pub enum DriverTarget {
    /// φ of a body.
    BodyAngle(BodyId),
    /// φ_a − φ_b.
    RelativeAngle(BodyId, BodyId),
    /// Distance of a point along a line (a slider's travel).
    SliderDistance { point: PointRef, line: LineRef },
    /// Component of a point's world position along a world unit vector.
    PointCoordinate { point: PointRef, dir: Vec2 },
}

impl DriverTarget {
    /// The two bodies involved (the second may be the ground).
    pub fn bodies(&self) -> (BodyId, BodyId) {
        match self {
            DriverTarget::BodyAngle(b) => (*b, BodyId::GROUND),
            DriverTarget::RelativeAngle(a, b) => (*a, *b),
            DriverTarget::SliderDistance { point, line } => (point.body, line.body),
            DriverTarget::PointCoordinate { point, .. } => (point.body, BodyId::GROUND),
        }
    }

    /// True when the driven coordinate is an angle (rad), false for a length (m).
    pub fn is_angle(&self) -> bool {
        matches!(self, DriverTarget::BodyAngle(_) | DriverTarget::RelativeAngle(..))
    }

    /// g(q) with its gradient and bias.
    pub fn measure(&self, f: &[Frame]) -> Term {
        match self {
            DriverTarget::BodyAngle(b) => angle(&f[b.0], &Frame::GROUND),
            DriverTarget::RelativeAngle(a, b) => angle(&f[a.0], &f[b.0]),
            DriverTarget::SliderDistance { point, line } => {
                let fj = &f[line.body.0];
                let p = Pair::new(&f[point.body.0], point.local, fj, line.local);
                projection(&p, line.dir, DirOn::BodyJ, fj)
            }
            DriverTarget::PointCoordinate { point, dir } => {
                let p = Pair::new(&f[point.body.0], point.local, &Frame::GROUND, Vec2::zeros());
                projection(&p, *dir, DirOn::World, &Frame::GROUND)
            }
        }
    }
}

tagged_enum! {
/// A prescribed motion f(t), in SI units once loaded (the loader converts scene units).
/// Where `initial` (or `value`, `offset`) is left out, the loader fills in the value the
/// driven coordinate has in the drawn pose.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum MotionLaw {
    /// f = value.
    Constant {
        /// Held value (m or rad); default: as drawn.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        value: Option<f64>,
    },
    /// f = initial + rate·t.
    Rate {
        /// Value at t = 0; default: as drawn.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        initial: Option<f64>,
        /// Constant rate (m/s or rad/s).
        rate: f64,
    },
    /// f = initial + rate·t + ½ accel·t².
    Acceleration {
        /// Value at t = 0; default: as drawn.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        initial: Option<f64>,
        /// Rate at t = 0.
        #[serde(default)]
        rate: f64,
        /// Constant acceleration (m/s² or rad/s²).
        accel: f64,
    },
    /// f = Σ c_k t^k.
    Polynomial {
        /// c_0, c_1, …
        coefficients: Vec<f64>,
    },
    /// f = offset + amplitude · sin(omega·t + phase).
    Harmonic {
        /// Mean value; default: as drawn minus amplitude·sin(phase), so t = 0 is the drawn pose.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        offset: Option<f64>,
        /// Amplitude (m or rad).
        amplitude: f64,
        /// Angular frequency, rad/s.
        omega: f64,
        /// Phase (rad, or the scene's angle unit).
        #[serde(default)]
        phase: f64,
    },
}
}

impl MotionLaw {
    /// The law in words with its SI values, `unit` being the driven coordinate's (`rad` or
    /// `m`): what `rbkin check` echoes, so a unit taken otherwise than meant shows.
    pub fn describe(&self, unit: &str) -> String {
        let v = |x: &Option<f64>| x.map(|x| format!("{x} {unit}")).unwrap_or_else(|| "as drawn".into());
        match self {
            MotionLaw::Constant { value } => format!("held at {}", v(value)),
            MotionLaw::Rate { initial, rate } => format!("from {} at {rate} {unit}/s", v(initial)),
            MotionLaw::Acceleration { initial, rate, accel } => format!("from {} at {rate} {unit}/s, accelerating at {accel} {unit}/s²", v(initial)),
            MotionLaw::Polynomial { coefficients } => {
                format!("Σ c_k t^k with c = [{}] ({unit}, {unit}/s, …)", coefficients.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", "))
            }
            MotionLaw::Harmonic { offset, amplitude, omega, phase } => {
                format!("{} + {amplitude} {unit} · sin({omega} rad/s · t + {phase} rad)", v(offset))
            }
        }
    }

    /// [f(t), f'(t), f''(t)].
    pub fn eval(&self, t: f64) -> [f64; 3] {
        match self {
            MotionLaw::Constant { value } => [value.unwrap_or(0.0), 0.0, 0.0],
            MotionLaw::Rate { initial, rate } => [initial.unwrap_or(0.0) + rate * t, *rate, 0.0],
            MotionLaw::Acceleration { initial, rate, accel } => [initial.unwrap_or(0.0) + rate * t + 0.5 * accel * t * t, rate + accel * t, *accel],
            MotionLaw::Polynomial { coefficients } => {
                // Horner for f, f', f''.
                let (mut f, mut d1, mut d2) = (0.0, 0.0, 0.0);
                for c in coefficients.iter().rev() {
                    d2 = d2 * t + 2.0 * d1;
                    d1 = d1 * t + f;
                    f = f * t + c;
                }
                [f, d1, d2]
            }
            MotionLaw::Harmonic { offset, amplitude, omega, phase } => {
                let (s, c) = (omega * t + phase).sin_cos();
                [offset.unwrap_or(0.0) + amplitude * s, amplitude * omega * c, -amplitude * omega * omega * s]
            }
        }
    }
}

/// A driver: a target and its law.
#[derive(Clone, Debug, PartialEq)]
pub struct Driver {
    /// What is prescribed.
    pub target: DriverTarget,
    /// How it moves.
    pub law: MotionLaw,
}

impl Driver {
    /// Writes the row.
    pub fn eval(&self, f: &[Frame], t: f64, out: &mut Vec<Row>) {
        let g = self.target.measure(f);
        let [v, d1, d2] = self.law.eval(t);
        let (a, b) = self.target.bodies();
        out.push(Row { a, b, phi: g.value - v, ja: g.ga, jb: g.gb, phi_t: -d1, gamma: -g.bias + d2 });
    }
}
