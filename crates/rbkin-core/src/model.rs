//! The validated model: what the solvers read. Built only by [`crate::scene`], immutable
//! while solving. Every length is in metres and every angle in radians; body-fixed
//! vectors are stored in body coordinates.

use crate::constraint::Constraint;
use crate::math::{rot, Vec2};
use crate::shape::Shape;

/// Index of a body. `BodyId(0)` is the ground, which has no coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId(pub usize);

impl BodyId {
    /// The fixed frame.
    pub const GROUND: BodyId = BodyId(0);

    /// True for the ground.
    pub fn is_ground(self) -> bool {
        self.0 == 0
    }

    /// Column of this body's x coordinate in q, or `None` for the ground.
    #[inline]
    pub fn col(self) -> Option<usize> {
        if self.0 == 0 {
            None
        } else {
            Some(3 * (self.0 - 1))
        }
    }
}

/// A named body-fixed point.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedPoint {
    /// Name unique within the body.
    pub name: String,
    /// Position in body coordinates.
    pub local: Vec2,
}

/// A named body-fixed line: through `local`, along the unit vector `dir` (body coordinates).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedLine {
    /// Name unique within the body.
    pub name: String,
    /// A point of the line, body coordinates.
    pub local: Vec2,
    /// Unit direction, body coordinates.
    pub dir: Vec2,
}

/// Mass properties about the body's frame origin, which the loader places at the mass centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProps {
    /// Mass, kg (0 for a massless link).
    pub mass: f64,
    /// Centroidal moment of inertia, kg·m².
    pub inertia: f64,
}

/// A rigid body. Its coordinates q = [x, y, φ] are the world position of its frame origin
/// and the rotation of its frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Unique name ("ground" for the ground).
    pub name: String,
    /// Named points.
    pub points: Vec<NamedPoint>,
    /// Named lines.
    pub lines: Vec<NamedLine>,
    /// Shapes to draw.
    pub shapes: Vec<Shape>,
    /// Mass properties, when the scene gives them.
    pub mass: Option<MassProps>,
}

impl Body {
    /// The local coordinates of a named point.
    pub fn point(&self, name: &str) -> Option<Vec2> {
        self.points.iter().find(|p| p.name == name).map(|p| p.local)
    }
}

/// A point fixed in a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointRef {
    /// The body.
    pub body: BodyId,
    /// Body coordinates.
    pub local: Vec2,
}

/// A line fixed in a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineRef {
    /// The body.
    pub body: BodyId,
    /// A point of the line, body coordinates.
    pub local: Vec2,
    /// Unit direction, body coordinates.
    pub dir: Vec2,
}

/// A circle fixed in a body (a wheel rim, a drum, a gear's pitch circle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleRef {
    /// The body.
    pub body: BodyId,
    /// The centre, body coordinates.
    pub center: Vec2,
    /// Radius, m (> 0).
    pub radius: f64,
}

