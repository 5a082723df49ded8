//! Criterion benches of one full kinematic analysis — position (Newton from the previous
//! frame), velocity, acceleration and every instantaneous centre — as a widget does per
//! frame: the driver advances 1/60 s and the mechanism follows.
//!
//! The `study/` benches time `rbkin_core::study` on lecture kinetics scenes: a solve whose
//! every evaluation simulates to an event, a solve at release, and a 100-row sweep of 2-s
//! simulations on every core.
//!
//! The `cycle/…` benches time a whole full-cycle analysis (`Scene::cycle`, 361 samples, every
//! extreme located by root finding) of a four-bar and a slider-crank.
//!
//! `cargo bench -p rbkin-core --bench analysis` (`-- study/` for the studies only, `-- cycle/`
//! for the cycles, `-- statics` for the equilibria and modes).

use criterion::{criterion_group, criterion_main, Criterion};
use rbkin_core::study::{Instant, Study};
use rbkin_core::{ic, Kinematics, Scene, SolveOptions};
use std::hint::black_box;

fn lecture(name: &str) -> Scene {
    let path = format!("{}/../../www/scenes/lecture/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("lecture scene");
    rbkin_core::load(&text).expect("valid scene")
}

/// Offset slider-crank: crank 0.1 m, coupler 0.35 m, block on y = 0.02, crank at 2 rad/s.
fn slider_crank() -> Scene {
    let text = r#"{
      "format": "rbkin-scene", "version": 1,
      "ground": { "points": { "O": [0, 0] }, "lines": { "guide": { "through": [0, 0.02], "direction": [1, 0] } } },
      "bodies": [
        { "name": "crank", "points": { "O": [0, 0], "A": [0.05, 0.08660254037844387] } },
        { "name": "rod", "points": { "A": [0.05, 0.08660254037844387], "B": [0.3888495483, 0.02] } },
        { "name": "block", "points": { "B": [0.3888495483, 0.02] } }
      ],
      "joints": [
        { "type": "pin", "a": "ground.O", "b": "crank.O" },
        { "type": "pin", "a": "crank.A", "b": "rod.A" },
        { "type": "pin", "a": "rod.B", "b": "block.B" },
        { "type": "slider", "point": "block.B", "line": "ground.guide" }
      ],
      "drivers": [ { "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": 2 } } ]
    }"#;
    rbkin_core::load(text).expect("valid scene")
}

/// A chain of `n` bars of 0.1 m from the origin, every joint angle driven harmonically with
/// amplitude 1/n rad, so the tip turns at most about 2 rad/s whatever n (one continuation
/// step per 1/60 s frame, and the cost per frame is the cost of one solve).
pub fn chain(n: usize) -> Scene {
    let c = rbkin_fixtures::Chain { harmonic: true, ..rbkin_fixtures::Chain::straight(n) };
    rbkin_core::load(&rbkin_fixtures::chain(&c).to_string()).expect("valid chain")
}

/// Advances frames of 1/60 s, starting over at `t_max` (before any limit position).
fn frame_bench(c: &mut Criterion, name: &str, scene: &Scene, t_max: f64) {
    let model = &scene.model;
    let mut kin = Kinematics::new(model, SolveOptions::default());
    let mut state = kin.solve_at(model.q0.clone(), &model.qd0, 0.0).expect("solves at t = 0");
    let dt = 1.0 / 60.0;
    c.bench_function(name, |b| {
        b.iter(|| {
            let t = state.t + dt;
            let next = kin.advance(&state, t).expect("solves");
            let centres = ic::all(model, &kin.frames_of(&next));
            black_box(&centres);
            state = next;
            if state.t > t_max {
                state = kin.solve_at(model.q0.clone(), &model.qd0, 0.0).expect("solves at t = 0");
            }
        })
    });
}

/// One full-cycle analysis at the default 361 samples.
fn cycle_bench(c: &mut Criterion, name: &str, scene: &Scene) {
    let opts = rbkin_core::cycle::CycleOptions::default();
    c.bench_function(name, |b| b.iter(|| black_box(scene.cycle(black_box(&opts)).expect("the cycle is analysed"))));
}

