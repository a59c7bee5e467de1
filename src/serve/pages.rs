//! The web app's pages (HTML around the report's style sheet) and its vendored assets:
//! uPlot 1.6.32 (MIT, `assets/LICENSE-uPlot.txt`), the page script `assets/app.js` and the
//! run form's settings `assets/form.js`, the plots' PNG and SVG export `assets/export.js`,
//! compiled into the binary so that the pages request nothing off the machine.
//!
//! ```
//! let page = wecstudy::serve::pages::run_page("defaults");
//! assert!(page.contains("/assets/uPlot.iife.min.js") && !page.contains("https://"));
//! assert!(wecstudy::serve::pages::asset("uPlot.iife.min.js").is_some());
//! ```

use std::path::Path;

use crate::report::svg::esc_html;
use crate::report::{CSS, StudyResults};

const UPLOT_JS: &str = include_str!("assets/uPlot.iife.min.js");
const UPLOT_CSS: &str = include_str!("assets/uPlot.min.css");
const UPLOT_LICENSE: &str = include_str!("assets/LICENSE-uPlot.txt");
const APP_JS: &str = include_str!("assets/app.js");
const FORM_JS: &str = include_str!("assets/form.js");
const EXPORT_JS: &str = include_str!("assets/export.js");
const APP_CSS: &str = include_str!("assets/app.css");
const RUN_FORM: &str = include_str!("assets/run.html");

/// A vendored asset by file name.
pub fn asset(name: &str) -> Option<&'static str> {
    match name {
        "uPlot.iife.min.js" => Some(UPLOT_JS),
        "uPlot.min.css" => Some(UPLOT_CSS),
        "LICENSE-uPlot.txt" => Some(UPLOT_LICENSE),
        "app.js" => Some(APP_JS),
        "form.js" => Some(FORM_JS),
        "export.js" => Some(EXPORT_JS),
        "app.css" => Some(APP_CSS),
        "style.css" => Some(CSS),
        _ => None,
    }
}

fn shell(title: &str, body: &str, page: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{t} · wecstudy</title>\
<link rel=\"stylesheet\" href=\"/assets/style.css\"><link rel=\"stylesheet\" href=\"/assets/uPlot.min.css\">\
<link rel=\"stylesheet\" href=\"/assets/app.css\">\
<link rel=\"icon\" href=\"data:,\"></head>\
<body data-page=\"{page}\"><nav><a href=\"/\">Run a case</a><a href=\"/studies\">Studies</a><a href=\"/figures\">Thesis figures</a>\
<span class=\"addr\">wecstudy {v}</span></nav><main>{body}</main>\
<script src=\"/assets/uPlot.iife.min.js\"></script><script src=\"/assets/form.js\"></script><script src=\"/assets/export.js\"></script><script src=\"/assets/app.js\"></script></body></html>\n",
        t = esc_html(title),
        v = env!("CARGO_PKG_VERSION"),
    )
}

/// The run page: the form (prefilled from `file`'s case by the script), plots and summary.
pub fn run_page(file: &str) -> String {
    shell(
        "Run a case",
        &RUN_FORM.replace("{{file}}", &esc_html(file)),
        "run",
    )
}

/// The list of studies under `root`, and the form that runs a study file of `folder`
/// (`files`: those the page may sweep).
pub fn studies_page(root: &Path, names: &[String], folder: &Path, files: &[String]) -> String {
    let mut body = format!(
        "<h1>Studies in <code>{}</code></h1>",
        esc_html(&root.display().to_string())
    );
    if names.is_empty() {
        body.push_str(
            "<p>No results yet: run a study below or with <code>wecstudy sweep</code>.</p>",
        );
    } else {
        body.push_str("<ul class=\"studies\">");
        for n in names {
            let n = esc_html(n);
            body.push_str(&format!("<li><a href=\"/studies/{n}\">{n}</a></li>"));
        }
        body.push_str("</ul>");
    }
    let options: String = files
        .iter()
        .map(|f| format!("<option value=\"{0}\">{0}</option>", esc_html(f)))
        .collect();
    let first = files.first().map(|f| esc_html(f)).unwrap_or_default();
    body.push_str(&format!(
        "<h2>Run a study</h2><form id=\"sweep-form\"><label>Study file (in <code>{folder}</code>) \
<input name=\"study\" size=\"40\" list=\"study-files\" value=\"{first}\"></label><datalist id=\"study-files\">{options}</datalist>\
<span class=\"err\" data-err-for=\"study\"></span> \
<button type=\"submit\" id=\"sweep-run\">Run the sweep</button><button type=\"button\" id=\"sweep-cancel\" disabled>Cancel</button></form>\
<p>Runs <code>wecstudy sweep FILE --resume</code>: cells finished before a cancel are kept and not recomputed next time. \
Only the study files of <code>{folder}</code> (and the <code>--study</code> given) can be run from here.</p>\
<div id=\"sweep-status\" class=\"status\"><progress id=\"sweep-progress\" max=\"1\" value=\"0\" hidden></progress> <span id=\"sweep-text\"></span></div>",
        folder = esc_html(&folder.display().to_string()),
    ));
    shell("Studies", &body, "studies")
}

/// A study's page, its maps shown as `view` asks.
pub fn study_page(r: &StudyResults, view: &crate::serve::studies::View) -> String {
    let name = r
        .dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    shell(
        &r.name,
        &format!(
            "<div id=\"study\" data-study=\"{}\">{}</div>",
            esc_html(&name),
            crate::serve::studies::page_body(r, view)
        ),
        "study",
    )
}

/// The thesis's figures (`catalogue`: number, what it shows), each drawn by the page's script
/// on demand as `wecstudy figures --only` draws it, with its files for download.
pub fn figures_page(catalogue: &[(&str, &str)]) -> String {
    let mut body = String::from(
        "<h1>The thesis's figures</h1><p>Reproduced on the built-in buoy by the same code as \
<code>wecstudy figures</code> (one figure at a time, drawn when first shown and kept while the \
server runs): the headline is the number the command prints; SVG, PNG and the CSV of the data \
drawn for download.</p>",
    );
    for (id, title) in catalogue {
        let id = esc_html(id);
        body.push_str(&format!(
            "<section class=\"figure\" data-id=\"{id}\"><h2>Figure {id}: {}</h2>\
<p class=\"headline\">waiting to be drawn…</p><div class=\"fig-img\"></div><p class=\"fig-files\"></p></section>",
            esc_html(title)
        ));
    }
    shell("Thesis figures", &body, "figures")
}

/// A page saying what went wrong.
pub fn error_page(message: &str) -> String {
    shell(
        "Error",
        &format!("<p class=\"status error\">{}</p>", esc_html(message)),
        "error",
    )
}
