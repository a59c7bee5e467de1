//! Studies: schema errors, occurrence, tuning, sweeps (resume, shards, threads), Parquet output.

use crate::common;

use std::path::Path;

use wecstudy::control::Strategy;
use wecstudy::output;
use wecstudy::study::grid::{Cell, SeaStateSpec, Shard};
use wecstudy::study::matrix::Matrices;
use wecstudy::study::occurrence::{HaverNyhus, occurrence_table};
use wecstudy::study::sweep::{SweepOptions, merge_records, run_sweep};
use wecstudy::study::{CellEvaluator, CellMetrics, CellRecord, Status, Study};
use wecstudy::{Error, Result};

/// A smooth analytic device for exercising the sweep machinery: one heaving body with
/// constant coefficients in the frequency domain. Linear damping b gives the exact
/// P(b) = ½ b |F a|² / ((B + b)² + X²), X = ω(m + A) − C/ω, maximal at
/// b = √(B² + X²); latching gets a smooth bump in the threshold (or duration) peaked at
/// 0.4 a (0.3 T). Irregular sea states use a = Hs/(2√2), ω = 2π/Te, and each seed scales
/// the power by a few percent so that seeds differ.
struct Analytic {
    /// Cells with H (or Hs) above this fail, to test failure handling.
    fail_above: f64,
}

const M: f64 = 25_000.0;
const A: f64 = 33_000.0;
const C: f64 = 5.05e5;
const B: f64 = 2.0e4;
const F: f64 = 2.0e5;

fn b_opt(omega: f64) -> f64 {
    let x = omega * (M + A) - C / omega;
    (B * B + x * x).sqrt()
}

fn linear_power(a: f64, omega: f64, b: f64) -> f64 {
    let x = omega * (M + A) - C / omega;
    0.5 * b * (F * a).powi(2) / ((B + b).powi(2) + x * x)
}

impl CellEvaluator for Analytic {
    type Prepared = f64;
    fn prepare(&self, _study: &Study, cell: &Cell) -> Result<f64> {
        if cell.sea.height() > self.fail_above {
            return Err(Error::numerical(format!(
                "analytic buoy leaves the water at H = {}",
                cell.sea.height()
            )));
        }
        Ok(1.0 + 0.01 * (cell.seed.unwrap_or(0) % 5) as f64)
    }
    fn evaluate(&self, k: &f64, cell: &Cell, p: &Strategy) -> Result<CellMetrics> {
        let (a, t) = match cell.sea {
            SeaStateSpec::Regular { height, period } => (height / 2.0, period),
            SeaStateSpec::Irregular { hs, te, .. } => (hs / (2.0 * 2f64.sqrt()), te),
        };
        let w = 2.0 * std::f64::consts::PI / t;
        let p_lin_opt = linear_power(a, w, b_opt(w));
        let (power, latched, thr) = match *p {
            Strategy::None => (linear_power(a, w, 2e5), 0.0, None),
            Strategy::LinearDamping { damping_n_s_per_m } => {
                (linear_power(a, w, damping_n_s_per_m), 0.0, None)
            }
            Strategy::LatchThreshold { threshold_m, .. } => {
                let thr = threshold_m.unwrap_or(0.3 * a);
                (
                    3.0 * p_lin_opt * (-((thr / a - 0.4) / 0.3).powi(2)).exp(),
                    0.4,
                    Some(thr),
                )
            }
            Strategy::LatchDuration { duration_s, .. }
            | Strategy::DeclutchDuration { duration_s, .. } => (
                3.0 * p_lin_opt * (-((duration_s / t - 0.3) / 0.2).powi(2)).exp(),
                0.4,
                None,
            ),
            Strategy::LatchPredictive { .. } | Strategy::LatchOptimal { .. } => {
                (3.0 * p_lin_opt, 0.4, None)
            }
        };
        Ok(CellMetrics {
            mean_power_mech_w: power * k,
            mean_power_elec_w: Some(0.9 * power * k),
            max_stroke_m: a * 1.5,
            max_wire_tension_n: Some(1.1e6 + F * a),
            latched_fraction: latched,
            slack_fraction: None,
            // a count, so that the journal and cells.parquet carry one through a resume
            retightenings: Some((3.0 * a) as u64),
            // values, so that the journal and cells.parquet carry them through a resume
            curtailed_energy: Some(1e5 * a),
            time_at_speed_limit: Some(0.5 * a),
            settled: Some(true),
            outside_validity_fraction: 0.0,
            submerged_fraction: 0.0,
            emerged_fraction: 0.0,
            reentry_speed_m_per_s: None,
            threshold_used_m: thr,
            // A stand-in integration error: over the 1e-4 limit where a > 1 m (Hs = 3 m).
            energy_residual: 1e-4 * a,
            ..CellMetrics::default()
        })
    }
}

