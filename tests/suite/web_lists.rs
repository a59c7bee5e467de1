//! The run form's list-valued and optional settings as a user enters them (issue 27): the
//! degrees of freedom ticked, the hull profile one (z, r) point a line, the fit check's band
//! as its two ends, each refused at its field when wrong, and round-tripped through "save as
//! study file" and "load study file" to the same run; an optional setting (the thesis PTO's
//! free-decay τ, the water density) emptied on the form is not set, as `simulate` reads a
//! file without it.

use crate::browser::{RUN_STUDY, Server, chromium, fixture};
use crate::cdp::Tab;
use crate::web_page::{after, line, open_form, press_run, set, simulate, status_js, sum};

use serde_json::{Value, json};

/// The error shown at field `name` after pressing Run (the run must be refused).
fn refused_at(tab: &mut Tab, name: &str) -> String {
    tab.eval("document.body.dataset.state = ''; document.querySelector('#run').click(); true");
    tab.wait(
        "document.body.dataset.state === 'error' || document.body.dataset.state === 'done'",
        120,
        "the run did not end",
        status_js(),
    );
    assert_eq!(
        tab.eval("document.body.dataset.state"),
        "error",
        "ran: {}",
        tab.eval(status_js())
    );
    tab.eval(&format!(
        "document.querySelector('.err[data-err-for=\"{name}\"]').textContent"
    ))
    .as_str()
    .unwrap_or("")
    .to_string()
}

/// Ticks exactly the DOFs `on`.
fn tick(tab: &mut Tab, on: &[&str]) {
    tab.eval(&format!(
        "(() => {{ const on = {}; for (const c of document.querySelectorAll('[data-list-of=\"device.dofs\"]')) c.checked = on.includes(c.value); return true; }})()",
        json!(on)
    ));
}

/// What the DOF boxes, the profile and the band show.
fn lists(tab: &mut Tab) -> Value {
    tab.eval(
        "(() => ({dofs: [...document.querySelectorAll('[data-list-of=\"device.dofs\"]')].filter(c => c.checked).map(c => c.value), \
         profile: document.querySelector('[name=\"device.hull.profile\"]').value, \
         band: [...document.querySelectorAll('[data-list-of=\"device.radiation.check_band_rad_s\"]')].map(i => i.value)}))()",
    )
}

fn set_text(tab: &mut Tab, js_target: &str, value: &str) {
    tab.eval(&format!(
        "(() => {{ const el = {js_target}; el.value = {value:?}; el.dispatchEvent(new Event('input', {{bubbles: true}})); return true; }})()"
    ));
}

const PROFILE: &str = "document.querySelector('[name=\"device.hull.profile\"]')";
const BAND_LOW: &str =
    "document.querySelectorAll('[data-list-of=\"device.radiation.check_band_rad_s\"]')[0]";
const BAND_HIGH: &str =
    "document.querySelectorAll('[data-list-of=\"device.radiation.check_band_rad_s\"]')[1]";

