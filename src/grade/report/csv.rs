//! CSV for gradebooks: UTF-8, comma-separated, CRLF line ends, a header row, one row per
//! submission (columns documented in README).

use super::{Class, Writer, name, num};
use crate::grade::{ClassSummary, Status, StudentReport};
use crate::text::clean;
use std::io::{self, Write};

#[derive(Default)]
pub struct Csv {
    ids: Vec<String>,
}

/// One CSV cell: cleaned, neutralized when a spreadsheet would read it as a formula (a
/// leading `=`, `+`, `-`, `@`, tab or CR gets a `'` in front), quoted when needed.
pub fn field(x: &str) -> String {
    let x = clean(x);
    let formula = x.starts_with(['=', '+', '-', '@', '\t', '\r']);
    let x = if formula { format!("'{x}") } else { x.into_owned() };
    if formula || x.contains([',', '"', '\n', '\r']) { format!("\"{}\"", x.replace('"', "\"\"")) } else { x }
}

impl Writer for Csv {
    fn begin(&mut self, out: &mut dyn Write, class: &Class) -> io::Result<()> {
        self.ids = class.ids.iter().map(|s| (*s).to_string()).collect();
        let mut s = String::from("student,file,score,max_score,percent,problems");
        for id in &self.ids {
            s.push(',');
            s.push_str(&field(id));
        }
        s.push_str("\r\n");
        out.write_all(s.as_bytes())
    }

    fn student(&mut self, out: &mut dyn Write, st: &StudentReport) -> io::Result<()> {
        // A file that was not graded (a duplicate left out, one with a problem as a whole)
        // has no grade: a gradebook must not import a 0 for its student.
        if st.superseded || !st.problems.is_empty() {
            return Ok(());
        }
        let problems = st.problems.len() + st.entries.iter().filter(|e| e.status == Status::Ungraded).count();
        let mut row = vec![
            field(&name(st)),
            field(&st.file),
            num(st.score),
            num(st.max_score),
            num(st.percent),
            problems.to_string(),
        ];
        for id in &self.ids {
            row.push(
                st.entries
                    .iter()
                    .find(|e| &e.id == id && !matches!(e.status, Status::Ungraded | Status::NotAssigned))
                    .map(|e| num(e.score))
                    .unwrap_or_default(),
            );
        }
        out.write_all(row.join(",").as_bytes())?;
        out.write_all(b"\r\n")
    }

    fn finish(&mut self, _: &mut dyn Write, _: &ClassSummary) -> io::Result<()> {
        Ok(())
    }
}
