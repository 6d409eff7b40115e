//! Assignments: a graded piece of coursework as data (schema: `schemas/assignment.schema.json`).
//!
//! ```json
//! { "assignment": "hw1", "title": "Homework 1", "course_version": "2",
//!   "identity": "email", "reveal": "feedback", "due": "2027-02-01T23:59:00Z",
//!   "exercises": [ { "id": "1.3-pendulum-period-ratio", "points": 3 }, { "id": "2.10-eps-contract-all" } ] }
//! ```
//!
//! An assignment names exercises of the course (with their points, default the exercise's
//! own), the course version whose variants the students get, which identity seeds a
//! student's variant (`email`, `sid` or `name`: what the LMS knows the student by) and what
//! a student is shown of the checker's feedback (`reveal`). It is validated against the
//! course it is graded with: every problem is reported at once, with the field it is in.

use super::Course;
use crate::answer::Reveal;
use crate::clock::Timestamp;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Which identity seeds a student's variant and names them in reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Identity {
    /// The student's email address (Gradescope's `users[0].email`, Canvas's login).
    #[default]
    Email,
    /// The student id of the institution (Gradescope's `sid`, Canvas's SIS User ID).
    Sid,
    /// The student's name as the LMS writes it.
    Name,
}

impl Identity {
    pub fn name(self) -> &'static str {
        match self {
            Identity::Email => "email",
            Identity::Sid => "sid",
            Identity::Name => "name",
        }
    }

    /// Why `identity` cannot be one of this kind, if it cannot (an email needs an `@`).
    pub fn refuses(self, identity: &str) -> Option<String> {
        let id = identity.trim();
        if id.is_empty() {
            return Some(format!("the {} is empty", self.name()));
        }
        if self == Identity::Email && !id.contains('@') {
            return Some(format!(
                "'{}' is not an email address, and this assignment identifies students by email",
                crate::text::clean(id)
            ));
        }
        None
    }
}

/// The file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AssignmentFile {
    #[serde(rename = "$schema", default)]
    _schema: Option<String>,
    assignment: String,
    #[serde(default)]
    title: Option<String>,
    course_version: String,
    #[serde(default)]
    identity: Identity,
    #[serde(default)]
    reveal: Reveal,
    #[serde(default)]
    due: Option<String>,
    exercises: Vec<ItemFile>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ItemFile {
    id: String,
    #[serde(default)]
    points: Option<f64>,
}

/// One exercise of an assignment, with its points.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    pub id: String,
    pub points: f64,
}

/// A validated assignment.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// Short id (`hw1`): names submissions and the gradebook column when there is no title.
    pub id: String,
    pub title: String,
    pub course_version: String,
    pub identity: Identity,
    pub reveal: Reveal,
    pub due: Option<Timestamp>,
    pub items: Vec<Item>,
}

/// Most exercises one assignment may hold.
pub const MAX_ITEMS: usize = 1000;
/// Most bytes read from an assignment file.
pub const MAX_BYTES: u64 = 1 << 20;

impl Assignment {
    /// The points the assignment is out of.
    pub fn total(&self) -> f64 {
        self.items.iter().map(|i| i.points).sum()
    }

    /// The position of an exercise in the assignment.
    pub fn position(&self, id: &str) -> Option<usize> {
        self.items.iter().position(|i| i.id == id)
    }

    /// Reads and validates an assignment file against the course.
    pub fn load(path: &Path, course: &Course) -> Result<Assignment, String> {
        let bytes = crate::files::read_regular(path, MAX_BYTES)
            .map_err(|e| format!("cannot read the assignment {}: {e}", path.display()))?;
        let text =
            std::str::from_utf8(&bytes).map_err(|_| format!("the assignment {} is not UTF-8 text", path.display()))?;
        Assignment::parse(text, course).map_err(|problems| {
            let shown = path.display();
            problems.iter().map(|p| format!("{shown}: {p}")).collect::<Vec<_>>().join("\n")
        })
    }

