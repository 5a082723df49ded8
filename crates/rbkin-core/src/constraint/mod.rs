//! Constraints: joints and drivers, each a set of scalar equations Φ(q, t) = 0.
//!
//! Every kind lives in its own file with its equations above the code and offers the same
//! verbs:
//! - `eval` writes one [`Row`] per equation: Φ, the two non-zero 1×3 blocks of Φq, Φt and
//!   γ, where Φq q̈ = γ = −(Φq q̇)_q q̇ − 2 Φqt q̇ − Φtt;
//! - `reaction_frame`: where the joint's reaction acts and its normal and tangent (the
//!   report's joint-frame components);
//! - `primary_centre`: the instantaneous centre of its two bodies that the joint fixes
//!   (the input of Kennedy's theorem);
//! - `glyph`: what the draw list shows of it;
//! - a constructor from the drawn pose where the kind has constants (an angle, a phase)
//!   that the scene as drawn determines.
//!
//! Dispatch is a plain `match` over [`ConstraintKind`]; adding a kind means one file and one
//! arm in each `match` below (ARCHITECTURE.md, "Adding a joint kind").

pub mod cord;
pub mod driver;
pub mod gear;
pub mod pin;
pub mod pin_in_slot;
pub mod rolling;
pub mod slider;
pub mod terms;
pub mod weld;

use crate::math::{perp, Homogeneous, Vec2};
use crate::model::{BodyId, Frame, LineRef};

pub use cord::Cord;
pub use driver::{Driver, DriverTarget, MotionLaw};
pub use gear::Gear;
pub use pin::{Pin, Turn};
pub use pin_in_slot::PinInSlot;
pub use rolling::{ContactGeometry, ContactLaw, Friction, RollingCircle, RollingLine};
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

/// Where a joint's reaction acts, in world coordinates: the point, and the unit normal `n`
/// and tangent `t` its components are given along (absent where the joint defines none,
/// as for a pin at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReactionFrame {
    /// Point of application.
    pub point: Vec2,
    /// Unit normal.
    pub n: Option<Vec2>,
    /// Unit tangent.
    pub t: Option<Vec2>,
}

/// What a joint says about the instantaneous centre of its two bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primary {
    /// The centre itself (projective: a slider's lies at infinity, normal to its line).
    Centre(Homogeneous),
    /// A line the centre lies on (a pin in a slot: the slot's normal through the pin), as
    /// homogeneous line coordinates; two such lines of the same pair fix the centre.
    Line(Homogeneous),
    /// Nothing (a weld, a cord, a driver).
    None,
}

