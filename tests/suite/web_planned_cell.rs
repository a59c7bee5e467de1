//! A planned-kind cell of a study's heat map opened as a case (issue 27): the run form holds
//! the cell's horizon (tuned or fixed) and the strategy's own predictor, order, window or
//! planning steps, and the case run on the page gives the cell's power.

use crate::browser::{Server, chromium};
use crate::cdp::Tab;
use crate::study_planned_keys::{RUN, swept};
use crate::web_page::{press_run, status_js, sum};

use serde_json::Value;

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
