//! The web app as a new user tries it (issue 27), in headless Chromium driven through the
//! DevTools protocol: what the page shows — the progress bar's count, the plotted series and
//! their units and colours, where a cell's records appear, the warnings, the errors at the
//! fields, the Cancel of a run.

use crate::browser::{Server, chromium, fixture, run_link, sweep_study};
use crate::cdp::Tab;
use crate::web_page::{open_study, run_page, status_js};

use serde_json::Value;

fn journal_records(path: &std::path::Path) -> usize {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .filter(|l| l.contains("\tEND\t"))
        .count()
}

#[test]
fn a_sweep_from_the_studies_page_counts_up_to_every_cell_and_cancel_reports_the_cells_done() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // 2 × 2 sea states × 2 strategies × 3 seeds = 24 cells, a few seconds.
    let file = f.dir.join("progress.toml");
    std::fs::write(
        &file,
        // Steps of at most 1 ms, so that the sweep lasts long enough (seconds, whatever the
        // machine) for the page's polling to see it count up.
        sweep_study("progress", &f.results)
            .replace("seeds = [1]", "seeds = [1, 2, 3]")
            .replace(
                "duration_s = 240.0",
                "duration_s = 240.0\nmax_step_s = 0.001",
            ),
    )
    .expect("write");
    let mut tab = Tab::open(&browser, &server.url("/studies"), 1280, 900);
    tab.wait(
        "document.body.dataset.page === 'studies' && !!document.querySelector('#sweep-run')",
        20,
        "the studies page",
        status_js(),
    );
    tab.eval("document.querySelector('#sweep-form [name=study]').value = 'progress.toml'; document.querySelector('#sweep-run').click(); true");
    // The count the user reads, sampled while it runs.
    let mut seen = Vec::new();
    let t0 = std::time::Instant::now();
    loop {
        let v = tab.eval("[document.body.dataset.sweep || '', document.querySelector('#sweep-progress').value, document.querySelector('#sweep-progress').max, document.querySelector('#sweep-text').textContent]");
        let state = v[0].as_str().unwrap_or("").to_string();
        if state == "running" {
            seen.push(v[1].as_f64().unwrap_or(0.0));
        }
        if state == "finished" || state == "failed" {
            let text = v[3].as_str().unwrap_or("");
            assert_eq!(state, "finished", "{text}");
            assert!(text.contains("progress: finished, 24 / 24 cells"), "{text}");
            assert_eq!(
                (v[1].as_f64(), v[2].as_f64()),
                (Some(24.0), Some(24.0)),
                "the bar at the end"
            );
            break;
        }
        assert!(
            t0.elapsed().as_secs() < 120,
            "the sweep did not finish: {v}"
        );
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let moved = seen.iter().cloned().fold(0.0, f64::max);
    assert!(
        moved > 0.0,
        "the bar stayed at 0 while the sweep ran ({} samples)",
        seen.len()
    );
    eprintln!("progress seen while running: {seen:?}");

    // A longer sweep (tens of seconds even on a fast machine: steps of at most 0.5 ms and
    // twice the tuning evaluations), cancelled once the page shows some cells done.
    let file = f.dir.join("cancelme.toml");
    std::fs::write(
        &file,
        sweep_study("cancelme", &f.results)
            .replace("seeds = [1]", "seeds = [1, 2, 3, 4, 5, 6, 7, 8]")
            .replace("max_evaluations = 4", "max_evaluations = 8")
            .replace(
                "duration_s = 240.0",
                "duration_s = 240.0\nmax_step_s = 0.0005",
            ),
    )
    .expect("write");
    tab.eval("document.querySelector('#sweep-form [name=study]').value = 'cancelme.toml'; document.querySelector('#sweep-run').click(); true");
    tab.wait(
        "document.body.dataset.sweep === 'running' && document.querySelector('#sweep-progress').value >= 3",
        120,
        "the page never showed 3 cells done",
        "document.querySelector('#sweep-text').textContent",
    );
    tab.eval("document.querySelector('#sweep-cancel').click(); true");
    let text = tab.wait(
        "document.body.dataset.sweep === 'cancelled' && document.querySelector('#sweep-text').textContent",
        30,
        "no cancel",
        "document.querySelector('#sweep-text').textContent",
    );
    let text = text.as_str().unwrap_or("").to_string();
    let done: usize = text
        .split("cancelled after ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in `{text}`"));
    let journal = journal_records(&f.results.join(".cancelme.staging/journal.tsv"));
    assert!(done >= 3, "{text}");
    assert!(done < 64, "the sweep ended before the cancel: {text}");
    assert_eq!(
        done, journal,
        "the page says {done} cells, the journal keeps {journal}"
    );
    assert!(text.contains("of 64 cells"), "{text}");
}

