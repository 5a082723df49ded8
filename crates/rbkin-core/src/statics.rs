//! Statics and small oscillations: the equilibrium poses of a scene with masses, their
//! stability, and the natural frequencies and mode shapes about one of them.
//!
//! # The problem
//! Drivers are held at their value at t = 0 (each becomes a constant law), time factors
//! of loads are taken at t = 0, velocities are zero, so dampers exert nothing. A pose q is
//! an equilibrium when the applied generalized forces Q(q) (gravity, forces, couples,
//! springs) are balanced by the joints,
//!
//! ```text
//! Q(q) − Φqᵀ λ = 0,     Φ(q) = 0,
//! ```
//!
//! the static rows of the kinetics [M Φqᵀ; Φq 0][q̈; λ] = [Q; γ] with q̈ = 0. Equivalently,
//! the projection of Q on the tangent space of the constraints vanishes: with N a basis of
//! the null space of Φq (the free motions the joints and drivers allow), r = Nᵀ Q = 0.
//! Where every load has a potential V (gravity, springs, constant forces and couples),
//! this is the stationarity of V on the constraint manifold; a force that turns with its
//! body (a follower load) is fine in the force balance but has no potential.
//!
//! # Scaling
//! Coordinates are compared and differenced in scaled form q̃ = S⁻¹ q, S = diag(L, L, 1)
//! per body, with L the size of the mechanism in its drawn pose (the diagonal of the box
//! around its points and shapes): a unit of q̃ is a turn of 1 rad or a travel of L, so the
//! generalized forces Q̃ = S Q are all moments (N·m) and tolerances mean the same for a
//! watch and a crane.
//!
//! # Newton on the manifold
//! From a pose on Φ = 0: factor Φ̃q = Φq S by its SVD (its right singular vectors of zero
//! singular value are an orthonormal basis Ñ of the tangent space; the others give the
//! least-squares multipliers λ of Φ̃qᵀ λ = Q̃), take r = Ñᵀ Q̃ and the reduced stiffness
//!
//! ```text
//! H = Ñᵀ ∂(Φ̃qᵀ λ − Q̃)/∂q̃ Ñ      (λ held fixed)
//! ```
//!
//! — the projected Hessian of the Lagrangian, which for conservative loads is the Hessian
//! of V in coordinates along the manifold (the λ term carries the curvature of the joints)
//! — by a five-point difference of Φqᵀλ − Q along each column of Ñ. The Newton step is
//! Δz = H⁺ r (smallest singular values of H treated as zero), limited to 0.5 rad, mapped
//! to q + S Ñ Δz and pulled back onto Φ = 0 by the kinematic assembly; the step is halved
//! while it does not reduce |r|.
//!
//! # Starts
//! The drawn pose, and poses reached by walking from it along the tangent space (each
//! basis direction both ways, and for several free coordinates 2d more fixed directions),
//! 0.125 at a time re-assembled after each step, taking a start every 0.5. A walk is at
//! most 16 long (scaled units: with one free coordinate a pendulum goes round a full turn
//! either way, a disk rolling inside a drum half-way round) and ends where it closes a
//! loop; with many free coordinates the walks are shorter, 640 steps in all, and at most
//! 48 starts are kept. A start within 0.1 of an equilibrium already found is not run.
//! Poses that differ only by whole turns of a body that change neither the joints nor the
//! forces are one pose (shown with the angles within half a turn of the drawn ones);
//! equal poses are merged; equilibria with neutral directions, equal potential and the
//! same numbers of neutral and unstable directions are taken for one family, shown by its
//! member nearest the drawn pose. The list is in order of distance from the drawn
//! pose (in q̃), stable before unstable at equal distance.
//!
//! # Stability and modes
//! With the reduced mass matrix M̃ = Bᵀ M B (B = S Ñ, the basis in SI coordinates), the
//! generalized eigenproblem H x = ω² M̃ x gives one ω² per free coordinate: all positive
//! is stable, any negative unstable (the pose is a maximum or a saddle of V), otherwise
//! neutral (a direction of zero stiffness). The tolerance on a zero ω² is 1e-8 of the
//! larger of the largest |ω²| and the reference stiffness of the loads over the largest
//! reduced mass. Where M̃ is singular (a free motion that moves no mass) the signs of H's
//! eigenvalues decide, and there are no modes. A mode is δq = B x, given twice: scaled so
//! that δqᵀ M δq = 1 kg·m² (`mass_normalised`; its stiffness δqᵀ K δq is then ω² in J),
//! and scaled so that its largest body rotation is +1 rad (`shape`; a mode without
//! rotation, a translation, has its largest translation +1 m). The shapes' ratios are the
//! textbook's amplitude ratios.
//!
//! Dampers are left out of the frequencies; where there are dampers each oscillatory
//! mode gets the modal damping ratio ζ = xᵀ C̃ x / (2ω), C̃ = −Bᵀ ∂Q/∂q̇ B, exact for one
//! free coordinate and an approximation where the dampers couple the modes (a note says
//! by how much).

use crate::constraint::{ConstraintKind, MotionLaw, Row};
use crate::dynamics::{gravity_potential, Kinetics};
use crate::error::SolveError;
use crate::kinematics::{Kinematics, SolveOptions};
use crate::linalg::{add_rows_t, dense, RANK_TOL};
use crate::load::{Application, LoadKind};
use crate::math::cross;
use crate::model::{BodyId, Frame, Model, State};
use crate::report::{self, ContactReport, DriverReport, ReactionReport};
use indexmap::IndexMap;
use nalgebra::{DMatrix, DVector};
use schemars::JsonSchema;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// The most coordinates (3 per moving body) the analysis takes.
pub const MAX_COORDINATES: usize = 300;
/// The most free coordinates (dof after the drivers) the analysis takes.
pub const MAX_DOF: usize = 40;
/// The most starts of the Newton iteration.
const MAX_STARTS: usize = 48;
/// Newton iterations per start.
const MAX_ITERATIONS: usize = 60;
/// Step of the difference stencil along the tangent space (scaled units).
const H_STEP: f64 = 5e-4;
/// Walk: step, distance between starts and the longest walk (scaled units).
const WALK_STEP: f64 = 0.125;
const WALK_EVERY: f64 = 0.5;
const WALK_MAX: f64 = 16.0;
/// Walk steps of all walks together.
const WALK_BUDGET: usize = 640;
/// Relative tolerance of a zero stiffness (neutral direction).
const NEUTRAL_TOL: f64 = 1e-8;

