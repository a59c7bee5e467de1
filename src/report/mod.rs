//! `report.html`: one self-contained page of a study's results (inline CSS, inline SVG
//! heat maps, no script, nothing fetched) to send to a colleague: the description, device
//! and numerics, every matrix, the AEP, the share of the bound (maps and tables, when the
//! study has a `latch_optimal` bound), the failed or flagged cells and the provenance.
//!
//! ```no_run
//! use wecstudy::report::{StudyResults, render};
//! let r = StudyResults::load("results/north_sea".as_ref())?;
//! let html = render(&r);
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! # Ok::<(), wecstudy::Error>(())
//! ```

pub mod compare;
pub mod results;
pub mod svg;

use std::fmt::Write as _;

pub use results::StudyResults;

use crate::study::matrix::Matrix;
use crate::study::sweep::Status;
use svg::{caption, esc_html};

/// The report's style sheet (also the web app's, so both look alike).
pub const CSS: &str = include_str!("report.css");

/// Metadata keys shown as provenance, with their label.
pub const PROVENANCE: [(&str, &str); 17] = [
    ("wecstudy.version", "wecstudy version"),
    ("wecstudy.git_commit", "git commit"),
    ("wecstudy.study_file", "study file"),
    ("wecstudy.study_sha256", "study file SHA-256"),
    ("wecstudy.started_utc", "sweep started (UTC)"),
    ("wecstudy.objective", "objective"),
    ("wecstudy.hydrostatics", "hydrostatics"),
    ("wecstudy.rtol", "rtol"),
    ("wecstudy.atol", "atol"),
    ("wecstudy.seeds", "seeds"),
    ("wecstudy.spectrum", "spectrum"),
    ("wecstudy.te_over_tp", "Te/Tp"),
    ("wecstudy.duration_s", "duration (s)"),
    ("wecstudy.ramp_s", "ramp (s)"),
    ("wecstudy.transient_s", "transient (s)"),
    ("wecstudy.wave_components", "wave components"),
    ("wecstudy.shard", "shard"),
];

/// The study file's description and its `[device]`, `[simulation]` and `[waves]` tables,
/// as TOML text, when the study file is at hand.
fn study_tables(r: &StudyResults) -> (Option<String>, Vec<(String, String)>) {
    let Some(doc) = r
        .study_text
        .as_deref()
        .and_then(|t| toml::from_str::<toml::Table>(t).ok())
    else {
        return (None, Vec::new());
    };
    let description = doc
        .get("study")
        .and_then(|s| s.get("description"))
        .and_then(|d| d.as_str())
        .map(str::to_string);
    let tables = ["device", "simulation", "waves", "site"]
        .iter()
        .filter_map(|name| {
            let t = doc.get(*name)?.as_table()?;
            let mut wrapped = toml::Table::new();
            wrapped.insert((*name).to_string(), toml::Value::Table(t.clone()));
            Some((name.to_string(), toml::to_string(&wrapped).ok()?))
        })
        .collect();
    (description, tables)
}

/// The AEP table as HTML rows.
pub fn aep_table(r: &StudyResults) -> String {
    let mut s = String::from(
        "<table class=\"aep\"><tr><th>strategy</th><th>AEP (MWh/yr)</th><th>occurrence covered</th><th>occurrence in failed cells</th><th>hours/yr</th></tr>",
    );
    for a in &r.aep {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{:.1}</td><td>{:.2} %</td><td>{:.2} %</td><td>{}</td></tr>",
            esc_html(&a.strategy),
            a.aep_wh / 1e6,
            100.0 * a.occurrence_covered,
            100.0 * a.occurrence_missing,
            a.hours_per_year
        );
    }
    s.push_str("</table>");
    s
}

/// The summary's "Share of the bound" tables as HTML (nothing without a bound): per grid
/// the AEP over the common sea states with its share of the bound's, and the share per
/// sea-state class; each share's full value in `data-value`.
pub fn share_tables(r: &StudyResults) -> String {
    use crate::output::bound_share::{BOUND_TOLERANCE, SeaClass};
    let mut s = String::new();
    for x in r.share_summary() {
        let _ = write!(
            s,
            "<section class=\"share\" data-grid=\"{g}\"><h2>Share of the bound <code>{b}</code>, grid <code>{g}</code></h2>\
<p>Over the <span class=\"share-common\">{c}</span> of {t} sea states where every strategy has a value ({w}).</p>\
<table class=\"share\"><tr><th>strategy</th>{aep}<th>share of the bound</th>",
            g = esc_html(&x.grid),
            b = esc_html(&x.bound),
            c = x.common,
            t = x.total,
            w = if x.weighted {
                "weighted by the site's occurrence"
            } else {
                "no site: each sea state weighs the same"
            },
            aep = if x.weighted {
                "<th>AEP, common sea states (MWh/yr)</th>"
            } else {
                ""
            }
        );
        for (k, c) in SeaClass::ALL.iter().enumerate() {
            let _ = write!(
                s,
                "<th>{} [{}]</th>",
                esc_html(&c.label(x.kind)),
                x.class_counts[k]
            );
        }
        let _ = write!(
            s,
            "<th>sea states above the bound (&gt; 1 + {:.1} %)</th></tr>",
            100.0 * BOUND_TOLERANCE
        );
        for st in &x.strategies {
            let name = esc_html(&st.strategy);
            let _ = write!(s, "<tr data-strategy=\"{name}\"><td>{name}</td>");
            if let Some(e) = st.aep_wh {
                let _ = write!(s, "<td>{:.1}</td>", e / 1e6);
            }
            let _ = write!(
                s,
                "<td class=\"share-all\" data-value=\"{:e}\">{:.1} %</td>",
                st.share,
                100.0 * st.share
            );
            for c in st.classes {
                match c {
                    Some(v) => {
                        let _ = write!(
                            s,
                            "<td class=\"share-class\" data-value=\"{v:e}\">{:.1} %</td>",
                            100.0 * v
                        );
                    }
                    None => s.push_str("<td>–</td>"),
                }
            }
            let _ = write!(s, "<td>{}</td></tr>", st.above_bound);
        }
        s.push_str("</table></section>");
    }
    s
}

