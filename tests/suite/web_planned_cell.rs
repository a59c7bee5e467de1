//! A planned-kind cell of a study's heat map opened as a case (issue 27): the run form holds
//! the cell's horizon (tuned or fixed) and the strategy's own predictor, order, window or
//! planning steps, and the case run on the page gives the cell's power; a planned case made on
//! the form saves as a study file with those keys, which sweeps and loads back to its power.

use crate::browser::{Server, chromium};
use crate::cdp::Tab;
use crate::study_planned_keys::{RUN, swept};
use crate::web_page::{open_form, press_run, set, status_js, sum};

use serde_json::Value;
use wecstudy::study::Study;
use wecstudy::study::evaluator::SimulationEvaluator;
use wecstudy::study::sweep::{SweepOptions, run_sweep};

#[test]
fn a_planned_cell_opened_as_a_case_runs_to_the_cells_power() {
    let Some(browser) = chromium() else { return };
    let s = swept();
    let run_study = s.dir.join("run.toml");
    std::fs::write(&run_study, RUN).expect("write the run study");
    let server = Server::start(&s.results, &run_study);
    // The form's planned fields as the cell must fill them (None: the record's horizon).
    type Fields<'a> = &'a [(&'a str, Option<&'a str>)];
    let cases: [(&str, Fields); 3] = [
        (
            "ar_tuned",
            &[
                ("control.kind", Some("latch_predictive")),
                ("control.predictor", Some("ar")),
                ("control.order", Some("10")),
                ("control.window_s", Some("150.0")),
                ("control.horizon_s", None),
            ],
        ),
        (
            "kalman",
            &[
                ("control.kind", Some("latch_predictive")),
                ("control.predictor", Some("kalman")),
                ("control.horizon_s", Some("8.0")),
            ],
        ),
        (
            "bound",
            &[
                ("control.kind", Some("latch_optimal")),
                ("control.steps_per_period", Some("48.0")),
                ("control.horizon_s", Some("16.0")),
            ],
        ),
    ];
    for (strategy, fields) in cases {
        let rec = s
            .records
            .iter()
            .find(|r| r.strategy == strategy && r.te_s == 9.0)
            .expect("the cell's record");
        let mut tab = Tab::open(
            &browser,
            &server.url(&format!("/studies/planned#cell=power_w/sea/{strategy}/0/1")),
            1280,
            900,
        );
        tab.wait(
            "!document.querySelector('#cell-detail').hidden && document.querySelector('#cell-detail .open-case')",
            30,
            "no cell records",
            "document.body.innerText.slice(0, 300)",
        );
        // The records table shows the horizon the cell ran (4 significant digits).
        let shown = tab.eval("document.querySelector('#cell-detail td.horizon').textContent");
        let shown: f64 = shown
            .as_str()
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("{strategy}: the table's horizon {shown}"));
        let h = rec.horizon_s.expect("a planned cell's horizon");
        assert!(
            (shown - h).abs() <= 5e-4 * h,
            "{strategy}: the table shows horizon {shown} s, the cell ran {h} s"
        );
        tab.eval("document.querySelector('#cell-detail .open-case').click(); true");
        tab.wait(
            "!!document.body && document.body.dataset.page === 'run' && document.body.dataset.state === 'opened'",
            30,
            "the case did not open on the run page",
            status_js(),
        );
        for (name, want) in fields {
            let v = tab.eval(&format!(
                "(() => {{ const el = document.querySelector('#case-form [name=\"{name}\"]'); return el ? el.value : null; }})()"
            ));
            match want {
                Some(w) => assert_eq!(v, Value::from(*w), "{strategy}: `{name}`"),
                None => assert_eq!(
                    v.as_str().and_then(|x| x.parse::<f64>().ok()),
                    rec.horizon_s,
                    "{strategy}: `{name}`"
                ),
            }
        }
        press_run(&mut tab);
        let page = sum(&mut tab, "mean_power_mech_w");
        let want = rec.metrics.expect("metrics").mean_power_mech_w;
        eprintln!("{strategy}: cell {want} W, its case on the page {page} W");
        assert!(
            (page - want).abs() <= 1e-12 * want.abs(),
            "{strategy}: the cell's power {want} W, its case run on the page {page} W"
        );
    }
}

