//! One table of key bindings: it maps key events to actions and also writes the help
//! overlay, so the two can never disagree.

use super::app::{Action, Context};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseEventKind};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Key {
    Char(char),
    Code(KeyCode),
    Ctrl(char),
    /// Any printable character (typed into the answer field).
    Printable,
}

pub struct Binding {
    pub contexts: &'static [Context],
    pub keys: &'static [Key],
    pub action: Action,
    /// How the help overlay names the keys, and what they do.
    pub label: &'static str,
    pub help: &'static str,
}

use Context::{Answer, Help, Lab, LabInput, Lists, Review, Search, Text, TooSmall};
use Key::{Char, Code, Ctrl, Printable};

const ALL: &[Context] = &[Lists, Text, Answer, Help, TooSmall, Lab, Search, Review, LabInput];
/// Where a line of text is being edited: the answer field and the lab's Lagrangian field.
const EDIT: &[Context] = &[Answer, LabInput];

pub static BINDINGS: &[Binding] = &[
    Binding {
        contexts: ALL,
        keys: &[Ctrl('c')],
        action: Action::QuitNow,
        label: "Ctrl-C",
        help: "quit at once (progress is kept)",
    },
    Binding {
        contexts: &[Help],
        keys: &[Code(KeyCode::Up), Char('k')],
        action: Action::ScrollUp,
        label: "↑↓ PgUp PgDn",
        help: "scroll this help",
    },
    Binding {
        contexts: &[Help],
        keys: &[Code(KeyCode::Down), Char('j')],
        action: Action::ScrollDown,
        label: "",
        help: "",
    },
    Binding { contexts: &[Help], keys: &[Code(KeyCode::PageUp)], action: Action::PageUp, label: "", help: "" },
    Binding { contexts: &[Help], keys: &[Code(KeyCode::PageDown)], action: Action::PageDown, label: "", help: "" },
    Binding {
        contexts: &[Help],
        keys: &[Code(KeyCode::Esc), Char('?'), Char('q'), Code(KeyCode::Enter), Code(KeyCode::F(1))],
        action: Action::ToggleHelp,
        label: "Esc ? q",
        help: "close this help",
    },
    Binding { contexts: &[Lists, Lab, Review], keys: &[Char('q')], action: Action::Quit, label: "q", help: "quit" },
    Binding { contexts: &[Text], keys: &[Char('q')], action: Action::Quit, label: "q q", help: "quit (asks once)" },
    Binding {
        contexts: &[TooSmall],
        keys: &[Char('q'), Code(KeyCode::Esc)],
        action: Action::Quit,
        label: "q",
        help: "quit",
    },
    Binding {
        contexts: &[Search],
        keys: &[Code(KeyCode::F(1))],
        action: Action::ToggleHelp,
        label: "F1",
        help: "this help (? is typed)",
    },
    Binding {
        contexts: &[Search],
        keys: &[Code(KeyCode::Esc)],
        action: Action::Back,
        label: "Esc",
        help: "cancel the search",
    },
    Binding {
        contexts: &[Search],
        keys: &[Code(KeyCode::Enter)],
        action: Action::Open,
        label: "Enter",
        help: "open the selected exercise",
    },
    Binding {
        contexts: &[Search],
        keys: &[Code(KeyCode::Up)],
        action: Action::Up,
        label: "↑ ↓",
        help: "choose among the matches",
    },
    Binding { contexts: &[Search], keys: &[Code(KeyCode::Down)], action: Action::Down, label: "", help: "" },
    Binding {
        contexts: &[Search],
        keys: &[Code(KeyCode::Backspace)],
        action: Action::Backspace,
        label: "Bksp ^U",
        help: "edit the search",
    },
    Binding { contexts: &[Search], keys: &[Ctrl('u')], action: Action::ClearInput, label: "", help: "" },
    Binding { contexts: &[Search], keys: &[Ctrl('w')], action: Action::DeleteWord, label: "", help: "" },
    Binding { contexts: &[Search], keys: &[Printable], action: Action::Insert(' '), label: "", help: "" },
    Binding {
        contexts: &[Lists, Text, Review],
        keys: &[Char('/')],
        action: Action::OpenSearch,
        label: "/",
        help: "search by words",
    },
    Binding {
        contexts: &[Lab],
        keys: &[Char('/')],
        action: Action::OpenSearch,
        label: "/",
        help: "search the systems",
    },
    Binding {
        contexts: &[Lists, Text, Review],
        keys: &[Char('u'), Ctrl('n')],
        action: Action::NextUnsolved,
        label: "u ^N",
        help: "next unsolved exercise",
    },
    Binding {
        contexts: &[Answer],
        keys: &[Ctrl('n')],
        action: Action::NextUnsolved,
        label: "Ctrl-N",
        help: "next unsolved exercise",
    },
    Binding {
        contexts: &[Lists, Text, Lab, Review],
        keys: &[Char('g'), Code(KeyCode::Home)],
        action: Action::First,
        label: "g G",
        help: "first / last (Home End)",
    },
    Binding {
        contexts: &[Lists, Text, Lab, Review],
        keys: &[Char('G'), Code(KeyCode::End)],
        action: Action::Last,
        label: "",
        help: "",
    },
    Binding {
        contexts: &[Lists, Text, Answer, Lab, Review, LabInput],
        keys: &[Char('?'), Code(KeyCode::F(1))],
        action: Action::ToggleHelp,
        label: "? F1",
        help: "this help",
    },
    Binding {
        contexts: &[Lists, Lab, Review],
        keys: &[Code(KeyCode::Up), Char('k')],
        action: Action::Up,
        label: "↑↓ j k",
        help: "move",
    },
    Binding {
        contexts: &[Lists, Lab, Review],
        keys: &[Code(KeyCode::Down), Char('j')],
        action: Action::Down,
        label: "",
        help: "",
    },
    Binding {
        contexts: &[Lists, Lab, Review],
        keys: &[Code(KeyCode::Enter), Code(KeyCode::Right), Char('l')],
        action: Action::Open,
        label: "Enter",
        help: "open",
    },
    Binding {
        contexts: &[Lists, Text, Lab, Review],
        keys: &[Code(KeyCode::Esc), Code(KeyCode::Backspace), Code(KeyCode::Left)],
        action: Action::Back,
        label: "Esc",
        help: "go back",
    },
    Binding {
        contexts: &[Text],
        keys: &[Code(KeyCode::Up), Char('k')],
        action: Action::ScrollUp,
        label: "↑↓ j k",
        help: "scroll the text",
    },
    Binding {
        contexts: &[Text],
        keys: &[Code(KeyCode::Down), Char('j')],
        action: Action::ScrollDown,
        label: "",
        help: "",
    },
    Binding {
        contexts: &[Text, Answer, Lab, LabInput],
        keys: &[Code(KeyCode::PageUp)],
        action: Action::PageUp,
        label: "PgUp PgDn",
        help: "scroll a page",
    },
    Binding {
        contexts: &[Text, Answer, Lab, LabInput],
        keys: &[Code(KeyCode::PageDown)],
        action: Action::PageDown,
        label: "",
        help: "",
    },
    Binding { contexts: &[Text], keys: &[Char('h')], action: Action::Hint, label: "h", help: "next hint" },
    Binding {
        contexts: &[Text],
        keys: &[Char('s')],
        action: Action::Solution,
        label: "s s",
        help: "solution (after a try; asks)",
    },
    Binding {
        contexts: &[Text],
        keys: &[Char('R')],
        action: Action::Reset,
        label: "R",
        help: "reset to practise again",
    },
    Binding { contexts: &[Answer], keys: &[Code(KeyCode::F(2))], action: Action::Hint, label: "F2", help: "next hint" },
    Binding {
        contexts: &[Answer],
        keys: &[Code(KeyCode::F(3))],
        action: Action::Solution,
        label: "F3 F3",
        help: "worked solution (asks)",
    },
    Binding {
        contexts: &[Text, Lab],
        keys: &[Char('p')],
        action: Action::TogglePlot,
        label: "p",
        help: "show or hide the plot",
    },
    Binding {
        contexts: &[Answer],
        keys: &[Code(KeyCode::F(4))],
        action: Action::TogglePlot,
        label: "F4",
        help: "show or hide the plot",
    },
    Binding {
        contexts: &[Lists, Text],
        keys: &[Char('w')],
        action: Action::WriteSubmission,
        label: "w",
        help: "write your submission",
    },
    Binding {
        contexts: &[Answer],
        keys: &[Code(KeyCode::F(5))],
        action: Action::WriteSubmission,
        label: "F5",
        help: "write your submission",
    },
    Binding {
        contexts: &[Text],
        keys: &[Char('n')],
        action: Action::NextExercise,
        label: "n N",
        help: "next / previous exercise",
    },
    Binding { contexts: &[Text], keys: &[Char('N')], action: Action::PrevExercise, label: "", help: "" },
    Binding {
        contexts: &[Text],
        keys: &[Code(KeyCode::Tab), Code(KeyCode::Enter), Char('i'), Char('a')],
        action: Action::FocusAnswer,
        label: "Tab i",
        help: "to the answer field",
    },
    Binding {
        contexts: &[Lab],
        keys: &[Code(KeyCode::Tab), Char('i'), Char('a')],
        action: Action::FocusAnswer,
        label: "Tab i",
        help: "type your own Lagrangian",
    },
    Binding {
        contexts: &[Answer],
        keys: &[Code(KeyCode::Tab)],
        action: Action::FocusText,
        label: "Tab",
        help: "leave the field (to use letter keys)",
    },
    Binding {
        contexts: &[Answer],
        keys: &[Code(KeyCode::Esc)],
        action: Action::LeaveField,
        label: "Esc",
        help: "leave the field; back, if it is empty",
    },
    Binding {
        contexts: &[LabInput],
        keys: &[Code(KeyCode::Tab), Code(KeyCode::Esc)],
        action: Action::FocusText,
        label: "Tab Esc",
        help: "back to the list of systems",
    },
    Binding {
        contexts: EDIT,
        keys: &[Code(KeyCode::Enter)],
        action: Action::Submit,
        label: "Enter",
        help: "check the answer",
    },
    Binding {
        contexts: &[Answer],
        keys: &[Code(KeyCode::Up)],
        action: Action::HistoryPrev,
        label: "↑ ↓",
        help: "earlier attempts (a choice: options; or 1 2 …)",
    },
    Binding { contexts: &[Answer], keys: &[Code(KeyCode::Down)], action: Action::HistoryNext, label: "", help: "" },
    Binding {
        contexts: EDIT,
        keys: &[Code(KeyCode::Left)],
        action: Action::CursorLeft,
        label: "← →",
        help: "move the cursor",
    },
    Binding { contexts: EDIT, keys: &[Code(KeyCode::Right)], action: Action::CursorRight, label: "", help: "" },
    Binding {
        contexts: EDIT,
        keys: &[Code(KeyCode::Home), Ctrl('a')],
        action: Action::Home,
        label: "Home End",
        help: "line start / end (^A ^E)",
    },
    Binding { contexts: EDIT, keys: &[Code(KeyCode::End), Ctrl('e')], action: Action::End, label: "", help: "" },
    Binding {
        contexts: EDIT,
        keys: &[Code(KeyCode::Backspace)],
        action: Action::Backspace,
        label: "Bksp Del",
        help: "delete a character",
    },
    Binding { contexts: EDIT, keys: &[Code(KeyCode::Delete)], action: Action::Delete, label: "", help: "" },
    Binding {
        contexts: EDIT,
        keys: &[Ctrl('u')],
        action: Action::ClearInput,
        label: "^U ^W",
        help: "clear the field / delete a word",
    },
    Binding { contexts: EDIT, keys: &[Ctrl('w')], action: Action::DeleteWord, label: "", help: "" },
    Binding { contexts: EDIT, keys: &[Printable], action: Action::Insert(' '), label: "", help: "" },
];

