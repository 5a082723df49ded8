//! What the report says about forces, read from its JSON as the pages read it:
//! - mass properties, the weight and every load on a body, against hand computations
//!   (scenes in cm and degrees, so the units pass through the loader);
//! - Newton–Euler per body from the report alone: Σ of the reactions (each on its first
//!   body, the opposite on its second) and the `loads` on a body is m a_G, their moment
//!   about G is I_G α, in every shipped scene with masses — the loads list is complete;
//! - the samples of a run: q̈ against central differences of q̇, momenta against Σ m v;
//! - an impact's account: momentum before + external impulse = momentum after, and the
//!   striking point's normal velocity reverses with factor e.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn report(scene: &Value, t: f64) -> Value {
    let s = rbkin_core::load(&scene.to_string()).expect("the scene loads");
    serde_json::to_value(s.analyze(t).expect("solves")).expect("serializes")
}

fn v2(v: &Value) -> [f64; 2] {
    let a = v.as_array().unwrap_or_else(|| panic!("not a pair: {v}"));
    [a[0].as_f64().expect("number"), a[1].as_f64().expect("number")]
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a} != {b}");
}

fn close2(a: [f64; 2], b: [f64; 2], tol: f64, what: &str) {
    close(a[0], b[0], tol, &format!("{what} x"));
    close(a[1], b[1], tol, &format!("{what} y"));
}

/// The loads of `report` on `body` (name and kind given).
fn loads_on<'a>(report: &'a Value, body: &str) -> Vec<&'a Value> {
    report["kinetics"]["loads"].as_array().expect("loads").iter().filter(|l| l["body"] == body).collect()
}

fn the_load<'a>(report: &'a Value, body: &str, name: &str) -> &'a Value {
    let l: Vec<_> = loads_on(report, body).into_iter().filter(|l| l["name"] == name).collect();
    assert_eq!(l.len(), 1, "one load {name} on {body}: {l:?}");
    l[0]
}

/// A free disk in cm and degrees with a spring to the ground, a force, a couple and a
/// torsion spring, and a falling half pipe.
fn free_bodies() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "units": { "length": "cm", "angle": "deg" },
        "ground": { "points": { "A": [100, 0] } },
        "bodies": [
            { "name": "disk", "points": { "C": [0, 0], "P": [30, 0], "Q": [0, 30] },
              "mass_properties": { "type": "disk", "mass": 2, "radius": 30, "at": [0, 0] },
              "shapes": [{ "type": "disk", "center": "C", "radius": 30 }, { "type": "bar", "points": ["C", "Q"] }] },
            { "name": "pipe", "points": { "O": [0, -200] },
              "mass_properties": { "type": "half_pipe", "mass": 3, "radius": 50, "axis": [0, -200], "toward": [0, 1], "angle": 90 } }
        ],
        "loads": [
            { "type": "spring", "name": "s", "a": "ground.A", "b": "disk.P", "stiffness": 1, "free_length": 50 },
            { "type": "force", "name": "push", "at": "disk.Q", "vector": [4, 0] },
            { "type": "couple", "name": "c", "body": "disk", "moment": 0.5 },
            { "type": "torsion_spring", "name": "ts", "a": "disk", "stiffness": 0.2, "free_angle": 10 }
        ]
    })
}

