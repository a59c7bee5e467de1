//! The share of the bound (issue 28): each strategy's mean power per sea state over the
//! bound's (`latch_optimal`), written as `share_of_bound_<grid>_<strategy>.parquet` and CSV,
//! and the summary's "Share of the bound" figures (AEP over the common sea states, share per
//! sea-state class). Held by hand-computed values on synthetic records (exact arithmetic), by
//! a real sweep whose share files are the power matrices' quotient, and by the study page,
//! whose cell box and table show the files' numbers.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use wecstudy::output::bound_share::{BOUND_TOLERANCE, QUANTITY, SeaClass, share_summary};
use wecstudy::output::matrices::read_matrix;
use wecstudy::output::summary_markdown;
use wecstudy::study::grid::CellKey;
use wecstudy::study::matrix::{Matrices, Matrix};
use wecstudy::study::schema::GridKind;
use wecstudy::study::{CellMetrics, CellRecord, Status, Study};

use crate::browser::{BIN, Server, chromium};
use crate::web_page::open_study;

/// A study of three sea states (Hs 1, 2.5, 4 m at Te 8 s: one per class), two seeds, a
/// threshold rule, the bound, linear damping and a second bound (the rule: the first
/// `latch_optimal` is the bound, the second gets its share like any strategy).
const SYNTHETIC: &str = r#"
[study]
name = "synthetic"
output_dir = "/tmp/never-written"
characteristic_width_m = 8.0
[device]
hydro = "builtin"
[device.pto]
kind = "ideal"
[simulation]
duration_s = 300.0
[waves]
spectrum = "jonswap"
gamma = 3.3
seeds = [1, 2]
[[grid]]
name = "g"
kind = "irregular"
hs_m = [1.0, 2.5, 4.0]
te_s = [8.0]
[[strategy]]
name = "thr"
kind = "latch_threshold"
tune = { lower = 0.0, upper = 1.2, scale = "half_height", max_evaluations = 4 }
[[strategy]]
name = "bound"
kind = "latch_optimal"
tune = { lower = 4.0, upper = 16.0, max_evaluations = 3 }
[[strategy]]
name = "damp"
kind = "linear_damping"
tune = { lower = 2.0e4, upper = 5.0e6, max_evaluations = 4 }
[[strategy]]
name = "bound_fine"
kind = "latch_optimal"
tune = { lower = 4.0, upper = 16.0, max_evaluations = 3 }
"#;

/// The mean mechanical power of each seed (W), per strategy and height; `None`: failed.
const POWER: [(&str, [[Option<f64>; 2]; 3]); 4] = [
    (
        "thr",
        [
            [Some(3.0), Some(5.0)],
            [Some(12.0), Some(12.0)],
            [Some(20.0), Some(28.0)],
        ],
    ),
    (
        "bound",
        [
            [Some(8.0), Some(8.0)],
            [Some(16.0), Some(16.0)],
            [Some(32.0), Some(32.0)],
        ],
    ),
    (
        "damp",
        [
            [Some(2.0), Some(2.0)],
            [Some(4.0), Some(4.0)],
            [Some(6.0), None],
        ],
    ),
    (
        "bound_fine",
        [
            [Some(8.0), Some(8.0)],
            [Some(16.5), Some(16.5)],
            [Some(32.0), Some(32.0)],
        ],
    ),
];

fn synthetic_records() -> Vec<CellRecord> {
    let mut out = Vec::new();
    for (s, (name, rows)) in POWER.iter().enumerate() {
        for (i, seeds) in rows.iter().enumerate() {
            for (k, p) in seeds.iter().enumerate() {
                out.push(CellRecord {
                    key: CellKey {
                        grid: 0,
                        i_height: i,
                        i_period: 0,
                        strategy: s,
                        i_seed: k,
                    },
                    grid: "g".into(),
                    wave_kind: GridKind::Irregular,
                    hs_m: [1.0, 2.5, 4.0][i],
                    te_s: 8.0,
                    tp_s: 8.86,
                    strategy: name.to_string(),
                    seed: Some(k as u64 + 1),
                    duration_s: 300.0,
                    damping_n_s_per_m: Some(2e5),
                    latch_threshold_m: None,
                    latch_duration_s: None,
                    horizon_s: None,
                    metrics: p.map(|w| CellMetrics {
                        mean_power_mech_w: w,
                        max_stroke_m: 1.0,
                        energy_residual: 1e-6,
                        ..CellMetrics::default()
                    }),
                    wave_power_flux_w_per_m: 1e4,
                    evaluations: 1,
                    on_bound: None,
                    damping_on_bound: None,
                    control_on_bound: None,
                    status: if p.is_some() {
                        Status::Ok
                    } else {
                        Status::Failed
                    },
                    message: String::new(),
                });
            }
        }
    }
    out
}

