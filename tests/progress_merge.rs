//! Two copies of lagrange on one progress file keep both students' work: each save merges
//! with the file under an advisory lock. The test runs two real processes (this test binary,
//! started again in a child role) that save alternately and at once.

use lagrange::progress::{self, Progress, Status};
use std::path::Path;

const ROLE: &str = "LAGRANGE_TEST_PROGRESS_ROLE";
const SAVES: usize = 25;

/// A child: a TUI's worth of saves, each recording one more solved exercise of its own and an
/// attempt at the shared one, from the progress it loaded once at the start (as the TUI does).
fn child(name: &str, path: &Path) {
    let mut p = progress::load(path).progress;
    for i in 0..SAVES {
        p.record(&format!("{name}-{i}"), "right", true);
        p.record("shared", &format!("{name} try {i}"), false);
        progress::save_merged(path, &mut p).expect("save");
    }
}

#[test]
fn two_processes_on_one_file_keep_both_outcomes() {
    if let Ok(role) = std::env::var(ROLE) {
        let (name, path) = role.split_once('|').expect("role|path");
        child(name, Path::new(path));
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("progress.json");
    let me = std::env::current_exe().unwrap();
    let spawn = |name: &str| {
        std::process::Command::new(&me)
            .args(["two_processes_on_one_file_keep_both_outcomes", "--exact", "--nocapture", "--test-threads=1"])
            .env(ROLE, format!("{name}|{}", path.display()))
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    let (mut a, mut b) = (spawn("ada"), spawn("bob"));
    assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
    let saved = progress::load(&path);
    assert!(saved.warning.is_none(), "{:?}", saved.warning);
    let p = saved.progress;
    for name in ["ada", "bob"] {
        for i in 0..SAVES {
            assert_eq!(p.status(&format!("{name}-{i}")), Status::Solved, "{name}-{i} was lost");
        }
    }
    let shared = &p.get("shared").unwrap().attempts;
    assert_eq!(shared.len(), 2 * SAVES, "every attempt of both, once each");
    assert!(shared.windows(2).all(|w| w[0].at <= w[1].at), "attempts in time order");
}

#[test]
fn merging_is_a_union_that_keeps_repeats_and_the_later_review() {
    use lagrange::clock::Timestamp;
    let t = |s: i64| Timestamp { seconds: 1_800_000_000 + s, nanos: 0 };
    let mut common = Progress::default();
    common.record_at("x", "1", false, t(0));
    let (mut ours, mut theirs) = (common.clone(), common);
    // The same wrong answer typed in each window at different times is two attempts.
    ours.record_at("x", "2", false, t(10));
    theirs.record_at("x", "2", false, t(20));
    theirs.record_at("x", "3", true, t(30));
    theirs.entry("y").hints_used = 2;
    ours.entry("y").hints_used = 1;
    let mut merged = ours.clone();
    merged.merge(&theirs);
    let x = merged.get("x").unwrap();
    let answers: Vec<&str> = x.attempts.iter().map(|a| a.answer.as_str()).collect();
    assert_eq!(answers, ["1", "2", "2", "3"], "the shared attempt once, both repeats, in time order");
    assert!(x.solved && x.review.is_some(), "solved in either is solved, with its review");
    assert_eq!(merged.get("y").unwrap().hints_used, 2);
    // Merging again changes nothing (a save after a save).
    let again = {
        let mut m = merged.clone();
        m.merge(&theirs);
        m
    };
    assert_eq!(again, merged);
    // Plain saving (no merge) would lose the other copy's work: the merge is what keeps it.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.json");
    progress::save(&path, &theirs).unwrap();
    progress::save(&path, &ours).unwrap();
    assert_eq!(progress::load(&path).progress.status("x"), Status::Attempted);
    progress::save(&path, &theirs).unwrap();
    let mut mine = ours.clone();
    progress::save_merged(&path, &mut mine).unwrap();
    assert_eq!(progress::load(&path).progress.status("x"), Status::Solved);
    assert_eq!(mine.status("x"), Status::Solved, "the saving copy sees the other's work too");
}
