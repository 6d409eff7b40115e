//! A character canvas for one plot area: curves rasterized by slope (ASCII) or as braille
//! dots (Unicode, 2×4 dots per cell), marks on top. Coordinates are continuous cell units:
//! x grows right from 0 to `width`, y grows down from 0 to `height`.

/// Output alphabet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Plain ASCII: portable to pipes, logs and snapshots.
    Ascii,
    /// Braille dots for curves and box-drawing axes: four times the vertical resolution.
    Unicode,
}

/// How a curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// An ordinary curve: slope characters (ASCII) or braille dots (Unicode).
    Line,
    /// A curve that must stand out, such as a separatrix.
    Emphasis,
    /// A curve drawn with one character, to tell series apart.
    Glyph(char),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Priority {
    Arrow,
    Line,
    Glyph,
    Emphasis,
    Mark,
}

pub struct Canvas {
    pub width: usize,
    pub height: usize,
    mode: Mode,
    cells: Vec<Option<(char, Priority)>>,
    dots: Vec<u8>,
}

/// Braille dot bit for sub-cell (column 0..2, row 0..4), Unicode's numbering.
fn braille_bit(col: usize, row: usize) -> u8 {
    const BITS: [[u8; 4]; 2] = [[0x01, 0x02, 0x04, 0x40], [0x08, 0x10, 0x20, 0x80]];
    BITS[col.min(1)][row.min(3)]
}

impl Canvas {
    pub fn new(width: usize, height: usize, mode: Mode) -> Self {
        Self { width, height, mode, cells: vec![None; width * height], dots: vec![0; width * height] }
    }

    fn put(&mut self, col: usize, row: usize, c: char, p: Priority) {
        if col < self.width && row < self.height {
            let cell = &mut self.cells[row * self.width + col];
            if cell.is_none_or(|(_, q)| p >= q) {
                *cell = Some((c, p));
            }
        }
    }

    fn dot(&mut self, x: f64, y: f64) {
        if !(x >= 0.0 && y >= 0.0) {
            return;
        }
        let (sx, sy) = ((x * 2.0) as usize, (y * 4.0) as usize);
        let (col, row) = (sx / 2, sy / 4);
        if col < self.width && row < self.height {
            self.dots[row * self.width + col] |= braille_bit(sx % 2, sy % 4);
        }
    }

    /// The character for a segment direction; cells are about twice as tall as wide, so the
    /// visual slope doubles the row difference.
    fn slope_char(&self, dx: f64, dy: f64, heavy: bool) -> char {
        let angle = (-2.0 * dy).atan2(dx).to_degrees().rem_euclid(180.0);
        let (flat, steep, up, down) = match (self.mode, heavy) {
            (Mode::Ascii, false) => ('-', '|', '/', '\\'),
            (Mode::Ascii, true) => ('#', '#', '#', '#'),
            (Mode::Unicode, _) => ('━', '┃', '╱', '╲'),
        };
        if !(22.5..157.5).contains(&angle) {
            flat
        } else if (67.5..112.5).contains(&angle) {
            steep
        } else if angle < 90.0 {
            up
        } else {
            down
        }
    }

    /// Draws a straight segment between two points in cell coordinates.
    pub fn segment(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), style: Style) {
        if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
            return;
        }
        let (dx, dy) = (x1 - x0, y1 - y0);
        let len = (dx * 2.0).hypot(dy * 4.0);
        let steps = (len.ceil() as usize).clamp(1, 100_000);
        let (w, h) = (self.width as f64, self.height as f64);
        let inside = |x: f64, y: f64| x >= 0.0 && y >= 0.0 && x < w && y < h;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let (x, y) = (x0 + t * dx, y0 + t * dy);
            if !inside(x, y) {
                continue;
            }
            let (col, row) = (x as usize, y as usize);
            match (style, self.mode) {
                (Style::Line, Mode::Unicode) => self.dot(x, y),
                (Style::Line, Mode::Ascii) => {
                    let c = self.slope_char(dx, dy, false);
                    self.put(col, row, c, Priority::Line);
                }
                (Style::Emphasis, _) => {
                    let c = self.slope_char(dx, dy, true);
                    self.put(col, row, c, Priority::Emphasis);
                }
                (Style::Glyph(c), _) => self.put(col, row, c, Priority::Glyph),
            }
        }
    }

    /// A polyline through the points (cell coordinates).
    pub fn polyline(&mut self, points: &[(f64, f64)], style: Style) {
        for w in points.windows(2) {
            self.segment(w[0], w[1], style);
        }
        if points.len() == 1 {
            self.segment(points[0], points[0], style);
        }
    }

    /// A direction arrow, drawn only where nothing else is.
    pub fn arrow(&mut self, (x, y): (f64, f64), c: char) {
        if x >= 0.0 && y >= 0.0 {
            self.put(x as usize, y as usize, c, Priority::Arrow);
        }
    }

    /// A single character at a point, above everything else.
    pub fn mark(&mut self, (x, y): (f64, f64), c: char) {
        if x >= 0.0 && y >= 0.0 {
            self.put(x as usize, y as usize, c, Priority::Mark);
        }
    }

    /// The grid as rows of text.
    pub fn rows(&self) -> Vec<String> {
        (0..self.height)
            .map(|r| {
                (0..self.width)
                    .map(|c| {
                        let i = r * self.width + c;
                        match self.cells[i] {
                            Some((_, Priority::Arrow)) if self.dots[i] != 0 => {
                                char::from_u32(0x2800 + u32::from(self.dots[i])).unwrap_or(' ')
                            }
                            Some((ch, _)) => ch,
                            None if self.dots[i] != 0 => {
                                char::from_u32(0x2800 + u32::from(self.dots[i])).unwrap_or(' ')
                            }
                            None => ' ',
                        }
                    })
                    .collect()
            })
            .collect()
    }
}

