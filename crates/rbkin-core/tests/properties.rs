//! Property tests of the whole path scene text → model → solvers → report.
//!
//! Part 1 builds random mechanisms (four-bars, slider-cranks, inverted slider-cranks,
//! six-bars, planetary gears and rolling wheels) as JSON, loads them with
//! [`rbkin_core::load`] and checks, at a random instant:
//! (a) q̇ equals the central difference of q, (b) q̈ that of q̇,
//! (c) v_P = ω k×(r_P − r_IC) for every named point (equal velocities when the centre is at
//! infinity), (d) Kennedy: the three relative centres of every triple of bodies are
//! collinear, (e) the geometric and the velocity centres agree (`check`).
//!
//! Part 2 builds, for every constraint kind and driver target, a scene holding just that
//! constraint and checks at random (q, q̇, t) that the analytic rows agree with finite
//! differences: Jacobian blocks, Φt, and γ = −(Φq q̇)_q q̇ − 2 Φqt q̇ − Φtt.

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use rbkin_core::constraint::{ConstraintKind, Row};
use rbkin_core::model::{CircleRef, Frame};
use rbkin_core::{load, report, Kinematics, Model, Report, SolveOptions, State};
use serde_json::{json, Map, Value};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------
// Small planar helpers (SI, world or mechanism-local coordinates).

type V = [f64; 2];

fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1]]
}
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1]]
}
fn mul(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: V, b: V) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn norm(a: V) -> f64 {
    dot(a, a).sqrt()
}
fn perp(a: V) -> V {
    [-a[1], a[0]]
}
fn polar(r: f64, th: f64) -> V {
    [r * th.cos(), r * th.sin()]
}
fn rotv(a: V, th: f64) -> V {
    let (s, c) = th.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

/// The intersection of circle (p1, r1) and circle (p2, r2) on side `sign` of p1→p2.
fn circle_meet(p1: V, r1: f64, p2: V, r2: f64, sign: f64) -> Option<V> {
    let d = sub(p2, p1);
    let l = norm(d);
    if !(l > 1e-9) || l >= r1 + r2 || l <= (r1 - r2).abs() {
        return None;
    }
    let a = (r1 * r1 - r2 * r2 + l * l) / (2.0 * l);
    let h = (r1 * r1 - a * a).max(0.0).sqrt();
    let e = mul(d, 1.0 / l);
    Some(add(add(p1, mul(e, a)), mul(perp(e), sign * h)))
}

/// |sin| of the angle at `apex` between `a` and `b`; 0 when an arm is too short to tell.
fn sin_at(a: V, apex: V, b: V, min_arm: f64) -> f64 {
    let (u, v) = (sub(a, apex), sub(b, apex));
    let (lu, lv) = (norm(u), norm(v));
    if lu < min_arm || lv < min_arm {
        return 0.0;
    }
    (cross(u, v) / (lu * lv)).abs()
}

// ---------------------------------------------------------------------------------------
// Drawing random numbers from a proptest-generated vector.

struct Draw<'a> {
    v: &'a [f64],
    i: usize,
}

impl<'a> Draw<'a> {
    fn new(v: &'a [f64]) -> Self {
        Draw { v, i: 0 }
    }
    fn u(&mut self) -> f64 {
        let x = self.v[self.i % self.v.len()];
        self.i += 1;
        x
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.u()
    }
    fn coin(&mut self) -> bool {
        self.u() < 0.5
    }
    fn sign(&mut self) -> f64 {
        if self.coin() {
            1.0
        } else {
            -1.0
        }
    }
    fn pick(&mut self, n: usize) -> usize {
        ((self.u() * n as f64) as usize).min(n - 1)
    }
    fn point(&mut self, r: f64) -> V {
        [self.range(-r, r), self.range(-r, r)]
    }
}

fn unit_vec(len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0f64..1.0, len)
}

// ---------------------------------------------------------------------------------------
// Scene building: mechanism-local SI coordinates are turned by a random rigid motion and
// written in random units (m, cm, mm; rad or deg).

#[derive(Clone, Debug)]
struct Env {
    rot: f64,
    off: V,
    /// Metres per scene length unit.
    k: f64,
    unit: &'static str,
    deg: bool,
}

impl Env {
    fn new(d: &mut Draw) -> Env {
        let (unit, k) = [("m", 1.0), ("cm", 0.01), ("mm", 0.001)][d.pick(3)];
        Env { rot: d.range(-PI, PI), off: d.point(1.0), k, unit, deg: d.coin() }
    }
    /// World SI position of a local point.
    fn world(&self, p: V) -> V {
        add(self.off, rotv(p, self.rot))
    }
    /// World SI direction of a local direction.
    fn wdir(&self, d: V) -> V {
        rotv(d, self.rot)
    }
    fn pt(&self, p: V) -> Value {
        let w = self.world(p);
        json!([w[0] / self.k, w[1] / self.k])
    }
    fn dir(&self, d: V) -> Value {
        let w = self.wdir(d);
        json!([w[0], w[1]])
    }
    fn len(&self, x: f64) -> f64 {
        x / self.k
    }
    fn ang(&self, a: f64) -> f64 {
        if self.deg {
            a.to_degrees()
        } else {
            a
        }
    }
    fn units(&self) -> Value {
        json!({ "length": self.unit, "angle": if self.deg { "deg" } else { "rad" } })
    }
}

struct BodyB {
    name: String,
    points: Map<String, Value>,
    lines: Map<String, Value>,
    angle: f64,
    position: Option<Value>,
}

/// A scene under construction.
struct SB {
    env: Env,
    gpoints: Map<String, Value>,
    glines: Map<String, Value>,
    bodies: Vec<BodyB>,
    joints: Vec<Value>,
    drivers: Vec<Value>,
}

