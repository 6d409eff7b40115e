//! Graded coursework through the binary: assignments, identities, what students are shown,
//! duplicates and versions, the Gradescope autograder round trip, handouts, submissions from
//! progress, copy detection, class statistics, Canvas gradebooks and private exercises.

mod common;
use common::snapshot_settings;
use lagrange::answer::{Disclosure, Outcome};
use lagrange::course::variant::params_for;
use lagrange::course::{Course, Exercise};
use lagrange::numbers::short;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

const HW1: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples/hw1.json");

struct Run {
    code: i32,
    out: String,
    err: String,
}

fn lagrange(dir: &Path, args: &[&str]) -> Run {
    let o = Command::new(env!("CARGO_BIN_EXE_lagrange"))
        .current_dir(dir)
        .env_remove("LAGRANGE_EXERCISES")
        .env("LAGRANGE_PROGRESS", dir.join("progress.json"))
        .args(args)
        .output()
        .expect("run lagrange");
    Run {
        code: o.status.code().unwrap_or(-1),
        out: String::from_utf8_lossy(&o.stdout).into_owned(),
        err: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// The core's reference for a student's variant of a value exercise.
fn reference(ex: &Exercise, version: &str, student: &str) -> Vec<f64> {
    let p = params_for(ex, version, student);
    let s = lagrange::course::sampling::samples(ex, &p).unwrap();
    s.references[0].numbers().to_vec()
}

/// A value as an answer with every digit.
fn exact(values: &[f64]) -> String {
    values.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(", ")
}

fn write(dir: &Path, name: &str, doc: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, doc.to_string()).unwrap();
    p
}

/// Right answers to hw1 for a student: numbers from the core, formulas by hand.
fn right_answers(course: &Course, student: &str) -> Value {
    let v = &course.version;
    let ratio = reference(course.find("1.3-pendulum-period-ratio").unwrap(), v, student);
    let freqs = reference(course.find("8.4-double-pendulum-unequal").unwrap(), v, student);
    let beta = params_for(course.find("9.2-legendre-power").unwrap(), v, student)[0];
    let alpha = beta / (beta - 1.0);
    json!({
        "1.3-pendulum-period-ratio": format!("{:.4}", ratio[0]),
        "2.10-eps-delta": "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)",
        "8.2-bead-on-hoop": "Omega^2 - g^2/(R^2 Omega^2)",
        "8.4-double-pendulum-unequal": exact(&freqs),
        "9.2-legendre-power": format!("abs(p)^({alpha}) / {alpha}"),
    })
}

#[test]
fn an_assignment_scores_its_own_exercises_out_of_its_points() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let mut ada = right_answers(&course, "ada@uni.edu");
    // One answer outside the assignment: reported, not scored.
    ada["2.10-eps-contract-all"] = json!("6");
    write(dir.path(), "ada.json", &json!({"student": "ada@uni.edu", "answers": ada}));
    // Two of five answered.
    let bob = json!({"2.10-eps-delta": "delta(j,l) delta(k,m)", "9.2-legendre-power": "abs(p)^2"});
    write(dir.path(), "bob.json", &json!({"student": "bob@uni.edu", "answers": bob}));
    let r = lagrange(dir.path(), &["grade", ".", "--assignment", HW1, "--format", "json"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let v: Value = serde_json::from_str(&r.out).unwrap();
    assert_eq!(v["assignment"], "hw1");
    let ada = &v["students"][0];
    assert_eq!((ada["score"].as_f64(), ada["max_score"].as_f64()), (Some(9.0), Some(9.0)), "{ada:#}");
    let statuses: Vec<&str> =
        ada["entries"].as_array().unwrap().iter().map(|e| e["status"].as_str().unwrap()).collect();
    assert_eq!(statuses, ["correct", "correct", "correct", "correct", "correct", "not_assigned"]);
    let extra = &ada["entries"][5];
    assert_eq!((extra["id"].as_str(), extra["max_score"].as_f64()), (Some("2.10-eps-contract-all"), Some(0.0)));
    let bob = &v["students"][1];
    assert_eq!(bob["max_score"], 9.0);
    let ids: Vec<&str> = bob["entries"].as_array().unwrap().iter().map(|e| e["id"].as_str().unwrap()).collect();
    assert_eq!(
        ids,
        [
            "1.3-pendulum-period-ratio",
            "2.10-eps-delta",
            "8.2-bead-on-hoop",
            "8.4-double-pendulum-unequal",
            "9.2-legendre-power"
        ]
    );
    assert_eq!(bob["entries"][0]["status"], "unanswered");
    assert_eq!(bob["entries"][0]["max_score"], 3.0, "the assignment's points");
    assert_eq!(bob["entries"][1]["max_score"], 1.0, "the exercise's own points by default");
    // Without the assignment: what was answered, out of the whole course.
    let whole = lagrange(dir.path(), &["grade", "bob.json", "--format", "json"]);
    let w: Value = serde_json::from_str(&whole.out).unwrap();
    let total: f64 = course.exercises().map(Exercise::points).sum();
    assert_eq!(w["students"][0]["max_score"], total);
    assert_eq!(w["students"][0]["entries"].as_array().unwrap().len(), 2, "unanswered exercises cost nothing");
}

#[test]
fn identities_are_normalized_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let seed = |student: &str| {
        let r = lagrange(dir.path(), &["variant", "9.2-legendre-power", "--student", student, "--json"]);
        assert_eq!(r.code, 0, "{}", r.err);
        serde_json::from_str::<Value>(&r.out).unwrap()["seed"].clone()
    };
    assert_eq!(seed(" Ada@Uni.edu"), seed("ada@uni.edu"));
    assert_eq!(seed("ADA@UNI.EDU  "), seed("ada@uni.edu"));
    assert_ne!(seed("ada@uni.edu"), seed("bob@uni.edu"));
    // check and key take the same normalized student.
    let course = common::bundled();
    let ex = course.find("1.3-pendulum-period-ratio").unwrap();
    let right = format!("{:.4}", reference(ex, &course.version, "ada@uni.edu")[0]);
    let r = lagrange(dir.path(), &["check", ex.id(), &right, "--student", " Ada@UNI.edu "]);
    assert_eq!(r.code, 0, "{}{}", r.out, r.err);
}

#[test]
fn two_files_of_one_student_are_a_problem_or_one_is_chosen() {
    let dir = tempfile::tempdir().unwrap();
    let one =
        json!({"student": "ada@uni.edu", "submitted_at": "2027-01-30T10:00:00Z", "answers": {"2.10-eps-delta": "0"}});
    let two = json!({"student": " Ada@Uni.edu", "submitted_at": "2027-01-31T10:00:00Z", "answers": {"2.10-eps-delta": "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)"}});
    write(dir.path(), "a-early.json", &one);
    write(dir.path(), "b-late.json", &two);
    let r = lagrange(dir.path(), &["grade", ".", "--assignment", HW1]);
    assert_eq!(r.code, 1, "{}", r.out);
    assert!(
        r.out.contains("also submitted ./b-late.json") && r.out.contains("also submitted ./a-early.json"),
        "{}",
        r.out
    );
    let score = |how: &str| {
        let r = lagrange(dir.path(), &["grade", ".", "--assignment", HW1, "--format", "csv", "--duplicates", how]);
        assert_eq!(r.code, 0, "{}", r.err);
        let rows: Vec<&str> = r.out.lines().skip(1).collect();
        assert_eq!(rows.len(), 1, "one gradebook row for one student: {}", r.out);
        rows[0].split(',').nth(2).unwrap().to_string()
    };
    assert_eq!(score("latest"), "1");
    assert_eq!(score("first"), "0");
}

#[test]
fn a_submission_for_another_course_version_is_not_graded() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "old.json",
        &json!({"student": "ada@uni.edu", "course_version": "1", "answers": {"2.10-eps-delta": "0"}}),
    );
    let r = lagrange(dir.path(), &["grade", "old.json", "--format", "json"]);
    assert_eq!(r.code, 1);
    let v: Value = serde_json::from_str(&r.out).unwrap();
    assert!(v["students"][0]["problems"][0].as_str().unwrap().contains("course version \"1\""));
    assert_eq!(v["students"][0]["entries"], json!([]));
    // An assignment for another version is refused up front.
    let a: Value = serde_json::from_str(&std::fs::read_to_string(HW1).unwrap()).unwrap();
    let mut old = a.clone();
    old["course_version"] = json!("1");
    let path = write(dir.path(), "hw-old.json", &old);
    let r = lagrange(dir.path(), &["grade", "old.json", "--assignment", path.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.err.contains("course_version"), "{}", r.err);
}

