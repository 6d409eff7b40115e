//! The study flow, one test per defect a student met (issue 17): typing never runs commands,
//! the whole verdict is reachable at every size, the tool leads on after a correct answer,
//! progress is timed and reviewed, search goes by words, and the smaller edges.

mod common;

use common::{K, app, open, press, render, screen_text, snapshot_settings};
use lagrange::progress::Progress;
use lagrange::tui::app::{Action, App, Context, Effect, Screen};
use ratatui::crossterm::event::KeyCode;

fn id(a: &App) -> Option<&str> {
    a.current_exercise().map(lagrange::course::Exercise::id)
}

fn enter() -> K<'static> {
    K::Code(KeyCode::Enter)
}

/// The right answer to `id` for the app's (default) parameters, from the exercise's own
/// accepted examples.
fn right(a: &App, id: &str) -> String {
    let ex = a.course.find(id).unwrap();
    ex.spec.examples.accept.first().cloned().expect("an accepted example")
}

#[test]
fn the_answer_field_has_the_keys_on_every_way_onto_an_exercise() {
    // The tester's path: answer, Tab, n, then type an answer with q, s and h in it.
    let mut a = app(80, 24);
    open(&mut a, "2.2-fermat-crossing");
    press(&mut a, &[K::Text("0.5"), enter(), K::Code(KeyCode::Tab), K::Text("n")]);
    assert_eq!(a.context(), Context::Answer, "n opens the next exercise with the field focused");
    let effects = press(&mut a, &[K::Text("sqrt(2) qsh")]);
    assert!(!effects.contains(&Effect::Quit), "typing never quits");
    let s = a.study.as_ref().unwrap();
    assert_eq!(s.input.text(), "sqrt(2) qsh");
    assert_eq!((s.hints_shown, s.solution_shown), (0, false), "typing spends no hint, shows no solution");
    // N, the next-unsolved key, search, resume and the review list all land in the field.
    press(&mut a, &[K::Code(KeyCode::Esc), K::Text("N")]);
    assert_eq!(a.context(), Context::Answer);
    press(&mut a, &[K::Ctrl('n')]);
    assert_eq!(a.context(), Context::Answer);
    press(&mut a, &[K::Code(KeyCode::Esc), K::Text("/noether"), enter()]);
    assert_eq!((a.screen, a.context()), (Screen::Exercise, Context::Answer));
    let mut b = App::new(common::bundled(), Vec::new(), a.progress.clone());
    b.resume();
    assert_eq!((b.screen, b.context()), (Screen::Exercise, Context::Answer));
    // After a verdict, the field still has the keys.
    press(&mut b, &[K::Text("1"), enter()]);
    assert_eq!(b.context(), Context::Answer);
}

#[test]
fn quitting_and_the_solution_ask_once_outside_the_field() {
    let mut a = app(80, 24);
    open(&mut a, "2.2-fermat-crossing");
    press(&mut a, &[K::Text("0.5000"), enter(), K::Code(KeyCode::Esc)]);
    assert_eq!(a.context(), Context::Text);
    assert!(press(&mut a, &[K::Text("q")]).is_empty(), "the first q only asks");
    assert!(a.status.as_deref().unwrap().contains("Press q again"));
    // Any other key drops the question, bound (j) or not (x).
    press(&mut a, &[K::Text("j"), K::Text("q")]);
    assert!(a.confirm.is_some());
    assert!(press(&mut a, &[K::Text("x"), K::Text("q")]).is_empty(), "x said no; this q asks again");
    assert!(a.confirm.is_some());
    press(&mut a, &[K::Text("x")]);
    assert!(a.confirm.is_none());
    press(&mut a, &[K::Text("s")]);
    assert!(a.confirm == Some(Action::Solution) && !a.study.as_ref().unwrap().solution_shown);
    assert!(a.status.as_deref().unwrap().contains("Press s again"));
    let effects = press(&mut a, &[K::Text("s")]);
    assert_eq!(effects, vec![Effect::SaveProgress]);
    assert!(a.study.as_ref().unwrap().solution_shown);
    assert_eq!(press(&mut a, &[K::Text("qq")]), vec![Effect::SaveProgress, Effect::Quit]);
    // Ctrl-C quits at once, and the lists quit with one q.
    let mut b = app(80, 24);
    open(&mut b, "2.2-fermat-crossing");
    assert_eq!(press(&mut b, &[K::Ctrl('c')]), vec![Effect::SaveProgress, Effect::Quit]);
    let mut c = app(80, 24);
    assert_eq!(press(&mut c, &[K::Text("q")]), vec![Effect::SaveProgress, Effect::Quit]);
}