/// What the draw list shows of a joint, in world coordinates; `draw` turns it into styled
/// primitives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Glyph {
    /// A joint ring at this point (pins, sliders, pins in slots).
    pub ring: Option<Vec2>,
    /// The line the joint runs on, with a world point on the side of the moving body
    /// (ground lines are drawn hatched on the other side).
    pub guide: Option<(LineRef, Vec2)>,
    /// Ends of the joint on the ground drawn as fixed pivots.
    pub pivots: [Option<Vec2>; 2],
    /// A straight strand from the first point to the second (a cord leaving its drum).
    pub strand: Option<(Vec2, Vec2)>,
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

    /// The period of row `k`'s residual where it is defined modulo one (the no-slip row of
    /// two circles, modulo 2π|K|), else 0: a shifted row ([`crate::kinematics`]'s re-zeroing
    /// of a contact that rolls again) is wrapped again after the shift.
    pub fn row_period(&self, k: usize) -> f64 {
        match self {
            ConstraintKind::Gear(g) => gear::no_slip_period(&g.a, &g.b, g.mesh),
            ConstraintKind::RollingCircle(r) if k == 1 => gear::no_slip_period(&r.wheel, &r.on, r.mesh),
            _ => 0.0,
        }
    }

    /// True for a one-sided contact drawn open (its rows start switched off).
    pub fn starts_open(&self) -> bool {
        match self {
            ConstraintKind::PinInSlot(p) => p.unilateral.map(|u| u.2).unwrap_or(false),
            ConstraintKind::RollingLine(r) => r.unilateral.map(|u| u.1).unwrap_or(false),
            ConstraintKind::RollingCircle(r) => r.unilateral.map(|u| u.1).unwrap_or(false),
            _ => false,
        }
    }

    /// The law of a contact: rolling contacts (on a line or a circle) and one-sided pins
    /// in slots; `None` for other constraints.
    pub fn contact_law(&self) -> Option<ContactLaw> {
        match self {
            ConstraintKind::RollingLine(r) => Some(r.law()),
            ConstraintKind::RollingCircle(r) => Some(r.law()),
            ConstraintKind::PinInSlot(p) => p.law(),
            _ => None,
        }
    }

    /// What a contact with friction or a one-sided law does, in words (`rbkin check`):
    /// its surface, its friction law and whether it may open; `None` for other constraints
    /// and for rolling contacts that never slip nor open.
    pub fn describe_contact(&self) -> Option<String> {
        let law = self.contact_law().filter(|l| l.has_events())?;
        let surface = match self {
            ConstraintKind::RollingLine(_) => "rolling on a line",
            ConstraintKind::RollingCircle(r) if r.mesh == gear::Mesh::Internal => "rolling inside a circle",
            ConstraintKind::RollingCircle(_) => "rolling on a circle",
            _ => "a point on a line",
        };
        let friction = match (law.friction, law.no_slip) {
            (Some(f), _) => {
                format!("; friction μs {}, μk {}: rolls while the friction needed is within μs N, else slides with μk N", f.mu_static, f.mu_kinetic)
            }
            (None, true) => "; no friction law: never slips".to_string(),
            (None, false) => "; frictionless".to_string(),
        };
        let side = match law.restitution {
            Some(e) => format!(
                "; one-sided: opens where the normal force would pull, strikes again with restitution {e}{}",
                if self.starts_open() { " (drawn open)" } else { "" }
            ),
            None => String::new(),
        };
        Some(format!("{surface}{friction}{side}"))
    }

    /// The geometry of a contact ([`ContactLaw`]) at frames `f`: one description of line
    /// and circle contacts for the kinetics, the simulator's events and the impacts.
    pub fn contact_geometry(&self, f: &[Frame]) -> Option<ContactGeometry> {
        match self {
            ConstraintKind::RollingLine(r) => Some(r.geometry(f)),
            ConstraintKind::RollingCircle(r) => Some(r.geometry(f)),
            ConstraintKind::PinInSlot(p) => p.geometry(f),
            _ => None,
        }
    }

    /// This joint placed where the bodies are in frames `f`, for the kinds whose constants
    /// are body-fixed points: a pin's (or weld's) second point moved to the material point
    /// of its body that is where the first point is now, and a weld's angle re-taken. `None`
    /// for the other kinds, whose equations a re-zeroed row places (a scalar shift of a
    /// distance, travel, angle or phase in the bodies' own frames).
    pub fn placed(&self, f: &[Frame]) -> Option<ConstraintKind> {
        let at = |a: &crate::model::PointRef, b: &crate::model::PointRef| crate::model::PointRef {
            body: b.body,
            local: f[b.body.0].to_local(f[a.body.0].pos(a.local)),
        };
        match self {
            ConstraintKind::Pin(p) => Some(ConstraintKind::Pin(Pin { a: p.a, b: at(&p.a, &p.b) })),
            ConstraintKind::Weld(w) => Some(ConstraintKind::Weld(Weld::drawn(w.a, at(&w.a, &w.b), f))),
            _ => None,
        }
    }

    /// The scene's name of this joint's type (`pin`, `slider`, `pin_in_slot`, `rolling`,
    /// `gear`, `weld`, `cord`), or `driver`.
    pub fn type_name(&self) -> &'static str {
        match self {
            ConstraintKind::Pin(_) => "pin",
            ConstraintKind::Slider(_) => "slider",
            ConstraintKind::PinInSlot(_) => "pin_in_slot",
            ConstraintKind::RollingLine(_) | ConstraintKind::RollingCircle(_) => "rolling",
            ConstraintKind::Gear(_) => "gear",
            ConstraintKind::Weld(_) => "weld",
            ConstraintKind::Cord(_) => "cord",
            ConstraintKind::Driver(_) => "driver",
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

    /// Where its reaction acts and along which directions; `None` for drivers, whose
    /// multiplier is an effort, not a force at a point.
    pub fn reaction_frame(&self, frames: &[Frame]) -> Option<ReactionFrame> {
        Some(match self {
            ConstraintKind::Pin(c) => c.reaction_frame(frames),
            ConstraintKind::Slider(c) => c.reaction_frame(frames),
            ConstraintKind::PinInSlot(c) => c.reaction_frame(frames),
            ConstraintKind::RollingLine(c) => c.reaction_frame(frames),
            ConstraintKind::RollingCircle(c) => c.reaction_frame(frames),
            ConstraintKind::Gear(c) => c.reaction_frame(frames),
            ConstraintKind::Weld(c) => c.reaction_frame(frames),
            ConstraintKind::Cord(c) => c.reaction_frame(frames),
            ConstraintKind::Driver(_) => return None,
        })
    }

    /// The instantaneous centre of its two bodies that it fixes, or a line through it.
    pub fn primary_centre(&self, frames: &[Frame]) -> Primary {
        match self {
            ConstraintKind::Pin(c) => c.primary_centre(frames),
            ConstraintKind::Slider(c) => c.primary_centre(frames),
            ConstraintKind::PinInSlot(c) => c.primary_centre(frames),
            ConstraintKind::RollingLine(c) => c.primary_centre(frames),
            ConstraintKind::RollingCircle(c) => c.primary_centre(frames),
            ConstraintKind::Gear(c) => c.primary_centre(frames),
            ConstraintKind::Weld(_) | ConstraintKind::Cord(_) | ConstraintKind::Driver(_) => Primary::None,
        }
    }

    /// What the draw list shows of it.
    pub fn glyph(&self, frames: &[Frame]) -> Glyph {
        match self {
            ConstraintKind::Pin(c) => c.glyph(frames),
            ConstraintKind::Slider(c) => c.glyph(frames),
            ConstraintKind::PinInSlot(c) => c.glyph(frames),
            ConstraintKind::RollingLine(c) => c.glyph(frames),
            ConstraintKind::Cord(c) => c.glyph(frames),
            ConstraintKind::RollingCircle(_) | ConstraintKind::Gear(_) | ConstraintKind::Weld(_) | ConstraintKind::Driver(_) => Glyph::default(),
        }
    }
}

