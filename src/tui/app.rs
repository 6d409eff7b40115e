//! The TUI's whole state ([`App`]), the actions it understands, and [`App::update`], the
//! one function that changes it. Nothing here draws or touches the terminal; side effects
//! (saving progress, quitting) are returned as [`Effect`]s for the loop to carry out.

use super::input::LineEditor;
use crate::answer::{Outcome, Verdict};
use crate::course::{Course, Exercise, Problem, check};
use crate::progress::{Progress, Status};
use std::cell::Cell;
use std::rc::Rc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// The chapter and exercise lists.
    Lists,
    /// The exercise screen with the text pane focused (keys are commands).
    Text,
    /// The exercise screen with the answer field focused (keys type).
    Answer,
    /// The help overlay.
    Help,
    /// The terminal is below the minimum size: only quitting works.
    TooSmall,
    /// The lab's list of systems (typing a Lagrangian uses the answer field's keys).
    Lab,
    /// The search box over all exercises, or the lab's presets (keys type the query).
    Search,
    /// The list of exercises due for review.
    Review,
    /// The lab's field for typing a Lagrangian.
    LabInput,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    Up,
    Down,
    Open,
    Back,
    /// Quit; on the exercise screen it asks once (see [`App::confirm`]).
    Quit,
    /// Quit at once (Ctrl-C).
    QuitNow,
    /// Open the next exercise not yet solved, from wherever the student is.
    NextUnsolved,
    /// Reset the open exercise for practice: hints and the solution hidden again.
    Reset,
    /// Delete the word before the cursor (Ctrl-W).
    DeleteWord,
    /// Esc in the answer field: leave the field, or go back when it is empty.
    LeaveField,
    ToggleHelp,
    ScrollUp,
    ScrollDown,
    PageUp,
    PageDown,
    Hint,
    Solution,
    TogglePlot,
    NextExercise,
    PrevExercise,
    FocusAnswer,
    FocusText,
    Submit,
    HistoryPrev,
    HistoryNext,
    CursorLeft,
    CursorRight,
    Home,
    End,
    Backspace,
    Delete,
    ClearInput,
    Insert(char),
    /// Text pasted in one piece (bracketed paste): inserted at once, cut at the answer limit.
    Paste(String),
    /// To the first / last row of a list, or the top / end of the text.
    First,
    Last,
    /// Open the search over every exercise's id and title.
    OpenSearch,
    /// Write the assignment's submission file (assignment mode).
    WriteSubmission,
}

/// What the loop must do after an update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    SaveProgress,
    Quit,
    /// Write the submission of the assignment (its file is the app's `submission_path`).
    WriteSubmission,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Screen {
    Chapters,
    Exercises,
    Exercise,
    /// The Lagrangian lab, reached from the row after the chapters.
    Lab,
    /// The exercises due for review, from the last row of the chapter list.
    Review,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Focus {
    Answer,
    Text,
}

/// The state of the exercise screen.
#[derive(Debug, Clone)]
pub struct Study {
    pub chapter: usize,
    pub exercise: usize,
    pub params: Vec<f64>,
    pub input: LineEditor,
    pub focus: Focus,
    /// Lines scrolled in the text pane; `u16::MAX` means "to the end".
    pub scroll: u16,
    /// Lines scrolled in the verdict pane, and the most that is useful as last drawn.
    pub verdict_scroll: u16,
    pub verdict_max: Cell<u16>,
    /// The largest useful scroll, as last drawn (the view knows the pane's size).
    pub max_scroll: Cell<u16>,
    /// Height of the text pane as last drawn, for paging.
    pub page: Cell<u16>,
    pub verdict: Option<Verdict>,
    pub hints_shown: usize,
    pub solution_shown: bool,
    /// Whether the plot pane replaces the text pane.
    pub plot_open: bool,
    /// The exercise's plot, built the first time it is opened.
    pub plot: Option<Rc<Result<crate::plot::Plot, String>>>,
    /// Opened from the review list: after a correct answer, Enter leads to the next review.
    pub from_review: bool,
}

pub struct App {
    pub course: Course,
    pub problems: Vec<Problem>,
    pub progress: Progress,
    pub screen: Screen,
    pub chapter_cursor: usize,
    pub exercise_cursor: usize,
    pub help_open: bool,
    /// A one-line message for the footer (warnings, reasons a key did nothing).
    pub status: Option<String>,
    pub study: Option<Study>,
    /// Terminal size as last seen by the loop (columns, rows).
    pub viewport: (u16, u16),
    pub lab: Option<LabScreen>,
    /// Colours (or their absence, for NO_COLOR and `--color never`).
    pub theme: super::theme::Theme,
    /// The search box, while open.
    pub search: Option<Search>,
    /// The assignment being worked on: the course shows only its exercises.
    pub assignment: Option<crate::course::Assignment>,
    /// Where the w key writes the assignment's submission.
    pub submission_path: std::path::PathBuf,
    /// The assignment's own file (a submission must never be written over it).
    pub assignment_path: Option<std::path::PathBuf>,
    /// An action that asks once before it acts (quitting from the exercise screen, showing a
    /// worked solution): set by the first press, done by a second press of the same key.
    pub confirm: Option<Action>,
    /// A warning that must stay on screen (an unreadable progress file moved aside, exercise
    /// files with problems): shown on the chapter screen for the whole session.
    pub notice: Option<String>,
    /// Position in the review list.
    pub review_cursor: usize,
    /// Lines scrolled in the help overlay.
    pub help_scroll: u16,
    /// Unsent answers by exercise id: leaving an exercise keeps what was typed for the
    /// session, so no key ever throws an answer away.
    pub drafts: std::collections::HashMap<String, String>,
    /// The lowercased text search looks through, built at the first search.
    search_index: std::cell::OnceCell<Vec<SearchEntry>>,
    /// The lab analysis running on a worker thread, if one is.
    pub lab_job: Option<LabJob>,
}

/// A lab analysis on a worker thread: the UI keeps drawing, shows its progress and can
/// cancel it; the result comes back over a channel, already turned into lines and a plot.
pub struct LabJob {
    pub control: crate::lab::Control,
    pub started: std::time::Instant,
    /// What is being analysed, for the "analysing …" line.
    pub what: String,
    result: std::sync::mpsc::Receiver<Result<crate::lab::Analysis, crate::lab::LabError>>,
}

/// What the lab shows of a finished job.
struct LabOutcome {
    output: Vec<String>,
    plot: Option<crate::plot::Plot>,
    error: bool,
}

impl LabOutcome {
    /// The analysis as text and its plot (built here: a plot holds closures that stay on
    /// the UI thread), or the error in lines.
    fn of(result: Result<crate::lab::Analysis, crate::lab::LabError>) -> Self {
        match result {
            Ok(a) => LabOutcome { output: a.text(), plot: a.plot(), error: false },
            Err(crate::lab::LabError::Cancelled) => LabOutcome {
                output: vec!["Cancelled (Esc). Enter analyses the system again.".into()],
                plot: None,
                error: true,
            },
            Err(e) => {
                LabOutcome { output: e.to_string().lines().map(str::to_string).collect(), plot: None, error: true }
            }
        }
    }
}

/// Every exercise as (chapter, index), in course order.
fn positions(course: &Course) -> Vec<(usize, usize)> {
    course.chapters.iter().enumerate().flat_map(|(c, ch)| (0..ch.exercises.len()).map(move |e| (c, e))).collect()
}

/// What the search looks through for one exercise, lowercased once.
#[derive(Debug)]
struct SearchEntry {
    at: (usize, usize),
    /// Exercise title and id (the best match), the chapter's title, the prompt.
    title_id: String,
    chapter: String,
    prompt: String,
}

/// What the search box searches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SearchTarget {
    #[default]
    Exercises,
    /// The lab's preset systems (by name and title).
    Presets,
}

