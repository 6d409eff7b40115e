//! The sample design covers every variable's range: for every bundled exercise, at its
//! default parameters and at 20 students' variants, every interval of 10 % of each
//! variable's range (log range where log-scaled) holds a sample point. Where constraints
//! couple the variables (`I1 < I2 < I3`), the intervals that count are those the
//! constraints leave room in: holding at least 0.5 % of 20,000 random feasible points.

mod common;

use lagrange::course::Exercise;
use lagrange::course::sampling::{at_share, samples, share_of};
use lagrange::course::variant::params_for;
use lagrange::rng::SplitMix64;

const WINDOW: f64 = 0.10;

/// Per variable, the share of feasible random points in each 1 % bin of its range.
fn feasible_mass(ex: &Exercise, params: &[f64]) -> Vec<Vec<f64>> {
    let vars = &ex.spec.variables;
    let mut rng = SplitMix64::from_text(ex.id());
    let mut bins = vec![vec![0.0; 100]; vars.len()];
    let mut kept = 0.0f64;
    for _ in 0..20_000 {
        let u: Vec<f64> = vars.iter().map(|_| rng.next_f64()).collect();
        let x: Vec<f64> = vars.iter().zip(&u).map(|(v, &u)| at_share(v.range, v.scale, u)).collect();
        if ex.constraints_hold(params, &x) {
            kept += 1.0;
            for (j, u) in u.iter().enumerate() {
                bins[j][((u * 100.0) as usize).min(99)] += 1.0;
            }
        }
    }
    bins.iter().map(|b| b.iter().map(|c| c / kept.max(1.0)).collect()).collect()
}

#[test]
fn every_tenth_of_every_range_holds_a_sample() {
    let course = common::bundled();
    let mut worst = (0.0, String::new());
    let mut measured = 0;
    for ex in course.exercises() {
        let vars = &ex.spec.variables;
        if vars.is_empty() || !matches!(ex.kind().plan(), lagrange::answer::Plan::Sample) {
            continue;
        }
        let mut param_sets = vec![ex.default_params()];
        param_sets.extend((0..20).map(|k| params_for(ex, "coverage", &format!("student{k}"))));
        for params in &param_sets {
            let s = samples(ex, params).unwrap_or_else(|e| panic!("{}: {e}", ex.id()));
            // Without constraints every 1 % of a range holds 1 % of the feasible points.
            let mass = if ex.spec.require_positive.is_empty() {
                vec![vec![0.01; 100]; vars.len()]
            } else {
                feasible_mass(ex, params)
            };
            for (j, v) in vars.iter().enumerate() {
                let shares: Vec<f64> = s.points.iter().map(|p| share_of(v.range, v.scale, p[j])).collect();
                assert!(shares.iter().all(|u| (0.0..=1.0).contains(u)), "{} {}: {shares:?}", ex.id(), v.name);
                measured += 1;
                // Windows [a, a + 10 %] at every 1 %: the ones with feasible room must hold a sample.
                for a in 0..=90 {
                    let (lo, hi) = (a as f64 / 100.0, a as f64 / 100.0 + WINDOW);
                    let room: f64 = mass[j][a..a + 10].iter().sum();
                    let held = shares.iter().any(|u| (lo..=hi).contains(u));
                    if room >= 0.005 && !held {
                        panic!(
                            "{} variable {} at {params:?}: no sample in [{lo:.2}, {hi:.2}] of its range",
                            ex.id(),
                            v.name
                        );
                    }
                }
                let mut sorted = shares.clone();
                sorted.sort_by(f64::total_cmp);
                let gap = sorted
                    .windows(2)
                    .map(|w| w[1] - w[0])
                    .fold(sorted[0].max(1.0 - sorted[sorted.len() - 1]), f64::max);
                if gap > worst.0 {
                    worst = (gap, format!("{} variable {}", ex.id(), v.name));
                }
            }
        }
    }
    eprintln!("{measured} (exercise, variant, variable) cases; largest empty share {:.4} ({})", worst.0, worst.1);
    assert!(measured > 100, "only {measured} cases measured");
}

