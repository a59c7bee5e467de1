//! Page-driving helpers shared by the web app's browser tests (`web_*.rs`): open a page and
//! wait for what a user waits for, set a form field as a user does, run the form's case,
//! read the summary's numbers, and run `wecstudy simulate` on the same case for comparison.

use crate::browser::{BIN, Server, run_link};
use crate::cdp::Tab;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// JavaScript giving the status line (or the page's first text when there is none).
pub(crate) fn status_js() -> &'static str {
    "document.querySelector('#status') ? document.querySelector('#status').textContent : document.body.innerText.slice(0, 500)"
}

/// Opens the run page and waits for its form to hold the defaults.
pub(crate) fn open_form(browser: &Path, server: &Server) -> Tab {
    let mut tab = Tab::open(browser, &server.url("/"), 1280, 1400);
    tab.wait(
        "document.querySelector('[name=\"device.mass_kg\"]') && document.querySelector('[name=\"device.mass_kg\"]').value !== ''",
        30,
        "the form never held its defaults",
        status_js(),
    );
    tab
}

/// Opens a study's page (`path`, e.g. `/studies/small?scale=per_map`) and waits for its maps.
pub(crate) fn open_study(browser: &Path, server: &Server, path: &str, height: u32) -> Tab {
    let mut tab = Tab::open(browser, &server.url(path), 1280, height);
    tab.wait(
        "document.querySelectorAll('svg.heatmap').length > 0",
        20,
        "no maps",
        "document.body.innerText.slice(0, 300)",
    );
    tab
}

/// Runs the `?run=` link on the page and waits for its end.
pub(crate) fn run_page(browser: &Path, server: &Server, cases: &[&str], height: u32) -> Tab {
    let mut tab = Tab::open(browser, &server.url(&run_link(cases)), 1280, height);
    tab.wait(
        "document.body.dataset.state === 'done' || document.body.dataset.state === 'error'",
        120,
        "the runs did not end",
        status_js(),
    );
    let state = tab.eval("document.body.dataset.state");
    assert_eq!(state, "done", "{}", tab.eval(status_js()));
    tab
}

/// Sets a form field as a user does (the value, then its input and change events).
pub(crate) fn set(tab: &mut Tab, name: &str, value: &str) {
    let ok = tab.eval(&format!(
        "(() => {{ const el = document.querySelector('#case-form [name=\"{name}\"]'); if (!el) return false; \
         el.value = {value:?}; el.dispatchEvent(new Event('input', {{bubbles: true}})); \
         el.dispatchEvent(new Event('change', {{bubbles: true}})); return el.value === {value:?}; }})()"
    ));
    assert_eq!(ok, Value::Bool(true), "no field {name} taking {value}");
}

/// Presses Run and waits for the run's end; panics with the status line unless it finished.
pub(crate) fn press_run(tab: &mut Tab) {
    tab.eval("document.querySelector('#run').click(); true");
    tab.wait(
        "document.body.dataset.state === 'done' || document.body.dataset.state === 'error'",
        180,
        "the run did not end",
        status_js(),
    );
    assert_eq!(
        tab.eval("document.body.dataset.state"),
        "done",
        "{}",
        tab.eval(status_js())
    );
}

/// The full-precision value of the page's summary row `key` for the current run.
pub(crate) fn sum(tab: &mut Tab, key: &str) -> f64 {
    tab.eval(&format!(
        "(document.getElementById('sum-{key}') || {{dataset: {{}}}}).dataset.value"
    ))
    .as_str()
    .and_then(|v| v.parse().ok())
    .unwrap_or_else(|| panic!("no summary `{key}` on the page"))
}

/// What `wecstudy simulate` prints for the study file `text` (written as `name` in a fresh
/// folder) with the command-line arguments `args`; panics unless it succeeds.
pub(crate) fn simulate(text: &str, name: &str, args: &[&str]) -> String {
    let file = crate::common::temp_dir(name).join(format!("{name}.toml"));
    std::fs::write(&file, text).expect("write the study file");
    let out = Command::new(BIN)
        .arg("simulate")
        .arg(&file)
        .args(args)
        .output()
        .expect("run simulate");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The line of `simulate`'s output that starts with `head`.
pub(crate) fn line<'a>(text: &'a str, head: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(head))
        .unwrap_or_else(|| panic!("no `{head}` line in\n{text}"))
}

/// The number after `after` in `l`, as printed.
pub(crate) fn after<'a>(l: &'a str, after: &str) -> &'a str {
    let at = l
        .find(after)
        .unwrap_or_else(|| panic!("no `{after}` in {l}"))
        + after.len();
    l[at..]
        .trim_start()
        .split(|c: char| c.is_whitespace() || c == ',' || c == '(')
        .next()
        .unwrap_or("")
}
