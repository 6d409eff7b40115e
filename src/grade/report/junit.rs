//! JUnit XML: one testsuite per student, one testcase per exercise, so CI systems show the
//! results natively. The totals head the file, so the suites are spilled to a temporary
//! file while the class is graded and copied after the header.

use super::{Class, Writer, name, num};
use crate::grade::{ClassSummary, Status, StudentReport};
use crate::text::clean;
use std::io::{self, Read, Seek, Write};

#[derive(Default)]
pub struct Junit {
    body: Option<std::fs::File>,
    tests: usize,
    failures: usize,
    errors: usize,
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

fn suite(st: &StudentReport) -> (String, usize, usize, usize) {
    let suite = xml(&name(st));
    let entries: Vec<_> = st.entries.iter().filter(|e| e.status != Status::NotAssigned).collect();
    let f =
        entries.iter().filter(|e| matches!(e.status, Status::Incorrect | Status::Invalid | Status::Unanswered)).count();
    let e = entries.iter().filter(|e| e.status == Status::Ungraded).count() + usize::from(!st.problems.is_empty());
    let tests = entries.len() + usize::from(!st.problems.is_empty());
    let mut s = format!(
        "  <testsuite name=\"{suite}\" tests=\"{tests}\" failures=\"{f}\" errors=\"{e}\">\n    <properties>\n      <property name=\"file\" value=\"{}\"/>\n      <property name=\"score\" value=\"{}\"/>\n      <property name=\"max_score\" value=\"{}\"/>\n    </properties>\n",
        xml(&st.file),
        num(st.score),
        num(st.max_score)
    );
    if !st.problems.is_empty() {
        s.push_str(&format!(
            "    <testcase classname=\"{suite}\" name=\"submission file\">\n      <error message=\"{}\"/>\n    </testcase>\n",
            xml(&st.problems.join("; "))
        ));
    }
    for en in entries {
        s.push_str(&format!("    <testcase classname=\"{suite}\" name=\"{}\">", xml(&en.id)));
        match en.status {
            Status::Correct => s.push_str("</testcase>\n"),
            Status::Ungraded => {
                s.push_str(&format!("\n      <error message=\"{}\"/>\n    </testcase>\n", xml(&en.message)));
            }
            other => s.push_str(&format!(
                "\n      <failure type=\"{}\" message=\"{}\"/>\n    </testcase>\n",
                other.word(),
                xml(&format!("{} / {}: {}", num(en.score), num(en.max_score), en.message))
            )),
        }
    }
    s.push_str("  </testsuite>\n");
    (s, tests, f, e)
}

impl Writer for Junit {
    fn begin(&mut self, _: &mut dyn Write, _: &Class) -> io::Result<()> {
        self.body = Some(tempfile::tempfile()?);
        Ok(())
    }

    fn student(&mut self, _: &mut dyn Write, st: &StudentReport) -> io::Result<()> {
        let (s, t, f, e) = suite(st);
        self.tests += t;
        self.failures += f;
        self.errors += e;
        match self.body.as_mut() {
            Some(b) => b.write_all(s.as_bytes()),
            None => Err(io::Error::other("the JUnit writer was not begun")),
        }
    }

    fn finish(&mut self, out: &mut dyn Write, _: &ClassSummary) -> io::Result<()> {
        write!(
            out,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"lagrange\" tests=\"{}\" failures=\"{}\" errors=\"{}\">\n",
            self.tests, self.failures, self.errors
        )?;
        if let Some(mut body) = self.body.take() {
            body.rewind()?;
            let mut buf = [0u8; 1 << 16];
            loop {
                let n = body.read(&mut buf)?;
                if n == 0 {
                    break;
                }
                out.write_all(&buf[..n])?;
            }
        }
        out.write_all(b"</testsuites>\n")
    }
}
