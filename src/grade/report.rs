//! Grade reports in the formats instructors' tools read: a terminal table, JSON (schema in
//! `schemas/report.schema.json`), CSV (one row per student), JUnit XML (one testsuite per
//! student, one testcase per exercise), Markdown and Gradescope's autograder `results.json`.
//! All are deterministic text.
//!
//! Names, file names, ids and messages come from students, so every human-readable format
//! passes them through [`clean`] (control and bidi characters written out as `\u{1b}`), and
//! each format escapes what is special to it: CSV cells that a spreadsheet would run as a
//! formula get a leading `'` (OWASP's advice), JUnit drops characters XML 1.0 forbids, and
//! Markdown escapes `|`, `\` and `<`. JSON keeps the text exactly (its own escaping is safe).

use super::{ClassReport, Status, StudentReport};
use crate::text::{clean, fit};

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
    Junit,
    Markdown,
    /// Gradescope's autograder `results.json`, for one submission.
    Gradescope,
}

pub fn render(report: &ClassReport, format: Format) -> String {
    match format {
        Format::Table => table(report),
        Format::Json => serde_json::to_string_pretty(report).unwrap_or_default() + "\n",
        Format::Csv => csv(report),
        Format::Junit => junit(report),
        Format::Markdown => markdown(report),
        Format::Gradescope => gradescope(report),
    }
}

/// Gradescope's autograder results (its "Autograder Specifications": top-level `score`,
/// `output`, `visibility`, `stdout_visibility`, `extra_data`, and `tests`, each with `name`,
/// `number`, `score`, `max_score`, `status`, `output`, `visibility`). One submission per file:
/// the CLI refuses a folder for this format; here the first submission is written.
fn gradescope(r: &ClassReport) -> String {
    let Some(st) = r.students.first() else { return "{}\n".into() };
    let tests: Vec<serde_json::Value> = st
        .entries
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let mut output = format!("{}: {}", status_word(e.status), clean(&e.message));
            if let Some(a) = &e.answer {
                output.push_str(&format!("\nyour answer: {}", clean(a)));
            }
            if let Some(p) = &e.parsed {
                output.push_str(&format!("\nread as: {}", clean(p)));
            }
            serde_json::json!({
                "name": clean(&e.id),
                "number": (i + 1).to_string(),
                "score": e.score,
                "max_score": e.max_score,
                "status": if e.status == Status::Correct { "passed" } else { "failed" },
                "output": output,
                "visibility": "visible",
            })
        })
        .collect();
    let mut summary = format!("{} / {} ({}%)", num(st.score), num(st.max_score), num(st.percent));
    for p in &st.problems {
        summary.push_str(&format!("\nproblem: {}", clean(p)));
    }
    let v = serde_json::json!({
        "score": st.score,
        "output": summary,
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "extra_data": {
            "student": st.student.as_deref().map(clean),
            "course_version": clean(&st.course_version),
            "file": clean(&st.file),
            "max_score": st.max_score,
        },
        "tests": tests,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

fn status_word(s: Status) -> &'static str {
    match s {
        Status::Correct => "correct",
        Status::Incorrect => "incorrect",
        Status::Invalid => "invalid",
        Status::Unanswered => "unanswered",
        Status::Ungraded => "ungraded",
    }
}

fn name(s: &StudentReport) -> std::borrow::Cow<'_, str> {
    clean(s.student.as_deref().unwrap_or("(unknown)"))
}