pub(crate) fn study_text(out: &Path, extra_grid: &str) -> String {
    format!(
        r#"
[study]
name = "analytic"
output_dir = "{out}"
characteristic_width_m = 8.0

[simulation]
duration_s = 300.0
ramp_s = 20.0
transient_s = 50.0

[waves]
spectrum = "jonswap"
gamma = 3.3
seeds = [1, 2]

[[grid]]
name = "scatter"
kind = "irregular"
hs_m = {{ start = 0.5, stop = 3.0, step = 0.5 }}
te_s = [5.0, 7.0, 9.0]
{extra_grid}
[[strategy]]
name = "phase_control"
kind = "latch_threshold"
tune = {{ lower = 0.0, upper = 1.6, scale = "half_height", max_evaluations = 15 }}

[[strategy]]
name = "linear_damping"
kind = "linear_damping"
tune = {{ lower = 1e4, upper = 1e7, max_evaluations = 20 }}

[site]
name = "northern North Sea"
model = "haver_nyhus"
"#,
        out = out.display()
    )
}

fn study_in(dir: &Path) -> Study {
    Study::parse(&study_text(dir, ""), "analytic.toml").expect("valid study")
}

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("thread pool")
}

fn values(path: &Path) -> Vec<Vec<Option<f64>>> {
    output::read_matrix(path, "", "", "")
        .expect("read matrix")
        .values
}

#[test]
fn occurrence_sums_to_one_over_the_whole_plane() {
    let m = HaverNyhus::NORTHERN_NORTH_SEA;
    let p = m.bin_probability((0.0, 40.0), (0.0, 80.0), 0.9);
    // The lognormal and Weibull branches' distribution functions differ by ~3e-4 at 3.27 m.
    assert!((p - 1.0).abs() < 1e-3, "total probability {p}");
    // Binned finely, the bins add up to the same total (the integration is consistent).
    let hs: Vec<f64> = (0..80).map(|i| 0.25 + 0.5 * i as f64).collect();
    let te: Vec<f64> = (0..60).map(|i| 0.5 + i as f64).collect();
    let sum: f64 = occurrence_table(&m, &hs, &te, 0.9).iter().flatten().sum();
    assert!((sum - p).abs() < 1e-6, "binned {sum} vs whole {p}");
}

#[test]
fn occurrence_hs_marginal_matches_the_lognormal_and_weibull_closed_forms() {
    let m = HaverNyhus::NORTHERN_NORTH_SEA;
    // P(Hs ≤ 2) from the lognormal: Φ((ln 2 − 0.836)/√0.376).
    let z = (2f64.ln() - 0.836) / 0.376f64.sqrt();
    let exact = wecstudy::study::occurrence::normal_cdf(z);
    let p = m.bin_probability((0.0, 2.0), (0.0, 1e3), 0.9);
    assert!((p - exact).abs() < 1e-6, "{p} vs {exact}");
    // P(Hs > 5) from the Weibull: exp(−(5/2.82)^1.547).
    let exact = (-(5.0f64 / 2.82).powf(1.547)).exp();
    let p = m.bin_probability((5.0, 60.0), (0.0, 1e3), 0.9);
    assert!((p - exact).abs() < 1e-6, "{p} vs {exact}");
}

#[test]
fn north_sea_study_occurrence_covers_the_bulk_of_the_climate() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/north_sea.toml");
    let study = Study::load(&path).expect("north_sea.toml is valid");
    let site = study.site.as_ref().expect("north sea has a site");
    let g = &study.grids[site.grid];
    assert_eq!(
        (g.heights.len(), g.periods.len()),
        (12, 10),
        "IEC bins Hs 0.5…6 m × Te 4…13 s"
    );
    let sum: f64 = occurrence_table(&site.model, &g.heights, &g.periods, study.te_over_tp)
        .iter()
        .flatten()
        .sum();
    // Hs above 6.25 m (P ≈ 0.4 %), Hs below 0.25 m and Te outside 3.5…13.5 s lie outside the grid.
    assert!(sum > 0.9 && sum < 1.0, "grid covers {sum}");
}

