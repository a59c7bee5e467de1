//! Reliability, round 3 (issue 26), the results and the runs: links planted in a results
//! folder are never followed, a many-seed study holds a few wave records at a time and
//! journals its cells as they finish, usage errors exit 2, sea states beyond breaking are
//! flagged, a long run says so and reports progress off a terminal, and messages are for
//! people (no Debug text, no 300-digit numbers).

use crate::common;
use crate::reliability_data::peak_rss;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use wecstudy::Result;
use wecstudy::control::Strategy;
use wecstudy::study::grid::{Cell, Shard};
use wecstudy::study::sweep::{SweepOptions, run_sweep};
use wecstudy::study::{CellEvaluator, CellMetrics, Study};

const BIN: &str = env!("CARGO_BIN_EXE_wecstudy");

/// A stand-in device: power grows with Hs²; `prepare` can look at the journal.
struct Quick<'a> {
    /// The journal whose finished cells `prepare` counts (the most it saw is kept).
    journal: Option<&'a Path>,
    seen: Mutex<usize>,
}

impl CellEvaluator for Quick<'_> {
    type Prepared = ();
    fn prepare(&self, _: &Study, _: &Cell) -> Result<()> {
        if let Some(j) = self.journal {
            let n = std::fs::read_to_string(j)
                .map(|t| t.lines().filter(|l| l.contains("\tEND\t")).count())
                .unwrap_or(0);
            if let Ok(mut s) = self.seen.lock() {
                *s = (*s).max(n);
            }
        }
        Ok(())
    }
    fn evaluate(&self, _: &(), cell: &Cell, _: &Strategy) -> Result<CellMetrics> {
        Ok(CellMetrics {
            mean_power_mech_w: 1e4 * cell.sea.height().powi(2),
            max_stroke_m: 1.0,
            energy_residual: 1e-6,
            ..CellMetrics::default()
        })
    }
}

fn quick() -> Quick<'static> {
    Quick {
        journal: None,
        seen: Mutex::new(0),
    }
}

/// A study in `dir` (results in `dir/results/rel/`) with `seeds`, grid `hs` × `te`.
fn study(dir: &Path, seeds: usize, hs: &str, te: &str) -> PathBuf {
    let seeds: Vec<String> = (1..=seeds).map(|s| s.to_string()).collect();
    let f = dir.join("rel.toml");
    std::fs::write(
        &f,
        format!(
            "[study]\nname = \"rel\"\noutput_dir = \"{out}\"\ncharacteristic_width_m = 8.0\n\
             [simulation]\nduration_s = 10.0\nramp_s = 2.0\ntransient_s = 4.0\n\
             [waves]\nseeds = [{}]\n\
             [[grid]]\nname = \"g\"\nkind = \"irregular\"\nhs_m = {hs}\nte_s = {te}\n\
             [[strategy]]\nname = \"damping\"\nkind = \"linear_damping\"\ndamping_n_s_per_m = 2e5\n",
            seeds.join(", "),
            out = dir.join("results").display()
        ),
    )
    .unwrap();
    f
}

fn sweep(f: &Path, resume: bool) -> std::result::Result<(), String> {
    let s = Study::load(f).map_err(|e| e.to_string())?;
    wecstudy::cli::sweep::sweep(&s, &quick(), Shard::ALL, resume, false)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// A folder with one file, `precious`.
fn precious(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("precious"), "the user's data").unwrap();
    dir.to_path_buf()
}

fn intact(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("precious")).is_ok_and(|t| t == "the user's data")
        && std::fs::read_dir(dir).unwrap().count() == 1
}

