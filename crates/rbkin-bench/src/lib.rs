//! The simulation workloads of the course team's WORKLOADS.md, defined here, as rbkin scenes, and the
//! metrics every benchmark reports, computed here from q and q̇ alone (never from the
//! solver's own residuals or energy ledger):
//!
//! - joint violation: for each pin, the distance between the two bodies' world anchor
//!   points, read from q with the model's pin definitions;
//! - joint velocity gap: for each pin, the speed of one body's anchor point relative to
//!   the other's, read from q and q̇ (zero for velocities that respect the joints);
//! - energy: E = Σ ½ m |v_G|² + ½ I ω² + m g y_G with the masses of the workload
//!   definition (m = ρL, I = mL²/12) and G the midpoint of each rod's two end points
//!   (so it does not rely on the loader putting the frame origin at G);
//! - the four-bar's crank angle, the direction of O2→A, wrapped to (−π, π].
//!
//! Workloads: `four_bar`, `chain_1`, `chain_2`, `chain_8`, `chain_32`, `chain_128`.

use rbkin_core::constraint::ConstraintKind;
use rbkin_core::math::Vec2;
use rbkin_core::model::{BodyId, Frame};
use rbkin_core::simulate::{SimOptions, Simulator};
use rbkin_core::{Model, SolveError};
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::time::{Duration, Instant};

/// Step, s.
pub const DT: f64 = 1.0 / 240.0;
/// Steps of a full run (10 s).
pub const STEPS: usize = 2400;
/// Gravity, m/s² (acting along −y).
pub const G: f64 = 9.81;
/// Linear density of every rod, kg/m.
pub const RHO: f64 = 1.0;
/// Chain lengths of workload (b).
pub const CHAIN_LENGTHS: [usize; 5] = [1, 2, 8, 32, 128];

/// One slender uniform rod: a moving body of the scene.
#[derive(Clone, Debug)]
pub struct Rod {
    /// Body name.
    pub name: String,
    /// Names of the two end points (body points of the scene).
    pub ends: [String; 2],
    /// World coordinates of the two ends at t = 0.
    pub at: [[f64; 2]; 2],
}

impl Rod {
    /// Length, m.
    pub fn length(&self) -> f64 {
        let [a, b] = self.at;
        (b[0] - a[0]).hypot(b[1] - a[1])
    }
    /// m = ρL, kg.
    pub fn mass(&self) -> f64 {
        RHO * self.length()
    }
    /// Centroidal inertia mL²/12, kg·m².
    pub fn inertia(&self) -> f64 {
        self.mass() * self.length().powi(2) / 12.0
    }
    /// Midpoint at t = 0.
    pub fn centre(&self) -> [f64; 2] {
        let [a, b] = self.at;
        [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
    }
    /// Direction angle of the rod (first end → second end) at t = 0, rad.
    pub fn angle(&self) -> f64 {
        let [a, b] = self.at;
        (b[1] - a[1]).atan2(b[0] - a[0])
    }
}

/// Which workload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// (a) the four-bar linkage.
    FourBar,
    /// (b) an N-link pendulum chain.
    Chain(usize),
}

/// A workload: its rods, ground points and pins, from which the scene JSON is written.
#[derive(Clone, Debug)]
pub struct Workload {
    /// `four_bar` or `chain_N`.
    pub name: String,
    /// Which one.
    pub kind: Kind,
    /// Named ground points.
    pub ground: Vec<(String, [f64; 2])>,
    /// The moving bodies, in scene order.
    pub rods: Vec<Rod>,
    /// Pins as (`"body.point"`, `"body.point"`).
    pub pins: Vec<(String, String)>,
}

/// The four-bar's A (crank at 60°) and B (circle(A, 0.3) ∩ circle(O4, 0.25), larger y), as
/// in the shared fixture ([`rbkin_fixtures::workload_four_bar_points`]).
pub fn four_bar_points() -> (Vec2, Vec2) {
    let (a, b) = rbkin_fixtures::workload_four_bar_points();
    (Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]))
}