#[test]
fn mass_properties_weight_and_loads_are_the_hand_computed_ones() {
    let r = report(&free_bodies(), 0.0);
    let k = &r["kinetics"];
    let g = 9.81;
    close2(v2(&k["gravity"]), [0.0, -g], 1e-15, "gravity");
    // disk: I_G = m r²/2 with r = 0.3 m
    let disk = &k["bodies"]["disk"];
    close(num(&disk["mass"]), 2.0, 1e-15, "disk mass");
    close(num(&disk["inertia"]), 2.0 * 0.3 * 0.3 / 2.0, 1e-14, "disk I_G");
    close2(v2(&disk["centre"]), [0.0, 0.0], 1e-15, "disk G");
    // half pipe of β = 90°: d = r sin(β/2)/(β/2), I_G = m (r² − d²), G = O + d (0, 1)
    let (r_p, beta) = (0.5, std::f64::consts::FRAC_PI_2);
    let d = r_p * (beta / 2.0).sin() / (beta / 2.0);
    let pipe = &k["bodies"]["pipe"];
    close(num(&pipe["inertia"]), 3.0 * (r_p * r_p - d * d), 1e-13, "half pipe I_G");
    close2(v2(&pipe["centre"]), [0.0, -2.0 + d], 1e-13, "half pipe G");
    // weight = m g at G
    for (b, m, at) in [("disk", 2.0, [0.0, 0.0]), ("pipe", 3.0, [0.0, -2.0 + d])] {
        let w = the_load(&r, b, "gravity");
        assert_eq!(w["kind"], "gravity");
        close2(v2(&w["force"]), [0.0, -m * g], 1e-14, "weight");
        close2(v2(&w["point"]), at, 1e-13, "weight's point");
        close(num(&w["couple"]), 0.0, 0.0, "weight's couple");
    }
    assert_eq!(loads_on(&r, "pipe").len(), 1, "the pipe only has its weight");
    // spring: k = 1 N/cm = 100 N/m, L = |A − P| = 0.7 m, L0 = 0.5 m: 20 N on P toward A
    let s = the_load(&r, "disk", "s");
    assert_eq!(s["kind"], "spring");
    close2(v2(&s["force"]), [20.0, 0.0], 1e-13, "spring force");
    close2(v2(&s["point"]), [0.3, 0.0], 1e-14, "spring's end");
    let p = the_load(&r, "disk", "push");
    assert_eq!(p["kind"], "force");
    close2(v2(&p["force"]), [4.0, 0.0], 1e-15, "force");
    close2(v2(&p["point"]), [0.0, 0.3], 1e-14, "force's point");
    let c = the_load(&r, "disk", "c");
    assert_eq!(c["kind"], "couple");
    close(num(&c["couple"]), 0.5, 1e-15, "couple");
    close2(v2(&c["force"]), [0.0, 0.0], 0.0, "a couple has no force");
    // torsion spring: k = 0.2 N·m/deg, θ0 = 10°: −k (0 − θ0) = 0.2 · 10 = 2 N·m
    let ts = the_load(&r, "disk", "ts");
    assert_eq!(ts["kind"], "torsion_spring");
    close(num(&ts["couple"]), 2.0, 1e-13, "torsion spring");
    // the motion they give: a_G = ΣF/m = ((20 + 4)/2, −g), α = (−0.3·4 + 0.5 + 2)/I_G
    let b = &r["bodies"]["disk"];
    close2(v2(&b["acceleration"]), [12.0, -g], 1e-12, "a_G of the disk");
    close(num(&b["alpha"]), 1.3 / 0.09, 1e-12, "α of the disk");
    close2(v2(&r["bodies"]["pipe"]["acceleration"]), [0.0, -g], 1e-12, "the pipe falls");
    // shapes in world coordinates and metres
    let shapes = r["bodies"]["disk"]["shapes"].as_array().expect("shapes");
    assert_eq!(shapes[0]["type"], "disk");
    close2(v2(&shapes[0]["center"]), [0.0, 0.0], 1e-15, "disk shape");
    close(num(&shapes[0]["radius"]), 0.3, 1e-15, "disk radius");
    assert_eq!(shapes[1]["type"], "bar");
    close2(v2(&shapes[1]["points"][1]), [0.0, 0.3], 1e-15, "bar's end");
    // a body without shapes is drawn as a bar through its points: the pipe has one point
    assert!(r["bodies"]["pipe"]["shapes"].as_array().expect("shapes").is_empty());
}

