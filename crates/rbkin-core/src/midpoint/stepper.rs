//! The midpoint method's workspace and Newton iteration (see the parent module for the
//! scheme).

use super::{MidpointCounts, MidpointOptions, StepLedger};
use crate::constraint::{ConstraintKind, Row, Turn};
use crate::error::SolveError;
use crate::linalg::Envelope;
use crate::load::LoadKind;
use crate::model::{BodyId, Frame, Model};

impl StepLedger {
    pub(crate) fn new(model: &Model) -> Self {
        StepLedger {
            load_work: vec![0.0; model.loads.len()],
            load_impulse: vec![[0.0; 3]; model.loads.len()],
            constraint_work: vec![0.0; model.constraints.len()],
            violation: 0.0,
        }
    }

    pub(crate) fn clear(&mut self) {
        self.load_work.iter_mut().for_each(|x| *x = 0.0);
        self.load_impulse.iter_mut().for_each(|x| *x = [0.0; 3]);
        self.constraint_work.iter_mut().for_each(|x| *x = 0.0);
        self.violation = 0.0;
    }

    pub(crate) fn add(&mut self, o: &StepLedger) {
        for (a, b) in self.load_work.iter_mut().zip(&o.load_work) {
            *a += b;
        }
        for (a, b) in self.load_impulse.iter_mut().zip(&o.load_impulse) {
            for k in 0..3 {
                a[k] += b[k];
            }
        }
        for (a, b) in self.constraint_work.iter_mut().zip(&o.constraint_work) {
            *a += b;
        }
        self.violation = self.violation.max(o.violation);
    }
}

/// The momentum residual |r₁/M̃| may be this many times the tolerance on Φ. Its rounding
/// floor is far higher than Φ's: the discrete gradients' corrections come from
/// differences of Φ at coordinates of metres (rounding 1e-15), and for a light link
/// (I = 1e-4 kg·m²) under 1 kN those reach 1e-12 rad. The energy defect the residual
/// leaves is taken out exactly by the end-velocity step, and a residual of 1e-10 m moves
/// the second-order trajectory by far less than its own error.
const MOMENTUM_TOL: f64 = 100.0;

/// Steps whose first Newton matrix reuses the joint curvatures of an earlier one.
const CURVATURE_REUSE: usize = 4;

/// Largest change of the free motion's kinetic energy, as a fraction of it, that the
/// end-velocity step may make to give back the energy of the velocity-constraint defect;
/// beyond it the drivers take the energy, or without drivers the step is split (what the
/// workloads need: BENCHMARKS.md).
const MAX_RESCALE: f64 = 0.25;

/// The Newton matrix is rebuilt at the current iterate when an iteration with it cut the
/// residual by less than this factor: a fresh matrix converges quadratically, so a smaller
/// cut means it has gone stale (the threshold's cost study: BENCHMARKS.md).
const REBUILD_BELOW: f64 = 0.01;

/// How far the predictor follows the trend from the last step's mean acceleration to the
/// acceleration at the step's start (see [`Midpoint::predict`]): 1 extrapolates linearly,
/// 0 holds the start's value. Newton iterations per step on the four-bar and the 8-, 32-
/// and 128-link chains: 0 gives 2.88, 4.03, 4.72, 4.87; 1 gives 2.72, 3.91, 4.72, 5.08;
/// 0.5 gives 2.57, 3.87, 4.62, 4.86 (a whipping chain is not resolved by its steps, and
/// the full trend overshoots it).
const TREND: f64 = 0.5;

/// Steps over which the frames are carried from one step's end to the next step's
/// iterates by turning them ([`turn_frames`]) before they are made afresh from the angles.
/// A turn adds at most a few roundings to (cos φ, sin φ), so after this many steps of a
/// few Newton iterations each they are still within 1e-13 of their fresh values (the
/// workloads measure at most 2.7e-15 when they are renewed), while a
/// fresh frame costs a sine and cosine of a large angle per body (BENCHMARKS.md, "Where the
/// time goes").
const RENEW_FRAMES: u32 = 32;

/// Workspace of the midpoint method for one model.
pub(crate) struct Midpoint {
    opts: MidpointOptions,
    counts: MidpointCounts,
    /// (m, m, I) flattened, one triple per moving body.
    mass: Vec<f64>,
    /// m g.
    gravity: Vec<f64>,
    frames0: Vec<Frame>,
    frames1: Vec<Frame>,
    /// Frames at the midpoint (for the loads).
    framesm: Vec<Frame>,
    /// Steps since `frames1` were made afresh, when they hold the current state (the end
    /// of the last accepted step); `frames_born`: that count for the step being solved.
    frames_age: Option<u32>,
    frames_born: u32,
    /// Rows at q₀ (kept from the end of the last step while the state is unchanged).
    rows0: Vec<Row>,
    rows1: Vec<Row>,
    /// Φ̄: the discrete gradients.
    rowsbar: Vec<Row>,
    /// Rows at the perturbed angles (geometric stiffness).
    rowsp: Vec<Row>,
    /// (t, q) at which `rows0` was evaluated, if it is current.
    rows0_t: f64,
    rows0_q: Vec<f64>,
    rows0_ok: bool,
    /// Frames at the perturbed angles (geometric stiffness).
    framesp: Vec<Frame>,
    /// The geometric stiffness per body (see `factor`), and ∂²Φᵣ/∂φ² of each row's two
    /// bodies with the number of steps since they were found (rows without a closed-form
    /// discrete gradient).
    stiff: Vec<f64>,
    curv: Vec<[f64; 2]>,
    curv_age: usize,
    /// Each body's turn over the step at the current iterate, and for each row whose kind
    /// has its discrete gradient in closed form (pins) 2 ∂Φ̄_φ/∂Δφ of its two bodies, the
    /// counterpart of `curv` (NaN for the other rows).
    turns: Vec<Turn>,
    slopes: Vec<[f64; 2]>,
    env: Option<Envelope>,
    /// 1 / M̃ per body, as last factored (1 / M before the first matrix).
    w: Vec<[f64; 3]>,
    /// 1 / M per body, and the factored Φq(q₁) M⁻¹ Φqᵀ of the end-velocity step.
    wmass: Vec<[f64; 3]>,
    env_v: Option<Envelope>,
    /// The end velocities v₁, and the velocity step's multipliers and free-motion part.
    v1: Vec<f64>,
    mu_v: Vec<f64>,
    /// Energy booked to each driver row where the free motion cannot take the step's energy
    /// defect (see `end_velocities`).
    defect_booked: Vec<f64>,
    /// Energy defect left unbalanced by accepted steps that had neither free motion nor a
    /// driver to take it (a mechanism at rest), J: the next step with free motion gives it
    /// back, so the run's energy error stays at rounding. `carry_next` is the attempt's
    /// value, committed when the step is accepted.
    carry: f64,
    carry_next: f64,
    eps_v: Vec<f64>,
    mu_t: Vec<f64>,
    vfree: Vec<f64>,
    /// The rigid motions (translations along x and y, rotation about the origin) along
    /// which no load acts, whose momenta the scheme then conserves.
    unloaded: [bool; 3],
    dq: Vec<f64>,
    q1: Vec<f64>,
    qm: Vec<f64>,
    vm: Vec<f64>,
    qbar: Vec<f64>,
    r1: Vec<f64>,
    b: Vec<f64>,
    scratch: Vec<f64>,
    lam: Vec<f64>,
    /// Potential of each load at q₀.
    v0: Vec<f64>,
    /// For the predictor: the accelerations q̈ and multipliers λ of the instantaneous
    /// dynamics at the current state, when `instant_known`, and the last step's mean
    /// acceleration (v₁ − v₀)/h and multipliers with its length (0: none since a reset).
    instant_acc: Vec<f64>,
    instant_lam: Vec<f64>,
    instant_known: bool,
    last_h: f64,
    last_acc: Vec<f64>,
    last_lam: Vec<f64>,
    /// Frames with velocities at the current state, and one constraint's rows with γ there
    /// (for the instant; pins take γ from their rows instead).
    frames_v: Vec<Frame>,
    rows_v: Vec<Row>,
    /// True when the model has loads or constraints other than pins (which need `frames_v`).
    needs_frames_v: bool,
    ledger: StepLedger,
    total: StepLedger,
}