/// The verdict's text at every scroll position, from the first line to the last.
fn whole_verdict(a: &mut App) -> String {
    let mut seen = screen_text(a);
    for _ in 0..40 {
        let s = a.study.as_ref().unwrap();
        if s.verdict_scroll >= s.verdict_max.get() {
            break;
        }
        press(a, &[K::Code(KeyCode::PageDown)]);
        seen.push_str(&screen_text(a));
    }
    seen
}

#[test]
fn the_whole_verdict_is_reachable_at_every_size() {
    let wrong = "sqrt(g/l) - Omega, sqrt(g/l) + Omega";
    for (w, h) in [(60, 18), (60, 20), (80, 24), (120, 30), (200, 60)] {
        let mut a = app(w, h);
        open(&mut a, "2.9-foucault-modes");
        press(&mut a, &[K::Text(wrong), enter()]);
        let v = a.study.as_ref().unwrap().verdict.clone().unwrap();
        let feedback = v.feedback_at(a.disclosure());
        let seen = whole_verdict(&mut a).split_whitespace().collect::<Vec<_>>().join(" ");
        // Every word of the feedback, wrapped however the width wraps it, is on some screen.
        for word in feedback.split_whitespace() {
            assert!(seen.contains(word), "{w}×{h}: '{word}' of the verdict never shows\n{feedback}");
        }
        let last = feedback.split_whitespace().last().unwrap();
        assert!(screen_text(&a).contains(last), "{w}×{h}: the end of the verdict is on screen after PgDn");
    }
}

#[test]
fn a_long_verdict_at_three_sizes() {
    let wrong = "sqrt(g/l) - Omega, sqrt(g/l) + Omega";
    snapshot_settings().bind(|| {
        for (w, h) in [(60, 18), (80, 24), (200, 60)] {
            let mut a = app(w, h);
            open(&mut a, "2.9-foucault-modes");
            press(&mut a, &[K::Text(wrong), enter()]);
            insta::assert_snapshot!(format!("tui_long_verdict_{w}x{h}"), render(&a));
        }
    });
}

