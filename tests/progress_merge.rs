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

mod properties {
    use lagrange::clock::Timestamp;
    use lagrange::progress::Progress;
    use proptest::prelude::*;

    /// A random history: attempts at a few exercises at a few times, some hints, some
    /// solutions seen, some practice rounds.
    fn history() -> impl Strategy<Value = Progress> {
        let event = (0..4usize, 0..6i64, any::<bool>(), 0..3u8, 0..4u8);
        proptest::collection::vec(event, 0..20).prop_map(|mut events| {
            // One copy's clock runs forward.
            events.sort_by_key(|e| e.1);
            let mut p = Progress::default();
            for (ex, at, correct, answer, extra) in events {
                let id = format!("e{ex}");
                let now = Timestamp { seconds: 1_800_000_000 + at * 3600, nanos: 0 };
                match extra {
                    0 => p.entry(&id).hints_used += 1,
                    1 => p.start_round(&id, now),
                    2 => p.entry(&id).solution_seen = true,
                    _ => {}
                }
                p.record_at(&id, &answer.to_string(), correct, now);
            }
            p
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Whatever two copies hold, the merge keeps every attempt of each, solved if either
        /// solved, the most hints; merging again changes nothing; the JSON still reads back.
        #[test]
        fn merge_loses_nothing_and_is_idempotent(a in history(), b in history()) {
            let mut m = a.clone();
            m.merge(&b);
            for (id, e) in a.exercises.iter().chain(&b.exercises) {
                let got = m.get(id).unwrap();
                prop_assert!(got.solved || !e.solved);
                prop_assert!(got.hints_used >= e.hints_used);
                prop_assert!(got.solution_seen || !e.solution_seen);
                for at in &e.attempts {
                    let want = e.attempts.iter().filter(|x| *x == at).count();
                    let have = got.attempts.iter().filter(|x| *x == at).count();
                    prop_assert!(have >= want.min(lagrange::progress::MAX_ATTEMPTS), "{at:?}");
                }
                prop_assert!(got.attempts.windows(2).all(|w| w[0].at <= w[1].at));
            }
            let mut twice = m.clone();
            twice.merge(&b);
            prop_assert_eq!(&twice, &m);
            let json = serde_json::to_string(&m).unwrap();
            let back: Progress = serde_json::from_str(&json).unwrap();
            prop_assert_eq!(back, m);
        }

        /// Arbitrary bytes as a progress file never panic the loader or the merging save.
        #[test]
        fn any_file_on_disk_is_survived(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("p.json");
            std::fs::write(&path, &bytes).unwrap();
            let mut p = Progress::default();
            p.record("x", "1", true);
            lagrange::progress::save_merged(&path, &mut p).unwrap();
            prop_assert_eq!(lagrange::progress::load(&path).progress.status("x"), lagrange::progress::Status::Solved);
        }
    }
}
