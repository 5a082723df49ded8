//! Consistent redundant constraints with masses (issue 19, item 1), against hand
//! derivations:
//! - a disk pinned to an arm and rolling inside a fixed ring: the rolling contact's
//!   distance row repeats what the arm's two pins already fix. Its kinematics, its run and
//!   its determinate forces are those of the same mechanism with the contact written as an
//!   internal gear (no redundant row), and those of the energy equation;
//! - a parallelogram four-bar with a third parallel crank (the textbook consistent
//!   redundancy), driven: the driver torque from the energy equation, the sum of the
//!   ground pins' reactions from the momentum equation, every body's Newton–Euler balance
//!   from the report alone, and minimum-norm multipliers (orthogonal to the self-stress);
//!   the warning names the joints whose reactions are statically indeterminate.

use serde_json::{json, Value};

const G: f64 = 9.81;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a} != {b} (difference {:e})", a - b);
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn v2(v: &Value) -> [f64; 2] {
    [num(&v[0]), num(&v[1])]
}

fn load(v: &Value) -> rbkin_core::Scene {
    rbkin_core::load(&v.to_string()).unwrap_or_else(|e| panic!("the scene loads: {e}"))
}

fn report(v: &Value, t: f64) -> Value {
    let s = load(v);
    serde_json::to_value(s.analyze(t).unwrap_or_else(|e| panic!("t = {t}: {e}"))).expect("serializes")
}

fn reaction<'a>(r: &'a Value, joint: &str) -> &'a Value {
    r["kinetics"]["reactions"].as_array().expect("reactions").iter().find(|x| x["joint"] == joint).unwrap_or_else(|| panic!("no reaction {joint}"))
}

// ------------------------------------------------------------------ disk in a ring

/// Ring radius R about O, disk radius r, arm length L = R − r from O to the disk's centre A.
const RING: f64 = 0.5;
const DISK: f64 = 0.1;
const ARM: f64 = RING - DISK;
/// Arm (uniform rod) and disk (uniform) masses, kg.
const M_ARM: f64 = 2.0;
const M_DISK: f64 = 3.0;

/// The arm at angle θ₀ from x, the disk pinned at its end and rolling inside the ring
/// (`gear`: the same no-slip contact written as an internal gear, which has no distance
/// row), with the arm driven by `law` or free under gravity.
fn disk_in_ring(theta0: f64, gear: bool, law: Option<Value>) -> Value {
    let (c, s) = (theta0.cos(), theta0.sin());
    let a = [ARM * c, ARM * s];
    let contact = if gear {
        json!({ "type": "gear", "name": "contact", "a": { "center": "disk.A", "radius": DISK }, "b": { "center": "ground.O", "radius": RING }, "internal": true })
    } else {
        json!({ "type": "rolling", "name": "contact", "wheel": { "center": "disk.A", "radius": DISK }, "circle": { "center": "ground.O", "radius": RING }, "inside": true })
    };
    let mut v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G], "duration": 1.0,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [
            { "name": "arm", "position": [a[0] / 2.0, a[1] / 2.0], "points": { "O": [0, 0], "A": a },
              "mass": M_ARM, "inertia": M_ARM * ARM * ARM / 12.0 },
            { "name": "disk", "position": a, "points": { "A": a },
              "mass": M_DISK, "inertia": 0.5 * M_DISK * DISK * DISK }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "arm.O", "b": "ground.O" },
            { "type": "pin", "name": "A", "a": "disk.A", "b": "arm.A" },
            contact
        ]
    });
    if let Some(law) = law {
        v["drivers"] = json!([{ "name": "motor", "target": { "type": "angle", "body": "arm" }, "law": law }]);
    }
    v
}

/// T = ½ J θ̇² with J = L² (m_arm/3 + 3 m_disk/2) (the disk turns at −(L/r) θ̇), and
/// V = (m_arm/2 + m_disk) g L sin θ.
fn ring_inertia() -> f64 {
    ARM * ARM * (M_ARM / 3.0 + 1.5 * M_DISK)
}

fn ring_moment(theta: f64) -> f64 {
    (M_ARM / 2.0 + M_DISK) * G * ARM * theta.cos()
}

#[test]
fn check_finds_the_rolling_contact_redundant_and_its_reactions_indeterminate() {
    let s = load(&disk_in_ring(0.5, false, Some(json!({ "type": "rate", "rate": 1.0 }))));
    assert_eq!(s.structure.redundant, 1);
    assert_eq!(s.structure.redundant_constraints, ["contact"]);
    // The self-stress runs ground → ring → disk → pin A → arm → pin O → ground.
    assert_eq!(s.structure.indeterminate, ["O", "A", "contact"]);
    let g = load(&disk_in_ring(0.5, true, Some(json!({ "type": "rate", "rate": 1.0 }))));
    assert_eq!(g.structure.redundant, 0);
    assert!(g.structure.indeterminate.is_empty());
}

