//! Plots: snapshots of every plot, and checks that the drawing is right, not just stable.

mod common;
use common::snapshot_settings;
use lagrange::plot::{Mode, render};
use lagrange::plots::{all, find};
use unicode_width::UnicodeWidthStr;

fn at(lines: &[String], row: usize, col: usize) -> Option<char> {
    lines.get(row).and_then(|l| l.chars().nth(col))
}

#[test]
fn every_plot_in_both_modes_and_two_sizes() {
    snapshot_settings().bind(|| {
        for spec in all() {
            let plot = spec.build_with(&[], true).unwrap_or_else(|e| panic!("{}: {e}", spec.name));
            for (w, h, mode, tag) in [
                (80, 24, Mode::Ascii, "ascii_80x24"),
                (120, 40, Mode::Ascii, "ascii_120x40"),
                (80, 24, Mode::Unicode, "unicode_80x24"),
            ] {
                let r = render(&plot, w, h, mode);
                assert_eq!(r.lines.len(), h, "{} {tag}: height", spec.name);
                assert!(r.lines.iter().all(|l| l.width() <= w), "{} {tag}: a line is too wide", spec.name);
                insta::assert_snapshot!(format!("plot_{}_{tag}", spec.name), r.lines.join("\n"));
            }
        }
    });
}

#[test]
fn ascii_mode_is_seven_bit_everywhere_titles_legends_and_labels_included() {
    // The plots' texts use the course's notation (θ̇, ω, ±, √, ²); plain mode spells it out.
    let mut spelled = 0;
    for spec in all() {
        let plot = spec.build_with(&[], true).unwrap();
        for (w, h) in [(80, 24), (120, 40), (40, 12)] {
            let r = render(&plot, w, h, Mode::Ascii);
            for (k, line) in r.lines.iter().enumerate() {
                assert!(line.is_ascii(), "{} at {w}x{h}, line {k}: {line:?}", spec.name);
            }
        }
        let unicode = render(&plot, 80, 24, Mode::Unicode);
        spelled += usize::from(unicode.lines.iter().any(|l| !l.is_ascii()));
    }
    // Most plots do carry non-ASCII text in Unicode mode, so the test exercises the spelling.
    assert!(spelled >= 10, "{spelled}");
}

#[test]
fn plain_mode_spells_symbols_out_and_cuts_with_three_dots() {
    let plot = find("pendulum").unwrap().build_with(&[], true).unwrap();
    let text = render(&plot, 80, 24, Mode::Ascii).lines.join("\n");
    let fancy = render(&plot, 80, 24, Mode::Unicode).lines.join("\n");
    assert!(fancy.contains('θ') && text.contains("theta"), "{text}");
    let narrow = render(&plot, 20, 12, Mode::Ascii);
    assert!(narrow.lines[0].ends_with("..."), "{:?}", narrow.lines[0]);
}

#[test]
fn any_size_from_40x12_renders_within_bounds_and_deterministically() {
    for spec in all() {
        let plot = spec.build_with(&[], true).unwrap();
        for (w, h) in [(40, 12), (41, 13), (57, 19), (200, 60)] {
            for mode in [Mode::Ascii, Mode::Unicode] {
                let r = render(&plot, w, h, mode);
                assert_eq!(r.lines.len(), h);
                assert!(r.lines.iter().all(|l| l.width() <= w), "{} {w}x{h}", spec.name);
            }
        }
        let again = spec.build_with(&[], true).unwrap();
        assert_eq!(render(&plot, 80, 24, Mode::Ascii).lines, render(&again, 80, 24, Mode::Ascii).lines);
    }
}

#[test]
fn the_separatrix_crosses_theta_zero_at_two_root_g_over_l() {
    for (g, l) in [(9.81f64, 1.0f64), (9.81, 0.5), (4.0, 2.0)] {
        let plot =
            find("pendulum").unwrap().build_with(&[format!("g={g}"), format!("l={l}"), "t=0".into()], true).unwrap();
        for (w, h) in [(80, 24), (200, 60)] {
            let r = render(&plot, w, h, Mode::Ascii);
            let f = r.frames[0];
            let col = f.col_of(0.0);
            let p_sep = 2.0 * (g / l).sqrt();
            for sign in [1.0, -1.0] {
                let row = f.row_of(sign * p_sep);
                // '#' on the expected row at θ = 0, give or take the row a contour segment
                // may straddle; and no '#' far from it in that column.
                let near = (row - 1..=row + 1).any(|k| at(&r.lines, k, col) == Some('#'));
                assert!(near, "g={g} l={l} {w}x{h}: no separatrix near row {row}:\n{}", r.lines.join("\n"));
            }
            let hashes: Vec<usize> = (f.top..f.top + f.height).filter(|&k| at(&r.lines, k, col) == Some('#')).collect();
            for r0 in &hashes {
                let ok = [1.0, -1.0].iter().any(|s: &f64| (*r0 as i64 - f.row_of(s * p_sep) as i64).abs() <= 1);
                assert!(ok, "stray separatrix cell at row {r0}");
            }
            assert_eq!(at(&r.lines, f.row_of(0.0), col), Some('o'), "centre");
            assert_eq!(at(&r.lines, f.row_of(0.0), f.left), Some('x'), "saddle at -π");
            assert_eq!(at(&r.lines, f.row_of(0.0), f.left + f.width - 1), Some('x'), "saddle at +π");
        }
    }
}

