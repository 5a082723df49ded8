//! Forward dynamics with the constraints held exactly.
//!
//! This module's integrator is below; [`SimOptions::method`] can pick the
//! energy-conserving midpoint method of [`crate::midpoint`] instead, which the same
//! [`Simulator`] drives (its ledger, samples and stats are shared).
//!
//! # Scheme
//! The index-1 equations (the augmented system of [`crate::dynamics`]) give q̈(q, q̇, t).
//! The state y = [q, q̇, U] (U: the work of each ledger entry, integrated with the motion)
//! is advanced by the embedded Dormand–Prince 5(4) pair with step-size control (relative
//! tolerance [`SimOptions::rtol`]); after every accepted substep q is projected back onto
//! Φ(q, t) = 0 by Newton's method and q̇ onto Φq q̇ = −Φt, so joints stay closed to the
//! Newton tolerance instead of drifting, and high order keeps the energy error small
//! without any energy correction (the energy ledger is a check, never an input). Where
//! every body is massive and every row on, the projection is taken in the metric of M
//! (Δq = −M⁻¹ Φqᵀ S⁻¹ Φ) and reuses the factorization of the substep's last stage, which
//! was evaluated at exactly the pose being projected; elsewhere it is the minimum-norm
//! projection of [`crate::kinematics::Kinematics`].
//!
//! # Events
//! After each substep every event function g (a scene event's quantity minus its value,
//! a rolling contact's friction margin μs N − |F|, a sliding contact's slip velocity) is
//! compared with its value at the substep's start; a sign change is located by Illinois
//! iteration on the length of a single step from the substep's start, to 1e-12 s, and the
//! state is moved there before the actions run: stop, a mass change (velocities kept), an
//! impact (the impulsive form of the augmented system, every joint's impulse found), or a
//! friction regime switch (slide ↔ roll).

use crate::constraint::ConstraintKind;
use crate::dynamics::{self, Kinetics, Regime};
use crate::error::SolveError;
use crate::event::Action;
use crate::impact::{self, Contact, ContactState, ImpactFriction};
use crate::math::Vec2;
use crate::midpoint::{Midpoint, MidpointCounts, MidpointOptions};
use crate::model::{BodyId, Frame, Model};
use crate::spec::Crossing;
use indexmap::IndexMap;
use schemars::JsonSchema;
use serde::Serialize;
use std::collections::BTreeMap;

/// How the motion is integrated.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Method {
    /// Dormand–Prince 5(4) with step-size control and projection (the default: any scene,
    /// events, contacts, friction).
    #[default]
    DormandPrince,
    /// The energy-conserving implicit midpoint method of [`crate::midpoint`]: fixed steps,
    /// energy held to rounding and joints to the Newton tolerance at any step; second-order
    /// motion. For scenes of joints, drivers and loads on massive bodies, without events or
    /// contacts.
    Midpoint(MidpointOptions),
}

/// Integration settings.
#[derive(Clone, Debug)]
pub struct SimOptions {
    /// The integrator.
    pub method: Method,
    /// Relative error tolerance per substep.
    pub rtol: f64,
    /// Absolute error tolerance per substep (m, rad, m/s, rad/s).
    pub atol: f64,
    /// Most substeps in one call of [`Simulator::advance`].
    pub max_substeps: usize,
    /// Smallest step the error control may take, s; below it the motion is reported as
    /// too stiff for the explicit integrator.
    pub min_step: f64,
    /// The work budget of a run: at most [`WORK_ALLOWANCE`] substeps plus this many per
    /// simulated second since the start. A run that needs more ends with
    /// [`SolveError::TooMuchWork`] instead of running on; a scene's own
    /// `simulation.max_substeps_per_second` replaces it. The lecture's scenes need at most
    /// about 1000 per second; at the default tolerances an oscillation takes some 45 per
    /// radian, so the default of 50000 admits natural frequencies up to about 1000 rad/s (some
    /// 0.2 s of one core's work per simulated second for a mechanism of a few bodies).
    pub max_substeps_per_second: f64,
}

/// Substeps every run may take before [`SimOptions::max_substeps_per_second`] applies (a
/// start, an impact or an event may need a burst of short steps).
pub const WORK_ALLOWANCE: u64 = 2_000;

/// Substeps between two questions of [`Simulator::advance_while`]'s `keep_going`.
pub const CHUNK_SUBSTEPS: usize = 16;

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { method: Method::DormandPrince, rtol: 1e-11, atol: 1e-13, max_substeps: 1_000_000, min_step: 1e-7, max_substeps_per_second: 5e4 }
    }
}

/// An event that happened.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct EventRecord {
    /// Event name (scene events) or `"<contact> slides"` / `"<contact> rolls"`.
    pub name: String,
    /// Time, s.
    pub t: f64,
    /// What was done, action by action in the order they ran (a scene event's `actions`;
    /// one for an automatic event).
    pub actions: Vec<ActionRecord>,
    /// Total mechanical energy T + V before and after, J.
    pub energy_before: f64,
    /// After.
    pub energy_after: f64,
    /// Body angular velocities before (rad/s), by body name, for impacts.
    pub omega_before: Vec<(String, f64)>,
    /// After.
    pub omega_after: Vec<(String, f64)>,
    /// The impulse each joint applied to its first body over the whole event, N·s (world),
    /// by joint name (the sum over its actions), and an impact action's strike as
    /// `"impact"`: every joint that holds, where an action applies impulses (impacts,
    /// added joints, set velocities); empty where none does.
    #[schemars(with = "BTreeMap<String, [f64; 2]>")]
    pub impulses: IndexMap<String, [f64; 2]>,
    /// For impacts: the momentum account (of the event's last impact), else `null`.
    pub impact: Option<ImpactRecord>,
    /// How the event's function crossed zero: `rising` or `falling` (for a contact's
    /// automatic event, the function of its regime: the friction margin or the normal force
    /// falling through zero, the gap closing), or `null` where none was located.
    #[schemars(extend("enum" = ["rising", "falling", null]))]
    pub direction: Option<&'static str>,
}

/// One action of an event and what it changed.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ActionRecord {
    /// The action: `stop`, `set_mass`, `impact`, `add_joint`, `remove_joint`,
    /// `set_velocity` (a scene event's), or for an automatic event of a contact `impact`
    /// (it bounces or closes), `touch` (it is reached already separating), `open`, `regime`
    /// (slide ↔ roll).
    #[schemars(extend("enum" = ["stop", "set_mass", "impact", "add_joint", "remove_joint", "set_velocity", "touch", "open", "regime"]))]
    pub kind: &'static str,
    /// The joint it adds or removes, or the contact of an automatic event, else `null`.
    pub joint: Option<String>,
    /// The body whose mass or velocity it sets, or that strikes, else `null`.
    pub body: Option<String>,
    /// What was done, in words.
    pub description: String,
    /// The impulse each joint applied to its first body in this action, N·s (world), by
    /// joint name, and an impact's strike as `"impact"` (empty for actions without one).
    #[schemars(with = "BTreeMap<String, [f64; 2]>")]
    pub impulses: IndexMap<String, [f64; 2]>,
    /// Total mechanical energy T + V before this action, J.
    pub energy_before: f64,
    /// Total mechanical energy T + V after this action, J.
    pub energy_after: f64,
    /// For `set_velocity`: the body's velocity before, as set and as the joints made it,
    /// else `null`.
    pub velocity: Option<VelocityChange>,
}

/// A body's velocity [v_x, v_y, ω] (m/s, rad/s; v of its frame origin, G where it has a
/// mass) through a `set_velocity` action.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct VelocityChange {
    /// Before the action.
    pub before: [f64; 3],
    /// As the action sets it.
    pub set: [f64; 3],
    /// After the joints' impulses made it fit them.
    pub after: [f64; 3],
}

/// The momentum account of an impact (positions do not change during it).
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ImpactRecord {
    /// The coefficient of restitution applied (0 for the plastic closure of a contact).
    pub restitution: f64,
    /// The striking point `"body.point"` of a scene's impact event, or `null` (a contact).
    pub point: Option<String>,
    /// Where the striking point is, m (world).
    pub position: [f64; 2],
    /// The impact's unit normal (the event's `normal`; for a contact, out of the line or
    /// circle toward the body).
    pub normal: [f64; 2],
    /// Velocity of the striking point along `normal` relative to the struck body's
    /// material point there, before the impact, m/s.
    pub normal_velocity_before: f64,
    /// After: −e times the value before.
    pub normal_velocity_after: f64,
    /// The point O about which angular momenta and impulses are taken: the first pin of a
    /// moving body to the ground (a pivot), else the origin, m.
    pub about: [f64; 2],
    /// The pin at `about`, or `null` (the origin).
    pub about_joint: Option<String>,
    /// Σ m v_G before, kg·m/s.
    pub linear_momentum_before: [f64; 2],
    /// After.
    pub linear_momentum_after: [f64; 2],
    /// Σ (I_G ω + (r_G − O) × m v_G) before, kg·m²/s.
    pub angular_momentum_before: f64,
    /// After.
    pub angular_momentum_after: f64,
    /// Kinetic energy before, J.
    pub kinetic_energy_before: f64,
    /// After.
    pub kinetic_energy_after: f64,
    /// The impulse of everything outside the mechanism (the joints to the ground, the
    /// struck ground) on its moving bodies, N·s: the sum of every joint's and the strike's
    /// impulse on every moving body (internal ones cancel).
    pub external_impulse: [f64; 2],
    /// Its angular impulse about O (couples of the joints included), N·m·s.
    pub external_angular_impulse: f64,
    /// How restitution was applied ([`crate::impact`]): `poisson` (the restitution impulse
    /// of each compressed contact is e times its compression impulse), `poisson without
    /// friction` (friction during restitution would have made the impact gain energy),
    /// `none` (plastic, or even that would have gained).
    #[schemars(extend("enum" = ["poisson", "poisson without friction", "none"]))]
    pub restitution_law: &'static str,
    /// Every contact that took part: the striking point first (`"impact"` for a scene's
    /// impact event, else the contact's name), then each closed one-sided contact.
    pub contacts: Vec<ContactImpulse>,
}

