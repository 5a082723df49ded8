//! Full-cycle analysis of a driven mechanism (`rbkin cycle`, the browser's `cycle()`).
//!
//! A fully driven scene (no degree of freedom left after its drivers) whose input repeats:
//! a crank turned at a constant rate (one revolution, period 2π/|ω|), a harmonic law
//! (period 2π/ω), or any law over a period the caller states. The cycle is followed with
//! the kinematic solver from the drawn pose, state to state along the drawn assembly branch
//! ([`Kinematics::advance`]), at N instants equally spaced in time.
//!
//! Every extreme is a root of a rate, never a sample: the samples only bracket it (a sign
//! change of ω for a body angle, of α for ω, of v_x for x, …), and Brent's method in time
//! (inverse quadratic interpolation safeguarded by bisection), each trial instant solved by
//! the kinematic solver, closes the bracket to 1e-11 of the period. The rate of α (the jerk)
//! is the one rate the solves do not give: it is the derivative of q̈ = Φq⁻¹ γ(q, q̇, t)
//! along the motion (q̇, q̈, 1), taken by a fourth-order central difference of that map (no
//! Newton solve, only Φq and γ at nearby arguments), and α's extremes are bracketed by the
//! sampled α values themselves.
//!
//! On top of the extremes: the limit (dead-centre) positions of each output (a body pinned
//! to the ground, or a point sliding on a ground line) are its stationary points; an output
//! with exactly two of them has a quick-return time ratio. Two classical definitions are
//! tied to the topology they belong to: the transmission angle of a four-bar (ground and
//! three bodies pinned in a loop) and of a slider-crank, and Grashof's test of the
//! four-bar's link lengths. A position the input cannot pass (a toggle: the solve fails
//! within the cycle) ends the cycle there and is reported, not raised.
//!
//! Conventions: SI units, angles in radians counter-clockwise positive, body angles from
//! the drawn frame (as in the report). The *input* is the driven coordinate as the driver
//! measures it (the law's value f(t): a body angle, a relative angle, a slider's travel or a
//! point's coordinate).

use crate::constraint::{ConstraintKind, Driver, MotionLaw};
use crate::error::SolveError;
use crate::kinematics::{Kinematics, SolveOptions};
use crate::linalg::Factored;
use crate::math::{cross, perp, Vec2};
use crate::model::{BodyId, Frame, Model, PointRef, State};
use crate::Scene;
use indexmap::IndexMap;
use schemars::JsonSchema;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

// ------------------------------------------------------------------ the report

/// The full-cycle analysis of a driven scene: what `rbkin cycle --json` prints and the
/// browser's `cycle()` returns. SI units; angles in radians, counter-clockwise positive.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Cycle {
    /// Scene title.
    pub title: String,
    /// Name of the driver whose law is the input.
    pub driver: String,
    /// What the input is: `angle` (rad: a body angle or a relative angle) or `length` (m: a
    /// slider's travel or a point's coordinate).
    #[schemars(extend("enum" = ["angle", "length"]))]
    pub input_kind: &'static str,
    /// The driver's law: `rate`, `harmonic`, `constant`, `acceleration` or `polynomial`.
    #[schemars(extend("enum" = ["constant", "rate", "acceleration", "polynomial", "harmonic"]))]
    pub law: &'static str,
    /// The period of the input, s: 2π/|rate| for a crank at a constant rate, 2π/ω for a
    /// harmonic law, or the period the caller gave.
    pub period: f64,
    /// End of the span analysed, s: the period, or the instant of the toggle that stopped
    /// the cycle.
    pub t_end: f64,
    /// True when the whole period was followed (no toggle).
    pub complete: bool,
    /// True when the mechanism is back in its starting pose at the end of the period (body
    /// angles up to whole turns), so the motion repeats and t = 0 and t = period are one
    /// instant.
    pub periodic: bool,
    /// The input over the span analysed, in its unit (rad or m), with where it is least and
    /// greatest; the input at t = 0 is the drawn value.
    pub input: Extremes,
    /// Every moving body, in scene order.
    pub bodies: IndexMap<String, BodyCycle>,
    /// Every named point of a moving body, keyed `"body.point"`.
    pub points: IndexMap<String, PointCycle>,
    /// The outputs: every moving body other than the driven one that is pinned to the
    /// ground (a rotation) or slides on a ground line (a translation), in scene order.
    pub outputs: Vec<CycleOutput>,
    /// The transmission angle, for a four-bar or a slider-crank (`null` otherwise).
    pub transmission: Option<Transmission>,
    /// Link lengths, Grashof class and assembly branch, when the scene is a four-bar:
    /// ground and three moving bodies pinned in a loop, and no other joint (`null`
    /// otherwise).
    pub four_bar: Option<FourBar>,
    /// Crank, rod and offset, when the scene is a slider-crank (`null` otherwise).
    pub slider_crank: Option<SliderCrank>,
    /// The position the input could not be driven past, where the cycle stops (`null` when
    /// the whole period was followed).
    pub toggle: Option<Toggle>,
    /// The sampled motion, for plots.
    pub series: CycleSeries,
    /// Caveats (other drivers that move, a motion that does not repeat, …).
    pub warnings: Vec<String>,
}

/// Where a quantity takes an extreme value over the cycle.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Extreme {
    /// The value, in the quantity's unit (rad, rad/s, rad/s², m, m/s).
    pub value: f64,
    /// Time, s, in [0, t_end].
    pub t: f64,
    /// The input there (rad or m, as `input_kind`).
    pub input: f64,
    /// How it was found: `stationary` (a root of the quantity's rate, located by root
    /// finding), `end` (at an end of the span analysed, where the rate does not vanish:
    /// a body that keeps turning, a motion that does not repeat, a toggle), `crossing`
    /// (where the transmission angle passes 90°), `constant` (the quantity does not
    /// change; the value at t = 0) or `sample` (the best sample, where the samples were too
    /// few to bracket a root of the rate; a warning says so).
    #[schemars(extend("enum" = ["stationary", "end", "crossing", "constant", "sample"]))]
    pub at: &'static str,
}

/// The least and greatest values of a quantity over the cycle.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Extremes {
    /// Least value and where.
    pub min: Extreme,
    /// Greatest value and where.
    pub max: Extreme,
    /// max − min (the swing of an angle, the stroke of a travel).
    pub range: f64,
}

/// One body over the cycle.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct BodyCycle {
    /// φ, rad (from the drawn frame, not reduced to a turn: a crank ends 2π from where it
    /// started).
    pub angle: Extremes,
    /// ω, rad/s.
    pub omega: Extremes,
    /// α, rad/s².
    pub alpha: Extremes,
    /// φ(t_end) − φ(0), rad: 2π k for a body that makes k whole turns per cycle, 0 for one
    /// that swings.
    pub net_rotation: f64,
}

/// One point over the cycle.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct PointCycle {
    /// World x, m.
    pub x: Extremes,
    /// World y, m.
    pub y: Extremes,
}

/// An output: a body pinned to the ground, or a point sliding on a ground line.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct CycleOutput {
    /// The output body.
    pub body: String,
    /// The joint that holds it to the ground.
    pub joint: String,
    /// `rotation` (the body's angle φ, rad, about its ground pin) or `translation` (the
    /// travel s = u · (P − Q), m, of the joint's point P along the ground line through Q
    /// with unit direction u as the scene writes it).
    #[schemars(extend("enum" = ["rotation", "translation"]))]
    pub motion: &'static str,
    /// The output coordinate's extremes: its swing (rad) or stroke (m) is `range.range`.
    pub range: Extremes,
    /// True when the output body turns through whole turns over a periodic cycle (a crank,
    /// or a double-crank's follower): it has no limit positions.
    pub revolves: bool,
    /// The limit (dead-centre) positions, in time order: the instants where the output's
    /// ω (rotation) or speed along the line (translation) vanishes and changes sign.
    pub limit_positions: Vec<LimitPosition>,
    /// The quick-return time ratio, for an output with exactly two limit positions in a
    /// complete periodic cycle (`null` otherwise).
    pub time_ratio: Option<TimeRatio>,
}