/// The relative motion a joint allows, measured (the report's `joints` section): what a
/// student reads off a slider, a pin or a contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointMotion {
    /// Travel along a guide (sliders, pins in slots, a rolling wheel's centre on its line).
    pub sliding: Option<Sliding>,
    /// Relative angle of the first body to the second from the drawn pose, its rate and
    /// its acceleration (rad, rad/s, rad/s²): pins and pins in slots.
    pub turn: Option<[f64; 3]>,
    /// The contact of a rolling pair or gear mesh.
    pub contact: Option<Contact>,
}

/// Point P of body i sliding along a line of body j (through Q, direction u, both turning
/// with j). With P′ the material point of j where P is:
///
/// s = u·(r_P − r_Q) − s₀ (s₀: its drawn value), ṡ = u·(v_P − v_P′), s̈ = u·(a_P − a_P′),
/// v_rel = ṡ u, and a_P = a_P′ + a_rel + 2 ω_j k × v_rel with a_rel = s̈ u (a straight guide
/// has no normal relative acceleration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sliding {
    /// s, m.
    pub s: f64,
    /// ṡ, m/s.
    pub rate: f64,
    /// s̈, m/s².
    pub acceleration: f64,
    /// P, world, m.
    pub point: Vec2,
    /// u, world.
    pub direction: Vec2,
    /// v_rel, m/s.
    pub v_rel: Vec2,
    /// a_P, m/s².
    pub a_point: Vec2,
    /// a_P′, the guide's material point there, m/s².
    pub a_carried: Vec2,
    /// a_rel, m/s².
    pub a_rel: Vec2,
    /// 2 ω_j k × v_rel, m/s².
    pub coriolis: Vec2,
}

