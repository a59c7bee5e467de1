//! The run form as a study file's user reads it (issue 27): every device and strategy setting
//! on it with its default and unit, a setting changed on the form running as `simulate` runs
//! it, the thesis PTO's speed limit and settling in the summary as `simulate` prints them,
//! and a study's cell opened as a case running to the cell's power.

use crate::browser::{Server, chromium, fixture};
use crate::cdp::Tab;
use crate::web_page::{after, line, open_form, press_run, set, simulate, status_js, sum};

use serde_json::Value;

#[test]
fn every_thesis_pto_and_strategy_setting_is_on_the_form_with_its_default_and_unit() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_form(&browser, &server);
    let (code, body) = server.http("GET", "/api/defaults", None);
    assert_eq!(code, 200, "{body}");
    let defaults: Value = serde_json::from_str(&body).expect("defaults JSON");
    let defaults = &defaults["fields"];
    // The thesis PTO's 19 settings (docs/device.md; the generator's six in its table), each
    // with the unit the label must show ("" for a ratio or a choice).
    let thesis: [(&str, &str); 24] = [
        ("m_osc_kg", "kg"),
        ("d_cyl_m", "m"),
        ("l_stroke_m", "m"),
        ("v0_lower_m3", "m³"),
        ("v0_upper_m3", "m³"),
        ("p_lower_eq_pa", "Pa"),
        ("gamma", ""),
        ("r_pin_m", "m"),
        ("gear_ratio", ""),
        ("j_fw_kgm2", "kg·m²"),
        ("flywheels", ""),
        ("generator.rated_power_w", "W"),
        ("generator.rated_speed_rad_s", "rad/s"),
        ("generator.exponent", ""),
        ("generator.efficiency", ""),
        ("generator.max_speed_rad_s", "rad/s"),
        ("generator.max_torque_nm", "N·m"),
        ("pfrac_up", ""),
        ("pfrac_down", ""),
        ("free_decay_s", "s"),
        ("friction_n_s_per_m", "N·s/m"),
        ("depth_m", "m"),
        ("attach_depth_m", "m"),
        ("wire", ""),
    ];
    let others: [(&str, &str); 14] = [
        ("device.body", ""),
        ("device.heading_deg", "°"),
        ("device.hydrostatics", ""),
        ("device.drag.cd.heave", ""),
        ("device.radiation.method", ""),
        ("sea.spectrum.shape", ""),
        ("sea.spectrum.gamma", ""),
        ("control.predictor", ""),
        ("control.horizon_s", "s"),
        ("control.order", ""),
        ("control.window_s", "s"),
        ("control.steps_per_period", ""),
        ("simulation.ramp_s", "s"),
        ("simulation.max_step_s", "s"),
    ];
    let names: Vec<(String, &str)> = thesis
        .iter()
        .map(|(k, u)| (format!("device.pto.{k}"), *u))
        .chain(others.iter().map(|(k, u)| (k.to_string(), *u)))
        .collect();
    for (name, unit) in &names {
        // What the user reads: the field's label, its value, its placeholder; and that it
        // sits in a collapsible group or a kind's own fields.
        let v = tab.eval(&format!(
            "(() => {{ const el = document.querySelector('#case-form [name=\"{name}\"]'); if (!el) return null; \
             return {{label: el.labels.length ? el.labels[0].textContent : '', value: el.value, \
             placeholder: el.placeholder || '', select: el.tagName === 'SELECT', grouped: !!(el.closest('details') || el.closest('[data-when]'))}}; }})()"
        ));
        assert!(v.is_object(), "`{name}` is not on the form");
        let label = v["label"].as_str().unwrap_or("");
        if !unit.is_empty() {
            assert!(
                label.contains(&format!("({unit})")),
                "`{name}`: no unit {unit} in its label `{label}`"
            );
        }
        let value = v["value"].as_str().unwrap_or("");
        match defaults.get(name.as_str()) {
            Some(d) => {
                let want = match d {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                let same = value == want
                    || (value.parse::<f64>().ok()).is_some_and(|x| Some(x) == d.as_f64());
                assert!(same, "`{name}` shows `{value}`, its default is {want}");
            }
            // A choice of a kind the case does not have: its documented default first.
            None if v["select"] == Value::Bool(true) => {
                assert_eq!(name, "control.predictor", "{v}");
                assert_eq!(value, "ar", "`{name}`: {v}");
            }
            // An optional setting: empty, its placeholder saying what is used instead.
            None => assert!(
                value.is_empty()
                    && v["placeholder"]
                        .as_str()
                        .unwrap_or("")
                        .starts_with("empty: "),
                "`{name}` has no default and no placeholder saying what empty means: {v}"
            ),
        }
        if name.starts_with("device.pto.") {
            assert_eq!(v["grouped"], Value::Bool(true), "`{name}` is not grouped");
        }
    }
    // The thesis PTO's groups are collapsed until opened.
    let groups = tab.eval(
        "[...document.querySelectorAll('#case-form details')].filter(d => d.querySelector('summary').textContent.startsWith('thesis PTO')).map(d => d.open)",
    );
    assert_eq!(groups, serde_json::json!([false, false, false]), "{groups}");
    // The planned latching kinds are strategies of the form, with their own settings shown.
    for (kind, shown) in [
        (
            "latch_predictive",
            &[
                "control.predictor",
                "control.horizon_s",
                "control.order",
                "control.window_s",
            ][..],
        ),
        (
            "latch_optimal",
            &["control.horizon_s", "control.steps_per_period"][..],
        ),
    ] {
        set(&mut tab, "control.kind", kind);
        for name in shown {
            let visible = tab.eval(&format!(
                "document.querySelector('#case-form [name=\"{name}\"]').offsetParent !== null"
            ));
            assert_eq!(visible, Value::Bool(true), "{kind}: `{name}` hidden");
        }
    }
}

