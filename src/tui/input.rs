//! A single-line editor: the answer field's text, cursor and attempt history.
//!
//! Written here rather than taken from a crate: it is a few dozen lines, it needs the
//! exercise's own attempt history, and owning it keeps the field headless and testable.

use unicode_width::UnicodeWidthChar;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct LineEditor {
    chars: Vec<char>,
    /// Cursor position, as an index into `chars` (0..=len).
    cursor: usize,
    /// Position in the history while browsing it (None: editing the draft).
    history_pos: Option<usize>,
    /// The text being typed before history browsing started.
    draft: Vec<char>,
}

/// Upper bound on the field in bytes of UTF-8: exactly what the parser reads, so anything
/// that fits in the field can be checked.
pub const MAX_BYTES: usize = crate::expr::MAX_INPUT_BYTES;

fn zero_width(c: char) -> bool {
    c.width().unwrap_or(0) == 0
}

/// What a typed or pasted character becomes in the field: line breaks and tabs are spaces
/// (a pasted formula may span lines), other control and bidi characters are dropped.
fn accepted(c: char) -> Option<char> {
    match c {
        '\n' | '\r' | '\t' => Some(' '),
        c if crate::text::is_unsafe(c) => None,
        c => Some(c),
    }
}

impl LineEditor {
    pub fn text(&self) -> String {
        self.chars.iter().collect()
    }

    pub fn is_empty(&self) -> bool {
        self.chars.is_empty()
    }

    fn bytes(&self) -> usize {
        self.chars.iter().map(|c| c.len_utf8()).sum()
    }

    pub fn set(&mut self, text: &str) {
        self.chars.clear();
        self.cursor = 0;
        self.paste(text);
    }

    pub fn clear(&mut self) {
        self.set("");
        self.history_pos = None;
    }

    pub fn insert(&mut self, c: char) {
        if let Some(c) = accepted(c).filter(|c| c.len_utf8() <= MAX_BYTES.saturating_sub(self.bytes())) {
            self.chars.insert(self.cursor, c);
            self.cursor += 1;
        }
    }

    /// Inserts `text` at the cursor in one step, as much as fits in [`MAX_BYTES`]; returns
    /// how many characters did not fit.
    pub fn paste(&mut self, text: &str) -> usize {
        let mut room = MAX_BYTES.saturating_sub(self.bytes());
        let mut taken = Vec::new();
        let mut dropped = 0;
        for c in text.chars().filter_map(accepted) {
            if c.len_utf8() <= room && dropped == 0 {
                room -= c.len_utf8();
                taken.push(c);
            } else {
                dropped += 1;
            }
        }
        let n = taken.len();
        self.chars.splice(self.cursor..self.cursor, taken);
        self.cursor += n;
        dropped
    }

    /// Deletes the word before the cursor and the spaces after it (Ctrl-W, as in a shell).
    pub fn delete_word(&mut self) {
        let end = self.cursor;
        let mut start = end;
        while start > 0 && self.chars[start - 1].is_whitespace() {
            start -= 1;
        }
        while start > 0 && !self.chars[start - 1].is_whitespace() {
            start -= 1;
        }
        self.chars.drain(start..end);
        self.cursor = start;
    }

    pub fn backspace(&mut self) {
        // Remove the character before the cursor with any combining marks on it.
        while self.cursor > 0 {
            self.cursor -= 1;
            let c = self.chars.remove(self.cursor);
            if !zero_width(c) {
                break;
            }
        }
    }

    pub fn delete(&mut self) {
        if self.cursor < self.chars.len() {
            self.chars.remove(self.cursor);
            while self.cursor < self.chars.len() && zero_width(self.chars[self.cursor]) {
                self.chars.remove(self.cursor);
            }
        }
    }

    pub fn left(&mut self) {
        while self.cursor > 0 {
            self.cursor -= 1;
            if !zero_width(self.chars[self.cursor]) {
                break;
            }
        }
    }

