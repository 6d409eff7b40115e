//! Every exercise of the bundled course as a student first meets it: its fresh TUI screen
//! at 80×24 and its `lagrange show` text, one snapshot per chapter (generated here, so a
//! new exercise adds to its chapter's snapshot rather than needing a test of its own).

mod common;
use common::{app, open, screen_text, snapshot_settings};

#[test]
fn every_exercise_screen_and_show_text_per_chapter() {
    let course = common::bundled();
    snapshot_settings().bind(|| {
        for chapter in &course.chapters {
            let mut out = String::new();
            for ex in &chapter.exercises {
                let mut a = app(80, 24);
                open(&mut a, ex.id());
                out.push_str(&format!("=== {} · screen (80×24, fresh)\n", ex.id()));
                out.push_str(&screen_text(&a));
                out.push_str(&format!("=== {} · lagrange show\n", ex.id()));
                out.push_str(&lagrange::cli::show_text(&course, ex));
                out.push('\n');
            }
            insta::assert_snapshot!(format!("course_chapter_{}", chapter.number), out);
        }
    });
}