#[test]
fn a_correct_answer_leads_on_to_the_next_unsolved_exercise() {
    let mut a = app(80, 24);
    let chapter = a.course.chapters.iter().position(|c| c.number == "1").unwrap();
    let ids: Vec<String> = a.course.chapters[chapter].exercises.iter().map(|e| e.id().to_string()).collect();
    // Solve all but the second-to-last of chapter 1 beforehand; the last is open.
    for id in &ids[..ids.len() - 1] {
        if id != &ids[ids.len() - 2] {
            a.progress.record(id, "x", true);
        }
    }
    open(&mut a, &ids[ids.len() - 2]);
    let answer = right(&a, &ids[ids.len() - 2]);
    press(&mut a, &[K::Text(&answer), enter()]);
    assert!(screen_text(&a).contains("Enter on the empty field: the next unsolved exercise"));
    // Enter on the empty field skips the solved ones: the last of the chapter.
    press(&mut a, &[enter()]);
    assert_eq!(id(&a), Some(ids[ids.len() - 1].as_str()));
    assert_eq!(a.context(), Context::Answer);
    // Solving the last one finishes the chapter, and says so; Enter goes into the next chapter.
    let answer = right(&a, &ids[ids.len() - 1]);
    press(&mut a, &[K::Text(&answer), enter()]);
    assert!(a.status.as_deref().unwrap().contains("finished: all"), "{:?}", a.status);
    press(&mut a, &[enter()]);
    let next = a.course.chapters[chapter + 1].exercises[0].id().to_string();
    assert_eq!(id(&a), Some(next.as_str()));
    assert!(a.status.as_deref().unwrap().contains("finished"), "{:?}", a.status);
    // The chapter list marks the finished chapter and shows overall progress.
    press(&mut a, &[K::Code(KeyCode::Esc), K::Code(KeyCode::Esc), K::Code(KeyCode::Esc)]);
    assert_eq!(a.screen, Screen::Chapters);
    let screen = screen_text(&a);
    let row = screen.lines().find(|l| l.contains(&a.course.chapters[chapter].title)).unwrap();
    assert!(row.contains('✓'), "{row}");
    assert!(screen.contains(&format!("{}/205 solved", ids.len())), "{screen}");
    // u from the chapter list opens the next unsolved exercise from the cursor.
    press(&mut a, &[K::Text("u")]);
    assert_eq!(id(&a), Some(next.as_str()));
    // n goes on past a chapter's end.
    let mut b = app(80, 24);
    open(&mut b, &ids[ids.len() - 1]);
    press(&mut b, &[K::Code(KeyCode::Tab), K::Text("n")]);
    assert_eq!(id(&b), Some(b.course.chapters[chapter + 1].exercises[0].id()));
}

#[test]
fn attempts_are_timed_and_solved_exercises_come_back_for_review() {
    use lagrange::clock::Timestamp;
    let t0 = Timestamp::parse("2027-01-10T09:00:00Z").unwrap();
    let mut p = Progress::default();
    p.record_at("a", "1", false, t0);
    p.record_at("a", "2", true, t0);
    p.record_at("b", "2", true, t0);
    p.entry("c").hints_used = 1;
    p.record_at("c", "2", true, t0);
    let a = p.get("a").unwrap();
    assert_eq!(a.attempts[0].at.as_deref(), Some("2027-01-10T09:00:00Z"));
    assert_eq!(a.attempts[1].verdict, "correct");
    // After a mistake, a hint or cleanly: all come back the next day first (SM-2).
    assert!(p.due(t0).is_empty());
    let next_day = Timestamp { seconds: t0.seconds + 86_400, nanos: 0 };
    assert_eq!(p.due(next_day), vec!["a", "b", "c"]);
    // Review them on day two: the clean one waits 6 days, the one that needed the solution 1.
    p.start_round("b", next_day);
    p.record_at("b", "2", true, next_day);
    p.start_round("c", next_day);
    p.entry("c").round.as_mut().unwrap().solution = true;
    p.record_at("c", "2", true, next_day);
    let days = |p: &Progress, id: &str| p.get(id).unwrap().review.as_ref().unwrap().interval_days;
    assert_eq!((days(&p, "b"), days(&p, "c")), (6.0, 1.0));
    // A correct answer outside a round does not move the schedule.
    p.record_at("b", "2", true, next_day);
    assert_eq!(days(&p, "b"), 6.0);
    // Old files without times still read.
    let old: Progress = serde_json::from_str(
        r#"{"version":1,"exercises":{"x":{"attempts":[{"answer":"1","verdict":"correct"}],"solved":true}}}"#,
    )
    .unwrap();
    assert!(old.get("x").unwrap().attempts[0].at.is_none());
}