fn concept(name: &str) -> Scene {
    let path = format!("{}/../../www/scenes/concepts/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("concept scene");
    rbkin_core::load(&text).expect("valid scene")
}

fn cycles(c: &mut Criterion) {
    cycle_bench(c, "cycle/c8-fourbar crank-rocker", &concept("c8-fourbar"));
    cycle_bench(c, "cycle/c8-slider-crank", &concept("c8-slider-crank"));
    cycle_bench(c, "cycle/offset slider-crank", &slider_crank());
}

fn all(c: &mut Criterion) {
    // The Ex. 8.3 linkage is not a Grashof crank: AB reaches a limit position near t = 0.47 s.
    frame_bench(c, "analysis/ex8-3 four-bar", &lecture("ex8-3"), 0.4);
    let s83 = lecture("ex8-3");
    let mut kin = Kinematics::new(&s83.model, SolveOptions::default());
    let st = kin.solve_at(s83.model.q0.clone(), &s83.model.qd0, 0.0).expect("solves");
    let frames = kin.frames_of(&st);
    c.bench_function("parts/ex8-3 instantaneous centres", |b| b.iter(|| black_box(ic::all(&s83.model, black_box(&frames)))));
    c.bench_function("parts/ex8-3 solve_at (converged guess)", |b| b.iter(|| black_box(kin.solve_at(black_box(st.q.clone()), &st.qd, 0.0).expect("solves"))));
    frame_bench(c, "analysis/slider-crank", &slider_crank(), 10.0);
    frame_bench(c, "analysis/chain-20", &chain(20), 10.0);
    frame_bench(c, "analysis/chain-100", &chain(100), 10.0);
    let c100 = chain(100);
    let mut kin = Kinematics::new(&c100.model, SolveOptions::default());
    let st = kin.solve_at(c100.model.q0.clone(), &c100.model.qd0, 0.0).expect("solves");
    let frames = kin.frames_of(&st);
    c.bench_function("parts/chain-100 instantaneous centres", |b| b.iter(|| black_box(ic::all(&c100.model, black_box(&frames)))));
    c.bench_function("parts/chain-100 solve_at (converged guess)", |b| {
        b.iter(|| black_box(kin.solve_at(black_box(st.q.clone()), &st.qd, 0.0).expect("solves")))
    });
}

/// Inverse problems and parameter studies on lecture kinetics scenes (`rbkin_core::study`).
fn studies(c: &mut Criterion) {
    let text = |name: &str| std::fs::read_to_string(format!("{}/../../www/scenes/lecture/{name}.json", env!("CARGO_MANIFEST_DIR"))).expect("lecture scene");
    // Ex. 10.1: the couple M on leg 1 for which the legs turn at 3 rad/s when θ reaches 45°
    // (each evaluation simulates to the event).
    let ex101 = Study::new(&text("ex10-1"), "/loads/0/moment", Instant::Event("theta 45".into())).expect("study");
    c.bench_function("study/solve ex10-1 couple for omega at 45 deg", |b| {
        b.iter(|| black_box(ex101.solve("bodies/leg1/omega", 3.0, [10.0, 60.0], &mut |_| true).expect("solves")))
    });
    // Ex. 9.1 at release: the couple for which pin C pulls the plate 400 N to the left.
    let ex91 = Study::new(&text("ex9-1"), "/loads/0/moment", Instant::Time(0.0)).expect("study");
    c.bench_function("study/solve ex9-1 couple for a pin force at release", |b| {
        b.iter(|| black_box(ex91.solve("kinetics/reactions/C/force/x", -400.0, [0.0, 1000.0], &mut |_| true).expect("solves")))
    });
    // Ex. 9.2: the pulley's ω after 2 s of motion, over 100 pulley masses, on every core.
    let ex92 = Study::new(&text("ex9-2"), "/bodies/0/mass", Instant::Time(2.0)).expect("study");
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let paths = ["bodies/pulley/omega".to_string()];
    for n in [1, threads] {
        c.bench_function(&format!("study/sweep ex9-2 100 x 2 s simulations ({n} threads)"), |b| {
            b.iter(|| black_box(ex92.sweep(&paths, 3.0, 9.0, 99, n, &|_, _| true).expect("sweeps")))
        });
    }
}

criterion_group!(benches, all, cycles, statics);
criterion_group! {
    name = study_benches;
    config = Criterion::default().sample_size(10);
    targets = studies
}
criterion_main!(benches, study_benches);

/// Statics: every equilibrium of a scene (starts, Newton, stability, reactions) and the
/// modes about the stable one, for the concept scene's pendulum (one free coordinate) and
/// a double pendulum of two point masses (two).
fn statics(c: &mut Criterion) {
    let text = std::fs::read_to_string(format!("{}/../../www/scenes/concepts/c9-pendulum.json", env!("CARGO_MANIFEST_DIR"))).expect("concept scene");
    let pendulum = rbkin_core::load(&text).expect("valid scene");
    let double = rbkin_core::load(
        r#"{ "format": "rbkin-scene", "version": 1,
      "ground": { "points": { "O": [0, 0] } },
      "bodies": [
        { "name": "upper", "position": [0, -0.5], "points": { "O": [0, 0], "A": [0, -0.5] }, "mass": 1 },
        { "name": "lower", "position": [0, -1], "points": { "A": [0, -0.5], "B": [0, -1] }, "mass": 1 } ],
      "joints": [ { "type": "pin", "a": "upper.O", "b": "ground.O" }, { "type": "pin", "a": "lower.A", "b": "upper.A" } ] }"#,
    )
    .expect("valid scene");
    for (name, s) in [("c9-pendulum", &pendulum), ("double pendulum", &double)] {
        c.bench_function(&format!("statics/{name} equilibria"), |b| b.iter(|| black_box(rbkin_core::statics::equilibria(&s.model).expect("equilibria"))));
        c.bench_function(&format!("statics/{name} modes"), |b| b.iter(|| black_box(rbkin_core::statics::modes(&s.model, None).expect("modes"))));
    }
}
