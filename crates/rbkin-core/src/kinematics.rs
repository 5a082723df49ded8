//! Kinematic analysis on absolute coordinates q = [x, y, φ] per body.
//!
//! - Position: Newton–Raphson on Φ(q, t) = 0 with minimum-norm steps
//!   Δq = −Φq⁺ Φ; where a full step does not reduce ‖Φ‖ it is halved (a damped
//!   least-squares step), and a fixed number of failures is reported with the residual.
//!   Moving to a new time is a continuation: small time steps with a second-order
//!   predictor q + q̇ h + ½ q̈ h², so the assembly branch the scene was drawn in is kept.
//! - Velocity: Φq q̇ = −Φt.
//! - Acceleration: Φq q̈ = γ.
//!
//! Where the mechanism keeps free coordinates after its drivers (dof > 0), q̇ is the
//! velocity closest to the scene's stated initial velocities that satisfies the
//! constraints, and q̈ the smallest acceleration that does; a report marks both.

use crate::constraint::Row;
use crate::error::SolveError;
use crate::linalg::{row_dot, Factored, SparseNormal, DENSE_LIMIT};
use crate::model::{BodyId, Frame, Model, State};

/// Solver settings.
#[derive(Clone, Debug)]
pub struct SolveOptions {
    /// Newton stops when ‖Φ‖∞ falls below this (m or rad).
    pub tolerance: f64,
    /// Newton iteration limit per solve.
    pub max_iterations: usize,
    /// Continuation: the largest change of any body angle per step, rad.
    pub max_turn_per_step: f64,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { tolerance: 1e-12, max_iterations: 50, max_turn_per_step: 0.05 }
    }
}

/// Reusable solver workspace for one model.
pub struct Kinematics<'m> {
    model: &'m Model,
    opts: SolveOptions,
    rows: Vec<Row>,
    frames: Vec<Frame>,
    sparse: Option<SparseNormal>,
    /// Rows switched off (a sliding contact's no-slip row): evaluated as 0 = 0.
    off: Vec<bool>,
    /// Per-row shift of Φ (a contact that starts rolling again at a new phase).
    shift: Vec<f64>,
    /// Per-row period of Φ (0: none), so that a shifted periodic row is wrapped again.
    period: Vec<f64>,
    /// Constraints placed anew at a later pose ([`Kinematics::place`]), in place of the
    /// model's, by constraint index.
    placed: Vec<Option<crate::constraint::ConstraintKind>>,
}

