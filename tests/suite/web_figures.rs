//! The thesis's figures in the app (issue 27): the `/figures` page shows every figure
//! `wecstudy figures` draws, each with the headline the command prints, its SVG the same
//! file the command writes, and its SVG, PNG and CSV for download; only the files a drawing
//! wrote are served.

use crate::browser::{BIN, Server, chromium, fixture};
use crate::cdp::Tab;

use std::process::Command;

#[test]
fn the_figures_page_shows_what_wecstudy_figures_draws_with_its_headline_and_files() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let mut tab = Tab::open(&browser, &server.url("/figures"), 1280, 1400);
    tab.wait(
        "document.body && document.body.dataset.figures === 'done'",
        600,
        "the figures were not all drawn",
        "[...document.querySelectorAll('.headline')].map(h => h.textContent).join(' | ')",
    );
    // Every figure of the command, drawn: its image loaded, its three files offered.
    let shown = tab.eval(
        "[...document.querySelectorAll('section.figure')].map(s => [s.dataset.id, s.dataset.drawn || '', \
         (s.querySelector('.fig-img img') || {naturalWidth: 0}).naturalWidth, \
         [...s.querySelectorAll('.fig-files a')].map(a => a.dataset.kind).join(',')])",
    );
    let shown = shown.as_array().cloned().unwrap_or_default();
    let ids: Vec<&str> = wecstudy::cli::figures::FIGURES
        .iter()
        .map(|f| f.0)
        .collect();
    assert_eq!(shown.len(), ids.len(), "{shown:?}");
    for (s, id) in shown.iter().zip(&ids) {
        assert_eq!(s[0], *id, "{s}");
        assert_eq!(s[1], "yes", "{s}");
        assert!(
            s[2].as_u64().unwrap_or(0) > 100,
            "figure {id} not shown: {s}"
        );
        assert_eq!(s[3], "csv,png,svg", "{s}");
    }

    // Fig. 4.7's power curves: the headline the command prints, the SVG the command writes.
    let out = crate::common::temp_dir("web-figures");
    let cli = Command::new(BIN)
        .args(["figures", "--only", "4.7", "--out"])
        .arg(&out)
        .output()
        .expect("run wecstudy figures");
    assert!(
        cli.status.success(),
        "{}",
        String::from_utf8_lossy(&cli.stderr)
    );
    let printed = String::from_utf8_lossy(&cli.stdout).into_owned();
    let headline = printed
        .lines()
        .find_map(|l| l.strip_prefix("fig 4.7: "))
        .unwrap_or_else(|| panic!("no headline in {printed}"));
    let page =
        tab.eval("document.querySelector('section.figure[data-id=\"4.7\"] .headline').textContent");
    eprintln!("fig 4.7 on the page: {page}");
    assert_eq!(page, headline);
    let svg = tab.eval(
        "(async () => { const a = document.querySelector('section.figure[data-id=\"4.7\"] a[data-kind=svg]'); \
         return [a.getAttribute('download'), await (await fetch(a.href)).text()]; })()",
    );
    let name = svg[0].as_str().unwrap_or("");
    let want = std::fs::read_to_string(out.join(name)).expect("the command's SVG of that name");
    assert_eq!(
        svg[1].as_str().unwrap_or(""),
        want,
        "the page's {name} is not the command's"
    );
    let png = tab.eval(
        "(async () => { const a = document.querySelector('section.figure[data-id=\"4.7\"] a[data-kind=png]'); \
         return [...new Uint8Array(await (await fetch(a.href)).arrayBuffer()).slice(0, 4)]; })()",
    );
    assert_eq!(
        png,
        serde_json::json!([0x89, 0x50, 0x4e, 0x47]),
        "not a PNG"
    );

    // Only a drawing's own files: not another name, not a path, not an unknown figure.
    let (code, _) = server.http("GET", &format!("/api/figures/4.7/{name}"), None);
    assert_eq!(code, 200);
    for path in [
        "/api/figures/4.7/..%2F..%2F..%2Fetc%2Fpasswd",
        "/api/figures/4.7/README.md",
        "/api/figures/..%2F4.7/x.svg",
        "/api/figures/9.9",
    ] {
        let (code, body) = server.http("GET", path, None);
        assert_eq!(code, 404, "{path}: {body}");
        assert!(!body.contains("root:"), "{path}: {body}");
    }
}