#[test]
fn the_oscillator_orbit_closes() {
    use lagrange::physics::ode::yoshida4;
    for w in [0.5, 2.0, 7.0] {
        let period = 2.0 * std::f64::consts::PI / w;
        let n = 400;
        let traj = yoshida4(|q: &[f64; 1]| [-w * w * q[0]], [1.0], [0.0], period / n as f64, n);
        let (q, p) = traj[n];
        // Yoshida-4 with 400 steps per period: the orbit closes to ~1e-8 relative.
        assert!((q[0] - 1.0).abs() < 1e-7 && p[0].abs() < 1e-7 * w, "ω={w}: ({}, {})", q[0], p[0]);
    }
}

#[test]
fn only_the_middle_axis_flips() {
    use lagrange::plots::mechanics::rigid_body_run;
    for i in [[1.0, 2.0, 3.0], [0.5, 0.9, 1.3], [2.0, 3.0, 4.5]] {
        for axis in 0..3 {
            let traj = rigid_body_run(i, axis, 1.0, 0.02, 60.0).unwrap();
            let flips = traj.windows(2).filter(|w| w[0][axis].signum() != w[1][axis].signum()).count();
            if axis == 1 {
                assert!(flips >= 2, "{i:?}: the middle axis should flip, flipped {flips} times");
            } else {
                assert_eq!(flips, 0, "{i:?}: axis {} should not flip", axis + 1);
                assert!(traj.iter().all(|w| w[axis] > 0.9), "{i:?}: spin about axis {} stays put", axis + 1);
            }
        }
    }
}

#[test]
fn the_kapitza_criterion_separates_stable_from_unstable_runs() {
    use lagrange::plots::mechanics::kapitza_run;
    let (g, l, a) = (9.81f64, 0.2f64, 0.02f64);
    // Threshold a²ω² = 2 g l: ω* = √(2gl)/a ≈ 99 1/s. Runs well on either side.
    let w_star = (2.0 * g * l).sqrt() / a;
    for factor in [1.5, 2.0, 3.0] {
        let (_, stable) = kapitza_run(g, l, a, w_star * factor, 0.1, 3.0).unwrap();
        assert!(stable, "ω = {factor}ω*: predicted stable");
    }
    for factor in [0.3, 0.6, 0.8] {
        let (_, stable) = kapitza_run(g, l, a, w_star * factor, 0.1, 3.0).unwrap();
        assert!(!stable, "ω = {factor}ω*: predicted unstable");
    }
    // And the plot says so in its title.
    let spec = find("kapitza").unwrap();
    assert!(spec.build_with(&[], true).unwrap().title.contains("stays up"));
    assert!(spec.build_with(&["omega=50".into()], true).unwrap().title.contains("falls"));
}

#[test]
fn bad_parameters_are_explained() {
    let cases = [
        ("pendulum", "l=-1", "must be positive"),
        ("kepler", "E=0.5", "negative"),
        ("kepler", "E=-5", "below the minimum"),
        ("chain", "n=1", "between 2 and 200"),
        ("legendre", "beta=1", "(1, 10]"),
        ("rigid-body", "I1=5", "increasing order"),
        ("pendulum", "nope=1", "no parameter 'nope'"),
        ("pendulum", "g=abc", "not a number"),
    ];
    for (name, param, want) in cases {
        let e = find(name).unwrap().build_with(&[param.to_string()], true).unwrap_err().to_string();
        assert!(e.contains(want), "{name} {param}: '{e}'");
    }
}

