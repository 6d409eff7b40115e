//! The exercises of one chapter, with status marks.

use super::{App, mark};
use crate::text::fit;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::widgets::{Block, List, ListItem, ListState};
use unicode_width::UnicodeWidthStr;

/// The exercise list of a chapter, as list items sized for `width` columns.
pub fn items(app: &App, chapter: usize, width: usize, with_ids: bool) -> Vec<ListItem<'static>> {
    let Some(ch) = app.course.chapters.get(chapter) else { return Vec::new() };
    let id_width = ch.exercises.iter().map(|e| e.id().len()).max().unwrap_or(0);
    ch.exercises
        .iter()
        .map(|e| {
            let practising = app.progress.get(e.id()).is_some_and(|p| p.round.is_some());
            let m = if practising { "↻" } else { mark(app.progress.status(e.id())) };
            // Points before the title, so that a narrow list never cuts them off.
            let pts =
                app.points(e.id()).map(|p| format!("{:>4} pt ", crate::grade::report::num(p))).unwrap_or_default();
            let text = if with_ids && width > id_width + 20 {
                format!("{m} {} {pts}{}", fit(e.id(), id_width), e.spec.title)
            } else {
                format!("{m} {pts}{}", e.spec.title)
            };
            // The answer kind at the right, where there is room for it beside the whole title.
            let kind = e.kind().name().replace('_', "-");
            if with_ids && text.width() + 17 <= width {
                ListItem::new(format!("{} {:>16}", fit(&text, width - 17), kind))
            } else {
                ListItem::new(fit(&text, width))
            }
        })
        .collect()
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some(ch) = app.course.chapters.get(app.chapter_cursor) else { return };
    let (done, total) = app.chapter_progress(app.chapter_cursor);
    let block =
        Block::bordered().title(format!(" {} · {} · {done}/{total} solved ", app.chapter_label(&ch.number), ch.title));
    let width = area.width.saturating_sub(4) as usize;
    let rows = items(app, app.chapter_cursor, width, true);
    let block = super::list_block(block, rows.len(), app.exercise_cursor, area.height);
    let list = List::new(rows).block(block).highlight_style(app.theme.selected).highlight_symbol("> ");
    let mut state = ListState::default().with_selected(Some(app.exercise_cursor));
    frame.render_stateful_widget(list, area, &mut state);
}