impl SB {
    fn new(env: Env) -> SB {
        SB { env, gpoints: Map::new(), glines: Map::new(), bodies: vec![], joints: vec![], drivers: vec![] }
    }
    /// Adds a body with a random drawn angle (rad) and, sometimes, an explicit frame origin.
    fn body(&mut self, d: &mut Draw, name: &str) -> f64 {
        let angle = d.range(-PI, PI);
        let position = if d.coin() { Some(self.env.pt(d.point(1.5))) } else { None };
        self.bodies.push(BodyB { name: name.into(), points: Map::new(), lines: Map::new(), angle, position });
        angle
    }
    fn point(&mut self, body: &str, name: &str, p: V) {
        let v = self.env.pt(p);
        if body == "ground" {
            self.gpoints.insert(name.into(), v);
        } else {
            let b = self.bodies.iter_mut().find(|b| b.name == body).expect("body exists");
            b.points.insert(name.into(), v);
        }
    }
    /// A line through local point `through` along local direction `dir` (any length).
    fn line(&mut self, body: &str, name: &str, through: Value, dir: V) {
        let l = json!({ "through": through, "direction": self.env.dir(dir) });
        if body == "ground" {
            self.glines.insert(name.into(), l);
        } else {
            let b = self.bodies.iter_mut().find(|b| b.name == body).expect("body exists");
            b.lines.insert(name.into(), l);
        }
    }
    fn joint(&mut self, j: Value) {
        self.joints.push(j);
    }
    fn pin(&mut self, name: &str, a: &str, b: &str, swap: bool) {
        let (a, b) = if swap { (b, a) } else { (a, b) };
        self.joint(json!({ "type": "pin", "name": name, "a": a, "b": b }));
    }
    fn finish(self, title: &str) -> Value {
        let bodies: Vec<Value> = self
            .bodies
            .into_iter()
            .map(|b| {
                let mut v = json!({ "name": b.name, "points": b.points, "angle": self.env.ang(b.angle) });
                if !b.lines.is_empty() {
                    v["lines"] = Value::Object(b.lines);
                }
                if let Some(p) = b.position {
                    v["position"] = p;
                }
                v
            })
            .collect();
        json!({
            "format": "rbkin-scene",
            "version": 1,
            "title": title,
            "units": self.env.units(),
            "ground": { "points": self.gpoints, "lines": self.glines },
            "bodies": bodies,
            "joints": self.joints,
            "drivers": self.drivers,
        })
    }
}

/// A driver on a crank: the body angle or the relative angle at its ground pin, with a
/// rate, acceleration, harmonic or polynomial law. `drawn` is the driven coordinate's value
/// in the drawn pose (rad).
fn crank_driver(sb: &mut SB, d: &mut Draw, body: &str, pin: &str, drawn_rel: f64, drawn_abs: f64) {
    let e = sb.env.clone();
    let (target, drawn) =
        if d.coin() { (json!({ "type": "angle", "body": body }), drawn_abs) } else { (json!({ "type": "relative_angle", "joint": pin }), drawn_rel) };
    let law = match d.pick(4) {
        0 => json!({ "type": "rate", "rate": e.ang(d.sign() * d.range(0.5, 4.0)) }),
        1 => json!({ "type": "acceleration", "rate": e.ang(d.range(-3.0, 3.0)), "accel": e.ang(d.sign() * d.range(0.5, 8.0)) }),
        2 => json!({
            "type": "harmonic",
            "amplitude": e.ang(d.range(0.1, 1.0)),
            "omega": d.range(0.5, 4.0),
            "phase": e.ang(d.range(-PI, PI)),
        }),
        _ => json!({
            "type": "polynomial",
            "coefficients": [e.ang(drawn), e.ang(d.sign() * d.range(0.5, 3.0)), e.ang(d.range(-2.0, 2.0)), e.ang(d.range(-1.0, 1.0))],
        }),
    };
    sb.drivers.push(json!({ "name": "crank", "target": target, "law": law }));
}

/// A driver on the travel of slider (or pin-in-slot) `joint`: a rate or a harmonic law.
fn slider_driver(sb: &mut SB, d: &mut Draw, joint: &str) {
    let e = sb.env.clone();
    let law = if d.coin() {
        json!({ "type": "rate", "rate": e.len(d.sign() * d.range(0.2, 1.5)) })
    } else {
        json!({ "type": "harmonic", "amplitude": e.len(d.range(0.05, 0.4)), "omega": d.range(0.5, 4.0), "phase": e.ang(d.range(-PI, PI)) })
    };
    sb.drivers.push(json!({ "name": "travel", "target": { "type": "slider_distance", "joint": joint }, "law": law }));
}

type Check = Box<dyn Fn(&Report) -> bool>;

/// A random mechanism: its scene, the conditions under which it is well away from a
/// singular position (evaluated on the report at the tested instant), and its size.
struct Mech {
    scene: Value,
    checks: Vec<Check>,
    /// Length scale, m.
    size: f64,
}

fn pos(r: &Report, p: &str) -> V {
    r.points.get(p).map(|p| p.position).unwrap_or([f64::NAN, f64::NAN])
}

/// Keeps away from the angle at `apex` between `a` and `b` being within `deg` of 0 or 180°.
fn angle_check(a: &str, apex: &str, b: &str, deg: f64, min_arm: f64) -> Check {
    let (a, apex, b) = (a.to_string(), apex.to_string(), b.to_string());
    Box::new(move |r| sin_at(pos(r, &a), pos(r, &apex), pos(r, &b), min_arm) >= deg.to_radians().sin())
}

/// Same, with the second arm a direction fixed in the world.
fn dir_check(a: &str, apex: &str, dir: V, deg: f64, min_arm: f64) -> Check {
    let (a, apex) = (a.to_string(), apex.to_string());
    Box::new(move |r| {
        let p = pos(r, &apex);
        sin_at(pos(r, &a), p, add(p, dir), min_arm) >= deg.to_radians().sin()
    })
}

const MIN_DEG: f64 = 5.0;

/// The four-bar part shared with the six-bars. Returns (B, C) in local coordinates.
fn four_bar_into(sb: &mut SB, d: &mut Draw, checks: &mut Vec<Check>) -> Option<(V, V, V, V)> {
    let ground = d.range(0.4, 1.5);
    let crank = d.range(0.15, 1.2);
    let coupler = d.range(0.3, 1.5);
    let theta = d.range(-PI, PI);
    let a = [0.0, 0.0];
    let dd = [ground, 0.0];
    let b = polar(crank, theta);
    let bd = norm(sub(dd, b));
    // Rocker length anywhere strictly inside the range that lets the loop close.
    let lo = (bd - coupler).abs().max(0.1);
    let hi = (bd + coupler).min(2.5);
    if !(hi > lo) {
        return None;
    }
    let rocker = lo + (hi - lo) * d.range(0.05, 0.95);
    let c = circle_meet(b, coupler, dd, rocker, d.sign())?;
    if sin_at(b, c, dd, 1e-3) < (2.0 * MIN_DEG).to_radians().sin() {
        return None;
    }
    let p = add(add(b, mul(sub(c, b), d.range(-0.5, 1.5))), mul(perp(sub(c, b)), d.range(-1.0, 1.0)));
    let phi_crank = sb.body(d, "crank");
    sb.body(d, "coupler");
    sb.body(d, "rocker");
    sb.point("ground", "A", a);
    sb.point("ground", "D", dd);
    sb.point("crank", "A", a);
    sb.point("crank", "B", b);
    sb.point("coupler", "B", b);
    sb.point("coupler", "C", c);
    sb.point("coupler", "P", p);
    sb.point("rocker", "C", c);
    sb.point("rocker", "D", dd);
    let swap = d.coin();
    sb.pin("A", "crank.A", "ground.A", swap);
    sb.pin("B", "crank.B", "coupler.B", d.coin());
    sb.pin("C", "coupler.C", "rocker.C", d.coin());
    sb.pin("D", "rocker.D", "ground.D", d.coin());
    let rel = if swap { -phi_crank } else { phi_crank };
    crank_driver(sb, d, "crank", "A", rel, phi_crank);
    checks.push(angle_check("coupler.B", "rocker.C", "rocker.D", MIN_DEG, 0.05));
    Some((a, b, c, dd))
}