#[test]
fn the_review_row_lists_what_is_due_and_a_reset_hides_the_solution() {
    use lagrange::clock::Timestamp;
    let mut a = app(80, 24);
    let long_ago = Timestamp::parse("2020-01-01T00:00:00Z").unwrap();
    a.progress.entry("2.2-fermat-crossing").solution_seen = true;
    a.progress.record_at("2.2-fermat-crossing", "x", true, long_ago);
    let screen = screen_text(&a);
    assert!(screen.contains("Review: 1 exercise due again"), "{screen}");
    press(&mut a, &[K::Text("G")]);
    assert_eq!(a.chapter_cursor, a.review_row());
    press(&mut a, &[enter()]);
    assert_eq!(a.screen, Screen::Review);
    assert!(screen_text(&a).contains("2.2-fermat-crossing"));
    // Opening it starts a practice round: the worked solution seen before is hidden.
    let effects = press(&mut a, &[enter()]);
    assert_eq!(effects, vec![Effect::SaveProgress]);
    assert_eq!(id(&a), Some("2.2-fermat-crossing"));
    assert!(!a.study.as_ref().unwrap().solution_shown);
    assert!(!screen_text(&a).contains("Worked solution"));
    assert!(a.progress.get("2.2-fermat-crossing").unwrap().round.is_some());
    // Solving it ends the round and moves the review to later.
    let answer = right(&a, "2.2-fermat-crossing");
    press(&mut a, &[K::Text(&answer), enter()]);
    let e = a.progress.get("2.2-fermat-crossing").unwrap();
    assert!(e.round.is_none());
    assert!(!e.review.as_ref().unwrap().is_due(Timestamp::now()));
    // R resets any exercise the student has tried.
    press(&mut a, &[K::Code(KeyCode::Tab)]);
    assert!(a.study.as_ref().unwrap().solution_shown);
    let effects = press(&mut a, &[K::Text("R")]);
    assert_eq!(effects, vec![Effect::SaveProgress]);
    let s = a.study.as_ref().unwrap();
    assert!(!s.solution_shown && s.hints_shown == 0 && s.verdict.is_none());
    assert_eq!(a.context(), Context::Answer);
}

#[test]
fn search_goes_by_words_in_any_order_over_titles_ids_chapters_and_prompts() {
    let mut a = app(80, 24);
    press(&mut a, &[K::Text("/Noether")]);
    let found = a.search_matches();
    assert!(!found.is_empty(), "the chapter title 'Noether's theorem' is searched");
    let noether = a.course.chapters.iter().position(|c| c.title.contains("Noether")).unwrap();
    assert!(found.iter().any(|&(c, _)| c == noether));
    press(&mut a, &[K::Ctrl('u'), K::Text("pendulum double")]);
    let ids: Vec<&str> = a.search_matches().iter().map(|&(c, e)| a.course.chapters[c].exercises[e].id()).collect();
    assert!(ids.contains(&"8.4-double-pendulum-frequencies"), "{ids:?}");
    // Title and id matches rank before prompt-only ones.
    let title_hit = |i: &&str| {
        let ex = a.course.find(i).unwrap();
        let t = format!("{} {}", ex.spec.title, ex.id()).to_lowercase();
        t.contains("pendulum") && t.contains("double")
    };
    let first_miss = ids.iter().position(|i| !title_hit(i)).unwrap_or(ids.len());
    assert!(ids[first_miss..].iter().all(|i| !title_hit(i)), "{ids:?}");
    // Ctrl-W drops the last word.
    press(&mut a, &[K::Ctrl('w')]);
    assert_eq!(a.search.as_ref().unwrap().query.text(), "pendulum ");
    // In the lab, / searches the presets.
    let mut b = app(80, 24);
    press(&mut b, &[K::Text("G"), K::Code(KeyCode::Up), enter(), K::Text("/double")]);
    assert_eq!(b.screen, Screen::Lab);
    let rows = b.preset_matches();
    let lab = b.lab.as_ref().unwrap();
    assert!(
        !rows.is_empty()
            && rows.iter().all(|&i| {
                let name = &lab.presets[i];
                format!("{name} {}", b.course.systems.title(name).unwrap_or_default()).to_lowercase().contains("double")
            })
    );
    assert!(screen_text(&b).contains("Search systems"));
}

