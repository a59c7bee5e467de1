//! `wecstudy serve` and `wecstudy report` in a real browser (headless Chromium, Debian's
//! `chromium` package): the run form gives the numbers `wecstudy simulate` prints, a study
//! page shows its heat maps, report.html renders without a single network request. Plus
//! the server's robustness over plain HTTP: field errors, path traversal, sweep progress
//! (server-sent events) and cancel.
//!
//! Without a browser these tests print SKIPPED; `WECSTUDY_REQUIRE_BROWSER=1` (CI) makes its
//! absence a failure. `WECSTUDY_SCREENSHOTS=<dir>` keeps the screenshots there (the README's).

use crate::common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

pub(crate) const BIN: &str = env!("CARGO_BIN_EXE_wecstudy");

/// The Chromium program, or `None` after a visible SKIPPED (a failure when required).
pub(crate) fn chromium() -> Option<PathBuf> {
    let names = ["chromium", "chromium-browser", "google-chrome"];
    let found = std::env::var_os("WECSTUDY_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .flat_map(|d| names.iter().map(move |n| d.join(n)))
                    .find(|p| p.is_file())
            })
        });
    if found.is_none() {
        if std::env::var("WECSTUDY_REQUIRE_BROWSER").is_ok_and(|v| v == "1") {
            panic!("no chromium found but WECSTUDY_REQUIRE_BROWSER=1 (apt-get install chromium)");
        }
        eprintln!(
            "SKIPPED: no chromium in PATH (apt-get install chromium, or set WECSTUDY_CHROMIUM)"
        );
    }
    found
}

/// What one headless page load gave.
pub(crate) struct Page {
    pub(crate) dom: String,
    /// URLs the page itself requested (the browser's own background requests excluded).
    pub(crate) requests: Vec<String>,
}

/// Loads `url` in headless Chromium, waits `budget_ms` of virtual time (which stands still
/// while a request is pending, so a run's answer is waited for), and dumps the DOM; with
/// `screenshot`, saves a PNG of the page instead of the DOM (a second load).
pub(crate) fn load(browser: &Path, url: &str, budget_ms: u32, screenshot: Option<&Path>) -> Page {
    let dir = common::temp_dir(&format!("chromium-{}", rand_tag()));
    let netlog = dir.join("netlog.json");
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--hide-scrollbars",
        "--window-size=1280,1700",
    ])
    .arg(format!("--user-data-dir={}", dir.join("profile").display()))
    .arg(format!("--log-net-log={}", netlog.display()))
    .arg(format!("--virtual-time-budget={budget_ms}"));
    match screenshot {
        Some(p) => cmd.arg(format!("--screenshot={}", p.display())),
        None => cmd.arg("--dump-dom"),
    };
    let out = cmd
        .arg(url)
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .expect("run chromium");
    assert!(out.status.success(), "chromium failed on {url}");
    let requests = page_requests(&netlog);
    let _ = std::fs::remove_dir_all(&dir);
    Page {
        dom: String::from_utf8_lossy(&out.stdout).into_owned(),
        requests,
    }
}

fn rand_tag() -> String {
    format!(
        "{:x}",
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    )
}

/// The URLs of requests a page started, from Chromium's NetLog: `URL_REQUEST_START_JOB`
/// events whose initiator is an origin (the browser's own requests have "not an origin").
fn page_requests(netlog: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(netlog).expect("chromium wrote its NetLog");
    // A NetLog cut short by the browser's exit lacks its closing brackets.
    let v: serde_json::Value = serde_json::from_str(&text)
        .or_else(|_| serde_json::from_str(&format!("{}]}}", text.trim_end().trim_end_matches(','))))
        .expect("NetLog is JSON");
    let start = v["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"].as_i64();
    v["events"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|e| e["type"].as_i64() == start)
        .filter(|e| e["params"]["initiator"].as_str() != Some("not an origin"))
        .filter_map(|e| e["params"]["url"].as_str().map(str::to_string))
        .collect()
}

/// A `wecstudy serve` on a free port, stopped when dropped.
pub(crate) struct Server {
    pub(crate) child: Child,
    pub(crate) port: u16,
}

