//! Instantaneous centres of velocity, of every pair of bodies (the ground included).
//!
//! Points are kept as projective points [x, y, w] (see [`crate::math::Homogeneous`]) so that
//! the centre of a translating body, a direction at infinity, needs no special case.
//!
//! # From the velocities
//! Body i's velocity field is V_i(P) = v_i + ω_i k×(P − r_i) = c_i + ω_i k×P with
//! c_i = v_i − ω_i k×r_i. The relative centre I_ij is where V_i = V_j:
//! (c_i − c_j) + (ω_i − ω_j) k×P = 0, so P = k×(c_i − c_j) / (ω_i − ω_j), i.e.
//! I_ij = [k×(c_i − c_j), ω_i − ω_j]. With ω_i = ω_j it is the direction k×(c_i − c_j).
//!
//! # From the geometry (how a textbook finds them)
//! Primary centres come from the joints: a pin is the centre of its two bodies; a slider's
//! centre is at infinity normal to the guide; a rolling contact's is the contact point; two
//! meshing circles' is the pitch point on the line of centres; a pin-in-slot puts the
//! centre somewhere on the slot's normal through the pin (a line, not a point). Secondary
//! centres follow from Kennedy's theorem: I_ik lies on the line through I_ij and I_jk for
//! every third body j; two such lines (or slot normals) meet at I_ik.
//! [`all`] reports the geometric centre where the construction reaches it and the
//! velocity one elsewhere, and cross-checks the two.

use crate::constraint::Primary;
use crate::math::{join, normalize_h, perp, Homogeneous, Vec2};
use crate::model::{BodyId, Frame, Model};

/// How a centre was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// From a joint (primary centre).
    Joint,
    /// By Kennedy's theorem from other centres.
    Kennedy,
    /// From the two bodies' velocity fields (the construction did not reach it).
    Velocity,
}

/// The relative instantaneous centre of two bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Centre {
    /// First body.
    pub a: BodyId,
    /// Second body.
    pub b: BodyId,
    /// Projective point; `None` when the two bodies have no relative motion and no joint fixes it.
    pub point: Option<Homogeneous>,
    /// How it was found.
    pub source: Source,
    /// Distance between the geometric and the velocity centre (m), or the angle between
    /// their directions (rad) at infinity, where both exist.
    pub check: Option<f64>,
}

/// Above this many bodies (ground included) only velocity centres are computed.
pub const KENNEDY_LIMIT: usize = 32;

/// A projective point farther than this (m) is treated as a direction.
pub const FAR: f64 = 1e10;

/// The finite point, if it is one.
pub fn finite(p: &Homogeneous) -> Option<Vec2> {
    let xy = Vec2::new(p.x, p.y);
    if p.z.abs() * FAR > xy.norm() && p.z != 0.0 {
        Some(xy / p.z)
    } else {
        None
    }
}

/// The unit direction of a point at infinity (`None` for a finite point).
pub fn direction(p: &Homogeneous) -> Option<Vec2> {
    if finite(p).is_some() {
        return None;
    }
    let xy = Vec2::new(p.x, p.y);
    let n = xy.norm();
    if n > 0.0 {
        Some(xy / n)
    } else {
        None
    }
}

/// The relative centre of body a with respect to body b from their velocity fields.
/// `None` when they have no relative motion (within `tol`, m/s).
pub fn from_velocity(fa: &Frame, fb: &Frame, tol: f64) -> Option<Homogeneous> {
    let c = |f: &Frame| f.v - perp(f.r) * f.omega;
    let dc = c(fa) - c(fb);
    let dw = fa.omega - fb.omega;
    let p = perp(dc);
    if dc.norm() <= tol && dw.abs() <= tol {
        return None;
    }
    Some(normalize_h(Homogeneous::new(p.x, p.y, dw)))
}

/// A table over unordered pairs of bodies.
pub struct PairTable<T> {
    n: usize,
    cells: Vec<Option<T>>,
}

