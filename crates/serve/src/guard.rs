//! Who may ask the server: the `Host` and `Origin` of each request.
//!
//! A server on the user's machine is open to the pages the user's browser shows. Two attacks
//! follow, and both are refused with 403 and a sentence:
//! - **DNS rebinding**: a page of `evil.example` makes its name point at 127.0.0.1 and then
//!   reads the server's answers as its own. Its requests carry `Host: evil.example`, so only
//!   requests for `localhost` (and `*.localhost`), an IP address, or a name given with
//!   `--allow-host` are answered.
//! - **Cross-origin requests**: a page of another origin POSTs plans (work, and grids held in
//!   memory) without reading the answer. A request that changes anything (every method but
//!   GET, HEAD and OPTIONS) whose `Origin` is not the server's own (`http://` + its `Host`) nor
//!   one given with `--allow-origin` is refused. Requests without an `Origin` (scripts, `curl`)
//!   are answered: a browser always sends one on such a request.

use std::net::IpAddr;
use std::sync::Arc;

use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::error::ApiError;
use crate::state::Served;

/// The host names and origins the server answers besides its own.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Allowed {
    /// Host names (without port) answered besides `localhost` and IP addresses.
    pub hosts: Vec<String>,
    /// Origins (`https://charts.example.org:8443`) whose pages may change things.
    pub origins: Vec<String>,
}

/// Answers a request only when [`admit`] lets it in.
pub(crate) async fn check(State(s): State<Arc<Served>>, req: Request, next: Next) -> Response {
    match admit(&s.allowed, req.method(), req.headers()) {
        Ok(()) => next.run(req).await,
        Err(e) => e.into_response(),
    }
}

/// Whether a request with `method` and `headers` may be answered.
///
/// # Errors
/// A 403 [`ApiError`] naming the host or origin refused and the option that would allow it.
pub fn admit(allowed: &Allowed, method: &Method, headers: &HeaderMap) -> Result<(), ApiError> {
    let Some(host) = headers.get(header::HOST) else {
        return Ok(()); // HTTP/1.0: no name to rebind
    };
    let host = host
        .to_str()
        .map_err(|_| forbidden("the Host header is not text".into()))?;
    let name = host_name(host);
    let known = allowed.hosts.iter().any(|h| h.eq_ignore_ascii_case(name));
    if !(is_local(name) || known) {
        return Err(forbidden(format!(
            "this server answers requests for localhost or its IP address, not for '{name}' (start it with --allow-host {name} to answer those)"
        )));
    }
    if matches!(*method, Method::GET | Method::HEAD | Method::OPTIONS) {
        return Ok(());
    }
    let Some(origin) = headers.get(header::ORIGIN) else {
        return Ok(());
    };
    let origin = origin.to_str().unwrap_or("");
    let own = ["http://", "https://"].iter().any(|scheme| {
        origin
            .strip_prefix(scheme)
            .is_some_and(|a| a.eq_ignore_ascii_case(host))
    });
    if own || allowed.origins.iter().any(|o| o == origin) {
        return Ok(());
    }
    Err(forbidden(format!(
        "a page of another origin ({origin}) may not ask this server to {method} (start it with --allow-origin {origin} to let it)",
        origin = if origin.is_empty() { "null" } else { origin },
        method = method.as_str()
    )))
}

/// A refusal of who asks.
fn forbidden(message: String) -> ApiError {
    let mut e = ApiError::not_found(message);
    e.status = StatusCode::FORBIDDEN;
    e
}

/// The host name of a `Host` header: without its port, an IPv6 address without brackets.
fn host_name(host: &str) -> &str {
    if let Some(rest) = host.strip_prefix('[') {
        return rest.split(']').next().unwrap_or(rest);
    }
    match host.rsplit_once(':') {
        Some((name, port)) if port.bytes().all(|b| b.is_ascii_digit()) => name,
        _ => host,
    }
}

/// `localhost`, a name under it, or an IP address: names no other site can be given.
fn is_local(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    let lower = lower.trim_end_matches('.');
    lower == "localhost" || lower.ends_with(".localhost") || lower.parse::<IpAddr>().is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ask(method: Method, host: Option<&str>, origin: Option<&str>) -> Result<(), String> {
        let mut h = HeaderMap::new();
        if let Some(v) = host {
            h.insert(header::HOST, v.parse().unwrap());
        }
        if let Some(v) = origin {
            h.insert(header::ORIGIN, v.parse().unwrap());
        }
        let allowed = Allowed {
            hosts: vec!["charts.lan".into()],
            origins: vec!["https://ops.example".into()],
        };
        admit(&allowed, &method, &h).map_err(|e| e.message)
    }

    #[test]
    fn hosts_are_local_names_addresses_or_allowed() {
        for host in [
            "127.0.0.1:8080",
            "localhost:8080",
            "LOCALHOST",
            "app.localhost:1",
            "[::1]:8080",
            "10.0.0.7",
            "charts.lan:8080",
        ] {
            assert_eq!(ask(Method::GET, Some(host), None), Ok(()), "{host}");
        }
        assert_eq!(ask(Method::GET, None, None), Ok(()));
        assert_eq!(
            ask(Method::GET, Some("evil.example:8080"), None),
            Err("this server answers requests for localhost or its IP address, not for 'evil.example' (start it with --allow-host evil.example to answer those)".into())
        );
        assert!(ask(Method::GET, Some("localhost.evil.example"), None).is_err());
    }

    #[test]
    fn a_foreign_origin_may_read_nothing_new_and_change_nothing() {
        let host = Some("127.0.0.1:8080");
        assert_eq!(
            ask(Method::POST, host, Some("http://127.0.0.1:8080")),
            Ok(())
        );
        assert_eq!(ask(Method::POST, host, None), Ok(()));
        assert_eq!(ask(Method::POST, host, Some("https://ops.example")), Ok(()));
        assert_eq!(ask(Method::GET, host, Some("http://evil.example")), Ok(()));
        assert_eq!(
            ask(Method::POST, host, Some("http://evil.example")),
            Err("a page of another origin (http://evil.example) may not ask this server to POST (start it with --allow-origin http://evil.example to let it)".into())
        );
        assert!(ask(Method::POST, host, Some("null")).is_err());
        assert!(ask(Method::POST, host, Some("http://127.0.0.1:9999")).is_err());
    }
}