#[test]
fn a_staging_folder_or_results_folder_planted_as_a_link_is_refused_and_its_target_kept() {
    for (i, planted) in [".rel.staging", "rel", ".rel.old"].into_iter().enumerate() {
        let dir = common::temp_dir(&format!("rel3-link-dir-{i}"));
        let f = study(&dir, 1, "[1.0]", "[6.0]");
        let target = precious(&dir.join("elsewhere"));
        std::fs::create_dir_all(dir.join("results")).unwrap();
        std::os::unix::fs::symlink(&target, dir.join("results").join(planted)).unwrap();
        let e = sweep(&f, false).unwrap_err();
        assert!(
            e.contains("symbolic link") && e.contains(planted),
            "{planted}: {e}"
        );
        assert!(intact(&target), "{planted}: the link's target was changed");
        assert!(
            std::fs::symlink_metadata(dir.join("results").join(planted))
                .unwrap()
                .file_type()
                .is_symlink(),
            "{planted}: the link was replaced"
        );
    }
}

#[test]
fn a_lock_or_journal_planted_as_a_link_is_refused_and_the_file_it_names_kept() {
    let dir = common::temp_dir("rel3-link-file");
    let f = study(&dir, 1, "[1.0]", "[6.0]");
    let results = dir.join("results");
    std::fs::create_dir_all(&results).unwrap();
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    std::os::unix::fs::symlink(&victim, results.join(".rel.lock")).unwrap();
    let e = sweep(&f, false).unwrap_err();
    assert!(
        e.contains("symbolic link") && e.contains(".rel.lock"),
        "{e}"
    );
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    std::fs::remove_file(results.join(".rel.lock")).unwrap();
    // The journal a resumed run keeps in its staging folder.
    std::fs::create_dir_all(results.join(".rel.staging")).unwrap();
    std::os::unix::fs::symlink(&victim, results.join(".rel.staging/journal.tsv")).unwrap();
    let e = sweep(&f, true).unwrap_err();
    assert!(
        e.contains("symbolic link") && e.contains("journal.tsv"),
        "{e}"
    );
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    // Without --resume the stale link is removed (itself), and the run goes on.
    sweep(&f, false).unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert!(results.join("rel/cells.parquet").is_file());
}

#[test]
fn a_temporary_file_name_planted_as_a_link_does_not_redirect_the_write() {
    let dir = common::temp_dir("rel3-link-tmp");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    let out = dir.join("summary.md");
    let tmp = dir.join(format!(".summary.md.tmp-{}", std::process::id()));
    std::os::unix::fs::symlink(&victim, &tmp).unwrap();
    wecstudy::atomic::write_atomic(&out, b"results").unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "results");
    assert!(
        std::fs::symlink_metadata(&tmp).is_err(),
        "the temporary name is left"
    );
}

#[test]
fn a_many_seed_study_journals_each_seed_before_preparing_the_next() {
    let dir = common::temp_dir("rel3-journal-early");
    let f = study(&dir, 40, "[1.0]", "[6.0]");
    let s = Study::load(&f).unwrap();
    let journal = dir.join("journal.tsv");
    let ev = Quick {
        journal: Some(&journal),
        seen: Mutex::new(0),
    };
    let opts = SweepOptions {
        journal: Some(journal.clone()),
        ..SweepOptions::default()
    };
    let records = run_sweep(&s, &ev, &opts).unwrap();
    assert_eq!(records.len(), 40);
    // Each worker journals its seed's cells before it prepares its next seed: with 40 seeds
    // of one sea state, a later preparation sees cells already in the journal (the old sweep
    // prepared all 40 before the first cell ran, and journalled none until the sea state ended).
    let seen = *ev.seen.lock().unwrap();
    assert!(
        seen >= 1,
        "no cell was journalled before the last seed was prepared"
    );
}