    pub fn right(&mut self) {
        if self.cursor < self.chars.len() {
            self.cursor += 1;
            while self.cursor < self.chars.len() && zero_width(self.chars[self.cursor]) {
                self.cursor += 1;
            }
        }
    }

    pub fn home(&mut self) {
        self.cursor = 0;
    }

    pub fn end(&mut self) {
        self.cursor = self.chars.len();
    }

    /// Display column of the cursor.
    pub fn cursor_column(&self) -> usize {
        self.chars[..self.cursor].iter().map(|c| c.width().unwrap_or(0)).sum()
    }

    /// Steps back through `history` (oldest first); the draft is kept to come back to.
    pub fn history_prev(&mut self, history: &[String]) {
        if history.is_empty() {
            return;
        }
        let pos = match self.history_pos {
            None => {
                self.draft = self.chars.clone();
                history.len() - 1
            }
            Some(0) => 0,
            Some(p) => p - 1,
        };
        self.history_pos = Some(pos);
        self.set(&history[pos]);
    }

    pub fn history_next(&mut self, history: &[String]) {
        match self.history_pos {
            None => {}
            Some(p) if p + 1 < history.len() => {
                self.history_pos = Some(p + 1);
                self.set(&history[p + 1]);
            }
            Some(_) => {
                self.history_pos = None;
                self.chars = std::mem::take(&mut self.draft);
                self.cursor = self.chars.len();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn editing_moves_the_cursor_like_a_line_editor() {
        let mut e = LineEditor::default();
        for c in "g/l".chars() {
            e.insert(c);
        }
        e.home();
        e.insert('2');
        assert_eq!(e.text(), "2g/l");
        e.end();
        e.backspace();
        assert_eq!(e.text(), "2g/");
        e.left();
        e.left();
        e.delete();
        assert_eq!(e.text(), "2/");
        assert_eq!(e.cursor_column(), 1);
        e.backspace();
        e.backspace();
        assert_eq!(e.text(), "/");
        e.home();
        e.backspace();
        e.right();
        e.right();
        e.delete();
        assert_eq!(e.text(), "/");
    }

    #[test]
    fn combining_dots_travel_with_their_letter() {
        let mut e = LineEditor::default();
        e.set("θ̇+1");
        e.home();
        e.right();
        assert_eq!(e.cursor_column(), 1);
        e.insert('x');
        assert_eq!(e.text(), "θ̇x+1");
        e.left();
        e.backspace();
        assert_eq!(e.text(), "x+1");
    }

    #[test]
    fn history_browsing_keeps_the_draft() {
        let h = vec!["first".to_string(), "second".to_string()];
        let mut e = LineEditor::default();
        e.set("dra");
        e.history_prev(&h);
        assert_eq!(e.text(), "second");
        e.history_prev(&h);
        e.history_prev(&h);
        assert_eq!(e.text(), "first");
        e.history_next(&h);
        assert_eq!(e.text(), "second");
        e.history_next(&h);
        assert_eq!(e.text(), "dra");
        e.history_next(&h);
        assert_eq!(e.text(), "dra");
        e.insert('\u{7}');
        e.insert('\u{202e}');
        assert_eq!(e.text(), "dra");
    }

    #[test]
    fn a_paste_is_one_insertion_cut_at_the_limit() {
        let mut e = LineEditor::default();
        e.set("ab");
        e.left();
        assert_eq!(e.paste("1\n+\u{1b}[2J2"), 0);
        assert_eq!(e.text(), "a1 +[2J2b");
        let mut big = LineEditor::default();
        assert_eq!(big.paste(&"x".repeat(MAX_BYTES + 500)), 500);
        assert_eq!(big.text().len(), MAX_BYTES);
        // Multi-byte characters are cut by bytes, never in the middle of one.
        let mut greek = LineEditor::default();
        assert_eq!(greek.paste(&"ω".repeat(MAX_BYTES)), MAX_BYTES / 2);
        assert_eq!(greek.text().len(), MAX_BYTES);
        assert_eq!(greek.paste("x"), 1);
    }
}