/// A limit position of an output.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct LimitPosition {
    /// `min` or `max`: the output coordinate is least or greatest here.
    #[schemars(extend("enum" = ["min", "max"]))]
    pub kind: &'static str,
    /// The output coordinate, rad or m.
    pub value: f64,
    /// Time, s.
    pub t: f64,
    /// The input there.
    pub input: f64,
}

/// The quick-return ratio of an output with two limit positions.
///
/// Convention: the slower stroke is taken as the working (forward) stroke and the faster as
/// the return, so the ratio is at least 1. A stroke is named by what the output coordinate
/// does during it.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct TimeRatio {
    /// Time of the slower stroke over time of the faster, ≥ 1 (for a crank at a constant
    /// rate, also the ratio of the crank angles they take).
    pub ratio: f64,
    /// Time the output coordinate takes to go from its least to its greatest value, s.
    pub time_increasing: f64,
    /// Time it takes to come back, s (the two add up to the period).
    pub time_decreasing: f64,
    /// Which stroke is the slower, taken as the working stroke: `increasing` or
    /// `decreasing` (`increasing` when the two take equal times).
    #[schemars(extend("enum" = ["increasing", "decreasing"]))]
    pub working: &'static str,
}

/// The transmission angle μ over the cycle.
///
/// Four-bar: μ is the angle at the coupler–output pin C between the coupler (C → B) and
/// the output link (C → D), in [0, π]: cos μ = (b² + c² − BD²)/(2bc). Slider-crank: μ is the
/// angle between the connecting rod (from the slider pin B to the crank pin A) and the
/// normal n = k × u of the slider's line of motion (u its direction as the scene writes
/// it), in [0, π]. Either way μ = 90° transmits best and μ = 0° or 180° not at all.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Transmission {
    /// `four-bar` or `slider-crank`.
    #[schemars(extend("enum" = ["four-bar", "slider-crank"]))]
    pub mechanism: &'static str,
    /// μ itself, in [0, π], rad: its extremes are roots of its rate (ω_output − ω_coupler,
    /// or ω_rod).
    pub angle: Extremes,
    /// The textbook figure: μ folded into [0, π/2] (μ where μ ≤ 90°, 180° − μ beyond), so
    /// that its least value is the worst transmission of the cycle and 90° − that value the
    /// largest deviation from 90°. Its greatest value is 90° where μ passes through it
    /// (`crossing`).
    pub folded: Extremes,
}

/// A four-bar's links, Grashof class and branch.
///
/// The roles: the `input` is the driven link pinned to the ground at A (the first link
/// pinned to the ground when the driver moves another body), the `coupler` joins it at B to
/// the `output`, pinned to it at C and to the ground at D. Lengths: a = AB (input),
/// b = BC (coupler), c = CD (output), d = AD (ground).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct FourBar {
    /// The driven link (a).
    pub input: FourBarLink,
    /// The coupler (b).
    pub coupler: FourBarLink,
    /// The output link (c).
    pub output: FourBarLink,
    /// The ground link (d), between the two ground pivots.
    pub ground: FourBarLink,
    /// s + l: the shortest plus the longest length, m.
    pub s_plus_l: f64,
    /// p + q: the other two, m.
    pub p_plus_q: f64,
    /// Grashof's class: `crank-rocker` (s + l < p + q, the shortest link next to the
    /// ground, which is the crank), `double-crank` (the shortest is the ground),
    /// `double-rocker` (the shortest is the coupler), `change-point` (s + l = p + q, to
    /// 1e-9 relative), `triple-rocker` (s + l > p + q: no link turns fully).
    #[schemars(extend("enum" = ["crank-rocker", "double-crank", "double-rocker", "change-point", "triple-rocker"]))]
    pub class: &'static str,
    /// Which role is the shortest link: `input`, `coupler`, `output` or `ground`.
    #[schemars(extend("enum" = ["input", "coupler", "output", "ground"]))]
    pub shortest: &'static str,
    /// Grashof's prediction that the input can turn fully relative to the ground
    /// (s + l < p + q and the shortest link is the input or the ground).
    pub input_revolves: bool,
    /// The assembly branch of the drawn pose: `open` where (C − B) × (C − D) > 0, `crossed`
    /// where it is negative. This is the textbook (Norton's) convention for a four-bar
    /// drawn with A, D on a line, angles counter-clockwise: θ₄ − θ₃ in (0, π) is the open
    /// circuit. A mirror image of the figure is on the other branch.
    #[schemars(extend("enum" = ["open", "crossed"]))]
    pub branch: &'static str,
    /// (C − B) × (C − D) in the drawn pose, m²: the coupler–output cross product whose sign
    /// names the branch (it keeps its sign while the coupler and output do not fall in line).
    pub coupler_output_cross: f64,
}

/// A link of a four-bar.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct FourBarLink {
    /// The body (`ground` for the ground link).
    pub body: String,
    /// Distance between its two pins, m.
    pub length: f64,
}

/// A slider-crank: a crank pinned to the ground, a rod pinned to it, and the rod's other
/// pin moving on a ground line (through a slider block, or a pin in a slot).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct SliderCrank {
    /// The crank body.
    pub crank: String,
    /// The connecting rod.
    pub rod: String,
    /// The joint that guides the rod's end on the ground line.
    pub guide: String,
    /// Crank length r (crank pivot O to crank pin A), m.
    pub crank_length: f64,
    /// Rod length l (A to the slider pin B), m.
    pub rod_length: f64,
    /// Offset e: the distance of the crank pivot from B's line of motion, signed along
    /// n = k × u, m (0 for an in-line slider-crank).
    pub offset: f64,
}

/// The position where the input could not be driven further.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Toggle {
    /// The instant of the toggle, s: the last instant solved, moved on by the square-root
    /// law of a fold (t* ≈ t + ω/(2α) of the fastest-turning body) where that applies.
    pub t: f64,
    /// The input there.
    pub input: f64,
    /// The last instant the solver reached, s.
    pub reached_t: f64,
    /// The input at that instant.
    pub reached_input: f64,
    /// What failed, in the solver's words.
    pub cause: String,
}

/// The sampled motion: equally spaced instants from 0 to the period, both ends included; a
/// cycle stopped by a toggle ends at the last instant solved.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct CycleSeries {
    /// Time, s.
    pub t: Vec<f64>,
    /// The input (rad or m).
    pub input: Vec<f64>,
    /// Per moving body.
    pub bodies: IndexMap<String, BodySeries>,
    /// Per named point of a moving body, `"body.point"`.
    pub points: IndexMap<String, PointSeries>,
    /// Each output's value, in the order of `outputs`: its angle (rad) for a rotating
    /// output, its travel along the guide (m) for a sliding one, as in `outputs[].range`.
    pub outputs: Vec<Vec<f64>>,
    /// The transmission angle μ (rad, in [0, π], as in `transmission.angle`), where the
    /// mechanism has one.
    pub transmission: Option<Vec<f64>>,
}

