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

/// Upper bound on the field, matching what the parser reads.
pub const MAX_CHARS: usize = 4096;

fn zero_width(c: char) -> bool {
    c.width().unwrap_or(0) == 0
}

impl LineEditor {
    pub fn text(&self) -> String {
        self.chars.iter().collect()
    }

    pub fn is_empty(&self) -> bool {
        self.chars.is_empty()
    }

    pub fn set(&mut self, text: &str) {
        self.chars = text.chars().take(MAX_CHARS).collect();
        self.cursor = self.chars.len();
    }

    pub fn clear(&mut self) {
        self.set("");
        self.history_pos = None;
    }

    pub fn insert(&mut self, c: char) {
        if self.chars.len() < MAX_CHARS && !c.is_control() {
            self.chars.insert(self.cursor, c);
            self.cursor += 1;
        }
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
        assert_eq!(e.text(), "dra");
    }
}