/// Why no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StaticsError {
    /// The scene cannot be analysed this way (no masses, nothing free, a bad index, …).
    #[error("{0}")]
    BadInput(String),
    /// No start of the Newton iteration reached an equilibrium.
    #[error("no equilibrium found: none of the {starts} starts converged; the closest (start {start}, after {iterations} iterations) still had an unbalanced force of {residual:.3e} N·m along its free motion (per radian of the fastest-turning body, or per travel of the mechanism's size) at q = [{}]", show_q(.q))]
    NoConvergence {
        /// Starts tried.
        starts: usize,
        /// The smallest unbalanced generalized force any start was left with: along a
        /// free motion, per unit of its largest scaled component (per rad, or per travel
        /// of the mechanism's size), N·m. For one free coordinate, the unbalanced moment
        /// about the turning centre of the fastest-turning body.
        residual: f64,
        /// Which start (0 is the drawn pose).
        start: usize,
        /// Iterations it spent.
        iterations: usize,
        /// The pose it reached.
        q: Vec<f64>,
    },
    /// A solve failed (a pose that cannot be assembled, a singular system).
    #[error(transparent)]
    Solve(#[from] SolveError),
}

fn show_q(q: &[f64]) -> String {
    q.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>().join(", ")
}

/// Stability of an equilibrium.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    /// Every free direction is stiff (a minimum of the potential).
    Stable,
    /// Some direction has negative stiffness (a maximum or a saddle): a small disturbance
    /// grows.
    Unstable,
    /// No direction is unstable but some have zero stiffness (a neutral family, or a
    /// stiffness of higher order).
    Neutral,
}

/// The equilibria of a scene: `rbkin equilibrium --json`, the browser's `equilibrium()`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Equilibria {
    /// Scene title.
    pub title: String,
    /// Moving bodies, in q order.
    pub bodies: Vec<String>,
    /// Free coordinates after the drivers (held at their t = 0 values).
    pub dof: usize,
    /// L, the length that scales translations (the size of the drawn mechanism), m.
    pub length_scale: f64,
    /// Newton starts tried.
    pub starts: usize,
    /// Starts run to convergence (a start next to an equilibrium already found is not run).
    pub converged: usize,
    /// The equilibria found, nearest the drawn pose first.
    pub equilibria: Vec<Equilibrium>,
    /// Caveats (non-conservative loads, contacts that would open or slip, …).
    pub notes: Vec<String>,
}

/// Pose of one body at an equilibrium.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct BodyPose {
    /// Frame origin (the mass centre when the body has a mass), m.
    pub position: [f64; 2],
    /// φ, rad (measured from the drawn frame, counter-clockwise positive).
    pub angle: f64,
}

/// How closely an equilibrium satisfies its equations.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Residuals {
    /// Largest component of Q − Φqᵀ λ, N (translations) or N·m (rotations).
    pub force: f64,
    /// Largest |Φ|, m or rad.
    pub constraint: f64,
    /// Largest |q̈| of the kinetics solved at this pose at rest, m/s² or rad/s²: zero at an
    /// equilibrium (a check that the statics and the kinetics agree); `null` where that
    /// kinetics cannot be solved (a massless body free to turn), and then there are no
    /// reactions either (a note says why).
    pub acceleration: Option<f64>,
}

/// One equilibrium pose.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Equilibrium {
    /// Position in the list (what `--at` and `{ at }` take).
    pub index: usize,
    /// q = [x, y, φ] per moving body, SI.
    pub q: Vec<f64>,
    /// The same pose per body.
    pub bodies: IndexMap<String, BodyPose>,
    /// Stable, unstable or neutral.
    pub stability: Stability,
    /// Free directions of negative stiffness.
    pub unstable_directions: usize,
    /// Free directions of zero stiffness (within the tolerance).
    pub neutral_directions: usize,
    /// ω² of the small oscillations about this pose, rad²/s², ascending (negative:
    /// unstable); `null` where a free motion moves no mass.
    pub omega_squared: Option<Vec<f64>>,
    /// Eigenvalues of the reduced stiffness H (the Hessian of the potential along the
    /// constraints) in orthonormal scaled coordinates (a unit is 1 rad or a travel of
    /// `length_scale`), J, ascending. Their signs give the stability.
    pub stiffness_eigenvalues: Vec<f64>,
    /// Potential energy V = V_gravity + V_springs − Σ F·r − Σ M φ of the loads, J (zero for
    /// every mass centre at the origin, every spring at its free length, and the drawn
    /// frames); `null` where a load turns with its body and has no potential.
    pub potential: Option<f64>,
    /// Distance from the drawn pose, in scaled coordinates (rad, or lengths over
    /// `length_scale`).
    pub distance: f64,
    /// Newton iterations of the start that found it.
    pub iterations: usize,
    /// How closely it holds.
    pub residual: Residuals,
    /// The reaction of every joint at rest in this pose (as in the report's kinetics: on
    /// the first body; the second feels the opposite).
    pub reactions: Vec<ReactionReport>,
    /// The force or torque each driver needs to hold its coordinate here.
    pub drivers: Vec<DriverReport>,
    /// Normal and friction forces of rolling contacts on a line.
    pub contacts: Vec<ContactReport>,
}

/// Small oscillations about one equilibrium: `rbkin modes --json`, the browser's `modes()`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Modes {
    /// Scene title.
    pub title: String,
    /// Moving bodies, in q order.
    pub bodies: Vec<String>,
    /// Free coordinates.
    pub dof: usize,
    /// Index of the equilibrium in the list of `rbkin equilibrium` (what `--at` takes).
    pub at: usize,
    /// The equilibrium.
    pub equilibrium: Equilibrium,
    /// The linearized equations M̃ z̈ + C̃ ż + K̃ z = 0 in the free coordinates z.
    pub reduced: Reduced,
    /// One mode per free coordinate, ω² ascending.
    pub modes: Vec<Mode>,
    /// Caveats.
    pub notes: Vec<String>,
}