#[test]
fn list_settings_are_checked_at_their_field_and_round_trip_through_a_saved_study_file() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_form(&browser, &server);
    // The defaults as the user reads them: heave ticked alone, no profile, no band.
    assert_eq!(
        lists(&mut tab),
        json!({"dofs": ["heave"], "profile": "", "band": ["", ""]})
    );
    let placeholder = tab.eval(&format!("{PROFILE}.placeholder"));
    assert!(
        placeholder.as_str().unwrap_or("").starts_with("empty: "),
        "{placeholder}"
    );
    set(&mut tab, "sea.kind", "regular");
    set(&mut tab, "sea.height", "1.5");
    set(&mut tab, "sea.period", "8");
    set(&mut tab, "control.kind", "latch_threshold");

    // Each list refused at its own field, by the page and by the server.
    tick(&mut tab, &["surge"]);
    let e = refused_at(&mut tab, "device.dofs");
    assert!(e.contains("heave must be modelled"), "{e}");
    tick(&mut tab, &["surge", "heave"]);
    let e = refused_at(&mut tab, "device.dofs");
    assert!(e.contains("ideal PTO acts on heave only"), "{e}");
    set(&mut tab, "device.pto.kind", "thesis");
    set_text(&mut tab, PROFILE, "-6 0\n-6 4\n3 x");
    let e = refused_at(&mut tab, "device.hull.profile");
    assert!(e.contains("line 3") && e.contains("3 x"), "{e}");
    set_text(&mut tab, PROFILE, "-6 0\n3 0");
    let e = refused_at(&mut tab, "device.hull.profile");
    assert!(e.contains("at least 3"), "{e}");
    // (The server's own check of the shape: a keel off the axis.)
    set_text(&mut tab, PROFILE, "-6 2\n-6 4\n3 4\n3 0");
    let e = refused_at(&mut tab, "device.hull.profile");
    assert!(!e.is_empty(), "no error at the profile");
    set_text(&mut tab, PROFILE, "-6 0\n-6 4\n3 4\n3 0");
    set_text(&mut tab, BAND_LOW, "0.5");
    let e = refused_at(&mut tab, "device.radiation.check_band_rad_s");
    assert!(e.contains("both ends"), "{e}");
    set_text(&mut tab, BAND_HIGH, "0.4");
    let e = refused_at(&mut tab, "device.radiation.check_band_rad_s");
    assert!(e.contains("above the low"), "{e}");
    set_text(&mut tab, BAND_HIGH, "1.5");

    // The case runs, and reports the lists as it read them.
    press_run(&mut tab);
    let first = sum(&mut tab, "mean_power_mech_w");
    let read = tab.eval(
        "['device.dofs', 'device.hull.profile', 'device.radiation.check_band_rad_s'].map(k => (document.getElementById('set-' + k) || {textContent: 'no row'}).textContent)",
    );
    assert_eq!(
        read,
        json!([
            "[\"surge\", \"heave\"]",
            "[[-6.0, 0.0], [-6.0, 4.0], [3.0, 4.0], [3.0, 0.0]]",
            "[0.5, 1.5]"
        ])
    );

    // Saved as a study file: the lists as a study file writes them.
    tab.eval("document.querySelector('#study-file-box').innerHTML = ''; document.querySelector('#save-study').click(); true");
    let saved = tab.wait(
        "(async () => { const a = document.querySelector('#study-file'); return a ? await (await fetch(a.href)).text() : ''; })()",
        30,
        "no study file",
        status_js(),
    );
    let saved = saved.as_str().unwrap_or("").to_string();
    let doc: toml::Table = toml::from_str(&saved).expect("the saved file is TOML");
    assert_eq!(
        doc["device"]["dofs"],
        toml::Value::Array(vec!["surge".into(), "heave".into()])
    );
    assert_eq!(
        doc["device"]["hull"]["profile"].to_string(),
        "[[-6.0, 0.0], [-6.0, 4.0], [3.0, 4.0], [3.0, 0.0]]"
    );
    assert_eq!(
        doc["device"]["radiation"]["check_band_rad_s"].to_string(),
        "[0.5, 1.5]"
    );

    // The form put back to the defaults, then the saved file loaded: the same lists, the same run.
    tick(&mut tab, &["heave"]);
    set_text(&mut tab, PROFILE, "");
    set_text(&mut tab, BAND_LOW, "");
    set_text(&mut tab, BAND_HIGH, "");
    set(&mut tab, "device.pto.kind", "ideal");
    tab.eval(&format!(
        "(() => {{ const dt = new DataTransfer(); dt.items.add(new File([{saved:?}], 'saved.toml', {{type: 'text/plain'}})); \
         const i = document.querySelector('#load-study'); i.files = dt.files; i.dispatchEvent(new Event('change', {{bubbles: true}})); return true; }})()"
    ));
    tab.wait(
        "document.body.dataset.state === 'loaded' || document.body.dataset.state === 'error'",
        30,
        "the file did not load",
        status_js(),
    );
    assert_eq!(
        tab.eval("document.body.dataset.state"),
        "loaded",
        "{}",
        tab.eval(status_js())
    );
    assert_eq!(
        lists(&mut tab),
        json!({"dofs": ["surge", "heave"], "profile": "-6 0\n-6 4\n3 4\n3 0", "band": ["0.5", "1.5"]})
    );
    assert_eq!(
        tab.eval("document.querySelector('[name=\"device.pto.kind\"]').value"),
        "thesis"
    );
    press_run(&mut tab);
    let again = sum(&mut tab, "mean_power_mech_w");
    eprintln!("run {first} W, after save and load {again} W");
    assert!(
        (again - first).abs() <= 1e-12 * first.abs(),
        "the run gave {first} W, the loaded file's {again} W"
    );
}

#[test]
fn an_optional_setting_emptied_on_the_form_is_not_set() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    // A study file that sets two optional settings: the controller's τ and the density.
    let text = RUN_STUDY
        .replace(
            "[device.pto]\nkind = \"ideal\"\ndamping_n_s_per_m = 2.0e5",
            "[device.pto]\nkind = \"thesis\"\nfree_decay_s = 6.0",
        )
        .replace("mass_kg = 25000.0", "mass_kg = 25000.0\nrho = 1000.0");
    let dir = crate::common::temp_dir("web-optional");
    let study = dir.join("optional.toml");
    std::fs::write(&study, &text).expect("write");
    let server = Server::start(&f.results, &study);
    let mut tab = open_form(&browser, &server);
    let shown = tab.eval(
        "['device.pto.free_decay_s', 'device.rho'].map(n => document.querySelector(`#case-form [name=\"${n}\"]`).value)",
    );
    assert_eq!(shown, json!(["6", "1000"]));
    set(&mut tab, "sea.kind", "regular");
    set(&mut tab, "sea.height", "2");
    set(&mut tab, "sea.period", "8");
    set(&mut tab, "control.kind", "latch_threshold");
    set(&mut tab, "device.pto.free_decay_s", "");
    set(&mut tab, "device.rho", "");
    let placeholder =
        tab.eval("document.querySelector('[name=\"device.pto.free_decay_s\"]').placeholder");
    assert_eq!(
        placeholder,
        "empty: not set: the fixed shares Pfrac of the curve"
    );
    press_run(&mut tab);
    let page = sum(&mut tab, "mean_power_mech_w");
    let read = tab.eval(
        "['device.pto.free_decay_s', 'device.rho'].map(k => (document.getElementById('set-' + k) || {textContent: 'no row'}).textContent)",
    );
    assert_eq!(read, json!(["none", "no row"]));

    // `simulate` of the file without them (τ unset, the data's density) prints the page's
    // power; of the file as written, another.
    let args = [
        "--height",
        "2",
        "--period",
        "8",
        "--strategy",
        "latch_threshold",
    ];
    let unset = simulate(
        &text
            .replace("free_decay_s = 6.0", "free_decay_s = \"none\"")
            .replace("\nrho = 1000.0", ""),
        "optional-unset",
        &args,
    );
    let set_file = simulate(&text, "optional-set", &args);
    let p_unset = after(line(&unset, "mean power"), "power").to_string();
    let p_set = after(line(&set_file, "mean power"), "power").to_string();
    eprintln!("page {page} W; simulate: unset {p_unset} kW, as the file sets them {p_set} kW");
    assert_eq!(format!("{:.2}", page / 1e3), p_unset);
    assert_ne!(
        p_unset, p_set,
        "clearing changed nothing: the test cannot tell"
    );
}
