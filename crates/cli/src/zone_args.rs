//! `--avoid-area FILE` and `--within FILE`: the operator's keep-out and keep-in zones, read
//! from GeoJSON ([`encroute::import::zones`]), and how a command says which it applied.

use std::path::PathBuf;

use clap::Args;
use encroute::grid::{BlockCause, NavGrid, VesselProfile, Zone, Zones};
use encroute::import::zones::read_zones;
use encroute::numbers::thousands;
use serde_json::{json, Value};

use crate::failure::{Exit, Failure};

/// Keep-out and keep-in zones.
#[derive(Debug, Clone, Default, Args)]
pub struct ZoneArgs {
    /// Keep-out zones: a GeoJSON file of Polygons or MultiPolygons (Features with properties
    /// `name` and `clearance` in metres); the route never touches them nor comes within their
    /// clearance. Repeatable.
    #[arg(long = "avoid-area", value_name = "FILE")]
    pub avoid_area: Vec<PathBuf>,
    /// Keep-in zones, in the same format: the route stays inside their union (and a zone's
    /// clearance inside its edge). Repeatable.
    #[arg(long, value_name = "FILE")]
    pub within: Vec<PathBuf>,
}

impl ZoneArgs {
    /// Adds the zone files to `inputs` (no output may replace them).
    pub fn add_inputs(&self, inputs: &mut encroute::inputs::Inputs) {
        for path in self.avoid_area.iter().chain(&self.within) {
            inputs.add(path);
        }
    }

    /// `vessel` with the zones of every file added.
    ///
    /// # Errors
    /// A usage failure (exit 2) naming the file, the feature and what is wrong.
    pub fn apply(&self, mut vessel: VesselProfile) -> Result<VesselProfile, Failure> {
        vessel.zones.avoid.extend(read_all(&self.avoid_area)?);
        vessel.zones.within.extend(read_all(&self.within)?);
        Ok(vessel)
    }
}

fn read_all(paths: &[PathBuf]) -> Result<Vec<Zone>, Failure> {
    let mut out = Vec::new();
    for p in paths {
        out.extend(read_zones(p).map_err(|e| Failure::msg(Exit::Usage, e))?);
    }
    Ok(out)
}

/// How many cells of `grid` each zone blocks (its own band and the hazard clearance around
/// it included): keep-out zones in order, then the keep-in set.
fn blocked_cells(grid: &NavGrid, zones: &Zones) -> (Vec<usize>, usize) {
    let mut out = vec![0usize; zones.avoid.len()];
    let mut keep_in = 0;
    for i in 0..grid.len() {
        match grid.reason(i).map(BlockCause::origin) {
            Some(BlockCause::KeepOut { name, .. }) => {
                if let Some(k) = zones.avoid.iter().position(|z| &z.name == name) {
                    out[k] += 1;
                }
            }
            Some(BlockCause::OutsideKeepIn { .. }) => keep_in += 1,
            _ => {}
        }
    }
    (out, keep_in)
}

fn described(zone: &Zone) -> String {
    match zone.clearance {
        c if c > 0.0 => format!("'{}' ({c} m clearance)", zone.name),
        _ => format!("'{}'", zone.name),
    }
}

fn cells_text(n: usize) -> String {
    match n {
        0 => "outside the grid, blocks nothing".to_owned(),
        n => format!("{} cells", thousands(n)),
    }
}

/// One line per zone for a route or grid report, with the cells it blocks on `grid` when
/// there is one grid; empty without zones.
pub fn zones_text(zones: &Zones, grid: Option<&NavGrid>) -> String {
    let counts = grid.map(|g| blocked_cells(g, zones));
    let mut s = String::new();
    for (k, z) in zones.avoid.iter().enumerate() {
        s.push_str(&format!("keep-out zone {}", described(z)));
        if let Some((out, _)) = &counts {
            s.push_str(&format!(": {}", cells_text(out[k])));
        }
        s.push('\n');
    }
    if !zones.within.is_empty() {
        let names: Vec<String> = zones.within.iter().map(described).collect();
        s.push_str(&format!("keep-in zones {}", names.join(", ")));
        if let Some((_, inside)) = &counts {
            s.push_str(&format!(": {} cells outside them", thousands(*inside)));
        }
        s.push('\n');
    }
    s
}

/// The zones as JSON: `{"avoid": [{"name", "clearance_m", "blocked_cells"}], "within": […]}`
/// (`blocked_cells` only with one grid; for the keep-in set, on the object as a whole).
pub fn zones_json(zones: &Zones, grid: Option<&NavGrid>) -> Value {
    let counts = grid.map(|g| blocked_cells(g, zones));
    let one = |z: &Zone| json!({ "name": z.name, "clearance_m": z.clearance });
    let avoid: Vec<Value> = zones
        .avoid
        .iter()
        .enumerate()
        .map(|(k, z)| {
            let mut v = one(z);
            if let (Some((out, _)), Value::Object(m)) = (&counts, &mut v) {
                m.insert("blocked_cells".into(), json!(out[k]));
            }
            v
        })
        .collect();
    let mut doc = json!({
        "avoid": avoid,
        "within": zones.within.iter().map(one).collect::<Vec<Value>>(),
    });
    if let (Some((_, inside)), Value::Object(m)) = (&counts, &mut doc) {
        m.insert("outside_within_cells".into(), json!(inside));
    }
    doc
}

/// Whether each zone's box meets the charts' box: what `plan info` says of the zones given.
fn meets(zone: &Zone, charts: Option<encroute::s57::BBox>) -> bool {
    match (zone.bbox(), charts) {
        (Some(z), Some(c)) => z.intersects(&c),
        _ => false,
    }
}

/// One line per zone for `plan info`: whether it lies on the charts at all.
pub fn zones_extent_text(zones: &Zones, charts: Option<encroute::s57::BBox>) -> String {
    let kinds = [("keep-out", &zones.avoid), ("keep-in", &zones.within)];
    let mut s = String::new();
    for (kind, list) in kinds {
        for z in list.iter() {
            let place = if meets(z, charts) {
                "on the charts"
            } else {
                "outside the charts' extent: it changes nothing on them"
            };
            s.push_str(&format!("{kind} zone {}: {place}\n", described(z)));
        }
    }
    s
}

/// [`zones_json`] without a grid, each zone with `on_charts`.
pub fn zones_extent_json(zones: &Zones, charts: Option<encroute::s57::BBox>) -> Value {
    let one = |z: &Zone| json!({ "name": z.name, "clearance_m": z.clearance, "on_charts": meets(z, charts) });
    json!({
        "avoid": zones.avoid.iter().map(one).collect::<Vec<Value>>(),
        "within": zones.within.iter().map(one).collect::<Vec<Value>>(),
    })
}
