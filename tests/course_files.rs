//! Exercise files: every problem is reported with file and exercise id, and a broken
//! exercise never takes the others down. Structural problems are found when loading; the
//! costly semantic ones (references, variants, examples) by `check_semantics`, which
//! `lagrange validate` runs and the last test runs over the whole bundled course.

use lagrange::course::load::{check_semantics, load_dir, load_sources};

fn load(json: &str) -> lagrange::course::Loaded {
    load_sources(&[("exercises/test.json".to_string(), json.to_string())])
}

fn exercise(extra: &str) -> String {
    format!(
        r#"{{"chapter": "9", "title": "T", "exercises": [{{
            "id": "9.2-test", "title": "t", "prompt": "p at {{beta}}",
            "answer": {{"kind": "formula"}},
            "model": {{"op": "legendre", "f": "abs(v)^beta/beta", "variables": ["v"], "slopes": ["p"], "params": ["beta"]}},
            "params": [{{"name": "beta", "default": 3, "range": [1.5, 6]}}],
            "variables": [{{"name": "p", "range": [-2, 2]}}],
            "hints": ["h"], "solution": "s" {extra} }}]}}"#
    )
}

#[test]
fn a_good_file_loads() {
    let l = load(&exercise(""));
    assert!(l.problems.is_empty(), "{:?}", l.problems);
    assert_eq!(l.course.exercises().count(), 1);
}

#[test]
fn problems_name_file_and_exercise() {
    let cases = [
        (exercise("").replace("\"op\": \"legendre\"", "\"op\": \"legendre.nope\""), "unknown variant `legendre.nope`"),
        (exercise("").replace("\"name\": \"p\"", "\"name\": \"q\""), "needs 'p'"),
        (exercise(", \"bind\": {\"gamma\": \"1\"}"), "has no slot 'gamma'"),
        (exercise(", \"bind\": {\"p\": \"2 x\"}"), "bind p: '2 x'"),
        (exercise("").replace("abs(v)^beta", "abs(w)^beta"), "unknown name 'w'"),
        (exercise("").replace("\"default\": 3", "\"default\": 9"), "outside its range"),
        (exercise("").replace("[-2, 2]", "[2, -2]"), "bad range"),
        (exercise("").replace("{beta}", "{gamma}"), "no parameter gamma"),
        (exercise("").replace("9.2-test", "Bad Id"), "not of the form"),
        (exercise("").replace("9.2-test", "8.1-test"), "chapter number 9"),
        (exercise("").replace("[\"h\"]", "[]"), "at least one hint"),
        (exercise(", \"require_positive\": [\"p +\"]"), "require_positive"),
        (exercise(", \"tolerance\": {\"rel\": -1, \"abs\": 0}"), "tolerance"),
        (
            exercise("").replace("\"kind\": \"formula\"", "\"kind\": \"list\", \"length\": 2"),
            "does not fit a list answer",
        ),
    ];
    for (json, want) in cases {
        let l = load(&json);
        assert_eq!(l.course.exercises().count(), 0, "{want}");
        let p = l.problems.first().unwrap_or_else(|| panic!("no problem reported for {want}"));
        assert_eq!(p.file, "exercises/test.json");
        assert!(p.exercise.is_some() || want.contains("id"), "{p}");
        assert!(l.problems.iter().any(|p| p.message.contains(want)), "wanted '{want}' in {:?}", l.problems);
    }
}

#[test]
fn unknown_fields_bad_json_and_duplicates() {
    let l = load(&exercise(", \"hint\": \"typo\""));
    assert!(l.problems[0].message.contains("unknown field `hint`"), "{:?}", l.problems);
    let l = load("{ not json");
    assert!(l.problems[0].message.contains("line 1"), "{:?}", l.problems);
    let l = load_sources(&[
        ("a.json".into(), exercise("")),
        (
            "b.json".into(),
            exercise("").replace("\"chapter\": \"9\"", "\"chapter\": \"9.5\"").replace("9.2-test", "9.5-test"),
        ),
        (
            "c.json".into(),
            exercise("")
                .replace("\"chapter\": \"9\"", "\"chapter\": \"10\"")
                .replace("9.2-test", "10.1-test")
                .replace("10.1-test", "9.2-test"),
        ),
    ]);
    assert!(l.problems.iter().any(|p| p.file == "c.json" && p.message.contains("duplicate id")), "{:?}", l.problems);
    assert_eq!(l.course.exercises().count(), 2);
}

