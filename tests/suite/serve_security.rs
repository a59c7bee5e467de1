//! `wecstudy serve` as a server others can reach (issue 26): it answers only requests for
//! its own host, changes nothing for another origin, reads no file but the study files it
//! serves (and echoes none that is not a study), bounds every run the page can ask for, and
//! stops a run whose client has gone. Plain HTTP against the real server on 127.0.0.1; every
//! wait is bounded.

use crate::browser::{BIN, Server, fixture, sweep_study};

use std::io::Write;
use std::net::TcpStream;
use std::process::Command;
use std::time::{Duration, Instant};

fn json_headers(port: u16) -> String {
    format!("Host: 127.0.0.1:{port}\r\nContent-Type: application/json\r\n")
}

#[test]
fn a_request_for_another_host_is_refused() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let port = server.port;
    for host in [
        "evil.example".to_string(),
        format!("evil.example:{port}"),
        format!("127.0.0.1.evil.example:{port}"),
        format!("localhost.evil.example:{port}"),
    ] {
        for (method, path) in [
            ("GET", "/"),
            ("GET", "/api/defaults"),
            ("GET", "/files/small/summary.md"),
            ("GET", "/api/sweep/events"),
        ] {
            let (code, body) = server.raw(
                method,
                path,
                &format!("Host: {host}\r\n"),
                None,
                Duration::from_secs(10),
            );
            assert_eq!(code, 403, "{method} {path} with Host {host}: {code} {body}");
            assert!(!body.contains("Browser-test study") && !body.contains("device."));
        }
    }
    // The names of this machine's loopback still work.
    for host in [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
    ] {
        let (code, _) = server.raw(
            "GET",
            "/api/defaults",
            &format!("Host: {host}\r\n"),
            None,
            Duration::from_secs(10),
        );
        assert_eq!(code, 200, "Host {host}");
    }
}

#[test]
fn a_cross_origin_post_changes_nothing() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let port = server.port;
    let file = f.dir.join("origin.toml");
    // Enough cells that the sweep is still running when the forged cancels arrive.
    let text = sweep_study("origin", &f.results)
        .replace("seeds = [1]", "seeds = [1, 2, 3, 4, 5, 6]")
        .replace("max_evaluations = 4", "max_evaluations = 8");
    std::fs::write(&file, text).expect("write");
    let body = format!("{{\"study\":{:?}}}", file.display().to_string());
    let (code, resp) = server.http("POST", "/api/sweep", Some(&body));
    assert_eq!(code, 200, "{resp}");
    // A form on another site posting to the cancel route; a fetch from another origin;
    // a rebinding page (its Host is its own name).
    let forged = [
        format!(
            "Host: 127.0.0.1:{port}\r\nOrigin: http://evil.example\r\nContent-Type: application/x-www-form-urlencoded\r\n"
        ),
        format!(
            "Host: 127.0.0.1:{port}\r\nOrigin: http://evil.example\r\nContent-Type: application/json\r\n"
        ),
        format!("Host: 127.0.0.1:{port}\r\nOrigin: null\r\nContent-Type: application/json\r\n"),
        format!("Host: 127.0.0.1:{port}\r\nContent-Type: text/plain\r\n"),
        format!(
            "Host: 127.0.0.1:{port}\r\nSec-Fetch-Site: cross-site\r\nContent-Type: application/json\r\n"
        ),
        format!(
            "Host: evil.example:{port}\r\nOrigin: http://evil.example:{port}\r\nContent-Type: application/json\r\n"
        ),
    ];
    for h in &forged {
        let (code, body) = server.raw(
            "POST",
            "/api/sweep/cancel",
            h,
            Some(""),
            Duration::from_secs(10),
        );
        assert_eq!(code, 403, "{h}: {code} {body}");
        let (code, _) = server.raw(
            "POST",
            "/api/run",
            h,
            Some(r#"{"fields":{"sea.kind":"regular","sea.height":"1","sea.period":"8"}}"#),
            Duration::from_secs(30),
        );
        assert_eq!(code, 403, "{h}");
    }
    // The sweep went on: it finishes (or is still running), it was never cancelled.
    let (_, events) = server.http("GET", "/api/sweep/events", None);
    assert!(!events.contains("\"state\":\"cancelled\""), "{events}");
    assert!(events.contains("\"state\":\"finished\""), "{events}");
    // The page's own origin may cancel.
    let own = format!("{}Origin: http://127.0.0.1:{port}\r\n", json_headers(port));
    let (code, _) = server.raw(
        "POST",
        "/api/sweep/cancel",
        &own,
        Some(""),
        Duration::from_secs(10),
    );
    assert_eq!(code, 200);
}

