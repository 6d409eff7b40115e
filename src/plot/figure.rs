//! Figures: panels of layers in data coordinates, laid out with axes, tick labels, titles
//! and a legend inside a fixed character budget.

use super::ascii::to_ascii;
use super::canvas::{Canvas, Mode, Style, contour_segments};
use super::ticks::{label, ticks};
use crate::text::fit_with;
use std::borrow::Cow;
use unicode_width::UnicodeWidthStr;

/// A function of two variables, for contours.
pub type Field = Box<dyn Fn(f64, f64) -> f64>;

pub enum Layer {
    /// A polyline through data points.
    Curve { points: Vec<(f64, f64)>, style: Style },
    /// Contour lines of `f` at `levels`; those in `emphasized` are drawn heavy.
    Contour { f: Field, levels: Vec<f64>, emphasized: Vec<f64> },
    /// Separate points, one character each (Poincaré sections, sampled states).
    Scatter { points: Vec<(f64, f64)>, glyph: char },
    /// Direction arrows of a vector field on a coarse grid.
    Arrows { f: Box<dyn Fn(f64, f64) -> (f64, f64)>, spacing: usize },
    /// Special points: fixed points, turning points, the current state.
    Marks { points: Vec<(f64, f64, char)> },
}

pub struct Panel {
    pub title: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_name: String,
    pub y_name: String,
    pub layers: Vec<Layer>,
    /// Widen one range so a unit in x looks as long as a unit in y (cells are ~2:1).
    pub equal_aspect: bool,
    /// Draw tick marks and labels (off for grids whose coordinates are only positions).
    pub ticks: bool,
}

impl Panel {
    pub fn new(title: &str, x_range: (f64, f64), y_range: (f64, f64), x_name: &str, y_name: &str) -> Self {
        Self {
            title: title.into(),
            x_range,
            y_range,
            x_name: x_name.into(),
            y_name: y_name.into(),
            layers: Vec::new(),
            equal_aspect: false,
            ticks: true,
        }
    }

    pub fn with(mut self, layer: Layer) -> Self {
        self.layers.push(layer);
        self
    }
}

pub struct Plot {
    pub title: String,
    /// Rows of panels, drawn top to bottom, each row's panels side by side.
    pub rows: Vec<Vec<Panel>>,
    /// (symbol, meaning) pairs.
    pub legend: Vec<(String, String)>,
}

impl Plot {
    /// Refuses a plot whose axes cannot be drawn: a range that is not finite, empty, or
    /// whose width overflows (its ticks and labels would be NaN). The error names the panel
    /// and the axis, so the caller can say which parameter pushed it there.
    pub fn check(&self) -> Result<(), String> {
        for panel in self.rows.iter().flatten() {
            for (axis, name, (lo, hi)) in [("x", &panel.x_name, panel.x_range), ("y", &panel.y_name, panel.y_range)] {
                if !(lo.is_finite() && hi.is_finite() && (hi - lo).is_finite() && hi > lo) {
                    let name = if name.is_empty() { String::new() } else { format!(" ({name})") };
                    return Err(format!(
                        "the {axis} axis{name} of '{}' cannot be drawn: it would run from {} to {}",
                        panel.title,
                        crate::numbers::short(lo),
                        crate::numbers::short(hi)
                    ));
                }
            }
        }
        Ok(())
    }
}

impl std::fmt::Debug for Plot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Plot").field("title", &self.title).finish_non_exhaustive()
    }
}

/// Where a panel's plot area landed: data ranges and the character rectangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    /// Column and row of the plot area's top-left cell within the rendered output.
    pub left: usize,
    pub top: usize,
    pub width: usize,
    pub height: usize,
}

impl Frame {
    /// Cell coordinates (continuous, unclamped) of a data point within the plot area.
    pub fn to_cell(&self, x: f64, y: f64) -> (f64, f64) {
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        ((x - x0) / (x1 - x0) * self.width as f64, (y1 - y) / (y1 - y0) * self.height as f64)
    }

    /// The output row (absolute) holding data value `y`, clamped to the plot area.
    pub fn row_of(&self, y: f64) -> usize {
        let r = self.to_cell(self.x_range.0, y).1.floor().clamp(0.0, self.height as f64 - 1.0);
        self.top + r as usize
    }

