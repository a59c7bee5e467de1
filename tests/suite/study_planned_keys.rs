//! The planned kinds' study keys (issue 28): a study runs predictive latching with AR, Kalman
//! and perfect prediction and the bound side by side, each with its own settings; a cell's
//! horizon (tuned or fixed) is in its record, the journal and `cells.parquet`; a fixed-horizon
//! cell is the single run of the same `[control]`; a planned case saved as a study file sweeps
//! to the case's power.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::browser::BIN;
use crate::common;
use wecstudy::control::predictor::PredictorKind;
use wecstudy::control::{Strategy, StrategyKind};
use wecstudy::output::cells::read_cells;
use wecstudy::serve::runs::case_from_fields;
use wecstudy::serve::study_file::study_file;
use wecstudy::simulation::case::Case;
use wecstudy::study::evaluator::SimulationEvaluator;
use wecstudy::study::journal::Journal;
use wecstudy::study::sweep::{SweepOptions, run_sweep};
use wecstudy::study::{CellRecord, ParamSpec, Status, Study};
use wecstudy::waves::{SeaState, SpectrumShape};

/// The device and numerics of every run here (also the `[device]`, `[simulation]` of the
/// single runs compared with the cells).
pub(crate) const RUN: &str = r#"
[device]
hydro = "builtin"
dofs = ["heave"]
mass_kg = 25000.0
[device.pto]
kind = "ideal"
damping_n_s_per_m = 2.0e5
[simulation]
duration_s = 260.0
ramp_s = 20.0
transient_s = 60.0
rtol = 5e-6
atol = 5e-7
"#;

/// The strategies of the side-by-side study: the threshold rule, predictive latching with
/// each predictor (AR with its own order and window, tuned over its horizon; AR, Kalman and
/// perfect at a fixed horizon of 8 s), and the bound at a fixed horizon with its own grid.
const STRATEGIES: &str = r#"
[[strategy]]
name = "threshold"
kind = "latch_threshold"

[[strategy]]
name = "ar_tuned"
kind = "latch_predictive"
predictor = "ar"
order = 10
window_s = 150.0
tune = { lower = 0.75, upper = 1.5, scale = "period", max_evaluations = 4, tolerance = 0.05 }

[[strategy]]
name = "ar"
kind = "latch_predictive"
horizon_s = 8.0

[[strategy]]
name = "kalman"
kind = "latch_predictive"
predictor = "kalman"
horizon_s = 8.0

[[strategy]]
name = "perfect"
kind = "latch_predictive"
predictor = "perfect"
horizon_s = 8.0

[[strategy]]
name = "bound"
kind = "latch_optimal"
horizon_s = 16.0
steps_per_period = 48
"#;

/// The study file: two irregular sea states (Hs 2 m; Te 7 and 9 s), one seed, a site.
pub(crate) fn planned_study(name: &str, out: &Path, strategies: &str) -> String {
    format!(
        r#"
[study]
name = "{name}"
output_dir = "{out}"
characteristic_width_m = 8.0
{RUN}
[waves]
spectrum = "jonswap"
gamma = 3.3
seeds = [1]

[[grid]]
name = "sea"
kind = "irregular"
hs_m = [2.0]
te_s = [7.0, 9.0]
{strategies}
[site]
name = "nns"
model = "haver_nyhus"
"#,
        out = out.display()
    )
}

/// The side-by-side study swept once by `wecstudy sweep` for the tests that read it.
pub(crate) struct Swept {
    pub(crate) dir: PathBuf,
    pub(crate) results: PathBuf,
    pub(crate) records: Vec<CellRecord>,
}