/// Two decimals, without trailing zeros.
fn num(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn table(r: &ClassReport) -> String {
    let mut s = String::new();
    for st in &r.students {
        s.push_str(&format!(
            "{} · {}: {} / {} ({}%)\n",
            name(st),
            clean(&st.file),
            num(st.score),
            num(st.max_score),
            num(st.percent)
        ));
        for p in &st.problems {
            s.push_str(&format!("  problem: {}\n", clean(p)));
        }
        for e in &st.entries {
            let note = if e.status == Status::Correct { Default::default() } else { clean(&e.message) };
            let line = format!(
                "  {} {} {:>5}/{:<3} {note}",
                fit(&clean(&e.id), 32),
                fit(status_word(e.status), 10),
                num(e.score),
                num(e.max_score)
            );
            s.push_str(fit(&line, 110).trim_end());
            s.push('\n');
        }
    }
    let n = r.students.len();
    let mean = if n > 0 { r.students.iter().map(|s| s.percent).sum::<f64>() / n as f64 } else { 0.0 };
    s.push_str(&format!("{n} submission(s), mean {}%\n", num(mean)));
    s
}

/// One CSV cell: cleaned, neutralized when a spreadsheet would read it as a formula (a
/// leading `=`, `+`, `-`, `@`, tab or CR gets a `'` in front), quoted when needed.
fn csv_field(x: &str) -> String {
    let x = clean(x);
    let formula = x.starts_with(['=', '+', '-', '@', '\t', '\r']);
    let x = if formula { format!("'{x}") } else { x.into_owned() };
    if formula || x.contains([',', '"', '\n', '\r']) { format!("\"{}\"", x.replace('"', "\"\"")) } else { x }
}

/// The graded exercise ids of a class, in first-seen (course) order.
fn exercise_ids(r: &ClassReport) -> Vec<String> {
    let mut ids: Vec<String> = Vec::new();
    for e in r.students.iter().flat_map(|s| s.entries.iter()).filter(|e| e.status != Status::Ungraded) {
        if !ids.contains(&e.id) {
            ids.push(e.id.clone());
        }
    }
    ids
}

fn csv(r: &ClassReport) -> String {
    let ids = exercise_ids(r);
    let mut s = String::from("student,file,score,max_score,percent,problems");
    for id in &ids {
        s.push(',');
        s.push_str(&csv_field(id));
    }
    s.push_str("\r\n");
    for st in &r.students {
        let problems = st.problems.len() + st.entries.iter().filter(|e| e.status == Status::Ungraded).count();
        let mut row = vec![
            csv_field(&name(st)),
            csv_field(&st.file),
            num(st.score),
            num(st.max_score),
            num(st.percent),
            problems.to_string(),
        ];
        for id in &ids {
            row.push(
                st.entries
                    .iter()
                    .find(|e| &e.id == id && e.status != Status::Ungraded)
                    .map(|e| num(e.score))
                    .unwrap_or_default(),
            );
        }
        s.push_str(&row.join(","));
        s.push_str("\r\n");
    }
    s
}

fn xml(x: &str) -> String {
    let x = clean(x);
    let mut out = String::with_capacity(x.len());
    for c in x.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Characters XML 1.0 forbids are dropped (controls are already written out).
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => {}
            '\u{FFFE}' | '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

fn junit(r: &ClassReport) -> String {
    let count = |f: &dyn Fn(&StudentReport) -> usize| r.students.iter().map(f).sum::<usize>();
    let tests = count(&|s| s.entries.len() + usize::from(!s.problems.is_empty()));
    let failures = count(&|s| {
        s.entries
            .iter()
            .filter(|e| matches!(e.status, Status::Incorrect | Status::Invalid | Status::Unanswered))
            .count()
    });
    let errors = count(&|s| {
        s.entries.iter().filter(|e| e.status == Status::Ungraded).count() + usize::from(!s.problems.is_empty())
    });
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"lagrange\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\">\n"
    );
    for st in &r.students {
        let suite = xml(&name(st));
        let f = st
            .entries
            .iter()
            .filter(|e| matches!(e.status, Status::Incorrect | Status::Invalid | Status::Unanswered))
            .count();
        let e =
            st.entries.iter().filter(|e| e.status == Status::Ungraded).count() + usize::from(!st.problems.is_empty());
        s.push_str(&format!(
            "  <testsuite name=\"{suite}\" tests=\"{}\" failures=\"{f}\" errors=\"{e}\">\n    <properties>\n      <property name=\"file\" value=\"{}\"/>\n      <property name=\"score\" value=\"{}\"/>\n      <property name=\"max_score\" value=\"{}\"/>\n    </properties>\n",
            st.entries.len() + usize::from(!st.problems.is_empty()),
            xml(&st.file),
            num(st.score),
            num(st.max_score)
        ));
        if !st.problems.is_empty() {
            s.push_str(&format!(
                "    <testcase classname=\"{suite}\" name=\"submission file\">\n      <error message=\"{}\"/>\n    </testcase>\n",
                xml(&st.problems.join("; "))
            ));
        }
        for en in &st.entries {
            s.push_str(&format!("    <testcase classname=\"{suite}\" name=\"{}\">", xml(&en.id)));
            match en.status {
                Status::Correct => s.push_str("</testcase>\n"),
                Status::Ungraded => {
                    s.push_str(&format!("\n      <error message=\"{}\"/>\n    </testcase>\n", xml(&en.message)));
                }
                other => s.push_str(&format!(
                    "\n      <failure type=\"{}\" message=\"{}\"/>\n    </testcase>\n",
                    status_word(other),
                    xml(&format!("{} / {}: {}", num(en.score), num(en.max_score), en.message))
                )),
            }
        }
        s.push_str("  </testsuite>\n");
    }
    s.push_str("</testsuites>\n");
    s
}

/// One Markdown table cell: cleaned (so no line break or CR can end the row), with the
/// characters that would split the cell, escape the next one or start HTML escaped.
fn md(x: &str) -> String {
    let x = clean(x);
    let mut out = String::with_capacity(x.len());
    for c in x.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '|' => out.push_str("\\|"),
            '<' => out.push_str("&lt;"),
            c => out.push(c),
        }
    }
    out
}

fn markdown(r: &ClassReport) -> String {
    let mut s =
        String::from("# Grades\n\n| student | file | score | % | problems |\n| --- | --- | ---: | ---: | --- |\n");
    for st in &r.students {
        let mut problems: Vec<String> = st.problems.clone();
        problems.extend(
            st.entries.iter().filter(|e| e.status == Status::Ungraded).map(|e| format!("{}: {}", e.id, e.message)),
        );
        s.push_str(&format!(
            "| {} | {} | {} / {} | {} | {} |\n",
            md(&name(st)),
            md(&st.file),
            num(st.score),
            num(st.max_score),
            num(st.percent),
            md(&problems.join("; "))
        ));
    }
    // Per exercise: how many students got it right.
    let ids = exercise_ids(r);
    if !ids.is_empty() {
        s.push_str(
            "\n| exercise | correct | incorrect | invalid | unanswered |\n| --- | ---: | ---: | ---: | ---: |\n",
        );
        for id in &ids {
            let c = |st: Status| {
                r.students.iter().filter(|s| s.entries.iter().any(|e| e.id == *id && e.status == st)).count()
            };
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} |\n",
                md(id),
                c(Status::Correct),
                c(Status::Incorrect),
                c(Status::Invalid),
                c(Status::Unanswered)
            ));
        }
    }
    s
}
