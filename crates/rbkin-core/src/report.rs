//! The analysis report: what `rbkin analyze --json` prints, what the widget's `report()`
//! returns and what the textbook reads. SI units throughout; angles in radians,
//! counter-clockwise positive. Field names are a contract: add fields, never rename.

use crate::ic::{self, Source};
use crate::kinematics::Structure;
use crate::math::{perp, Vec2};
use crate::model::State;
use crate::model::{BodyId, Frame, Model};
use crate::shape::Shape;
use indexmap::IndexMap;
use schemars::JsonSchema;
use serde::Serialize;

/// The whole report at one instant.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Report {
    /// Time, s.
    pub t: f64,
    /// Degrees of freedom left after the drivers.
    pub dof: usize,
    /// Scene title.
    pub title: String,
    /// Mobility and redundancy.
    pub structure: Structure,
    /// Per body, in scene order.
    pub bodies: IndexMap<String, BodyReport>,
    /// Per named point, keyed `"body.point"`.
    pub points: IndexMap<String, PointReport>,
    /// Relative instantaneous centres of every pair of bodies.
    pub ics: Vec<IcReport>,
    /// Relative motion of each pair of named points of a body (v_B/A, a_B/A split).
    pub relative: Vec<RelativeReport>,
    /// Joint coordinates: each joint's travel, relative turn and contact, with their rates.
    pub joints: Vec<JointReport>,
    /// Forces: reactions, driver efforts, contact forces, energy and momentum (scenes with
    /// masses).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kinetics: Option<KineticsReport>,
    /// Caveats (free coordinates whose motion is not determined, …).
    pub warnings: Vec<String>,
}

/// The forces of the instant (SI: N, N·m, J, kg·m/s).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct KineticsReport {
    /// Reaction of every joint.
    pub reactions: Vec<ReactionReport>,
    /// Force or torque each driver needs (inverse dynamics).
    pub drivers: Vec<DriverReport>,
    /// Normal and friction forces of every rolling contact on a line.
    pub contacts: Vec<ContactReport>,
    /// T, V_g, V_e.
    pub energy: EnergyReport,
    /// Linear momentum Σ m v_G, kg·m/s.
    pub linear_momentum: [f64; 2],
    /// Angular momentum about the origin, Σ (I ω + r_G × m v_G), kg·m²/s.
    pub angular_momentum_origin: f64,
    /// Angular momentum of each body about its own mass centre, I ω.
    pub angular_momentum_g: IndexMap<String, f64>,
    /// Gravity, m/s² (world axes).
    pub gravity: [f64; 2],
    /// Mass properties of every moving body, in scene order (the masses of this instant:
    /// a mass-change event of a simulation changes them).
    pub bodies: IndexMap<String, MassReport>,
    /// Joints whose reactions are statically indeterminate at this instant (redundant
    /// constraints: their multipliers are not unique), in scene order; their `reactions`
    /// are the minimum-norm choice. Empty for a determinate system.
    pub indeterminate: Vec<String>,
    /// Every force and couple applied to a moving body other than the joint reactions:
    /// the weight of each body with a mass, each load on each body it acts on (a spring
    /// or damper once per end, a torsion spring once per body) and each driver's effort on
    /// each of its bodies. With the reactions (each on its first body, the opposite on the
    /// second) they are all the forces of a body's free-body diagram: ΣF = m a_G and
    /// ΣM_G = I_G α per body.
    pub loads: Vec<LoadReport>,
}

/// Mass properties of one body.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct MassReport {
    /// Mass, kg (0 for a massless link).
    pub mass: f64,
    /// Moment of inertia about the mass centre, I_G, kg·m² (0 for a massless link).
    pub inertia: f64,
    /// World position of the mass centre G (the body's frame origin), m.
    pub centre: [f64; 2],
    /// Moment of inertia about the axis through each named point P of the body, by the
    /// parallel-axis theorem I_P = I_G + m |P − G|², kg·m², keyed by point name (empty for a
    /// massless body).
    pub inertia_about: IndexMap<String, f64>,
    /// One entry per pin joining the body to the ground (empty when there is none).
    pub pivots: Vec<PivotReport>,
}

