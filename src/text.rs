//! Small text helpers shared by the CLI and the TUI: wrapping and fitting by display
//! width, and making untrusted text safe to show in a terminal.

use std::borrow::Cow;
use unicode_width::UnicodeWidthStr;

/// Characters that must never reach a terminal or a report as they are: C0 controls
/// (escape sequences start with ESC), DEL, C1 controls (U+009B is a one-byte CSI), and the
/// bidirectional formatting characters that reorder what a reader sees.
pub fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{061C}' | '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

/// `s` with every unsafe character (see [`is_unsafe`]) written out visibly: `\n`, `\r`, `\t`,
/// or `\u{1b}`. The result is one line and has no control characters; safe text is
/// returned as it is, without copying.
pub fn clean(s: &str) -> Cow<'_, str> {
    if !s.chars().any(is_unsafe) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if is_unsafe(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// How a character is named in a message: itself, or its code point when it is invisible.
pub fn describe_char(c: char) -> String {
    if is_unsafe(c) || c.is_whitespace() || unicode_width::UnicodeWidthChar::width(c).unwrap_or(0) == 0 {
        format!("U+{:04X} (an invisible character)", c as u32)
    } else {
        format!("'{c}'")
    }
}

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
    fit_with(s, width, "…")
}

/// As [`fit`], marking a cut with `ellipsis` (`"..."` where the output must be ASCII).
pub fn fit_with(s: &str, width: usize, ellipsis: &str) -> String {
    if s.width() <= width {
        return format!("{s}{}", " ".repeat(width - s.width()));
    }
    if width <= ellipsis.width() {
        return ellipsis.chars().take(width).collect();
    }
    let mut out = String::new();
    for c in s.chars() {
        let w = unicode_width::UnicodeWidthChar::width(c).unwrap_or(0);
        if out.width() + w + ellipsis.width() > width {
            break;
        }
        out.push(c);
    }
    out.push_str(ellipsis);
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

    #[test]
    fn unsafe_characters_are_written_out() {
        assert!(matches!(clean("ω = 2 g/l"), Cow::Borrowed(_)));
        assert_eq!(clean("\u{1b}]0;PWNED\u{7}\u{1b}[2J"), "\\u{1b}]0;PWNED\\u{7}\\u{1b}[2J");
        assert_eq!(clean("a\u{9b}b\u{202e}c\nd\re\tf\u{7f}"), "a\\u{9b}b\\u{202e}c\\nd\\re\\tf\\u{7f}");
        assert!(clean("x\u{2066}y").chars().all(|c| !is_unsafe(c)));
        assert_eq!(describe_char('\u{1b}'), "U+001B (an invisible character)");
        assert_eq!(describe_char('$'), "'$'");
    }
}