#[test]
fn tuned_damping_of_the_analytic_buoy_lands_on_b_opt() {
    let dir = common::temp_dir("study-bopt");
    let grid = "[[grid]]\nname = \"regular\"\nkind = \"regular\"\nheight_m = [2.0]\nperiod_s = [6.0, 8.0, 10.0]\n";
    let mut study = Study::parse(&study_text(&dir, grid), "a.toml").unwrap();
    study.grids.remove(0);
    study.site = None;
    let recs = run_sweep(
        &study,
        &Analytic { fail_above: 99.0 },
        &SweepOptions::default(),
    )
    .unwrap();
    let lin: Vec<&CellRecord> = recs
        .iter()
        .filter(|r| r.strategy == "linear_damping")
        .collect();
    assert_eq!(lin.len(), 3);
    for r in lin {
        let w = 2.0 * std::f64::consts::PI / r.te_s;
        let got = r.damping_n_s_per_m.unwrap();
        // Brent's tolerance on ln b is 1e-3: the optimum to 0.5 %.
        assert!(
            (got / b_opt(w) - 1.0).abs() < 5e-3,
            "T = {}: {got} vs {}",
            r.te_s,
            b_opt(w)
        );
        assert!(r.evaluations <= 20 && r.on_bound == Some(false), "{r:?}");
    }
}

#[test]
fn power_matrix_read_back_with_polars_equals_what_was_computed() {
    let dir = common::temp_dir("study-readback");
    let study = study_in(&dir);
    let recs = run_sweep(
        &study,
        &Analytic { fail_above: 99.0 },
        &SweepOptions::default(),
    )
    .unwrap();
    let meta = output::study_metadata(&study, "2026-01-01T00:00:00Z", Some("abc123"));
    output::write_study(&study, &recs, &meta).unwrap();
    let m = Matrices::build(&study, &recs);
    for p in &m.power {
        let back = values(&study.output_dir.join(format!("{}.parquet", p.stem())));
        assert_eq!(back, p.values, "{}", p.stem());
    }
    // The power is the seed mean of the cells.
    let p = &m.power[0];
    let cells: Vec<f64> = recs
        .iter()
        .filter(|r| r.key.strategy == 0 && r.key.i_height == 2 && r.key.i_period == 1)
        .map(|r| r.metrics.unwrap().mean_power_mech_w)
        .collect();
    assert_eq!(cells.len(), 2);
    assert_eq!(p.values[2][1], Some((cells[0] + cells[1]) / 2.0));
    // AEP = Σ P × occurrence × 8766 h.
    let occ = m.occurrence.as_ref().unwrap();
    let mut e = 0.0;
    for i in 0..occ.heights.len() {
        for j in 0..occ.periods.len() {
            e += p.values[i][j].unwrap() * occ.values[i][j].unwrap() * 8766.0;
        }
    }
    assert!((m.aep[0].aep_wh - e).abs() <= 1e-9 * e);
    // Metadata: study hash, git commit, tolerances.
    let (back, kv) = output::read_cells(&study.output_dir.join("cells.parquet")).unwrap();
    assert_eq!(back, recs);
    assert_eq!(
        output::metadata_value(&kv, "wecstudy.study_sha256"),
        Some(study.hash.as_str())
    );
    assert_eq!(
        output::metadata_value(&kv, "wecstudy.git_commit"),
        Some("abc123")
    );
    assert_eq!(
        output::metadata_value(&kv, "wecstudy.rtol"),
        Some("0.00001")
    );
    // The ratio matrix is phase control over linear damping.
    let r = &m.ratio[0];
    assert_eq!(r.strategy, "phase_control_over_linear_damping");
    assert_eq!(
        r.values[1][1],
        Some(m.power[0].values[1][1].unwrap() / m.power[1].values[1][1].unwrap())
    );
}