/// A body pinned to the ground at O, as a compound pendulum: its moment about the pivot and
/// its centre of percussion.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct PivotReport {
    /// The pin's name.
    pub joint: String,
    /// The pivot O, world, m.
    pub point: [f64; 2],
    /// d = |G − O|, the distance of the mass centre from the pivot, m.
    pub distance: f64,
    /// I_O = I_G + m d², kg·m².
    pub inertia: f64,
    /// Distance from O of the centre of percussion, q = I_O / (m d), m (also the length of
    /// the simple pendulum with the same period); `null` when d = 0 or the body is massless.
    pub percussion_distance: Option<f64>,
    /// The centre of percussion, world, m: on the line from O through G, at q from O. A
    /// blow there, normal to OG, leaves the pin without an impulsive reaction. `null` with
    /// `percussion_distance`.
    pub percussion_point: Option<[f64; 2]>,
}

/// A force with a couple that gravity, a load or a driver applies to one moving body.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct LoadReport {
    /// The load's name; `gravity` for the weight; the driver's name for a driver.
    pub name: String,
    /// `gravity`, a load type of the scene (`force`, `couple`, `spring`, `torsion_spring`,
    /// `damper`, `rotary_damper`) or `driver`.
    #[schemars(extend("enum" = ["gravity", "force", "couple", "spring", "torsion_spring", "damper", "rotary_damper", "driver"]))]
    pub kind: &'static str,
    /// The body it acts on.
    pub body: String,
    /// Point of application, world, m: the mass centre for the weight, couples and
    /// torsion springs and rotary dampers; the attachment point for forces, springs and
    /// dampers; for drivers the driven point, the pin of a relative-angle driver's two
    /// bodies, or the mass centre.
    pub point: [f64; 2],
    /// Force on the body, N (world axes).
    pub force: [f64; 2],
    /// Couple on the body, N·m (counter-clockwise positive), besides the moment of `force`
    /// about `point`.
    pub couple: f64,
}

/// The reaction of one joint.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ReactionReport {
    /// Joint name.
    pub joint: String,
    /// The joint's type in the scene: `pin`, `slider`, `pin_in_slot`, `rolling`, `gear`,
    /// `weld` or `cord`.
    #[schemars(extend("enum" = ["pin", "slider", "pin_in_slot", "rolling", "gear", "weld", "cord"]))]
    pub kind: &'static str,
    /// Its two bodies: the forces below act on the first; the second feels the opposite.
    pub bodies: [String; 2],
    /// Where the reaction acts on the first body, m.
    pub point: [f64; 2],
    /// Force on the first body, N (world axes).
    pub force: [f64; 2],
    /// Couple on the first body about `point`, N·m (zero for a pin).
    pub couple: f64,
    /// Unit normal of the joint's frame (line joints: the line's normal; rolling: toward the
    /// wheel; pins: toward the centre of curvature of the pin's path), or `null`.
    pub n: Option<[f64; 2]>,
    /// Unit tangent (line direction, or the pin's direction of motion), or `null`.
    pub t: Option<[f64; 2]>,
    /// Force component along n, N.
    pub normal: Option<f64>,
    /// Force component along t, N.
    pub tangential: Option<f64>,
}

/// A driver's effort.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct DriverReport {
    /// Driver name.
    pub driver: String,
    /// Torque (N·m, angle drivers) or force (N, length drivers) the driver applies to its
    /// first body to keep the motion.
    pub effort: f64,
    /// Power delivered, W.
    pub power: f64,
}

/// A rolling contact (a wheel on a line, on a circle or inside one).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ContactReport {
    /// Joint name.
    pub joint: String,
    /// `rolling` or `sliding`.
    #[schemars(extend("enum" = ["rolling", "sliding"]))]
    pub regime: &'static str,
    /// Normal force on the wheel, N (positive pushes the wheel off the line or circle it
    /// rolls on).
    pub normal: f64,
    /// Friction force on the wheel along the contact's tangent t (the line's direction; on
    /// a circle k × n, n the normal toward the wheel: the reaction's `t`), N.
    pub friction: f64,
    /// Friction the contact would need to roll, N (equals `friction` while rolling).
    pub friction_needed: f64,
    /// The least μs that keeps it rolling, |friction needed| / N.
    pub min_mu_static: Option<f64>,
    /// Slip velocity of the wheel's contact point relative to the surface along t, m/s.
    pub slip_velocity: f64,
    /// The contact's coefficient of static friction μs, or `null` (no friction law: the
    /// contact never slips).
    pub mu_static: Option<f64>,
    /// Its coefficient of kinetic friction μk, or `null`.
    pub mu_kinetic: Option<f64>,
}

