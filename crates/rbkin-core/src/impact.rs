//! Impacts as mechanics texts define them: an impulsive complementarity problem over the
//! contacts that take part, with Poisson's restitution and Coulomb friction.
//!
//! # The impulse equations
//! Positions do not change during an impact; the velocities jump from v⁻ to v⁺. Every
//! joint row r that holds keeps its velocity constraint, gᵣ·v⁺ = −Φₜ,ᵣ, and takes an
//! impulse Λᵣ (the body gets −gᵣ Λᵣ, as the kinetics' multipliers). Each contact i (the
//! striking point of an impact event, and every closed one-sided contact) has a point x on
//! body A touching body B with unit normal n (out of B into A) and a unit tangent u (the
//! contact line's direction). Its normal and sliding velocities are cₙ·v and cₜ·v with
//!
//! ```text
//! cₙ = [n, (x − r_A) × n | −n, −(x − r_B) × n],   cₜ the same with u,
//! ```
//!
//! and it takes a normal impulse P (pushing A along +n) and a tangential one F along u:
//!
//! ```text
//! M v⁺ + Σᵣ gᵣ Λᵣ − Σᵢ (cₙᵢ Pᵢ + cₜᵢ Fᵢ) = M v⁻ + Σᵢ cₙᵢ P̂ᵢ
//! ```
//!
//! (P̂ a prescribed normal impulse, used by the restitution phase). Each contact is in one
//! of four states, each adding two equations:
//! - open: P = 0, F = 0 — valid if cₙ·v⁺ ≥ 0 (it does not approach);
//! - sticking: cₙ·v⁺ = 0, cₜ·v⁺ = 0 — valid if P ≥ 0 and |F| ≤ μs (P + P̂);
//! - sliding with slip sense σ: cₙ·v⁺ = 0, F = −σ μk (P + P̂) — valid if P ≥ 0 and
//!   σ cₜ·v⁺ ≥ 0 (the slip after the impulse has the sense assumed).
//!
//! A frictionless contact (μ = 0) has one closed state, a perfectly rough one (μ = ∞) no
//! sliding state but a gripping one instead — P = 0, cₜ·v⁺ = 0, valid if cₙ·v⁺ ≥ 0: held
//! tangentially while it separates, the limit of sliding as μ → ∞ with μ P finite. A
//! contact whose normal impulse is prescribed (P̂ > 0) keeps P = 0 and chooses only
//! between sticking and sliding. Every combination of states is tried (Coulomb's law with
//! the friction bound at the velocity after the impulse, the discrete form of maximal
//! dissipation); where several satisfy their inequalities — rough contacts can jam: a
//! cylinder rolling into a step could stop dead against a rough floor and edge as well as
//! pivot on the edge — the impulse is the one that changes the motion least, the least
//! ½ |v⁺ − v⁻|²_M (Gauss's principle; for frictionless contacts the solution is unique,
//! Moreau's impact law). At most [`MAX_CONTACTS`] contacts take part.
//!
//! # Restitution (Poisson)
//! Phase 1 (compression) solves the problem above with P̂ = 0: every contact that closes
//! ends with no approach, and T can only fall (Σ P cₙ·v⁺ = 0 and F cₜ·v⁺ ≤ 0, so
//! T⁺ − T⁻ = Σ (P cₙ + F cₜ)·v⁺ − ½ |v⁺ − v⁻|²_M ≤ 0 without drivers). Phase 2
//! (restitution) gives each contact that was compressed the normal impulse eᵢ Pᵢ of
//! phase 1 (Poisson's hypothesis: the restitution impulse is e times the compression
//! impulse) and solves the friction, and any further closure of the other contacts, again.
//! Without friction this takes T to T⁻ − (1 − e²) ½ Pᵀ W P ≤ T⁻ (W the contacts' inverse
//! mass seen through the joints). Friction during restitution can, for eccentric impacts
//! whose slip reverses, make Poisson's impulse gain energy (the paradox Kane and Stronge
//! discuss); where that happens in a mechanism without drivers, the restitution phase is
//! taken without friction, and, if that still gains, not at all, and the outcome says so.
//! Newton's kinematic law (cₙ·v⁺ = −e cₙ·v⁻) is the same for a single frictionless
//! contact; Poisson's is the one that keeps the energy bound with several contacts.
use crate::constraint::Row;
use crate::error::SolveError;
use crate::math::{cross, Vec2};
use crate::model::{BodyId, Frame};
use nalgebra::{DMatrix, DVector};

