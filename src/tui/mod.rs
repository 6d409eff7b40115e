//! The study TUI, in model / update / view form: [`app::App`] holds all state,
//! [`keymap`] turns key events into [`app::Action`]s, [`app::App::update`] applies them,
//! [`view::draw`] renders a frame from the state. [`run`] is the terminal loop around them.

pub mod app;
pub mod input;
pub mod keymap;
pub mod view;

use crate::course::Loaded;
use crate::progress;
use app::{App, Effect};
use ratatui::crossterm::event::{self, Event};
use std::path::PathBuf;

/// Builds the app from a loaded course and the progress at `progress_path`.
pub fn build_app(loaded: Loaded, progress_path: Option<&std::path::Path>) -> App {
    build_app_for(loaded, progress_path, None)
}

/// As [`build_app`], for a student's own variants (remembered in the progress file).
pub fn build_app_for(loaded: Loaded, progress_path: Option<&std::path::Path>, student: Option<String>) -> App {
    let (progress, warning) = match progress_path {
        Some(p) => {
            let l = progress::load(p);
            (l.progress, l.warning)
        }
        None => (
            progress::Progress::default(),
            Some("no data directory found: progress will not be saved (use --progress PATH)".into()),
        ),
    };
    let mut app = App::new(loaded.course, loaded.problems, progress);
    if let Some(s) = student.map(|s| s.trim().to_string()).filter(|s| !s.is_empty()) {
        app.progress.student = Some(s);
    }
    if let Some(w) = warning {
        app.status = Some(w);
    }
    app
}

/// Runs the TUI until the user quits. The terminal is restored on every exit path: normal
/// return, error, and panic (ratatui's hook restores it before the panic message).
pub fn run(loaded: Loaded, progress_path: Option<PathBuf>, student: Option<String>) -> std::io::Result<()> {
    let mut app = build_app_for(loaded, progress_path.as_deref(), student);
    let mut terminal = ratatui::init();
    let result = event_loop(&mut terminal, &mut app, progress_path.as_deref());
    ratatui::restore();
    result
}

fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    app: &mut App,
    path: Option<&std::path::Path>,
) -> std::io::Result<()> {
    loop {
        let size = terminal.size()?;
        app.viewport = (size.width, size.height);
        terminal.draw(|f| view::draw(f, app))?;
        let Event::Key(key) = event::read()? else { continue }; // resizes just redraw
        let Some(action) = keymap::action_for(app.context(), &key) else { continue };
        for effect in app.update(action) {
            match effect {
                Effect::SaveProgress => {
                    if let Some(p) = path
                        && let Err(e) = progress::save(p, &app.progress)
                    {
                        app.status = Some(format!("could not save progress to {}: {e}", p.display()));
                    }
                }
                Effect::Quit => return Ok(()),
            }
        }
    }
}