/// Energies, J.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct EnergyReport {
    /// Σ ½ m v_G² + ½ I ω².
    pub kinetic: f64,
    /// −Σ m g·r_G.
    pub gravity: f64,
    /// Σ springs.
    pub elastic: f64,
}

/// One body.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct BodyReport {
    /// Frame origin (the mass centre when the body has a mass), m.
    pub position: [f64; 2],
    /// φ, rad.
    pub angle: f64,
    /// ω, rad/s.
    pub omega: f64,
    /// α, rad/s².
    pub alpha: f64,
    /// Velocity of the frame origin, m/s.
    pub velocity: [f64; 2],
    /// Acceleration of the frame origin, m/s².
    pub acceleration: [f64; 2],
    /// Instantaneous centre relative to the ground, or `null` (translation or rest).
    pub ic: Option<[f64; 2]>,
    /// Direction of the centre at infinity for a translating body, else `null`.
    pub ic_direction: Option<[f64; 2]>,
    /// Acceleration of the body's material point at its centre, m/s² (not zero in general).
    pub ic_acceleration: Option<[f64; 2]>,
    /// Velocity of the centre itself as it moves (the tangent of the fixed centrode), m/s:
    /// with P = r + k × v / ω, Ṗ = v + k × a / ω − α k × v / ω²; `null` where ω = 0 (or
    /// so small that Ṗ is not a finite number).
    pub ic_velocity: Option<[f64; 2]>,
    /// The acceleration pole: the body's point with zero acceleration now, m; `null` where
    /// ω = α = 0 (a translation: at infinity).
    pub acceleration_pole: Option<[f64; 2]>,
    /// The inflection circle: the body's points at an inflection of their paths (zero
    /// normal acceleration), through the instantaneous centre with diameter a_IC / ω²;
    /// `null` where the body does not turn, its centre is at infinity, or the circle is a
    /// point (rotation about a fixed axis).
    pub inflection_circle: Option<InflectionCircle>,
    /// What the body looks like, in world coordinates at this pose (the scene's shapes;
    /// without any, a bar through its points where it has two or more).
    pub shapes: Vec<ShapeReport>,
}

/// A body's inflection circle ([`crate::ic::inflection_circle`]).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct InflectionCircle {
    /// Centre, m.
    pub centre: [f64; 2],
    /// Diameter, m: |a_IC| / ω², along a_IC from the instantaneous centre.
    pub diameter: f64,
}

/// A drawable shape of a body, world coordinates, m.
#[derive(Clone, Debug, Serialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ShapeReport {
    /// A bar (or bent bar) through the points, in order.
    Bar {
        /// Points.
        points: Vec<[f64; 2]>,
    },
    /// A disk (filled circle).
    Disk {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
        /// Direction of the body's x axis (its radius line), rad.
        angle: f64,
    },
    /// A wheel: a rim with spokes.
    Wheel {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
        /// Number of spokes.
        spokes: u32,
        /// Direction of the first spoke (the body's x axis), rad.
        angle: f64,
    },
    /// A plate: a filled polygon.
    Plate {
        /// Vertices, in order.
        vertices: Vec<[f64; 2]>,
    },
    /// A slider block: a rectangle.
    Block {
        /// Centre.
        center: [f64; 2],
        /// The four corners, in order.
        vertices: Vec<[f64; 2]>,
    },
}

/// The shape `s` of the body of frame `f`, in world coordinates.
fn shape_report(f: &Frame, s: &Shape) -> ShapeReport {
    let angle = f.phi;
    match s {
        Shape::Bar { points } => ShapeReport::Bar { points: points.iter().map(|p| arr(f.pos(*p))).collect() },
        Shape::Disk { center, radius } => ShapeReport::Disk { center: arr(f.pos(*center)), radius: *radius, angle },
        Shape::Wheel { center, radius, spokes } => ShapeReport::Wheel { center: arr(f.pos(*center)), radius: *radius, spokes: *spokes, angle },
        Shape::Plate { vertices } => ShapeReport::Plate { vertices: vertices.iter().map(|p| arr(f.pos(*p))).collect() },
        Shape::Block { center, width, height, angle: a } => {
            let (c, s) = (a.cos(), a.sin());
            let (w, h) = (0.5 * width, 0.5 * height);
            let corner = |dx: f64, dy: f64| arr(f.pos(*center + Vec2::new(c * dx - s * dy, s * dx + c * dy)));
            ShapeReport::Block { center: arr(f.pos(*center)), vertices: vec![corner(-w, -h), corner(w, -h), corner(w, h), corner(-w, h)] }
        }
    }
}