/// Every value exercise of the course, answered wrong in the ways slips go (twice, minus,
/// one over, one more): study mode names no reference value and no slip it follows from.
#[test]
fn study_mode_never_gives_a_value_answer_away() {
    let course = common::bundled();
    let mut checked = 0;
    for ex in course.exercises().filter(|e| e.value_answer()) {
        let params = ex.default_params();
        let Ok(s) = lagrange::course::sampling::samples(ex, &params) else { continue };
        let want = s.references[0].numbers().to_vec();
        if want.is_empty() || s.points.len() != 1 {
            continue; // choices; value kinds with variables are judged like formulas below
        }
        let wrongs = [
            exact(&want.iter().map(|x| 2.0 * x).collect::<Vec<_>>()),
            exact(&want.iter().map(|x| -x).collect::<Vec<_>>()),
            exact(&want.iter().map(|x| x + 1.0).collect::<Vec<_>>()),
            exact(&want.iter().map(|x| 1.0 / x).collect::<Vec<_>>()),
        ];
        for wrong in &wrongs {
            let full = lagrange::course::check(ex, &params, wrong);
            if full.verdict != Outcome::Incorrect {
                continue;
            }
            let shown = lagrange::course::check_with(ex, &params, wrong, Disclosure::Diagnosis);
            // A reference value may appear only as part of what the student typed.
            let typed = shown.parsed.clone().unwrap_or_default();
            for w in want.iter().filter(|w| w.abs() > 1e-9 && (w.abs() - 1.0).abs() > 1e-9 && w.fract() != 0.0) {
                let s = short(*w);
                let s = s.trim_start_matches('-');
                assert!(
                    !shown.feedback.contains(s) || typed.contains(s),
                    "{}: '{wrong}' shows {s}: {}",
                    ex.id(),
                    shown.feedback
                );
            }
            for slip in [
                "times the correct one",
                "sign is wrong",
                "the reciprocal of",
                "square root of the correct",
                "square of the correct",
                "swapped",
                "transpose",
                "relative sign",
                "sign relative",
            ] {
                assert!(!shown.feedback.contains(slip), "{}: '{wrong}' names a slip: {}", ex.id(), shown.feedback);
            }
            assert!(shown.samples.iter().all(|p| p.expected.is_empty()), "{}: sample values shown", ex.id());
            checked += 1;
        }
    }
    assert!(checked > 100, "only {checked} wrong answers checked");
}

#[test]
fn check_keeps_values_back_unless_revealed_and_follows_an_assignments_reveal() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let id = "1.3-pendulum-period-ratio";
    let ex = course.find(id).unwrap();
    let want = short(lagrange::course::sampling::samples(ex, &ex.default_params()).unwrap().references[0].numbers()[0]);
    // 1.200: four figures, as the exercise asks, and a wrong value.
    let study = lagrange(dir.path(), &["check", id, "1.200"]);
    assert_eq!(study.code, 1);
    assert!(!study.out.contains(&want), "study mode shows the value {want}: {}", study.out);
    let json = lagrange(dir.path(), &["check", id, "1.200", "--json"]);
    assert!(!json.out.contains(&want[..4]) && !json.out.contains("expected"), "{}", json.out);
    let revealed = lagrange(dir.path(), &["check", id, "1.200", "--reveal"]);
    assert!(revealed.out.contains(&format!("the correct one {want}")), "{}", revealed.out);
    // The assignment's reveal decides, for this student's variant.
    let a: Value = serde_json::from_str(&std::fs::read_to_string(HW1).unwrap()).unwrap();
    for (reveal, shows_slip, shows_value) in
        [("verdict", false, false), ("feedback", true, false), ("values", true, true)]
    {
        let mut doc = a.clone();
        doc["reveal"] = json!(reveal);
        let path = write(dir.path(), &format!("hw-{reveal}.json"), &doc);
        let wrong = "2 delta(j,l) delta(k,m) - 2 delta(j,m) delta(k,l)";
        let r = lagrange(dir.path(), &["check", "2.10-eps-delta", wrong, "--assignment", path.to_str().unwrap()]);
        assert_eq!(r.code, 1);
        assert_eq!(r.out.contains("2 times"), shows_slip, "{reveal}: {}", r.out);
        let r = lagrange(
            dir.path(),
            &["check", id, "1.200", "--assignment", path.to_str().unwrap(), "--student", "ada@uni.edu"],
        );
        let adas = short(reference(course.find(id).unwrap(), &course.version, "ada@uni.edu")[0]);
        assert_eq!(r.out.contains(&adas), shows_value, "{reveal}: {}", r.out);
        // Too few figures is a format error, shown at every level and not counted.
        let r = lagrange(
            dir.path(),
            &["check", id, "1.2", "--assignment", path.to_str().unwrap(), "--student", "ada@uni.edu"],
        );
        assert_eq!(r.code, 2, "{reveal}: {}", r.out);
        assert!(r.out.contains("Give 4 significant figures"), "format errors at every level: {}", r.out);
    }
    let r = lagrange(dir.path(), &["check", "2.10-eps-contract-all", "6", "--assignment", HW1]);
    assert_eq!(r.code, 2);
    assert!(r.err.contains("not part of the assignment hw1"), "{}", r.err);
}