/// What one contact did in an impact.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ContactImpulse {
    /// `"impact"` (a scene event's striking point) or the contact's name.
    pub contact: String,
    /// `open` (it took no impulse and separates), `stick` (no slip after), `slide`.
    #[schemars(extend("enum" = ["open", "stick", "slide"]))]
    pub state: &'static str,
    /// Normal impulse on the striking/wheel side, N·s (≥ 0: contacts only push).
    pub normal_impulse: f64,
    /// Tangential (friction) impulse along the contact's tangent, N·s.
    pub tangential_impulse: f64,
    /// Normal velocity after (≥ 0: separating), m/s.
    pub normal_velocity_after: f64,
    /// Slip velocity along the tangent after, m/s.
    pub slip_after: f64,
}

/// The point that strikes in an impact: a scene event's point, or a one-sided contact
/// (`contact`) closing.
#[derive(Clone, Copy, Debug)]
struct Strike {
    body: BodyId,
    local: Vec2,
    n: Vec2,
    u: Vec2,
    e: f64,
    surface: BodyId,
    friction: ImpactFriction,
    contact: Option<usize>,
}

/// The impulse of each joint on its first body (and of the strike, `"impact"`), N·s.
type Impulses = Vec<(String, [f64; 2])>;

/// Linear and angular momentum of the mechanism.
#[derive(Clone, Copy, Debug, Serialize, JsonSchema)]
pub struct Momentum {
    /// Σ m v_G, kg·m/s.
    pub linear: [f64; 2],
    /// Σ (I_G ω + r_G × m v_G) about the origin, kg·m²/s.
    pub angular_origin: f64,
}

/// The energy account at an instant: T + V_g + V_e − ΣU = E(0) up to the residual.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Energy {
    /// Kinetic energy, J.
    pub kinetic: f64,
    /// Gravitational potential energy (zero at y = 0 for downward gravity), J.
    pub gravity: f64,
    /// Elastic energy of each spring, J.
    pub elastic: Vec<(String, f64)>,
    /// Work done so far by each non-conservative load, driver, sliding contact and event, J.
    pub work: Vec<(String, f64)>,
    /// Impulse of each load since t = 0: [∫F_x dt, ∫F_y dt] on its first body (N·s) and the
    /// angular impulse about the origin (N·m·s).
    pub impulse: Vec<(String, [f64; 3])>,
    /// (T + V) − (T₀ + V₀) − ΣU: zero for an exact solution, J.
    pub residual: f64,
}

/// One sample of a run.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Sample {
    /// s.
    pub t: f64,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities.
    pub qd: Vec<f64>,
    /// Accelerations q̈ of the dynamics at this state (x_G, y_G: m/s²; α: rad/s²).
    pub qdd: Vec<f64>,
    /// Linear and angular momentum, with the masses of this instant.
    pub momentum: Momentum,
    /// Energy ledger.
    pub energy: Energy,
    /// Largest |Φ| of any joint or driver so far (m or rad).
    pub max_violation: f64,
}

/// Why the midpoint method cannot run `model` with these options, if it cannot.
fn midpoint_unsupported(model: &Model, mass: &[[f64; 3]], opts: &MidpointOptions) -> Option<String> {
    if !(opts.max_step > 0.0 && opts.max_step.is_finite() && opts.tol > 0.0) {
        return Some(format!("a step of {} s and a tolerance of {}", opts.max_step, opts.tol));
    }
    if let Some((_, b)) = model.moving_bodies().zip(mass).find(|(_, m)| !(m[0] > 0.0 && m[2] > 0.0)).map(|(b, _)| b) {
        return Some(format!("body {} without mass or moment of inertia", b.name));
    }
    if let Some(e) = model.events.first() {
        return Some(format!("event {}", e.name));
    }
    if let Some(&row) = model.redundant_rows.first() {
        let ci = dynamics::row_offsets(model).partition_point(|o| *o <= row).saturating_sub(1);
        return Some(format!("redundant constraint {} (its Newton matrix is singular)", model.constraints[ci].name));
    }
    model.constraints.iter().find_map(|c| match c.kind.contact_law() {
        Some(law) if law.friction.is_some() => Some(format!("rolling contact {} with friction", c.name)),
        Some(law) if law.restitution.is_some() => Some(format!("one-sided contact {}", c.name)),
        _ => None,
    })
}

/// A ledger entry: what does work.
#[derive(Clone, Debug, PartialEq)]
enum Entry {
    Load(usize),
    Constraint(usize),
    Event(String),
}

impl Entry {
    /// This entry's value among per-load and per-constraint values (powers or works);
    /// events are entered when they fire, never integrated.
    fn of(&self, load: &[f64], constraint: &[f64]) -> f64 {
        match self {
            Entry::Load(k) => load[*k],
            Entry::Constraint(k) => constraint[*k],
            Entry::Event(_) => 0.0,
        }
    }
}

/// The ledger's part of the state derivative: the power of each entry, then the impulse
/// rates of each load.
fn write_rates(tail: &mut [f64], entries: &[Entry], load_power: &[f64], constraint_power: &[f64], impulse_rates: &[[f64; 3]]) {
    for (t, e) in tail.iter_mut().zip(entries) {
        *t = e.of(load_power, constraint_power);
    }
    for (t, r) in tail[entries.len()..].chunks_exact_mut(3).zip(impulse_rates) {
        t.copy_from_slice(r);
    }
}

/// A simulation in progress.
pub struct Simulator<'m> {
    kin: Kinetics<'m>,
    opts: SimOptions,
    /// Time, s.
    pub t: f64,
    /// Coordinates.
    pub q: Vec<f64>,
    /// Velocities.
    pub qd: Vec<f64>,
    entries: Vec<Entry>,
    names: Vec<String>,
    work: Vec<f64>,
    impulse: Vec<[f64; 3]>,
    e0: f64,
    h: f64,
    /// Largest |Φ| seen after any substep.
    pub max_violation: f64,
    /// Events that happened.
    pub events: Vec<EventRecord>,
    /// True once a stop action has run.
    pub stopped: bool,
    /// Stop after the first event (scene or automatic, such as `"C opens"`) of this name
    /// has happened and acted.
    pub stop_after: Option<String>,
    skip: Vec<bool>,
    /// Counted crossings of each scene event so far (those after its `after`).
    counts: Vec<u32>,
    /// The scene's events measure accelerations or the report: event values need a solved
    /// state (and the structure, for the report).
    event_state: Option<Option<crate::Structure>>,
    /// Direction of the crossing being fired.
    firing: Option<Crossing>,
    /// After a bounce, the next substep is kept within the rebound's rise (half its flight),
    /// so a landing cannot hide inside the substep during which the slot is not watched.
    h_cap: Option<f64>,
    /// Open contacts an impact closed, with the instant: their own crossing, located at
    /// that instant, must not then open them again.
    closed_by_impact: Vec<(usize, f64)>,
    /// Work counts since the start (for benchmarks and profiles).
    pub stats: SimStats,
    /// False when the model has no event function that can cross (no scene event, no
    /// contact with friction or a one-sided contact): then none is evaluated.
    watch: bool,
    /// Runge–Kutta stages k1 … k7, the stage state and the substep's start state.
    ks: Vec<Y>,
    yi: Y,
    y0: Y,
    /// (t, y) at which ks[0] is the derivative, if it is current.
    k1_at: Option<f64>,
    k1_y: Y,
    /// Per-evaluation outputs of the kinetics: load power, load impulse rates, constraint power.
    lp: Vec<f64>,
    rates: Vec<[f64; 3]>,
    cp: Vec<f64>,
    /// The midpoint method's workspace, when it is the method.
    mid: Option<Box<Midpoint>>,
    /// The component of (q, q̇) with the largest scaled error in the last substep.
    err_worst: usize,
}

/// Work done by a [`Simulator`] so far.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct SimStats {
    /// Runge–Kutta substeps tried (accepted and rejected, event location excluded).
    pub substeps: u64,
    /// Of them rejected by the error control.
    pub rejected: u64,
    /// Right-hand sides evaluated (one kinetics solve each).
    pub rhs: u64,
    /// Projections onto the constraints.
    pub projections: u64,
    /// The midpoint method's Newton iterations, matrices and split steps (zero for
    /// Dormand–Prince; its steps are counted as substeps).
    pub midpoint: MidpointCounts,
}

type Y = Vec<f64>;

