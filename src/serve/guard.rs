//! Who may talk to the server: the Host and Origin checks that keep other web pages out.
//!
//! A page on `evil.example` whose name is made to resolve to 127.0.0.1 (DNS rebinding)
//! reaches a loopback server with `Host: evil.example`; a cross-site form posts with an
//! `Origin` of another site. So every request must name an allowed host — a loopback name
//! (`localhost`, `127.x.x.x`, `[::1]`) or the host the server was told to listen on (with
//! `--host 0.0.0.0`, any IP address literal: rebinding needs a name) — and every request that
//! changes state (anything but GET and HEAD) must come from the server's own origin, carry
//! `Content-Type: application/json` (which a cross-site form cannot send) and no
//! `Sec-Fetch-Site` other than `same-origin` or `none`.
//!
//! ```
//! use wecstudy::serve::guard::Hosts;
//! let h = Hosts::new("127.0.0.1", 8080);
//! assert!(h.host_ok("localhost:8080") && h.host_ok("127.0.0.1:8080") && h.host_ok("[::1]:8080"));
//! assert!(!h.host_ok("evil.example:8080") && !h.host_ok("127.0.0.1.evil.example"));
//! assert!(h.origin_ok("http://localhost:8080") && !h.origin_ok("http://evil.example:8080"));
//! assert!(!h.origin_ok("null") && !h.origin_ok("http://localhost:9999"));
//! ```

use std::net::IpAddr;

/// The host names and port the server answers to.
#[derive(Debug, Clone)]
pub struct Hosts {
    configured: String,
    any_ip: bool,
    port: u16,
}

/// `name[:port]` or `[v6][:port]` → (lower-case name without brackets, port).
fn split_host(h: &str) -> (String, Option<&str>) {
    let h = h.trim();
    if let Some(rest) = h.strip_prefix('[') {
        let (name, after) = rest.split_once(']').unwrap_or((rest, ""));
        return (name.to_ascii_lowercase(), after.strip_prefix(':'));
    }
    match h.rsplit_once(':') {
        Some((n, p)) if !n.contains(':') => (n.to_ascii_lowercase(), Some(p)),
        _ => (h.to_ascii_lowercase(), None),
    }
}

impl Hosts {
    /// For a server told to listen on `host` and bound to `port`.
    pub fn new(host: &str, port: u16) -> Hosts {
        let (configured, _) = split_host(host);
        let any_ip = configured
            .parse::<IpAddr>()
            .is_ok_and(|ip| ip.is_unspecified());
        Hosts {
            configured,
            any_ip,
            port,
        }
    }

    fn name_ok(&self, name: &str) -> bool {
        if name == "localhost" || name == self.configured {
            return true;
        }
        match name.parse::<IpAddr>() {
            Ok(ip) => ip.is_loopback() || self.any_ip,
            Err(_) => false,
        }
    }

    /// Whether a `Host` header names this server.
    pub fn host_ok(&self, host: &str) -> bool {
        let (name, port) = split_host(host);
        let port_ok = match port {
            None => self.port == 80,
            Some(p) => p.parse::<u16>() == Ok(self.port),
        };
        port_ok && self.name_ok(&name)
    }

    /// Whether an `Origin` header is this server's own (`http://<allowed host>:<port>`).
    pub fn origin_ok(&self, origin: &str) -> bool {
        origin
            .strip_prefix("http://")
            .is_some_and(|h| !h.contains('/') && self.host_ok(h))
    }
}

/// Why a request is refused (`None`: it may go on): its method and headers.
pub fn refuse(
    hosts: &Hosts,
    method: &axum::http::Method,
    headers: &axum::http::HeaderMap,
) -> Option<String> {
    use axum::http::{Method, header};
    let text = |name: header::HeaderName| headers.get(name).and_then(|v| v.to_str().ok());
    let host = text(header::HOST).unwrap_or("");
    if !hosts.host_ok(host) {
        return Some(format!(
            "Host `{host}` is not this server's (open it as http://127.0.0.1:{}/)",
            hosts.port
        ));
    }
    if method == Method::GET || method == Method::HEAD {
        return None;
    }
    if let Some(o) = text(header::ORIGIN)
        && !hosts.origin_ok(o)
    {
        return Some(format!("a request from `{o}` may not change anything here"));
    }
    if let Some(site) = headers.get("sec-fetch-site").and_then(|v| v.to_str().ok())
        && site != "same-origin"
        && site != "none"
    {
        return Some(format!("a {site} request may not change anything here"));
    }
    let json = text(header::CONTENT_TYPE).is_some_and(|c| {
        c.trim()
            .to_ascii_lowercase()
            .starts_with("application/json")
    });
    if !json {
        return Some("a request that changes anything must be application/json".into());
    }
    None
}