#[test]
fn cells_parquet_has_the_documented_columns() {
    let dir = common::temp_dir("study-columns");
    let study = study_in(&dir);
    let recs = run_sweep(
        &study,
        &Analytic { fail_above: 99.0 },
        &SweepOptions::default(),
    )
    .unwrap();
    let (df, _) = {
        let meta = output::study_metadata(&study, "t", None);
        output::write_study(&study, &recs, &meta).unwrap();
        output::read_parquet(&study.output_dir.join("cells.parquet")).unwrap()
    };
    for c in [
        "hs_m",
        "te_s",
        "tp_s",
        "strategy",
        "seed",
        "duration_s",
        "damping_n_s_per_m",
        "latch_threshold_m",
        "latch_duration_s",
        "mean_power_mech_w",
        "mean_power_elec_w",
        "wave_power_flux_w_per_m",
        "capture_width_m",
        "capture_width_ratio",
        "max_stroke_m",
        "max_wire_tension_n",
        "latched_fraction",
        "slack_fraction",
        "outside_validity_fraction",
        "threshold_used_m",
        "energy_residual",
        "evaluations",
        "status",
        "message",
    ] {
        assert!(df.column(c).is_ok(), "missing column {c}");
    }
    assert_eq!(df.height(), 6 * 3 * 2 * 2);
}

#[test]
fn resumed_sweep_equals_an_uninterrupted_one() {
    let dir = common::temp_dir("study-resume");
    let study = study_in(&dir);
    let ev = Analytic { fail_above: 2.6 };
    let full = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    let journal = dir.join("journal.tsv");
    let first = SweepOptions {
        journal: Some(journal.clone()),
        max_new_cells: Some(17),
        ..SweepOptions::default()
    };
    let part = run_sweep(&study, &ev, &first).unwrap();
    assert_eq!(part.len(), 17);
    // Simulate a kill in the middle of writing a line: a torn tail is dropped on resume.
    let mut text = std::fs::read_to_string(&journal).unwrap();
    text.push_str("0\t5\t2\t1\t0\tscatter\tirregular\t3");
    std::fs::write(&journal, text).unwrap();
    // The resumed run computes only the rest (a counting evaluator would see 72 − 17 cells).
    let rest = SweepOptions {
        journal: Some(journal.clone()),
        resume: true,
        ..SweepOptions::default()
    };
    let resumed = run_sweep(&study, &ev, &rest).unwrap();
    assert_eq!(resumed, full);
    let lines = std::fs::read_to_string(&journal).unwrap().lines().count();
    assert_eq!(
        lines,
        1 + study.inputs.len() + full.len(),
        "header, one line per input file, one per cell"
    );
}

#[test]
fn a_journal_of_another_study_file_is_refused() {
    let dir = common::temp_dir("study-journal-hash");
    let study = study_in(&dir);
    let journal = dir.join("journal.tsv");
    let opts = SweepOptions {
        journal: Some(journal.clone()),
        max_new_cells: Some(2),
        ..SweepOptions::default()
    };
    run_sweep(&study, &Analytic { fail_above: 99.0 }, &opts).unwrap();
    let mut other = study.clone();
    other.inputs[0].sha256 = "0".repeat(64);
    let err = run_sweep(
        &other,
        &Analytic { fail_above: 99.0 },
        &SweepOptions {
            resume: true,
            ..opts
        },
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("analytic.toml: changed since the journal"),
        "{err}"
    );
}

#[test]
fn shards_merged_equal_the_full_run() {
    let dir = common::temp_dir("study-shards");
    let study = study_in(&dir);
    let ev = Analytic { fail_above: 2.6 };
    let full = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    let meta = output::study_metadata(&study, "t", None);
    for k in 1..=3 {
        let shard = Shard { k, n: 3 };
        let recs = run_sweep(
            &study,
            &ev,
            &SweepOptions {
                shard,
                ..SweepOptions::default()
            },
        )
        .unwrap();
        output::write_outputs(
            &wecstudy::study::shards::dir(&study, shard),
            &study,
            &recs,
            &meta,
            false,
        )
        .unwrap();
    }
    let merged = output::read_shards(&study).unwrap();
    assert_eq!(merged, full);
    // A missing shard is an error naming it.
    std::fs::remove_dir_all(wecstudy::study::shards::dir(&study, Shard { k: 2, n: 3 })).unwrap();
    let err = output::read_shards(&study).unwrap_err().to_string();
    assert!(err.contains("shard 2 of 3"), "{err}");
    // Duplicated cells are refused too.
    let err = merge_records(&study, vec![full.clone(), full[..1].to_vec()])
        .unwrap_err()
        .to_string();
    assert!(err.contains("twice"), "{err}");
}

