//! The study TUI rendered headlessly after scripted key sequences.

mod common;
use common::{K, app, open, press, render, screen_text, snapshot_settings};
use lagrange::tui::app::{Action, Context, Effect, Screen};
use ratatui::crossterm::event::KeyCode;

const FLAGSHIP: &[&str] = &[
    "2.10-eps-delta",
    "2.10-eps-contract-two",
    "2.10-eps-contract-all",
    "9.1-legendre-quadratic",
    "9.2-legendre-power",
    "9.3-legendre-abs",
    "8.4-double-pendulum-frequencies",
    "8.4-double-pendulum-modes",
    "12.7-euler-omega",
    "13.2-unstable-axis",
    "13.2-growth-rate",
];

#[test]
fn chapter_and_exercise_lists() {
    // Snapshots on the frozen fixture course: a new bundled exercise must not rewrite them.
    snapshot_settings().bind(|| {
        let mut a = common::fixture_app(80, 24);
        insta::assert_snapshot!("tui_chapters", render(&a));
        common::open_chapter(&mut a, "8");
        insta::assert_snapshot!("tui_exercises_chapter_8", render(&a));
    });
    // The bundled course: all 14 chapters with their progress, and the lab.
    let a = app(80, 24);
    let text = screen_text(&a);
    let total = a.course.exercises().count();
    assert!(text.contains(&format!("0/{total} solved")), "{text}");
    for ch in &a.course.chapters {
        let row = text
            .lines()
            .find(|l| l.contains(&format!(" {}  {}", ch.number, ch.title)))
            .unwrap_or_else(|| panic!("chapter {}: {text}", ch.number));
        assert!(row.contains(&format!("0/{}", ch.exercises.len())), "{row}");
    }
    assert_eq!(a.course.chapters.len(), 14);
    assert!(text.contains("lab  Lagrangian lab"));
}

#[test]
fn every_flagship_exercise_fresh() {
    snapshot_settings().bind(|| {
        for id in FLAGSHIP {
            let mut a = app(80, 24);
            open(&mut a, id);
            insta::assert_snapshot!(format!("tui_fresh_{id}"), render(&a));
        }
    });
}

#[test]
fn wrong_answers_show_feedback() {
    snapshot_settings().bind(|| {
        let mut a = app(80, 24);
        open(&mut a, "8.4-double-pendulum-frequencies");
        press(&mut a, &[K::Text("(g/l)(2-sqrt(2)), 2 g/l"), K::Code(KeyCode::Enter)]);
        insta::assert_snapshot!("tui_wrong_set_partial", render(&a));

        let mut a = app(80, 24);
        open(&mut a, "9.2-legendre-power");
        press(&mut a, &[K::Text("2/3 p^(3/2)"), K::Code(KeyCode::Enter)]);
        insta::assert_snapshot!("tui_wrong_undefined", render(&a));

        let mut a = app(80, 24);
        open(&mut a, "13.2-growth-rate");
        press(&mut a, &[K::Text("omega0 sqrt((I3-I2)(I2-I1)/(I1 I3)) + 2 gl"), K::Code(KeyCode::Enter)]);
        insta::assert_snapshot!("tui_parse_error", render(&a));
    });
}

#[test]
fn a_correct_answer_shows_the_solution() {
    snapshot_settings().bind(|| {
        let mut a = app(80, 24);
        open(&mut a, "2.10-eps-delta");
        press(&mut a, &[K::Text("delta(j,l) delta(k,m) - delta(j,m) delta(k,l)"), K::Code(KeyCode::Enter)]);
        let s = a.study.as_ref().unwrap();
        assert!(s.solution_shown);
        assert!(a.progress.get("2.10-eps-delta").unwrap().solved);
        insta::assert_snapshot!("tui_correct_with_solution", render(&a));
    });
}

#[test]
fn help_overlay_and_too_small() {
    snapshot_settings().bind(|| {
        let mut a = common::fixture_app(80, 24);
        press(&mut a, &[K::Text("?")]);
        insta::assert_snapshot!("tui_help_lists", render(&a));
        let mut a = app(80, 24);
        open(&mut a, "9.2-legendre-power");
        press(&mut a, &[K::Text("?")]);
        assert_eq!(a.context(), Context::Help);
        insta::assert_snapshot!("tui_help_exercise", render(&a));
        let a = app(50, 12);
        insta::assert_snapshot!("tui_too_small", render(&a));
    });
}

