//! The web app's plots exported and its pages reached as every user reaches them (issue 27):
//! a plot's SVG download parses and holds the plot's series, its PNG is a PNG of the plot's
//! size; every input has a label; a heat-map cell opens by keyboard; text has contrast.

use crate::browser::{Server, chromium, fixture, run_link};
use crate::cdp::Tab;
use crate::web_page::status_js;

use serde_json::{Value, json};
use std::path::Path;
use std::time::{Duration, Instant};

/// Lets the page download into `dir`.
fn downloads_to(tab: &mut Tab, dir: &Path) {
    tab.call(
        "Page.setDownloadBehavior",
        json!({"behavior": "allow", "downloadPath": dir.display().to_string()}),
    );
}

/// Waits for the downloaded file `name` in `dir` (complete: no partial download left).
fn downloaded(dir: &Path, name: &str) -> Vec<u8> {
    let path = dir.join(name);
    let t0 = Instant::now();
    loop {
        let partial = std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().ends_with(".crdownload"));
        if path.is_file() && !partial {
            std::thread::sleep(Duration::from_millis(200));
            return std::fs::read(&path).expect("read the download");
        }
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "no download {name} in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// A PNG's width and height from its IHDR chunk, after checking its signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(
        bytes.len() > 24 && bytes[..8] == [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a],
        "not a PNG ({} bytes)",
        bytes.len()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

/// Parses `svg` in the page (DOMParser, as an image viewer would read the file): the parser's
/// error, else each series group's label and number of points.
fn parse_svg(tab: &mut Tab, svg: &str) -> Value {
    tab.eval(&format!(
        "(() => {{ const d = new DOMParser().parseFromString({svg:?}, 'image/svg+xml'); \
         const e = d.querySelector('parsererror'); if (e) return {{error: e.textContent}}; \
         return {{root: d.documentElement.localName, series: [...d.querySelectorAll('g.series')].map(g => [g.dataset.label, \
         [...g.querySelectorAll('polyline')].reduce((n, p) => n + p.getAttribute('points').trim().split(/\\s+/).length, 0)]), \
         cells: d.querySelectorAll('g.cell').length}}; }})()"
    ))
}

#[test]
fn a_plot_exports_as_an_svg_holding_its_series_and_as_a_png_of_its_size() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let link = run_link(&[
        "device.pto.kind=thesis&sea.kind=regular&sea.height=1.5&sea.period=8&control.kind=latch_threshold&label=thesis",
    ]);
    let mut tab = Tab::open(&browser, &server.url(&link), 1280, 1600);
    tab.wait(
        "document.body.dataset.state === 'done' || document.body.dataset.state === 'error'",
        120,
        "the run did not end",
        status_js(),
    );
    let dir = crate::common::temp_dir("plot-export");
    downloads_to(&mut tab, &dir);
    let title = "PTO force and power";
    let series = tab.eval(&format!(
        "window.wecstudyPlots.find(u => u.root.parentElement.dataset.title === {title:?}).series.slice(1).map(s => s.label)"
    ));
    assert!(series.as_array().is_some_and(|s| !s.is_empty()), "{series}");
    let click = |tab: &mut Tab, kind: &str| {
        let ok = tab.eval(&format!(
            "(() => {{ const b = [...document.querySelectorAll('.plot')].find(d => d.dataset.title === {title:?})?.querySelector('.export-{kind}'); \
             if (!b) return false; b.click(); return true; }})()"
        ));
        assert_eq!(ok, Value::Bool(true), "no {kind} button under `{title}`");
    };
    click(&mut tab, "svg");
    let svg = String::from_utf8(downloaded(&dir, "pto_force_and_power.svg")).expect("UTF-8");
    let parsed = parse_svg(&mut tab, &svg);
    assert!(
        parsed.get("error").is_none(),
        "the SVG does not parse: {parsed}"
    );
    assert_eq!(parsed["root"], "svg");
    let got: Vec<&str> = parsed["series"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|s| s[0].as_str())
        .collect();
    let want: Vec<&str> = series
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(got, want, "the SVG's series are not the plot's");
    for s in parsed["series"].as_array().into_iter().flatten() {
        assert!(
            s[1].as_u64().unwrap_or(0) > 100,
            "series {} has {} points",
            s[0],
            s[1]
        );
    }
    assert!(svg.contains(">kW<"), "no kW axis in the SVG");
    click(&mut tab, "png");
    let png = downloaded(&dir, "pto_force_and_power.png");
    let (w, h) = png_size(&png);
    let canvas = tab.eval(&format!(
        "(() => {{ const c = [...document.querySelectorAll('.plot')].find(d => d.dataset.title === {title:?}).querySelector('canvas'); return [c.width, c.height]; }})()"
    ));
    eprintln!("PNG {w} × {h} px, {} bytes; canvas {canvas}", png.len());
    assert_eq!(
        Some(w as u64),
        canvas[0].as_u64(),
        "the PNG is not the plot's width"
    );
    assert!(
        Some(h as u64) > canvas[1].as_u64() && png.len() > 5_000,
        "{w} × {h}, {} bytes",
        png.len()
    );

    // A study's heat map: its SVG as drawn (every cell), its PNG at twice its size.
    let mut tab = Tab::open(&browser, &server.url("/studies/small"), 1280, 900);
    tab.wait(
        "document.querySelector('svg.heatmap .export-svg, figure .export-svg')",
        20,
        "no map export",
        "document.body.innerText.slice(0, 300)",
    );
    downloads_to(&mut tab, &dir);
    tab.eval("document.querySelector('svg.heatmap[data-quantity=power_w][data-strategy=latching]').closest('figure').querySelector('.export-svg').click(); true");
    let svg = String::from_utf8(downloaded(&dir, "power_w_small_latching.svg")).expect("UTF-8");
    let parsed = parse_svg(&mut tab, &svg);
    assert!(
        parsed.get("error").is_none(),
        "the map's SVG does not parse: {parsed}"
    );
    assert_eq!(parsed["cells"], 4, "{parsed}");
    tab.eval("document.querySelector('svg.heatmap[data-quantity=power_w][data-strategy=latching]').closest('figure').querySelector('.export-png').click(); true");
    let (w, h) = png_size(&downloaded(&dir, "power_w_small_latching.png"));
    let vb = tab.eval("(() => { const b = document.querySelector('svg.heatmap[data-quantity=power_w][data-strategy=latching]').viewBox.baseVal; return [b.width, b.height]; })()");
    assert_eq!(
        (w as f64, h as f64),
        (
            (2.0 * vb[0].as_f64().unwrap_or(0.0)).round(),
            (2.0 * vb[1].as_f64().unwrap_or(0.0)).round()
        )
    );
}