/// Driven at θ = θ₀ + 2t + 1.5t²: the kinematics are the gear version's, the motor's
/// torque is J θ̈ + (m_arm/2 + m_disk) g L cos θ, the disk's α is −(L/r) θ̈, and the contact's
/// friction (tangential, determinate) turns the disk: F_t r = I_disk α_disk.
#[test]
fn a_driven_disk_in_a_ring_solves_with_the_torque_of_the_energy_equation() {
    let th0 = 0.5;
    let law = json!({ "type": "acceleration", "rate": 2.0, "accel": 3.0 });
    for t in [0.0, 0.3, 0.8] {
        let r = report(&disk_in_ring(th0, false, Some(law.clone())), t);
        let g = report(&disk_in_ring(th0, true, Some(law.clone())), t);
        for body in ["arm", "disk"] {
            for k in ["angle", "omega", "alpha"] {
                close(num(&r["bodies"][body][k]), num(&g["bodies"][body][k]), 1e-9, &format!("t = {t}: {body} {k}"));
            }
            for (i, k) in ["position", "velocity", "acceleration"].iter().enumerate() {
                let (a, b) = (v2(&r["bodies"][body][k]), v2(&g["bodies"][body][k]));
                close(a[0], b[0], 1e-9, &format!("t = {t}: {body} {k} x ({i})"));
                close(a[1], b[1], 1e-9, &format!("t = {t}: {body} {k} y"));
            }
        }
        let theta = th0 + 2.0 * t + 1.5 * t * t;
        let (w, al) = (2.0 + 3.0 * t, 3.0);
        // Body angles are measured from the drawn pose.
        close(num(&r["bodies"]["arm"]["angle"]) + th0, theta, 1e-10, "arm angle");
        close(num(&r["bodies"]["disk"]["omega"]), -ARM / DISK * w, 1e-9, "disk ω");
        close(num(&r["bodies"]["disk"]["alpha"]), -ARM / DISK * al, 1e-9, "disk α");
        let tau = ring_inertia() * al + ring_moment(theta);
        let k = &r["kinetics"];
        close(num(&k["drivers"][0]["effort"]), tau, 1e-9, &format!("t = {t}: motor torque"));
        close(num(&g["kinetics"]["drivers"][0]["effort"]), tau, 1e-9, &format!("t = {t}: motor torque (gear)"));
        // Friction at the contact, along e_θ = (−sin θ, cos θ), on the disk.
        let f = v2(&reaction(&r, "contact")["force"]);
        let ft = -f[0] * theta.sin() + f[1] * theta.cos();
        let i_disk = 0.5 * M_DISK * DISK * DISK;
        close(ft * DISK, i_disk * (-ARM / DISK * al), 1e-9, &format!("t = {t}: friction"));
        let fg = v2(&reaction(&g, "contact")["force"]);
        close(ft, -fg[0] * theta.sin() + fg[1] * theta.cos(), 1e-9, "friction (gear)");
        // The report says what is indeterminate, and the reactions it gives still balance.
        assert_eq!(k["indeterminate"], json!(["O", "A", "contact"]), "{}", k["indeterminate"]);
        let w: Vec<&str> = r["warnings"].as_array().expect("warnings").iter().filter_map(Value::as_str).collect();
        assert!(w.iter().any(|x| x.contains("statically indeterminate") && x.contains("O, A, contact") && x.contains("minimum-norm")), "t = {t}: {w:?}");
        assert!(g["warnings"].as_array().expect("warnings").iter().all(|x| !x.as_str().unwrap_or("").contains("indeterminate")));
    }
}

