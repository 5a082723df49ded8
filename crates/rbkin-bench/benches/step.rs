//! Criterion bench of one 1/240 s step (`Simulator::advance` to the next multiple of dt)
//! of the WORKLOADS.md four-bar and the 8- and 128-link chains.
//!
//! `cargo bench -p rbkin-bench --bench step`
//!
//! The simulation restarts from rest every 10 s of simulated time, so the bench samples
//! the same motion the `workloads` binary runs. The chains get slower as they fall (more
//! substeps per step), so where a bench covers only the start of the run (the 128-link
//! chain: it prints how far it got) its figure is below the full-run median of the
//! `workloads` binary.
//!
//! `parts/…` time the pieces a step is made of, at the state 1 s into the run: one
//! `Kinetics::solve` (q̈ and λ from the augmented system: one right-hand side of the
//! integrator, seven per Dormand–Prince substep) and one velocity projection
//! (`Kinematics::velocity`, once per substep).

use criterion::{criterion_group, criterion_main, Criterion};
use rbkin_bench::{Workload, DT, STEPS};
use rbkin_core::dynamics::Kinetics;
use rbkin_core::simulate::{SimOptions, Simulator};
use std::hint::black_box;
use std::time::Duration;

fn step_bench(c: &mut Criterion, w: &Workload) {
    let model = w.model().expect("scene loads");
    let fresh = || Simulator::new(&model, SimOptions::default()).expect("simulator starts");
    let mut sim = fresh();
    let (mut k, mut total) = (0usize, 0usize);
    let mut g = c.benchmark_group("step");
    if w.rods.len() > 32 {
        // Tens of ms per step: criterion's minimum of 10 samples, over about 20 s.
        g.sample_size(10).measurement_time(Duration::from_secs(20));
    }
    g.bench_function(&w.name, |b| {
        b.iter(|| {
            if k == STEPS {
                sim = fresh();
                k = 0;
            }
            k += 1;
            total += 1;
            sim.advance(k as f64 * DT).expect("steps");
            black_box(&sim.q);
        })
    });
    g.finish();
    eprintln!(
        "step/{}: {total} steps benched ({} full 10 s runs, then up to t = {:.2} s)",
        w.name,
        total / STEPS,
        (total % STEPS) as f64 * DT
    );
}

fn parts_bench(c: &mut Criterion, w: &Workload) {
    let model = w.model().expect("scene loads");
    let mut sim = Simulator::new(&model, SimOptions::default()).expect("simulator starts");
    sim.advance(1.0).expect("runs to 1 s");
    let (q, qd, t) = (sim.q.clone(), sim.qd.clone(), sim.t);
    let mut kin = Kinetics::new(&model);
    c.bench_function(&format!("parts/{} kinetics solve", w.name), |b| b.iter(|| black_box(kin.solve(black_box(&q), &qd, t).expect("solves"))));
    let mut v = qd.clone();
    c.bench_function(&format!("parts/{} velocity projection", w.name), |b| {
        b.iter(|| {
            v.copy_from_slice(&qd);
            black_box(kin.kinematics().velocity(black_box(&q), &mut v, t).expect("solves"))
        })
    });
}

fn all(c: &mut Criterion) {
    step_bench(c, &Workload::four_bar());
    step_bench(c, &Workload::chain(8));
    step_bench(c, &Workload::chain(128));
    parts_bench(c, &Workload::four_bar());
    parts_bench(c, &Workload::chain(8));
    parts_bench(c, &Workload::chain(128));
}

criterion_group!(benches, all);
criterion_main!(benches);