#[test]
fn wide_terminals_show_the_chapter_beside_the_exercise() {
    snapshot_settings().bind(|| {
        let mut a = common::fixture_app(130, 30);
        insta::assert_snapshot!("tui_chapters_wide", render(&a));
        open(&mut a, "12.7-euler-omega");
        insta::assert_snapshot!("tui_exercise_wide", render(&a));
    });
}

#[test]
fn hints_solution_and_focus_follow_the_keys() {
    let mut a = app(80, 24);
    open(&mut a, "9.2-legendre-power");
    assert_eq!(a.context(), Context::Answer);
    // In the answer field, h and s are typed, not commands.
    assert!(press(&mut a, &[K::Text("hs")]).is_empty(), "typing asks for no save");
    assert_eq!(a.study.as_ref().unwrap().input.text(), "hs");
    assert_eq!(a.study.as_ref().unwrap().hints_shown, 0);
    let effects = press(&mut a, &[K::Ctrl('u'), K::Code(KeyCode::Tab), K::Text("h")]);
    assert_eq!(effects, vec![Effect::SaveProgress], "a hint seen is saved");
    assert_eq!(a.context(), Context::Text);
    assert_eq!(a.study.as_ref().unwrap().hints_shown, 1);
    assert!(screen_text(&a).contains("Hint 1 of 3"));
    // The solution waits for a first attempt.
    press(&mut a, &[K::Text("s")]);
    assert!(!a.study.as_ref().unwrap().solution_shown);
    assert!(a.status.as_deref().unwrap().contains("attempt first"));
    let effects = press(&mut a, &[K::Text("i"), K::Text("abs(p)"), K::Code(KeyCode::Enter), K::Code(KeyCode::F(3))]);
    assert_eq!(effects, vec![Effect::SaveProgress], "the attempt is saved; the solution asks first");
    assert!(!a.study.as_ref().unwrap().solution_shown);
    assert!(a.status.as_deref().unwrap().contains("Press F3 again"), "{:?}", a.status);
    let effects = press(&mut a, &[K::Code(KeyCode::F(3))]);
    assert_eq!(effects, vec![Effect::SaveProgress], "the solution seen is saved");
    assert!(a.study.as_ref().unwrap().solution_shown);
    // Hints beyond the last say so.
    press(&mut a, &[K::Code(KeyCode::F(2)), K::Code(KeyCode::F(2)), K::Code(KeyCode::F(2))]);
    assert!(a.status.as_deref().unwrap().contains("All 3 hint(s)"));
    // History brings back the attempt; Esc twice returns to the list.
    press(&mut a, &[K::Code(KeyCode::Up)]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), "abs(p)");
    press(&mut a, &[K::Code(KeyCode::Esc), K::Code(KeyCode::Esc)]);
    assert_eq!(a.screen, Screen::Exercises);
    assert_eq!(a.update(Action::Quit), vec![Effect::SaveProgress, Effect::Quit]);
}

#[test]
fn invalid_answers_are_not_attempts_and_keep_the_text() {
    let mut a = app(80, 24);
    open(&mut a, "2.10-eps-contract-all");
    press(&mut a, &[K::Text("6 +"), K::Code(KeyCode::Enter)]);
    assert!(a.progress.get("2.10-eps-contract-all").is_none());
    assert_eq!(a.study.as_ref().unwrap().input.text(), "6 +");
    assert!(screen_text(&a).contains("Could not read"));
    press(&mut a, &[K::Code(KeyCode::Enter)]);
    press(&mut a, &[K::Ctrl('u'), K::Code(KeyCode::Enter)]);
    assert!(a.status.as_deref().unwrap().contains("Type an answer first"));
}

#[test]
fn every_size_renders_without_panicking() {
    for w in [1u16, 10, 40, 59, 60, 80, 120, 200] {
        for h in [1u16, 5, 17, 18, 24, 60] {
            let mut a = app(80, 24);
            a.viewport = (w, h);
            render(&a);
            a.viewport = (80, 24);
            open(&mut a, "12.7-euler-omega");
            press(&mut a, &[K::Text(&"x".repeat(300)), K::Code(KeyCode::Enter)]);
            a.viewport = (w, h);
            render(&a);
            a.viewport = (80, 24);
            press(&mut a, &[K::Text("?")]);
            a.viewport = (w, h);
            render(&a);
        }
    }
}