/// Line segments of the contour `f = level` on a grid of values `z[j][i]` at the cell
/// coordinates `xs[i]`, `ys[j]` (marching squares; saddles resolved by the centre value).
pub fn contour_segments(xs: &[f64], ys: &[f64], z: &[Vec<f64>], level: f64) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    let interp = |a: (f64, f64, f64), b: (f64, f64, f64)| {
        let t = if b.2 == a.2 { 0.5 } else { ((level - a.2) / (b.2 - a.2)).clamp(0.0, 1.0) };
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    };
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..xs.len().saturating_sub(1) {
            // Corners counter-clockwise from top-left: (x, y, value).
            let c = [
                (xs[i], ys[j], z[j][i]),
                (xs[i + 1], ys[j], z[j][i + 1]),
                (xs[i + 1], ys[j + 1], z[j + 1][i + 1]),
                (xs[i], ys[j + 1], z[j + 1][i]),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            let above = [c[0].2 > level, c[1].2 > level, c[2].2 > level, c[3].2 > level];
            if above.iter().all(|a| *a) || above.iter().all(|a| !*a) {
                continue;
            }
            // Crossing points on each edge that changes side.
            let mut edges = [(0.0, 0.0); 4];
            let mut n = 0;
            for e in 0..4 {
                if above[e] != above[(e + 1) % 4] {
                    edges[n] = interp(c[e], c[(e + 1) % 4]);
                    n += 1;
                }
            }
            match n {
                2 => out.push((edges[0], edges[1])),
                4 => {
                    let centre = c.iter().map(|p| p.2).sum::<f64>() / 4.0;
                    // Pair the crossings so the segments go around the corners unlike the centre.
                    if (centre > level) == above[0] {
                        out.push((edges[0], edges[1]));
                        out.push((edges[2], edges[3]));
                    } else {
                        out.push((edges[3], edges[0]));
                        out.push((edges[1], edges[2]));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slopes_choose_characters() {
        let mut c = Canvas::new(10, 5, Mode::Ascii);
        c.segment((0.0, 2.5), (9.9, 2.5), Style::Line);
        assert_eq!(c.rows()[2], "----------");
        let mut c = Canvas::new(5, 5, Mode::Ascii);
        c.segment((2.5, 0.0), (2.5, 4.9), Style::Line);
        assert!(c.rows().iter().all(|r| r == "  |  "));
        c.mark((2.5, 2.5), 'o');
        assert_eq!(c.rows()[2], "  o  ");
    }

    #[test]
    fn braille_dots_accumulate() {
        let mut c = Canvas::new(2, 1, Mode::Unicode);
        c.segment((0.0, 0.1), (1.99, 0.1), Style::Line);
        let r = &c.rows()[0];
        assert!(r.chars().all(|ch| ('\u{2800}'..='\u{28FF}').contains(&ch)), "{r}");
    }

    #[test]
    fn marching_squares_finds_a_circle() {
        let xs: Vec<f64> = (0..41).map(|i| i as f64 * 0.25).collect();
        let ys = xs.clone();
        let z: Vec<Vec<f64>> = ys.iter().map(|y| xs.iter().map(|x| (x - 5.0).hypot(y - 5.0)).collect()).collect();
        let segs = contour_segments(&xs, &ys, &z, 3.0);
        assert!(segs.len() > 40);
        for (a, b) in segs {
            for p in [a, b] {
                assert!(((p.0 - 5.0).hypot(p.1 - 5.0) - 3.0).abs() < 0.05);
            }
        }
    }
}
