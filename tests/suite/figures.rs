//! The plotting layer, `wecstudy plot` and `wecstudy figures` write decodable images and their data.

use crate::common;

use std::path::Path;

use wecstudy::figures::{HeatMap, LineFigure, Panel, Series};

/// Walks a PNG's chunks: checks the signature, reads IHDR, and requires IDAT data and a final
/// IEND. Returns (width, height, bytes of compressed image data).
fn png_info(path: &Path) -> (u32, u32, usize) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: not a PNG signature",
        path.display()
    );
    let mut at = 8;
    let (mut w, mut h, mut idat, mut ended) = (0, 0, 0usize, false);
    while at + 12 <= b.len() {
        let len = u32::from_be_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize;
        let kind = &b[at + 4..at + 8];
        assert!(
            at + 12 + len <= b.len(),
            "{}: chunk runs past the end",
            path.display()
        );
        let data = &b[at + 8..at + 8 + len];
        match kind {
            b"IHDR" => {
                w = u32::from_be_bytes([data[0], data[1], data[2], data[3]]);
                h = u32::from_be_bytes([data[4], data[5], data[6], data[7]]);
            }
            b"IDAT" => idat += len,
            b"IEND" => ended = true,
            _ => {}
        }
        at += 12 + len;
    }
    assert!(ended, "{}: no IEND chunk", path.display());
    (w, h, idat)
}

/// A figure file set: PNG decodable with drawn content, SVG with text, CSV with rows.
fn assert_figure(dir: &Path, stem: &str, min_csv_lines: usize) {
    let png = dir.join(format!("{stem}.png"));
    let (w, h, idat) = png_info(&png);
    assert!(w >= 600 && h >= 400, "{stem}.png is {w}×{h}");
    // a blank white image of this size deflates to ~1-2 kB; axes, text and lines are far more
    assert!(
        idat > 8_000,
        "{stem}.png has only {idat} bytes of image data: is it blank?"
    );
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))
        .unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
    assert!(
        svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
        "{stem}.svg is not a whole SVG"
    );
    assert!(svg.contains("<text"), "{stem}.svg has no text");
    let csv = std::fs::read_to_string(dir.join(format!("{stem}.csv")))
        .unwrap_or_else(|e| panic!("{stem}.csv: {e}"));
    assert!(
        csv.lines().count() >= min_csv_lines,
        "{stem}.csv has {} lines",
        csv.lines().count()
    );
}

#[test]
fn line_figure_writes_decodable_png_svg_and_its_data() {
    let dir = common::temp_dir("line");
    let t: Vec<f64> = (0..400).map(|i| i as f64 * 0.1).collect();
    let eta: Vec<f64> = t
        .iter()
        .map(|t| 1.13 * (std::f64::consts::TAU * t / 8.0).cos())
        .collect();
    let q: Vec<f64> = t
        .iter()
        .map(|t| 0.9 * (std::f64::consts::TAU * t / 8.0 - 0.4).cos())
        .collect();
    let mut gappy = q.clone();
    gappy[100] = f64::NAN;
    let files = LineFigure::new("Heave and elevation, regular wave H = 2.26 m, T = 8 s")
        .share_x()
        .panel(Panel::new("time t [s]", "η [m]").series(Series::dashed("η", t.clone(), eta)))
        .panel(
            Panel::new("time t [s]", "heave q₃ [m]")
                .series(Series::line("q₃", t.clone(), q))
                .series(Series::line("with a gap", t, gappy)),
        )
        .save(&dir, "two_panels")
        .unwrap();
    assert_eq!(files.len(), 3);
    // one header and one row per time (three series share the times: one column each)
    assert_figure(&dir, "two_panels", 1 + 400);
    let csv = std::fs::read_to_string(dir.join("two_panels.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "time t [s],η [m]: η,heave q₃ [m]: q₃,heave q₃ [m]: with a gap"
    );
    let (_, h, _) = png_info(&dir.join("two_panels.png"));
    assert_eq!(
        h,
        60 + 2 * 380,
        "two stacked panels of 380 px under a 60 px title"
    );
}

#[test]
fn log_axes_and_markers_draw() {
    let dir = common::temp_dir("loglog");
    let atol: Vec<f64> = (3..=10).map(|k| 10f64.powi(-k)).collect();
    let err: Vec<f64> = atol.iter().map(|a| 3.0 * a.powf(0.8)).collect();
    LineFigure::new("Error against tolerance")
        .panel(
            Panel::new("atol", "RMS error [m/s]")
                .log_x()
                .log_y()
                .series(Series::line_markers("regular", atol, err)),
        )
        .save(&dir, "loglog")
        .unwrap();
    assert_figure(&dir, "loglog", 9);
}

#[test]
fn heat_map_writes_decodable_png_svg_and_matrix_csv() {
    let dir = common::temp_dir("heatmap");
    let te: Vec<f64> = (5..=12).map(|t| t as f64).collect();
    let hs: Vec<f64> = (1..=6).map(|h| h as f64 * 0.5).collect();
    let values: Vec<Vec<f64>> = hs
        .iter()
        .map(|h| {
            te.iter()
                .map(|t| {
                    if *h > 2.5 && *t < 6.0 {
                        f64::NAN
                    } else {
                        0.49 * h * h * t * 3.0
                    }
                })
                .collect()
        })
        .collect();
    HeatMap::new(
        "Mean mechanical power, synthetic",
        "Te [s]",
        "Hs [m]",
        "mean power [kW]",
    )
    .columns(te)
    .rows(hs)
    .values(values)
    .save(&dir, "power")
    .unwrap();
    assert_figure(&dir, "power", 7);
    let csv = std::fs::read_to_string(dir.join("power.csv")).unwrap();
    assert!(
        csv.starts_with("Hs [m] \\ Te [s],5,6,7,8,9,10,11,12\n0.5,"),
        "{csv}"
    );
}

/// A synthetic sweep output in the study's schema: two strategies, two seeds, one failed cell.
#[test]
fn figures_command_writes_each_thesis_figure_as_png_svg_and_csv() {
    let dir = common::temp_dir("thesis");
    let args = wecstudy::cli::figures::Args {
        out: dir.clone(),
        only: Vec::new(),
        quick: true,
    };
    let made = wecstudy::cli::figures::make(&args).unwrap();
    assert_eq!(made.len(), wecstudy::cli::figures::FIGURES.len());
    let index = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for m in &made {
        assert_eq!(m.files.len(), 3, "fig {}: {:?}", m.id, m.files);
        let stem = m.files[0]
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap()
            .to_string();
        // a header and at least three data rows (the quick tolerance study has three tolerances)
        assert_figure(&dir, &stem, 4);
        assert!(!m.headline.is_empty());
        assert!(
            index.contains(&format!("![Figure {}]({stem}.png)", m.id)),
            "index lacks fig {}",
            m.id
        );
    }
}

#[test]
fn figures_command_rejects_an_unknown_figure_by_name() {
    let args = wecstudy::cli::figures::Args {
        out: common::temp_dir("thesis_bad"),
        only: vec!["9.9".into()],
        quick: true,
    };
    let msg = wecstudy::cli::figures::make(&args).unwrap_err().to_string();
    assert!(msg.contains("--only") && msg.contains("9.9"), "{msg}");
}
