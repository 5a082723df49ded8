//! The scene file, as written: serde types that mirror the JSON one to one.
//! [`crate::scene`] validates a [`SceneSpec`] and turns it into a [`crate::Model`].
//!
//! Points and lines are given in **world coordinates of the pose the scene is drawn in**
//! (the "instant shown" of a textbook figure); the loader turns them into body coordinates.
//! Lengths are in `units.length`, angles in `units.angle`; everything the solvers and
//! reports see is SI.

use crate::constraint::MotionLaw;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The value of `format` every scene carries.
pub const FORMAT: &str = "rbkin-scene";
/// The current scene format version.
pub const VERSION: u32 = 1;

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Always `"rbkin-scene"`.
    #[schemars(extend("const" = "rbkin-scene"))]
    pub format: String,
    /// Format version; this build reads version 1.
    #[schemars(extend("const" = 1))]
    pub version: u32,
    /// Title shown above the widget.
    #[serde(default)]
    pub title: String,
    /// Free text for authors and readers.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Units the file's numbers are written in (reports are always SI).
    #[serde(default)]
    pub units: Units,
    /// Gravity vector (length unit / s²); default (0, −9.81 m/s²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f64; 2]>,
    /// The fixed frame: its named points and lines.
    #[serde(default)]
    pub ground: GroundSpec,
    /// The moving bodies.
    pub bodies: Vec<BodySpec>,
    /// Joints between bodies (and the ground).
    #[serde(default)]
    pub joints: Vec<JointSpec>,
    /// Prescribed motions.
    #[serde(default)]
    pub drivers: Vec<DriverSpec>,
    /// Forces, couples, springs and dampers (kinetics).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadSpec>,
    /// Named conditions located in time, and what happens then.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<EventSpec>,
    /// Settings of `rbkin simulate` (all optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<SimulationSpec>,
    /// Time span to study, s (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// What to do when the drawn pose does not satisfy the joints: `adjust` (the default)
    /// assembles the nearest pose that does and warns, listing every point it moved and
    /// every joint that did not hold as drawn; `strict` makes that an error.
    #[serde(default, skip_serializing_if = "is_default")]
    pub assembly: Assembly,
    /// What to do when the bodies' stated initial velocities (`velocity`, `omega`) do not
    /// fit the joints and drivers of a scene that is simulated: `project` (the default)
    /// changes them as an ideal impulse of the joints would (the projection in the metric
    /// of the masses, which keeps the momenta the joints do not resist) and warns with each
    /// changed body's values before and after; `strict` makes that an error.
    #[serde(default, skip_serializing_if = "is_default")]
    pub initial_velocity: InitialVelocity,
}

/// How the loader treats stated initial velocities that the joints do not allow.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum InitialVelocity {
    /// Project them as an ideal impulse would and warn.
    #[default]
    Project,
    /// Refuse stated velocities that need changing.
    Strict,
}

/// How the loader treats a drawn pose the joints do not satisfy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Assembly {
    /// Assemble the nearest consistent pose and warn.
    #[default]
    Adjust,
    /// Refuse a drawn pose that needs adjusting.
    Strict,
}

/// Units of the numbers in the file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// Length unit.
    #[serde(default)]
    pub length: LengthUnit,
    /// Angle unit (angles, angular rates and accelerations, phases).
    #[serde(default)]
    pub angle: AngleUnit,
}

/// A length unit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum LengthUnit {
    /// Metres.
    #[default]
    M,
    /// Centimetres.
    Cm,
    /// Millimetres.
    Mm,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn to_si(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 0.01,
            LengthUnit::Mm => 0.001,
        }
    }
}

/// An angle unit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    /// Radians.
    #[default]
    Rad,
    /// Degrees.
    Deg,
}

impl AngleUnit {
    /// Radians per unit.
    pub fn to_si(self) -> f64 {
        match self {
            AngleUnit::Rad => 1.0,
            AngleUnit::Deg => std::f64::consts::PI / 180.0,
        }
    }
}

/// The ground's named geometry.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    /// Named fixed points: world coordinates, or a dimension from another point.
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, PointDef>")]
    pub points: BTreeMap<String, [f64; 2]>,
    /// Named fixed lines (guides, floors, walls, cords).
    #[serde(default)]
    pub lines: BTreeMap<String, LineSpec>,
}