#[test]
fn a_broken_exercise_leaves_the_rest_loaded() {
    let two = exercise("").replace(
        "}]}",
        r#"}, {"id": "9.2-other", "title": "t", "prompt": "p", "answer": {"kind": "number"},
             "model": {"op": "no.such"}, "hints": ["h"], "solution": "s"}]}"#,
    );
    let l = load(&two);
    assert_eq!(l.course.exercises().count(), 1);
    assert_eq!(l.problems.len(), 1);
    assert_eq!(l.problems[0].exercise.as_deref(), Some("9.2-other"));
}

#[test]
fn folders_report_unreadable_files_and_the_bundle_is_clean() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.json"), exercise("")).unwrap();
    std::fs::write(dir.path().join("b.json"), b"\xff\xfe").unwrap();
    std::fs::write(dir.path().join("notes.txt"), "ignored").unwrap();
    let l = load_dir(dir.path()).unwrap();
    assert_eq!(l.course.exercises().count(), 1);
    assert!(l.problems.iter().any(|p| p.file.ends_with("b.json") && p.message.contains("UTF-8")));
    assert!(load_dir(&dir.path().join("missing")).is_err());
    let empty = tempfile::tempdir().unwrap();
    assert!(load_dir(empty.path()).unwrap().problems[0].message.contains("no chapter files"));
    // The shipped folder and the bundled copy agree and are clean.
    let shipped = load_dir(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/exercises"))).unwrap();
    assert!(shipped.problems.is_empty(), "{:?}", shipped.problems);
    assert_eq!(shipped.course.exercises().count(), lagrange::course::bundled().course.exercises().count());
}

#[test]
fn semantic_problems_are_found_by_check_semantics() {
    let cases = [
        (exercise(", \"require_positive\": [\"-p^2 - 1\"]"), "must be positive and never are"),
        (exercise(", \"examples\": {\"accept\": [\"abs(p)\"]}"), "example 'abs(p)' should be accepted"),
        (
            exercise(", \"examples\": {\"reject\": [{\"answer\": \"abs(p)\", \"says\": \"no such words\"}]}"),
            "should say 'no such words'",
        ),
        (exercise("").replace("abs(v)^beta/beta", "log(v)"), "no sample point where the reference can be computed"),
    ];
    for (json, want) in cases {
        let l = load(&json);
        assert!(l.problems.is_empty(), "{want}: loads cleanly first: {:?}", l.problems);
        let ex = l.course.exercises().next().unwrap();
        let problems = check_semantics(ex, "1");
        assert!(problems.iter().any(|p| p.contains(want)), "wanted '{want}' in {problems:?}");
    }
    // Examples that hold pass.
    let good = exercise(
        ", \"examples\": {\"accept\": [\"2/3 abs(p)^(3/2)\"], \"reject\": [{\"answer\": \"abs(p)^(3/2)/3\", \"says\": \"1/2 times\"}]}",
    );
    let l = load(&good);
    assert_eq!(check_semantics(l.course.exercises().next().unwrap(), "1"), Vec::<String>::new());
}

/// The one test that runs every costly check over the whole bundled course: references at
/// the samples, variants, plot links and every exercise's own examples.
#[test]
fn the_bundled_course_passes_validation() {
    let loaded = lagrange::cli::validated(None, false).unwrap();
    assert!(loaded.problems.is_empty(), "{:#?}", loaded.problems);
    let examples: usize =
        loaded.course.exercises().map(|e| e.spec.examples.accept.len() + e.spec.examples.reject.len()).sum();
    eprintln!("{} exercises, {examples} examples checked", loaded.course.exercises().count());
}