/// Most contacts one impact may involve (the states are enumerated: 4ⁿ at worst).
pub const MAX_CONTACTS: usize = 6;

/// Friction at a contact during an impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImpactFriction {
    /// No friction.
    None,
    /// Coulomb friction: static and kinetic coefficients.
    Coulomb { mu_static: f64, mu_kinetic: f64 },
    /// Perfectly rough: the contact cannot slip while it is closed.
    Rough,
}

/// One contact taking part in an impact.
#[derive(Clone, Debug)]
pub struct Contact {
    /// The body whose point strikes (A) and the struck body (B; may be the ground).
    pub body: BodyId,
    pub surface: BodyId,
    /// Contact point, world.
    pub x: Vec2,
    /// Unit normal out of B into A, and the tangent along which slip is measured.
    pub n: Vec2,
    pub u: Vec2,
    /// Coefficient of restitution.
    pub e: f64,
    pub friction: ImpactFriction,
}

/// What a contact did in the impact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactState {
    Open,
    Stick,
    Slide,
}

/// The impact's result.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Velocities after.
    pub qd: Vec<f64>,
    /// Impulse multiplier of each joint row (both phases).
    pub lambda: Vec<f64>,
    /// Normal and tangential impulse of each contact (both phases), N·s.
    pub normal: Vec<f64>,
    pub tangential: Vec<f64>,
    /// Each contact's state at the end (the restitution phase's, where it ran).
    pub states: Vec<ContactState>,
    /// How restitution was applied: `poisson`, `poisson without friction` or `none`.
    pub restitution: &'static str,
    /// The generalized impulse on each coordinate, −Σ gᵣ Λᵣ + Σ (cₙ P + cₜ F), summed from
    /// the impulses (not from the velocity change).
    pub generalized: Vec<f64>,
}

/// A state guess for one contact: whether its normal is held (cₙ·v⁺ = 0, with a
/// complementary impulse P ≥ 0) or released (P = 0, it must not approach), and its
/// tangential law.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Guess {
    held: bool,
    tangent: Tangent,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Tangent {
    /// F = 0.
    Free,
    /// cₜ·v⁺ = 0.
    Stick,
    /// F = −σ μk (P + P̂), slip sense σ (0 for a frictionless contact).
    Slide(f64),
}

/// The generalized direction of a unit impulse along `d` at world point `x`, acting on A
/// and reacting on B (cₙ or cₜ of the module docs), as a dense vector.
fn direction_vector(nq: usize, f: &[Frame], c: &Contact, d: Vec2) -> Vec<f64> {
    let mut g = vec![0.0; nq];
    for (bd, sign) in [(c.body, 1.0), (c.surface, -1.0)] {
        if let Some(col) = bd.col() {
            let rho = c.x - f[bd.0].r;
            g[col] += sign * d.x;
            g[col + 1] += sign * d.y;
            g[col + 2] += sign * cross(rho, d);
        }
    }
    g
}