#[test]
fn choices_are_picked_with_arrows_or_digits_and_the_field_previews_and_scrolls() {
    let mut a = app(80, 24);
    let choice = a
        .course
        .exercises()
        .find(|e| e.kind().options().len() == 2 && !e.kind().options()[0].key.starts_with(|c: char| c.is_ascii_digit()))
        .unwrap()
        .id()
        .to_string();
    open(&mut a, &choice);
    let keys: Vec<String> = a.current_exercise().unwrap().kind().options().iter().map(|o| o.key.clone()).collect();
    press(&mut a, &[K::Code(KeyCode::Down)]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), keys[0]);
    press(&mut a, &[K::Code(KeyCode::Down)]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), keys[1]);
    press(&mut a, &[K::Code(KeyCode::Down)]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), keys[0], "the arrows cycle");
    press(&mut a, &[K::Ctrl('u'), K::Text("2")]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), keys[1], "a digit picks by number");
    // A formula field shows how it reads while typing, and why not when it cannot.
    let mut b = app(80, 24);
    open(&mut b, "9.2-legendre-power");
    press(&mut b, &[K::Text("2/3 p^(3/2")]);
    assert!(screen_text(&b).contains("Answer · "), "{}", screen_text(&b));
    press(&mut b, &[K::Text(")")]);
    assert!(screen_text(&b).contains("read as (2/3)*p^(3/2)"), "{}", screen_text(&b));
    // Ctrl-W deletes the word before the cursor.
    press(&mut b, &[K::Text(" + x"), K::Ctrl('w')]);
    assert_eq!(b.study.as_ref().unwrap().input.text(), "2/3 p^(3/2) + ");
    // A long answer scrolls, with a marker for what is out of sight.
    press(&mut b, &[K::Text(&"p + ".repeat(40))]);
    assert!(screen_text(&b).contains("◂ more"));
    press(&mut b, &[K::Code(KeyCode::Home)]);
    assert!(screen_text(&b).contains("more ▸"));
}

#[test]
fn one_esc_from_an_empty_field_goes_back_and_drafts_are_kept() {
    // Terminals without the kitty protocol deliver a quick Esc Esc as one Esc: from an empty
    // field one is enough to go back.
    let mut a = app(80, 24);
    open(&mut a, "2.2-fermat-crossing");
    press(&mut a, &[K::Code(KeyCode::Esc)]);
    assert_eq!(a.screen, Screen::Exercises);
    // With text in the field, Esc leaves the field and a second goes back; the draft waits.
    press(&mut a, &[enter(), K::Text("0.3"), K::Code(KeyCode::Esc)]);
    assert_eq!((a.screen, a.context()), (Screen::Exercise, Context::Text));
    press(&mut a, &[K::Code(KeyCode::Esc), K::Code(KeyCode::Enter)]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), "0.3", "the unsent answer came back");
    // n and N keep it too.
    press(&mut a, &[K::Code(KeyCode::Tab), K::Text("n"), K::Code(KeyCode::Tab), K::Text("N")]);
    assert_eq!(a.study.as_ref().unwrap().input.text(), "0.3");
}

