//! Variants stay reproducible: a student's numbers are a function of the course version, so
//! a change to what draws them (a parameter's name, order, default, range, step or values, an
//! exercise's `require_positive` rules, or a model change that alters which draws are kept)
//! must come with a new `course_version` in `exercises/course.json`. `tests/fixtures/variants-lock.json` records a fingerprint of
//! those specs per exercise for the current version; this test fails when one changed under
//! the same version, and when exercises were added or removed without refreshing the lock.
//!
//! To refresh it (after bumping the version, or after adding exercises):
//! `LAGRANGE_UPDATE_VARIANT_LOCK=1 cargo test --test variant_lock`.

mod common;

use lagrange::course::Exercise;
use lagrange::course::variant::params_for;
use lagrange::rng::fnv1a64;
use std::collections::BTreeMap;

const LOCK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/variants-lock.json");

/// What the variant draw reads of an exercise, and the draws themselves for three fixed
/// students (which also see the reference and the model: a draw is kept only when the
/// reference can be computed), hashed: FNV-1a 64 of the JSON.
fn fingerprint(ex: &Exercise, version: &str) -> String {
    let params: Vec<serde_json::Value> =
        ex.spec.params.iter().map(|p| serde_json::json!([p.name, p.default, p.range, p.step, p.values])).collect();
    let draws: Vec<Vec<f64>> = ["lock-a", "lock-b", "lock-c"].iter().map(|s| params_for(ex, version, s)).collect();
    let v = serde_json::json!({ "params": params, "require_positive": ex.spec.require_positive, "draws": draws });
    format!("{:016x}", fnv1a64(v.to_string().as_bytes()))
}

#[derive(serde::Serialize, serde::Deserialize)]
struct Lock {
    course_version: String,
    exercises: BTreeMap<String, String>,
}

#[test]
fn parameter_specs_change_only_with_a_new_course_version() {
    let course = common::bundled();
    let now: BTreeMap<String, String> =
        course.exercises().map(|e| (e.id().to_string(), fingerprint(e, &course.version))).collect();
    if std::env::var_os("LAGRANGE_UPDATE_VARIANT_LOCK").is_some() {
        let lock = Lock { course_version: course.version.clone(), exercises: now };
        std::fs::write(LOCK, serde_json::to_string_pretty(&lock).unwrap() + "\n").unwrap();
        return;
    }
    let refresh = "refresh it with `LAGRANGE_UPDATE_VARIANT_LOCK=1 cargo test --test variant_lock`";
    let lock: Lock = serde_json::from_str(&std::fs::read_to_string(LOCK).expect("the variant lock"))
        .expect("tests/fixtures/variants-lock.json is a valid lock");
    assert_eq!(
        lock.course_version, course.version,
        "the lock records course_version {}, course.json says {}: {refresh}",
        lock.course_version, course.version
    );
    let changed: Vec<&String> =
        now.iter().filter(|(id, fp)| lock.exercises.get(*id).is_some_and(|l| l != *fp)).map(|(id, _)| id).collect();
    assert!(
        changed.is_empty(),
        "the parameters of {changed:?} changed under course_version {}: every student's numbers for them would \
         change. Bump course_version in exercises/course.json, then {refresh}",
        course.version
    );
    let added: Vec<&String> = now.keys().filter(|id| !lock.exercises.contains_key(*id)).collect();
    let removed: Vec<&String> = lock.exercises.keys().filter(|id| !now.contains_key(*id)).collect();
    assert!(added.is_empty() && removed.is_empty(), "exercises added {added:?}, removed {removed:?}: {refresh}");
}

#[test]
fn the_fingerprint_sees_every_field_that_draws_a_variant() {
    let course = common::bundled();
    let ex = course.find("9.2-legendre-power").unwrap();
    let base = fingerprint(ex, "1");
    let mutations: [fn(&mut lagrange::course::schema::ParamSpec); 5] = [
        |p| p.range[1] += 0.5,
        |p| p.step = Some(p.step.unwrap_or(0.1) * 2.0),
        |p| p.values = Some(vec![1.5, 2.0]),
        |p| p.default += 0.25,
        |p| p.name.push('x'),
    ];
    for (k, m) in mutations.iter().enumerate() {
        let mut changed = ex.clone();
        m(&mut changed.spec.params[0]);
        assert_ne!(fingerprint(&changed, "1"), base, "mutation {k} went unnoticed");
    }
    let mut ruled = ex.clone();
    ruled.spec.require_positive.push("beta - 1.5".into());
    assert_ne!(fingerprint(&ruled, "1"), base);
    // The label is only how the prompt names it: no new version needed.
    let mut relabelled = ex.clone();
    relabelled.spec.params[0].label = Some("b".into());
    assert_eq!(fingerprint(&relabelled, "1"), base);
}