/// The linearized system in free coordinates z (dimensionless): a unit of z_k moves q by
/// `basis[k]`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Reduced {
    /// Columns of B, one per free coordinate: Δq per unit z_k (m, m, rad per body, q
    /// order); orthonormal in scaled coordinates.
    pub basis: Vec<Vec<f64>>,
    /// M̃ = Bᵀ M B, kg·m².
    pub mass: Vec<Vec<f64>>,
    /// K̃ = H, the reduced stiffness (symmetric part), J.
    pub stiffness: Vec<Vec<f64>>,
    /// C̃ = −Bᵀ ∂Q/∂q̇ B, the reduced damping, J·s; `null` without dampers.
    pub damping: Option<Vec<Vec<f64>>>,
}

/// What a mode does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// ω² > 0: a harmonic oscillation.
    Oscillation,
    /// ω² < 0: the disturbance grows as e^(s t), s = √(−ω²).
    Unstable,
    /// ω² = 0 (within the tolerance): a free drift.
    Neutral,
}

/// Motion of one body in a mode.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct BodyMotion {
    /// Displacement of the frame origin (the mass centre for a body with a mass) along x.
    pub dx: f64,
    /// Along y.
    pub dy: f64,
    /// Rotation.
    pub dphi: f64,
}

/// One mode of small oscillation.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Mode {
    /// ω², rad²/s².
    pub omega_squared: f64,
    /// Oscillation, unstable or neutral.
    pub kind: ModeKind,
    /// Angular frequency ω, rad/s (oscillations).
    pub omega: Option<f64>,
    /// f = ω / 2π, Hz (oscillations).
    pub frequency: Option<f64>,
    /// Period 2π / ω, s (oscillations).
    pub period: Option<f64>,
    /// Growth rate s = √(−ω²), 1/s (unstable modes): a disturbance grows as e^(s t).
    pub growth_rate: Option<f64>,
    /// Length of the simple pendulum with this frequency, g / ω², m (oscillations, with
    /// gravity).
    pub equivalent_length: Option<f64>,
    /// Modal damping ratio ζ = xᵀ C̃ x / (2 ω) (oscillations, with dampers).
    pub damping_ratio: Option<f64>,
    /// The mode scaled so that its largest body rotation is 1 rad, positive (a mode with
    /// no rotation: its largest translation is 1 m). dx, dy in m, dphi in rad.
    pub shape: IndexMap<String, BodyMotion>,
    /// The mode δq scaled so that δqᵀ M δq = 1 kg·m² (dx, dy in m, dphi in rad), with the
    /// sign of `shape`.
    pub mass_normalised: IndexMap<String, BodyMotion>,
}

// ------------------------------------------------------------------ set-up

/// The model with every driver held at its value at t = 0 and no events.
fn frozen(model: &Model) -> Model {
    let mut m = model.clone();
    for c in &mut m.constraints {
        if let ConstraintKind::Driver(d) = &mut c.kind {
            let v = d.law.eval(0.0)[0];
            d.law = MotionLaw::Constant { value: Some(v) };
        }
    }
    m.events.clear();
    m
}

fn factor(s: &Option<MotionLaw>) -> f64 {
    s.as_ref().map(|l| l.eval(0.0)[0]).unwrap_or(1.0)
}

fn frames(model: &Model, q: &[f64], qd: &[f64]) -> Vec<Frame> {
    (0..model.bodies.len()).map(|k| Frame::of(BodyId(k), q, qd, &[])).collect()
}

fn inf_norm<'a>(v: impl IntoIterator<Item = &'a f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| if x.abs() > m || x.is_nan() { x.abs() } else { m })
}

/// The tangent space at a pose.
struct Tangent {
    rows: Vec<Row>,
    /// Ñ: n × d, orthonormal, scaled coordinates.
    basis: DMatrix<f64>,
    /// Least-squares multipliers of Φ̃qᵀ λ = Q̃.
    lambda: Vec<f64>,
    /// Q̃ = S Q.
    q_scaled: DVector<f64>,
    /// r = Ñᵀ Q̃.
    r: DVector<f64>,
}

struct Setup<'m> {
    model: &'m Model,
    kin: Kinematics<'m>,
    n: usize,
    lc: f64,
    s: Vec<f64>,
    mass: Vec<[f64; 3]>,
    /// The reference moment of the loads, N·m (tolerances are relative to it).
    f_ref: f64,
}