/// The provenance table.
pub fn provenance_table(r: &StudyResults) -> String {
    let mut s = String::from("<table class=\"meta\">");
    for (key, label) in PROVENANCE {
        let _ = write!(
            s,
            "<tr><th>{label}</th><td><code>{}</code></td></tr>",
            esc_html(r.meta(key))
        );
    }
    s.push_str("</table>");
    s
}

/// The failed or flagged cells as a table.
pub fn flagged_table(r: &StudyResults) -> String {
    let flagged = r.flagged();
    if flagged.is_empty() {
        return "<p>No cell failed or was flagged.</p>".to_string();
    }
    let mut s = String::from(
        "<table class=\"flagged\"><tr><th>grid</th><th>strategy</th><th>H/Hs (m)</th><th>T/Te (s)</th><th>seed</th><th>status</th><th>message</th></tr>",
    );
    for c in flagged {
        let _ = write!(
            s,
            "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            c.status.name(),
            esc_html(&c.grid),
            esc_html(&c.strategy),
            c.hs_m,
            c.te_s,
            c.seed.map_or("–".to_string(), |s| s.to_string()),
            c.status.name(),
            esc_html(&c.message)
        );
    }
    s.push_str("</table>");
    s
}

/// Every matrix as a heat map, one `<h2>` section of maps per quantity (the matrices come
/// ordered by quantity); with `captions`, the unit in the heading and a caption per map (the
/// report), else the title alone (the interactive study page, which shows values on hover).
///
/// With `shared`, the maps of one quantity and grid share one colour scale (one colour is
/// one value on every strategy's map: comparable by eye; the share of the bound's is 0–100 %,
/// [`svg::shared_scale`]); else each map has its own.
pub fn heatmap_sections(matrices: &[Matrix], captions: bool, shared: bool) -> String {
    let mut s = String::new();
    let mut current = "";
    for m in matrices {
        let scale = if shared {
            svg::shared_scale(
                &m.quantity,
                matrices
                    .iter()
                    .filter(|o| o.quantity == m.quantity && o.grid == m.grid),
            )
        } else {
            svg::scale_of([m])
        };
        if m.quantity != current {
            if !current.is_empty() {
                s.push_str("</div>");
            }
            current = &m.quantity;
            let (unit, _, title) = svg::display_unit(&m.quantity);
            let unit = if captions && !unit.is_empty() {
                format!(" ({unit})")
            } else {
                String::new()
            };
            let _ = write!(s, "<h2>{title}{unit}</h2><div class=\"maps\">");
        }
        if captions {
            let _ = write!(
                s,
                "<figure>{}<figcaption>{}</figcaption></figure>",
                svg::heatmap_on(m, scale),
                esc_html(&caption(m))
            );
        } else {
            let _ = write!(s, "<figure>{}</figure>", svg::heatmap_on(m, scale));
        }
    }
    if !current.is_empty() {
        s.push_str("</div>");
    }
    s
}

/// The mean-power difference `a − b` of two strategies, one matrix per grid where both have
/// a power matrix on the same sea states (quantity `power_difference_w`, strategy
/// `a_minus_b`); a cell is empty where either is.
pub fn power_difference(matrices: &[Matrix], a: &str, b: &str) -> Vec<Matrix> {
    let power = |name: &str, grid: &str| {
        matrices
            .iter()
            .find(|m| m.quantity == "power_w" && m.strategy == name && m.grid == grid)
    };
    matrices
        .iter()
        .filter(|m| m.quantity == "power_w" && m.strategy == a)
        .filter_map(|ma| {
            let mb = power(b, &ma.grid)?;
            (ma.heights == mb.heights && ma.periods == mb.periods).then(|| Matrix {
                quantity: "power_difference_w".into(),
                grid: ma.grid.clone(),
                kind: ma.kind,
                strategy: format!("{a}_minus_{b}"),
                heights: ma.heights.clone(),
                periods: ma.periods.clone(),
                values: ma
                    .values
                    .iter()
                    .zip(&mb.values)
                    .map(|(ra, rb)| {
                        ra.iter()
                            .zip(rb)
                            .map(|(x, y)| Some((*x)? - (*y)?))
                            .collect()
                    })
                    .collect(),
            })
        })
        .collect()
}

