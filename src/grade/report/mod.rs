//! Grade reports in the formats instructors' tools read, each one module behind one
//! [`Writer`]: a terminal table, JSON (schema in `schemas/report.schema.json`), CSV (one row
//! per student), JUnit XML (one testsuite per student, one testcase per exercise),
//! Markdown, Gradescope's autograder `results.json`, and a Canvas gradebook filled in from
//! the course's export. All are deterministic text, written while the class is graded.
//!
//! Names, file names, ids and messages come from students, so every human-readable format
//! passes them through [`clean`] (control and bidi characters written out as `\u{1b}`), and
//! each format escapes what is special to it: CSV cells that a spreadsheet would run as a
//! formula get a leading `'` (OWASP's advice), JUnit drops characters XML 1.0 forbids,
//! Markdown escapes `|`, `\` and `<`, and JSON writes control and bidi characters as `\u`
//! escapes (the decoded strings stay exact).

mod canvas;
mod csv;
pub mod gradescope;
pub mod json;
mod junit;
mod markdown;
mod table;

pub use canvas::Canvas;

use super::{ClassSummary, StudentReport};
use crate::course::Assignment;
use crate::text::clean;
use std::io::{self, Write};

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
    Junit,
    Markdown,
    /// Gradescope's autograder `results.json`, for one submission.
    Gradescope,
    /// A Canvas gradebook export (`--roster`) with the assignment's column filled in.
    Canvas,
}

/// What every writer knows before the first student.
pub struct Class<'a> {
    /// The graded exercises, in report order (the report's columns).
    pub ids: Vec<&'a str>,
    pub assignment: Option<&'a Assignment>,
    pub course_version: &'a str,
    /// The points a submission is out of: the assignment's, or the whole course's.
    pub points_possible: f64,
    /// The due date: the LMS's where it gives one (with extensions), else the assignment's.
    pub due: Option<crate::clock::Timestamp>,
}

/// One report format, fed as the class is graded.
pub trait Writer {
    /// Before the first student (headers).
    fn begin(&mut self, out: &mut dyn Write, class: &Class) -> io::Result<()>;
    /// One graded file, in file order.
    fn student(&mut self, out: &mut dyn Write, report: &StudentReport) -> io::Result<()>;
    /// After the last (totals, class tables).
    fn finish(&mut self, out: &mut dyn Write, summary: &ClassSummary) -> io::Result<()>;
    /// Said to the instructor on standard error once the report is written.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// The writer for a format (Canvas needs its roster: see [`Canvas`]).
pub fn writer(format: Format) -> Box<dyn Writer> {
    match format {
        Format::Table => Box::new(table::Table),
        Format::Json => Box::new(json::Json::default()),
        Format::Csv => Box::new(csv::Csv::default()),
        Format::Junit => Box::new(junit::Junit::default()),
        Format::Markdown => Box::new(markdown::Markdown),
        Format::Gradescope => Box::new(gradescope::Gradescope::default()),
        Format::Canvas => Box::new(Canvas::new(super::roster::Roster::default(), String::new())),
    }
}

/// A writer that writes nothing (class statistics need only the summary).
pub struct Nothing;

impl Writer for Nothing {
    fn begin(&mut self, _: &mut dyn Write, _: &Class) -> io::Result<()> {
        Ok(())
    }
    fn student(&mut self, _: &mut dyn Write, _: &StudentReport) -> io::Result<()> {
        Ok(())
    }
    fn finish(&mut self, _: &mut dyn Write, _: &ClassSummary) -> io::Result<()> {
        Ok(())
    }
}

/// A report kept in memory, in a format (the class summary rebuilt from its reports).
pub fn render(report: &super::ClassReport, format: Format) -> String {
    let mut ids: Vec<&str> = Vec::new();
    for e in report.students.iter().flat_map(|s| &s.entries) {
        if !matches!(e.status, super::Status::Ungraded | super::Status::NotAssigned) && !ids.contains(&e.id.as_str()) {
            ids.push(&e.id);
        }
    }
    let mut summary = ClassSummary {
        exercises: ids.iter().map(|id| super::Tally { id: (*id).to_string(), ..Default::default() }).collect(),
        ..ClassSummary::default()
    };
    for r in &report.students {
        summary.add(r);
    }
    let class = Class { ids, assignment: None, course_version: "", points_possible: 0.0, due: None };
    let mut w = writer(format);
    let mut out = Vec::new();
    let written = w.begin(&mut out, &class).and_then(|()| {
        for r in &report.students {
            w.student(&mut out, r)?;
        }
        w.finish(&mut out, &summary)
    });
    match written {
        Ok(()) => String::from_utf8_lossy(&out).into_owned(),
        Err(e) => format!("could not write the report: {e}\n"),
    }
}

fn name(s: &StudentReport) -> std::borrow::Cow<'_, str> {
    clean(s.student.as_deref().unwrap_or("(unknown)"))
}

/// Two decimals, without trailing zeros.
pub fn num(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// How many files there were, how many were graded, and the mean percentage of those.
fn mean_percent(summary: &ClassSummary) -> (usize, usize, f64) {
    let graded: Vec<f64> = summary.students.iter().filter(|s| s.graded).map(|s| s.percent).collect();
    let mean = if graded.is_empty() { 0.0 } else { graded.iter().sum::<f64>() / graded.len() as f64 };
    (summary.students.len(), graded.len(), mean)
}

/// "matches the variant of a, b (and 3 more)" for a copy flag.
fn copy_line(matches: &[String]) -> String {
    let shown: Vec<String> = matches.iter().take(5).map(|m| clean(m).into_owned()).collect();
    let more = if matches.len() > 5 { format!(" and {} more", matches.len() - 5) } else { String::new() };
    format!("wrong for this student's numbers, right for the variant of {}{more}", shown.join(", "))
}
