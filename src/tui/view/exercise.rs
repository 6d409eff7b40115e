//! The exercise screen: the prompt with variables, format, hints and solution in a scrolling
//! text pane; the verdict of the last answer; the answer field.

use super::{App, WIDE};
use crate::answer::{Disclosure, Outcome, Verdict};
use crate::course::Exercise;
use crate::text::{fit, window, wrap};
use crate::tui::app::{Focus, Study};
use crate::tui::theme::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, List, ListState, Padding, Paragraph};
use unicode_width::UnicodeWidthStr;

/// The text pane's content, wrapped to `width`.
fn text_lines(
    ex: &Exercise,
    s: &Study,
    attempts: usize,
    points: Option<f64>,
    solutions_open: bool,
    width: usize,
    theme: &Theme,
) -> Vec<Line<'static>> {
    let mut out: Vec<Line> = Vec::new();
    let push_wrapped = |out: &mut Vec<Line>, text: &str, style: Style| {
        for l in wrap(text, width) {
            out.push(Line::from(Span::styled(l, style)));
        }
    };
    let plain = Style::new();
    let (dim, heading) = (theme.dim, theme.heading);
    push_wrapped(&mut out, &ex.prompt_text(&s.params), plain);
    out.push(Line::default());
    let vars = ex.variable_lines();
    if !vars.is_empty() {
        push_wrapped(&mut out, &format!("Variables: {}", vars.join(" · ")), plain);
    }
    let options = ex.kind().options();
    if !options.is_empty() {
        let opts: Vec<String> = options.iter().map(|o| format!("{} = {}", o.key, o.label)).collect();
        let numbered = !options.iter().any(|o| o.key.starts_with(|c: char| c.is_ascii_digit()));
        let how = if numbered { " (↑↓ or 1, 2 … in the field)" } else { " (↑↓ in the field)" };
        push_wrapped(&mut out, &format!("Options: {}{how}", opts.join(" · ")), plain);
    }
    push_wrapped(&mut out, &format!("Answer ({}): {}", ex.kind().name(), ex.format_text()), plain);
    if let Some(p) = points {
        push_wrapped(&mut out, &format!("Points: {}", crate::grade::report::num(p)), plain);
    }
    let total = ex.spec.hints.len();
    for i in 0..s.hints_shown.min(total) {
        out.push(Line::default());
        out.push(Line::from(Span::styled(format!("Hint {} of {total}", i + 1), heading)));
        push_wrapped(&mut out, &ex.hint_text(i, &s.params).unwrap_or_default(), plain);
    }
    if s.solution_shown {
        out.push(Line::default());
        out.push(Line::from(Span::styled("Worked solution", heading)));
        push_wrapped(&mut out, &ex.solution_text(&s.params), plain);
    } else {
        out.push(Line::default());
        let left = total - s.hints_shown.min(total);
        let (h, k) = if s.focus == Focus::Answer { ("F2", "F3") } else { ("h", "s") };
        let hint = if left > 0 { format!("{h}: a hint ({left} left)") } else { "no hints left".to_string() };
        let sol = if !solutions_open {
            "worked solutions open after the due date".to_string()
        } else if attempts > 0 {
            format!("{k}: the worked solution")
        } else {
            format!("{k}: the worked solution, after a first attempt")
        };
        let plot = match (&ex.spec.plot, s.focus) {
            (Some(_), Focus::Answer) => " · F4: the plot",
            (Some(_), Focus::Text) => " · p: the plot",
            (None, _) => "",
        };
        push_wrapped(&mut out, &format!("{hint} · {sol}{plot}"), dim);
    }
    out
}