/// One point.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct PointReport {
    /// m.
    pub position: [f64; 2],
    /// m/s.
    pub velocity: [f64; 2],
    /// m/s².
    pub acceleration: [f64; 2],
    /// |v|, m/s.
    pub speed: f64,
}

/// One relative centre.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct IcReport {
    /// The two bodies.
    pub bodies: [String; 2],
    /// Finite position, or `null`.
    pub position: Option<[f64; 2]>,
    /// Direction at infinity, or `null`.
    pub direction: Option<[f64; 2]>,
    /// `joint`, `kennedy` or `velocity`.
    pub source: Source,
    /// Separation of the geometric and the velocity centre where both exist (m, or rad
    /// between directions).
    pub check: Option<f64>,
}

/// The relative motion at one joint (weld and cord entries carry only their names).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct JointReport {
    /// Joint name.
    pub joint: String,
    /// `pin`, `slider`, `pin_in_slot`, `rolling`, `gear`, `weld` or `cord`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The two bodies: the first moves relative to the second (the sliding point's body and
    /// the guide's; the pin's `a` and `b`; the wheel and what it rolls on).
    pub bodies: [String; 2],
    /// Sliders, pins in slots and a wheel's centre rolling on a line: travel along the guide.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub travel: Option<TravelReport>,
    /// Pins and pins in slots: the first body's angle relative to the second, from the
    /// drawn pose (counter-clockwise positive), rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle: Option<f64>,
    /// Its rate ω₁ − ω₂, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_rate: Option<f64>,
    /// Its acceleration α₁ − α₂, rad/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_acceleration: Option<f64>,
    /// Rolling pairs and gears: the contact (pitch) point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactPointReport>,
}

/// Travel s of a point P (of the first body) along a guide line of the second body, from
/// its drawn place, positive along the guide's direction as the scene gives it; P′ is the
/// guide body's material point where P is: a_P = a_P′ + a_rel + 2 ω k × v_rel, with ω the
/// guide body's angular velocity.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct TravelReport {
    /// s, m.
    pub s: f64,
    /// ṡ, m/s.
    pub rate: f64,
    /// s̈, m/s².
    pub acceleration: f64,
    /// P, world, m.
    pub point: [f64; 2],
    /// The guide's unit direction, world.
    pub direction: [f64; 2],
    /// v_rel = ṡ u, velocity of P relative to the guide body, m/s.
    pub relative_velocity: [f64; 2],
    /// a_P, m/s².
    pub acceleration_point: [f64; 2],
    /// a_P′, acceleration of the guide body's point at P, m/s².
    pub acceleration_carried: [f64; 2],
    /// a_rel = s̈ u, m/s².
    pub acceleration_relative: [f64; 2],
    /// 2 ω k × v_rel, the Coriolis term, m/s².
    pub acceleration_coriolis: [f64; 2],
}

/// The contact point X of a rolling pair or gear mesh.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ContactPointReport {
    /// X, world, m.
    pub point: [f64; 2],
    /// Unit tangent, world (the line's direction for a wheel on a line; k × n for circles,
    /// n pointing from the second circle's centre toward the first's).
    pub tangent: [f64; 2],
    /// Velocity of the first body's material point at X, m/s (the pitch-line velocity of a
    /// gear on a fixed axle).
    pub velocity: [f64; 2],
    /// Slip: t · (V₁(X) − V₂(X)), m/s (zero while it rolls).
    pub slip_velocity: f64,
}