impl Server {
    pub(crate) fn start(results: &Path, study: &Path) -> Server {
        let mut child = Command::new(BIN)
            .args(["serve", "--port", "0", "--results"])
            .arg(results)
            .arg("--study")
            .arg(study)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start wecstudy serve");
        let stdout = child.stdout.take().expect("stdout");
        let mut line = String::new();
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("read the address");
        let port = line
            .trim()
            .rsplit(':')
            .next()
            .and_then(|p| p.trim_end_matches('/').parse().ok())
            .unwrap_or_else(|| panic!("no address in `{line}`"));
        assert!(line.contains("listening on http://127.0.0.1:"), "{line}");
        Server { child, port }
    }

    pub(crate) fn url(&self, path: &str) -> String {
        format!("http://127.0.0.1:{}{path}", self.port)
    }

    /// A raw HTTP/1.1 request (the path is sent exactly as given); returns (status, body).
    pub(crate) fn http(&self, method: &str, path: &str, body: Option<&str>) -> (u16, String) {
        let headers = format!(
            "Host: 127.0.0.1:{}\r\nContent-Type: application/json\r\n",
            self.port
        );
        self.raw(method, path, &headers, body, Duration::from_secs(120))
    }

    /// A raw request with the given header lines (each ending in CRLF), waiting at most
    /// `timeout` for the answer (status 0: none came).
    pub(crate) fn raw(
        &self,
        method: &str,
        path: &str,
        headers: &str,
        body: Option<&str>,
        timeout: Duration,
    ) -> (u16, String) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).expect("connect");
        s.set_read_timeout(Some(timeout)).ok();
        let body = body.unwrap_or("");
        write!(
            s,
            "{method} {path} HTTP/1.1\r\n{headers}Connection: close\r\nContent-Length: {}\r\n\r\n{body}",
            body.len(),
        )
        .expect("send");
        let mut bytes = Vec::new();
        let _ = s.read_to_end(&mut bytes);
        // Binary bodies (Parquet) are kept recognisable: lossy UTF-8.
        let resp = String::from_utf8_lossy(&bytes).into_owned();
        let status = resp
            .split_whitespace()
            .nth(1)
            .and_then(|c| c.parse().ok())
            .unwrap_or(0);
        let body = resp
            .split_once("\r\n\r\n")
            .map(|(_, b)| b.to_string())
            .unwrap_or_default();
        (status, body)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A short study: the built-in buoy, 200 s records, so a run takes a fraction of a second.
pub(crate) const RUN_STUDY: &str = r#"
[device]
hydro = "builtin"
mass_kg = 25000.0
[device.pto]
kind = "ideal"
damping_n_s_per_m = 2.0e5
[simulation]
duration_s = 200.0
ramp_s = 20.0
transient_s = 80.0
"#;

/// A small study (2 × 2 irregular sea states, latching tuned against no control, one seed,
/// with a site for the AEP) swept once for every test that needs results.
pub(crate) fn sweep_study(name: &str, dir: &Path) -> String {
    format!(
        r#"
[study]
name = "{name}"
description = "Browser-test study: tuned latching against no control on four sea states."
output_dir = "{out}"
objective = "mechanical"
characteristic_width_m = 8.0
ratio = ["latching", "free"]
[device]
hydro = "builtin"
mass_kg = 25000.0
[device.pto]
kind = "ideal"
damping_n_s_per_m = 2.0e5
[simulation]
duration_s = 240.0
ramp_s = 20.0
transient_s = 60.0
[waves]
spectrum = "jonswap"
gamma = 3.3
seeds = [1]
[[grid]]
name = "small"
kind = "irregular"
hs_m = [1.5, 2.5]
te_s = [6.0, 8.0]
[[strategy]]
name = "latching"
kind = "latch_threshold"
tune = {{ lower = 0.0, upper = 1.2, scale = "half_height", max_evaluations = 4, tolerance = 0.05 }}
[[strategy]]
name = "free"
kind = "none"
[site]
name = "northern North Sea"
model = "haver_nyhus"
grid = "small"
hours_per_year = 8766.0
"#,
        out = dir.display()
    )
}

pub(crate) struct Fixture {
    pub(crate) dir: PathBuf,
    pub(crate) results: PathBuf,
    pub(crate) run_study: PathBuf,
    pub(crate) sweep_file: PathBuf,
}

/// The swept results, made once per test run.
pub(crate) fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let dir = common::temp_dir("browser");
        let results = dir.join("results");
        std::fs::create_dir_all(&results).expect("results dir");
        let run_study = dir.join("run.toml");
        std::fs::write(&run_study, RUN_STUDY).expect("write run study");
        let sweep_file = dir.join("small.toml");
        std::fs::write(&sweep_file, sweep_study("small", &results)).expect("write study");
        let out = Command::new(BIN)
            .args(["sweep", "--quiet"])
            .arg(&sweep_file)
            .output()
            .expect("run sweep");
        assert!(
            out.status.success(),
            "sweep failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        Fixture {
            dir,
            results,
            run_study,
            sweep_file,
        }
    })
}