#[test]
fn too_small_terminal_only_quits() {
    let mut a = app(40, 10);
    assert_eq!(a.context(), Context::TooSmall);
    assert!(screen_text(&a).contains("At least 60×18"));
    let ev = ratatui::crossterm::event::KeyEvent::from(KeyCode::Char('q'));
    assert_eq!(lagrange::tui::keymap::action_for(a.context(), &ev), Some(Action::Quit));
    a.viewport = (80, 24);
    assert_eq!(a.context(), Context::Lists);
}

#[test]
fn progress_survives_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("progress.json");
    let mut a = lagrange::tui::build_app(lagrange::course::bundled(), Some(&path));
    a.viewport = (80, 24);
    open(&mut a, "9.2-legendre-power");
    press(&mut a, &[K::Code(KeyCode::F(2)), K::Text("abs(p)"), K::Code(KeyCode::Enter)]);
    lagrange::progress::save(&path, &a.progress).unwrap();

    let mut b = lagrange::tui::build_app(lagrange::course::bundled(), Some(&path));
    b.viewport = (80, 24);
    assert!(b.status.is_none());
    common::open_chapter(&mut b, "9");
    assert!(screen_text(&b).contains("✗ 9.2-legendre-power"), "{}", screen_text(&b));
    let mut b = lagrange::tui::build_app(lagrange::course::bundled(), Some(&path));
    b.viewport = (80, 24);
    open(&mut b, "9.2-legendre-power");
    assert_eq!(b.study.as_ref().unwrap().hints_shown, 1, "the hint seen before is shown again");
    press(&mut b, &[K::Code(KeyCode::Up)]);
    assert_eq!(b.study.as_ref().unwrap().input.text(), "abs(p)", "history comes from the saved attempts");

    // A corrupt file is moved aside and the app says so.
    std::fs::write(&path, "garbage").unwrap();
    let c = lagrange::tui::build_app(lagrange::course::bundled(), Some(&path));
    assert!(c.status.as_deref().unwrap().contains("moved to"));
    assert!(c.progress.exercises.is_empty());
}

#[test]
fn broken_exercise_files_are_announced_not_fatal() {
    let loaded = lagrange::course::load::load_sources(&[
        ("good.json".into(), common::bundled_file("02-euler-lagrange.json")),
        ("systems.json".into(), common::bundled_file("systems.json")),
        ("bad.json".into(), "{".into()),
    ]);
    assert_eq!(loaded.problems.len(), 1);
    let mut a = lagrange::tui::build_app(loaded, None);
    a.viewport = (80, 24);
    // With no progress path the warning about saving wins; the problems are counted in App::new.
    assert!(a.status.is_some());
    let a2 = lagrange::tui::app::App::new(
        lagrange::course::load::load_sources(&[("bad.json".into(), "{".into())]).course,
        vec![lagrange::course::Problem { file: "bad.json".into(), exercise: None, message: "x".into() }],
        Default::default(),
    );
    assert!(a2.status.as_deref().unwrap().contains("1 problem(s)"));
    assert!(screen_text(&a).contains("Chapter") || screen_text(&a).contains("chapters"));
    let empty = lagrange::tui::app::App::new(Default::default(), vec![], Default::default());
    let mut empty = empty;
    empty.viewport = (80, 24);
    assert!(screen_text(&empty).contains("No exercises could be loaded"));
    press(&mut empty, &[K::Code(KeyCode::Enter), K::Code(KeyCode::Down)]);
}

#[test]
fn the_plot_pane_opens_with_p_on_exercises_that_have_one() {
    snapshot_settings().bind(|| {
        let mut a = app(80, 24);
        open(&mut a, "13.2-growth-rate");
        press(&mut a, &[K::Code(KeyCode::Tab), K::Text("p")]);
        assert!(a.study.as_ref().unwrap().plot_open);
        insta::assert_snapshot!("tui_plot_pane_rigid_body", render(&a));
        press(&mut a, &[K::Text("p")]);
        assert!(!a.study.as_ref().unwrap().plot_open);
        // From the answer field, F4; the student's own parameters reach the plot.
        let mut a = app(120, 40);
        open(&mut a, "9.2-legendre-power");
        a.study.as_mut().unwrap().params = vec![4.0];
        press(&mut a, &[K::Code(KeyCode::F(4))]);
        let text = screen_text(&a);
        assert!(text.contains("|v|^4/4"), "{text}");
        insta::assert_snapshot!("tui_plot_pane_legendre_120x40", render(&a));
        // An exercise without a plot says so.
        let plain =
            common::bundled_file("02-euler-lagrange.json").replace("\"plot\": { \"name\": \"levi-civita\" },", "");
        let loaded = lagrange::course::load::load_sources(&[
            ("plain.json".into(), plain),
            ("systems.json".into(), common::bundled_file("systems.json")),
        ]);
        assert!(loaded.problems.is_empty());
        let mut a = lagrange::tui::app::App::new(loaded.course, vec![], Default::default());
        a.viewport = (80, 24);
        open(&mut a, "2.10-eps-delta");
        press(&mut a, &[K::Code(KeyCode::F(4))]);
        assert_eq!(a.status.as_deref(), Some("This exercise has no plot."));
    });
}

