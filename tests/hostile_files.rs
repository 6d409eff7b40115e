//! Hostile files and folders (issue 7): submission folders, report formats, exercise files,
//! progress paths and the answer field, each with the input that broke it.
#![allow(unsafe_code, reason = "mkfifo(3) through libc makes the named pipe a hostile-file test reads")]

mod common;
use insta_cmd::get_cargo_bin;
use lagrange::course::load::load_sources;
use lagrange::grade::report::{Format, render};
use lagrange::grade::{Status, grade_bytes, grade_files, submission_files};
use lagrange::text::is_unsafe;
use std::path::Path;
use std::process::Command;

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.as_os_str().as_encoded_bytes()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo {}", path.display());
}

fn lagrange() -> Command {
    let mut c = Command::new(get_cargo_bin("lagrange"));
    c.env_remove("LAGRANGE_EXERCISES").env("LAGRANGE_PROGRESS", "/nonexistent/progress.json");
    c
}

#[test]
fn special_files_in_a_class_folder_are_reported_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let class = dir.path();
    std::fs::write(class.join("ada.json"), r#"{"student": "ada", "answers": {"2.10-eps-contract-all": "6"}}"#).unwrap();
    mkfifo(&class.join("fifo.json"));
    std::os::unix::fs::symlink("/dev/zero", class.join("zero.json")).unwrap();
    std::fs::write(class.join("big.json"), vec![b' '; (1 << 20) + 1]).unwrap();
    std::fs::create_dir(class.join("folder.json")).unwrap();
    let course = common::bundled();
    let files = submission_files(class).unwrap();
    let report = grade_files(&course, &files, 2);
    let problem = |f: &str| report.students.iter().find(|s| s.file.ends_with(f)).unwrap().problems.join("; ");
    assert!(problem("fifo.json").contains("named pipe (FIFO), not a regular file"), "{}", problem("fifo.json"));
    assert!(problem("zero.json").contains("character device"), "{}", problem("zero.json"));
    assert!(problem("big.json").contains("larger than the 1 MiB limit"), "{}", problem("big.json"));
    assert!(problem("folder.json").contains("a folder"), "{}", problem("folder.json"));
    assert_eq!(report.students.iter().find(|s| s.file.ends_with("ada.json")).unwrap().score, 1.0);
}