    /// The output column (absolute) holding data value `x`, clamped to the plot area.
    pub fn col_of(&self, x: f64) -> usize {
        let c = self.to_cell(x, self.y_range.0).0.floor().clamp(0.0, self.width as f64 - 1.0);
        self.left + c as usize
    }
}

/// A rendered plot: its text rows and where each panel's plot area is.
pub struct Rendered {
    pub lines: Vec<String>,
    pub frames: Vec<Frame>,
}

/// A text of the plot (title, legend, axis name) in the output's alphabet.
fn text(s: &str, mode: Mode) -> Cow<'_, str> {
    match mode {
        Mode::Ascii => Cow::Owned(to_ascii(s)),
        Mode::Unicode => Cow::Borrowed(s),
    }
}

/// Pads or cuts to `width` columns, with an ellipsis of the output's alphabet.
fn fit(s: &str, width: usize, mode: Mode) -> String {
    fit_with(s, width, if mode == Mode::Ascii { "..." } else { "…" })
}

fn axis_chars(mode: Mode) -> (char, char, char, char, char) {
    match mode {
        Mode::Ascii => ('|', '-', '+', '+', '+'),
        Mode::Unicode => ('│', '─', '└', '┤', '┴'),
    }
}

fn legend_lines(legend: &[(String, String)], width: usize, mode: Mode) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for (sym, what) in legend {
        // '#' names the emphasized curve, which Unicode mode draws with heavy lines.
        let sym = if mode == Mode::Unicode && sym == "#" { "━" } else { sym.as_str() };
        let item = if what.is_empty() { sym.to_string() } else { format!("{sym} {what}") };
        let item = text(&item, mode);
        if !line.is_empty() && line.width() + 3 + item.width() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push_str("   ");
        }
        line.push_str(&item);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines.into_iter().map(|l| fit(&l, width, mode).trim_end().to_string()).collect()
}

/// Renders a plot into exactly `height` lines of at most `width` columns.
pub fn render(plot: &Plot, width: usize, height: usize, mode: Mode) -> Rendered {
    let width = width.max(20);
    let height = height.max(6);
    let mut lines: Vec<String> = vec![fit(&text(&plot.title, mode), width, mode).trim_end().to_string()];
    // The legend may take 1 line below 16 rows, 2 below 30, else 3; the rest is cut with "…".
    let mut legend = legend_lines(&plot.legend, width, mode);
    let room = if height < 16 {
        1
    } else if height < 30 {
        2
    } else {
        3
    };
    if legend.len() > room {
        legend.truncate(room);
        if let Some(last) = legend.last_mut() {
            *last = fit(&format!("{last} {}", text("…", mode)), width, mode).trim_end().to_string();
        }
    }
    let body = height - 1 - legend.len();
    let mut frames = Vec::new();
    let nrows = plot.rows.len().max(1);
    for (r, row) in plot.rows.iter().enumerate() {
        let row_h = body / nrows + usize::from(r < body % nrows);
        let gap = 2;
        let n = row.len().max(1);
        let avail = width.saturating_sub(gap * (n - 1));
        let mut blocks: Vec<Vec<String>> = Vec::new();
        let mut col0 = 0;
        for (i, panel) in row.iter().enumerate() {
            let pw = avail / n + usize::from(i < avail % n);
            let (block, mut frame) = render_panel(panel, pw, row_h, mode);
            frame.left += col0;
            frame.top += lines.len();
            frames.push(frame);
            blocks.push(block);
            col0 += pw + gap;
        }
        for k in 0..row_h {
            let parts: Vec<String> = blocks.iter().map(|b| b.get(k).cloned().unwrap_or_default()).collect();
            let widths: Vec<usize> = (0..n).map(|i| avail / n + usize::from(i < avail % n)).collect();
            let joined: Vec<String> = parts.iter().zip(&widths).map(|(p, w)| fit(p, *w, mode)).collect();
            lines.push(joined.join(&" ".repeat(gap)).trim_end().to_string());
        }
    }
    lines.extend(legend);
    while lines.len() < height {
        lines.push(String::new());
    }
    lines.truncate(height);
    Rendered { lines, frames }
}