/// The joints section of a state: frames now and as drawn.
fn joint_reports(model: &Model, frames: &[Frame]) -> Vec<JointReport> {
    let drawn = State { t: 0.0, q: model.q0.clone(), qd: Vec::new(), qdd: Vec::new(), dof: 0 }.frames(model.bodies.len());
    model
        .constraints
        .iter()
        .filter(|c| !c.kind.is_driver())
        .map(|c| {
            let m = c.kind.motion(frames, &drawn);
            let (a, b) = c.kind.bodies();
            JointReport {
                joint: c.name.clone(),
                kind: c.kind.type_name(),
                bodies: [model.body(a).name.clone(), model.body(b).name.clone()],
                travel: m.sliding.map(|s| TravelReport {
                    s: s.s,
                    rate: s.rate,
                    acceleration: s.acceleration,
                    point: arr(s.point),
                    direction: arr(s.direction),
                    relative_velocity: arr(s.v_rel),
                    acceleration_point: arr(s.a_point),
                    acceleration_carried: arr(s.a_carried),
                    acceleration_relative: arr(s.a_rel),
                    acceleration_coriolis: arr(s.coriolis),
                }),
                angle: m.turn.map(|t| t[0]),
                angle_rate: m.turn.map(|t| t[1]),
                angle_acceleration: m.turn.map(|t| t[2]),
                contact: m.contact.map(|c| ContactPointReport {
                    point: arr(c.point),
                    tangent: arr(c.tangent),
                    velocity: arr(c.velocity),
                    slip_velocity: c.slip,
                }),
            }
        })
        .collect()
}

/// Motion of point B relative to point A of the same body.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct RelativeReport {
    /// The body.
    pub body: String,
    /// Reference point A.
    pub from: String,
    /// Point B.
    pub to: String,
    /// r_B/A, m.
    pub r: [f64; 2],
    /// The absolute direction of the line from A to B, rad counter-clockwise from +x, in
    /// (−π, π] (the link angle a drawing shows, not the body's rotation from the drawn pose).
    pub direction: f64,
    /// v_B/A = ω k × r_B/A, m/s.
    pub velocity: [f64; 2],
    /// (a_B/A)_n = −ω² r_B/A, m/s².
    pub acceleration_normal: [f64; 2],
    /// (a_B/A)_t = α k × r_B/A, m/s².
    pub acceleration_tangential: [f64; 2],
}

fn arr(v: Vec2) -> [f64; 2] {
    [v.x, v.y]
}

/// Motion of any body point (given in body coordinates) at a state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMotion {
    /// m.
    pub position: Vec2,
    /// m/s.
    pub velocity: Vec2,
    /// m/s².
    pub acceleration: Vec2,
}

/// The motion of body point `local` of `frame`.
pub fn point_motion(frame: &Frame, local: Vec2) -> PointMotion {
    PointMotion { position: frame.pos(local), velocity: frame.vel(local), acceleration: frame.acc(local) }
}

/// Relative motion of B with respect to A, both on the body of `frame`:
/// v_B/A = ω k×r, (a_B/A)_n = −ω² r, (a_B/A)_t = α k×r with r = r_B − r_A.
pub fn relative(frame: &Frame, a_local: Vec2, b_local: Vec2) -> (Vec2, Vec2, Vec2, Vec2) {
    let r = frame.rotate(b_local - a_local);
    (r, perp(r) * frame.omega, -r * (frame.omega * frame.omega), perp(r) * frame.alpha)
}