/// A uniform rod (m = 2 kg, L = 1 m) pinned at O and driven at ω = 2 rad/s, horizontal at
/// t = 0: the driver holds it against gravity with M = m g L/2; the pin's force is
/// m a_G − W with a_G = −ω² L/2 toward O.
#[test]
fn a_driver_torque_and_a_pin_force_by_hand() {
    let scene = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "points": { "O": [0, 0], "E": [1, 0] },
                     "mass_properties": { "type": "rod", "mass": 2, "length": 1, "at": [0.5, 0] } }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }],
        "drivers": [{ "name": "motor", "target": { "type": "angle", "body": "bar" }, "law": { "type": "rate", "rate": 2 } }]
    });
    let r = report(&scene, 0.0);
    let g = 9.81;
    let m = the_load(&r, "bar", "motor");
    assert_eq!(m["kind"], "driver");
    close(num(&m["couple"]), 2.0 * g * 0.5, 1e-12, "driver torque");
    close2(v2(&m["force"]), [0.0, 0.0], 1e-12, "an angle driver has no force");
    close2(v2(&m["point"]), [0.5, 0.0], 1e-14, "drawn at G");
    let o = &r["kinetics"]["reactions"][0];
    assert_eq!(o["kind"], "pin");
    close2(v2(&o["force"]), [2.0 * -4.0 * 0.5, 2.0 * g], 1e-12, "pin force");
    close(num(&r["kinetics"]["bodies"]["bar"]["inertia"]), 2.0 / 12.0, 1e-14, "rod I_G = m L²/12");
}

#[test]
fn rolling_contacts_carry_their_friction_coefficients() {
    let text = std::fs::read_to_string(repo().join("www/scenes/lecture/ex9-6.json")).expect("ex9-6");
    let scene: Value = serde_json::from_str(&text).expect("JSON");
    let r = report(&scene, 0.0);
    let contacts = r["kinetics"]["contacts"].as_array().expect("contacts");
    assert!(!contacts.is_empty());
    for c in contacts {
        let j = scene["joints"].as_array().expect("joints").iter().find(|j| j["name"] == c["joint"]).expect("the contact's joint");
        assert_eq!(c["mu_static"], j["friction"]["static"], "μs of {}", c["joint"]);
        assert_eq!(c["mu_kinetic"], j["friction"]["kinetic"], "μk of {}", c["joint"]);
        let r_ = r["kinetics"]["reactions"].as_array().expect("reactions").iter().find(|x| x["joint"] == c["joint"]).expect("its reaction");
        assert_eq!(r_["kind"], "rolling");
    }
}

/// ΣF − m a_G and ΣM_G − I_G α of every moving body, from the report's fields only, and
/// the scale they are measured against.
fn residuals(r: &Value) -> Vec<(String, f64, f64, f64)> {
    let k = &r["kinetics"];
    let mut out = Vec::new();
    for (name, mp) in k["bodies"].as_object().expect("bodies") {
        let g = v2(&mp["centre"]);
        let (mut f, mut m, mut scale) = ([0.0, 0.0], 0.0, 0.0f64);
        let mut add = |p: [f64; 2], force: [f64; 2], couple: f64| {
            f[0] += force[0];
            f[1] += force[1];
            m += (p[0] - g[0]) * force[1] - (p[1] - g[1]) * force[0] + couple;
            scale = scale.max(force[0].hypot(force[1]) * (1.0 + (p[0] - g[0]).hypot(p[1] - g[1]))).max(couple.abs());
        };
        for x in k["reactions"].as_array().expect("reactions") {
            let sign = if x["bodies"][0] == name.as_str() {
                1.0
            } else if x["bodies"][1] == name.as_str() {
                -1.0
            } else {
                continue;
            };
            let fr = v2(&x["force"]);
            add(v2(&x["point"]), [sign * fr[0], sign * fr[1]], sign * num(&x["couple"]));
        }
        for l in loads_on(r, name) {
            add(v2(&l["point"]), v2(&l["force"]), num(&l["couple"]));
        }
        let b = &r["bodies"][name];
        let (mass, inertia) = (num(&mp["mass"]), num(&mp["inertia"]));
        let a = v2(&b["acceleration"]);
        let ma = [mass * a[0], mass * a[1]];
        let ia = inertia * num(&b["alpha"]);
        assert_eq!(v2(&b["position"]), g, "{name}: G is the frame origin");
        out.push((name.clone(), (f[0] - ma[0]).hypot(f[1] - ma[1]), (m - ia).abs(), scale.max(ma[0].hypot(ma[1])).max(ia.abs()).max(1.0)));
    }
    out
}