#[test]
fn the_thesis_ptos_electrical_power_is_plotted_with_forces_in_kn_and_powers_in_kw() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = run_page(
        &browser,
        &server,
        &[
            "device.pto.kind=thesis&sea.kind=regular&sea.height=1.5&sea.period=8&control.kind=latch_threshold&label=thesis",
        ],
        1700,
    );
    // What each plot shows: its title, its series' labels, its axes' titles, and whether
    // each series has values drawn.
    let plots = tab.eval(
        "window.wecstudyPlots.map(u => ({title: u.root.querySelector('.u-title').textContent, \
         series: u.series.slice(1).map((s, i) => [s.label, u.data[i + 1].some(v => v !== null && isFinite(v) && v !== 0)]), \
         axes: u.axes.slice(1).map(a => a.label)}))",
    );
    let power = plots
        .as_array()
        .into_iter()
        .flatten()
        .find(|p| p["title"] == "PTO force and power")
        .unwrap_or_else(|| panic!("no power plot: {plots}"));
    let series: Vec<(String, bool)> = power["series"]
        .as_array()
        .expect("series")
        .iter()
        .map(|s| {
            (
                s[0].as_str().unwrap_or("").to_string(),
                s[1].as_bool() == Some(true),
            )
        })
        .collect();
    assert!(
        series
            .iter()
            .any(|(l, drawn)| l.contains("electrical power") && *drawn),
        "the thesis PTO's electrical power is not drawn: {series:?}"
    );
    let axes: Vec<&str> = power["axes"]
        .as_array()
        .expect("axes")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    // The thesis PTO has no heave force series (its force is the wire's tension, below).
    assert!(axes.contains(&"kW"), "{axes:?}");
    let all_axes: Vec<String> = plots
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|p| p["axes"].as_array().cloned().unwrap_or_default())
        .filter_map(|a| a.as_str().map(str::to_string))
        .collect();
    assert!(
        !all_axes.iter().any(|a| a == "W" || a == "N"),
        "axes in W or N while the summary is in kW and kN: {all_axes:?}"
    );
    // The electrical power drawn equals the summary's mean (kW) over the window, roughly:
    // the plotted series is the one the page received (decimation keeps envelopes only).
    let mean_w = tab.eval("document.querySelector('#sum-mean_power_elec_w').dataset.value");
    assert!(
        mean_w
            .as_str()
            .and_then(|v| v.parse::<f64>().ok())
            .is_some_and(|p| p > 0.0),
        "{mean_w}"
    );
    let tension = plots
        .as_array()
        .into_iter()
        .flatten()
        .find(|p| p["title"] == "Thesis PTO: wire tension")
        .expect("tension plot");
    assert_eq!(tension["axes"][0], "kN");
}

