//! The study TUI, in model / update / view form: [`app::App`] holds all state,
//! [`keymap`] turns key events into [`app::Action`]s, [`app::App::update`] applies them,
//! [`view::draw`] renders a frame from the state. [`run`] is the terminal loop around them.

pub mod app;
pub mod input;
pub mod keymap;
pub mod theme;
pub mod view;

use crate::course::Loaded;
use crate::progress;
use app::{Action, App, Effect};
use ratatui::crossterm::event::{self, Event};
use std::path::{Path, PathBuf};

/// What a TUI session is for: whose variants, which assignment (if any), where the w key
/// writes the submission, and whether there is colour.
#[derive(Debug, Clone, Default)]
pub struct Session {
    pub student: Option<String>,
    pub assignment: Option<crate::course::Assignment>,
    /// The assignment's file, which the w key never writes over.
    pub assignment_path: Option<PathBuf>,
    pub submission: Option<PathBuf>,
    pub colored: bool,
}

/// Builds the app from a loaded course and the progress at `progress_path`.
pub fn build_app(loaded: Loaded, progress_path: Option<&std::path::Path>) -> App {
    build_app_for(loaded, progress_path, None).0
}

/// As [`build_app`], for a student's own variants (remembered in the progress file). Also
/// returns where progress may be saved: nowhere when the file exists but could not be read.
pub fn build_app_for(
    loaded: Loaded,
    progress_path: Option<&std::path::Path>,
    student: Option<String>,
) -> (App, Option<PathBuf>) {
    let (progress, warning, save_to) = match progress_path {
        Some(p) => {
            let l = progress::load(p);
            (l.progress, l.warning, l.can_save.then(|| p.to_path_buf()))
        }
        None => (
            progress::Progress::default(),
            Some("no data directory found: progress will not be saved (use --progress PATH)".into()),
            None,
        ),
    };
    let mut app = App::new(loaded.course, loaded.problems, progress);
    if let Some(s) = student.map(|s| s.trim().to_string()).filter(|s| !s.is_empty()) {
        app.progress.student = Some(s);
    }
    if let Some(w) = warning {
        // The footer line fades at the next key; the notice stays on the chapter screen.
        app.status = Some(w.clone());
        app.notice = Some(match app.notice.take() {
            Some(n) => format!("{w}\n{n}"),
            None => w,
        });
    }
    (app, save_to)
}

/// Runs the TUI until the user quits, opening where the student left off ([`App::resume`]).
/// The terminal is restored on every exit path: normal return, error, and panic (ratatui's
/// hook restores it before the panic message; ours, installed first, turns bracketed paste
/// and mouse capture off again).
pub fn run(loaded: Loaded, progress_path: Option<PathBuf>, session: Session) -> std::io::Result<()> {
    use ratatui::crossterm::event::{
        DisableBracketedPaste, DisableMouseCapture, EnableBracketedPaste, EnableMouseCapture, KeyboardEnhancementFlags,
        PopKeyboardEnhancementFlags, PushKeyboardEnhancementFlags,
    };
    use ratatui::crossterm::execute;
    let (mut app, save_to) = build_app_for(loaded, progress_path.as_deref(), session.student);
    app.theme = theme::Theme::new(session.colored);
    apply_color(session.colored);
    if let Some(a) = session.assignment
        && let Err(e) = app.start_assignment(a, session.submission)
    {
        return Err(std::io::Error::other(e));
    }
    app.assignment_path = session.assignment_path;
    app.resume();
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let _ = execute!(std::io::stdout(), DisableBracketedPaste, DisableMouseCapture);
        let _ = execute!(std::io::stdout(), PopKeyboardEnhancementFlags);
        previous(info);
    }));
    let mut terminal = ratatui::init();
    // A paste then arrives as one event, not as thousands of key presses; the wheel scrolls
    // the text pane (hold Shift to select text with the mouse in most terminals).
    let _ = execute!(std::io::stdout(), EnableBracketedPaste, EnableMouseCapture);
    // Where the terminal speaks the kitty keyboard protocol, Esc is a sequence of its own,
    // so two quick presses stay two (in the classic encoding crossterm reads ESC ESC as one).
    let enhanced = ratatui::crossterm::terminal::supports_keyboard_enhancement().unwrap_or(false);
    if enhanced {
        let _ = execute!(
            std::io::stdout(),
            PushKeyboardEnhancementFlags(KeyboardEnhancementFlags::DISAMBIGUATE_ESCAPE_CODES)
        );
    }
    let result = event_loop(&mut terminal, &mut app, save_to.as_deref());
    if enhanced {
        let _ = execute!(std::io::stdout(), PopKeyboardEnhancementFlags);
    }
    let _ = execute!(std::io::stdout(), DisableBracketedPaste, DisableMouseCapture);
    ratatui::restore();
    result
}

/// Tells crossterm whether to write colours. It drops them on its own when NO_COLOR is set,
/// which would silently defeat `--color always`; our [`theme::ColorChoice`] has already
/// weighed NO_COLOR, so its answer is final.
pub fn apply_color(colored: bool) {
    ratatui::crossterm::style::force_color_output(colored);
}

/// Events handled between two frames at most: a burst of input (a paste into a terminal
/// without bracketed paste) is applied in one go instead of one redraw per character.
const EVENTS_PER_FRAME: usize = 4096;

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut App, save_to: Option<&Path>) -> std::io::Result<()> {
    loop {
        app.poll_lab();
        let size = terminal.size()?;
        app.viewport = (size.width, size.height);
        terminal.draw(|f| view::draw(f, app))?;
        // While the lab works, redraw ten times a second for its progress line.
        if app.lab_busy() && !event::poll(std::time::Duration::from_millis(100))? {
            continue;
        }
        let mut handled = 0;
        loop {
            let action = match event::read()? {
                Event::Key(key) => {
                    let action = keymap::action_for(app.context(), &key);
                    if action.is_none() && key.kind != event::KeyEventKind::Release {
                        app.unbound_key();
                    }
                    action
                }
                Event::Paste(text) => keymap::action_for_paste(app.context(), &text),
                Event::Mouse(m) => keymap::action_for_mouse(app.context(), m.kind),
                _ => None, // resizes just redraw
            };
            if let Some(action) = action
                && carry_out(app, action, save_to)
            {
                return Ok(());
            }
            handled += 1;
            if handled >= EVENTS_PER_FRAME || !event::poll(std::time::Duration::ZERO)? {
                break;
            }
        }
    }
}

/// Applies one action and carries out its effects: saves progress (only where it may be
/// saved, see [`build_app_for`]) and reports whether to quit. Headless tests call this too.
pub fn carry_out(app: &mut App, action: Action, save_to: Option<&Path>) -> bool {
    for effect in app.update(action) {
        match effect {
            Effect::SaveProgress => {
                // Merged with the file under a lock: another window's work is kept (and seen).
                if let Some(p) = save_to
                    && let Err(e) = progress::save_merged(p, &mut app.progress)
                {
                    app.status = Some(format!("could not save progress to {}: {e}", p.display()));
                }
            }
            Effect::Quit => return true,
            Effect::WriteSubmission => app.write_submission(),
        }
    }
    false
}