fn four_bar(v: &[f64]) -> Option<Mech> {
    let mut d = Draw::new(v);
    let mut sb = SB::new(Env::new(&mut d));
    let mut checks = vec![];
    four_bar_into(&mut sb, &mut d, &mut checks)?;
    Some(Mech { scene: sb.finish("random four-bar"), checks, size: 1.5 })
}

fn slider_crank(v: &[f64]) -> Option<Mech> {
    let mut d = Draw::new(v);
    let env = Env::new(&mut d);
    let mut sb = SB::new(env.clone());
    let crank = d.range(0.15, 1.0);
    let coupler = d.range(0.3, 2.0);
    let theta = d.range(-PI, PI);
    let offset = if d.coin() { 0.0 } else { d.range(-0.8, 0.8) };
    let b = polar(crank, theta);
    let dy = b[1] - offset;
    if dy.abs() >= coupler * (2.0 * MIN_DEG).to_radians().cos() {
        return None;
    }
    let c = [b[0] + d.sign() * (coupler * coupler - dy * dy).sqrt(), offset];
    let n = [0.0, 0.3];
    let phi_crank = sb.body(&mut d, "crank");
    sb.body(&mut d, "coupler");
    sb.body(&mut d, "block");
    sb.point("ground", "A", [0.0, 0.0]);
    sb.point("crank", "A", [0.0, 0.0]);
    sb.point("crank", "B", b);
    sb.point("coupler", "B", b);
    sb.point("coupler", "C", c);
    sb.point("block", "C", c);
    sb.point("block", "N", add(c, n));
    let through = env.pt([d.range(-1.0, 1.0), offset]);
    sb.line("ground", "guide", through, [d.sign() * d.range(0.5, 2.0), 0.0]);
    let swap = d.coin();
    sb.pin("A", "crank.A", "ground.A", swap);
    sb.pin("B", "crank.B", "coupler.B", d.coin());
    sb.pin("C", "coupler.C", "block.C", d.coin());
    sb.joint(json!({ "type": "slider", "name": "S", "point": "block.C", "line": "ground.guide" }));
    let rel = if swap { -phi_crank } else { phi_crank };
    let checks = if d.pick(4) == 0 {
        // Driven by the block: singular at the dead centres (crank and coupler in line).
        slider_driver(&mut sb, &mut d, "S");
        vec![angle_check("crank.A", "crank.B", "coupler.C", MIN_DEG, 0.05)]
    } else {
        crank_driver(&mut sb, &mut d, "crank", "A", rel, phi_crank);
        // Singular where the coupler is normal to the guide (it cannot push the block).
        vec![angle_check("coupler.B", "block.C", "block.N", MIN_DEG, 0.05)]
    };
    Some(Mech { scene: sb.finish("random slider-crank"), checks, size: 2.0 })
}

fn inverted_slider_crank(v: &[f64]) -> Option<Mech> {
    let mut d = Draw::new(v);
    let env = Env::new(&mut d);
    let mut sb = SB::new(env.clone());
    let ground = d.range(0.3, 1.5);
    let crank = d.range(0.15, 1.2);
    let theta = d.range(-PI, PI);
    let b = polar(crank, theta);
    let dd = [ground, 0.0];
    // The slot: a line of the rocker through B, in any direction.
    let u = polar(1.0, d.range(-PI, PI));
    let nrm = perp(u);
    if sin_at(b, dd, add(dd, nrm), 0.1) < (2.0 * MIN_DEG).to_radians().sin() {
        return None;
    }
    let phi_crank = sb.body(&mut d, "crank");
    sb.body(&mut d, "rocker");
    sb.point("ground", "A", [0.0, 0.0]);
    sb.point("ground", "D", dd);
    sb.point("crank", "A", [0.0, 0.0]);
    sb.point("crank", "B", b);
    sb.point("rocker", "D", dd);
    sb.point("rocker", "N", add(dd, mul(nrm, 0.3)));
    sb.point("rocker", "E", add(dd, d.point(0.5)));
    let through = if d.coin() {
        sb.point("rocker", "S", b);
        json!("S")
    } else {
        env.pt(add(b, mul(u, d.range(-0.5, 0.5))))
    };
    sb.line("rocker", "slot", through, mul(u, d.sign() * d.range(0.5, 2.0)));
    let swap = d.coin();
    sb.pin("A", "crank.A", "ground.A", swap);
    sb.pin("D", "rocker.D", "ground.D", d.coin());
    if d.coin() {
        sb.joint(json!({ "type": "pin_in_slot", "name": "S", "point": "crank.B", "line": "rocker.slot" }));
    } else {
        sb.body(&mut d, "block");
        sb.point("block", "B", b);
        sb.point("block", "K", add(b, d.point(0.3)));
        sb.pin("B", "crank.B", "block.B", d.coin());
        sb.joint(json!({ "type": "slider", "name": "S", "point": "block.B", "line": "rocker.slot" }));
    }
    let rel = if swap { -phi_crank } else { phi_crank };
    let checks = if d.pick(4) == 0 {
        // Driven along the slot: |DB| is then prescribed, singular where A, B, D are in line.
        slider_driver(&mut sb, &mut d, "S");
        vec![angle_check("crank.A", "crank.B", "rocker.D", MIN_DEG, 0.1)]
    } else {
        crank_driver(&mut sb, &mut d, "crank", "A", rel, phi_crank);
        // Singular where the slot is normal to DB (B at the foot of the normal from D).
        vec![angle_check("crank.B", "rocker.D", "rocker.N", MIN_DEG, 0.1)]
    };
    Some(Mech { scene: sb.finish("random inverted slider-crank"), checks, size: 1.5 })
}

