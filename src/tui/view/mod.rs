//! Drawing: every screen is a function of the [`App`] state. Nothing here changes state,
//! except recording the text pane's scroll limits (like ratatui's stateful widgets).

mod chapters;
mod exercise;
mod exercises;
mod help;
mod lab;
mod review;
mod search;

use super::app::{App, Screen};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};
use unicode_width::UnicodeWidthStr;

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
    // A long message takes up to three lines of footer rather than being cut off.
    // (The key hints are built after the body: they depend on what it just laid out.)
    let footer_height = footer_lines(app, area.width as usize).len() as u16;
    let [body, footer] = Layout::vertical([Constraint::Min(1), Constraint::Length(footer_height)]).areas(area);
    match app.screen {
        Screen::Chapters => chapters::draw(frame, body, app),
        Screen::Exercises => exercises::draw(frame, body, app),
        Screen::Exercise => exercise::draw(frame, body, app),
        Screen::Lab => lab::draw(frame, body, app),
        Screen::Review => review::draw(frame, body, app),
    }
    frame.render_widget(Paragraph::new(footer_lines(app, area.width as usize)), footer);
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

/// The footer's key hints: the screen's keys, most useful first, then the ones that must
/// always show (help, and how to leave).
fn key_hints(app: &App) -> (&'static [&'static str], &'static [&'static str]) {
    use super::app::Context;
    match app.context() {
        Context::Help => (&["↑↓ scroll"], &["Esc close help"]),
        Context::TooSmall => (&[], &["q quit"]),
        Context::Search => (&["type words to search", "↑↓ choose", "Enter open"], &["Esc cancel"]),
        Context::Lists if app.assignment.is_some() => {
            (&["↑↓ move", "Enter open", "w write submission", "u next unsolved"], &["? help", "q quit"])
        }
        Context::Lists if app.screen == Screen::Chapters => {
            (&["↑↓ move", "Enter open", "u next unsolved", "/ search"], &["? help", "q quit"])
        }
        Context::Review => (&["↑↓ move", "Enter practise", "Esc back"], &["? help", "q quit"]),
        Context::Lab if app.lab_busy() => (&["analysing…", "↑↓ move"], &["Esc cancel", "? help"]),
        Context::Lab => {
            (&["↑↓ move", "Enter analyse", "PgDn more", "Tab type L", "p plot", "/ search"], &["Esc back", "? help"])
        }
        Context::LabInput => (&["Enter analyse", "Ctrl-U clear"], &["Tab/Esc list", "? help"]),
        Context::Lists => {
            (&["↑↓ move", "Enter open", "Esc back", "u next unsolved", "/ search"], &["? help", "q quit"])
        }
        Context::Text => (
            &["Tab answer", "h hint", "s solution", "p plot", "n/N next/prev", "u unsolved", "R reset"],
            &["Esc back", "? help"],
        ),
        Context::Answer => {
            let choice = app.current_exercise().is_some_and(|e| !e.kind().options().is_empty());
            let long = app.study.as_ref().is_some_and(|s| s.verdict_max.get() > 0);
            let keys: &'static [&'static str] = match (choice, long) {
                (true, true) => &["Enter check", "↑↓ options", "PgDn verdict", "F2 hint", "F3 solution"],
                (true, false) => &["Enter check", "↑↓ options", "F2 hint", "F3 solution"],
                (false, true) => &["Enter check", "PgDn verdict", "↑↓ history", "F2 hint", "F3 solution"],
                (false, false) => &["Enter check", "↑↓ history", "F2 hint", "F3 solution"],
            };
            (keys, &["Esc leave field", "? help"])
        }
    }
}

/// As many of `items` as fit in `width` with all of `always` after them.
fn fit_hints(items: &[&str], always: &[&str], width: usize) -> String {
    let tail = always.join(" · ");
    let mut out = String::new();
    for item in items {
        let candidate = if out.is_empty() { item.to_string() } else { format!("{out} · {item}") };
        if candidate.width() + 3 + tail.width() + 1 > width {
            break;
        }
        out = candidate;
    }
    if out.is_empty() { format!(" {tail}") } else { format!(" {out} · {tail}") }
}

fn footer_lines(app: &App, width: usize) -> Vec<Line<'static>> {
    match &app.status {
        Some(msg) => {
            let mut lines: Vec<Line> = crate::text::wrap(msg, width.saturating_sub(2).max(10))
                .into_iter()
                .map(|l| Line::from(Span::styled(format!(" {l}"), app.theme.invalid)))
                .collect();
            lines.truncate(3);
            lines
        }
        None => {
            let (items, always) = key_hints(app);
            vec![Line::from(Span::styled(fit_hints(items, always, width), app.theme.dim))]
        }
    }
}

/// A list's block with `↑ more` / `↓ more` where rows are out of sight. The list state is
/// built afresh each frame, so ratatui scrolls just enough to show the selected row: the
/// first visible row is `selected + 1 − visible` when that is positive.
pub fn list_block(
    block: ratatui::widgets::Block<'static>,
    rows: usize,
    selected: usize,
    height: u16,
) -> ratatui::widgets::Block<'static> {
    let visible = height.saturating_sub(2) as usize;
    if visible == 0 || rows <= visible {
        return block;
    }
    let first = (selected + 1).saturating_sub(visible);
    let mut block = block;
    if first + visible < rows {
        block = block.title_bottom(Line::from(" ↓ more ").left_aligned());
    }
    if first > 0 {
        block = block.title_bottom(Line::from(" ↑ more ").left_aligned());
    }
    block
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
