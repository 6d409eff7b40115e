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
    /// The search box over all exercises (keys type the query).
    Search,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    Up,
    Down,
    Open,
    Back,
    Quit,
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
    /// The Lagrangian lab, reached from the last row of the chapter list.
    Lab,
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
}

/// The `/` search: a query and the selected row of its matches.
#[derive(Debug, Clone, Default)]
pub struct Search {
    pub query: LineEditor,
    pub cursor: usize,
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
            status,
            study: None,
            viewport: (80, 24),
            lab: None,
            theme: super::theme::Theme::default(),
            search: None,
            assignment: None,
            submission_path: std::path::PathBuf::new(),
            assignment_path: None,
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

    /// The exercises (chapter, index) whose id or title contains the query, ignoring case, in
    /// course order; every exercise for an empty query.
    pub fn search_matches(&self) -> Vec<(usize, usize)> {
        let Some(search) = &self.search else { return Vec::new() };
        let q = search.query.text().trim().to_lowercase();
        let mut out = Vec::new();
        for (c, ch) in self.course.chapters.iter().enumerate() {
            for (e, ex) in ch.exercises.iter().enumerate() {
                if q.is_empty() || ex.id().to_lowercase().contains(&q) || ex.spec.title.to_lowercase().contains(&q) {
                    out.push((c, e));
                }
            }
        }
        out
    }