/// A point given by name (of the same body) or by coordinates.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum PointSpec {
    /// A named point of the same body.
    Name(String),
    /// World coordinates.
    At([f64; 2]),
}

/// Read by hand rather than by serde's untagged derive, which copies the value into its
/// private buffer first and then reports only "did not match any variant" (see
/// [`crate::tagged`]): a string is a name, anything else must be an [x, y] pair.
impl<'de> Deserialize<'de> for PointSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::String(s) => Ok(PointSpec::Name(s)),
            v @ serde_json::Value::Array(_) => crate::tagged::read::<[f64; 2], D::Error>(&v).map(PointSpec::At),
            v => Err(D::Error::invalid_type(crate::tagged::unexpected(&v), &"a point name or [x, y]")),
        }
    }
}

/// A named point as a scene file may write it (the schema's description; the loader
/// turns dimensions into coordinates before it reads the file into these types).
#[derive(Clone, Debug, PartialEq, JsonSchema)]
#[serde(untagged)]
pub enum PointDef {
    /// World coordinates [x, y] as drawn.
    At([f64; 2]),
    /// At a distance and a world direction from another point.
    Dimension(DimensionSpec),
}

/// A point placed by a dimension: `length` from the point `from` along the world direction
/// `angle` (counter-clockwise from +x), as drawn. `from` is a point of the same body (of
/// the ground, for a ground point) or `"body.point"` of any body, itself given either way.
/// A typed length stays exact; whole multiples of 90° in degrees are exact.
#[derive(Clone, Debug, PartialEq, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DimensionSpec {
    /// The point it is measured from: a name of the same body, or `"body.point"`.
    pub from: String,
    /// Distance from `from` (length unit, ≥ 0).
    pub length: f64,
    /// World direction from `from` (angle unit, counter-clockwise from +x).
    pub angle: f64,
}

/// A line through a point along a direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LineSpec {
    /// A point of the line.
    pub through: PointSpec,
    /// Its direction (need not be unit length). For a rolling contact the wheel may be on
    /// either side.
    pub direction: [f64; 2],
}

/// A moving body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Unique name; no dots.
    pub name: String,
    /// World position of the body frame's origin, which is the mass centre G when `mass` is
    /// given. Default: the mean of the body's points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 2]>,
    /// Angle of the body frame in the drawn pose (default 0).
    #[serde(default)]
    pub angle: f64,
    /// Named points: world coordinates as drawn, or a dimension from another point.
    #[serde(default)]
    #[schemars(with = "BTreeMap<String, PointDef>")]
    pub points: BTreeMap<String, [f64; 2]>,
    /// Named lines fixed in the body (slots, plunger faces).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub lines: BTreeMap<String, LineSpec>,
    /// What to draw; default a bar through all the points.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shapes: Vec<ShapeSpec>,
    /// Mass, kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Centroidal moment of inertia, kg·(length unit)².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// Centroidal radius of gyration (length unit), instead of `inertia`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyration: Option<f64>,
    /// Mass properties from shapes (rod, plate, disk, …, composite) instead of
    /// `mass` and `inertia`; the body's frame origin is then the computed mass centre
    /// unless `position` is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_properties: Option<crate::massprops::MassSpec>,
    /// Initial velocity of the frame origin (length unit / s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 2]>,
    /// Initial angular velocity (angle unit / s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega: Option<f64>,
}

tagged_enum! {
/// A drawable shape.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum ShapeSpec {
    /// A bar through points, in order (a bent bar for three or more).
    Bar {
        /// At least two points.
        points: Vec<PointSpec>,
    },
    /// A filled disk.
    Disk {
        /// Centre.
        center: PointSpec,
        /// Radius.
        radius: f64,
    },
    /// A wheel: rim and spokes.
    Wheel {
        /// Centre.
        center: PointSpec,
        /// Radius.
        radius: f64,
        /// Number of spokes (default 6).
        #[serde(default = "default_spokes")]
        spokes: u32,
    },
    /// A flat plate (polygon).
    Plate {
        /// At least three vertices.
        vertices: Vec<PointSpec>,
    },
    /// A slider block.
    Block {
        /// Centre.
        center: PointSpec,
        /// Width along the body's x axis (as drawn, turned by `angle`).
        width: f64,
        /// Height.
        height: f64,
        /// Turn of the block in the drawn pose (angle unit).
        #[serde(default)]
        angle: f64,
    },
}
}