/// Builds the report of a solved state.
pub fn build(model: &Model, structure: &Structure, s: &State) -> Report {
    let frames = s.frames(model.bodies.len());
    let centres = ic::all(model, &frames);
    let mut bodies = IndexMap::new();
    let mut points = IndexMap::new();
    let mut relative_reports = Vec::new();
    for (id, b) in model.moving_bodies() {
        let f = &frames[id.0];
        let c = centres.iter().find(|c| c.a == BodyId::GROUND && c.b == id).and_then(|c| c.point);
        let icp = c.as_ref().and_then(ic::finite);
        bodies.insert(
            b.name.clone(),
            BodyReport {
                position: arr(f.r),
                angle: f.phi,
                omega: f.omega,
                alpha: f.alpha,
                velocity: arr(f.v),
                acceleration: arr(f.a),
                ic: icp.map(arr),
                ic_direction: c.as_ref().and_then(ic::direction).map(arr),
                ic_acceleration: icp.map(|p| arr(f.acc(f.to_local(p)))),
                ic_velocity: icp
                    .map(|_| f.v + perp(f.a) / f.omega - perp(f.v) * (f.alpha / (f.omega * f.omega)))
                    .filter(|v| v.x.is_finite() && v.y.is_finite())
                    .map(arr),
                acceleration_pole: ic::acceleration_pole(f).map(arr),
                inflection_circle: icp.and_then(|p| ic::inflection_circle(f, p)).map(|(c, d)| InflectionCircle { centre: arr(c), diameter: d }),
                shapes: b.shapes.iter().map(|sh| shape_report(f, sh)).collect(),
            },
        );
        for p in &b.points {
            let m = point_motion(f, p.local);
            points.insert(
                format!("{}.{}", b.name, p.name),
                PointReport { position: arr(m.position), velocity: arr(m.velocity), acceleration: arr(m.acceleration), speed: m.velocity.norm() },
            );
        }
        for (x, pa) in b.points.iter().enumerate() {
            for pb in &b.points[x + 1..] {
                let (r, v, an, at) = relative(f, pa.local, pb.local);
                relative_reports.push(RelativeReport {
                    body: b.name.clone(),
                    from: pa.name.clone(),
                    to: pb.name.clone(),
                    r: arr(r),
                    direction: r.y.atan2(r.x),
                    velocity: arr(v),
                    acceleration_normal: arr(an),
                    acceleration_tangential: arr(at),
                });
            }
        }
    }
    let ics = centres
        .iter()
        .map(|c| IcReport {
            bodies: [model.body(c.a).name.clone(), model.body(c.b).name.clone()],
            position: c.point.as_ref().and_then(ic::finite).map(arr),
            direction: c.point.as_ref().and_then(ic::direction).map(arr),
            source: c.source,
            check: c.check,
        })
        .collect();
    let mut warnings = Vec::new();
    if s.dof > 0 {
        warnings.push(format!(
            "{} degree(s) of freedom are not driven: velocities are the stated initial ones made consistent with the joints, and accelerations the smallest the joints allow (kinetics determines them)",
            s.dof
        ));
    }
    Report {
        t: s.t,
        dof: s.dof,
        title: model.title.clone(),
        structure: structure.clone(),
        bodies,
        points,
        ics,
        relative: relative_reports,
        joints: joint_reports(model, &frames),
        kinetics: None,
        warnings,
    }
}

/// True when any body has a mass (the scene is meant for kinetics).
pub fn has_masses(model: &Model) -> bool {
    model.bodies.iter().any(|b| b.mass.map(|m| m.mass > 0.0).unwrap_or(false))
}