/// The two bodies a load acts on (the second may be the ground).
fn load_bodies(k: &LoadKind) -> (BodyId, BodyId) {
    match k {
        LoadKind::Force { body, .. } | LoadKind::Couple { body, .. } => (*body, BodyId(0)),
        LoadKind::Spring { a, b, .. } | LoadKind::Damper { a, b, .. } => (a.body, b.body),
        LoadKind::TorsionSpring { a, b, .. } | LoadKind::RotaryDamper { a, b, .. } => (*a, *b),
    }
}

/// A correction direction: its parts on the two bodies and c·Δz.
type Direction = ([f64; 3], [f64; 3], f64);

/// The direction c (on bodies a and b) of the correction that turns the mean of the end
/// gradients into a discrete gradient, and c·Δz: the mass metric on the bodies' relative
/// translation (reduced mass) and on each one's rotation, so that the correction of a
/// joint between two moving bodies puts equal and opposite forces on them and linear
/// momentum is kept. With one body on the ground, its own mass.
#[inline(always)]
fn correction_direction(a: BodyId, b: BodyId, dq: &[f64], mass: &[f64]) -> Direction {
    // c·Δz = μ |Δd|² + I_a Δφ_a² + I_b Δφ_b² (with the ground: m |Δr|² + I Δφ²).
    match (a.col(), b.col()) {
        (Some(i), Some(j)) => {
            let mu = mass[i] * mass[j] / (mass[i] + mass[j]);
            let d = [dq[i] - dq[j], dq[i + 1] - dq[j + 1]];
            let (ra, rb) = (mass[i + 2] * dq[i + 2], mass[j + 2] * dq[j + 2]);
            let (cx, cy) = (mu * d[0], mu * d[1]);
            ([cx, cy, ra], [-cx, -cy, rb], cx * d[0] + cy * d[1] + ra * dq[i + 2] + rb * dq[j + 2])
        }
        (Some(i), None) | (None, Some(i)) => {
            let c = [mass[i] * dq[i], mass[i + 1] * dq[i + 1], mass[i + 2] * dq[i + 2]];
            let den = c[0] * dq[i] + c[1] * dq[i + 1] + c[2] * dq[i + 2];
            if a.col().is_some() {
                (c, [0.0; 3], den)
            } else {
                ([0.0; 3], c, den)
            }
        }
        (None, None) => ([0.0; 3], [0.0; 3], 0.0),
    }
}

/// The discrete gradient of a row from its values and gradients at the two ends
/// (`r0`, `r1`): their mean G, corrected along the mass-metric direction c of its bodies'
/// coordinates so that Φ̄ Δz + Φ̄ₜ h = Φ(q₁) − Φ(q₀) (see the module docs). `last` keeps the
/// direction of the last row's bodies, which a joint's next rows share.
#[inline(always)]
fn corrected_mean(r0: &Row, r1: &Row, dq: &[f64], q1: &[f64], mass: &[f64], h: f64, last: &mut Option<((BodyId, BodyId), Direction)>) -> Row {
    let mut ja = [0.5 * (r0.ja[0] + r1.ja[0]), 0.5 * (r0.ja[1] + r1.ja[1]), 0.5 * (r0.ja[2] + r1.ja[2])];
    let mut jb = [0.5 * (r0.jb[0] + r1.jb[0]), 0.5 * (r0.jb[1] + r1.jb[1]), 0.5 * (r0.jb[2] + r1.jb[2])];
    let phi_t = 0.5 * (r0.phi_t + r1.phi_t);
    let (ca, cb, den) = match *last {
        Some((pair, dir)) if pair == (r1.a, r1.b) => dir,
        _ => {
            let dir = correction_direction(r1.a, r1.b, dq, mass);
            *last = Some(((r1.a, r1.b), dir));
            dir
        }
    };
    let (mut lin, mut scale) = (0.0, 1.0f64);
    for (body, g) in [(r1.a, &ja), (r1.b, &jb)] {
        if let Some(c) = body.col() {
            let (z, p) = (&dq[c..c + 3], &q1[c..c + 2]);
            lin += g[0] * z[0] + g[1] * z[1] + g[2] * z[2];
            // (No NaN check here: a NaN residual stops the iteration anyway.)
            for x in [p[0].abs(), p[1].abs()] {
                if x > scale {
                    scale = x;
                }
            }
        }
    }
    let mis = r1.phi - r0.phi - lin - phi_t * h;
    if mis.abs() > 1e-15 * scale && den > 0.0 {
        let s = mis / den;
        for k in 0..3 {
            ja[k] += s * ca[k];
            jb[k] += s * cb[k];
        }
    }
    Row { ja, jb, phi_t, ..*r1 }
}