#[test]
fn many_and_huge_unknown_ids_are_reported_in_linear_time() {
    let course = common::bundled();
    // 20,000 made-up ids (the benchmark grades 200,000), duplicates among them.
    let mut answers: Vec<String> = (0..20_000).map(|i| format!("\"no-such-{i}\": \"1\"")).collect();
    answers.push("\"no-such-7\": \"2\"".into());
    let text = format!("{{\"student\": \"x\", \"answers\": {{{}}}}}", answers.join(","));
    let r = grade_bytes(&course, "many.json", text.as_bytes());
    let ungraded = r.entries.iter().filter(|e| e.status == Status::Ungraded).count();
    assert_eq!(ungraded, 20_001);
    assert!(r.entries.iter().any(|e| e.id == "no-such-7" && e.message.contains("duplicate")));
    // One 5 MB id: no suggestion search, and the report echoes 200 characters of it.
    let huge = format!("{{\"student\": \"x\", \"answers\": {{\"{}\": \"1\"}}}}", "9".repeat(5_000_000));
    let r = grade_bytes(&course, "huge.json", huge.as_bytes());
    let e = r.entries.iter().find(|e| e.status == Status::Ungraded).unwrap();
    assert!(e.id.chars().count() <= 201 && e.message == "no exercise with this id", "{}", e.message);
    // A near miss still gets its suggestion.
    let r = grade_bytes(&course, "typo.json", br#"{"student": "x", "answers": {"9.2-legendre-powr": "1"}}"#);
    assert!(r.entries.iter().any(|e| e.message.contains("did you mean 9.2-legendre-power")));
}

#[test]
fn duplicate_top_level_keys_and_a_bom() {
    let course = common::bundled();
    let r = grade_bytes(
        &course,
        "s.json",
        br#"{"student": "alice", "answers": {"2.10-eps-contract-all": "6"}, "student": "mallory"}"#,
    );
    assert!(
        r.problems.iter().any(|p| p.contains(r#""student" is given 2 times ("alice", "mallory")"#)),
        "{:?}",
        r.problems
    );
    assert_eq!(r.student, None);
    assert!(r.entries.iter().all(|e| e.status != Status::Correct), "nothing is graded as either student");
    let r = grade_bytes(
        &course,
        "s.json",
        br#"{"student": "bob", "answers": {"2.10-eps-contract-all": "6"}, "answers": {"2.10-delta-trace": "3"}}"#,
    );
    assert!(r.problems.iter().any(|p| p.contains(r#""answers" is given 2 times"#)), "{:?}", r.problems);
    assert!(r.has_ungraded());
    let bom = "\u{FEFF}{\"student\": \"eve\", \"answers\": {\"2.10-eps-contract-all\": \"6\"}}";
    let r = grade_bytes(&course, "bom.json", bom.as_bytes());
    assert!(r.problems.is_empty(), "{:?}", r.problems);
    assert_eq!(r.score, 1.0);
}

#[test]
fn grade_options_that_would_disable_the_gate_or_clobber_the_class_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let class = dir.path().join("class");
    std::fs::create_dir(&class).unwrap();
    let ada = class.join("ada.json");
    std::fs::write(&ada, r#"{"student": "ada", "answers": {}}"#).unwrap();
    for bad in ["nan", "NaN", "inf", "-1", "101", "x"] {
        let out = lagrange().args(["grade"]).arg(&class).args(["--fail-under", bad]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "--fail-under {bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--fail-under"), "{bad}");
    }
    let out = lagrange().arg("grade").arg(&class).args(["--fail-under", "50"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "ada has 0% and the gate is 50%");
    let before = std::fs::read(&ada).unwrap();
    let alias = dir.path().join("alias");
    std::os::unix::fs::symlink(&class, &alias).unwrap();
    for target in [class.join("report.txt"), ada.clone(), class.join("./ada.json"), alias.join("new.csv")] {
        let out = lagrange().arg("grade").arg(&class).arg("--output").arg(&target).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{}", target.display());
        assert!(String::from_utf8_lossy(&out.stderr).contains("refusing to write"), "{}", target.display());
    }
    let out = lagrange().arg("grade").arg(&ada).arg("--output").arg(&ada).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&ada).unwrap(), before);
    assert!(!class.join("report.txt").exists());
    let beside = dir.path().join("report.txt");
    let out = lagrange().arg("grade").arg(&class).arg("--output").arg(&beside).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(beside.exists());
}

const HOSTILE_NAMES: &[&str] = &[
    "\u{1b}]0;PWNED\u{7}\u{1b}[2J",
    "eve\u{9b}31m",
    "=HYPERLINK(\"http://x\",\"y\")",
    "+1",
    "-2+3",
    "@SUM(A1)",
    "\ttab",
    "\rcr",
    "pipe | and \\| back",
    "bidi \u{202e}gnp.exe",
    "bad \u{FFFE} xml \u{FFFF}",
    "line\nbreak",
    "<b>html</b>",
];

/// A class whose names, keys and answers are all hostile.
fn hostile_report() -> lagrange::grade::ClassReport {
    let course = common::bundled();
    let students = HOSTILE_NAMES
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let json = serde_json::json!({
                "student": name,
                "answers": { "2.10-eps-contract-all": "6", (*name): name, "13.2-unstable-axis": name, "9.2-legendre-power": name }
            });
            grade_bytes(&course, &format!("{i}{name}.json"), json.to_string().as_bytes())
        })
        .collect();
    lagrange::grade::ClassReport { schema_version: lagrange::grade::REPORT_SCHEMA_VERSION, students }
}

#[test]
fn human_readable_reports_carry_no_control_characters() {
    let report = hostile_report();
    for format in [Format::Table, Format::Markdown, Format::Csv, Format::Junit] {
        let text = render(&report, format);
        let bad: Vec<char> =
            text.chars().filter(|&c| is_unsafe(c) && c != '\n' && !(format == Format::Csv && c == '\r')).collect();
        assert!(bad.is_empty(), "{format:?}: {bad:?}");
        assert!(text.contains("\\u{1b}]0;PWNED"), "{format:?} shows the escape visibly");
    }
    // The command-line verdict and a student's variant are cleaned too.
    let out = lagrange().args(["check", "13.2-unstable-axis", "\u{1b}]0;PWNED\u{7}\u{9b}2J"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap() + &String::from_utf8(out.stderr).unwrap();
    assert!(!text.chars().any(|c| is_unsafe(c) && c != '\n'), "{text:?}");
    let out = lagrange().args(["variant", "9.2-legendre-power", "--student", "\u{1b}[2Jeve\u{202e}"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.chars().any(|c| is_unsafe(c) && c != '\n') && text.contains("\\u{1b}[2Jeve"), "{text:?}");
}

#[test]
fn csv_parses_and_formulas_are_neutralized() {
    let text = render(&hostile_report(), Format::Csv);
    let mut rd = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let width = rd.headers().unwrap().len();
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), HOSTILE_NAMES.len());
    for row in &rows {
        assert_eq!(row.len(), width);
        for cell in row {
            assert!(!cell.starts_with(['=', '+', '-', '@', '\t', '\r']), "formula cell {cell:?}");
        }
    }
    let names: Vec<&str> = rows.iter().map(|r| &r[0]).collect();
    assert!(
        names.contains(&"'=HYPERLINK(\"http://x\",\"y\")") && names.contains(&"'+1") && names.contains(&"'@SUM(A1)")
    );
}

#[test]
fn junit_is_well_formed_xml() {
    use quick_xml::events::Event;
    let text = render(&hostile_report(), Format::Junit);
    let mut reader = quick_xml::Reader::from_str(&text);
    let (mut suites, mut cases) = (0, 0);
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => break,
            Ok(Event::Start(e) | Event::Empty(e)) => {
                for a in e.attributes() {
                    let a = a.expect("well-formed attribute");
                    a.normalized_value(quick_xml::XmlVersion::Implicit1_0).expect("escaped attribute value");
                }
                match e.name().into_inner() {
                    "testsuite" => suites += 1,
                    "testcase" => cases += 1,
                    _ => {}
                }
            }
            Ok(_) => {}
            Err(e) => panic!("not well-formed at {}: {e}", reader.buffer_position()),
        }
    }
    assert_eq!(suites, HOSTILE_NAMES.len());
    assert!(cases > suites);
    // XML 1.0's Char production, which a lenient parser may not enforce.
    let xml_char =
        |c: char| matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..);
    assert!(text.chars().all(xml_char), "{:?}", text.chars().find(|&c| !xml_char(c)));
}

