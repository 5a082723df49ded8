//! Scenes shared by the tests and benches of every rbkin crate, as scene JSON (no rbkin
//! types, so any crate can use them, the core's own tests included):
//!
//! - [`crank_rocker`]: a four-bar with round numbers for hand checks (crank 1 m, coupler √20,
//!   rocker 3, ground 4), driven at 2 rad/s;
//! - [`workload_four_bar`]: the benchmark workloads' Grashof crank–rocker (0.1, 0.3, 0.25,
//!   0.3 m), with or without masses and a driver;
//! - [`chain`]: a chain of bars pinned at the origin ([`Chain`] says which lengths and
//!   angles, masses, springs, gravity and drivers).

use serde_json::{json, Value};

/// A crank–rocker four-bar: crank AB = 1 m from A (0, 0) up to B (0, 1), coupler BC = √20 to
/// C (4, 3), rocker CD = 3 m down to D (4, 0); the crank's angle is driven at 2 rad/s. Event
/// `rocker_at`: C's x reaches 3.5 m. Duration 5 s.
pub fn crank_rocker() -> Value {
    json!({
        "format": "rbkin-scene",
        "version": 1,
        "title": "Four-bar",
        "ground": { "points": { "A": [0, 0], "D": [4, 0] } },
        "bodies": [
            { "name": "crank", "points": { "A": [0, 0], "B": [0, 1] } },
            { "name": "coupler", "points": { "B": [0, 1], "C": [4, 3] } },
            { "name": "rocker", "points": { "C": [4, 3], "D": [4, 0] } }
        ],
        "joints": [
            { "type": "pin", "name": "A", "a": "ground.A", "b": "crank.A" },
            { "type": "pin", "name": "B", "a": "crank.B", "b": "coupler.B" },
            { "type": "pin", "name": "C", "a": "coupler.C", "b": "rocker.C" },
            { "type": "pin", "name": "D", "a": "rocker.D", "b": "ground.D" }
        ],
        "drivers": [
            { "name": "motor", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": 2 } }
        ],
        "events": [
            { "name": "rocker_at", "quantity": { "type": "position", "point": "rocker.C", "axis": "x" }, "equals": 3.5 }
        ],
        "duration": 5
    })
}

/// The workloads' four-bar in its drawn pose: A, the crank's end at 60° (crank 0.1 m from
/// O2 = (0, 0)), and B = circle(A, 0.3) ∩ circle(O4, 0.25) with O4 = (0.3, 0), the upper
/// intersection (computed in closed form).
pub fn workload_four_bar_points() -> ([f64; 2], [f64; 2]) {
    let th = std::f64::consts::PI / 3.0;
    let a = [0.1 * th.cos(), 0.1 * th.sin()];
    let o4 = [0.3, 0.0];
    let (r1, r2) = (0.3, 0.25);
    let d = [o4[0] - a[0], o4[1] - a[1]];
    let dist = d[0].hypot(d[1]);
    let along = (r1 * r1 - r2 * r2 + dist * dist) / (2.0 * dist);
    let h = (r1 * r1 - along * along).sqrt();
    let u = [d[0] / dist, d[1] / dist];
    let base = [a[0] + u[0] * along, a[1] + u[1] * along];
    let (b1, b2) = ([base[0] - u[1] * h, base[1] + u[0] * h], [base[0] + u[1] * h, base[1] - u[0] * h]);
    (a, if b1[1] >= b2[1] { b1 } else { b2 })
}

/// The workloads' four-bar (crank O2A 0.1 m, coupler AB 0.3 m, rocker O4B 0.25 m, ground
/// O2O4 0.3 m, B on the upper branch). With `masses`, each bar is a uniform rod of 1 kg/m
/// (I_G = m L²/12) under gravity 9.81 m/s²; with `rate`, the crank's angle is driven at that
/// many rad/s.
pub fn workload_four_bar(masses: bool, rate: Option<f64>) -> Value {
    let (a, b) = workload_four_bar_points();
    let (o2, o4) = ([0.0, 0.0], [0.3, 0.0]);
    let rod = |name: &str, p: (&str, [f64; 2]), q: (&str, [f64; 2])| {
        let mut r = json!({ "name": name, "points": { p.0: p.1, q.0: q.1 } });
        if masses {
            let l = (q.1[0] - p.1[0]).hypot(q.1[1] - p.1[1]);
            r["position"] = json!([(p.1[0] + q.1[0]) / 2.0, (p.1[1] + q.1[1]) / 2.0]);
            r["mass"] = json!(l);
            r["inertia"] = json!(l * l * l / 12.0);
        }
        r
    };
    let mut sc = json!({
        "format": "rbkin-scene", "version": 1, "title": "Workload four-bar",
        "ground": { "points": { "O2": o2, "O4": o4 } },
        "bodies": [rod("crank", ("O2", o2), ("A", a)), rod("coupler", ("A", a), ("B", b)), rod("rocker", ("O4", o4), ("B", b))],
        "joints": [
            { "type": "pin", "a": "crank.O2", "b": "ground.O2" },
            { "type": "pin", "a": "crank.A", "b": "coupler.A" },
            { "type": "pin", "a": "coupler.B", "b": "rocker.B" },
            { "type": "pin", "a": "rocker.O4", "b": "ground.O4" }
        ]
    });
    sc["gravity"] = if masses { json!([0.0, -9.81]) } else { json!([0.0, 0.0]) };
    if let Some(rate) = rate {
        sc["drivers"] = json!([{ "name": "motor", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": rate } }]);
    }
    sc
}

/// What [`chain`] builds: bars `L0 … L(n−1)` with ends `P`, `Q`, laid end to end from the
/// ground point `O` = (0, 0) at the given world angles, joined by pins `J0 … J(n−1)`
/// (`J0` to the ground).
#[derive(Clone, Debug, Default)]
pub struct Chain {
    /// Bar lengths, m.
    pub lens: Vec<f64>,
    /// Bar angles from +x, rad (as many as `lens`).
    pub angles: Vec<f64>,
    /// Uniform rods of this many kg/m (I_G = m L²/12); `None`: massless links.
    pub density: Option<f64>,
    /// Gravity −9.81 m/s² along y (else none).
    pub gravity: bool,
    /// A spring of this stiffness (N/m, free length 0.2 m) from each bar's end Q to the
    /// ground point `A` = (0.3, −0.4).
    pub spring: Option<f64>,
    /// Each joint's relative angle driven harmonically: amplitude 1/n rad, ω = 1 + i/n
    /// rad/s at joint i, so the tip turns at most about 2 rad/s whatever n.
    pub harmonic: bool,
}

impl Chain {
    /// `n` bars of 0.1 m along +x.
    pub fn straight(n: usize) -> Chain {
        Chain { lens: vec![0.1; n], angles: vec![0.0; n], ..Chain::default() }
    }
}

/// The scene of chain `c`.
pub fn chain(c: &Chain) -> Value {
    let n = c.lens.len();
    let (mut bodies, mut joints, mut loads, mut drivers) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut x, mut y) = (0.0, 0.0);
    for (i, (l, a)) in c.lens.iter().zip(&c.angles).enumerate() {
        let (x1, y1) = (x + l * a.cos(), y + l * a.sin());
        let mut b = json!({ "name": format!("L{i}"), "points": { "P": [x, y], "Q": [x1, y1] } });
        if let Some(rho) = c.density {
            b["position"] = json!([(x + x1) / 2.0, (y + y1) / 2.0]);
            b["mass"] = json!(rho * l);
            b["inertia"] = json!(rho * l * l * l / 12.0);
        }
        bodies.push(b);
        let prev = if i == 0 { "ground.O".to_string() } else { format!("L{}.Q", i - 1) };
        joints.push(json!({ "type": "pin", "name": format!("J{i}"), "a": format!("L{i}.P"), "b": prev }));
        if let Some(k) = c.spring {
            loads.push(json!({ "type": "spring", "name": format!("S{i}"), "a": format!("L{i}.Q"), "b": "ground.A", "stiffness": k, "free_length": 0.2 }));
        }
        if c.harmonic {
            drivers.push(json!({ "target": { "type": "relative_angle", "joint": format!("J{i}") },
                "law": { "type": "harmonic", "amplitude": 1.0 / n as f64, "omega": 1.0 + i as f64 / n as f64, "phase": 0 } }));
        }
        x = x1;
        y = y1;
    }
    json!({ "format": "rbkin-scene", "version": 1, "gravity": if c.gravity { [0.0, -9.81] } else { [0.0, 0.0] },
        "ground": { "points": { "O": [0, 0], "A": [0.3, -0.4] } },
        "bodies": bodies, "joints": joints, "loads": loads, "drivers": drivers })
}

/// A pulley of mass m (radius of gyration 0.135 m) on a fixed axle; 2.4 kg blocks hang from
/// cords on its 0.12 m drum (left) and 0.18 m drum (right), kept vertical by guides.
pub fn double_pulley() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "gravity": [0, -9.81],
        "ground": { "points": { "C": [0, 0] }, "lines": {
            "left": { "through": [-0.12, 0], "direction": [0, 1] },
            "right": { "through": [0.18, 0], "direction": [0, 1] } } },
        "bodies": [
            { "name": "pulley", "position": [0, 0], "points": { "C": [0, 0] }, "mass": 6, "gyration": 0.135 },
            { "name": "A", "position": [-0.12, -0.5], "points": { "P": [-0.12, -0.5] }, "mass": 2.4 },
            { "name": "B", "position": [0.18, -0.5], "points": { "P": [0.18, -0.5] }, "mass": 2.4 }
        ],
        "joints": [
            { "type": "pin", "name": "axle", "a": "pulley.C", "b": "ground.C" },
            { "type": "cord", "name": "cord A", "drum": { "center": "pulley.C", "radius": 0.12 }, "end": "A.P", "direction": [0, -1] },
            { "type": "cord", "name": "cord B", "drum": { "center": "pulley.C", "radius": 0.18 }, "end": "B.P", "direction": [0, -1] },
            { "type": "slider", "name": "guide A", "point": "A.P", "line": "ground.left" },
            { "type": "slider", "name": "guide B", "point": "B.P", "line": "ground.right" }
        ]
    })
}