/// Free under gravity from rest at θ₀ = 30°: the run is the gear version's to 1e-8, its
/// first θ̈ is −(m_arm/2 + m_disk) g L cos θ₀ / J, and the energy ledger closes.
#[test]
fn a_free_disk_in_a_ring_simulates_as_the_gear_version_does() {
    let th0 = 30f64.to_radians();
    let a = load(&disk_in_ring(th0, false, None));
    let b = load(&disk_in_ring(th0, true, None));
    assert!(a.is_dynamic());
    let (ra, rb) = (a.simulation(Some(1.0), Some(0.05)).expect("the redundant scene runs"), b.simulation(Some(1.0), Some(0.05)).expect("the gear scene runs"));
    assert_eq!(ra.samples.len(), rb.samples.len());
    close(ra.samples[0].qdd[2], -ring_moment(th0) / ring_inertia(), 1e-10, "θ̈(0)");
    close(ra.samples[0].qdd[5], ARM / DISK * ring_moment(th0) / ring_inertia(), 1e-10, "α_disk(0)");
    let mut moved = 0.0f64;
    for (sa, sb) in ra.samples.iter().zip(&rb.samples) {
        for (x, y) in sa.q.iter().zip(&sb.q) {
            assert!((x - y).abs() <= 1e-8, "t = {}: q {:?} != {:?}", sa.t, sa.q, sb.q);
        }
        assert!(sa.energy.residual.abs() < 1e-9, "t = {}: ledger residual {}", sa.t, sa.energy.residual);
        moved = moved.max((sa.q[2] - th0).abs());
    }
    assert!(moved > 0.5, "the arm swings ({moved} rad)");
    assert!(ra.max_violation < 1e-10, "{}", ra.max_violation);
}

// ------------------------------------------------------------------ parallelogram

/// Crank length ℓ, pivots at x = 0, a, 2a (a = `SPAN`), crank masses m_c, coupler mass m_b.
const CRANK: f64 = 0.3;
const SPAN: f64 = 0.4;
const M_CRANK: f64 = 1.5;
const M_BAR: f64 = 4.0;

/// Three parallel cranks (uniform rods) at angle θ₀ pinned to the ground at (k a, 0) and to
/// one coupler (uniform bar, its centre over the middle crank's tip); crank 1 driven.
fn parallelogram(theta0: f64, law: Value) -> Value {
    let (c, s) = (CRANK * theta0.cos(), CRANK * theta0.sin());
    let crank = |k: usize| {
        let x = k as f64 * SPAN;
        json!({ "name": format!("crank{}", k + 1), "position": [x + c / 2.0, s / 2.0],
                "points": { "O": [x, 0], "P": [x + c, s] },
                "mass": M_CRANK, "inertia": M_CRANK * CRANK * CRANK / 12.0 })
    };
    let bar_len = 2.0 * SPAN;
    json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "O1": [0, 0], "O2": [SPAN, 0], "O3": [2.0 * SPAN, 0] } },
        "bodies": [
            crank(0), crank(1), crank(2),
            { "name": "coupler", "position": [SPAN + c, s],
              "points": { "P1": [c, s], "P2": [SPAN + c, s], "P3": [2.0 * SPAN + c, s] },
              "mass": M_BAR, "inertia": M_BAR * bar_len * bar_len / 12.0 }
        ],
        "joints": [
            { "type": "pin", "name": "O1", "a": "crank1.O", "b": "ground.O1" },
            { "type": "pin", "name": "O2", "a": "crank2.O", "b": "ground.O2" },
            { "type": "pin", "name": "O3", "a": "crank3.O", "b": "ground.O3" },
            { "type": "pin", "name": "P1", "a": "crank1.P", "b": "coupler.P1" },
            { "type": "pin", "name": "P2", "a": "crank2.P", "b": "coupler.P2" },
            { "type": "pin", "name": "P3", "a": "crank3.P", "b": "coupler.P3" }
        ],
        "drivers": [{ "name": "motor", "target": { "type": "angle", "body": "crank1" }, "law": law }]
    })
}