impl<'m> Kinematics<'m> {
    /// A solver for `model`.
    pub fn new(model: &'m Model, opts: SolveOptions) -> Self {
        Kinematics {
            model,
            opts,
            rows: Vec::with_capacity(model.n_rows()),
            frames: Vec::with_capacity(model.bodies.len()),
            sparse: None,
            off: {
                let mut off = Vec::with_capacity(model.n_rows());
                for (ci, c) in model.constraints.iter().enumerate() {
                    off.extend(std::iter::repeat_n(c.kind.starts_open() || model.starts_dormant(ci), c.kind.rows()));
                }
                off
            },
            shift: vec![0.0; model.n_rows()],
            period: model.constraints.iter().flat_map(|c| (0..c.kind.rows()).map(|k| c.kind.row_period(k))).collect(),
            placed: Vec::new(),
        }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Evaluates every constraint row at (q, q̇, t) into the workspace.
    pub fn eval(&mut self, q: &[f64], qd: &[f64], t: f64) -> Result<&[Row], SolveError> {
        self.frames.clear();
        for k in 0..self.model.bodies.len() {
            self.frames.push(Frame::of(BodyId(k), q, qd, &[]));
        }
        self.rows.clear();
        for (ci, c) in self.model.constraints.iter().enumerate() {
            let kind = self.placed.get(ci).and_then(|p| p.as_ref()).unwrap_or(&c.kind);
            if kind.eval(&self.frames, t, &mut self.rows).is_err() {
                return Err(SolveError::Degenerate { t, constraint: c.name.clone() });
            }
        }
        for (k, r) in self.rows.iter_mut().enumerate() {
            if self.shift[k] != 0.0 {
                r.phi = crate::constraint::gear::wrap(r.phi - self.shift[k], self.period[k]);
            }
            if self.off[k] {
                *r = Row { phi: 0.0, ja: [0.0; 3], jb: [0.0; 3], phi_t: 0.0, gamma: 0.0, ..*r };
            }
        }
        Ok(&self.rows)
    }

    /// Switches row `row` off (true) or on again; switching on re-zeroes it at pose `q`, so
    /// a contact that stops sliding rolls on from where it is.
    pub fn set_row_off(&mut self, row: usize, off: bool, q: &[f64], t: f64) -> Result<(), SolveError> {
        if !off && self.off[row] {
            self.off[row] = false;
            self.shift[row] = 0.0;
            let phi = self.eval(q, &[], t)?[row].phi;
            self.shift[row] = phi;
        }
        self.off[row] = off;
        Ok(())
    }

    /// Places constraint `ci` where the bodies are at pose `q` and switches its rows on
    /// (except those in `keep_off`, by index within the constraint), re-zeroed there: a pin's
    /// or weld's points are re-taken ([`crate::constraint::ConstraintKind::placed`]), every
    /// other kind's rows are shifted to hold at `q`.
    pub fn place(&mut self, ci: usize, q: &[f64], t: f64, keep_off: &[usize]) -> Result<(), SolveError> {
        let model = self.model;
        let frames: Vec<Frame> = (0..model.bodies.len()).map(|k| Frame::of(BodyId(k), q, &[], &[])).collect();
        if self.placed.len() < model.constraints.len() {
            self.placed.resize(model.constraints.len(), None);
        }
        self.placed[ci] = model.constraints[ci].kind.placed(&frames);
        let o: usize = model.constraints[..ci].iter().map(|c| c.kind.rows()).sum();
        for r in 0..model.constraints[ci].kind.rows() {
            self.off[o + r] = true;
            self.set_row_off(o + r, keep_off.contains(&r), q, t)?;
        }
        Ok(())
    }

    /// Constraint `ci` as it is solved: placed anew ([`Kinematics::place`]) or the model's.
    pub fn kind(&self, ci: usize) -> &crate::constraint::ConstraintKind {
        self.placed.get(ci).and_then(|p| p.as_ref()).unwrap_or(&self.model.constraints[ci].kind)
    }

    /// Takes the switched-off rows, their shifts and the placed constraints of `other` (a
    /// solver of the same model), so that this one solves the same equations.
    pub fn copy_switches(&mut self, other: &Kinematics) {
        self.off.clone_from(&other.off);
        self.shift.clone_from(&other.shift);
        self.placed.clone_from(&other.placed);
    }

    /// True when row `row` is switched off.
    pub fn is_row_off(&self, row: usize) -> bool {
        self.off[row]
    }

    /// True when any row is switched off (a sliding or open contact).
    pub fn any_row_off(&self) -> bool {
        self.off.iter().any(|o| *o)
    }

    /// The rows of the last [`Kinematics::eval`].
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// The body frames of the last [`Kinematics::eval`] (ground first).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The Newton tolerance of [`Kinematics::assemble`] at pose `q` (m or rad).
    pub fn newton_tolerance(&self, q: &[f64]) -> f64 {
        self.opts.tolerance * self.scale(q)
    }

    /// Factors Φq of the rows in the workspace, reusing the sparse pattern and symbolic
    /// factorization between calls for large models.
    fn factor(&mut self) -> Factored {
        let n = self.model.n_coords();
        if n > DENSE_LIMIT && !self.rows.is_empty() {
            let sp = self.sparse.get_or_insert_with(|| SparseNormal::new(&self.rows, n));
            if sp.factor(&self.rows, &vec![[1.0; 3]; n / 3]) {
                return Factored::Sparse { normal: Box::new(sp.clone()), rows: self.rows.clone() };
            }
            return Factored::dense_or_pinv(&self.rows, n);
        }
        Factored::new(&self.rows, n)
    }

    fn residual(&self) -> (f64, usize) {
        let mut worst = (0.0, 0);
        for (k, r) in self.rows.iter().enumerate() {
            if !(r.phi.abs() <= worst.0) {
                worst = (r.phi.abs(), k);
            }
        }
        worst
    }

    fn row_owner(&self, row: usize) -> String {
        let mut k = 0;
        for c in &self.model.constraints {
            k += c.kind.rows();
            if row < k {
                return c.name.clone();
            }
        }
        String::from("?")
    }

    fn scale(&self, q: &[f64]) -> f64 {
        // Lengths of the scene set the tolerance scale (a cm-sized linkage needs no looser
        // tolerance than a metre-sized one, but a 100 m one does).
        let m = q.chunks(3).map(|c| c[0].abs().max(c[1].abs())).fold(1.0, f64::max);
        m.min(1e6)
    }

    /// Newton–Raphson on Φ(q, t) = 0 from the guess in `q`. Returns the iterations used.
    ///
    /// The factorization of Φq is kept while it keeps cutting the residual by 4× per step
    /// (a chord step, which costs a solve instead of a factorization); otherwise Φq is
    /// refactored at the current q, and a full Newton step that does not reduce ‖Φ‖ is
    /// halved until it does.
    pub fn assemble(&mut self, q: &mut [f64], t: f64) -> Result<usize, SolveError> {
        let n = q.len();
        let tol = self.opts.tolerance * self.scale(q);
        self.eval(q, &[], t)?;
        let (mut res, _) = self.residual();
        let mut trial = vec![0.0; n];
        let mut rhs = vec![0.0; self.rows.len()];
        let mut fac: Option<Factored> = None;
        let mut fresh = false;
        for it in 0..self.opts.max_iterations {
            if res <= tol && it > 0 || res <= 0.1 * tol {
                return Ok(it);
            }
            // self.rows holds Φ at q here.
            let f = match &fac {
                Some(f) => f,
                None => {
                    fresh = true;
                    fac.insert(self.factor())
                }
            };
            for (x, r) in rhs.iter_mut().zip(&self.rows) {
                *x = -r.phi;
            }
            let dq = f.solve(&rhs);
            let mut lambda = 1.0;
            loop {
                for k in 0..n {
                    trial[k] = q[k] + lambda * dq[k];
                }
                self.eval(&trial, &[], t)?;
                let (r, _) = self.residual();
                if r < 0.25 * res || r <= tol || (fresh && (r < res || lambda < 1e-3)) {
                    q.copy_from_slice(&trial);
                    res = r;
                    break;
                }
                if !fresh {
                    // A stale factorization stopped paying: refactor at q.
                    self.eval(q, &[], t)?;
                    fac = None;
                    break;
                }
                lambda *= 0.5;
            }
            if fac.is_some() {
                fresh = false;
            }
            if !res.is_finite() {
                break;
            }
        }
        if res <= tol {
            return Ok(self.opts.max_iterations);
        }
        let (_, worst) = self.residual();
        Err(SolveError::NoConvergence { t, iterations: self.opts.max_iterations, residual: res, worst: self.row_owner(worst) })
    }

    /// Velocities at an assembled pose: Φq q̇ = −Φt, starting from the guess `qd`
    /// (the minimum-norm correction of the guess). Returns the dof left.
    pub fn velocity(&mut self, q: &[f64], qd: &mut [f64], t: f64) -> Result<usize, SolveError> {
        let n = q.len();
        self.eval(q, &[], t)?;
        let f = self.factor();
        self.correct_velocity(&f, qd);
        Ok(n - f.rank())
    }

    /// qd += Φq⁺ (−Φt − Φq qd): the smallest change that satisfies the velocity equations,
    /// with the rows in the workspace and their factorization `f`.
    fn correct_velocity(&self, f: &Factored, qd: &mut [f64]) {
        let rhs: Vec<f64> = self.rows.iter().map(|r| -r.phi_t - row_dot(r, qd)).collect();
        for (v, c) in qd.iter_mut().zip(f.solve(&rhs)) {
            *v += c;
        }
    }

    /// Position, velocity and acceleration at time t from an assembled guess `q` (and a
    /// velocity guess `qd`, used only for free coordinates).
    pub fn solve_at(&mut self, mut q: Vec<f64>, qd_guess: &[f64], t: f64) -> Result<State, SolveError> {
        let n = q.len();
        self.assemble(&mut q, t)?;
        // `assemble` leaves the rows evaluated at the q it returns.
        let f = self.factor();
        let dof = n - f.rank();
        let mut qd = qd_guess.to_vec();
        self.correct_velocity(&f, &mut qd);
        // Check the velocity equations hold (a singular Φq with inconsistent Φt leaves a residual).
        let vres = self.rows.iter().map(|r| (row_dot(r, &qd) + r.phi_t).abs()).fold(0.0, f64::max);
        let vscale = qd.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        if !(vres <= 1e-8 * vscale) {
            return Err(SolveError::Singular { t, rank: f.rank(), needed: self.rows.len().min(n), what: "velocity".into() });
        }
        // γ needs q̇; Φq is the same matrix, so its factorization is reused.
        self.eval(&q, &qd, t)?;
        let rhs: Vec<f64> = self.rows.iter().map(|r| r.gamma).collect();
        let qdd = f.solve(&rhs);
        let ares = self.rows.iter().map(|r| (row_dot(r, &qdd) - r.gamma).abs()).fold(0.0, f64::max);
        let ascale = qdd.iter().chain(self.rows.iter().map(|r| &r.gamma)).fold(1.0f64, |m, v| m.max(v.abs()));
        if !(ares <= 1e-8 * ascale) {
            return Err(SolveError::Singular { t, rank: f.rank(), needed: self.rows.len().min(n), what: "acceleration".into() });
        }
        if !q.iter().chain(&qd).chain(&qdd).all(|x| x.is_finite()) {
            return Err(SolveError::NotFinite { t, what: "kinematics".into() });
        }
        Ok(State { t, q, qd, qdd, dof })
    }

    /// Moves a solved state to time `t` by continuation and solves there.
    pub fn advance(&mut self, from: &State, t: f64) -> Result<State, SolveError> {
        // Continuation follows the motion in steps of a few hundredths of a radian; a motion
        // that turns bodies through very many turns is refused up front.
        const MAX_TURN: f64 = 1e4;
        let dt = (t - from.t).abs();
        let turn = from.qd.chunks(3).zip(from.qdd.chunks(3)).map(|(v, a)| v[2].abs() * dt + 0.5 * a[2].abs() * dt * dt).fold(0.0, f64::max);
        if !(turn <= MAX_TURN) {
            return Err(SolveError::TooFar { t, turn, limit: MAX_TURN });
        }
        let mut s = from.clone();
        let mut guard = 0;
        while s.t != t {
            guard += 1;
            if guard > (4.0 * MAX_TURN / self.opts.max_turn_per_step) as usize {
                return Err(SolveError::TooFar { t, turn: f64::NAN, limit: MAX_TURN });
            }
            let wmax = s.qd.chunks(3).map(|c| c[2].abs()).fold(0.0, f64::max);
            let amax = s.qdd.chunks(3).map(|c| c[2].abs()).fold(0.0, f64::max);
            let turn = self.opts.max_turn_per_step;
            // h such that ω h + ½ α h² ≤ turn for every body.
            let mut h = if wmax > 0.0 { turn / wmax } else { f64::INFINITY };
            if amax > 0.0 {
                h = h.min((2.0 * turn / amax).sqrt());
            }
            let remaining = t - s.t;
            let mut h = h.min(remaining.abs()).copysign(remaining);
            loop {
                let q: Vec<f64> = (0..s.q.len()).map(|k| s.q[k] + s.qd[k] * h + 0.5 * s.qdd[k] * h * h).collect();
                let target = if (s.t + h - t).abs() < 1e-15 * t.abs().max(1.0) { t } else { s.t + h };
                match self.solve_at(q, &s.qd, target) {
                    Ok(next) => {
                        s = next;
                        break;
                    }
                    Err(e) if h.abs() < 1e-9 => {
                        let cause = match &e {
                            SolveError::NoConvergence { residual, .. } => format!("the constraints cannot be closed beyond it (residual {residual:.3e})"),
                            other => other.to_string(),
                        };
                        return Err(SolveError::LimitReached { t, reached: s.t, cause });
                    }
                    Err(_) => h *= 0.5,
                }
            }
        }
        Ok(s)
    }

    /// Frames of all bodies at a state.
    pub fn frames_of(&self, s: &State) -> Vec<Frame> {
        s.frames(self.model.bodies.len())
    }
}

/// Result of a drag.
#[derive(Clone, Debug, PartialEq)]
pub struct Drag {
    /// The pose reached (joints satisfied).
    pub q: Vec<f64>,
    /// Distance left between the dragged point and the target, m (0 when reachable).
    pub distance: f64,
}

impl<'m> Kinematics<'m> {
    /// Drags the body point `point` toward the world point `target`: the drivers are
    /// released and the pose is the one closest to `q` (in small steps, so the assembly
    /// branch is kept) that puts the point as near the target as the joints allow.
    ///
    /// Each step solves the constrained least-squares problem
    ///   min ‖J_P Δq − e‖² + μ‖Δq‖²  subject to  Φ_J + J_J Δq = 0,
    /// with e = target − r_P, J_P the point's Jacobian and J_J the joints' rows, through its
    /// KKT system (Levenberg–Marquardt damping μ keeps dead points regular). An unreachable
    /// target leaves the nearest valid pose; a failure leaves `q` as it was.
    pub fn drag(&mut self, q: &[f64], t: f64, point: crate::model::PointRef, target: crate::math::Vec2) -> Result<Drag, SolveError> {
        let model = self.model;
        let n = q.len();
        let mut x = q.to_vec();
        let scale = self.scale(q);
        let fr = |x: &[f64]| Frame::of(point.body, x, &[], &[]);
        let start = fr(&x).pos(point.local);
        // Continuation: move the target in steps of at most 5 % of the mechanism's size.
        let size = {
            let frames: Vec<Frame> = (0..model.bodies.len()).map(|k| Frame::of(BodyId(k), &x, &[], &[])).collect();
            let (lo, hi) = model.extent(&frames);
            (hi - lo).norm().max(1e-6)
        };
        let steps = (((target - start).norm() / (0.05 * size)).ceil() as usize).clamp(1, 400);
        let driver_rows: Vec<bool> = model.constraints.iter().flat_map(|c| std::iter::repeat_n(c.kind.is_driver(), c.kind.rows())).collect();
        for k in 1..=steps {
            let goal = start + (target - start) * (k as f64 / steps as f64);
            for _ in 0..60 {
                let rows: Vec<Row> = self.eval(&x, &[], t)?.iter().zip(&driver_rows).filter(|(_, d)| !**d).map(|(r, _)| *r).collect();
                let f = fr(&x);
                let rho = f.rotate(point.local);
                // A far goal is pulled toward in bounded steps: the same stationary point (e
                // normal to every motion the joints allow) without Gauss–Newton's trouble
                // with large residuals.
                let e = {
                    let e = goal - f.pos(point.local);
                    let cap = 0.1 * size;
                    if e.norm() > cap {
                        e * (cap / e.norm())
                    } else {
                        e
                    }
                };
                let m = rows.len();
                let size_kkt = n + m;
                let mut a = nalgebra::DMatrix::zeros(size_kkt, size_kkt);
                let mut b = nalgebra::DVector::zeros(size_kkt);
                // J_P: ∂r_P/∂(x, y, φ) = [I, k×ρ] on the dragged body.
                if let Some(c) = point.body.col() {
                    let jp = [[1.0, 0.0, -rho.y], [0.0, 1.0, rho.x]];
                    for i in 0..3 {
                        for j in 0..3 {
                            a[(c + i, c + j)] += jp[0][i] * jp[0][j] + jp[1][i] * jp[1][j];
                        }
                        b[c + i] += jp[0][i] * e.x + jp[1][i] * e.y;
                    }
                }
                let mu = 1e-6;
                for i in 0..n {
                    a[(i, i)] += mu;
                }
                for (r, row) in rows.iter().enumerate() {
                    crate::linalg::put_row(&mut a, n + r, row);
                    b[n + r] = -row.phi;
                }
                // Redundant joints make the KKT matrix singular: fall back to least squares.
                let sol = a.clone().lu().solve(&b).or_else(|| a.svd(true, true).solve(&b, 1e-12).ok());
                let Some(sol) = sol else {
                    return Err(SolveError::Singular { t, rank: 0, needed: size_kkt, what: "drag".into() });
                };
                let mut dq: Vec<f64> = sol.rows(0, n).iter().cloned().collect();
                // Trust region: no body turns more than 0.2 rad or moves more than 10 % of the size.
                let big = dq.chunks(3).map(|c| (c[0].hypot(c[1]) / (0.1 * size)).max(c[2].abs() / 0.2)).fold(0.0, f64::max);
                if big > 1.0 {
                    dq.iter_mut().for_each(|v| *v /= big);
                }
                let step: f64 = dq.iter().map(|v| v.abs()).fold(0.0, f64::max);
                for i in 0..n {
                    x[i] += dq[i];
                }
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(SolveError::NotFinite { t, what: "drag".into() });
                }
                if step < 1e-13 * scale {
                    break;
                }
            }
        }
        // Close the joints exactly (drivers still released).
        let saved = self.off.clone();
        for (k, d) in driver_rows.iter().enumerate() {
            if *d {
                self.off[k] = true;
            }
        }
        let res = self.assemble(&mut x, t);
        self.off = saved;
        res?;
        let distance = (fr(&x).pos(point.local) - target).norm();
        Ok(Drag { q: x, distance })
    }

