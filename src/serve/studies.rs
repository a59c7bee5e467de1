//! Studies for the web app: the results folder's studies, a study's page (the report's heat
//! maps, AEP and provenance, with a cell's records on click), files inside the results
//! folder only, and a sweep started from the page (`wecstudy sweep --resume` in a child
//! process: its journal gives the progress, killing it cancels and keeps finished cells).
//!
//! ```
//! use wecstudy::serve::studies::inside;
//! let root = std::env::temp_dir();
//! assert!(inside(&root, "../etc/passwd").is_none());
//! assert!(inside(&root, "/etc/passwd").is_none());
//! ```

use std::path::{Component, Path, PathBuf};

use serde_json::{Value, json};

use crate::report::results::is_results_dir;
use crate::report::{
    StudyResults, aep_table, flagged_table, heatmap_sections, provenance_table, share_tables, svg,
};
use crate::{Error, Result};

/// The path `rel` (relative, `/`-separated, from a URL) inside `root`, when it exists and
/// stays inside `root` after resolving `..` and symbolic links; `None` otherwise.
pub fn inside(root: &Path, rel: &str) -> Option<PathBuf> {
    let rel = Path::new(rel);
    if rel
        .components()
        .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
    {
        return None;
    }
    let root = root.canonicalize().ok()?;
    let p = root.join(rel).canonicalize().ok()?;
    p.starts_with(&root).then_some(p)
}

/// The studies (folders holding `cells.parquet`) directly under `root`, sorted by name.
pub fn list(root: &Path) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| is_results_dir(&e.path()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    out.sort();
    out
}

/// The study `name` under `root` (a single folder name, never a path).
pub fn load(root: &Path, name: &str) -> Result<StudyResults> {
    let dir = (!name.contains('/') && !name.contains('\\'))
        .then(|| inside(root, name))
        .flatten()
        .filter(|d| is_results_dir(d))
        .ok_or_else(|| {
            Error::invalid("study", format!("no study `{name}` in the results folder"))
        })?;
    StudyResults::load(&dir)
}

/// How a study's page shows its maps: one colour scale per quantity (`shared`, the default)
/// or per map, and the mean-power difference of two strategies (`diff` minus `minus`).
#[derive(Debug, Clone, Default, serde::Deserialize)]
pub struct View {
    /// `per_map` for a colour scale per map; anything else (or nothing): shared.
    #[serde(default)]
    pub scale: Option<String>,
    /// The strategy the difference map subtracts from.
    #[serde(default)]
    pub diff: Option<String>,
    /// The strategy it subtracts.
    #[serde(default)]
    pub minus: Option<String>,
}

impl View {
    /// Whether the maps of a quantity share their colour scale.
    pub fn shared(&self) -> bool {
        self.scale.as_deref() != Some("per_map")
    }
}

/// The form that chooses the colour scale and the two strategies of the difference map.
fn view_form(r: &StudyResults, view: &View) -> String {
    use std::fmt::Write as _;
    let e = svg::esc_html;
    let mut names: Vec<&str> = Vec::new();
    for m in r.matrices.iter().filter(|m| m.quantity == "power_w") {
        if !names.contains(&m.strategy.as_str()) {
            names.push(&m.strategy);
        }
    }
    let options = |chosen: Option<&str>| -> String {
        names
            .iter()
            .map(|n| {
                let sel = if chosen == Some(*n) { " selected" } else { "" };
                format!("<option value=\"{0}\"{sel}>{0}</option>", e(n))
            })
            .collect()
    };
    let mut s = String::new();
    let per_map = !view.shared();
    let _ = write!(
        s,
        "<form id=\"view-form\" method=\"get\" class=\"view\"><label>colour scale <select name=\"scale\">\
<option value=\"shared\"{}>one per quantity, across strategies</option><option value=\"per_map\"{}>one per map</option></select></label> ",
        if per_map { "" } else { " selected" },
        if per_map { " selected" } else { "" }
    );
    if names.len() >= 2 {
        let a = view.diff.as_deref().or(names.first().copied());
        let b = view.minus.as_deref().or(names.get(1).copied());
        let _ = write!(
            s,
            "<label>difference map <select name=\"diff\">{}</select></label> − <select name=\"minus\" aria-label=\"the strategy subtracted\">{}</select> ",
            options(a),
            options(b)
        );
    }
    s.push_str("<button type=\"submit\" id=\"view-apply\">Show</button></form>");
    s
}