fn six_bar(v: &[f64]) -> Option<Mech> {
    let mut d = Draw::new(v);
    let mut sb = SB::new(Env::new(&mut d));
    let mut checks = vec![];
    let (_a, b, c, dd) = four_bar_into(&mut sb, &mut d, &mut checks)?;
    // The dyad X–G–Y between two links of the four-bar: (ground, rocker) Watt II,
    // (coupler, rocker) Watt I, (ground, crank) Watt, (ground, coupler) Stephenson III,
    // (crank, rocker) Stephenson.
    let pairs = [("ground", "rocker"), ("coupler", "rocker"), ("ground", "crank"), ("ground", "coupler"), ("crank", "rocker")];
    let (p, r) = pairs[d.pick(pairs.len())];
    let centre = mul(add(add(b, c), dd), 1.0 / 3.0);
    let x = add(centre, d.point(1.2));
    let y = add(centre, d.point(1.2));
    let xy = norm(sub(y, x));
    if xy < 0.2 {
        return None;
    }
    let e = d.range(0.3, 1.5);
    let lo = (xy - e).abs().max(0.1);
    let hi = (xy + e).min(2.5);
    if !(hi > lo) {
        return None;
    }
    let f = lo + (hi - lo) * d.range(0.05, 0.95);
    let g = circle_meet(x, e, y, f, d.sign())?;
    if sin_at(x, g, y, 1e-3) < (2.0 * MIN_DEG).to_radians().sin() {
        return None;
    }
    sb.body(&mut d, "link5");
    sb.body(&mut d, "link6");
    sb.point(p, "X", x);
    sb.point(r, "Y", y);
    sb.point("link5", "X", x);
    sb.point("link5", "G", g);
    sb.point("link6", "G", g);
    sb.point("link6", "Y", y);
    sb.pin("X", &format!("{p}.X"), "link5.X", d.coin());
    sb.pin("G", "link5.G", "link6.G", d.coin());
    sb.pin("Y", "link6.Y", &format!("{r}.Y"), d.coin());
    checks.push(angle_check("link5.X", "link5.G", "link6.Y", MIN_DEG, 0.05));
    Some(Mech { scene: sb.finish(&format!("random six-bar, dyad {p}–{r}")), checks, size: 2.5 })
}

/// A planet on an arm meshing with a fixed sun or ring (gear joint), or a planet rolling on
/// a fixed circle without an arm.
fn planetary(v: &[f64]) -> Option<Mech> {
    let mut d = Draw::new(v);
    let mut sb = SB::new(Env::new(&mut d));
    let rp = d.range(0.1, 0.8);
    let inside = d.coin();
    let rs = if inside { rp + d.range(0.1, 1.0) } else { d.range(0.1, 1.0) };
    let dist = if inside { rs - rp } else { rs + rp };
    let theta = d.range(-PI, PI);
    let p = polar(dist, theta);
    let e = sb.env.clone();
    sb.point("ground", "O", [0.0, 0.0]);
    let phi_planet = sb.body(&mut d, "planet");
    sb.point("planet", "P", p);
    sb.point("planet", "M", add(p, d.point(rp)));
    if d.coin() {
        let phi_arm = sb.body(&mut d, "arm");
        sb.point("arm", "O", [0.0, 0.0]);
        sb.point("arm", "P", p);
        sb.point("arm", "T", d.point(1.0));
        let swap = d.coin();
        sb.pin("O", "arm.O", "ground.O", swap);
        sb.pin("P", "arm.P", "planet.P", d.coin());
        sb.joint(json!({
            "type": "gear", "name": "mesh",
            "a": { "center": "planet.P", "radius": e.len(rp) },
            "b": { "center": "ground.O", "radius": e.len(rs) },
            "internal": inside,
        }));
        let rel = if swap { -phi_arm } else { phi_arm };
        crank_driver(&mut sb, &mut d, "arm", "O", rel, phi_arm);
    } else {
        sb.joint(json!({
            "type": "rolling", "name": "roll",
            "wheel": { "center": "planet.P", "radius": e.len(rp) },
            "circle": { "center": "ground.O", "radius": e.len(rs) },
            "inside": inside,
        }));
        crank_driver(&mut sb, &mut d, "planet", "roll", phi_planet, phi_planet);
        // relative_angle at a rolling joint is φ_planet − φ_ground as well.
    }
    Some(Mech { scene: sb.finish("random planetary"), checks: vec![], size: 2.0 })
}

/// A wheel rolling on a fixed line, with a rod from a wheel point to a pin in a fixed slot.
fn rolling_wheel(v: &[f64]) -> Option<Mech> {
    let mut d = Draw::new(v);
    let env = Env::new(&mut d);
    let mut sb = SB::new(env.clone());
    let r = d.range(0.2, 1.0);
    let side = d.sign();
    let c = [d.range(-0.5, 0.5), side * r];
    let w = add(c, polar(d.range(0.3, 1.2) * r, d.range(-PI, PI)));
    let u2 = polar(1.0, d.range(-PI, PI));
    let q2 = add(w, d.point(1.0));
    let e = add(q2, mul(u2, d.range(-0.5, 0.5)));
    if norm(sub(e, w)) < 0.3 || sin_at(w, e, add(e, perp(u2)), 0.1) < (2.0 * MIN_DEG).to_radians().sin() {
        return None;
    }
    let phi_wheel = sb.body(&mut d, "wheel");
    sb.body(&mut d, "rod");
    sb.point("wheel", "C", c);
    sb.point("wheel", "W", w);
    sb.point("rod", "W", w);
    sb.point("rod", "E", e);
    sb.point("rod", "M", add(w, d.point(0.5)));
    sb.line("ground", "floor", env.pt([d.range(-1.0, 1.0), 0.0]), [d.sign(), 0.0]);
    sb.line("ground", "slot", env.pt(q2), mul(u2, d.sign()));
    sb.joint(json!({ "type": "rolling", "name": "roll", "wheel": { "center": "wheel.C", "radius": env.len(r) }, "line": "ground.floor" }));
    sb.pin("W", "wheel.W", "rod.W", d.coin());
    sb.joint(json!({ "type": "pin_in_slot", "name": "E", "point": "rod.E", "line": "ground.slot" }));
    if d.coin() {
        crank_driver(&mut sb, &mut d, "wheel", "roll", phi_wheel, phi_wheel);
    } else {
        let speed = d.sign() * d.range(0.3, 2.0);
        sb.drivers.push(json!({
            "name": "centre",
            "target": { "type": "point", "point": "wheel.C", "direction": env.dir([1.0, 0.0]) },
            "law": { "type": "rate", "rate": env.len(speed) },
        }));
    }
    // Singular where the rod is normal to the slot.
    let n2 = env.wdir(perp(u2));
    let checks = vec![dir_check("rod.W", "rod.E", n2, MIN_DEG, 0.1)];
    Some(Mech { scene: sb.finish("random rolling wheel with rod"), checks, size: 2.0 })
}