struct Problem<'a> {
    mass: &'a [[f64; 3]],
    rows: &'a [Row],
    on: &'a [bool],
    cn: Vec<Vec<f64>>,
    ct: Vec<Vec<f64>>,
    contacts: &'a [Contact],
    nq: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Problem<'_> {
    /// Solves the linear system of one state guess from velocities `v0` with prescribed
    /// normal impulses `fixed`. Returns (v⁺, Λ, P, F), or None if singular.
    #[allow(clippy::type_complexity)]
    fn solve(&self, v0: &[f64], fixed: &[f64], guess: &[Guess]) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
        let (nq, m, k) = (self.nq, self.rows.len(), self.contacts.len());
        let size = nq + m + 2 * k;
        let mut a = DMatrix::zeros(size, size);
        let mut b = DVector::zeros(size);
        for (body, mm) in self.mass.iter().enumerate() {
            for d in 0..3 {
                a[(3 * body + d, 3 * body + d)] = mm[d];
                b[3 * body + d] = mm[d] * v0[3 * body + d];
            }
        }
        for (r, row) in self.rows.iter().enumerate() {
            if !self.on[r] {
                a[(nq + r, nq + r)] = 1.0;
                continue;
            }
            for (bd, g) in [(row.a, row.ja), (row.b, row.jb)] {
                if let Some(c) = bd.col() {
                    for d in 0..3 {
                        a[(nq + r, c + d)] += g[d];
                        a[(c + d, nq + r)] += g[d];
                    }
                }
            }
            b[nq + r] = -row.phi_t;
        }
        for i in 0..k {
            let (pn, pt) = (nq + m + 2 * i, nq + m + 2 * i + 1);
            for j in 0..nq {
                a[(j, pn)] = -self.cn[i][j];
                a[(j, pt)] = -self.ct[i][j];
                b[j] += self.cn[i][j] * fixed[i];
            }
            if guess[i].held {
                for j in 0..nq {
                    a[(pn, j)] = self.cn[i][j];
                }
            } else {
                a[(pn, pn)] = 1.0;
            }
            match guess[i].tangent {
                Tangent::Free => a[(pt, pt)] = 1.0,
                Tangent::Stick => {
                    for j in 0..nq {
                        a[(pt, j)] = self.ct[i][j];
                    }
                }
                Tangent::Slide(sigma) => {
                    // F + σ μk (P + P̂) = 0.
                    let mu = kinetic(self.contacts[i].friction);
                    a[(pt, pt)] = 1.0;
                    a[(pt, pn)] = sigma * mu;
                    b[pt] = -sigma * mu * fixed[i];
                }
            }
        }
        let scale = a.amax().max(1e-300);
        let lu = a.clone().lu();
        let u = lu.u();
        let dmin = (0..size).map(|d| u[(d, d)].abs()).fold(f64::INFINITY, f64::min);
        let x = if dmin > 1e-12 * scale { lu.solve(&b) } else { None };
        let x = x.or_else(|| crate::dynamics::solve_redundant(&a, &b, nq).ok().map(|r| r.x))?;
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let v = x.rows(0, nq).iter().copied().collect();
        let lam = x.rows(nq, m).iter().copied().collect();
        let p = (0..k).map(|i| x[nq + m + 2 * i]).collect();
        let fr = (0..k).map(|i| x[nq + m + 2 * i + 1]).collect();
        Some((v, lam, p, fr))
    }

    /// The states a contact may take, in order of preference. Without a prescribed
    /// impulse a released contact takes no friction either (open), except a perfectly
    /// rough one, which may grip; with one (the restitution phase) friction acts whether
    /// or not the normal takes more.
    fn options(&self, i: usize, fixed: f64) -> Vec<Guess> {
        let tangents: Vec<Tangent> = match self.contacts[i].friction {
            ImpactFriction::None => vec![Tangent::Slide(0.0)],
            ImpactFriction::Rough => vec![Tangent::Stick],
            ImpactFriction::Coulomb { .. } => vec![Tangent::Stick, Tangent::Slide(1.0), Tangent::Slide(-1.0)],
        };
        let mut out: Vec<Guess> = tangents.iter().map(|t| Guess { held: true, tangent: *t }).collect();
        if fixed > 0.0 {
            out.extend(tangents.iter().map(|t| Guess { held: false, tangent: *t }));
        } else {
            if self.contacts[i].friction == ImpactFriction::Rough {
                out.push(Guess { held: false, tangent: Tangent::Stick });
            }
            out.push(Guess { held: false, tangent: Tangent::Free });
        }
        out
    }

    /// Phase solve: the first state, by fewest open then fewest sliding contacts, whose
    /// inequalities hold.
    #[allow(clippy::type_complexity)]
    fn phase(&self, v0: &[f64], fixed: &[f64], tol_v: f64, tol_p: f64) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<ContactState>)> {
        let k = self.contacts.len();
        let options: Vec<Vec<Guess>> = (0..k).map(|i| self.options(i, fixed[i])).collect();
        let mut combos: Vec<Vec<Guess>> = vec![Vec::new()];
        for opts in &options {
            combos = combos.into_iter().flat_map(|c| opts.iter().map(move |g| [c.clone(), vec![*g]].concat())).collect();
        }
        let rank = |c: &Vec<Guess>| {
            let open = c.iter().filter(|g| !g.held).count();
            let slide = c.iter().filter(|g| matches!(g.tangent, Tangent::Slide(s) if s != 0.0)).count();
            (open, slide)
        };
        combos.sort_by_key(rank);
        #[allow(clippy::type_complexity)]
        let mut best: Option<(f64, (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<ContactState>))> = None;
        for guess in combos {
            let Some((v, lam, p, fr)) = self.solve(v0, fixed, &guess) else { continue };
            let ok = (0..k).all(|i| {
                let (vn, vt) = (dot(&self.cn[i], &v), dot(&self.ct[i], &v));
                let total = p[i] + fixed[i];
                let normal_ok = if guess[i].held { p[i] >= -tol_p } else { vn >= -tol_v };
                let tangent_ok = match guess[i].tangent {
                    Tangent::Free => true,
                    Tangent::Stick => {
                        let mu = stat(self.contacts[i].friction);
                        mu.is_infinite() || fr[i].abs() <= mu * total.max(0.0) + tol_p
                    }
                    Tangent::Slide(s) => s * vt >= -tol_v,
                };
                normal_ok && tangent_ok
            });
            // Among the admissible impulses the one that changes the motion least (Gauss's
            // principle: the least ½ |v⁺ − v⁻|²_M); of equals, the first in order.
            let change: f64 = (0..self.nq).map(|j| 0.5 * self.mass[j / 3][j % 3] * (v[j] - v0[j]).powi(2)).sum();
            if ok && best.as_ref().is_none_or(|b: &(f64, _)| change < b.0 - 1e-12 * (1.0 + b.0)) {
                // A released contact that separates is open, whatever friction acted
                // while it was pushed (the restitution phase).
                let states = (0..k)
                    .map(|i| match (guess[i].held, guess[i].tangent) {
                        (false, Tangent::Free) => ContactState::Open,
                        (false, _) if dot(&self.cn[i], &v) > tol_v => ContactState::Open,
                        (_, Tangent::Stick) => ContactState::Stick,
                        _ => ContactState::Slide,
                    })
                    .collect();
                best = Some((change, (v, lam, p, fr, states)));
            }
        }
        best.map(|b| b.1)
    }
}

