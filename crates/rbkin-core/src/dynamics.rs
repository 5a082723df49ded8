//! Kinetics: Newton–Euler equations of the whole mechanism on the augmented system
//!
//! ```text
//! [ M   Φqᵀ ] [ q̈ ]   [ Q ]
//! [ Φq   0  ] [ λ ] = [ γ ]
//! ```
//!
//! M = diag(m, m, I_G) per body (the body frame sits at G), Q the applied generalized forces
//! (gravity, loads), λ one multiplier per constraint row. The constraint (reaction) force on
//! the bodies is −Φqᵀ λ: a pin's two rows give its force, a slider's second row its couple,
//! a driver's row the force or torque that keeps the prescribed motion (inverse dynamics).
//! Massless links (Ex. 9.1) are allowed: M is singular but the augmented matrix stays
//! regular while the links are held by joints at both ends; a singular system is reported.
//!
//! # Friction at rolling contacts
//! A rolling contact, on a line or on (or inside) a circle, has a contact row (multiplier
//! λ₁) and a no-slip row (λ₂); its [`crate::constraint::ContactGeometry`] gives the contact
//! point X, the normal n and tangent t there, and the signs with which N = s_n λ₁ (along n)
//! and F = s_t λ₂ (along t) act on the wheel. A contact with Coulomb friction first
//! assumes rolling; if the friction needed exceeds μs N it slides: the no-slip row is
//! dropped and a friction force σ μk N along t, opposing the slip, is added. Since N is
//! itself a multiplier, that term moves to the left-hand side as a column −σ μk s_n G under
//! λ₁, G being the generalized direction of a unit force along t at X (on the wheel, and
//! its opposite on the surface's body).
//!
//! # Redundant constraints
//! Where some rows of Φq are linear combinations of others (a disk pinned to an arm and
//! rolling inside a ring, whose distance row repeats what the pins fix; a parallelogram with
//! a third parallel crank), the augmented matrix is singular although the motion is
//! determined: q̈ is unique, and λ is unique only up to the null space of Φqᵀ, the
//! self-equilibrated sets of constraint forces. The loader finds the rows that depend on
//! earlier ones at the assembled pose ([`Model::redundant_rows`]); every solve of such a
//! model ([`solve_on_basis`]) drops them (the full system is never factored: off the
//! constraint manifold, at a Runge–Kutta stage, the rows are independent by a hair and
//! their acceleration equations contradict each other by as much), checks at an assembled
//! pose that the dropped rows hold (a consistent redundancy; otherwise the constraints
//! contradict each other and it is an error), and takes the multipliers of minimum Euclidean norm among all
//! those with Φqᵀ λ = Q − M q̈ (the particular solution minus its projection on that null
//! space). The rows in the null space belong to the joints whose reactions are statically
//! indeterminate ([`Solution::indeterminate`]); their reported reactions are that
//! minimum-norm choice, and only their self-stress-free part is determined by the
//! mechanics. A sliding contact whose normal force is among them has an indeterminate
//! friction force too, and is refused. A system found singular where the model has no
//! redundant rows (a redundancy at another pose, an impact) tries [`solve_redundant`],
//! which finds the row basis there.
//!
//! # Sizes
//! [`Kinetics::solve`] (reports, reactions) solves small systems densely (LU). Above
//! [`crate::linalg::DENSE_LIMIT`] coordinates, with every body massive and no sliding
//! contact, it solves the Schur complement (Φq M⁻¹ Φqᵀ) λ = Φq M⁻¹ Q − γ.
//!
//! The simulator's right-hand side, [`Kinetics::accel_into`], uses the Schur complement
//! at every size wherever every body is massive and every row is on: M is block-diagonal,
//! so S = Φq M⁻¹ Φqᵀ is assembled from a precomputed list of products and factored by
//! the block LU of [`crate::linalg::Envelope`] into preallocated storage, with no
//! allocation per call. In body order a chain's S is banded, so a chain costs time linear
//! in its length. Massless links and sliding or open contacts take the dense path, and so do
//! redundant constraints (S is singular there: the block LU refuses it, and the dense path
//! solves them as above).

use crate::constraint::{ConstraintKind, Row};
use crate::error::SolveError;
use crate::kinematics::{Kinematics, SolveOptions};
use crate::linalg::{row_dot, Envelope, DENSE_LIMIT, RANK_TOL};
use crate::math::{cross, Vec2};
use crate::model::{BodyId, Frame, Model};
use nalgebra::{DMatrix, DVector};

/// The state of a frictional contact.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "regime", rename_all = "snake_case")]
pub enum Regime {
    /// No slip.
    Rolling,
    /// Slipping; friction acts along σ t (σ = ±1) on the wheel.
    Sliding {
        /// Sign of the friction force along the contact's tangent t (a line's direction).
        sigma: f64,
    },
}

