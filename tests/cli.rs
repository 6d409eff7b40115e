//! The CLI's text and JSON output, snapshotted, and its exit codes.

mod common;
use common::snapshot_settings;
use insta_cmd::{assert_cmd_snapshot, get_cargo_bin};
use std::process::Command;

fn lagrange(dir: &tempfile::TempDir) -> Command {
    let mut c = Command::new(get_cargo_bin("lagrange"));
    // A relative path inside the temp dir keeps snapshot metadata free of random paths.
    c.current_dir(dir.path()).env("LAGRANGE_PROGRESS", "progress.json");
    c.env_remove("LAGRANGE_EXERCISES");
    c
}

#[test]
fn list_show_check_outputs() {
    let dir = tempfile::tempdir().unwrap();
    snapshot_settings().bind(|| {
        // Whole-course listings use the frozen fixture course, so new exercises do not
        // rewrite them; copied next to the progress file so the path in the snapshot is
        // relative.
        common::copy_fixture(&dir.path().join("course"));
        assert_cmd_snapshot!("cli_list", lagrange(&dir).env("LAGRANGE_EXERCISES", "course").arg("list"));
        assert_cmd_snapshot!(
            "cli_list_json",
            lagrange(&dir).env("LAGRANGE_EXERCISES", "course").args(["list", "--json"])
        );
        assert_cmd_snapshot!("cli_show_modes", lagrange(&dir).args(["show", "8.4-double-pendulum-modes"]));
        assert_cmd_snapshot!("cli_show_choice", lagrange(&dir).args(["show", "13.2-unstable-axis"]));
        assert_cmd_snapshot!("cli_show_json", lagrange(&dir).args(["show", "9.2-legendre-power", "--json"]));
        assert_cmd_snapshot!(
            "cli_check_correct",
            lagrange(&dir).args(["check", "2.10-eps-delta", "δ(j,l)δ(k,m) − δ(j,m)δ(k,l)"])
        );
        assert_cmd_snapshot!("cli_check_wrong", lagrange(&dir).args(["check", "9.2-legendre-power", "abs(p)^(3/2)/3"]));
        assert_cmd_snapshot!(
            "cli_check_invalid",
            lagrange(&dir).args(["check", "8.4-double-pendulum-frequencies", "(g/l)(2-√2), 2gl"])
        );
        assert_cmd_snapshot!(
            "cli_check_json",
            lagrange(&dir).args(["check", "8.4-double-pendulum-modes", "1, -sqrt(2)", "--json"])
        );
        assert_cmd_snapshot!(
            "cli_check_json_formula",
            lagrange(&dir).args(["check", "13.2-growth-rate", "omega0 sqrt((I3-I2)/I1)", "--json"])
        );
        assert_cmd_snapshot!(
            "cli_check_json_index",
            lagrange(&dir).args(["check", "2.10-eps-contract-two", "3 delta(k,m)", "--json"])
        );
        assert_cmd_snapshot!("cli_check_unknown_id", lagrange(&dir).args(["check", "9.2-legendre-powr", "1"]));
        assert_cmd_snapshot!(
            "cli_check_bad_param",
            lagrange(&dir).args(["check", "9.2-legendre-power", "1", "--param", "gamma=2"])
        );
    });
}

fn code(c: &mut Command) -> i32 {
    c.output().expect("run lagrange").status.code().expect("exit code")
}

#[test]
fn exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    assert_eq!(code(lagrange(&dir).args(["check", "2.10-eps-contract-all", "6"])), 0);
    assert_eq!(code(lagrange(&dir).args(["check", "2.10-eps-contract-all", "7"])), 1);
    assert_eq!(code(lagrange(&dir).args(["check", "2.10-eps-contract-all", "6 +"])), 2);
    assert_eq!(code(lagrange(&dir).args(["check", "no-such-id", "6"])), 2);
    assert_eq!(code(lagrange(&dir).args(["check", "9.2-legendre-power", "-2/3 abs(p)^(3/2)"])), 1);
    assert_eq!(code(lagrange(&dir).args(["check", "9.2-legendre-power", "3/4 abs(p)^(4/3)", "--param", "beta=4"])), 0);
    assert_eq!(code(lagrange(&dir).args(["check", "9.2-legendre-power", "1", "--param", "beta=40"])), 2);
    assert_eq!(code(lagrange(&dir).args(["show", "nope"])), 2);
    assert_eq!(code(lagrange(&dir).args(["validate"])), 0);
    assert_eq!(code(lagrange(&dir).args(["bogus"])), 2);
}

#[test]
fn the_tui_refuses_a_non_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let out = lagrange(&dir).stdin(std::process::Stdio::null()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("needs a terminal"), "{err}");
    assert_eq!(err.lines().count(), 1);
}