/// The body of a study's page: heat maps (clickable cells), AEP, flagged cells, provenance,
/// with the colour scale and the difference map of `view`.
pub fn page_body(r: &StudyResults, view: &View) -> String {
    use std::fmt::Write as _;
    let e = svg::esc_html;
    let mut s = String::new();
    let _ = write!(
        s,
        "<h1>Study <code>{}</code></h1><p>{} cells. Click a cell of a power, share-of-the-bound or capture-width map for its seeds, tuned parameters and evaluations. <a href=\"/files/{}/summary.md\">summary.md</a></p>",
        e(&r.name),
        r.records.len(),
        e(&r.dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default())
    );
    s.push_str(&crate::report::summary_block(r));
    if !r.aep.is_empty() {
        s.push_str("<h2>Annual energy production</h2>");
        s.push_str(&aep_table(r));
    }
    s.push_str(&share_tables(r));
    s.push_str("<div id=\"cell-detail\" class=\"cell-detail\" hidden></div>");
    s.push_str(&view_form(r, view));
    if let (Some(a), Some(b)) = (&view.diff, &view.minus) {
        let diff = crate::report::power_difference(&r.matrices, a, b);
        if diff.is_empty() {
            let _ = write!(
                s,
                "<p class=\"status error\" id=\"diff-error\">No difference map: `{}` and `{}` are not two strategies with power matrices on the same grid.</p>",
                e(a),
                e(b)
            );
        } else {
            s.push_str(&heatmap_sections(&diff, false, true));
        }
    }
    s.push_str(&heatmap_sections(&r.matrices, false, view.shared()));
    // Collapsed: a study can flag hundreds of cells.
    let flagged = r.flagged().len();
    s.push_str("<h2>Failed or flagged cells</h2>");
    if flagged == 0 {
        s.push_str(&flagged_table(r));
    } else {
        let _ = write!(
            s,
            "<details class=\"flagged\"><summary>{flagged} failed or flagged cells (show)</summary><div class=\"table-wrap\">{}</div></details>",
            flagged_table(r)
        );
    }
    s.push_str("<h2>Metadata</h2>");
    s.push_str(&provenance_table(r));
    s
}

/// The records of one sea state of one strategy, as JSON, with its share of the bound (the
/// share matrix's value, `null` where there is none).
pub fn cell_json(r: &StudyResults, grid: &str, strategy: &str, i: usize, j: usize) -> Value {
    let recs: Vec<Value> = r
        .cell_records(grid, strategy, i, j)
        .iter()
        .map(|c| {
            let m = c.metrics;
            json!({
                "hs_m": c.hs_m, "te_s": c.te_s, "tp_s": c.tp_s, "seed": c.seed,
                "status": c.status.name(), "message": c.message,
                "evaluations": c.evaluations, "on_bound": c.on_bound,
                "damping_n_s_per_m": c.damping_n_s_per_m,
                "latch_threshold_m": c.latch_threshold_m,
                "latch_duration_s": c.latch_duration_s,
                "horizon_s": c.horizon_s,
                "mean_power_mech_w": m.map(|m| m.mean_power_mech_w),
                "mean_power_elec_w": m.and_then(|m| m.mean_power_elec_w),
                "max_stroke_m": m.map(|m| m.max_stroke_m),
                "latched_fraction": m.map(|m| m.latched_fraction),
                "energy_residual": m.map(|m| m.energy_residual),
                "radiation_limit_w": m.and_then(|m| m.radiation_limit_w),
                "stroke_limit_w": m.and_then(|m| m.stroke_limit_w),
            })
        })
        .collect();
    json!({
        "grid": grid, "strategy": strategy, "i": i, "j": j, "records": recs,
        "bound": r.bound, "share_of_bound": r.share_of_bound(grid, strategy, i, j),
    })
}
