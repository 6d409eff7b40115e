//! The help overlay, written from the key table: on the exercise screen the text-pane keys
//! and the answer-field keys side by side, elsewhere the list keys.

use super::App;
use crate::tui::app::{Context, Screen};
use crate::tui::keymap::help_rows;
use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

fn section(title: &str, ctx: Context) -> Vec<Line<'static>> {
    let mut lines = vec![Line::from(title.to_string())];
    for (keys, what) in help_rows(ctx) {
        lines.push(Line::from(format!(" {keys:<9} {what}")));
    }
    lines
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let on_exercise = app.screen == Screen::Exercise;
    let width = area.width.saturating_sub(4).min(if on_exercise { 84 } else { 50 });
    let height = area.height.saturating_sub(2).min(if on_exercise { 19 } else { 14 });
    let [popup] = Layout::horizontal([Constraint::Length(width)]).flex(Flex::Center).areas(area);
    let [popup] = Layout::vertical([Constraint::Length(height)]).flex(Flex::Center).areas(popup);
    frame.render_widget(Clear, popup);
    let block = Block::bordered().title(" Keys · Esc closes ");
    let inner = block.inner(popup);
    frame.render_widget(block, popup);
    let [main, foot] = Layout::vertical([Constraint::Min(1), Constraint::Length(2)]).areas(inner);
    if on_exercise {
        let [left, right] = Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(main);
        frame.render_widget(Paragraph::new(section("Exercise text", Context::Text)), left);
        frame.render_widget(Paragraph::new(section("Answer field", Context::Answer)), right);
    } else {
        frame.render_widget(Paragraph::new(section("Chapters and exercises", Context::Lists)), main);
    }
    let example = "Answers: 2 g/l, sqrt(2) or √2, dtheta or θ̇, x^2 or x², delta(j,k), eps(i,j,k), inf";
    frame.render_widget(Paragraph::new(example).wrap(Wrap { trim: true }), foot);
}