pub(crate) fn swept() -> &'static Swept {
    static SWEPT: OnceLock<Swept> = OnceLock::new();
    SWEPT.get_or_init(|| {
        let dir = common::temp_dir("study-planned-keys");
        let results = dir.join("results");
        let file = dir.join("planned.toml");
        std::fs::write(&file, planned_study("planned", &results, STRATEGIES)).unwrap();
        let out = std::process::Command::new(BIN)
            .args(["sweep", "--quiet"])
            .arg(&file)
            .current_dir(&dir)
            .output()
            .expect("run wecstudy sweep");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let (records, _) = read_cells(&results.join("planned").join("cells.parquet")).unwrap();
        Swept {
            dir,
            results,
            records,
        }
    })
}

fn of<'a>(recs: &'a [CellRecord], strategy: &str, te: f64) -> &'a CellRecord {
    recs.iter()
        .find(|r| r.strategy == strategy && r.te_s == te)
        .unwrap_or_else(|| panic!("no `{strategy}` cell at Te {te}"))
}

#[test]
fn ar_kalman_perfect_and_the_bound_run_side_by_side_in_a_study_in_their_order() {
    let s = swept();
    assert_eq!(s.records.len(), 12);
    for te in [7.0, 9.0] {
        let p = |name: &str| {
            let r = of(&s.records, name, te);
            assert_eq!(r.status, Status::Ok, "{name} at Te {te}: {}", r.message);
            let m = r.metrics.expect("metrics");
            assert!(m.energy_residual < 1e-4, "{name}: {}", m.energy_residual);
            m.mean_power_mech_w
        };
        let (threshold, ar_tuned, ar, kalman, perfect, bound) = (
            p("threshold"),
            p("ar_tuned"),
            p("ar"),
            p("kalman"),
            p("perfect"),
            p("bound"),
        );
        eprintln!(
            "Hs 2 Te {te}: threshold {:.2}, AR tuned {:.2} (horizon {:.3} s), AR {:.2}, Kalman {:.2}, perfect {:.2}, bound {:.2} kW",
            threshold / 1e3,
            ar_tuned / 1e3,
            of(&s.records, "ar_tuned", te).horizon_s.unwrap_or(f64::NAN),
            ar / 1e3,
            kalman / 1e3,
            perfect / 1e3,
            bound / 1e3
        );
        // The stated tolerance of docs/predictive-latching.md: 0.5 % between receding-horizon
        // plans of the same linear model; the bound beaten by no causal strategy.
        for (name, v) in [("AR", ar), ("Kalman", kalman)] {
            assert!(
                v <= 1.005 * perfect,
                "Te {te}: {name} {v} W above perfect {perfect} W"
            );
        }
        assert!(threshold <= perfect, "Te {te}: {threshold} > {perfect}");
        for (name, v) in [
            ("threshold", threshold),
            ("AR tuned", ar_tuned),
            ("AR", ar),
            ("Kalman", kalman),
        ] {
            assert!(
                v <= bound,
                "Te {te}: {name} {v} W beats the bound {bound} W"
            );
        }
        assert!(
            perfect <= 1.005 * bound,
            "Te {te}: perfect {perfect} W above the bound {bound} W"
        );
        // The three predictors differ: each strategy ran its own.
        assert!(ar != kalman && kalman != perfect && ar != perfect);
        // Each cell's horizon: the fixed one, the tuned one within its span, none otherwise.
        let h = |name: &str| of(&s.records, name, te).horizon_s;
        for name in ["ar", "kalman", "perfect"] {
            assert_eq!(h(name), Some(8.0), "{name}");
        }
        assert_eq!(h("bound"), Some(16.0));
        assert_eq!(h("threshold"), None);
        let tuned = h("ar_tuned").expect("the tuned horizon");
        assert!(
            (0.75 * te..=1.5 * te).contains(&tuned),
            "tuned horizon {tuned} s outside [0.75, 1.5] Te"
        );
    }
    // Each strategy by its name in the outputs: its own matrices and AEP row.
    let out = s.results.join("planned");
    for name in ["threshold", "ar_tuned", "ar", "kalman", "perfect", "bound"] {
        assert!(
            out.join(format!("power_w_sea_{name}.parquet")).is_file(),
            "no power matrix of `{name}`"
        );
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    for name in ["ar_tuned", "ar", "kalman", "perfect", "bound"] {
        assert!(
            summary.lines().any(|l| l.starts_with(&format!("{name} |"))),
            "no AEP row of `{name}` in summary.md:\n{summary}"
        );
    }
}

/// The single run of `[control]` `control` in the cell's sea state (seed 1), as `simulate`
/// runs it: its mean mechanical power.
fn single_run(control: &str, hs: f64, te: f64) -> f64 {
    let text = format!("{RUN}seed = 1\n[control]\n{control}\n");
    let case = Case::from_text(&text, "case.toml", &[]).unwrap();
    let sea = SeaState::irregular(SpectrumShape::jonswap(3.3), hs, te);
    let (_, resp) = case.run(&sea).unwrap();
    resp.summary.mean_power_mech_w
}

#[test]
fn a_fixed_horizon_cell_has_the_power_of_the_single_run_of_the_same_control() {
    let s = swept();
    let te = 9.0;
    for (name, control) in [
        ("ar", "kind = \"latch_predictive\"\nhorizon_s = 8.0"),
        (
            "kalman",
            "kind = \"latch_predictive\"\npredictor = \"kalman\"\nhorizon_s = 8.0",
        ),
        (
            "perfect",
            "kind = \"latch_predictive\"\npredictor = \"perfect\"\nhorizon_s = 8.0",
        ),
        (
            "bound",
            "kind = \"latch_optimal\"\nhorizon_s = 16.0\nsteps_per_period = 48",
        ),
    ] {
        let cell = of(&s.records, name, te).metrics.unwrap().mean_power_mech_w;
        let run = single_run(control, 2.0, te);
        eprintln!("{name}: cell {cell} W, single run {run} W");
        assert!(
            (cell - run).abs() <= 1e-12 * run.abs(),
            "{name}: cell {cell} W, single run {run} W"
        );
    }
    // The tuned AR cell: its recorded horizon with its own order and window.
    let r = of(&s.records, "ar_tuned", te);
    let control = format!(
        "kind = \"latch_predictive\"\norder = 10\nwindow_s = 150.0\nhorizon_s = {:?}",
        r.horizon_s.unwrap()
    );
    let run = single_run(&control, 2.0, te);
    let cell = r.metrics.unwrap().mean_power_mech_w;
    assert!(
        (cell - run).abs() <= 1e-12 * run.abs(),
        "tuned AR: cell {cell} W, single run {run} W"
    );
}

#[test]
fn a_resumed_sweep_gives_the_planned_cells_their_horizons_bit_for_bit() {
    let dir = common::temp_dir("study-planned-resume");
    let strategies = r#"
[[strategy]]
name = "ar_tuned"
kind = "latch_predictive"
tune = { lower = 6.0, upper = 12.0, max_evaluations = 3, tolerance = 0.1 }

[[strategy]]
name = "kalman"
kind = "latch_predictive"
predictor = "kalman"
horizon_s = 7.5
"#;
    let study = Study::parse(
        &planned_study("resume", &dir.join("results"), strategies),
        "resume.toml",
    )
    .unwrap();
    let ev = SimulationEvaluator::new(&study).unwrap();
    let whole = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    let journal = dir.join("journal.tsv");
    let first = SweepOptions {
        journal: Some(journal.clone()),
        max_new_cells: Some(3),
        ..SweepOptions::default()
    };
    let part = run_sweep(&study, &ev, &first).unwrap();
    assert_eq!(part.len(), 3);
    let resumed = run_sweep(
        &study,
        &ev,
        &SweepOptions {
            journal: Some(journal.clone()),
            resume: true,
            ..SweepOptions::default()
        },
    )
    .unwrap();
    assert_eq!(resumed, whole);
    // The journalled cells came back with their horizons.
    let (done, _) = Journal::open(&journal, &study.inputs, true).unwrap();
    assert_eq!(done.len(), 4);
    for r in done.values() {
        let want = if r.strategy == "kalman" {
            Some(7.5)
        } else {
            whole.iter().find(|w| w.key == r.key).unwrap().horizon_s
        };
        assert!(r.horizon_s.is_some(), "{}: no horizon", r.describe());
        assert_eq!(r.horizon_s, want, "{}", r.describe());
    }
    // A journal of the version before (no horizons) is refused, naming it and its version.
    let old = dir.join("old.tsv");
    std::fs::write(&old, "wecstudy-journal 7\n").unwrap();
    let e = Journal::open(&old, &study.inputs, true)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("old.tsv") && e.contains("wecstudy-journal 7") && e.contains("without --resume"),
        "{e}"
    );
}