/// The largest |x|, NaN if any x is NaN (so that a diverged iterate is never taken for a
/// converged one).
fn max_abs(xs: impl Iterator<Item = f64>) -> f64 {
    let (mut m, mut nan) = (0.0f64, false);
    for x in xs {
        let a = x.abs();
        nan |= a.is_nan();
        if a > m {
            m = a;
        }
    }
    if nan {
        f64::NAN
    } else {
        m
    }
}

/// ½ vᵀ M v with M flattened (m, m, I per moving body).
fn kinetic(mass: &[f64], v: &[f64]) -> f64 {
    mass.iter().zip(v).map(|(m, x)| 0.5 * m * x * x).sum()
}

/// Removes from v (in the null space of the rows) its M-orthogonal projection on the
/// rigid motions whose momenta are conserved: the translations along x and y and the
/// rotation about the origin (body k at (x, y) moves by (−y, x, 1)), each only when no
/// load acts along it (`unloaded`) and the rows annihilate it (a free mechanism, or one
/// pinned to the ground at the origin for the rotation). What is left is M-orthogonal to
/// them, so scaling it keeps the momenta those motions measure (Σ m v and the angular
/// momentum about the origin).
fn remove_rigid_part(rows: &[Row], mass: &[f64], q: &[f64], unloaded: [bool; 3], v: &mut [f64]) {
    let nb = mass.len() / 3;
    let mode = |i: usize, k: usize| -> [f64; 3] {
        match i {
            0 => [1.0, 0.0, 0.0],
            1 => [0.0, 1.0, 0.0],
            _ => [-q[3 * k + 1], q[3 * k], 1.0],
        }
    };
    // Which modes the rows annihilate (to a tolerance above the joints' own rounding).
    let mut free = unloaded;
    for (i, f) in free.iter_mut().enumerate().filter(|(_, f)| **f) {
        let size = (0..nb).map(|k| mode(i, k).iter().fold(0.0f64, |a, x| a.max(x.abs()))).fold(1.0f64, f64::max);
        *f = rows.iter().all(|r| {
            let dot = |body: crate::model::BodyId, g: &[f64; 3]| {
                body.col().map(|c| {
                    let u = mode(i, c / 3);
                    g[0] * u[0] + g[1] * u[1] + g[2] * u[2]
                })
            };
            (dot(r.a, &r.ja).unwrap_or(0.0) + dot(r.b, &r.jb).unwrap_or(0.0)).abs() <= 1e-9 * size
        });
    }
    if !free.iter().any(|f| *f) {
        return;
    }
    let mut gram = nalgebra::Matrix3::<f64>::identity();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    for i in (0..3).filter(|i| free[*i]) {
        rhs[i] = (0..nb).map(|k| (0..3).map(|j| mode(i, k)[j] * mass[3 * k + j] * v[3 * k + j]).sum::<f64>()).sum();
        for l in (0..3).filter(|l| free[*l]) {
            gram[(i, l)] = (0..nb).map(|k| (0..3).map(|j| mode(i, k)[j] * mass[3 * k + j] * mode(l, k)[j]).sum::<f64>()).sum();
        }
    }
    let Some(c) = gram.lu().solve(&rhs) else { return };
    for k in 0..nb {
        for i in (0..3).filter(|i| free[*i]) {
            let u = mode(i, k);
            for j in 0..3 {
                v[3 * k + j] -= c[i] * u[j];
            }
        }
    }
}

fn fill_frames(out: &mut Vec<Frame>, nbodies: usize, q: &[f64], qd: &[f64]) {
    out.clear();
    out.extend((0..nbodies).map(|k| Frame::of(BodyId(k), q, qd, &[])));
}

/// Moves frames made by [`fill_frames`] (without velocities) to nearby coordinates q (the
/// next Newton iterate, or the next step's prediction): each body's orientation is turned
/// by δφ = φ − φ_frame, with cos δφ and sin δφ from their Taylor series where |δφ| ≤ 0.1
/// ([`crate::math::sin_cos_small`]), and made afresh from φ where the turn is larger. Most
/// turns are far smaller than that, so the iterations of many steps need no sine and
/// cosine of a large angle; each turn adds at most a few roundings to (cos φ, sin φ), and
/// the frames are made afresh every `RENEW_FRAMES` steps, so the error stays bounded.
fn turn_frames(frames: &mut [Frame], q: &[f64]) {
    for (k, f) in frames.iter_mut().enumerate() {
        let Some(c) = BodyId(k).col() else { continue };
        let (phi, d) = (q[c + 2], q[c + 2] - f.phi);
        f.r = crate::math::Vec2::new(q[c], q[c + 1]);
        f.cs = if d.abs() <= 0.1 {
            let (sd, cd) = crate::math::sin_cos_small(d);
            let (co, si) = f.cs;
            (co * cd - si * sd, si * cd + co * sd)
        } else {
            (phi.cos(), phi.sin())
        };
        f.phi = phi;
    }
}

fn eval_rows(model: &Model, frames: &[Frame], t: f64, out: &mut Vec<Row>) -> Result<(), SolveError> {
    out.clear();
    for c in &model.constraints {
        c.kind.eval(frames, t, out).map_err(|_| SolveError::Degenerate { t, constraint: c.name.clone() })?;
    }
    Ok(())
}

impl Midpoint {
    /// A workspace for `model` with the masses `mass` ([m, m, I] per moving body), which
    /// must all be positive, and no contacts or events (checked by the simulator).
    pub fn new(model: &Model, mass: &[[f64; 3]], opts: MidpointOptions) -> Result<Self, SolveError> {
        Ok(Self::build(model, mass, opts))
    }

