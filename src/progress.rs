//! Study progress: what each exercise has seen (attempts, solved, hints, solution), saved
//! between runs.
//!
//! The file is versioned JSON, written atomically (temp file in the same folder, fsync,
//! rename), so a crash never leaves half a file. A save merges with what is on disk under an
//! advisory lock ([`save_merged`]), so two TUIs on one file keep both students' work. A corrupt file is moved aside with a
//! warning rather than overwritten; a path that cannot be read at all (a device, a named
//! pipe, a file without read permission) is never written either.

use crate::clock::Timestamp;
use crate::review::{Card, Solved};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

pub const VERSION: u32 = 1;
/// Attempts kept per exercise (the answer-field history).
pub const MAX_ATTEMPTS: usize = 50;
/// Environment variable that overrides the progress file location.
pub const ENV_VAR: &str = "LAGRANGE_PROGRESS";

#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Attempt {
    pub answer: String,
    /// "correct", "incorrect" (invalid answers are not recorded as attempts).
    pub verdict: String,
    /// When it was made (RFC 3339); files written before attempts were timed have none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<String>,
}

/// A practice round: the exercise was reset (or opened for review) to be solved again, and
/// this is what the round has used so far. The worked solution and hints stay hidden until
/// the round uses them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Round {
    /// When it began (RFC 3339).
    pub started: String,
    pub hints: usize,
    pub solution: bool,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExerciseProgress {
    pub attempts: Vec<Attempt>,
    pub solved: bool,
    pub hints_used: usize,
    pub solution_seen: bool,
    /// When it comes back for review (set when it is solved; see [`crate::review`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub review: Option<Card>,
    /// The practice round under way, if the exercise was reset.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub round: Option<Round>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    pub version: u32,
    /// The student whose variants the TUI shows (set with --student).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub student: Option<String>,
    #[serde(default)]
    pub exercises: BTreeMap<String, ExerciseProgress>,
    /// The exercise the TUI had open last, where it opens next time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_opened: Option<String>,
}

impl Default for Progress {
    fn default() -> Self {
        Self { version: VERSION, student: None, exercises: BTreeMap::new(), last_opened: None }
    }
}

/// Status mark of an exercise in lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    New,
    Attempted,
    Solved,
}

impl Progress {
    pub fn get(&self, id: &str) -> Option<&ExerciseProgress> {
        self.exercises.get(id)
    }

    pub fn entry(&mut self, id: &str) -> &mut ExerciseProgress {
        self.exercises.entry(id.to_string()).or_default()
    }

    pub fn status(&self, id: &str) -> Status {
        match self.get(id) {
            Some(p) if p.solved => Status::Solved,
            Some(p) if !p.attempts.is_empty() => Status::Attempted,
            _ => Status::New,
        }
    }

    /// Records a graded attempt now (trimming the oldest beyond [`MAX_ATTEMPTS`]).
    pub fn record(&mut self, id: &str, answer: &str, correct: bool) {
        self.record_at(id, answer, correct, Timestamp::now());
    }

    /// Records a graded attempt made at `now`. The first correct answer, and the first of a
    /// practice round, schedules the next review by how it was reached.
    pub fn record_at(&mut self, id: &str, answer: &str, correct: bool, now: Timestamp) {
        let e = self.entry(id);
        let solves = correct && (!e.solved || e.round.is_some() || e.review.is_none());
        if solves {
            // What this solve used: the round's, or the whole history's for a first solve.
            let (solution, hints, since) = match &e.round {
                Some(r) => (r.solution, r.hints, Timestamp::parse(&r.started).ok()),
                None => (e.solution_seen, e.hints_used, None),
            };
            let wrong = e
                .attempts
                .iter()
                .filter(|a| a.verdict != "correct")
                .filter(|a| since.is_none_or(|s| a.at.as_deref().and_then(|t| Timestamp::parse(t).ok()) >= Some(s)))
                .count();
            e.review = Some(crate::review::schedule(e.review.as_ref(), Solved::from_use(solution, hints, wrong), now));
            e.round = None;
        }
        e.attempts.push(Attempt {
            answer: answer.to_string(),
            verdict: if correct { "correct" } else { "incorrect" }.into(),
            at: Some(now.to_string()),
        });
        e.trim();
        e.solved |= correct;
    }