#[test]
fn grade_reports_and_gradescope_follow_the_reveal() {
    let dir = tempfile::tempdir().unwrap();
    let sub = json!({"student": "ada@uni.edu", "answers": {"2.10-eps-delta": "2 delta(j,l) delta(k,m) - 2 delta(j,m) delta(k,l)", "1.3-pendulum-period-ratio": "1.200"}});
    write(dir.path(), "ada.json", &sub);
    let course = common::bundled();
    let adas = short(reference(course.find("1.3-pendulum-period-ratio").unwrap(), &course.version, "ada@uni.edu")[0]);
    for (reveal, slip, value) in [("verdict", false, false), ("feedback", true, false), ("values", true, true)] {
        let r = lagrange(
            dir.path(),
            &["grade", "ada.json", "--assignment", HW1, "--format", "gradescope", "--reveal", reveal],
        );
        assert_eq!(r.code, 0, "{}", r.err);
        assert_eq!(r.out.contains("2 times"), slip, "{reveal}: {}", r.out);
        assert_eq!(r.out.contains(&adas), value, "{reveal}: {}", r.out);
    }
}

#[test]
fn copies_of_another_students_numbers_are_flagged() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let ada = right_answers(&course, "ada@uni.edu");
    write(dir.path(), "ada.json", &json!({"student": "ada@uni.edu", "answers": ada}));
    // bob hands in ada's numbers (her variant, not his).
    let copied = json!({
        "1.3-pendulum-period-ratio": ada["1.3-pendulum-period-ratio"],
        "8.4-double-pendulum-unequal": ada["8.4-double-pendulum-unequal"],
    });
    write(dir.path(), "bob.json", &json!({"student": "bob@uni.edu", "answers": copied}));
    write(
        dir.path(),
        "carol.json",
        &json!({"student": "carol@uni.edu", "answers": {"1.3-pendulum-period-ratio": "1.1"}}),
    );
    let r = lagrange(dir.path(), &["grade", ".", "--assignment", HW1, "--format", "json"]);
    let v: Value = serde_json::from_str(&r.out).unwrap();
    let bob = &v["students"][1];
    for e in bob["entries"].as_array().unwrap().iter().filter(|e| e["status"] == "incorrect") {
        assert_eq!(e["matches_variant_of"], json!(["ada@uni.edu"]), "{e:#}");
    }
    assert_eq!(bob["entries"].as_array().unwrap().iter().filter(|e| e.get("matches_variant_of").is_some()).count(), 2);
    assert!(
        v["students"][2]["entries"][0].get("matches_variant_of").is_none(),
        "an honest wrong answer is not flagged"
    );
    let md = lagrange(dir.path(), &["grade", ".", "--assignment", HW1, "--format", "markdown"]);
    assert!(md.out.contains("## Answers that match another student's variant"), "{}", md.out);
    let gs = lagrange(dir.path(), &["grade", "bob.json", "--assignment", HW1, "--format", "gradescope"]);
    assert!(!gs.out.contains("ada@uni.edu"), "students never see copy flags: {}", gs.out);
}

