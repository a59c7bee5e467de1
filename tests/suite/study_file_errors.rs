//! Bad study files fail before any simulation, with an error naming the file, line and key;
//! the CLI exits non-zero and writes nothing. Every study file shipped in `studies/` is valid.

use std::path::{Path, PathBuf};

use super::study::{cli, study_text};
use crate::common;
use wecstudy::study::Study;

fn parse_err(text: &str) -> String {
    Study::parse(text, "bad.toml").unwrap_err().to_string()
}

fn good() -> String {
    study_text(Path::new("/tmp/never-written"), "")
}

/// Asserts that parsing `text` fails with an error that starts with `bad.toml:<line>:`, the
/// line being the first one `at` picks, and that names each of `names`.
fn assert_error_at(text: &str, at: impl Fn(&str) -> bool, names: &[&str]) {
    let err = parse_err(text);
    let line = text.lines().position(at).expect("the line to point at") + 1;
    assert!(
        err.starts_with(&format!("bad.toml:{line}:")) && names.iter().all(|n| err.contains(n)),
        "{err}"
    );
}

#[test]
fn an_unknown_key_is_an_error_naming_it_and_its_line() {
    let text = good().replace("gamma = 3.3", "gamma = 3.3\ngama = 3.3");
    assert_error_at(&text, |l| l.starts_with("gama"), &["gama"]);
}

#[test]
fn an_unknown_key_inside_device_is_an_error_naming_it_and_its_line() {
    let text = good().replace(
        "[simulation]",
        "[device]\nmass_kg = 25000\nmas_kg = 1\n\n[simulation]",
    );
    assert_error_at(&text, |l| l.starts_with("mas_kg"), &["mas_kg"]);
}

#[test]
fn an_electrical_objective_for_the_thesis_ptos_damping_baseline_is_an_error() {
    let text = good()
        .replace(
            "characteristic_width_m = 8.0",
            "characteristic_width_m = 8.0\nobjective = \"electrical\"",
        )
        .replace(
            "[simulation]",
            "[device.pto]\nkind = \"thesis\"\n\n[simulation]",
        );
    let err = parse_err(&text);
    let line = text
        .lines()
        .position(|l| l == "name = \"linear_damping\"")
        .unwrap();
    assert!(
        err.starts_with(&format!("bad.toml:{line}:")) && err.contains("strategy[1].kind"),
        "{err}"
    );
    // The same study on the mechanical objective is fine.
    let ok = text.replace("objective = \"electrical\"", "objective = \"mechanical\"");
    assert!(Study::parse(&ok, "ok.toml").is_ok());
}

#[test]
fn a_wrong_type_is_an_error_naming_the_line() {
    let text = good().replace("duration_s = 300.0", "duration_s = \"long\"");
    assert_error_at(&text, |l| l.starts_with("duration_s"), &["duration_s"]);
}

#[test]
fn an_empty_hs_list_is_an_error_naming_the_key_and_line() {
    let text = good().replace(
        "hs_m = { start = 0.5, stop = 3.0, step = 0.5 }",
        "hs_m = []",
    );
    assert_error_at(&text, |l| l.starts_with("hs_m"), &["grid[0].hs_m", "empty"]);
}

#[test]
fn a_lower_bound_above_the_upper_is_an_error_naming_the_key_and_line() {
    let text = good().replace("lower = 1e4, upper = 1e7", "lower = 1e7, upper = 1e4");
    assert_error_at(&text, |l| l.contains("lower = 1e7"), &["strategy[1].tune"]);
}

#[test]
fn a_range_with_start_above_stop_is_an_error() {
    let text = good().replace("start = 0.5, stop = 3.0", "start = 3.5, stop = 3.0");
    let err = parse_err(&text);
    assert!(
        err.contains("grid[0].hs_m") && err.contains("above stop"),
        "{err}"
    );
}

#[test]
fn the_simulation_seed_is_refused_because_seeds_belong_to_the_study() {
    let text = good().replace("ramp_s = 20.0", "ramp_s = 20.0\nseed = 3");
    let err = parse_err(&text);
    assert!(
        err.contains("simulation.seed") && err.contains("[waves] seeds"),
        "{err}"
    );
}

#[test]
fn the_shipped_study_files_are_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("studies/") {
        let path = entry.expect("a studies/ entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            Study::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert!(n >= 5, "only {n} study files found in {}", dir.display());
}

fn write_bad(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("bad.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn cli_sweep_of_a_bad_study_file_exits_non_zero_and_writes_nothing() {
    let dir = common::temp_dir("study-cli-bad");
    let out = dir.join("out");
    let cases = [
        (
            "unknown key",
            good().replace("gamma = 3.3", "gamma = 3.3\ngama = 3.3"),
            "gama",
        ),
        (
            "empty Hs",
            good().replace(
                "hs_m = { start = 0.5, stop = 3.0, step = 0.5 }",
                "hs_m = []",
            ),
            "hs_m",
        ),
        (
            "bounds",
            good().replace("lower = 1e4, upper = 1e7", "lower = 1e7, upper = 1e4"),
            "tune",
        ),
        (
            "hydro path",
            good().replace(
                "[simulation]",
                "[device]\nhydro = \"/nonexistent/buoy.nc\"\n\n[simulation]",
            ),
            "device.hydro",
        ),
    ];
    for (what, text, key) in cases {
        let text = text.replace("/tmp/never-written", &out.display().to_string());
        let p = write_bad(&dir, &text);
        let o = cli(&["sweep", &p.display().to_string()], &dir);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{what}: exit status {:?}", o.status);
        assert!(
            stderr.contains(key) && stderr.contains("bad.toml"),
            "{what}: {stderr}"
        );
        assert!(!out.exists(), "{what}: output written");
    }
}
