//! The simulation's work budget: a run ends with `SolveError::TooMuchWork` once it has
//! taken more substeps than `WORK_ALLOWANCE + max_substeps_per_second · t`, so that no scene
//! keeps a page or the CLI busy for minutes; ordinary stiff motion stays well inside it.
//!
//! The budget is counted in substeps, not seconds, so these tests are deterministic.

use rbkin_core::simulate::{run, SimOptions, Simulator, WORK_ALLOWANCE};
use rbkin_core::{load, Scene, SolveError};
use serde_json::{json, Value};

fn scene(v: &Value) -> Scene {
    load(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

/// Example 10.4's carriage on two rolling disks, with one disk's axle point drawn 1000 m
/// above its centre: assembling moves that disk so its mass centre hangs 1000 m below the
/// axle. The motion is slow, but the mass matrix is so ill-conditioned (disk radius 0.075 m
/// against a 1000 m arm) that rounding noise in the accelerations holds the error control
/// below a microsecond; without the budget this run took 3.8 million substeps (20 s).
fn carriage_with_a_far_point() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [
            { "name": "carriage", "position": [0, 0.15],
              "points": { "O1": [-0.3, 0.075], "O2": [0.3, 0.075], "P": [-0.4, 0.15] },
              "mass_properties": { "type": "plate", "mass": 6, "width": 0.8, "height": 0.1 } },
            { "name": "disk1", "position": [-0.3, 0.075], "points": { "O": [-0.3, 0.075] },
              "mass_properties": { "type": "disk", "mass": 4, "radius": 0.075 } },
            { "name": "disk2", "position": [0.3, 0.075], "points": { "O": [0.3, 1000] },
              "mass_properties": { "type": "disk", "mass": 4, "radius": 0.075 } }
        ],
        "joints": [
            { "type": "pin", "name": "axle1", "a": "carriage.O1", "b": "disk1.O" },
            { "type": "pin", "name": "axle2", "a": "carriage.O2", "b": "disk2.O" },
            { "type": "rolling", "name": "contact1", "wheel": { "center": "disk1.O", "radius": 0.075 }, "line": "ground.floor" },
            { "type": "rolling", "name": "contact2", "wheel": { "center": "disk2.O", "radius": 0.075 }, "line": "ground.floor" }
        ],
        "loads": [ { "type": "force", "name": "P", "at": "carriage.P", "vector": [-10, 0] } ],
        "simulation": { "until": 2.5 }
    })
}

#[test]
fn an_ill_conditioned_run_ends_with_a_clear_error_inside_its_budget() {
    let s = scene(&carriage_with_a_far_point());
    let opts = SimOptions::default();
    let per_second = opts.max_substeps_per_second;
    let mut sim = Simulator::new(&s.model, opts).expect("starts");
    let err = sim.advance(2.5).expect_err("the budget ends the run");
    let SolveError::TooMuchWork { t, substeps, held_by, .. } = &err else { panic!("not a work-budget error: {err}") };
    // It stopped as soon as the budget was spent, not later.
    assert!(*substeps as f64 <= WORK_ALLOWANCE as f64 + per_second * t + 1.0, "{substeps} substeps by t = {t}");
    assert_eq!(*substeps, sim.stats.substeps);
    let msg = err.to_string();
    assert!(msg.starts_with("simulation step:"), "{msg}");
    assert!(msg.contains("per simulated second") && msg.contains("ill-conditioned"), "{msg}");
    // The coordinate named belongs to one of the coupled bodies.
    assert!(["carriage", "disk1", "disk2"].iter().any(|b| held_by.ends_with(b)), "{held_by}");
}