#[test]
fn the_levi_civita_grid_shows_the_delta_identity() {
    use lagrange::physics::tensor::{delta, for_each_assignment};
    let plot = find("levi-civita").unwrap().build_with(&[], true).unwrap();
    for (w, h) in [(80, 24), (120, 40)] {
        let r = render(&plot, w, h, Mode::Ascii);
        let f = r.frames[0];
        for_each_assignment(4, |x| {
            let (j, k, l, m) = (x[0], x[1], x[2], x[3]);
            let want = delta(j, l) * delta(k, m) - delta(j, m) * delta(k, l);
            let (col, row) = ((3 * (l - 1) + m) as f64, 10.0 - (3 * (j - 1) + k) as f64);
            let (cx, cy) = f.to_cell(col, row);
            let c = at(&r.lines, f.top + cy as usize, f.left + cx as usize);
            let expect = if want > 0.5 {
                '+'
            } else if want < -0.5 {
                '-'
            } else {
                '.'
            };
            assert_eq!(c, Some(expect), "j={j} k={k} l={l} m={m} at {w}x{h}");
        });
    }
}

#[test]
fn the_chain_hangs_from_its_poles_down_to_its_sag() {
    for (a, length) in [(1.0f64, 3.0f64), (0.5, 2.5), (1.5, 3.2)] {
        let c = lagrange::physics::catenary::catenary(a, length).unwrap();
        let plot = find("catenary").unwrap().build_with(&[format!("a={a}"), format!("length={length}")], true).unwrap();
        let r = render(&plot, 80, 24, Mode::Ascii);
        let f = r.frames[0];
        assert_eq!(at(&r.lines, f.row_of(-c.sag), f.col_of(0.0)), Some('v'), "a={a} L={length}: lowest point");
        for x in [-a, a] {
            assert_eq!(at(&r.lines, f.row_of(0.0), f.col_of(x)), Some('|'), "a={a} L={length}: pole at {x}");
        }
    }
}

#[test]
fn the_kapitza_potential_names_both_verdicts_and_they_agree_away_from_the_boundary() {
    for (alpha, beta, word) in [(0.2, 0.01, "stable"), (0.1, 0.02, "unstable"), (0.3, 0.002, "stable")] {
        let plot = find("kapitza-potential")
            .unwrap()
            .build_with(&[format!("a_over_l={alpha}"), format!("ratio2={beta}")], true)
            .unwrap();
        let legend = &plot.legend[0].1;
        assert!(legend.contains(&format!("averaged criterion says {word};")), "{legend}");
        assert!(legend.contains(&format!("Floquet: {word} ")), "{legend}");
    }
}

#[test]
fn the_cat_plot_reports_the_simulated_net_rotation() {
    let plot = find("cat").unwrap().build_with(&[], true).unwrap();
    let net = lagrange::physics::shape_cycle::net_rotation([1.0, 2.0, 3.0], 1.0, 0.3, 1.0, 1.0).unwrap();
    assert!(plot.title.contains(&lagrange::numbers::short(net)), "{} vs {net}", plot.title);
}

#[test]
fn the_torus_says_whether_the_orbit_closes_and_marks_the_amplitudes() {
    for (w1, w2, verdict) in
        [(1.0, 2.0, "closes (1:2)"), (2.0, 3.0, "closes (2:3)"), (1.0, 1.618, "no ratio p:q with q <= 12")]
    {
        let plot = find("torus").unwrap().build_with(&[format!("omega1={w1}"), format!("omega2={w2}")], true).unwrap();
        assert!(plot.title.ends_with(verdict), "{}", plot.title);
        let r = render(&plot, 80, 24, Mode::Ascii);
        let f = r.frames[1];
        // Amplitudes √(2J/ω) with the default actions J = (1, 0.5).
        let (a1, a2) = ((2.0f64 / w1).sqrt(), (1.0f64 / w2).sqrt());
        assert_eq!(at(&r.lines, f.row_of(0.0), f.col_of(a1)), Some('|'), "{w1}:{w2}");
        assert_eq!(at(&r.lines, f.row_of(a2), f.col_of(0.0)), Some('-'), "{w1}:{w2}");
    }
}

#[test]
fn the_nodding_top_turns_at_the_roots_of_its_energy_equation() {
    // Released at rest at cos θ0 = u0, the far turning point solves a²(u0 − u) = 2k(1 − u²)
    // with a = I3 ω3/I1, k = m g l/I1 (written out here, not taken from the core).
    for (i1, i3, mgl, w3, th0) in [(1.0, 0.5, 1.0, 5.0, 0.6), (2.0, 1.0, 0.5, 8.0, 1.2), (1.0, 0.8, 2.0, 4.0, 0.4)] {
        let args = [
            format!("I1={i1}"),
            format!("I3={i3}"),
            format!("mgl={mgl}"),
            format!("omega3={w3}"),
            format!("theta0={th0}"),
        ];
        let plot = find("nutation").unwrap().build_with(&args, true).unwrap();
        let (a, k, u0) = (i3 * w3 / i1, mgl / i1, f64::cos(th0));
        let d = (a * a - 4.0 * k * u0).powi(2) + 16.0 * k * k * (1.0 - u0 * u0);
        let far = ((a * a - d.sqrt()) / (4.0 * k)).acos();
        let tail = plot.title.rsplit(" and ").next().unwrap();
        let shown: f64 = tail.parse().unwrap_or_else(|_| panic!("{}", plot.title));
        assert!((shown - far).abs() < 1e-3 * far, "{} vs {far}", plot.title);
        assert!(plot.title.contains(&format!("between {} and", lagrange::numbers::short(th0))), "{}", plot.title);
    }
    let err = find("nutation").unwrap().build_with(&["theta0=0".into()], true).unwrap_err();
    assert!(err.to_string().contains("away from the vertical"), "{err}");
}