#[test]
fn one_and_two_threads_give_identical_parquet_values() {
    let dir1 = common::temp_dir("study-threads-1");
    let dir2 = common::temp_dir("study-threads-2");
    let (s1, s2) = (study_in(&dir1), study_in(&dir2));
    let ev = Analytic { fail_above: 2.6 };
    let r1 = pool(1)
        .install(|| run_sweep(&s1, &ev, &SweepOptions::default()))
        .unwrap();
    let r2 = pool(2)
        .install(|| run_sweep(&s2, &ev, &SweepOptions::default()))
        .unwrap();
    let meta = output::study_metadata(&s1, "t", None);
    output::write_study(&s1, &r1, &meta).unwrap();
    output::write_study(&s2, &r2, &meta).unwrap();
    for f in [
        "cells.parquet",
        "power_w_scatter_phase_control.parquet",
        "aep.parquet",
    ] {
        let (a, _) = output::read_parquet(&s1.output_dir.join(f)).unwrap();
        let (b, _) = output::read_parquet(&s2.output_dir.join(f)).unwrap();
        assert!(a.equals_missing(&b), "{f} differs between 1 and 2 threads");
    }
}

#[test]
fn a_failing_cell_is_recorded_with_its_reason_and_the_sweep_goes_on() {
    let dir = common::temp_dir("study-fail");
    let study = study_in(&dir);
    let recs = run_sweep(
        &study,
        &Analytic { fail_above: 2.6 },
        &SweepOptions::default(),
    )
    .unwrap();
    let failed: Vec<&CellRecord> = recs.iter().filter(|r| r.status == Status::Failed).collect();
    // Hs = 3 m: 3 periods × 2 strategies × 2 seeds.
    assert_eq!(failed.len(), 12);
    assert!(
        failed
            .iter()
            .all(|r| r.message.contains("leaves the water") && r.metrics.is_none())
    );
    let m = Matrices::build(&study, &recs);
    assert_eq!(m.power[0].values[5], vec![None, None, None]);
    assert!(m.aep[0].occurrence_missing > 0.0);
}

/// A run whose energy balance closes worse than 1e-4 is kept but flagged, with the residual
/// in its row; the others carry no such message.
#[test]
fn cells_whose_energy_balance_does_not_close_are_flagged() {
    let dir = common::temp_dir("study-residual");
    let study = study_in(&dir);
    let recs = run_sweep(
        &study,
        &Analytic { fail_above: 99.0 },
        &SweepOptions::default(),
    )
    .unwrap();
    let mut flagged = 0;
    for r in &recs {
        let m = r.metrics.unwrap();
        let says = r.message.contains("energy balance closes only to");
        assert_eq!(says, m.energy_residual > 1e-4, "{r:?}");
        flagged += usize::from(says);
    }
    // Only the Hs = 3 m row (a = 1.06 m): 3 periods × 2 strategies × 2 seeds.
    assert_eq!(flagged, 12);
}

#[test]
fn latching_threshold_is_tuned_within_its_bounds() {
    let dir = common::temp_dir("study-latch");
    let study = study_in(&dir);
    let recs = run_sweep(
        &study,
        &Analytic { fail_above: 99.0 },
        &SweepOptions::default(),
    )
    .unwrap();
    for r in recs.iter().filter(|r| r.strategy == "phase_control") {
        let a = r.hs_m / (2.0 * 2f64.sqrt());
        let thr = r.latch_threshold_m.unwrap();
        assert!((thr / a - 0.4).abs() < 0.01, "threshold {thr} for a = {a}");
        // The damping it latched with is recorded: the PTO's, as it is not tuned jointly.
        assert!(
            matches!(&study.device.pto, wecstudy::simulation::PtoConfig::Ideal(p)
            if r.damping_n_s_per_m == Some(p.damping_n_s_per_m))
        );
        assert!(r.latch_duration_s.is_none() && r.damping_on_bound.is_none());
        assert_eq!(r.control_on_bound, r.on_bound);
    }
}

pub(crate) fn cli(args: &[&str], cwd: &Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run wecstudy")
}