/// Example 10.1's platform given a mass of 1e-6 kg and drawn 3 m above its legs (one of the
/// fuzzer's slow inputs): a feather joined to 6 kg legs; the step falls below a microsecond.
#[test]
fn a_feather_on_heavy_legs_ends_with_a_clear_error_inside_its_budget() {
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "A1": [0, 0], "A2": [0.45, 0] } },
        "bodies": [
            { "name": "leg1", "position": [0, 0.225], "points": { "A1": [0, 0], "B1": [0, 0.45] },
              "mass_properties": { "type": "rod", "mass": 6, "length": 0.45 } },
            { "name": "leg2", "position": [0.45, 0.225], "points": { "A2": [0.45, 0], "B2": [0.45, 0.45] },
              "mass_properties": { "type": "rod", "mass": 6, "length": 0.45 } },
            { "name": "platform", "position": [0.225, 3.475], "points": { "B1": [0, 3.45], "B2": [0.45, 3.45] },
              "mass_properties": { "type": "plate", "mass": 1e-6, "width": 0.55, "height": 0.05 } }
        ],
        "joints": [
            { "type": "pin", "a": "leg1.A1", "b": "ground.A1" },
            { "type": "pin", "a": "leg2.A2", "b": "ground.A2" },
            { "type": "pin", "a": "leg1.B1", "b": "platform.B1" },
            { "type": "pin", "a": "leg2.B2", "b": "platform.B2" }
        ],
        "loads": [ { "type": "couple", "name": "M", "body": "leg1", "moment": 18 } ],
        "simulation": { "until": 1.0 }
    });
    let s = scene(&v);
    let opts = SimOptions::default();
    let per_second = opts.max_substeps_per_second;
    match run(&s.model, 1.0, 0.0, opts) {
        Ok((samples, sim)) => {
            // Finishing is fine too, as long as it stayed inside the budget.
            assert!(sim.stats.substeps as f64 <= WORK_ALLOWANCE as f64 + per_second * 1.0, "{:?}", sim.stats);
            assert!(samples.iter().all(|x| x.q.iter().all(|v| v.is_finite())));
        }
        Err(e @ (SolveError::TooMuchWork { .. } | SolveError::Stiff { .. })) => {
            assert!(e.to_string().starts_with("simulation step:"), "{e}");
        }
        Err(e) => panic!("an unexpected error: {e}"),
    }
}

/// A stiff but ordinary spring stays inside the budget and keeps its closed form: a 10 g
/// block on a smooth horizontal guide, tied by a 2.5 kN/m spring to a wall, released from
/// 1 mm of stretch: x(t) = A cos ωt with ω = √(k/m) = 500 rad/s (a period of 12.6 ms).
/// At the default tolerances a run takes some 45 substeps per radian of the oscillation.
#[test]
fn a_stiff_spring_runs_inside_the_budget_and_keeps_its_closed_form() {
    let (m, k, a): (f64, f64, f64) = (0.01, 2.5e3, 1e-3);
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "gravity": [0, 0],
        "ground": { "points": { "W": [0, 0] }, "lines": { "guide": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [
            { "name": "block", "position": [0.1 + a, 0], "points": { "P": [0.1 + a, 0] },
              "mass_properties": { "type": "point", "mass": m } }
        ],
        "joints": [ { "type": "slider", "point": "block.P", "line": "ground.guide" } ],
        "loads": [ { "type": "spring", "name": "s", "a": "ground.W", "b": "block.P", "stiffness": k, "free_length": 0.1 } ],
        "simulation": { "until": 0.05 }
    });
    let s = scene(&v);
    let opts = SimOptions::default();
    let per_second = opts.max_substeps_per_second;
    let (samples, sim) = run(&s.model, 0.05, 0.0, opts).expect("an ordinary stiff spring simulates");
    let w = (k / m).sqrt();
    for x in &samples {
        let exact = 0.1 + a * (w * x.t).cos();
        assert!((x.q[0] - exact).abs() <= 1e-9, "x({}) = {} against {exact}", x.t, x.q[0]);
    }
    // Inside, with room: at most half of what the budget allows over the run.
    assert!((sim.stats.substeps as f64) < 0.5 * (WORK_ALLOWANCE as f64 + per_second * 0.05), "{:?}", sim.stats);
}