impl<'m> Setup<'m> {
    fn new(model: &'m Model) -> Setup<'m> {
        let n = model.n_coords();
        let f0 = frames(model, &model.q0, &[]);
        let (lo, hi) = model.extent(&f0);
        let size = (hi - lo).norm();
        let lc = if size.is_finite() && size > 1e-9 { size } else { 1.0 };
        let s = (0..n).map(|k| if k % 3 == 2 { 1.0 } else { lc }).collect();
        let mass: Vec<[f64; 3]> = model.moving_bodies().map(|(_, b)| b.mass.map(|m| [m.mass, m.mass, m.inertia]).unwrap_or([0.0; 3])).collect();
        let g = model.gravity.norm();
        let mut f_ref: f64 = mass.iter().map(|m| m[0] * g * lc).sum();
        for l in &model.loads {
            f_ref += match &l.kind {
                LoadKind::Force { vector, scale, .. } => vector.norm() * factor(scale).abs() * lc,
                LoadKind::Couple { moment, scale, .. } => (moment * factor(scale)).abs(),
                LoadKind::Spring { k, .. } => k * lc * lc,
                LoadKind::TorsionSpring { k, .. } => *k,
                _ => 0.0,
            };
        }
        let f_ref = if f_ref.is_finite() && f_ref > 0.0 { f_ref } else { 1.0 };
        Setup { model, kin: Kinematics::new(model, SolveOptions::default()), n, lc, s, mass, f_ref }
    }

    /// Applied generalized forces at (q, q̇), t = 0.
    fn forces(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let f = frames(self.model, q, qd);
        let g = self.model.gravity;
        let mut out = vec![0.0; self.n];
        for (k, m) in self.mass.iter().enumerate() {
            out[3 * k] += m[0] * g.x;
            out[3 * k + 1] += m[0] * g.y;
        }
        for l in &self.model.loads {
            l.apply(&f, 0.0, &mut out);
        }
        out
    }

    /// Potential energy of the loads, or `None` when a load has none.
    fn potential(&self, q: &[f64]) -> Option<f64> {
        let f = frames(self.model, q, &[]);
        let mut v = gravity_potential(&self.mass, self.model.gravity, q);
        for l in &self.model.loads {
            match &l.kind {
                LoadKind::Spring { .. } | LoadKind::TorsionSpring { .. } => v += l.potential(&f),
                LoadKind::Damper { .. } | LoadKind::RotaryDamper { .. } => {}
                LoadKind::Couple { body, moment, scale } => v -= moment * factor(scale) * f[body.0].phi,
                LoadKind::Force { body_fixed: true, .. } => return None,
                LoadKind::Force { body, at, vector, scale, .. } => {
                    let force = vector * factor(scale);
                    let fr = &f[body.0];
                    v -= match at {
                        Application::Material(p) => force.dot(&fr.pos(*p)),
                        Application::Offset(o) => force.dot(&fr.r) + cross(*o, force) * fr.phi,
                    };
                }
            }
        }
        Some(v)
    }

    fn conservative(&self) -> bool {
        !self.model.loads.iter().any(|l| matches!(l.kind, LoadKind::Force { body_fixed: true, .. }))
    }

    fn scaled(&self, v: &[f64]) -> DVector<f64> {
        DVector::from_iterator(self.n, v.iter().zip(&self.s).map(|(x, s)| x * s))
    }

    /// Δq in SI coordinates of the scaled tangent vector `v`.
    fn unscale(&self, v: &[f64]) -> Vec<f64> {
        v.iter().zip(&self.s).map(|(x, s)| x * s).collect()
    }

    fn tangent(&mut self, q: &[f64]) -> Result<Tangent, SolveError> {
        let n = self.n;
        let rows = self.kin.eval(q, &[], 0.0)?.to_vec();
        let m = rows.len();
        let a = dense(&rows, n);
        let q_scaled = self.scaled(&self.forces(q, &[]));
        if !a.iter().chain(q_scaled.iter()).all(|x| x.is_finite()) {
            return Err(SolveError::NotFinite { t: 0.0, what: "statics".into() });
        }
        // Φ̃q = Φq S, padded with zero rows to at least n rows so that the SVD gives every
        // right singular vector.
        let mut ap = DMatrix::zeros(m.max(n), n);
        for i in 0..m {
            for j in 0..n {
                ap[(i, j)] = a[(i, j)] * self.s[j];
            }
        }
        let svd = ap.svd(true, true);
        let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
            return Err(SolveError::NotFinite { t: 0.0, what: "statics (SVD)".into() });
        };
        let sv = &svd.singular_values;
        let smax = sv.iter().cloned().fold(0.0, f64::max);
        let tol = RANK_TOL * smax;
        let free: Vec<usize> = (0..sv.len()).filter(|k| !(sv[*k] > tol)).collect();
        let mut basis = DMatrix::zeros(n, free.len());
        for (c, k) in free.iter().enumerate() {
            for j in 0..n {
                basis[(j, c)] = vt[(*k, j)];
            }
        }
        let mut lambda = vec![0.0; m];
        for k in 0..sv.len() {
            if sv[k] > tol && smax > 0.0 {
                let c = (0..n).map(|j| vt[(k, j)] * q_scaled[j]).sum::<f64>() / sv[k];
                for (i, l) in lambda.iter_mut().enumerate() {
                    *l += u[(i, k)] * c;
                }
            }
        }
        let r = basis.transpose() * &q_scaled;
        Ok(Tangent { rows, basis, lambda, q_scaled, r })
    }

    /// g̃(q) = S (Φqᵀ λ − Q) at q with λ held.
    fn unbalance(&mut self, q: &[f64], lambda: &[f64]) -> Result<Vec<f64>, SolveError> {
        let rows = self.kin.eval(q, &[], 0.0)?;
        let mut g = vec![0.0; self.n];
        add_rows_t(rows, lambda, 1.0, &mut g);
        for (x, f) in g.iter_mut().zip(self.forces(q, &[])) {
            *x -= f;
        }
        Ok(self.scaled(&g).iter().cloned().collect())
    }

    /// The reduced stiffness H = Ñᵀ ∂g̃/∂q̃ Ñ (not symmetrized).
    fn stiffness(&mut self, q: &[f64], t: &Tangent) -> Result<DMatrix<f64>, SolveError> {
        let (n, d) = (self.n, t.basis.ncols());
        let mut wn = DMatrix::zeros(n, d);
        for i in 0..d {
            let dir = self.unscale(t.basis.column(i).as_slice());
            let mut at = |h: f64| -> Result<Vec<f64>, SolveError> {
                let p: Vec<f64> = q.iter().zip(&dir).map(|(x, v)| x + h * v).collect();
                self.unbalance(&p, &t.lambda)
            };
            let (p1, m1, p2, m2) = (at(H_STEP)?, at(-H_STEP)?, at(2.0 * H_STEP)?, at(-2.0 * H_STEP)?);
            for k in 0..n {
                wn[(k, i)] = (8.0 * (p1[k] - m1[k]) - (p2[k] - m2[k])) / (12.0 * H_STEP);
            }
        }
        Ok(t.basis.transpose() * wn)
    }

    /// Reduced damping C̃ = −Bᵀ ∂Q/∂q̇ B (dampers are linear in the velocities).
    fn damping(&self, q: &[f64], basis: &DMatrix<f64>) -> DMatrix<f64> {
        let d = basis.ncols();
        let q0 = self.forces(q, &[]);
        let mut c = DMatrix::zeros(d, d);
        for j in 0..d {
            let v = self.unscale(basis.column(j).as_slice());
            let qv = self.forces(q, &v);
            let dq = self.scaled(&qv.iter().zip(&q0).map(|(a, b)| a - b).collect::<Vec<_>>());
            for i in 0..d {
                c[(i, j)] = -basis.column(i).dot(&dq);
            }
        }
        c
    }

    /// M̃ = Bᵀ M B for the scaled basis Ñ (B = S Ñ).
    fn reduced_mass(&self, basis: &DMatrix<f64>) -> DMatrix<f64> {
        let d = basis.ncols();
        let mut m = DMatrix::zeros(d, d);
        for i in 0..d {
            for j in i..d {
                let mut s = 0.0;
                for k in 0..self.n {
                    s += basis[(k, i)] * basis[(k, j)] * self.s[k] * self.s[k] * self.mass[k / 3][k % 3];
                }
                m[(i, j)] = s;
                m[(j, i)] = s;
            }
        }
        m
    }

    fn assemble(&mut self, q: &mut [f64]) -> Result<(), SolveError> {
        self.kin.assemble(q, 0.0).map(|_| ())
    }
}

// ------------------------------------------------------------------ Newton

