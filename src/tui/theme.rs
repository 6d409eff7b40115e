//! The TUI's colours, in one place: a restrained palette (verdicts green, red and yellow, the
//! focused pane cyan, headings bold, hints and asides dim), or none at all.
//!
//! Colour is off when the user says `--color never` or sets `NO_COLOR` (<https://no-color.org>);
//! then every distinction is kept by a modifier (bold, reversed, dim) alone, so nothing a
//! student needs is carried by colour only.

use ratatui::style::{Color, Modifier, Style};

/// When to colour, as `--color` spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ColorChoice {
    // No doc comments on the variants: clap would print them as a long "Possible values"
    // list. `auto` colours unless NO_COLOR is set (to anything non-empty).
    #[default]
    Auto,
    Always,
    Never,
}

impl ColorChoice {
    /// Whether to colour, given the value of NO_COLOR (if set).
    pub fn colored(self, no_color: Option<&str>) -> bool {
        match self {
            ColorChoice::Always => true,
            ColorChoice::Never => false,
            ColorChoice::Auto => no_color.is_none_or(str::is_empty),
        }
    }
}

/// The styles the screens draw with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Theme {
    pub correct: Style,
    pub incorrect: Style,
    /// An answer that could not be read, and the messages about it.
    pub invalid: Style,
    /// The border of the pane that takes the keys.
    pub focus: Style,
    pub heading: Style,
    /// Hints, asides and placeholders.
    pub dim: Style,
    /// The selected row of a list.
    pub selected: Style,
    pub error: Style,
}

impl Theme {
    pub fn new(colored: bool) -> Self {
        let bold = Style::new().add_modifier(Modifier::BOLD);
        let dim = Style::new().add_modifier(Modifier::DIM);
        let selected = Style::new().add_modifier(Modifier::REVERSED);
        if colored {
            Theme {
                correct: bold.fg(Color::Green),
                incorrect: bold.fg(Color::Red),
                invalid: bold.fg(Color::Yellow),
                focus: Style::new().fg(Color::Cyan),
                heading: bold.fg(Color::Blue),
                dim,
                selected,
                error: Style::new().fg(Color::Red),
            }
        } else {
            Theme {
                correct: bold,
                incorrect: bold,
                invalid: bold,
                focus: bold,
                heading: bold,
                dim,
                selected,
                error: bold,
            }
        }
    }

    /// Whether any style of the theme sets a colour.
    pub fn has_color(&self) -> bool {
        [self.correct, self.incorrect, self.invalid, self.focus, self.heading, self.dim, self.selected, self.error]
            .iter()
            .any(|s| s.fg.is_some() || s.bg.is_some())
    }
}

impl Default for Theme {
    fn default() -> Self {
        Theme::new(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_color_turns_colour_off_only_in_auto() {
        assert!(ColorChoice::Auto.colored(None));
        assert!(ColorChoice::Auto.colored(Some("")));
        assert!(!ColorChoice::Auto.colored(Some("1")));
        assert!(ColorChoice::Always.colored(Some("1")));
        assert!(!ColorChoice::Never.colored(None));
        assert!(Theme::new(true).has_color());
        assert!(!Theme::new(false).has_color());
        // Without colour the verdicts still stand out from plain text.
        assert_ne!(Theme::new(false).correct, Style::new());
    }
}