impl Workload {
    /// Workload (a).
    pub fn four_bar() -> Workload {
        let (a, b) = four_bar_points();
        let (o2, o4) = ([0.0, 0.0], [0.3, 0.0]);
        let (a, b) = ([a.x, a.y], [b.x, b.y]);
        let rod = |name: &str, e0: &str, p0: [f64; 2], e1: &str, p1: [f64; 2]| Rod { name: name.into(), ends: [e0.into(), e1.into()], at: [p0, p1] };
        Workload {
            name: "four_bar".into(),
            kind: Kind::FourBar,
            ground: vec![("O2".into(), o2), ("O4".into(), o4)],
            rods: vec![rod("crank", "O2", o2, "A", a), rod("coupler", "A", a, "B", b), rod("rocker", "O4", o4, "B", b)],
            pins: vec![
                ("ground.O2".into(), "crank.O2".into()),
                ("crank.A".into(), "coupler.A".into()),
                ("coupler.B".into(), "rocker.B".into()),
                ("ground.O4".into(), "rocker.O4".into()),
            ],
        }
    }

    /// Workload (b) with `n` links of 0.1 m along +x from the origin.
    pub fn chain(n: usize) -> Workload {
        let mut rods = Vec::with_capacity(n);
        let mut pins = Vec::with_capacity(n);
        for i in 0..n {
            let (x0, x1) = (0.1 * i as f64, 0.1 * (i + 1) as f64);
            rods.push(Rod { name: format!("L{i}"), ends: ["P".into(), "Q".into()], at: [[x0, 0.0], [x1, 0.0]] });
            let prev = if i == 0 { "ground.O".to_string() } else { format!("L{}.Q", i - 1) };
            pins.push((prev, format!("L{i}.P")));
        }
        Workload { name: format!("chain_{n}"), kind: Kind::Chain(n), ground: vec![("O".into(), [0.0, 0.0])], rods, pins }
    }

    /// Every workload, in the order of WORKLOADS.md.
    pub fn all() -> Vec<Workload> {
        let mut v = vec![Workload::four_bar()];
        v.extend(CHAIN_LENGTHS.iter().map(|n| Workload::chain(*n)));
        v
    }

    /// The workload called `name`.
    pub fn by_name(name: &str) -> Option<Workload> {
        Workload::all().into_iter().find(|w| w.name == name)
    }

    /// The rbkin scene (format version 1, SI units).
    pub fn scene(&self) -> Value {
        let ground: serde_json::Map<String, Value> = self.ground.iter().map(|(n, p)| (n.clone(), json!(p))).collect();
        let bodies: Vec<Value> = self
            .rods
            .iter()
            .map(|r| {
                json!({
                    "name": r.name,
                    "position": r.centre(),
                    "angle": r.angle(),
                    "points": { r.ends[0].clone(): r.at[0], r.ends[1].clone(): r.at[1] },
                    "mass": r.mass(),
                    "inertia": r.inertia(),
                })
            })
            .collect();
        let joints: Vec<Value> = self.pins.iter().enumerate().map(|(k, (a, b))| json!({ "type": "pin", "name": format!("J{k}"), "a": a, "b": b })).collect();
        json!({
            "format": "rbkin-scene",
            "version": 1,
            "title": format!("WORKLOADS.md {}", self.name),
            "units": { "length": "m", "angle": "rad" },
            "gravity": [0.0, -G],
            "ground": { "points": ground },
            "bodies": bodies,
            "joints": joints,
            "duration": STEPS as f64 * DT,
        })
    }

    /// The scene as JSON text.
    pub fn scene_text(&self) -> String {
        serde_json::to_string_pretty(&self.scene()).unwrap_or_default()
    }

    /// Loads the scene with rbkin's own loader.
    pub fn model(&self) -> Result<Model, String> {
        rbkin_core::load(&self.scene_text()).map(|s| s.model).map_err(|e| e.to_string())
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.rods.iter().map(Rod::mass).sum()
    }

    /// Total length of the rods, m.
    pub fn total_length(&self) -> f64 {
        self.rods.iter().map(Rod::length).sum()
    }

    /// The energy by which drift is divided: |E(0)| (four-bar) or E_s = M g L_total / 2.
    pub fn energy_scale(&self, e0: f64) -> f64 {
        match self.kind {
            Kind::FourBar => e0.abs(),
            Kind::Chain(_) => self.total_mass() * G * self.total_length() / 2.0,
        }
    }
}

/// Reads the metrics of one workload from (q, q̇) of its model.
pub struct Meter<'m> {
    model: &'m Model,
    /// Per moving body: (m, I, local end points).
    bodies: Vec<(f64, f64, Vec2, Vec2)>,
    /// Pins: (body a, local a, body b, local b).
    pins: Vec<(BodyId, Vec2, BodyId, Vec2)>,
    /// The crank's O2 and A, local (four-bar only).
    crank: Option<(Vec2, Vec2)>,
}