fn default_spokes() -> u32 {
    6
}

/// A circle on a body: its centre (a `"body.point"`) and its radius.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// `"body.point"` of the centre.
    pub center: String,
    /// Radius (> 0).
    pub radius: f64,
}

tagged_enum! {
/// A joint.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum JointSpec {
    /// Revolute joint: `a` and `b` (`"body.point"`) coincide.
    Pin {
        /// Name (default: the point name of `a`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// First point.
        a: String,
        /// Second point.
        b: String,
    },
    /// Prismatic joint: `point` slides on `line` without turning relative to it.
    Slider {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// `"body.point"` on the sliding body.
        point: String,
        /// `"body.line"` of the guide.
        line: String,
    },
    /// Point on a line, rotation free.
    PinInSlot {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// `"body.point"`.
        point: String,
        /// `"body.line"`.
        line: String,
        /// A contact that can only push (a floor, a wall): in a simulation the point leaves
        /// the line when the normal force would pull, and strikes it again with `restitution`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        unilateral: Option<ContactSpec>,
    },
    /// Rolling without slip of `wheel` on a `line` or on a `circle`.
    Rolling {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// The rolling circle.
        wheel: CircleSpec,
        /// `"body.line"` it rolls on (give this or `circle`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        line: Option<String>,
        /// Circle it rolls on (give this or `line`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        circle: Option<CircleSpec>,
        /// With `circle`: the wheel rolls inside it.
        #[serde(default)]
        inside: bool,
        /// Coulomb friction at the contact (kinetics), on a line or on (or inside) a
        /// circle: the wheel rolls while the friction it needs stays within μs N, and
        /// slides with μk N otherwise. Without it the contact never slips.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        friction: Option<FrictionSpec>,
        /// A contact that can only push (simulation), on a line or on (or inside) a circle:
        /// the wheel leaves the surface when the normal force would pull, and strikes it
        /// again with `restitution`. A wheel drawn clear of the surface starts open.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        unilateral: Option<ContactSpec>,
    },
    /// A cord wound on a drum and leaving it tangentially along a fixed world direction
    /// to a point of another body (pulleys, hanging collars): the cord's length is fixed.
    Cord {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// The drum: centre `"body.point"` and radius.
        drum: CircleSpec,
        /// `"body.point"` the cord is tied to.
        end: String,
        /// World direction from the drum to the end (e.g. [0, -1] for a hanging cord).
        direction: [f64; 2],
    },
    /// No-slip contact of two circles whose centres other joints hold (gears).
    Gear {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// First circle.
        a: CircleSpec,
        /// Second circle.
        b: CircleSpec,
        /// `a` meshes inside `b` (a ring gear).
        #[serde(default)]
        internal: bool,
    },
    /// Rigid joint at a point.
    Weld {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// First point.
        a: String,
        /// Second point.
        b: String,
    },
}
}

/// A one-sided contact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Coefficient of restitution when the contact closes again (default 0: it stays).
    #[serde(default)]
    pub restitution: f64,
}

/// Coulomb friction coefficients.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    /// Static coefficient μs.
    #[serde(rename = "static")]
    pub mu_static: f64,
    /// Kinetic coefficient μk.
    #[serde(rename = "kinetic")]
    pub mu_kinetic: f64,
}

/// A prescribed motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Name (default `driver<k>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// What is prescribed.
    pub target: TargetSpec,
    /// How it moves in time (values in the scene's units).
    pub law: MotionLaw,
    /// The unit of the law's `rate` (and of its `accel`, per second), when it is not the
    /// scene's unit per second: `rad/s`, `deg/s`, `rev/s`, `rpm` for an angle; `m/s`, `cm/s`,
    /// `mm/s` for a length. `rbkin check` echoes every driver's law in SI.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_unit: Option<RateUnit>,
}

