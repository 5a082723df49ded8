//! Errors. They carry data, never a panic: a bad scene or an unsolvable pose is an expected
//! outcome of user input.

use thiserror::Error;

/// One problem of a scene, located by its JSON path (`$.bodies[2].points.A`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Problem {
    /// JSON path of the offending value.
    pub path: String,
    /// What is wrong, in words.
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// A scene that cannot be loaded. Every problem found is listed, not only the first.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{}", format_problems(.problems))]
pub struct SceneError {
    /// All the problems found.
    pub problems: Vec<Problem>,
}

fn format_problems(p: &[Problem]) -> String {
    let mut s = format!("the scene has {} problem{}:", p.len(), if p.len() == 1 { "" } else { "s" });
    for q in p {
        s.push_str("\n  ");
        s.push_str(&q.to_string());
    }
    s
}

impl SceneError {
    /// A scene error with one problem.
    pub fn one(path: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError { problems: vec![Problem { path: path.into(), message: message.into() }] }
    }
}

/// A time for messages: plain seconds where that reads well, scientific otherwise.
pub fn secs(t: &f64) -> String {
    let a = t.abs();
    if *t == 0.0 || (1e-3..1e6).contains(&a) {
        let s = format!("{t:.9}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{t:.6e}")
    }
}

/// The message of [`SolveError::Singular`]: the stage, and what is and is not determined
/// there (each stage needs the ones before it, which succeeded).
fn singular_text(what: &str, t: f64, rank: usize, needed: usize) -> String {
    let (stage, detail) = match what.split_once(": ") {
        Some((s, d)) => (s, format!(" ({d})")),
        None => (what, String::new()),
    };
    let (system, consequence) = match stage {
        "velocity" => ("the constraint Jacobian", "the velocities are not determined here (the positions are)"),
        "acceleration" => ("the constraint Jacobian", "the accelerations are not determined here (the positions and velocities are)"),
        "kinetics" => (
            "the augmented system [M Φqᵀ; Φq 0]",
            "the forces do not determine the accelerations and reactions here (the positions and velocities of this instant are known)",
        ),
        s if s.starts_with("impact") => ("the impact's augmented system", "the impulses are not determined (the positions are)"),
        _ => ("the system", "no unique solution exists here"),
    };
    format!("{stage} stage: singular configuration at t = {} s: {system} has rank {rank} of the {needed} needed{detail}; {consequence}", secs(&t))
}