#[test]
fn the_share_of_the_bound_of_synthetic_records_is_the_hand_computed_one() {
    let study = Study::parse(SYNTHETIC, "synthetic.toml").expect("the synthetic study reads");
    let records = synthetic_records();
    let m = Matrices::build(&study, &records);
    let shares = wecstudy::output::bound_share::share_matrices(&m.power, "bound");
    let share = |s: &str| -> Vec<Option<f64>> {
        shares
            .iter()
            .find(|x| x.strategy == s)
            .unwrap_or_else(|| panic!("no share matrix of {s}"))
            .values
            .iter()
            .map(|r| r[0])
            .collect()
    };
    // Seed means over the bound's: 4/8, 12/16, 24/32; 2/8, 4/16, none (a seed failed).
    assert_eq!(share("thr"), [Some(0.5), Some(0.75), Some(0.75)]);
    assert_eq!(share("damp"), [Some(0.25), Some(0.25), None]);
    assert_eq!(
        share("bound_fine"),
        [Some(1.0), Some(16.5 / 16.0), Some(1.0)]
    );
    assert!(
        shares.iter().all(|x| x.strategy != "bound"),
        "the bound's own share"
    );
    assert_eq!(
        wecstudy::output::bound_share::bound_strategy(&study),
        Some("bound"),
        "the first latch_optimal is the bound"
    );

    // Occurrence 1/4, 1/8, 1/2 and 2 h/yr: weights 1/2, 1/4, 1. The common sea states are the
    // first two (damp failed in the third): thr (4·½ + 12·¼) / (8·½ + 16·¼) = 5/8.
    let occ = Matrix {
        quantity: "occurrence".into(),
        strategy: String::new(),
        values: vec![vec![Some(0.25)], vec![Some(0.125)], vec![Some(0.5)]],
        ..m.power[0].clone()
    };
    let sum = &share_summary(&m.power, Some(&occ), "bound", 2.0)[0];
    assert_eq!((sum.common, sum.total, sum.weighted), (2, 3, true));
    assert_eq!(sum.class_counts, [1, 1, 0]);
    let of = |s: &str| {
        sum.strategies
            .iter()
            .find(|x| x.strategy == s)
            .unwrap_or_else(|| panic!("no {s}"))
    };
    assert_eq!(of("thr").aep_wh, Some(5.0));
    assert_eq!(of("bound").aep_wh, Some(8.0));
    assert_eq!(of("damp").aep_wh, Some(2.0));
    assert_eq!(of("thr").share, 0.625);
    assert_eq!(of("damp").share, 0.25);
    assert_eq!(of("bound").share, 1.0);
    assert_eq!(of("bound_fine").share, (4.0 + 4.125) / 8.0);
    assert_eq!(of("thr").classes, [Some(0.5), Some(0.75), None]);
    assert_eq!(of("damp").classes, [Some(0.25), Some(0.25), None]);
    // 16.5/16 = 1.031 is above 1 + the bound's tolerance: the summary counts it.
    assert_eq!(of("bound_fine").above_bound, 1);
    assert_eq!(of("thr").above_bound, 0);

    // Without a site every common sea state weighs the same: thr (4 + 12) / (8 + 16).
    let even = &share_summary(&m.power, None, "bound", 0.0)[0];
    let thr = even
        .strategies
        .iter()
        .find(|x| x.strategy == "thr")
        .unwrap();
    assert_eq!((thr.share, thr.aep_wh), (16.0 / 24.0, None));
    // The summary prints them.
    let md = summary_markdown(&study, &records, &m);
    assert!(
        md.contains("## Share of the bound `bound` — grid `g`"),
        "{md}"
    );
    assert!(md.contains("Over the 2 of 3 sea states"), "{md}");
    assert!(md.contains("thr | 66.7 % | 0\n"), "{md}");
    assert!(md.contains("thr | 50.0 % | 75.0 % | —\n"), "{md}");
    assert!(md.contains("bound_fine | 102.1 % | 1\n"), "{md}");
}

#[test]
fn the_sea_state_classes_are_the_issues_small_design_and_large() {
    let class = |h: f64| SeaClass::of(h);
    for h in [0.5, 1.0, 1.5] {
        assert_eq!(class(h), SeaClass::Small, "{h}");
    }
    for h in [1.75, 2.0, 2.5, 3.0, 3.25] {
        assert_eq!(class(h), SeaClass::Design, "{h}");
    }
    for h in [3.5, 4.0, 6.0] {
        assert_eq!(class(h), SeaClass::Large, "{h}");
    }
    assert_eq!(
        SeaClass::Small.label(GridKind::Regular),
        "small (H ≤ 1.5 m)"
    );
}

