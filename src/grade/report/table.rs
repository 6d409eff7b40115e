//! The terminal table: a heading line per student, their problems and notes, one line per
//! graded exercise, and the class mean.

use super::{Class, Writer, copy_line, mean_percent, name, num};
use crate::grade::{ClassSummary, Status, StudentReport};
use crate::text::{clean, fit};
use std::io::{self, Write};

#[derive(Default)]
pub struct Table;

impl Writer for Table {
    fn begin(&mut self, out: &mut dyn Write, class: &Class) -> io::Result<()> {
        if let Some(a) = class.assignment {
            writeln!(out, "{} ({}), out of {} points", clean(&a.title), a.id, num(a.total()))?;
        }
        Ok(())
    }

    fn student(&mut self, out: &mut dyn Write, st: &StudentReport) -> io::Result<()> {
        if st.superseded {
            writeln!(out, "{} · {}: not graded", name(st), clean(&st.file))?;
            for p in &st.problems {
                writeln!(out, "  problem: {}", clean(p))?;
            }
            for n in &st.notes {
                writeln!(out, "  note: {}", clean(n))?;
            }
            return Ok(());
        }
        writeln!(
            out,
            "{} · {}: {} / {} ({}%)",
            name(st),
            clean(&st.file),
            num(st.score),
            num(st.max_score),
            num(st.percent)
        )?;
        for p in &st.problems {
            writeln!(out, "  problem: {}", clean(p))?;
        }
        for n in &st.notes {
            writeln!(out, "  note: {}", clean(n))?;
        }
        for e in &st.entries {
            let note = if e.status == Status::Correct { Default::default() } else { clean(&e.message) };
            let line = format!(
                "  {} {} {:>5}/{:<3} {note}",
                fit(&clean(&e.id), 32),
                fit(e.status.word(), 12),
                num(e.score),
                num(e.max_score)
            );
            writeln!(out, "{}", fit(&line, 110).trim_end())?;
            if !e.matches_variant_of.is_empty() {
                writeln!(out, "    ! {}", copy_line(&e.matches_variant_of))?;
            }
        }
        Ok(())
    }

    fn finish(&mut self, out: &mut dyn Write, summary: &ClassSummary) -> io::Result<()> {
        let (n, graded, mean) = mean_percent(summary);
        writeln!(out, "{n} submission file(s), {graded} graded, mean {}% of the graded", num(mean))
    }
}
