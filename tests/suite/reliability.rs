//! Reliability (issue 18): provenance of every input, results folders written as a unit under
//! a lock, invalid cells failed, exit codes, truncated BEM files, resource limits, journal
//! checksums, and the one resolution of `device.hydro`.

use crate::common;

use std::path::{Path, PathBuf};

use wecstudy::control::Strategy;
use wecstudy::output;
use wecstudy::output::unit::Unit;
use wecstudy::study::grid::{Cell, Shard};
use wecstudy::study::sweep::{OUTSIDE_VALIDITY_LIMIT, SweepOptions, evaluate_cell, run_sweep};
use wecstudy::study::{CellEvaluator, CellMetrics, Status, Study};
use wecstudy::{Error, Result};

/// A stand-in device: power grows with Hs; cells above `fail_above` fail; the buoy is
/// outside the linear model for `outside` of the time; `radiation_limit_w` is the Falnes
/// limit it reports (none: not checked).
struct Fake {
    fail_above: f64,
    outside: f64,
    residual: f64,
    radiation_limit_w: Option<f64>,
}

const FAKE: Fake = Fake {
    fail_above: 99.0,
    outside: 0.0,
    residual: 1e-6,
    radiation_limit_w: None,
};

impl CellEvaluator for Fake {
    type Prepared = ();
    fn prepare(&self, _: &Study, cell: &Cell) -> Result<()> {
        if cell.sea.height() > self.fail_above {
            return Err(Error::numerical("the stand-in fails here"));
        }
        Ok(())
    }
    fn evaluate(&self, _: &(), cell: &Cell, p: &Strategy) -> Result<CellMetrics> {
        let x = match *p {
            Strategy::LinearDamping { damping_n_s_per_m } => damping_n_s_per_m.ln(),
            _ => 1.0,
        };
        Ok(CellMetrics {
            mean_power_mech_w: 1e4 * cell.sea.height().powi(2) * (1.0 - 0.01 * (x - 12.0).powi(2)),
            mean_power_elec_w: None,
            max_stroke_m: 1.0,
            max_wire_tension_n: None,
            latched_fraction: 0.0,
            slack_fraction: None,
            retightenings: None,
            curtailed_energy: None,
            time_at_speed_limit: None,
            settled: None,
            outside_validity_fraction: self.outside,
            submerged_fraction: 0.0,
            emerged_fraction: 0.0,
            reentry_speed_m_per_s: None,
            threshold_used_m: None,
            energy_residual: self.residual,
            radiation_limit_w: self.radiation_limit_w,
            ..CellMetrics::default()
        })
    }
}

/// A small study in `dir` (results in `dir/results/rel/`), `device.hydro = hydro`, the
/// linear-damping strategy called `strategy`.
fn study_text(dir: &Path, hydro: &str, strategy: &str, grid: &str) -> String {
    format!(
        r#"
[study]
name = "rel"
output_dir = "{out}"
characteristic_width_m = 8.0
[device]
hydro = "{hydro}"
[simulation]
duration_s = 200.0
ramp_s = 20.0
transient_s = 80.0
[waves]
seeds = [1, 2]
[[grid]]
name = "{grid}"
kind = "irregular"
hs_m = [1.0, 2.0, 3.0]
te_s = [6.0, 8.0]
[[strategy]]
name = "{strategy}"
kind = "linear_damping"
tune = {{ lower = 1.0e5, upper = 2.0e6, max_evaluations = 5 }}
"#,
        out = dir.join("results").display()
    )
}

/// Writes a study file and three WAMIT-named files beside it (their content matters only for
/// their hashes here: the stand-in evaluator reads no BEM data).
fn study_with_wamit_files(dir: &Path) -> PathBuf {
    for ext in ["1", "3", "hst"] {
        std::fs::write(dir.join(format!("buoy.{ext}")), format!("data {ext}\n")).unwrap();
    }
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(dir, "buoy", "linear_damping", "iec")).unwrap();
    f
}

fn load(f: &Path) -> Study {
    Study::load(f).unwrap()
}