/// Opens the lab from the last row of the chapter list.
fn open_lab(a: &mut lagrange::tui::app::App) {
    let rows = a.course.chapters.len();
    press(a, &vec![K::Code(KeyCode::Down); rows]);
    press(a, &[K::Code(KeyCode::Enter)]);
    assert_eq!(a.screen, Screen::Lab);
}

#[test]
fn the_lab_analyses_presets_and_typed_lagrangians() {
    snapshot_settings().bind(|| {
        let mut a = app(80, 24);
        open_lab(&mut a);
        assert_eq!(a.context(), Context::Lab);
        // The double pendulum preset.
        let row = a.lab.as_ref().unwrap().presets.iter().position(|p| p == "double-pendulum").unwrap();
        press(&mut a, &vec![K::Code(KeyCode::Down); row]);
        press(&mut a, &[K::Code(KeyCode::Enter)]);
        // The analysis runs on a worker; the screen says so until it is back.
        assert!(a.lab_busy() && screen_text(&a).contains("analysing double-pendulum…"));
        a.wait_lab();
        let text = screen_text(&a);
        assert!(text.contains("ω² = 5.747, 33.49 (stable)"), "{text}");
        insta::assert_snapshot!("tui_lab_preset", render(&a));
        press(&mut a, &[K::Text("p")]);
        assert!(a.lab.as_ref().unwrap().plot_open);
        assert!(screen_text(&a).contains("coordinates against time"));
        // A typed Lagrangian, with a parameter and the state after semicolons.
        let mut a = app(80, 24);
        open_lab(&mut a);
        press(&mut a, &[K::Code(KeyCode::Tab), K::Text("m dx^2/2 - k x^2/2; k=4; x=1"), K::Code(KeyCode::Enter)]);
        a.wait_lab();
        let text = screen_text(&a);
        assert!(text.contains("ddx = -4") && text.contains("ω² = 4 (stable)"), "{text}");
        insta::assert_snapshot!("tui_lab_typed", render(&a));
        // A formula that does not parse gets the checker's caret display.
        press(&mut a, &[K::Ctrl('u'), K::Text("dx^2/2 - k x^^2"), K::Code(KeyCode::Enter)]);
        a.wait_lab();
        let text = screen_text(&a);
        assert!(text.contains("^ an operator needs something on its"), "{text}");
        insta::assert_snapshot!("tui_lab_bad_formula", render(&a));
        // Esc leaves the field, a second Esc the lab.
        press(&mut a, &[K::Code(KeyCode::Esc), K::Code(KeyCode::Esc)]);
        assert_eq!(a.screen, Screen::Chapters);
        for (w, h) in [(60, 18), (120, 40), (200, 60)] {
            let mut a = app(w, h);
            open_lab(&mut a);
            press(&mut a, &[K::Code(KeyCode::Enter)]);
            a.wait_lab();
            press(&mut a, &[K::Text("p")]);
            let _ = render(&a);
        }
    });
}

/// The plot pane states results only once they are earned: before a first attempt the
/// Levi-Civita legend does not say what the contraction is; after one it does.
#[test]
fn the_plot_pane_states_results_after_an_attempt() {
    let mut a = app(120, 40);
    open(&mut a, "2.10-eps-contract-two");
    press(&mut a, &[K::Code(KeyCode::F(4))]);
    assert!(a.study.as_ref().unwrap().plot_open);
    let before = screen_text(&a);
    assert!(before.contains("reading order") && !before.contains("trace 6"), "{before}");
    press(&mut a, &[K::Code(KeyCode::F(4))]);
    press(&mut a, &[K::Text("delta(k,m)"), K::Code(KeyCode::Enter), K::Code(KeyCode::F(4))]);
    assert!(a.study.as_ref().unwrap().plot_open);
    let after = screen_text(&a);
    assert!(after.contains("2 δ_km, trace 6"), "{after}");
}