#[test]
fn shards_partition_the_cells_exactly_once() {
    let study = study_in(Path::new("/tmp/never-written"));
    let all = study.cells();
    let mut seen = std::collections::BTreeSet::new();
    for k in 1..=5 {
        for c in (Shard { k, n: 5 }).select(all.clone()) {
            assert!(seen.insert(c.key), "cell {:?} in two shards", c.key);
        }
    }
    assert_eq!(seen.len(), all.len());
    // Whole sea states: each shard holds every strategy and seed of the sea states it owns.
    for k in 1..=5 {
        let part = (Shard { k, n: 5 }).select(all.clone());
        for c in &part {
            let sea = (c.key.grid, c.key.i_height, c.key.i_period);
            let whole = all
                .iter()
                .filter(|d| (d.key.grid, d.key.i_height, d.key.i_period) == sea)
                .count();
            let held = part
                .iter()
                .filter(|d| (d.key.grid, d.key.i_height, d.key.i_period) == sea)
                .count();
            assert_eq!(
                held, whole,
                "shard {k}/5 splits the sea state of {:?}",
                c.key
            );
        }
    }
    assert!(
        Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err() && Shard::parse("x").is_err()
    );
    assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
}

#[test]
fn journal_lines_round_trip_exactly_including_awkward_messages() {
    let study = study_in(Path::new("/tmp/never-written"));
    let cell = &study.cells()[7];
    let mut r = wecstudy::study::sweep::evaluate_cell(&study, &Analytic { fail_above: 99.0 }, cell);
    r.message = "tab\there\nnew line \\ backslash".into();
    let line = wecstudy::study::journal::encode(&r);
    assert!(!line.contains('\n'));
    assert_eq!(wecstudy::study::journal::decode(&line), Some(r.clone()));
    // A torn line is not a record.
    assert_eq!(
        wecstudy::study::journal::decode(&line[..line.len() - 4]),
        None
    );
}

#[test]
fn ranges_include_both_ends_without_round_off() {
    let v = wecstudy::study::grid::expand_range(0.5, 6.0, 0.5).unwrap();
    assert_eq!(v.len(), 12);
    assert_eq!((v[0], v[5], v[11]), (0.5, 3.0, 6.0));
    let v = wecstudy::study::grid::expand_range(0.1, 0.7, 0.1).unwrap();
    assert_eq!(v, vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
}

/// The analytic device with one seed of one sea state failing (seed 2 at Hs 1.5 m, Te 7 s):
/// the sweep's matrix is null there although seed 1 succeeded.
struct OneSeedFails(Analytic);

impl CellEvaluator for OneSeedFails {
    type Prepared = f64;
    fn prepare(&self, study: &Study, cell: &Cell) -> Result<f64> {
        if let SeaStateSpec::Irregular { hs, te, .. } = cell.sea
            && hs == 1.5
            && te == 7.0
            && cell.seed == Some(2)
        {
            return Err(Error::numerical("seed 2 diverged"));
        }
        self.0.prepare(study, cell)
    }
    fn evaluate(&self, k: &f64, cell: &Cell, p: &Strategy) -> Result<CellMetrics> {
        self.0.evaluate(k, cell, p)
    }
}

/// A heat map's CSV (`y \ x` header, then one row per Hs) as values, blank as `None`.
fn heat_map_csv(path: &Path) -> Vec<Vec<Option<f64>>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .skip(1)
                .map(|v| (!v.is_empty()).then(|| v.parse::<f64>().expect("a number")))
                .collect()
        })
        .collect()
}

