//! Plot rendering and integrator cost per step, each beside a baseline from the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::physics::ode::{self, Tolerances};
use lagrange::plot::{Mode, render};
use std::hint::black_box;

fn rendering(c: &mut Criterion) {
    let spec = lagrange::plots::find("pendulum").unwrap();
    let plot = spec.build_with(&[], true).unwrap();
    let mut g = c.benchmark_group("render");
    g.bench_function("baseline: build the pendulum plot (trajectory, no drawing)", |b| {
        b.iter(|| spec.build_with(black_box(&[]), true).unwrap());
    });
    for (w, h) in [(80, 24), (200, 60)] {
        g.bench_function(format!("pendulum portrait {w}x{h} ascii"), |b| {
            b.iter(|| render(&plot, black_box(w), h, Mode::Ascii));
        });
        g.bench_function(format!("pendulum portrait {w}x{h} unicode"), |b| {
            b.iter(|| render(&plot, black_box(w), h, Mode::Unicode));
        });
    }
    g.finish();
}

fn integrators(c: &mut Criterion) {
    let mut g = c.benchmark_group("integrator, 1000 steps of the pendulum");
    let accel = |q: &[f64; 1]| [-q[0].sin()];
    g.bench_function("baseline: 1000 force evaluations", |b| {
        b.iter(|| (0..1000).map(|i| accel(&[black_box(i as f64 * 1e-3)])[0]).sum::<f64>());
    });
    g.bench_function("leapfrog", |b| b.iter(|| ode::leapfrog(accel, [black_box(2.0)], [0.0], 0.01, 1000)));
    g.bench_function("yoshida4", |b| b.iter(|| ode::yoshida4(accel, [black_box(2.0)], [0.0], 0.01, 1000)));
    g.bench_function("dopri5 (fixed 1000 steps via max_step)", |b| {
        let tol = Tolerances { rtol: 1.0, atol: 1.0, max_step: 0.01, max_steps: 10_000 };
        b.iter(|| ode::dopri5(|_, y: &[f64; 2]| [y[1], -y[0].sin()], 0.0, [black_box(2.0), 0.0], 10.0, tol).unwrap());
    });
    let m = lagrange::physics::rigid_body::Moments([1.0, 2.0, 3.0]);
    g.bench_function("implicit midpoint, rigid body", |b| {
        b.iter(|| {
            ode::implicit_midpoint(
                |w: &[f64; 3]| lagrange::physics::rigid_body::euler_rhs(m, *w),
                [0.01, black_box(1.0), 0.01],
                0.01,
                1000,
            )
            .unwrap()
        });
    });
    g.finish();
}

criterion_group!(benches, rendering, integrators);
criterion_main!(benches);
