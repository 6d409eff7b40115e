//! Gradescope's autograder results (its "Autograder Specifications": top-level `score`,
//! `output`, `visibility`, `stdout_visibility`, `extra_data`, and `tests`, each with `name`,
//! `number`, `score`, `max_score`, `status`, `output`, `visibility`). One submission: the
//! first file graded is reported, and any other file's problems are added to the output.
//! Messages are at the assignment's `reveal`; copy flags are never shown to students.

use super::{Class, Writer, num};
use crate::grade::{ClassSummary, Status, StudentReport};
use crate::json::to_string;
use crate::text::clean;
use std::io::{self, Write};

#[derive(Default)]
pub struct Gradescope {
    /// What to say when no submission file was found (what was uploaded instead).
    pub nothing_found: Option<String>,
    first: Option<StudentReport>,
    /// Problems of further files (a second upload), said in the output.
    others: Vec<String>,
    due: Option<String>,
}

impl Writer for Gradescope {
    fn begin(&mut self, _: &mut dyn Write, class: &Class) -> io::Result<()> {
        self.due = class.due.map(|d| d.to_string());
        Ok(())
    }

    fn student(&mut self, _: &mut dyn Write, report: &StudentReport) -> io::Result<()> {
        match &self.first {
            None if !report.superseded => self.first = Some(report.clone()),
            _ => {
                for p in report.problems.iter().chain(&report.notes) {
                    self.others.push(format!("{}: {}", clean(&report.file), clean(p)));
                }
            }
        }
        Ok(())
    }

    fn finish(&mut self, out: &mut dyn Write, _: &ClassSummary) -> io::Result<()> {
        let Some(st) = &self.first else {
            let found = self.nothing_found.as_deref().unwrap_or("");
            let v = serde_json::json!({
                "score": 0.0,
                "output": format!("No submission file was found: upload the JSON file that `lagrange submit` writes (or the TUI's w key).{found}"),
                "visibility": "visible",
                "stdout_visibility": "hidden",
                "tests": [],
            });
            return writeln!(out, "{}", to_string(&v));
        };
        let tests: Vec<serde_json::Value> = st
            .entries
            .iter()
            .filter(|e| e.status != Status::NotAssigned)
            .enumerate()
            .map(|(i, e)| {
                let mut output = format!("{}: {}", e.status.word(), clean(&e.message));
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
        for n in &st.notes {
            summary.push_str(&format!("\nnote: {}", clean(n)));
        }
        for p in &self.others {
            summary.push_str(&format!("\nproblem: {p}"));
        }
        let extra: Vec<&str> =
            st.entries.iter().filter(|e| e.status == Status::NotAssigned).map(|e| e.id.as_str()).collect();
        if !extra.is_empty() {
            summary.push_str(&format!("\nnot part of this assignment, not graded: {}", clean(&extra.join(", "))));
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
                "due": self.due,
            },
            "tests": tests,
        });
        writeln!(out, "{}", to_string(&v))
    }
}
