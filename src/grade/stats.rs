//! Class statistics, as instructors use STACK's response analysis or PrairieLearn's question
//! statistics: per exercise how many answered and got it right, the mean score, and the most
//! frequent wrong answers grouped by how the checker read them (so `2*g/l` and `2 g / l` are
//! one answer) with the feedback they got; and the distribution of total scores.

use super::{ClassSummary, Entry, Tally, WrongAnswer};
use crate::course::Assignment;
use crate::text::{clean, fit};
use serde::Serialize;

/// Distinct wrong readings kept per exercise; more are counted, not kept.
pub const MAX_DISTINCT: usize = 1000;
/// Wrong answers listed per exercise.
pub const COMMON: usize = 5;
/// Bins of the score distribution (tenths of the maximum).
const BINS: usize = 10;

/// Counts a wrong or unreadable answer under its reading.
pub fn tally_wrong(t: &mut Tally, e: &Entry) {
    let key = e.parsed.as_deref().or(e.answer.as_deref()).unwrap_or("").trim();
    if let Some(w) = t.wrong.get_mut(key) {
        w.count += 1;
    } else if t.wrong.len() < MAX_DISTINCT {
        t.wrong.insert(key.to_string(), WrongAnswer { answer: key.to_string(), count: 1, feedback: e.message.clone() });
    } else {
        t.wrong_other += 1;
    }
}

#[derive(Debug, Serialize)]
pub struct ExerciseStats<'a> {
    pub id: &'a str,
    pub max_score: f64,
    pub submitted: usize,
    pub correct: usize,
    pub incorrect: usize,
    pub invalid: usize,
    pub unanswered: usize,
    /// Mean points over the graded submissions (an unanswered exercise counts 0).
    pub mean_score: f64,
    pub common_wrong: Vec<&'a WrongAnswer>,
}

#[derive(Debug, Serialize)]
pub struct Stats<'a> {
    pub assignment: Option<&'a str>,
    /// Graded submissions.
    pub students: usize,
    pub mean_percent: f64,
    /// Students per tenth of the maximum score (the last bin includes 100 %).
    pub distribution: [usize; BINS],
    pub exercises: Vec<ExerciseStats<'a>>,
}

/// The statistics of a graded class.
pub fn compute<'a>(summary: &'a ClassSummary, assignment: Option<&'a Assignment>) -> Stats<'a> {
    let graded: Vec<_> = summary.students.iter().filter(|s| s.graded).collect();
    let n = graded.len();
    let mut distribution = [0; BINS];
    for s in &graded {
        let bin = ((s.percent / 100.0 * BINS as f64).floor().max(0.0) as usize).min(BINS - 1);
        distribution[bin] += 1;
    }
    let exercises = summary
        .exercises
        .iter()
        .map(|t| {
            let mut common: Vec<&WrongAnswer> = t.wrong.values().collect();
            common.sort_by(|a, b| b.count.cmp(&a.count).then_with(|| a.answer.cmp(&b.answer)));
            common.truncate(COMMON);
            ExerciseStats {
                id: &t.id,
                max_score: t.max_score,
                submitted: t.submitted(),
                correct: t.correct,
                incorrect: t.incorrect,
                invalid: t.invalid,
                unanswered: t.unanswered,
                mean_score: if n > 0 { t.score_sum / n as f64 } else { 0.0 },
                common_wrong: common,
            }
        })
        .collect();
    Stats {
        assignment: assignment.map(|a| a.id.as_str()),
        students: n,
        mean_percent: if n > 0 { graded.iter().map(|s| s.percent).sum::<f64>() / n as f64 } else { 0.0 },
        distribution,
        exercises,
    }
}

/// The statistics as text: a block per exercise and the score distribution as a histogram.
pub fn text(stats: &Stats, title: &str) -> String {
    use super::report::num;
    let mut s =
        format!("{}: {} graded submission(s), mean {}%\n", clean(title), stats.students, num(stats.mean_percent));
    for e in &stats.exercises {
        s.push_str(&format!(
            "\n{}  ({} point{})\n  submitted {}, correct {}, incorrect {}, unreadable {}, unanswered {}; mean score {} / {}\n",
            clean(e.id),
            num(e.max_score),
            if (e.max_score - 1.0).abs() < 1e-12 { "" } else { "s" },
            e.submitted,
            e.correct,
            e.incorrect,
            e.invalid,
            e.unanswered,
            num(e.mean_score),
            num(e.max_score)
        ));
        if !e.common_wrong.is_empty() {
            s.push_str("  most frequent wrong answers:\n");
            for w in &e.common_wrong {
                s.push_str(&format!(
                    "    {:>4} × {}\n         {}\n",
                    w.count,
                    fit(&clean(&w.answer), 60).trim_end(),
                    fit(&clean(&w.feedback), 100).trim_end()
                ));
            }
        }
    }
    s.push_str("\nscore distribution (percent of the maximum):\n");
    let most = stats.distribution.iter().copied().max().unwrap_or(0).max(1);
    for (i, &count) in stats.distribution.iter().enumerate() {
        let lo = i * 100 / BINS;
        let hi = (i + 1) * 100 / BINS;
        let bar = "#".repeat((count * 40).div_ceil(most).min(40));
        let close = if i + 1 == BINS { ']' } else { ')' };
        s.push_str(&format!("  [{lo:>3}, {hi:>3}{close} {bar:<40} {count}\n"));
    }
    s
}
