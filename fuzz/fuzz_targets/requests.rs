//! Drives what `plan serve` reads of a request: the JSON bodies of `/api/plan` and
//! `/api/grid` with their checks, and the Host/Origin admission (the input split at the first
//! two newlines into Host, Origin and body).
#![no_main]

use axum::http::{header, HeaderMap, HeaderValue, Method};
use encroute_serve::guard::{admit, Allowed};
use encroute_serve::request::{json_body, GridRequest, PlanRequest};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut parts = data.splitn(3, |&b| b == b'\n');
    let (host, origin, body) = (parts.next(), parts.next(), parts.next().unwrap_or(data));
    let mut headers = HeaderMap::new();
    for (name, value) in [(header::HOST, host), (header::ORIGIN, origin)] {
        if let Some(v) = value.and_then(|v| HeaderValue::from_bytes(v).ok()) {
            headers.insert(name, v);
        }
    }
    let _ = admit(&Allowed::default(), &Method::POST, &headers);
    if let Ok(plan) = json_body::<PlanRequest>(body) {
        let _ = plan.checked();
    }
    if let Ok(grid) = json_body::<GridRequest>(body) {
        let _ = grid.checked();
    }
});