// ---------------------------------------------------------------------------------------
// Part 1: the checks on a solved mechanism.

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn cond(k: &mut Kinematics, q: &[f64], t: f64) -> f64 {
    let n = q.len();
    let Ok(rows) = k.eval(q, &[], t) else { return f64::INFINITY };
    let j: DMatrix<f64> = rbkin_core::linalg::dense(rows, n);
    if j.nrows() != n {
        return f64::INFINITY;
    }
    let sv = j.singular_values();
    let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), s| (lo.min(*s), hi.max(*s)));
    hi / lo
}

/// Largest accepted condition number of Φq at the tested instant.
const COND_MAX: f64 = 1e4;

/// Homogeneous coordinates of a reported centre, scaled by the mechanism size and normalised.
fn homogeneous(ic: &report::IcReport, size: f64) -> Option<[f64; 3]> {
    let h = match (ic.position, ic.direction) {
        (Some(p), _) => [p[0] / size, p[1] / size, 1.0],
        (None, Some(d)) => [d[0], d[1], 0.0],
        (None, None) => return None,
    };
    let n = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
    Some([h[0] / n, h[1] / n, h[2] / n])
}

fn det3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
}

fn run_mech(m: Option<Mech>, t0: f64) -> Result<(), TestCaseError> {
    let Some(m) = m else { return Err(TestCaseError::reject("construction does not assemble well")) };
    let text = serde_json::to_string_pretty(&m.scene).expect("json");
    let scene = match load(&text) {
        Ok(s) => s,
        Err(e) => return Err(TestCaseError::fail(format!("scene failed to load: {e}\n{text}"))),
    };
    let model: &Model = &scene.model;
    // A tighter Newton tolerance than the default 1e-12 (the solver's contract): the
    // differences below divide position errors by steps of 1e-6…2e-5 s.
    let mut k = Kinematics::new(model, SolveOptions { tolerance: 1e-14, ..SolveOptions::default() });
    let c0 = cond(&mut k, &model.q0, 0.0);
    prop_assume!(c0 < COND_MAX, "drawn pose near singular");
    let s_init = k.solve_at(model.q0.clone(), &model.qd0, 0.0);
    prop_assert!(s_init.is_ok(), "well-conditioned drawn pose (cond {c0:.3e}) does not solve: {:?}\n{text}", s_init.err());
    let s_init = s_init.expect("checked");
    prop_assert_eq!(s_init.dof, 0);
    let s0 = if t0 == 0.0 {
        s_init
    } else {
        match k.advance(&s_init, t0) {
            Ok(s) => s,
            // A non-Grashof crank driven past its limit position, a toggle on the way, …
            Err(_) => return Err(TestCaseError::reject("continuation to t0 failed")),
        }
    };
    let rep = report::build(model, &scene.structure, &s0);
    for c in &m.checks {
        prop_assume!(c(&rep), "near a singular position");
    }
    let c = cond(&mut k, &s0.q, s0.t);
    prop_assume!(c < COND_MAX, "near singular (cond)");
    let ctx = || format!("t0 = {t0}, cond = {c:.3e}\nq = {:?}\nqd = {:?}\nqdd = {:?}\n{text}", s0.q, s0.qd, s0.qdd);

    // (a), (b): central differences in time, Richardson-extrapolated (O(h⁴)) so that the
    // tolerance measures the solver, not the difference formula. Near (not at) a singular
    // position the pose changes on a time scale of about ‖q̇‖/‖q̈‖, which sets the step.
    let rate = inf_norm(&s0.qdd) / inf_norm(&s0.qd).max(1e-300);
    let h = (3e-3 / rate).clamp(1e-6, 2e-5);
    let mut st = Vec::new();
    for dt in [h, -h, 2.0 * h, -2.0 * h] {
        let s = k.advance(&s0, t0 + dt);
        prop_assert!(s.is_ok(), "a step of {dt} s from a regular pose fails: {:?}\n{}", s.err(), ctx());
        st.push(s.expect("ok"));
    }
    let [sp, sm, sp2, sm2]: [State; 4] = st.try_into().expect("four states");
    let rich = |f: fn(&State) -> &Vec<f64>, i: usize| {
        let d1 = (f(&sp)[i] - f(&sm)[i]) / (2.0 * h);
        let d2 = (f(&sp2)[i] - f(&sm2)[i]) / (4.0 * h);
        (4.0 * d1 - d2) / 3.0
    };
    let n = s0.q.len();
    let vscale = inf_norm(&s0.qd).max(0.1 * inf_norm(&s0.qdd)).max(1e-3);
    let ascale = inf_norm(&s0.qdd).max(inf_norm(&s0.qd)).max(1e-3);
    for i in 0..n {
        let fd_v = rich(|s| &s.q, i);
        prop_assert!((fd_v - s0.qd[i]).abs() <= 1e-6 * vscale, "(a) q̇[{i}] = {} but the difference of q gives {fd_v} (scale {vscale})\n{}", s0.qd[i], ctx());
        let fd_a = rich(|s| &s.qd, i);
        prop_assert!((fd_a - s0.qdd[i]).abs() <= 1e-6 * ascale, "(b) q̈[{i}] = {} but the difference of q̇ gives {fd_a} (scale {ascale})\n{}", s0.qdd[i], ctx());
    }

    // (c): v_P = ω k×(r_P − r_IC).
    let size = m.size;
    for (name, b) in &rep.bodies {
        let prefix = format!("{name}.");
        let pts: Vec<_> = rep.points.iter().filter(|(k, _)| k.starts_with(&prefix)).collect();
        let vmax = pts.iter().fold(0.0f64, |m, (_, p)| m.max(p.speed));
        let tol = 1e-8 * (vmax + b.omega.abs() * size) + 1e-12;
        match (b.ic, b.ic_direction) {
            (Some(icp), _) => {
                for (pn, p) in &pts {
                    let expect = mul(perp(sub(p.position, icp)), b.omega);
                    let err = norm(sub(p.velocity, expect));
                    prop_assert!(
                        err <= tol,
                        "(c) {pn}: v = {:?} but ω k×(r − r_IC) = {expect:?} (IC {icp:?}, ω = {}, err {err:e})\n{}",
                        p.velocity,
                        b.omega,
                        ctx()
                    );
                }
            }
            (None, dir) => {
                // Translation (centre at infinity) or rest: one velocity for the whole body,
                // normal to the direction of the centre.
                let v0 = pts.first().map(|p| p.1.velocity).unwrap_or([0.0, 0.0]);
                for (pn, p) in &pts {
                    let err = norm(sub(p.velocity, v0));
                    prop_assert!(err <= tol, "(c) {name} translates (IC direction {dir:?}) but {pn} has v = {:?} ≠ {v0:?}\n{}", p.velocity, ctx());
                }
                match dir {
                    Some(dir) => {
                        prop_assert!(dot(dir, v0).abs() <= tol, "(c) {name}: IC direction {dir:?} not normal to v = {v0:?}\n{}", ctx())
                    }
                    None => prop_assert!(norm(v0) <= tol, "(c) {name} has no IC but moves with v = {v0:?}\n{}", ctx()),
                }
            }
        }
    }

    // (d): Kennedy — every three relative centres are collinear.
    let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
    let find = |a: &str, b: &str| rep.ics.iter().find(|c| (c.bodies[0] == a && c.bodies[1] == b) || (c.bodies[0] == b && c.bodies[1] == a));
    prop_assert_eq!(rep.ics.len(), names.len() * (names.len() - 1) / 2);
    for i in 0..names.len() {
        for j in i + 1..names.len() {
            for l in j + 1..names.len() {
                let (Some(x), Some(y), Some(z)) = (find(names[i], names[j]), find(names[j], names[l]), find(names[i], names[l])) else {
                    return Err(TestCaseError::fail(format!("missing IC among {} {} {}", names[i], names[j], names[l])));
                };
                let (Some(hx), Some(hy), Some(hz)) = (homogeneous(x, size), homogeneous(y, size), homogeneous(z, size)) else {
                    continue; // two bodies without relative motion
                };
                let det = det3(hx, hy, hz);
                prop_assert!(
                    det.abs() <= 1e-8,
                    "(d) centres of {}, {}, {} not collinear: det = {det:e}\n{:?}\n{:?}\n{:?}\n{}",
                    names[i],
                    names[j],
                    names[l],
                    x,
                    y,
                    z,
                    ctx()
                );
            }
        }
    }

    // (e): geometric and velocity centres agree.
    for ic in &rep.ics {
        if let Some(chk) = ic.check {
            let tol = match ic.position {
                Some(p) => {
                    let r = norm(p) / size;
                    1e-8 * size * (1.0 + r * r)
                }
                None => 1e-8,
            };
            prop_assert!(chk <= tol, "(e) IC {:?}: geometric and velocity centres differ by {chk:e} (tol {tol:e})\n{}", ic, ctx());
        }
    }
    Ok(())
}

