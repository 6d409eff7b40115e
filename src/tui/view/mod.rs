//! Drawing: every screen is a function of the [`App`] state. Nothing here changes state,
//! except recording the text pane's scroll limits (like ratatui's stateful widgets).

mod chapters;
mod exercise;
mod exercises;
mod help;
mod lab;
mod search;

use super::app::{App, Screen};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

/// The smallest terminal the screens are laid out for.
pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 18;
/// From this width on, the exercise screen shows the chapter's exercises beside it.
pub const WIDE: u16 = 110;

pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        too_small(frame, area);
        return;
    }
    let [body, footer] = Layout::vertical([Constraint::Min(1), Constraint::Length(1)]).areas(area);
    match app.screen {
        Screen::Chapters => chapters::draw(frame, body, app),
        Screen::Exercises => exercises::draw(frame, body, app),
        Screen::Exercise => exercise::draw(frame, body, app),
        Screen::Lab => lab::draw(frame, body, app),
    }
    draw_footer(frame, footer, app);
    if app.search.is_some() {
        search::draw(frame, body, app);
    }
    if app.help_open {
        help::draw(frame, area, app);
    }
}

fn too_small(frame: &mut Frame, area: Rect) {
    let text = vec![
        Line::from("lagrange needs a larger terminal."),
        Line::from(format!("At least {MIN_WIDTH}×{MIN_HEIGHT}; this one is {}×{}.", area.width, area.height)),
        Line::from("Enlarge the window, or press q to quit."),
    ];
    frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }), area);
}

fn key_hints(app: &App) -> &'static str {
    use super::app::Context;
    match app.context() {
        Context::Help => "Esc close help",
        Context::TooSmall => "q quit",
        Context::Search => "type to search ids and titles · ↑↓ choose · Enter open · Esc cancel",
        Context::Lists if app.screen == Screen::Chapters => "↑↓ move · Enter open · / search · ? help · q quit",
        Context::Lab => "↑↓ move · Enter analyse · Tab type L · p plot · PgUp/PgDn scroll · Esc back",
        Context::Answer if app.screen == Screen::Lab => {
            "Enter analyse · Ctrl-U clear · Tab/Esc back to the list · ? help"
        }
        Context::Lists => "↑↓ move · Enter open · Esc back · / search · ? help · q quit",
        Context::Text => "h hint · s solution · p plot · Tab answer · n/N next/prev · Esc back · ? help",
        Context::Answer => "Enter check · ↑↓ history · F2 hint · F3 solution · Tab/Esc keys · ? help",
    }
}

fn draw_footer(frame: &mut Frame, area: Rect, app: &App) {
    let line = match &app.status {
        Some(msg) => Line::from(Span::styled(format!(" {msg}"), app.theme.invalid)),
        None if app.assignment.is_some() && matches!(app.context(), super::app::Context::Lists) => {
            Line::from(Span::styled(" ↑↓ move · Enter open · w write submission · ? help · q quit", app.theme.dim))
        }
        None => Line::from(Span::styled(format!(" {}", key_hints(app)), app.theme.dim)),
    };
    frame.render_widget(Paragraph::new(line), area);
}

/// A completion bar such as `████░░░░`.
pub fn bar(done: usize, total: usize, width: usize) -> String {
    let filled = (done * width + total / 2).checked_div(total).unwrap_or(0).min(width);
    format!("{}{}", "█".repeat(filled), "░".repeat(width - filled))
}

/// The status mark of an exercise in lists.
pub fn mark(status: crate::progress::Status) -> &'static str {
    match status {
        crate::progress::Status::Solved => "✓",
        crate::progress::Status::Attempted => "✗",
        crate::progress::Status::New => "·",
    }
}