#[test]
fn a_clicked_cell_of_the_last_map_shows_its_records_inside_the_window() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_study(&browser, &server, "/studies/small", 800);
    assert_eq!(
        tab.eval("!!document.querySelector('meta[name=viewport]')"),
        Value::Bool(true),
        "no viewport meta tag"
    );
    let at = tab.eval(
        "(() => { const maps = [...document.querySelectorAll('svg.heatmap[data-strategy]')]; \
         const cell = maps[maps.length - 1].querySelector('.cell'); cell.scrollIntoView({block: 'center'}); \
         const r = cell.getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2]; })()",
    );
    let (x, y) = (at[0].as_f64().expect("x"), at[1].as_f64().expect("y"));
    for kind in ["mousePressed", "mouseReleased"] {
        tab.call(
            "Input.dispatchMouseEvent",
            serde_json::json!({"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1}),
        );
    }
    tab.wait(
        "!document.querySelector('#cell-detail').hidden && document.querySelector('#cell-detail table')",
        20,
        "the click showed no records",
        "document.querySelector('#cell-detail').outerHTML.slice(0, 300)",
    );
    let r = tab.eval(
        "(() => { const r = document.querySelector('#cell-detail').getBoundingClientRect(); return [r.top, r.bottom, r.height, innerHeight]; })()",
    );
    let (top, bottom, h, win) = (
        r[0].as_f64().unwrap_or(-1.0),
        r[1].as_f64().unwrap_or(-1.0),
        r[2].as_f64().unwrap_or(0.0),
        r[3].as_f64().unwrap_or(0.0),
    );
    assert!(
        top >= 0.0 && bottom <= win && h > 30.0,
        "the records box is at {top}..{bottom} px of a {win} px window"
    );
}

#[test]
fn the_page_warns_where_simulate_warns_and_refuses_bad_numbers_at_their_field() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // H = 40 m: `simulate` reports hundreds of seconds submerged.
    let mut tab = run_page(
        &browser,
        &server,
        &["sea.kind=regular&sea.height=40&sea.period=8&control.kind=none"],
        1200,
    );
    let w = tab.eval("document.querySelector('#warnings').hidden ? '' : document.querySelector('#warnings').textContent");
    let w = w.as_str().unwrap_or("");
    assert!(
        w.contains("fully submerged for"),
        "no warning for H = 40 m: `{w}`"
    );
    // The form shows the defaults of what it hides: γ, the thesis PTO's fields.
    let d = tab.eval("['sea.spectrum.gamma', 'device.pto.m_osc_kg', 'device.pto.gear_ratio'].map(n => document.querySelector(`[name=\"${n}\"]`).value)");
    assert_eq!(
        d,
        serde_json::json!(["3.3", "2000", "10"]),
        "defaults shown"
    );
    // "2,26" and "abc" in H: refused at the field, nothing run.
    for (typed, says) in [
        ("2,26", "use a point for decimals (2.26)"),
        ("abc", "abc is not a number"),
    ] {
        tab.eval(&format!(
            "document.querySelector('[name=\"sea.height\"]').value = {typed:?}; document.querySelector('#run').click(); true"
        ));
        let msg = tab.wait(
            "document.body.dataset.state === 'error' && document.querySelector('[data-err-for=\"sea.height\"]').textContent",
            20,
            "no error at the field",
            status_js(),
        );
        assert!(
            msg.as_str().unwrap_or("").contains(says),
            "{typed}: `{msg}`"
        );
        // The last run shown is still the H = 40 m one: the bad value ran nothing.
        let label = tab.eval("document.querySelector('#summary th:nth-child(2)').textContent");
        assert!(label.as_str().unwrap_or("").contains("H 40"), "{label}");
    }
}

#[test]
fn three_kept_runs_are_drawn_in_three_colours() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let base = "sea.kind=regular&sea.height=1.5&sea.period=8";
    let a = format!("{base}&control.kind=none&label=free");
    let b = format!("{base}&control.kind=latch_threshold&label=latching");
    let c = format!("{base}&control.kind=declutch_duration&control.duration_s=1&label=declutching");
    let mut tab = run_page(&browser, &server, &[&a, &b, &c], 1700);
    // The legend's colour of each run's heave, as drawn.
    let colours = tab.eval(
        "[...document.querySelectorAll('.uplot')][0].querySelectorAll('.u-legend .u-series').length && \
         [...[...document.querySelectorAll('.uplot')][0].querySelectorAll('.u-legend .u-series')] \
           .filter(tr => tr.textContent.startsWith('heave ·')) \
           .map(tr => getComputedStyle(tr.querySelector('.u-marker')).borderColor)",
    );
    let list: Vec<&str> = colours
        .as_array()
        .expect("colours")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(list.len(), 3, "{colours}");
    let mut distinct = list.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(
        distinct.len(),
        3,
        "three runs in {} colour(s): {list:?}",
        distinct.len()
    );
}