    fn build(model: &Model, mass: &[[f64; 3]], opts: MidpointOptions) -> Self {
        let n = model.n_coords();
        let m = model.n_rows();
        let g = model.gravity;
        let wmass: Vec<[f64; 3]> = mass.iter().map(|m| [1.0 / m[0], 1.0 / m[1], 1.0 / m[2]]).collect();
        Midpoint {
            opts,
            counts: MidpointCounts::default(),
            mass: mass.iter().flatten().cloned().collect(),
            gravity: mass.iter().flat_map(|x| [x[0] * g.x, x[0] * g.y, 0.0]).collect(),
            frames0: Vec::new(),
            frames1: Vec::new(),
            framesm: Vec::new(),
            frames_age: None,
            frames_born: 0,
            rows0: Vec::with_capacity(m),
            rows1: Vec::with_capacity(m),
            rowsbar: Vec::with_capacity(m),
            rowsp: Vec::with_capacity(m),
            rows0_t: f64::NAN,
            rows0_q: vec![0.0; n],
            rows0_ok: false,
            framesp: Vec::new(),
            stiff: vec![0.0; mass.len()],
            curv: Vec::with_capacity(m),
            curv_age: CURVATURE_REUSE,
            turns: Vec::with_capacity(model.bodies.len()),
            slopes: vec![[f64::NAN; 2]; m],
            env: None,
            w: wmass.clone(),
            wmass,
            env_v: None,
            v1: vec![0.0; n],
            mu_v: vec![0.0; m],
            defect_booked: vec![0.0; m],
            carry: 0.0,
            carry_next: 0.0,
            eps_v: vec![0.0; m],
            mu_t: vec![0.0; m],
            vfree: vec![0.0; n],
            unloaded: {
                let none = model.loads.is_empty();
                [none && g.x == 0.0, none && g.y == 0.0, none && g.x == 0.0 && g.y == 0.0]
            },
            dq: vec![0.0; n],
            q1: vec![0.0; n],
            qm: vec![0.0; n],
            vm: vec![0.0; n],
            qbar: vec![0.0; n],
            r1: vec![0.0; n],
            b: vec![0.0; m],
            scratch: vec![0.0; n],
            lam: vec![0.0; m],
            v0: vec![0.0; model.loads.len()],
            instant_acc: vec![0.0; n],
            instant_lam: vec![0.0; m],
            instant_known: false,
            last_h: 0.0,
            last_acc: vec![0.0; n],
            last_lam: vec![0.0; m],
            frames_v: Vec::new(),
            rows_v: Vec::with_capacity(m),
            needs_frames_v: !model.loads.is_empty() || model.constraints.iter().any(|c| !matches!(c.kind, ConstraintKind::Pin(_))),
            ledger: StepLedger::new(model),
            total: StepLedger::new(model),
        }
    }

    /// Seeds the predictor with the accelerations and multipliers of the instantaneous
    /// dynamics at the current state (which the first step would otherwise solve for).
    pub fn seed(&mut self, qdd: &[f64], lambda: &[f64]) {
        self.instant_acc.copy_from_slice(qdd);
        self.instant_lam.copy_from_slice(lambda);
        self.instant_known = true;
        self.last_h = 0.0;
    }

    /// A workspace for new masses, with the same options and counts.
    pub fn rebuild(&mut self, model: &Model, mass: &[[f64; 3]]) {
        let counts = self.counts;
        *self = Self::build(model, mass, self.opts);
        self.counts = counts;
    }

    /// The options.
    pub fn opts(&self) -> MidpointOptions {
        self.opts
    }

    /// Work done so far.
    pub fn counts(&self) -> MidpointCounts {
        self.counts
    }

    /// True when this workspace was built for these masses.
    pub fn has_masses(&self, mass: &[[f64; 3]]) -> bool {
        self.mass.len() == 3 * mass.len() && self.mass.chunks(3).zip(mass).all(|(a, b)| a == b)
    }

    /// Forgets everything tied to the current state (after an outside change of it).
    pub fn reset(&mut self) {
        self.instant_known = false;
        self.carry = 0.0;
        self.last_h = 0.0;
        self.curv_age = CURVATURE_REUSE;
        self.rows0_ok = false;
        self.frames_age = None;
    }

    /// Advances (q, q̇) from t₀ by one step of length h, splitting it when Newton's
    /// method does not converge. Returns the ledger of the whole step.
    pub fn step(&mut self, model: &Model, t0: f64, h: f64, q: &mut [f64], qd: &mut [f64]) -> Result<&StepLedger, SolveError> {
        self.total.clear();
        self.step_split(model, t0, h, q, qd, 0)?;
        Ok(&self.total)
    }

    fn step_split(&mut self, model: &Model, t0: f64, h: f64, q: &mut [f64], qd: &mut [f64], depth: u32) -> Result<(), SolveError> {
        if self.attempt(model, t0, h, q, qd)? {
            self.total.add(&self.ledger);
            return Ok(());
        }
        if depth >= 12 {
            return Err(SolveError::Stiff { t: t0, h_min: h, held_by: "the midpoint method's Newton iteration".into() });
        }
        self.counts.splits += 1;
        self.step_split(model, t0, 0.5 * h, q, qd, depth + 1)?;
        self.step_split(model, t0 + 0.5 * h, 0.5 * h, q, qd, depth + 1)
    }

    /// The predicted Δq (into `dq`) and multipliers (into `lam`) for a step of length h
    /// from velocities `qd`: Δq = h q̇ + (h²/2) ā, the scheme's own form, with the step's
    /// mean acceleration ā and its λ predicted from their values q̈₀, λ₀ at the start (the
    /// instantaneous dynamics, [`Midpoint::instant`]) and their trend since the last
    /// step's means (which belong to its midpoint, h_last/2 earlier):
    ///
    /// ```text
    /// ā = q̈₀ + c (h / h_last) (q̈₀ − ā_last),   λ = λ₀ + c (h / h_last) (λ₀ − λ_last),
    /// ```
    ///
    /// c = `TREND` (1 would be the linear extrapolation to this step's midpoint). Before
    /// the first step since a reset, ā = q̈₀ and λ = λ₀. The start's values are exact
    /// where an extrapolation of step means alone lags (a chain whipping at 1/240 s steps
    /// needs fewer Newton iterations and matrices with it: BENCHMARKS.md, "History").
    fn predict(&mut self, h: f64, qd: &[f64]) {
        let hh = 0.5 * h * h;
        let f = if self.last_h > 0.0 { TREND * h / self.last_h } else { 0.0 };
        for (((d, v), a0), al) in self.dq.iter_mut().zip(qd).zip(&self.instant_acc).zip(&self.last_acc) {
            *d = h * v + hh * (a0 + f * (a0 - al));
        }
        for ((l, l0), ll) in self.lam.iter_mut().zip(&self.instant_lam).zip(&self.last_lam) {
            *l = l0 + f * (l0 - ll);
        }
    }