    /// Starts a practice round on an exercise (reset, or opened for review): its hints and
    /// worked solution are hidden again until the round asks for them.
    pub fn start_round(&mut self, id: &str, now: Timestamp) {
        self.entry(id).round = Some(Round { started: now.to_string(), hints: 0, solution: false });
    }

    /// The exercises due for review at `now`, soonest due first.
    pub fn due(&self, now: Timestamp) -> Vec<&str> {
        let mut due: Vec<(&str, Timestamp)> = self
            .exercises
            .iter()
            .filter_map(|(id, e)| {
                let card = e.review.as_ref()?;
                card.is_due(now).then(|| (id.as_str(), Timestamp::parse(&card.due).unwrap_or(now)))
            })
            .collect();
        due.sort_by_key(|&(id, t)| (t, id));
        due.into_iter().map(|(id, _)| id).collect()
    }

    /// Takes in what another copy of the file holds: per exercise, the union of the attempts,
    /// solved if either solved it, the most hints, the later review (see
    /// [`ExerciseProgress::merge`]). Who the student is and what was open last stay ours.
    pub fn merge(&mut self, other: &Progress) {
        for (id, theirs) in &other.exercises {
            self.entry(id).merge(theirs);
        }
        if self.student.is_none() {
            self.student.clone_from(&other.student);
        }
        if self.last_opened.is_none() {
            self.last_opened.clone_from(&other.last_opened);
        }
    }
}

impl ExerciseProgress {
    fn trim(&mut self) {
        if self.attempts.len() > MAX_ATTEMPTS {
            let extra = self.attempts.len() - MAX_ATTEMPTS;
            self.attempts.drain(..extra);
        }
    }

    /// Merges another copy's record of this exercise into ours. Attempts are a multiset
    /// union (an attempt both copies hold once is kept once; one made in each is kept
    /// twice), ordered by time, untimed ones first; the later review wins, and a practice
    /// round survives only if it began after that review.
    pub fn merge(&mut self, other: &ExerciseProgress) {
        use std::collections::HashMap;
        let mut ours: HashMap<&Attempt, usize> = HashMap::new();
        for a in &self.attempts {
            *ours.entry(a).or_default() += 1;
        }
        let mut theirs: HashMap<&Attempt, usize> = HashMap::new();
        let mut extra = Vec::new();
        for a in &other.attempts {
            let seen = theirs.entry(a).or_default();
            *seen += 1;
            if *seen > ours.get(a).copied().unwrap_or(0) {
                extra.push(a.clone());
            }
        }
        self.attempts.extend(extra);
        let time = |a: &Attempt| a.at.as_deref().and_then(|t| Timestamp::parse(t).ok());
        self.attempts.sort_by_key(time); // stable: each copy's order is kept among equals
        self.trim();
        self.solved |= other.solved;
        self.hints_used = self.hints_used.max(other.hints_used);
        self.solution_seen |= other.solution_seen;
        if let Some(card) = &other.review
            && self.review.as_ref().is_none_or(|c| card.reviewed_at() > c.reviewed_at())
        {
            self.review = Some(card.clone());
        }
        let begun = |r: &Round| Timestamp::parse(&r.started).ok();
        let round = [self.round.take(), other.round.clone()].into_iter().flatten().max_by_key(begun);
        let reviewed = self.review.as_ref().map(Card::reviewed_at);
        self.round = round.filter(|r| reviewed.is_none_or(|t| begun(r).is_some_and(|b| b > t)));
    }
}

/// Most bytes read from a progress file (50 attempts of 4 KiB at 70+ exercises fit).
pub const MAX_BYTES: u64 = 32 << 20;
/// Temp files of a save start with this, so stale ones (a kill mid-save) can be found.
const TEMP_PREFIX: &str = ".lagrange-progress-";
const TEMP_SUFFIX: &str = ".tmp";
/// A temp file older than this is left over from an interrupted save.
const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(60);

