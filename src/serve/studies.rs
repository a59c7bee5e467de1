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
    StudyResults, aep_table, flagged_table, heatmap_sections, provenance_table, svg,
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

/// The body of a study's page: heat maps (clickable cells), AEP, flagged cells, provenance.
pub fn page_body(r: &StudyResults) -> String {
    use std::fmt::Write as _;
    let e = svg::esc_html;
    let mut s = String::new();
    let _ = write!(
        s,
        "<h1>Study <code>{}</code></h1><p>{} cells. Click a cell of a power or capture-width map for its seeds, tuned parameters and evaluations. <a href=\"/files/{}/summary.md\">summary.md</a></p>",
        e(&r.name),
        r.records.len(),
        e(&r.dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default())
    );
    if !r.aep.is_empty() {
        s.push_str("<h2>Annual energy production</h2>");
        s.push_str(&aep_table(r));
    }
    s.push_str("<div id=\"cell-detail\" class=\"cell-detail\" hidden></div>");
    s.push_str(&heatmap_sections(&r.matrices, false));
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

/// The records of one sea state of one strategy, as JSON.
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
                "mean_power_mech_w": m.map(|m| m.mean_power_mech_w),
                "mean_power_elec_w": m.and_then(|m| m.mean_power_elec_w),
                "max_stroke_m": m.map(|m| m.max_stroke_m),
                "latched_fraction": m.map(|m| m.latched_fraction),
                "energy_residual": m.map(|m| m.energy_residual),
            })
        })
        .collect();
    json!({ "grid": grid, "strategy": strategy, "i": i, "j": j, "records": recs })
}
