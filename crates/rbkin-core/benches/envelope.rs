//! Criterion benches of the simulator's linear solver, [`rbkin_core::linalg::Envelope`], on
//! the Schur complements of an N-link pin chain (N = 8, 32, 128): the unsymmetric LU of the
//! midpoint method's Newton matrix J₁ W J̄ᵀ (`factor_lu`), the symmetric J W Jᵀ
//! (`factor`), and one solve with each.
//!
//! `cargo bench -p rbkin-core --bench envelope`

use criterion::{criterion_group, criterion_main, Criterion};
use rbkin_core::constraint::Row;
use rbkin_core::linalg::Envelope;
use rbkin_core::model::BodyId;
use std::hint::black_box;

/// Deterministic numbers in [−1, 1).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// The two rows of each pin of an `n`-link chain (pin k between bodies k + 1 and k, the
/// first to the ground), with arms of up to 0.05 m in random directions.
fn chain(n: usize, seed: &mut u64) -> Vec<Row> {
    let mut rows = Vec::new();
    for k in 1..=n {
        let (p, q) = ([0.05 * lcg(seed), 0.05 * lcg(seed)], [0.05 * lcg(seed), 0.05 * lcg(seed)]);
        let ground = k == 1;
        let (a, b) = (BodyId(k), BodyId(k - 1));
        rows.push(Row { a, b, phi: 0.0, ja: [1.0, 0.0, -p[1]], jb: if ground { [0.0; 3] } else { [-1.0, 0.0, q[1]] }, phi_t: 0.0, gamma: 0.0 });
        rows.push(Row { a, b, phi: 0.0, ja: [0.0, 1.0, p[0]], jb: if ground { [0.0; 3] } else { [0.0, -1.0, -q[0]] }, phi_t: 0.0, gamma: 0.0 });
    }
    rows
}

fn bench(c: &mut Criterion) {
    for n in [8, 32, 128] {
        let mut seed = 3;
        let left = chain(n, &mut seed);
        // J̄: the angle columns a few per cent off J₁'s, as over a step.
        let right: Vec<Row> = left.iter().map(|r| Row { ja: [r.ja[0], r.ja[1], 1.02 * r.ja[2]], jb: [r.jb[0], r.jb[1], 0.98 * r.jb[2]], ..*r }).collect();
        // 1 / (m, m, I) of 0.1 m, 0.1 kg rods.
        let w = vec![[10.0, 10.0, 12000.0]; n];
        let rhs: Vec<f64> = (0..2 * n).map(|_| lcg(&mut seed)).collect();
        let mut env = Envelope::new(&left);
        c.bench_function(&format!("envelope/factor_lu/chain_{n}"), |b| b.iter(|| assert!(env.factor_lu(black_box(&left), black_box(&right), &w))));
        let mut x = rhs.clone();
        c.bench_function(&format!("envelope/solve_lu/chain_{n}"), |b| {
            b.iter(|| {
                x.copy_from_slice(&rhs);
                env.solve_lu_mut(black_box(&mut x));
            })
        });
        c.bench_function(&format!("envelope/factor/chain_{n}"), |b| b.iter(|| assert!(env.factor(black_box(&left), &w))));
        c.bench_function(&format!("envelope/solve/chain_{n}"), |b| {
            b.iter(|| {
                x.copy_from_slice(&rhs);
                env.solve_mut(black_box(&mut x));
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