#[test]
fn markdown_tables_keep_their_shape() {
    use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};
    let report = hostile_report();
    let text = render(&report, Format::Markdown);
    let (mut rows, mut cells, mut html) = (Vec::new(), 0, 0);
    for ev in Parser::new_ext(&text, Options::ENABLE_TABLES) {
        match ev {
            Event::Start(Tag::TableRow | Tag::TableHead) => cells = 0,
            Event::Start(Tag::TableCell) => cells += 1,
            Event::End(TagEnd::TableRow | TagEnd::TableHead) => rows.push(cells),
            Event::Html(_) | Event::InlineHtml(_) => html += 1,
            _ => {}
        }
    }
    assert_eq!(html, 0, "no HTML gets through");
    // The students table (1 head + one row each) has 5 columns; every row has exactly that.
    let students: Vec<usize> = rows.iter().copied().take(1 + report.students.len()).collect();
    assert!(students.iter().all(|&c| c == 5), "{students:?}\n{text}");
    assert!(text.contains("pipe \\| and \\\\\\| back"), "{text}");
}

/// The bundled chapter files, with `edit` applied to the exercise `id`.
fn edited(id: &str, edit: impl Fn(&mut serde_json::Value)) -> Vec<(String, String)> {
    lagrange::course::BUNDLED
        .iter()
        .map(|(name, text)| {
            let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
            for e in v.get_mut("exercises").and_then(|e| e.as_array_mut()).into_iter().flatten() {
                if e["id"] == id {
                    edit(e);
                }
            }
            (name.to_string(), serde_json::to_string_pretty(&v).unwrap())
        })
        .collect()
}

fn problems_of(sources: &[(String, String)], id: &str) -> Vec<String> {
    let l = load_sources(sources);
    assert!(l.course.exercises().count() >= 16, "the rest of the course still loads");
    l.problems.iter().filter(|p| p.exercise.as_deref() == Some(id)).map(|p| p.message.clone()).collect()
}

