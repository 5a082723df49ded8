//! Criterion bench of one 1/240 s step (`Simulator::advance` to the next multiple of dt)
//! of the WORKLOADS.md four-bar and the 8- and 128-link chains, by each integrator.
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
//! right-hand side of the integrator (`Kinetics::accel_into`: q̈ from the Schur complement,
//! six per Dormand–Prince substep), one projection onto the constraints
//! (`Kinetics::project_into`, once per substep) and, for comparison, one public
//! `Kinetics::solve` (q̈, λ and every reaction, as reports use it).
//!
//! `step/…` runs each workload with both methods, as the `workloads` binary does:
//! Dormand–Prince with `rbkin_bench::bench_options()` (rtol 1e-8) and the midpoint method
//! with `rbkin_bench::midpoint_options()` (one step per 1/240 s, Newton tolerance 1e-10); `parts/…` are the
//! Dormand–Prince pieces.

use criterion::{criterion_group, criterion_main, Criterion};
use rbkin_bench::{Workload, DT, STEPS};
use rbkin_core::dynamics::Kinetics;
use rbkin_core::simulate::{SimOptions, Simulator};
use std::hint::black_box;
use std::time::Duration;

fn step_bench(c: &mut Criterion, w: &Workload, method: &str, opts: SimOptions) {
    let model = w.model().expect("scene loads");
    let fresh = || Simulator::new(&model, opts.clone()).expect("simulator starts");
    let mut sim = fresh();
    let (mut k, mut total) = (0usize, 0usize);
    let mut g = c.benchmark_group("step");
    if w.rods.len() > 32 {
        // Milliseconds per step: fewer samples, over about 20 s.
        g.sample_size(20).measurement_time(Duration::from_secs(20));
    }
    g.bench_function(format!("{} {method}", w.name), |b| {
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
    eprintln!("step/{} {method}: {total} steps benched ({} full 10 s runs, then up to t = {:.2} s)", w.name, total / STEPS, (total % STEPS) as f64 * DT);
}

fn parts_bench(c: &mut Criterion, w: &Workload) {
    let model = w.model().expect("scene loads");
    let mut sim = Simulator::new(&model, rbkin_bench::bench_options()).expect("simulator starts");
    sim.advance(1.0).expect("runs to 1 s");
    let (q, qd, t) = (sim.q.clone(), sim.qd.clone(), sim.t);
    let mut kin = Kinetics::new(&model);
    let n = q.len();
    let (mut qdd, mut lp, mut rates, mut cp) =
        (vec![0.0; n], vec![0.0; model.loads.len()], vec![[0.0; 3]; model.loads.len()], vec![0.0; model.constraints.len()]);
    c.bench_function(&format!("parts/{} right-hand side", w.name), |b| {
        // A new time each call, so the factorization is not reused from the previous call.
        let mut k = 0u64;
        b.iter(|| {
            k += 1;
            let tk = t + (k % 2) as f64 * 1e-9;
            black_box(kin.accel_into(black_box(&q), &qd, tk, &mut qdd, &mut lp, &mut rates, &mut cp).expect("solves"))
        })
    });
    c.bench_function(&format!("parts/{} projection", w.name), |b| {
        let (mut qp, mut vp) = (q.clone(), qd.clone());
        b.iter(|| {
            qp.copy_from_slice(&q);
            vp.copy_from_slice(&qd);
            black_box(kin.project_into(black_box(&mut qp), &mut vp, t).expect("projects"))
        })
    });
    c.bench_function(&format!("parts/{} kinetics solve", w.name), |b| b.iter(|| black_box(kin.solve(black_box(&q), &qd, t).expect("solves"))));
}

fn all(c: &mut Criterion) {
    for w in [Workload::four_bar(), Workload::chain(8), Workload::chain(128)] {
        step_bench(c, &w, "dormand-prince", rbkin_bench::bench_options());
        step_bench(c, &w, "midpoint", rbkin_bench::midpoint_options());
    }
    parts_bench(c, &Workload::four_bar());
    parts_bench(c, &Workload::chain(8));
    parts_bench(c, &Workload::chain(128));
}

criterion_group!(benches, all);
criterion_main!(benches);
