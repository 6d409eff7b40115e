//! The JSON report (`schemas/report.schema.json`), written a student at a time with
//! [`crate::json::to_string`] (control and bidi characters escaped).

use super::{Class, Writer};
use crate::grade::{ClassSummary, REPORT_SCHEMA_VERSION, StudentReport};
use crate::json::to_string;
use std::io::{self, Write};

/// The report as `{"schema_version": 1, "students": [ … ]}`, identical to serializing it
/// whole, but written one student at a time.
#[derive(Default)]
pub struct Json {
    students: usize,
}

impl Writer for Json {
    fn begin(&mut self, out: &mut dyn Write, class: &Class) -> io::Result<()> {
        write!(out, "{{\n  \"schema_version\": {REPORT_SCHEMA_VERSION},\n")?;
        if let Some(a) = class.assignment {
            writeln!(out, "  \"assignment\": {},", to_string(&a.id))?;
        }
        write!(out, "  \"students\": [")
    }

    fn student(&mut self, out: &mut dyn Write, report: &StudentReport) -> io::Result<()> {
        out.write_all(if self.students == 0 { b"\n    " } else { b",\n    " })?;
        self.students += 1;
        crate::json::write(out, report, 4)
    }

    fn finish(&mut self, out: &mut dyn Write, _: &ClassSummary) -> io::Result<()> {
        if self.students == 0 { out.write_all(b"]\n}\n") } else { out.write_all(b"\n  ]\n}\n") }
    }
}