    /// Parses and validates an assignment; every problem is returned at once.
    pub fn parse(text: &str, course: &Course) -> Result<Assignment, Vec<String>> {
        let text = text.strip_prefix('\u{FEFF}').unwrap_or(text);
        let file: AssignmentFile = serde_json::from_str(text).map_err(|e| {
            let what = e.to_string();
            let what = what.rsplit_once(" at line ").map_or(what.as_str(), |(w, _)| w).to_string();
            vec![format!("line {}, column {}: {what}", e.line(), e.column())]
        })?;
        let mut errs = Vec::new();
        let printable = |s: &str| !s.chars().any(crate::text::is_unsafe);
        let id = file.assignment.trim().to_string();
        if id.is_empty()
            || id.len() > 64
            || !id.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        {
            errs.push(format!(
                "assignment: '{}' must be a short id of letters, digits, '-', '_' or '.' (e.g. hw1)",
                crate::text::clean(&id)
            ));
        }
        let title = file.title.as_deref().map(str::trim).filter(|t| !t.is_empty()).unwrap_or(&id).to_string();
        if !printable(&title) {
            errs.push("title: contains a control character".into());
        } else if title.chars().count() > 200 {
            errs.push("title: at most 200 characters".into());
        }
        if file.course_version != course.version {
            errs.push(format!(
                "course_version: this assignment is for course version \"{}\", but the course loaded is version \"{}\" \
                 (its students' numbers would differ); grade it with the course it was handed out with",
                crate::text::clean(&file.course_version),
                course.version
            ));
        }
        let due = match file.due.as_deref().map(Timestamp::parse) {
            Some(Ok(t)) => Some(t),
            Some(Err(e)) => {
                errs.push(format!("due: {e}"));
                None
            }
            None => None,
        };
        if file.exercises.is_empty() {
            errs.push("exercises: an assignment needs at least one exercise".into());
        }
        if file.exercises.len() > MAX_ITEMS {
            errs.push(format!("exercises: at most {MAX_ITEMS}"));
        }
        let mut items: Vec<Item> = Vec::new();
        for (k, it) in file.exercises.iter().enumerate() {
            let at = format!("exercises[{k}]");
            let Some(ex) = course.find(&it.id) else {
                let similar = course.similar_ids(&it.id);
                let hint = if similar.is_empty() {
                    " (see `lagrange list`)".to_string()
                } else {
                    format!("; did you mean {}?", similar.join(", "))
                };
                errs.push(format!("{at}.id: no exercise '{}' in the course{hint}", crate::text::clean(&it.id)));
                continue;
            };
            if items.iter().any(|i| i.id == it.id) {
                errs.push(format!("{at}.id: {} is listed twice", it.id));
                continue;
            }
            let points = it.points.unwrap_or_else(|| ex.points());
            if !(points.is_finite() && (0.0..=1000.0).contains(&points)) {
                errs.push(format!("{at}.points: must be a number from 0 to 1000"));
                continue;
            }
            items.push(Item { id: it.id.clone(), points });
        }
        if errs.is_empty() && items.iter().all(|i| i.points == 0.0) {
            errs.push("exercises: the assignment is worth 0 points (give some exercise points)".into());
        }
        if !errs.is_empty() {
            return Err(errs);
        }
        Ok(Assignment {
            id,
            title,
            course_version: file.course_version,
            identity: file.identity,
            reveal: file.reveal,
            due,
            items,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn course() -> Course {
        crate::course::bundled().course
    }

    #[test]
    fn a_well_formed_assignment_is_read_with_its_defaults() {
        let c = course();
        let text = format!(
            r#"{{"assignment": "hw1", "course_version": "{}", "exercises": [{{"id": "2.10-eps-contract-all", "points": 3}}, {{"id": "2.10-delta-trace"}}]}}"#,
            c.version
        );
        let a = Assignment::parse(&text, &c).unwrap();
        assert_eq!(a.title, "hw1");
        assert_eq!((a.identity, a.reveal), (Identity::Email, Reveal::Feedback));
        assert_eq!(a.items[0].points, 3.0);
        assert_eq!(a.items[1].points, c.find("2.10-delta-trace").unwrap().points());
        assert_eq!(a.total(), 3.0 + a.items[1].points);
    }

    #[test]
    fn every_problem_is_reported_with_its_field() {
        let c = course();
        let text = r#"{"assignment": "hw 1", "course_version": "0", "due": "tomorrow",
            "exercises": [{"id": "2.10-eps-contract-al"}, {"id": "2.10-delta-trace", "points": -1}]}"#;
        let errs = Assignment::parse(text, &c).unwrap_err();
        let all = errs.join("\n");
        for want in [
            "assignment:",
            "course_version:",
            "due:",
            "exercises[0].id",
            "did you mean 2.10-eps-contract-all",
            "exercises[1].points",
        ] {
            assert!(all.contains(want), "{want} in {all}");
        }
        let errs =
            Assignment::parse(r#"{"assignment": "hw1", "course_version": "2", "exercise": []}"#, &c).unwrap_err();
        assert!(errs[0].contains("unknown field `exercise`"), "{errs:?}");
    }

    #[test]
    fn identities_of_the_wrong_kind_are_refused() {
        assert!(Identity::Email.refuses("ada").is_some());
        assert!(Identity::Email.refuses(" ada@uni.edu ").is_none());
        assert!(Identity::Sid.refuses("s123").is_none());
        assert!(Identity::Name.refuses("  ").is_some());
    }
}
