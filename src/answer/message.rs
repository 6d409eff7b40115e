//! Feedback as structure: what a kind says about an answer, in pieces tagged by what they
//! disclose, and the one renderer that turns the pieces into text under a [`Disclosure`].
//!
//! Kinds never format a message for one audience. They build a [`Message`] from
//! [`Piece`]s — how to write the answer, the diagnosis in words, a slip from which the
//! reference follows exactly (with what to say where such slips are withheld), values of the
//! reference — and the caller chooses how much is shown: a student studying before the
//! worked solution is unlocked, after it, a graded assignment (its `reveal`), an
//! instructor's report. So no kind can leak a value by forgetting a policy.

use serde::{Deserialize, Serialize};

/// How much a rendered message may disclose, from least to most.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Disclosure {
    /// Correct, incorrect or unreadable; how the answer was read; format errors.
    Verdict,
    /// Also the diagnosis in words, but no slip from which the reference follows exactly
    /// (study mode on a value answer before the worked solution is unlocked).
    Diagnosis,
    /// Also the slips named: sign, factor, reciprocal, power, swapped components, transpose.
    Slips,
    /// Everything, values of the reference included.
    Values,
}

/// What a student is shown, as assignment files and `--reveal` name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Reveal {
    /// Correct / incorrect / unreadable, how the answer was read, format errors.
    Verdict,
    /// Also the diagnosis (sign, factor, reciprocal, swapped components, …), no reference value.
    #[default]
    Feedback,
    /// Everything, reference values included.
    Values,
}

impl Reveal {
    /// The disclosure for an answer: `feedback` names slips for formula answers, but for a
    /// value answer (a number, list, set, matrix, choice …) a named slip gives the value
    /// away ("the sign is wrong" on a number), so there it is withheld as in study mode.
    pub fn disclosure(self, value_answer: bool) -> Disclosure {
        match self {
            Reveal::Verdict => Disclosure::Verdict,
            Reveal::Feedback if value_answer => Disclosure::Diagnosis,
            Reveal::Feedback => Disclosure::Slips,
            Reveal::Values => Disclosure::Values,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Reveal::Verdict => "verdict",
            Reveal::Feedback => "feedback",
            Reveal::Values => "values",
        }
    }

    /// Every level, least first.
    pub const ALL: [Reveal; 3] = [Reveal::Verdict, Reveal::Feedback, Reveal::Values];
}

/// What study mode shows. A value answer (a number, a list, a choice …: the reference's
/// value is the answer) keeps the reference and every slip that gives it away back until the
/// worked solution is unlocked; a formula answer may show the reference at a sample point,
/// which is not the formula.
pub fn study_disclosure(value_answer: bool, solution_unlocked: bool) -> Disclosure {
    if solution_unlocked || !value_answer { Disclosure::Values } else { Disclosure::Diagnosis }
}

/// One piece of a message.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// Shown at every level: how the answer must be written, what could not be read.
    Format(String),
    /// The diagnosis, in words that disclose no value of the reference.
    Words(String),
    /// A slip from which the reference follows exactly, and what to say instead where such
    /// slips are withheld.
    Slip { named: Message, withheld: Message },
    /// A value of the reference (or the student's value beside it).
    Value(String),
}

/// Feedback in pieces; [`Message::render`] joins the ones a disclosure allows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Message(pub Vec<Piece>);

/// What a withheld slip is replaced by when the kind has nothing more specific to say: the
/// words of an answer that simply differs, so that a slip cannot be told from any other
/// wrong value (a student probing "slip or not?" with a few numbers learns nothing).
pub const WITHHELD_SLIP: &str = "it differs from the correct value";

