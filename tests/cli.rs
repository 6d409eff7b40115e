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
        assert_cmd_snapshot!("cli_list", lagrange(&dir).arg("list"));
        assert_cmd_snapshot!("cli_list_json", lagrange(&dir).args(["list", "--json"]));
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