fn verdict_lines(
    v: &Verdict,
    disclosure: Disclosure,
    width: usize,
    theme: &Theme,
    from_review: bool,
) -> Vec<Line<'static>> {
    let (head, style) = match v.verdict {
        Outcome::Correct => ("✓ Correct".to_string(), theme.correct),
        Outcome::Incorrect if v.score > 0.0 => (format!("✗ Not yet: {:.0}% right", v.score * 100.0), theme.incorrect),
        Outcome::Incorrect => ("✗ Not yet".to_string(), theme.incorrect),
        Outcome::Invalid => ("? Could not read that answer".to_string(), theme.invalid),
    };
    let mut lines = vec![Line::from(Span::styled(head, style))];
    if let Some(e) = &v.error {
        // The answer line, windowed so the caret is on screen, then the message.
        let answer = e.display.lines().next().unwrap_or_default();
        let col = e.column.saturating_sub(1);
        let start = col.saturating_sub(width / 2).min(answer.width().saturating_sub(width.min(answer.width())));
        lines.push(Line::from(window(answer, start, width)));
        let carets = e.width.min(width.saturating_sub(col - start).max(1));
        lines.push(Line::from(Span::styled(
            format!("{}{}", " ".repeat(col - start), "^".repeat(carets)),
            theme.invalid,
        )));
        let mut msg = e.message.clone();
        if let Some(s) = &e.suggestion {
            msg.push_str(&format!(" — did you mean {s}?"));
        }
        for l in wrap(&msg, width) {
            lines.push(Line::from(l));
        }
        return lines;
    }
    if let Some(p) = &v.parsed {
        for l in wrap(&format!("read as: {p}"), width) {
            lines.push(Line::from(Span::styled(l, theme.dim)));
        }
    }
    let feedback = v.feedback_at(disclosure);
    if v.verdict != Outcome::Correct || feedback != "Correct." {
        for l in wrap(&feedback, width) {
            lines.push(Line::from(l));
        }
    }
    if v.verdict == Outcome::Correct {
        let next = if from_review { "the next exercise due for review" } else { "the next unsolved exercise" };
        lines.push(Line::from(Span::styled(format!("Enter on the empty field: {next}."), theme.dim)));
    }
    lines
}

/// Widest wrapped text, in columns: lines longer than this are hard to read.
pub const READABLE: usize = 100;