/// The kinetics section at a state, with the given kinetics (masses and regimes).
pub fn kinetics(model: &Model, s: &State, kin: &mut crate::dynamics::Kinetics) -> Result<KineticsReport, crate::SolveError> {
    use crate::constraint::{ConstraintKind, ReactionFrame};
    use crate::dynamics::Regime;
    let sol = kin.solve_settled(&s.q, &s.qd, s.t)?;
    let frames = s.frames(model.bodies.len());
    let offsets = kin.offsets.clone();
    let mut reactions = Vec::new();
    let mut drivers = Vec::new();
    let mut contacts = Vec::new();
    let mut loads = Vec::new();
    for (id, _) in model.moving_bodies() {
        let m = kin.mass[id.0 - 1][0];
        if m > 0.0 {
            let f = &frames[id.0];
            loads.push(LoadReport {
                name: "gravity".into(),
                kind: "gravity",
                body: model.body(id).name.clone(),
                point: arr(f.r),
                force: arr(model.gravity * m),
                couple: 0.0,
            });
        }
    }
    for l in &model.loads {
        l.each_force(&frames, s.t, |body, rho, force, couple| {
            if body.col().is_some() {
                loads.push(LoadReport {
                    name: l.name.clone(),
                    kind: l.type_name(),
                    body: model.body(body).name.clone(),
                    point: arr(frames[body.0].r + rho),
                    force: arr(force),
                    couple,
                });
            }
        });
    }
    // The constraints of the kinetics' model: in a simulation, with the joints events have
    // added; those that do not hold now (not added yet, removed) have no reaction.
    let joints = kin.model();
    for (ci, c) in joints.constraints.iter().enumerate() {
        if !kin.active[ci] {
            continue;
        }
        let o = offsets[ci];
        let nr = c.kind.rows();
        let (a, b) = c.kind.bodies();
        if let ConstraintKind::Driver(d) = &c.kind {
            drivers.push(DriverReport { driver: c.name.clone(), effort: -sol.lambda[o], power: sol.constraint_power[ci] });
            let point = driver_point(model, &frames, &d.target);
            let row = &sol.rows[o];
            for (body, g) in [(row.a, row.ja), (row.b, row.jb)] {
                if body.col().is_some() {
                    let q = [-g[0] * sol.lambda[o], -g[1] * sol.lambda[o], -g[2] * sol.lambda[o]];
                    loads.push(wrench(model, &frames[body.0], body, &c.name, "driver", point, q));
                }
            }
            continue;
        }
        // Generalized reaction on body a: −Σ ja λ.
        let mut q = [0.0; 3];
        for r in o..o + nr {
            for (qd, ja) in q.iter_mut().zip(sol.rows[r].ja) {
                *qd -= ja * sol.lambda[r];
            }
        }
        let fa = &frames[a.0];
        let Some(ReactionFrame { point, n, t }) = c.kind.reaction_frame(&frames) else { continue };
        let mut force = Vec2::new(q[0], q[1]);
        let mut moment = q[2];
        let law = c.kind.contact_law();
        let geometry = c.kind.contact_geometry(&frames);
        if let (Some(law), Some(g), Regime::Sliding { sigma }) = (law, geometry, kin.regimes[ci]) {
            // Sliding friction acts at the contact point, outside the multipliers.
            let mu = law.friction.map(|f| f.mu_kinetic).unwrap_or(0.0);
            let friction = g.t * (sigma * mu * law.normal(&sol.lambda, o));
            force += friction;
            moment += crate::math::cross(point - fa.r, friction);
        }
        let couple = moment - crate::math::cross(point - fa.r, force);
        if let (Some(law), Some(g)) = (law.filter(|l| l.no_slip), geometry) {
            let normal = law.normal(&sol.lambda, o);
            let slip = g.slip(&frames);
            let regime = kin.regimes[ci];
            let (friction, needed, name) = match regime {
                Regime::Rolling => (law.friction_force(&sol.lambda, o), law.friction_force(&sol.lambda, o), "rolling"),
                Regime::Sliding { sigma } => {
                    let mu = law.friction.map(|f| f.mu_kinetic).unwrap_or(0.0);
                    // What rolling would need: solve again with the contact held.
                    let saved = kin.regimes[ci];
                    kin.set_regime(ci, Regime::Rolling, &s.q, s.t)?;
                    let stick = kin.solve(&s.q, &s.qd, s.t)?;
                    kin.set_regime(ci, saved, &s.q, s.t)?;
                    (sigma * mu * normal, law.friction_force(&stick.lambda, o), "sliding")
                }
            };
            contacts.push(ContactReport {
                joint: c.name.clone(),
                regime: name,
                normal,
                friction,
                friction_needed: needed,
                min_mu_static: (normal > 0.0).then(|| needed.abs() / normal),
                slip_velocity: slip,
                mu_static: law.friction.map(|f| f.mu_static),
                mu_kinetic: law.friction.map(|f| f.mu_kinetic),
            });
        }
        reactions.push(ReactionReport {
            joint: c.name.clone(),
            kind: c.kind.type_name(),
            bodies: [model.body(a).name.clone(), model.body(b).name.clone()],
            point: arr(point),
            force: arr(force),
            couple,
            n: n.map(arr),
            t: t.map(arr),
            normal: n.map(|n| n.dot(&force)),
            tangential: t.map(|t| t.dot(&force)),
        });
    }
    let m = &kin.mass;
    let energy = EnergyReport {
        kinetic: crate::dynamics::kinetic_energy(m, &s.qd),
        gravity: crate::dynamics::gravity_potential(m, model.gravity, &s.q),
        elastic: model.loads.iter().map(|l| l.potential(&frames)).sum(),
    };
    let p = crate::dynamics::linear_momentum(m, &s.qd);
    let mut hg = IndexMap::new();
    let mut mass = IndexMap::new();
    for (id, b) in model.moving_bodies() {
        let mk = m[id.0 - 1];
        hg.insert(b.name.clone(), mk[2] * s.qd[3 * (id.0 - 1) + 2]);
        mass.insert(b.name.clone(), mass_report(model, &frames, id, mk[0], mk[2]));
    }
    Ok(KineticsReport {
        reactions,
        drivers,
        contacts,
        energy,
        linear_momentum: arr(p),
        angular_momentum_origin: crate::dynamics::angular_momentum(m, &s.q, &s.qd, Vec2::zeros()),
        angular_momentum_g: hg,
        gravity: arr(model.gravity),
        bodies: mass,
        indeterminate: sol.indeterminate.iter().map(|ci| joints.constraints[*ci].name.clone()).collect(),
        loads,
    })
}