/// A tiny real study: the built-in buoy, two irregular sea states, short records; the
/// threshold rule, predictive AR, the bound and linear damping, each tuned; a site.
fn tiny_study(dir: &Path) -> String {
    format!(
        r#"
[study]
name = "tiny_bound"
description = "Two sea states: threshold, predictive AR and linear damping against the bound."
output_dir = "{out}"
objective = "mechanical"
characteristic_width_m = 8.0
[device]
hydro = "builtin"
mass_kg = 25000.0
[device.pto]
kind = "ideal"
damping_n_s_per_m = 2.0e5
[simulation]
duration_s = 240.0
ramp_s = 20.0
transient_s = 60.0
rtol = 5e-6
atol = 5e-7
[waves]
spectrum = "jonswap"
gamma = 3.3
seeds = [1]
[[grid]]
name = "tiny"
kind = "irregular"
hs_m = [1.5, 2.5]
te_s = [8.0]
[[strategy]]
name = "threshold"
kind = "latch_threshold"
tune = {{ lower = 0.0, upper = 1.2, scale = "half_height", max_evaluations = 5, tolerance = 0.05 }}
[[strategy]]
name = "predictive_ar"
kind = "latch_predictive"
tune = {{ lower = 6.0, upper = 12.0, max_evaluations = 3, tolerance = 0.2 }}
[[strategy]]
name = "bound"
kind = "latch_optimal"
tune = {{ lower = 12.0, upper = 20.0, max_evaluations = 3, tolerance = 0.2 }}
[[strategy]]
name = "damping"
kind = "linear_damping"
tune = {{ lower = 2.0e4, upper = 5.0e6, max_evaluations = 6, tolerance = 0.05 }}
[site]
name = "northern North Sea"
model = "haver_nyhus"
grid = "tiny"
hours_per_year = 8766.0
"#,
        out = dir.display()
    )
}

/// The tiny study swept once (`wecstudy sweep`), its results folder.
fn tiny_results() -> &'static (PathBuf, PathBuf) {
    static R: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    R.get_or_init(|| {
        let dir = crate::common::temp_dir("bound_share");
        let results = dir.join("results");
        std::fs::create_dir_all(&results).expect("results dir");
        let file = dir.join("tiny_bound.toml");
        std::fs::write(&file, tiny_study(&results)).expect("write study");
        let out = Command::new(BIN)
            .args(["sweep", "--quiet"])
            .arg(&file)
            .output()
            .expect("run sweep");
        assert!(
            out.status.success(),
            "sweep failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        (results, file)
    })
}

fn values(m: &Matrix) -> Vec<Option<f64>> {
    m.values.iter().flatten().copied().collect()
}

#[test]
fn a_sweeps_share_of_the_bound_is_its_power_over_the_bounds_and_never_above_the_bound() {
    let (results, _) = tiny_results();
    let dir = results.join("tiny_bound");
    let power = |s: &str| {
        read_matrix(
            &dir.join(format!("power_w_tiny_{s}.parquet")),
            "power_w",
            "tiny",
            s,
        )
        .unwrap_or_else(|e| panic!("{e}"))
    };
    let bound = power("bound");
    for s in ["threshold", "predictive_ar", "damping"] {
        let path = dir.join(format!("{QUANTITY}_tiny_{s}.parquet"));
        let share = read_matrix(&path, QUANTITY, "tiny", s).unwrap_or_else(|e| panic!("{e}"));
        let p = power(s);
        assert_eq!(share.heights, p.heights);
        assert_eq!(share.periods, p.periods);
        for ((v, x), b) in values(&share).iter().zip(values(&p)).zip(values(&bound)) {
            let (v, x, b) = (
                v.expect("a share in every sea state"),
                x.unwrap(),
                b.unwrap(),
            );
            eprintln!(
                "{s}: {:.1} kW / bound {:.1} kW = share {v:.4}",
                x / 1e3,
                b / 1e3
            );
            assert!((v - x / b).abs() <= 1e-12, "{s}: {v} against {x}/{b}");
            assert!(v <= 1.0 + BOUND_TOLERANCE, "{s} beats the bound: {v}");
            assert!(v > 0.0, "{s}: {v}");
        }
        // The CSV carries the same numbers.
        let csv = std::fs::read_to_string(dir.join(format!("{QUANTITY}_tiny_{s}.csv")))
            .expect("the share's CSV");
        let from_csv: Vec<f64> = csv
            .lines()
            .skip(1)
            .flat_map(|l| l.split(',').skip(1).map(|x| x.parse::<f64>().unwrap()))
            .collect();
        let parquet: Vec<f64> = values(&share).into_iter().flatten().collect();
        assert_eq!(from_csv, parquet, "{s}: CSV against Parquet");
    }
    assert!(
        !dir.join(format!("{QUANTITY}_tiny_bound.parquet")).exists(),
        "the bound's share of itself"
    );
    // The summary's section, and `report` and `plot` read the files back.
    let summary = std::fs::read_to_string(dir.join("summary.md")).expect("summary.md");
    assert!(
        summary.contains("## Share of the bound `bound` — grid `tiny`")
            && summary.contains("Over the 2 of 2 sea states"),
        "{summary}"
    );
    let r = wecstudy::report::StudyResults::load(&dir).expect("the results read back");
    assert_eq!(r.bound.as_deref(), Some("bound"));
    let html = wecstudy::report::render(&r);
    assert!(
        html.contains("data-quantity=\"share_of_bound\"") && html.contains("class=\"share\""),
        "the report has no share maps or table"
    );
    let plots = results.join("plots");
    let out = Command::new(BIN)
        .arg("plot")
        .arg(&dir)
        .arg("--out")
        .arg(&plots)
        .output()
        .expect("run plot");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(plots.join("tiny_threshold_share_of_bound.svg").is_file());
}

