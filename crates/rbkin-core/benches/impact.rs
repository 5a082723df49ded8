//! Criterion bench of the impact complementarity solve ([`rbkin_core::impact::solve`]): a
//! free rod falling at an angle onto k Coulomb contacts spread along it (friction during
//! the impulse, restitution 1/2), for k = 1, 2, 4, 6, 8. The contacts on one body are
//! redundant together (the Delassus matrix has rank 3), so from a few contacts on the
//! active set cycles and projected Gauss–Seidel with an exact polish resolves the impact.
//!
//! `cargo bench -p rbkin-core --bench impact`

use criterion::{criterion_group, criterion_main, Criterion};
use rbkin_core::impact::{solve, Contact, ImpactFriction};
use rbkin_core::math::Vec2;
use rbkin_core::model::{BodyId, Frame};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mass = [[2.0, 2.0, 0.2]];
    let q = [0.0, 0.5, 0.1];
    let qd = [0.4, -2.0, 1.5];
    let frames = [Frame::of(BodyId(0), &q, &qd, &[]), Frame::of(BodyId(1), &q, &qd, &[])];
    for k in [1usize, 2, 4, 6, 8] {
        let contacts: Vec<Contact> = (0..k)
            .map(|i| {
                let s = if k == 1 { 0.0 } else { -0.5 + i as f64 / (k - 1) as f64 };
                let x = Vec2::new(s * 0.1f64.cos(), 0.5 + s * 0.1f64.sin());
                let n = Vec2::new(0.1 * s, 1.0).normalize();
                Contact {
                    body: BodyId(1),
                    surface: BodyId(0),
                    x,
                    n,
                    u: Vec2::new(n.y, -n.x),
                    e: 0.5,
                    friction: ImpactFriction::Coulomb { mu_static: 0.4, mu_kinetic: 0.3 },
                }
            })
            .collect();
        c.bench_function(&format!("impact/{k} contacts"), |b| {
            b.iter(|| solve(black_box(&mass), black_box(&qd), &[], &[], &frames, &contacts, 0.0).expect("solves"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