/// A configuration that the solvers cannot resolve.
#[derive(Clone, Debug, PartialEq, Error, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SolveError {
    /// Newton's method (and the damped least-squares fallback) did not bring Φ to zero.
    #[error("position stage: the mechanism cannot be assembled at t = {} s: the constraint residual stays at {residual:.3e} after {iterations} iterations (worst: {worst})", crate::error::secs(.t))]
    NoConvergence {
        /// Time.
        t: f64,
        /// Iterations spent.
        iterations: usize,
        /// Final ‖Φ‖∞.
        residual: f64,
        /// The constraint with the largest residual.
        worst: String,
    },
    /// Φq (or the augmented system) is singular where a unique answer is needed (a dead
    /// point, a toggle position, contradicting constraints).
    #[error("{}", singular_text(.what, *.t, *.rank, *.needed))]
    Singular {
        /// Time.
        t: f64,
        /// Numerical rank of the system.
        rank: usize,
        /// The rank a unique solution needs.
        needed: usize,
        /// The stage that hit it (`velocity`, `acceleration`, `kinetics`, `impact`, `drag`),
        /// optionally followed by `: ` and what was found.
        what: String,
    },
    /// A prescribed motion cannot be followed past an instant: the mechanism reaches a
    /// limit (dead-point) position there, or its links cannot reach.
    #[error("position stage: the drivers cannot move the mechanism past t = {} s on the way to t = {} s: it reaches a limit position there (or its links cannot reach); {cause}", crate::error::secs(.reached), crate::error::secs(.t))]
    LimitReached {
        /// Requested time.
        t: f64,
        /// Last time solved.
        reached: f64,
        /// The solver's own account.
        cause: String,
    },
    /// A sliding contact's friction acts along its slip (its power would be positive): a
    /// regime switch was missed.
    #[error("simulation step: at t = {} s the friction at contact {contact} acts along its slip ({slip:.3e} m/s) and would do positive work: the contact's sliding regime is inconsistent (a switch to rolling was missed); the run stops rather than book the energy it creates to friction", crate::error::secs(.t))]
    FrictionGain {
        /// Time.
        t: f64,
        /// The contact.
        contact: String,
        /// Slip speed, m/s.
        slip: f64,
    },
    /// An impact's complementarity problem has no solution.
    #[error("impact stage: at t = {} s: {what}", crate::error::secs(.t))]
    Impact {
        /// Time.
        t: f64,
        /// What was found.
        what: String,
    },
    /// A constraint's equations are not differentiable at this pose.
    #[error("position stage: the equations of constraint {constraint} are degenerate at t = {} s (coincident circle centres)", crate::error::secs(.t))]
    Degenerate {
        /// Time.
        t: f64,
        /// Name of the constraint.
        constraint: String,
    },
    /// The mechanism still has free coordinates where a prescribed motion is needed.
    #[error("the mechanism has {dof} degree(s) of freedom left after its drivers; add drivers (or masses, to simulate) to determine its motion")]
    Underdriven {
        /// Remaining degrees of freedom.
        dof: usize,
    },
    /// The prescribed motion is too long to follow step by step from t = 0.
    #[error("the drivers move the mechanism too far by t = {} s (body angles change by about {turn:.3e} rad, more than {limit:.0e} rad); ask for an earlier time", crate::error::secs(.t))]
    TooFar {
        /// Requested time.
        t: f64,
        /// Estimated turn, rad.
        turn: f64,
        /// The largest turn followed, rad.
        limit: f64,
    },
    /// The equations of motion are too stiff for the explicit integrator.
    #[error("simulation step: the motion is too stiff to integrate at t = {} s: the step size fell below {h_min:.1e} s, held there by {held_by} (a very stiff spring, forces that vary very fast, or a mechanism ill-conditioned by sizes or masses many orders of magnitude apart)", crate::error::secs(.t))]
    Stiff {
        /// Time.
        t: f64,
        /// The smallest step allowed, s.
        h_min: f64,
        /// The coordinate whose error estimate kept the step down ("the angle of bar").
        held_by: String,
    },
    /// A simulation needed more substeps than its work budget allows.
    #[error("simulation step: by t = {} s the motion has needed {substeps} substeps, more than the budget of {per_second:.0} per simulated second allows (the step is {step:.1e} s, {:.0} % of the substeps rejected, the error held by {held_by}): the motion is stiff (a very stiff spring, a very light body joined to heavy ones) or ill-conditioned (sizes or masses many orders of magnitude apart); if it truly is that fast, raise the scene's simulation.max_substeps_per_second", crate::error::secs(.t), 100.0 * .rejected)]
    TooMuchWork {
        /// Time reached.
        t: f64,
        /// Substeps taken by then.
        substeps: u64,
        /// The budget, substeps per simulated second.
        per_second: f64,
        /// The step size at the end, s.
        step: f64,
        /// Fraction of the substeps the error control rejected.
        rejected: f64,
        /// The coordinate whose error estimate kept the step down.
        held_by: String,
    },
    /// The numbers grew beyond floating point (forces or rates too large for the mechanism).
    #[error("{what}: the solution at t = {} s is not finite: the forces or prescribed rates are too large for this mechanism", crate::error::secs(.t))]
    NotFinite {
        /// Time.
        t: f64,
        /// Which solve.
        what: String,
    },
    /// The chosen integrator cannot run this scene.
    #[error("{method} cannot simulate this scene: it has {what}; use the default Dormand–Prince method")]
    Unsupported {
        /// What the scene has.
        what: String,
        /// The integrator.
        method: String,
    },
    /// An event name the scene does not have.
    #[error("unknown event `{name}` ({known})")]
    UnknownEvent {
        /// The name asked for.
        name: String,
        /// The names it has, in words.
        known: String,
    },
    /// A report path that does not name a number.
    #[error(transparent)]
    Path(#[from] crate::path::PathError),
    /// A query named something the model does not have.
    #[error("unknown {what} `{name}`")]
    Unknown {
        /// Kind of thing.
        what: String,
        /// Its name.
        name: String,
    },
}

impl SolveError {
    /// True when the error is the question's fault (a name or path the scene does not have),
    /// not the mechanism's: the command line's exit code 2 rather than 3.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, SolveError::Unknown { .. } | SolveError::UnknownEvent { .. } | SolveError::Path(_))
    }
}