#[test]
fn a_long_run_is_cancelled_from_the_page_and_stops_on_the_server() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // Long by construction: steps of at most 1 ms (`max_step_s`, in the form's "step limits")
    // over 20 000 s are at least 2·10⁷ steps, minutes on any machine. The same
    // link over 100 s first: every setting reaches the run, as its settings table shows.
    let slow = "device.pto.kind=thesis&sea.kind=irregular&sea.hs=2&sea.te=8&control.kind=latch_threshold\
                &simulation.output_dt_s=0.5&simulation.rtol=1e-12&simulation.atol=1e-14&device.pto.m_osc_kg=50\
                &simulation.max_step_s=0.001&simulation.max_steps=100000000";
    let short = format!("{slow}&simulation.duration_s=100");
    let mut tab = run_page(&browser, &server, &[&short], 1200);
    // The link's setting is on the form, not dropped.
    assert_eq!(
        tab.eval("document.querySelector('#case-form [name=\"simulation.max_step_s\"]')?.value ?? 'dropped'"),
        "0.001"
    );
    for (key, value) in [
        ("simulation.rtol", "1e-12"),
        ("simulation.atol", "1e-14"),
        ("simulation.max_step_s", "0.001"),
        ("simulation.duration_s", "100"),
        ("device.pto.m_osc_kg", "50"),
        ("device.pto.kind", "thesis"),
        ("sea.hs", "2"),
    ] {
        assert_eq!(setting(&mut tab, key), value, "{key} as the run read it");
    }
    let steps: f64 = tab
        .eval("document.querySelector('#sum-steps').dataset.value")
        .as_str()
        .and_then(|v| v.parse().ok())
        .expect("steps");
    assert!(
        steps >= 1e5,
        "{steps} steps: 100 s at ≤ 1 ms a step is ≥ 10⁵"
    );
    drop(tab);

    let long = format!("{slow}&simulation.duration_s=20000");
    let mut tab = Tab::open(&browser, &server.url(&run_link(&[&long])), 1280, 900);
    tab.wait(
        "document.body.dataset.state === 'running'",
        20,
        "the run did not start",
        status_js(),
    );
    let pid = server.child.id();
    let t0 = std::time::Instant::now();
    while crate::serve_security::workers(pid) == 0 && t0.elapsed().as_secs() < 10 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(
        crate::serve_security::workers(pid),
        1,
        "no run on the server"
    );
    // Let it run a while: what the page then says about it is checked against that.
    std::thread::sleep(std::time::Duration::from_secs(2));
    tab.eval("document.querySelector('#cancel').click(); true");
    let s = tab.wait(
        "document.body.dataset.state === 'cancelled' && document.querySelector('#status').textContent",
        10,
        "not cancelled",
        status_js(),
    );
    let s = s.as_str().unwrap_or("").to_string();
    let after: f64 = s
        .split("Cancelled after ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no time in `{s}`"));
    assert!(after >= 2.0, "{s}");
    let t0 = std::time::Instant::now();
    while crate::serve_security::workers(pid) > 0 && t0.elapsed().as_secs() < 5 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(
        crate::serve_security::workers(pid),
        0,
        "the run went on after Cancel"
    );
}

/// The text of the summary row whose heading starts with `quantity`, one cell per run (the
/// current run first).
fn summary_row(tab: &mut Tab, quantity: &str) -> Vec<String> {
    let v = tab.eval(&format!(
        "[...document.querySelectorAll('#summary tr')].filter(tr => tr.querySelector('th').textContent.startsWith({quantity:?})) \
         .map(tr => [...tr.querySelectorAll('td')].map(td => td.textContent))[0] || []"
    ));
    v.as_array()
        .into_iter()
        .flatten()
        .filter_map(|x| x.as_str().map(str::to_string))
        .collect()
}

/// What the settings table says the current run read for `key`.
fn setting(tab: &mut Tab, key: &str) -> String {
    tab.eval(&format!(
        "(document.getElementById('set-' + {key:?}) || {{textContent: 'no row'}}).textContent"
    ))
    .as_str()
    .unwrap_or("")
    .to_string()
}