/// The report's note on statically indeterminate reactions (`joints`, a
/// [`KineticsReport::indeterminate`]), or `None` when there are none.
pub fn indeterminate_note(joints: &[String]) -> Option<String> {
    (!joints.is_empty()).then(|| {
        format!(
            "the reactions of {} are statically indeterminate (redundant constraints): the motion, the driver efforts and the determinate reactions are unique; \
             for these joints only the part of their reactions outside the self-equilibrated forces the redundancy allows is determined, and the values given are the minimum-norm multipliers",
            joints.join(", ")
        )
    })
}

/// The report's note on a kinetics stage that failed while the kinematics solved.
pub fn kinetics_failed_note(e: &crate::SolveError) -> String {
    format!("the kinetics are not reported (positions, velocities and accelerations above are those of the kinematics): {e}")
}

/// Sets `r.kinetics` from a kinetics solve, with the note on indeterminate reactions, or
/// notes its failure: the kinematic report stands either way.
pub fn attach_kinetics(r: &mut Report, k: Result<KineticsReport, crate::SolveError>) {
    match k {
        Ok(k) => {
            r.warnings.extend(indeterminate_note(&k.indeterminate));
            r.kinetics = Some(k);
        }
        Err(e) => r.warnings.push(kinetics_failed_note(&e)),
    }
}

/// Mass properties of body `id` (mass `m`, I_G `ig`) in the pose `frames`: I about each
/// named point, and for each pin to the ground the pivot's I_O and centre of percussion.
fn mass_report(model: &Model, frames: &[Frame], id: BodyId, m: f64, ig: f64) -> MassReport {
    use crate::constraint::ConstraintKind;
    let f = &frames[id.0];
    let about = |p: Vec2| ig + m * (p - f.r).norm_squared();
    let inertia_about = if m > 0.0 { model.body(id).points.iter().map(|p| (p.name.clone(), about(f.pos(p.local)))).collect() } else { IndexMap::new() };
    let mut pivots = Vec::new();
    for c in &model.constraints {
        let ConstraintKind::Pin(p) = &c.kind else { continue };
        let end = match (p.a.body, p.b.body) {
            (a, b) if a == id && b.is_ground() => p.a,
            (a, b) if b == id && a.is_ground() => p.b,
            _ => continue,
        };
        let o = f.pos(end.local);
        let d = (f.r - o).norm();
        let io = about(o);
        let q = (m > 0.0 && d > 0.0).then(|| io / (m * d));
        pivots.push(PivotReport {
            joint: c.name.clone(),
            point: arr(o),
            distance: d,
            inertia: io,
            percussion_distance: q,
            percussion_point: q.map(|q| arr(o + (f.r - o) * (q / d))),
        });
    }
    MassReport { mass: m, inertia: ig, centre: arr(f.r), inertia_about, pivots }
}

/// Where a driver's effort is drawn: the driven point (point and slider drivers), the pin
/// joining a relative-angle driver's two bodies (else the first body's mass centre), or
/// the driven body's mass centre.
fn driver_point(model: &Model, frames: &[Frame], target: &crate::constraint::driver::DriverTarget) -> Vec2 {
    use crate::constraint::{driver::DriverTarget, ConstraintKind};
    match target {
        DriverTarget::BodyAngle(b) => frames[b.0].r,
        DriverTarget::RelativeAngle(a, b) => model
            .constraints
            .iter()
            .find_map(|c| match &c.kind {
                ConstraintKind::Pin(p) if (p.a.body, p.b.body) == (*a, *b) || (p.a.body, p.b.body) == (*b, *a) => Some(frames[p.a.body.0].pos(p.a.local)),
                _ => None,
            })
            .unwrap_or(frames[a.0].r),
        DriverTarget::SliderDistance { point, .. } | DriverTarget::PointCoordinate { point, .. } => frames[point.body.0].pos(point.local),
    }
}

/// The generalized force `q` = [F_x, F_y, M about the origin of `frame`] on `body` as a
/// force at `point` with a couple.
fn wrench(model: &Model, frame: &Frame, body: BodyId, name: &str, kind: &'static str, point: Vec2, q: [f64; 3]) -> LoadReport {
    let force = Vec2::new(q[0], q[1]);
    LoadReport {
        name: name.into(),
        kind,
        body: model.body(body).name.clone(),
        point: arr(point),
        force: arr(force),
        couple: q[2] - crate::math::cross(point - frame.r, force),
    }
}