#[test]
fn a_many_seed_sweep_holds_a_few_wave_records_at_a_time() {
    let dir = common::temp_dir("rel3-memory");
    // 150 seeds of one sea state, records of 20 000 components (0.5 MB each).
    let f = study(&dir, 150, "[1.0]", "[6.0]");
    let text = std::fs::read_to_string(&f).unwrap().replace(
        "transient_s = 4.0",
        "transient_s = 4.0\nwave_components = 20000",
    );
    std::fs::write(&f, text).unwrap();
    let (code, out, peak_kb, t) =
        peak_rss(Command::new(BIN).args(["sweep", &f.display().to_string(), "--quiet"]));
    eprintln!("150-seed sweep: exit {code:?}, peak RSS {peak_kb} kB, {t:?}");
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("150 cells (0 failed)"), "{out}");
    // Measured here: 44 MB with each record built when its cells run; the old sweep held all
    // 150 at once: 143 MB, growing by 0.6 MB a seed.
    assert!(peak_kb < 80_000, "peak RSS {peak_kb} kB");
}

#[test]
fn usage_errors_exit_2_as_documented() {
    let dir = common::temp_dir("rel3-usage");
    let f = study(&dir, 1, "[1.0]", "[6.0]").display().to_string();
    for bad in ["0/4", "5/4", "x", "1/0"] {
        let o = Command::new(BIN)
            .args(["sweep", &f, "--shard", bad, "--quiet"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--shard {bad}: {err}");
        assert!(err.contains("--shard"), "--shard {bad}: {err}");
    }
}

#[test]
fn sea_states_beyond_breaking_are_flagged_in_their_cells_and_before_the_run() {
    let dir = common::temp_dir("rel3-breaking");
    // Hs 8 m at Te 3 s: Hs/λp = 0.46 (Tp 3.3 s, λp 17 m); the others within the limit.
    let f = study(&dir, 1, "[1.0, 8.0]", "[3.0, 10.0]");
    let o = Command::new(BIN)
        .args(["sweep", &f.display().to_string(), "--quiet"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("1 sea states are steeper than waves can be"),
        "{err}"
    );
    let journal = std::fs::read_to_string(dir.join("results/rel/journal.tsv")).unwrap();
    let cells: Vec<&str> = journal.lines().filter(|l| l.contains("\tEND\t")).collect();
    assert_eq!(cells.len(), 4);
    let flagged: Vec<&&str> = cells
        .iter()
        .filter(|l| l.contains("BEYOND BREAKING"))
        .collect();
    assert_eq!(flagged.len(), 1, "{journal}");
    assert!(flagged[0].contains("Hs/λp = 0.46"), "{}", flagged[0]);
    // In the steepness the limit uses: DNV's 1/15 at Tp ≤ 8 s, 1/25 from 15 s.
    use wecstudy::study::grid::SeaStateSpec;
    let sea = |hs: f64, tp: f64| SeaStateSpec::Irregular {
        hs,
        te: 0.9 * tp,
        tp,
    };
    let (s, limit) = sea(8.0, 3.0 / 0.9).steepness();
    assert!((s - 8.0 / (9.81 * (3.0f64 / 0.9).powi(2) / std::f64::consts::TAU)).abs() < 1e-12);
    assert_eq!(limit, 1.0 / 15.0);
    assert!((sea(1.0, 15.0).steepness().1 - 1.0 / 25.0).abs() < 1e-15);
    assert!(sea(6.0, 9.9).breaking_note().is_none());
}

#[test]
fn a_long_study_is_announced_and_progress_is_printed_off_a_terminal() {
    let dir = common::temp_dir("rel3-progress");
    let f = study(&dir, 1, "[1.0, 2.0]", "[6.0, 8.0]");
    let o = Command::new(BIN)
        .args(["sweep", &f.display().to_string()])
        .env("WECSTUDY_PROGRESS_SECONDS", "0")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("wecstudy: 4 cells to run"), "{err}");
    assert!(err.contains("/4 cells ("), "{err}");
    // 2·10⁶ cells: a warning before any cell.
    let big = study(
        &dir,
        5000,
        "{ start = 0.5, stop = 10.0, step = 0.5 }",
        "{ start = 1.0, stop = 20.0, step = 1.0 }",
    );
    let s = Study::load(&big).unwrap();
    assert_eq!(s.cells().len(), 2_000_000);
    let mut child = Command::new(BIN)
        .args(["sweep", &big.display().to_string(), "--quiet"])
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // The warning is the first line; the run is then stopped.
    let mut first = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stderr.take().unwrap()),
        &mut first,
    )
    .unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(first.contains("warning: 2000000 cells to run"), "{first}");
}