enum Outcome {
    Converged { q: Vec<f64>, iterations: usize },
    Failed { q: Vec<f64>, residual: f64, iterations: usize },
}

impl Setup<'_> {
    /// The largest unbalanced generalized force along a basis direction of the free
    /// motions, per unit of that direction's largest scaled component (N·m per rad, or per
    /// travel of L): for one free coordinate, the unbalanced moment about the turning
    /// centre of the body that turns fastest.
    fn unbalanced(t: &Tangent) -> f64 {
        (0..t.basis.ncols()).map(|i| t.r[i].abs() / t.basis.column(i).amax().max(1e-300)).fold(0.0, f64::max)
    }

    fn newton(&mut self, start: &[f64]) -> Outcome {
        let mut q = start.to_vec();
        let strict = 1e-13 * self.f_ref;
        let loose = 1e-9 * self.f_ref;
        let mut best = f64::INFINITY;
        for it in 0..MAX_ITERATIONS {
            let Ok(t) = self.tangent(&q) else { break };
            let res = inf_norm(t.r.iter());
            best = Self::unbalanced(&t);
            if res <= strict {
                return Outcome::Converged { q, iterations: it };
            }
            let Ok(h) = self.stiffness(&q, &t) else { break };
            if !h.iter().all(|x| x.is_finite()) {
                break;
            }
            let svd = h.svd(true, true);
            let dz = match svd.solve(&t.r, 1e-9 * self.f_ref) {
                Ok(dz) => dz,
                Err(_) => break,
            };
            let big = inf_norm(dz.iter());
            let dz = if big > 0.5 { dz * (0.5 / big) } else { dz };
            let dir = self.unscale((&t.basis * &dz).as_slice());
            let mut alpha = 1.0;
            let mut moved = false;
            for _ in 0..12 {
                let mut trial: Vec<f64> = q.iter().zip(&dir).map(|(x, v)| x + alpha * v).collect();
                if self.assemble(&mut trial).is_ok() {
                    if let Ok(tt) = self.tangent(&trial) {
                        let r2 = inf_norm(tt.r.iter());
                        if r2 < res * (1.0 - 1e-4 * alpha) {
                            q = trial;
                            moved = true;
                            break;
                        }
                    }
                }
                alpha *= 0.5;
            }
            if !moved {
                if res <= loose {
                    return Outcome::Converged { q, iterations: it };
                }
                return Outcome::Failed { q, residual: best, iterations: it };
            }
        }
        if let Ok(t) = self.tangent(&q) {
            if inf_norm(t.r.iter()) <= loose {
                return Outcome::Converged { q, iterations: MAX_ITERATIONS };
            }
        }
        Outcome::Failed { q, residual: best, iterations: MAX_ITERATIONS }
    }

    /// Starts: the drawn pose and poses along walks on the tangent space.
    fn starts(&mut self, q0: &[f64], d: usize) -> Vec<Vec<f64>> {
        let mut dirs: Vec<DVector<f64>> = Vec::new();
        for i in 0..d {
            let mut e = DVector::zeros(d);
            e[i] = 1.0;
            dirs.push(e.clone());
            dirs.push(-e);
        }
        if d >= 2 {
            // A few fixed directions between the axes (a small linear congruential sequence,
            // so runs are reproducible).
            let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
            let mut next = || {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            };
            for _ in 0..2 * d {
                let v = DVector::from_iterator(d, (0..d).map(|_| next()));
                if v.norm() > 1e-3 {
                    let v = v.normalize();
                    dirs.push(v.clone());
                    dirs.push(-v);
                }
            }
        }
        let walk = (WALK_BUDGET / dirs.len().max(1)).min((WALK_MAX / WALK_STEP) as usize) as f64 * WALK_STEP;
        let per_walk = (walk / WALK_EVERY) as usize;
        let budget = MAX_STARTS.saturating_sub(1);
        let keep_every = (dirs.len() * per_walk).div_ceil(budget.max(1)).max(1);
        let mut out = vec![q0.to_vec()];
        let Ok(t0) = self.tangent(q0) else { return out };
        // Starts to pass over before the next one kept (every `keep_every`-th is kept).
        let mut skip = 0usize;
        for z in &dirs {
            let mut v = &t0.basis * z;
            let mut q = q0.to_vec();
            let mut walked = 0.0;
            let mut next_start = WALK_EVERY;
            while walked < walk - 1e-9 {
                let dq = self.unscale((&v * WALK_STEP).as_slice());
                let mut trial: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
                if self.assemble(&mut trial).is_err() {
                    break;
                }
                let Ok(t) = self.tangent(&trial) else { break };
                let w = &t.basis * (t.basis.transpose() * &v);
                if w.norm() < 1e-6 {
                    break;
                }
                v = w.normalize();
                q = trial;
                walked += WALK_STEP;
                if walked > 2.0 * WALK_EVERY && self.wrapped_distance(&q, q0) < 0.5 * WALK_STEP {
                    // Round a closed loop (a pendulum's full turn): the rest would repeat it.
                    break;
                }
                if walked >= next_start - 1e-9 {
                    next_start += WALK_EVERY;
                    if skip == 0 {
                        if out.len() < MAX_STARTS {
                            out.push(q.clone());
                        }
                        skip = keep_every - 1;
                    } else {
                        skip -= 1;
                    }
                }
            }
        }
        out
    }

    /// Shifts body angles by whole turns toward `reference` where that changes neither a
    /// joint nor a force.
    fn nearest_turns(&mut self, q: &mut [f64], reference: &[f64]) {
        let forces = self.scaled(&self.forces(q, &[]));
        for k in 0..self.n / 3 {
            let c = 3 * k + 2;
            // Into (−π, π] about the reference angle (a little beyond π stays, so that
            // poses found at π − ε and −π are shown alike).
            let turns = ((q[c] - reference[c] - PI - 1e-6) / TAU).ceil();
            if turns == 0.0 || !turns.is_finite() {
                continue;
            }
            let mut t = q.to_vec();
            t[c] -= turns * TAU;
            let Ok(rows) = self.kin.eval(&t, &[], 0.0) else { continue };
            let phi = inf_norm(rows.iter().map(|r| &r.phi));
            let f2 = self.scaled(&self.forces(&t, &[]));
            if phi <= 1e-9 && (&f2 - &forces).amax() <= 1e-9 * self.f_ref {
                q[c] = t[c];
            }
        }
    }

    /// [`Setup::distance`] with each body angle difference taken modulo a turn.
    fn wrapped_distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut s = 0.0;
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            let d = if k % 3 == 2 { (x - y) - TAU * ((x - y) / TAU).round() } else { (x - y) / self.s[k] };
            s += d * d;
        }
        s.sqrt()
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).zip(&self.s).map(|((x, y), s)| ((x - y) / s).powi(2)).sum::<f64>().sqrt()
    }
}