#[test]
fn class_statistics_group_wrong_answers_by_their_reading() {
    let dir = tempfile::tempdir().unwrap();
    for (name, answer) in [("a", "abs(p)^2"), ("b", "abs(p) ^ 2"), ("c", "abs(p)*abs(p)"), ("d", "p^2 +")] {
        write(
            dir.path(),
            &format!("{name}.json"),
            &json!({"student": format!("{name}@uni.edu"), "answers": {"9.2-legendre-power": answer}}),
        );
    }
    let r = lagrange(dir.path(), &["stats", ".", "--assignment", HW1, "--json"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let v: Value = serde_json::from_str(&r.out).unwrap();
    let ex = v["exercises"].as_array().unwrap().iter().find(|e| e["id"] == "9.2-legendre-power").unwrap().clone();
    assert_eq!((ex["submitted"].as_u64(), ex["correct"].as_u64(), ex["invalid"].as_u64()), (Some(4), Some(0), Some(1)));
    let common = ex["common_wrong"].as_array().unwrap();
    assert_eq!(common[0]["answer"], "abs(p)^2");
    assert_eq!(common[0]["count"], 2, "two spellings, one reading: {common:#?}");
    assert!(common[0]["feedback"].as_str().unwrap().contains("differs"));
    assert_eq!(ex["mean_score"], 0.0);
    let other = v["exercises"].as_array().unwrap().iter().find(|e| e["id"] == "2.10-eps-delta").unwrap().clone();
    assert_eq!(other["unanswered"], 4);
    let text = lagrange(dir.path(), &["stats", ".", "--assignment", HW1]);
    assert!(text.out.contains("score distribution") && text.out.contains("[  0,  10) ####"), "{}", text.out);
}

#[test]
fn a_canvas_export_comes_back_with_the_assignment_filled_in() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    write(dir.path(), "ada.json", &json!({"student": "ada@uni.edu", "answers": right_answers(&course, "ada@uni.edu")}));
    write(
        dir.path(),
        "bob.json",
        &json!({"student": "bob@uni.edu", "answers": {"2.10-eps-delta": "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)"}}),
    );
    write(dir.path(), "zed.json", &json!({"student": "zed@uni.edu", "answers": {}}));
    let export = "\u{feff}Student,ID,SIS User ID,SIS Login ID,Section,Homework 0 (101),Current Score\n    Points Possible,,,,,10,(read only)\n\"Lovelace, Ada\",1,S1,ADA@uni.edu,A,9,90\n\"Builder, Bob\",2,S2,bob@uni.edu,A,,\n\"Noether, Emmy\",3,S3,emmy@uni.edu,B,7,70\n";
    std::fs::create_dir(dir.path().join("lms")).unwrap();
    std::fs::write(dir.path().join("lms/export.csv"), export).unwrap();
    let r =
        lagrange(dir.path(), &["grade", ".", "--assignment", HW1, "--format", "canvas", "--roster", "lms/export.csv"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let mut rd = csv::Reader::from_reader(r.out.as_bytes());
    assert_eq!(
        rd.headers().unwrap().iter().collect::<Vec<_>>(),
        ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "Homework 1"]
    );
    let rows: Vec<Vec<String>> = rd.records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect();
    assert_eq!(rows[0][0].trim(), "Points Possible");
    assert_eq!(rows[0][5], "9");
    assert_eq!((rows[1][0].as_str(), rows[1][5].as_str()), ("Lovelace, Ada", "9"), "matched ignoring case");
    assert_eq!(rows[2][5], "1");
    assert_eq!(rows[3][5], "", "no submission: an empty cell");
    assert!(r.err.contains("zed@uni.edu") && r.err.contains("no row of the roster"), "{}", r.err);
    let no_roster = lagrange(dir.path(), &["grade", ".", "--assignment", HW1, "--format", "canvas"]);
    assert_eq!(no_roster.code, 2);
    // Identified by sid: matched against the SIS User ID.
    let mut a: Value = serde_json::from_str(&std::fs::read_to_string(HW1).unwrap()).unwrap();
    a["identity"] = json!("sid");
    let sid = write(dir.path(), "lms/hw-sid.json", &a);
    std::fs::create_dir(dir.path().join("sids")).unwrap();
    write(&dir.path().join("sids"), "s2.json", &json!({"student": "s2", "answers": {"2.10-eps-delta": "0"}}));
    let r = lagrange(
        dir.path(),
        &["grade", "sids", "--assignment", sid.to_str().unwrap(), "--format", "canvas", "--roster", "lms/export.csv"],
    );
    assert!(r.out.contains("\"Builder, Bob\",2,S2,bob@uni.edu,A,0"), "{}", r.out);
}

#[test]
fn handouts_give_each_student_their_own_numbers_and_nothing_more() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let r = lagrange(dir.path(), &["handout", HW1, "--student", "ada@uni.edu"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let theta = params_for(course.find("1.3-pendulum-period-ratio").unwrap(), &course.version, "ada@uni.edu")[0];
    assert!(r.out.contains(&format!("θ0 = {}", lagrange::numbers::format_number(theta))), "{}", r.out);
    assert!(r.out.contains("Homework 1 (hw1) · 9 points · due 2027-02-01T23:59:00Z"), "{}", r.out);
    assert!(r.out.contains("1.3-pendulum-period-ratio · Large swings take longer · 3 points"));
    for ex in ["1.3-pendulum-period-ratio", "8.2-bead-on-hoop"].map(|id| course.find(id).unwrap()) {
        let solution = ex.spec.solution.lines().next().unwrap();
        assert!(!r.out.contains(&solution[..solution.len().min(40)]), "no solutions in a handout");
        assert!(!r.out.contains(&ex.spec.hints[0][..ex.spec.hints[0].len().min(40)]), "no hints in a handout");
    }
    let md = lagrange(dir.path(), &["handout", HW1, "--student", "ada@uni.edu", "--format", "markdown"]);
    assert!(md.out.starts_with("# Homework 1\n") && md.out.contains("## 3. "), "{}", md.out);
    std::fs::write(dir.path().join("roster.csv"), "email,name\nada@uni.edu,Ada\nbob@uni.edu,Bob\n../evil@x,Eve\n")
        .unwrap();
    let r = lagrange(dir.path(), &["handout", HW1, "--roster", "roster.csv", "--out", "handouts"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let mut names: Vec<String> = std::fs::read_dir(dir.path().join("handouts"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["_evil@x.txt", "ada@uni.edu.txt", "bob@uni.edu.txt"], "no name leaves the folder");
    let bob = std::fs::read_to_string(dir.path().join("handouts/bob@uni.edu.txt")).unwrap();
    let bob_theta = params_for(course.find("1.3-pendulum-period-ratio").unwrap(), &course.version, "bob@uni.edu")[0];
    assert!(bob.contains(&format!("θ0 = {}", lagrange::numbers::format_number(bob_theta))));
    assert_eq!(lagrange(dir.path(), &["handout", HW1, "--student", "ada"]).code, 2, "not an email");
}

#[test]
fn a_submission_from_progress_is_schema_valid_and_grades_as_studied() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let right = right_answers(&course, "ada@uni.edu");
    let mut progress = lagrange::progress::Progress { student: Some("Ada@Uni.edu".into()), ..Default::default() };
    progress.record("1.3-pendulum-period-ratio", "1.1", false);
    progress.record("1.3-pendulum-period-ratio", right["1.3-pendulum-period-ratio"].as_str().unwrap(), true);
    progress.record("8.2-bead-on-hoop", "Omega^2", false);
    progress.record("2.10-eps-contract-all", "6", true);
    lagrange::progress::save(&dir.path().join("progress.json"), &progress).unwrap();
    let r = lagrange(dir.path(), &["submit", HW1, "--out", "ada.json"]);
    assert_eq!(r.code, 0, "{}", r.err);
    assert!(r.out.contains("2 of 5 exercises answered"), "{}", r.out);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("ada.json")).unwrap()).unwrap();
    let schema: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/schemas/submission.schema.json")).unwrap(),
    )
    .unwrap();
    assert!(jsonschema::is_valid(&schema, &doc), "{doc:#}");
    assert_eq!((doc["assignment"].as_str(), doc["student"].as_str()), (Some("hw1"), Some("Ada@Uni.edu")));
    assert!(doc["answers"].get("2.10-eps-contract-all").is_none(), "only the assignment's exercises");
    let g = lagrange(dir.path(), &["grade", "ada.json", "--assignment", HW1, "--format", "json"]);
    let v: Value = serde_json::from_str(&g.out).unwrap();
    let status = |id: &str| {
        v["students"][0]["entries"].as_array().unwrap().iter().find(|e| e["id"] == id).unwrap()["status"].clone()
    };
    assert_eq!(status("1.3-pendulum-period-ratio"), "correct", "the last answer, graded on the studied variant");
    assert_eq!(status("8.2-bead-on-hoop"), "incorrect");
    assert_eq!(status("9.2-legendre-power"), "unanswered");
    // Answers given for someone else's numbers are refused.
    let r = lagrange(dir.path(), &["submit", HW1, "--student", "bob@uni.edu", "--out", "bob.json"]);
    assert_eq!(r.code, 2);
    assert!(r.err.contains("numbers of ada@uni.edu"), "{}", r.err);
}

/// Unzips a bundle into `root/source` and copies run_autograder up, as Gradescope does.
fn unpack(zip: &Path, root: &Path) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(zip).unwrap()).unwrap();
    let source = root.join("source");
    archive.extract(&source).unwrap();
    for name in ["setup.sh", "run_autograder", "lagrange"] {
        let mode = archive.by_name(name).unwrap().unix_mode().unwrap();
        assert_eq!(mode & 0o111, 0o111, "{name} is executable in the zip");
    }
    std::fs::copy(source.join("run_autograder"), root.join("run_autograder")).unwrap();
    for d in ["submission", "results"] {
        std::fs::create_dir_all(root.join(d)).unwrap();
    }
}