    /// The instantaneous dynamics at (q, q̇) at time t, for the predictor: q̈₀ and λ₀ of
    ///
    /// ```text
    /// M q̈ + Φqᵀ λ = Q,   Φq q̈ = γ    ⇒   (Φq M⁻¹ Φqᵀ) λ = Φq M⁻¹ Q − γ,   q̈ = M⁻¹ (Q − Φqᵀ λ),
    /// ```
    ///
    /// with `env_v` holding Φq M⁻¹ Φqᵀ factored at q already when `factored` (the last
    /// step's end-velocity matrix), else factored here. `frames`: the frames at q, without
    /// velocities (their sines and cosines are reused). False, leaving the instant
    /// unknown, if the rows cannot be evaluated or the matrix is singular; the predictor
    /// then starts from rest.
    fn instant(&mut self, model: &Model, t: f64, frames: &[Frame], qd: &[f64], factored: bool) -> bool {
        self.instant_known = false;
        // Frames with velocities, for the loads and for γ of the rows other than pins'.
        if self.needs_frames_v {
            self.frames_v.clear();
            self.frames_v.extend(frames.iter().enumerate().map(|(k, f)| match BodyId(k).col() {
                Some(c) => Frame { v: crate::math::Vec2::new(qd[c], qd[c + 1]), omega: qd[c + 2], ..*f },
                None => *f,
            }));
        }
        // −γ into λ: a pin's from its rows at q (`rows0`, current here) and the angular
        // velocities, the other kinds' from their rows evaluated with the velocities.
        let omega = |b: BodyId| b.col().map_or(0.0, |c| qd[c + 2]);
        let mut r = 0;
        for c in &model.constraints {
            let k = c.kind.rows();
            if let ConstraintKind::Pin(pin) = &c.kind {
                let g = crate::constraint::Pin::gamma_from_rows(&self.rows0[r..r + 2], omega(pin.a.body), omega(pin.b.body));
                self.instant_lam[r] = -g[0];
                self.instant_lam[r + 1] = -g[1];
            } else {
                self.rows_v.clear();
                if c.kind.eval(&self.frames_v, t, &mut self.rows_v).is_err() || self.rows_v.len() != k {
                    return false;
                }
                for (l, row) in self.instant_lam[r..r + k].iter_mut().zip(&self.rows_v) {
                    *l = -row.gamma;
                }
            }
            r += k;
        }
        // M⁻¹ Q.
        self.scratch.copy_from_slice(&self.gravity);
        for l in &model.loads {
            l.apply_full(&self.frames_v, t, &mut self.scratch);
        }
        for ((a, q), w) in self.instant_acc.iter_mut().zip(&self.scratch).zip(self.wmass.as_flattened()) {
            *a = q * w;
        }
        if !self.rows0.is_empty() {
            let env = self.env_v.get_or_insert_with(|| Envelope::new(&self.rows0));
            if !factored && !env.factor(&self.rows0, &self.wmass) {
                return false;
            }
            // The envelope holds Φq and M⁻¹ Φqᵀ at q (the rows' Jacobian) as it factored them.
            env.solve_between(&mut self.instant_acc, 1.0, &mut self.instant_lam);
        }
        self.instant_known = self.instant_acc.iter().chain(&self.instant_lam).all(|x| x.is_finite());
        self.instant_known
    }

    /// One step of length h without splitting: Ok(true) and the state moved when Newton
    /// converged, Ok(false) and the state untouched when it did not.
    fn attempt(&mut self, model: &Model, t0: f64, h: f64, q: &mut [f64], qd: &mut [f64]) -> Result<bool, SolveError> {
        let nbodies = model.bodies.len();
        // The state at the start: rows and potentials.
        let fresh = self.rows0_ok && self.rows0_t == t0 && self.rows0_q.as_slice() == &*q;
        if !fresh || self.frames1.len() != nbodies {
            self.frames_age = None;
        }
        if !fresh || !model.loads.is_empty() {
            fill_frames(&mut self.frames0, nbodies, q, qd);
        }
        if !fresh {
            eval_rows(model, &self.frames0, t0, &mut self.rows0)?;
        }
        for (v, l) in self.v0.iter_mut().zip(&model.loads) {
            *v = l.potential(&self.frames0);
        }
        if !self.instant_known {
            // After a reset or a singular instant: solve the start's dynamics afresh.
            fill_frames(&mut self.frames0, nbodies, q, qd);
            let frames = std::mem::take(&mut self.frames0);
            if !self.instant(model, t0, &frames, qd, false) {
                self.instant_acc.iter_mut().chain(&mut self.instant_lam).for_each(|x| *x = 0.0);
            }
            self.frames0 = frames;
        }
        self.predict(h, qd);
        let max_iter = 4 * self.opts.iterations_per_matrix.max(1);
        let mut since_matrix = usize::MAX;
        let mut updated = false;
        let mut last = f64::INFINITY;
        for iteration in 0..max_iter {
            self.counts.iterations += 1;
            self.end_rows(model, t0, h, q, iteration == 0)?;
            let res_phi = max_abs(self.rows1.iter().map(|r| r.phi));
            self.mid_terms(model, t0, h, q, qd)?;
            // |r₁ / M̃|.
            let res_q = max_abs(self.r1.iter().zip(self.w.as_flattened()).map(|(r, w)| r * w));
            if !(res_phi.is_finite() && res_q.is_finite()) {
                return Ok(false);
            }
            // Converged: the joints close and the momentum balance holds to the tolerance
            // (after at least one update, so that λ belongs to this step). The energy
            // balance misses by the iterate's defect (2/h²) Δqᵀ r₁ − λᵀ (Φ(q₁) − Φ(q₀)),
            // which the end velocities take out exactly.
            if updated && res_phi <= self.opts.tol && res_q <= MOMENTUM_TOL * self.opts.tol {
                let e_newton = self.energy_defect(h);
                if !self.end_velocities(h, q, qd, e_newton) {
                    return Ok(false);
                }
                self.accept(model, t0, h, q, qd, res_phi);
                return Ok(true);
            }
            let res = res_phi.max(res_q);
            // Rebuild the matrix at the start, after `iterations_per_matrix` iterations with
            // it, or when the residual stopped falling fast.
            if since_matrix >= self.opts.iterations_per_matrix || (since_matrix > 0 && res > REBUILD_BELOW * last) {
                if !self.factor(model, t0 + h, h, since_matrix == usize::MAX)? {
                    return Ok(false);
                }
                since_matrix = 0;
            }
            last = res;
            since_matrix += 1;
            updated = true;
            self.update(h);
        }
        Ok(false)
    }