#[test]
fn every_input_file_is_hashed_into_the_study_and_the_metadata() {
    let dir = common::temp_dir("rel-inputs");
    let f = study_with_wamit_files(&dir);
    let study = load(&f);
    let paths: Vec<&str> = study.inputs.iter().map(|i| i.path.as_str()).collect();
    let d = dir.display();
    assert_eq!(
        paths,
        [
            f.display().to_string(),
            format!("{d}/buoy.1"),
            format!("{d}/buoy.3"),
            format!("{d}/buoy.hst")
        ]
    );
    assert_eq!(study.inputs[0].sha256, study.hash);
    let meta = output::study_metadata(&study, "t", None);
    let listed = output::metadata_value(&meta, "wecstudy.inputs").unwrap();
    // `sha256sum` format, one line per input.
    assert_eq!(listed.lines().count(), 4, "{listed}");
    let hst = wecstudy::study::provenance::sha256_hex(b"data hst\n");
    assert!(listed.contains(&format!("{hst}  {d}/buoy.hst")), "{listed}");
}

#[test]
fn resume_refuses_a_journal_when_a_bem_file_changed_and_names_it() {
    let dir = common::temp_dir("rel-resume-bem");
    let f = study_with_wamit_files(&dir);
    let study = load(&f);
    let journal = dir.join("journal.tsv");
    let opts = SweepOptions {
        journal: Some(journal.clone()),
        max_new_cells: Some(3),
        ..SweepOptions::default()
    };
    run_sweep(&study, &FAKE, &opts).unwrap();
    std::fs::write(dir.join("buoy.hst"), "data hst, edited\n").unwrap();
    let edited = load(&f);
    let err = run_sweep(
        &edited,
        &FAKE,
        &SweepOptions {
            resume: true,
            ..opts.clone()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("buoy.hst") && err.contains("changed since the journal"),
        "{err}"
    );
    // With the file restored, the journal is taken.
    std::fs::write(dir.join("buoy.hst"), "data hst\n").unwrap();
    let back = run_sweep(
        &load(&f),
        &FAKE,
        &SweepOptions {
            resume: true,
            max_new_cells: None,
            ..opts
        },
    )
    .unwrap();
    assert_eq!(back.len(), study.cells().len());
}

#[test]
fn merge_refuses_shards_run_on_different_bem_files_and_names_the_file() {
    let dir = common::temp_dir("rel-merge-bem");
    let f = study_with_wamit_files(&dir);
    for k in 1..=2 {
        if k == 2 {
            std::fs::write(dir.join("buoy.3"), "data 3, another run\n").unwrap();
        }
        let study = load(&f);
        wecstudy::cli::sweep::sweep(&study, &FAKE, Shard { k, n: 2 }, false, false).unwrap();
    }
    let err = output::read_shards(&load(&f)).unwrap_err().to_string();
    assert!(
        err.contains("buoy.3") && err.contains("shard 1 of 2"),
        "{err}"
    );
}

#[test]
fn a_renamed_strategy_leaves_no_stale_matrix_and_no_temporary_file_stays() {
    let dir = common::temp_dir("rel-stale");
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(&dir, "builtin", "damping_a", "iec")).unwrap();
    let study = load(&f);
    wecstudy::cli::sweep::sweep(&study, &FAKE, Shard::ALL, false, false).unwrap();
    let res = dir.join("results/rel");
    assert!(res.join("power_w_iec_damping_a.parquet").is_file());
    // Left by a killed run: a temporary file in the folder and a half-written staging folder.
    std::fs::write(res.join(".cells.parquet.tmp-4242"), "half").unwrap();
    std::fs::create_dir_all(dir.join("results/.rel.staging")).unwrap();
    std::fs::write(dir.join("results/.rel.staging/summary.md"), "half").unwrap();
    std::fs::write(&f, study_text(&dir, "builtin", "damping_b", "iec")).unwrap();
    let (_, files) =
        wecstudy::cli::sweep::sweep(&load(&f), &FAKE, Shard::ALL, false, false).unwrap();
    let names: Vec<String> = std::fs::read_dir(&res)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(res.join("power_w_iec_damping_b.parquet").is_file());
    assert!(
        !names
            .iter()
            .any(|n| n.contains("damping_a") || n.contains(".tmp-")),
        "{names:?}"
    );
    assert_eq!(files.len(), names.len(), "{files:?} vs {names:?}");
    assert!(!dir.join("results/.rel.staging").exists());
}