/// The inputs, selects and text areas of the page with no label a screen reader reads.
const UNLABELLED: &str = "[...document.querySelectorAll('input, select, textarea')].filter(el => el.type !== 'hidden' \
    && !(el.labels && el.labels.length) && !el.getAttribute('aria-label') && !el.getAttribute('aria-labelledby')) \
    .map(el => el.name || el.id || el.outerHTML.slice(0, 80))";

#[test]
fn every_input_of_every_page_has_a_label() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    for (path, ready) in [
        (
            "/",
            "document.querySelector('[name=\"device.mass_kg\"]') && document.querySelector('[name=\"device.mass_kg\"]').value !== ''",
        ),
        ("/studies", "document.querySelector('#sweep-form')"),
        ("/studies/small", "document.querySelector('svg.heatmap')"),
    ] {
        let mut tab = Tab::open(&browser, &server.url(path), 1280, 900);
        tab.wait(
            ready,
            30,
            "the page did not load",
            "document.body.innerText.slice(0, 300)",
        );
        let n = tab.eval("document.querySelectorAll('input, select, textarea').length");
        let none = tab.eval(UNLABELLED);
        eprintln!("{path}: {n} inputs, unlabelled {none}");
        assert!(n.as_u64().unwrap_or(0) > 0, "{path}: no inputs");
        assert_eq!(none, json!([]), "{path}: inputs without a label");
    }
}