/// The outcome of reading a progress file.
#[derive(Debug)]
pub struct Loaded {
    pub progress: Progress,
    /// Said to the user when the file was unreadable and moved aside.
    pub warning: Option<String>,
    /// False when the file exists but could not be read: saving over it would destroy it,
    /// so nothing is saved there this session.
    pub can_save: bool,
}

/// Where progress lives: the flag, else the environment variable, else the XDG data dir.
pub fn default_path() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(ENV_VAR).filter(|p| !p.is_empty()) {
        return Some(PathBuf::from(p));
    }
    use etcetera::BaseStrategy;
    etcetera::choose_base_strategy().ok().map(|s| s.data_dir().join("lagrange").join("progress.json"))
}

/// The file a progress path finally names: symlinks are followed (even to a target that
/// does not exist yet), so a save replaces the target and keeps the link.
pub fn resolve(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(target) => p = p.parent().map_or(target.clone(), |dir| dir.join(&target)),
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

/// Reads progress without changing anything on disk (for `lagrange list`): an unreadable
/// or corrupt file reads as no progress.
pub fn peek(path: &Path) -> Progress {
    crate::files::read_regular(path, MAX_BYTES)
        .ok()
        .and_then(|b| serde_json::from_slice::<Progress>(&b).ok())
        .filter(|p| p.version == VERSION)
        .unwrap_or_default()
}

/// Reads progress from `path`. A missing file is a fresh start; a corrupt one is moved to
/// `<path>.corrupt-<n>` and reported; one that cannot be read at all (not a regular file,
/// too large, no permission) is left alone, reported, and never saved over.
pub fn load(path: &Path) -> Loaded {
    let target = resolve(path);
    if let Some(dir) = target.parent() {
        remove_stale_temps(dir);
    }
    let fresh = |warning: Option<String>, can_save: bool| Loaded { progress: Progress::default(), warning, can_save };
    let bytes = match crate::files::read_regular(&target, MAX_BYTES) {
        Ok(b) => b,
        Err(crate::files::ReadError::NotFound) => return fresh(None, true),
        Err(e) => {
            return fresh(
                Some(format!(
                    "could not read progress file {}: {e}; progress will not be saved over it (use --progress PATH for another file)",
                    path.display()
                )),
                false,
            );
        }
    };
    let problem = match serde_json::from_slice::<Progress>(&bytes) {
        Ok(p) if p.version == VERSION => return Loaded { progress: p, warning: None, can_save: true },
        Ok(p) => format!("it has version {}, this lagrange reads version {VERSION}", p.version),
        Err(e) => format!("it is not valid progress JSON ({e})"),
    };
    let aside = aside_path(&target);
    match std::fs::rename(&target, &aside) {
        Ok(()) => fresh(
            Some(format!(
                "progress file {} could not be used: {problem}. It was moved to {} and a fresh record started.",
                path.display(),
                aside.display()
            )),
            true,
        ),
        Err(e) => fresh(
            Some(format!(
                "progress file {} could not be used: {problem}, and moving it aside failed: {e}; progress will not be saved over it",
                path.display()
            )),
            false,
        ),
    }
}

fn aside_path(path: &Path) -> PathBuf {
    for n in 1.. {
        let mut name = path.as_os_str().to_owned();
        name.push(format!(".corrupt-{n}"));
        let candidate = PathBuf::from(name);
        if std::fs::symlink_metadata(&candidate).is_err() {
            return candidate;
        }
    }
    unreachable!("some numbered name is free")
}

/// Removes temp files that an interrupted save left in `dir` (only ours, by name, and only
/// old ones, so a save running in another window right now is not disturbed).
fn remove_stale_temps(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        if !(name.starts_with(TEMP_PREFIX) && name.ends_with(TEMP_SUFFIX)) {
            continue;
        }
        let old = e
            .metadata()
            .ok()
            .filter(std::fs::Metadata::is_file)
            .and_then(|m| m.modified().ok())
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age > STALE_AFTER);
        if old {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Saves `progress` merged with what the file holds now ([`Progress::merge`]), holding an
/// advisory lock on `<file>.lock` from the read to the rename, so that two TUIs saving one
/// file never lose each other's work. `progress` becomes the merged record. A file that
/// another program left unreadable is moved aside (as [`load`] does), not merged or lost.
pub fn save_merged(path: &Path, progress: &mut Progress) -> std::io::Result<()> {
    let target = resolve(path);
    let dir = target.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let mut lock_name = target.file_name().unwrap_or_default().to_owned();
    lock_name.push(".lock");
    // The lock is on a file of its own: the progress file is replaced by rename on every
    // save, so a lock on it would guard a file nobody reads any more.
    let lock = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(dir.join(lock_name))?;
    lock.lock()?;
    match crate::files::read_regular(&target, MAX_BYTES) {
        Ok(bytes) => match serde_json::from_slice::<Progress>(&bytes) {
            Ok(disk) if disk.version == VERSION => progress.merge(&disk),
            _ => std::fs::rename(&target, aside_path(&target))?,
        },
        Err(crate::files::ReadError::NotFound) => {}
        Err(e) => return Err(std::io::Error::other(format!("{}: {e}", target.display()))),
    }
    save(path, progress)
    // The lock is released when `lock` is dropped (and by the OS if the process dies).
}

/// Writes progress atomically: a temp file in the target's folder, synced, renamed over the
/// target. A symlinked path is written through (the link stays a link); anything at the
/// target that is not a regular file is refused, never replaced.
pub fn save(path: &Path, progress: &Progress) -> std::io::Result<()> {
    let target = resolve(path);
    if let Ok(m) = std::fs::metadata(&target)
        && !m.is_file()
    {
        return Err(std::io::Error::other(format!(
            "{} is {}, not a regular file",
            target.display(),
            crate::files::kind_name(m.file_type())
        )));
    }
    let dir = target.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let stem = target.file_name().and_then(|n| n.to_str()).unwrap_or("progress");
    let mut tmp =
        tempfile::Builder::new().prefix(&format!("{TEMP_PREFIX}{stem}.")).suffix(TEMP_SUFFIX).tempfile_in(dir)?;
    let json = serde_json::to_vec_pretty(progress).map_err(std::io::Error::other)?;
    tmp.write_all(&json)?;
    tmp.write_all(b"\n")?;
    tmp.as_file().sync_all()?;
    tmp.persist(&target).map_err(|e| e.error)?;
    // Make the rename itself durable.
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_status() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub").join("progress.json");
        let mut p = load(&path).progress;
        assert_eq!(p.status("a"), Status::New);
        p.record("a", "1", false);
        assert_eq!(p.status("a"), Status::Attempted);
        p.record("a", "2", true);
        assert_eq!(p.status("a"), Status::Solved);
        p.entry("b").hints_used = 2;
        save(&path, &p).unwrap();
        let back = load(&path);
        assert!(back.warning.is_none());
        assert_eq!(back.progress, p);
        for i in 0..(MAX_ATTEMPTS + 10) {
            p.record("c", &i.to_string(), false);
        }
        assert_eq!(p.get("c").unwrap().attempts.len(), MAX_ATTEMPTS);
        assert_eq!(p.get("c").unwrap().attempts[0].answer, "10");
    }

    #[test]
    fn a_corrupt_file_is_moved_aside_not_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("progress.json");
        std::fs::write(&path, b"{ not json").unwrap();
        let l = load(&path);
        let w = l.warning.expect("a warning");
        assert!(w.contains("moved to"), "{w}");
        assert!(!path.exists());
        let aside = dir.path().join("progress.json.corrupt-1");
        assert_eq!(std::fs::read(&aside).unwrap(), b"{ not json");
        // A second corrupt file gets the next free name.
        std::fs::write(&path, b"[]").unwrap();
        assert!(load(&path).warning.is_some());
        assert!(dir.path().join("progress.json.corrupt-2").exists());
        // A future version is not silently downgraded.
        std::fs::write(&path, br#"{"version": 99, "exercises": {}}"#).unwrap();
        assert!(load(&path).warning.unwrap().contains("version 99"));
    }
}