/// Every text of a plot: its title, the panels' titles and axis names, the legend.
fn texts(plot: &lagrange::plot::Plot) -> String {
    let mut out = vec![plot.title.clone()];
    for p in plot.rows.iter().flatten() {
        out.extend([p.title.clone(), p.x_name.clone(), p.y_name.clone()]);
    }
    for (g, m) in &plot.legend {
        out.extend([g.clone(), m.clone()]);
    }
    out.join("\n")
}

fn exercise_plot(id: &str, results: bool) -> String {
    let course = common::bundled();
    let ex = course.find(id).unwrap();
    let plot = lagrange::plots::for_exercise(ex, &ex.default_params(), results).unwrap().unwrap();
    texts(&plot)
}

/// Before an attempt a plot shows the dynamics but states no result: the tester's three
/// cases, whose legends gave the answer away, say it only with results.
#[test]
fn plots_state_results_only_when_asked() {
    for (id, result) in [
        ("2.10-eps-contract-two", "2 δ_km"),
        ("2.10-eps-delta", "δ_jl δ_km"),
        ("2.10-eps-delta", "−δ_jm δ_kl"),
        ("2.10-eps-contract-all", "trace 6"),
        ("2.15-kapitza-inverted", "criterion says stable"),
        ("2.15-kapitza-inverted", "Floquet: stable"),
        ("9.9-separatrix-energy", "E = m g l"),
        ("8.4-double-pendulum-modes", "(1, √2)"),
        ("13.2-unstable-axis", "middle axis"),
        ("7.5-radial-period", "T = 13.52"),
        ("3.4-catenary-sag", "sag = "),
        ("5.1-cat-net-rotation", "net rotation"),
        ("13.2-flip-interval", "flips every"),
        ("8.6-critical-damping", "critical γ = 2ω"),
        ("8.5-ring-of-three", "2√(k/m)"),
    ] {
        let before = exercise_plot(id, false);
        assert!(!before.contains(result), "{id}: '{result}' before results:\n{before}");
        let after = exercise_plot(id, true);
        assert!(after.contains(result), "{id}: '{result}' with results:\n{after}");
    }
}

/// No plot of any bundled exercise, before results, holds one of the exercise's accepted
/// answers (as a whole token, see `course::load::contains_token`), the right option of a
/// choice, or the value of a value answer at the exercise's numbers.
#[test]
fn no_exercise_plot_states_its_answer_before_results() {
    use lagrange::course::load::contains_token;
    use lagrange::models::Value;
    let course = common::bundled();
    for ex in course.exercises().filter(|e| e.spec.plot.is_some()) {
        let params = ex.default_params();
        let plot = lagrange::plots::for_exercise(ex, &params, false).unwrap().unwrap();
        let text = texts(&plot);
        for a in &ex.spec.examples.accept {
            let a = a.trim();
            if a.chars().filter(|c| !c.is_whitespace()).count() >= 3 && ex.kind().options().is_empty() {
                assert!(!contains_token(&text, a), "{}: the plot shows the answer '{a}':\n{text}", ex.id());
            }
        }
        if !ex.value_answer() {
            continue;
        }
        let samples = lagrange::course::sampling::samples(ex, &params).unwrap();
        match &samples.references[0] {
            Value::Choice(k) => {
                let o = ex.kind().options().iter().find(|o| &o.key == k).unwrap();
                for word in std::iter::once(&o.label).chain(&o.aliases).filter(|w| w.len() >= 3) {
                    assert!(!contains_token(&text, word), "{}: the plot says '{word}':\n{text}", ex.id());
                }
            }
            Value::Numbers(v) => {
                for x in v.iter().filter(|x| x.is_finite() && x.fract() != 0.0) {
                    let shown = lagrange::numbers::short(*x);
                    assert!(!contains_token(&text, &shown), "{}: the plot shows the value {shown}:\n{text}", ex.id());
                }
            }
        }
    }
}
