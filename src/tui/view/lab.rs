//! The lab screen: the systems on the left (and a row to type one's own Lagrangian), the
//! analysis or the phase plot on the right, the typed Lagrangian at the bottom.

use super::App;
use crate::text::{fit, window, wrap};
use crate::tui::app::Focus;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::style::Style;
use ratatui::text::Line;
use ratatui::widgets::{Block, List, ListItem, ListState, Paragraph, Wrap};

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let Some(lab) = app.lab.as_ref() else { return };
    let [top, input_area] = Layout::vertical([Constraint::Min(6), Constraint::Length(3)]).areas(area);
    let list_width = (area.width / 3).clamp(24, 36);
    let [list_area, out_area] = Layout::horizontal([Constraint::Length(list_width), Constraint::Min(10)]).areas(top);
    let inner = list_width.saturating_sub(4) as usize;
    let mut items: Vec<ListItem> = lab
        .presets
        .iter()
        .map(|name| {
            let title = app.course.systems.title(name).unwrap_or(name.as_str());
            ListItem::new(fit(title, inner))
        })
        .collect();
    items.push(ListItem::new(fit("Your own Lagrangian…", inner)));
    let block =
        super::list_block(Block::bordered().title(" Lagrangian lab "), items.len(), lab.cursor, list_area.height);
    let list = List::new(items).block(block).highlight_style(app.theme.selected).highlight_symbol("> ");
    let mut state = ListState::default().with_selected(Some(lab.cursor));
    frame.render_stateful_widget(list, list_area, &mut state);

    if let Some(job) = &app.lab_job {
        // The analysis runs on a worker: say what, how far, and how to stop it.
        let secs = job.started.elapsed().as_secs_f64();
        let progress = if secs >= 0.5 {
            format!(" · {:.0}% of the integration · {secs:.1} s", 100.0 * job.control.fraction())
        } else {
            String::new()
        };
        let lines = vec![
            Line::from(format!("analysing {}…{progress}", fit(&job.what, 40).trim_end())),
            Line::from(""),
            Line::styled("Esc cancels; the rest of the lab keeps working.", app.theme.dim),
        ];
        let block = Block::bordered().title(" analysis ");
        frame.render_widget(Paragraph::new(lines).block(block).wrap(Wrap { trim: true }), out_area);
    } else if lab.plot_open
        && let Some(plot) = &lab.plot
    {
        let block = Block::bordered().title(" plot (p hides it) ");
        let inner = block.inner(out_area);
        frame.render_widget(block, out_area);
        let r = crate::plot::render(
            plot,
            inner.width.max(40) as usize,
            inner.height.max(12) as usize,
            crate::plot::Mode::Ascii,
        );
        let lines: Vec<Line> = r.lines.into_iter().map(Line::from).collect();
        frame.render_widget(Paragraph::new(lines), inner);
    } else {
        let width = out_area.width.saturating_sub(2).max(8) as usize;
        let lines: Vec<Line> = lab
            .output
            .iter()
            .flat_map(|l| {
                let body = l.trim_start();
                let indent = " ".repeat(l.len() - body.len());
                wrap(body, width.saturating_sub(indent.len()).max(8)).into_iter().map(move |w| format!("{indent}{w}"))
            })
            .map(Line::from)
            .collect();
        let style = if lab.error { app.theme.error } else { Style::new() };
        let max = (lines.len() as u16).saturating_sub(out_area.height.saturating_sub(2));
        let title = if lab.error { " the lab could not analyse this " } else { " analysis " };
        lab.max_scroll.set(max);
        let at = lab.scroll.min(max);
        let mut block = Block::bordered().title(title);
        if at < max {
            block = block.title_bottom(Line::from(" ↓ more (PgDn) ").right_aligned());
        }
        if at > 0 {
            block = block.title_top(Line::from(" ↑ more ").right_aligned());
        }
        let text = Paragraph::new(lines).style(style).scroll((at, 0)).block(block);
        frame.render_widget(text, out_area);
    }

    let focused = lab.focus == Focus::Answer;
    let title = if focused {
        " your Lagrangian · Enter analyses · add ; k=2; x=1 for values "
    } else {
        " your Lagrangian (Tab to type) "
    };
    let block = Block::bordered().title(title);
    let field = block.inner(input_area);
    frame.render_widget(block, input_area);
    let text = lab.input.text();
    let width = field.width.saturating_sub(3) as usize;
    let cursor = lab.input.cursor_column();
    let start = cursor.saturating_sub(width.saturating_sub(1));
    let shown = window(&text, start, width);
    let style = if focused { Style::new() } else { app.theme.dim };
    frame.render_widget(Paragraph::new(Line::styled(format!("L = {shown}"), style)), field);
    if focused {
        let x = field.x + 4 + (cursor - start).min(width) as u16;
        frame.set_cursor_position(Position::new(x.min(field.x + field.width.saturating_sub(1)), field.y));
    }
}