/// A mechanism ready to solve.
#[derive(Clone, Debug)]
pub struct Model {
    /// Title from the scene.
    pub title: String,
    /// Bodies; index 0 is the ground.
    pub bodies: Vec<Body>,
    /// Joints and drivers, in scene order (joints first, then drivers).
    pub constraints: Vec<Constraint>,
    /// The pose the scene was drawn in, q = [x, y, φ] per moving body.
    pub q0: Vec<f64>,
    /// The pose exactly as drawn, before assembly: the frames in which the scene's world
    /// coordinates of body points were given.
    pub q_drawn: Vec<f64>,
    /// Initial velocities the scene states (zero where it states none).
    pub qd0: Vec<f64>,
    /// Gravity, m/s².
    pub gravity: Vec2,
    /// Time span the scene is meant to be studied over, s.
    pub duration: f64,
    /// Named events of the scene.
    pub events: Vec<crate::event::Event>,
    /// Applied loads (gravity is implied for every body with a mass).
    pub loads: Vec<crate::load::Load>,
    /// Output step of a simulation, s.
    pub sim_dt: f64,
    /// The scene's own work budget of a simulation, substeps per simulated second (it
    /// replaces [`crate::simulate::SimOptions::max_substeps_per_second`]).
    pub sim_budget: Option<f64>,
    /// Constraint rows (indices among all rows, drivers included) that depend on the rows
    /// before them at the assembled pose: consistent redundant constraints. The kinetics
    /// solves without them and takes minimum-norm multipliers ([`crate::dynamics`]). Set by
    /// the loader; empty for a scene without redundant joints.
    pub redundant_rows: Vec<usize>,
    /// How many of the last `constraints` are joints that events switch on (`add_joint`):
    /// they hold nothing until then. Non-zero only in [`Model::simulated`]'s model.
    pub added: usize,
    /// The model a simulation runs where events add joints: these constraints followed by
    /// the joints the events declare (the last [`Model::added`]), with the same bodies,
    /// loads and events; `None` where no event declares a joint. Every analysis of an
    /// instant (structure, reports, centres, drawing) reads this model, so a joint an event
    /// declares is not part of it.
    pub simulated: Option<Box<Model>>,
}

impl Model {
    /// Number of coordinates, 3 per moving body.
    pub fn n_coords(&self) -> usize {
        3 * (self.bodies.len() - 1)
    }

    /// The model a simulation of this one runs: [`Model::simulated`] where events add
    /// joints, else this one.
    pub fn for_simulation(&self) -> &Model {
        self.simulated.as_deref().unwrap_or(self)
    }

    /// True for constraint `ci` when it starts switched off: a joint that an event adds.
    pub fn starts_dormant(&self, ci: usize) -> bool {
        ci + self.added >= self.constraints.len()
    }

    /// Number of constraint equations, drivers included.
    pub fn n_rows(&self) -> usize {
        self.constraints.iter().map(|c| c.kind.rows()).sum()
    }

    /// Looks a body up by name.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name).map(BodyId)
    }

    /// The body.
    pub fn body(&self, id: BodyId) -> &Body {
        &self.bodies[id.0]
    }

    /// Body coordinates of the point of body `id` drawn at world position `world`.
    pub fn local_of_drawn(&self, id: BodyId, world: crate::math::Vec2) -> crate::math::Vec2 {
        Frame::of(id, &self.q_drawn, &[], &[]).to_local(world)
    }

    /// Resolves `"body.point"`.
    pub fn point_ref(&self, path: &str) -> Option<PointRef> {
        let (b, p) = path.split_once('.')?;
        let id = self.body_id(b)?;
        Some(PointRef { body: id, local: self.body(id).point(p)? })
    }

    /// The point `P` of the first moving body that has it, or `BODY.P` of a moving body,
    /// with its full name `BODY.P`.
    pub fn moving_point(&self, name: &str) -> Option<(PointRef, String)> {
        let (body, point) = name.split_once('.').map_or((None, name), |(b, p)| (Some(b), p));
        self.moving_bodies().find_map(|(id, b)| {
            if body.is_some_and(|n| n != b.name) {
                return None;
            }
            b.points.iter().find(|p| p.name == point).map(|p| (PointRef { body: id, local: p.local }, format!("{}.{}", b.name, p.name)))
        })
    }

    /// The corners of the box around every body's points and shapes in the pose `frames`
    /// (body k's frame at index k); the unit box where there is nothing to bound.
    pub fn extent(&self, frames: &[Frame]) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        let mut grow = |p: Vec2, r: f64| {
            lo = lo.inf(&(p - Vec2::new(r, r)));
            hi = hi.sup(&(p + Vec2::new(r, r)));
        };
        for (k, b) in self.bodies.iter().enumerate() {
            let f = &frames[k];
            for p in &b.points {
                grow(f.pos(p.local), 0.0);
            }
            for s in &b.shapes {
                match s {
                    Shape::Disk { center, radius } | Shape::Wheel { center, radius, .. } => grow(f.pos(*center), *radius),
                    Shape::Bar { points } => points.iter().for_each(|p| grow(f.pos(*p), 0.0)),
                    Shape::Plate { vertices } => vertices.iter().for_each(|p| grow(f.pos(*p), 0.0)),
                    Shape::Block { center, width, height, .. } => grow(f.pos(*center), 0.5 * width.hypot(*height)),
                }
            }
            if k > 0 {
                grow(f.r, 0.0);
            }
        }
        if !lo.x.is_finite() {
            return (Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
        }
        (lo, hi)
    }

    /// Iterates moving bodies with their ids.
    pub fn moving_bodies(&self) -> impl Iterator<Item = (BodyId, &Body)> {
        self.bodies.iter().enumerate().skip(1).map(|(i, b)| (BodyId(i), b))
    }
}

