//! Keep-out and keep-in zones from Python: shapely polygons and multipolygons (anything with
//! `__geo_interface__`) or GeoJSON dicts (a Feature with properties `name` and `clearance`,
//! or a bare geometry), read by the same reader as `plan route --avoid-area`
//! ([`encroute::import::zones`]).

use encroute::grid::{VesselProfile, Zone};
use encroute::import::zones::read_zones_bytes;
use pyo3::prelude::*;

use crate::Error;

/// The zones of one argument (`avoid` or `within`): each item's GeoJSON, serialised by
/// Python's `json` and read; an unnamed item is `"{arg} {n}"` (1-based).
fn zones_of(py: Python<'_>, arg: &str, items: &[Bound<'_, PyAny>]) -> PyResult<Vec<Zone>> {
    let dumps = py.import("json")?.getattr("dumps")?;
    let mut out = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let label = format!("{arg}[{k}]");
        let geo = match item.getattr("__geo_interface__") {
            Ok(g) => g,
            Err(_) => item.clone(),
        };
        let text: String = dumps.call1((geo,)).and_then(|t| t.extract()).map_err(|_| {
            Error::Option(format!(
                "{label} is neither a shapely geometry (__geo_interface__) nor a GeoJSON dict"
            ))
        })?;
        let name = format!("{arg} {}", k + 1);
        let zones = read_zones_bytes(text.as_bytes(), Some(&name))
            .map_err(|e| Error::Option(e.to_string().replacen("<bytes>", &label, 1)))?;
        out.extend(zones);
    }
    Ok(out)
}

/// `profile` with the zones of `avoid` and `within` added.
pub(crate) fn with_zones(
    py: Python<'_>,
    mut profile: VesselProfile,
    avoid: Option<Vec<Bound<'_, PyAny>>>,
    within: Option<Vec<Bound<'_, PyAny>>>,
) -> PyResult<VesselProfile> {
    if let Some(items) = avoid {
        profile.zones.avoid.extend(zones_of(py, "avoid", &items)?);
    }
    if let Some(items) = within {
        profile.zones.within.extend(zones_of(py, "within", &items)?);
    }
    Ok(profile)
}
