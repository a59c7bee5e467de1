//! Sweeps of the real simulator (not the analytic device of `study.rs`): the tuned damping
//! lands on the frequency-domain optimum, the CLI's shards and merge write the documented
//! files and agree, and the shared-excitation path equals each model's own simulation.

use std::path::Path;

use super::study::cli;
use crate::common;
use wecstudy::control::Strategy;
use wecstudy::output;
use wecstudy::study::evaluator::SimulationEvaluator;
use wecstudy::study::grid::SeaStateSpec;
use wecstudy::study::sweep::{SweepOptions, run_sweep};
use wecstudy::study::{CellEvaluator, Status, Study};

#[test]
fn tuned_damping_of_the_simulated_ideal_pto_lands_on_the_frequency_domain_optimum() {
    // Ideal linear PTO, no drag, regular waves: the time-domain optimum must be the
    // frequency-domain B_opt(ω) = √(B² + (ω(m + A) − C/ω)²) (within 2 %: the state-space
    // fit of the radiation kernel and the finite averaging window).
    let dir = common::temp_dir("study-bopt-sim");
    let text = format!(
        r#"
[study]
name = "bopt"
output_dir = "{out}"
characteristic_width_m = 8.0
[device]
hydro = "builtin"
dofs = ["heave"]
mass_kg = 25000.0
[device.drag.cd]
heave = 0.0
[device.pto]
kind = "ideal"
damping_n_s_per_m = 2.0e5
[simulation]
duration_s = 260.0
ramp_s = 20.0
transient_s = 100.0
[waves]
seeds = [1]
[[grid]]
name = "regular"
kind = "regular"
height_m = [1.0]
period_s = [6.0, 8.0, 10.0]
[[strategy]]
name = "linear_damping"
kind = "linear_damping"
tune = {{ lower = 1.0e4, upper = 5.0e6, max_evaluations = 25, tolerance = 1e-3 }}
"#,
        out = dir.display()
    );
    let study = Study::parse(&text, "bopt.toml").unwrap();
    let ev = SimulationEvaluator::new(&study).unwrap();
    let fd = ev.model().frequency_domain().unwrap();
    let recs = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    assert_eq!(recs.len(), 3);
    for r in &recs {
        assert_eq!(r.status, Status::Ok, "{}", r.message);
        let w = 2.0 * std::f64::consts::PI / r.te_s;
        let expected = fd.optimal_damping(w, 0.0).unwrap();
        let got = r.damping_n_s_per_m.unwrap();
        eprintln!(
            "T = {} s: tuned {got:.5e}, B_opt {expected:.5e}, error {:+.3} %, {} simulations",
            r.te_s,
            100.0 * (got / expected - 1.0),
            r.evaluations
        );
        assert!(
            (got / expected - 1.0).abs() < 0.02,
            "T = {} s: tuned {got:.4e} vs B_opt {expected:.4e}",
            r.te_s
        );
    }
}

fn tiny_study(out: &Path) -> String {
    format!(
        r#"
[study]
name = "tiny"
output_dir = "{out}"
characteristic_width_m = 8.0
[device]
hydro = "builtin"
[simulation]
duration_s = 200.0
ramp_s = 20.0
transient_s = 80.0
[waves]
seeds = [1]
[[grid]]
name = "reg"
kind = "regular"
height_m = [1.0, 2.0]
period_s = [8.0]
[[grid]]
name = "irr"
kind = "irregular"
hs_m = [2.0]
te_s = [8.0]
[[strategy]]
name = "phase_control"
kind = "latch_threshold"
tune = {{ lower = 0.0, upper = 1.2, scale = "half_height", max_evaluations = 4, tolerance = 0.05 }}
[[strategy]]
name = "linear_damping"
kind = "linear_damping"
tune = {{ lower = 1.0e5, upper = 2.0e6, max_evaluations = 4, tolerance = 0.05 }}
[site]
name = "nns"
model = "haver_nyhus"
"#,
        out = out.display()
    )
}

#[test]
fn cli_sweep_shards_and_merge_write_the_documented_files_and_agree() {
    let dir = common::temp_dir("study-cli-run");
    let out = dir.join("results");
    let file = dir.join("tiny.toml");
    std::fs::write(&file, tiny_study(&out)).unwrap();
    let f = file.display().to_string();
    let o = cli(&["sweep", &f, "--threads", "2", "--quiet"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("6 cells (0 failed)"), "{stdout}");
    let res = out.join("tiny");
    for name in [
        "cells.parquet",
        "power_w_reg_phase_control.parquet",
        "power_w_irr_linear_damping.parquet",
        "capture_width_m_irr_phase_control.parquet",
        "ratio_irr_phase_control_over_linear_damping.parquet",
        "occurrence_irr.parquet",
        "aep.parquet",
        "power_w_irr_phase_control.csv",
        "summary.md",
        "journal.tsv",
    ] {
        assert!(res.join(name).is_file(), "missing {name}");
    }
    let (full, kv) = output::read_cells(&res.join("cells.parquet")).unwrap();
    assert!(output::metadata_value(&kv, "wecstudy.started_utc").is_some_and(|t| t.ends_with('Z')));
    // Resume: nothing left to compute, same cells.
    let o = cli(&["sweep", &f, "--resume", "--quiet"], &dir);
    assert!(o.status.success());
    assert_eq!(
        output::read_cells(&res.join("cells.parquet")).unwrap().0,
        full
    );
    // Two shards and a merge give the same cells.
    for k in ["1/2", "2/2"] {
        let o = cli(&["sweep", &f, "--shard", k, "--quiet"], &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    std::fs::remove_file(res.join("cells.parquet")).unwrap();
    let o = cli(&["merge", &f], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        output::read_cells(&res.join("cells.parquet")).unwrap().0,
        full
    );
}

#[test]
fn the_shared_excitation_run_equals_the_models_own_simulation() {
    let dir = common::temp_dir("study-shared-exc");
    let study = Study::parse(&tiny_study(&dir), "tiny.toml").unwrap();
    let ev = SimulationEvaluator::new(&study).unwrap();
    let cells = study.cells();
    let strategies = [
        Strategy::LinearDamping {
            damping_n_s_per_m: 4.0e5,
        },
        Strategy::LatchThreshold {
            threshold_m: Some(0.3),
            rule: Default::default(),
            damping_n_s_per_m: None,
        },
        Strategy::LatchThreshold {
            threshold_m: None,
            rule: Default::default(),
            damping_n_s_per_m: None,
        },
        Strategy::None,
    ];
    for cell in [&cells[0], cells.last().unwrap()] {
        let p = ev.prepare(&study, cell).unwrap();
        for s in &strategies {
            let mine = ev.simulate(&p, s).unwrap().summary;
            let (h, t) = (cell.sea.height(), cell.sea.period());
            let reg = matches!(cell.sea, SeaStateSpec::Regular { .. }).then_some(t);
            let cfg = wecstudy::simulation::config::SimulationConfig {
                seed: cell.seed.unwrap_or(1),
                keep_series: false,
                ..study.simulation.clone()
            };
            let theirs = ev
                .model()
                .simulate_components(&p.components, h, t, reg, s, &cfg)
                .unwrap()
                .summary;
            assert_eq!(
                mine.mean_power_mech_w, theirs.mean_power_mech_w,
                "{s:?} in {:?}",
                cell.sea
            );
            assert_eq!(
                (mine.steps, mine.max_stroke_m),
                (theirs.steps, theirs.max_stroke_m)
            );
        }
    }
}