// ------------------------------------------------------------------ analysis of a pose

/// Stiffness and mass at an equilibrium, with the generalized eigenproblem solved.
struct Linear {
    basis: DMatrix<f64>,
    h: DMatrix<f64>,
    asymmetry: f64,
    h_eig: Vec<f64>,
    m: DMatrix<f64>,
    /// (ω², x) ascending, x mass-normalised; `None` where M̃ is singular.
    modes: Option<Vec<(f64, DVector<f64>)>>,
    stability: Stability,
    unstable: usize,
    neutral: usize,
    /// Tolerance on ω² (rad²/s²) or on H's eigenvalues (J).
    tol: f64,
}

fn sorted_sym_eig(a: DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let e = nalgebra::SymmetricEigen::new(a);
    let mut idx: Vec<usize> = (0..e.eigenvalues.len()).collect();
    idx.sort_by(|i, j| e.eigenvalues[*i].total_cmp(&e.eigenvalues[*j]));
    let vals = idx.iter().map(|i| e.eigenvalues[*i]).collect();
    let mut vecs = DMatrix::zeros(e.eigenvectors.nrows(), idx.len());
    for (c, i) in idx.iter().enumerate() {
        vecs.set_column(c, &e.eigenvectors.column(*i));
    }
    (vals, vecs)
}

impl Setup<'_> {
    fn linearize(&mut self, q: &[f64]) -> Result<Linear, SolveError> {
        let t = self.tangent(q)?;
        let h = self.stiffness(q, &t)?;
        if !h.iter().all(|x| x.is_finite()) {
            return Err(SolveError::NotFinite { t: 0.0, what: "statics (stiffness)".into() });
        }
        let hs = (&h + h.transpose()) * 0.5;
        let asymmetry = (&h - h.transpose()).amax() * 0.5;
        let (h_eig, _) = sorted_sym_eig(hs.clone());
        let m = self.reduced_mass(&t.basis);
        let d = h.nrows();
        let mut modes = None;
        let mmax = m.amax();
        if let Some(ch) = m.clone().cholesky().filter(|c| d > 0 && (0..d).all(|k| c.l_dirty()[(k, k)].powi(2) > 1e-12 * mmax)) {
            let l = ch.l();
            let linv = l.clone().try_inverse().unwrap_or_else(|| DMatrix::identity(d, d));
            let a = &linv * &hs * linv.transpose();
            let a = (&a + a.transpose()) * 0.5;
            let (w2, y) = sorted_sym_eig(a);
            let x = linv.transpose() * y;
            modes = Some(w2.into_iter().enumerate().map(|(k, w)| (w, x.column(k).into_owned())).collect::<Vec<_>>());
        }
        let (values, tol): (Vec<f64>, f64) = match &modes {
            Some(md) => {
                let w: Vec<f64> = md.iter().map(|(w, _)| *w).collect();
                let emax = sorted_sym_eig(m.clone()).0.last().cloned().unwrap_or(1.0).max(1e-300);
                let tol = NEUTRAL_TOL * inf_norm(w.iter()).max(self.f_ref / emax);
                (w, tol)
            }
            None => (h_eig.clone(), NEUTRAL_TOL * inf_norm(h_eig.iter()).max(self.f_ref)),
        };
        let unstable = values.iter().filter(|v| **v < -tol).count();
        let neutral = values.iter().filter(|v| v.abs() <= tol).count();
        let stability = if unstable > 0 {
            Stability::Unstable
        } else if neutral > 0 {
            Stability::Neutral
        } else {
            Stability::Stable
        };
        Ok(Linear { basis: t.basis, h: hs, asymmetry, h_eig, m, modes, stability, unstable, neutral, tol })
    }

    /// The report of one equilibrium, with its reactions from the kinetics at rest.
    fn equilibrium(&mut self, q: &[f64], q0: &[f64], iterations: usize, notes: &mut Vec<String>) -> Result<(Equilibrium, Linear), SolveError> {
        let model = self.model;
        let lin = self.linearize(q)?;
        let t = self.tangent(q)?;
        let mut unbalance = t.q_scaled.clone();
        {
            let mut at = vec![0.0; self.n];
            add_rows_t(&t.rows, &t.lambda, 1.0, &mut at);
            for k in 0..self.n {
                unbalance[k] -= at[k] * self.s[k];
            }
        }
        let force = inf_norm(unbalance.iter().zip(&self.s).map(|(x, s)| x / s).collect::<Vec<_>>().iter());
        let constraint = inf_norm(t.rows.iter().map(|r| &r.phi));
        let state = State { t: 0.0, q: q.to_vec(), qd: vec![0.0; self.n], qdd: vec![0.0; self.n], dof: lin.basis.ncols() };
        // The kinetics at rest in this pose: its reactions, and its q̈ (zero here) as a check.
        let mut kin = Kinetics::new(model);
        let (acceleration, k) = match kin.solve_settled(&state.q, &state.qd, 0.0) {
            Ok(sol) => {
                for (ci, c) in model.constraints.iter().enumerate() {
                    if let Some(nf) = kin.normal_force(ci, &sol) {
                        if nf < 0.0 {
                            notes.push(format!("contact {} pulls at an equilibrium (normal force {nf:.6} N): a one-sided contact would open there", c.name));
                        }
                    }
                    if matches!(kin.regimes[ci], crate::dynamics::Regime::Sliding { .. }) {
                        notes.push(format!("contact {} needs more friction than μs gives at an equilibrium: it would slip there", c.name));
                    }
                }
                (Some(inf_norm(sol.qdd.iter())), report::kinetics(model, &state, &mut Kinetics::new(model)).ok())
            }
            Err(e) => {
                notes.push(format!("no reactions at an equilibrium: the kinetics at rest there cannot be solved ({e})"));
                (None, None)
            }
        };
        let (reactions, drivers, contacts) = k.map(|k| (k.reactions, k.drivers, k.contacts)).unwrap_or_default();
        let bodies = model
            .moving_bodies()
            .map(|(id, b)| {
                let c = 3 * (id.0 - 1);
                (b.name.clone(), BodyPose { position: [q[c], q[c + 1]], angle: q[c + 2] })
            })
            .collect();
        let eq = Equilibrium {
            index: 0,
            q: q.to_vec(),
            bodies,
            stability: lin.stability,
            unstable_directions: lin.unstable,
            neutral_directions: lin.neutral,
            omega_squared: lin.modes.as_ref().map(|m| m.iter().map(|(w, _)| *w).collect()),
            stiffness_eigenvalues: lin.h_eig.clone(),
            potential: self.potential(q),
            distance: self.distance(q, q0),
            iterations,
            residual: Residuals { force, constraint, acceleration },
            reactions,
            drivers,
            contacts,
        };
        Ok((eq, lin))
    }
}

