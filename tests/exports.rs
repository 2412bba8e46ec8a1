//! End-to-end tests of the route exports: a synthetic grid with an island, and the demo route
//! on the bundled chart (US4MD81M with its updates). Every file is read back with a parser we
//! did not write (serde_json, quick-xml's reader, the mcap crate's reader, the png decoder);
//! `tests/python/test_exports.py` repeats the checks with shapely, gpxpy, xml.etree and the
//! official mcap Python reader.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, UNIX_EPOCH};

use encroute::export::{geojson, gpx, mcap, png, rtz, RouteMeta};
use encroute::grid::{build, dangers, Frame, GridSpec, NavGrid, VesselProfile};
use encroute::planner::{plan, PlanOptions, Route};
use encroute::s57::{open, Chart, LonLat};
use quick_xml::events::Event;
use quick_xml::Reader;
use quick_xml::XmlVersion;
use serde_json::Value;

/// 60 × 40 cells of 0.001° with a 10 × 16-cell island in the middle.
fn island_grid() -> NavGrid {
    let frame = Frame::Degrees {
        west: -76.40,
        north: 38.90,
        dlon: 0.001,
        dlat: 0.001,
    };
    let (w, h) = (60usize, 40usize);
    let mut mask = vec![false; w * h];
    for r in 12..28 {
        for c in 25..35 {
            mask[r * w + c] = true;
        }
    }
    NavGrid::from_mask(frame, w as u32, h as u32, &mask).unwrap()
}

fn meta() -> RouteMeta {
    RouteMeta::new("Round the island <test> & back")
        .with_created(UNIX_EPOCH + Duration::from_secs(1_700_000_000))
}

