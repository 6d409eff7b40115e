//! Systems as data: the Euler-Lagrange accelerations of the double pendulum derived from
//! its particles and potential (and from a typed Lagrangian) against the hand-written
//! equations of motion in `physics::systems` (the baseline, same run); one `lagrangian`
//! answer checked; a normal-mode analysis from the system.

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::physics::lagrangian::{State, accelerations, oscillations};
use std::hint::black_box;

fn accelerations_group(c: &mut Criterion) {
    let course = lagrange::course::bundled().course;
    let sys = course.systems.get("double-pendulum").unwrap();
    let params = [1.0, 1.3, 0.8, 1.1, 9.81];
    let state = State { q: vec![0.4, -0.7], qd: vec![1.1, -0.3], t: 0.0 };
    let mut g = c.benchmark_group("double pendulum accelerations");
    let hand = lagrange::physics::systems::double_pendulum(params[0], params[1], params[2], params[3], params[4]);
    g.bench_function("baseline: hand-written equations of motion", |b| {
        b.iter(|| hand(0.0, black_box(&[0.4, -0.7, 1.1, -0.3])));
    });
    let bound = sys.bind(&params);
    g.bench_function("from particles + potential (derived T)", |b| {
        b.iter(|| accelerations(&bound, black_box(&state)).unwrap());
    });
    let typed: lagrange::models::SystemSpec = serde_json::from_str(
        r#"{"name": "dp", "coordinates": ["theta1", "theta2"],
            "params": [{"name": "m1"}, {"name": "m2"}, {"name": "l1"}, {"name": "l2"}, {"name": "g"}],
            "lagrangian": "(m1 + m2) l1^2 dtheta1^2/2 + m2 l2^2 dtheta2^2/2 + m2 l1 l2 dtheta1 dtheta2 cos(theta1 - theta2) + (m1 + m2) g l1 cos(theta1) + m2 g l2 cos(theta2)"}"#,
    )
    .unwrap();
    let typed = lagrange::models::System::compile(&typed).unwrap();
    let typed_bound = typed.bind(&params);
    g.bench_function("from a typed Lagrangian", |b| b.iter(|| accelerations(&typed_bound, black_box(&state)).unwrap()));
    g.bench_function("normal modes at the hanging position", |b| {
        b.iter(|| oscillations(&bound, black_box(&[0.0, 0.0]), 0.0).unwrap());
    });
    g.finish();
}

fn lagrangian_answer(c: &mut Criterion) {
    let course = lagrange::course::bundled().course;
    let ex = course.find("8.4-double-pendulum-lagrangian").unwrap();
    let answer =
        "m l^2 (dtheta1^2 + dtheta2^2/2 + dtheta1 dtheta2 cos(theta1 - theta2)) + m g l (2 cos(theta1) + cos(theta2))";
    let mut g = c.benchmark_group("lagrangian answer");
    g.bench_function("check, warm (references cached)", |b| {
        b.iter(|| lagrange::course::check(ex, &[], black_box(answer)));
    });
    g.bench_function("check, cold (12 reference accelerations too)", |b| {
        b.iter(|| {
            ex.clear_cache();
            lagrange::course::check(ex, &[], black_box(answer))
        });
    });
    g.finish();
}

criterion_group!(benches, accelerations_group, lagrangian_answer);
criterion_main!(benches);