#[test]
fn a_second_concurrent_sweep_of_the_same_output_is_refused_with_a_clear_message() {
    let dir = common::temp_dir("rel-lock");
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(&dir, "builtin", "linear_damping", "iec")).unwrap();
    let study = load(&f);
    let first = Unit::begin(&study.output_dir, None, false).unwrap();
    let err = wecstudy::cli::sweep::sweep(&study, &FAKE, Shard::ALL, false, false)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("another wecstudy run is writing these results")
            && err.contains(&format!("pid {}", std::process::id())),
        "{err}"
    );
    // And through the command line, which exits non-zero without touching the folder.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(["sweep", &f.display().to_string(), "--quiet"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("another wecstudy run"), "{stderr}");
    drop(first);
    // The first run's lock file is still there, as a killed run leaves it: not held, taken over.
    wecstudy::cli::sweep::sweep(&study, &FAKE, Shard::ALL, false, false).unwrap();
}

#[test]
fn a_cell_mostly_outside_the_linear_model_is_failed_and_kept_out_of_the_matrices() {
    let dir = common::temp_dir("rel-validity");
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(&dir, "builtin", "linear_damping", "iec")).unwrap();
    let study = load(&f);
    let cell = &study.cells()[0];
    let bad = Fake {
        outside: 0.86,
        ..FAKE
    };
    let r = evaluate_cell(&study, &bad, cell);
    assert_eq!(r.status, Status::Failed, "{}", r.message);
    assert!(r.message.contains("86.0 %") && r.message.contains("outside the linear model"));
    let m = wecstudy::study::matrix::Matrices::build(&study, &[r]);
    assert!(m.power[0].values.iter().flatten().all(|v| v.is_none()));
    // Brief excursions (below the limit) are noted, not failed.
    let brief = Fake {
        outside: OUTSIDE_VALIDITY_LIMIT / 2.0,
        ..FAKE
    };
    let r = evaluate_cell(&study, &brief, cell);
    assert_eq!(r.status, Status::Ok);
    assert!(r.message.contains("outside the linear model's validity"));
}

#[test]
fn a_grid_name_that_is_not_a_plain_file_name_is_refused_at_load() {
    let dir = common::temp_dir("rel-grid-name");
    for bad in ["../../x", "a/b", "", "x y"] {
        let text = study_text(&dir, "builtin", "linear_damping", bad);
        let e = Study::parse(&text, "g.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("g.toml:") && e.contains("grid[0].name"),
            "{bad:?}: {e}"
        );
    }
}

#[test]
fn exit_codes_tell_a_scheduler_whether_cells_failed_or_were_flagged() {
    use wecstudy::cli::outcome::{EXIT_FAILED_CELLS, EXIT_FLAGGED_CELLS, exit_status};
    let dir = common::temp_dir("rel-exit");
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(&dir, "builtin", "linear_damping", "iec")).unwrap();
    let study = load(&f);
    let run = |ev: &Fake| run_sweep(&study, ev, &SweepOptions::default()).unwrap();
    assert_eq!(exit_status(&run(&FAKE)).unwrap(), 0);
    let some = Fake {
        fail_above: 2.5,
        ..FAKE
    };
    assert_eq!(exit_status(&run(&some)).unwrap(), EXIT_FAILED_CELLS);
    let flagged = Fake {
        residual: 1e-3,
        ..FAKE
    };
    assert_eq!(exit_status(&run(&flagged)).unwrap(), EXIT_FLAGGED_CELLS);
    // A mean power above the Falnes limit is a physics check's flag too (a model error).
    let above_bound = Fake {
        radiation_limit_w: Some(1.0),
        ..FAKE
    };
    assert_eq!(exit_status(&run(&above_bound)).unwrap(), EXIT_FLAGGED_CELLS);
    let all = Fake {
        fail_above: 0.0,
        ..FAKE
    };
    let e = exit_status(&run(&all)).unwrap_err().to_string();
    assert!(e.contains("every cell failed"), "{e}");
}