/// One solve of the kinetics at (q, q̇, t).
#[derive(Clone, Debug)]
pub struct Solution {
    /// Accelerations.
    pub qdd: Vec<f64>,
    /// Multipliers, one per constraint row (0 for dropped rows).
    pub lambda: Vec<f64>,
    /// The rows, with Φq, Φt and γ.
    pub rows: Vec<Row>,
    /// Applied generalized forces (gravity and loads).
    pub applied: Vec<f64>,
    /// Power of each load (W), in model order.
    pub load_power: Vec<f64>,
    /// Force of each load on its first body and its moment about the origin (N, N·m): the
    /// rates of the load's impulse and angular impulse.
    pub load_impulse_rate: Vec<[f64; 3]>,
    /// Power of each constraint (W): drivers (their work), sliding friction (its loss);
    /// 0 for ideal joints.
    pub constraint_power: Vec<f64>,
    /// Constraints (indices, in model order) whose multipliers are not unique at this
    /// instant (redundant rows: the reactions are statically indeterminate, and `lambda`
    /// holds the minimum-norm ones); empty for a regular system.
    pub indeterminate: Vec<usize>,
}

/// Kinetics of one model, with its current masses and contact regimes.
pub struct Kinetics<'m> {
    model: &'m Model,
    kin: Kinematics<'m>,
    /// [m, m, I] per moving body (changed by mass-change events).
    pub mass: Vec<[f64; 3]>,
    /// Regime per constraint (used by rolling contacts with friction).
    pub regimes: Vec<Regime>,
    /// One-sided contacts that are open (all their rows off), and joints that do not hold
    /// (`active` false).
    pub separated: Vec<bool>,
    /// Constraints that hold: false for a joint an event has not added yet or has removed
    /// (all its rows off, and `separated`, so that every contact law passes it by).
    pub active: Vec<bool>,
    /// Index of each constraint's first row ([`row_offsets`], computed once).
    pub offsets: Vec<usize>,
    /// The model has redundant rows ([`Model::redundant_rows`]): every solve drops them
    /// and the Schur-complement path is not taken.
    redundant: bool,
    fast: Fast,
}

/// Workspace of the allocation-free Schur-complement path ([`Kinetics::accel_into`]).
struct Fast {
    env: Option<Envelope>,
    /// M⁻¹ per body and the masses it was computed from.
    w: Vec<[f64; 3]>,
    w_of: Vec<[f64; 3]>,
    /// (q, t) of the factorization in `env`, if it is valid.
    at_q: Vec<f64>,
    at_t: f64,
    valid: bool,
    force: Vec<f64>,
    lam: Vec<f64>,
}

/// Row index of each constraint's first row.
pub fn row_offsets(model: &Model) -> Vec<usize> {
    let mut k = 0;
    model
        .constraints
        .iter()
        .map(|c| {
            let o = k;
            k += c.kind.rows();
            o
        })
        .collect()
}

impl<'m> Kinetics<'m> {
    /// Kinetics with the masses of the scene.
    pub fn new(model: &'m Model) -> Self {
        let mass = model.moving_bodies().map(|(_, b)| b.mass.map(|m| [m.mass, m.mass, m.inertia]).unwrap_or([0.0; 3])).collect();
        Kinetics {
            model,
            kin: Kinematics::new(model, SolveOptions::default()),
            mass,
            regimes: vec![Regime::Rolling; model.constraints.len()],
            separated: (0..model.constraints.len()).map(|ci| model.constraints[ci].kind.starts_open() || model.starts_dormant(ci)).collect(),
            active: (0..model.constraints.len()).map(|ci| !model.starts_dormant(ci)).collect(),
            offsets: row_offsets(model),
            redundant: !model.redundant_rows.is_empty(),
            fast: Fast {
                env: None,
                w: Vec::new(),
                w_of: Vec::new(),
                at_q: Vec::new(),
                at_t: f64::NAN,
                valid: false,
                force: vec![0.0; model.n_coords()],
                lam: vec![0.0; model.n_rows()],
            },
        }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Sets contact `ci`'s regime; its no-slip row is switched off while it slides (so
    /// projections leave the slip alone) and re-zeroed at pose `q` when it rolls again.
    pub fn set_regime(&mut self, ci: usize, regime: Regime, q: &[f64], t: f64) -> Result<(), SolveError> {
        self.regimes[ci] = regime;
        self.fast.valid = false;
        let row = self.offsets[ci] + 1;
        self.kin.set_row_off(row, !self.active[ci] || self.separated[ci] || matches!(regime, Regime::Sliding { .. }), q, t)
    }

    /// Switches joint `ci` on (placed where the bodies are at pose `q`,
    /// [`Kinematics::place`]; a one-sided contact closed, a frictional one rolling) or off.
    /// The velocities are the caller's to make fit.
    pub fn set_active(&mut self, ci: usize, on: bool, q: &[f64], t: f64) -> Result<(), SolveError> {
        self.fast.valid = false;
        self.active[ci] = on;
        self.regimes[ci] = Regime::Rolling;
        self.separated[ci] = !on;
        if on {
            return self.kin.place(ci, q, t, &[]);
        }
        let o = self.offsets[ci];
        for r in o..o + self.model.constraints[ci].kind.rows() {
            self.kin.set_row_off(r, true, q, t)?;
        }
        Ok(())
    }

    /// Opens (true) or closes a one-sided contact; closing re-zeroes its rows at pose `q`.
    pub fn set_separated(&mut self, ci: usize, open: bool, q: &[f64], t: f64) -> Result<(), SolveError> {
        self.separated[ci] = open;
        self.fast.valid = false;
        let o = self.offsets[ci];
        let rows = self.model.constraints[ci].kind.rows();
        for r in o..o + rows {
            let sliding_row = r == o + 1 && matches!(self.regimes[ci], Regime::Sliding { .. });
            self.kin.set_row_off(r, !self.active[ci] || open || sliding_row, q, t)?;
        }
        Ok(())
    }

    /// Normal force of one-sided contact `ci` (N, positive while it pushes), from a solution.
    pub fn normal_force(&self, ci: usize, sol: &Solution) -> Option<f64> {
        let law = self.model.constraints[ci].kind.contact_law()?;
        law.restitution?;
        Some(law.normal(&sol.lambda, self.offsets[ci]))
    }

    /// Gap of one-sided contact `ci` (m, positive when open), its unit normal pointing into
    /// the gap, the contact point on the moving body (world) and the restitution.
    pub fn gap(&self, ci: usize, f: &[Frame]) -> Option<(f64, Vec2, Vec2, f64)> {
        let kind = &self.model.constraints[ci].kind;
        let e = kind.contact_law()?.restitution?;
        let g = kind.contact_geometry(f)?;
        Some((g.gap, g.n, g.point, e))
    }

    /// The kinematic solver (for projections).
    pub fn kinematics(&mut self) -> &mut Kinematics<'m> {
        &mut self.kin
    }

