//! Key → frame in the study TUI: one update and one full render at 80×24, on the bundled
//! course (200 exercises, 14 chapters) beside the same keys on the three-exercise fixture
//! course, measured in the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::progress::Progress;
use lagrange::tui::app::{Action, App};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::hint::black_box;

fn app(course: lagrange::course::Course) -> App {
    let mut a = App::new(course, Vec::new(), Progress::default());
    a.viewport = (80, 24);
    a
}

/// One key and the frame it causes.
fn key_and_frame(a: &mut App, t: &mut Terminal<TestBackend>, action: Action) {
    let _ = a.update(action);
    t.draw(|f| lagrange::tui::view::draw(f, a)).unwrap();
}

fn keys(c: &mut Criterion) {
    let fixture = {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/course");
        lagrange::course::load::load_dir(std::path::Path::new(dir)).unwrap().course
    };
    let bundled = lagrange::course::bundled().course;
    let mut g = c.benchmark_group("tui key to frame, 80x24");
    for (name, course) in [("fixture course (baseline)", fixture), ("bundled course", bundled)] {
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        // The chapter list: down and back up.
        let mut a = app(course.clone());
        g.bench_function(format!("{name}: chapter list, Down then Up"), |b| {
            b.iter(|| {
                key_and_frame(&mut a, &mut t, Action::Down);
                key_and_frame(&mut a, &mut t, black_box(Action::Up));
            });
        });
        // Open the first chapter and its first exercise, type into the answer field.
        let mut a = app(course);
        key_and_frame(&mut a, &mut t, Action::Open);
        g.bench_function(format!("{name}: exercise list, Down then Up"), |b| {
            b.iter(|| {
                key_and_frame(&mut a, &mut t, Action::Down);
                key_and_frame(&mut a, &mut t, black_box(Action::Up));
            });
        });
        key_and_frame(&mut a, &mut t, Action::Open);
        g.bench_function(format!("{name}: answer field, type then delete"), |b| {
            b.iter(|| {
                key_and_frame(&mut a, &mut t, Action::Insert('x'));
                key_and_frame(&mut a, &mut t, black_box(Action::Backspace));
            });
        });
        // Search by words: type a letter of a two-word query, then take it back.
        let mut a = app(a.course.clone());
        let _ = a.update(Action::OpenSearch);
        for c in "pendulum doubl".chars() {
            let _ = a.update(Action::Insert(c));
        }
        g.bench_function(format!("{name}: search, type then delete"), |b| {
            b.iter(|| {
                key_and_frame(&mut a, &mut t, Action::Insert('e'));
                key_and_frame(&mut a, &mut t, black_box(Action::Backspace));
            });
        });
    }
    // A long verdict (the bundled course only): scroll it down and up from the field.
    let mut a = app(lagrange::course::bundled().course);
    let (c, e) = a.position("2.9-foucault-modes").unwrap();
    for _ in 0..c {
        let _ = a.update(Action::Down);
    }
    let _ = a.update(Action::Open);
    for _ in 0..e {
        let _ = a.update(Action::Down);
    }
    let _ = a.update(Action::Open);
    let _ = a.update(Action::Paste("sqrt(g/l) - Omega, sqrt(g/l) + Omega".into()));
    let _ = a.update(Action::Submit);
    a.viewport = (60, 18);
    let mut t = Terminal::new(TestBackend::new(60, 18)).unwrap();
    g.bench_function("bundled course: long verdict at 60x18, PgDn then PgUp", |b| {
        b.iter(|| {
            key_and_frame(&mut a, &mut t, Action::PageDown);
            key_and_frame(&mut a, &mut t, black_box(Action::PageUp));
        });
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = keys
}
criterion_main!(benches);
