//! Spaced repetition for solved exercises: when each comes back for review.
//!
//! The schedule is SM-2 (Woźniak, 1990), the rule behind most flash-card programs, with the
//! grade of a review read off how the exercise was solved rather than asked of the student:
//!
//! | how it was solved                          | grade q | effect                          |
//! |--------------------------------------------|---------|---------------------------------|
//! | first try, no hint                         | 5       | interval grows, ease +0.1       |
//! | after wrong tries, no hint                 | 4       | interval grows, ease unchanged  |
//! | after a hint                               | 3       | interval grows, ease −0.14      |
//! | after seeing the worked solution           | 2       | back tomorrow, ease −0.32       |
//!
//! SM-2: a grade below 3 restarts the card (interval 1 day, repetitions 0); otherwise the
//! interval is 1 day, then 6 days, then the last interval times the ease (rounded to days),
//! the ease being updated by the grade first. The ease starts at
//! 2.5, moves by `0.1 − (5 − q)(0.08 + 0.02 (5 − q))` after every review and never falls
//! below 1.3. Pure: times come in as arguments.

use crate::clock::Timestamp;
use serde::{Deserialize, Serialize};

/// An exercise's place in the review schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Card {
    /// When it is due again (RFC 3339).
    pub due: String,
    /// The last interval, in days.
    pub interval_days: f64,
    /// SM-2's easiness factor (≥ 1.3).
    pub ease: f64,
    /// Reviews in a row graded 3 or better.
    pub reps: u32,
    /// When it was last solved (RFC 3339); of two cards, the later review wins a merge.
    pub reviewed: String,
}

/// How an exercise was solved, which grades the review.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solved {
    Clean,
    AfterMistakes,
    AfterHint,
    AfterSolution,
}

impl Solved {
    /// The SM-2 grade, 0..=5.
    pub fn grade(self) -> u8 {
        match self {
            Solved::Clean => 5,
            Solved::AfterMistakes => 4,
            Solved::AfterHint => 3,
            Solved::AfterSolution => 2,
        }
    }

    /// From what the student used on the way to the answer.
    pub fn from_use(solution_seen: bool, hints: usize, wrong_tries: usize) -> Self {
        if solution_seen {
            Solved::AfterSolution
        } else if hints > 0 {
            Solved::AfterHint
        } else if wrong_tries > 0 {
            Solved::AfterMistakes
        } else {
            Solved::Clean
        }
    }
}

pub const FIRST_EASE: f64 = 2.5;
pub const MIN_EASE: f64 = 1.3;
const DAY: i64 = 86_400;

/// The card after a review graded by `how` at `now` (`prev` is None for the first solve).
pub fn schedule(prev: Option<&Card>, how: Solved, now: Timestamp) -> Card {
    let q = f64::from(how.grade());
    let (ease, reps, last) = prev.map_or((FIRST_EASE, 0, 0.0), |c| (c.ease, c.reps, c.interval_days));
    // The ease moves by this review's grade first and the interval grows by the new ease, so
    // that a hint or a mistake shortens the very next interval, not only later ones.
    let ease = (ease + 0.1 - (5.0 - q) * (0.08 + 0.02 * (5.0 - q))).max(MIN_EASE);
    let (reps, interval) = if how.grade() < 3 {
        (0, 1.0)
    } else {
        let interval = match reps {
            0 => 1.0,
            1 => 6.0,
            _ => (last * ease).round().max(1.0),
        };
        (reps + 1, interval)
    };
    // Whole days, capped so that the arithmetic cannot overflow on absurd histories.
    let seconds = (interval.min(36_500.0) as i64) * DAY;
    let due = Timestamp { seconds: now.seconds.saturating_add(seconds), nanos: 0 };
    Card { due: due.to_string(), interval_days: interval, ease, reps, reviewed: now.to_string() }
}

impl Card {
    /// Whether the card is due at `now` (an unreadable due date counts as due).
    pub fn is_due(&self, now: Timestamp) -> bool {
        Timestamp::parse(&self.due).map_or(true, |d| d <= now)
    }

    /// The review time, for ordering two cards (an unreadable one is the oldest).
    pub fn reviewed_at(&self) -> Timestamp {
        Timestamp::parse(&self.reviewed).unwrap_or(Timestamp { seconds: i64::MIN, nanos: 0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T0: Timestamp = Timestamp { seconds: 1_800_000_000, nanos: 0 };

    fn days_until(c: &Card, from: Timestamp) -> f64 {
        (Timestamp::parse(&c.due).unwrap().seconds - from.seconds) as f64 / DAY as f64
    }

    #[test]
    fn clean_solves_space_out_as_sm2_says() {
        // 1 day, 6 days, then ×ease (2.5 + 0.1 per clean review): 6·2.8 = 16.8 → 17, 17·2.9 = 49.3 → 49.
        let mut card = schedule(None, Solved::Clean, T0);
        assert_eq!((days_until(&card, T0), card.reps), (1.0, 1));
        assert!((card.ease - 2.6).abs() < 1e-12);
        let mut now = T0;
        for want in [6.0, 17.0, 49.0] {
            now = Timestamp::parse(&card.due).unwrap();
            card = schedule(Some(&card), Solved::Clean, now);
            assert_eq!(days_until(&card, now), want);
        }
        assert_eq!(card.reps, 4);
        assert!(!card.is_due(now) && card.is_due(Timestamp::parse(&card.due).unwrap()));
    }

    #[test]
    fn help_brings_an_exercise_back_sooner() {
        let first = schedule(None, Solved::Clean, T0);
        let base = schedule(Some(&first), Solved::Clean, T0);
        let prev = Some(&base);
        let interval = |how| schedule(prev, how, T0).interval_days;
        // From 6 days at ease 2.7: ×2.8 = 17, ×2.7 = 16, ×2.56 = 15.
        assert_eq!(
            [interval(Solved::Clean), interval(Solved::AfterMistakes), interval(Solved::AfterHint)],
            [17.0, 16.0, 15.0]
        );
        // Seeing the solution restarts the card: tomorrow, from the first repetition.
        let after = schedule(prev, Solved::AfterSolution, T0);
        assert_eq!((after.interval_days, after.reps), (1.0, 0));
        assert!((after.ease - (base.ease - 0.32)).abs() < 1e-12);
        // The ease never falls below 1.3, however often the solution is needed.
        let mut c = after;
        for _ in 0..20 {
            c = schedule(Some(&c), Solved::AfterSolution, T0);
        }
        assert_eq!(c.ease, MIN_EASE);
    }

    #[test]
    fn grades_follow_what_was_used() {
        assert_eq!(Solved::from_use(false, 0, 0), Solved::Clean);
        assert_eq!(Solved::from_use(false, 0, 3), Solved::AfterMistakes);
        assert_eq!(Solved::from_use(false, 1, 3), Solved::AfterHint);
        assert_eq!(Solved::from_use(true, 0, 0), Solved::AfterSolution);
        let bad = Card { due: "soon".into(), interval_days: 1.0, ease: 2.5, reps: 1, reviewed: "?".into() };
        assert!(bad.is_due(T0), "an unreadable due date is due");
    }
}
