//! Shared test helpers: the snapshot folder, headless TUI driving, course loading.
#![allow(dead_code)]

use lagrange::course::{self, Course};
use lagrange::progress::Progress;
use lagrange::tui::app::App;
use lagrange::tui::keymap::action_for;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// insta settings that keep every snapshot in the top-level `snapshots/` folder.
pub fn snapshot_settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

/// The folder of the frozen fixture course (see tests/fixtures/README.md).
pub const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/course");

/// The fixture course, for snapshots that list a whole course.
pub fn fixture() -> Course {
    let loaded = course::load::load_dir(std::path::Path::new(FIXTURE)).expect("the fixture course");
    assert!(loaded.problems.is_empty(), "fixture problems: {:?}", loaded.problems);
    loaded.course
}

/// Copies the fixture course's files into `dest`.
pub fn copy_fixture(dest: &std::path::Path) {
    std::fs::create_dir_all(dest).unwrap();
    for e in std::fs::read_dir(FIXTURE).unwrap().flatten() {
        std::fs::copy(e.path(), dest.join(e.file_name())).unwrap();
    }
}

pub fn bundled() -> Course {
    let loaded = course::bundled();
    assert!(loaded.problems.is_empty(), "bundled exercises have problems: {:?}", loaded.problems);
    loaded.course
}

/// A fresh app on the bundled course with no progress, sized `w`×`h`.
pub fn app(w: u16, h: u16) -> App {
    let mut a = App::new(bundled(), Vec::new(), Progress::default());
    a.viewport = (w, h);
    a
}

/// A fresh app on the frozen fixture course, for snapshots of whole-course screens that
/// should not change each time the bundled course grows.
pub fn fixture_app(w: u16, h: u16) -> App {
    let mut a = App::new(fixture(), Vec::new(), Progress::default());
    a.viewport = (w, h);
    a
}

/// A key event as crossterm reports it.
#[derive(Clone)]
pub enum K<'a> {
    Code(KeyCode),
    Ctrl(char),
    Text(&'a str),
}

/// Sends the keys as crossterm would report them; returns the effects the app asked for, in
/// order, so tests can assert that (say) a hint requests a save.
pub fn press(app: &mut App, keys: &[K]) -> Vec<lagrange::tui::app::Effect> {
    let mut effects = Vec::new();
    // As the terminal loop does: a key with no action still drops a pending question.
    let mut send = |ev: KeyEvent| match action_for(app.context(), &ev) {
        Some(action) => effects.extend(app.update(action)),
        None => app.unbound_key(),
    };
    for k in keys {
        match k {
            K::Code(c) => send(KeyEvent::new(*c, KeyModifiers::NONE)),
            K::Ctrl(c) => send(KeyEvent::new(KeyCode::Char(*c), KeyModifiers::CONTROL)),
            K::Text(t) => {
                for c in t.chars() {
                    send(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
                }
            }
        }
    }
    effects
}

/// One bundled chapter or systems file by name.
pub fn bundled_file(name: &str) -> String {
    course::BUNDLED.iter().find(|(n, _)| *n == name).map(|(_, t)| t.to_string()).expect("a bundled file")
}

/// Opens the exercise list of chapter `number` from the chapter list.
pub fn open_chapter(app: &mut App, number: &str) {
    let ci = app.course.chapters.iter().position(|c| c.number == number).expect("the chapter");
    let mut keys: Vec<K> = (0..ci).map(|_| K::Code(KeyCode::Down)).collect();
    keys.push(K::Code(KeyCode::Enter));
    press(app, &keys);
}

/// Navigates from the chapter list to exercise `id` with the keys a student would press.
pub fn open(app: &mut App, id: &str) {
    let (ci, ei) = app
        .course
        .chapters
        .iter()
        .enumerate()
        .find_map(|(ci, c)| c.exercises.iter().position(|e| e.id() == id).map(|ei| (ci, ei)))
        .unwrap_or_else(|| panic!("no exercise {id}"));
    let mut keys = vec![];
    keys.extend((0..ci).map(|_| K::Code(KeyCode::Down)));
    keys.push(K::Code(KeyCode::Enter));
    keys.extend((0..ei).map(|_| K::Code(KeyCode::Down)));
    keys.push(K::Code(KeyCode::Enter));
    press(app, &keys);
    assert_eq!(app.current_exercise().map(lagrange::course::Exercise::id), Some(id));
}

/// Renders the app headlessly and returns the backend (its Display is the screen text).
pub fn render(app: &App) -> TestBackend {
    let (w, h) = app.viewport;
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("test backend");
    t.draw(|f| lagrange::tui::view::draw(f, app)).expect("draw");
    t.backend().clone()
}

/// The screen as plain text lines (for assertions).
pub fn screen_text(app: &App) -> String {
    let b = render(app);
    let buf = b.buffer();
    let mut out = String::new();
    for y in 0..buf.area.height {
        for x in 0..buf.area.width {
            out.push_str(buf[(x, y)].symbol());
        }
        out.push('\n');
    }
    out
}