#[test]
fn smaller_edges_of_the_screens() {
    // Help at the smallest size wraps at words (no row ends mid-word) and scrolls.
    let mut a = app(60, 18);
    open(&mut a, "2.2-fermat-crossing");
    press(&mut a, &[K::Code(KeyCode::F(1))]);
    let help = screen_text(&a);
    assert!(help.contains("↓ more"), "{help}");
    for row in help.lines().filter(|l| l.contains("asks")) {
        assert!(row.contains("(asks)") || row.contains("asks once") || row.contains("; asks)"), "{row}");
    }
    // In the lab, help shows the lab's keys.
    let mut b = app(80, 24);
    press(&mut b, &[K::Text("G"), K::Code(KeyCode::Up), enter(), K::Text("?")]);
    let help = screen_text(&b);
    assert!(help.contains("Lab: the list of systems") && help.contains("search the systems"), "{help}");
    assert!(!help.contains("next hint"), "{help}");
    // At 60 columns the footer keeps ? help and the way out.
    for (screen_id, want) in [(None, "q quit"), (Some("2.2-fermat-crossing"), "? help")] {
        let mut c = app(60, 18);
        if let Some(i) = screen_id {
            open(&mut c, i);
        }
        let text = screen_text(&c);
        let footer = text.lines().last().unwrap();
        assert!(footer.contains(want) && footer.contains("? help"), "{footer}");
    }
    // The side list grows with the width.
    let mut d = app(200, 60);
    open(&mut d, "2.2-fermat-crossing");
    let text = screen_text(&d);
    let top = text.lines().next().unwrap();
    let side = top.find('┐').map(|i| top[..i].chars().count()).unwrap();
    assert!(side > 38, "side list {side} columns at 200: {top}");
    // The search popup hides what is behind it.
    let mut e = app(80, 24);
    press(&mut e, &[K::Text("/zzzq")]);
    let text = screen_text(&e);
    assert!(!text.contains("Euler-Lagrange equations"), "{text}");
}

#[test]
fn a_warning_about_the_progress_file_stays_whole_on_the_chapter_screen() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("progress.json");
    std::fs::write(&path, b"{ broken").unwrap();
    let (mut a, _) = lagrange::tui::build_app_for(lagrange::course::bundled(), Some(&path), None);
    a.viewport = (60, 18);
    let first = screen_text(&a);
    let flat = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat(&first).contains("a fresh record started"), "{first}");
    press(&mut a, &[K::Code(KeyCode::Down), K::Code(KeyCode::Up)]);
    assert!(flat(&screen_text(&a)).contains("a fresh record started"), "still there after keys");
}

#[test]
fn color_always_keeps_colour_under_no_color() {
    use ratatui::crossterm::Command;
    use ratatui::crossterm::style::{Color, SetForegroundColor};
    const ROLE: &str = "LAGRANGE_TEST_COLOR_ROLE";
    if std::env::var_os(ROLE).is_some() {
        // In the child, NO_COLOR=1 is set: crossterm alone would write no colour at all.
        let ansi = |c: Color| {
            let mut s = String::new();
            SetForegroundColor(c).write_ansi(&mut s).unwrap();
            s
        };
        assert!(!ansi(Color::Red).contains("38;5;9"), "crossterm honours NO_COLOR by itself");
        lagrange::tui::apply_color(lagrange::tui::theme::ColorChoice::Always.colored(Some("1")));
        assert!(ansi(Color::Red).contains("38;5;9"), "{:?}", ansi(Color::Red));
        lagrange::tui::apply_color(lagrange::tui::theme::ColorChoice::Auto.colored(Some("1")));
        assert!(!ansi(Color::Red).contains("38;5;9"));
        return;
    }
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["color_always_keeps_colour_under_no_color", "--exact", "--test-threads=1"])
        .env(ROLE, "1")
        .env("NO_COLOR", "1")
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "the child's checks failed (run it with --nocapture to see)");
}

/// The lab, from the chapter list's lab row, with the preset `name` selected.
fn lab_on(a: &mut App, name: &str) {
    press(a, &[K::Text("G"), K::Code(KeyCode::Up), enter()]);
    assert_eq!(a.screen, Screen::Lab);
    let row = a.lab.as_ref().unwrap().presets.iter().position(|p| p == name).unwrap();
    press(a, &vec![K::Code(KeyCode::Down); row]);
}