/// The contact point X of two bodies (a pitch point of gears), and their material points'
/// velocities there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// X, world, m.
    pub point: Vec2,
    /// Unit tangent of the contact, world.
    pub tangent: Vec2,
    /// Velocity of the first body's material point at X, m/s (for gears on fixed axles, the
    /// pitch-line velocity).
    pub velocity: Vec2,
    /// t · (V_i(X) − V_j(X)), m/s: zero while the contact rolls.
    pub slip: f64,
}

/// Velocity of body frame `f`'s material point at world place `x`.
pub(crate) fn field_velocity(f: &Frame, x: Vec2) -> Vec2 {
    f.v + perp(x - f.r) * f.omega
}

/// Acceleration of body frame `f`'s material point at world place `x`.
pub(crate) fn field_acceleration(f: &Frame, x: Vec2) -> Vec2 {
    let rho = x - f.r;
    f.a + perp(rho) * f.alpha - rho * (f.omega * f.omega)
}

/// [`Sliding`] of point `p` along line `l`; `drawn` are the frames of the drawn pose.
pub(crate) fn sliding(p: &crate::model::PointRef, l: &LineRef, f: &[Frame], drawn: &[Frame]) -> Sliding {
    let travel = |f: &[Frame]| {
        let fj = &f[l.body.0];
        fj.rotate(l.dir).dot(&(f[p.body.0].pos(p.local) - fj.pos(l.local)))
    };
    let (fi, fj) = (&f[p.body.0], &f[l.body.0]);
    let u = fj.rotate(l.dir);
    let x = fi.pos(p.local);
    let rate = u.dot(&(fi.vel(p.local) - field_velocity(fj, x)));
    let a_point = fi.acc(p.local);
    let a_carried = field_acceleration(fj, x);
    let v_rel = u * rate;
    let coriolis = perp(v_rel) * (2.0 * fj.omega);
    let acceleration = u.dot(&(a_point - a_carried));
    Sliding { s: travel(f) - travel(drawn), rate, acceleration, point: x, direction: u, v_rel, a_point, a_carried, a_rel: u * acceleration, coriolis }
}

/// The relative turn of body `a` to body `b` from the drawn pose, its rate and acceleration.
pub(crate) fn turn(a: BodyId, b: BodyId, f: &[Frame], drawn: &[Frame]) -> [f64; 3] {
    let (fa, fb) = (&f[a.0], &f[b.0]);
    [(fa.phi - fb.phi) - (drawn[a.0].phi - drawn[b.0].phi), fa.omega - fb.omega, fa.alpha - fb.alpha]
}

/// [`Contact`] of bodies `a` and `b` at the point and tangent of reaction frame `rf`.
pub(crate) fn contact(a: BodyId, b: BodyId, rf: &ReactionFrame, f: &[Frame]) -> Option<Contact> {
    let t = rf.t?;
    let va = field_velocity(&f[a.0], rf.point);
    let vb = field_velocity(&f[b.0], rf.point);
    Some(Contact { point: rf.point, tangent: t, velocity: va, slip: t.dot(&(va - vb)) })
}

impl ConstraintKind {
    /// The relative motion the joint allows, measured at frames `f` (with velocities and
    /// accelerations) from the drawn frames `drawn`.
    pub fn motion(&self, f: &[Frame], drawn: &[Frame]) -> JointMotion {
        match self {
            ConstraintKind::Pin(c) => c.motion(f, drawn),
            ConstraintKind::Slider(c) => c.motion(f, drawn),
            ConstraintKind::PinInSlot(c) => c.motion(f, drawn),
            ConstraintKind::RollingLine(c) => c.motion(f, drawn),
            ConstraintKind::RollingCircle(c) => c.motion(f),
            ConstraintKind::Gear(c) => c.motion(f),
            ConstraintKind::Weld(_) | ConstraintKind::Cord(_) | ConstraintKind::Driver(_) => JointMotion::default(),
        }
    }
}

/// A finite point as homogeneous coordinates.
pub(crate) fn point_h(p: Vec2) -> Homogeneous {
    Homogeneous::new(p.x, p.y, 1.0)
}

/// A constraint whose equations are not differentiable at this pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Degenerate;