#[test]
fn exercise_file_mistakes_are_reported_against_their_exercise() {
    // A range of width 2e308 hung validate and every command loading the folder.
    let p = problems_of(
        &edited("13.2-stable-wobble", |e| e["variables"][3]["range"] = serde_json::json!([-1e308, 1e308])),
        "13.2-stable-wobble",
    );
    assert!(p.iter().any(|m| m.contains("bad range") && m.contains("finite width")), "{p:?}");
    // A type error rejects that exercise (with its id and the line), not the chapter.
    let src = edited("13.2-growth-rate", |e| e["points"] = serde_json::json!("1"));
    let l = load_sources(&src);
    assert!(l.course.find("13.2-stable-wobble").is_some() && l.course.find("13.2-growth-rate").is_none());
    let p = problems_of(&src, "13.2-growth-rate");
    assert!(p.iter().any(|m| m.contains("invalid type: string \"1\", expected f64 (line ")), "{p:?}");
    // Unknown keys inside a formula answer are rejected like everywhere else.
    let p = problems_of(
        &edited("9.2-legendre-power", |e| {
            e["answer"] = serde_json::json!({"kind": "formula", "tolerance": {"rel": 0.5}});
        }),
        "9.2-legendre-power",
    );
    assert!(p.iter().any(|m| m.contains("unknown field `tolerance`")), "{p:?}");
    // values outside the range.
    let p = problems_of(
        &edited("8.4-double-pendulum-unequal", |e| e["params"][3]["values"] = serde_json::json!([100, -7])),
        "8.4-double-pendulum-unequal",
    );
    assert!(p.iter().any(|m| m.contains("value 100 in values is outside its range")), "{p:?}");
    // Spellings that shadow constants and functions.
    for alias in ["e", "pi", "sin", ""] {
        let p = problems_of(
            &edited("9.2-legendre-exp", |e| e["variables"][0]["aliases"] = serde_json::json!([alias])),
            "9.2-legendre-exp",
        );
        assert!(p.iter().any(|m| m.contains(&format!("the spelling '{alias}'"))), "{alias}: {p:?}");
    }
    // Points that overflow a total.
    let p = problems_of(&edited("9.2-legendre-exp", |e| e["points"] = serde_json::json!(1e308)), "9.2-legendre-exp");
    assert!(p.iter().any(|m| m.contains("points must be a number from 0 to 1000")), "{p:?}");
    // A placeholder repeated 100,000 times is one problem with a count.
    let p = problems_of(
        &edited("9.2-legendre-exp", |e| e["prompt"] = serde_json::json!("{zz}".repeat(100_000))),
        "9.2-legendre-exp",
    );
    assert_eq!(p.len(), 1, "{}", p.len());
    assert!(p[0].ends_with("(100000 times)"), "{}", p[0]);
    // Validation names the exercise's own variable, l, beside the system's l1 (this is a
    // semantic check: it needs the reference at the samples).
    let l = load_sources(&edited("8.4-double-pendulum-unequal", |e| {
        e["params"][2]["range"] = serde_json::json!([-2, -1]);
        e["params"][2]["default"] = serde_json::json!(-1.5);
    }));
    let p = lagrange::course::load::check_semantics(l.course.find("8.4-double-pendulum-unequal").unwrap(), "1");
    assert!(p.iter().any(|m| m.contains("l1 = l = -1.5 must be positive")), "{p:?}");
    // Control characters in texts students see.
    let p =
        problems_of(&edited("9.2-legendre-exp", |e| e["title"] = serde_json::json!("x\u{1b}[2J")), "9.2-legendre-exp");
    assert!(p.iter().any(|m| m.contains("U+001B")), "{p:?}");
}