/// The `/` search: a query and the selected row of its matches.
#[derive(Debug, Clone, Default)]
pub struct Search {
    pub query: LineEditor,
    pub cursor: usize,
    pub target: SearchTarget,
}

/// The lab screen: a list of preset systems and a last row to type one's own Lagrangian;
/// the analysis of the chosen one, and its phase plot.
#[derive(Debug, Clone)]
pub struct LabScreen {
    /// Preset names, in list order.
    pub presets: Vec<String>,
    /// Position in the list; `presets.len()` is the row for a typed Lagrangian.
    pub cursor: usize,
    /// The typed Lagrangian, with `; name=value` settings after it.
    pub input: LineEditor,
    /// `Answer` while typing.
    pub focus: Focus,
    /// The analysis (or the error) as lines of text.
    pub output: Vec<String>,
    pub error: bool,
    pub scroll: u16,
    /// The largest useful scroll of the output, as last drawn.
    pub max_scroll: Cell<u16>,
    pub plot: Option<Rc<crate::plot::Plot>>,
    pub plot_open: bool,
}

impl App {
    pub fn new(course: Course, problems: Vec<Problem>, progress: Progress) -> Self {
        let status = (!problems.is_empty()).then(|| {
            format!(
                "{} problem(s) in the exercise files; those exercises are left out (run lagrange validate)",
                problems.len()
            )
        });
        App {
            course,
            problems,
            progress,
            screen: Screen::Chapters,
            chapter_cursor: 0,
            exercise_cursor: 0,
            help_open: false,
            notice: status.clone(),
            status,
            study: None,
            viewport: (80, 24),
            lab: None,
            theme: super::theme::Theme::default(),
            search: None,
            assignment: None,
            submission_path: std::path::PathBuf::new(),
            assignment_path: None,
            confirm: None,
            drafts: std::collections::HashMap::new(),
            review_cursor: 0,
            help_scroll: 0,
            search_index: std::cell::OnceCell::new(),
            lab_job: None,
        }
    }

    /// Narrows the course to an assignment's exercises (one chapter, in the assignment's
    /// order). The student must be known: the assignment is graded on their variants.
    pub fn start_assignment(
        &mut self,
        a: crate::course::Assignment,
        submission: Option<std::path::PathBuf>,
    ) -> Result<(), String> {
        let Some(student) = self.progress.student.clone() else {
            return Err(format!(
                "the assignment {} is graded on your own numbers: give --student ID (your {})",
                a.id,
                a.identity.name()
            ));
        };
        if let Some(why) = a.identity.refuses(&student) {
            return Err(format!("--student: {why}"));
        }
        let exercises: Vec<Exercise> = a.items.iter().filter_map(|i| self.course.find(&i.id).cloned()).collect();
        self.course.chapters = vec![crate::course::Chapter { number: a.id.clone(), title: a.title.clone(), exercises }];
        self.submission_path = submission.unwrap_or_else(|| format!("{}-submission.json", a.id).into());
        self.search_index = std::cell::OnceCell::new(); // it indexed the whole course
        self.assignment = Some(a);
        // The assignment is the one chapter: open straight on its exercises.
        self.chapter_cursor = 0;
        self.exercise_cursor = 0;
        self.screen = Screen::Exercises;
        Ok(())
    }

    /// How a chapter is named in headings: "Chapter 5", "Appendix A", or the assignment.
    pub fn chapter_label(&self, number: &str) -> String {
        match &self.assignment {
            Some(a) => format!("Assignment {}", a.id),
            None => crate::course::chapter_label(number),
        }
    }

    /// The points of an exercise in the assignment, if one is loaded.
    pub fn points(&self, id: &str) -> Option<f64> {
        let a = self.assignment.as_ref()?;
        a.items.iter().find(|i| i.id == id).map(|i| i.points)
    }

    /// What the verdict of the open exercise may disclose: the assignment's reveal, or in
    /// study mode everything for a formula answer and, for a value answer, no value and no
    /// slip it follows from until the worked solution is unlocked.
    pub fn disclosure(&self) -> crate::answer::Disclosure {
        let (Some(ex), Some(s)) = (self.current_exercise(), self.study.as_ref()) else {
            return crate::answer::Disclosure::Verdict;
        };
        if let Some(a) = &self.assignment {
            return a.reveal.disclosure(ex.value_answer());
        }
        crate::answer::message::study_disclosure(ex.value_answer(), s.solution_shown)
    }

    /// Whether worked solutions may be shown: always in study mode; in an assignment only
    /// after its due date.
    pub fn solutions_open(&self) -> bool {
        match &self.assignment {
            None => true,
            Some(a) => a.due.is_some_and(|d| crate::clock::Timestamp::now() > d),
        }
    }