/// The side list's width beside the exercise: a quarter of the screen, 38 to 64 columns.
pub fn side_width(total: u16) -> u16 {
    (total / 4).clamp(38, 64)
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App) {
    let (Some(s), Some(ex)) = (app.study.as_ref(), app.current_exercise()) else { return };
    let main = if area.width >= WIDE {
        let side_w = side_width(area.width);
        let [side, main] = Layout::horizontal([Constraint::Length(side_w), Constraint::Min(40)]).areas(area);
        let ch = &app.course.chapters[s.chapter];
        let list = List::new(super::exercises::items(app, s.chapter, side_w.saturating_sub(6) as usize, false))
            .block(Block::bordered().title(format!(" {} ", app.chapter_label(&ch.number))))
            .highlight_style(app.theme.selected)
            .highlight_symbol("> ");
        let mut state = ListState::default().with_selected(Some(s.exercise));
        frame.render_stateful_widget(list, side, &mut state);
        main
    } else {
        area
    };
    // Borders and one column of padding on each side; text wraps at a readable width.
    let inner_width = (main.width.saturating_sub(4) as usize).min(READABLE);
    let verdict = s
        .verdict
        .as_ref()
        .map(|v| verdict_lines(v, app.disclosure(), inner_width, &app.theme, s.from_review))
        .unwrap_or_default();
    // The verdict takes what it needs from the text pane, which keeps two lines; what still
    // does not fit scrolls (PgUp/PgDn from the field), with markers.
    let room = main.height.saturating_sub(3 + 4);
    let verdict_height = if verdict.is_empty() { 0 } else { (verdict.len() as u16 + 2).min(room).max(3) };
    let [text_area, verdict_area, answer_area] =
        Layout::vertical([Constraint::Min(4), Constraint::Length(verdict_height), Constraint::Length(3)]).areas(main);

    // Text pane.
    let attempts = app.progress.get(ex.id()).map_or(0, |p| p.attempts.len());
    let lines = text_lines(ex, s, attempts, app.points(ex.id()), app.solutions_open(), inner_width, &app.theme);
    let visible = text_area.height.saturating_sub(2);
    let max_scroll = (lines.len() as u16).saturating_sub(visible);
    s.max_scroll.set(max_scroll);
    s.page.set(visible.saturating_sub(1).max(1));
    let scroll = s.scroll.min(max_scroll);
    let focus_style = |focused: bool| if focused { app.theme.focus } else { Style::new() };
    let title = fit(&format!(" {} · {} ", ex.id(), ex.spec.title), inner_width + 2).trim_end().to_string() + " ";
    let mut block = Block::bordered()
        .title(title)
        .border_style(focus_style(s.focus == Focus::Text))
        .padding(Padding::horizontal(1));
    if scroll < max_scroll {
        block = block.title_bottom(Line::from(" ↓ more ").right_aligned());
    } else if scroll > 0 {
        block = block.title_bottom(Line::from(" ↑ more ").right_aligned());
    }
    if let (true, Some(Ok(plot))) = (s.plot_open, s.plot.as_deref()) {
        let key = if s.focus == Focus::Answer { "F4" } else { "p" };
        let block =
            Block::bordered().title(format!(" Plot · {key} closes ")).border_style(focus_style(s.focus == Focus::Text));
        let inner = block.inner(text_area);
        let rendered =
            crate::plot::render(plot, inner.width as usize, inner.height as usize, crate::plot::Mode::Unicode);
        let plot_lines: Vec<Line> = rendered.lines.into_iter().map(Line::from).collect();
        frame.render_widget(Paragraph::new(plot_lines).block(block), text_area);
    } else {
        frame.render_widget(Paragraph::new(lines).block(block).scroll((scroll, 0)), text_area);
    }

    if verdict_height > 0 {
        let shown = verdict_height.saturating_sub(2);
        let most = (verdict.len() as u16).saturating_sub(shown);
        s.verdict_max.set(most);
        let at = s.verdict_scroll.min(most);
        let mut block = Block::bordered().title(" Verdict ").padding(Padding::horizontal(1));
        let key = if s.focus == Focus::Answer { "PgDn" } else { "Tab, PgDn" };
        if at < most {
            block = block.title_bottom(Line::from(format!(" ↓ more ({key}) ")).right_aligned());
        }
        if at > 0 {
            block = block.title_top(Line::from(" ↑ more ").right_aligned());
        }
        frame.render_widget(Paragraph::new(verdict).block(block).scroll((at, 0)), verdict_area);
    } else {
        s.verdict_max.set(0);
    }

    // Answer field, scrolled horizontally so the cursor stays visible.
    let field_width = answer_area.width.saturating_sub(4) as usize;
    let text = s.input.text();
    let cursor = s.input.cursor_column();
    let skip_cols = cursor.saturating_sub(field_width.saturating_sub(1));
    let shown = window(&text, skip_cols, field_width);
    let focused = s.focus == Focus::Answer;
    let placeholder = text.is_empty() && !focused;
    let content = if placeholder {
        Line::from(Span::styled("Tab or i to type an answer", app.theme.dim))
    } else {
        Line::from(format!("> {shown}"))
    };
    // While typing, the title shows how the field reads (parse only: nothing is checked).
    let title = match ex.preview(&text) {
        Some(Ok(read)) if focused => format!(" Answer · read as {read} "),
        Some(Err(why)) if focused => format!(" Answer · {why} "),
        _ => " Answer ".to_string(),
    };
    let mut answer_block = Block::bordered()
        .title(fit(&title, answer_area.width.saturating_sub(2) as usize).trim_end().to_string() + " ")
        .border_style(focus_style(focused));
    if skip_cols > 0 {
        answer_block = answer_block.title_bottom(Line::from(" ◂ more "));
    }
    if text.width() > skip_cols + field_width {
        answer_block = answer_block.title_bottom(Line::from(" more ▸ ").right_aligned());
    }
    frame.render_widget(Paragraph::new(content).block(answer_block), answer_area);
    if focused {
        let x = answer_area.x + 3 + (cursor - skip_cols) as u16;
        frame.set_cursor_position(Position::new(x.min(answer_area.right().saturating_sub(2)), answer_area.y + 1));
    }
}