#[test]
fn a_progress_file_that_cannot_be_read_is_never_written() {
    let dir = tempfile::tempdir().unwrap();
    // Too large to read: stands for any read error (as root, permissions cannot be tested).
    let big = dir.path().join("big.json");
    let huge = vec![b' '; (lagrange::progress::MAX_BYTES + 1) as usize];
    std::fs::write(&big, &huge).unwrap();
    // A folder where the file should be, and a named pipe (used to hang `list`).
    let folder = dir.path().join("folder.json");
    std::fs::create_dir(&folder).unwrap();
    let fifo = dir.path().join("fifo.json");
    mkfifo(&fifo);
    for path in [&big, &folder, &fifo] {
        let (mut app, save_to) = lagrange::tui::build_app_for(lagrange::course::bundled(), Some(path), None);
        assert!(save_to.is_none(), "{}", path.display());
        assert!(app.status.as_deref().unwrap_or("").contains("will not be saved over it"), "{:?}", app.status);
        app.viewport = (80, 24);
        common::open(&mut app, "2.10-eps-contract-all");
        for c in "7".chars() {
            lagrange::tui::carry_out(&mut app, lagrange::tui::app::Action::Insert(c), save_to.as_deref());
        }
        lagrange::tui::carry_out(&mut app, lagrange::tui::app::Action::Submit, save_to.as_deref());
        lagrange::tui::carry_out(&mut app, lagrange::tui::app::Action::Quit, save_to.as_deref());
    }
    assert_eq!(std::fs::read(&big).unwrap().len(), huge.len());
    assert!(folder.is_dir());
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // `list` reads progress too: it must not hang on the pipe.
    let out = lagrange().arg("list").env("LAGRANGE_PROGRESS", &fifo).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    // Even a direct save refuses what is not a regular file.
    assert!(lagrange::progress::save(&fifo, &Default::default()).is_err());
}

#[test]
fn a_symlinked_progress_path_is_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("data").join("real.json");
    std::fs::create_dir(dir.path().join("data")).unwrap();
    let link = dir.path().join("progress.json");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let (mut app, save_to) = lagrange::tui::build_app_for(lagrange::course::bundled(), Some(&link), None);
    app.viewport = (80, 24);
    common::open(&mut app, "2.10-eps-contract-all");
    lagrange::tui::carry_out(&mut app, lagrange::tui::app::Action::Insert('6'), save_to.as_deref());
    lagrange::tui::carry_out(&mut app, lagrange::tui::app::Action::Submit, save_to.as_deref());
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link stays a link");
    let saved = lagrange::progress::load(&real);
    assert_eq!(saved.progress.status("2.10-eps-contract-all"), lagrange::progress::Status::Solved);
    // No temp files left beside either.
    for d in [dir.path(), &dir.path().join("data")] {
        let stray: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
            .collect();
        assert!(stray.is_empty(), "{stray:?}");
    }
}

#[test]
fn temp_files_of_an_interrupted_save_are_removed_at_start() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("progress.json");
    lagrange::progress::save(&path, &Default::default()).unwrap();
    let hour_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
    let stale: Vec<_> =
        (0..185).map(|i| dir.path().join(format!(".lagrange-progress-progress.json.a{i}.tmp"))).collect();
    for s in &stale {
        let f = std::fs::File::create(s).unwrap();
        f.set_modified(hour_ago).unwrap();
    }
    let fresh = dir.path().join(".lagrange-progress-progress.json.now.tmp");
    std::fs::write(&fresh, b"a save in another window, right now").unwrap();
    let other = dir.path().join("notes.tmp");
    std::fs::write(&other, b"not ours").unwrap();
    let l = lagrange::progress::load(&path);
    assert!(l.warning.is_none());
    assert!(stale.iter().all(|s| !s.exists()), "stale temp files removed");
    assert!(fresh.exists() && other.exists(), "a recent save and other files are left alone");
}

#[test]
fn a_long_paste_is_one_insertion() {
    use lagrange::tui::app::{Action, Context};
    let mut app = common::app(80, 24);
    common::open(&mut app, "9.2-legendre-power");
    assert_eq!(app.context(), Context::Answer);
    let text = "abs(p)^(3/2) ".repeat(300); // 3,900 characters
    let action = lagrange::tui::keymap::action_for_paste(app.context(), &text).unwrap();
    assert!(app.update(action).is_empty(), "typing saves nothing");
    assert_eq!(app.study.as_ref().unwrap().input.text(), text);
    let longer = "p ".repeat(3000);
    assert!(app.update(Action::ClearInput).is_empty());
    assert!(app.update(Action::Paste(longer)).is_empty());
    assert_eq!(app.study.as_ref().unwrap().input.text().len(), 4096);
    assert!(app.status.as_deref().unwrap().contains("cut to fit the 4096-byte limit"), "{:?}", app.status);
    // Outside the answer field a paste is not read as commands.
    assert!(app.update(Action::FocusText).is_empty());
    assert_eq!(lagrange::tui::keymap::action_for_paste(app.context(), "qqq"), None);
}