/// A solved instant: time, coordinates and their first two derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities.
    pub qd: Vec<f64>,
    /// Accelerations.
    pub qdd: Vec<f64>,
    /// Degrees of freedom left after the drivers (n − rank Φq).
    pub dof: usize,
}

impl State {
    /// The frame of body `id` (position, velocity, acceleration).
    pub fn frame(&self, id: BodyId) -> Frame {
        Frame::of(id, &self.q, &self.qd, &self.qdd)
    }

    /// Frames of all bodies, ground first.
    pub fn frames(&self, nbodies: usize) -> Vec<Frame> {
        (0..nbodies).map(|k| self.frame(BodyId(k))).collect()
    }
}

/// World pose and motion of one body, read from (q, q̇, q̈).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Origin, world.
    pub r: Vec2,
    /// Angle.
    pub phi: f64,
    /// cos φ, sin φ.
    pub cs: (f64, f64),
    /// Origin velocity.
    pub v: Vec2,
    /// ω.
    pub omega: f64,
    /// Origin acceleration.
    pub a: Vec2,
    /// α.
    pub alpha: f64,
}

impl Frame {
    /// The fixed frame.
    pub const GROUND: Frame =
        Frame { r: Vec2::new(0.0, 0.0), phi: 0.0, cs: (1.0, 0.0), v: Vec2::new(0.0, 0.0), omega: 0.0, a: Vec2::new(0.0, 0.0), alpha: 0.0 };

    /// Reads body `id`'s frame; `qd`/`qdd` may be empty (then zero).
    #[inline]
    pub fn of(id: BodyId, q: &[f64], qd: &[f64], qdd: &[f64]) -> Frame {
        let Some(c) = id.col() else { return Frame::GROUND };
        let g = |s: &[f64], k: usize| if s.is_empty() { 0.0 } else { s[c + k] };
        let phi = q[c + 2];
        Frame {
            r: Vec2::new(q[c], q[c + 1]),
            phi,
            cs: (phi.cos(), phi.sin()),
            v: Vec2::new(g(qd, 0), g(qd, 1)),
            omega: g(qd, 2),
            a: Vec2::new(g(qdd, 0), g(qdd, 1)),
            alpha: g(qdd, 2),
        }
    }

    /// A body vector turned into world axes: A(φ) s.
    #[inline]
    pub fn rotate(&self, s: Vec2) -> Vec2 {
        crate::math::rotate_cs(self.cs, s)
    }

    /// World position of a body point.
    #[inline]
    pub fn pos(&self, s: Vec2) -> Vec2 {
        self.r + self.rotate(s)
    }

    /// World velocity of a body point: v + ω k × ρ.
    #[inline]
    pub fn vel(&self, s: Vec2) -> Vec2 {
        self.v + crate::math::perp(self.rotate(s)) * self.omega
    }

    /// World acceleration of a body point: a + α k × ρ − ω² ρ.
    #[inline]
    pub fn acc(&self, s: Vec2) -> Vec2 {
        let rho = self.rotate(s);
        self.a + crate::math::perp(rho) * self.alpha - rho * (self.omega * self.omega)
    }

    /// Body coordinates of a world point.
    pub fn to_local(&self, p: Vec2) -> Vec2 {
        rot(-self.phi) * (p - self.r)
    }
}