/// A unit of rate for a driver's law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub enum RateUnit {
    /// Radians per second.
    #[serde(rename = "rad/s")]
    RadPerS,
    /// Degrees per second.
    #[serde(rename = "deg/s")]
    DegPerS,
    /// Revolutions per second.
    #[serde(rename = "rev/s")]
    RevPerS,
    /// Revolutions per minute.
    #[serde(rename = "rpm")]
    Rpm,
    /// Metres per second.
    #[serde(rename = "m/s")]
    MPerS,
    /// Centimetres per second.
    #[serde(rename = "cm/s")]
    CmPerS,
    /// Millimetres per second.
    #[serde(rename = "mm/s")]
    MmPerS,
}

impl RateUnit {
    /// SI units (rad/s or m/s) per unit, and whether it is an angular rate.
    pub fn to_si(self) -> (f64, bool) {
        use std::f64::consts::PI;
        match self {
            RateUnit::RadPerS => (1.0, true),
            RateUnit::DegPerS => (PI / 180.0, true),
            RateUnit::RevPerS => (2.0 * PI, true),
            RateUnit::Rpm => (2.0 * PI / 60.0, true),
            RateUnit::MPerS => (1.0, false),
            RateUnit::CmPerS => (0.01, false),
            RateUnit::MmPerS => (0.001, false),
        }
    }
}

tagged_enum! {
/// A coordinate a driver prescribes.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum TargetSpec {
    /// The angle of a body.
    Angle {
        /// Body name.
        body: String,
    },
    /// The relative angle at a joint (first body minus second).
    RelativeAngle {
        /// Joint name.
        joint: String,
    },
    /// The travel of a slider (or pin-in-slot) along its line.
    SliderDistance {
        /// Joint name.
        joint: String,
    },
    /// A world coordinate of a point.
    Point {
        /// `"body.point"`.
        point: String,
        /// `"x"` or `"y"` (give this or `direction`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        axis: Option<Axis>,
        /// A world direction (give this or `axis`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        direction: Option<[f64; 2]>,
    },
}
}

/// A world axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
}

/// A named condition: a time at which `quantity` crosses `equals` in `direction` (the first
/// after t = 0, or the `occurrence`-th after `after`). A quantity that starts exactly at its
/// value has not crossed at t = 0: its first crossing is its first return to the value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    /// Unique name.
    pub name: String,
    /// The measured quantity.
    pub quantity: QuantitySpec,
    /// The value it must reach (scene units).
    #[serde(default)]
    pub equals: f64,
    /// Which crossings count (default: either way).
    #[serde(default, skip_serializing_if = "is_default")]
    pub direction: Crossing,
    /// Which of the counted crossings is the event (default 1, the first): `rbkin analyze
    /// --event` reports the n-th, and in a simulation the event acts at its n-th crossing
    /// and at every one after it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub occurrence: Option<u32>,
    /// Crossings at or before this time (s) do not count (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<f64>,
    /// What happens when it does (simulation; default: nothing but a record). The
    /// kinematic `rbkin analyze --event` only locates it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub actions: Vec<ActionSpec>,
}

fn is_default<T: Default + PartialEq>(t: &T) -> bool {
    *t == T::default()
}

/// Direction of a crossing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Crossing {
    /// Either way.
    #[default]
    Any,
    /// From below to above.
    Rising,
    /// From above to below.
    Falling,
}