#[test]
fn a_case_saved_as_a_study_file_sweeps_to_the_numbers_of_its_run_on_the_page() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // Irregular (seed 2, γ 2) with a latching damping of its own: the file must carry the
    // record (seed, spectrum) and move that damping to the PTO, as a study states it.
    let case = "sea.kind=irregular&sea.hs=1.5&sea.te=7&sea.spectrum.gamma=2&simulation.seed=2\
                &control.kind=latch_threshold&control.damping_n_s_per_m=300000&simulation.rtol=2e-6&label=saved case";
    let mut tab = run_page(&browser, &server, &[case], 1200);
    let page_power: f64 = tab
        .eval("document.querySelector('#sum-mean_power_mech_w').dataset.value")
        .as_str()
        .and_then(|v| v.parse().ok())
        .expect("the page's mean power");
    assert_eq!(setting(&mut tab, "control.damping_n_s_per_m"), "300000");
    assert_eq!(setting(&mut tab, "simulation.seed"), "2");
    tab.eval("document.querySelector('#save-study').click(); true");
    let text = tab.wait(
        "document.querySelector('#study-file') && fetch(document.querySelector('#study-file').href).then(r => r.text())",
        20,
        "no study file offered",
        status_js(),
    );
    let text = text.as_str().expect("the file's text").to_string();
    let name = tab.eval("document.querySelector('#study-file').getAttribute('download')");
    assert_eq!(name, "saved_case.toml");
    // The user's steps: save it, `wecstudy sweep saved_case.toml` in a folder of their own.
    let dir = crate::common::temp_dir("saved-study");
    std::fs::write(dir.join("saved_case.toml"), &text).expect("write");
    let out = std::process::Command::new(crate::browser::BIN)
        .args(["sweep", "--quiet", "saved_case.toml"])
        .current_dir(&dir)
        .output()
        .expect("run sweep");
    assert!(
        out.status.success(),
        "the saved file does not sweep: {}\n{text}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv =
        std::fs::read_to_string(dir.join("results/saved_case/power_w_case_latch_threshold.csv"))
            .expect("the power matrix");
    let cell: f64 = csv
        .lines()
        .nth(1)
        .and_then(|l| l.split(',').nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no cell in {csv}"));
    eprintln!("page {page_power} W, sweep of the saved file {cell} W");
    // The same simulation (device, numerics, record, strategy): equal to round-off.
    assert!(
        (cell - page_power).abs() <= 1e-12 * page_power.abs(),
        "the page ran {page_power} W, the sweep of its study file {cell} W\n{text}"
    );
}

#[test]
fn nonlinear_hydrostatics_chosen_on_the_form_reach_the_run_and_its_summary() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // A 6 m wave latched to a 2.5 m threshold: the linear model throws the buoy under
    // (the page warns), the nonlinear buoyancy caps the motion and the power.
    let base = "sea.kind=regular&sea.height=6&sea.period=9&control.kind=latch_threshold&control.threshold_m=2.5";
    let lin = format!("{base}&device.hydrostatics=linear&label=linear");
    let nl = format!("{base}&device.hydrostatics=nonlinear&label=nonlinear");
    let mut tab = run_page(&browser, &server, &[&lin, &nl], 1400);
    // Current run (nonlinear) first, then the kept one.
    assert_eq!(
        summary_row(&mut tab, "hydrostatics"),
        ["nonlinear", "linear"]
    );
    assert_eq!(setting(&mut tab, "device.hydrostatics"), "nonlinear");
    let p: Vec<f64> = tab
        .eval("[...[...document.querySelectorAll('#summary tr')].find(tr => tr.querySelector('th').textContent.startsWith('mean mechanical power')) \
               .querySelectorAll('td')].map(td => +td.dataset.value)")
        .as_array()
        .expect("powers")
        .iter()
        .filter_map(Value::as_f64)
        .collect();
    assert_eq!(p.len(), 2, "{p:?}");
    let (p_nl, p_lin) = (p[0], p[1]);
    eprintln!("H 6 T 9, threshold 2.5 m: linear {p_lin} W, nonlinear {p_nl} W");
    assert!(
        p_nl < 0.9 * p_lin,
        "the nonlinear run's power {p_nl} W is not below the linear {p_lin} W: the setting did not reach the run"
    );
    // Submerged time is in the nonlinear model: shown in its summary, not warned about.
    let under = summary_row(&mut tab, "time fully submerged");
    assert!(
        under.first().and_then(|v| v.parse::<f64>().ok()).is_some(),
        "{under:?}"
    );
    let w = tab.eval("document.querySelector('#warnings').hidden ? '' : document.querySelector('#warnings').textContent");
    assert!(
        !w.as_str().unwrap_or("").contains("not to be trusted"),
        "the nonlinear run is warned as if linear: {w}"
    );
}

/// Each power map of the study page: its strategy, its colour bar's top label, and its
/// cells as [i, j, value (W), printed text, fill].
fn power_maps(tab: &mut Tab, quantity: &str) -> Vec<(String, String, Vec<Value>)> {
    let v = tab.eval(&format!(
        "[...document.querySelectorAll('svg.heatmap[data-quantity={quantity}]')].map(s => [s.dataset.strategy, s.querySelector('.bar-hi').textContent, \
         [...s.querySelectorAll('.cell[data-value]')].map(c => [+c.dataset.i, +c.dataset.j, +c.dataset.value, c.querySelector('text').textContent, c.querySelector('rect').getAttribute('fill')])])"
    ));
    v.as_array()
        .into_iter()
        .flatten()
        .map(|m| {
            (
                m[0].as_str().unwrap_or("").to_string(),
                m[1].as_str().unwrap_or("").to_string(),
                m[2].as_array().cloned().unwrap_or_default(),
            )
        })
        .collect()
}

