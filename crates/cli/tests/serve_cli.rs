//! `plan serve` from the command line: it prints its address and serves; it refuses charts it
//! cannot read and an address it cannot bind, in one sentence with the documented exit code.
//! (The API and the page are tested against `plan route` in tests/python/test_serve_*.py.)

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::process::{Command, Stdio};

use common::*;

const BAY: &str = "tests/data/noaa/US4MD81M/US4MD81M.000";

#[test]
fn a_chart_that_cannot_be_read_is_refused_before_serving() {
    let msg = fails(&["serve", "no/such/cell.000", "--port", "0"], 3);
    assert!(msg.contains("no/such/cell.000"), "{msg}");
}

#[test]
fn a_port_in_use_is_refused_with_what_to_do() {
    let busy = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = busy.local_addr().unwrap().port().to_string();
    let msg = fails(&["serve", &repo(BAY).to_string_lossy(), "--port", &port], 2);
    assert!(msg.contains("cannot listen on 127.0.0.1:"), "{msg}");
    assert!(msg.contains("choose another --port or --host"), "{msg}");
}

#[test]
fn the_server_prints_its_address_and_answers() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(["serve", &repo(BAY).to_string_lossy(), "--port", "0", "-q"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line
        .trim()
        .strip_prefix("http://")
        .and_then(|a| a.strip_suffix('/'))
        .unwrap_or_else(|| panic!("an address, not {line:?}"))
        .to_string();
    let ask = |request: &str| {
        let mut s = TcpStream::connect(&addr).unwrap();
        s.write_all(request.as_bytes()).unwrap();
        let mut answer = String::new();
        s.read_to_string(&mut answer).unwrap();
        answer
    };
    let get = |path: &str, host: &str| {
        ask(&format!(
            "GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
        ))
    };
    let info = get("/api/info", &addr);
    assert!(info.starts_with("HTTP/1.1 200"), "{info}");
    assert!(info.contains("\"name\":\"US4MD81M\""), "{info}");
    let page = get("/", "localhost");
    assert!(page.contains("/assets/leaflet/leaflet.js"), "{page}");
    let missing = get("/assets/none.js", &addr);
    assert!(missing.starts_with("HTTP/1.1 404"), "{missing}");
    // A name other than localhost or an address: a page rebinding its name to this machine.
    let foreign = get("/api/info", "x");
    assert!(foreign.starts_with("HTTP/1.1 403"), "{foreign}");
    child.kill().unwrap();
    child.wait().unwrap();
}