#[test]
fn cli_sweep_whose_every_cell_fails_exits_non_zero() {
    let dir = common::temp_dir("rel-cli-allfail");
    let f = dir.join("rel.toml");
    // A step budget of 10 ends every run early: every cell fails.
    let text = study_text(&dir, "builtin", "linear_damping", "iec")
        .replace("transient_s = 80.0", "transient_s = 80.0\nmax_steps = 10");
    std::fs::write(&f, text).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(["sweep", &f.display().to_string(), "--quiet"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("every cell failed"), "{stderr}");
}

#[test]
fn limits_are_checked_at_load_before_any_simulation() {
    let dir = common::temp_dir("rel-limits");
    let f = dir.join("rel.toml");
    let base = study_text(&dir, "builtin", "linear_damping", "iec");
    // Too many wave components: refused by the study's validation.
    let text = base.replace(
        "transient_s = 80.0",
        "transient_s = 80.0\nwave_components = 2000000000",
    );
    let e = Study::parse(&text, "w.toml").unwrap_err().to_string();
    assert!(
        e.contains("simulation.wave_components") && e.contains("limit"),
        "{e}"
    );
    // A record too long for the excitation's grid: refused at load by `sweep`, not per cell.
    let text = base.replace("duration_s = 200.0", "duration_s = 1.0e9");
    std::fs::write(&f, text).unwrap();
    let t0 = std::time::Instant::now();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args(["sweep", &f.display().to_string(), "--quiet"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("simulation.duration_s"), "{stderr}");
    assert!(!dir.join("results/rel").exists());
    assert!(t0.elapsed().as_secs() < 60);
}

#[test]
fn too_many_threads_are_capped_at_the_cores_available() {
    let cores = std::thread::available_parallelism().unwrap().get();
    assert_eq!(wecstudy::cli::sweep::worker_threads(Some(2000)), cores);
    assert_eq!(wecstudy::cli::sweep::worker_threads(None), cores);
    assert_eq!(wecstudy::cli::sweep::worker_threads(Some(1)), 1);
}

fn journal_after_three_cells(name: &str) -> (Study, PathBuf, SweepOptions) {
    let dir = common::temp_dir(name);
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(&dir, "builtin", "linear_damping", "iec")).unwrap();
    let study = load(&f);
    let journal = dir.join("journal.tsv");
    let opts = SweepOptions {
        journal: Some(journal.clone()),
        max_new_cells: Some(3),
        ..SweepOptions::default()
    };
    run_sweep(&study, &FAKE, &opts).unwrap();
    (
        study,
        journal.clone(),
        SweepOptions {
            resume: true,
            max_new_cells: None,
            ..opts
        },
    )
}

#[test]
fn a_journal_line_edited_to_nan_is_not_trusted() {
    let (study, journal, resume) = journal_after_three_cells("rel-journal-nan");
    let text = std::fs::read_to_string(&journal).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let n = lines.len();
    // The mean power of the last record (field 18) becomes NaN.
    let mut f: Vec<String> = lines[n - 1].split('\t').map(String::from).collect();
    f[17] = "NaN".into();
    lines[n - 1] = f.join("\t");
    std::fs::write(&journal, lines.join("\n") + "\n").unwrap();
    let e = run_sweep(&study, &FAKE, &resume).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}:{n}:", journal.display())) && e.contains("does not check"),
        "{e}"
    );
}

#[test]
fn a_duplicated_journal_line_is_not_trusted() {
    let (study, journal, resume) = journal_after_three_cells("rel-journal-dup");
    let mut text = std::fs::read_to_string(&journal).unwrap();
    let last = text.lines().last().unwrap().to_string();
    text.push_str(&last);
    text.push('\n');
    std::fs::write(&journal, &text).unwrap();
    let e = run_sweep(&study, &FAKE, &resume).unwrap_err().to_string();
    assert!(e.contains("recorded a second time"), "{e}");
}

