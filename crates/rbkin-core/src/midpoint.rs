//! Energy-conserving implicit midpoint steps (a discrete-gradient method).
//!
//! # Scheme
//! One step of length h from (q₀, v₀, t₀) to (q₁, v₁, t₁ = t₀ + h), with Δq = q₁ − q₀:
//!
//! ```text
//! Δq = h (v₀ + v₁) / 2                                   (trapezoidal positions)
//! M (v₁ − v₀) = h (Q̄ − Φ̄ᵀ λ)                             (midpoint momentum balance)
//! Φ(q₁, t₁) = 0                                          (joints closed at the end)
//! ```
//!
//! Eliminating v₁ = 2 Δq / h − v₀ leaves n + m equations in Δq and λ:
//!
//! ```text
//! r₁ = M (Δq − h v₀) − (h²/2) (Q̄ − Φ̄ᵀ λ) = 0,      r₂ = Φ(q₁, t₁) = 0.
//! ```
//!
//! Φ̄ is a *discrete gradient* of each constraint row: a row vector with
//! Φ̄ Δq + Φ̄ₜ h = Φ(q₁, t₁) − Φ(q₀, t₀) exactly, built (after Gonzalez) from the mean G of
//! the gradients at the two ends and a correction along a direction c of the six
//! coordinates z of the row's two bodies:
//!
//! ```text
//! G = ½ (∇Φ(q₀) + ∇Φ(q₁)),   Φ̄ₜ = ½ (Φₜ(q₀) + Φₜ(q₁))
//! Φ̄ = G + [(ΔΦ − G·Δz − Φ̄ₜ h) / (c·Δz)] cᵀ
//! ```
//!
//! (The gradient at q₀ is the last step's at its end, so a Newton iteration evaluates the
//! rows once, at q₁; the gradient at the midpoint q̄ would serve as well and cost a second
//! evaluation.)
//!
//! c is the mass metric applied to Δz, taken on the bodies' relative translation (with
//! their reduced mass) and on each one's rotation: c = [μ Δd, I_a Δφ_a | −μ Δd, I_b Δφ_b]
//! with Δd = Δr_a − Δr_b (with the ground, m Δr of the moving body). The correction is
//! third order in Δz and needs only Φ and Φq, so every constraint kind gets its discrete
//! gradient from its one `eval`. Pins, most of the rows a simulation has, use their own
//! discrete gradient in closed form instead (`Pin::discrete_gradient`: the arms at the mean
//! angle times σ = 2 sin(Δφ/2)/Δφ), which is exact without a correction and whose
//! derivative the Newton matrix takes exactly. Springs get theirs the same way from V and from Q at
//! the midpoint q̄ (Q̄ = −∇̄V); gravity is linear and exact. Non-conservative loads (forces, couples,
//! dampers) are evaluated at the midpoint (q̄, Δq/h, t̄).
//!
//! # Energy
//! M is constant in absolute coordinates, so ½ (v* + v₀)ᵀ M (v* − v₀) = T(v*) − T₀, and
//! with v* + v₀ = 2 Δq / h (v* the trapezoidal end velocity) the momentum balance gives
//! T(v*) − T₀ = Q̄·Δq − λᵀ Φ̄ Δq = −ΔV + U_nc + λᵀ Φ̄ₜ h, because Φ(q₀) = Φ(q₁) = 0, at
//! the exact solution. At the Newton iterate that is accepted the balance misses by
//! E_N = (2/h²) Δqᵀ r₁ − λᵀ (Φ(q₁) − Φ(q₀)), which is known exactly, so the end-velocity
//! step (below) takes it out of the kinetic energy together with its own defect. So
//! T + V − U is conserved to rounding at any step size, whatever the Newton tolerance,
//! and the error does not grow with the length of the run; the Newton iteration stops
//! when the joints and the momentum balance meet their tolerances, not later for the
//! energy. The motion itself is second order (errors in phase, not in energy). A joint
//! between two moving bodies puts equal and opposite forces on them (its ∇Φ and its
//! correction both do, and a pin's closed-form rows too), so without external forces
//! linear momentum is conserved exactly too; angular momentum only to third order a step
//! (the corrections, and a pin's arms σ ρ̄, differ from the lever arms that would conserve
//! it by O(Δφ²)).
//!
//! # Velocities
//! v* meets the velocity constraints only on average over the step, Φ̄ (v₀ + v*) = −2 Φ̄ₜ,
//! so each step would pass its defect on to the next with the sign flipped: on a chain
//! whipping at 1/240 s steps the joints' two sides would move apart at tens of m/s (in
//! velocity, not in position), holding up to a quarter of the energy, and the multipliers
//! would ring from step to step. So the end velocity v₁ is v* projected in the mass
//! metric onto Φq(q₁) v + Φₜ = 0 by an impulse through the joints, which meets the
//! velocity constraints exactly; the drivers' share of that impulse's work is booked to
//! them, and the defect's own energy (O(h⁴) a step) is given back by scaling the free
//! motion in the null space of Φq, away from the rigid motions whose momenta are
//! conserved. So energy, linear momentum and both constraint levels all hold; a step
//! whose free motion is too small to take the defect is split.
//! (`stepper::Midpoint::end_velocities` has the formulas.)
//!
//! # Solve
//! Newton's method on (Δq, λ) with the matrix `[M̃, (h²/2) J̄ᵀ; J₁, 0]`: J₁ = Φq(q₁) and
//! J̄ = Φ̄ at the iterate the matrix is built at, and M̃ = M plus the angle–angle part of
//! (h²/2) ∂(Φ̄ᵀλ)/∂Δq, the geometric stiffness of loaded joints, without which the
//! iteration diverges on a chain under high tension. For pins that part is exact and
//! diagonal (each angle column of their Φ̄ depends on its own body's Δφ only); for the
//! other kinds it is taken as (h²/4) Σ λᵣ ∂²Φᵣ/∂φ²(q₁) (`ConstraintKind::angle_curvatures`
//! where a kind has it in closed form, else by differencing Φq in the angles), leaving out
//! the derivative of the correction.
//! Its Schur complement J₁ M̃⁻¹ J̄ᵀ has the pattern of the explicit integrator's banded
//! J M⁻¹ Jᵀ and is factored in the same envelope, by LU without pivoting
//! ([`crate::linalg::Envelope::factor_lu`]: it is a small perturbation of a positive definite matrix), so
//! a step costs time linear in the number of bodies. The matrix is kept while the residual
//! falls at least a hundredfold per iteration and rebuilt at the current iterate when it
//! does not; a step that still does not converge is split in two halves.
//!
//! The predictor starts from the instantaneous dynamics at the step's start (q̈ and λ of
//! M q̈ + Φqᵀ λ = Q, Φq q̈ = γ, solved with the matrix the last step's end velocities were
//! projected with) and follows half of their trend since the last step's means
//! (`stepper::Midpoint::predict`).