mod submissions {
    use super::*;
    use proptest::prelude::*;

    /// Keys and values a hostile submission is made of.
    fn key() -> impl Strategy<Value = String> {
        prop_oneof![
            Just("student".to_string()),
            Just("answers".to_string()),
            Just("course_version".to_string()),
            Just("2.10-eps-delta".to_string()),
            Just("9.2-legendre-power".to_string()),
            Just("8.4-double-pendulum-modes".to_string()),
            "[a-z0-9.\\-]{0,30}",
            (1usize..2000).prop_map(|n| "9".repeat(n)),
            any::<String>(),
        ]
    }

    fn value() -> impl Strategy<Value = serde_json::Value> {
        let text = prop_oneof![
            Just("((((((((((((((((δ_11)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4)^4".to_string()),
            Just("(1.7e308, 0)".to_string()),
            Just("\u{1b}]0;PWNED\u{7}\u{1b}[2J\u{9b}".to_string()),
            Just("=cmd|' /C calc'!A0".to_string()),
            Just("abs(p)^(3/2)".to_string()),
            any::<String>(),
        ];
        let leaf = prop_oneof![
            text.prop_map(serde_json::Value::String),
            any::<f64>().prop_map(|x| serde_json::json!(x)),
            Just(serde_json::Value::Null),
        ];
        leaf.prop_recursive(3, 24, 6, |inner| {
            prop::collection::vec((key(), inner), 0..6)
                .prop_map(|kv| serde_json::Value::Object(kv.into_iter().collect()))
        })
    }

    /// Fields written by hand, so keys can repeat.
    fn fields(kv: &[(String, serde_json::Value)]) -> String {
        kv.iter().map(|(k, v)| format!("{}: {v}", serde_json::to_string(k).unwrap())).collect::<Vec<_>>().join(", ")
    }

    /// Half the time a student with answers (so the hostile answers are graded), then
    /// random fields; always behind a byte-order mark.
    fn submission() -> impl Strategy<Value = String> {
        let kv = || prop::collection::vec((key(), value()), 0..8);
        (any::<bool>(), any::<String>(), kv(), kv()).prop_map(|(graded, name, answers, extra)| {
            let extra = fields(&extra);
            if graded {
                let name = serde_json::to_string(&name).unwrap();
                let sep = if extra.is_empty() { "" } else { ", " };
                format!("\u{FEFF}{{\"student\": {name}, \"answers\": {{{}}}{sep}{extra}}}", fields(&answers))
            } else {
                format!("\u{FEFF}{{{extra}}}")
            }
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        /// Any submission is graded or reported; every report format stays well-formed and
        /// free of control characters.
        #[test]
        fn hostile_submissions_give_clean_reports(s in submission()) {
            thread_local!(static COURSE: lagrange::course::Course = common::bundled());
            let r = COURSE.with(|c| grade_bytes(c, "s.json", s.as_bytes()));
            let exercises = COURSE.with(|c| c.exercises().count());
            prop_assert!(r.entries.len() <= exercises + 8);
            prop_assert!(r.entries.iter().all(|e| e.id.chars().count() <= 201 && e.answer.as_ref().is_none_or(|a| a.chars().count() <= 201)));
            let report = lagrange::grade::ClassReport { schema_version: lagrange::grade::REPORT_SCHEMA_VERSION, students: vec![r] };
            for format in [Format::Table, Format::Markdown, Format::Csv, Format::Junit] {
                let text = render(&report, format);
                prop_assert!(!text.chars().any(|c| is_unsafe(c) && c != '\n' && c != '\r'), "{:?}", format);
            }
            let csv_text = render(&report, Format::Csv);
            let mut rd = csv::Reader::from_reader(csv_text.as_bytes());
            prop_assert!(rd.records().all(|r| r.is_ok()));
            let json = render(&report, Format::Json);
            prop_assert!(serde_json::from_str::<serde_json::Value>(&json).is_ok());
        }
    }
}