pub(crate) fn screenshot(browser: &Path, url: &str, budget_ms: u32, name: &str) {
    let keep = std::env::var_os("WECSTUDY_SCREENSHOTS").map(PathBuf::from);
    let path = keep
        .clone()
        .unwrap_or_else(|| fixture().dir.clone())
        .join(name);
    load(browser, url, budget_ms, Some(&path));
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    assert!(size > 10_000, "{name}: screenshot of {size} bytes");
}

/// The number `simulate` printed after `label` (e.g. `mean power`), as printed.
fn printed<'a>(text: &'a str, label: &str, after: &str) -> &'a str {
    let line = text
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no `{label}` line in\n{text}"));
    let rest = &line[line
        .find(after)
        .unwrap_or_else(|| panic!("no `{after}` in {line}"))
        + after.len()..];
    rest.split_whitespace().next().unwrap_or("")
}

/// The full-precision value the page's summary table holds for `key`.
pub(crate) fn summary_value(dom: &str, key: &str) -> f64 {
    let tag = format!("id=\"sum-{key}\" data-value=\"");
    let at = dom
        .find(&tag)
        .unwrap_or_else(|| panic!("no summary `{key}` on the page"))
        + tag.len();
    dom[at..]
        .split('"')
        .next()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("summary `{key}` is not a number"))
}

pub(crate) fn run_link(cases: &[&str]) -> String {
    let enc = |s: &str| -> String {
        s.bytes()
            .map(|b| match b {
                b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' => {
                    (b as char).to_string()
                }
                _ => format!("%{b:02X}"),
            })
            .collect()
    };
    let q: Vec<String> = cases.iter().map(|c| format!("run={}", enc(c))).collect();
    format!("/?{}", q.join("&"))
}

#[test]
fn test_consistency_of_the_run_form_with_simulate() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let free = "sea.kind=regular&sea.height=1.5&sea.period=8&control.kind=none&label=no control";
    let latched =
        "sea.kind=regular&sea.height=1.5&sea.period=8&control.kind=latch_threshold&label=latching";
    let url = server.url(&run_link(&[free, latched]));
    let t0 = Instant::now();
    let page = load(&browser, &url, 60_000, None);
    assert!(
        page.dom.contains("data-page=\"run\" data-state=\"done\""),
        "the runs did not finish: {}",
        &page.dom[..page.dom.len().min(3000)]
    );
    eprintln!(
        "two runs through the form in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    // The plots: uPlot draws each into a canvas; the run and the kept run share their axes.
    let plots = page.dom.matches("class=\"uplot").count();
    assert!(plots >= 3, "{plots} plots on the page");
    assert!(page.dom.contains("heave · latching") && page.dom.contains("heave · no control"));
    let port = format!("127.0.0.1:{}", server.port);
    assert!(
        page.requests.iter().all(|u| u.contains(&port)),
        "the page requested something off the server: {:?}",
        page.requests
    );

    let out = Command::new(BIN)
        .arg("simulate")
        .arg(&f.run_study)
        .args([
            "--height",
            "1.5",
            "--period",
            "8",
            "--strategy",
            "latch_threshold",
        ])
        .output()
        .expect("run simulate");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let p = summary_value(&page.dom, "mean_power_mech_w");
    assert_eq!(
        format!("{:.2}", p / 1e3),
        printed(&text, "mean power", "power")
    );
    let a = summary_value(&page.dom, "heave_amplitude_m");
    assert_eq!(format!("{a:.3}"), printed(&text, "heave", "amplitude"));
    let v = summary_value(&page.dom, "peak_velocity_m_per_s");
    assert_eq!(format!("{v:.3}"), printed(&text, "velocity", "peak"));
    let l = summary_value(&page.dom, "latched_fraction");
    assert_eq!(
        format!("{:.1}", 100.0 * l),
        printed(&text, "latching", "latched")
    );
    let r = summary_value(&page.dom, "energy_residual");
    assert_eq!(
        format!("{r:.2e}"),
        printed(&text, "energy", "residual").trim_end_matches(" of W_pto")
    );
    assert!(l > 0.05, "latching held the buoy {l} of the time");

    screenshot(&browser, &url, 60_000, "serve-run-compare.png");
}