/// A body's samples.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct BodySeries {
    /// φ, rad.
    pub angle: Vec<f64>,
    /// ω, rad/s.
    pub omega: Vec<f64>,
    /// α, rad/s².
    pub alpha: Vec<f64>,
    /// The instantaneous centre relative to the ground, world, m: the fixed centrode
    /// (`null` where the body translates or rests).
    pub centre: Vec<Option<[f64; 2]>>,
    /// The same centre in the body's own frame (its coordinates as drawn, relative to the
    /// frame origin): the moving centrode, which rolls on the fixed one.
    pub centre_local: Vec<Option<[f64; 2]>>,
}

/// A point's samples.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct PointSeries {
    /// x, m.
    pub x: Vec<f64>,
    /// y, m.
    pub y: Vec<f64>,
    /// v_x, m/s.
    pub vx: Vec<f64>,
    /// v_y, m/s.
    pub vy: Vec<f64>,
}

// ------------------------------------------------------------------ options and errors

/// What to analyse.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleOptions {
    /// The driver whose law is the input (needed when the scene has several).
    pub driver: Option<String>,
    /// Samples of the series, both ends included (2 … 100000; default 361).
    pub samples: usize,
    /// The period, s, for a law that is not periodic by itself (or to override it).
    pub period: Option<f64>,
}

impl Default for CycleOptions {
    fn default() -> Self {
        CycleOptions { driver: None, samples: 361, period: None }
    }
}

/// Why a cycle could not be analysed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CycleError {
    /// The scene or the options do not describe a periodic driven motion.
    #[error("{0}")]
    Input(String),
    /// A solve failed where the cycle cannot do without it.
    #[error("{stage}: {error}")]
    Solve {
        /// What was being done.
        stage: String,
        /// The solver's error.
        error: SolveError,
    },
}

fn input_err<T>(msg: impl Into<String>) -> Result<T, CycleError> {
    Err(CycleError::Input(msg.into()))
}

fn stage(what: impl Into<String>) -> impl FnOnce(SolveError) -> CycleError {
    let stage = what.into();
    move |error| CycleError::Solve { stage, error }
}

const MAX_SAMPLES: usize = 100_000;
/// Root brackets are closed to this fraction of the period.
const XTOL: f64 = 1e-11;

impl Scene {
    /// The full-cycle analysis of a fully driven scene (see [`crate::cycle`]).
    pub fn cycle(&self, opts: &CycleOptions) -> Result<Cycle, CycleError> {
        cycle(self, opts)
    }
}

/// The JSON Schema of a cycle (`rbkin cycle --json`, the browser's `cycle()`), generated
/// from [`Cycle`] as it is serialized.
pub fn schema() -> serde_json::Value {
    let s = schemars::generate::SchemaSettings::default().for_serialize().into_generator().into_root_schema_for::<Cycle>();
    serde_json::to_value(&s).unwrap_or(serde_json::Value::Null)
}

// ------------------------------------------------------------------ the input

fn law_name(l: &MotionLaw) -> &'static str {
    match l {
        MotionLaw::Constant { .. } => "constant",
        MotionLaw::Rate { .. } => "rate",
        MotionLaw::Acceleration { .. } => "acceleration",
        MotionLaw::Polynomial { .. } => "polynomial",
        MotionLaw::Harmonic { .. } => "harmonic",
    }
}

/// The period of a law by itself: one revolution of an angle at a constant rate, one
/// oscillation of a harmonic law.
fn natural_period(d: &Driver) -> Option<f64> {
    match d.law {
        MotionLaw::Rate { rate, .. } if d.target.is_angle() && rate != 0.0 => Some(TAU / rate.abs()),
        MotionLaw::Harmonic { amplitude, omega, .. } if amplitude != 0.0 && omega != 0.0 => Some(TAU / omega.abs()),
        _ => None,
    }
}

fn moves(l: &MotionLaw) -> bool {
    match l {
        MotionLaw::Constant { .. } => false,
        MotionLaw::Rate { rate, .. } => *rate != 0.0,
        MotionLaw::Acceleration { rate, accel, .. } => *rate != 0.0 || *accel != 0.0,
        MotionLaw::Polynomial { coefficients } => coefficients.iter().skip(1).any(|c| *c != 0.0),
        MotionLaw::Harmonic { amplitude, omega, .. } => *amplitude != 0.0 && *omega != 0.0,
    }
}

// ------------------------------------------------------------------ topology

struct Topology {
    outputs: Vec<OutputDef>,
    four_bar: Option<(FourBar, Chan)>,
    slider_crank: Option<(SliderCrank, Chan)>,
}

struct OutputDef {
    body: BodyId,
    joint: String,
    chan: Chan,
}

fn world(q: &[f64], p: PointRef) -> Vec2 {
    Frame::of(p.body, q, &[], &[]).pos(p.local)
}

/// The pins and the other joints of the model (drivers left out).
fn joints(model: &Model) -> (Vec<(&str, PointRef, PointRef)>, usize) {
    let mut pins = Vec::new();
    let mut others = 0;
    for c in &model.constraints {
        match &c.kind {
            ConstraintKind::Pin(p) => pins.push((c.name.as_str(), p.a, p.b)),
            ConstraintKind::Driver(_) => {}
            _ => others += 1,
        }
    }
    (pins, others)
}

/// The point of `pin` on body `b` (pins join two bodies), and the other end.
fn end_on(pin: &(&str, PointRef, PointRef), b: BodyId) -> Option<(PointRef, PointRef)> {
    if pin.1.body == b {
        Some((pin.1, pin.2))
    } else if pin.2.body == b {
        Some((pin.2, pin.1))
    } else {
        None
    }
}