#[test]
fn a_directory_as_device_hydro_is_named_a_directory() {
    let dir = common::temp_dir("rel-hydro-dir");
    std::fs::create_dir_all(dir.join("bemdir")).unwrap();
    let text = study_text(&dir, "bemdir", "linear_damping", "iec");
    let e = Study::parse(&text, &dir.join("d.toml").display().to_string())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("device.hydro") && e.contains("is a directory") && e.contains(".nc"),
        "{e}"
    );
}

fn copy_sphere(to: &Path) -> bool {
    let Some(d) = common::shared_data() else {
        return false;
    };
    std::fs::create_dir_all(to).unwrap();
    for ext in ["1", "3", "hst"] {
        std::fs::copy(
            d.join(format!("wamit/sphere_r5_h50/sphere.{ext}")),
            to.join(format!("sphere.{ext}")),
        )
        .unwrap();
    }
    true
}

#[test]
fn simulate_resolves_device_hydro_from_the_study_files_folder_as_sweep_does() {
    let dir = common::temp_dir("rel-simulate-rel");
    if !copy_sphere(&dir.join("sub")) {
        return;
    }
    let f = dir.join("sub/s.toml");
    std::fs::write(
        &f,
        "[device]\nhydro = \"sphere\"\nmass_kg = 2.68e5\n[simulation]\nduration_s = 30.0\nramp_s = 5.0\ntransient_s = 10.0\n",
    )
    .unwrap();
    // From the parent folder: `sphere` is beside the study file, not in the current directory.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args([
            "simulate",
            "sub/s.toml",
            "--height",
            "1",
            "--period",
            "8",
            "--strategy",
            "linear_damping",
            "--param",
            "damping_n_s_per_m=2e5",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("mean power"));
}

#[test]
fn a_failed_simulate_writes_no_file_and_calls_a_stiff_run_stiff() {
    let dir = common::temp_dir("rel-simulate-fail");
    let out = dir.join("run.parquet");
    let f = dir.join("s.toml");
    std::fs::write(
        &f,
        "[simulation]\nduration_s = 60.0\nramp_s = 5.0\ntransient_s = 10.0\nmax_steps = 20000\n",
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wecstudy"))
        .args([
            "simulate",
            &f.display().to_string(),
            "--height",
            "1",
            "--period",
            "8",
            "--strategy",
            "linear_damping",
            "--param",
            "damping_n_s_per_m=1e15",
            "--out",
            &out.display().to_string(),
        ])
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!o.status.success(), "{text}");
    assert!(!out.exists(), "a partial time series was written: {text}");
    assert!(
        text.contains("stiff") && !text.contains("tighten simulation.rtol"),
        "{text}"
    );
}

/// The sphere's files in `dir`, the `.hst` replaced by `hst`; the load's error.
fn load_with_hst(dir: &Path, edit: impl Fn(&str) -> String) -> Option<String> {
    if !copy_sphere(dir) {
        return None;
    }
    let p = dir.join("sphere.hst");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, edit(&text)).unwrap();
    let stem = dir.join("sphere").display().to_string();
    Some(
        match wecstudy::hydro::HydroData::load(&stem, &Default::default()) {
            Ok(h) => format!("loaded, C33 = {}", h.hydrostatic[(2, 2)]),
            Err(e) => e.to_string(),
        },
    )
}

#[test]
fn a_hst_cut_inside_its_last_number_is_refused() {
    let dir = common::temp_dir("rel-hst-cut");
    // The sphere's C33 row moved last, then cut to `7.8487` as a copy stopped there would.
    let Some(e) = load_with_hst(&dir, |t| {
        let (c33, rest): (Vec<&str>, Vec<&str>) = t
            .lines()
            .skip(1)
            .partition(|l| l.split_whitespace().take(2).eq(["3", "3"]));
        let head = t.lines().next().unwrap();
        let last = c33[0];
        let cut = &last[..last.find('.').unwrap() + 5];
        format!("{head}\n{}\n{cut}", rest.join("\n"))
    }) else {
        return;
    };
    assert!(
        e.contains("sphere.hst:37:") && e.contains("cut short"),
        "{e}"
    );
}