/// The number of cases: `default`, or `PROPTEST_CASES` when set (for longer runs).
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn t0_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0f64..0.6]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(128), max_global_rejects: 10_000, max_shrink_time: 30_000, ..ProptestConfig::default() })]

    #[test]
    fn four_bar_kinematics(v in unit_vec(40), t0 in t0_strategy()) {
        run_mech(four_bar(&v), t0)?;
    }

    #[test]
    fn slider_crank_kinematics(v in unit_vec(40), t0 in t0_strategy()) {
        run_mech(slider_crank(&v), t0)?;
    }

    #[test]
    fn inverted_slider_crank_kinematics(v in unit_vec(48), t0 in t0_strategy()) {
        run_mech(inverted_slider_crank(&v), t0)?;
    }

    #[test]
    fn six_bar_kinematics(v in unit_vec(64), t0 in t0_strategy()) {
        run_mech(six_bar(&v), t0)?;
    }

    #[test]
    fn planetary_kinematics(v in unit_vec(40), t0 in t0_strategy()) {
        run_mech(planetary(&v), t0)?;
    }

    #[test]
    fn rolling_wheel_kinematics(v in unit_vec(48), t0 in t0_strategy()) {
        run_mech(rolling_wheel(&v), t0)?;
    }
}

// ---------------------------------------------------------------------------------------
// Part 2: every constraint kind's rows against finite differences.

#[derive(Clone, Copy, Debug)]
enum Kind {
    Pin,
    Slider,
    PinInSlot,
    RollingLine,
    RollingCircleExternal,
    RollingCircleInternal,
    GearExternal,
    GearInternal,
    Weld,
    DriveAngle,
    DriveRelativeAngle,
    DriveSliderDistance,
    DrivePointAxis,
    DrivePointDirection,
}

/// A random law in scene units (`k` converts SI to them).
fn random_law(d: &mut Draw, k: f64) -> Value {
    let opt = |d: &mut Draw| {
        let x = d.range(-1.0, 1.0);
        if d.coin() {
            Value::from(x * k)
        } else {
            Value::Null
        }
    };
    let mut law = match d.pick(5) {
        0 => json!({ "type": "constant", "value": opt(d) }),
        1 => json!({ "type": "rate", "initial": opt(d), "rate": d.range(-3.0, 3.0) * k }),
        2 => json!({ "type": "acceleration", "initial": opt(d), "rate": d.range(-3.0, 3.0) * k, "accel": d.range(-5.0, 5.0) * k }),
        3 => {
            let nc = 1 + d.pick(5);
            let c: Vec<f64> = (0..nc).map(|_| d.range(-2.0, 2.0) * k).collect();
            json!({ "type": "polynomial", "coefficients": c })
        }
        _ => json!({
            "type": "harmonic",
            "offset": opt(d),
            "amplitude": d.range(-1.0, 1.0) * k,
            "omega": d.range(-5.0, 5.0),
            "phase": d.range(-3.0, 3.0),
        }),
    };
    // Leave out the optional fields drawn as null (their default comes from the drawn pose).
    if let Some(o) = law.as_object_mut() {
        o.retain(|_, v| !v.is_null());
    }
    law
}