#[test]
fn plot_draws_the_matrices_the_sweep_wrote_with_a_failed_seed_blank() {
    let dir = common::temp_dir("study-plot");
    // Strategy names that hint at nothing: the plot must take the ratio from the sweep.
    let text = study_text(&dir, "")
        .replace("name = \"phase_control\"", "name = \"alpha\"")
        .replace("name = \"linear_damping\"", "name = \"beta\"");
    let study = Study::parse(&text, "analytic.toml").expect("valid study");
    let ev = OneSeedFails(Analytic { fail_above: 99.0 });
    let records = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    let failed: Vec<&CellRecord> = records
        .iter()
        .filter(|r| r.status == Status::Failed)
        .collect();
    assert_eq!(failed.len(), 2, "seed 2 of one sea state, both strategies");
    output::write_study(&study, &records, &output::study_metadata(&study, "t", None)).unwrap();
    let res = &study.output_dir;
    wecstudy::cli::plot::run(&wecstudy::cli::plot::Args {
        results: res.clone(),
        out: None,
    })
    .unwrap();
    let (i, j) = (2, 1); // Hs 1.5 m, Te 7 s
    for s in ["alpha", "beta"] {
        let sweep = values(&res.join(format!("power_w_scatter_{s}.parquet")));
        let drawn = heat_map_csv(&res.join(format!("plots/scatter_{s}_power.csv")));
        assert_eq!(
            sweep[i][j], None,
            "{s}: the sweep's matrix is null where a seed failed"
        );
        assert_eq!(drawn[i][j], None, "{s}: and the heat map is blank there");
        for (a, b) in sweep.iter().flatten().zip(drawn.iter().flatten()) {
            match (a, b) {
                (Some(w), Some(kw)) => assert!(
                    (w * 1e-3 - kw).abs() <= 1e-9 * kw.abs(),
                    "{s}: {w} W vs {kw} kW"
                ),
                (None, None) => {}
                _ => panic!("{s}: the sweep has {a:?}, the heat map {b:?}"),
            }
        }
        assert_eq!(
            sweep.iter().flatten().filter(|v| v.is_some()).count(),
            6 * 3 - 1
        );
        assert!(res.join(format!("plots/scatter_{s}_aep.png")).is_file());
    }
    // The ratio is the sweep's own file (alpha / beta from the strategies' kinds).
    let ratio = values(&res.join("ratio_scatter_alpha_over_beta.parquet"));
    let drawn = heat_map_csv(&res.join("plots/scatter_ratio_alpha_over_beta.csv"));
    assert_eq!(drawn[i][j], None);
    assert_eq!(
        ratio.iter().flatten().filter(|v| v.is_some()).count(),
        drawn.iter().flatten().filter(|v| v.is_some()).count()
    );
    // A folder without a sweep's output is named in the error.
    let err = wecstudy::cli::plot::run(&wecstudy::cli::plot::Args {
        results: dir.join("nothing-here"),
        out: None,
    })
    .unwrap_err();
    assert!(format!("{err:#}").contains("cells.parquet"), "{err:#}");
}

#[test]
fn cells_parquet_reads_back_to_the_records_written() {
    let dir = common::temp_dir("study-cells-roundtrip");
    let study = study_in(&dir);
    let ev = OneSeedFails(Analytic { fail_above: 2.6 });
    let records = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    output::write_study(&study, &records, &output::study_metadata(&study, "t", None)).unwrap();
    let (back, _) = output::read_cells(&study.output_dir.join("cells.parquet")).unwrap();
    assert_eq!(back, records);
}

#[test]
fn later_seeds_run_at_the_parameters_tuned_on_the_first_and_alone_give_the_same_record() {
    let study = study_in(Path::new("/tmp/never-written"));
    let ev = Analytic { fail_above: 99.0 };
    let recs = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    let key = |r: &CellRecord| (r.key.grid, r.key.i_height, r.key.i_period, r.key.strategy);
    for r in recs.iter().filter(|r| r.key.i_seed > 0) {
        let first = recs
            .iter()
            .find(|f| f.key.i_seed == 0 && key(f) == key(r))
            .expect("the first seed's cell");
        assert!(first.evaluations > 1, "the first seed is tuned: {first:?}");
        assert_eq!(r.evaluations, 1, "one run at the tuned parameters: {r:?}");
        assert_eq!(
            (r.latch_threshold_m, r.damping_n_s_per_m, r.on_bound),
            (
                first.latch_threshold_m,
                first.damping_n_s_per_m,
                first.on_bound
            )
        );
        // The analytic seeds scale the power by 1 + 0.01 (seed mod 5): same parameters, so
        // the powers are in that ratio.
        let (p, p1) = (
            r.metrics.unwrap().mean_power_mech_w,
            first.metrics.unwrap().mean_power_mech_w,
        );
        assert!((p / p1 - 1.02 / 1.01).abs() < 1e-12, "{p} vs {p1}");
    }
    // A later seed's cell evaluated alone (as a shard or a resumed run may) tunes on the
    // first seed again and gives the sweep's record exactly.
    let cell = study
        .cells()
        .into_iter()
        .find(|c| c.key.i_seed == 1)
        .unwrap();
    let alone = wecstudy::study::sweep::evaluate_cell(&study, &ev, &cell);
    assert_eq!(Some(&alone), recs.iter().find(|r| r.key == cell.key));
}