    /// Shifts every driver so that it holds at pose `q` at time `t` (after a drag, the
    /// prescribed motion continues from where the mechanism was left).
    pub fn rebase_drivers(&mut self, q: &[f64], t: f64) -> Result<(), SolveError> {
        let model = self.model;
        let mut k = 0;
        for c in &model.constraints {
            if c.kind.is_driver() {
                self.shift[k] = 0.0;
            }
            k += c.kind.rows();
        }
        let rows = self.eval(q, &[], t)?.to_vec();
        let mut k = 0;
        for c in &model.constraints {
            if c.kind.is_driver() {
                self.shift[k] = rows[k].phi;
            }
            k += c.kind.rows();
        }
        Ok(())
    }
}

/// Structural facts about a model, from Φq at its drawn pose.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct Structure {
    /// 3 × moving bodies.
    pub coordinates: usize,
    /// Joint equations (drivers excluded).
    pub joint_equations: usize,
    /// Driver equations.
    pub driver_equations: usize,
    /// Grübler–Kutzbach count: coordinates − joint equations.
    pub gruebler: i64,
    /// Mobility: coordinates − rank of the joint Jacobian.
    pub mobility: usize,
    /// Degrees of freedom left after the drivers.
    pub dof: usize,
    /// Joint equations that add nothing to the rank (the Grübler count is then too low).
    pub redundant: usize,
    /// Names of the constraints found redundant, in scene order.
    pub redundant_constraints: Vec<String>,
    /// Joints whose reactions the equations of motion do not determine (statically
    /// indeterminate), in scene order: those with a row in a self-equilibrated set of
    /// constraint forces (a vector λ ≠ 0 with Φqᵀ λ = 0), which exists exactly where there
    /// are redundant rows. The kinetics then takes the minimum-norm multipliers.
    pub indeterminate: Vec<String>,
    /// Drivers that fight the joints or each other (they cannot be satisfied together).
    pub overdriven: usize,
}