#[test]
fn a_bad_form_value_is_reported_next_to_its_field_and_the_server_keeps_serving() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let url = server.url(&run_link(&["sea.kind=regular&sea.height=-1&sea.period=8"]));
    let page = load(&browser, &url, 20_000, None);
    assert!(page.dom.contains("data-state=\"error\""));
    let span = page
        .dom
        .split("data-err-for=\"sea.height\">")
        .nth(1)
        .and_then(|s| s.split('<').next())
        .unwrap_or("");
    assert!(
        span.contains("must be"),
        "message beside sea.height: `{span}`"
    );
    // Over HTTP: the field is named; a run that fails in the model says why; a later run works.
    let (code, body) = server.http(
        "POST",
        "/api/run",
        Some(r#"{"fields":{"device.mass_kg":"heavy","sea.kind":"regular","sea.height":"1","sea.period":"8"}}"#),
    );
    assert_eq!(code, 422, "{body}");
    assert!(body.contains("\"field\":\"device.mass_kg\""), "{body}");
    let (code, body) = server.http(
        "POST",
        "/api/run",
        Some(r#"{"fields":{"device.hydro":"/nonexistent/buoy.1","sea.kind":"regular","sea.height":"1","sea.period":"8"}}"#),
    );
    assert!(code == 500 || code == 422, "{code} {body}");
    assert!(body.contains("/nonexistent/buoy.1"), "{body}");
    let (code, body) = server.http(
        "POST",
        "/api/run",
        Some(r#"{"fields":{"sea.kind":"regular","sea.height":"1","sea.period":"8","control.kind":"none"}}"#),
    );
    assert_eq!(code, 200, "{body}");
    let id = body
        .split("\"id\":")
        .nth(1)
        .and_then(|s| s.split([',', '}']).next())
        .unwrap_or("");
    let (code, csv) = server.http("GET", &format!("/api/runs/{id}/series.csv"), None);
    assert_eq!(code, 200);
    assert!(csv.starts_with("t,eta,"), "{}", &csv[..csv.len().min(80)]);
    let (code, pq) = server.http("GET", &format!("/api/runs/{id}/series.parquet"), None);
    assert_eq!(code, 200);
    assert!(pq.starts_with("PAR1") || pq.contains("PAR1"));
}

#[test]
fn browsing_serves_only_files_inside_the_results_folder() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let secret = f.dir.join("secret.txt");
    std::fs::write(&secret, "not for the web").expect("write");
    assert_eq!(server.http("GET", "/files/small/summary.md", None).0, 200);
    for path in [
        "/files/../secret.txt",
        "/files/..%2Fsecret.txt",
        "/files/%2e%2e/secret.txt",
        "/files/small/../../secret.txt",
        "/files//etc/passwd",
        "/files/%2Fetc%2Fpasswd",
        "/studies/..%2F..",
        "/api/studies/..%2Fresults%2Fsmall/cell?grid=small&strategy=free&i=0&j=0",
    ] {
        let (code, body) = server.http("GET", path, None);
        assert!(
            code == 404 || code == 400,
            "{path}: {code} {}",
            &body[..body.len().min(200)]
        );
        assert!(!body.contains("not for the web") && !body.contains("root:"));
    }
}

#[test]
fn a_study_page_shows_its_heat_maps_and_a_cells_records() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let page = load(&browser, &server.url("/studies/small"), 5_000, None);
    for q in [
        "power_w",
        "capture_width_m",
        "ratio",
        "occurrence",
        "aep_contribution_wh",
        "tuned_latch_threshold_m",
    ] {
        assert!(
            page.dom
                .contains(&format!("class=\"heatmap\" data-quantity=\"{q}\"")),
            "no {q} heat map"
        );
    }
    // Every sea state of the 2 × 2 grid has its value on hover.
    let map = page
        .dom
        .split("data-quantity=\"power_w\" data-grid=\"small\" data-strategy=\"latching\"")
        .nth(1)
        .and_then(|s| s.split("</svg>").next())
        .expect("the latching power map");
    assert_eq!(map.matches("<title>Hs ").count(), 4);
    assert!(map.contains(" kW</title>"));
    let (code, body) = server.http(
        "GET",
        "/api/studies/small/cell?grid=small&strategy=latching&i=1&j=0",
        None,
    );
    assert_eq!(code, 200);
    assert!(
        body.contains("\"hs_m\":2.5") && body.contains("\"te_s\":6.0"),
        "{body}"
    );
    assert!(body.contains("\"evaluations\":") && body.contains("\"status\":\"ok\""));
    // A click on a cell, through the page's own handler (a shared #cell= link dispatches
    // the click): the records table appears with that sea state's row.
    let page = load(
        &browser,
        &server.url("/studies/small#cell=power_w/small/latching/1/0"),
        5_000,
        None,
    );
    let detail = page
        .dom
        .split("id=\"cell-detail\"")
        .nth(1)
        .and_then(|s| s.split("</div>").next())
        .expect("the cell-detail box");
    assert!(
        !detail.starts_with(" class=\"cell-detail\" hidden"),
        "the clicked cell's records stayed hidden: {detail}"
    );
    assert!(detail.contains("<b>latching</b>, grid small: "), "{detail}");
    assert!(
        detail.contains("<td>2.5</td><td>6</td>"),
        "no Hs 2.5 m, Te 6 s row in the clicked cell's table: {detail}"
    );
    assert!(detail.contains("<td>ok</td>"), "{detail}");
    screenshot(
        &browser,
        &server.url("/studies/small"),
        5_000,
        "serve-study.png",
    );
}