/// One panel into `w`×`h` characters: title row, plot area with y labels, x axis, x labels.
fn render_panel(panel: &Panel, w: usize, h: usize, mode: Mode) -> (Vec<String>, Frame) {
    let mut out = Vec::with_capacity(h);
    let title = if panel.y_name.is_empty() {
        panel.title.clone()
    } else if panel.title.is_empty() {
        panel.y_name.clone()
    } else {
        let sep = if mode == Mode::Ascii { " - " } else { " · " };
        format!("{}{sep}{}", panel.title, panel.y_name)
    };
    out.push(fit(&text(&title, mode), w, mode).trim_end().to_string());
    let plot_h = h.saturating_sub(3).max(1);
    let (mut xr, mut yr) = (panel.x_range, panel.y_range);
    // Y labels: ticks first, then the label column's width from them.
    let yt = if panel.ticks { ticks(yr.0, yr.1, (plot_h / 3).clamp(2, 8)) } else { Vec::new() };
    let label_w = yt.iter().map(|t| label(*t).len()).max().unwrap_or(1);
    let plot_w = w.saturating_sub(label_w + 1).max(1);
    if panel.equal_aspect {
        // One cell is about twice as tall as wide: make data-per-cell equal visually.
        let sx = (xr.1 - xr.0) / plot_w as f64;
        let sy = (yr.1 - yr.0) / (2.0 * plot_h as f64);
        if sx > sy {
            let c = 0.5 * (yr.0 + yr.1);
            let half = sx * plot_h as f64;
            yr = (c - half, c + half);
        } else {
            let c = 0.5 * (xr.0 + xr.1);
            let half = sy * plot_w as f64;
            xr = (c - half, c + half);
        }
    }
    let frame = Frame { x_range: xr, y_range: yr, left: label_w + 1, top: 1, width: plot_w, height: plot_h };
    let mut canvas = Canvas::new(plot_w, plot_h, mode);
    draw_layers(&mut canvas, &frame, panel, mode);
    let (vert, horiz, corner, ytick, xtick) = axis_chars(mode);
    let ytick_rows: Vec<(usize, String)> = yt.iter().map(|t| (frame.row_of(*t) - frame.top, label(*t))).collect();
    for (r, row) in canvas.rows().into_iter().enumerate() {
        let lab = ytick_rows.iter().find(|(tr, _)| *tr == r).map(|(_, l)| l.clone()).unwrap_or_default();
        let axis = if ytick_rows.iter().any(|(tr, _)| *tr == r) { ytick } else { vert };
        out.push(format!("{lab:>label_w$}{axis}{row}"));
    }
    // X axis with tick marks, then labels that do not overlap.
    let xt = if panel.ticks { ticks(xr.0, xr.1, (plot_w / 10).clamp(2, 10)) } else { Vec::new() };
    let mut axis: Vec<char> = vec![horiz; plot_w];
    let mut labels: Vec<char> = vec![' '; plot_w + label_w + 1];
    let mut next_free = 0;
    for t in &xt {
        let c = frame.col_of(*t) - frame.left;
        if c < plot_w {
            axis[c] = xtick;
        }
        let l = label(*t);
        let start = (label_w + 1 + c).saturating_sub(l.len() / 2);
        if start >= next_free && start + l.len() <= labels.len() {
            for (k, ch) in l.chars().enumerate() {
                labels[start + k] = ch;
            }
            next_free = start + l.len() + 1;
        }
    }
    out.push(format!("{}{corner}{}", " ".repeat(label_w), axis.iter().collect::<String>()));
    let mut label_row: String = labels.iter().collect();
    let name = text(&panel.x_name, mode);
    let trimmed = label_row.trim_end().width();
    if !name.is_empty() && trimmed + 2 + name.width() <= w {
        let pad = w - name.width() - trimmed;
        label_row = format!("{}{}{name}", label_row.trim_end(), " ".repeat(pad));
    }
    out.push(label_row.trim_end().to_string());
    while out.len() < h {
        out.push(String::new());
    }
    out.truncate(h);
    (out, frame)
}

