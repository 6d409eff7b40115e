//! The navigation terminal users expect: `/` search across chapters, g/G (Home/End), the
//! mouse wheel, opening where the student left off, and the colour theme with NO_COLOR.

mod common;

use common::{K, app, open, press, screen_text, snapshot_settings};
use lagrange::progress::Progress;
use lagrange::tui::app::{Action, App, Context, Screen};
use lagrange::tui::keymap::action_for_mouse;
use lagrange::tui::theme::Theme;
use ratatui::crossterm::event::{KeyCode, MouseEventKind};

fn id(a: &App) -> Option<&str> {
    a.current_exercise().map(lagrange::course::Exercise::id)
}

#[test]
fn slash_searches_ids_and_titles_across_chapters() {
    let mut a = app(80, 24);
    press(&mut a, &[K::Text("/")]);
    assert_eq!(a.context(), Context::Search);
    assert_eq!(a.search_matches().len(), a.course.exercises().count(), "an empty search lists every exercise");
    // Incremental: each character narrows the list; ids and titles both count, any case.
    press(&mut a, &[K::Text("Sphere")]);
    let ids: Vec<&str> = a.search_matches().iter().map(|&(c, e)| a.course.chapters[c].exercises[e].id()).collect();
    assert!(ids.contains(&"4.5-sphere-centre-of-mass") && ids.contains(&"3.2-bead-sphere-multiplier"), "{ids:?}");
    // Every match holds the word somewhere; those with it in the title or id come first.
    let in_title = |i: &str| {
        let ex = a.course.find(i).unwrap();
        format!("{} {}", ex.id(), ex.spec.title).to_lowercase().contains("sphere")
    };
    let first_other = ids.iter().position(|i| !in_title(i)).unwrap_or(ids.len());
    assert!(ids[first_other..].iter().all(|i| !in_title(i)), "title matches rank first: {ids:?}");
    assert!(ids.iter().all(|i| {
        let ex = a.course.find(i).unwrap();
        format!("{} {} {}", ex.id(), ex.spec.title, ex.spec.prompt).to_lowercase().contains("sphere")
    }));
    snapshot_settings().bind(|| insta::assert_snapshot!("tui_search_sphere", common::render(&a)));
    // Down, then Enter opens that match, wherever it is.
    let second = a.search_matches()[1];
    press(&mut a, &[K::Code(KeyCode::Down), K::Code(KeyCode::Enter)]);
    assert_eq!(a.screen, Screen::Exercise);
    assert_eq!(id(&a), Some(a.course.chapters[second.0].exercises[second.1].id()));
    assert!(a.search.is_none());
    // Esc leads back to that chapter's list, then to the chapters.
    press(&mut a, &[K::Code(KeyCode::Tab), K::Code(KeyCode::Esc)]);
    assert_eq!((a.screen, a.chapter_cursor), (Screen::Exercises, second.0));
    press(&mut a, &[K::Code(KeyCode::Esc)]);
    assert_eq!(a.screen, Screen::Chapters);
}

#[test]
fn search_esc_cancels_and_no_match_says_so() {
    let mut a = app(80, 24);
    common::open_chapter(&mut a, "7");
    press(&mut a, &[K::Text("/zzzq")]);
    assert!(a.search_matches().is_empty());
    assert!(screen_text(&a).contains("No exercise holds every word"));
    press(&mut a, &[K::Code(KeyCode::Enter)]);
    assert!(a.status.as_deref().unwrap().contains("No exercise matches"));
    // q and ? are typed into the search, not obeyed.
    press(&mut a, &[K::Text("q?")]);
    assert_eq!(a.search.as_ref().unwrap().query.text(), "zzzqq?");
    press(&mut a, &[K::Code(KeyCode::Esc)]);
    assert_eq!((a.screen, a.search.is_none()), (Screen::Exercises, true), "back where the search began");
}

#[test]
fn g_and_shift_g_jump_to_the_ends() {
    let mut a = app(80, 24);
    let n = a.course.chapters.len();
    press(&mut a, &[K::Text("G")]);
    assert_eq!(a.chapter_cursor, n + 1, "the last rows are the lab and the review");
    press(&mut a, &[K::Text("g")]);
    assert_eq!(a.chapter_cursor, 0);
    press(&mut a, &[K::Code(KeyCode::End)]);
    assert_eq!(a.chapter_cursor, n + 1);
    press(&mut a, &[K::Code(KeyCode::Home), K::Code(KeyCode::Enter), K::Text("G")]);
    assert_eq!(a.exercise_cursor, a.course.chapters[0].exercises.len() - 1);
    // In the text pane G goes to the end of the text, g back to the top.
    let mut a = app(60, 18);
    open(&mut a, "9.2-legendre-power");
    press(&mut a, &[K::Code(KeyCode::Tab), K::Text("hhh")]);
    let _ = screen_text(&a); // the view records how far the text can scroll
    press(&mut a, &[K::Text("g")]);
    assert_eq!(a.study.as_ref().unwrap().scroll, 0);
    press(&mut a, &[K::Text("G")]);
    let s = a.study.as_ref().unwrap();
    assert!(s.scroll > 0 && s.scroll == s.max_scroll.get(), "{} of {}", s.scroll, s.max_scroll.get());
}