impl<T: Clone> PairTable<T> {
    fn new(n: usize) -> Self {
        PairTable { n, cells: vec![None; n * n] }
    }
    fn idx(&self, a: usize, b: usize) -> usize {
        if a < b {
            a * self.n + b
        } else {
            b * self.n + a
        }
    }
    /// The entry of the pair (a, b), in either order.
    pub fn get(&self, a: usize, b: usize) -> Option<&T> {
        self.cells[self.idx(a, b)].as_ref()
    }
    fn contains(&self, a: usize, b: usize) -> bool {
        self.get(a, b).is_some()
    }
    fn set(&mut self, a: usize, b: usize, v: T) {
        let i = self.idx(a, b);
        self.cells[i] = Some(v);
    }
    fn entry(&mut self, a: usize, b: usize) -> &mut Option<T> {
        let i = self.idx(a, b);
        &mut self.cells[i]
    }
}

/// Primary and Kennedy centres from the geometry of the pose.
pub fn geometric(model: &Model, frames: &[Frame]) -> PairTable<(Homogeneous, Source)> {
    let nb = model.bodies.len();
    let mut known: PairTable<(Homogeneous, Source)> = PairTable::new(nb);
    let mut lines: PairTable<Vec<Homogeneous>> = PairTable::new(nb);
    for c in &model.constraints {
        let (a, b) = c.kind.bodies();
        let p = match c.kind.primary_centre(frames) {
            Primary::Centre(p) => Some(p),
            Primary::Line(l) => {
                lines.entry(a.0, b.0).get_or_insert_with(Vec::new).push(l);
                None
            }
            Primary::None => None,
        };
        if let Some(p) = p {
            known.entry(a.0, b.0).get_or_insert((normalize_h(p), Source::Joint));
        }
    }
    // Two or more slot normals between the same pair fix the centre.
    for i in 0..nb {
        for k in (i + 1)..nb {
            if known.contains(i, k) {
                continue;
            }
            if let Some(p) = lines.get(i, k).and_then(|ls| meet_any(ls)) {
                known.set(i, k, (p, Source::Joint));
            }
        }
    }
    // Kennedy: sweep until a sweep finds nothing new (a centre found in a sweep is used
    // at once). Past KENNEDY_LIMIT bodies the construction is skipped: it costs O(n³) a
    // sweep, and the velocity centres (O(n²)) answer the same question.
    if nb > KENNEDY_LIMIT {
        return known;
    }
    loop {
        let mut progress = false;
        for i in 0..nb {
            for k in (i + 1)..nb {
                if known.contains(i, k) {
                    continue;
                }
                let mut cand: Vec<Homogeneous> = lines.get(i, k).cloned().unwrap_or_default();
                for j in 0..nb {
                    if j == i || j == k {
                        continue;
                    }
                    if let (Some(p), Some(q)) = (known.get(i, j), known.get(j, k)) {
                        let l = join(&p.0, &q.0);
                        if l.norm() > 1e-14 * p.0.norm() * q.0.norm() {
                            cand.push(l);
                        }
                    }
                }
                if let Some(p) = meet_any(&cand) {
                    known.set(i, k, (p, Source::Kennedy));
                    progress = true;
                }
            }
        }
        if !progress {
            break;
        }
    }
    known
}

/// The meet of the two most independent lines of a list, if any two are independent.
fn meet_any(lines: &[Homogeneous]) -> Option<Homogeneous> {
    let mut best: Option<(f64, Homogeneous)> = None;
    for (x, l1) in lines.iter().enumerate() {
        for l2 in &lines[x + 1..] {
            let (a, b) = (normalize_line(l1), normalize_line(l2));
            let p = join(&a, &b);
            // Independence: the sine of the angle between the lines' normals, or distinct parallels.
            let s = p.norm();
            if s > 1e-9 && best.as_ref().map(|b| s > b.0).unwrap_or(true) {
                best = Some((s, p));
            }
        }
    }
    best.map(|b| normalize_h(b.1))
}

fn normalize_line(l: &Homogeneous) -> Homogeneous {
    let n = (l.x * l.x + l.y * l.y).sqrt();
    if n > 0.0 {
        l / n
    } else {
        normalize_h(*l)
    }
}

/// Distance between two projective points (m), or the angle between two directions.
pub fn separation(p: &Homogeneous, q: &Homogeneous) -> f64 {
    match (finite(p), finite(q)) {
        (Some(a), Some(b)) => (a - b).norm(),
        _ => match (direction(p), direction(q)) {
            (Some(a), Some(b)) => crate::math::cross(a, b).abs().asin(),
            _ => f64::INFINITY,
        },
    }
}