fn matches(key: Key, ev: &KeyEvent) -> bool {
    let ctrl = ev.modifiers.contains(KeyModifiers::CONTROL);
    match key {
        Key::Char(c) => !ctrl && ev.code == KeyCode::Char(c),
        Key::Code(code) => !ctrl && ev.code == code,
        Key::Ctrl(c) => ctrl && ev.code == KeyCode::Char(c),
        Key::Printable => !ctrl && matches!(ev.code, KeyCode::Char(c) if !c.is_control()),
    }
}

/// The action a key press means in `ctx`, if any.
pub fn action_for(ctx: Context, ev: &KeyEvent) -> Option<Action> {
    if ev.kind == KeyEventKind::Release {
        return None;
    }
    BINDINGS.iter().filter(|b| b.contexts.contains(&ctx)).find_map(|b| {
        let key = b.keys.iter().find(|k| matches(**k, ev))?;
        Some(match (key, ev.code) {
            (Key::Printable, KeyCode::Char(c)) => Action::Insert(c),
            _ => b.action.clone(),
        })
    })
}

/// The action pasted text means in `ctx`: an insertion in the answer field, else nothing
/// (a paste must not be read as a burst of commands).
pub fn action_for_paste(ctx: Context, text: &str) -> Option<Action> {
    matches!(ctx, Context::Answer | Context::Search | Context::LabInput).then(|| Action::Paste(text.to_string()))
}