#[test]
fn the_manifest_gives_the_version_and_a_foreign_format_loads_nothing() {
    let chapter =
        lagrange::course::BUNDLED.iter().find(|(n, _)| *n == "13-euler-equations.json").unwrap().1.to_string();
    let sources = |manifest: &str| {
        vec![("c/course.json".to_string(), manifest.to_string()), ("c/13.json".to_string(), chapter.clone())]
    };
    let l = load_sources(&sources(r#"{"course_version": "7", "format_version": 1}"#));
    assert!(l.problems.is_empty(), "{:?}", l.problems);
    assert_eq!(l.course.version, "7");
    assert!(!l.course.chapters.is_empty());
    for (manifest, says) in [
        (r#"{"course_version": "1", "format_version": 2}"#, "newer than"),
        (r#"{"course_version": "1", "format_version": 0}"#, "is not the chapter-file format"),
    ] {
        let l = load_sources(&sources(manifest));
        assert!(l.course.chapters.is_empty(), "{manifest}: nothing is loaded");
        assert!(l.problems.iter().any(|p| p.message.contains(says) && p.file == "c/course.json"), "{:?}", l.problems);
    }
    let l = load_sources(&sources(r#"{"course_version": 1}"#));
    assert!(l.problems.iter().any(|p| p.message.contains("not a valid manifest")), "{:?}", l.problems);
    // Without a manifest: version "1".
    let l = load_sources(&[("c/13.json".to_string(), chapter.clone())]);
    assert_eq!((l.course.version.as_str(), l.problems.len()), ("1", 0));
}

/// Every bundled chapter lists its exercises in the notes' order: by section in natural
/// order (2.2 < 2.4 < 2.10 < 2.16), and within a section as the file writes them.
#[test]
fn bundled_chapters_follow_the_sections_in_natural_order() {
    use lagrange::course::load::section_key;
    let course = lagrange::course::bundled().course;
    for c in &course.chapters {
        let keys: Vec<_> = c.exercises.iter().map(|e| section_key(e.id())).collect();
        for (w, e) in keys.windows(2).zip(c.exercises.windows(2)) {
            assert!(w[0] <= w[1], "chapter {}: {} comes before {}", c.number, e[0].id(), e[1].id());
        }
    }
    let two: Vec<&str> = course
        .chapters
        .iter()
        .find(|c| c.number == "2")
        .unwrap()
        .exercises
        .iter()
        .map(lagrange::course::Exercise::id)
        .collect();
    assert!(two[0].starts_with("2.2-"), "{two:?}");
    let at = |p: &str| two.iter().position(|id| id.starts_with(p)).unwrap();
    let last = |p: &str| two.iter().rposition(|id| id.starts_with(p)).unwrap();
    assert!(last("2.4-") < at("2.5-") && last("2.9-") < at("2.10-") && last("2.10-") < at("2.11-"), "{two:?}");
    let twelve = course.chapters.iter().find(|c| c.number == "12").unwrap();
    assert!(twelve.exercises[0].id().starts_with("12.1-"), "{}", twelve.exercises[0].id());
}

#[test]
fn exercises_are_sorted_by_section_stably() {
    let file = exercise("")
        .replace("9.2-test", "9.10-late")
        .replace("}]}", r#"}, EX2, EX3]}"#)
        .replace("EX2", &one_more("9.2-first"))
        .replace("EX3", &one_more("9.2-second"));
    let l = load(&file);
    assert!(l.problems.is_empty(), "{:?}", l.problems);
    let ids: Vec<&str> = l.course.exercises().map(lagrange::course::Exercise::id).collect();
    assert_eq!(ids, ["9.2-first", "9.2-second", "9.10-late"]);
}

fn one_more(id: &str) -> String {
    let e = exercise("").replace("9.2-test", id);
    let start = e.find("[{").unwrap() + 1;
    let end = e.rfind("}]").unwrap() + 1;
    e[start..end].to_string()
}

/// The semantic problems of one small exercise (it must load cleanly first).
fn semantic(json: &str) -> Vec<String> {
    let l = load(json);
    assert!(l.problems.is_empty(), "loads cleanly first: {:?}", l.problems);
    check_semantics(l.course.exercises().next().unwrap(), "1")
}

/// (a) A format example the exercise's own checker accepts is the answer, not the syntax.
#[test]
fn a_format_example_that_is_accepted_is_refused() {
    let p = semantic(&exercise(", \"format\": \"a formula in p, e.g. `2/3 abs(p)^(3/2)`\""));
    assert!(
        p.iter().any(|m| m.starts_with("format:")
            && m.contains("`2/3 abs(p)^(3/2)`")
            && m.contains("accepted by the exercise's own checker")),
        "{p:?}"
    );
    // Another form of the same answer is the same giveaway.
    let p = semantic(&exercise(", \"format\": \"e.g. `(2/3) abs(p)^1.5`\""));
    assert!(p.iter().any(|m| m.contains("accepted by the exercise's own checker")), "{p:?}");
    // An example of the syntax alone passes; one said without backticks is refused.
    assert_eq!(semantic(&exercise(", \"format\": \"a formula in p, e.g. `sqrt(1 + abs(p))`\"")), Vec::<String>::new());
    let p = semantic(&exercise(", \"format\": \"a formula in p, e.g. sqrt(1 + abs(p))\""));
    assert!(p.iter().any(|m| m.contains("without marking it")), "{p:?}");
}

/// (b) A format example that is one of the exercise's known wrong answers.
#[test]
fn a_format_example_that_is_a_rejected_answer_is_refused() {
    let reject = r#", "examples": {"reject": [{"answer": "abs(p)^(3/2)/3", "says": "1/2 times"}]}"#;
    for example in ["abs(p)^(3/2)/3", "abs(p)^(3/2) / 3", "abs(p)^1.5/3"] {
        let p = semantic(&exercise(&format!(", \"format\": \"e.g. `{example}`\"{reject}")));
        assert!(
            p.iter().any(|m| m.starts_with("format:") && m.contains("examples.reject") && m.contains("1/2 times")),
            "{example}: {p:?}"
        );
    }
    let p = semantic(&exercise(&format!(", \"format\": \"e.g. `abs(p)^2/5`\"{reject}")));
    assert_eq!(p, Vec::<String>::new());
}

/// (c) A prompt or format line that states an accepted answer as a whole token.
#[test]
fn a_prompt_or_format_that_states_an_accepted_answer_is_refused() {
    let accept = r#", "examples": {"accept": ["2/3 abs(p)^(3/2)", "abs(p)^(3/2)/1.5"]}"#;
    let json = exercise(accept).replace("p at {beta}", "For beta = {beta} the transform is 2/3 abs(p)^(3/2). Give it.");
    let p = semantic(&json);
    assert!(p.iter().any(|m| m.starts_with("prompt:") && m.contains("accepted answer '2/3 abs(p)^(3/2)'")), "{p:?}");
    let json = exercise(&format!(", \"format\": \"a formula such as 2/3 abs(p)^(3/2) works\"{accept}"));
    let p = semantic(&json);
    assert!(p.iter().any(|m| m.starts_with("format:") && m.contains("accepted answer")), "{p:?}");
    // Inside a longer formula, or a short form, it is not the answer given away.
    let json = exercise(accept).replace("p at {beta}", "Not 4 2/3 abs(p)^(3/2)^2 nor 2/3 abs(p)^(3/2)/p; p at {beta}.");
    assert_eq!(semantic(&json), Vec::<String>::new());
}

#[test]
fn tokens_are_whole_words_and_whole_formulas() {
    use lagrange::course::load::contains_token;
    assert!(contains_token("the energy is m g l.", "m g l"));
    assert!(contains_token("separatrix E = m g l (at θ = 0)", "m g l"));
    assert!(contains_token("(m g l)", "m g l"));
    assert!(!contains_token("H = p²/(2 m l²) − m g l cos θ", "m g l"), "a term of a longer formula");
    assert!(!contains_token("2 g/l", "2 g"));
    assert!(!contains_token("unstable", "stable"));
    assert!(!contains_token("1.3729", "729"));
    assert!(!contains_token("x = 0.111", "111"));
    assert!(contains_token("about 0.111.", "0.111"));
    assert!(!contains_token("2 sqrt(l/g)^2", "sqrt(l/g)"));
    assert!(!contains_token("anything", ""));
}