impl Message {
    pub fn new() -> Self {
        Message(Vec::new())
    }
    /// A message of one format piece.
    pub fn format(text: impl Into<String>) -> Self {
        Message(vec![Piece::Format(text.into())])
    }
    /// A message of one piece of words.
    pub fn words(text: impl Into<String>) -> Self {
        Message(vec![Piece::Words(text.into())])
    }
    /// A named slip, replaced where slips are withheld.
    pub fn slip(named: Message, withheld: Message) -> Self {
        Message(vec![Piece::Slip { named, withheld }])
    }
    /// A named slip in words, with the words of a plain wrong value where slips are
    /// withheld.
    pub fn simple_slip(named: impl Into<String>) -> Self {
        Message::slip(Message::words(named), Message::words(WITHHELD_SLIP))
    }
    /// Appends format words.
    pub fn and_format(mut self, text: impl Into<String>) -> Self {
        self.0.push(Piece::Format(text.into()));
        self
    }
    /// Appends words.
    pub fn and_words(mut self, text: impl Into<String>) -> Self {
        self.0.push(Piece::Words(text.into()));
        self
    }
    /// Appends a value.
    pub fn and_value(mut self, text: impl Into<String>) -> Self {
        self.0.push(Piece::Value(text.into()));
        self
    }
    /// Appends another message.
    pub fn and(mut self, other: Message) -> Self {
        self.0.extend(other.0);
        self
    }
    /// Puts format words in front (`row 2: …`, `equation 1: …`).
    pub fn prefixed(mut self, text: impl Into<String>) -> Self {
        self.0.insert(0, Piece::Format(text.into()));
        self
    }
    /// The message with its first letter upper-case (in both forms of a leading slip).
    pub fn capitalized(mut self) -> Self {
        match self.0.first_mut() {
            Some(Piece::Format(t) | Piece::Words(t) | Piece::Value(t)) => *t = capitalize(t),
            Some(Piece::Slip { named, withheld }) => {
                *named = std::mem::take(named).capitalized();
                *withheld = std::mem::take(withheld).capitalized();
            }
            None => {}
        }
        self
    }
    /// Whether the message has nothing in it.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The text a disclosure allows, pieces joined as written. Empty when nothing is left
    /// (callers say the outcome themselves then).
    pub fn render(&self, d: Disclosure) -> String {
        let mut out = String::new();
        self.render_into(d, &mut out);
        let trimmed = out.trim();
        if trimmed.len() == out.len() { out } else { trimmed.to_string() }
    }

    fn render_into(&self, d: Disclosure, out: &mut String) {
        for piece in &self.0 {
            match piece {
                Piece::Format(t) => out.push_str(t),
                Piece::Words(t) if d >= Disclosure::Diagnosis => out.push_str(t),
                Piece::Slip { named, .. } if d >= Disclosure::Slips => named.render_into(d, out),
                Piece::Slip { withheld, .. } if d >= Disclosure::Diagnosis => withheld.render_into(d, out),
                Piece::Value(t) if d >= Disclosure::Values => out.push_str(t),
                _ => {}
            }
        }
    }

    /// Every piece as plain text, whatever its tag (for tests and `validate`'s examples).
    pub fn full(&self) -> String {
        self.render(Disclosure::Values)
    }
}

/// `s` with its first letter upper-case.
pub fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Message {
        Message::words("Component 2: ")
            .and(Message::simple_slip("the sign is wrong"))
            .and_words("; it differs at x = 1")
            .and_value(": yours is -3, the correct one 3")
            .and_format(" (Give 3 significant figures.)")
    }

    #[test]
    fn each_level_shows_only_what_it_may() {
        let m = sample();
        assert_eq!(m.render(Disclosure::Verdict), "(Give 3 significant figures.)");
        let diagnosis = m.render(Disclosure::Diagnosis);
        assert!(diagnosis.contains(WITHHELD_SLIP) && !diagnosis.contains("sign is wrong") && !diagnosis.contains("-3"));
        let slips = m.render(Disclosure::Slips);
        assert!(slips.contains("the sign is wrong") && !slips.contains("the correct one"));
        assert!(m.render(Disclosure::Values).contains("yours is -3, the correct one 3"));
        assert_eq!(m.full(), m.render(Disclosure::Values));
    }

    #[test]
    fn reveal_levels_map_onto_disclosures_in_order() {
        for value in [false, true] {
            assert!(Reveal::Verdict.disclosure(value) < Reveal::Feedback.disclosure(value));
            assert!(Reveal::Feedback.disclosure(value) < Reveal::Values.disclosure(value));
        }
        assert_eq!(Reveal::Feedback.disclosure(true), Disclosure::Diagnosis);
        assert_eq!(Reveal::Feedback.disclosure(false), Disclosure::Slips);
        assert_eq!(study_disclosure(true, false), Disclosure::Diagnosis);
        assert_eq!(study_disclosure(true, true), Disclosure::Values);
        assert_eq!(study_disclosure(false, false), Disclosure::Values);
    }
}