#[test]
fn a_thesis_pto_speed_limit_set_on_the_form_runs_and_reports_as_simulate_does() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_form(&browser, &server);
    // The thesis PTO in a 2.5 m, 8 s wave with its drivetrain limited to 100 rad/s (the
    // flywheels would reach more): the brake curtails, and the record is short.
    set(&mut tab, "device.pto.kind", "thesis");
    set(&mut tab, "device.pto.generator.max_speed_rad_s", "100");
    set(&mut tab, "sea.kind", "regular");
    set(&mut tab, "sea.height", "2.5");
    set(&mut tab, "sea.period", "8");
    set(&mut tab, "control.kind", "latch_threshold");
    press_run(&mut tab);

    let text = simulate(
        &crate::browser::RUN_STUDY.replace(
            "[device.pto]\nkind = \"ideal\"\ndamping_n_s_per_m = 2.0e5",
            "[device.pto]\nkind = \"thesis\"\ngenerator = { max_speed_rad_s = 100.0 }",
        ),
        "form-thesis",
        &[
            "--height",
            "2.5",
            "--period",
            "8",
            "--strategy",
            "latch_threshold",
        ],
    );
    eprintln!("{text}");
    let power = line(&text, "mean power");
    assert_eq!(
        format!("{:.2}", sum(&mut tab, "mean_power_mech_w") / 1e3),
        after(power, "power"),
        "{power}"
    );
    // The speed limit's line: its limit, the time held there, the energy and power curtailed.
    let drive = line(&text, "drivetrain");
    assert_eq!(
        format!("{:.1}", sum(&mut tab, "speed_limit_rad_s")),
        after(drive, "speed limit")
    );
    let held = sum(&mut tab, "time_at_speed_limit_s");
    assert_eq!(format!("{held:.2}"), after(drive, "held there"), "{drive}");
    let curtailed = sum(&mut tab, "curtailed_energy_j");
    assert_eq!(
        format!("{:.3}", curtailed / 1e6),
        after(drive, "window,"),
        "{drive}"
    );
    assert_eq!(
        format!("{:.2}", sum(&mut tab, "curtailed_power_w") / 1e3),
        after(drive, "brake ("),
        "{drive}"
    );
    assert!(
        held > 0.0 && curtailed > 0.0,
        "the limit did not bind: {drive}"
    );
    // Settled or not, as `simulate` judged it; the page's cell says the same.
    let settling = line(&text, "settling");
    let settled = !settling.contains("NOT settled");
    let cell = tab.eval("document.getElementById('sum-settled').textContent");
    assert_eq!(
        cell.as_str().unwrap_or("").starts_with("yes"),
        settled,
        "the page says `{cell}`, simulate `{settling}`"
    );
    // The summary's own rows, read as the user reads them.
    let rows = tab
        .eval("[...document.querySelectorAll('#summary th')].map(t => t.textContent).join(' | ')");
    for r in ["time at the speed limit", "energy curtailed", "settled"] {
        assert!(
            rows.as_str().unwrap_or("").contains(r),
            "no `{r}` row: {rows}"
        );
    }
}