fn topology(model: &Model, driven: &[BodyId]) -> Topology {
    let q = &model.q0;
    let mut outputs = Vec::new();
    for (id, _) in model.moving_bodies() {
        if driven.contains(&id) {
            continue;
        }
        let found = model.constraints.iter().find_map(|c| {
            let (a, b) = c.kind.bodies();
            if !(a == id && b.is_ground() || b == id && a.is_ground()) {
                return None;
            }
            match &c.kind {
                ConstraintKind::Pin(_) => Some((c.name.clone(), Chan::Angle(id))),
                ConstraintKind::Slider(s) => Some((c.name.clone(), travel(s.point, s.line.local, s.line.dir))),
                ConstraintKind::PinInSlot(s) => Some((c.name.clone(), travel(s.point, s.line.local, s.line.dir))),
                _ => None,
            }
        });
        if let Some((joint, chan)) = found {
            outputs.push(OutputDef { body: id, joint, chan });
        }
    }
    let (pins, others) = joints(model);
    let n = model.bodies.len() - 1;
    let ground_pins: Vec<_> = pins.iter().filter(|p| p.1.body.is_ground() || p.2.body.is_ground()).collect();
    let grounded = |p: &&(&str, PointRef, PointRef)| if p.1.body.is_ground() { (p.2, p.1) } else { (p.1, p.2) };
    let mut four_bar = None;
    let mut slider_crank = None;
    if n == 3 && others == 0 && pins.len() == 4 && ground_pins.len() == 2 {
        let (x_a, g_a) = grounded(&ground_pins[0]);
        let (z_d, g_d) = grounded(&ground_pins[1]);
        let (x, z) = (x_a.body, z_d.body);
        // The driven ground link is the input; the other is the output.
        let (x, z, x_a, g_a, z_d, g_d) = if driven.contains(&z) && !driven.contains(&x) { (z, x, z_d, g_d, x_a, g_a) } else { (x, z, x_a, g_a, z_d, g_d) };
        let y = (1..=3).map(BodyId).find(|b| *b != x && *b != z);
        let inner: Vec<_> = pins.iter().filter(|p| !p.1.body.is_ground() && !p.2.body.is_ground()).collect();
        if let (Some(y), true) = (y, x != z && inner.len() == 2) {
            let xy = inner.iter().find_map(|p| end_on(p, x).filter(|(_, o)| o.body == y));
            let yz = inner.iter().find_map(|p| end_on(p, z).filter(|(_, o)| o.body == y));
            if let (Some((x_b, y_b)), Some((z_c, y_c))) = (xy, yz) {
                let name = |b: BodyId| model.body(b).name.clone();
                let a = (x_b.local - x_a.local).norm();
                let b = (y_c.local - y_b.local).norm();
                let c = (z_d.local - z_c.local).norm();
                let d = (world(q, g_d) - world(q, g_a)).norm();
                let (pb, pc, pd) = (world(q, x_b), world(q, z_c), world(q, z_d));
                let cr = cross(pb - pc, pd - pc);
                let (class, shortest, s_l, p_q, revolves) = grashof(a, b, c, d);
                let fb = FourBar {
                    input: FourBarLink { body: name(x), length: a },
                    coupler: FourBarLink { body: name(y), length: b },
                    output: FourBarLink { body: name(z), length: c },
                    ground: FourBarLink { body: name(BodyId::GROUND), length: d },
                    s_plus_l: s_l,
                    p_plus_q: p_q,
                    class,
                    shortest,
                    input_revolves: revolves,
                    branch: if cr >= 0.0 { "open" } else { "crossed" },
                    coupler_output_cross: cr,
                };
                // μ at C: from the coupler's C → B to the output's C → D.
                let mu = Chan::Between { b1: y, v1: y_b.local - y_c.local, b2: z, v2: z_d.local - z_c.local };
                four_bar = Some((fb, mu));
            }
        }
    }
    // Slider-crank: crank pinned to the ground, rod pinned to the crank, the rod's other pin
    // on a ground line (a block on a slider, or a pin in a slot).
    let guide = model.constraints.iter().find_map(|c| match &c.kind {
        ConstraintKind::Slider(s) if s.line.body.is_ground() => Some((c.name.clone(), s.point, s.line)),
        ConstraintKind::PinInSlot(s) if s.line.body.is_ground() => Some((c.name.clone(), s.point, s.line)),
        _ => None,
    });
    if let (Some((gname, gpoint, line)), true, 1) = (guide, ground_pins.len() == 1, others) {
        let (crank_o, _) = grounded(&ground_pins[0]);
        let crank = crank_o.body;
        let is_block = matches!(model.constraints.iter().find(|c| c.name == gname).map(|c| &c.kind), Some(ConstraintKind::Slider(_)));
        let found = if is_block && n == 3 && pins.len() == 3 {
            // rod–crank and rod–block pins.
            let block = gpoint.body;
            pins.iter().find_map(|p| end_on(p, block).filter(|(_, o)| o.body != crank && !o.body.is_ground())).and_then(|(_, rod_b)| {
                pins.iter().find_map(|p| end_on(p, crank).filter(|(_, o)| o.body == rod_b.body)).map(|(crank_a, rod_a)| (crank_a, rod_a, rod_b))
            })
        } else if !is_block && n == 2 && pins.len() == 2 && gpoint.body != crank {
            pins.iter().find_map(|p| end_on(p, crank).filter(|(_, o)| o.body == gpoint.body)).map(|(crank_a, rod_a)| (crank_a, rod_a, gpoint))
        } else {
            None
        };
        if let Some((crank_a, rod_a, rod_b)) = found {
            let u = line.dir;
            let nrm = perp(u);
            let e = nrm.dot(&(world(q, crank_o) - world(q, rod_b)));
            let sc = SliderCrank {
                crank: model.body(crank).name.clone(),
                rod: model.body(rod_a.body).name.clone(),
                guide: gname,
                crank_length: (crank_a.local - crank_o.local).norm(),
                rod_length: (rod_a.local - rod_b.local).norm(),
                offset: e,
            };
            // μ: from the line's normal to the rod's B → A.
            let mu = Chan::Between { b1: BodyId::GROUND, v1: nrm, b2: rod_a.body, v2: rod_a.local - rod_b.local };
            slider_crank = Some((sc, mu));
        }
    }
    Topology { outputs, four_bar, slider_crank }
}

fn travel(point: PointRef, origin: Vec2, dir: Vec2) -> Chan {
    Chan::Travel { point, origin, dir }
}

/// Grashof's test: (class, shortest role, s + l, p + q, whether the input turns fully).
fn grashof(a: f64, b: f64, c: f64, d: f64) -> (&'static str, &'static str, f64, f64, bool) {
    let links = [(a, "input"), (b, "coupler"), (c, "output"), (d, "ground")];
    let mut sorted = links;
    sorted.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (s, l) = (sorted[0], sorted[3]);
    let s_l = s.0 + l.0;
    let p_q = sorted[1].0 + sorted[2].0;
    let tol = 1e-9 * (s_l + p_q);
    // With equal lengths (to the tolerance) the shortest is the first in role order.
    let shortest = links.iter().find(|x| x.0 <= s.0 + tol).map(|x| x.1).unwrap_or(s.1);
    let class = if (s_l - p_q).abs() <= tol {
        "change-point"
    } else if s_l > p_q {
        "triple-rocker"
    } else {
        match shortest {
            "ground" => "double-crank",
            "coupler" => "double-rocker",
            _ => "crank-rocker",
        }
    };
    let revolves = s_l < p_q - tol && (shortest == "input" || shortest == "ground");
    (class, shortest, s_l, p_q, revolves)
}

// ------------------------------------------------------------------ channels

/// A scalar of the motion with its rate.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Chan {
    /// The driver's f(t), rate f'(t).
    Input,
    /// φ, rate ω.
    Angle(BodyId),
    /// ω, rate α.
    Omega(BodyId),
    /// α, rate the jerk.
    Alpha(BodyId),
    /// x of a point, rate v_x.
    X(PointRef),
    /// y of a point, rate v_y.
    Y(PointRef),
    /// dir · (P − origin) for a ground line, rate dir · v_P.
    Travel { point: PointRef, origin: Vec2, dir: Vec2 },
    /// The angle in [0, π] between v1 (fixed in b1) and v2 (fixed in b2); rate ±(ω₂ − ω₁).
    Between { b1: BodyId, v1: Vec2, b2: BodyId, v2: Vec2 },
}

struct Ctx<'a> {
    model: &'a Model,
    law: &'a MotionLaw,
    kin: Kinematics<'a>,
    period: f64,
}

