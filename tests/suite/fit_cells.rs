//! The radiation fit's error per cell of a study (issue 25): each cell's own band checked,
//! the figure and its flag in `cells.parquet`, the cell's message and `summary.md`, carried
//! through the journal, and old journals refused by name.

use std::path::Path;

use wecstudy::study::CellRecord;
use wecstudy::study::grid::Shard;
use wecstudy::study::journal::{Journal, decode, encode};
use wecstudy::study::sweep::CellMetrics;

use crate::common::{shared_data, temp_dir};

/// The COER float's ρV (NEMOH coer_comp: ρ = 1000 kg/m³ × 0.02681777 m³).
const COER_MASS_KG: f64 = 26.81777;

/// A study of the COER float on NEMOH coer_comp in `dir`: its radiation fixed at the thesis's
/// 2 states (off near the float's resonance, T_N = 2.25 s, within 1 % at longer waves), one
/// regular grid of H = 0.1 m at `periods`, and a fixed linear damper of `damping`; no drag,
/// so that a run's power differs from the frequency-domain solution by the fit alone.
fn coer_study(dir: &Path, src: &Path, periods: &[f64], damping: f64) -> std::path::PathBuf {
    let file = dir.join("coer.toml");
    let periods: Vec<String> = periods.iter().map(|t| t.to_string()).collect();
    std::fs::write(
        &file,
        format!(
            r#"[study]
name = "coer"
output_dir = "{out}"
characteristic_width_m = 2.2

[device]
hydro = "{src}"
mass_kg = {COER_MASS_KG}
[device.drag]
cd = {{ heave = 0.0 }}
[device.radiation]
order = 2
[device.pto]
kind = "ideal"

[simulation]
duration_s = 340.0
ramp_s = 20.0
transient_s = 200.0
rtol = 1e-7
atol = 1e-9

[waves]
seeds = [1]

[[grid]]
name = "reg"
kind = "regular"
height_m = [0.1]
period_s = [{periods}]

[[strategy]]
name = "damper"
kind = "linear_damping"
damping_n_s_per_m = {damping}
"#,
            out = dir.display(),
            src = src.display(),
            periods = periods.join(", "),
        ),
    )
    .unwrap();
    file
}

#[test]
fn a_study_on_the_lightly_damped_coer_float_flags_the_cells_whose_band_the_fit_misses() {
    let Some(data) = shared_data() else { return };
    let src = data.join("nemoh/v2.3/coer_comp");
    let tmp = temp_dir("fit-cells");
    let t_res = 2.25;
    let w_res = std::f64::consts::TAU / t_res;
    // The damper that is optimal, on the data, at the resonance: there the fit's measure
    // (the optimal damper's power, fit against data) is the cell's own error.
    let probe = wecstudy::study::Study::load(&coer_study(&tmp, &src, &[t_res], 1.0)).unwrap();
    let fd = wecstudy::study::evaluator::SimulationEvaluator::new(&probe)
        .unwrap()
        .model()
        .frequency_domain()
        .unwrap();
    let b = fd.optimal_damping(w_res, 0.0).unwrap();
    let periods = [t_res, 3.0, 3.5];
    let study = wecstudy::study::Study::load(&coer_study(&tmp, &src, &periods, b)).unwrap();
    let ev = wecstudy::study::evaluator::SimulationEvaluator::new(&study).unwrap();
    wecstudy::cli::sweep::sweep(&study, &ev, Shard::ALL, false, false).unwrap();

    // What the user reads: cells.parquet's columns, the cells' messages, summary.md.
    let out = tmp.join("coer");
    let (cells, _) = wecstudy::output::cells::read_cells(&out.join("cells.parquet")).unwrap();
    assert_eq!(cells.len(), periods.len());
    for r in &cells {
        let m = r.metrics.expect("a finished cell");
        let err = m.fit_power_error.expect("a checked cell");
        let at = m.fit_error_omega_rad_s.expect("its frequency");
        let w = std::f64::consts::TAU / r.te_s;
        // A regular wave's band is its own frequency.
        assert!(
            (at - w).abs() < 1e-12 * w,
            "{}: at {at} rad/s",
            r.describe()
        );
        let flagged = m.fit_flagged.expect("a flag");
        if r.te_s == t_res {
            // Off by tens of percent at the resonance (the issue's −19 % … the 2-state fit's
            // −31.5 %): flagged, and the message names the error and the frequency.
            assert!(flagged && err < -0.1, "{}: {err:+.4}", r.describe());
            assert!(
                r.message.contains("FIT OFF IN THIS CELL'S BAND")
                    && r.message.contains(&format!("{:+.2} %", 100.0 * err))
                    && r.message.contains(&format!("ω = {at:.4} rad/s")),
                "{}",
                r.message
            );
            // And the cell's power is off by that figure: its time-domain run (through the
            // fit) against the frequency-domain solution on the data, at the same damper, to
            // the integration error.
            let p_fd = fd.power_regular(w, 0.05, b, 0.0).unwrap();
            let run = m.mean_power_mech_w / p_fd - 1.0;
            assert!(
                (run - err).abs() < 0.01 * err.abs(),
                "cell {:+.2} %, flagged {:+.2} %",
                100.0 * run,
                100.0 * err
            );
        } else {
            // Longer waves: the same fit is within the 1 % tolerance, and not flagged.
            assert!(!flagged && err.abs() < 0.01, "{}: {err:+.4}", r.describe());
            assert!(!r.message.contains("FIT OFF"), "{}", r.message);
        }
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("Radiation fit per cell: 1 of 3 checked cells flagged"),
        "{summary}"
    );
    assert!(summary.contains("reg H=0.1 T=2.25 damper"), "{summary}");

    // Resumed from the journal, the records (the fit's columns with them) are the same.
    let (again, _) = wecstudy::cli::sweep::sweep(&study, &ev, Shard::ALL, true, false).unwrap();
    assert_eq!(again, cells);
}