#[test]
fn a_run_that_does_not_settle_is_flagged_on_the_page_as_simulate_flags_it() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_form(&browser, &server);
    // The thesis PTO averaged from 20 s (the ramp's end), before its flywheels have spun up:
    // the window's halves differ (138 / 162 kW), the run is a transient.
    set(&mut tab, "device.pto.kind", "thesis");
    set(&mut tab, "sea.kind", "regular");
    set(&mut tab, "sea.height", "2");
    set(&mut tab, "sea.period", "8");
    set(&mut tab, "control.kind", "latch_threshold");
    set(&mut tab, "simulation.transient_s", "20");
    set(&mut tab, "simulation.duration_s", "80");
    press_run(&mut tab);
    let text = simulate(
        &crate::browser::RUN_STUDY
            .replace(
                "[device.pto]\nkind = \"ideal\"\ndamping_n_s_per_m = 2.0e5",
                "[device.pto]\nkind = \"thesis\"",
            )
            .replace("duration_s = 200.0", "duration_s = 80.0")
            .replace("transient_s = 80.0", "transient_s = 20.0"),
        "form-unsettled",
        &[
            "--height",
            "2",
            "--period",
            "8",
            "--strategy",
            "latch_threshold",
        ],
    );
    let settling = line(&text, "settling");
    assert!(
        settling.contains("NOT settled"),
        "the case settled: {settling}"
    );
    // The flag the user sees: the summary's cell and a warning above it.
    let cell = tab.eval(
        "(() => { const c = document.getElementById('sum-settled'); return c ? [c.textContent, c.className] : null; })()",
    );
    assert_eq!(cell[0], "NO: the mean power is a transient's", "{cell}");
    assert_eq!(cell[1], "flag", "{cell}");
    let warnings = tab.eval("document.querySelector('#warnings').hidden ? '' : document.querySelector('#warnings').textContent");
    assert!(
        warnings.as_str().unwrap_or("").contains("did NOT settle"),
        "no warning: {warnings}"
    );
}

#[test]
fn a_study_cell_opened_as_a_case_runs_to_the_cells_power() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = Tab::open(
        &browser,
        &server.url("/studies/small#cell=power_w/small/latching/1/0"),
        1280,
        900,
    );
    // The cell's records, then its first seed's "open as a case".
    tab.wait(
        "!document.querySelector('#cell-detail').hidden && document.querySelector('#cell-detail .open-case')",
        30,
        "no cell records",
        "document.body.innerText.slice(0, 300)",
    );
    tab.eval("document.querySelector('#cell-detail .open-case').click(); true");
    tab.wait(
        "!!document.body && document.body.dataset.page === 'run' && document.body.dataset.state === 'opened'",
        30,
        "the case did not open on the run page",
        status_js(),
    );
    let (code, body) = server.http(
        "GET",
        "/api/studies/small/cell?grid=small&strategy=latching&i=1&j=0",
        None,
    );
    assert_eq!(code, 200, "{body}");
    let cell: Value = serde_json::from_str(&body).expect("cell JSON");
    let rec = &cell["records"][0];
    // The form holds the cell's sea state, seed and tuned threshold.
    let form = tab.eval(
        "['sea.kind', 'sea.hs', 'sea.te', 'simulation.seed', 'control.kind', 'control.threshold_m'].map(n => document.querySelector(`#case-form [name=\"${n}\"]`).value)",
    );
    assert_eq!(form[0], "irregular", "{form}");
    assert_eq!(
        form[1].as_str().and_then(|v| v.parse::<f64>().ok()),
        rec["hs_m"].as_f64(),
        "{form}"
    );
    assert_eq!(
        form[2].as_str().and_then(|v| v.parse::<f64>().ok()),
        rec["te_s"].as_f64(),
        "{form}"
    );
    assert_eq!(
        form[3].as_str().and_then(|v| v.parse::<u64>().ok()),
        rec["seed"].as_u64(),
        "{form}"
    );
    assert_eq!(form[4], "latch_threshold", "{form}");
    assert_eq!(
        form[5].as_str().and_then(|v| v.parse::<f64>().ok()),
        rec["latch_threshold_m"].as_f64(),
        "{form}"
    );
    press_run(&mut tab);
    let page = sum(&mut tab, "mean_power_mech_w");
    let want = rec["mean_power_mech_w"].as_f64().expect("the cell's power");
    eprintln!("cell {want} W, its case on the page {page} W");
    // The same simulation (device, numerics, record, strategy): equal to round-off.
    assert!(
        (page - want).abs() <= 1e-12 * want.abs(),
        "the cell's power {want} W, its case run on the page {page} W"
    );
}