/// Every attribute of every element, in document order: (element local name, attributes).
fn xml_elements(bytes: &[u8]) -> Vec<(String, BTreeMap<String, String>)> {
    let mut reader = Reader::from_reader(bytes);
    let mut out = Vec::new();
    let mut buf = Vec::new();
    loop {
        match reader.read_event_into(&mut buf).unwrap() {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.local_name().as_ref().to_string();
                let attrs = e
                    .attributes()
                    .map(|a| {
                        let a = a.unwrap();
                        (
                            a.key.as_ref().to_string(),
                            a.normalized_value(XmlVersion::Implicit1_0)
                                .unwrap()
                                .into_owned(),
                        )
                    })
                    .collect();
                out.push((name, attrs));
            }
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    out
}

/// The text of every `<name>` element.
fn xml_names(bytes: &[u8]) -> Vec<String> {
    let mut reader = Reader::from_reader(bytes);
    let (mut out, mut buf, mut in_name) = (Vec::new(), Vec::new(), false);
    loop {
        match reader.read_event_into(&mut buf).unwrap() {
            Event::Start(e) => {
                in_name = e.local_name().as_ref() == "name";
                if in_name {
                    out.push(String::new());
                }
            }
            Event::Text(t) if in_name => {
                if let Some(last) = out.last_mut() {
                    last.push_str(&t.xml10_content());
                }
            }
            // Entity references come as events of their own.
            Event::GeneralRef(r) if in_name => {
                let c = match r.xml10_content().as_ref() {
                    "lt" => "<",
                    "gt" => ">",
                    "amp" => "&",
                    "quot" => "\"",
                    "apos" => "'",
                    other => panic!("unexpected entity {other}"),
                };
                if let Some(last) = out.last_mut() {
                    last.push_str(c);
                }
            }
            Event::End(_) => in_name = false,
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    out
}

fn f(attrs: &BTreeMap<String, String>, key: &str) -> f64 {
    attrs[key].parse().unwrap()
}

struct Written {
    dir: tempfile::TempDir,
}

impl Written {
    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
    fn read(&self, name: &str) -> Vec<u8> {
        std::fs::read(self.path(name)).unwrap()
    }
}

/// Writes the route in all five formats with the atomic file helpers.
fn write_all(chart: &Chart, grid: &NavGrid, route: &Route, vessel: &VesselProfile) -> Written {
    let dir = tempfile::tempdir().unwrap();
    let meta = meta();
    let p = |n: &str| dir.path().join(n);
    geojson::write_route_file(&p("route.geojson"), route, &meta).unwrap();
    gpx::write_gpx_file(&p("route.gpx"), route, &meta).unwrap();
    rtz::write_rtz_file(
        &p("Bay_Route.rtz"),
        route,
        &rtz::RtzOptions::new(vessel.clearance),
    )
    .unwrap();
    let found = dangers(chart, vessel);
    let scene = mcap::McapScene {
        grid,
        route,
        chart,
        dangers: &found,
        meta: &meta,
    };
    mcap::write_mcap_file(&p("route.mcap"), &scene).unwrap();
    let picture = png::PngScene {
        chart,
        grid,
        route,
        meta: &meta,
        vessel,
    };
    png::write_png_file(
        &p("route.png"),
        &picture,
        &png::PngOptions { map_side: 600 },
    )
    .unwrap();
    Written { dir }
}

/// The checks every written route must pass.
fn check_all(w: &Written, grid: &NavGrid, route: &Route, xtd_m: f64) {
    let wps = &route.waypoints;
    assert!(wps.len() >= 2);

    // GeoJSON: the LineString's coordinates are the waypoints, bit for bit.
    let v: Value = serde_json::from_slice(&w.read("route.geojson")).unwrap();
    assert_eq!(v["type"], "FeatureCollection");
    let features = v["features"].as_array().unwrap();
    assert_eq!(features.len(), wps.len() + 1);
    assert_eq!(features[0]["geometry"]["type"], "LineString");
    let coords = features[0]["geometry"]["coordinates"].as_array().unwrap();
    for (c, p) in coords.iter().zip(wps) {
        assert_eq!(c[0].as_f64().unwrap(), p.lon);
        assert_eq!(c[1].as_f64().unwrap(), p.lat);
    }
    let props = &features[0]["properties"];
    assert_eq!(props["route_nodes"], wps.len());
    assert_eq!(props["distance_nm"], route.metrics.distance_nm);
    for k in [
        "nodes_traversed",
        "potential_hazards",
        "turns",
        "total_turn_deg",
        "min_clearance_m",
        "cost",
        "time_ms",
        "algorithm",
        "weights",
        "smoothed",
    ] {
        assert!(props.get(k).is_some(), "property {k} missing");
    }

    // GPX: one rtept per waypoint with the same position, names of at most 10 characters.
    let gpx_bytes = w.read("route.gpx");
    let el = xml_elements(&gpx_bytes);
    assert_eq!(el[0].0, "gpx");
    assert_eq!(el[0].1["xmlns"], "http://www.topografix.com/GPX/1/1");
    assert_eq!(el[0].1["version"], "1.1");
    let rtepts: Vec<_> = el.iter().filter(|(n, _)| n == "rtept").collect();
    assert_eq!(rtepts.len(), wps.len());
    for ((_, a), p) in rtepts.iter().zip(wps) {
        assert_eq!(f(a, "lat"), p.lat);
        assert_eq!(f(a, "lon"), p.lon);
    }
    let names = xml_names(&gpx_bytes);
    assert_eq!(names[0], "Round the island <test> & back");
    assert!(names[2..].iter().all(|n| n.len() <= 10), "{names:?}");
    assert_eq!(names.last().unwrap(), &format!("WP{:03}", wps.len()));

    // RTZ: namespace and version, routeName from the file, element order, legs, XTD.
    let el = xml_elements(&w.read("Bay_Route.rtz"));
    assert_eq!(el[0].0, "route");
    assert_eq!(el[0].1["xmlns"], "http://www.cirm.org/RTZ/1/0");
    assert_eq!(el[0].1["version"], "1.0");
    assert_eq!(el[1].0, "routeInfo");
    assert_eq!(el[1].1["routeName"], "Bay_Route");
    assert_eq!(el[2].0, "waypoints");
    assert_eq!(el[3].0, "defaultWaypoint");
    let order: Vec<&str> = el[5..].iter().map(|(n, _)| n.as_str()).collect();
    let mut expected = vec!["waypoint", "position"];
    for _ in 1..wps.len() {
        expected.extend(["waypoint", "position", "leg"]);
    }
    assert_eq!(order, expected);
    let positions: Vec<_> = el.iter().filter(|(n, _)| n == "position").collect();
    for ((_, a), p) in positions.iter().zip(wps) {
        assert_eq!(f(a, "lat"), p.lat);
        assert_eq!(f(a, "lon"), p.lon);
    }
    for (_, a) in el.iter().filter(|(n, _)| n == "leg") {
        let xtd = f(a, "portsideXTD");
        assert_eq!(xtd, f(a, "starboardXTD"));
        let want = xtd_m / 1852.0;
        assert!(xtd <= want && want - xtd < 1e-5, "{xtd} NM for {xtd_m} m");
        assert_eq!(a["geometryType"], "Loxodrome");
    }

    // MCAP: four channels with Foxglove's schemas, the grid's shape, one fix per waypoint.
    let bytes = w.read("route.mcap");
    let mut per_topic: BTreeMap<String, Vec<Value>> = BTreeMap::new();
    for m in ::mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(m.channel.message_encoding, "json");
        let want = match m.channel.topic.as_str() {
            "/grid" => "foxglove.Grid",
            "/route" | "/dangers" => "foxglove.GeoJSON",
            "/waypoints" => "foxglove.LocationFix",
            other => panic!("unexpected topic {other}"),
        };
        assert_eq!(schema.name, want);
        let schema: Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(schema["title"], want);
        per_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push(serde_json::from_slice(&m.data).unwrap());
    }
    assert_eq!(per_topic.len(), 4);
    let g = &per_topic["/grid"][0];
    assert_eq!(g["column_count"], grid.width());
    assert_eq!(g["row_stride"], 4 * grid.width());
    assert_eq!(g["fields"][0]["type"], 7);
    let data_len = g["data"].as_str().unwrap().len();
    assert_eq!(data_len, (grid.len() * 4).div_ceil(3) * 4);
    let fixes = &per_topic["/waypoints"];
    assert_eq!(fixes.len(), wps.len());
    for (fix, p) in fixes.iter().zip(wps) {
        assert_eq!(fix["latitude"].as_f64().unwrap(), p.lat);
        assert_eq!(fix["longitude"].as_f64().unwrap(), p.lon);
    }
    let route_json: Value =
        serde_json::from_str(per_topic["/route"][0]["geojson"].as_str().unwrap()).unwrap();
    assert_eq!(route_json, v);

    // PNG: decodes, 600 pixels on the map's longer side plus title and legend, and shows the
    // route's red.
    let decoder = ::png::Decoder::new(std::io::Cursor::new(w.read("route.png")));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(info.width.max(info.height) >= 600);
    let px = info.color_type.samples();
    let red = buf[..info.buffer_size()]
        .chunks(px)
        .filter(|c| c[..3] == png::ROUTE)
        .count();
    assert!(red > 100, "{red} route pixels");
}

#[test]
fn a_route_round_an_island_reads_back_in_every_format() {
    let grid = island_grid();
    let route = plan(
        &grid,
        LonLat::new(-76.3985, 38.8805),
        LonLat::new(-76.3415, 38.8795),
        &PlanOptions::default(),
    )
    .unwrap();
    assert!(route.waypoints.len() >= 3, "the island is in the way");
    let vessel = VesselProfile::new(1.0).with_clearance(25.0);
    let w = write_all(&Chart::default(), &grid, &route, &vessel);
    check_all(&w, &grid, &route, 25.0);
    // Nothing but the five files: no temporary file left behind.
    let mut names: Vec<String> = std::fs::read_dir(w.dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "Bay_Route.rtz",
            "route.geojson",
            "route.gpx",
            "route.mcap",
            "route.png"
        ]
    );
}

#[test]
fn a_failed_export_leaves_no_file() {
    let grid = island_grid();
    let route = plan(
        &grid,
        LonLat::new(-76.3985, 38.8805),
        LonLat::new(-76.3415, 38.8795),
        &PlanOptions::default(),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    // An XTD of 20 km is beyond what RTZ allows: an error, and no file.
    let path = dir.path().join("too_wide.rtz");
    let err = rtz::write_rtz_file(&path, &route, &rtz::RtzOptions::new(20_000.0)).unwrap_err();
    assert!(err.to_string().contains("too_wide.rtz"), "{err}");
    assert!(err.to_string().contains("cross-track distance"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // A route without waypoints cannot be written either.
    let mut empty = route.clone();
    empty.waypoints.clear();
    let path = dir.path().join("empty.gpx");
    assert!(gpx::write_gpx_file(&path, &empty, &meta()).is_err());
    assert!(geojson::write_route_file(&dir.path().join("e.geojson"), &empty, &meta()).is_err());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

fn bay_chart() -> Chart {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/noaa/US4MD81M/US4MD81M.000");
    open(path).unwrap()
}

#[test]
fn the_demo_route_on_us4md81m_reads_back_in_every_format() {
    let chart = bay_chart();
    assert_eq!(chart.cells[0].update, 3, "the updates are applied");
    let vessel = VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0);
    let grid = build(&chart, &vessel, &GridSpec::metres(100.0)).unwrap();
    let route = plan(
        &grid,
        LonLat::new(-76.370, 38.990),
        LonLat::new(-76.349, 38.410),
        &PlanOptions {
            snap: Some(500.0),
            ..PlanOptions::default()
        },
    )
    .unwrap();
    // About 35 NM down the main channel, clear of every blocked cell.
    assert!((30.0..45.0).contains(&route.metrics.distance_nm));
    assert!(route.metrics.min_clearance_m > 0.0);
    let w = write_all(&chart, &grid, &route, &vessel);
    check_all(&w, &grid, &route, 30.0);

    // The dangers channel holds one Feature per danger of the chart for this vessel, with
    // the wrecks, rocks and land among them.
    let bytes = w.read("route.mcap");
    let found = dangers(&chart, &vessel);
    let msg = ::mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/dangers")
        .unwrap();
    let v: Value = serde_json::from_slice(&msg.data).unwrap();
    let d: Value = serde_json::from_str(v["geojson"].as_str().unwrap()).unwrap();
    let features = d["features"].as_array().unwrap();
    assert_eq!(features.len(), found.len());
    for class in ["LNDARE", "WRECKS", "DEPARE"] {
        assert!(
            features.iter().any(|f| f["properties"]["class"] == class),
            "no {class}"
        );
    }
    // The grid channel's metadata says how to place it on the earth.
    let grid_msg = ::mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == "/grid")
        .unwrap();
    assert!(grid_msg.channel.metadata["crs"].starts_with("+proj=tmerc"));
    assert_eq!(
        grid_msg.channel.metadata["height"],
        grid.height().to_string()
    );
}

/// The first number after `"clearance "` in `text`, as written (one decimal).
fn stated_clearance(text: &str) -> String {
    let i = text
        .find("clearance ")
        .unwrap_or_else(|| panic!("no clearance in {text:?}"))
        + "clearance ".len();
    let number: String = text[i..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    assert!(
        text[i + number.len()..].starts_with(" m"),
        "not in metres: {text:?}"
    );
    number
}

/// The text of the first element named `tag` (GPX `desc`).
fn xml_text(bytes: &[u8], tag: &str) -> String {
    let mut reader = Reader::from_reader(bytes);
    let mut buf = Vec::new();
    let mut inside = false;
    loop {
        match reader.read_event_into(&mut buf).unwrap() {
            Event::Start(e) if e.local_name().as_ref() == tag => inside = true,
            Event::Text(t) if inside => return t.xml10_content().into_owned(),
            Event::Eof => panic!("no <{tag}>"),
            _ => {}
        }
        buf.clear();
    }
}

#[test]
fn every_format_states_the_same_true_clearance() {
    use encroute::export::formats::{write_drawn, RouteFormat};
    use encroute::grid::CellSize;
    use encroute::Encroute;

    let chart = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/noaa/US4MD81M/US4MD81M.000");
    let env = Encroute::builder()
        .chart(&chart)
        .vessel(VesselProfile::new(2.5).with_ukc(0.5))
        .cell(CellSize::Metres(100.0))
        .build()
        .unwrap();
    let route = env
        .plan(
            LonLat::new(-76.370, 38.990),
            LonLat::new(-76.349, 38.410),
            &PlanOptions::default(),
        )
        .unwrap();
    let report = env.report(&route).unwrap();
    // The true clearance (to the nearest danger, on the chart's geometry) is not the grid's
    // figure (to the nearest blocked cell): the outputs must say the first.
    let true_m = report.min_clearance_m.unwrap();
    let grid_m = report.grid_clearance_m.unwrap();
    assert!(
        format!("{true_m:.1}") != format!("{grid_m:.1}"),
        "{true_m} {grid_m}"
    );
    let want = format!("{true_m:.1}");
    let meta = RouteMeta::new("bay").with_report(report.clone());
    let written = |format: RouteFormat| {
        let mut out = Vec::new();
        write_drawn(&mut out, format, &env, &route, &meta, "bay").unwrap();
        out
    };

    // GeoJSON (and the MCAP's /route message, which is the same document): the number itself.
    let geo: Value = serde_json::from_slice(&written(RouteFormat::GeoJson)).unwrap();
    let props = &geo["features"][0]["properties"];
    assert_eq!(props["min_clearance_m"].as_f64(), Some(true_m));
    assert_eq!(props["grid_clearance_m"].as_f64(), Some(grid_m));
    // GPX: the desc of the metadata and of the rte.
    let gpx_desc = xml_text(&written(RouteFormat::Gpx), "desc");
    assert_eq!(stated_clearance(&gpx_desc), want, "{gpx_desc}");
    // RTZ: routeInfo's routeStatus.
    let el = xml_elements(&written(RouteFormat::Rtz));
    let status = &el[1].1["routeStatus"];
    assert_eq!(stated_clearance(status), want, "{status}");
    // PNG: the figures under the title, also kept as the picture's Description.
    let png_bytes = written(RouteFormat::Png);
    let reader = ::png::Decoder::new(std::io::Cursor::new(png_bytes))
        .read_info()
        .unwrap();
    let text: BTreeMap<String, String> = reader
        .info()
        .utf8_text
        .iter()
        .map(|t| (t.keyword.clone(), t.get_text().unwrap()))
        .collect();
    assert_eq!(text["Title"], "bay");
    let description = &text["Description"];
    assert_eq!(stated_clearance(description), want, "{description}");
    assert!(!description.contains("grid clearance"), "{description}");
    // The reports: the route's summary and the check's text.
    assert_eq!(stated_clearance(&report.clearance_line()), want);
    let check = env.check_planned(&route).unwrap().unwrap();
    let check_text = encroute::check_report::check_text(&check);
    let line = check_text
        .lines()
        .find(|l| l.starts_with("clearance "))
        .unwrap();
    assert_eq!(stated_clearance(line), want, "{line}");

    // Without the checked report, a writer states the grid's figure under its own name.
    let bare = RouteMeta::new("bay");
    let mut out = Vec::new();
    write_drawn(&mut out, RouteFormat::Gpx, &env, &route, &bare, "bay").unwrap();
    let desc = xml_text(&out, "desc");
    assert!(
        desc.contains(&format!(
            "grid clearance {grid_m:.1} m (to the nearest blocked cell)"
        )),
        "{desc}"
    );
}