impl Ctx<'_> {
    fn input(&self, t: f64) -> f64 {
        self.law.eval(t)[0]
    }

    /// Value and rate of `c` at a state (the jerk is not among the rates: NaN for α).
    fn measure(&self, c: &Chan, s: &State) -> (f64, f64) {
        self.measure_in(c, s.t, &s.frames(self.model.bodies.len()))
    }

    /// [`Ctx::measure`] from the state's body frames at time `t`.
    fn measure_in(&self, c: &Chan, t: f64, frames: &[Frame]) -> (f64, f64) {
        let fr = |b: BodyId| frames[b.0];
        match *c {
            Chan::Input => {
                let [v, d, _] = self.law.eval(t);
                (v, d)
            }
            Chan::Angle(b) => {
                let f = fr(b);
                (f.phi, f.omega)
            }
            Chan::Omega(b) => {
                let f = fr(b);
                (f.omega, f.alpha)
            }
            Chan::Alpha(b) => (fr(b).alpha, f64::NAN),
            Chan::X(p) => {
                let f = fr(p.body);
                (f.pos(p.local).x, f.vel(p.local).x)
            }
            Chan::Y(p) => {
                let f = fr(p.body);
                (f.pos(p.local).y, f.vel(p.local).y)
            }
            Chan::Travel { point, origin, dir } => {
                let f = fr(point.body);
                (dir.dot(&(f.pos(point.local) - origin)), dir.dot(&f.vel(point.local)))
            }
            Chan::Between { b1, v1, b2, v2 } => {
                let (f1, f2) = (fr(b1), fr(b2));
                let (w1, w2) = (f1.rotate(v1), f2.rotate(v2));
                let sigma = cross(w1, w2).atan2(w1.dot(&w2));
                (sigma.abs(), if sigma >= 0.0 { 1.0 } else { -1.0 } * (f2.omega - f1.omega))
            }
        }
    }

    /// The rate of `c` at `s`, the jerk included.
    fn rate(&mut self, c: &Chan, s: &State) -> Result<f64, SolveError> {
        match *c {
            Chan::Alpha(b) => {
                let Some(col) = b.col() else { return Ok(0.0) };
                Ok(self.jerk(s)?[col + 2])
            }
            _ => Ok(self.measure(c, s).1),
        }
    }

    /// q̈ = Φq⁻¹ γ(q, q̇, t) at any argument (a minimum-norm solve; no Newton).
    fn accel_map(&mut self, q: &[f64], qd: &[f64], t: f64) -> Result<Vec<f64>, SolveError> {
        let n = q.len();
        let rows = self.kin.eval(q, qd, t)?;
        let f = Factored::new(rows, n);
        let rhs: Vec<f64> = rows.iter().map(|r| r.gamma).collect();
        Ok(f.solve(&rhs))
    }

    /// d q̈/dt at a solved state: the derivative of the map q̈(q, q̇, t) along (q̇, q̈, 1),
    /// by the fourth-order central difference
    /// (8 (F(h) − F(−h)) − (F(2h) − F(−2h))) / 12h with h a thousandth of the motion's time
    /// scale.
    fn jerk(&mut self, s: &State) -> Result<Vec<f64>, SolveError> {
        let wmax = s.qd.chunks(3).map(|c| c[2].abs()).fold(0.0, f64::max);
        let amax = s.qdd.chunks(3).map(|c| c[2].abs()).fold(0.0, f64::max);
        let rate = wmax.max(amax.sqrt()).max(1.0 / self.period);
        let h = 1e-3 / rate;
        let mut at = |k: f64| {
            let q: Vec<f64> = s.q.iter().zip(&s.qd).map(|(q, v)| q + k * h * v).collect();
            let qd: Vec<f64> = s.qd.iter().zip(&s.qdd).map(|(v, a)| v + k * h * a).collect();
            self.accel_map(&q, &qd, s.t + k * h)
        };
        let (p1, m1, p2, m2) = (at(1.0)?, at(-1.0)?, at(2.0)?, at(-2.0)?);
        Ok((0..s.q.len()).map(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h)).collect())
    }

    /// The state at `t`, continued from the nearest of `near`.
    fn state_at(&mut self, t: f64, near: &[State]) -> Result<State, SolveError> {
        let from = near.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs())).ok_or(SolveError::NotFinite { t, what: "cycle".into() })?;
        if from.t == t {
            return Ok(from.clone());
        }
        self.kin.advance(from, t)
    }

    /// The root of `g` (a rate or a value of the motion) in the bracket [a, b] of solved
    /// states, g(a) g(b) < 0, by Brent's method in time; returns the state there.
    fn root(&mut self, g: &mut dyn FnMut(&mut Self, &State) -> Result<f64, SolveError>, a: &State, ga: f64, b: &State, gb: f64) -> Result<State, SolveError> {
        let mut near = vec![a.clone(), b.clone()];
        let tol = XTOL * self.period;
        let mut br = crate::roots::Brent::new((a.t, ga), (b.t, gb));
        for _ in 0..100 {
            let Some(t) = br.next(|_| tol) else { break };
            let s = self.state_at(t, &near)?;
            let f = g(self, &s)?;
            if !f.is_finite() {
                return Err(SolveError::NotFinite { t, what: "root finding".into() });
            }
            br.accept(f);
            near.push(s);
        }
        let tb = br.best().0;
        self.state_at(tb, &near)
    }
}

// ------------------------------------------------------------------ the analysis

/// One channel's samples: value and (where the solves give it) rate.
struct Track {
    chan: Chan,
    v: Vec<f64>,
    r: Vec<f64>,
}

/// What a track's analysis gives: the stationary points (state, `max` or `min`), and the
/// range.
struct Found {
    stationary: Vec<(State, bool)>,
    range: Extremes,
}

