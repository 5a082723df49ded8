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
//! contact whose normal impulse is prescribed (P̂ > 0) takes more (P > 0) only where it
//! would still approach, and its friction (sticking or sliding, bound μ (P + P̂)) acts
//! whether or not it does. Coulomb's law is applied with the friction bound at the
//! velocity after the impulse (the discrete form of maximal dissipation).
//!
//! # Solve
//! The joints are solved once per phase for the contacts' response (v = v_f + R p, the
//! contact velocities w = w_f + D p, D the Delassus matrix), so each state guess is a
//! 2n × 2n system. The states are found by an active-set search that starts with every
//! contact released and holds a contact only when the motion drives into it (so the
//! fewest contacts act: a cylinder rolling into a rough step pivots on the edge and
//! leaves the floor, where holding the rough floor too would also be consistent and stop
//! it dead); contacts that are redundant together (several on one body) can keep it from
//! settling (it stops as soon as a guess repeats, since each guess fixes the next), and
//! then projected Gauss–Seidel on D from zero finds the impulses, whose
//! states are solved exactly. Up to four contacts, a problem neither resolves has every
//! combination tried, keeping the admissible one that changes the motion least, the least
//! ½ |v⁺ − v⁻|²_M (Gauss's principle; for frictionless contacts the velocities are unique,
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

/// Most contacts one impact may involve.
pub const MAX_CONTACTS: usize = 8;

/// Up to this many contacts, an impact that neither the active set nor Gauss–Seidel
/// resolves has every combination of states tried (4ⁿ solves).
const ENUMERATE_UP_TO: usize = 4;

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
    /// Off only for the test oracle: the active set then runs all its iterations even
    /// once its guesses repeat, and the singular systems' SVD sorts its singular values.
    fast: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The joint system solved once per phase: for contact impulses p = (P₁, F₁, P₂, F₂, …)
/// the velocities are v = v_f + R p, the joint multipliers Λ = Λ_f + L p, and the contacts'
/// normal and sliding velocities w = w_f + D p (D = C R, the contacts' inverse mass seen
/// through the joints, the Delassus matrix).
struct Reduced {
    v: Vec<f64>,
    lam: Vec<f64>,
    r: Vec<Vec<f64>>,
    l: Vec<Vec<f64>>,
    d: DMatrix<f64>,
    w: Vec<f64>,
}

/// One phase's solution: velocities, joint multipliers, each contact's normal (beyond
/// the prescribed) and tangential impulse, and its state.
type PhaseSolution = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<ContactState>);