#[test]
fn a_planned_case_on_the_form_saves_as_a_study_file_that_sweeps_and_loads_to_its_power() {
    let Some(browser) = chromium() else { return };
    let s = swept();
    let run_study = s.dir.join("run-save.toml");
    std::fs::write(&run_study, RUN).expect("write the run study");
    let server = Server::start(&s.results, &run_study);
    let mut tab = open_form(&browser, &server);
    for (k, v) in [
        ("sea.kind", "irregular"),
        ("sea.hs", "1.5"),
        ("sea.te", "8"),
        ("control.kind", "latch_predictive"),
        ("control.predictor", "kalman"),
        ("control.order", "8"),
        ("control.window_s", "200"),
        ("control.horizon_s", "7"),
    ] {
        set(&mut tab, k, v);
    }
    press_run(&mut tab);
    let page = sum(&mut tab, "mean_power_mech_w");
    // Saved as a study file: the planned keys under their `[control]` names.
    tab.eval("document.querySelector('#study-file-box').innerHTML = ''; document.querySelector('#save-study').click(); true");
    let saved = tab.wait(
        "(async () => { const a = document.querySelector('#study-file'); return a ? await (await fetch(a.href)).text() : ''; })()",
        30,
        "no study file",
        status_js(),
    );
    let saved = saved.as_str().unwrap_or("").to_string();
    let doc: toml::Table = toml::from_str(&saved).expect("the saved file is TOML");
    let st = &doc["strategy"][0];
    assert_eq!(st["kind"].as_str(), Some("latch_predictive"), "{saved}");
    assert_eq!(st["predictor"].as_str(), Some("kalman"), "{saved}");
    assert_eq!(st["order"].as_integer(), Some(8), "{saved}");
    assert_eq!(st["window_s"].as_float(), Some(200.0), "{saved}");
    assert_eq!(st["horizon_s"].as_float(), Some(7.0), "{saved}");
    // The file swept: the page's power.
    let study = Study::parse(&saved, "saved.toml").expect("the saved file is a study");
    let ev = SimulationEvaluator::new(&study).unwrap();
    let recs = run_sweep(&study, &ev, &SweepOptions::default()).unwrap();
    let cell = recs[0].metrics.expect("the cell ran").mean_power_mech_w;
    eprintln!("page {page} W, sweep of the saved file {cell} W");
    assert!(
        (cell - page).abs() <= 1e-12 * page.abs(),
        "page {page} W, sweep of the saved file {cell} W"
    );
    // The form reset to another strategy, then the file loaded: the same keys, the same run.
    set(&mut tab, "control.kind", "latch_threshold");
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
    let form = tab.eval(
        "['control.kind', 'control.predictor', 'control.order', 'control.window_s', 'control.horizon_s'].map(n => document.querySelector(`#case-form [name=\"${n}\"]`).value)",
    );
    assert_eq!(form[0], "latch_predictive", "{form}");
    assert_eq!(form[1], "kalman", "{form}");
    assert_eq!(form[2], "8", "{form}");
    let num = |v: &Value| v.as_str().and_then(|x| x.parse::<f64>().ok());
    assert_eq!(num(&form[3]), Some(200.0), "{form}");
    assert_eq!(num(&form[4]), Some(7.0), "{form}");
    press_run(&mut tab);
    let again = sum(&mut tab, "mean_power_mech_w");
    assert!(
        (again - page).abs() <= 1e-12 * page.abs(),
        "the run gave {page} W, the loaded file's {again} W"
    );
}