fn cycle(scene: &Scene, opts: &CycleOptions) -> Result<Cycle, CycleError> {
    let model = &scene.model;
    let n = opts.samples;
    if !(2..=MAX_SAMPLES).contains(&n) {
        return input_err(format!("the number of samples must be between 2 and {MAX_SAMPLES} (both ends of the cycle are samples); got {n}"));
    }
    let drivers: Vec<(&str, &Driver)> = model
        .constraints
        .iter()
        .filter_map(|c| match &c.kind {
            ConstraintKind::Driver(d) => Some((c.name.as_str(), d)),
            _ => None,
        })
        .collect();
    let dof = scene.structure.dof;
    if scene.is_dynamic() {
        return input_err(format!(
            "the scene is dynamic: it keeps {dof} degree(s) of freedom after its drivers and has masses, so forces decide its motion; `cycle` needs a fully driven scene (use `rbkin simulate` for this one)"
        ));
    }
    if drivers.is_empty() {
        return input_err("the scene has no driver: `cycle` follows a prescribed input (add a driver, e.g. a crank at a constant rate)");
    }
    if dof > 0 {
        return input_err(format!("the mechanism keeps {dof} degree(s) of freedom after its drivers; `cycle` needs a fully driven scene (add drivers)"));
    }
    let names = || drivers.iter().map(|(n, _)| format!("`{n}`")).collect::<Vec<_>>().join(", ");
    let (dname, driver) = match &opts.driver {
        Some(want) => match drivers.iter().find(|(n, _)| n == want) {
            Some(d) => *d,
            None => return input_err(format!("unknown driver `{want}` (drivers: {})", names())),
        },
        None if drivers.len() == 1 => drivers[0],
        None => return input_err(format!("the scene has {} drivers ({}): choose the input with --driver NAME", drivers.len(), names())),
    };
    if !moves(&driver.law) {
        return input_err(format!("driver `{dname}` holds its coordinate still (a `{}` law): there is no cycle to follow", law_name(&driver.law)));
    }
    let period = match opts.period {
        Some(p) if p.is_finite() && p > 0.0 => p,
        Some(p) => return input_err(format!("the period must be a positive number of seconds; got {p}")),
        None => match natural_period(driver) {
            Some(p) => p,
            None => {
                let why = match driver.law {
                    MotionLaw::Rate { .. } => "a constant rate of a length, which never comes back",
                    _ => "its law does not repeat",
                };
                return input_err(format!("driver `{dname}` is not periodic ({why}); give --period"));
            }
        },
    };
    let mut warnings = Vec::new();
    for (other, d) in &drivers {
        if *other == dname || !moves(&d.law) {
            continue;
        }
        let whole = natural_period(d).map(|p| period / p).is_some_and(|k| (k - k.round()).abs() < 1e-9 && k.round() >= 1.0);
        if !whole {
            warnings.push(format!("driver `{other}` also moves and does not repeat with the period of `{dname}`: the motion analysed is not a cycle of it"));
        }
    }
    let (da, db) = driver.target.bodies();
    let driven: Vec<BodyId> = [da, db].into_iter().filter(|b| !b.is_ground()).collect();
    let topo = topology(model, &driven);

    let mut cx = Ctx { model, law: &driver.law, kin: Kinematics::new(model, SolveOptions::default()), period };
    let s0 = cx.kin.solve_at(model.q0.clone(), &model.qd0, 0.0).map_err(stage("solving the drawn pose at t = 0"))?;

    // The sweep: state to state along the drawn branch; a failure is a toggle.
    let mut states = vec![s0];
    let mut toggle = None;
    for k in 1..n {
        let t = if k == n - 1 { period } else { period * k as f64 / (n - 1) as f64 };
        let last = states.last().cloned().ok_or(CycleError::Input("no state".into()))?;
        match cx.kin.advance(&last, t) {
            Ok(s) => states.push(s),
            Err(e) => {
                let (tg, s) = locate_toggle(&mut cx, &last, e);
                if let Some(s) = s {
                    states.push(s);
                }
                toggle = Some(tg);
                break;
            }
        }
    }
    let complete = toggle.is_none();
    let t_end = states.last().map(|s| s.t).unwrap_or(0.0);
    let frames0 = states[0].frames(model.bodies.len());
    let extent = {
        let (lo, hi) = model.extent(&frames0);
        (hi - lo).norm().max(1e-9)
    };
    let first = &states[0];
    let last = states.last().unwrap_or(first);
    let periodic = complete
        && model.moving_bodies().all(|(id, _)| {
            let (a, b) = (first.frame(id), last.frame(id));
            let turns = (b.phi - a.phi) / TAU;
            (a.r - b.r).norm() <= 1e-8 * extent && (turns - turns.round()).abs() <= 1e-8
        });
    if complete && !periodic {
        warnings.push("the mechanism does not come back to its starting pose at the end of the period: the extremes are those of the span analysed".into());
    }

    // Scales for telling a constant from a varying quantity.
    let wmax = states.iter().flat_map(|s| s.qd.chunks(3).map(|c| c[2].abs())).fold(0.0, f64::max);
    let amax = states.iter().flat_map(|s| s.qdd.chunks(3).map(|c| c[2].abs())).fold(0.0, f64::max);
    let scale = |c: &Chan| -> f64 {
        1e-9 * match c {
            Chan::Input => 1.0,
            Chan::Angle(_) | Chan::Between { .. } => 1.0,
            Chan::Omega(_) => wmax,
            Chan::Alpha(_) => amax,
            Chan::X(_) | Chan::Y(_) | Chan::Travel { .. } => extent,
        }
    };

    let frames: Vec<Vec<Frame>> = states.iter().map(|s| s.frames(model.bodies.len())).collect();
    let track = |cx: &Ctx, chan: Chan| -> Track {
        let (v, r) = states.iter().zip(&frames).map(|(s, f)| cx.measure_in(&chan, s.t, f)).unzip();
        Track { chan, v, r }
    };
    let mut an = Analysis { cx, states: &states, periodic, scale: &scale };

    let input = an.analyse(&track(&an.cx, Chan::Input)).map_err(stage(format!("locating the extremes of the input `{dname}`")))?;
    let mut bodies = IndexMap::new();
    let mut tracks_of_outputs: Vec<(BodyId, Found)> = Vec::new();
    for (id, b) in model.moving_bodies() {
        let what = |q: &str| format!("locating the extremes of {q} of body `{}`", b.name);
        let angle = an.analyse(&track(&an.cx, Chan::Angle(id))).map_err(stage(what("the angle")))?;
        let omega = an.analyse(&track(&an.cx, Chan::Omega(id))).map_err(stage(what("ω")))?;
        let alpha = an.analyse(&track(&an.cx, Chan::Alpha(id))).map_err(stage(what("α")))?;
        let net_rotation = last.frame(id).phi - first.frame(id).phi;
        bodies.insert(b.name.clone(), BodyCycle { angle: angle.range.clone(), omega: omega.range, alpha: alpha.range, net_rotation });
        tracks_of_outputs.push((id, angle));
    }
    let mut points = IndexMap::new();
    // Points joined by a pin run on one path: each path is analysed once.
    let mut paths: Vec<(Track, Track, PointCycle)> = Vec::new();
    let same_path = |a: &Track, b: &Track| a.v.iter().zip(&b.v).all(|(p, q)| (p - q).abs() <= 1e-10 * extent);
    for (id, b) in model.moving_bodies() {
        for p in &b.points {
            let pr = PointRef { body: id, local: p.local };
            let key = format!("{}.{}", b.name, p.name);
            let (tx, ty) = (track(&an.cx, Chan::X(pr)), track(&an.cx, Chan::Y(pr)));
            if let Some((_, _, pc)) = paths.iter().find(|(x, y, _)| same_path(x, &tx) && same_path(y, &ty)) {
                points.insert(key, pc.clone());
                continue;
            }
            let what = |c: &str| format!("locating the extremes of {c} of point `{key}`");
            let x = an.analyse(&tx).map_err(stage(what("x")))?;
            let y = an.analyse(&ty).map_err(stage(what("y")))?;
            let pc = PointCycle { x: x.range, y: y.range };
            points.insert(key.clone(), pc.clone());
            paths.push((tx, ty, pc));
        }
    }
    let mut outputs = Vec::new();
    for o in &topo.outputs {
        let name = model.body(o.body).name.clone();
        let found = match o.chan {
            Chan::Angle(b) => match tracks_of_outputs.iter().position(|(id, _)| *id == b) {
                Some(k) => tracks_of_outputs.swap_remove(k).1,
                None => an.analyse(&track(&an.cx, o.chan)).map_err(stage(format!("locating the limit positions of `{name}`")))?,
            },
            _ => an.analyse(&track(&an.cx, o.chan)).map_err(stage(format!("locating the limit positions of `{name}`")))?,
        };
        let revolves = periodic && matches!(o.chan, Chan::Angle(_)) && (last.frame(o.body).phi - first.frame(o.body).phi).abs() > PI;
        outputs.push(output(&an, name, o, found, revolves, periodic && complete));
    }
    let mut transmission = None;
    let mu_chan = topo.four_bar.as_ref().map(|f| (f.1, "four-bar")).or(topo.slider_crank.as_ref().map(|s| (s.1, "slider-crank")));
    if let Some((chan, mechanism)) = mu_chan {
        let tr = track(&an.cx, chan);
        let angle = an.analyse(&tr).map_err(stage("locating the extremes of the transmission angle"))?.range;
        let folded = an.fold(&tr, &angle).map_err(stage("locating where the transmission angle passes 90°"))?;
        transmission = Some(Transmission { mechanism, angle, folded });
    }

    let mut series = series(&an.cx, &states);
    series.outputs = topo.outputs.iter().map(|o| states.iter().map(|s| an.cx.measure(&o.chan, s).0).collect()).collect();
    series.transmission = mu_chan.map(|(chan, _)| states.iter().map(|s| an.cx.measure(&chan, s).0).collect());
    let sampled = |r: &Extremes| r.min.at == "sample" || r.max.at == "sample";
    if bodies.values().any(|b| sampled(&b.angle) || sampled(&b.omega) || sampled(&b.alpha))
        || points.values().any(|p| sampled(&p.x) || sampled(&p.y))
        || outputs.iter().any(|o| sampled(&o.range))
        || transmission.as_ref().is_some_and(|t| sampled(&t.angle))
    {
        warnings
            .push(format!("the {n} samples are too few to bracket every extreme: those marked `sample` are the best samples, not roots; ask for more samples"));
    }
    let cycle = Cycle {
        title: model.title.clone(),
        driver: dname.to_string(),
        input_kind: if driver.target.is_angle() { "angle" } else { "length" },
        law: law_name(&driver.law),
        period,
        t_end,
        complete,
        periodic,
        input: input.range,
        bodies,
        points,
        outputs,
        transmission,
        four_bar: topo.four_bar.map(|f| f.0),
        slider_crank: topo.slider_crank.map(|s| s.0),
        toggle,
        series,
        warnings,
    };
    if !finite(&cycle) {
        return Err(CycleError::Solve { stage: "checking the results".into(), error: SolveError::NotFinite { t: t_end, what: "cycle".into() } });
    }
    Ok(cycle)
}