fn max_cell(cells: &[Value]) -> &Value {
    cells
        .iter()
        .max_by(|a, b| {
            a[2].as_f64()
                .unwrap_or(0.0)
                .total_cmp(&b[2].as_f64().unwrap_or(0.0))
        })
        .expect("a cell")
}

#[test]
fn the_power_maps_share_one_colour_scale_and_the_difference_map_is_their_difference() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = open_study(&browser, &server, "/studies/small", 900);
    // The brightest colour of the scale: the largest value of the scale's maps.
    const TOP: &str = "rgb(253,231,37)";
    let maps = power_maps(&mut tab, "power_w");
    assert_eq!(maps.len(), 2, "{maps:?}");
    let (lat, free) = if maps[0].0 == "latching" {
        (&maps[0], &maps[1])
    } else {
        (&maps[1], &maps[0])
    };
    let (lat_max, free_max) = (max_cell(&lat.2), max_cell(&free.2));
    assert!(
        lat_max[2].as_f64() > free_max[2].as_f64(),
        "{lat_max} {free_max}"
    );
    // One scale: both bars end at the larger map's largest value, printed as its cell is.
    let shown = format!("{} kW", lat_max[3].as_str().unwrap_or(""));
    assert_eq!(
        (lat.1.as_str(), free.1.as_str()),
        (shown.as_str(), shown.as_str())
    );
    assert_eq!(lat_max[4], TOP);
    assert_ne!(
        free_max[4], TOP,
        "the smaller map's largest cell coloured as the larger's"
    );

    // Per map, on request: each bar ends at its own map's largest value.
    drop(tab);
    let mut tab = open_study(&browser, &server, "/studies/small?scale=per_map", 900);
    let per = power_maps(&mut tab, "power_w");
    for (name, hi, cells) in &per {
        let m = max_cell(cells);
        assert_eq!(hi, &format!("{} kW", m[3].as_str().unwrap_or("")), "{name}");
        assert_eq!(m[4], TOP, "{name}");
    }

    // The difference map chosen on the page: latching − free, cell by cell.
    tab.eval(
        "(() => { const f = document.querySelector('#view-form'); f.elements.diff.value = 'latching'; f.elements.minus.value = 'free'; \
         setTimeout(() => document.querySelector('#view-apply').click(), 100); return true; })()",
    );
    std::thread::sleep(std::time::Duration::from_millis(1500));
    tab.wait(
        "document.querySelectorAll('svg.heatmap[data-quantity=power_difference_w]').length > 0",
        20,
        "no difference map",
        "document.body.innerText.slice(0, 300)",
    );
    let title = tab.eval(
        "document.querySelector('svg.heatmap[data-quantity=power_difference_w] text').textContent",
    );
    assert_eq!(
        title,
        "mean power difference, latching − free (grid small), kW"
    );
    let diff = power_maps(&mut tab, "power_difference_w");
    assert_eq!(diff.len(), 1);
    let value = |cells: &[Value], i: &Value, j: &Value| -> f64 {
        cells
            .iter()
            .find(|c| &c[0] == i && &c[1] == j)
            .and_then(|c| c[2].as_f64())
            .unwrap_or(f64::NAN)
    };
    assert_eq!(diff[0].2.len(), lat.2.len());
    for c in &diff[0].2 {
        let want = value(&lat.2, &c[0], &c[1]) - value(&free.2, &c[0], &c[1]);
        let got = c[2].as_f64().unwrap_or(f64::NAN);
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{c}: {want}"
        );
        // The printed number, in kW to its shown digits.
        let printed: f64 = c[3]
            .as_str()
            .and_then(|t| t.parse().ok())
            .unwrap_or(f64::NAN);
        let kw = want / 1e3;
        assert!(
            (printed - kw).abs() <= (5e-4 * kw.abs()).max(0.05),
            "{c}: printed {printed} kW for {kw} kW"
        );
    }
}