fn metadata(email: &str, sid: Option<&str>) -> Value {
    json!({
        "id": 123456, "created_at": "2027-02-02T09:15:00.123456-08:00",
        "assignment": {"due_date": "2027-02-01T23:59:00.000000-08:00", "group_size": null, "group_submission": false,
            "id": 25828, "course_id": 1234, "late_due_date": null, "release_date": "2027-01-05T00:00:00.000000-08:00",
            "title": "Homework 1", "total_points": "9.0"},
        "submission_method": "upload",
        "users": [{"email": email, "id": 1234, "name": "Ada Lovelace", "sid": sid}],
        "previous_submissions": []
    })
}

fn run_autograder(root: &Path) -> Value {
    let o =
        Command::new("bash").arg(root.join("run_autograder")).env("LAGRANGE_AUTOGRADER_ROOT", root).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(root.join("results/results.json")).unwrap()).unwrap()
}

#[test]
fn the_gradescope_autograder_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    // A private folder in the bundle, using a bundled system.
    let private = dir.path().join("private");
    std::fs::create_dir(&private).unwrap();
    std::fs::write(private.join("90-private.json"), PRIVATE_CHAPTER).unwrap();
    let mut a: Value = serde_json::from_str(&std::fs::read_to_string(HW1).unwrap()).unwrap();
    a["exercises"].as_array_mut().unwrap().push(json!({"id": "90.1-private-pendulum", "points": 1}));
    let hw = write(dir.path(), "hw1.json", &a);
    let r = lagrange(dir.path(), &["autograder", hw.to_str().unwrap(), "--exercises", "private", "--out", "ag.zip"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let root = dir.path().join("autograder");
    unpack(&dir.path().join("ag.zip"), &root);
    assert!(root.join("source/exercises/90-private.json").exists());
    // The file says bob; Gradescope says ada: ada's variant is graded.
    let mut answers = right_answers(&course, "ada@uni.edu");
    answers["90.1-private-pendulum"] = json!("sqrt(g/l)");
    write(&root.join("submission"), "whatever.json", &json!({"student": "bob@uni.edu", "answers": answers}));
    write(&root, "submission_metadata.json", &metadata("Ada@Uni.edu", Some("S1")));
    let v = run_autograder(&root);
    assert_eq!(v["score"], 10.0, "{v:#}");
    let tests = v["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 6);
    assert!(tests.iter().all(|t| t["status"] == "passed"), "{v:#}");
    let output = v["output"].as_str().unwrap();
    assert!(output.contains("graded as Ada@Uni.edu") && output.contains("after the due date"), "{output}");
    // Bob's own numbers under Gradescope's identity: wrong for ada.
    let bobs = right_answers(&course, "bob@uni.edu");
    write(&root.join("submission"), "whatever.json", &json!({"student": "bob@uni.edu", "answers": bobs}));
    let v = run_autograder(&root);
    assert!(v["score"].as_f64().unwrap() < 10.0, "{v:#}");
    // No identity from Gradescope for an sid assignment: nothing graded, said so.
    a["identity"] = json!("sid");
    write(&root.join("source"), "assignment.json", &a);
    write(&root, "submission_metadata.json", &metadata("ada@uni.edu", None));
    let v = run_autograder(&root);
    assert_eq!(v["score"], 0.0);
    assert!(v["output"].as_str().unwrap().contains("gives no sid for this submission"), "{v:#}");
    assert!(v["extra_data"]["student"].is_null(), "{v:#}");
    // Nothing uploaded.
    std::fs::remove_file(root.join("submission/whatever.json")).unwrap();
    let v = run_autograder(&root);
    assert!(v["output"].as_str().unwrap().contains("No submission file"), "{v:#}");
}

const PRIVATE_CHAPTER: &str = r#"{
  "chapter": "90",
  "title": "Private exercises",
  "exercises": [
    {
      "id": "90.1-private-pendulum",
      "title": "A private pendulum",
      "prompt": "Give the angular frequency of small swings of a pendulum of length l in the field g.",
      "answer": { "kind": "formula" },
      "model": { "op": "modes", "system": "pendulum", "at": "down", "output": "omega" },
      "variables": [
        { "name": "g", "range": [1.0, 20.0] },
        { "name": "l", "range": [0.2, 3.0] },
        { "name": "m", "range": [0.5, 5.0] }
      ],
      "hints": ["Linearize sin θ about the bottom."],
      "solution": "Near the bottom the pendulum is an oscillator with ω = √(g/l).",
      "examples": { "accept": ["sqrt(g/l)"], "reject": [{ "answer": "g/l", "says": "square" }] }
    }
  ]
}"#;

#[test]
fn private_exercises_add_to_the_bundled_course() {
    let dir = tempfile::tempdir().unwrap();
    let private = dir.path().join("private");
    std::fs::create_dir(&private).unwrap();
    std::fs::write(private.join("90-private.json"), PRIVATE_CHAPTER).unwrap();
    let r = lagrange(dir.path(), &["--exercises", "private", "check", "90.1-private-pendulum", "sqrt(g/l)"]);
    assert_eq!(r.code, 0, "{}{}", r.out, r.err);
    let r = lagrange(dir.path(), &["--exercises", "private", "check", "2.10-eps-contract-all", "6"]);
    assert_eq!(r.code, 0, "the bundled course is still there: {}", r.err);
    let r = lagrange(dir.path(), &["validate", "private"]);
    assert_eq!(r.code, 0, "{}{}", r.out, r.err);
    assert!(r.out.contains("no problems"), "{}", r.out);
    // --no-bundled: the folder alone, where `pendulum` is unknown.
    let r = lagrange(dir.path(), &["--exercises", "private", "--no-bundled", "validate"]);
    assert_eq!(r.code, 1);
    assert!(r.out.contains("pendulum"), "{}", r.out);
    // A collision names both places.
    let clash = PRIVATE_CHAPTER
        .replace("90.1-private-pendulum", "90.1-x")
        .replace("\"chapter\": \"90\"", "\"chapter\": \"2\"")
        .replace("90.1-x", "2.10-eps-contract-all");
    std::fs::write(private.join("02-clash.json"), clash).unwrap();
    std::fs::write(private.join("systems.json"), r#"{"systems": [{"name": "pendulum", "title": "mine", "coordinates": [{"name": "x"}], "lagrangian": "dx^2/2 - x^2/2"}]}"#).unwrap();
    let r = lagrange(dir.path(), &["validate", "private"]);
    assert_eq!(r.code, 1);
    assert!(r.out.contains("2.10-eps-contract-all") && r.out.contains("exercises/02-euler-lagrange.json"), "{}", r.out);
    assert!(r.out.contains("system pendulum is defined both here and in exercises/systems.json"), "{}", r.out);
}

#[test]
fn the_tui_on_an_assignment_shows_its_exercises_points_and_writes_the_submission() {
    use common::K;
    use ratatui::crossterm::event::KeyCode;
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let a = lagrange::course::Assignment::load(Path::new(HW1), &course).unwrap();
    let mut app = lagrange::tui::app::App::new(course.clone(), Vec::new(), lagrange::progress::Progress::default());
    app.viewport = (100, 30);
    assert!(app.start_assignment(a.clone(), None).is_err(), "the student must be known");
    app.progress.student = Some("ada@uni.edu".into());
    let out = dir.path().join("hw1-ada.json");
    app.start_assignment(a, Some(out.clone())).unwrap();
    // The exercise list opens first; Esc shows the assignment as the one chapter.
    let list = common::screen_text(&app);
    common::press(&mut app, &[K::Code(KeyCode::Esc)]);
    let screen = common::screen_text(&app);
    assert!(screen.contains("Homework 1 · 9 points"), "{screen}");
    assert!(screen.contains("due 2027-02-01T23:59:00Z"), "{screen}");
    assert!(!screen.contains("lab"), "no lab row in an assignment: {screen}");
    common::press(&mut app, &[K::Code(KeyCode::Down), K::Code(KeyCode::Enter)]);
    assert!(list.contains("3 pt") && list.contains("Large swings take longer"), "{list}");
    assert_eq!(app.course.exercises().count(), 5);
    common::press(&mut app, &[K::Code(KeyCode::Enter)]);
    assert_eq!(app.current_exercise().unwrap().id(), "1.3-pendulum-period-ratio");
    common::press(&mut app, &[K::Text("1.200"), K::Code(KeyCode::Enter)]);
    let screen = common::screen_text(&app);
    let adas = short(reference(course.find("1.3-pendulum-period-ratio").unwrap(), &course.version, "ada@uni.edu")[0]);
    assert!(screen.contains("Not yet") && !screen.contains(&adas), "{screen}");
    assert!(screen.contains("worked solutions open after the due date"), "{screen}");
    // The worked solution opens after the due date only.
    common::press(&mut app, &[K::Code(KeyCode::F(3))]);
    assert!(app.status.as_deref().is_some_and(|s| s.contains("after its due date")), "{:?}", app.status);
    let effects = common::press(&mut app, &[K::Code(KeyCode::F(5))]);
    assert_eq!(effects, [lagrange::tui::app::Effect::WriteSubmission]);
    assert!(!lagrange::tui::carry_out(&mut app, lagrange::tui::app::Action::WriteSubmission, None));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(doc["answers"], json!({"1.3-pendulum-period-ratio": "1.200"}));
    assert!(app.status.as_deref().is_some_and(|s| s.contains("1 of 5 answered")), "{:?}", app.status);
}

#[test]
fn the_reports_of_one_small_class() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let class = dir.path().join("class");
    std::fs::create_dir(&class).unwrap();
    write(&class, "ada.json", &json!({"student": "ada@uni.edu", "answers": right_answers(&course, "ada@uni.edu")}));
    let ada = right_answers(&course, "ada@uni.edu");
    write(
        &class,
        "bob.json",
        &json!({"student": "Bob@Uni.edu", "answers": {
            "1.3-pendulum-period-ratio": ada["1.3-pendulum-period-ratio"],
            "2.10-eps-delta": "delta(j,l) delta(k,m) + delta(j,m) delta(k,l)",
            "8.2-bead-on-hoop": "Omega^2",
            "9.2-legendre-power": "abs(p)^2 / 2",
            "2.10-eps-contract-all": "6",
        }}),
    );
    write(
        &class,
        "carol.json",
        &json!({"student": "carol@uni.edu", "answers": {"1.3-pendulum-period-ratio": "1.5 +", "8.4-double-pendulum-unequal": "1, 2"}}),
    );
    write(&class, "dan.json", &json!({"student": "dan", "answers": {}}));
    snapshot_settings().bind(|| {
        for (format, name) in [("table", "coursework_table"), ("markdown", "coursework_markdown")] {
            let r = lagrange(dir.path(), &["grade", "class", "--assignment", HW1, "--format", format]);
            assert_eq!(r.code, 1, "dan's file is a problem");
            insta::assert_snapshot!(name, r.out);
        }
        let r = lagrange(dir.path(), &["grade", "class/bob.json", "--assignment", HW1, "--format", "gradescope"]);
        insta::assert_snapshot!("coursework_gradescope", r.out);
        let r = lagrange(dir.path(), &["stats", "class", "--assignment", HW1]);
        insta::assert_snapshot!("coursework_stats", r.out);
    });
}

#[test]
fn json_reports_escape_controls_and_keep_the_text_exact() {
    let dir = tempfile::tempdir().unwrap();
    let name = "eve\u{9b}31m\u{202e}@uni.edu\u{1b}[2J";
    write(dir.path(), "eve.json", &json!({"student": name, "answers": {"2.10-eps-delta": "0 \u{9b}"}}));
    for args in [
        vec!["grade", "eve.json", "--format", "json"],
        vec!["grade", "eve.json", "--assignment", HW1, "--format", "gradescope"],
        vec!["check", "2.10-eps-delta", "\u{9b}0", "--json"],
    ] {
        let r = lagrange(dir.path(), &args);
        for raw in ['\u{9b}', '\u{202e}', '\u{1b}'] {
            assert!(!r.out.contains(raw), "{args:?} wrote {raw:?} raw: {}", r.out);
        }
        serde_json::from_str::<Value>(&r.out).unwrap_or_else(|e| panic!("{args:?}: {e}: {}", r.out));
    }
    let r = lagrange(dir.path(), &["grade", "eve.json", "--format", "json"]);
    let v: Value = serde_json::from_str(&r.out).unwrap();
    assert_eq!(v["students"][0]["student"], name, "the decoded name is exactly the submitted one");
    assert!(r.out.contains("\\u009b") && r.out.contains("\\u202e"), "{}", r.out);
}

#[test]
fn what_the_review_found_stays_fixed() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let course = common::bundled();
    // A direction: the angle would pin the answer down; only with --reveal is it shown.
    let r = lagrange(d, &["check", "8.4-double-pendulum-modes", "1,0"]);
    assert!(r.out.contains("Not parallel") && !r.out.contains('°'), "{}", r.out);
    assert!(lagrange(d, &["check", "8.4-double-pendulum-modes", "1,0", "--reveal"]).out.contains('°'));
    // reveal=feedback on a value answer: the slip is not named (it would give the value).
    let r = lagrange(
        d,
        &["check", "1.3-pendulum-period-ratio", "-1.5097", "--assignment", HW1, "--student", "ada@uni.edu"],
    );
    assert!(!r.out.contains("sign") && r.out.contains("differs"), "{}", r.out);
    // --reveal shows the values with a slip, and the right option of a choice.
    assert!(lagrange(d, &["check", "2.10-eps-contract-all", "12", "--reveal"]).out.contains("the correct one 6"));
    let choice = lagrange(d, &["check", "13.2-unstable-axis", "1", "--reveal"]).out.replace("\n  ", " ");
    assert!(choice.contains("The right option is"), "{choice}");
    // Names: a Canvas roster's "Last, First" seeds as "First Last", Gradescope's form.
    let mut a: Value = serde_json::from_str(&std::fs::read_to_string(HW1).unwrap()).unwrap();
    a["identity"] = json!("name");
    let by_name = write(d, "hw-name.json", &a);
    std::fs::write(
        d.join("canvas.csv"),
        "Student,ID,SIS User ID,SIS Login ID,Section\n    Points Possible,,,,\n\"Lovelace, Ada\",1,S1,ada@uni.edu,A\n",
    )
    .unwrap();
    let r = lagrange(d, &["handout", by_name.to_str().unwrap(), "--roster", "canvas.csv", "--out", "hn"]);
    assert_eq!(r.code, 0, "{}", r.err);
    let handout = std::fs::read_to_string(d.join("hn/ada_lovelace.txt")).unwrap();
    let theta = params_for(course.find("1.3-pendulum-period-ratio").unwrap(), &course.version, "Ada Lovelace")[0];
    assert!(
        handout.contains("Student: Ada Lovelace")
            && handout.contains(&format!("θ0 = {}", lagrange::numbers::format_number(theta))),
        "{handout}"
    );
    // Two roster rows for one student: both left empty, and said.
    write(d, "ada.json", &json!({"student": "ada@uni.edu", "answers": {"2.10-eps-delta": "0"}}));
    std::fs::write(d.join("two.csv"), "Student,ID,SIS User ID,SIS Login ID,Section\n\"Lovelace, Ada\",1,S1,ada@uni.edu,A\n\"Dup, Ada\",2,S2, ADA@uni.edu ,A\n").unwrap();
    let r = lagrange(d, &["grade", "ada.json", "--assignment", HW1, "--format", "canvas", "--roster", "two.csv"]);
    assert!(r.out.contains("\"Lovelace, Ada\",1,S1,ada@uni.edu,A,\r\n"), "{}", r.out);
    assert!(r.err.contains("matches 2 rows"), "{}", r.err);
    // A Canvas column for the assignment is filled, not added beside.
    std::fs::write(
        d.join("col.csv"),
        "Student,ID,SIS User ID,SIS Login ID,Section,Homework 1 (777)\n\"Lovelace, Ada\",1,S1,ada@uni.edu,A,\n",
    )
    .unwrap();
    let r = lagrange(d, &["grade", "ada.json", "--assignment", HW1, "--format", "canvas", "--roster", "col.csv"]);
    assert!(r.out.starts_with("Student,ID,SIS User ID,SIS Login ID,Section,Homework 1 (777)\r\n"), "{}", r.out);
    // submit: no progress, progress without the student's numbers, the assignment itself.
    let r = lagrange(d, &["submit", HW1, "--student", "ada@uni.edu", "--progress", "none.json"]);
    assert!(r.code == 2 && r.err.contains("no progress file"), "{}", r.err);
    let mut p = lagrange::progress::Progress::default();
    p.record("1.3-pendulum-period-ratio", "1.5", false);
    lagrange::progress::save(&d.join("anon.json"), &p).unwrap();
    let r = lagrange(d, &["submit", HW1, "--student", "ada@uni.edu", "--progress", "anon.json"]);
    assert!(r.code == 2 && r.err.contains("default numbers"), "{}", r.err);
    p.student = Some("ada@uni.edu".into());
    lagrange::progress::save(&d.join("mine.json"), &p).unwrap();
    let hw = write(d, "hw1.json", &serde_json::from_str::<Value>(&std::fs::read_to_string(HW1).unwrap()).unwrap());
    let r = lagrange(d, &["submit", "hw1.json", "--progress", "mine.json", "--out", "hw1.json"]);
    assert!(r.code == 2 && r.err.contains("it is the assignment file"), "{}", r.err);
    assert!(std::fs::read_to_string(&hw).unwrap().contains("\"exercises\""), "the assignment is untouched");
    // A private exercise that collides with a bundled one: no bundle, no grading.
    std::fs::create_dir(d.join("clash")).unwrap();
    let clash = PRIVATE_CHAPTER
        .replace("90.1-private-pendulum", "9.2-legendre-power")
        .replace("\"chapter\": \"90\"", "\"chapter\": \"9\"");
    std::fs::write(d.join("clash/09-clash.json"), clash).unwrap();
    let r = lagrange(d, &["autograder", HW1, "--exercises", "clash", "--out", "ag.zip"]);
    assert_eq!(r.code, 2, "{}", r.out);
    assert!(r.err.contains("loads whole") && r.err.contains("9.2-legendre-power"), "{}", r.err);
    assert!(!d.join("ag.zip").exists());
    // CSV: a file that could not be graded has no row (a gradebook would import a 0).
    write(d, "old.json", &json!({"student": "old@uni.edu", "course_version": "1", "answers": {}}));
    let r = lagrange(d, &["grade", "old.json", "--format", "csv"]);
    assert_eq!(r.out.lines().count(), 1, "the header only: {}", r.out);
}

