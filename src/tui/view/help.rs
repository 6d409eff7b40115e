//! The help overlay, written from the key table: on the exercise screen the text-pane keys
//! and the answer-field keys (side by side when there is room, one after the other when not),
//! in the lab the lab's keys, elsewhere the list keys. Rows wrap at word boundaries under
//! their description; what does not fit scrolls (↑↓ PgUp PgDn).

use super::App;
use crate::text::wrap;
use crate::tui::app::{Context, Screen};
use crate::tui::keymap::help_rows;
use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

/// Width of the key column.
const KEYS: usize = 12;

fn section(title: &str, ctx: Context, width: usize, assignment: bool) -> Vec<Line<'static>> {
    let mut lines = vec![Line::from(title.to_string())];
    for (keys, what) in help_rows(ctx, assignment) {
        let text_width = width.saturating_sub(KEYS + 2).max(8);
        for (i, part) in wrap(what, text_width).into_iter().enumerate() {
            let k = if i == 0 { keys } else { "" };
            lines.push(Line::from(format!(" {k:<w$} {part}", w = KEYS)));
        }
    }
    lines
}

/// The help's sections for the screen the student is on.
fn sections(app: &App) -> Vec<(&'static str, Context)> {
    match app.screen {
        Screen::Exercise => vec![("Exercise text", Context::Text), ("Answer field", Context::Answer)],
        Screen::Lab => {
            vec![("Lab: the list of systems", Context::Lab), ("Lab: typing a Lagrangian", Context::LabInput)]
        }
        Screen::Review => vec![("Review", Context::Review)],
        _ => vec![("Chapters and exercises", Context::Lists)],
    }
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let parts = sections(app);
    let two = parts.len() == 2;
    let width = area.width.saturating_sub(4).min(if two { 96 } else { 60 });
    let inner_w = width.saturating_sub(2) as usize;
    let side_by_side = two && inner_w >= 84;
    let col_w = if side_by_side { inner_w / 2 } else { inner_w };
    let columns: Vec<Vec<Line>> = parts.iter().map(|(t, c)| section(t, *c, col_w, app.assignment.is_some())).collect();
    let length = if side_by_side {
        columns.iter().map(Vec::len).max().unwrap_or(0)
    } else {
        columns.iter().map(Vec::len).sum::<usize>() + columns.len().saturating_sub(1)
    };
    let example = "Answers: 2 g/l, sqrt(2) or √2, dtheta or θ̇, x^2 or x², delta(j,k), eps(i,j,k), inf";
    let foot_h = wrap(example, inner_w).len() as u16;
    // As tall as the keys need, at most the screen less a line above and below.
    let height = (length as u16 + foot_h + 2).min(area.height.saturating_sub(2));
    let [popup] = Layout::horizontal([Constraint::Length(width)]).flex(Flex::Center).areas(area);
    let [popup] = Layout::vertical([Constraint::Length(height)]).flex(Flex::Center).areas(popup);
    frame.render_widget(Clear, popup);
    let visible = popup.height.saturating_sub(2 + foot_h) as usize;
    let most = length.saturating_sub(visible) as u16;
    let at = app.help_scroll.min(most);
    let mut block = Block::bordered().title(" Keys · Esc closes ");
    if at < most {
        block = block.title_bottom(Line::from(" ↓ more ").right_aligned());
    }
    if at > 0 {
        block = block.title_bottom(Line::from(" ↑ more ").left_aligned());
    }
    let inner = block.inner(popup);
    frame.render_widget(block, popup);
    let [main, foot] = Layout::vertical([Constraint::Min(1), Constraint::Length(foot_h)]).areas(inner);
    if side_by_side {
        let [left, right] = Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(main);
        let mut columns = columns.into_iter();
        frame.render_widget(Paragraph::new(columns.next().unwrap_or_default()).scroll((at, 0)), left);
        frame.render_widget(Paragraph::new(columns.next().unwrap_or_default()).scroll((at, 0)), right);
    } else {
        let mut lines = Vec::new();
        for (i, c) in columns.into_iter().enumerate() {
            if i > 0 {
                lines.push(Line::default());
            }
            lines.extend(c);
        }
        frame.render_widget(Paragraph::new(lines).scroll((at, 0)), main);
    }
    frame.render_widget(Paragraph::new(example).wrap(Wrap { trim: true }), foot);
}