tagged_enum! {
/// What an event does to a simulation.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum ActionSpec {
    /// End the simulation here.
    Stop,
    /// Change a body's mass (and inertia); velocities are kept (Ex. 9.2, 10.2: a collar
    /// removed without an impulse).
    SetMass {
        /// Body name.
        body: String,
        /// New mass, kg (0 removes the body's inertia from the system).
        mass: f64,
        /// New centroidal inertia (default: scaled with the mass).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        inertia: Option<f64>,
    },
    /// An impact of a body point on a fixed surface with normal `normal` (pointing from
    /// the surface into the body's side), with coefficient of restitution `restitution`
    /// (Poisson's: the restitution impulse is e times the compression impulse; for a
    /// single frictionless contact the point's normal velocity becomes −e times its value):
    /// every joint holds, every closed one-sided contact takes part (it only pushes, and
    /// opens where it would pull), and the impulse of each joint is reported.
    Impact {
        /// `"body.point"` that strikes.
        point: String,
        /// Surface normal (world).
        normal: [f64; 2],
        /// Coefficient of restitution e (0 … 1).
        restitution: f64,
        /// The body whose surface is struck (default: the ground); the normal is taken as
        /// given, in world axes, at the instant of the impact.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        surface: Option<String>,
        /// Friction during the impulse (default: none): Coulomb coefficients, or `"rough"`
        /// (the point cannot slip on the surface while it is in contact). Slip is measured
        /// along the surface's tangent, the normal turned 90° clockwise.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        friction: Option<ImpactFrictionSpec>,
    },
    /// Switch a joint on, placed where the bodies are at this instant: a pin joins `a` to
    /// the material point of `b`'s body that is where `a` is now, a weld also keeps the
    /// bodies' angle of now, and every other kind re-zeroes its equations at this pose (a
    /// slider's line through the point as it is, a rolling contact's phase). The joint
    /// closes plastically: the velocities jump by the impulse the new joint (with every
    /// joint that holds, and every closed one-sided contact, which may open) needs to stop
    /// its relative motion (an impact on the joint's rows, in the mass metric), and its
    /// impulse is recorded. `joint` is a full joint (declared here; it takes no part in
    /// anything before this event) or the name of a joint of `joints` or of an earlier
    /// `add_joint` that a `remove_joint` switched off.
    AddJoint {
        /// The joint: `{"type": "pin", …}` as in `joints`, or a joint's name.
        joint: JointRefSpec,
    },
    /// Switch a joint off (no impulse): from now on it holds nothing until an `add_joint`
    /// names it again.
    RemoveJoint {
        /// Joint name.
        joint: String,
    },
    /// Set a body's velocity: the velocity of its frame origin (its mass centre where it has
    /// a mass) and/or its angular velocity; what is not given keeps its value. The new
    /// velocities are then made to fit the joints as an ideal impulse of the joints would
    /// (the projection in the metric of the masses, as the initial velocities are), and
    /// the joints' impulses are recorded.
    SetVelocity {
        /// Body name.
        body: String,
        /// Velocity of the frame origin (length unit / s).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        velocity: Option<[f64; 2]>,
        /// Angular velocity (angle unit / s).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        omega: Option<f64>,
    },
}

}

/// The joint of an `add_joint` action: a joint written in full, or a joint's name.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum JointRefSpec {
    /// The name of a joint of `joints` (or of an earlier `add_joint`).
    Name(String),
    /// A joint declared here, as in `joints`.
    Joint(Box<JointSpec>),
}

/// Read by hand (see [`PointSpec`]): a string is a name, anything else must be a joint.
impl<'de> Deserialize<'de> for JointRefSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::String(s) => Ok(JointRefSpec::Name(s)),
            v => crate::tagged::read::<JointSpec, D::Error>(&v).map(|j| JointRefSpec::Joint(Box::new(j))),
        }
    }
}

/// Friction at an impact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum ImpactFrictionSpec {
    /// Coulomb's law with static and kinetic coefficients.
    Coulomb(FrictionSpec),
    /// No slip at all.
    Rough(RoughSpec),
}

/// The perfectly rough limit of friction (μ → ∞).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RoughSpec {
    /// `"rough"`.
    Rough,
}

/// Settings of a simulation run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// End time, s (default: the scene's `duration`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until: Option<f64>,
    /// Output step, s (default 1/240 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// The run's work budget: the most integration substeps per simulated second (default
    /// 50000, enough for natural frequencies up to about 1000 rad/s). A run that needs more
    /// ends with an error that says so instead of running on; raise it for a motion that
    /// truly is that fast.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_substeps_per_second: Option<f64>,
}