// ------------------------------------------------------------------ entry points

fn check_input(model: &Model) -> Result<(), StaticsError> {
    if !report::has_masses(model) {
        return Err(StaticsError::BadInput(
            "no body has a mass: equilibrium and small oscillations need masses (give bodies `mass` or `mass_properties`)".into(),
        ));
    }
    let n = model.n_coords();
    if n > MAX_COORDINATES {
        return Err(StaticsError::BadInput(format!("the scene has {n} coordinates; the equilibrium analysis takes at most {MAX_COORDINATES}")));
    }
    Ok(())
}

fn free_coordinates(setup: &mut Setup, q0: &[f64]) -> Result<usize, StaticsError> {
    let d = setup.tangent(q0)?.basis.ncols();
    if d == 0 {
        return Err(StaticsError::BadInput(
            "nothing is free: the joints and the drivers (held at their t = 0 values) fix the pose, so there is no equilibrium to find (dof 0 after drivers)"
                .into(),
        ));
    }
    if d > MAX_DOF {
        return Err(StaticsError::BadInput(format!("the scene has {d} free coordinates; the equilibrium analysis takes at most {MAX_DOF}")));
    }
    Ok(d)
}

/// The equilibria of `model` reachable from its drawn pose, nearest first.
pub fn equilibria(model: &Model) -> Result<Equilibria, StaticsError> {
    Ok(search(model)?.0)
}

type Found = (Equilibria, Vec<Linear>);

fn search(model: &Model) -> Result<Found, StaticsError> {
    check_input(model)?;
    let fm = frozen(model);
    let mut setup = Setup::new(&fm);
    let mut q0 = fm.q0.clone();
    setup.assemble(&mut q0)?;
    let d = free_coordinates(&mut setup, &q0)?;
    let starts = setup.starts(&q0, d);
    let mut found: Vec<(Vec<f64>, usize)> = Vec::new();
    let mut best: Option<(f64, usize, usize, Vec<f64>)> = None;
    let mut converged = 0;
    for (k, s) in starts.iter().enumerate() {
        // A start next to an equilibrium already found would only find it again.
        if found.iter().any(|(p, _)| setup.wrapped_distance(p, s) < 0.1) {
            continue;
        }
        match setup.newton(s) {
            Outcome::Converged { mut q, iterations } => {
                converged += 1;
                setup.nearest_turns(&mut q, &q0);
                if !found.iter().any(|(p, _)| setup.distance(p, &q) <= 1e-6) {
                    found.push((q, iterations));
                }
            }
            Outcome::Failed { q, residual, iterations } => {
                if best.as_ref().is_none_or(|b| residual < b.0) {
                    best = Some((residual, k, iterations, q));
                }
            }
        }
    }
    if found.is_empty() {
        let (residual, start, iterations, q) = best.unwrap_or((f64::NAN, 0, 0, q0.clone()));
        return Err(StaticsError::NoConvergence { starts: starts.len(), residual, start, iterations, q });
    }
    let mut notes = Vec::new();
    let mut list: Vec<(Equilibrium, Linear)> = Vec::new();
    for (q, it) in &found {
        list.push(setup.equilibrium(q, &q0, *it, &mut notes)?);
    }
    // Nearest first; poses at the same distance (a pendulum drawn level: hanging and
    // inverted) stable first, then by potential.
    list.sort_by(|a, b| a.0.distance.total_cmp(&b.0.distance));
    let rank = |e: &Equilibrium| match e.stability {
        Stability::Stable => 0,
        Stability::Neutral => 1,
        Stability::Unstable => 2,
    };
    let mut i = 0;
    while i < list.len() {
        let mut j = i + 1;
        while j < list.len() && list[j].0.distance - list[i].0.distance <= 1e-7 * (1.0 + list[i].0.distance) {
            j += 1;
        }
        list[i..j].sort_by(|a, b| rank(&a.0).cmp(&rank(&b.0)).then(a.0.potential.unwrap_or(0.0).total_cmp(&b.0.potential.unwrap_or(0.0))));
        i = j;
    }
    // A family of equilibria along neutral directions (equal potential, the same numbers of
    // neutral and unstable directions) is shown once.
    let mut kept: Vec<(Equilibrium, Linear)> = Vec::new();
    let mut family = false;
    for (e, l) in list {
        let same = e.neutral_directions > 0
            && kept.iter().any(|(k, _)| {
                (k.neutral_directions, k.unstable_directions) == (e.neutral_directions, e.unstable_directions)
                    && matches!((k.potential, e.potential), (Some(a), Some(b)) if (a - b).abs() <= 1e-9 * setup.f_ref)
            });
        if same {
            family = true;
        } else {
            kept.push((e, l));
        }
    }
    if family {
        notes.push("equilibria with neutral directions and equal potential form families here (any pose along a neutral direction balances): each family is listed by its member nearest the drawn pose".into());
    }
    if !setup.conservative() {
        notes.push("a force turns with its body (a follower load): it has no potential, so the stiffness is not symmetric and its symmetric part is used; stability under such loads is a dynamic question this analysis does not settle".into());
    } else if let Some(a) = kept.iter().map(|(_, l)| l.asymmetry).reduce(f64::max) {
        if a > 1e-5 * setup.f_ref {
            notes.push(format!("the reduced stiffness is not symmetric (by {a:.3e} J): its symmetric part is used"));
        }
    }
    if fm.constraints.iter().any(|c| c.kind.is_driver()) {
        notes.push("drivers are held at their values at t = 0".into());
    }
    notes.dedup();
    let (mut eqs, lins): (Vec<Equilibrium>, Vec<Linear>) = kept.into_iter().unzip();
    for (k, e) in eqs.iter_mut().enumerate() {
        e.index = k;
    }
    let out = Equilibria {
        title: model.title.clone(),
        bodies: model.moving_bodies().map(|(_, b)| b.name.clone()).collect(),
        dof: d,
        length_scale: setup.lc,
        starts: starts.len(),
        converged,
        equilibria: eqs,
        notes,
    };
    Ok((out, lins))
}