/// Every pair's centre: the geometric one where the construction reaches it and the
/// velocities agree with it, otherwise the velocity one; with the distance between the two
/// where both exist.
pub fn all(model: &Model, frames: &[Frame]) -> Vec<Centre> {
    let geo = geometric(model, frames);
    let nb = model.bodies.len();
    // Scale for "no relative motion": tiny against the fastest point speed.
    let vmax = frames.iter().map(|f| f.v.norm() + f.omega.abs() * (1.0 + f.r.norm())).fold(0.0, f64::max);
    // Relative round-off of the fastest speed, with an absolute floor: a mechanism whose
    // speeds are all round-off (at rest) has no velocity centres, not noisy ones.
    let tol = 1e-12 * vmax + 1e-14;
    let mut out = Vec::with_capacity(nb * (nb - 1) / 2);
    for i in 0..nb {
        for k in (i + 1)..nb {
            let vel = from_velocity(&frames[k], &frames[i], tol);
            // Where a joint's centre and the velocity one are two finite points that
            // disagree beyond what rounding moves the velocity one (δP ≈ δv / |Δω|), the
            // joint does not hold as drawn — a one-sided contact that has opened, or one
            // that slides, in a simulated state — and the velocities say where the centre is.
            let dw = (frames[k].omega - frames[i].omega).abs();
            let apart = |p: &Homogeneous, v: &Homogeneous| match (finite(p), finite(v)) {
                (Some(a), Some(b)) => (a - b).norm() > 1e-6 * (1.0 + a.norm()) + 1e-6 * vmax / dw.max(1e-300),
                _ => false,
            };
            let (point, source, check) = match geo.get(i, k) {
                Some((p, _)) if vel.as_ref().is_some_and(|v| apart(p, v)) => (vel, Source::Velocity, vel.map(|v| separation(p, &v))),
                // The check compares like with like: two finite points or two directions.
                Some((p, s)) => (Some(*p), *s, vel.map(|v| separation(p, &v)).filter(|d| d.is_finite())),
                None => (vel, Source::Velocity, None),
            };
            out.push(Centre { a: BodyId(i), b: BodyId(k), point, source, check });
        }
    }
    out
}

/// A body's acceleration pole: the point of the body with zero acceleration at this
/// instant. With a = a_G + α k×d − ω² d for d = P − r_G, a = 0 is the 2 × 2 system
/// [[−ω², −α], [α, −ω²]] d = −a_G, whose determinant is ω⁴ + α², so
/// d = (ω² a_G + α k×a_G) / (ω⁴ + α²). `None` for a body that neither turns nor speeds
/// up its turning (ω = α = 0 to rounding: a translation, whose pole is at infinity, or
/// rest, where every point is one): where the pole lands more than 10⁸ times the body's
/// distance from the origin (plus 1 m) away, ω and α are taken as rounding.
pub fn acceleration_pole(f: &Frame) -> Option<Vec2> {
    let (w2, al) = (f.omega * f.omega, f.alpha);
    let det = w2 * w2 + al * al;
    let d = (f.a * w2 + perp(f.a) * al) / det;
    let p = f.r + d;
    (det > 0.0 && p.x.is_finite() && p.y.is_finite() && d.norm() <= 1e8 * (1.0 + f.r.norm())).then_some(p)
}

/// A body's inflection circle: the points whose paths have an inflection now (no normal
/// acceleration). With the instantaneous centre I and a_I the acceleration of the body's
/// material point at I, a point P = I + ρ has velocity ω k×ρ (normal direction ρ) and
/// acceleration a_I + α k×ρ − ω² ρ, so its normal acceleration vanishes where
/// a_I·ρ − ω² |ρ|² = 0: the circle through I with diameter a_I / ω² (centre I + a_I/(2ω²)).
/// So the centre's own material acceleration is ω² times the circle's diameter, and is
/// zero only where the circle shrinks to I (a rotation about a fixed axis). Returns the
/// centre and the diameter (m), `None` where the body does not turn or the circle has
/// shrunk to a point.
pub fn inflection_circle(f: &Frame, ic: Vec2) -> Option<(Vec2, f64)> {
    let w2 = f.omega * f.omega;
    let a_i = f.acc(f.to_local(ic));
    let d = a_i / w2;
    let diameter = d.norm();
    let centre = ic + d * 0.5;
    (w2 > 0.0 && diameter.is_finite() && diameter > 1e-12 * (1.0 + ic.norm())).then_some((centre, diameter))
}