    /// The energy a step from (q₀, v₀) may leave unbalanced where it has no free motion and
    /// no driver to take its defect: a share of the mechanical energy scale proportional to
    /// the step, so that the ledger's error over a run does not depend on the step length.
    /// Needs the start's potentials (`v0`, set by `attempt`).
    fn energy_tol(&self, h: f64, q0: &[f64], v0: &[f64]) -> f64 {
        let kinetic = kinetic(&self.mass, v0);
        let gravity: f64 = self.gravity.iter().zip(q0).map(|(f, x)| (f * x).abs()).sum();
        let scale = kinetic + gravity + self.v0.iter().map(|v| v.abs()).sum::<f64>();
        self.opts.energy_tol * h * scale
    }

    /// T₁ + V₁ − T₀ − V₀ − U of the current iterate, J (zero at the solution).
    fn energy_defect(&self, h: f64) -> f64 {
        let work: f64 = self.dq.iter().zip(&self.r1).map(|(d, r)| d * r).sum();
        let gap: f64 = self.lam.iter().zip(self.rows1.iter().zip(&self.rows0)).map(|(l, (a, b))| l * (a.phi - b.phi)).sum();
        2.0 / (h * h) * work - gap
    }

    /// q₁ = q₀ + Δq and the rows there (r₂ = Φ(q₁, t₁) in `rows1`). The frames are turned
    /// from the last iterate's (see [`turn_frames`]), and on a step's first iteration
    /// (`first`) from the last step's end, except every `RENEW_FRAMES` steps or after any
    /// other change of the state, when they are made afresh.
    fn end_rows(&mut self, model: &Model, t0: f64, h: f64, q0: &[f64], first: bool) -> Result<(), SolveError> {
        for ((x, a), d) in self.q1.iter_mut().zip(q0).zip(&self.dq) {
            *x = a + d;
        }
        if first {
            match self.frames_age.take() {
                Some(age) if age < RENEW_FRAMES => {
                    turn_frames(&mut self.frames1, &self.q1);
                    self.frames_born = age + 1;
                }
                _ => {
                    fill_frames(&mut self.frames1, model.bodies.len(), &self.q1, &[]);
                    self.frames_born = 0;
                }
            }
        } else {
            turn_frames(&mut self.frames1, &self.q1);
        }
        eval_rows(model, &self.frames1, t0 + h, &mut self.rows1)
    }

    /// The midpoint q̄, Δq/h and its frames.
    fn midpoint_frames(&mut self, model: &Model, h: f64, q0: &[f64]) {
        for (k, (a, d)) in q0.iter().zip(&self.dq).enumerate() {
            self.qm[k] = a + 0.5 * d;
            self.vm[k] = d / h;
        }
        fill_frames(&mut self.framesm, model.bodies.len(), &self.qm, &self.vm);
    }

    /// After [`Midpoint::end_rows`]: Φ̄ (in `rowsbar`), Q̄ and the
    /// loads' ledger, and r₁ at the current iterate Δq.
    fn mid_terms(&mut self, model: &Model, t0: f64, h: f64, q0: &[f64], v0: &[f64]) -> Result<(), SolveError> {
        let (tm, hh) = (t0 + 0.5 * h, 0.5 * h * h);
        if !model.loads.is_empty() {
            self.midpoint_frames(model, h, q0);
        }
        // The bodies' turns, for the discrete gradients in closed form.
        self.turns.clear();
        self.turns.extend(self.frames1.iter().enumerate().map(|(k, f)| match BodyId(k).col() {
            Some(c) => Turn::new(f, self.dq[c + 2]),
            None => Turn::NONE,
        }));
        // r₁ without the joints' part, which the loop below adds row by row as it finds Φ̄.
        self.loads(model, tm, h);
        for ((((r, m), d), v), f) in self.r1.iter_mut().zip(&self.mass).zip(&self.dq).zip(v0).zip(&self.qbar) {
            *r = m * (d - h * v) - hh * f;
        }
        // Φ̄ is written over the last iterate's rows (the same bodies, row for row).
        if self.rowsbar.len() != self.rows1.len() {
            self.rowsbar.clone_from(&self.rows1);
        }
        let (dq, mass, q1, r1) = (&self.dq, &self.mass, &self.q1, &mut self.r1);
        // A joint's rows share their two bodies, so their correction direction is found once.
        let mut last: Option<((BodyId, BodyId), Direction)> = None;
        let mut r = 0;
        for c in &model.constraints {
            let k = c.kind.rows();
            if let ConstraintKind::Pin(pin) = &c.kind {
                // (A pin's Φ̄ has Φₜ = 0, like the rows it is written over.)
                let g = pin.discrete_gradient(&self.turns);
                for (i, (ja, jb, slope)) in g.iter().enumerate() {
                    let bar = &mut self.rowsbar[r + i];
                    bar.ja = *ja;
                    bar.jb = *jb;
                    self.slopes[r + i] = [2.0 * slope[0], 2.0 * slope[1]];
                }
                // Φ̄ᵀλ of both rows at once: (λx, λy) on the first body's translation and its
                // negative on the second's, the angle columns' sum on the angles.
                let (lx, ly) = (hh * self.lam[r], hh * self.lam[r + 1]);
                for (body, sign, angle) in [(pin.a.body, 1.0, [g[0].0[2], g[1].0[2]]), (pin.b.body, -1.0, [g[0].1[2], g[1].1[2]])] {
                    if let Some(c) = body.col() {
                        r1[c] += sign * lx;
                        r1[c + 1] += sign * ly;
                        r1[c + 2] += angle[0] * lx + angle[1] * ly;
                    }
                }
            } else {
                for i in r..r + k {
                    self.rowsbar[i] = corrected_mean(&self.rows0[i], &self.rows1[i], dq, q1, mass, h, &mut last);
                    crate::linalg::add_row_t(&self.rowsbar[i], hh * self.lam[i], r1);
                }
            }
            r += k;
        }
        Ok(())
    }