/// Computes [`Structure`] at pose `q` (t = 0).
pub fn structure(model: &Model, q: &[f64]) -> Result<Structure, SolveError> {
    let n = q.len();
    let mut k = Kinematics::new(model, SolveOptions::default());
    k.eval(q, &[], 0.0)?;
    let rows = k.rows.clone();
    let mut joint_rows = Vec::new();
    let mut driver_rows = 0;
    let mut idx = 0;
    let mut per_constraint = Vec::new();
    for c in &model.constraints {
        let r = c.kind.rows();
        per_constraint.push((c, idx..idx + r));
        if c.kind.is_driver() {
            driver_rows += r;
        } else {
            joint_rows.extend_from_slice(&rows[idx..idx + r]);
        }
        idx += r;
    }
    // Ranks: a dense SVD for modest sizes; for large models a sparse Cholesky of J Jᵀ
    // proves full row rank in linear time (the SVD is cubic), falling back to the SVD only
    // while it stays affordable.
    let rank_of = |r: &[Row]| -> usize {
        if n > 300 && !r.is_empty() {
            let mut sp = SparseNormal::new(r, n);
            if sp.factor(r, &vec![[1.0; 3]; n / 3]) {
                return r.len();
            }
            if n > 1200 {
                // Not provably full rank and too big for an SVD: count it as full rank;
                // the solvers still report a singular configuration when they meet one.
                return r.len().min(n);
            }
        }
        crate::linalg::rank(&crate::linalg::dense(r, n))
    };
    let rank_j = rank_of(&joint_rows);
    let rank_all = rank_of(&rows);
    // Which constraints add nothing: add them one by one (only for modest sizes).
    let mut redundant_constraints = Vec::new();
    if n <= 300 && rank_j < joint_rows.len() {
        let mut acc: Vec<Row> = Vec::new();
        let mut r_prev = 0;
        for (c, range) in &per_constraint {
            if c.kind.is_driver() {
                continue;
            }
            acc.extend_from_slice(&rows[range.clone()]);
            let r = crate::linalg::rank(&crate::linalg::dense(&acc, n));
            if r < r_prev + range.len() {
                redundant_constraints.push(c.name.clone());
            }
            r_prev = r;
        }
    }
    let indeterminate = if n <= 300 && rank_all < rows.len() {
        let owner: Vec<usize> = per_constraint.iter().enumerate().flat_map(|(ci, (_, range))| std::iter::repeat_n(ci, range.len())).collect();
        indeterminate_constraints(&crate::linalg::dense(&rows, n), &owner).into_iter().map(|ci| model.constraints[ci].name.clone()).collect()
    } else {
        Vec::new()
    };
    Ok(Structure {
        coordinates: n,
        joint_equations: joint_rows.len(),
        driver_equations: driver_rows,
        gruebler: n as i64 - joint_rows.len() as i64,
        mobility: n - rank_j,
        dof: n - rank_all,
        redundant: joint_rows.len() - rank_j,
        redundant_constraints,
        indeterminate,
        overdriven: driver_rows - (rank_all - rank_j),
    })
}