/// Every number of the cycle is finite (serde would write a NaN as `null`, which a number
/// field must never be).
fn finite(c: &Cycle) -> bool {
    let e = |e: &Extreme| e.value.is_finite() && e.t.is_finite() && e.input.is_finite();
    let r = |r: &Extremes| e(&r.min) && e(&r.max) && r.range.is_finite();
    let all = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let series = &c.series;
    [c.period, c.t_end].iter().all(|x| x.is_finite())
        && r(&c.input)
        && c.bodies.values().all(|b| r(&b.angle) && r(&b.omega) && r(&b.alpha) && b.net_rotation.is_finite())
        && c.points.values().all(|p| r(&p.x) && r(&p.y))
        && c.outputs.iter().all(|o| {
            r(&o.range)
                && o.limit_positions.iter().all(|l| l.value.is_finite() && l.t.is_finite() && l.input.is_finite())
                && o.time_ratio.as_ref().is_none_or(|t| t.ratio.is_finite() && t.time_increasing.is_finite() && t.time_decreasing.is_finite())
        })
        && c.transmission.as_ref().is_none_or(|t| r(&t.angle) && r(&t.folded))
        && c.four_bar.as_ref().is_none_or(|f| {
            [f.input.length, f.coupler.length, f.output.length, f.ground.length, f.s_plus_l, f.p_plus_q, f.coupler_output_cross].iter().all(|x| x.is_finite())
        })
        && c.slider_crank.as_ref().is_none_or(|s| [s.crank_length, s.rod_length, s.offset].iter().all(|x| x.is_finite()))
        && c.toggle.as_ref().is_none_or(|t| [t.t, t.input, t.reached_t, t.reached_input].iter().all(|x| x.is_finite()))
        && all(&series.t)
        && all(&series.input)
        && series.bodies.values().all(|b| all(&b.angle) && all(&b.omega) && all(&b.alpha))
        && series.bodies.values().all(|b| b.centre.iter().chain(&b.centre_local).flatten().all(|c| c[0].is_finite() && c[1].is_finite()))
        && series.points.values().all(|p| all(&p.x) && all(&p.y) && all(&p.vx) && all(&p.vy))
        && series.outputs.iter().all(|o| all(o))
        && series.transmission.as_ref().is_none_or(|m| all(m))
}

struct Analysis<'a, 'm> {
    cx: Ctx<'m>,
    states: &'a [State],
    periodic: bool,
    scale: &'a dyn Fn(&Chan) -> f64,
}

impl Analysis<'_, '_> {
    fn extreme(&self, chan: &Chan, s: &State, at: &'static str) -> Extreme {
        let t = s.t;
        Extreme { value: self.cx.measure(chan, s).0, t, input: self.cx.input(t), at }
    }

    /// The stationary points and the range of a track.
    fn analyse(&mut self, tr: &Track) -> Result<Found, SolveError> {
        let st = self.states;
        let m = st.len();
        let tol = (self.scale)(&tr.chan);
        let lo = tr.v.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = tr.v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if hi - lo <= tol || m < 2 {
            let e = self.extreme(&tr.chan, &st[0], "constant");
            return Ok(Found { stationary: vec![], range: Extremes { min: e.clone(), max: e, range: 0.0 } });
        }
        let closes = self.periodic && (tr.v[m - 1] - tr.v[0]).abs() <= tol.max(1e-9 * (hi - lo));
        // Rates at the samples: given by the solves, or (the jerk) found near the samples
        // where α has a discrete extreme.
        let mut rate: Vec<Option<f64>> = tr.r.iter().map(|r| r.is_finite().then_some(*r)).collect();
        if matches!(tr.chan, Chan::Alpha(_)) {
            let mut want = vec![false; m];
            for k in 0..m {
                let ends = k == 0 || k == m - 1;
                if ends && !closes {
                    continue;
                }
                let (prev, next) = if ends { (m - 2, 1) } else { (k - 1, k + 1) };
                let (a, b, c) = (tr.v[prev], tr.v[k], tr.v[next]);
                if (b >= a && b >= c) || (b <= a && b <= c) {
                    for j in [prev, k, next] {
                        want[j] = true;
                    }
                    if ends {
                        want[0] = true;
                        want[m - 1] = true;
                    }
                }
            }
            for k in 0..m {
                if want[k] {
                    rate[k] = Some(self.cx.rate(&tr.chan, &st[k])?);
                }
            }
        }
        // Brackets: sign changes of the rate between consecutive samples.
        let mut found: Vec<(State, bool)> = Vec::new();
        for k in 0..m - 1 {
            let (Some(ra), Some(rb)) = (rate[k], rate[k + 1]) else { continue };
            if ra == 0.0 {
                // A sample on the root: classify by its neighbours.
                let before = if k > 0 {
                    rate[k - 1]
                } else if closes {
                    rate[m - 2]
                } else {
                    None
                };
                if let Some(rp) = before {
                    if rp != 0.0 && rp.signum() != rb.signum() && rb != 0.0 {
                        found.push((st[k].clone(), rp > 0.0));
                    }
                }
                continue;
            }
            if rb == 0.0 || ra.signum() == rb.signum() {
                continue;
            }
            let chan = tr.chan;
            let s = self.cx.root(&mut |cx: &mut Ctx, s: &State| cx.rate(&chan, s), &st[k], ra, &st[k + 1], rb)?;
            found.push((s, ra > 0.0));
        }
        // One instant seen from both ends of a periodic cycle, or twice from a sample; a root
        // within the root tolerance of the end of a periodic cycle is its start.
        let period = self.cx.period;
        for (s, _) in found.iter_mut() {
            if closes && period - s.t <= 2.0 * XTOL * period || s.t <= 2.0 * XTOL * period {
                *s = st[0].clone();
            }
        }
        found.sort_by(|a, b| a.0.t.total_cmp(&b.0.t));
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * period || closes && (a - b).abs() >= period * (1.0 - 1e-9);
        let mut stationary: Vec<(State, bool)> = Vec::new();
        for (s, is_max) in found {
            if !stationary.iter().any(|(p, _)| same(p.t, s.t)) {
                stationary.push((s, is_max));
            }
        }
        let chan = tr.chan;
        let mut best_min: Option<Extreme> = None;
        let mut best_max: Option<Extreme> = None;
        let mut consider = |e: Extreme, is_max: bool| {
            let slot = if is_max { &mut best_max } else { &mut best_min };
            let better = match slot {
                None => true,
                Some(b) => {
                    if is_max {
                        e.value > b.value + if e.at == "end" { tol } else { 0.0 }
                    } else {
                        e.value < b.value - if e.at == "end" { tol } else { 0.0 }
                    }
                }
            };
            if better {
                *slot = Some(e);
            }
        };
        for (s, is_max) in &stationary {
            consider(self.extreme(&chan, s, "stationary"), *is_max);
        }
        if !closes {
            for s in [&st[0], &st[m - 1]] {
                let e = self.extreme(&chan, s, "end");
                consider(e.clone(), true);
                consider(e, false);
            }
        }
        // A varying periodic quantity has a least and a greatest stationary value; where the
        // samples bracketed none of one kind (too few samples for the motion), the best
        // sample stands in, marked as such.
        let kmin = (0..m).min_by(|a, b| tr.v[*a].total_cmp(&tr.v[*b])).unwrap_or(0);
        let kmax = (0..m).max_by(|a, b| tr.v[*a].total_cmp(&tr.v[*b])).unwrap_or(0);
        // So does a sample beyond every extreme located (two roots in one interval).
        let min = best_min.filter(|e| e.value <= tr.v[kmin] + tol).unwrap_or_else(|| self.extreme(&chan, &st[kmin], "sample"));
        let max = best_max.filter(|e| e.value >= tr.v[kmax] - tol).unwrap_or_else(|| self.extreme(&chan, &st[kmax], "sample"));
        let range = max.value - min.value;
        Ok(Found { stationary, range: Extremes { min, max, range } })
    }