/// The action of a mouse wheel turn in `ctx`: it scrolls the exercise text (also while
/// typing) and the lab's output, and moves through lists. Clicks do nothing.
pub fn action_for_mouse(ctx: Context, kind: MouseEventKind) -> Option<Action> {
    let up = match kind {
        MouseEventKind::ScrollUp => true,
        MouseEventKind::ScrollDown => false,
        _ => return None,
    };
    Some(match (ctx, up) {
        (Context::Text | Context::Answer | Context::Lab | Context::LabInput, true) => Action::ScrollUp,
        (Context::Text | Context::Answer | Context::Lab | Context::LabInput, false) => Action::ScrollDown,
        (Context::Lists | Context::Search | Context::Review, true) => Action::Up,
        (Context::Lists | Context::Search | Context::Review, false) => Action::Down,
        (Context::Help, true) => Action::ScrollUp,
        (Context::Help, false) => Action::ScrollDown,
        (Context::TooSmall, _) => return None,
    })
}

/// Help rows (keys, description) for a context, in table order; the submission key only
/// when an assignment is open (it does nothing otherwise).
pub fn help_rows(ctx: Context, assignment: bool) -> Vec<(&'static str, &'static str)> {
    BINDINGS
        .iter()
        .filter(|b| b.contexts.contains(&ctx) && !b.label.is_empty())
        .filter(|b| assignment || b.action != Action::WriteSubmission)
        .map(|b| (b.label, b.help))
        .collect()
}