/// A scene with two bodies holding just the constraint of `kind` (and, for drivers that
/// need one, the joint they drive); one end is sometimes the ground.
fn constraint_scene(kind: Kind, v: &[f64]) -> Value {
    let mut d = Draw::new(v);
    let env = Env::new(&mut d);
    let mut sb = SB::new(env.clone());
    sb.body(&mut d, "b1");
    sb.body(&mut d, "b2");
    sb.point("b1", "M", d.point(1.0));
    sb.point("b2", "M", d.point(1.0));
    // (x, y): the two ends; one of them may be the ground.
    let (x, y) = match d.pick(4) {
        0 => ("ground", "b1"),
        1 => ("b1", "ground"),
        2 => ("b2", "b1"),
        _ => ("b1", "b2"),
    };
    let len = |v: f64| env.len(v);
    let point_on_line = |sb: &mut SB, d: &mut Draw, name: &str, slider: bool| {
        let q = d.point(1.0);
        let u = polar(d.range(0.3, 2.0), d.range(-PI, PI));
        sb.line(y, "L", env.pt(q), u);
        sb.point(x, "P", add(q, mul(u, d.range(-1.0, 1.0))));
        let ty = if slider { "slider" } else { "pin_in_slot" };
        sb.joint(json!({ "type": ty, "name": name, "point": format!("{x}.P"), "line": format!("{y}.L") }));
    };
    let coincident = |sb: &mut SB, d: &mut Draw, ty: &str| {
        let w = d.point(1.0);
        sb.point(x, "P", w);
        sb.point(y, "P", w);
        sb.joint(json!({ "type": ty, "name": "J", "a": format!("{x}.P"), "b": format!("{y}.P") }));
    };
    let angle_k = if env.deg { 180.0 / PI } else { 1.0 };
    match kind {
        Kind::Pin => coincident(&mut sb, &mut d, "pin"),
        Kind::Weld => coincident(&mut sb, &mut d, "weld"),
        Kind::Slider => point_on_line(&mut sb, &mut d, "J", true),
        Kind::PinInSlot => point_on_line(&mut sb, &mut d, "J", false),
        Kind::RollingLine => {
            let r = d.range(0.1, 1.0);
            let q = d.point(1.0);
            let u = polar(d.range(0.3, 2.0), d.range(-PI, PI));
            let un = mul(u, 1.0 / norm(u));
            let c = add(add(q, mul(un, d.range(-1.0, 1.0))), mul(perp(un), d.sign() * r));
            sb.line(y, "L", env.pt(q), u);
            sb.point(x, "C", c);
            sb.joint(json!({ "type": "rolling", "name": "J", "wheel": { "center": format!("{x}.C"), "radius": len(r) }, "line": format!("{y}.L") }));
        }
        Kind::RollingCircleExternal | Kind::RollingCircleInternal => {
            let inside = matches!(kind, Kind::RollingCircleInternal);
            let r = d.range(0.1, 1.0);
            let r2 = if inside { r + d.range(0.1, 1.0) } else { d.range(0.1, 1.0) };
            let dc = d.point(1.0);
            let c = add(dc, polar(if inside { r2 - r } else { r2 + r }, d.range(-PI, PI)));
            sb.point(x, "C", c);
            sb.point(y, "D", dc);
            sb.joint(json!({
                "type": "rolling", "name": "J",
                "wheel": { "center": format!("{x}.C"), "radius": len(r) },
                "circle": { "center": format!("{y}.D"), "radius": len(r2) },
                "inside": inside,
            }));
        }
        Kind::GearExternal | Kind::GearInternal => {
            let internal = matches!(kind, Kind::GearInternal);
            let ra = d.range(0.1, 1.0);
            // Internal: a inside b, so R_b > R_a (the residual is periodic in 2π|R_a − R_b|,
            // which must stay well above the difference step).
            let rb = if internal { ra + d.range(0.1, 1.0) } else { d.range(0.1, 1.5) };
            let c = d.point(1.0);
            let dc = add(c, polar(d.range(0.2, 2.0), d.range(-PI, PI)));
            sb.point(x, "C", c);
            sb.point(y, "D", dc);
            sb.joint(json!({
                "type": "gear", "name": "J",
                "a": { "center": format!("{x}.C"), "radius": len(ra) },
                "b": { "center": format!("{y}.D"), "radius": len(rb) },
                "internal": internal,
            }));
        }
        Kind::DriveAngle => {
            let law = random_law(&mut d, angle_k);
            sb.drivers.push(json!({ "target": { "type": "angle", "body": "b1" }, "law": law }));
        }
        Kind::DriveRelativeAngle => {
            // At a pin, or at a pin-in-slot (where the relative angle is free as well).
            if d.coin() {
                coincident(&mut sb, &mut d, "pin");
            } else {
                point_on_line(&mut sb, &mut d, "J", false);
            }
            let law = random_law(&mut d, angle_k);
            sb.drivers.push(json!({ "target": { "type": "relative_angle", "joint": "J" }, "law": law }));
        }
        Kind::DriveSliderDistance => {
            let slider = d.coin();
            point_on_line(&mut sb, &mut d, "J", slider);
            let law = random_law(&mut d, 1.0 / env.k);
            sb.drivers.push(json!({ "target": { "type": "slider_distance", "joint": "J" }, "law": law }));
        }
        Kind::DrivePointAxis | Kind::DrivePointDirection => {
            sb.point("b1", "P", d.point(1.0));
            let target = if matches!(kind, Kind::DrivePointAxis) {
                json!({ "type": "point", "point": "b1.P", "axis": if d.coin() { "x" } else { "y" } })
            } else {
                json!({ "type": "point", "point": "b1.P", "direction": polar(d.range(0.3, 3.0), d.range(-PI, PI)) })
            };
            let law = random_law(&mut d, 1.0 / env.k);
            sb.drivers.push(json!({ "target": target, "law": law }));
        }
    }
    sb.finish(&format!("{kind:?}"))
}

fn rows_at(k: &mut Kinematics, q: &[f64], qd: &[f64], t: f64) -> Result<Vec<Row>, TestCaseError> {
    match k.eval(q, qd, t) {
        Ok(r) => Ok(r.to_vec()),
        Err(_) => Err(TestCaseError::reject("degenerate pose (coincident centres)")),
    }
}

/// A row's Jacobian as a dense row over all coordinates.
fn dense_row(r: &Row, n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n];
    for (b, g) in [(r.a, r.ja), (r.b, r.jb)] {
        if let Some(c) = b.col() {
            for k in 0..3 {
                out[c + k] += g[k];
            }
        }
    }
    out
}