/// A record with every fit figure set, for the journal's round trip.
fn record_with_fit(err: f64, omega: f64, flagged: bool) -> CellRecord {
    CellRecord {
        key: wecstudy::study::grid::CellKey {
            grid: 0,
            i_height: 0,
            i_period: 0,
            strategy: 0,
            i_seed: 0,
        },
        grid: "g".into(),
        wave_kind: wecstudy::study::schema::GridKind::Regular,
        hs_m: 1.0,
        te_s: 8.0,
        tp_s: 8.0,
        strategy: "s".into(),
        seed: None,
        duration_s: 100.0,
        damping_n_s_per_m: Some(1e5),
        latch_threshold_m: None,
        latch_duration_s: None,
        horizon_s: None,
        metrics: Some(CellMetrics {
            mean_power_mech_w: 1e4,
            max_stroke_m: 1.0,
            energy_residual: 1e-6,
            fit_power_error: Some(err),
            fit_error_omega_rad_s: Some(omega),
            fit_flagged: Some(flagged),
            ..CellMetrics::default()
        }),
        wave_power_flux_w_per_m: 1e4,
        evaluations: 1,
        on_bound: None,
        damping_on_bound: None,
        control_on_bound: None,
        status: wecstudy::study::sweep::Status::Ok,
        message: String::new(),
    }
}

#[test]
fn the_journal_carries_the_fit_figures_bit_for_bit() {
    for (err, w, f) in [
        (-0.315_321_7, 2.792_526_803_190_927, true),
        (0.0054, 1.8, false),
    ] {
        let r = record_with_fit(err, w, f);
        let back = decode(&encode(&r)).expect("a line that checks");
        assert_eq!(back, r);
    }
}

#[test]
fn a_journal_of_the_previous_version_is_refused_naming_its_version() {
    let tmp = temp_dir("journal-v6");
    let path = tmp.join("journal.tsv");
    std::fs::write(&path, "wecstudy-journal 6\n").unwrap();
    let e = Journal::open(&path, &[], true).unwrap_err().to_string();
    assert!(
        e.contains("journal.tsv")
            && e.contains("wecstudy-journal 6")
            && e.contains("without --resume"),
        "{e}"
    );
    // Untouched: the user may still want it.
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        "wecstudy-journal 6\n"
    );
}
