//! Constraints: joints and drivers, each a set of scalar equations Φ(q, t) = 0.
//!
//! Every kind lives in its own file with its equations above the code and offers the same
//! verb, `eval`, which writes one [`Row`] per equation: Φ, the two non-zero 1×3 blocks of
//! Φq, Φt and γ, where Φq q̈ = γ = −(Φq q̇)_q q̇ − 2 Φqt q̇ − Φtt.
//! Dispatch is a plain `match` over [`ConstraintKind`].

pub mod cord;
pub mod driver;
pub mod gear;
pub mod pin;
pub mod pin_in_slot;
pub mod rolling;
pub mod slider;
pub mod terms;
pub mod weld;

use crate::model::{BodyId, Frame};

pub use cord::Cord;
pub use driver::{Driver, DriverTarget, MotionLaw};
pub use gear::Gear;
pub use pin::{Pin, Turn};
pub use pin_in_slot::PinInSlot;
pub use rolling::{RollingCircle, RollingLine};
pub use slider::Slider;
pub use weld::Weld;

/// One scalar constraint equation evaluated at (q, q̇, t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// First body (its 3 Jacobian columns are `ja`).
    pub a: BodyId,
    /// Second body (columns `jb`); may be the ground.
    pub b: BodyId,
    /// Φ.
    pub phi: f64,
    /// ∂Φ/∂(x, y, φ) of body `a`.
    pub ja: [f64; 3],
    /// ∂Φ/∂(x, y, φ) of body `b`.
    pub jb: [f64; 3],
    /// ∂Φ/∂t.
    pub phi_t: f64,
    /// γ.
    pub gamma: f64,
}

impl Row {
    /// A row of a time-independent joint from a term: Φ = f − c, γ = −bias.
    #[inline]
    pub fn joint(a: BodyId, b: BodyId, t: terms::Term, c: f64) -> Row {
        Row { a, b, phi: t.value - c, ja: t.ga, jb: t.gb, phi_t: 0.0, gamma: -t.bias }
    }
}

/// A named constraint of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Name from the scene (joints may be unnamed in the file; the loader names them).
    pub name: String,
    /// What it constrains.
    pub kind: ConstraintKind,
}

/// Every constraint kind rbkin knows.
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintKind {
    /// Revolute joint: two points coincide.
    Pin(Pin),
    /// Prismatic joint: a point stays on a line and the bodies do not turn relative to each other.
    Slider(Slider),
    /// A point stays on a line; rotation free.
    PinInSlot(PinInSlot),
    /// A circle rolls without slip on a line.
    RollingLine(RollingLine),
    /// A circle rolls without slip on (or inside) another circle.
    RollingCircle(RollingCircle),
    /// Two circles turn without slip at their contact (gears); centres held by other joints.
    Gear(Gear),
    /// Two bodies rigidly joined.
    Weld(Weld),
    /// A cord wound on a drum, tied to a point.
    Cord(Cord),
    /// A prescribed motion.
    Driver(Driver),
}

impl ConstraintKind {
    /// Number of scalar equations.
    pub fn rows(&self) -> usize {
        match self {
            ConstraintKind::Pin(_) => 2,
            ConstraintKind::Slider(_) => 2,
            ConstraintKind::PinInSlot(_) => 1,
            ConstraintKind::RollingLine(_) => 2,
            ConstraintKind::RollingCircle(_) => 2,
            ConstraintKind::Gear(_) => 1,
            ConstraintKind::Weld(_) => 3,
            ConstraintKind::Cord(_) => 1,
            ConstraintKind::Driver(_) => 1,
        }
    }

    /// The two bodies it connects (the second may be the ground).
    pub fn bodies(&self) -> (BodyId, BodyId) {
        match self {
            ConstraintKind::Pin(c) => (c.a.body, c.b.body),
            ConstraintKind::Slider(c) => (c.point.body, c.line.body),
            ConstraintKind::PinInSlot(c) => (c.point.body, c.line.body),
            ConstraintKind::RollingLine(c) => (c.wheel.body, c.line.body),
            ConstraintKind::RollingCircle(c) => (c.wheel.body, c.on.body),
            ConstraintKind::Gear(c) => (c.a.body, c.b.body),
            ConstraintKind::Weld(c) => (c.a.body, c.b.body),
            ConstraintKind::Cord(c) => (c.end.body, c.drum.body),
            ConstraintKind::Driver(c) => c.target.bodies(),
        }
    }

    /// Appends [∂²Φᵣ/∂φ_a², ∂²Φᵣ/∂φ_b²] of each row (a, b: the row's two bodies), the
    /// curvatures of the geometric stiffness, where this kind has them in closed form, and
    /// returns true; false (nothing appended) for kinds whose curvatures the caller finds
    /// by differencing the rows.
    pub fn angle_curvatures(&self, frames: &[Frame], out: &mut Vec<[f64; 2]>) -> bool {
        match self {
            ConstraintKind::Pin(c) => {
                c.angle_curvatures(frames, out);
                true
            }
            _ => false,
        }
    }

    /// True for a one-sided contact drawn open (its rows start switched off).
    pub fn starts_open(&self) -> bool {
        match self {
            ConstraintKind::PinInSlot(p) => p.unilateral.map(|u| u.2).unwrap_or(false),
            ConstraintKind::RollingLine(r) => r.unilateral.map(|u| u.1).unwrap_or(false),
            _ => false,
        }
    }

    /// True for drivers (prescribed motions), false for joints.
    pub fn is_driver(&self) -> bool {
        matches!(self, ConstraintKind::Driver(_))
    }

    /// Appends this constraint's rows. `frames[k]` is body k's frame (index 0 the ground).
    /// Fails only where a constraint's equations are not differentiable (coincident circle
    /// centres), which the caller reports as a singular configuration.
    pub fn eval(&self, frames: &[Frame], t: f64, out: &mut Vec<Row>) -> Result<(), Degenerate> {
        match self {
            ConstraintKind::Pin(c) => c.eval(frames, out),
            ConstraintKind::Slider(c) => c.eval(frames, out),
            ConstraintKind::PinInSlot(c) => c.eval(frames, out),
            ConstraintKind::RollingLine(c) => c.eval(frames, out),
            ConstraintKind::RollingCircle(c) => return c.eval(frames, out),
            ConstraintKind::Gear(c) => return c.eval(frames, out),
            ConstraintKind::Weld(c) => c.eval(frames, out),
            ConstraintKind::Cord(c) => c.eval(frames, out),
            ConstraintKind::Driver(c) => c.eval(frames, t, out),
        }
        Ok(())
    }
}

/// A constraint whose equations are not differentiable at this pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Degenerate;
