//! Small text helpers shared by the CLI and the TUI.

use unicode_width::UnicodeWidthStr;

/// Wraps `text` to `width` display columns at spaces; paragraphs (newlines) are kept.
/// Words longer than the width are broken.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(8);
    let mut out = Vec::new();
    for para in text.split('\n') {
        let mut line = String::new();
        for word in para.split(' ').filter(|w| !w.is_empty()) {
            let mut word = word.to_string();
            loop {
                let need = if line.is_empty() { word.width() } else { line.width() + 1 + word.width() };
                if need <= width {
                    if !line.is_empty() {
                        line.push(' ');
                    }
                    line.push_str(&word);
                    break;
                }
                if !line.is_empty() {
                    out.push(std::mem::take(&mut line));
                    continue;
                }
                // A single word wider than the line: break it.
                let mut head = String::new();
                let mut rest = word.chars();
                for c in rest.by_ref() {
                    head.push(c);
                    if head.width() >= width {
                        break;
                    }
                }
                out.push(head);
                word = rest.collect();
                if word.is_empty() {
                    break;
                }
            }
        }
        out.push(line);
    }
    out
}

/// Pads or truncates to exactly `width` display columns (truncation ends in `…`).
pub fn fit(s: &str, width: usize) -> String {
    if s.width() <= width {
        return format!("{s}{}", " ".repeat(width - s.width()));
    }
    let mut out = String::new();
    for c in s.chars() {
        if out.width() + 1 >= width {
            break;
        }
        out.push(c);
    }
    out.push('…');
    let pad = width.saturating_sub(out.width());
    out + &" ".repeat(pad)
}

/// The part of `s` from display column `start` that fits in `width` columns: a horizontal
/// window onto a long line.
pub fn window(s: &str, start: usize, width: usize) -> String {
    let mut out = String::new();
    let mut col = 0;
    for c in s.chars() {
        let w = unicode_width::UnicodeWidthChar::width(c).unwrap_or(0);
        if col >= start && out.width() + w <= width {
            out.push(c);
        }
        col += w;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_and_fits() {
        assert_eq!(wrap("a bb ccc dddd eeeee", 8), vec!["a bb ccc", "dddd", "eeeee"]);
        assert_eq!(wrap("one\n\ntwo", 10), vec!["one", "", "two"]);
        assert_eq!(wrap("abcdefghijkl", 8), vec!["abcdefgh", "ijkl"]);
        assert_eq!(fit("abc", 5), "abc  ");
        assert_eq!(fit("abcdefgh", 5), "abcd…");
        assert_eq!(fit("θ̇ ω", 4), "θ̇ ω ");
        assert_eq!(window("abcdefgh", 2, 3), "cde");
        assert_eq!(window("ab", 5, 3), "");
    }
}