/// The small oscillations of `model` about equilibrium `at` of [`equilibria`] (default:
/// the first stable one, i.e. the stable one nearest the drawn pose; without a stable
/// one, the nearest).
pub fn modes(model: &Model, at: Option<usize>) -> Result<Modes, StaticsError> {
    let (eqs, mut lins) = search(model)?;
    let count = eqs.equilibria.len();
    let mut notes = eqs.notes.clone();
    let k = match at {
        Some(k) if k >= count => {
            return Err(StaticsError::BadInput(format!("there is no equilibrium {k}: {count} found (indices 0 to {})", count - 1)));
        }
        Some(k) => k,
        None => match eqs.equilibria.iter().position(|e| e.stability == Stability::Stable) {
            Some(k) => k,
            None => {
                notes.push("no stable equilibrium was found: the modes are those about the nearest one".into());
                0
            }
        },
    };
    let lin = lins.swap_remove(k);
    let eq = eqs.equilibria[k].clone();
    let fm = frozen(model);
    let setup = Setup::new(&fm);
    let Some(md) = &lin.modes else {
        return Err(StaticsError::BadInput(
            "a free motion of this mechanism moves no mass (its reduced mass matrix is singular): give the bodies it moves a mass and an inertia".into(),
        ));
    };
    let has_dampers = fm.loads.iter().any(|l| matches!(l.kind, LoadKind::Damper { .. } | LoadKind::RotaryDamper { .. }));
    let c = has_dampers.then(|| setup.damping(&eq.q, &lin.basis));
    let g = fm.gravity.norm();
    let names: Vec<String> = fm.moving_bodies().map(|(_, b)| b.name.clone()).collect();
    let per_body = |dq: &[f64], s: f64| -> IndexMap<String, BodyMotion> {
        names.iter().enumerate().map(|(b, name)| (name.clone(), BodyMotion { dx: dq[3 * b] * s, dy: dq[3 * b + 1] * s, dphi: dq[3 * b + 2] * s })).collect()
    };
    let mut modes = Vec::new();
    let mut coupling: f64 = 0.0;
    for (i, (w2, x)) in md.iter().enumerate() {
        let dq = setup.unscale((&lin.basis * x).as_slice());
        // The normalising component: the largest rotation, or the largest translation.
        let rot = (0..dq.len()).filter(|k| k % 3 == 2).max_by(|a, b| dq[*a].abs().total_cmp(&dq[*b].abs()));
        let tr = (0..dq.len()).filter(|k| k % 3 != 2).max_by(|a, b| dq[*a].abs().total_cmp(&dq[*b].abs()));
        let big_tr = tr.map(|k| dq[k].abs()).unwrap_or(0.0);
        let pick = match rot {
            Some(r) if dq[r].abs() * setup.lc > 1e-6 * big_tr => Some(r),
            _ => tr,
        };
        let pivot = pick.map(|k| dq[k]).filter(|v| *v != 0.0 && v.is_finite()).unwrap_or(1.0);
        let sign = pivot.signum();
        let kind = if *w2 > lin.tol {
            ModeKind::Oscillation
        } else if *w2 < -lin.tol {
            ModeKind::Unstable
        } else {
            ModeKind::Neutral
        };
        let omega = (kind == ModeKind::Oscillation).then(|| w2.sqrt());
        let zeta = match (&c, omega) {
            (Some(c), Some(w)) => {
                for (j, (_, y)) in md.iter().enumerate() {
                    if j != i {
                        coupling = coupling.max((x.transpose() * c * y)[(0, 0)].abs() / (2.0 * w));
                    }
                }
                Some((x.transpose() * c * x)[(0, 0)] / (2.0 * w))
            }
            _ => None,
        };
        modes.push(Mode {
            omega_squared: *w2,
            kind,
            omega,
            frequency: omega.map(|w| w / TAU),
            period: omega.map(|w| TAU / w),
            growth_rate: (kind == ModeKind::Unstable).then(|| (-w2).sqrt()),
            equivalent_length: omega.filter(|_| g > 0.0).map(|w| g / (w * w)),
            damping_ratio: zeta,
            shape: per_body(&dq, 1.0 / pivot),
            mass_normalised: per_body(&dq, sign),
        });
    }
    if has_dampers {
        notes.push("dampers do not change the frequencies given (undamped); each oscillation carries its modal damping ratio".into());
        if coupling > 1e-6 {
            notes.push(format!(
                "the dampers couple the modes (off-diagonal modal damping up to {coupling:.3e} of 2ω): the damping ratios are the modal approximation"
            ));
        }
    }
    if lin.stability == Stability::Unstable {
        notes.push(format!("equilibrium {k} is unstable: {} mode(s) grow instead of oscillating", lin.unstable));
    }
    let to_rows = |m: &DMatrix<f64>| (0..m.nrows()).map(|i| m.row(i).iter().cloned().collect()).collect();
    let reduced = Reduced {
        basis: (0..lin.basis.ncols()).map(|j| setup.unscale(lin.basis.column(j).as_slice())).collect(),
        mass: to_rows(&lin.m),
        stiffness: to_rows(&lin.h),
        damping: c.as_ref().map(to_rows),
    };
    notes.dedup();
    Ok(Modes { title: eqs.title.clone(), bodies: eqs.bodies.clone(), dof: eqs.dof, at: k, equilibrium: eq, reduced, modes, notes })
}

/// The JSON Schema of [`Equilibria`] as serialized.
pub fn equilibria_schema() -> serde_json::Value {
    let s = schemars::generate::SchemaSettings::default().for_serialize().into_generator().into_root_schema_for::<Equilibria>();
    serde_json::to_value(&s).unwrap_or(serde_json::Value::Null)
}

/// The JSON Schema of [`Modes`] as serialized.
pub fn modes_schema() -> serde_json::Value {
    let s = schemars::generate::SchemaSettings::default().for_serialize().into_generator().into_root_schema_for::<Modes>();
    serde_json::to_value(&s).unwrap_or(serde_json::Value::Null)
}
