//! A Canvas gradebook, ready to import: the course's own export (`--roster`) written back
//! with its identifying columns and one column for the assignment, filled in for every
//! student who was graded. Students are matched by their identity against the SIS Login ID,
//! the SIS User ID or an email column (names against the Student column), ignoring case.
//! Students without a graded submission get an empty cell (Canvas leaves those grades
//! alone); submissions that match no row are reported.

use super::csv::field;
use super::{Class, Writer, num};
use crate::course::Identity;
use crate::grade::roster::Roster;
use crate::grade::{ClassSummary, StudentReport};
use crate::text::clean;
use std::collections::HashMap;
use std::io::{self, Write};

/// The identifying columns Canvas needs back, in its order (the ones the export has).
const KEEP: [&str; 6] = ["Student", "ID", "SIS User ID", "SIS Login ID", "Integration ID", "Section"];

pub struct Canvas {
    roster: Roster,
    column: String,
    identity: Identity,
    total: f64,
    warnings: Vec<String>,
}

impl Canvas {
    /// A writer over a roster, filling `column` (the assignment's title when empty).
    pub fn new(roster: Roster, column: String) -> Self {
        Canvas { roster, column, identity: Identity::Email, total: 0.0, warnings: Vec::new() }
    }
}

impl Writer for Canvas {
    fn begin(&mut self, _: &mut dyn Write, class: &Class) -> io::Result<()> {
        self.total = class.points_possible;
        if let Some(a) = class.assignment {
            self.identity = a.identity;
            if self.column.is_empty() {
                self.column.clone_from(&a.title);
            }
        }
        if self.column.is_empty() {
            self.column = "lagrange".into();
        }
        // Canvas names its columns "Homework 1 (12345)": fill the assignment's own column
        // when the export has one for the title.
        let prefix = format!("{} (", self.column);
        if let Some(existing) = self.roster.header.iter().find(|h| h.starts_with(&prefix) && h.ends_with(')')) {
            self.column.clone_from(existing);
        }
        Ok(())
    }

    fn student(&mut self, _: &mut dyn Write, _: &StudentReport) -> io::Result<()> {
        Ok(())
    }

    fn finish(&mut self, out: &mut dyn Write, summary: &ClassSummary) -> io::Result<()> {
        let r = &self.roster;
        let keep: Vec<usize> = KEEP.iter().filter_map(|c| r.column(c)).collect();
        // Graded students by identity (a later file of one identity never silently wins:
        // duplicates are resolved by grading already).
        let mut scores: HashMap<&str, (&str, f64)> = HashMap::new();
        for s in summary.students.iter().filter(|s| s.graded) {
            if let Some(id) = s.identity.as_deref() {
                scores.insert(id, (s.file.as_str(), s.score));
            }
        }
        let mut header: Vec<String> = keep.iter().map(|&c| field(&r.header[c])).collect();
        header.push(field(&self.column));
        out.write_all(header.join(",").as_bytes())?;
        out.write_all(b"\r\n")?;
        // Which graded identity each roster row matches; an identity two rows match is
        // left out of both (a grade on the wrong student is worse than none).
        let hits: Vec<Option<&str>> = r
            .rows
            .iter()
            .map(|row| {
                if r.is_meta_row(row) {
                    return None;
                }
                r.keys(row, self.identity).into_iter().find_map(|k| scores.get_key_value(k.as_str()).map(|(k, _)| *k))
            })
            .collect();
        let mut rows_of: HashMap<&str, usize> = HashMap::new();
        for h in hits.iter().flatten() {
            *rows_of.entry(h).or_default() += 1;
        }
        let mut twice: Vec<&&str> = rows_of.iter().filter(|(_, n)| **n > 1).map(|(id, _)| id).collect();
        twice.sort();
        for id in twice {
            self.warnings.push(format!(
                "{} matches {} rows of the roster; their cells are left empty (fill them in by hand)",
                clean(id),
                rows_of[*id]
            ));
        }
        let mut matched = std::collections::HashSet::new();
        for (row, hit) in r.rows.iter().zip(&hits) {
            let mut cells: Vec<String> = keep.iter().map(|&c| field(row.get(c).map_or("", String::as_str))).collect();
            if r.is_meta_row(row) {
                if row.first().is_some_and(|s| s.trim() == "Points Possible") {
                    cells.push(num(self.total));
                    out.write_all(cells.join(",").as_bytes())?;
                    out.write_all(b"\r\n")?;
                }
                continue;
            }
            match hit {
                Some(k) => {
                    matched.insert(*k);
                    if rows_of.get(k) == Some(&1) {
                        cells.push(num(scores[k].1));
                    } else {
                        cells.push(String::new());
                    }
                }
                None => cells.push(String::new()),
            }
            out.write_all(cells.join(",").as_bytes())?;
            out.write_all(b"\r\n")?;
        }
        for s in summary.students.iter().filter(|s| s.graded) {
            if let Some(id) = s.identity.as_deref()
                && !matched.contains(id)
            {
                self.warnings.push(format!(
                    "{} ({}): no row of the roster has this {}; the grade is not in the gradebook",
                    clean(id),
                    clean(&s.file),
                    self.identity.name()
                ));
            }
        }
        Ok(())
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}