    /// Body frames at (q, q̇).
    pub fn frames(&self, q: &[f64], qd: &[f64]) -> Vec<Frame> {
        (0..self.model.bodies.len()).map(|k| Frame::of(BodyId(k), q, qd, &[])).collect()
    }

    /// Applied forces, the power of each load and its impulse rates.
    #[allow(clippy::type_complexity)]
    pub fn applied(&self, f: &[Frame], t: f64) -> (Vec<f64>, Vec<f64>, Vec<[f64; 3]>) {
        let n = self.model.n_coords();
        let mut q = vec![0.0; n];
        let g = self.model.gravity;
        for (k, m) in self.mass.iter().enumerate() {
            q[3 * k] += m[0] * g.x;
            q[3 * k + 1] += m[0] * g.y;
        }
        let mut power = Vec::with_capacity(self.model.loads.len());
        let mut rates = Vec::with_capacity(self.model.loads.len());
        for l in &self.model.loads {
            let (p, force, moment) = l.apply_full(f, t, &mut q);
            power.push(p);
            rates.push([force.x, force.y, moment]);
        }
        (q, power, rates)
    }

    /// Solves for q̈ and λ at (q, q̇, t) in the current regimes.
    pub fn solve(&mut self, q: &[f64], qd: &[f64], t: f64) -> Result<Solution, SolveError> {
        let model = self.model;
        let n = q.len();
        let rows = self.kin.eval(q, qd, t)?.to_vec();
        let f = self.frames(q, qd);
        let (applied, load_power, load_impulse_rate) = self.applied(&f, t);
        let sliding = (0..rows.len()).any(|r| self.kin.is_row_off(r));
        let all_massive = self.mass.iter().all(|m| m[0] > 0.0 && m[2] > 0.0);
        let sparse = if n > DENSE_LIMIT && all_massive && !sliding && !self.redundant { self.solve_sparse(&rows, &applied) } else { None };
        // A singular Schur complement (redundant rows) goes to the dense path, which solves
        // a consistent redundancy or says what is singular.
        let (qdd, lambda, indeterminate) = match sparse {
            Some((qdd, lambda)) => (qdd, lambda, Vec::new()),
            None => self.solve_dense(q, &rows, &applied, &f, t)?,
        };
        if !qdd.iter().chain(&lambda).chain(&applied).all(|x| x.is_finite()) {
            return Err(SolveError::NotFinite { t, what: "kinetics".into() });
        }
        let mut constraint_power = vec![0.0; model.constraints.len()];
        for (ci, c) in model.constraints.iter().enumerate() {
            let o = self.offsets[ci];
            match &c.kind {
                // Power of a driver's reaction −Φqᵀλ on q̇ = λ Φt (since Φq q̇ = −Φt).
                ConstraintKind::Driver(_) => constraint_power[ci] = lambda[o] * rows[o].phi_t,
                kind if !self.separated[ci] => {
                    if let Regime::Sliding { sigma } = self.regimes[ci] {
                        if let (Some(law), Some(g)) = (kind.contact_law(), kind.contact_geometry(&f)) {
                            let mu = law.friction.map(|fr| fr.mu_kinetic).unwrap_or(0.0);
                            constraint_power[ci] = sigma * mu * law.normal(&lambda, o) * g.slip(&f);
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(Solution { qdd, lambda, rows, applied, load_power, load_impulse_rate, constraint_power, indeterminate })
    }

    /// The augmented system, dense, at pose `q` (whose rows are `rows`). Redundant rows are
    /// checked for consistency where `q` is assembled (Φ = 0 to 1000 Newton tolerances).
    #[allow(clippy::type_complexity)]
    fn solve_dense(&self, q: &[f64], rows: &[Row], applied: &[f64], f: &[Frame], t: f64) -> Result<(Vec<f64>, Vec<f64>, Vec<usize>), SolveError> {
        let n = applied.len();
        let m = rows.len();
        let active: Vec<bool> = (0..m).map(|r| !self.kin.is_row_off(r)).collect();
        let mut friction_cols: Vec<(usize, Vec<(usize, f64)>)> = Vec::new();
        for (ci, c) in self.model.constraints.iter().enumerate() {
            if self.separated[ci] {
                continue;
            }
            let Regime::Sliding { sigma } = self.regimes[ci] else { continue };
            if let (Some(law), Some(geo)) = (c.kind.contact_law(), c.kind.contact_geometry(f)) {
                let mu = law.friction.map(|fr| fr.mu_kinetic).unwrap_or(0.0);
                // G: generalized direction of a unit force along t at the contact point, on
                // the wheel, and its opposite on the surface's body.
                let (fi, fj) = (&f[geo.body.0], &f[geo.surface.0]);
                let (u, c_pt) = (geo.t, geo.point);
                let mut g = Vec::new();
                if let Some(col) = geo.body.col() {
                    let rho = c_pt - fi.r;
                    g.extend([(col, u.x), (col + 1, u.y), (col + 2, cross(rho, u))]);
                }
                if let Some(col) = geo.surface.col() {
                    let rho = c_pt - fj.r;
                    g.extend([(col, -u.x), (col + 1, -u.y), (col + 2, -cross(rho, u))]);
                }
                // Friction σ μk N with N = s_n λ₁, moved to the left-hand side.
                let k = -law.normal_sign * sigma * mu;
                let scaled = g.into_iter().map(|(c, v)| (c, v * k)).collect();
                friction_cols.push((self.offsets[ci], scaled));
            }
        }
        let act: Vec<usize> = (0..m).filter(|r| active[*r]).collect();
        let size = n + act.len();
        let mut pos_of_row = vec![usize::MAX; m];
        for (x, r) in act.iter().enumerate() {
            pos_of_row[*r] = n + x;
        }
        let build = || {
            let mut a = DMatrix::zeros(size, size);
            let mut b = DVector::zeros(size);
            for (k, mm) in self.mass.iter().enumerate() {
                for d in 0..3 {
                    a[(3 * k + d, 3 * k + d)] = mm[d];
                }
            }
            b.rows_mut(0, n).copy_from_slice(applied);
            for (x, r) in act.iter().enumerate() {
                let row = &rows[*r];
                crate::linalg::put_row(&mut a, n + x, row);
                b[n + x] = row.gamma;
            }
            for (row, g) in &friction_cols {
                let col = pos_of_row[*row];
                for (k, v) in g {
                    a[(*k, col)] += v;
                }
            }
            (a, b)
        };
        // A model with redundant rows never solves the full system: off the constraint
        // manifold (a Runge–Kutta stage) its rows are independent by a hair, and the full
        // system's answer would enforce contradicting acceleration equations.
        let full = || {
            let (a, b) = build();
            let scale = a.amax().max(1e-300);
            let lu = a.lu();
            let u = lu.u();
            let dmin = (0..size).map(|k| u[(k, k)].abs()).fold(f64::INFINITY, f64::min);
            let rank = (0..size).filter(|k| u[(*k, *k)].abs() > RANK_TOL * scale).count();
            (if size > 0 && dmin > RANK_TOL * scale { lu.solve(&b) } else { None }, rank)
        };
        let (sol, rank) = if self.redundant {
            (None, None)
        } else {
            let (x, r) = full();
            (x, Some(r))
        };
        // The rank for a message (of the full system, which a redundant model does not solve).
        let rank = || rank.unwrap_or_else(|| full().1);
        let reduced = || {
            let (a, b) = build();
            let tol = 1e3 * self.kin.newton_tolerance(q);
            self.solve_without_redundant(&a, &b, &act, rows.iter().all(|r| r.phi.abs() <= tol))
        };
        let (x, indeterminate_rows) = match sol {
            Some(x) => (x, Vec::new()),
            None => match reduced() {
                Ok(r) => (r.x, r.indeterminate),
                Err(Redundancy::None) => return Err(SolveError::Singular { t, rank: rank(), needed: size, what: "kinetics".into() }),
                Err(Redundancy::Inconsistent(k)) => {
                    return Err(SolveError::Singular {
                        t,
                        rank: rank(),
                        needed: size,
                        what: format!("kinetics: the row of {} depends on the others here and asks for an acceleration they do not allow (contradicting redundant constraints, or a dead point)", self.owner(act[k])),
                    });
                }
            },
        };
        let mut lambda = vec![0.0; m];
        for (xk, r) in act.iter().enumerate() {
            lambda[*r] = x[n + xk];
        }
        let mut indeterminate: Vec<usize> = Vec::new();
        for k in indeterminate_rows {
            let ci = self.constraint_of(act[k]);
            if !indeterminate.contains(&ci) {
                indeterminate.push(ci);
            }
        }
        indeterminate.sort_unstable();
        // Sliding friction μk N is only as determined as N.
        if let Some(&ci) = indeterminate.iter().find(|ci| friction_cols.iter().any(|(row, _)| *row == self.offsets[**ci])) {
            return Err(SolveError::Singular {
                t,
                rank: rank(),
                needed: size,
                what: format!("kinetics: the normal force of the sliding contact {} is statically indeterminate (redundant constraints), so its friction is not determined", self.model.constraints[ci].name),
            });
        }
        Ok((x.rows(0, n).iter().cloned().collect(), lambda, indeterminate))
    }

    /// The augmented system `a` x = `b` of the active rows `act` (of `rows`) without its
    /// redundant rows: the model's own ([`Model::redundant_rows`], checked for consistency
    /// only at an assembled pose), else those found dependent here.
    fn solve_without_redundant(&self, a: &DMatrix<f64>, b: &DVector<f64>, act: &[usize], assembled: bool) -> Result<RedundantSolution, Redundancy> {
        let n = a.nrows() - act.len();
        if !self.redundant {
            return solve_redundant(a, b, n);
        }
        let basis: Vec<usize> = (0..act.len()).filter(|k| !self.model.redundant_rows.contains(&act[*k])).collect();
        solve_on_basis(a, b, n, &basis, assembled)
    }

    /// The constraint that row `row` belongs to.
    fn constraint_of(&self, row: usize) -> usize {
        self.offsets.partition_point(|o| *o <= row).saturating_sub(1)
    }

    /// The name of the constraint of row `row`.
    fn owner(&self, row: usize) -> &str {
        &self.model.constraints[self.constraint_of(row)].name
    }

    /// The Schur-complement solve of [`Kinetics::solve`], or `None` where S is singular.
    fn solve_sparse(&mut self, rows: &[Row], applied: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let n = applied.len();
        let w: Vec<[f64; 3]> = self.mass.iter().map(|m| [1.0 / m[0], 1.0 / m[1], 1.0 / m[2]]).collect();
        let env = self.fast.env.get_or_insert_with(|| Envelope::new(rows));
        self.fast.valid = false;
        if !env.factor(rows, &w) {
            return None;
        }
        // rhs = J M⁻¹ Q − γ
        let minv_q: Vec<f64> = (0..n).map(|k| applied[k] * w[k / 3][k % 3]).collect();
        let mut lambda: Vec<f64> = rows.iter().map(|r| row_dot(r, &minv_q) - r.gamma).collect();
        env.solve_mut(&mut lambda);
        // q̈ = M⁻¹ (Q − Jᵀ λ)
        let mut force = applied.to_vec();
        crate::linalg::add_rows_t(rows, &lambda, -1.0, &mut force);
        let qdd = (0..n).map(|k| force[k] * w[k / 3][k % 3]).collect();
        Some((qdd, lambda))
    }

    /// True when the Schur-complement path applies: every body massive (M⁻¹ exists),
    /// every row on (no open or sliding contact, so no friction column either) and no
    /// redundant row (S would be singular).
    fn fast_applies(&self) -> bool {
        self.mass.iter().all(|m| m[0] > 0.0 && m[1] > 0.0 && m[2] > 0.0) && !self.kin.any_row_off() && !self.redundant
    }

    /// M⁻¹ up to date with `mass` (a mass change invalidates the factorization).
    fn update_weights(&mut self) {
        let f = &mut self.fast;
        if f.w_of != self.mass {
            f.w_of.clone_from(&self.mass);
            f.w = self.mass.iter().map(|m| [1.0 / m[0], 1.0 / m[1], 1.0 / m[2]]).collect();
            f.valid = false;
        }
    }

    /// Factors S = Φq M⁻¹ Φqᵀ of the rows in the kinematics workspace (evaluated at (q, t))
    /// unless the factorization in the workspace is of exactly this (q, t). False when S
    /// is singular.
    fn factor_at(&mut self, q: &[f64], t: f64) -> bool {
        let f = &mut self.fast;
        if f.valid && f.at_t == t && f.at_q == q {
            return true;
        }
        let rows = self.kin.rows();
        let env = f.env.get_or_insert_with(|| Envelope::new(rows));
        f.valid = env.factor(rows, &f.w);
        f.at_q.clear();
        f.at_q.extend_from_slice(q);
        f.at_t = t;
        f.valid
    }

    /// q += M⁻¹ Φqᵀ S⁻¹ b with the rows in the workspace and the factorization in `fast`.
    fn apply_correction(&mut self, b: &mut [f64], x: &mut [f64]) {
        let f = &mut self.fast;
        if let Some(env) = f.env.as_mut() {
            env.solve_mut(b);
        }
        crate::linalg::add_weighted_rows_t(self.kin.rows(), b, &f.w, 1.0, x);
    }

    /// q̈ at (q, q̇, t) without allocating, by the Schur complement
    /// (Φq M⁻¹ Φqᵀ) λ = Φq M⁻¹ Q − γ, q̈ = M⁻¹ (Q − Φqᵀ λ), with the block LU
    /// factorization of [`Envelope`] (reused when (q, t) has not changed, as for the first
    /// stage after a projection). Also writes each load's power and impulse rates and
    /// each constraint's power (drivers). Returns `Ok(false)`, writing nothing, where the
    /// path does not apply (a massless body, an open or sliding contact, a singular S):
    /// [`Kinetics::solve`] then gives the answer or the error.
    #[allow(clippy::too_many_arguments)]
    pub fn accel_into(
        &mut self,
        q: &[f64],
        qd: &[f64],
        t: f64,
        qdd: &mut [f64],
        load_power: &mut [f64],
        load_impulse_rate: &mut [[f64; 3]],
        constraint_power: &mut [f64],
    ) -> Result<bool, SolveError> {
        if !self.fast_applies() {
            return Ok(false);
        }
        self.update_weights();
        self.kin.eval(q, qd, t)?;
        if !self.factor_at(q, t) {
            return Ok(false);
        }
        let model = self.model;
        let fw = &mut self.fast;
        let (force, lam) = (&mut fw.force, &mut fw.lam);
        let g = model.gravity;
        for (k, m) in self.mass.iter().enumerate() {
            force[3 * k] = m[0] * g.x;
            force[3 * k + 1] = m[0] * g.y;
            force[3 * k + 2] = 0.0;
        }
        let frames = self.kin.frames();
        for (k, l) in model.loads.iter().enumerate() {
            let (p, fo, moment) = l.apply_full(frames, t, force);
            load_power[k] = p;
            load_impulse_rate[k] = [fo.x, fo.y, moment];
        }
        let rows = self.kin.rows();
        for (x, r) in lam.iter_mut().zip(rows) {
            let mut s = -r.gamma;
            for (b, gr) in [(r.a, &r.ja), (r.b, &r.jb)] {
                if let Some(c) = b.col() {
                    let w = &fw.w[c / 3];
                    s += gr[0] * w[0] * force[c] + gr[1] * w[1] * force[c + 1] + gr[2] * w[2] * force[c + 2];
                }
            }
            *x = s;
        }
        if let Some(env) = fw.env.as_mut() {
            env.solve_mut(lam);
        }
        for (r, l) in rows.iter().zip(lam.iter()) {
            for (b, gr) in [(r.a, &r.ja), (r.b, &r.jb)] {
                if let Some(c) = b.col() {
                    for d in 0..3 {
                        force[c + d] -= gr[d] * l;
                    }
                }
            }
        }
        for ((a, f), w) in qdd.chunks_exact_mut(3).zip(force.chunks_exact(3)).zip(&fw.w) {
            a[0] = f[0] * w[0];
            a[1] = f[1] * w[1];
            a[2] = f[2] * w[2];
        }
        if !qdd.iter().all(|x| x.is_finite()) {
            return Err(SolveError::NotFinite { t, what: "kinetics".into() });
        }
        for (ci, c) in model.constraints.iter().enumerate() {
            let o = self.offsets[ci];
            // Power of a driver's reaction −Φqᵀλ on q̇ = λ Φt (as in `solve`).
            constraint_power[ci] = if c.kind.is_driver() { lam[o] * rows[o].phi_t } else { 0.0 };
        }
        Ok(true)
    }

    /// Projects q onto Φ(q, t) = 0 and q̇ onto Φq q̇ = −Φt in the metric of M, where the
    /// Schur-complement path applies: Newton (chord) steps Δq = −M⁻¹ Φqᵀ S⁻¹ Φ with S
    /// factored at the starting pose (after a step, the factorization of its last stage
    /// is of exactly that pose and is reused), then Δq̇ = M⁻¹ Φqᵀ S⁻¹ (−Φt − Φq q̇).
    /// Returns the largest |Φ| at the projected pose, or `None` where the path does not
    /// apply or the chord iteration did not converge (the caller then projects with
    /// [`Kinematics`]; q may have moved closer to the manifold).
    pub fn project_into(&mut self, q: &mut [f64], qd: &mut [f64], t: f64) -> Result<Option<f64>, SolveError> {
        if !self.fast_applies() {
            return Ok(None);
        }
        self.update_weights();
        let tol = self.kin.newton_tolerance(q);
        let mut lam = std::mem::take(&mut self.fast.lam);
        let mut res = f64::INFINITY;
        let mut factored = false;
        let mut converged = false;
        for it in 0..8 {
            self.kin.eval(q, &[], t)?;
            res = self.kin.rows().iter().map(|r| r.phi.abs()).fold(0.0, f64::max);
            if res <= 0.1 * tol || (it > 0 && res <= tol) {
                converged = true;
                break;
            }
            if !res.is_finite() {
                break;
            }
            if !factored {
                if !self.factor_at(q, t) {
                    break;
                }
                factored = true;
            }
            for (x, r) in lam.iter_mut().zip(self.kin.rows()) {
                *x = -r.phi;
            }
            self.apply_correction(&mut lam, q);
        }
        if !converged {
            self.fast.lam = lam;
            return Ok(None);
        }
        self.kin.eval(q, qd, t)?;
        if !factored && !self.factor_at(q, t) {
            self.fast.lam = lam;
            return Ok(None);
        }
        for (x, r) in lam.iter_mut().zip(self.kin.rows()) {
            *x = -r.phi_t - row_dot(r, qd);
        }
        self.apply_correction(&mut lam, qd);
        self.fast.lam = lam;
        Ok(Some(res))
    }

    /// Makes q̇ satisfy Φq q̇ = −Φt at (q, t) as an ideal impulse of the joints would: the
    /// impulsive projection in the metric of M,
    ///
    /// ```text
    /// q̇⁺ = q̇ − M⁻¹ Φqᵀ (Φq M⁻¹ Φqᵀ)⁺ (Φq q̇ + Φt),
    /// ```
    ///
    /// the consistent velocity nearest q̇ in kinetic energy (Kelvin's theorem), so the
    /// momenta the constraints do not resist are kept: a bar pinned at one end and given a
    /// translation keeps its angular momentum about the pin. It is computed as the
    /// minimum-norm solution in the coordinates M^½ q̇ ([`Factored`], which takes redundant
    /// rows). Where a coordinate has no mass (a massless link, a body without inertia),
    /// the kinetic energy of the correction is minimised over the massive coordinates and
    /// the massless ones take the smallest (least-squares) correction that the joints
    /// allow: the minimum-norm solution of [M Φqᵀ; Φq 0] [Δq̇; μ] = [0; −Φt − Φq q̇], whose
    /// solutions differ only in the massless coordinates and in μ. Rows switched off (an
    /// open or sliding contact) do not act.
    ///
    /// [`Factored`]: crate::linalg::Factored
    pub fn project_velocities(&mut self, q: &[f64], qd: &mut [f64], t: f64) -> Result<(), SolveError> {
        let n = q.len();
        let rows = self.kin.eval(q, &[], t)?.to_vec();
        let rhs: Vec<f64> = rows.iter().map(|r| -r.phi_t - row_dot(r, qd)).collect();
        let entries: Vec<f64> = self.mass.iter().flatten().cloned().collect();
        if entries.iter().all(|m| *m > 0.0) {
            let root: Vec<f64> = entries.iter().map(|m| m.sqrt()).collect();
            let scaled: Vec<Row> = rows
                .iter()
                .map(|r| {
                    let mut r = *r;
                    for (body, g) in [(r.a, &mut r.ja), (r.b, &mut r.jb)] {
                        if let Some(c) = body.col() {
                            for d in 0..3 {
                                g[d] /= root[c + d];
                            }
                        }
                    }
                    r
                })
                .collect();
            let y = crate::linalg::Factored::new(&scaled, n).solve(&rhs);
            for k in 0..n {
                qd[k] += y[k] / root[k];
            }
        } else {
            let m = rows.len();
            // Masses scaled to O(1) (the metric's scale does not change the answer).
            let top = entries.iter().cloned().fold(0.0, f64::max).max(1e-300);
            let mut a = DMatrix::zeros(n + m, n + m);
            let mut b = DVector::zeros(n + m);
            for (k, e) in entries.iter().enumerate() {
                a[(k, k)] = e / top;
            }
            for (x, row) in rows.iter().enumerate() {
                crate::linalg::put_row(&mut a, n + x, row);
                b[n + x] = rhs[x];
            }
            let svd = a.svd(true, true);
            let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
            let x = svd.solve(&b, RANK_TOL * smax.max(1e-300)).map_err(|_| SolveError::NotFinite { t, what: "velocity".into() })?;
            for k in 0..n {
                qd[k] += x[k];
            }
        }
        let vres = rows.iter().map(|r| (row_dot(r, qd) + r.phi_t).abs()).fold(0.0, f64::max);
        let vscale = qd.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        if !(vres <= 1e-8 * vscale) {
            let rank = crate::linalg::rank(&crate::linalg::dense(&rows, n));
            return Err(SolveError::Singular { t, rank, needed: rows.len().min(n), what: "velocity".into() });
        }
        Ok(())
    }

    /// Solves and settles each frictional contact's regime: a rolling contact that needs
    /// more than μs N slides; a sliding one whose slip has stopped rolls again if it can.
    pub fn solve_settled(&mut self, q: &[f64], qd: &[f64], t: f64) -> Result<Solution, SolveError> {
        let model = self.model;
        let offsets = self.offsets.clone();
        let f = self.frames(q, qd);
        // A contact that is slipping now slides against its slip.
        for (ci, c) in model.constraints.iter().enumerate() {
            if let (Some(law), Some(g)) = (c.kind.contact_law(), c.kind.contact_geometry(&f)) {
                if law.friction.is_some() && !self.separated[ci] {
                    let slip = g.slip(&f);
                    let vs = 1e-9 * (1.0 + f[g.body.0].v.norm());
                    if slip.abs() > vs {
                        self.set_regime(ci, Regime::Sliding { sigma: -slip.signum() }, q, t)?;
                    } else if matches!(self.regimes[ci], Regime::Sliding { .. }) {
                        self.set_regime(ci, Regime::Rolling, q, t)?;
                    }
                }
            }
        }
        let mut sol = self.solve(q, qd, t)?;
        for _ in 0..4 {
            let mut changed = false;
            for (ci, c) in model.constraints.iter().enumerate() {
                if let (Some(law), Regime::Rolling, false) = (c.kind.contact_law(), self.regimes[ci], self.separated[ci]) {
                    if let Some(fr) = law.friction {
                        let (normal, fric) = (law.normal(&sol.lambda, offsets[ci]), law.friction_force(&sol.lambda, offsets[ci]));
                        if fric.abs() > fr.mu_static * normal.max(0.0) * (1.0 + 1e-12) + 1e-12 {
                            self.set_regime(ci, Regime::Sliding { sigma: fric.signum() }, q, t)?;
                            changed = true;
                        }
                    }
                }
            }
            if !changed {
                break;
            }
            sol = self.solve(q, qd, t)?;
        }
        Ok(sol)
    }
}

/// A solution of an augmented system with redundant constraint rows ([`solve_redundant`]).
#[derive(Clone, Debug)]
pub struct RedundantSolution {
    /// [x; λ], λ of minimum norm.
    pub x: DVector<f64>,
    /// The constraint rows (0-based among the m) whose multipliers are not unique.
    pub indeterminate: Vec<usize>,
}

/// Why [`solve_redundant`] found no solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Redundancy {
    /// The constraint rows are independent (or the reduced system is singular too): the
    /// matrix is singular for another reason (a dead point, a massless body left free).
    None,
    /// The dropped row (0-based among the m) does not hold: the redundant constraints
    /// contradict each other.
    Inconsistent(usize),
}

/// Solves the augmented system `a` [x; λ] = `b` (the first `n` rows and columns the mass
/// block, the last m the constraint rows [Φq | C₂₂]) where the constraint rows are
/// linearly dependent but consistent: x is unique, λ is not. The rows kept are the
/// earliest independent ones ([`crate::linalg::independent_rows`]); see [`solve_on_basis`].
pub fn solve_redundant(a: &DMatrix<f64>, b: &DVector<f64>, n: usize) -> Result<RedundantSolution, Redundancy> {
    let m = a.nrows() - n;
    let basis = crate::linalg::independent_rows(&a.rows(n, m).into_owned());
    if basis.len() == m {
        return Err(Redundancy::None);
    }
    solve_on_basis(a, b, n, &basis, true)
}

/// [`solve_redundant`] on the constraint rows `basis` (0-based among the m, increasing): the
/// system is solved on them alone (the other rows' multipliers zero); with `check`, each
/// other row must hold (to 1e-8 of the size of its terms). λ is then made the minimum-norm
/// solution: the columns of the dropped rows are combinations of the basis's (least
/// squares), so each gives a vector λ with a[.., n..] λ ≈ 0 (exactly at an assembled pose: a
/// self-equilibrated set of constraint forces); λ loses its projection on their span.
/// Rows with a part in that span are returned as indeterminate.
pub fn solve_on_basis(a: &DMatrix<f64>, b: &DVector<f64>, n: usize, basis: &[usize], check: bool) -> Result<RedundantSolution, Redundancy> {
    let size = a.nrows();
    let m = size - n;
    let idx: Vec<usize> = (0..n).chain(basis.iter().map(|k| n + k)).collect();
    let reduced = a.select_rows(&idx).select_columns(&idx);
    let rb = b.select_rows(&idx);
    let scale = reduced.amax().max(1e-300);
    let lu = reduced.lu();
    let u = lu.u();
    if !(0..idx.len()).all(|k| u[(k, k)].abs() > RANK_TOL * scale) {
        return Err(Redundancy::None);
    }
    let xr = lu.solve(&rb).ok_or(Redundancy::None)?;
    let mut x = DVector::zeros(size);
    for (k, i) in idx.iter().enumerate() {
        x[*i] = xr[k];
    }
    let dropped: Vec<usize> = (0..m).filter(|k| basis.binary_search(k).is_err()).collect();
    if check {
        for &k in &dropped {
            let row = a.row(n + k);
            let terms: f64 = row.iter().zip(x.iter()).map(|(g, v)| (g * v).abs()).sum::<f64>() + b[n + k].abs();
            let res = (row.transpose().dot(&x) - b[n + k]).abs();
            if res > 1e-8 * terms {
                return Err(Redundancy::Inconsistent(k));
            }
        }
    }
    let mut indeterminate = Vec::new();
    if !dropped.is_empty() {
        let cols = a.columns(n, m);
        // The kept columns are independent (the basis): each dropped column is their
        // combination c, by least squares through a QR of the kept ones (R is regular).
        let (q, r) = cols.select_columns(basis).qr().unpack();
        let mut v = DMatrix::zeros(m, dropped.len());
        for (j, &d) in dropped.iter().enumerate() {
            let c = r.solve_upper_triangular(&(q.transpose() * cols.column(d))).unwrap_or_else(|| DVector::zeros(basis.len()));
            v[(d, j)] = 1.0;
            for (bk, &r) in basis.iter().enumerate() {
                v[(r, j)] = -c[bk];
            }
        }
        let q = v.qr().q();
        let lam = x.rows(n, m).into_owned();
        let minimal = &lam - &q * (q.transpose() * &lam);
        x.rows_mut(n, m).copy_from(&minimal);
        indeterminate = (0..m).filter(|r| q.row(*r).norm() > 1e-8).collect();
    }
    Ok(RedundantSolution { x, indeterminate })
}

/// Kinetic energy Σ ½ m |v_G|² + ½ I ω².
pub fn kinetic_energy(mass: &[[f64; 3]], qd: &[f64]) -> f64 {
    mass.iter().enumerate().map(|(k, m)| 0.5 * (m[0] * (qd[3 * k].powi(2) + qd[3 * k + 1].powi(2)) + m[2] * qd[3 * k + 2].powi(2))).sum()
}

/// Gravitational potential energy −Σ m g·r_G (zero at the origin).
pub fn gravity_potential(mass: &[[f64; 3]], g: Vec2, q: &[f64]) -> f64 {
    mass.iter().enumerate().map(|(k, m)| -m[0] * (g.x * q[3 * k] + g.y * q[3 * k + 1])).sum()
}

/// Linear momentum Σ m v_G.
pub fn linear_momentum(mass: &[[f64; 3]], qd: &[f64]) -> Vec2 {
    mass.iter().enumerate().map(|(k, m)| Vec2::new(qd[3 * k], qd[3 * k + 1]) * m[0]).sum()
}

/// Angular momentum about a fixed point O: Σ I ω + (r_G − O) × m v_G.
pub fn angular_momentum(mass: &[[f64; 3]], q: &[f64], qd: &[f64], o: Vec2) -> f64 {
    mass.iter().enumerate().map(|(k, m)| m[2] * qd[3 * k + 2] + cross(Vec2::new(q[3 * k], q[3 * k + 1]) - o, Vec2::new(qd[3 * k], qd[3 * k + 1]) * m[0])).sum()
}