fn draw_layers(canvas: &mut Canvas, frame: &Frame, panel: &Panel, mode: Mode) {
    let to_cell = |x: f64, y: f64| frame.to_cell(x, y);
    for layer in &panel.layers {
        match layer {
            Layer::Curve { points, style } => {
                let cells: Vec<(f64, f64)> = points.iter().map(|(x, y)| to_cell(*x, *y)).collect();
                canvas.polyline(&cells, *style);
            }
            Layer::Contour { f, levels, emphasized } => {
                // Sample at sub-cell resolution so contours are smooth in either mode.
                let (sx, sy) = match mode {
                    Mode::Ascii => (2, 2),
                    Mode::Unicode => (2, 4),
                };
                let nx = frame.width * sx + 1;
                let ny = frame.height * sy + 1;
                let xs: Vec<f64> = (0..nx).map(|i| i as f64 / sx as f64).collect();
                let ys: Vec<f64> = (0..ny).map(|j| j as f64 / sy as f64).collect();
                let (x0, x1) = frame.x_range;
                let (y0, y1) = frame.y_range;
                let z: Vec<Vec<f64>> = ys
                    .iter()
                    .map(|cy| {
                        let y = y1 - cy / frame.height as f64 * (y1 - y0);
                        xs.iter().map(|cx| f(x0 + cx / frame.width as f64 * (x1 - x0), y)).collect()
                    })
                    .collect();
                for level in levels.iter().chain(emphasized) {
                    let style = if emphasized.contains(level) { Style::Emphasis } else { Style::Line };
                    for (a, b) in contour_segments(&xs, &ys, &z, *level) {
                        canvas.segment(a, b, style);
                    }
                }
            }
            Layer::Scatter { points, glyph } => {
                for (x, y) in points {
                    let c = to_cell(*x, *y);
                    if c.0 >= 0.0 && c.1 >= 0.0 && c.0 < frame.width as f64 && c.1 < frame.height as f64 {
                        canvas.segment(c, c, Style::Glyph(*glyph));
                    }
                }
            }
            Layer::Arrows { f, spacing } => {
                let step = (*spacing).max(2);
                for row in (step / 2..frame.height).step_by((step / 2).max(1)) {
                    for col in (step / 2..frame.width).step_by(step) {
                        let (x0, x1) = frame.x_range;
                        let (y0, y1) = frame.y_range;
                        let x = x0 + (col as f64 + 0.5) / frame.width as f64 * (x1 - x0);
                        let y = y1 - (row as f64 + 0.5) / frame.height as f64 * (y1 - y0);
                        let (u, v) = f(x, y);
                        // Direction on screen: scale data to cells, rows grow downward.
                        let du = u / (x1 - x0) * frame.width as f64;
                        let dv = v / (y1 - y0) * frame.height as f64 * 2.0;
                        if du == 0.0 && dv == 0.0 || !du.is_finite() || !dv.is_finite() {
                            continue;
                        }
                        let octant = ((dv.atan2(du).to_degrees() + 360.0 + 22.5) % 360.0 / 45.0) as usize;
                        let c = match mode {
                            Mode::Ascii => ['>', '/', '^', '\\', '<', '/', 'v', '\\'][octant % 8],
                            Mode::Unicode => ['→', '↗', '↑', '↖', '←', '↙', '↓', '↘'][octant % 8],
                        };
                        canvas.arrow((col as f64 + 0.5, row as f64 + 0.5), c);
                    }
                }
            }
            Layer::Marks { points } => {
                let (w, h) = (frame.width as f64, frame.height as f64);
                for (x, y, c) in points {
                    let p = to_cell(*x, *y);
                    // Points on the closed boundary (a saddle at θ = π) belong to the edge cell.
                    let edge = 1e-6 * w.max(h);
                    if p.0 >= -edge && p.1 >= -edge && p.0 <= w + edge && p.1 <= h + edge {
                        canvas.mark((p.0.clamp(0.0, w - 1e-9), p.1.clamp(0.0, h - 1e-9)), *c);
                    }
                }
            }
        }
    }
}