fn row_dot(r: &Row, x: &[f64]) -> f64 {
    dense_row(r, x.len()).iter().zip(x).map(|(a, b)| a * b).sum()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// The smallest distance between the two circle centres of a gear or circle-on-circle
/// rolling joint at pose `q` (infinity where there is none).
fn centre_gap(model: &Model, q: &[f64]) -> f64 {
    let centre = |c: &CircleRef| Frame::of(c.body, q, &[], &[]).pos(c.center);
    model
        .constraints
        .iter()
        .filter_map(|c| match &c.kind {
            ConstraintKind::Gear(g) => Some((centre(&g.a) - centre(&g.b)).norm()),
            ConstraintKind::RollingCircle(r) => Some((centre(&r.wheel) - centre(&r.on)).norm()),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min)
}

fn check_rows(kind: Kind, v: &[f64], w: &[f64]) -> Result<(), TestCaseError> {
    let scene_json = constraint_scene(kind, v);
    let text = serde_json::to_string_pretty(&scene_json).expect("json");
    let scene = match load(&text) {
        Ok(s) => s,
        Err(e) => return Err(TestCaseError::fail(format!("{kind:?} scene failed to load: {e}\n{text}"))),
    };
    let model = &scene.model;
    let n = model.n_coords();
    // Random (q, q̇, t), unrelated to the constraint.
    let mut d = Draw::new(w);
    let mut q = vec![0.0; n];
    let mut qd = vec![0.0; n];
    for b in 0..n / 3 {
        q[3 * b] = d.range(-2.0, 2.0);
        q[3 * b + 1] = d.range(-2.0, 2.0);
        q[3 * b + 2] = d.range(-4.0, 4.0);
        for c in 0..3 {
            qd[3 * b + c] = d.range(-3.0, 3.0);
        }
    }
    let t = d.range(-2.0, 2.0);
    // The no-slip rows use the bearing of one circle centre from the other, which is not
    // differentiable where they coincide: keep the random pose away from that.
    prop_assume!(centre_gap(model, &q) > 0.05, "circle centres (nearly) coincide");
    let mut k = Kinematics::new(model, SolveOptions::default());
    let r0 = rows_at(&mut k, &q, &qd, t)?;
    prop_assert_eq!(r0.len(), model.n_rows());
    let names: Vec<String> = model.constraints.iter().flat_map(|c| std::iter::repeat_n(c.name.clone(), c.kind.rows())).collect();
    let ctx = |i: usize| format!("{kind:?}: row {i} (of constraint `{}`) at q = {q:?}, qd = {qd:?}, t = {t}\n{text}", names[i]);
    let tol = 1e-6;

    // Jacobian blocks: central differences of Φ in every coordinate.
    let dl = 1e-6;
    let an: Vec<Vec<f64>> = r0.iter().map(|r| dense_row(r, n)).collect();
    // The rows at each body's angle ± dl, kept for the curvature check below.
    let mut at_angle: Vec<(Vec<Row>, Vec<Row>)> = Vec::new();
    for c in 0..n {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[c] += dl;
        qm[c] -= dl;
        let (rp, rm) = (rows_at(&mut k, &qp, &qd, t)?, rows_at(&mut k, &qm, &qd, t)?);
        for i in 0..r0.len() {
            let diff = rp[i].phi - rm[i].phi;
            // A wrapped no-slip residual jumps by its period: not a derivative.
            prop_assume!(diff.abs() < 0.1, "wrap of a periodic residual");
            let fd = diff / (2.0 * dl);
            prop_assert!(close(fd, an[i][c], tol), "∂Φ/∂q[{c}] = {} analytic, {fd} by differences\n{}", an[i][c], ctx(i));
        }
        if c % 3 == 2 {
            at_angle.push((rp, rm));
        }
    }

    // The angle curvatures ∂²Φ/∂φ_a², ∂²Φ/∂φ_b² of the kinds that give them in closed form
    // (the midpoint method's geometric stiffness): central differences of the rows'
    // angle gradients in each body's angle.
    let frames: Vec<Frame> = (0..model.bodies.len()).map(|b| Frame::of(rbkin_core::model::BodyId(b), &q, &qd, &[])).collect();
    let mut curv = Vec::new();
    let mut first = 0;
    for c in &model.constraints {
        let rows = c.kind.rows();
        let before = curv.len();
        if c.kind.angle_curvatures(&frames, &mut curv) {
            prop_assert_eq!(curv.len() - before, rows);
            for i in first..first + rows {
                for (slot, body) in [(0, r0[i].a), (1, r0[i].b)] {
                    let Some(col) = body.col() else { continue };
                    let (rp, rm) = &at_angle[col / 3];
                    let g = |r: &Row| if slot == 0 { r.ja[2] } else { r.jb[2] };
                    let fd = (g(&rp[i]) - g(&rm[i])) / (2.0 * dl);
                    prop_assert!(
                        close(fd, curv[before + i - first][slot], tol),
                        "∂²Φ/∂φ² (body slot {slot}) = {} in closed form, {fd} by differences\n{}",
                        curv[before + i - first][slot],
                        ctx(i)
                    );
                }
            }
        }
        first += rows;
    }

    // Φt and Φtt by central differences in t.
    let dt = 1e-5;
    let (tp, tm) = (rows_at(&mut k, &q, &qd, t + dt)?, rows_at(&mut k, &q, &qd, t - dt)?);
    let mut phi_tt = vec![0.0; r0.len()];
    for i in 0..r0.len() {
        let fd = (tp[i].phi - tm[i].phi) / (2.0 * dt);
        prop_assert!(close(fd, r0[i].phi_t, tol), "Φt = {} analytic, {fd} by differences\n{}", r0[i].phi_t, ctx(i));
        phi_tt[i] = (tp[i].phi_t - tm[i].phi_t) / (2.0 * dt);
    }

    // γ = −(Φq q̇)_q q̇ − 2 Φqt q̇ − Φtt, the q-derivatives taken along q + ε q̇.
    let eps = 1e-6;
    let qe = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
    let (ep, em) = (rows_at(&mut k, &qe(eps), &qd, t)?, rows_at(&mut k, &qe(-eps), &qd, t)?);
    for i in 0..r0.len() {
        let d_jqd = (row_dot(&ep[i], &qd) - row_dot(&em[i], &qd)) / (2.0 * eps);
        let d_phit = (ep[i].phi_t - em[i].phi_t) / (2.0 * eps);
        let gamma = -d_jqd - 2.0 * d_phit - phi_tt[i];
        prop_assert!(close(gamma, r0[i].gamma, tol), "γ = {} analytic, {gamma} by differences\n{}", r0[i].gamma, ctx(i));
    }
    Ok(())
}

macro_rules! row_properties {
    ($($name:ident => $kind:expr),* $(,)?) => {
        proptest! {
            #![proptest_config(ProptestConfig { cases: cases(256), max_global_rejects: 10_000, max_shrink_time: 30_000, ..ProptestConfig::default() })]
            $(
                #[test]
                fn $name(v in unit_vec(40), w in unit_vec(20)) {
                    check_rows($kind, &v, &w)?;
                }
            )*
        }
    };
}

row_properties! {
    rows_pin => Kind::Pin,
    rows_slider => Kind::Slider,
    rows_pin_in_slot => Kind::PinInSlot,
    rows_rolling_line => Kind::RollingLine,
    rows_rolling_circle_external => Kind::RollingCircleExternal,
    rows_rolling_circle_internal => Kind::RollingCircleInternal,
    rows_gear_external => Kind::GearExternal,
    rows_gear_internal => Kind::GearInternal,
    rows_weld => Kind::Weld,
    rows_driver_angle => Kind::DriveAngle,
    rows_driver_relative_angle => Kind::DriveRelativeAngle,
    rows_driver_slider_distance => Kind::DriveSliderDistance,
    rows_driver_point_axis => Kind::DrivePointAxis,
    rows_driver_point_direction => Kind::DrivePointDirection,
}