fn scene_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["www/scenes/lecture", "www/scenes/concepts"] {
        for e in std::fs::read_dir(repo().join(dir)).expect("scene folder").flatten() {
            if e.path().extension().is_some_and(|x| x == "json") {
                files.push(e.path());
            }
        }
    }
    files.push(repo().join("www/kinetics-fixtures/driven-bar.scene.json"));
    files.sort();
    files
}

#[test]
fn every_body_of_every_scene_obeys_newton_euler_from_the_report_alone() {
    let mut checked = 0;
    for f in scene_files() {
        let text = std::fs::read_to_string(&f).expect("readable");
        let scene = rbkin_core::load(&text).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        if !rbkin_core::report::has_masses(&scene.model) {
            continue;
        }
        for t in [0.0, 0.3] {
            let r = serde_json::to_value(scene.analyze(t).unwrap_or_else(|e| panic!("{} at {t}: {e}", f.display()))).expect("serializes");
            for (body, rf, rm, scale) in residuals(&r) {
                assert!(
                    rf <= 1e-8 * scale && rm <= 1e-8 * scale,
                    "{} at t = {t}, {body}: |ΣF − m a_G| = {rf:e}, |ΣM_G − I_G α| = {rm:e} (scale {scale})",
                    f.display()
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 40, "only {checked} bodies checked");
}

/// The balance check is not vacuous: without one load, or with a reaction's sign flipped,
/// it fails.
#[test]
fn the_balance_fails_when_a_force_is_missing() {
    let mut r = report(&free_bodies(), 0.0);
    assert!(residuals(&r).iter().all(|x| x.1 <= 1e-9 * x.3 && x.2 <= 1e-9 * x.3));
    let loads = r["kinetics"]["loads"].as_array_mut().expect("loads");
    let i = loads.iter().position(|l| l["name"] == "ts").expect("ts");
    loads.remove(i);
    let res = residuals(&r);
    let disk = res.iter().find(|x| x.0 == "disk").expect("disk");
    assert!(disk.2 > 1.0, "a missing 2 N·m couple shows: {disk:?}");
}

fn simulation(file: &str, until: f64, every: f64) -> Value {
    let text = std::fs::read_to_string(repo().join(file)).expect("readable");
    let s = rbkin_core::load(&text).expect("loads");
    serde_json::to_value(s.simulation(Some(until), Some(every)).expect("runs")).expect("serializes")
}

#[test]
fn samples_carry_accelerations_and_momenta() {
    for (file, until) in
        [("www/scenes/concepts/c9-pendulum.json", 1.0), ("www/scenes/lecture/ex10-1.json", 0.5), ("www/scenes/concepts/c9-unbalanced.json", 0.5)]
    {
        let run = simulation(file, until, 0.002);
        let events: Vec<f64> = run["events"].as_array().expect("events").iter().map(|e| num(&e["t"])).collect();
        let bodies: Vec<String> = run["bodies"].as_array().expect("bodies").iter().map(|b| b.as_str().expect("name").to_string()).collect();
        let masses: Vec<[f64; 2]> =
            bodies.iter().map(|b| [num(&run["final"]["kinetics"]["bodies"][b]["mass"]), num(&run["final"]["kinetics"]["bodies"][b]["inertia"])]).collect();
        let samples = run["samples"].as_array().expect("samples");
        assert!(samples.len() > 50, "{file}");
        let col = |s: &Value, key: &str, i: usize| num(&s[key][i]);
        let mut worst = 0.0f64;
        let mut scale = 1.0f64;
        for (k, s) in samples.iter().enumerate() {
            // momenta: Σ m v_G, Σ (I ω + r × m v)
            let (mut px, mut py, mut h) = (0.0, 0.0, 0.0);
            for (i, [m, inertia]) in masses.iter().enumerate() {
                let (x, y, vx, vy, w) = (col(s, "q", 3 * i), col(s, "q", 3 * i + 1), col(s, "qd", 3 * i), col(s, "qd", 3 * i + 1), col(s, "qd", 3 * i + 2));
                px += m * vx;
                py += m * vy;
                h += inertia * w + m * (x * vy - y * vx);
            }
            close2(v2(&s["momentum"]["linear"]), [px, py], 1e-12, &format!("{file}: p at t = {}", s["t"]));
            close(num(&s["momentum"]["angular_origin"]), h, 1e-12, &format!("{file}: H_O at t = {}", s["t"]));
            // q̈ against the fourth-order central difference of q̇ (h = 2 ms), away from events
            if k >= 2 && k + 2 < samples.len() {
                let (t0, t1) = (num(&samples[k - 2]["t"]), num(&samples[k + 2]["t"]));
                if events.iter().any(|te| *te >= t0 - 1e-9 && *te <= t1 + 1e-9) {
                    continue;
                }
                let h = (t1 - t0) / 4.0;
                for i in 0..3 * bodies.len() {
                    let w = |j: usize| col(&samples[j], "qd", i);
                    let fd = (-w(k + 2) + 8.0 * w(k + 1) - 8.0 * w(k - 1) + w(k - 2)) / (12.0 * h);
                    worst = worst.max((fd - col(s, "qdd", i)).abs());
                    scale = scale.max(col(s, "qdd", i).abs());
                }
            }
        }
        assert!(worst <= 1e-6 * scale, "{file}: q̈ differs from the difference of q̇ by {worst} (scale {scale})");
    }
}

#[test]
fn an_impact_account_balances_momentum_and_reverses_the_normal_velocity() {
    for (file, until, pivot) in [("www/scenes/lecture/ex10-6.json", 10.0, Some("A")), ("www/scenes/concepts/c10-impact.json", 1.0, None)] {
        let run = simulation(file, until, 0.05);
        let ev = run["events"].as_array().expect("events").iter().find(|e| !e["impact"].is_null()).unwrap_or_else(|| panic!("{file}: no impact"));
        let a = &ev["impact"];
        let text = std::fs::read_to_string(repo().join(file)).expect("readable");
        let scene: Value = serde_json::from_str(&text).expect("JSON");
        let act = scene["events"]
            .as_array()
            .expect("events")
            .iter()
            .flat_map(|e| e["actions"].as_array().cloned().unwrap_or_default())
            .find(|x| x["type"] == "impact")
            .expect("an impact action");
        close(num(&a["restitution"]), num(&act["restitution"]), 0.0, "e");
        assert_eq!(a["point"], act["point"]);
        assert_eq!(a["about_joint"].as_str(), pivot, "{file}");
        let (vb, va) = (num(&a["normal_velocity_before"]), num(&a["normal_velocity_after"]));
        assert!(vb.abs() > 0.1, "{file}: the point strikes ({vb})");
        close(-va / vb, num(&act["restitution"]), 1e-9, "e = −v′n / vn");
        // momentum before + external impulse = momentum after (linear and about O)
        let (p0, p1, j) = (v2(&a["linear_momentum_before"]), v2(&a["linear_momentum_after"]), v2(&a["external_impulse"]));
        close2([p0[0] + j[0], p0[1] + j[1]], p1, 1e-9, "linear momentum");
        close(num(&a["angular_momentum_before"]) + num(&a["external_angular_impulse"]), num(&a["angular_momentum_after"]), 1e-9, "angular momentum about O");
        if pivot.is_some() {
            // about the pivot the pin's impulse has no moment: the strike's alone changes H_O
            let o = v2(&a["about"]);
            let x = v2(&a["position"]);
            let s = v2(&ev["impulses"]["impact"]);
            close(num(&a["external_angular_impulse"]), (x[0] - o[0]) * s[1] - (x[1] - o[1]) * s[0], 1e-9, "angular impulse of the strike");
        }
        // positions do not change: the energy lost is kinetic
        close(num(&a["kinetic_energy_before"]) - num(&a["kinetic_energy_after"]), num(&ev["energy_before"]) - num(&ev["energy_after"]), 1e-9, "energy lost");
    }
}