    /// Where the student left off: the exercise opened last, or else (for a student who has
    /// started) the first one not yet solved. A new student stays on the chapter list. Esc
    /// leads back to the chapter's list and from there to the chapters.
    pub fn resume(&mut self) {
        let position = |id: &str| {
            self.course
                .chapters
                .iter()
                .enumerate()
                .find_map(|(c, ch)| ch.exercises.iter().position(|e| e.id() == id).map(|e| (c, e)))
        };
        let last = self.progress.last_opened.as_deref().and_then(position);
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
            self.open_exercise(c, e);
            // The text pane takes the keys, so Esc goes straight back to the list.
            if let Some(s) = self.study.as_mut() {
                s.focus = Focus::Text;
            }
            if self.status.is_none() {
                self.status = Some(format!("Back at {why}; Tab to answer, Esc to the lists."));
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
            (Screen::Exercise, Some(Focus::Answer)) => Context::Answer,
            (Screen::Exercise, _) => Context::Text,
            (Screen::Lab, _) if self.lab.as_ref().is_some_and(|l| l.focus == Focus::Answer) => Context::Answer,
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
        let exs = &self.course.chapters[chapter].exercises;
        let solved = exs.iter().filter(|e| self.progress.status(e.id()) == Status::Solved).count();
        (solved, exs.len())
    }

    fn history(&self) -> Vec<String> {
        self.current_exercise()
            .and_then(|e| self.progress.get(e.id()))
            .map(|p| p.attempts.iter().map(|a| a.answer.clone()).collect())
            .unwrap_or_default()
    }

    fn open_exercise(&mut self, chapter: usize, exercise: usize) {
        let Some(ex) = self.course.chapters.get(chapter).and_then(|c| c.exercises.get(exercise)) else { return };
        let saved = self.progress.get(ex.id()).cloned().unwrap_or_default();
        let open = self.solutions_open();
        self.study = Some(Study {
            chapter,
            exercise,
            params: match &self.progress.student {
                Some(student) => crate::course::variant::params_for(ex, &self.course.version, student),
                None => ex.default_params(),
            },
            input: LineEditor::default(),
            focus: Focus::Answer,
            scroll: 0,
            max_scroll: Cell::new(0),
            page: Cell::new(10),
            verdict: None,
            hints_shown: saved.hints_used.min(ex.spec.hints.len()),
            solution_shown: saved.solution_seen && open,
            plot_open: false,
            plot: None,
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
        match action {
            Action::Quit => return vec![Effect::SaveProgress, Effect::Quit],
            Action::WriteSubmission if self.assignment.is_some() => return vec![Effect::WriteSubmission],
            Action::WriteSubmission => {
                self.status = Some("w writes an assignment's submission: open one with --assignment FILE.".into());
            }
            Action::ToggleHelp => self.help_open = !self.help_open,
            _ if self.help_open => {}
            _ if self.search.is_some() => self.update_search(action),
            Action::OpenSearch => self.search = Some(Search::default()),
            _ => match self.screen {
                Screen::Chapters => self.update_chapters(action),
                Screen::Exercises => self.update_exercises(action),
                Screen::Exercise => return self.update_exercise(action),
                Screen::Lab => self.update_lab(action),
            },
        }
        Vec::new()
    }

    fn update_search(&mut self, action: Action) {
        let matches = self.search_matches();
        let n = matches.len();
        let Some(search) = self.search.as_mut() else { return };
        match action {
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
            Action::ClearInput => {
                search.query.clear();
                search.cursor = 0;
            }
            _ => {}
        }
    }

    fn update_chapters(&mut self, action: Action) {
        // The rows are the chapters, then the lab (not in an assignment).
        let n = self.course.chapters.len();
        let last = if self.assignment.is_some() { n.saturating_sub(1) } else { n };
        match action {
            Action::Up => self.chapter_cursor = self.chapter_cursor.saturating_sub(1),
            Action::Down => self.chapter_cursor = (self.chapter_cursor + 1).min(last),
            Action::First => self.chapter_cursor = 0,
            Action::Last => self.chapter_cursor = last,
            Action::Open if self.chapter_cursor == n => self.open_lab(),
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

    fn update_exercise(&mut self, action: Action) -> Vec<Effect> {
        // Only the history keys need the saved attempts; don't copy them on every keystroke.
        let history =
            if matches!(action, Action::HistoryPrev | Action::HistoryNext) { self.history() } else { Vec::new() };
        let Some(s) = self.study.as_mut() else {
            self.screen = Screen::Exercises;
            return Vec::new();
        };
        match action {
            Action::Back => {
                self.screen = Screen::Exercises;
                self.exercise_cursor = s.exercise;
                self.study = None;
            }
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
                let (c, e) = (s.chapter, s.exercise);
                let n = self.course.chapters[c].exercises.len();
                let target = if action == Action::NextExercise { e + 1 } else { e.wrapping_sub(1) };
                if target < n {
                    self.open_exercise(c, target);
                    if let Some(s) = self.study.as_mut() {
                        s.focus = Focus::Text;
                    }
                } else {
                    self.status = Some(if action == Action::NextExercise {
                        "This is the last exercise of the chapter.".into()
                    } else {
                        "This is the first exercise of the chapter.".into()
                    });
                }
            }
            Action::TogglePlot => self.toggle_plot(),
            Action::Hint => return self.reveal_hint(),
            Action::Solution => return self.reveal_solution(),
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

    /// Runs the lab on the selected preset, or on the typed Lagrangian.
    fn run_lab(&mut self) {
        let Some(lab) = self.lab.as_mut() else { return };
        let mut req = crate::lab::Request { evolve: Some(20.0), ..Default::default() };
        if let Some(name) = lab.presets.get(lab.cursor) {
            req.preset = Some(name.clone());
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
            req.lagrangian = Some(formula);
            req.params = params;
            req.state = state;
        }
        let result = crate::lab::prepare(&self.course.systems, &req).and_then(|l| crate::lab::analyse(l, &req));
        lab.scroll = 0;
        match result {
            Ok(a) => {
                lab.output = a.text();
                lab.error = false;
                lab.plot = a.plot().map(Rc::new);
            }
            Err(e) => {
                lab.output = e.to_string().lines().map(str::to_string).collect();
                lab.error = true;
                lab.plot = None;
                lab.plot_open = false;
            }
        }
    }

    fn update_lab(&mut self, action: Action) {
        let Some(lab) = self.lab.as_mut() else {
            self.screen = Screen::Chapters;
            return;
        };
        let rows = lab.presets.len() + 1;
        match action {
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
            Action::PageUp | Action::ScrollUp => lab.scroll = lab.scroll.saturating_sub(5),
            Action::PageDown | Action::ScrollDown => lab.scroll = lab.scroll.saturating_add(5),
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
        vec![Effect::SaveProgress]
    }

    fn reveal_solution(&mut self) -> Vec<Effect> {
        let Some(id) = self.current_exercise().map(|e| e.id().to_string()) else { return Vec::new() };
        if !self.solutions_open() {
            let due = self.assignment.as_ref().and_then(|a| a.due).map(|d| format!(" ({d})")).unwrap_or_default();
            self.status = Some(format!("Worked solutions of an assignment open after its due date{due}."));
            return Vec::new();
        }
        let attempted = self.progress.get(&id).is_some_and(|p| !p.attempts.is_empty());
        let Some(s) = self.study.as_mut() else { return Vec::new() };
        if !attempted && !s.solution_shown {
            self.status = Some("Make one attempt first; then s shows the worked solution.".into());
            return Vec::new();
        }
        s.solution_shown = true;
        s.scroll = u16::MAX;
        self.progress.entry(&id).solution_seen = true;
        vec![Effect::SaveProgress]
    }

    fn submit(&mut self) -> Vec<Effect> {
        let Some(ex) = self.current_exercise() else { return Vec::new() };
        let Some(s) = self.study.as_ref() else { return Vec::new() };
        let text = s.input.text();
        if text.trim().is_empty() {
            self.status = Some(format!("Type an answer first: {}", ex.format_text()));
            return Vec::new();
        }
        let verdict = check(ex, &s.params, &text);
        let open = self.solutions_open();
        let id = ex.id().to_string();
        let outcome = verdict.verdict;
        let Some(s) = self.study.as_mut() else { return Vec::new() };
        s.verdict = Some(verdict);
        if outcome == Outcome::Invalid {
            return Vec::new(); // unreadable answers are not attempts
        }
        let correct = outcome == Outcome::Correct;
        if correct {
            s.solution_shown = open;
            s.scroll = u16::MAX;
            s.input.clear();
        }
        self.progress.record(&id, &text, correct);
        if correct && open {
            self.progress.entry(&id).solution_seen = true;
        }
        vec![Effect::SaveProgress]
    }
}
