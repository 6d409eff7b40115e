//! The `/` search overlay: the query, then every exercise holding all its words (ranked), or
//! in the lab every preset system, with the selected one highlighted.

use super::App;
use crate::text::{fit, window};
use ratatui::Frame;
use ratatui::layout::{Constraint, Flex, Layout, Position, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, List, ListItem, ListState, Paragraph};

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some(search) = &app.search else { return };
    let width = area.width.saturating_sub(4).min(90);
    let height = area.height.saturating_sub(2).min(22);
    let [popup] = Layout::horizontal([Constraint::Length(width)]).flex(Flex::Center).areas(area);
    let [popup] = Layout::vertical([Constraint::Length(height)]).flex(Flex::Center).areas(popup);
    frame.render_widget(Clear, popup);
    let presets = search.target == crate::tui::app::SearchTarget::Presets;
    let row_width = (popup.width as usize).saturating_sub(4);
    let rows: Vec<String> = if presets {
        let lab_presets = app.lab.as_ref().map(|l| l.presets.as_slice()).unwrap_or_default();
        app.preset_matches()
            .into_iter()
            .filter_map(|i| lab_presets.get(i))
            .map(|name| format!("{name}  {}", app.course.systems.title(name).unwrap_or_default()))
            .collect()
    } else {
        app.search_matches()
            .into_iter()
            .map(|(c, e)| {
                let ex = &app.course.chapters[c].exercises[e];
                format!("{} {}  {}", super::mark(app.progress.status(ex.id())), ex.id(), ex.spec.title)
            })
            .collect()
    };
    let title = format!(
        " Search {} · {} match{} · Enter opens · Esc cancels ",
        if presets { "systems" } else { "exercises" },
        rows.len(),
        if rows.len() == 1 { "" } else { "es" }
    );
    let block = Block::bordered().title(title).border_style(app.theme.focus);
    let inner = block.inner(popup);
    frame.render_widget(block, popup);
    let [query_area, list_area] = Layout::vertical([Constraint::Length(2), Constraint::Min(1)]).areas(inner);
    let text = search.query.text();
    let field = (query_area.width as usize).saturating_sub(3);
    let cursor = search.query.cursor_column();
    let start = cursor.saturating_sub(field.saturating_sub(1));
    frame.render_widget(Paragraph::new(Line::from(format!("/ {}", window(&text, start, field)))), query_area);
    frame.set_cursor_position(Position::new(query_area.x + 2 + (cursor - start).min(field) as u16, query_area.y));
    if rows.is_empty() {
        let msg = if presets {
            "No system's name or title holds every word."
        } else {
            "No exercise holds every word in its title, id, chapter or prompt."
        };
        frame.render_widget(Paragraph::new(Line::styled(msg, app.theme.dim)), list_area);
        return;
    }
    let n = rows.len();
    let items: Vec<ListItem> = rows.into_iter().map(|r| ListItem::new(fit(&r, row_width))).collect();
    let list = List::new(items).highlight_style(app.theme.selected).highlight_symbol("> ");
    let mut state = ListState::default().with_selected(Some(search.cursor.min(n - 1)));
    frame.render_stateful_widget(list, list_area, &mut state);
}