    /// Writes the assignment's submission from the progress (the w key).
    pub fn write_submission(&mut self) {
        let (Some(a), Some(student)) = (&self.assignment, &self.progress.student) else { return };
        let (doc, missing) = crate::grade::submission::from_progress(a, student, &self.progress);
        let path = self.submission_path.display().to_string();
        if missing.len() == a.items.len() {
            self.status = Some("Nothing to submit yet: answer an exercise first, then w writes the file.".into());
            return;
        }
        if let Some(why) =
            crate::grade::submission::refuses_target(&self.submission_path, self.assignment_path.as_deref())
        {
            self.status = Some(format!("Not written to {path}: {why}."));
            return;
        }
        self.status = Some(match crate::grade::submission::write(&self.submission_path, &doc) {
            Ok(()) if missing.is_empty() => format!("Wrote {path} with all {} answers: upload it.", a.items.len()),
            Ok(()) => format!(
                "Wrote {path}: {} of {} answered; w again writes it anew.",
                a.items.len() - missing.len(),
                a.items.len()
            ),
            Err(e) => e,
        });
    }

    /// The exercises (chapter, index) that contain every word of the query, in any order and
    /// ignoring case, somewhere in their title, id, chapter title or prompt; ranked by where
    /// the words are found (title or id 3, chapter 2, prompt 1 per word), then course order.
    /// Every exercise for an empty query.
    pub fn search_matches(&self) -> Vec<(usize, usize)> {
        let Some(search) = &self.search else { return Vec::new() };
        let query = search.query.text().to_lowercase();
        let words: Vec<&str> = query.split_whitespace().collect();
        let index = self.search_index.get_or_init(|| self.build_search_index());
        let mut scored: Vec<(u32, (usize, usize))> = index
            .iter()
            .filter_map(|entry| {
                let mut score = 0;
                for w in &words {
                    score += if entry.title_id.contains(w) {
                        3
                    } else if entry.chapter.contains(w) {
                        2
                    } else if entry.prompt.contains(w) {
                        1
                    } else {
                        return None;
                    };
                }
                Some((score, entry.at))
            })
            .collect();
        scored.sort_by_key(|&(score, at)| (std::cmp::Reverse(score), at));
        scored.into_iter().map(|(_, at)| at).collect()
    }

    fn build_search_index(&self) -> Vec<SearchEntry> {
        let mut out = Vec::new();
        for (c, ch) in self.course.chapters.iter().enumerate() {
            let chapter = format!("{} {}", ch.number, ch.title).to_lowercase();
            for (e, ex) in ch.exercises.iter().enumerate() {
                out.push(SearchEntry {
                    at: (c, e),
                    title_id: format!("{} {}", ex.spec.title, ex.id()).to_lowercase(),
                    chapter: chapter.clone(),
                    prompt: ex.spec.prompt.to_lowercase(),
                });
            }
        }
        out
    }