#[test]
fn only_the_served_study_files_are_swept_and_no_other_file_is_echoed() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let outside = crate::common::temp_dir("outside-studies");
    let foreign = outside.join("foreign.toml");
    std::fs::write(&foreign, sweep_study("foreign", &f.results)).expect("write");
    // A TOML file beside the studies that is not one: its contents must not come back.
    let not_study = f.dir.join("secrets.toml");
    std::fs::write(&not_study, "token = \"s3cr3t-value\"\n[x]\ny = 1\n").expect("write");
    let broken = f.dir.join("broken.toml");
    std::fs::write(&broken, "password hunter2-is-here\n").expect("write");
    for (study, why) in [
        ("/etc/passwd", "not a study file of the studies folder"),
        ("/dev/zero", "not a study file of the studies folder"),
        (
            "../../../../etc/passwd",
            "not a study file of the studies folder",
        ),
        (
            foreign.to_str().expect("utf-8"),
            "not a study file of the studies folder",
        ),
        ("secrets.toml", "no [study] table"),
        (not_study.to_str().expect("utf-8"), "no [study] table"),
        ("broken.toml", "not TOML"),
    ] {
        let t0 = Instant::now();
        let (code, body) = server.raw(
            "POST",
            "/api/sweep",
            &json_headers(server.port),
            Some(&format!("{{\"study\":{study:?}}}")),
            Duration::from_secs(20),
        );
        assert_eq!(code, 422, "{study}: {code} {body}");
        assert!(body.contains(why), "{study}: {body}");
        for secret in ["root:", "s3cr3t", "hunter2", "token"] {
            assert!(!body.contains(secret), "{study} echoed `{secret}`: {body}");
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "{study}: {:?}",
            t0.elapsed()
        );
    }
    // A link in the folder, named .toml, to a character device: refused at once, never read.
    let zero = f.dir.join("zero.toml");
    let _ = std::fs::remove_file(&zero);
    std::os::unix::fs::symlink("/dev/zero", &zero).expect("symlink");
    let (code, body) = server.raw(
        "POST",
        "/api/sweep",
        &json_headers(server.port),
        Some(r#"{"study":"zero.toml"}"#),
        Duration::from_secs(20),
    );
    assert_eq!(code, 422, "{body}");
    // After all that the sweep route still answers: nothing holds its lock.
    let file = f.dir.join("served.toml");
    std::fs::write(&file, sweep_study("served", &f.results)).expect("write");
    let (code, body) = server.raw(
        "POST",
        "/api/sweep",
        &json_headers(server.port),
        Some(r#"{"study":"served.toml"}"#),
        Duration::from_secs(30),
    );
    assert_eq!(code, 200, "{body}");
    let (_, events) = server.http("GET", "/api/sweep/events", None);
    assert!(events.contains("\"state\":\"finished\""), "{events}");
}

#[test]
fn a_run_beyond_the_pages_limits_is_refused_at_its_field() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    let sea = r#""sea.kind":"regular","sea.height":"1","sea.period":"8""#;
    for (field, value) in [
        ("simulation.output_dt_s", "1e-5"),
        ("simulation.output_dt_s", "0"),
        ("simulation.duration_s", "9e6"),
        ("simulation.duration_s", "25000"),
    ] {
        let body = format!(r#"{{"fields":{{{sea},"{field}":"{value}"}}}}"#);
        let t0 = Instant::now();
        let (code, resp) = server.raw(
            "POST",
            "/api/run",
            &json_headers(server.port),
            Some(&body),
            Duration::from_secs(20),
        );
        assert_eq!(code, 422, "{field} = {value}: {code} {resp}");
        assert!(resp.contains(&format!("\"field\":\"{field}\"")), "{resp}");
        assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
    }
    // The server is still there and runs a case.
    let (code, resp) = server.http(
        "POST",
        "/api/run",
        Some(&format!(r#"{{"fields":{{{sea}}}}}"#)),
    );
    assert_eq!(code, 200, "{resp}");
}

/// The server's resident memory, kB.
fn rss_kb(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(0)
}

#[test]
fn kept_runs_do_not_hold_their_series_in_the_servers_memory() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // Each run: 20 000 s every 0.1 s, the most samples the page allows (2e5 per series).
    let body = r#"{"fields":{"sea.kind":"regular","sea.height":"1","sea.period":"8","control.kind":"none","simulation.duration_s":"20000","simulation.output_dt_s":"0.1"}}"#;
    let mut last = String::new();
    for _ in 0..17 {
        let (code, resp) = server.http("POST", "/api/run", Some(body));
        assert_eq!(code, 200, "{}", &resp[..resp.len().min(300)]);
        // What the page is sent is bounded: at most 4000 samples a series.
        let t = resp
            .split("\"t\":[")
            .nth(1)
            .and_then(|s| s.split(']').next())
            .expect("t");
        assert!(
            t.split(',').count() <= 4000,
            "{} samples of t sent",
            t.split(',').count()
        );
        assert!(
            resp.contains("\"samples\":200001") || resp.contains("\"samples\":200000"),
            "{}",
            &resp[..300.min(resp.len())]
        );
        last = resp;
    }
    let rss = rss_kb(server.child.id());
    eprintln!(
        "server resident memory after 17 runs of 2e5 samples: {} MB",
        rss / 1024
    );
    // 16 kept runs of 2e5 samples × ~20 series × 8 bytes would be ~500 MB.
    assert!(rss < 150 * 1024, "the server holds {} MB", rss / 1024);
    // The last run's full series is still there to download.
    let id = last
        .split("\"id\":")
        .nth(1)
        .and_then(|s| s.split([',', '}']).next())
        .expect("id");
    let (code, csv) = server.http("GET", &format!("/api/runs/{id}/series.csv"), None);
    assert_eq!(code, 200);
    assert!(
        csv.lines().count() > 200_000,
        "{} rows",
        csv.lines().count()
    );
}

/// Worker processes (`serve --worker`) of the server `pid`.
pub(crate) fn workers(pid: u32) -> usize {
    std::fs::read_dir("/proc")
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| {
            let p = e.path();
            let stat = std::fs::read_to_string(p.join("stat")).unwrap_or_default();
            let ppid = stat
                .rsplit(')')
                .next()
                .and_then(|r| r.split_whitespace().nth(1));
            let cmd = std::fs::read_to_string(p.join("cmdline")).unwrap_or_default();
            ppid == Some(&pid.to_string()) && cmd.contains("--worker")
        })
        .count()
}

#[test]
fn a_run_whose_client_leaves_is_stopped_and_frees_the_server() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // Two runs of ~10 s each (the thesis PTO, tight tolerances): as many as run at once.
    let long = r#"{"fields":{"device.pto.kind":"thesis","sea.kind":"irregular","sea.hs":"2","sea.te":"8","sea.spectrum.shape":"jonswap","control.kind":"latch_threshold","simulation.duration_s":"20000","simulation.output_dt_s":"0.5","simulation.rtol":"1e-12","simulation.atol":"1e-14","simulation.max_steps":"100000000"}}"#;
    let mut clients = Vec::new();
    for _ in 0..2 {
        let mut s = TcpStream::connect(("127.0.0.1", server.port)).expect("connect");
        write!(
            s,
            "POST /api/run HTTP/1.1\r\n{}Content-Length: {}\r\n\r\n{long}",
            json_headers(server.port),
            long.len()
        )
        .expect("send");
        clients.push(s);
    }
    let t0 = Instant::now();
    while workers(server.child.id()) < 2 && t0.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(workers(server.child.id()), 2, "the two runs did not start");
    std::thread::sleep(Duration::from_millis(500));
    drop(clients); // the page's Cancel, or a closed tab
    let t0 = Instant::now();
    while workers(server.child.id()) > 0 && t0.elapsed() < Duration::from_secs(5) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(
        workers(server.child.id()),
        0,
        "runs went on after their client left"
    );
    // The server is free for the next run: had the two left runs kept their places, it would
    // wait for runs of 20 000 s at rtol 1e-12 (hours), far past the request's 30 s limit. (Not a
    // tighter time: the next run's own build and integration take seconds under load.)
    let (code, resp) = server.raw(
        "POST",
        "/api/run",
        &json_headers(server.port),
        Some(r#"{"fields":{"sea.kind":"regular","sea.height":"1","sea.period":"8"}}"#),
        Duration::from_secs(30),
    );
    assert_eq!(code, 200, "{resp}");
}

#[test]
fn a_sweep_with_flagged_cells_is_reported_finished_not_failed() {
    let f = fixture();
    let server = Server::start(&f.results, &f.run_study);
    // rtol 0.5: every cell's energy balance is flagged; the sweep exits 4 with results written.
    let file = f.dir.join("flagged.toml");
    let text = sweep_study("flagged", &f.results).replace(
        "transient_s = 60.0",
        "transient_s = 60.0\nrtol = 0.5\natol = 0.1",
    );
    std::fs::write(&file, &text).expect("write");
    let cli = Command::new(BIN)
        .args(["sweep", "--quiet"])
        .arg(&file)
        .output()
        .expect("sweep");
    assert_eq!(
        cli.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&cli.stderr)
    );
    let body = format!("{{\"study\":{:?}}}", file.display().to_string());
    let (code, resp) = server.http("POST", "/api/sweep", Some(&body));
    assert_eq!(code, 200, "{resp}");
    let (_, events) = server.http("GET", "/api/sweep/events", None);
    assert!(!events.contains("\"state\":\"failed\""), "{events}");
    assert!(events.contains("\"state\":\"finished\""), "{events}");
    assert!(events.contains("\"exit\":4"), "{events}");
    assert!(f.results.join("flagged/cells.parquet").is_file());
}
