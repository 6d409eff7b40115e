//! What a terminal user expects of the CLI: plain 7-bit plots, completion scripts and a man
//! page generated from the parser, and LMS output that refuses what it cannot represent.

mod common;

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    Command::new(env!("CARGO_BIN_EXE_lagrange"))
        .current_dir(dir.path())
        .env("LAGRANGE_PROGRESS", "progress.json")
        .env_remove("LAGRANGE_EXERCISES")
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn every_plot_prints_seven_bit_ascii_by_default() {
    let list = run(&["plot"]);
    assert!(list.status.success());
    assert!(list.stdout.is_ascii(), "the plot list is ASCII too");
    for spec in lagrange::plots::all() {
        let out = run(&["plot", spec.name]);
        assert!(out.status.success(), "{}: {}", spec.name, String::from_utf8_lossy(&out.stderr));
        let bad: Vec<(usize, char)> =
            String::from_utf8(out.stdout).unwrap().chars().enumerate().filter(|(_, c)| !c.is_ascii()).collect();
        assert!(bad.is_empty(), "{}: non-ASCII output {:?}", spec.name, &bad[..bad.len().min(5)]);
    }
    // --unicode keeps the notation.
    let fancy = run(&["plot", "pendulum", "--unicode"]);
    assert!(String::from_utf8(fancy.stdout).unwrap().contains('θ'));
}

#[test]
fn completion_scripts_and_the_man_page_come_from_the_parser() {
    for (shell, marker) in [
        ("bash", "complete -F _lagrange"),
        ("zsh", "#compdef lagrange"),
        ("fish", "complete -c lagrange"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let out = run(&["completions", shell]);
        assert!(out.status.success(), "{shell}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains(marker), "{shell}: no {marker:?}");
        // Every subcommand is offered.
        for sub in ["check", "grade", "plot", "completions", "man"] {
            assert!(text.contains(sub), "{shell}: no {sub}");
        }
    }
    let bad = run(&["completions", "tcsh"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("possible values"));
    let man = run(&["man"]);
    assert!(man.status.success());
    let text = String::from_utf8(man.stdout).unwrap();
    assert!(text.contains(".TH lagrange 1") && text.contains("SUBCOMMANDS") && text.contains(r"\-\-color"), "{text}");
}

#[test]
fn gradescope_takes_one_submission_and_color_is_parsed() {
    let dir = tempfile::tempdir().unwrap();
    let sub = |name: &str| format!(r#"{{"student": "{name}", "answers": {{"2.10-eps-contract-all": "6"}}}}"#);
    std::fs::write(dir.path().join("ada.json"), sub("ada")).unwrap();
    std::fs::write(dir.path().join("bob.json"), sub("bob")).unwrap();
    let grade = |path: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_lagrange"))
            .args(["grade", path.to_str().unwrap(), "--format", "gradescope"])
            .env_remove("LAGRANGE_EXERCISES")
            .output()
            .unwrap()
    };
    let one = grade(&dir.path().join("ada.json"));
    assert!(one.status.success(), "{}", String::from_utf8_lossy(&one.stderr));
    let v: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    let tests = v["tests"].as_array().unwrap();
    let lagrange_course = lagrange::course::bundled().course;
    // Without an assignment only what was answered is graded, out of the whole course.
    assert_eq!(tests.len(), 1, "one test per answered exercise");
    assert_eq!(tests[0]["name"], "2.10-eps-contract-all");
    assert_eq!(tests[0]["status"], "passed");
    assert_eq!(v["score"], 1.0);
    let total: f64 = lagrange_course.exercises().map(lagrange::course::Exercise::points).sum();
    assert_eq!(v["extra_data"]["max_score"], total);
    let folder = grade(dir.path());
    assert_eq!(folder.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&folder.stderr).contains("results.json of one submission"));
    // --color is a top-level option with three values; outside a terminal the TUI is refused
    // whatever it says.
    let bad = run(&["--color", "sometimes", "list"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(run(&["--color", "never", "list"]).status.success());
}
