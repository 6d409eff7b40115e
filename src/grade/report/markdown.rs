//! Markdown: a table of students, a table of exercises (how many got each right), and the
//! answers that look copied.

use super::{Class, Writer, copy_line, name, num};
use crate::grade::{ClassSummary, Status, StudentReport};
use crate::text::clean;
use std::io::{self, Write};

#[derive(Default)]
pub struct Markdown;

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

impl Writer for Markdown {
    fn begin(&mut self, out: &mut dyn Write, class: &Class) -> io::Result<()> {
        match class.assignment {
            Some(a) => write!(out, "# Grades: {} ({}, {} points)\n\n", md(&a.title), md(&a.id), num(a.total()))?,
            None => out.write_all(b"# Grades\n\n")?,
        }
        out.write_all(b"| student | file | score | % | problems |\n| --- | --- | ---: | ---: | --- |\n")
    }

    fn student(&mut self, out: &mut dyn Write, st: &StudentReport) -> io::Result<()> {
        let mut problems: Vec<String> = st.problems.clone();
        problems.extend(
            st.entries.iter().filter(|e| e.status == Status::Ungraded).map(|e| format!("{}: {}", e.id, e.message)),
        );
        problems.extend(st.notes.iter().cloned());
        writeln!(
            out,
            "| {} | {} | {} / {} | {} | {} |",
            md(&name(st)),
            md(&st.file),
            num(st.score),
            num(st.max_score),
            num(st.percent),
            md(&problems.join("; "))
        )
    }

    fn finish(&mut self, out: &mut dyn Write, summary: &ClassSummary) -> io::Result<()> {
        if !summary.exercises.is_empty() {
            out.write_all(
                b"\n| exercise | correct | incorrect | invalid | unanswered |\n| --- | ---: | ---: | ---: | ---: |\n",
            )?;
            for t in &summary.exercises {
                writeln!(
                    out,
                    "| {} | {} | {} | {} | {} |",
                    md(&t.id),
                    t.correct,
                    t.incorrect,
                    t.invalid,
                    t.unanswered
                )?;
            }
        }
        if !summary.copies.is_empty() {
            out.write_all(b"\n## Answers that match another student's variant\n\n| student | file | exercise | note |\n| --- | --- | --- | --- |\n")?;
            for c in &summary.copies {
                writeln!(
                    out,
                    "| {} | {} | {} | {} |",
                    md(c.student.as_deref().unwrap_or("(unknown)")),
                    md(&c.file),
                    md(&c.id),
                    md(&copy_line(&c.matches))
                )?;
            }
        }
        Ok(())
    }
}