#[test]
fn plot_command() {
    let dir = tempfile::tempdir().unwrap();
    snapshot_settings().bind(|| {
        assert_cmd_snapshot!("cli_plot_list", lagrange(&dir).arg("plot"));
        assert_cmd_snapshot!(
            "cli_plot_pendulum_60x20",
            lagrange(&dir).args(["plot", "pendulum", "--width", "60", "--height", "20"])
        );
        assert_cmd_snapshot!("cli_plot_bad_size", lagrange(&dir).args(["plot", "pendulum", "--width", "20"]));
        assert_cmd_snapshot!("cli_plot_bad_param", lagrange(&dir).args(["plot", "kepler", "--param", "E=1"]));
    });
}

#[test]
fn help_teaches_by_example() {
    snapshot_settings().bind(|| {
        let dir = tempfile::tempdir().unwrap();
        assert_cmd_snapshot!("cli_help", lagrange(&dir).arg("--help"));
        assert_cmd_snapshot!("cli_help_check", lagrange(&dir).args(["check", "--help"]));
    });
}

#[test]
fn the_lab_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    snapshot_settings().bind(|| {
        assert_cmd_snapshot!("cli_lab_list", lagrange(&dir).args(["lab", "--list"]));
        assert_cmd_snapshot!(
            "cli_lab_double_pendulum_json",
            lagrange(&dir).args(["lab", "double-pendulum", "--state", "theta1=0.3,theta2=-0.2,dtheta1=0.1", "--json"])
        );
        assert_cmd_snapshot!(
            "cli_lab_bead_on_hoop_json",
            lagrange(&dir).args(["lab", "bead-on-hoop", "--equilibrium", "theta=1", "--evolve", "5", "--json"])
        );
        assert_cmd_snapshot!(
            "cli_lab_pendulum_plot",
            lagrange(&dir).args(["lab", "pendulum", "--evolve", "3", "--plot"])
        );
        assert_cmd_snapshot!("cli_lab_bad_formula", lagrange(&dir).args(["lab", "--lagrangian", "dx^2/2 - k x^^2"]));
        assert_cmd_snapshot!("cli_show_lagrangian", lagrange(&dir).args(["show", "8.4-double-pendulum-lagrangian"]));
    });
    let json = |args: &[&str]| -> serde_json::Value {
        let out = lagrange(&dir).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    // The pendulum over --evolve 100 keeps its energy to better than 1e-8 (the default step).
    let p = json(&["lab", "pendulum", "--state", "theta=2", "--evolve", "100", "--json"]);
    assert!(p["max_energy_error"].as_f64().unwrap() < 1e-8, "{}", p["max_energy_error"]);
    for key in ["accelerations", "momenta", "energy", "cyclic", "equilibrium", "hamiltonian", "final_state"] {
        assert!(p.get(key).is_some(), "{key}");
    }
    for key in ["q", "M", "K", "omega2", "modes", "stable"] {
        assert!(p["equilibrium"].get(key).is_some(), "{key}");
    }
    // Errors are exit 2 with a message: an integration a singular mass matrix does not
    // allow, no equilibrium near a guess.
    for args in [
        vec!["lab", "--lagrangian", "(dx + dy)^2/2 - x^2 - y^2", "--evolve", "1"],
        vec!["lab", "central-potential", "--equilibrium", "r=1"],
        vec!["lab", "no-such-preset"],
        vec!["lab", "pendulum", "--state", "phi=1"],
    ] {
        let out = lagrange(&dir).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
    }
}

/// Numbers echoed in an error are written as the tool writes numbers (`1e308`), never as
/// Rust's 309-digit integer.
#[test]
fn huge_numbers_are_echoed_in_the_tools_format() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let out = lagrange(&dir).args(args).output().unwrap();
        (String::from_utf8_lossy(&out.stdout).to_string(), String::from_utf8_lossy(&out.stderr).to_string())
    };
    let cases: [(&[&str], &str); 6] = [
        (&["check", "9.2-legendre-power", "1", "--param", "beta=1e308"], "--param beta=1e308 is outside"),
        (&["check", "9.2-legendre-power", "1", "--param", "beta=-1e308"], "beta=-1e308 is outside"),
        (&["lab", "pendulum", "--evolve", "1e308"], "--evolve 1e308 must be"),
        (&["grade", "nothing-here", "--fail-under", "1e308"], "1e308 is not a percentage"),
        (&["plot", "kepler", "--param", "E=1e300"], "E = 1e300 must be negative"),
        (&["plot", "kepler", "--param", "mu=-1e300"], "mu = -1e300 must be positive"),
    ];
    for (args, says) in cases {
        let (out, err) = run(args);
        assert!(err.contains(says), "{args:?}: {err}{out}");
        assert!(!err.contains("00000000000"), "{args:?}: {err}");
    }
}