/// The constraints (indices, in order) with a row in the null space of Φqᵀ, `jac` being Φq
/// and `owner[r]` the constraint of row r: the joints whose multipliers, and so reactions,
/// are not unique.
pub fn indeterminate_constraints(jac: &nalgebra::DMatrix<f64>, owner: &[usize]) -> Vec<usize> {
    let null = crate::linalg::null_space(&jac.transpose());
    let mut out: Vec<usize> = Vec::new();
    for (r, ci) in owner.iter().enumerate() {
        if null.ncols() > 0 && null.row(r).norm() > 1e-8 && !out.contains(ci) {
            out.push(*ci);
        }
    }
    out
}

/// The rows of Φq at pose `q` (t = 0) that depend on the rows before them (Gram–Schmidt in
/// scene order, [`crate::linalg::independent_rows`]): what [`Model::redundant_rows`] holds.
pub fn dependent_rows(model: &Model, q: &[f64]) -> Result<Vec<usize>, SolveError> {
    let mut k = Kinematics::new(model, SolveOptions::default());
    let rows = k.eval(q, &[], 0.0)?.to_vec();
    let keep = crate::linalg::independent_rows(&crate::linalg::dense(&rows, q.len()));
    // A row that is off (an open contact) is zero, not redundant.
    let off = |r: &Row| r.ja.iter().chain(&r.jb).all(|g| *g == 0.0);
    Ok((0..rows.len()).filter(|r| !keep.contains(r) && !off(&rows[*r])).collect())
}