    /// Q̄ (gravity, springs by their discrete gradients, other loads at the midpoint) and
    /// the loads' work and impulses over the step, from the midpoint frames.
    fn loads(&mut self, model: &Model, tm: f64, h: f64) {
        let (dq, mass) = (&self.dq, &self.mass);
        self.qbar.copy_from_slice(&self.gravity);
        for (li, l) in model.loads.iter().enumerate() {
            let (force, moment, power);
            if l.is_conservative() {
                let (a, b) = load_bodies(&l.kind);
                let cols = [a.col(), b.col()];
                for c in cols.iter().flatten() {
                    self.scratch[*c..*c + 3].iter_mut().for_each(|x| *x = 0.0);
                }
                let (_, f, mo) = l.apply_full(&self.framesm, tm, &mut self.scratch);
                let (ca, cb, den) = correction_direction(a, b, dq, mass);
                let mut qdz = 0.0;
                for &c in cols.iter().flatten() {
                    qdz += self.scratch[c..c + 3].iter().zip(&dq[c..c + 3]).map(|(f, d)| f * d).sum::<f64>();
                }
                let mis = l.potential(&self.frames1) - self.v0[li] + qdz;
                let s = if den > 0.0 && mis.abs() > 1e-15 * (1.0 + self.v0[li].abs()) { mis / den } else { 0.0 };
                for (col, cd) in [(cols[0], ca), (cols[1], cb)] {
                    if let Some(c) = col {
                        for (k, ck) in cd.iter().enumerate() {
                            self.qbar[c + k] += self.scratch[c + k] - s * ck;
                        }
                    }
                }
                force = f;
                moment = mo;
                power = 0.0;
            } else {
                let (p, f, mo) = l.apply_full(&self.framesm, tm, &mut self.qbar);
                force = f;
                moment = mo;
                power = p;
            }
            self.ledger.load_work[li] = power * h;
            self.ledger.load_impulse[li] = [force.x * h, force.y * h, moment * h];
        }
    }

    /// Builds and factors the Schur complement J M̃⁻¹ Jᵀ at the current iterate.
    fn factor(&mut self, model: &Model, t1: f64, h: f64, first_of_step: bool) -> Result<bool, SolveError> {
        self.counts.factorizations += 1;
        let mut rows = std::mem::take(&mut self.rowsp);
        // Geometric stiffness per body: Σ λᵣ times each row's 2 ∂Φ̄_φ/∂Δφ (`slopes`, exact,
        // for pins) or ∂²Φᵣ/∂φ² (`curv`, for the other kinds). The curvatures change with
        // the pose only, slowly from step to step, so those found at one step serve the
        // first matrix of up to CURVATURE_REUSE further steps; a step that needs a second
        // matrix, or the next one after that, finds them afresh.
        if !(first_of_step && self.curv_age < CURVATURE_REUSE) {
            // In closed form where the constraint kind has them (pins), else by
            // differencing the rows in the angles.
            const DPHI: f64 = 1e-6;
            self.curv.clear();
            self.framesp.clear();
            let mut r = 0;
            for c in &model.constraints {
                let k = c.kind.rows();
                if matches!(c.kind, ConstraintKind::Pin(_)) {
                    // Pins have their exact slopes instead (`slopes`).
                    self.curv.extend([[0.0; 2]; 2]);
                } else if !c.kind.angle_curvatures(&self.frames1, &mut self.curv) {
                    if self.framesp.is_empty() {
                        // The frames at q₁ with every angle turned by DPHI (by a rotation
                        // of the frames, not new sines and cosines).
                        let (cd, sd) = (DPHI.cos(), DPHI.sin());
                        self.framesp.extend(self.frames1.iter().enumerate().map(|(b, f)| {
                            if b == 0 {
                                return *f;
                            }
                            let (co, si) = f.cs;
                            Frame { phi: f.phi + DPHI, cs: (co * cd - si * sd, si * cd + co * sd), ..*f }
                        }));
                    }
                    rows.clear();
                    if c.kind.eval(&self.framesp, t1, &mut rows).is_ok() && rows.len() == k {
                        self.curv.extend(rows.iter().zip(&self.rows1[r..r + k]).map(|(rp, rm)| [(rp.ja[2] - rm.ja[2]) / DPHI, (rp.jb[2] - rm.jb[2]) / DPHI]));
                    } else {
                        self.curv.extend(std::iter::repeat_n([0.0; 2], k));
                    }
                }
                r += k;
            }
            self.curv_age = if first_of_step { 0 } else { CURVATURE_REUSE };
        } else {
            self.curv_age += 1;
        }
        let stiff = &mut self.stiff;
        stiff.iter_mut().for_each(|x| *x = 0.0);
        for (((row, c), slope), lam) in self.rows1.iter().zip(&self.curv).zip(&self.slopes).zip(&self.lam) {
            let c = if slope[0].is_nan() { c } else { slope };
            // (Body k is entry k − 1; the ground has none.)
            if row.a.0 != 0 {
                stiff[row.a.0 - 1] += lam * c[0];
            }
            if row.b.0 != 0 {
                stiff[row.b.0 - 1] += lam * c[1];
            }
        }
        self.rowsp = rows;
        let quarter = 0.25 * h * h;
        for (k, w) in self.w.iter_mut().enumerate() {
            let m = &self.mass[3 * k..3 * k + 3];
            // M̃ is kept at least half of M so that the Schur complement stays positive.
            let mt = (m[2] + quarter * self.stiff[k]).max(0.5 * m[2]);
            *w = [self.wmass[k][0], self.wmass[k][1], 1.0 / mt];
        }
        // The envelope keeps the blocks of J₁ and W J̄ᵀ it is filled from, which the
        // updates with this matrix use.
        let env = self.env.get_or_insert_with(|| Envelope::new(&self.rowsbar));
        Ok(env.factor_lu(&self.rows1, &self.rowsbar, &self.w))
    }

    /// One Newton update of Δq and λ with the factored matrix.
    fn update(&mut self, h: f64) {
        let hh = 0.5 * h * h;
        let Some(env) = self.env.as_mut() else { return };
        // With J₁ = Φq(q₁) and J̄ = Φ̄ as factored: μ = (J₁ W J̄ᵀ)⁻¹ (r₂ − J₁ W r₁),
        // δq = −W (r₁ + J̄ᵀ μ),  δλ = μ / (h²/2).
        for ((s, r), w) in self.scratch.iter_mut().zip(&self.r1).zip(self.w.as_flattened()) {
            *s = r * w;
        }
        for (b, row) in self.b.iter_mut().zip(&self.rows1) {
            *b = row.phi;
        }
        // μ into b, and W r₁ + W J̄ᵀ μ into scratch.
        env.solve_between(&mut self.scratch, -1.0, &mut self.b);
        // δq = −(W r₁ + W J̄ᵀ μ).
        for (d, s) in self.dq.iter_mut().zip(&self.scratch) {
            *d -= s;
        }
        let inv_hh = 1.0 / hh;
        for (l, mu) in self.lam.iter_mut().zip(&self.b) {
            *l += mu * inv_hh;
        }
    }

