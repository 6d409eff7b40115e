//! The review list: solved exercises that are due again, soonest first, with when each was
//! last solved and its interval.

use super::App;
use crate::text::fit;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Block, List, ListItem, ListState, Paragraph, Wrap};

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let items = app.review_items();
    let block = Block::bordered().title(format!(" Review · {} due · Enter practises one · Esc back ", items.len()));
    if items.is_empty() {
        let next = app
            .progress
            .exercises
            .values()
            .filter_map(|e| e.review.as_ref().map(|c| c.due.clone()))
            .min()
            .map(|d| format!(" The next comes due at {d}."))
            .unwrap_or_default();
        let text = format!(
            "Nothing is due for review.{next} A solved exercise comes back after 1 day, then 6 days, then longer \
             each time it is solved cleanly; sooner when it needed a hint or the worked solution."
        );
        frame.render_widget(Paragraph::new(text).block(block).wrap(Wrap { trim: true }), area);
        return;
    }
    let width = area.width.saturating_sub(4) as usize;
    let rows: Vec<ListItem> = items
        .iter()
        .map(|&(c, e)| {
            let ex = &app.course.chapters[c].exercises[e];
            let card = app.progress.get(ex.id()).and_then(|p| p.review.as_ref());
            let when = card.map(|c| format!("came back after {} d", c.interval_days)).unwrap_or_default();
            let mark = if app.progress.get(ex.id()).is_some_and(|p| p.round.is_some()) {
                "↻"
            } else {
                super::mark(app.progress.status(ex.id()))
            };
            ListItem::new(fit(&format!("{mark} {}  {}  ({when})", ex.id(), ex.spec.title), width))
        })
        .collect();
    let block = super::list_block(block, rows.len(), app.review_cursor.min(items.len() - 1), area.height);
    let list = List::new(rows).block(block).highlight_style(app.theme.selected).highlight_symbol("> ");
    let mut state = ListState::default().with_selected(Some(app.review_cursor.min(items.len() - 1)));
    frame.render_stateful_widget(list, area, &mut state);
}
