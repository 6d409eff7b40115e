//! Checking speed: one formula answer, one index identity, the first screen, a whole
//! `lagrange check` process. Each group has a baseline measured in the same run, so the
//! figures can be read as ratios.

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::course::check;
use lagrange::expr::parse_formula;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::hint::black_box;
use std::process::Command;

fn formula_and_index(c: &mut Criterion) {
    let course = lagrange::course::bundled().course;
    let growth = course.find("13.2-growth-rate").unwrap();
    let params = growth.default_params();
    let answer = "omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))";
    let mut g = c.benchmark_group("check");
    // Baseline: evaluating an already parsed formula at 12 points, no reference, no sampling.
    let parsed = parse_formula(answer, &growth.scope).unwrap();
    let points: Vec<[f64; 4]> = (0..12).map(|i| [1.0 + 0.01 * i as f64, 2.0, 2.5, 3.0]).collect();
    g.bench_function("baseline: eval parsed formula at 12 points", |b| {
        b.iter(|| points.iter().map(|p| parsed.eval(black_box(p))).sum::<f64>());
    });
    g.bench_function("formula 13.2-growth-rate, cold (coupled constraints: 24 points, eigenvalues)", |b| {
        b.iter(|| {
            growth.clear_cache();
            check(growth, &params, black_box(answer))
        });
    });
    g.bench_function("formula 13.2-growth-rate, warm (references cached)", |b| {
        b.iter(|| check(growth, &params, black_box(answer)));
    });
    // What the dimension check adds to a check: one pass over the parsed answer, with the
    // growth rate's symbols declared (ω0 a frequency, the moments M L²) and a frequency asked.
    let dim = |s: &str| lagrange::expr::Dim::parse(s).unwrap();
    let slots = growth.scope.names().iter().map(|n| match n.as_str() {
        "omega0" => Some(dim("T^-1")),
        _ => Some(dim("M L^2")),
    });
    let dims = lagrange::answer::dimensions::Dimensions { vars: slots.collect(), answer: vec![dim("T^-1")] };
    let formulas = vec![parsed.clone()];
    g.bench_function("dimension check of the parsed 13.2-growth-rate answer", |b| {
        b.iter(|| dims.note(black_box(&formulas)));
    });
    let quad = course.find("9.1-legendre-quadratic").unwrap();
    let qp = quad.default_params();
    g.bench_function("formula 9.1-legendre-quadratic, cold (12 points, Newton)", |b| {
        b.iter(|| {
            quad.clear_cache();
            check(quad, &qp, black_box("(3 p1^2 - 2 p1 p2 + 2 p2^2)/10"))
        });
    });
    let power = course.find("9.2-legendre-power").unwrap();
    let pp = power.default_params();
    g.bench_function("formula 9.2-legendre-power, cold (12 points, 1-D sup)", |b| {
        b.iter(|| {
            power.clear_cache();
            check(power, &pp, black_box("2/3 abs(p)^(3/2)"))
        });
    });
    let set = course.find("8.4-double-pendulum-frequencies").unwrap();
    g.bench_function("set 8.4-double-pendulum-frequencies, cold (12 points, Cholesky + eigen)", |b| {
        b.iter(|| {
            set.clear_cache();
            check(set, &[], black_box("(g/l)(2-sqrt(2)), (g/l)(2+sqrt(2))"))
        });
    });
    let eps = course.find("2.10-eps-delta").unwrap();
    g.bench_function("index 2.10-eps-delta, cold (81 assignments)", |b| {
        b.iter(|| {
            eps.clear_cache();
            check(eps, &[], black_box("delta(j,l) delta(k,m) - delta(j,m) delta(k,l)"))
        });
    });
    g.bench_function("index 2.10-eps-delta, warm", |b| {
        b.iter(|| check(eps, &[], black_box("delta(j,l) delta(k,m) - delta(j,m) delta(k,l)")));
    });
    g.finish();
}

fn first_screen(c: &mut Criterion) {
    let mut g = c.benchmark_group("startup");
    g.bench_function("baseline: render chapter list of a loaded course", |b| {
        let app = lagrange::tui::app::App::new(lagrange::course::bundled().course, vec![], Default::default());
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        b.iter(|| t.draw(|f| lagrange::tui::view::draw(f, &app)).map(|_| ()).unwrap());
    });
    g.bench_function("load bundled exercises + first screen 80x24", |b| {
        b.iter(|| {
            let loaded = lagrange::course::bundled();
            let app = lagrange::tui::app::App::new(loaded.course, loaded.problems, Default::default());
            let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
            t.draw(|f| lagrange::tui::view::draw(f, &app)).map(|_| ()).unwrap();
        });
    });
    g.finish();
}

fn process(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_lagrange");
    let mut g = c.benchmark_group("process");
    g.sample_size(30);
    g.bench_function("baseline: spawn `lagrange --version`", |b| {
        b.iter(|| Command::new(exe).arg("--version").output().unwrap());
    });
    g.bench_function("lagrange check 13.2-growth-rate", |b| {
        b.iter(|| {
            Command::new(exe)
                .args(["check", "13.2-growth-rate", "omega0 sqrt((I3-I2)(I2-I1)/(I1 I3))"])
                .env("LAGRANGE_PROGRESS", "/dev/null")
                .output()
                .unwrap()
        });
    });
    g.bench_function("lagrange list", |b| {
        b.iter(|| Command::new(exe).arg("list").env("LAGRANGE_PROGRESS", "/nonexistent/p.json").output().unwrap());
    });
    g.finish();
}

criterion_group!(benches, formula_and_index, first_screen, process);
criterion_main!(benches);