#[test]
fn unconstrained_ranges_have_no_gap_of_a_tenth() {
    let course = common::bundled();
    for ex in course.exercises().filter(|e| e.spec.require_positive.is_empty()) {
        if ex.spec.variables.is_empty() || !matches!(ex.kind().plan(), lagrange::answer::Plan::Sample) {
            continue;
        }
        let s = samples(ex, &ex.default_params()).unwrap();
        for (j, v) in ex.spec.variables.iter().enumerate() {
            let mut u: Vec<f64> = s.points.iter().map(|p| share_of(v.range, v.scale, p[j])).collect();
            u.sort_by(f64::total_cmp);
            assert!(u[0] < 0.02 && u[u.len() - 1] > 0.98, "{} {}: ends not probed: {u:?}", ex.id(), v.name);
            let gap = u.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
            assert!(gap < 0.098, "{} {}: gap {gap}", ex.id(), v.name);
        }
    }
}

#[test]
fn the_design_is_deterministic() {
    let course = common::bundled();
    for ex in course.exercises() {
        let p = ex.default_params();
        assert_eq!(samples(ex, &p).ok(), samples(ex, &p).ok(), "{}", ex.id());
    }
}

mod bump {
    use super::*;
    use lagrange::answer::feedback::{Diagnosis, diagnose};
    use proptest::prelude::*;

    /// A smooth bump of height 1 on `[c − w, c + w]`, zero outside: (1 − ((u − c)/w)²)².
    fn bump(u: f64, c: f64, w: f64) -> f64 {
        let x = (u - c) / w;
        if x.abs() < 1.0 { (1.0 - x * x).powi(2) } else { 0.0 }
    }

    type Memo = std::collections::HashMap<(String, u32), (lagrange::course::sampling::Samples, Vec<Vec<f64>>)>;

    thread_local! {
        static COURSE: lagrange::course::Course = common::bundled();
        /// Samples and feasible mass per (exercise, student), computed once.
        static MEMO: std::cell::RefCell<Memo> = Default::default();
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

        /// The reference plus a bump of 1 % of its scale on a random 12 % of one variable's
        /// range is always rejected, for every bundled formula exercise and variant, wherever
        /// the constraints leave room for the bump (0.5 % of feasible points, as above).
        #[test]
        fn a_wrong_answer_on_twelve_percent_of_a_range_is_rejected(
            pick in 0usize..1000, var in 0usize..8, start in 0.0f64..0.88, student in 0u32..10,
        ) {
            COURSE.with(|course| {
                let formulas: Vec<&Exercise> = course
                    .exercises()
                    .filter(|e| e.kind().name() == "formula" && !e.spec.variables.is_empty())
                    .collect();
                assert!(formulas.len() >= 5, "{} formula exercises", formulas.len());
                let ex = formulas[pick % formulas.len()];
                let j = var % ex.spec.variables.len();
                let v = &ex.spec.variables[j];
                let params = params_for(ex, "bump", &format!("s{student}"));
                let (lo, width) = (start, 0.12);
                let (s, mass) = MEMO.with(|m| {
                    m.borrow_mut()
                        .entry((ex.id().to_string(), student))
                        .or_insert_with(|| {
                            let mass = if ex.spec.require_positive.is_empty() {
                                vec![vec![0.01; 100]; ex.spec.variables.len()]
                            } else {
                                feasible_mass(ex, &params)
                            };
                            (samples(ex, &params).unwrap(), mass)
                        })
                        .clone()
                });
                let a = (lo * 100.0).ceil() as usize;
                let room: f64 = mass[j][a.min(99)..((lo + width) * 100.0).floor() as usize].iter().sum();
                if room < 0.005 {
                    return;
                }
                let want: Vec<f64> = s.references.iter().map(|r| r.numbers()[0]).collect();
                // A reference that vanishes everywhere ({J_z, x·p} = 0) is bumped by 0.01 outright.
                let scale = want.iter().filter(|w| w.is_finite()).fold(0.0f64, |m, w| m.max(w.abs()));
                let scale = if scale > 0.0 { scale } else { 1.0 };
                let got: Vec<f64> = s
                    .points
                    .iter()
                    .zip(&want)
                    .map(|(p, w)| w + 1e-2 * scale * bump(share_of(v.range, v.scale, p[j]), lo + width / 2.0, width / 2.0))
                    .collect();
                let d = diagnose(&got, &want, ex.tolerance);
                assert_ne!(d, Diagnosis::Correct, "{} variable {} bump on [{lo:.3}, {:.3}] at {params:?} passed", ex.id(), v.name, lo + width);
            });
        }
    }
}
