//! The planned kinds' study keys refused with an error naming the file, the line and
//! `strategy[i].<key>` (issue 28): a key on a kind it does not belong to, a value the single
//! run's `[control]` refuses, a fixed horizon with `tune`, neither of them.

use std::path::Path;

use crate::study_planned_keys::planned_study;
use wecstudy::study::Study;

/// The study with one strategy, `body` its keys after `name`.
fn one(body: &str) -> String {
    planned_study(
        "errors",
        Path::new("/tmp/never-written"),
        &format!("[[strategy]]\nname = \"s\"\n{body}\n"),
    )
}

/// Asserts that `body` is refused at the line where `at` starts, naming each of `names`.
fn refused(body: &str, at: &str, names: &[&str]) {
    let text = one(body);
    let err = Study::parse(&text, "bad.toml").unwrap_err().to_string();
    let line = text
        .lines()
        .position(|l| l.starts_with(at))
        .unwrap_or_else(|| panic!("no line `{at}`"))
        + 1;
    assert!(
        err.starts_with(&format!("bad.toml:{line}:")) && names.iter().all(|n| err.contains(n)),
        "{body}: {err}"
    );
}

#[test]
fn a_planned_key_on_a_kind_it_does_not_belong_to_is_an_error_naming_it_and_its_line() {
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "kind = \"latch_optimal\"\nhorizon_s = 16.0\npredictor = \"kalman\"",
            "predictor",
            &["strategy[0].predictor", "latch_optimal", "latch_predictive"],
        ),
        (
            "kind = \"latch_optimal\"\nhorizon_s = 16.0\norder = 8",
            "order",
            &["strategy[0].order", "latch_optimal"],
        ),
        (
            "kind = \"latch_optimal\"\nhorizon_s = 16.0\nwindow_s = 100.0",
            "window_s",
            &["strategy[0].window_s", "latch_optimal"],
        ),
        (
            "kind = \"latch_predictive\"\nhorizon_s = 8.0\nsteps_per_period = 64",
            "steps_per_period",
            &["strategy[0].steps_per_period", "latch_predictive"],
        ),
        (
            "kind = \"latch_threshold\"\npredictor = \"ar\"",
            "predictor",
            &["strategy[0].predictor", "latch_threshold"],
        ),
        (
            "kind = \"latch_duration\"\nduration_s = 2.0\nhorizon_s = 8.0",
            "horizon_s",
            &["strategy[0].horizon_s", "latch_duration"],
        ),
    ];
    for (body, at, names) in cases {
        refused(body, at, names);
    }
}

#[test]
fn a_planned_value_the_single_run_refuses_is_an_error_naming_its_key_and_line() {
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "kind = \"latch_predictive\"\nhorizon_s = 8.0\norder = 0",
            "order",
            &["strategy[0].order", "between 1 and 200"],
        ),
        (
            "kind = \"latch_predictive\"\nhorizon_s = 8.0\norder = 500",
            "order",
            &["strategy[0].order", "between 1 and 200"],
        ),
        (
            "kind = \"latch_predictive\"\nhorizon_s = 8.0\nwindow_s = -5.0",
            "window_s",
            &["strategy[0].window_s", "> 0"],
        ),
        (
            "kind = \"latch_optimal\"\nhorizon_s = 16.0\nsteps_per_period = 2",
            "steps_per_period",
            &["strategy[0].steps_per_period", "between 4 and 4096"],
        ),
        (
            "kind = \"latch_predictive\"\nhorizon_s = -1.0",
            "horizon_s",
            &["strategy[0].horizon_s", "> 0"],
        ),
        (
            "kind = \"latch_predictive\"\nhorizon_s = 8.0\npredictor = \"oracle\"",
            "predictor",
            &["oracle", "ar", "kalman", "perfect"],
        ),
    ];
    for (body, at, names) in cases {
        refused(body, at, names);
    }
}

#[test]
fn a_planned_kind_needs_one_of_a_fixed_horizon_or_tune() {
    // Both: refused at the strategy, naming `tune`.
    let both = "kind = \"latch_predictive\"\nhorizon_s = 8.0\ntune = { lower = 4.0, upper = 12.0 }";
    let text = one(both);
    let err = Study::parse(&text, "bad.toml").unwrap_err().to_string();
    assert!(
        err.starts_with("bad.toml:") && err.contains("strategy[0].tune") && err.contains("one of"),
        "{err}"
    );
    // Neither: refused naming both keys.
    for kind in ["latch_predictive", "latch_optimal"] {
        let text = one(&format!("kind = \"{kind}\""));
        let err = Study::parse(&text, "bad.toml").unwrap_err().to_string();
        let line = text
            .lines()
            .position(|l| l == "[[strategy]]")
            .map(|i| i + 1)
            .unwrap_or(0);
        assert!(
            (err.starts_with(&format!("bad.toml:{line}:"))
                || err.starts_with(&format!("bad.toml:{}:", line + 1)))
                && err.contains("strategy[0].tune")
                && err.contains("horizon_s"),
            "{err}"
        );
        // Either one alone reads.
        for ok in ["horizon_s = 9.0", "tune = { lower = 4.0, upper = 12.0 }"] {
            let text = one(&format!("kind = \"{kind}\"\n{ok}"));
            assert!(Study::parse(&text, "ok.toml").is_ok(), "{kind} {ok}");
        }
    }
}