#[test]
fn a_hst_missing_rows_is_refused_not_read_as_zeros() {
    let dir = common::temp_dir("rel-hst-rows");
    let Some(e) = load_with_hst(&dir, |t| {
        t.lines().take(20).map(|l| format!("{l}\n")).collect()
    }) else {
        return;
    };
    assert!(e.contains("sphere.hst") && e.contains("are missing"), "{e}");
}

#[test]
fn wamit_numeric_files_are_read_in_linear_time() {
    // 16 000 and 64 000 periods of a one-mode body: 4× the data must cost about 4× (measured
    // here, debug build: 0.14 s and 0.62 s), not the 16× of a scan per period (before: 0.48 s
    // and 7.6 s; the issue's 100 000 periods took 9.7 s).
    let time = |n: usize| {
        let mut one = String::from("header\n");
        let mut three = String::from("header\n");
        for k in 0..n {
            let per = 1.0 + k as f64 * 1e-3;
            one += &format!("{per:.6E} 3 3 1.0E+00 1.0E-01\n");
            three += &format!("{per:.6E} 0.0 3 1.0E+00 0.0E+00 1.0E+00 0.0E+00\n");
        }
        let t0 = std::time::Instant::now();
        let h = wecstudy::hydro::wamit::parse_numeric(
            "big",
            &one,
            &three,
            "h\n 3 3 1.0E+00\n",
            &Default::default(),
        )
        .unwrap();
        assert_eq!(h.omega.len(), n);
        t0.elapsed().as_secs_f64()
    };
    let (t1, t2) = (time(16_000), time(64_000));
    assert!(t2 / t1 < 10.0, "16 000 periods {t1:.3} s, 64 000 {t2:.3} s");
}

#[test]
fn a_range_too_long_to_count_is_an_error_not_an_overflow() {
    // Found by tests/suite/fuzz.rs: `te_s` stop edited to 13.0e30 overflowed the value count.
    let dir = common::temp_dir("rel-range");
    let text = study_text(&dir, "builtin", "linear_damping", "iec").replace(
        "te_s = [6.0, 8.0]",
        "te_s = { start = 4.0, stop = 13.0e30, step = 1.0 }",
    );
    let e = Study::parse(&text, "r.toml").unwrap_err().to_string();
    assert!(e.starts_with("r.toml:") && e.contains("too many"), "{e}");
}

/// Power grows with the damping, but above 4e5 N·s/m the buoy leaves the linear model for a
/// fifth of the time.
struct LeavesTheModel;

impl CellEvaluator for LeavesTheModel {
    type Prepared = ();
    fn prepare(&self, _: &Study, _: &Cell) -> Result<()> {
        Ok(())
    }
    fn evaluate(&self, _: &(), _: &Cell, p: &Strategy) -> Result<CellMetrics> {
        let b = match *p {
            Strategy::LinearDamping { damping_n_s_per_m } => damping_n_s_per_m,
            _ => 1.0,
        };
        Ok(CellMetrics {
            mean_power_mech_w: 1e3 * b.ln(),
            mean_power_elec_w: None,
            max_stroke_m: 1.0,
            max_wire_tension_n: None,
            latched_fraction: 0.0,
            slack_fraction: None,
            retightenings: None,
            curtailed_energy: None,
            time_at_speed_limit: None,
            settled: None,
            outside_validity_fraction: if b > 4e5 { 0.2 } else { 0.0 },
            submerged_fraction: 0.0,
            emerged_fraction: 0.0,
            reentry_speed_m_per_s: None,
            threshold_used_m: None,
            energy_residual: 1e-6,
            ..CellMetrics::default()
        })
    }
}

#[test]
fn tuning_keeps_to_settings_the_linear_model_can_answer_for() {
    let dir = common::temp_dir("rel-valid-tune");
    let f = dir.join("rel.toml");
    std::fs::write(&f, study_text(&dir, "builtin", "linear_damping", "iec")).unwrap();
    let study = load(&f);
    let records = run_sweep(&study, &LeavesTheModel, &SweepOptions::default()).unwrap();
    for r in &records {
        assert_eq!(r.status, Status::Ok, "{}", r.message);
        let b = r.damping_n_s_per_m.unwrap();
        assert!(b <= 4e5, "tuned damping {b} leaves the model");
    }
}