#[test]
fn gradescope_uploads_that_go_wrong_are_explained_to_the_student() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("ag");
    let r = lagrange(dir.path(), &["autograder", HW1, "--out", "ag.zip"]);
    assert_eq!(r.code, 0, "{}", r.err);
    unpack(&dir.path().join("ag.zip"), &root);
    write(&root, "submission_metadata.json", &metadata("ada@uni.edu", Some("S1")));
    let sub = json!({"student": "ada@uni.edu", "answers": {"2.10-eps-delta": "0"}});
    write(&root.join("submission"), "a.json", &sub);
    write(&root.join("submission"), "b.json", &sub);
    let v = run_autograder(&root);
    let out = v["output"].as_str().unwrap();
    assert!(
        out.contains("2 submission files were uploaded (a.json, b.json)") && !out.contains("--duplicates"),
        "{out}"
    );
    for f in ["a.json", "b.json"] {
        std::fs::remove_file(root.join("submission").join(f)).unwrap();
    }
    std::fs::write(root.join("submission/answers.txt"), "6").unwrap();
    let v = run_autograder(&root);
    assert!(v["output"].as_str().unwrap().contains("Uploaded: answers.txt"), "{v:#}");
    // A group: graded on the first member's numbers, said so.
    std::fs::remove_file(root.join("submission/answers.txt")).unwrap();
    write(&root.join("submission"), "a.json", &sub);
    let mut meta = metadata("ada@uni.edu", Some("S1"));
    meta["users"].as_array_mut().unwrap().push(json!({"email": "bob@uni.edu", "id": 2, "name": "Bob", "sid": "S2"}));
    write(&root, "submission_metadata.json", &meta);
    let v = run_autograder(&root);
    assert!(
        v["output"].as_str().unwrap().contains("a group submission: graded on the numbers of ada@uni.edu"),
        "{v:#}"
    );
}