    /// The lab's presets (list positions) whose name or title holds every word of the query.
    pub fn preset_matches(&self) -> Vec<usize> {
        let (Some(search), Some(lab)) = (&self.search, &self.lab) else { return Vec::new() };
        let query = search.query.text().to_lowercase();
        lab.presets
            .iter()
            .enumerate()
            .filter(|(_, name)| {
                let hay = format!("{name} {}", self.course.systems.title(name).unwrap_or_default()).to_lowercase();
                query.split_whitespace().all(|w| hay.contains(w))
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// The exercise after `from` (or the first from the start, with None) that is not solved,
    /// or is in a practice round; through the chapters in order, wrapping round once.
    pub fn next_unsolved(&self, from: Option<(usize, usize)>) -> Option<(usize, usize)> {
        let all = positions(&self.course);
        let start = from.and_then(|f| all.iter().position(|&p| p == f)).map_or(0, |i| i + 1);
        let open = |&(c, e): &(usize, usize)| self.still_to_solve(self.course.chapters[c].exercises[e].id());
        all[start..].iter().chain(&all[..start]).find(|p| Some(**p) != from && open(p)).copied()
    }

    /// Whether an exercise counts as unsolved for leading on: never solved, or in a
    /// practice round.
    fn still_to_solve(&self, id: &str) -> bool {
        self.progress.status(id) != Status::Solved || self.progress.get(id).is_some_and(|p| p.round.is_some())
    }

    /// Opens the next unsolved exercise; says so when that leaves a finished chapter, and
    /// when there is nothing left to solve.
    fn go_next_unsolved(&mut self, from: Option<(usize, usize)>) {
        let Some((c, e)) = self.next_unsolved(from) else {
            self.status = Some(
                "Every exercise is solved. The Review row of the chapter list brings them back when they are due."
                    .into(),
            );
            return;
        };
        let left = from.map(|f| f.0).filter(|&old| old != c);
        self.open_exercise(c, e);
        if let Some(old) = left {
            let (done, total) = self.chapter_progress(old);
            let ch = &self.course.chapters[c];
            let to = format!("{} · {}", self.chapter_label(&ch.number), ch.title);
            self.status = Some(if done == total {
                format!(
                    "{} finished: all {total} solved. On to {to}.",
                    self.chapter_label(&self.course.chapters[old].number)
                )
            } else {
                format!("On to {to} ({} left unsolved in the chapter before).", total - done)
            });
        }
    }

    /// The review list: due exercises as (chapter, index), soonest due first.
    pub fn review_items(&self) -> Vec<(usize, usize)> {
        let now = crate::clock::Timestamp::now();
        self.progress.due(now).into_iter().filter_map(|id| self.position(id)).collect()
    }

    /// Where an exercise is, by id.
    pub fn position(&self, id: &str) -> Option<(usize, usize)> {
        self.course
            .chapters
            .iter()
            .enumerate()
            .find_map(|(c, ch)| ch.exercises.iter().position(|e| e.id() == id).map(|e| (c, e)))
    }

    /// The row of the chapter list that opens the lab, and the one that opens the review
    /// (neither in an assignment).
    pub fn lab_row(&self) -> usize {
        self.course.chapters.len()
    }
    pub fn review_row(&self) -> usize {
        self.course.chapters.len() + 1
    }

    /// Where the student left off: the exercise opened last, or else (for a student who has
    /// started) the first one not yet solved. A new student stays on the chapter list. Esc
    /// leads back to the chapter's list and from there to the chapters.
    pub fn resume(&mut self) {
        let last = self.progress.last_opened.as_deref().and_then(|id| self.position(id));
        let first_unsolved = || {
            if self.progress.exercises.is_empty() {
                return None;
            }
            self.course.chapters.iter().enumerate().find_map(|(c, ch)| {
                ch.exercises.iter().position(|e| self.progress.status(e.id()) != Status::Solved).map(|e| (c, e))
            })
        };
        let (target, why) = match last {
            Some(t) => (Some(t), "the exercise you had open last"),
            None => (first_unsolved(), "your first unsolved exercise"),
        };
        if let Some((c, e)) = target {
            // The answer field has the keys, so typing an answer is never read as commands.
            self.open_exercise(c, e);
            if self.status.is_none() {
                self.status = Some(format!("Back at {why}: type your answer, or Esc to the lists."));
            }
        }
    }

    pub fn context(&self) -> Context {
        if self.viewport.0 < super::view::MIN_WIDTH || self.viewport.1 < super::view::MIN_HEIGHT {
            return Context::TooSmall;
        }
        if self.help_open {
            return Context::Help;
        }
        if self.search.is_some() {
            return Context::Search;
        }
        match (self.screen, self.study.as_ref().map(|s| s.focus)) {
            (Screen::Review, _) => Context::Review,
            (Screen::Exercise, Some(Focus::Answer)) => Context::Answer,
            (Screen::Exercise, _) => Context::Text,
            (Screen::Lab, _) if self.lab.as_ref().is_some_and(|l| l.focus == Focus::Answer) => Context::LabInput,
            (Screen::Lab, _) => Context::Lab,
            _ => Context::Lists,
        }
    }

    pub fn current_exercise(&self) -> Option<&Exercise> {
        let s = self.study.as_ref()?;
        self.course.chapters.get(s.chapter)?.exercises.get(s.exercise)
    }

    /// Solved and total exercises of a chapter.
    pub fn chapter_progress(&self, chapter: usize) -> (usize, usize) {
        let Some(exs) = self.course.chapters.get(chapter).map(|c| &c.exercises) else { return (0, 0) };
        let solved = exs.iter().filter(|e| self.progress.status(e.id()) == Status::Solved).count();
        (solved, exs.len())
    }

    fn history(&self) -> Vec<String> {
        self.current_exercise()
            .and_then(|e| self.progress.get(e.id()))
            .map(|p| p.attempts.iter().map(|a| a.answer.clone()).collect())
            .unwrap_or_default()
    }

    /// Keeps the open exercise's unsent answer (see [`App::drafts`]).
    fn keep_draft(&mut self) {
        let Some(id) = self.current_exercise().map(|e| e.id().to_string()) else { return };
        let Some(s) = self.study.as_ref() else { return };
        if s.input.is_empty() {
            self.drafts.remove(&id);
        } else {
            self.drafts.insert(id, s.input.text());
        }
    }

    fn open_exercise(&mut self, chapter: usize, exercise: usize) {
        self.keep_draft();
        let Some(ex) = self.course.chapters.get(chapter).and_then(|c| c.exercises.get(exercise)) else { return };
        let mut input = LineEditor::default();
        if let Some(draft) = self.drafts.get(ex.id()) {
            input.set(draft);
        }
        let saved = self.progress.get(ex.id()).cloned().unwrap_or_default();
        let open = self.solutions_open();
        // A practice round shows only what the round itself has asked for.
        let (hints, seen) = match &saved.round {
            Some(r) => (r.hints, r.solution),
            None => (saved.hints_used, saved.solution_seen),
        };
        self.study = Some(Study {
            chapter,
            exercise,
            params: match &self.progress.student {
                Some(student) => crate::course::variant::params_for(ex, &self.course.version, student),
                None => ex.default_params(),
            },
            input,
            focus: Focus::Answer,
            scroll: 0,
            verdict_scroll: 0,
            verdict_max: Cell::new(0),
            max_scroll: Cell::new(0),
            page: Cell::new(10),
            verdict: None,
            hints_shown: hints.min(ex.spec.hints.len()),
            solution_shown: seen && open,
            plot_open: false,
            plot: None,
            from_review: false,
        });
        self.chapter_cursor = chapter;
        self.exercise_cursor = exercise;
        self.progress.last_opened = Some(ex.id().to_string());
        self.screen = Screen::Exercise;
    }

    /// Applies one action; returns what the loop must do (dropping it would lose a save).
    #[must_use = "the effects (saving progress, quitting) must be carried out"]
    pub fn update(&mut self, action: Action) -> Vec<Effect> {
        if action != Action::ToggleHelp && !matches!(action, Action::Insert(_) | Action::Paste(_)) {
            self.status = None;
        }
        // A question lasts one key: the same key again confirms it, any other key drops it.
        let confirmed = self.confirm.take().is_some_and(|c| c == action);
        match action {
            Action::QuitNow => return vec![Effect::SaveProgress, Effect::Quit],
            Action::Quit
                if self.screen == Screen::Exercise
                    && !self.help_open
                    && !confirmed
                    && self.context() != Context::TooSmall =>
            {
                self.confirm = Some(Action::Quit);
                self.status = Some("Press q again to quit (your progress is saved); any other key stays.".into());
            }
            Action::Quit => return vec![Effect::SaveProgress, Effect::Quit],
            Action::WriteSubmission if self.assignment.is_some() => return vec![Effect::WriteSubmission],
            Action::WriteSubmission => {
                self.status = Some("w writes an assignment's submission: open one with --assignment FILE.".into());
            }
            Action::ToggleHelp => {
                self.help_open = !self.help_open;
                self.help_scroll = 0;
            }
            _ if self.help_open => self.update_help(action),
            _ if self.search.is_some() => self.update_search(action),
            Action::OpenSearch => {
                let target = if self.screen == Screen::Lab { SearchTarget::Presets } else { SearchTarget::Exercises };
                self.search = Some(Search { target, ..Search::default() });
            }
            Action::NextUnsolved => self.next_unsolved_from_here(),
            _ => match self.screen {
                Screen::Chapters => self.update_chapters(action),
                Screen::Exercises => self.update_exercises(action),
                Screen::Exercise => return self.update_exercise(action, confirmed),
                Screen::Lab => self.update_lab(action),
                Screen::Review => return self.update_review(action),
            },
        }
        Vec::new()
    }

    /// A key that means nothing here still answers a pending question: no.
    pub fn unbound_key(&mut self) {
        if self.confirm.take().is_some() {
            self.status = Some("Carried on (nothing was done).".into());
        }
    }

    /// The next-unsolved key: after the open exercise, or from the list cursor (which
    /// counts itself).
    fn next_unsolved_from_here(&mut self) {
        let cursor = match self.screen {
            Screen::Exercise => {
                let from = self.study.as_ref().map(|s| (s.chapter, s.exercise));
                return self.go_next_unsolved(from);
            }
            Screen::Exercises => Some((self.chapter_cursor, self.exercise_cursor)),
            Screen::Chapters if self.chapter_cursor < self.course.chapters.len() => Some((self.chapter_cursor, 0)),
            _ => None,
        };
        let cursor_open = cursor.filter(|&(c, e)| {
            self.course
                .chapters
                .get(c)
                .and_then(|ch| ch.exercises.get(e))
                .is_some_and(|ex| self.still_to_solve(ex.id()))
        });
        match cursor_open {
            Some((c, e)) => self.open_exercise(c, e),
            None => self.go_next_unsolved(cursor),
        }
    }

    /// Opens a due exercise for review: a practice round, solved again without the old
    /// hints and solution showing.
    fn open_review(&mut self, c: usize, e: usize) -> Vec<Effect> {
        let id = self.course.chapters[c].exercises[e].id().to_string();
        if self.progress.get(&id).is_none_or(|p| p.round.is_none()) {
            self.progress.start_round(&id, crate::clock::Timestamp::now());
        }
        self.open_exercise(c, e);
        if let Some(s) = self.study.as_mut() {
            s.from_review = true;
        }
        vec![Effect::SaveProgress]
    }

    fn update_help(&mut self, action: Action) {
        match action {
            Action::Up | Action::ScrollUp => self.help_scroll = self.help_scroll.saturating_sub(1),
            Action::Down | Action::ScrollDown => self.help_scroll = self.help_scroll.saturating_add(1),
            Action::PageUp => self.help_scroll = self.help_scroll.saturating_sub(8),
            Action::PageDown => self.help_scroll = self.help_scroll.saturating_add(8),
            _ => {}
        }
    }

    fn update_review(&mut self, action: Action) -> Vec<Effect> {
        let items = self.review_items();
        let n = items.len();
        match action {
            Action::Up => self.review_cursor = self.review_cursor.saturating_sub(1),
            Action::Down => self.review_cursor = (self.review_cursor + 1).min(n.saturating_sub(1)),
            Action::First => self.review_cursor = 0,
            Action::Last => self.review_cursor = n.saturating_sub(1),
            Action::Open => match items.get(self.review_cursor) {
                Some(&(c, e)) => return self.open_review(c, e),
                None => self.status = Some("Nothing is due for review yet.".into()),
            },
            Action::Back => {
                self.screen = Screen::Chapters;
                self.chapter_cursor = self.review_row();
            }
            _ => {}
        }
        Vec::new()
    }

    fn update_search(&mut self, action: Action) {
        let presets = self.search.as_ref().is_some_and(|s| s.target == SearchTarget::Presets);
        let (matches, preset_rows) =
            if presets { (Vec::new(), self.preset_matches()) } else { (self.search_matches(), Vec::new()) };
        let n = if presets { preset_rows.len() } else { matches.len() };
        let Some(search) = self.search.as_mut() else { return };
        match action {
            Action::Open | Action::Submit if presets => match preset_rows.get(search.cursor) {
                Some(&row) => {
                    self.search = None;
                    if let Some(lab) = self.lab.as_mut() {
                        lab.cursor = row;
                    }
                    self.run_lab();
                }
                None => self.status = Some("No preset matches; Backspace edits the search, Esc cancels.".into()),
            },
            Action::Back => self.search = None,
            Action::Up => search.cursor = search.cursor.saturating_sub(1),
            Action::Down => search.cursor = (search.cursor + 1).min(n.saturating_sub(1)),
            Action::First => search.cursor = 0,
            Action::Last => search.cursor = n.saturating_sub(1),
            Action::Open | Action::Submit => match matches.get(search.cursor) {
                Some(&(c, e)) => {
                    self.search = None;
                    self.open_exercise(c, e);
                }
                None => self.status = Some("No exercise matches; Backspace edits the search, Esc cancels.".into()),
            },
            Action::Insert(c) => {
                search.query.insert(c);
                search.cursor = 0;
            }
            Action::Paste(text) => {
                search.query.paste(&text);
                search.cursor = 0;
            }
            Action::Backspace => {
                search.query.backspace();
                search.cursor = 0;
            }
            Action::DeleteWord => {
                search.query.delete_word();
                search.cursor = 0;
            }
            Action::ClearInput => {
                search.query.clear();
                search.cursor = 0;
            }
            _ => {}
        }
    }

    fn update_chapters(&mut self, action: Action) {
        // The rows are the chapters, then the lab and the review (not in an assignment).
        let n = self.course.chapters.len();
        let last = if self.assignment.is_some() { n.saturating_sub(1) } else { self.review_row() };
        match action {
            Action::Up => self.chapter_cursor = self.chapter_cursor.saturating_sub(1),
            Action::Down => self.chapter_cursor = (self.chapter_cursor + 1).min(last),
            Action::First => self.chapter_cursor = 0,
            Action::Last => self.chapter_cursor = last,
            Action::Open if self.chapter_cursor == self.lab_row() => self.open_lab(),
            Action::Open if self.chapter_cursor == self.review_row() => {
                self.review_cursor = 0;
                self.screen = Screen::Review;
            }
            Action::Open => {
                self.exercise_cursor = 0;
                self.screen = Screen::Exercises;
            }
            Action::Back => self.status = Some("This is the top; press q to quit.".into()),
            _ => {}
        }
    }

    fn update_exercises(&mut self, action: Action) {
        let n = self.course.chapters.get(self.chapter_cursor).map_or(0, |c| c.exercises.len());
        match action {
            Action::Up => self.exercise_cursor = self.exercise_cursor.saturating_sub(1),
            Action::Down => self.exercise_cursor = (self.exercise_cursor + 1).min(n.saturating_sub(1)),
            Action::First => self.exercise_cursor = 0,
            Action::Last => self.exercise_cursor = n.saturating_sub(1),
            Action::Open if n > 0 => self.open_exercise(self.chapter_cursor, self.exercise_cursor),
            Action::Back => self.screen = Screen::Chapters,
            _ => {}
        }
    }

    fn update_exercise(&mut self, action: Action, confirmed: bool) -> Vec<Effect> {
        let choice_keys: Vec<String> = self
            .current_exercise()
            .map(|e| e.kind().options().iter().map(|o| o.key.clone()).collect())
            .unwrap_or_default();
        // Only the history keys need the saved attempts; don't copy them on every keystroke.
        let history =
            if matches!(action, Action::HistoryPrev | Action::HistoryNext) { self.history() } else { Vec::new() };
        if matches!(action, Action::Back | Action::LeaveField) {
            self.keep_draft();
        }
        let Some(s) = self.study.as_mut() else {
            self.screen = Screen::Exercises;
            return Vec::new();
        };
        match action {
            // Esc leaves a field with text in it; from an empty field it goes straight back
            // (terminals often deliver a quick Esc Esc as one key).
            Action::LeaveField if !s.input.is_empty() => s.focus = Focus::Text,
            Action::Back | Action::LeaveField => {
                self.screen = Screen::Exercises;
                self.chapter_cursor = s.chapter;
                self.exercise_cursor = s.exercise;
                self.study = None;
            }
            // From the field, the page keys scroll a verdict too long for its pane.
            Action::PageUp if s.focus == Focus::Answer && s.verdict_max.get() > 0 => {
                s.verdict_scroll = s.verdict_scroll.min(s.verdict_max.get()).saturating_sub(3);
            }
            Action::PageDown if s.focus == Focus::Answer && s.verdict_max.get() > 0 => {
                s.verdict_scroll = s.verdict_scroll.saturating_add(3).min(s.verdict_max.get());
            }
            // A choice is picked with ↑↓ (cycling through the options) or its number.
            Action::HistoryPrev | Action::HistoryNext if !choice_keys.is_empty() => {
                let n = choice_keys.len();
                let now = choice_keys.iter().position(|k| *k == s.input.text().trim());
                let next = match (now, action == Action::HistoryNext) {
                    (None, true) => 0,
                    (None, false) => n - 1,
                    (Some(i), true) => (i + 1) % n,
                    (Some(i), false) => (i + n - 1) % n,
                };
                s.input.set(&choice_keys[next]);
            }
            Action::Insert(c)
                if s.input.is_empty()
                    && c.is_ascii_digit()
                    && !choice_keys.is_empty()
                    && !choice_keys.iter().any(|k| k.starts_with(|k: char| k.is_ascii_digit())) =>
            {
                match (c as usize).checked_sub('1' as usize).and_then(|i| choice_keys.get(i)) {
                    Some(key) => s.input.set(key),
                    None => self.status = Some(format!("Pick an option by its number, 1 to {}.", choice_keys.len())),
                }
            }
            Action::DeleteWord => s.input.delete_word(),
            Action::Reset => return self.reset_exercise(),
            Action::FocusAnswer => s.focus = Focus::Answer,
            Action::FocusText => s.focus = Focus::Text,
            Action::ScrollUp => s.scroll = s.scroll.min(s.max_scroll.get()).saturating_sub(1),
            Action::ScrollDown => s.scroll = s.scroll.saturating_add(1).min(s.max_scroll.get()),
            Action::PageUp => s.scroll = s.scroll.min(s.max_scroll.get()).saturating_sub(s.page.get().max(1)),
            Action::PageDown => s.scroll = s.scroll.saturating_add(s.page.get().max(1)).min(s.max_scroll.get()),
            Action::First => s.scroll = 0,
            Action::Last => s.scroll = s.max_scroll.get(),
            Action::Insert(c) => s.input.insert(c),
            Action::Paste(text) => {
                let dropped = s.input.paste(&text);
                if dropped > 0 {
                    self.status = Some(format!(
                        "The paste was cut to fit the {}-byte limit of an answer ({dropped} characters left out).",
                        super::input::MAX_BYTES
                    ));
                }
            }
            Action::Backspace => s.input.backspace(),
            Action::Delete => s.input.delete(),
            Action::CursorLeft => s.input.left(),
            Action::CursorRight => s.input.right(),
            Action::Home => s.input.home(),
            Action::End => s.input.end(),
            Action::ClearInput => s.input.clear(),
            Action::HistoryPrev => {
                if history.is_empty() {
                    self.status = Some("No earlier attempts at this exercise yet.".into());
                } else {
                    s.input.history_prev(&history);
                }
            }
            Action::HistoryNext => s.input.history_next(&history),
            Action::NextExercise | Action::PrevExercise => {
                // On through the chapters: past a chapter's end to the next one's start.
                let all = positions(&self.course);
                let here = all.iter().position(|&p| p == (s.chapter, s.exercise)).unwrap_or(0);
                let target = if action == Action::NextExercise { here.checked_add(1) } else { here.checked_sub(1) };
                match target.and_then(|i| all.get(i)) {
                    Some(&(c, e)) => {
                        let crossed = c != s.chapter;
                        self.open_exercise(c, e);
                        if crossed {
                            let ch = &self.course.chapters[c];
                            self.status = Some(format!("{} · {}", self.chapter_label(&ch.number), ch.title));
                        }
                    }
                    None => {
                        self.status = Some(if action == Action::NextExercise {
                            "This is the last exercise of the course.".into()
                        } else {
                            "This is the first exercise of the course.".into()
                        });
                    }
                }
            }
            Action::TogglePlot => self.toggle_plot(),
            Action::Hint => return self.reveal_hint(),
            Action::Solution => return self.reveal_solution(confirmed),
            Action::Submit => return self.submit(),
            _ => {}
        }
        Vec::new()
    }

    fn open_lab(&mut self) {
        let presets: Vec<String> = self.course.systems.names().cloned().collect();
        let mut lab = LabScreen {
            presets,
            cursor: 0,
            input: LineEditor::default(),
            focus: Focus::Text,
            output: Vec::new(),
            error: false,
            scroll: 0,
            max_scroll: Cell::new(0),
            plot: None,
            plot_open: false,
        };
        lab.output = vec![
            "Choose a system and press Enter: the lab computes its accelerations, momenta, energy,".into(),
            "cyclic coordinates, the nearest equilibrium with its normal modes, and integrates it".into(),
            "for 20 time units (p shows the phase plot).".into(),
            String::new(),
            "Or go to the last row and type your own Lagrangian, velocities as d<q>:".into(),
            "  m l^2 dtheta^2/2 + m g l cos(theta); g=9.81; theta=1".into(),
        ];
        self.lab = Some(lab);
        self.screen = Screen::Lab;
    }

    /// Whether a lab analysis is running.
    pub fn lab_busy(&self) -> bool {
        self.lab_job.is_some()
    }

    /// Takes in a finished lab job's result, if there is one; reports whether anything
    /// changed (the loop calls this between events, and redraws).
    pub fn poll_lab(&mut self) -> bool {
        let Some(job) = &self.lab_job else { return false };
        match job.result.try_recv() {
            Ok(result) => self.finish_lab(Some(LabOutcome::of(result))),
            Err(std::sync::mpsc::TryRecvError::Empty) => return false,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => self.finish_lab(None),
        }
        true
    }

    /// Waits for the running lab job and takes in its result (headless tests and benches).
    pub fn wait_lab(&mut self) {
        if let Some(job) = &self.lab_job {
            let outcome = job.result.recv().ok().map(LabOutcome::of);
            self.finish_lab(outcome);
        }
    }

    fn finish_lab(&mut self, outcome: Option<LabOutcome>) {
        self.lab_job = None;
        if self.status.as_deref().is_some_and(|s| s.starts_with("Cancelling")) {
            self.status = None;
        }
        let Some(lab) = self.lab.as_mut() else { return };
        let outcome = outcome.unwrap_or_else(|| LabOutcome {
            output: vec!["The analysis stopped without a result (an internal error); please report it.".into()],
            plot: None,
            error: true,
        });
        lab.scroll = 0;
        lab.output = outcome.output;
        lab.error = outcome.error;
        lab.plot = outcome.plot.map(Rc::new);
        if lab.plot.is_none() {
            lab.plot_open = false;
        }
    }

    /// Runs the lab on the selected preset, or on the typed Lagrangian: the request is read
    /// here, the analysis runs on a worker thread (see [`LabJob`]).
    fn run_lab(&mut self) {
        if self.lab_busy() {
            self.status = Some("An analysis is running: Esc cancels it.".into());
            return;
        }
        let Some(lab) = self.lab.as_mut() else { return };
        let mut req = crate::lab::Request { evolve: Some(20.0), front: crate::lab::Front::Tui, ..Default::default() };
        let what;
        if let Some(name) = lab.presets.get(lab.cursor) {
            req.preset = Some(name.clone());
            what = name.clone();
        } else {
            let text = lab.input.text();
            let mut parts = text.split(';');
            let formula = parts.next().unwrap_or("").trim().to_string();
            let mut settings = Vec::new();
            for part in parts {
                match crate::lab::assignments(part) {
                    Ok(mut v) => settings.append(&mut v),
                    Err(e) => {
                        lab.output = vec![e.to_string()];
                        lab.error = true;
                        return;
                    }
                }
            }
            if formula.is_empty() {
                self.status = Some("Type a Lagrangian first, e.g. m dx^2/2 - k x^2/2; x=1".into());
                return;
            }
            // Settings of coordinates and velocities are the state; the rest, parameters.
            let (state, params) = crate::lab::split_settings(&formula, settings);
            what = crate::text::clean(&formula).into_owned();
            req.lagrangian = Some(formula);
            req.params = params;
            req.state = state;
        }
        let prepared = match crate::lab::prepare(&self.course.systems, &req) {
            Ok(p) => p,
            Err(e) => {
                self.finish_lab(Some(LabOutcome::of(Err(e))));
                return;
            }
        };
        let control = crate::lab::Control::default();
        let (tx, rx) = std::sync::mpsc::channel();
        let worker = control.clone();
        std::thread::spawn(move || {
            // The app may be gone (quit while analysing): then nobody listens, and that is fine.
            let _ = tx.send(crate::lab::analyse_with(prepared, &req, &worker));
        });
        lab.output.clear();
        lab.plot_open = false;
        self.lab_job = Some(LabJob { control, started: std::time::Instant::now(), what, result: rx });
    }

    fn update_lab(&mut self, action: Action) {
        let Some(lab) = self.lab.as_mut() else {
            self.screen = Screen::Chapters;
            return;
        };
        let rows = lab.presets.len() + 1;
        match action {
            // While an analysis runs, Esc cancels it (the list still moves).
            Action::Back | Action::FocusText if self.lab_job.is_some() => {
                if let Some(job) = &self.lab_job {
                    job.control.cancel();
                }
                self.status = Some("Cancelling the analysis…".into());
            }
            Action::Up => lab.cursor = lab.cursor.saturating_sub(1),
            Action::Down => lab.cursor = (lab.cursor + 1).min(rows - 1),
            Action::First => lab.cursor = 0,
            Action::Last => lab.cursor = rows - 1,
            Action::Open if lab.cursor + 1 == rows => lab.focus = Focus::Answer,
            Action::Open | Action::Submit => self.run_lab(),
            Action::FocusAnswer => {
                lab.cursor = rows - 1;
                lab.focus = Focus::Answer;
            }
            Action::FocusText => lab.focus = Focus::Text,
            Action::Back => {
                self.screen = Screen::Chapters;
                self.chapter_cursor = self.course.chapters.len();
            }
            Action::TogglePlot => match lab.plot {
                Some(_) => lab.plot_open = !lab.plot_open,
                None => self.status = Some("Run the lab on a system first (Enter); then p shows its plot.".into()),
            },
            Action::PageUp | Action::ScrollUp => {
                lab.scroll = lab.scroll.min(lab.max_scroll.get()).saturating_sub(5);
            }
            Action::PageDown | Action::ScrollDown => {
                lab.scroll = lab.scroll.saturating_add(5).min(lab.max_scroll.get());
            }
            Action::Insert(c) => lab.input.insert(c),
            Action::Paste(text) => {
                lab.input.paste(&text);
            }
            Action::Backspace => lab.input.backspace(),
            Action::Delete => lab.input.delete(),
            Action::CursorLeft => lab.input.left(),
            Action::CursorRight => lab.input.right(),
            Action::Home => lab.input.home(),
            Action::End => lab.input.end(),
            Action::ClearInput => lab.input.clear(),
            _ => {}
        }
    }

    fn toggle_plot(&mut self) {
        let Some(ex) = self.current_exercise() else { return };
        let Some(s) = self.study.as_ref() else { return };
        if s.plot_open {
            if let Some(s) = self.study.as_mut() {
                s.plot_open = false;
            }
            return;
        }
        let results = self.progress.get(ex.id()).is_some_and(|p| !p.attempts.is_empty()) || s.solution_shown;
        let built = match &s.plot {
            Some(p) if !results => Some(p.clone()),
            _ => crate::plots::for_exercise(ex, &s.params, results).map(|r| Rc::new(r.map_err(|e| e.to_string()))),
        };
        let Some(built) = built else {
            self.status = Some("This exercise has no plot.".into());
            return;
        };
        if let Err(e) = built.as_ref() {
            self.status = Some(format!("The plot could not be drawn: {e}"));
        }
        if let Some(s) = self.study.as_mut() {
            s.plot_open = built.is_ok();
            s.plot = Some(built);
        }
    }

    fn reveal_hint(&mut self) -> Vec<Effect> {
        let Some(ex) = self.current_exercise() else { return Vec::new() };
        let (id, total) = (ex.id().to_string(), ex.spec.hints.len());
        let Some(s) = self.study.as_mut() else { return Vec::new() };
        if s.hints_shown >= total {
            self.status = Some(format!("All {total} hint(s) are shown; s shows the worked solution after an attempt."));
            return Vec::new();
        }
        s.hints_shown += 1;
        s.scroll = u16::MAX;
        let shown = s.hints_shown;
        let entry = self.progress.entry(&id);
        entry.hints_used = entry.hints_used.max(shown);
        if let Some(r) = entry.round.as_mut() {
            r.hints = r.hints.max(shown);
        }
        vec![Effect::SaveProgress]
    }

    /// Resets the open exercise for practice (R): a new round with the hints and the worked
    /// solution hidden; the history of attempts is kept.
    fn reset_exercise(&mut self) -> Vec<Effect> {
        let Some(id) = self.current_exercise().map(|e| e.id().to_string()) else { return Vec::new() };
        if self.progress.get(&id).is_none_or(|p| p.attempts.is_empty() && p.hints_used == 0) {
            self.status = Some("Nothing to reset yet: this exercise is fresh.".into());
            return Vec::new();
        }
        self.progress.start_round(&id, crate::clock::Timestamp::now());
        if let Some(s) = self.study.as_mut() {
            s.hints_shown = 0;
            s.solution_shown = false;
            s.verdict = None;
            s.input.clear();
            s.scroll = 0;
            s.focus = Focus::Answer;
        }
        self.status = Some("Reset for practice: hints and the solution are hidden again; your history is kept.".into());
        vec![Effect::SaveProgress]
    }

    fn reveal_solution(&mut self, confirmed: bool) -> Vec<Effect> {
        let Some(id) = self.current_exercise().map(|e| e.id().to_string()) else { return Vec::new() };
        if !self.solutions_open() {
            let due = self.assignment.as_ref().and_then(|a| a.due).map(|d| format!(" ({d})")).unwrap_or_default();
            self.status = Some(format!("Worked solutions of an assignment open after its due date{due}."));
            return Vec::new();
        }
        let attempted = self.progress.get(&id).is_some_and(|p| !p.attempts.is_empty());
        let Some(s) = self.study.as_mut() else { return Vec::new() };
        let key = if s.focus == Focus::Answer { "F3" } else { "s" };
        if !attempted && !s.solution_shown {
            self.status = Some(format!("Make one attempt first; then {key} shows the worked solution."));
            return Vec::new();
        }
        if s.solution_shown {
            s.scroll = u16::MAX;
            return Vec::new();
        }
        // Seeing the solution is recorded and cannot be taken back: ask once.
        if !confirmed {
            self.confirm = Some(Action::Solution);
            self.status = Some(format!(
                "Press {key} again to show the worked solution: it is recorded as seen and the exercise comes back for review sooner."
            ));
            return Vec::new();
        }
        s.solution_shown = true;
        s.scroll = u16::MAX;
        let entry = self.progress.entry(&id);
        entry.solution_seen = true;
        if let Some(r) = entry.round.as_mut() {
            r.solution = true;
        }
        vec![Effect::SaveProgress]
    }

    fn submit(&mut self) -> Vec<Effect> {
        let Some(ex) = self.current_exercise() else { return Vec::new() };
        let Some(s) = self.study.as_ref() else { return Vec::new() };
        let text = s.input.text();
        if text.trim().is_empty() {
            // After a correct answer, Enter on the empty field leads on.
            if s.verdict.as_ref().is_some_and(|v| v.verdict == Outcome::Correct) {
                let from = (s.chapter, s.exercise);
                if s.from_review {
                    // In a review session, on to the next exercise due.
                    let next = self.review_items().into_iter().find(|&p| p != from);
                    return match next {
                        Some((c, e)) => self.open_review(c, e),
                        None => {
                            self.study = None;
                            self.review_cursor = 0;
                            self.screen = Screen::Review;
                            self.status = Some("Review done: nothing else is due now.".into());
                            Vec::new()
                        }
                    };
                }
                self.go_next_unsolved(Some(from));
                return Vec::new();
            }
            self.status = Some(format!("Type an answer first: {}", ex.format_text()));
            return Vec::new();
        }
        let verdict = check(ex, &s.params, &text);
        let open = self.solutions_open();
        let id = ex.id().to_string();
        let outcome = verdict.verdict;
        let Some(s) = self.study.as_mut() else { return Vec::new() };
        s.verdict = Some(verdict);
        s.verdict_scroll = 0;
        let chapter = s.chapter;
        if outcome == Outcome::Invalid {
            return Vec::new(); // unreadable answers are not attempts
        }
        let correct = outcome == Outcome::Correct;
        if correct {
            s.solution_shown = open;
            s.scroll = u16::MAX;
            s.input.clear();
        }
        let was_done = self.chapter_progress(chapter);
        self.progress.record(&id, &text, correct);
        if correct && open {
            self.progress.entry(&id).solution_seen = true;
        }
        let (done, total) = self.chapter_progress(chapter);
        if correct && done == total && was_done.0 < total {
            let label = self.chapter_label(&self.course.chapters[chapter].number);
            self.status = Some(format!("{label} finished: all {total} solved. Enter leads on to the next unsolved."));
        }
        vec![Effect::SaveProgress]
    }
}