impl<'m> Meter<'m> {
    /// Checks that the model has the workload's bodies and pins, and reads their geometry.
    pub fn new(w: &Workload, model: &'m Model) -> Result<Self, String> {
        if model.bodies.len() != w.rods.len() + 1 {
            return Err(format!("model has {} moving bodies, workload {}", model.bodies.len() - 1, w.rods.len()));
        }
        let mut bodies = Vec::new();
        for (k, r) in w.rods.iter().enumerate() {
            let b = &model.bodies[k + 1];
            if b.name != r.name {
                return Err(format!("body {} is {}, expected {}", k + 1, b.name, r.name));
            }
            let p = |n: &str| b.point(n).ok_or_else(|| format!("{} has no point {n}", r.name));
            bodies.push((r.mass(), r.inertia(), p(&r.ends[0])?, p(&r.ends[1])?));
        }
        let pins: Vec<_> = model
            .constraints
            .iter()
            .filter_map(|c| match &c.kind {
                ConstraintKind::Pin(p) => Some((p.a.body, p.a.local, p.b.body, p.b.local)),
                _ => None,
            })
            .collect();
        if pins.len() != w.pins.len() || model.constraints.len() != w.pins.len() {
            return Err(format!("model has {} pins of {} constraints, workload {}", pins.len(), model.constraints.len(), w.pins.len()));
        }
        let crank = match w.kind {
            Kind::FourBar => {
                let b = &model.bodies[1];
                Some((b.point("O2").ok_or("crank has no O2")?, b.point("A").ok_or("crank has no A")?))
            }
            Kind::Chain(_) => None,
        };
        Ok(Meter { model, bodies, pins, crank })
    }

    /// Largest pin gap |r_a − r_b| in world coordinates, m.
    pub fn joint_violation(&self, q: &[f64]) -> f64 {
        self.pins.iter().map(|(ba, la, bb, lb)| (Frame::of(*ba, q, &[], &[]).pos(*la) - Frame::of(*bb, q, &[], &[]).pos(*lb)).norm()).fold(0.0, f64::max)
    }

    /// Largest relative speed |v_a − v_b| of a pin's two anchor points, m/s.
    pub fn joint_velocity_gap(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.pins.iter().map(|(ba, la, bb, lb)| (Frame::of(*ba, q, qd, &[]).vel(*la) - Frame::of(*bb, q, qd, &[]).vel(*lb)).norm()).fold(0.0, f64::max)
    }

    /// E = Σ ½ m |v_G|² + ½ I ω² + m g y_G, with G the midpoint of each rod's ends, J.
    pub fn energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.bodies
            .iter()
            .enumerate()
            .map(|(k, (m, i, p0, p1))| {
                let f = Frame::of(BodyId(k + 1), q, qd, &[]);
                let g = (f.pos(*p0) + f.pos(*p1)) * 0.5;
                let vg = (f.vel(*p0) + f.vel(*p1)) * 0.5;
                0.5 * m * vg.norm_squared() + 0.5 * i * f.omega * f.omega + m * G * g.y
            })
            .sum()
    }

    /// Direction of O2→A wrapped to (−π, π] (four-bar only).
    pub fn crank_angle(&self, q: &[f64]) -> Option<f64> {
        let (o2, a) = self.crank?;
        let f = Frame::of(BodyId(1), q, &[], &[]);
        let d = f.pos(a) - f.pos(o2);
        let th = d.y.atan2(d.x);
        Some(if th <= -PI { th + 2.0 * PI } else { th })
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }
}

/// The metrics of one run.
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    /// Steps taken.
    pub steps: usize,
    /// E(0), J.
    pub e0: f64,
    /// Scale the drift is divided by, J.
    pub energy_scale: f64,
    /// Joint gap at t = 0 (after the simulator's initial projection), m.
    pub initial_joint_violation_m: f64,
    /// Max over joints and steps of the pin gap, m.
    pub max_joint_violation_m: f64,
    /// Step at which it happened.
    pub max_joint_violation_step: usize,
    /// Max over joints and steps of the anchor points' relative speed, m/s.
    pub max_joint_velocity_gap_mps: f64,
    /// Max over steps of |E − E(0)| / scale.
    pub max_energy_drift: f64,
    /// Step at which it happened.
    pub max_energy_drift_step: usize,
    /// (E(end) − E(0)) / scale, signed.
    pub final_energy_drift: f64,
    /// Crank angle at t = 1, 2, … s (four-bar), rad.
    pub crank_angle_rad: Vec<f64>,
    /// The simulator's own max |Φ| (for comparison only).
    pub solver_max_violation: f64,
    /// The simulator's work counts over the run (substeps, right-hand sides, projections).
    pub stats: rbkin_core::simulate::SimStats,
}