/// The ratio the study compares (`[study] ratio`, as its ratio matrix names it): numerator
/// and denominator strategies.
fn ratio_pair(r: &StudyResults) -> Option<(&str, &str)> {
    r.matrices
        .iter()
        .find(|m| m.quantity == "ratio")
        .and_then(|m| m.strategy.split_once("_over_"))
}

/// A study's results in a few lines, for the top of its report and page: the AEP of each
/// strategy and the ratio the study compares, the cells failed or flagged, the physical
/// bounds check (the line `summary.md` has).
pub fn summary_block(r: &StudyResults) -> String {
    let mut s =
        String::from("<section class=\"summary\" id=\"summary-block\"><h2>Summary</h2><ul>");
    if !r.aep.is_empty() {
        let list: Vec<String> = r
            .aep
            .iter()
            .map(|a| {
                format!(
                    "<b>{}</b> <span class=\"aep\" data-strategy=\"{}\">{:.1}</span> MWh/yr",
                    esc_html(&a.strategy),
                    esc_html(&a.strategy),
                    a.aep_wh / 1e6
                )
            })
            .collect();
        let _ = write!(s, "<li>AEP: {}", list.join(", "));
        let aep = |name: &str| r.aep.iter().find(|a| a.strategy == name).map(|a| a.aep_wh);
        if let Some((a, b)) = ratio_pair(r)
            && let (Some(x), Some(y)) = (aep(a), aep(b))
            && y > 0.0
        {
            let _ = write!(
                s,
                "; {} / {} = <span id=\"aep-ratio\">{:.3}</span>",
                esc_html(a),
                esc_html(b),
                x / y
            );
        }
        s.push_str("</li>");
    }
    let failed = r
        .records
        .iter()
        .filter(|c| c.status == Status::Failed)
        .count();
    let _ = write!(
        s,
        "<li>{} cells: {} failed, {} failed or flagged (listed below).</li><li>{}</li></ul></section>",
        r.records.len(),
        failed,
        r.flagged().len(),
        esc_html(crate::output::summary::bounds_line(&r.records).trim())
    );
    s
}

/// The whole report of `r` as one self-contained HTML page (styles and figures inline).
pub fn render(r: &StudyResults) -> String {
    let (description, tables) = study_tables(r);
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>wecstudy report: {name}</title><style>{CSS}</style></head><body><main>",
        name = esc_html(&r.name)
    );
    let _ = write!(s, "<h1>Study <code>{}</code></h1>", esc_html(&r.name));
    match &description {
        Some(d) => {
            let _ = write!(s, "<p class=\"description\">{}</p>", esc_html(d));
        }
        None => s.push_str(
            "<p class=\"description\">The study file named in the metadata is not at hand (or no longer has the recorded SHA-256): its description and tables are not shown.</p>",
        ),
    }
    let failed = r
        .records
        .iter()
        .filter(|c| c.status == Status::Failed)
        .count();
    let sims: usize = r.records.iter().map(|c| c.evaluations).sum();
    let _ = write!(
        s,
        "<p>{} cells ({} failed), {} simulations. Results folder <code>{}</code>.</p>",
        r.records.len(),
        failed,
        sims,
        esc_html(&r.dir.display().to_string())
    );
    s.push_str(&summary_block(r));
    if !r.aep.is_empty() {
        s.push_str("<h2>Annual energy production</h2>");
        s.push_str(&aep_table(r));
    }
    s.push_str(&share_tables(r));
    if !tables.is_empty() {
        s.push_str("<h2>Device and numerics</h2><div class=\"tables\">");
        for (_, text) in &tables {
            let _ = write!(s, "<pre>{}</pre>", esc_html(text));
        }
        s.push_str("</div>");
    }
    s.push_str(&heatmap_sections(&r.matrices, true, true));
    s.push_str("<h2>Failed or flagged cells</h2>");
    s.push_str(&flagged_table(r));
    let flagged = r.flagged().len();
    if flagged > 25 {
        let _ = write!(
            s,
            "<p class=\"print-only\">Printed: the first 25 of the {flagged} failed or flagged cells; the report's page and <code>cells.parquet</code> have them all.</p>"
        );
    }
    s.push_str("<h2>Provenance</h2>");
    s.push_str(&provenance_table(r));
    if let Some(text) = &r.study_text {
        let _ = write!(
            s,
            "<details><summary>Study file</summary><pre>{}</pre></details>",
            esc_html(text)
        );
    }
    let _ = writeln!(
        s,
        "<footer>Written by <code>wecstudy report</code> {}. Values are seed means; a sea state with a failed seed has none.</footer></main></body></html>",
        env!("CARGO_PKG_VERSION")
    );
    s
}