#[test]
fn the_mouse_wheel_scrolls_the_text_and_moves_in_lists() {
    assert_eq!(action_for_mouse(Context::Text, MouseEventKind::ScrollDown), Some(Action::ScrollDown));
    assert_eq!(action_for_mouse(Context::Answer, MouseEventKind::ScrollUp), Some(Action::ScrollUp));
    assert_eq!(action_for_mouse(Context::Lists, MouseEventKind::ScrollDown), Some(Action::Down));
    assert_eq!(action_for_mouse(Context::Help, MouseEventKind::ScrollDown), Some(Action::ScrollDown));
    assert_eq!(action_for_mouse(Context::TooSmall, MouseEventKind::ScrollDown), None);
    assert_eq!(action_for_mouse(Context::Text, MouseEventKind::Moved), None);
    // While typing, the wheel scrolls the text without touching the answer.
    let mut a = app(60, 18);
    open(&mut a, "9.2-legendre-power");
    press(&mut a, &[K::Code(KeyCode::F(2)), K::Code(KeyCode::F(2)), K::Text("abs")]);
    let _ = screen_text(&a);
    let _ = a.update(Action::First);
    assert_eq!(a.study.as_ref().unwrap().scroll, 0);
    assert!(a.study.as_ref().unwrap().max_scroll.get() > 0, "the text is longer than its pane");
    let action = action_for_mouse(a.context(), MouseEventKind::ScrollDown).unwrap();
    let _ = a.update(action);
    let s = a.study.as_ref().unwrap();
    assert_eq!(s.input.text(), "abs");
    assert_eq!(s.scroll, 1, "one wheel step scrolls one line");
}

#[test]
fn the_tui_opens_where_the_student_left_off() {
    // A new student starts on the chapter list.
    let mut a = app(80, 24);
    a.resume();
    assert_eq!(a.screen, Screen::Chapters);
    // The exercise opened last is recorded and reopened, with the lists behind it.
    open(&mut a, "8.4-double-pendulum-general");
    assert_eq!(a.progress.last_opened.as_deref(), Some("8.4-double-pendulum-general"));
    let saved = serde_json::to_string(&a.progress).unwrap();
    let progress: Progress = serde_json::from_str(&saved).unwrap();
    let mut b = App::new(common::bundled(), Vec::new(), progress);
    b.viewport = (80, 24);
    b.resume();
    assert_eq!(id(&b), Some("8.4-double-pendulum-general"));
    assert!(b.status.as_deref().unwrap().contains("Esc to the lists"));
    assert_eq!(b.context(), Context::Answer, "the answer field has the keys: typing is typing");
    press(&mut b, &[K::Code(KeyCode::Esc)]);
    assert_eq!(b.screen, Screen::Exercises);
    assert_eq!(b.course.chapters[b.chapter_cursor].number, "8");
    // Without a record, a student who has started opens at the first unsolved exercise.
    let mut p = Progress::default();
    let first = b.course.chapters[0].exercises[0].id().to_string();
    p.record(&first, "right", true);
    let mut c = App::new(common::bundled(), Vec::new(), p);
    c.resume();
    assert_eq!(id(&c), Some(b.course.chapters[0].exercises[1].id()));
    // A recorded exercise that no longer exists falls back the same way.
    let mut p = Progress { last_opened: Some("9.9-gone".into()), ..Progress::default() };
    p.record(&first, "right", true);
    let mut d = App::new(common::bundled(), Vec::new(), p);
    d.resume();
    assert_eq!(id(&d), Some(b.course.chapters[0].exercises[1].id()));
}

/// Whether any cell of the rendered screen has a foreground or background colour.
fn coloured(a: &App) -> bool {
    let b = common::render(a);
    b.buffer().content().iter().any(|c| c.fg != ratatui::style::Color::Reset || c.bg != ratatui::style::Color::Reset)
}

#[test]
fn colour_comes_from_the_theme_and_no_color_removes_it() {
    let mut a = app(80, 24);
    open(&mut a, "9.2-legendre-power");
    press(&mut a, &[K::Text("abs(p)"), K::Code(KeyCode::Enter)]);
    assert!(coloured(&a), "the default theme colours the verdict and the focused pane");
    a.theme = Theme::new(false);
    assert!(!coloured(&a), "without colour no cell has one");
    // The verdict still stands out: it is bold.
    let b = common::render(&a);
    let verdict_row = (0..24).find(|&y| (0..80).any(|x| b.buffer()[(x, y)].symbol() == "✗")).expect("a verdict");
    let cell = (0..80).map(|x| &b.buffer()[(x, verdict_row)]).find(|c| c.symbol() == "✗").unwrap();
    assert!(cell.modifier.contains(ratatui::style::Modifier::BOLD));
}