#[test]
fn a_sweep_started_from_the_page_reports_progress_and_can_be_cancelled() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // A copy of the study under another name: the sweep runs and streams its progress.
    let file = f.dir.join("again.toml");
    std::fs::write(&file, sweep_study("again", &f.results)).expect("write");
    let body = format!("{{\"study\":{:?}}}", file.display().to_string());
    let (code, resp) = server.http("POST", "/api/sweep", Some(&body));
    assert_eq!(code, 200, "{resp}");
    let (code, events) = server.http("GET", "/api/sweep/events", None);
    assert_eq!(code, 200);
    assert!(events.contains("event: progress"), "{events}");
    assert!(events.contains("\"state\":\"running\""), "{events}");
    assert!(events.contains("\"state\":\"finished\""), "{events}");
    assert!(f.results.join("again/cells.parquet").is_file());
    // Cancelled at once: nothing written, the journal kept for --resume.
    let file = f.dir.join("cancelled.toml");
    std::fs::write(&file, sweep_study("cancelled", &f.results)).expect("write");
    let body = format!("{{\"study\":{:?}}}", file.display().to_string());
    assert_eq!(server.http("POST", "/api/sweep", Some(&body)).0, 200);
    let (code, resp) = server.http("POST", "/api/sweep/cancel", None);
    assert_eq!(code, 200);
    assert!(resp.contains("\"state\":\"cancelled\""), "{resp}");
    assert!(!f.results.join("cancelled/cells.parquet").exists());
    // A study file with an error is refused before anything runs, naming the field.
    let bad = f.dir.join("bad.toml");
    std::fs::write(
        &bad,
        sweep_study("bad", &f.results).replace("mass_kg = 25000.0", "mass_kg = -1.0"),
    )
    .expect("write");
    let body = format!("{{\"study\":{:?}}}", bad.display().to_string());
    let (code, resp) = server.http("POST", "/api/sweep", Some(&body));
    assert_eq!(code, 422, "{resp}");
    assert!(resp.contains("mass_kg"), "{resp}");
}

#[test]
fn the_report_renders_with_no_network_request() {
    let Some(browser) = chromium() else { return };
    let f = fixture();
    let dir = f.results.join("small");
    let out = Command::new(BIN)
        .arg("report")
        .arg(&dir)
        .output()
        .expect("run report");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html_path = dir.join("report.html");
    let html = std::fs::read_to_string(&html_path).expect("report.html");
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http") && !html.contains("<script")
    );
    let url = format!("file://{}", html_path.display());
    let page = load(&browser, &url, 2_000, None);
    assert!(
        page.requests.is_empty(),
        "the report requested {:?}",
        page.requests
    );
    assert!(page.dom.contains("Browser-test study"), "description");
    assert_eq!(
        page.dom.matches("<svg").count(),
        // 2 strategies × (power, capture width, AEP contribution) + ratio + occurrence + tuned threshold
        9
    );
    for key in ["study file SHA-256", "git commit", "Te/Tp", "rtol", "atol"] {
        assert!(page.dom.contains(key), "provenance `{key}`");
    }
    let _ = f.sweep_file.as_path();
    screenshot(&browser, &url, 2_000, "report.png");
}