#[test]
fn a_heat_map_cell_is_reached_by_tab_and_opened_by_enter() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = Tab::open(&browser, &server.url("/studies/small"), 1280, 900);
    tab.wait(
        "document.querySelector('svg.heatmap .cell[tabindex]')",
        20,
        "no focusable cells",
        "document.body.innerText.slice(0, 300)",
    );
    let key = |tab: &mut Tab, key: &str, code: i64| {
        for t in ["keyDown", "keyUp"] {
            tab.call(
                "Input.dispatchKeyEvent",
                json!({"type": t, "key": key, "code": key, "windowsVirtualKeyCode": code, "nativeVirtualKeyCode": code}),
            );
        }
    };
    // Tab from the top of the page until a cell of a power map has the focus.
    let mut presses = 0;
    let focused = loop {
        key(&mut tab, "Tab", 9);
        presses += 1;
        let v = tab.eval(
            "(() => { const a = document.activeElement; const svg = a && a.closest && a.closest('svg.heatmap'); \
             return a && a.classList && a.classList.contains('cell') && svg && svg.dataset.quantity === 'power_w' ? \
             [svg.dataset.strategy, a.dataset.i, a.dataset.j, a.getAttribute('aria-label')] : null; })()",
        );
        if !v.is_null() {
            break v;
        }
        assert!(
            presses < 150,
            "no power-map cell reached in {presses} Tab presses"
        );
    };
    eprintln!("after {presses} Tab presses: {focused}");
    key(&mut tab, "Enter", 13);
    let detail = tab.wait(
        "!document.querySelector('#cell-detail').hidden && document.querySelector('#cell-detail table') && document.querySelector('#cell-detail').textContent",
        20,
        "Enter on a cell opened no records",
        "document.querySelector('#cell-detail').outerHTML.slice(0, 300)",
    );
    let strategy = focused[0].as_str().unwrap_or("");
    assert!(
        detail.as_str().unwrap_or("").starts_with(strategy),
        "the records of `{strategy}` expected: {detail}"
    );
    // The cell's sea state (its label, "Hs 1.5 m, Te 6 s: …") is the records' row.
    let (code, body) = server.http(
        "GET",
        &format!(
            "/api/studies/small/cell?grid=small&strategy={strategy}&i={}&j={}",
            focused[1].as_str().unwrap_or(""),
            focused[2].as_str().unwrap_or("")
        ),
        None,
    );
    assert_eq!(code, 200);
    let cell: Value = serde_json::from_str(&body).expect("JSON");
    let row = tab.eval("[...[...document.querySelectorAll('#cell-detail tr')][1].cells].slice(0, 2).map(c => Number(c.textContent))");
    let rec = &cell["records"][0];
    assert_eq!(
        (row[0].as_f64(), row[1].as_f64()),
        (rec["hs_m"].as_f64(), rec["te_s"].as_f64()),
        "{focused}"
    );
    // The focus moved into the records (their first "open as a case").
    assert_eq!(tab.eval("document.activeElement.className"), "open-case");
}

/// Text elements whose colour against their background is below WCAG's 4.5:1 (3:1 for large
/// text), skipping SVG (the maps pick their ink per cell) and disabled controls.
const LOW_CONTRAST: &str = r#"(() => {
  const lum = (c) => { const m = c.match(/[\d.]+/g).map(Number); const f = (v) => { v /= 255; return v <= 0.03928 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); };
    return [0.2126 * f(m[0]) + 0.7152 * f(m[1]) + 0.0722 * f(m[2]), m.length > 3 ? m[3] : 1]; };
  const bg = (el) => { for (let e = el; e; e = e.parentElement) { const b = getComputedStyle(e).backgroundColor; const [l, a] = lum(b); if (a > 0.5) return l; } return 1; };
  const out = [];
  for (const el of document.querySelectorAll('body *')) {
    if (el.closest('svg') || el.disabled || !el.offsetParent && el.tagName !== 'BODY') continue;
    if (![...el.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim())) continue;
    const s = getComputedStyle(el);
    const [l, a] = lum(s.color);
    if (a < 0.5) continue;
    const b = bg(el);
    const ratio = (Math.max(l, b) + 0.05) / (Math.min(l, b) + 0.05) * Number(s.opacity);
    const px = parseFloat(s.fontSize), bold = Number(s.fontWeight) >= 700;
    const need = px >= 24 || (bold && px >= 18.66) ? 3 : 4.5;
    if (ratio < need) out.push(`${el.tagName.toLowerCase()}.${el.className}: ${ratio.toFixed(2)} (“${el.textContent.trim().slice(0, 40)}”)`);
  }
  return out;
})()"#;

#[test]
fn the_pages_text_has_the_contrast_wcag_asks_for() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // A run with warnings (H = 40 m) on the page, then a study page with a cell open.
    let link =
        run_link(&["sea.kind=regular&sea.height=40&sea.period=8&control.kind=none&label=big"]);
    let mut tab = Tab::open(&browser, &server.url(&link), 1280, 1400);
    tab.wait(
        "document.body.dataset.state === 'done' || document.body.dataset.state === 'error'",
        120,
        "the run did not end",
        status_js(),
    );
    tab.eval("document.querySelectorAll('details').forEach(d => d.open = true); true");
    let low = tab.eval(LOW_CONTRAST);
    assert_eq!(
        low,
        json!([]),
        "run page: text below the contrast asked for"
    );
    let mut tab = Tab::open(
        &browser,
        &server.url("/studies/small#cell=power_w/small/latching/1/0"),
        1280,
        900,
    );
    tab.wait("!document.querySelector('#cell-detail').hidden && document.querySelector('#cell-detail table')", 20, "no records", "document.body.innerText.slice(0, 300)");
    tab.eval("document.querySelectorAll('details').forEach(d => d.open = true); true");
    let low = tab.eval(LOW_CONTRAST);
    assert_eq!(
        low,
        json!([]),
        "study page: text below the contrast asked for"
    );
}
