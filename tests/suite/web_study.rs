//! The web app's study page and queue view as a user reads them (issue 27): the study's
//! summary against its AEP table, a cell's records with the physical bounds, and the queue of
//! runs on the server (moved out of `web_app.rs`, which had grown past 800 lines).

use crate::browser::{Server, chromium, fixture};
use crate::cdp::Tab;
use crate::web_page::{open_study, run_page, status_js};

use serde_json::Value;

#[test]
fn the_study_page_opens_with_its_summary_and_a_cells_records_show_their_bounds() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_study(&browser, &server, "/studies/small", 900);
    let num = |v: &Value| -> f64 {
        v.as_str()
            .and_then(|t| t.trim().parse().ok())
            .unwrap_or(f64::NAN)
    };
    // The summary's AEP per strategy is the AEP table's, and its ratio is theirs.
    let summary = tab.eval(
        "[...document.querySelectorAll('#summary-block .aep')].map(e => [e.dataset.strategy, e.textContent])",
    );
    let table = tab.eval(
        "[...document.querySelectorAll('table.aep tr')].slice(1).map(tr => [tr.cells[0].textContent, tr.cells[1].textContent])",
    );
    assert_eq!(summary, table, "the summary's AEP is not the table's");
    let aep = |name: &str| -> f64 {
        table
            .as_array()
            .into_iter()
            .flatten()
            .find(|r| r[0] == name)
            .map_or(f64::NAN, |r| num(&r[1]))
    };
    let (lat, free) = (aep("latching"), aep("free"));
    let ratio = num(&tab.eval("document.querySelector('#aep-ratio')?.textContent ?? ''"));
    eprintln!("AEP latching {lat} MWh/yr, free {free}, ratio shown {ratio}");
    // The table prints 0.1 MWh/yr: the ratio of its rounded values agrees to that.
    let tol = (lat / free) * (0.05 / lat + 0.05 / free) + 5e-4;
    assert!(
        (ratio - lat / free).abs() <= tol,
        "{ratio} against {}",
        lat / free
    );
    let text = tab.eval("document.querySelector('#summary-block').textContent");
    assert!(
        text.as_str()
            .unwrap_or("")
            .contains("Physical bounds: 0 of"),
        "{text}"
    );

    // A cell's records with the bounds each run is held to: its power below both.
    tab.eval(
        "document.querySelector('svg.heatmap[data-quantity=power_w][data-strategy=latching] .cell[data-value]').dispatchEvent(new MouseEvent('click', {bubbles: true})); true",
    );
    let rows = tab.wait(
        "!document.querySelector('#cell-detail').hidden && document.querySelector('#cell-detail td.falnes') && \
         [...document.querySelectorAll('#cell-detail tr')].slice(1).map(tr => [tr.querySelector('.pmech').textContent, tr.querySelector('.falnes').textContent, tr.querySelector('.stroke').textContent])",
        20,
        "no records",
        "document.querySelector('#cell-detail').outerHTML.slice(0, 300)",
    );
    let rows = rows.as_array().cloned().unwrap_or_default();
    assert!(!rows.is_empty());
    for r in &rows {
        let (p, falnes, stroke) = (num(&r[0]), num(&r[1]), num(&r[2]));
        assert!(
            p > 0.0 && p <= falnes && p <= stroke,
            "P {p} kW against Falnes {falnes} kW and stroke {stroke} kW"
        );
    }
}

#[test]
fn the_queue_view_shows_what_runs_waits_and_is_done_on_the_server() {
    use std::io::Write as _;
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // Three runs from other clients, long by construction (≥ 2·10⁷ steps of ≤ 1 ms): two
    // run (the workers), the third waits.
    let mut clients = Vec::new();
    for k in 0..3 {
        let body = format!(
            r#"{{"label":"long {k}","fields":{{"sea.kind":"regular","sea.height":"1","sea.period":"8","simulation.duration_s":"20000","simulation.output_dt_s":"0.5","simulation.max_step_s":"0.001","simulation.max_steps":"100000000"}}}}"#
        );
        let mut s = std::net::TcpStream::connect(("127.0.0.1", server.port)).expect("connect");
        write!(
            s,
            "POST /api/run HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            server.port,
            body.len()
        )
        .expect("send");
        clients.push(s);
        // In this order: the first two get the workers.
        let t0 = std::time::Instant::now();
        while crate::serve_security::workers(server.child.id()) < (k + 1).min(2)
            && t0.elapsed().as_secs() < 10
        {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    }
    let mut tab = Tab::open(&browser, &server.url("/"), 1280, 1200);
    let counts = tab.wait(
        "(document.querySelector('#queue-counts')?.textContent || '').startsWith('2 running, 1 waiting') && document.querySelector('#queue-counts').textContent",
        20,
        "the queue view never showed 2 running and 1 waiting",
        "document.querySelector('#queue').innerText",
    );
    assert_eq!(
        counts,
        "2 running, 1 waiting (at most 2 at once and 4 waiting), 0 done"
    );
    let list = |tab: &mut Tab, id: &str| -> String {
        tab.eval(&format!("document.querySelector('#{id}').textContent"))
            .as_str()
            .unwrap_or("")
            .to_string()
    };
    let running = list(&mut tab, "queue-running");
    assert!(
        running.contains("long 0: running") && running.contains("long 1: running"),
        "{running}"
    );
    assert!(list(&mut tab, "queue-waiting").contains("long 2: waiting"));
    // Their clients leave: the server stops them, and the view says so.
    drop(clients);
    tab.wait(
        "(document.querySelector('#queue-counts').textContent || '').startsWith('0 running, 0 waiting')",
        20,
        "the runs stayed in the queue view after their clients left",
        "document.querySelector('#queue').innerText",
    );
    drop(tab);
    // A run from the page is listed as done, with its number and label.
    let mut tab = run_page(
        &browser,
        &server,
        &["sea.kind=regular&sea.height=1&sea.period=8&label=short one"],
        1200,
    );
    let status = tab.eval(status_js());
    let id: u64 = status
        .as_str()
        .and_then(|s| s.strip_prefix("Run "))
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no run number in {status}"));
    let done = tab.wait(
        "document.querySelector('#queue-done li a') && document.querySelector('#queue-done li').textContent",
        10,
        "no run done in the queue view",
        "document.querySelector('#queue').innerText",
    );
    assert!(
        done.as_str()
            .unwrap_or("")
            .starts_with(&format!("run {id} short one (")),
        "{done}"
    );
}
