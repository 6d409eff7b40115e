//! The first screen: chapters with completion gauges, the lab and the review rows, overall
//! progress, and any warning that must stay in sight.

use super::{App, bar};
use crate::text::fit;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Block, List, ListItem, ListState, Paragraph, Wrap};

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    // A warning (progress moved aside, files with problems) keeps its lines above the list.
    let area = match &app.notice {
        Some(text) => {
            let lines: Vec<Line> = text
                .lines()
                .flat_map(|l| crate::text::wrap(l, area.width.saturating_sub(2) as usize))
                .map(|l| Line::styled(l, app.theme.invalid))
                .collect();
            let h = (lines.len() as u16).min(area.height / 3).max(1);
            let [top, rest] = Layout::vertical([Constraint::Length(h), Constraint::Min(3)]).areas(area);
            frame.render_widget(Paragraph::new(lines), top);
            rest
        }
        None => area,
    };
    let wide = area.width >= super::WIDE;
    let [list_area, side] = if wide {
        Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(area)
    } else {
        [area, Rect::default()]
    };
    let inner_width = list_area.width.saturating_sub(4) as usize;
    let title_width = inner_width.saturating_sub(4 + 10 + 8).max(10);
    let items: Vec<ListItem> = app
        .course
        .chapters
        .iter()
        .enumerate()
        .map(|(i, ch)| {
            let (done, total) = app.chapter_progress(i);
            // An assignment's row carries its due date (the frame's title has no room for it).
            let title = match app.assignment.as_ref().and_then(|a| a.due) {
                Some(due) => format!("{} · due {due}", ch.title),
                None => ch.title.clone(),
            };
            let finished = if done == total && total > 0 { " ✓" } else { "" };
            ListItem::new(format!(
                "{:>3}  {} {} {done}/{total}{finished}",
                ch.number,
                fit(&title, title_width),
                bar(done, total, 8)
            ))
        })
        .collect();
    let solved: usize = (0..app.course.chapters.len()).map(|i| app.chapter_progress(i).0).sum();
    let total: usize = app.course.exercises().count();
    let who = app.progress.student.as_deref().map(|s| format!(" · {s}")).unwrap_or_default();
    let due = app.review_items().len();
    let overall = format!(" all {} {solved}/{total} solved · {due} due for review ", bar(solved, total, 10));
    let block = match &app.assignment {
        Some(a) => Block::bordered().title(format!(
            " lagrange{who} · {} · {} points · {solved}/{total} solved ",
            a.title,
            crate::grade::report::num(a.total())
        )),
        None => Block::bordered()
            .title(format!(" lagrange{who} · chapters "))
            .title_bottom(Line::from(fit(&overall, inner_width + 2).trim_end().to_string() + " ").right_aligned()),
    };
    if items.is_empty() {
        let msg = Paragraph::new("No exercises could be loaded. Run `lagrange validate` to see why.")
            .block(block)
            .wrap(Wrap { trim: true });
        frame.render_widget(msg, list_area);
        return;
    }
    let mut items = items;
    if app.assignment.is_none() {
        items.push(ListItem::new(format!("lab  {}", fit("Lagrangian lab: analyse any system", title_width + 19))));
        let review = match due {
            0 => "Review: nothing due yet".to_string(),
            1 => "Review: 1 exercise due again".to_string(),
            n => format!("Review: {n} exercises due again"),
        };
        items.push(ListItem::new(format!(" ↻   {}", fit(&review, title_width + 19))));
    }
    let block = super::list_block(block, items.len(), app.chapter_cursor, list_area.height);
    let list = List::new(items).block(block).highlight_style(app.theme.selected).highlight_symbol("> ");
    let mut state = ListState::default().with_selected(Some(app.chapter_cursor));
    frame.render_stateful_widget(list, list_area, &mut state);
    if wide && app.chapter_cursor == app.review_row() && app.assignment.is_none() {
        let lines = vec![
            Line::from("Solved exercises come back after 1 day, then 6 days, then"),
            Line::from("longer and longer; sooner when a hint or the worked solution"),
            Line::from("was needed (SM-2 spacing). A review is solved afresh: hints"),
            Line::from("and the solution are hidden until you ask for them again."),
        ];
        let preview = Paragraph::new(lines).block(Block::bordered().title(" Review ")).wrap(Wrap { trim: true });
        frame.render_widget(preview, side);
    } else if wide && app.chapter_cursor == app.lab_row() && app.assignment.is_none() {
        let lines = vec![
            Line::from("Pick a system from the notes, or type a Lagrangian of your own:"),
            Line::from("the lab derives its equations of motion, momenta, energy, cyclic"),
            Line::from("coordinates, equilibria and normal modes, and integrates it."),
        ];
        let preview =
            Paragraph::new(lines).block(Block::bordered().title(" Lagrangian lab ")).wrap(Wrap { trim: true });
        frame.render_widget(preview, side);
    } else if wide && let Some(ch) = app.course.chapters.get(app.chapter_cursor) {
        let lines: Vec<Line> = ch
            .exercises
            .iter()
            .map(|e| {
                let kind = e.kind().name().replace('_', "-");
                Line::from(format!("{} {} · {kind}", super::mark(app.progress.status(e.id())), e.spec.title))
            })
            .collect();
        let preview = Paragraph::new(lines)
            .block(Block::bordered().title(format!(" {} · {} ", app.chapter_label(&ch.number), ch.title)))
            .wrap(Wrap { trim: true });
        frame.render_widget(preview, side);
    }
}