/// Driven at θ = θ₀ + ω₀ t + ½ α t²:
/// - T = ½ (3 m_c ℓ²/3 + m_b ℓ²) θ̇² (the coupler translates on a circle of radius ℓ) and
///   V = (3 m_c/2 + m_b) g ℓ sin θ, so the motor's torque is
///   τ = (m_c + m_b) ℓ² θ̈ + (3 m_c/2 + m_b) g ℓ cos θ;
/// - the ground pins' reactions sum to Σ m (a_G − g): with e = (cos θ, sin θ),
///   e' = (−sin θ, cos θ) and a = θ̈ e' − θ̇² e, Σ R = (3 m_c/2 + m_b) ℓ a + (3 m_c + m_b) g ŷ;
/// - every body balances (ΣF = m a_G, ΣM_G = I_G α) with the reactions of the report;
/// - the cranks' axial forces carry the one self-stress f = (1, −2, 1) (coupler balance
///   along e and in moment), and minimum-norm multipliers are orthogonal to it:
///   Σ f_k (G_k − C_k)·e = 0, G_k and C_k the forces of the ground and coupler pins on crank k.
#[test]
fn a_parallelogram_with_a_redundant_crank_has_the_hand_torque_and_reactions() {
    let th0 = 0.7;
    let (w0, al) = (1.5, -2.0);
    let v = parallelogram(th0, json!({ "type": "acceleration", "rate": w0, "accel": al }));
    let s = load(&v);
    assert_eq!(s.structure.redundant, 1, "{:?}", s.structure);
    assert_eq!(s.structure.indeterminate, ["O1", "O2", "O3", "P1", "P2", "P3"]);
    for t in [0.0, 0.4] {
        let r = report(&v, t);
        let theta = th0 + w0 * t + 0.5 * al * t * t;
        let w = w0 + al * t;
        let (e, ep) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
        let k = &r["kinetics"];
        let tau = (M_CRANK + M_BAR) * CRANK * CRANK * al + (1.5 * M_CRANK + M_BAR) * G * CRANK * theta.cos();
        close(num(&k["drivers"][0]["effort"]), tau, 1e-9, &format!("t = {t}: motor torque"));
        let acc = [al * ep[0] - w * w * e[0], al * ep[1] - w * w * e[1]];
        let lin = (1.5 * M_CRANK + M_BAR) * CRANK;
        let mut sum = [0.0; 2];
        for j in ["O1", "O2", "O3"] {
            let f = v2(&reaction(&r, j)["force"]);
            sum = [sum[0] + f[0], sum[1] + f[1]];
        }
        close(sum[0], lin * acc[0], 1e-9, &format!("t = {t}: Σ R_x"));
        close(sum[1], lin * acc[1] + (3.0 * M_CRANK + M_BAR) * G, 1e-9, &format!("t = {t}: Σ R_y"));
        newton_euler(&r);
        let self_stress = [1.0, -2.0, 1.0];
        let mut dot = 0.0;
        let mut axial = 0.0f64;
        for (kk, f) in self_stress.iter().enumerate() {
            let gk = v2(&reaction(&r, &format!("O{}", kk + 1))["force"]);
            let ck = v2(&reaction(&r, &format!("P{}", kk + 1))["force"]);
            dot += f * ((gk[0] - ck[0]) * e[0] + (gk[1] - ck[1]) * e[1]);
            axial = axial.max((gk[0] * e[0] + gk[1] * e[1]).abs());
        }
        assert!(dot.abs() < 1e-9 * axial.max(1.0), "t = {t}: the multipliers are not the minimum-norm ones ({dot})");
        assert_eq!(k["indeterminate"], json!(["O1", "O2", "O3", "P1", "P2", "P3"]));
        let warn = r["warnings"].as_array().expect("warnings").iter().filter_map(Value::as_str).collect::<Vec<_>>().join("\n");
        assert!(warn.contains("statically indeterminate") && warn.contains("O1, O2, O3, P1, P2, P3"), "{warn}");
    }
}

/// ΣF = m a_G and ΣM_G = I_G α for every body, from the report's reactions (each on its
/// first body, the opposite on its second) and its `loads` (weights, driver efforts).
fn newton_euler(r: &Value) {
    let k = &r["kinetics"];
    for (name, b) in r["bodies"].as_object().expect("bodies") {
        let mp = &k["bodies"][name];
        let (m, ig) = (num(&mp["mass"]), num(&mp["inertia"]));
        let gpos = v2(&b["position"]);
        let (mut f, mut mo) = ([0.0; 2], 0.0);
        let mut add = |force: [f64; 2], at: [f64; 2], couple: f64, sign: f64| {
            f = [f[0] + sign * force[0], f[1] + sign * force[1]];
            mo += sign * ((at[0] - gpos[0]) * force[1] - (at[1] - gpos[1]) * force[0] + couple);
        };
        for x in k["reactions"].as_array().expect("reactions") {
            let sign = if x["bodies"][0] == name.as_str() {
                1.0
            } else if x["bodies"][1] == name.as_str() {
                -1.0
            } else {
                continue;
            };
            add(v2(&x["force"]), v2(&x["point"]), num(&x["couple"]), sign);
        }
        for l in k["loads"].as_array().expect("loads").iter().filter(|l| l["body"] == name.as_str()) {
            add(v2(&l["force"]), v2(&l["point"]), num(&l["couple"]), 1.0);
        }
        let a = v2(&b["acceleration"]);
        let scale = m * G + f[0].abs() + f[1].abs();
        assert!((f[0] - m * a[0]).abs() < 1e-9 * scale && (f[1] - m * a[1]).abs() < 1e-9 * scale, "{name}: ΣF {f:?} != m a {:?}", [m * a[0], m * a[1]]);
        let alpha = num(&b["alpha"]);
        assert!((mo - ig * alpha).abs() < 1e-9 * (scale + ig * alpha.abs()), "{name}: ΣM_G {mo} != I α {}", ig * alpha);
    }
}