#[test]
fn messages_have_no_debug_text_and_no_300_digit_numbers() {
    let dir = common::temp_dir("rel3-messages");
    // A failed cell's line: `seed 1`, not `seed Some(1)`.
    let f = study(&dir, 1, "[1.0]", "[6.0]");
    let text = std::fs::read_to_string(&f)
        .unwrap()
        .replace("ramp_s = 2.0", "ramp_s = 2.0\nmax_steps = 10");
    std::fs::write(&f, text).unwrap();
    let o = Command::new(BIN)
        .args(["sweep", &f.display().to_string(), "--quiet"])
        .output()
        .unwrap();
    let out = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains("seed 1") && !out.contains("Some("), "{out}");
    // A 1e300 in the study file is written 1e300.
    let sub2 = dir.join("huge");
    std::fs::create_dir_all(&sub2).unwrap();
    let f2 = study(&sub2, 1, "[-1e300]", "[6.0]");
    let e = Study::load(&f2).unwrap_err().to_string();
    assert!(e.contains("1e300") && e.len() < 300, "{e}");
    // A duplicated journal line names the cell for a person.
    let s = Study::load(&f).unwrap();
    let rec = wecstudy::study::sweep::evaluate_cell(&s, &quick(), &s.cells()[0]);
    let e = wecstudy::study::sweep::merge_records(&s, vec![vec![rec.clone()], vec![rec]])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("grid 1, height 1, period 1, strategy 1, seed 1") && !e.contains("CellKey"),
        "{e}"
    );
    // A 250-character grid name: refused at load, not after the computing.
    let g = "g".repeat(250);
    let sub3 = dir.join("long");
    std::fs::create_dir_all(&sub3).unwrap();
    let f3 = study(&sub3, 1, "[1.0]", "[6.0]");
    let text = std::fs::read_to_string(&f3)
        .unwrap()
        .replace("name = \"g\"", &format!("name = \"{g}\""));
    std::fs::write(&f3, text).unwrap();
    let e = Study::load(&f3).unwrap_err().to_string();
    assert!(
        e.contains("grid[0].name") && e.contains("64"),
        "{}",
        &e[..e.len().min(400)]
    );
    // `merge` computes nothing: no "on 0 threads".
    let sub4 = dir.join("merge");
    std::fs::create_dir_all(&sub4).unwrap();
    let f4 = study(&sub4, 1, "[1.0, 2.0]", "[6.0]");
    for k in 1..=2 {
        let o = Command::new(BIN)
            .args([
                "sweep",
                &f4.display().to_string(),
                "--shard",
                &format!("{k}/2"),
                "--quiet",
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = Command::new(BIN)
        .args(["merge", &f4.display().to_string()])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && out.contains("merged") && !out.contains("0 threads"),
        "{out}"
    );
}

#[test]
fn simulate_out_a_folder_is_refused_before_the_run_and_leaves_no_temporary_file() {
    let dir = common::temp_dir("rel3-simulate-out");
    let f = dir.join("s.toml");
    std::fs::write(
        &f,
        "[simulation]\nduration_s = 20.0\nramp_s = 2.0\ntransient_s = 5.0\n",
    )
    .unwrap();
    let out = dir.join("folder");
    std::fs::create_dir_all(&out).unwrap();
    let o = Command::new(BIN)
        .args([
            "simulate",
            &f.display().to_string(),
            "--height",
            "1",
            "--period",
            "8",
            "--out",
            &out.display().to_string(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("is a folder"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    // And a rename that fails for another reason removes its temporary file too.
    let e = wecstudy::atomic::write_atomic(&out, b"x")
        .unwrap_err()
        .to_string();
    assert!(e.contains("is a directory"), "{e}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
}
