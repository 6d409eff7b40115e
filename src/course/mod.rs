//! The course as data: chapter files → validated exercises bound to reference models.
//!
//! `schema` is the JSON form, `load` validates it and builds each exercise's model
//! (`crate::models`), `sampling` draws the points an answer is compared at, `variant`
//! gives each student their own parameters, and `check` judges an answer.

pub mod assignment;
mod check;
pub mod dimensions;
pub mod exercise;
pub mod load;
pub mod sampling;
pub mod schema;
pub mod variant;

pub use assignment::{Assignment, Identity};
pub use check::{check, check_prepared, check_summary, check_with};
pub use exercise::Exercise;
pub use load::{Loaded, Problem};

/// The chapter files compiled into the binary (see build.rs), as (file name, contents).
pub static BUNDLED: &[(&str, &str)] = include!(concat!(env!("OUT_DIR"), "/bundled_exercises.rs"));

#[derive(Debug, Clone)]
pub struct Chapter {
    pub number: String,
    pub title: String,
    pub exercises: Vec<Exercise>,
}

/// "Chapter 5", or "Appendix A" for a lettered chapter, as headings name it.
pub fn chapter_label(number: &str) -> String {
    if number.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
        format!("Appendix {number}")
    } else {
        format!("Chapter {number}")
    }
}

#[derive(Debug, Clone, Default)]
pub struct Course {
    /// The version variants are drawn for (`course_version` in `course.json`): changing a
    /// parameter's range, step or values changes every student's numbers, so it must be
    /// bumped then (a test holds the bundled course to that).
    pub version: String,
    pub chapters: Vec<Chapter>,
    /// The mechanical systems of `systems.json`, by name (the lab's presets).
    pub systems: crate::models::Systems,
}

impl Course {
    pub fn find(&self, id: &str) -> Option<&Exercise> {
        self.exercises().find(|e| e.id() == id)
    }

    pub fn exercises(&self) -> impl Iterator<Item = &Exercise> {
        self.chapters.iter().flat_map(|c| c.exercises.iter())
    }

    /// Ids close to `id`, for "did you mean" messages. Bounded work whatever `id` is: a
    /// long id (a hostile submission's key) gets no suggestions.
    pub fn similar_ids(&self, id: &str) -> Vec<&str> {
        use crate::expr::names::{MAX_SUGGESTED_LEN, edit_distance_within};
        if id.is_empty() || id.len() > MAX_SUGGESTED_LEN {
            return Vec::new();
        }
        let mut scored: Vec<(usize, &str)> = self
            .exercises()
            .filter_map(|e| {
                let other = e.id();
                edit_distance_within(id, other, 4)
                    .or_else(|| (other.contains(id) || id.contains(other)).then_some(5))
                    .map(|d| (d, other))
            })
            .collect();
        scored.sort();
        scored.into_iter().take(3).map(|(_, s)| s).collect()
    }
}

/// The bundled exercises with every `forbid` list dropped: for the hostile-input tests and
/// benchmarks, which must see ε answers expanded and evaluated in full rather than refused
/// up front by 2.10-eps-delta's rule.
pub fn bundled_without_forbid() -> Loaded {
    let sources: Vec<(String, String)> = BUNDLED
        .iter()
        .map(|(name, text)| (format!("exercises/{name}"), text.replace(r#""forbid": ["eps"],"#, "")))
        .collect();
    load::load_sources(&sources)
}

/// The exercises bundled with the binary.
pub fn bundled() -> Loaded {
    let sources: Vec<(String, String)> =
        BUNDLED.iter().map(|(name, text)| (format!("exercises/{name}"), text.to_string())).collect();
    load::load_sources(&sources)
}