/// A lower budget is the caller's to set: the same spring under a budget it cannot meet
/// ends with the error, at the substep the budget names.
#[test]
fn a_callers_budget_is_kept_to_the_substep() {
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "bar", "position": [0.5, 0], "points": { "O": [0, 0] },
                      "mass_properties": { "type": "rod", "mass": 1, "length": 1 } } ],
        "joints": [ { "type": "pin", "a": "bar.O", "b": "ground.O" } ],
        "simulation": { "until": 200 }
    });
    let s = scene(&v);
    // A pendulum's run takes a few hundred substeps per second; allow 10.
    let opts = SimOptions { max_substeps_per_second: 10.0, ..SimOptions::default() };
    let mut sim = Simulator::new(&s.model, opts).expect("starts");
    let err = sim.advance(200.0).expect_err("over budget");
    let SolveError::TooMuchWork { t, substeps, .. } = err else { panic!("{err}") };
    // The check before each substep: it stops at the first count that reaches the budget.
    let allowed = WORK_ALLOWANCE as f64 + 10.0 * t;
    assert!(substeps as f64 >= allowed && (substeps as f64) < allowed + 1.0, "{substeps} substeps at t = {t}");
}

/// `advance_while` pauses between substeps and goes on with the very steps one call takes:
/// on scenes with a slide → roll switch (c9-roll-slide), impacts (c10-impact, Ex. 10.6), a
/// spring (c10-spring-bar) and a pendulum, a run paused at every chance ends in the same
/// state, bit for bit, with the same events at the same times.
#[test]
fn a_run_in_parts_takes_the_steps_of_one_run() {
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["concepts/c9-roll-slide", "concepts/c10-impact", "concepts/c10-spring-bar", "concepts/c9-pendulum", "lecture/ex10-6"] {
        let text = std::fs::read_to_string(here.join(format!("../../www/scenes/{name}.json"))).expect("a shipped scene");
        let s = load(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let until = s.model.duration;
        let mut one = Simulator::new(&s.model, SimOptions::default()).expect("starts");
        one.advance(until).expect("runs");
        let mut parts = Simulator::new(&s.model, SimOptions::default()).expect("starts");
        let mut calls = 0;
        while !parts.advance_while(until, &mut || false).expect("runs") {
            calls += 1;
        }
        // Every call but the last ran CHUNK_SUBSTEPS substeps.
        assert_eq!(calls, (one.stats.substeps as usize - 1) / rbkin_core::simulate::CHUNK_SUBSTEPS, "{name}: {:?}", one.stats);
        assert_eq!(parts.t, one.t, "{name}");
        let (a, b) = (parts.sample().expect("sample"), one.sample().expect("sample"));
        assert_eq!(a.q, b.q, "{name}");
        assert_eq!(a.qd, b.qd, "{name}");
        let times = |sim: &Simulator| sim.events.iter().map(|e| (e.name.clone(), e.t)).collect::<Vec<_>>();
        assert_eq!(times(&parts), times(&one), "{name}");
        assert_eq!(parts.stats.substeps, one.stats.substeps, "{name}");
    }
}

/// A scene may state its own budget (`simulation.max_substeps_per_second`): the ill-conditioned
/// carriage given three times the default budget is stopped by that budget (later, after
/// more substeps), and a budget that is not a positive number is refused at its JSON path.
#[test]
fn a_scene_states_its_own_budget() {
    let mut v = carriage_with_a_far_point();
    let s = scene(&v);
    let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
    let SolveError::TooMuchWork { t: t_default, substeps: n_default, .. } = sim.advance(2.5).expect_err("over budget") else { panic!("not the budget") };
    v["simulation"]["max_substeps_per_second"] = json!(3e5);
    let s = scene(&v);
    let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
    let SolveError::TooMuchWork { t, substeps, per_second, .. } = sim.advance(2.5).expect_err("over budget") else { panic!("not the budget") };
    assert_eq!(per_second, 3e5);
    assert!(substeps as f64 >= WORK_ALLOWANCE as f64 + 3e5 * t, "{substeps} substeps by {t} s");
    assert!(t > t_default && substeps > n_default, "stopped at {t} s after {substeps} substeps; with the default at {t_default} s after {n_default}");
    v["simulation"]["max_substeps_per_second"] = json!(-3);
    let e = load(&v.to_string()).expect_err("refused");
    assert!(e.problems.iter().any(|p| p.path == "$.simulation.max_substeps_per_second"), "{e}");
}