/// The examples in the number kind's format line are no exercise's answer.
#[test]
fn the_number_format_examples_answer_nothing() {
    let course = common::bundled();
    for ex in course.exercises().filter(|e| e.kind().name() == "number") {
        for example in ["2.5", "3*pi/2", "sqrt(3)/2"] {
            let v = lagrange::course::check(ex, &ex.default_params(), example);
            assert_ne!(v.verdict, Outcome::Correct, "{}: the format's example {example} is its answer", ex.id());
        }
    }
}

/// Streamed reports are byte-identical whatever the thread count, with an assignment, copy
/// flags, duplicates and more files than one chunk of the grading pass (64 a thread).
#[test]
fn streamed_reports_are_the_same_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let course = common::bundled();
    let a = lagrange::course::Assignment::load(Path::new(HW1), &course).unwrap();
    let ex = course.find("8.4-double-pendulum-unequal").unwrap();
    let ada = exact(&reference(ex, &course.version, "s0@uni.edu"));
    for s in 0..150 {
        let answers = match s % 5 {
            0 => json!({"8.4-double-pendulum-unequal": ada, "2.10-eps-delta": "0"}),
            1 => {
                json!({"2.10-eps-delta": "delta(j,l) delta(k,m) - delta(j,m) delta(k,l)", "9.2-legendre-power": "abs(p)^2"})
            }
            2 => json!({"1.3-pendulum-period-ratio": "1.5 +", "2.10-eps-contract-all": "6"}),
            3 => json!({"8.2-bead-on-hoop": "Omega^2"}),
            _ => json!({"8.4-double-pendulum-unequal": "1, 2"}),
        };
        write(
            dir.path(),
            &format!("s{s:03}.json"),
            &json!({"student": format!("s{}@uni.edu", s % 140), "answers": answers}),
        );
    }
    let files = lagrange::grade::submission_files(dir.path()).unwrap();
    for format in ["table", "json", "csv", "junit", "markdown"] {
        let mut outputs = Vec::new();
        for jobs in [1, 2, 3] {
            let opts = lagrange::grade::Options {
                assignment: Some(&a),
                duplicates: lagrange::grade::Duplicates::Latest,
                jobs,
                ..Default::default()
            };
            let f = <lagrange::grade::report::Format as clap::ValueEnum>::from_str(format, true).unwrap();
            let mut w = lagrange::grade::report::writer(f);
            outputs.push(lagrange::grade::grade_to_string(&course, &files, &opts, w.as_mut()).0);
        }
        assert!(outputs.windows(2).all(|w| w[0] == w[1]), "{format} differs between thread counts");
        if format == "json" {
            assert!(outputs[0].contains("matches_variant_of"), "copies flagged");
            assert!(outputs[0].contains("which --duplicates latest grades"), "duplicates resolved");
        }
    }
}