#[test]
fn the_study_page_shows_each_cells_share_of_the_bound_as_the_file_holds_it() {
    let Some(browser) = chromium() else { return };
    let (results, file) = tiny_results();
    let dir = results.join("tiny_bound");
    let server = Server::start(results, file);
    let mut tab = open_study(&browser, &server, "/studies/tiny_bound", 1400);
    let s = "predictive_ar";
    let share = read_matrix(
        &dir.join(format!("{QUANTITY}_tiny_{s}.parquet")),
        QUANTITY,
        "tiny",
        s,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // The map's cell (Hs 2.5 m) clicked: the box says its share, as the file has it.
    tab.eval(&format!(
        "document.querySelector('svg.heatmap[data-quantity={QUANTITY}][data-strategy={s}] .cell[data-i=\"1\"][data-j=\"0\"]').dispatchEvent(new MouseEvent('click', {{bubbles: true}})); true"
    ));
    let shown = tab.wait(
        "document.querySelector('#cell-share .share') && document.querySelector('#cell-share .share').textContent",
        20,
        "the cell box shows no share of the bound",
        "document.querySelector('#cell-detail').outerHTML.slice(0, 400)",
    );
    let shown = shown.as_str().unwrap_or("");
    let pct: f64 = shown
        .trim_end_matches('%')
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("not a percentage: {shown}"));
    let want = share.values[1][0].expect("a share at Hs 2.5 m");
    eprintln!("cell box: {shown}; file {want}");
    // Printed to 0.01 %.
    assert!(
        (pct - 100.0 * want).abs() <= 0.005 + 1e-9,
        "{pct} % against {want}"
    );
    // The table's figure: the AEP share over the common sea states, from the files.
    let table = tab.eval(&format!(
        "document.querySelector('table.share tr[data-strategy={s}] td.share-all').textContent"
    ));
    let table: f64 = table
        .as_str()
        .unwrap_or("")
        .trim_end_matches('%')
        .trim()
        .parse()
        .unwrap_or(f64::NAN);
    let r = wecstudy::report::StudyResults::load(&dir).expect("read back");
    let occ = r
        .matrices
        .iter()
        .find(|m| m.quantity == "occurrence")
        .expect("occurrence");
    let power = |n: &str| {
        read_matrix(
            &dir.join(format!("power_w_tiny_{n}.parquet")),
            "power_w",
            "tiny",
            n,
        )
        .unwrap()
    };
    let (p, b) = (power(s), power("bound"));
    let weighted = |m: &Matrix| -> f64 {
        (0..2)
            .map(|i| m.values[i][0].unwrap() * occ.values[i][0].unwrap())
            .sum()
    };
    let want = weighted(&p) / weighted(&b);
    eprintln!("table: {table} %; files {want}");
    assert!(
        (table - 100.0 * want).abs() <= 0.05 + 1e-9,
        "{table} % against {want}"
    );
    // The share maps share one colour scale from 0 to 100 % (or the largest share, were
    // one above 1): every map's bar reads so.
    let largest = r
        .matrices
        .iter()
        .filter(|m| m.quantity == QUANTITY)
        .flat_map(values)
        .flatten()
        .fold(1.0, f64::max);
    let bars = tab.eval(&format!(
        "[...document.querySelectorAll('svg.heatmap[data-quantity={QUANTITY}]')].map(m => [m.querySelector('.bar-lo').textContent, m.querySelector('.bar-hi').textContent])"
    ));
    let bar = serde_json::json!([
        "0.00 %",
        wecstudy::report::svg::format_value(QUANTITY, largest)
    ]);
    let want = serde_json::json!([bar.clone(), bar.clone(), bar]);
    assert_eq!(bars, want);
}