    /// The transmission angle folded into [0, π/2]: least where μ is farthest from 90°,
    /// greatest where μ passes 90° (located by root finding on μ − π/2) or, where it never
    /// does, at μ's extreme nearest 90°.
    fn fold(&mut self, tr: &Track, mu: &Extremes) -> Result<Extremes, SolveError> {
        let f = |e: &Extreme| Extreme { value: e.value.min(PI - e.value), ..e.clone() };
        let (a, b) = (f(&mu.min), f(&mu.max));
        let min = if a.value <= b.value { a.clone() } else { b.clone() };
        let max = if mu.min.value <= FRAC_PI_2 && mu.max.value >= FRAC_PI_2 {
            let st = self.states;
            let mut crossing = None;
            for k in 0..st.len() - 1 {
                let (ga, gb) = (tr.v[k] - FRAC_PI_2, tr.v[k + 1] - FRAC_PI_2);
                if ga == 0.0 {
                    crossing = Some(st[k].clone());
                    break;
                }
                if ga.signum() != gb.signum() {
                    let chan = tr.chan;
                    crossing = Some(self.cx.root(&mut |cx: &mut Ctx, s: &State| Ok(cx.measure(&chan, s).0 - FRAC_PI_2), &st[k], ga, &st[k + 1], gb)?);
                    break;
                }
            }
            match crossing {
                Some(s) => Extreme { value: FRAC_PI_2, ..self.extreme(&tr.chan, &s, "crossing") },
                None => {
                    if a.value >= b.value {
                        a
                    } else {
                        b
                    }
                }
            }
        } else if a.value >= b.value {
            a
        } else {
            b
        };
        let range = max.value - min.value;
        Ok(Extremes { min, max, range })
    }
}

fn output(an: &Analysis, body: String, o: &OutputDef, found: Found, revolves: bool, cyclic: bool) -> CycleOutput {
    let limit_positions: Vec<LimitPosition> = found
        .stationary
        .iter()
        .map(|(s, is_max)| LimitPosition { kind: if *is_max { "max" } else { "min" }, value: an.cx.measure(&o.chan, s).0, t: s.t, input: an.cx.input(s.t) })
        .collect();
    let mut time_ratio = None;
    if cyclic && !revolves && limit_positions.len() == 2 && limit_positions[0].kind != limit_positions[1].kind {
        let period = an.cx.period;
        let (t_min, t_max) =
            if limit_positions[0].kind == "min" { (limit_positions[0].t, limit_positions[1].t) } else { (limit_positions[1].t, limit_positions[0].t) };
        let up = (t_max - t_min).rem_euclid(period);
        let down = period - up;
        let (slow, fast, working) = if up >= down { (up, down, "increasing") } else { (down, up, "decreasing") };
        if fast > 0.0 {
            time_ratio = Some(TimeRatio { ratio: slow / fast, time_increasing: up, time_decreasing: down, working });
        }
    }
    CycleOutput {
        body,
        joint: o.joint.clone(),
        motion: if matches!(o.chan, Chan::Angle(_)) { "rotation" } else { "translation" },
        range: found.range,
        revolves,
        limit_positions: if revolves { vec![] } else { limit_positions },
        time_ratio,
    }
}

/// Follows the failure of the sweep: the last instant that solves, and the toggle estimated
/// from it.
fn locate_toggle(cx: &mut Ctx, from: &State, e: SolveError) -> (Toggle, Option<State>) {
    let mut last = from.clone();
    let mut err = e;
    let mut cause = err.to_string();
    for _ in 0..4 {
        let SolveError::LimitReached { reached, cause: c, .. } = &err else { break };
        cause = c.clone();
        let reached = *reached;
        if reached <= last.t {
            break;
        }
        match cx.kin.advance(&last, reached) {
            Ok(s) => {
                last = s;
                break;
            }
            Err(e2) => err = e2,
        }
    }
    // Near a fold of the input the fastest body's ω grows as (t* − t)^(−1/2), so
    // t* − t = ω / (2α) to leading order.
    let mut t_star = last.t;
    let fastest = last.qd.chunks(3).zip(last.qdd.chunks(3)).max_by(|a, b| a.0[2].abs().total_cmp(&b.0[2].abs()));
    if let Some((v, a)) = fastest {
        let dt = v[2] / (2.0 * a[2]);
        if dt.is_finite() && dt > 0.0 && dt <= 1e-3 * cx.period {
            t_star += dt;
        }
    }
    let moved = last.t > from.t;
    let toggle = Toggle { t: t_star, input: cx.input(t_star), reached_t: last.t, reached_input: cx.input(last.t), cause };
    (toggle, moved.then_some(last))
}

fn series(cx: &Ctx, states: &[State]) -> CycleSeries {
    let model = cx.model;
    let mut bodies = IndexMap::new();
    let mut points = IndexMap::new();
    for (id, b) in model.moving_bodies() {
        let f: Vec<Frame> = states.iter().map(|s| s.frame(id)).collect();
        // The centre from the velocity field (ic::from_velocity), finite or not at all.
        let centre: Vec<Option<Vec2>> = f.iter().map(|f| crate::ic::from_velocity(f, &Frame::GROUND, 1e-12).as_ref().and_then(crate::ic::finite)).collect();
        bodies.insert(
            b.name.clone(),
            BodySeries {
                angle: f.iter().map(|f| f.phi).collect(),
                omega: f.iter().map(|f| f.omega).collect(),
                alpha: f.iter().map(|f| f.alpha).collect(),
                centre: centre.iter().map(|c| c.map(|c| [c.x, c.y])).collect(),
                centre_local: centre.iter().zip(&f).map(|(c, f)| c.map(|c| f.to_local(c)).map(|l| [l.x, l.y])).collect(),
            },
        );
        for p in &b.points {
            let pos: Vec<Vec2> = f.iter().map(|f| f.pos(p.local)).collect();
            let vel: Vec<Vec2> = f.iter().map(|f| f.vel(p.local)).collect();
            points.insert(
                format!("{}.{}", b.name, p.name),
                PointSeries {
                    x: pos.iter().map(|p| p.x).collect(),
                    y: pos.iter().map(|p| p.y).collect(),
                    vx: vel.iter().map(|v| v.x).collect(),
                    vy: vel.iter().map(|v| v.y).collect(),
                },
            );
        }
    }
    CycleSeries {
        t: states.iter().map(|s| s.t).collect(),
        input: states.iter().map(|s| cx.input(s.t)).collect(),
        bodies,
        points,
        outputs: Vec::new(),
        transmission: None,
    }
}