#[test]
fn a_planned_case_saved_as_a_study_file_sweeps_to_the_cases_power() {
    for pairs in [
        vec![
            ("control.kind", "latch_predictive"),
            ("control.predictor", "kalman"),
            ("control.order", "8"),
        ],
        vec![
            ("control.kind", "latch_optimal"),
            ("control.horizon_s", "15.0"),
            ("control.steps_per_period", "40"),
        ],
    ] {
        let mut f: std::collections::BTreeMap<String, String> = [
            ("sea.kind", "irregular"),
            ("sea.hs", "1.5"),
            ("sea.te", "8"),
            ("sea.spectrum.shape", "jonswap"),
            ("sea.spectrum.gamma", "3.3"),
            ("simulation.seed", "3"),
        ]
        .into_iter()
        .chain(pairs)
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
        f.insert("simulation.duration_s".into(), "240".into());
        let (case, sea) = case_from_fields(RUN, "form", &f).unwrap();
        let text = study_file(&case, &sea, "planned case").unwrap();
        let study = Study::parse(&text, "case.toml").unwrap();
        let spec = &study.strategies[0];
        match case.strategy {
            Strategy::LatchPredictive { .. } => {
                assert_eq!(spec.kind, StrategyKind::LatchPredictive);
                assert_eq!(spec.plan.predictor, PredictorKind::Kalman);
                assert_eq!(spec.plan.order, Some(8));
                // The default horizon written out: one period.
                assert_eq!(spec.param, ParamSpec::Fixed(8.0), "{text}");
            }
            _ => {
                assert_eq!(spec.kind, StrategyKind::LatchOptimal);
                assert_eq!(spec.plan.steps_per_period, Some(40.0));
                assert_eq!(spec.param, ParamSpec::Fixed(15.0), "{text}");
            }
        }
        let ev = SimulationEvaluator::new(&study).unwrap();
        let recs = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
        let cell = recs[0].metrics.expect("the cell ran").mean_power_mech_w;
        let (_, resp) = case.run(&sea).unwrap();
        let page = resp.summary.mean_power_mech_w;
        eprintln!(
            "{}: the case {page} W, its study's cell {cell} W",
            spec.kind.name()
        );
        assert!(
            (cell - page).abs() <= 1e-12 * page.abs(),
            "the case {page} W, its study's cell {cell} W"
        );
    }
}

#[test]
fn a_cells_file_without_the_horizon_column_reads_with_null_horizons() {
    use polars::prelude::*;
    let s = swept();
    let path = s.results.join("planned").join("cells.parquet");
    let df = ParquetReader::new(std::fs::File::open(&path).unwrap())
        .finish()
        .unwrap();
    let mut df = df.drop("horizon_s").unwrap();
    let old = s.dir.join("old_cells.parquet");
    ParquetWriter::new(std::fs::File::create(&old).unwrap())
        .finish(&mut df)
        .unwrap();
    let (recs, _) = read_cells(&old).unwrap();
    assert_eq!(recs.len(), s.records.len());
    for (a, b) in recs.iter().zip(&s.records) {
        assert_eq!(a.horizon_s, None);
        assert_eq!(
            CellRecord {
                horizon_s: None,
                ..b.clone()
            },
            *a
        );
    }
}