    /// The end velocities v₁ (into `v1`) of the converged step.
    ///
    /// The trapezoidal v* = 2Δq/h − v₀ meets the joints' velocity constraints only on
    /// average over the step (Φ̄ (v₀ + v*) = −2 Φ̄ₜ), so each step would hand its defect
    /// to the next with the sign flipped, and a chain whipping at 1/240 s steps builds up
    /// relative joint speeds of tens of m/s that hold a fifth of its energy. So v* is
    /// projected in the mass metric onto Φq(q₁) v + Φₜ = 0 by the impulse −Φqᵀ μ:
    ///
    /// ```text
    /// v_c = v* − M⁻¹ Φqᵀ μ,    S μ = ε,    S = Φq M⁻¹ Φqᵀ,    ε = Φq v* + Φₜ.
    /// ```
    ///
    /// The impulse does the work T(v_c) − T(v*) = μᵀΦₜ − ½ μᵀε. The first part is the
    /// drivers' (their rows' μ times their imposed rates), booked to them in the ledger.
    /// The second is the defect's energy, O(h⁴) a step. The Newton iterate itself leaves
    /// T(v*) off the energy balance by `e_newton` (E_N of the module docs). The step gives
    /// ½ μᵀε − E_N back to the free motion, so that the energy balance is exact: v_c
    /// splits M-orthogonally into the part the drivers impose, v_p = −M⁻¹ Φqᵀ S⁻¹ Φₜ,
    /// the rigid motions whose momenta are conserved (see [`remove_rigid_part`]), and the
    /// rest, v_d, which is scaled by β with β² = 1 + (½ μᵀε − E_N) / T(v_d). Scaling a
    /// vector of the null space keeps the velocity constraints, and M-orthogonality keeps
    /// the other parts' momenta and energies. (Without rows there is no projection, and
    /// only E_N is taken out.)
    ///
    /// When the scaling would change T(v_d) by more than `MAX_RESCALE` of it (too little
    /// free motion: a mechanism its drivers move entirely), the drivers take that energy
    /// instead, booked in proportion to their rates. Without drivers (a mechanism at rest)
    /// the energy is carried to the next step that has free motion to take it, and the
    /// step is refused (false, to split it) when its own share is above the step's energy
    /// tolerance ([`Midpoint::energy_tol`]).
    fn end_velocities(&mut self, h: f64, q0: &[f64], v0: &[f64], e_newton: f64) -> bool {
        for ((v, d), a) in self.v1.iter_mut().zip(&self.dq).zip(v0) {
            *v = 2.0 * d / h - a;
        }
        self.defect_booked.iter_mut().for_each(|x| *x = 0.0);
        // The energy to give back to the free motion: the projection's defect, less the
        // iterate's own energy defect.
        let mut give = -e_newton;
        let mut rates = 0.0;
        if !self.rows1.is_empty() {
            let env = self.env_v.get_or_insert_with(|| Envelope::new(&self.rows1));
            if !env.factor(&self.rows1, &self.wmass) {
                return false;
            }
            for (b, r) in self.mu_v.iter_mut().zip(&self.rows1) {
                *b = r.phi_t;
            }
            env.add_left_dot(&self.v1, 1.0, &mut self.mu_v);
            self.eps_v.copy_from_slice(&self.mu_v);
            env.solve_mut(&mut self.mu_v);
            env.add_right_weighted_t(&self.mu_v, -1.0, &mut self.v1);
            give += 0.5 * self.mu_v.iter().zip(&self.eps_v).map(|(m, e)| m * e).sum::<f64>();
            rates = self.rows1.iter().map(|r| r.phi_t.abs()).sum();
        }
        // With the defect earlier steps at rest could not give away.
        let own = give;
        give += self.carry;
        self.carry_next = 0.0;
        if give == 0.0 {
            return true;
        }
        // The free motion v_h = v_c − v_p.
        self.vfree.copy_from_slice(&self.v1);
        if let Some(env) = self.env_v.as_mut().filter(|_| rates > 0.0) {
            for (b, r) in self.mu_t.iter_mut().zip(&self.rows1) {
                *b = r.phi_t;
            }
            env.solve_mut(&mut self.mu_t);
            env.add_right_weighted_t(&self.mu_t, 1.0, &mut self.vfree);
        }
        remove_rigid_part(&self.rows1, &self.mass, &self.q1, self.unloaded, &mut self.vfree);
        let t_d = kinetic(&self.mass, &self.vfree);
        let raise = give / t_d;
        if raise.is_finite() && raise.abs() <= MAX_RESCALE {
            let s = (1.0 + raise).sqrt() - 1.0;
            for (v, d) in self.v1.iter_mut().zip(&self.vfree) {
                *v += s * d;
            }
            return true;
        }
        // Too little free motion (a mechanism the drivers move entirely, or one at rest
        // between them): the drivers, which impose the motion, take the energy in
        // proportion to their rates.
        if rates > 0.0 {
            for (b, r) in self.defect_booked.iter_mut().zip(&self.rows1) {
                *b = give * r.phi_t.abs() / rates;
            }
            return true;
        }
        self.carry_next = give;
        own.abs() <= self.energy_tol(h, q0, v0)
    }

    /// Moves the state to the converged iterate and records the step.
    fn accept(&mut self, model: &Model, t0: f64, h: f64, q: &mut [f64], qd: &mut [f64], violation: f64) {
        for k in 0..q.len() {
            let v1 = self.v1[k];
            self.last_acc[k] = (v1 - qd[k]) / h;
            q[k] = self.q1[k];
            qd[k] = v1;
        }
        self.last_lam.copy_from_slice(&self.lam);
        self.last_h = h;
        self.carry = self.carry_next;
        let mut r = 0;
        for (ci, c) in model.constraints.iter().enumerate() {
            self.ledger.constraint_work[ci] = 0.0;
            for _ in 0..c.kind.rows() {
                // The step's multipliers over Δq, and the end-velocity impulse (see
                // `end_velocities`).
                self.ledger.constraint_work[ci] += self.lam[r] * self.rowsbar[r].phi_t * h + self.mu_v[r] * self.rows1[r].phi_t - self.defect_booked[r];
                r += 1;
            }
        }
        self.ledger.violation = violation;
        std::mem::swap(&mut self.rows0, &mut self.rows1);
        self.rows0_t = t0 + h;
        self.rows0_q.copy_from_slice(q);
        self.rows0_ok = true;
        // The next step's predictor starts from the dynamics here; the end-velocity step
        // has just factored Φq M⁻¹ Φqᵀ at these coordinates.
        let frames = std::mem::take(&mut self.frames1);
        self.instant(model, t0 + h, &frames, qd, true);
        self.frames1 = frames;
        self.frames_age = Some(self.frames_born);
    }
}