impl Problem<'_> {
    /// The direction of contact impulse j (cₙ of contact j/2 for even j, cₜ for odd).
    fn c(&self, j: usize) -> &[f64] {
        if j.is_multiple_of(2) {
            &self.cn[j / 2]
        } else {
            &self.ct[j / 2]
        }
    }

    /// Factors [M Gᵀ; G 0] (rows that are off take no impulse) and solves it for the
    /// velocities from `v0` with the prescribed normal impulses `fixed`, and for a unit
    /// impulse along each contact direction. None if the joints leave it singular in a way
    /// the minimum-norm solve of redundant rows cannot resolve (a massless body).
    fn reduce(&self, v0: &[f64], fixed: &[f64]) -> Option<Reduced> {
        let (nq, m, k) = (self.nq, self.rows.len(), self.contacts.len());
        let size = nq + m;
        let mut a = DMatrix::zeros(size, size);
        let mut b0 = DVector::zeros(size);
        for (body, mm) in self.mass.iter().enumerate() {
            for d in 0..3 {
                a[(3 * body + d, 3 * body + d)] = mm[d];
                b0[3 * body + d] = mm[d] * v0[3 * body + d];
            }
        }
        for (r, row) in self.rows.iter().enumerate() {
            if !self.on[r] {
                a[(nq + r, nq + r)] = 1.0;
                continue;
            }
            crate::linalg::put_row(&mut a, nq + r, row);
            b0[nq + r] = -row.phi_t;
        }
        for (i, p) in fixed.iter().enumerate() {
            for j in 0..nq {
                b0[j] += self.cn[i][j] * p;
            }
        }
        let mut rhs = vec![b0];
        for j in 0..2 * k {
            let mut b = DVector::zeros(size);
            for (x, c) in b.iter_mut().zip(self.c(j)) {
                *x = *c;
            }
            rhs.push(b);
        }
        let scale = a.amax().max(1e-300);
        let lu = a.clone().lu();
        let u = lu.u();
        let regular = (0..size).map(|d| u[(d, d)].abs()).fold(f64::INFINITY, f64::min) > 1e-12 * scale;
        let mut sols = Vec::with_capacity(rhs.len());
        for b in &rhs {
            let x = if regular { lu.solve(b) } else { crate::dynamics::solve_redundant(&a, b, nq).ok().map(|r| r.x) }?;
            if !x.iter().all(|v| v.is_finite()) {
                return None;
            }
            sols.push(x);
        }
        let v: Vec<f64> = sols[0].rows(0, nq).iter().copied().collect();
        let lam = sols[0].rows(nq, m).iter().copied().collect();
        let r: Vec<Vec<f64>> = sols[1..].iter().map(|x| x.rows(0, nq).iter().copied().collect()).collect();
        let l = sols[1..].iter().map(|x| x.rows(nq, m).iter().copied().collect()).collect();
        let d = DMatrix::from_fn(2 * k, 2 * k, |i, j| dot(self.c(i), &r[j]));
        let w = (0..2 * k).map(|i| dot(self.c(i), &v)).collect();
        Some(Reduced { v, lam, r, l, d, w })
    }

    /// The contact impulses p of one state guess, or None if its equations are singular
    /// and inconsistent.
    fn impulses(&self, red: &Reduced, fixed: &[f64], guess: &[Guess]) -> Option<Vec<f64>> {
        let n = 2 * self.contacts.len();
        if n == 0 {
            // No contact (the plastic closure of joints alone): nothing to solve.
            return Some(Vec::new());
        }
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        for (i, g) in guess.iter().enumerate() {
            let (pn, pt) = (2 * i, 2 * i + 1);
            if g.held {
                a.row_mut(pn).copy_from(&red.d.row(pn));
                b[pn] = -red.w[pn];
            } else {
                a[(pn, pn)] = 1.0;
            }
            match g.tangent {
                Tangent::Free => a[(pt, pt)] = 1.0,
                Tangent::Stick => {
                    a.row_mut(pt).copy_from(&red.d.row(pt));
                    b[pt] = -red.w[pt];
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
        let regular = (0..n).map(|d| u[(d, d)].abs()).fold(f64::INFINITY, f64::min) > 1e-12 * scale;
        let p = match lu.solve(&b).filter(|_| regular) {
            Some(p) if p.iter().all(|x| x.is_finite()) => p,
            // Singular: contacts that are redundant together (two on one line of a body
            // held by a joint); their impulses are then the minimum-norm ones, if
            // consistent.
            _ => {
                // The order of the singular values does not change the solution; sorting
                // them is left to the oracle.
                let svd = if self.fast { a.clone().svd_unordered(true, true) } else { a.clone().svd(true, true) };
                let p = svd.solve(&b, 1e-12 * scale).ok()?;
                let residual = (&a * &p - &b).amax();
                if residual > 1e-9 * (1.0 + b.amax()) {
                    return None;
                }
                p
            }
        };
        Some(p.iter().copied().collect())
    }

    /// The states a contact may take, in order of preference. Without a prescribed
    /// impulse a released contact takes no friction either (open), except a perfectly
    /// rough one, which may grip; with one (the restitution phase) friction acts whether
    /// or not the normal takes more.
    fn options(&self, i: usize, fixed: f64) -> Vec<Guess> {
        let tangents = self.tangents(i);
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

    fn tangents(&self, i: usize) -> Vec<Tangent> {
        match self.contacts[i].friction {
            ImpactFriction::None => vec![Tangent::Slide(0.0)],
            ImpactFriction::Rough => vec![Tangent::Stick],
            ImpactFriction::Coulomb { .. } => vec![Tangent::Stick, Tangent::Slide(1.0), Tangent::Slide(-1.0)],
        }
    }

    /// Which of a guess's inequalities fail, per contact: the normal's, the tangent's.
    fn violations(&self, red: &Reduced, fixed: &[f64], guess: &[Guess], p: &[f64], tol_v: f64, tol_p: f64) -> Vec<(bool, bool)> {
        let w: Vec<f64> = (0..p.len()).map(|i| red.w[i] + (0..p.len()).map(|j| red.d[(i, j)] * p[j]).sum::<f64>()).collect();
        guess
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let (pn, fr, vn, vt) = (p[2 * i], p[2 * i + 1], w[2 * i], w[2 * i + 1]);
                let total = pn + fixed[i];
                let normal_bad = if g.held { pn < -tol_p } else { vn < -tol_v };
                let tangent_bad = match g.tangent {
                    Tangent::Free => false,
                    Tangent::Stick => {
                        let mu = stat(self.contacts[i].friction);
                        !(mu.is_infinite() || fr.abs() <= mu * total.max(0.0) + tol_p)
                    }
                    Tangent::Slide(s) => s * vt < -tol_v,
                };
                (normal_bad, tangent_bad)
            })
            .collect()
    }

    /// The solution of an admissible guess.
    fn solution(&self, red: &Reduced, guess: &[Guess], p: &[f64], tol_v: f64) -> PhaseSolution {
        let mut v = red.v.clone();
        let mut lam = red.lam.clone();
        for (j, pj) in p.iter().enumerate() {
            v.iter_mut().zip(&red.r[j]).for_each(|(x, r)| *x += r * pj);
            lam.iter_mut().zip(&red.l[j]).for_each(|(x, l)| *x += l * pj);
        }
        // A released contact that separates is open, whatever friction acted while it was
        // pushed (the restitution phase).
        let states = (0..guess.len())
            .map(|i| match (guess[i].held, guess[i].tangent) {
                (false, Tangent::Free) => ContactState::Open,
                (false, _) if dot(&self.cn[i], &v) > tol_v => ContactState::Open,
                (_, Tangent::Stick) => ContactState::Stick,
                _ => ContactState::Slide,
            })
            .collect();
        let pn = (0..guess.len()).map(|i| p[2 * i]).collect();
        let ft = (0..guess.len()).map(|i| p[2 * i + 1]).collect();
        (v, lam, pn, ft, states)
    }

    /// One phase: an active-set search from every contact released (a contact is held
    /// only when the motion drives into it, released when it would pull, sticks until its
    /// friction bound is reached and slides until its slip would reverse); if that does
    /// not settle, every combination of states, taking the admissible one that changes the
    /// motion least.
    fn phase(&self, v0: &[f64], fixed: &[f64], tol_v: f64, tol_p: f64) -> Option<PhaseSolution> {
        let k = self.contacts.len();
        let red = self.reduce(v0, fixed)?;
        let mut guess: Vec<Guess> = (0..k).map(|i| Guess { held: false, tangent: if fixed[i] > 0.0 { self.tangents(i)[0] } else { Tangent::Free } }).collect();
        // Each guess determines the next, so once one repeats the search cycles through
        // guesses already found inadmissible and cannot settle.
        let mut seen: Vec<Vec<Guess>> = Vec::new();
        for _ in 0..2 * k + 4 {
            if self.fast {
                if seen.contains(&guess) {
                    break;
                }
                seen.push(guess.clone());
            }
            let Some(p) = self.impulses(&red, fixed, &guess) else { break };
            let bad = self.violations(&red, fixed, &guess, &p, tol_v, tol_p);
            if bad.iter().all(|b| !b.0 && !b.1) {
                return Some(self.solution(&red, &guess, &p, tol_v));
            }
            for (i, (normal_bad, tangent_bad)) in bad.into_iter().enumerate() {
                let g = &mut guess[i];
                if normal_bad {
                    g.held = !g.held;
                    g.tangent = if g.held || fixed[i] > 0.0 { self.tangents(i)[0] } else { Tangent::Free };
                } else if tangent_bad {
                    g.tangent = match g.tangent {
                        Tangent::Stick => Tangent::Slide(-p[2 * i + 1].signum()),
                        _ => Tangent::Stick,
                    };
                }
            }
        }
        // Contacts that are redundant together (several on one body) leave the impulses
        // undetermined, and the active set may not settle: projected Gauss–Seidel on D
        // finds admissible impulses, whose states are then solved exactly.
        let p = self.gauss_seidel(&red, fixed);
        let guess = self.states_of(&p, fixed, tol_p);
        if let Some(q) = self.impulses(&red, fixed, &guess) {
            let bad = self.violations(&red, fixed, &guess, &q, tol_v, tol_p);
            if bad.iter().all(|b| !b.0 && !b.1) {
                return Some(self.solution(&red, &guess, &q, tol_v));
            }
        }
        if self.admissible(&red, fixed, &guess, &p, tol_v, tol_p) {
            return Some(self.solution(&red, &guess, &p, tol_v));
        }
        if k <= ENUMERATE_UP_TO {
            return self.enumerate(&red, v0, fixed, tol_v, tol_p);
        }
        None
    }

    /// Projected Gauss–Seidel on the contact impulses from zero: each contact's normal
    /// impulse is set to stop its approach (and kept ≥ 0), then its friction to stop its
    /// slip within ±μk (P + P̂); sweeps until nothing changes by more than 1e-15 of the
    /// largest impulse (at most 10 000 sweeps).
    fn gauss_seidel(&self, red: &Reduced, fixed: &[f64]) -> Vec<f64> {
        let n = 2 * self.contacts.len();
        let mut p = vec![0.0; n];
        let w = |p: &[f64], i: usize| red.w[i] + (0..n).map(|j| red.d[(i, j)] * p[j]).sum::<f64>();
        for _ in 0..10_000 {
            let mut change = 0.0f64;
            for (i, (contact, pre)) in self.contacts.iter().zip(fixed).enumerate() {
                let (pn, pt) = (2 * i, 2 * i + 1);
                let old = (p[pn], p[pt]);
                if red.d[(pn, pn)] > 0.0 {
                    p[pn] = (p[pn] - w(&p, pn) / red.d[(pn, pn)]).max(0.0);
                }
                let bound = kinetic(contact.friction) * (p[pn] + pre);
                if bound > 0.0 && red.d[(pt, pt)] > 0.0 {
                    p[pt] = (p[pt] - w(&p, pt) / red.d[(pt, pt)]).clamp(-bound, bound);
                } else {
                    p[pt] = 0.0;
                }
                change = change.max((p[pn] - old.0).abs()).max((p[pt] - old.1).abs());
            }
            let size = p.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            if change <= 1e-15 * (1.0 + size) {
                break;
            }
        }
        p
    }

    /// The states impulses p are in: held where the normal impulse is positive, sliding
    /// where the friction is at its bound, sticking where it is inside it.
    fn states_of(&self, p: &[f64], fixed: &[f64], tol_p: f64) -> Vec<Guess> {
        (0..self.contacts.len())
            .map(|i| {
                let (pn, ft) = (p[2 * i], p[2 * i + 1]);
                let held = pn > tol_p;
                let bound = kinetic(self.contacts[i].friction) * (pn + fixed[i]);
                let tangent = match self.contacts[i].friction {
                    ImpactFriction::None => Tangent::Slide(0.0),
                    ImpactFriction::Rough => Tangent::Stick,
                    ImpactFriction::Coulomb { .. } if ft.abs() < bound - tol_p => Tangent::Stick,
                    ImpactFriction::Coulomb { .. } if held || fixed[i] > 0.0 => Tangent::Slide(-ft.signum()),
                    ImpactFriction::Coulomb { .. } => Tangent::Free,
                };
                let tangent = if !held && fixed[i] == 0.0 && ft == 0.0 { Tangent::Free } else { tangent };
                Guess { held, tangent }
            })
            .collect()
    }

    /// True when impulses p (not solved from a guess's equations) meet Coulomb's law and
    /// complementarity to the tolerances: P ≥ 0 with no approach, P cₙ·v = 0, friction
    /// within its bound and against the slip where it slips.
    fn admissible(&self, red: &Reduced, fixed: &[f64], guess: &[Guess], p: &[f64], tol_v: f64, tol_p: f64) -> bool {
        let n = p.len();
        let w: Vec<f64> = (0..n).map(|i| red.w[i] + (0..n).map(|j| red.d[(i, j)] * p[j]).sum::<f64>()).collect();
        (0..self.contacts.len()).all(|i| {
            let (pn, ft, vn, vt) = (p[2 * i], p[2 * i + 1], w[2 * i], w[2 * i + 1]);
            let bound = kinetic(self.contacts[i].friction) * (pn + fixed[i]);
            let normal = pn >= -tol_p && vn >= -tol_v && (pn <= tol_p || vn.abs() <= tol_v);
            let tangent = match guess[i].tangent {
                Tangent::Stick => vt.abs() <= tol_v && (bound.is_infinite() || ft.abs() <= bound + tol_p),
                Tangent::Slide(_) => ft.abs() <= bound + tol_p && ft * vt <= tol_v * tol_p,
                Tangent::Free => ft.abs() <= tol_p,
            };
            normal && tangent
        })
    }

    /// Every combination of states; of the admissible ones, the one that changes the
    /// motion least (Gauss's principle: the least ½ |v⁺ − v₀|²_M), of equals the first in
    /// order of fewest released, then fewest sliding contacts.
    fn enumerate(&self, red: &Reduced, v0: &[f64], fixed: &[f64], tol_v: f64, tol_p: f64) -> Option<PhaseSolution> {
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
        let mut best: Option<(f64, PhaseSolution)> = None;
        for guess in combos {
            let Some(p) = self.impulses(red, fixed, &guess) else { continue };
            if self.violations(red, fixed, &guess, &p, tol_v, tol_p).iter().any(|b| b.0 || b.1) {
                continue;
            }
            let sol = self.solution(red, &guess, &p, tol_v);
            let change: f64 = (0..self.nq).map(|j| 0.5 * self.mass[j / 3][j % 3] * (sol.0[j] - v0[j]).powi(2)).sum();
            if best.as_ref().is_none_or(|b| change < b.0 - 1e-12 * (1.0 + b.0)) {
                best = Some((change, sol));
            }
        }
        best.map(|b| b.1)
    }
}

impl Problem<'_> {
    /// Both Poisson phases. The compression phase does not depend on how restitution is
    /// then applied, so it is solved once for the fallbacks (restitution without friction,
    /// no restitution) taken where Poisson's impulse gains energy.
    fn phases(&self, qd: &[f64], tol_v: f64, tol_p: f64, drivers: bool) -> Option<Outcome> {
        let (mass, contacts, k) = (self.mass, self.contacts, self.contacts.len());
        let (v1, lam1, p1, f1, states1) = self.phase(qd, &vec![0.0; k], tol_v, tol_p)?;
        let solve_phases = |friction_in_restitution: bool, restitution: bool| -> Option<Outcome> {
            let fixed: Vec<f64> = (0..k).map(|i| if restitution && p1[i] > tol_p { contacts[i].e * p1[i] } else { 0.0 }).collect();
            if fixed.iter().all(|x| *x == 0.0) {
                return Some(Outcome {
                    qd: v1.clone(),
                    lambda: lam1.clone(),
                    normal: p1.clone(),
                    tangential: f1.clone(),
                    states: states1.clone(),
                    restitution: if restitution { "poisson" } else { "none" },
                    generalized: Vec::new(),
                });
            }
            let second: Vec<Contact>;
            let without: Problem;
            let problem2 = if friction_in_restitution {
                self
            } else {
                second = contacts
                    .iter()
                    .zip(&fixed)
                    .map(|(c, p)| if *p > 0.0 { Contact { friction: ImpactFriction::None, ..c.clone() } } else { c.clone() })
                    .collect();
                without = Problem { contacts: &second, cn: self.cn.clone(), ct: self.ct.clone(), ..*self };
                &without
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
        let t0 = crate::dynamics::kinetic_energy(mass, qd);
        let gains = |o: &Outcome| !drivers && crate::dynamics::kinetic_energy(mass, &o.qd) > t0 + 1e-12 * (1.0 + t0);
        let mut outcome = solve_phases(true, true);
        if outcome.as_ref().is_some_and(gains) {
            outcome = solve_phases(false, true);
            if outcome.as_ref().is_some_and(gains) {
                outcome = solve_phases(false, false);
            }
        }
        outcome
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

/// Solves an impact at time `t` (for messages): velocities `qd`, the joint rows at this
/// pose (`on[r]` false for rows that take no impulse: open contacts, sliding no-slip rows,
/// and the rows of the contacts listed in `contacts`), body frames `f`.
pub fn solve(mass: &[[f64; 3]], qd: &[f64], rows: &[Row], on: &[bool], f: &[Frame], contacts: &[Contact], t: f64) -> Result<Outcome, SolveError> {
    solve_with(mass, qd, rows, on, f, contacts, t, true)
}

/// [`solve`], with the shortcuts of the fast path (`fast`) or without them (the test
/// oracle).
#[allow(clippy::too_many_arguments)]
fn solve_with(mass: &[[f64; 3]], qd: &[f64], rows: &[Row], on: &[bool], f: &[Frame], contacts: &[Contact], t: f64, fast: bool) -> Result<Outcome, SolveError> {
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
    let problem = Problem { mass, rows, on, cn, ct, contacts, nq, fast };
    let outcome = problem.phases(qd, tol_v, tol_p, drivers);
    let Problem { cn, ct, .. } = problem;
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// One or two free bodies with up to eight contacts on the ground or on each other, of
    /// every friction law, struck at random: the fast path and the oracle (the same search
    /// without its shortcuts) give the same velocities, impulses and states.
    fn case(two: bool, k: usize, p: &[f64]) -> (Vec<[f64; 3]>, Vec<f64>, Vec<Frame>, Vec<Contact>) {
        let nb = if two { 2 } else { 1 };
        let mass: Vec<[f64; 3]> = (0..nb).map(|b| [1.75 + 1.25 * p[3 * b], 1.75 + 1.25 * p[3 * b], 0.275 + 0.225 * p[3 * b + 1]]).collect();
        let q: Vec<f64> = (0..nb).flat_map(|b| [b as f64 * 0.7, 0.5 + 0.1 * p[3 * b + 2], 0.3 * p[3 * b + 2]]).collect();
        let qd: Vec<f64> = (0..nb).flat_map(|b| [p[6 + 3 * b], -1.5 + p[7 + 3 * b], 2.0 * p[8 + 3 * b]]).collect();
        let frames: Vec<Frame> = (0..=nb).map(|b| Frame::of(BodyId(b), &q, &qd, &[])).collect();
        let contacts = (0..k)
            .map(|i| {
                let c = &p[12 + 6 * i..18 + 6 * i];
                let body = if two && i % 2 == 1 { BodyId(2) } else { BodyId(1) };
                let surface = if two && i % 3 == 2 { BodyId(3 - body.0) } else { BodyId(0) };
                let n = Vec2::new(0.3 * c[0], 1.0).normalize();
                let friction = if c[3] < -0.3 {
                    ImpactFriction::None
                } else if c[3] < 0.6 {
                    let mu = 0.2 + 0.5 * c[4].abs();
                    ImpactFriction::Coulomb { mu_static: mu, mu_kinetic: 0.8 * mu }
                } else {
                    ImpactFriction::Rough
                };
                let x = frames[body.0].r + Vec2::new(0.5 * c[1], -0.1 + 0.05 * c[2]);
                Contact { body, surface, x, n, u: Vec2::new(n.y, -n.x), e: 0.5 + 0.5 * c[5], friction }
            })
            .collect();
        (mass, qd, frames, contacts)
    }

    fn same(a: &[f64], b: &[f64], what: &str) -> Result<(), TestCaseError> {
        prop_assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            prop_assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{}: {:?} against the reference {:?}", what, a, b);
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn the_fast_path_gives_the_reference_impulses(two in any::<bool>(), k in 1usize..=MAX_CONTACTS, p in prop::collection::vec(-1.0f64..1.0, 12 + 6 * MAX_CONTACTS)) {
            let (mass, qd, frames, contacts) = case(two, k, &p);
            let fast = solve_with(&mass, &qd, &[], &[], &frames, &contacts, 0.0, true);
            let reference = solve_with(&mass, &qd, &[], &[], &frames, &contacts, 0.0, false);
            match (fast, reference) {
                (Ok(a), Ok(b)) => {
                    same(&a.normal, &b.normal, "normal impulses")?;
                    same(&a.tangential, &b.tangential, "tangential impulses")?;
                    same(&a.qd, &b.qd, "velocities after")?;
                    prop_assert_eq!(a.states, b.states);
                    prop_assert_eq!(a.restitution, b.restitution);
                }
                (Err(_), Err(_)) => {}
                (a, b) => prop_assert!(false, "fast {:?}, reference {:?}", a.map(|o| o.normal), b.map(|o| o.normal)),
            }
        }
    }
}