#[test]
fn the_lab_works_off_the_ui_thread_keeps_the_static_analysis_and_can_be_cancelled() {
    // The orbit that falls into the centre: the screen stays live while it runs, and the
    // result keeps the accelerations and energy beside why the integration stopped.
    let mut a = app(100, 30);
    lab_on(&mut a, "relativistic-central");
    press(&mut a, &[enter()]);
    assert!(a.lab_busy());
    assert!(screen_text(&a).contains("Esc cancels"));
    press(&mut a, &[K::Code(KeyCode::Down), K::Code(KeyCode::Up)]);
    assert!(a.lab_busy() || a.poll_lab(), "keys are taken while it runs");
    a.wait_lab();
    let out = a.lab.as_ref().unwrap().output.join("\n");
    assert!(out.contains("energy"), "the static analysis is kept: {out}");
    assert!(out.contains("r = 0") || out.contains("r → 0") || out.contains("centre"), "{out}");
    assert!(!out.contains("NaN") && !out.contains("--"), "TUI words, no NaN, no CLI flags: {out}");
    // Esc while it runs cancels it (whether the worker saw the flag before finishing is a
    // race; either way the lab is free again and says what happened).
    let mut b = app(100, 30);
    lab_on(&mut b, "relativistic-central");
    press(&mut b, &[enter(), K::Code(KeyCode::Esc)]);
    assert!(b.status.as_deref().unwrap_or_default().contains("Cancelling") || !b.lab_busy());
    b.wait_lab();
    assert!(!b.lab_busy() && b.screen == Screen::Lab);
    let out = b.lab.as_ref().unwrap().output.join("\n");
    assert!(out.contains("Cancelled") || out.contains("energy"), "{out}");
}

#[test]
fn what_the_student_tester_found_stays_fixed() {
    use lagrange::clock::Timestamp;
    // A review session leads on through the exercises due, then says it is done.
    let mut a = app(80, 24);
    let long_ago = Timestamp::parse("2020-01-01T00:00:00Z").unwrap();
    for id in ["2.2-fermat-crossing", "1.3-pendulum-small-period"] {
        a.progress.record_at(id, "x", true, long_ago);
    }
    press(&mut a, &[K::Text("G"), enter(), enter()]);
    let first = id(&a).unwrap().to_string();
    let answer = right(&a, &first);
    press(&mut a, &[K::Text(&answer), enter()]);
    assert!(screen_text(&a).contains("the next exercise due for review"));
    press(&mut a, &[enter()]);
    let second = id(&a).unwrap().to_string();
    assert_ne!(first, second);
    assert!(a.progress.get(&second).unwrap().round.is_some(), "the next review is a practice round too");
    let answer = right(&a, &second);
    press(&mut a, &[K::Text(&answer), enter(), enter()]);
    assert_eq!(a.screen, Screen::Review);
    assert!(a.status.as_deref().unwrap().contains("Review done"));
    // Equations get the live reading too.
    let mut b = app(80, 24);
    open(&mut b, "1.2-pendulum-equation");
    press(&mut b, &[K::Text("ddtheta = -g/l sin(theta)")]);
    assert!(
        screen_text(&b).contains("read as ddtheta = -g/l*sin(theta)") || screen_text(&b).contains("read as ddtheta =")
    );
    // Lists and the lab's output mark what is out of sight at 60×18.
    let c = app(60, 18);
    assert!(screen_text(&c).contains("↓ more"), "{}", screen_text(&c));
    let mut d = app(60, 18);
    lab_on(&mut d, "double-pendulum");
    press(&mut d, &[enter()]);
    d.wait_lab();
    assert!(screen_text(&d).contains("↓ more (PgDn)"), "{}", screen_text(&d));
    let before = d.lab.as_ref().unwrap().max_scroll.get();
    press(&mut d, &vec![K::Code(KeyCode::PageDown); 50]);
    assert_eq!(d.lab.as_ref().unwrap().scroll, before, "PgDn stops at the end");
    // The footer offers ↑↓ for a choice's options, and PgDn only for a verdict that needs it.
    let mut e = app(200, 60);
    open(&mut e, "2.9-foucault-modes");
    press(&mut e, &[K::Text("sqrt(g/l), sqrt(g/l)"), enter()]);
    let footer = screen_text(&e).lines().last().unwrap().to_string();
    assert!(!footer.contains("PgDn"), "{footer}");
}