tagged_enum! {
/// A load: gravity acts on every body with a mass; these add to it.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum LoadSpec {
    /// A force (N). Applied at a body point (`at`), or at a place given by `offset` from
    /// a body's mass centre in world axes that moves with the centre but does not turn
    /// (a cord leaving a drum). Its direction is fixed in the world, or turns with the
    /// body when `body_fixed`.
    Force {
        /// Name in the work ledger.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// `"body.point"` where it acts (or give `body` and `offset`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<String>,
        /// Body it acts on, with `offset`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        body: Option<String>,
        /// Offset from the mass centre, world axes (length unit).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        offset: Option<[f64; 2]>,
        /// Force vector, N (world axes, or body axes of the drawn pose when `body_fixed`).
        vector: [f64; 2],
        /// Direction turns with the body.
        #[serde(default)]
        body_fixed: bool,
        /// Time factor f(t) multiplying the vector (default 1).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        scale: Option<MotionLaw>,
    },
    /// A couple (N·m, counter-clockwise positive).
    Couple {
        /// Name in the work ledger.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Body.
        body: String,
        /// Moment, N·m.
        moment: f64,
        /// Time factor (default 1).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        scale: Option<MotionLaw>,
    },
    /// A linear spring between two points, tension k (L − L0).
    Spring {
        /// Name in the energy ledger.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// `"body.point"`.
        a: String,
        /// `"body.point"`.
        b: String,
        /// Stiffness, N/(length unit).
        stiffness: f64,
        /// Free length (default: as drawn).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        free_length: Option<f64>,
    },
    /// A torsional spring between two bodies (or a body and the ground), couple
    /// −k (φa − φb − θ0) on a.
    TorsionSpring {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Body a.
        a: String,
        /// Body b (default ground).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        b: Option<String>,
        /// Stiffness, N·m/rad (per angle unit).
        stiffness: f64,
        /// Free relative angle (default: as drawn).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        free_angle: Option<f64>,
    },
    /// A linear damper between two points: tension c dL/dt.
    Damper {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// `"body.point"`.
        a: String,
        /// `"body.point"`.
        b: String,
        /// Coefficient, N·s/(length unit).
        coefficient: f64,
    },
    /// A rotational damper: couple −c (ωa − ωb) on a.
    RotaryDamper {
        /// Name.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Body a.
        a: String,
        /// Body b (default ground).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        b: Option<String>,
        /// Coefficient, N·m·s/rad.
        coefficient: f64,
    },
}
}

tagged_enum! {
/// Something measurable on the mechanism at an instant.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub enum QuantitySpec {
    /// Time itself.
    Time,
    /// A body's angle.
    Angle {
        /// Body name.
        body: String,
    },
    /// A body's angular velocity.
    Omega {
        /// Body name.
        body: String,
    },
    /// A body's angular acceleration.
    Alpha {
        /// Body name.
        body: String,
    },
    /// A component of a point's acceleration (world axes).
    Acceleration {
        /// `"body.point"`.
        point: String,
        /// Axis.
        axis: Axis,
    },
    /// Any number of the report, by its path (see `rbkin analyze --paths`): joint travel
    /// and rates, reaction components, contact forces, slip, energies, … `equals` is in SI
    /// units, as the report gives it.
    Report {
        /// Path, e.g. `joints/B/travel`, `kinetics/reactions/A/force/y`,
        /// `kinetics/energy/kinetic`.
        path: String,
    },
    /// A point's world coordinate.
    Position {
        /// `"body.point"`.
        point: String,
        /// Axis.
        axis: Axis,
    },
    /// A component of a point's velocity, optionally relative to another point's.
    Velocity {
        /// `"body.point"`.
        point: String,
        /// Axis.
        axis: Axis,
        /// `"body.point"` whose velocity is subtracted.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        relative_to: Option<String>,
    },
    /// A component of the velocity of the material point of `body` that is, at that
    /// instant, where point `at` is (usually a ground point): the velocity field of the
    /// body at a fixed place, e.g. the rim speed of a disk where it faces another.
    /// `minus` subtracts the same for another body.
    VelocityAt {
        /// Body name.
        body: String,
        /// `"body.point"` giving the place.
        at: String,
        /// Axis.
        axis: Axis,
        /// Another body's velocity field at another place, subtracted.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        minus: Option<BodyAtSpec>,
    },
    /// The distance between two points.
    Distance {
        /// `"body.point"`.
        a: String,
        /// `"body.point"`.
        b: String,
    },
}
}

/// A body's velocity field at the place of a point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyAtSpec {
    /// Body name.
    pub body: String,
    /// `"body.point"` giving the place.
    pub at: String,
}