impl<'m> Simulator<'m> {
    /// Starts from the scene's assembled pose and its initial velocities made consistent.
    pub fn new(model: &'m Model, mut opts: SimOptions) -> Result<Self, SolveError> {
        let model = model.for_simulation();
        if let Some(b) = model.sim_budget {
            opts.max_substeps_per_second = b;
        }
        let mut kin = Kinetics::new(model);
        let mut q = model.q0.clone();
        kin.kinematics().assemble(&mut q, 0.0)?;
        let qd = initial_velocities(&mut kin, &q)?;
        let mut entries = Vec::new();
        let mut names = Vec::new();
        for (k, l) in model.loads.iter().enumerate() {
            if !l.is_conservative() {
                entries.push(Entry::Load(k));
                names.push(l.name.clone());
            }
        }
        for (k, c) in model.constraints.iter().enumerate() {
            let has_work = c.kind.is_driver() || c.kind.contact_law().is_some_and(|l| l.friction.is_some());
            if has_work {
                entries.push(Entry::Constraint(k));
                names.push(c.name.clone());
            }
        }
        let work = vec![0.0; entries.len()];
        let nev = model.events.len() + 2 * model.constraints.len();
        let mut s = Simulator {
            kin,
            opts,
            t: 0.0,
            q,
            qd,
            entries,
            names,
            work,
            impulse: vec![[0.0; 3]; model.loads.len()],
            e0: 0.0,
            h: 1e-3,
            max_violation: 0.0,
            events: Vec::new(),
            stopped: false,
            stop_after: None,
            skip: vec![false; nev],
            counts: vec![0; model.events.len()],
            event_state: if model.events.iter().any(|e| e.quantity.needs_report()) {
                Some(crate::kinematics::structure(model, &model.q0).ok())
            } else if model.events.iter().any(|e| matches!(e.quantity, crate::event::Quantity::Alpha(_) | crate::event::Quantity::Acceleration { .. })) {
                Some(None)
            } else {
                None
            },
            firing: None,
            h_cap: None,
            closed_by_impact: Vec::new(),
            stats: SimStats::default(),
            watch: !model.events.is_empty() || model.constraints.iter().any(|c| c.kind.contact_law().is_some_and(|l| l.has_events())),
            ks: vec![Vec::new(); 7],
            yi: Vec::new(),
            y0: Vec::new(),
            k1_at: None,
            k1_y: Vec::new(),
            lp: vec![0.0; model.loads.len()],
            rates: vec![[0.0; 3]; model.loads.len()],
            cp: vec![0.0; model.constraints.len()],
            mid: None,
            err_worst: 0,
        };
        if let Method::Midpoint(mo) = s.opts.method {
            if let Some(what) = midpoint_unsupported(model, &s.kin.mass, &mo) {
                return Err(SolveError::Unsupported { what, method: "the energy-conserving midpoint method".into() });
            }
        }
        let sol = s.kin.solve_settled(&s.q, &s.qd, 0.0)?;
        if let Method::Midpoint(mo) = s.opts.method {
            let mut mid = Midpoint::new(model, &s.kin.mass, mo)?;
            mid.seed(&sol.qdd, &sol.lambda);
            s.mid = Some(Box::new(mid));
        }
        s.e0 = s.mechanical_energy();
        s.max_violation = s.violation()?;
        Ok(s)
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.kin.model()
    }

    /// The model of the joints that hold now, for reports of this instant: the scene's
    /// constraints and those events have added, less those not added yet or removed, each
    /// placed as it was switched on. `None` while that is the scene's own model (no event
    /// has changed a joint).
    pub fn holding_model(&mut self) -> Option<Model> {
        let m = self.model();
        if m.added == 0 && self.kin.active.iter().all(|a| *a) {
            return None;
        }
        let active = self.kin.active.clone();
        let kin = self.kin.kinematics();
        let mut out = m.clone();
        out.constraints = m
            .constraints
            .iter()
            .enumerate()
            .filter(|(ci, _)| active[*ci])
            .map(|(ci, c)| crate::constraint::Constraint { name: c.name.clone(), kind: kin.kind(ci).clone() })
            .collect();
        // Redundant rows keep their indices while every constraint before the added ones holds.
        let n = m.constraints.len() - m.added;
        if !active[..n].iter().all(|a| *a) {
            out.redundant_rows.clear();
        }
        out.added = 0;
        out.simulated = None;
        Some(out)
    }

