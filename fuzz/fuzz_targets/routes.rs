//! Reads the input as a route file (its first byte picks GeoJSON, GPX or RTZ) and as a zone
//! file: every outcome is a route, zones or an error with its sentence, never a panic.
#![no_main]

use encroute::import::zones::read_zones_bytes;
use encroute::import::{read_route_bytes, RouteFormat};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let format = match pick % 3 {
        0 => RouteFormat::GeoJson,
        1 => RouteFormat::Gpx,
        _ => RouteFormat::Rtz,
    };
    if let Err(e) = read_route_bytes(bytes, format) {
        let _ = e.to_string();
    }
    if let Err(e) = read_zones_bytes(bytes, None) {
        let _ = e.to_string();
    }
});