#[cfg(feature = "midpoint")]
mod stepper;
#[cfg(not(feature = "midpoint"))]
pub(crate) use absent::Midpoint;
#[cfg(feature = "midpoint")]
pub(crate) use stepper::Midpoint;

/// Settings of the midpoint method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MidpointOptions {
    /// Longest step, s: an interval is covered by equal steps no longer than this.
    pub max_step: f64,
    /// Newton tolerance: on |Φ| (m or rad) and on the momentum residual in position
    /// units, |r₁ / M̃| (m or rad).
    pub tol: f64,
    /// Energy a step may leave unbalanced, per second of simulated time, relative to the
    /// mechanical energy scale (T + |V_g| + |V_e|), where the step can neither give its
    /// energy defect to free motion nor book it to a driver (a mechanism at rest without
    /// drivers); a step over it is split. Elsewhere the balance is exact.
    pub energy_tol: f64,
    /// Newton iterations before the matrix is rebuilt at the current iterate.
    pub iterations_per_matrix: usize,
}

impl Default for MidpointOptions {
    fn default() -> Self {
        MidpointOptions { max_step: 1.0 / 240.0, tol: 1e-12, energy_tol: 1e-10, iterations_per_matrix: 6 }
    }
}

/// Work the midpoint method has done (for benchmarks).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct MidpointCounts {
    /// Newton iterations (residual evaluations), all steps.
    pub iterations: u64,
    /// Newton matrices built and factored.
    pub factorizations: u64,
    /// Steps split in two because Newton did not converge.
    pub splits: u64,
}

/// What one step added to the energy and impulse ledger.
#[derive(Clone, Debug, Default)]
pub struct StepLedger {
    /// Work of each load over the step (0 for springs, whose work is −ΔV), J.
    pub load_work: Vec<f64>,
    /// [∫F_x, ∫F_y, ∫M_O] of each load over the step.
    pub load_impulse: Vec<[f64; 3]>,
    /// Work of each constraint (drivers), J.
    pub constraint_work: Vec<f64>,
    /// Largest |Φ| at the end of the step.
    pub violation: f64,
}

#[cfg(not(feature = "midpoint"))]
mod absent {
    //! A build without the `midpoint` feature (the browser bundles, which do not offer the
    //! method and should not carry its code): the workspace type has no values, so every
    //! use of it compiles to nothing, and asking for the method is an error.
    use super::{MidpointCounts, MidpointOptions, StepLedger};
    use crate::error::SolveError;
    use crate::model::Model;

    pub(crate) enum Midpoint {}

    impl Midpoint {
        pub fn new(_: &Model, _: &[[f64; 3]], _: MidpointOptions) -> Result<Self, SolveError> {
            Err(SolveError::Unsupported { what: "no `midpoint` feature in this build".into(), method: "the midpoint method".into() })
        }
        pub fn seed(&mut self, _: &[f64], _: &[f64]) {
            match *self {}
        }
        pub fn reset(&mut self) {
            match *self {}
        }
        pub fn has_masses(&self, _: &[[f64; 3]]) -> bool {
            match *self {}
        }
        pub fn rebuild(&mut self, _: &Model, _: &[[f64; 3]]) {
            match *self {}
        }
        pub fn opts(&self) -> MidpointOptions {
            match *self {}
        }
        pub fn counts(&self) -> MidpointCounts {
            match *self {}
        }
        pub fn step(&mut self, _: &Model, _: f64, _: f64, _: &mut [f64], _: &mut [f64]) -> Result<&StepLedger, SolveError> {
            match *self {}
        }
    }
}