    /// The kinetics (masses, regimes) in their current state.
    pub fn kinetics(&mut self) -> &mut Kinetics<'m> {
        self.k1_at = None;
        if let Some(m) = self.mid.as_mut() {
            m.reset();
        }
        &mut self.kin
    }

    /// T + V_g + V_e now.
    pub fn mechanical_energy(&self) -> f64 {
        let e = self.energy();
        e.kinetic + e.gravity + e.elastic.iter().map(|x| x.1).sum::<f64>()
    }

    /// The energy account now.
    pub fn energy(&self) -> Energy {
        let f = self.kin.frames(&self.q, &self.qd);
        let m = &self.kin.mass;
        let elastic: Vec<(String, f64)> = self.model().loads.iter().filter(|l| l.is_conservative()).map(|l| (l.name.clone(), l.potential(&f))).collect();
        let kinetic = dynamics::kinetic_energy(m, &self.qd);
        let gravity = dynamics::gravity_potential(m, self.model().gravity, &self.q);
        let u: f64 = self.work.iter().sum();
        let e = kinetic + gravity + elastic.iter().map(|x| x.1).sum::<f64>();
        Energy {
            kinetic,
            gravity,
            elastic,
            work: self.names.iter().cloned().zip(self.work.iter().cloned()).collect(),
            impulse: self.model().loads.iter().map(|l| l.name.clone()).zip(self.impulse.iter().cloned()).collect(),
            residual: e - self.e0 - u,
        }
    }

    /// A sample of the current state. Its accelerations are the derivative the next step
    /// of Dormand–Prince starts from (computed here if it is not current).
    pub fn sample(&mut self) -> Result<Sample, SolveError> {
        self.current_k1()?;
        let n = self.q.len();
        let m = &self.kin.mass;
        let p = dynamics::linear_momentum(m, &self.qd);
        Ok(Sample {
            t: self.t,
            q: self.q.clone(),
            qd: self.qd.clone(),
            qdd: self.ks[0][n..2 * n].to_vec(),
            momentum: Momentum { linear: [p.x, p.y], angular_origin: dynamics::angular_momentum(m, &self.q, &self.qd, Vec2::zeros()) },
            energy: self.energy(),
            max_violation: self.max_violation,
        })
    }

    /// The current state with its accelerations (a [`crate::State`] for reports).
    pub fn state(&mut self) -> Result<crate::State, SolveError> {
        let sol = self.kin.solve_settled(&self.q, &self.qd, self.t)?;
        Ok(crate::State { t: self.t, q: self.q.clone(), qd: self.qd.clone(), qdd: sol.qdd, dof: 0 })
    }

    fn violation(&mut self) -> Result<f64, SolveError> {
        let (q, t) = (self.q.clone(), self.t);
        let rows = self.kin.kinematics().eval(&q, &[], t)?;
        Ok(rows.iter().map(|r| r.phi.abs()).fold(0.0, f64::max))
    }

    /// dy/dt = [q̇, q̈, P] at (t, y), written into `d` (of y's length).
    fn deriv_into(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), SolveError> {
        let n = self.q.len();
        let (q, qd) = (&y[..n], &y[n..2 * n]);
        self.stats.rhs += 1;
        d[..n].copy_from_slice(qd);
        let (head, tail) = d[n..].split_at_mut(n);
        if self.kin.accel_into(q, qd, t, head, &mut self.lp, &mut self.rates, &mut self.cp)? {
            write_rates(tail, &self.entries, &self.lp, &self.cp, &self.rates);
            return Ok(());
        }
        let sol = self.kin.solve(q, qd, t)?;
        head.copy_from_slice(&sol.qdd);
        write_rates(tail, &self.entries, &sol.load_power, &sol.constraint_power, &sol.load_impulse_rate);
        Ok(())
    }

    /// ks[0] = dy/dt at the current state (kept from the end of the last substep when the
    /// state has not changed since).
    fn current_k1(&mut self) -> Result<(), SolveError> {
        let mut y = std::mem::take(&mut self.yi);
        self.pack_into(&mut y);
        if self.k1_at == Some(self.t) && self.k1_y == y && self.ks[0].len() == y.len() {
            self.yi = y;
            return Ok(());
        }
        let mut k1 = std::mem::take(&mut self.ks[0]);
        k1.resize(y.len(), 0.0);
        let r = self.deriv_into(self.t, &y, &mut k1);
        self.ks[0] = k1;
        r?;
        self.k1_at = Some(self.t);
        self.k1_y.clone_from(&y);
        self.yi = y;
        Ok(())
    }

    fn pack_into(&self, y: &mut Y) {
        y.clear();
        y.extend_from_slice(&self.q);
        y.extend_from_slice(&self.qd);
        y.extend_from_slice(&self.work);
        for i in &self.impulse {
            y.extend_from_slice(i);
        }
    }

    fn pack(&self) -> Y {
        let mut y = self.q.clone();
        y.extend_from_slice(&self.qd);
        y.extend_from_slice(&self.work);
        for i in &self.impulse {
            y.extend_from_slice(i);
        }
        y
    }

    fn unpack(&mut self, y: &[f64]) {
        let n = self.q.len();
        let w = self.work.len();
        self.q.copy_from_slice(&y[..n]);
        self.qd.copy_from_slice(&y[n..2 * n]);
        self.work.copy_from_slice(&y[2 * n..2 * n + w]);
        for (k, i) in self.impulse.iter_mut().enumerate() {
            i.copy_from_slice(&y[2 * n + w + 3 * k..2 * n + w + 3 * k + 3]);
        }
    }

    /// One Dormand–Prince 5(4) step of size h from (t0, y0) (`self.y0`) with derivative
    /// k1 (`self.ks[0]`) at its start. Leaves the 5th-order result in `self.yi` and its
    /// derivative in `self.ks[6]`; returns the error estimate's scaled norm.
    fn dp_step(&mut self, t: f64, h: f64) -> Result<f64, SolveError> {
        const C: [f64; 6] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
        const A: [[f64; 6]; 6] = [
            [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
            [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
            [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
            [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
            [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
        ];
        const E: [f64; 7] = [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
        let y = std::mem::take(&mut self.y0);
        let mut k = std::mem::take(&mut self.ks);
        let mut yi = std::mem::take(&mut self.yi);
        let len = y.len();
        yi.resize(len, 0.0);
        let mut result = Ok(());
        for s in 0..6 {
            yi.copy_from_slice(&y);
            for (j, kj) in k[..=s].iter().enumerate() {
                let a = h * A[s][j];
                if a != 0.0 {
                    for (v, kx) in yi.iter_mut().zip(kj) {
                        *v += a * kx;
                    }
                }
            }
            k[s + 1].resize(len, 0.0);
            let (done, next) = k.split_at_mut(s + 1);
            let _ = done;
            result = self.deriv_into(t + C[s] * h, &yi, &mut next[0]);
            if result.is_err() {
                break;
            }
        }
        // yi now holds the 5th-order solution (row 6 of A is the b vector; FSAL).
        let n2 = 2 * self.q.len();
        let mut err: f64 = 0.0;
        if result.is_ok() {
            let (atol, rtol) = (self.opts.atol, self.opts.rtol);
            for x in 0..n2 {
                let e = E[0] * k[0][x] + E[2] * k[2][x] + E[3] * k[3][x] + E[4] * k[4][x] + E[5] * k[5][x] + E[6] * k[6][x];
                let sc = atol + rtol * y[x].abs().max(yi[x].abs());
                let ex = (h * e / sc).abs();
                if !(ex <= err) {
                    err = ex;
                    self.err_worst = x;
                }
            }
        }
        self.y0 = y;
        self.ks = k;
        self.yi = yi;
        result.map(|_| err)
    }

    /// Projects q onto Φ = 0 and q̇ onto Φq q̇ = −Φt at the current time: in the metric
    /// of M where every body is massive and every row on ([`Kinetics::project_into`],
    /// which returns the largest |Φ| left), otherwise minimum-norm by [`Kinematics`].
    ///
    /// [`Kinematics`]: crate::kinematics::Kinematics
    fn project(&mut self) -> Result<Option<f64>, SolveError> {
        let t = self.t;
        self.stats.projections += 1;
        if let Some(res) = self.kin.project_into(&mut self.q, &mut self.qd, t)? {
            return Ok(Some(res));
        }
        let mut q = self.q.clone();
        self.kin.kinematics().assemble(&mut q, t)?;
        let mut qd = self.qd.clone();
        self.kin.kinematics().velocity(&q, &mut qd, t)?;
        self.q = q;
        self.qd = qd;
        Ok(None)
    }

    /// Event functions now: scene events, then two per constraint: a rolling contact's
    /// friction margin μs N − |F| (or a sliding one's slip speed), and a one-sided contact's
    /// normal force while closed (or its gap while open).
    fn event_values(&mut self) -> Result<Vec<f64>, SolveError> {
        let model = self.model();
        let (f, mut g) = match self.event_state.clone() {
            None => {
                let f = self.kin.frames(&self.q, &self.qd);
                let g: Vec<f64> = model.events.iter().map(|e| e.quantity.measure(&f, self.t) - e.equals).collect();
                (f, g)
            }
            Some(structure) => {
                // A copy of the kinetics with this instant's masses and regimes: reading a
                // report settles regimes, which must not touch the run's own (a switch is
                // an event of its own, fired and recorded where it crosses).
                let mut kin = Kinetics::new(model);
                kin.mass = self.kin.mass.clone();
                kin.regimes = self.kin.regimes.clone();
                kin.separated = self.kin.separated.clone();
                kin.active = self.kin.active.clone();
                kin.kinematics().copy_switches(self.kin.kinematics());
                let sol = kin.solve(&self.q, &self.qd, self.t)?;
                let st = crate::State { t: self.t, q: self.q.clone(), qd: self.qd.clone(), qdd: sol.qdd, dof: 0 };
                let f = st.frames(model.bodies.len());
                let mut json: Option<serde_json::Value> = None;
                let mut g = Vec::with_capacity(model.events.len());
                for e in &model.events {
                    let v = e.quantity.measure_with(&f, self.t, || -> Result<serde_json::Value, SolveError> {
                        if json.is_none() {
                            let mut r = crate::report::build(
                                model,
                                structure
                                    .as_ref()
                                    .ok_or_else(|| SolveError::Unknown { what: "structure of the drawn pose".into(), name: "(not determined)".into() })?,
                                &st,
                            );
                            r.kinetics = Some(crate::report::kinetics(model, &st, &mut kin)?);
                            json = Some(crate::path::report_json(&r).map_err(|e| SolveError::NotFinite { t: st.t, what: e.to_string() })?);
                        }
                        Ok(json.clone().unwrap_or_default())
                    })?;
                    g.push(v - e.equals);
                }
                (self.kin.frames(&self.q, &self.qd), g)
            }
        };
        let need_forces = model.constraints.iter().any(|c| c.kind.contact_law().is_some_and(|l| l.has_events()));
        let sol = if need_forces { Some(self.kin.solve(&self.q, &self.qd, self.t)?) } else { None };
        let offsets = self.kin.offsets.clone();
        for (ci, c) in model.constraints.iter().enumerate() {
            if !self.kin.active[ci] {
                // A joint that does not hold (not added yet, or removed) has no events.
                g.extend([1.0, 1.0]);
                continue;
            }
            let open = self.kin.separated[ci];
            let law = c.kind.contact_law();
            let friction = match (law.and_then(|l| l.friction), &sol, open) {
                (Some(fr), Some(sol), false) => {
                    let o = offsets[ci];
                    match (self.kin.regimes[ci], law, c.kind.contact_geometry(&f)) {
                        (Regime::Rolling, Some(law), _) => fr.mu_static * law.normal(&sol.lambda, o).max(0.0) - law.friction_force(&sol.lambda, o).abs(),
                        (Regime::Sliding { sigma }, _, Some(g)) => -sigma * g.slip(&f),
                        _ => 1.0,
                    }
                }
                _ => 1.0,
            };
            let contact = match (&sol, open) {
                (Some(sol), false) => self.kin.normal_force(ci, sol).unwrap_or(1.0),
                (_, true) => self.kin.gap(ci, &f).map(|x| x.0).unwrap_or(1.0),
                _ => 1.0,
            };
            g.push(friction);
            g.push(contact);
        }
        Ok(g)
    }

    /// The longest substep that cannot carry the body of an open one-sided contact on a
    /// curved surface through it between two looks at its gap (which a line cannot be
    /// without the normal velocity reversing, so lines are not limited): the wheel's centre
    /// may move, relative to the surface, by the gap plus a tenth of the smaller of the two
    /// radii. With v the relative speed and A a bound of the accelerations there, the step
    /// is the root of v h + ½ A h² = D: h = 2D / (v + √(v² + 2 A D)). ks[0] holds q̈ now.
    fn open_contact_step(&self) -> f64 {
        if !self.kin.separated.iter().any(|s| *s) {
            return f64::INFINITY;
        }
        let model = self.model();
        let n = self.q.len();
        let qdd = self.ks[0].get(n..2 * n).filter(|_| self.k1_at == Some(self.t));
        let f = self.kin.frames(&self.q, &self.qd);
        let mut h = f64::INFINITY;
        for (ci, c) in model.constraints.iter().enumerate() {
            if !self.kin.separated[ci] {
                continue;
            }
            let Some(g) = c.kind.contact_geometry(&f).filter(|g| g.surface_radius.is_finite()) else { continue };
            let centre = g.point + g.n * g.radius;
            let speed = |b: BodyId| crate::constraint::field_velocity(&f[b.0], centre);
            let v = (speed(g.body) - speed(g.surface)).norm();
            let acc = |b: BodyId| match (b.col(), qdd) {
                (Some(col), Some(a)) => {
                    let rho = (centre - f[b.0].r).norm();
                    a[col].hypot(a[col + 1]) + a[col + 2].abs() * rho + f[b.0].omega.powi(2) * rho
                }
                _ => 0.0,
            };
            let a = acc(g.body) + acc(g.surface);
            let reach = if g.radius > 0.0 { g.radius.min(g.surface_radius) } else { g.surface_radius };
            let d = g.gap.max(0.0) + 0.1 * reach;
            let hc = 2.0 * d / (v + (v * v + 2.0 * a * d).sqrt());
            if hc.is_finite() && hc > 0.0 {
                h = h.min(hc);
            }
        }
        h
    }

    /// Advances to time `t_end` (or to a stop event), locating events on the way.
    pub fn advance(&mut self, t_end: f64) -> Result<(), SolveError> {
        self.advance_while(t_end, &mut || true).map(|_| ())
    }

    /// [`Simulator::advance`] in parts: `keep_going()` is asked before every
    /// [`CHUNK_SUBSTEPS`] substeps, and where it answers `false` the run pauses there, at a
    /// consistent state between substeps (`Ok(false)`; a later call goes on from it, with
    /// the same steps as one call would take). `Ok(true)`: `t_end` (or a stop) was reached.
    /// A page gives it a deadline so that no frame's work blocks it. The midpoint method's
    /// fixed steps are not divided: it always runs to `t_end`.
    pub fn advance_while(&mut self, t_end: f64, keep_going: &mut dyn FnMut() -> bool) -> Result<bool, SolveError> {
        if self.mid.is_some() {
            return self.advance_midpoint(t_end).map(|_| true);
        }
        let mut substeps = 0;
        self.current_k1()?;
        while self.t < t_end && !self.stopped {
            if substeps % CHUNK_SUBSTEPS == 0 && substeps > 0 && !keep_going() {
                return Ok(false);
            }
            substeps += 1;
            if substeps > self.opts.max_substeps {
                return Err(SolveError::Stiff { t: self.t, h_min: self.opts.min_step, held_by: self.held_by() });
            }
            self.check_work()?;
            let h = self.h.min(t_end - self.t).min(self.h_cap.take().unwrap_or(f64::INFINITY)).min(self.open_contact_step());
            let mut y0 = std::mem::take(&mut self.y0);
            self.pack_into(&mut y0);
            self.y0 = y0;
            let t0 = self.t;
            let g0 = if self.watch { self.event_values()? } else { Vec::new() };
            self.stats.substeps += 1;
            let err = match self.dp_step(t0, h) {
                Ok(r) => r,
                Err(_) if h > self.opts.min_step => {
                    self.stats.rejected += 1;
                    self.h = h * 0.25;
                    continue;
                }
                Err(e) => return Err(e),
            };
            if !(err <= 1.0) {
                self.stats.rejected += 1;
                self.h = h * (0.9 * err.powf(-0.2)).clamp(0.1, 0.5);
                if self.h < self.opts.min_step && h < t_end - t0 {
                    return Err(SolveError::Stiff { t: t0, h_min: self.opts.min_step, held_by: self.held_by() });
                }
                continue;
            }
            let grow = if err > 0.0 { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) } else { 5.0 };
            let t1 = if h == t_end - t0 { t_end } else { t0 + h };
            let y1 = std::mem::take(&mut self.yi);
            self.unpack(&y1);
            self.yi = y1;
            self.t = t1;
            let mut residual = self.project()?;
            if self.watch {
                let g1 = self.event_values()?;
                // The first crossing in (t0, t1] that acts; the scene events' crossings that
                // do not act yet (before their `after`, or before their `occurrence`) and
                // come before it are counted.
                let nev = self.model().events.len();
                let mut acting: Vec<(usize, f64, Crossing)> = Vec::new();
                let mut passed: Vec<(usize, f64)> = Vec::new();
                for (k, (a, b)) in g0.iter().zip(&g1).enumerate() {
                    if self.skip[k] {
                        continue;
                    }
                    let dir = if k < nev { self.model().events[k].direction } else { Crossing::Falling };
                    if crate::event::crosses(dir, *a, *b) {
                        let tk = self.locate(t0, h, k, *a, *b)?;
                        // Locating ran trial steps over the stages: the substep's last stage
                        // no longer starts the next one.
                        residual = None;
                        let sense = if *a < 0.0 { Crossing::Rising } else { Crossing::Falling };
                        if k < nev {
                            let ev = &self.model().events[k];
                            if tk <= ev.after {
                                continue;
                            }
                            if self.counts[k] + 1 < ev.occurrence {
                                passed.push((k, tk));
                                continue;
                            }
                        }
                        acting.push((k, tk, sense));
                    }
                }
                // The earliest crossing acts, and with it every crossing located at the same
                // instant (a user event on the very quantity a contact switches on, say):
                // each is fired in turn there, so none is lost when integration restarts
                // from a state where its function already sits at zero.
                acting.sort_by(|x, y| x.1.total_cmp(&y.1));
                let first_t = acting.first().map(|f| f.1);
                let same = |tk: f64, t: f64| tk - t <= 1e-10 * (1.0 + t.abs());
                for (k, tk) in passed {
                    if first_t.map(|t| tk <= t).unwrap_or(true) {
                        self.counts[k] += 1;
                    }
                }
                self.skip.iter_mut().for_each(|s| *s = false);
                if let Some(tk) = first_t {
                    // Move to the event.
                    self.dp_step(t0, tk - t0)?;
                    let yk = std::mem::take(&mut self.yi);
                    self.unpack(&yk);
                    self.yi = yk;
                    self.t = tk;
                    self.project()?;
                    for &(k, _, sense) in acting.iter().take_while(|a| same(a.1, tk)) {
                        if k < nev {
                            self.counts[k] += 1;
                        }
                        self.firing = Some(sense);
                        self.fire(k)?;
                        self.skip[k] = true;
                    }
                    residual = None;
                }
            }
            let v = match residual {
                Some(r) => r,
                None => self.violation()?,
            };
            self.max_violation = self.max_violation.max(v);
            self.check_friction()?;
            self.h = (h * grow).max(1e-9);
            if residual.is_some() {
                // First same as last: the last stage, evaluated at the pose just projected
                // (the projection moved it by the Newton tolerance and the velocities by the
                // integration error), starts the next substep.
                self.ks.swap(0, 6);
                let mut y = std::mem::take(&mut self.k1_y);
                self.pack_into(&mut y);
                self.k1_y = y;
                self.k1_at = Some(self.t);
            } else {
                self.k1_at = None;
                self.current_k1()?;
            }
        }
        Ok(true)
    }

    /// Stops a run that has taken more substeps than its budget allows by now
    /// ([`SimOptions::max_substeps_per_second`]).
    fn check_work(&self) -> Result<(), SolveError> {
        let done = self.stats.substeps;
        let allowed = WORK_ALLOWANCE as f64 + self.opts.max_substeps_per_second * self.t.max(0.0);
        if (done as f64) < allowed {
            return Ok(());
        }
        Err(SolveError::TooMuchWork {
            t: self.t,
            substeps: done,
            per_second: self.opts.max_substeps_per_second,
            step: self.h,
            rejected: self.stats.rejected as f64 / done.max(1) as f64,
            held_by: self.held_by(),
        })
    }

    /// Names the coordinate whose error estimate limited the last substep ("the angular
    /// velocity of disk2").
    fn held_by(&self) -> String {
        let n = self.q.len();
        let (x, rate) = if self.err_worst < n { (self.err_worst, false) } else { (self.err_worst - n, true) };
        let body = self.model().bodies.get(x / 3 + 1).map(|b| b.name.as_str()).unwrap_or("?");
        let what = match (x % 3, rate) {
            (0, false) => "the x position",
            (1, false) => "the y position",
            (2, false) => "the angle",
            (0, true) => "the x velocity",
            (1, true) => "the y velocity",
            _ => "the angular velocity",
        };
        format!("{what} of {body}")
    }

    /// [`Simulator::advance`] by the midpoint method: equal steps no longer than its
    /// `max_step`, landing on `t_end`.
    fn advance_midpoint(&mut self, t_end: f64) -> Result<(), SolveError> {
        let Some(mut mid) = self.mid.take() else { return Ok(()) };
        if !mid.has_masses(&self.kin.mass) {
            mid.rebuild(self.kin.model(), &self.kin.mass);
        }
        let result = (|| {
            let span = t_end - self.t;
            if !(span > 0.0) {
                return Ok(());
            }
            let steps = (span / mid.opts().max_step * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let h = span / steps as f64;
            let t0 = self.t;
            for k in 1..=steps {
                let model = self.kin.model();
                let ledger = mid.step(model, self.t, h, &mut self.q, &mut self.qd)?;
                self.stats.substeps += 1;
                for (w, e) in self.work.iter_mut().zip(&self.entries) {
                    *w += e.of(&ledger.load_work, &ledger.constraint_work);
                }
                for (i, d) in self.impulse.iter_mut().zip(&ledger.load_impulse) {
                    for j in 0..3 {
                        i[j] += d[j];
                    }
                }
                self.max_violation = self.max_violation.max(ledger.violation);
                self.t = if k == steps { t_end } else { t0 + k as f64 * h };
            }
            Ok(())
        })();
        self.stats.midpoint = mid.counts();
        self.mid = Some(mid);
        result
    }

    /// Illinois iteration on the step length τ ∈ (0, h] for g_k(t0 + τ) = 0, from the
    /// substep's start (`self.y0`, `self.ks[0]`).
    fn locate(&mut self, t0: f64, h: f64, k: usize, g0: f64, g1: f64) -> Result<f64, SolveError> {
        let saved = (self.t, self.pack());
        let (mut a, mut ga, mut b, mut gb) = (0.0, g0, h, g1);
        let mut side = 0i8;
        let mut tau = h;
        for _ in 0..100 {
            if (b - a).abs() <= 1e-13 {
                break;
            }
            let c = (a * gb - b * ga) / (gb - ga);
            tau = if c.is_finite() && c > a && c < b { c } else { 0.5 * (a + b) };
            self.dp_step(t0, tau)?;
            let y = std::mem::take(&mut self.yi);
            self.unpack(&y);
            self.yi = y;
            self.t = t0 + tau;
            self.project()?;
            let gc = self.event_values()?[k];
            if gc == 0.0 {
                break;
            }
            if gc.signum() == gb.signum() {
                b = tau;
                gb = gc;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                a = tau;
                ga = gc;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
        }
        self.t = saved.0;
        self.unpack(&saved.1);
        Ok(t0 + tau)
    }

    /// The ledger's sign check on friction, at every accepted substep: a sliding contact's
    /// friction acts against its slip, so its power −μk N |slip| is never positive. A slip
    /// along the friction force (beyond what locating the stop of the slip leaves) means a
    /// regime switch was missed, and the energy the ledger would book to friction is being
    /// created: an error, not a run that goes on.
    fn check_friction(&self) -> Result<(), SolveError> {
        let model = self.model();
        if !self.kin.regimes.iter().any(|r| matches!(r, Regime::Sliding { .. })) {
            return Ok(());
        }
        let f = self.kin.frames(&self.q, &self.qd);
        for (ci, c) in model.constraints.iter().enumerate() {
            if let (Some(g), Regime::Sliding { sigma }, false) = (c.kind.contact_geometry(&f), self.kin.regimes[ci], self.kin.separated[ci]) {
                let slip = g.slip(&f);
                let w = &f[g.body.0];
                let speed = w.v.norm() + (w.omega * g.radius).abs();
                if sigma * slip > 1e-7 * (1.0 + speed) {
                    return Err(SolveError::FrictionGain { t: self.t, contact: c.name.clone(), slip: slip.abs() });
                }
            }
        }
        Ok(())
    }

    fn omegas(&self) -> Vec<(String, f64)> {
        self.model().moving_bodies().map(|(id, b)| (b.name.clone(), self.qd[3 * (id.0 - 1) + 2])).collect()
    }

    /// Runs event k's actions (scene events), or switches a contact's regime.
    fn fire(&mut self, k: usize) -> Result<(), SolveError> {
        let model = self.model();
        let now = self.t;
        self.closed_by_impact.retain(|&(_, t)| t == now);
        let e_before = self.mechanical_energy();
        let w_before = self.omegas();
        let mut record = EventRecord {
            name: String::new(),
            t: self.t,
            actions: Vec::new(),
            energy_before: e_before,
            energy_after: e_before,
            omega_before: w_before,
            omega_after: Vec::new(),
            impulses: IndexMap::new(),
            impact: None,
            direction: None,
        };
        // One action's record: its energy change is from `e0` to now.
        let act = |s: &Self, kind: &'static str, joint: Option<String>, body: Option<String>, description: String, impulses: Impulses, e0: f64| ActionRecord {
            kind,
            joint,
            body,
            description,
            impulses: impulses.into_iter().collect(),
            energy_before: e0,
            energy_after: s.mechanical_energy(),
            velocity: None,
        };
        if k < model.events.len() {
            let ev = &model.events[k];
            record.name = ev.name.clone();
            for a in &ev.actions {
                let e0 = self.mechanical_energy();
                let done = match a {
                    Action::Stop => {
                        self.stopped = true;
                        act(self, "stop", None, None, "stop".into(), Vec::new(), e0)
                    }
                    Action::SetMass { body, mass, inertia } => {
                        self.kin.mass[body.0 - 1] = [*mass, *mass, *inertia];
                        let name = model.body(*body).name.clone();
                        act(self, "set_mass", None, Some(name.clone()), format!("mass of {name} set to {mass} kg"), Vec::new(), e0)
                    }
                    Action::Impact { point, normal, restitution, surface, friction } => {
                        let at = Strike {
                            body: point.body,
                            local: point.local,
                            n: *normal,
                            u: Vec2::new(normal.y, -normal.x),
                            e: *restitution,
                            surface: *surface,
                            friction: *friction,
                            contact: None,
                        };
                        let name = model
                            .body(point.body)
                            .points
                            .iter()
                            .find(|p| p.local == point.local)
                            .map(|p| format!("{}.{}", model.body(point.body).name, p.name));
                        let (imp, acc) = self.impact_accounted(at, name)?;
                        record.impact = Some(acc);
                        let body = model.body(point.body).name.clone();
                        act(self, "impact", None, Some(body.clone()), format!("impact of {body} with e = {restitution}"), imp, e0)
                    }
                    Action::AddJoint { joint } => {
                        let name = model.constraints[*joint].name.clone();
                        let q = self.q.clone();
                        let (imp, text) = if self.kin.active[*joint] {
                            (Vec::new(), format!("joint {name} holds already"))
                        } else {
                            self.kin.set_active(*joint, true, &q, self.t)?;
                            let (imp, contacts) = self.closure()?;
                            let opened: Vec<String> = contacts.iter().filter(|c| c.state == "open").map(|c| c.contact.clone()).collect();
                            let text = if opened.is_empty() {
                                format!("joint {name} added where the bodies are, closing plastically")
                            } else {
                                format!("joint {name} added where the bodies are, closing plastically; {} open", opened.join(", "))
                            };
                            (imp, text)
                        };
                        act(self, "add_joint", Some(name), None, text, imp, e0)
                    }
                    Action::RemoveJoint { joint } => {
                        let name = model.constraints[*joint].name.clone();
                        let text = if self.kin.active[*joint] {
                            let q = self.q.clone();
                            self.kin.set_active(*joint, false, &q, self.t)?;
                            format!("joint {name} removed")
                        } else {
                            format!("joint {name} holds nothing already")
                        };
                        act(self, "remove_joint", Some(name), None, text, Vec::new(), e0)
                    }
                    Action::SetVelocity { body, velocity, omega } => {
                        let c = 3 * (body.0 - 1);
                        let before = [self.qd[c], self.qd[c + 1], self.qd[c + 2]];
                        if let Some(v) = velocity {
                            self.qd[c] = v.x;
                            self.qd[c + 1] = v.y;
                        }
                        if let Some(w) = omega {
                            self.qd[c + 2] = *w;
                        }
                        let set = [self.qd[c], self.qd[c + 1], self.qd[c + 2]];
                        let (imp, _) = self.closure()?;
                        let after = [self.qd[c], self.qd[c + 1], self.qd[c + 2]];
                        let name = model.body(*body).name.clone();
                        let show = |x: [f64; 3]| format!("v = ({:.6}, {:.6}) m/s, ω = {:.6} rad/s", x[0], x[1], x[2]);
                        let mut text = format!("velocity of {name} set from {} to {}", show(before), show(set));
                        if (0..3).any(|d| (after[d] - set[d]).abs() > 1e-12 * (1.0 + set[d].abs())) {
                            text.push_str(&format!("; the joints make it {}", show(after)));
                        }
                        ActionRecord { velocity: Some(VelocityChange { before, set, after }), ..act(self, "set_velocity", None, Some(name), text, imp, e0) }
                    }
                };
                record.actions.push(done);
            }
        } else if (k - model.events.len()) % 2 == 1 {
            let ci = (k - model.events.len()) / 2;
            let name = model.constraints[ci].name.clone();
            let q = self.q.clone();
            let e0 = self.mechanical_energy();
            if self.kin.separated[ci] {
                // The gap closes: an impact of the contact point, with the other closed
                // contacts taking part; the contact holds after it if the rebound is
                // (numerically) nil.
                let f = self.kin.frames(&self.q, &self.qd);
                if let Some(mut strike) = self.contact_strike(ci, &f) {
                    let x = f[strike.body.0].pos(strike.local);
                    let v_in = -strike.n.dot(&(f[strike.body.0].vel(strike.local) - f[strike.surface.0].vel(f[strike.surface.0].to_local(x))));
                    let e = strike.e;
                    // A rebound too slow to matter (it would take less than 1e-6 s to land
                    // again) closes the contact, which ends a sequence of ever smaller bounces.
                    let g = self.model().gravity.norm().max(1e-9);
                    if v_in <= 0.0 {
                        // Already separating (an impact at another point at this instant
                        // took this one's approach away).
                        record.name = format!("{name} touches");
                        let text = format!("no impact: the contact separates at {:.6} m/s", -v_in);
                        record.actions.push(act(self, "touch", Some(name.clone()), None, text, Vec::new(), e0));
                    } else if e * v_in > 0.5e-6 * g {
                        let (imp, acc) = self.impact_accounted(strike, None)?;
                        record.impact = Some(acc);
                        record.name = format!("{name} bounces");
                        self.h_cap = Some(0.5 * e * v_in / g);
                        let text = format!("impact with e = {e}; rebound {:.6} m/s", e * v_in);
                        record.actions.push(act(self, "impact", Some(name.clone()), None, text, imp, e0));
                    } else {
                        // Plastic: the contact holds from now on, sticking or sliding as the
                        // impulse left it.
                        strike.e = 0.0;
                        let (imp, acc) = self.impact_accounted(strike, None)?;
                        let state = acc.contacts.first().map(|c| (c.state, c.tangential_impulse, c.slip_after));
                        record.impact = Some(acc);
                        record.name = format!("{name} closes");
                        if let Some((st, fr, slip)) = state.filter(|s| s.0 != "open") {
                            self.kin.set_separated(ci, false, &q, self.t)?;
                            self.set_contact_regime(ci, st == "slide", fr, slip, &q)?;
                        }
                        let (qq, qd) = (self.q.clone(), self.qd.clone());
                        self.kin.solve_settled(&qq, &qd, self.t)?;
                        let text = format!("plastic impact (e·v = {:.3e} m/s); the contact holds", e * v_in);
                        record.actions.push(act(self, "impact", Some(name.clone()), None, text, imp, e0));
                    }
                }
            } else if self.closed_by_impact.iter().any(|&(c, t)| c == ci && t == self.t) {
                record.name = format!("{name} closes");
                record.actions.push(act(self, "touch", Some(name.clone()), None, "closed by the impact at this instant".into(), Vec::new(), e0));
            } else {
                self.kin.set_separated(ci, true, &q, self.t)?;
                record.name = format!("{name} opens");
                let text = "the normal force reached zero: the contact opens".to_string();
                record.actions.push(act(self, "open", Some(name.clone()), None, text, Vec::new(), e0));
            }
        } else {
            let ci = (k - model.events.len()) / 2;
            let c = &model.constraints[ci];
            let e0 = self.mechanical_energy();
            match self.kin.regimes[ci] {
                Regime::Rolling => {
                    record.name = format!("{} slides", c.name);
                    // Slide in the direction the needed friction pointed.
                    let sol = self.kin.solve(&self.q, &self.qd, self.t)?;
                    let o = self.kin.offsets[ci];
                    let q = self.q.clone();
                    let needed = c.kind.contact_law().map(|l| l.friction_force(&sol.lambda, o)).unwrap_or(0.0);
                    self.kin.set_regime(ci, Regime::Sliding { sigma: needed.signum() }, &q, self.t)?;
                }
                Regime::Sliding { .. } => {
                    record.name = format!("{} rolls", c.name);
                    let q = self.q.clone();
                    self.kin.set_regime(ci, Regime::Rolling, &q, self.t)?;
                    // The slip is (numerically) zero: remove what is left of it.
                    self.project()?;
                    let q = self.q.clone();
                    let sol = self.kin.solve(&q, &self.qd, self.t)?;
                    let o = self.kin.offsets[ci];
                    if let Some(law) = c.kind.contact_law() {
                        if let Some(fr) = law.friction {
                            let (n, fric) = (law.normal(&sol.lambda, o), law.friction_force(&sol.lambda, o));
                            if fric.abs() > fr.mu_static * n.max(0.0) {
                                self.kin.set_regime(ci, Regime::Sliding { sigma: fric.signum() }, &q, self.t)?;
                            }
                        }
                    }
                }
            }
            let text = format!("{:?}", self.kin.regimes[ci]);
            record.actions.push(act(self, "regime", Some(c.name.clone()), None, text, Vec::new(), e0));
        }
        for a in &record.actions {
            for (joint, p) in &a.impulses {
                let sum = record.impulses.entry(joint.clone()).or_insert([0.0; 2]);
                sum[0] += p[0];
                sum[1] += p[1];
            }
        }
        let e_after = self.mechanical_energy();
        record.energy_after = e_after;
        record.omega_after = self.omegas();
        if (e_after - e_before).abs() > 0.0 {
            // Energy taken out (impact) or changed by a mass change: a ledger entry per scene
            // event, and one per contact for its impacts.
            let name = if k < model.events.len() {
                format!("event {}", record.name)
            } else {
                format!("impacts at {}", model.constraints[(k - model.events.len()) / 2].name)
            };
            let idx = match self.entries.iter().position(|e| *e == Entry::Event(name.clone())) {
                Some(i) => i,
                None => {
                    self.entries.push(Entry::Event(name.clone()));
                    self.names.push(name);
                    self.work.push(0.0);
                    self.work.len() - 1
                }
            };
            self.work[idx] += e_after - e_before;
        }
        record.direction = self.firing.take().map(|d| if d == Crossing::Rising { "rising" } else { "falling" });
        if self.stop_after.as_deref() == Some(record.name.as_str()) {
            self.stopped = true;
        }
        self.events.push(record);
        Ok(())
    }

    /// One-sided contact `ci` as a striking contact: its point, normal (out of the
    /// surface into the body's side), tangent (along which its slip is measured: a line's
    /// direction, a circle's k × n), restitution and friction (a rolling contact without a
    /// friction law cannot slip: perfectly rough). `None` for other constraints.
    fn contact_strike(&self, ci: usize, f: &[Frame]) -> Option<Strike> {
        let kind = &self.model().constraints[ci].kind;
        let law = kind.contact_law()?;
        let e = law.restitution?;
        let g = kind.contact_geometry(f)?;
        let friction = match (law.friction, law.no_slip) {
            (Some(fr), _) => ImpactFriction::Coulomb { mu_static: fr.mu_static, mu_kinetic: fr.mu_kinetic },
            (None, true) => ImpactFriction::Rough,
            (None, false) => ImpactFriction::None,
        };
        Some(Strike { body: g.body, local: f[g.body.0].to_local(g.point), n: g.n, u: g.t, e, surface: g.surface, friction, contact: Some(ci) })
    }

    /// Sets a closed contact's regime after an impact left it sticking or sliding (only a
    /// rolling contact with a friction law has regimes): sliding with friction against the
    /// slip the impact left (along the impulse's friction `fr` where there is no slip).
    fn set_contact_regime(&mut self, ci: usize, sliding: bool, fr: f64, slip: f64, q: &[f64]) -> Result<(), SolveError> {
        let kind = &self.model().constraints[ci].kind;
        if kind.contact_law().is_some_and(|l| l.friction.is_some()) {
            let f = self.kin.frames(q, &self.qd);
            if let Some(g) = kind.contact_geometry(&f) {
                let w = &f[g.body.0];
                let moving = slip.abs() > 1e-9 * (1.0 + w.v.norm() + (w.omega * g.radius).abs());
                let sigma = if moving { -slip.signum() } else { fr.signum() };
                let regime = if sliding && sigma != 0.0 { Regime::Sliding { sigma } } else { Regime::Rolling };
                if regime != self.kin.regimes[ci] {
                    self.kin.set_regime(ci, regime, q, self.t)?;
                }
            }
        }
        Ok(())
    }

    /// An impact ([`crate::impact`]): the striking point and every closed one-sided contact
    /// take part; each joint row that holds keeps its velocity constraint. Sets the
    /// velocities after, opens the contacts that took no impulse and separate, and sets
    /// the sliding/sticking regime of the others (the striking contact's is left to the
    /// caller). Returns each joint's impulse on its first body (a contact's: its normal and
    /// friction impulse; the scene event's striking point as `"impact"`), the sum over
    /// the moving bodies of all impulses, [J_x, J_y, angular impulse about `about`], each
    /// contact's account and the restitution law applied.
    ///
    /// Without a strike (`None`) it is the plastic closure of the joints that hold on the
    /// velocities as they are (a joint just added, velocities just set): the impulsive
    /// projection in the mass metric, in which the closed one-sided contacts only push.
    #[allow(clippy::type_complexity)]
    fn impact(&mut self, strike: Option<Strike>, about: Vec2) -> Result<(Impulses, [f64; 3], Vec<ContactImpulse>, &'static str), SolveError> {
        let model = self.model();
        let (q, qd, t) = (self.q.clone(), self.qd.clone(), self.t);
        let rows = self.kin.kinematics().eval(&q, &qd, t)?.to_vec();
        let f: Vec<Frame> = self.kin.frames(&q, &qd);
        let mut on: Vec<bool> = (0..rows.len()).map(|r| !self.kin.kinematics().is_row_off(r)).collect();
        let mut strikes: Vec<Strike> = strike.into_iter().collect();
        let first = strikes.len();
        // Open contacts touching now (gap within rounding of zero) take part too: impacts
        // at several points at once are one impact.
        let (lo, hi) = model.extent(&f);
        let touch = 1e-9 * (1.0 + (hi - lo).norm());
        let mut touching = Vec::new();
        for ci in 0..model.constraints.len() {
            if strike.is_some_and(|s| s.contact == Some(ci)) || !self.kin.active[ci] {
                continue;
            }
            let open = self.kin.separated[ci];
            if open && !self.kin.gap(ci, &f).is_some_and(|g| g.0.abs() <= touch) {
                continue;
            }
            if let Some(s) = self.contact_strike(ci, &f) {
                let o = self.kin.offsets[ci];
                on[o..o + model.constraints[ci].kind.rows()].iter_mut().for_each(|x| *x = false);
                strikes.push(s);
                touching.push(open);
            }
        }
        let contacts: Vec<Contact> = strikes
            .iter()
            .map(|s| Contact { body: s.body, surface: s.surface, x: f[s.body.0].pos(s.local), n: s.n, u: s.u, e: s.e, friction: s.friction })
            .collect();
        let out = impact::solve(&self.kin.mass, &qd, &rows, &on, &f, &contacts, t)?;
        self.qd.copy_from_slice(&out.qd);
        let f1 = self.kin.frames(&q, &self.qd);
        let rel = |c: &Contact, d: Vec2| d.dot(&(f1[c.body.0].vel(f1[c.body.0].to_local(c.x)) - f1[c.surface.0].vel(f1[c.surface.0].to_local(c.x))));
        let mut accounts = Vec::new();
        for (i, (s, c)) in strikes.iter().zip(&contacts).enumerate() {
            let state = match out.states[i] {
                ContactState::Open => "open",
                ContactState::Stick => "stick",
                ContactState::Slide => "slide",
            };
            let name = s.contact.map(|ci| model.constraints[ci].name.clone()).unwrap_or_else(|| "impact".into());
            let (vn, slip) = (rel(c, c.n), rel(c, c.u));
            accounts.push(ContactImpulse {
                contact: name,
                state,
                normal_impulse: out.normal[i],
                tangential_impulse: out.tangential[i],
                normal_velocity_after: vn,
                slip_after: slip,
            });
            if i >= first {
                let ci = s.contact.expect("the other contacts come from constraints");
                let was_open = touching[i - first];
                // A touching contact closes if the impact left it at rest (no rebound).
                let rests = vn.abs() <= 1e-9 * (1.0 + rel(c, c.n).abs() + qd.iter().fold(0.0f64, |a, x| a.max(x.abs())));
                if out.states[i] == ContactState::Open || (was_open && !rests) {
                    if !was_open {
                        self.kin.set_separated(ci, true, &q, t)?;
                    }
                } else {
                    if was_open {
                        self.kin.set_separated(ci, false, &q, t)?;
                        self.closed_by_impact.push((ci, t));
                    }
                    self.set_contact_regime(ci, out.states[i] == ContactState::Slide, out.tangential[i], slip, &q)?;
                }
            }
        }
        // Impulse on each joint's first body: −(Φq row block)ᵀ Λ, translational part; a
        // contact's is P n + F u on its striking side.
        let mut out_imp = Vec::new();
        for (ci, c) in model.constraints.iter().enumerate() {
            if !self.kin.active[ci] {
                continue;
            }
            let p = match strikes.iter().position(|s| s.contact == Some(ci)) {
                Some(i) => contacts[i].n * out.normal[i] + contacts[i].u * out.tangential[i],
                None => {
                    let o = self.kin.offsets[ci];
                    let range = o..o + c.kind.rows();
                    rows[range.clone()].iter().zip(&out.lambda[range]).fold(Vec2::zeros(), |p, (row, l)| p - Vec2::new(row.ja[0], row.ja[1]) * *l)
                }
            };
            out_imp.push((c.name.clone(), [p.x, p.y]));
        }
        if strike.is_some_and(|s| s.contact.is_none()) {
            let p = contacts[0].n * out.normal[0] + contacts[0].u * out.tangential[0];
            out_imp.push(("impact".into(), [p.x, p.y]));
        }
        let mut ext = [0.0; 3];
        for (id, _) in model.moving_bodies() {
            let c = 3 * (id.0 - 1);
            let j = Vec2::new(out.generalized[c], out.generalized[c + 1]);
            ext[0] += j.x;
            ext[1] += j.y;
            ext[2] += out.generalized[c + 2] + crate::math::cross(f[id.0].r - about, j);
        }
        Ok((out_imp, ext, accounts, out.restitution))
    }

    /// The plastic closure of the joints that hold ([`Simulator::impact`] without a
    /// strike): each joint's impulse on its first body and each closed contact's account.
    fn closure(&mut self) -> Result<(Impulses, Vec<ContactImpulse>), SolveError> {
        let (impulses, _, contacts, _) = self.impact(None, Vec2::zeros())?;
        Ok((impulses, contacts))
    }

    /// An impact ([`Simulator::impact`]) of `strike` with its momentum account.
    fn impact_accounted(&mut self, strike: Strike, point: Option<String>) -> Result<(Impulses, ImpactRecord), SolveError> {
        let (body, local, n, surface) = (strike.body, strike.local, strike.n, strike.surface);
        let model = self.model();
        let f = self.kin.frames(&self.q, &self.qd);
        let (about, about_joint) = model
            .constraints
            .iter()
            .find_map(|c| match &c.kind {
                ConstraintKind::Pin(p) if p.a.body.is_ground() != p.b.body.is_ground() => Some((f[p.a.body.0].pos(p.a.local), Some(c.name.clone()))),
                _ => None,
            })
            .unwrap_or((Vec2::zeros(), None));
        let x = f[body.0].pos(local);
        let normal_velocity = |f: &[Frame]| n.dot(&(f[body.0].vel(local) - f[surface.0].vel(f[surface.0].to_local(x))));
        let momenta = |s: &Self| {
            let m = &s.kin.mass;
            let p = dynamics::linear_momentum(m, &s.qd);
            ([p.x, p.y], dynamics::angular_momentum(m, &s.q, &s.qd, about), dynamics::kinetic_energy(m, &s.qd))
        };
        let vn0 = normal_velocity(&f);
        let (p0, h0, t0) = momenta(self);
        let (impulses, ext, contacts, law) = self.impact(Some(strike), about)?;
        let f1 = self.kin.frames(&self.q, &self.qd);
        let (p1, h1, t1) = momenta(self);
        let record = ImpactRecord {
            restitution: strike.e,
            point,
            position: [x.x, x.y],
            normal: [n.x, n.y],
            normal_velocity_before: vn0,
            normal_velocity_after: normal_velocity(&f1),
            about: [about.x, about.y],
            about_joint,
            linear_momentum_before: p0,
            linear_momentum_after: p1,
            angular_momentum_before: h0,
            angular_momentum_after: h1,
            kinetic_energy_before: t0,
            kinetic_energy_after: t1,
            external_impulse: [ext[0], ext[1]],
            external_angular_impulse: ext[2],
            restitution_law: law,
            contacts,
        };
        Ok((impulses, record))
    }
}

/// The velocities a run starts with at the assembled pose `q` (t = 0): the scene's stated
/// ones made consistent with the joints and drivers as an ideal impulse would make them
/// ([`Kinetics::project_velocities`], in the metric of M). A frictional contact the stated
/// velocities make slip starts sliding (its regime is set in `kin`), so the projection
/// keeps its slip.
pub fn initial_velocities(kin: &mut Kinetics, q: &[f64]) -> Result<Vec<f64>, SolveError> {
    let model = kin.model();
    let f0 = kin.frames(q, &model.qd0);
    for (ci, c) in model.constraints.iter().enumerate() {
        if let (Some(law), Some(g)) = (c.kind.contact_law(), c.kind.contact_geometry(&f0)) {
            let slip = g.slip(&f0);
            if law.friction.is_some() && slip.abs() > 1e-9 * (1.0 + f0[g.body.0].v.norm()) {
                kin.set_regime(ci, Regime::Sliding { sigma: -slip.signum() }, q, 0.0)?;
            }
        }
    }
    let mut qd = model.qd0.clone();
    kin.project_velocities(q, &mut qd, 0.0)?;
    Ok(qd)
}

/// A whole run: samples every `every` seconds until `until` or a stop event.
pub fn run(model: &Model, until: f64, every: f64, opts: SimOptions) -> Result<(Vec<Sample>, Simulator<'_>), SolveError> {
    run_with(model, until, every, opts, &mut |_| true).map(|(samples, sim, _)| (samples, sim))
}

/// [`run`], calling `progress(t)` after every sample; when it returns `false` the run ends
/// there (a caller's cancellation), with the samples so far and `true` as the third value.
pub fn run_with<'m>(
    model: &'m Model,
    until: f64,
    every: f64,
    opts: SimOptions,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<(Vec<Sample>, Simulator<'m>, bool), SolveError> {
    let mut sim = Simulator::new(model, opts)?;
    let mut samples = vec![sim.sample()?];
    let every = if every > 0.0 { every } else { model.sim_dt };
    let mut k = 1u64;
    while !sim.stopped && sim.t < until {
        if !progress(sim.t) {
            return Ok((samples, sim, true));
        }
        let target = (k as f64 * every).min(until);
        sim.advance(target)?;
        samples.push(sim.sample()?);
        k += 1;
    }
    Ok((samples, sim, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disk thrown without spin onto a rough floor slides (friction against the slip);
    /// with its regime forced to the wrong sense, friction would push it along and the
    /// ledger would book the energy it creates to friction: the check stops the run.
    #[test]
    fn friction_along_the_slip_stops_the_run() {
        let text = r#"{ "format": "rbkin-scene", "version": 1,
            "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
            "bodies": [ { "name": "disk", "position": [0, 0.1], "mass": 1, "inertia": 0.005, "velocity": [2, 0], "points": { "G": [0, 0.1] } } ],
            "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": 0.1 }, "line": "ground.floor",
                          "friction": { "static": 0.3, "kinetic": 0.2 } } ] }"#;
        let scene = crate::load(text).expect("loads");
        let mut right = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        assert!(matches!(right.kin.regimes[0], Regime::Sliding { sigma } if sigma < 0.0), "{:?}", right.kin.regimes[0]);
        right.advance(0.1).expect("slides on");
        let mut wrong = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        let q = wrong.q.clone();
        wrong.kin.set_regime(0, Regime::Sliding { sigma: 1.0 }, &q, 0.0).expect("sets the regime");
        let err = wrong.advance(0.1).expect_err("friction along the slip");
        assert!(matches!(err, SolveError::FrictionGain { .. }), "{err}");
        assert!(err.to_string().contains("contact C"), "{err}");
    }
}