fn kinetic(f: ImpactFriction) -> f64 {
    match f {
        ImpactFriction::None => 0.0,
        ImpactFriction::Coulomb { mu_kinetic, .. } => mu_kinetic,
        ImpactFriction::Rough => f64::INFINITY,
    }
}

fn stat(f: ImpactFriction) -> f64 {
    match f {
        ImpactFriction::None => 0.0,
        ImpactFriction::Coulomb { mu_static, .. } => mu_static,
        ImpactFriction::Rough => f64::INFINITY,
    }
}

fn kinetic_energy(mass: &[[f64; 3]], v: &[f64]) -> f64 {
    crate::dynamics::kinetic_energy(mass, v)
}

/// Solves an impact at time `t` (for messages): velocities `qd`, the joint rows at this
/// pose (`on[r]` false for rows that take no impulse: open contacts, sliding no-slip rows,
/// and the rows of the contacts listed in `contacts`), body frames `f`.
pub fn solve(mass: &[[f64; 3]], qd: &[f64], rows: &[Row], on: &[bool], f: &[Frame], contacts: &[Contact], t: f64) -> Result<Outcome, SolveError> {
    if contacts.len() > MAX_CONTACTS {
        return Err(SolveError::Impact { t, what: format!("{} contacts take part, more than the {MAX_CONTACTS} the impact solve enumerates", contacts.len()) });
    }
    let nq = qd.len();
    let cn: Vec<Vec<f64>> = contacts.iter().map(|c| direction_vector(nq, f, c, c.n)).collect();
    let ct: Vec<Vec<f64>> = contacts.iter().map(|c| direction_vector(nq, f, c, c.u)).collect();
    let vscale = 1.0 + cn.iter().chain(&ct).map(|c| dot(c, qd).abs()).fold(0.0, f64::max) + qd.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let pscale = 1.0 + mass.iter().flatten().fold(0.0f64, |a, m| a.max(*m)) * vscale;
    let (tol_v, tol_p) = (1e-9 * vscale, 1e-9 * pscale);
    let k = contacts.len();
    let drivers = rows.iter().zip(on).any(|(r, o)| *o && r.phi_t != 0.0);
    let solve_phases = |friction_in_restitution: bool, restitution: bool| -> Option<Outcome> {
        let problem = Problem { mass, rows, on, cn: cn.clone(), ct: ct.clone(), contacts, nq };
        let (v1, lam1, p1, f1, states1) = problem.phase(qd, &vec![0.0; k], tol_v, tol_p)?;
        let fixed: Vec<f64> = (0..k).map(|i| if restitution && p1[i] > tol_p { contacts[i].e * p1[i] } else { 0.0 }).collect();
        if fixed.iter().all(|x| *x == 0.0) {
            return Some(Outcome {
                qd: v1,
                lambda: lam1,
                normal: p1,
                tangential: f1,
                states: states1,
                restitution: if restitution { "poisson" } else { "none" },
                generalized: Vec::new(),
            });
        }
        let second: Vec<Contact>;
        let problem2 = if friction_in_restitution {
            problem
        } else {
            second =
                contacts.iter().zip(&fixed).map(|(c, p)| if *p > 0.0 { Contact { friction: ImpactFriction::None, ..c.clone() } } else { c.clone() }).collect();
            Problem { mass, rows, on, cn: cn.clone(), ct: ct.clone(), contacts: &second, nq }
        };
        let (v2, lam2, p2, f2, states2) = problem2.phase(&v1, &fixed, tol_v, tol_p)?;
        Some(Outcome {
            qd: v2,
            lambda: lam1.iter().zip(&lam2).map(|(a, b)| a + b).collect(),
            normal: (0..k).map(|i| p1[i] + fixed[i] + p2[i]).collect(),
            tangential: (0..k).map(|i| f1[i] + f2[i]).collect(),
            states: states2,
            restitution: if friction_in_restitution { "poisson" } else { "poisson without friction" },
            generalized: Vec::new(),
        })
    };
    let t0 = kinetic_energy(mass, qd);
    let gains = |o: &Outcome| !drivers && kinetic_energy(mass, &o.qd) > t0 + 1e-12 * (1.0 + t0);
    let mut outcome = solve_phases(true, true);
    if outcome.as_ref().is_some_and(gains) {
        outcome = solve_phases(false, true);
        if outcome.as_ref().is_some_and(gains) {
            outcome = solve_phases(false, false);
        }
    }
    let mut outcome = outcome.ok_or_else(|| SolveError::Impact {
        t,
        what: "no combination of open, sticking and sliding contacts satisfies the impulse equations (the joints leave a contact no freedom, or a body is massless)".into(),
    })?;
    let mut gen = vec![0.0; nq];
    for (r, row) in rows.iter().enumerate() {
        for (bd, g) in [(row.a, row.ja), (row.b, row.jb)] {
            if let Some(c) = bd.col() {
                for d in 0..3 {
                    gen[c + d] -= g[d] * outcome.lambda[r];
                }
            }
        }
    }
    for i in 0..k {
        for j in 0..nq {
            gen[j] += cn[i][j] * outcome.normal[i] + ct[i][j] * outcome.tangential[i];
        }
    }
    outcome.generalized = gen;
    Ok(outcome)
}