/// The integrator tolerances the benchmarks run with: chosen from the workloads' accuracy
/// target (energy drift ≤ 1e-6 over 10 s) rather than from the lecture's: rtol 1e-8 keeps
/// the drift one and a half to two orders of magnitude below the target on every workload
/// (BENCHMARKS.md), while joints are held by the projection at the Newton tolerance
/// whatever the tolerance. `SimOptions::default()` (rtol 1e-11) is what scenes, the CLI and
/// the lecture harness get.
pub fn bench_options() -> SimOptions {
    SimOptions { rtol: 1e-8, atol: 1e-10, ..SimOptions::default() }
}

/// The midpoint method's Newton tolerance in the benchmarks (m or rad), chosen from the
/// workloads' joint target (violation ≤ 1e-9 m) as [`bench_options`] is from the drift
/// target: a pin opens by the length of its two rows' residuals, at most √2 times the
/// tolerance, and the workloads measure ≤ 1.3e-10 m. The energy balance is exact at any
/// tolerance. `MidpointOptions::default()` (1e-12) is what scenes, the CLI and the lecture
/// harness get.
pub const BENCH_NEWTON_TOL: f64 = 1e-10;

/// The midpoint method as the benchmarks run it: one step per 1/240 s (no substeps), Newton
/// tolerance [`BENCH_NEWTON_TOL`], the default energy tolerance.
pub fn midpoint_options() -> SimOptions {
    midpoint_options_with(rbkin_core::midpoint::MidpointOptions { tol: BENCH_NEWTON_TOL, ..Default::default() })
}

/// [`midpoint_options`] with other tolerances (its `max_step` is set to [`DT`]).
pub fn midpoint_options_with(m: rbkin_core::midpoint::MidpointOptions) -> SimOptions {
    SimOptions { method: rbkin_core::simulate::Method::Midpoint(rbkin_core::midpoint::MidpointOptions { max_step: DT, ..m }), ..SimOptions::default() }
}

/// Steps `steps` × [`DT`] with `sim.advance(k * dt)`, reading the metrics after every step,
/// with the simulator's default options.
pub fn measure(w: &Workload, model: &Model, steps: usize) -> Result<Metrics, String> {
    measure_with(w, model, steps, SimOptions::default())
}

/// [`measure`] with given simulator options.
pub fn measure_with(w: &Workload, model: &Model, steps: usize, opts: SimOptions) -> Result<Metrics, String> {
    let meter = Meter::new(w, model)?;
    let mut sim = Simulator::new(model, opts).map_err(|e| e.to_string())?;
    let e0 = meter.energy(&sim.q, &sim.qd);
    let scale = w.energy_scale(e0);
    let mut m = Metrics { e0, energy_scale: scale, initial_joint_violation_m: meter.joint_violation(&sim.q), ..Default::default() };
    let per_second = (1.0 / DT).round() as usize;
    for k in 1..=steps {
        sim.advance(k as f64 * DT).map_err(|e| format!("step {k} (t = {} s): {e}", k as f64 * DT))?;
        let v = meter.joint_violation(&sim.q);
        if !(v <= m.max_joint_violation_m) {
            m.max_joint_violation_m = v;
            m.max_joint_violation_step = k;
        }
        m.max_joint_velocity_gap_mps = m.max_joint_velocity_gap_mps.max(meter.joint_velocity_gap(&sim.q, &sim.qd));
        let d = (meter.energy(&sim.q, &sim.qd) - e0) / scale;
        if !(d.abs() <= m.max_energy_drift) {
            m.max_energy_drift = d.abs();
            m.max_energy_drift_step = k;
        }
        m.final_energy_drift = d;
        if k % per_second == 0 {
            if let Some(th) = meter.crank_angle(&sim.q) {
                m.crank_angle_rad.push(th);
            }
        }
        m.steps = k;
    }
    m.solver_max_violation = sim.max_violation;
    m.stats = sim.stats;
    Ok(m)
}

/// Wall time of the stepping loop alone (the simulator is built before the clock starts).
pub fn time_loop(model: &Model, steps: usize, opts: SimOptions) -> Result<Duration, SolveError> {
    let mut sim = Simulator::new(model, opts)?;
    let start = Instant::now();
    for k in 1..=steps {
        sim.advance(k as f64 * DT)?;
    }
    let el = start.elapsed();
    std::hint::black_box(&sim.q);
    Ok(el)
}

/// Median of a non-empty list.
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}
