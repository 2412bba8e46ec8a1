//! What a request asks for, read and checked before any work: the vessel and its grid, the
//! endpoints and the planner's options. Field names are `plan route --json`'s and the
//! options' (`draft`, `ukc`, `clearance`, `air_draft`, `turn_radius`, `cell_m`, `cell_deg`,
//! `algorithm`, `weights`, `smooth`, `snap`); every refusal is one sentence naming the field.

use encroute::coords::position_arg;
use encroute::grid::{GridSpec, VesselProfile};
use encroute::planner::{Algorithm, PlanOptions};
use encroute::s57::LonLat;
use serde::de::DeserializeOwned;
use serde::Deserialize;

use crate::error::ApiError;

/// The vessel and the grid it is planned on: one grid per distinct value, cached.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridRequest {
    /// Draft, metres.
    pub draft: f64,
    /// Under-keel clearance, metres.
    #[serde(default)]
    pub ukc: f64,
    /// Hazard clearance, metres.
    #[serde(default)]
    pub clearance: f64,
    /// Air draft, metres (none: overhead obstructions are ignored).
    #[serde(default)]
    pub air_draft: Option<f64>,
    /// Turn radius, metres (0: waypoints are corners).
    #[serde(default)]
    pub turn_radius: f64,
    /// Cell size in metres (none: a route follows the charts' scales, a grid has 50 m).
    #[serde(default)]
    pub cell_m: Option<f64>,
    /// Cell size in degrees instead.
    #[serde(default)]
    pub cell_deg: Option<f64>,
}

/// The key of a cached grid: the bits of every value of a [`GridRequest`].
pub type GridKey = [u64; 7];

impl GridRequest {
    /// The request checked: lengths finite and not negative, one cell size, positive.
    ///
    /// # Errors
    /// [`ApiError::bad`] naming the field.
    pub fn checked(self) -> Result<Self, ApiError> {
        metres("draft", self.draft)?;
        metres("ukc", self.ukc)?;
        metres("clearance", self.clearance)?;
        metres("turn_radius", self.turn_radius)?;
        if let Some(a) = self.air_draft {
            metres("air_draft", a)?;
        }
        match (self.cell_m, self.cell_deg) {
            (Some(_), Some(_)) => {
                return Err(ApiError::bad(
                    "give cell_m or cell_deg, not both: a grid has one cell size",
                ))
            }
            (Some(c), None) => positive("cell_m", c)?,
            (None, Some(c)) => positive("cell_deg", c)?,
            (None, None) => {}
        }
        Ok(self)
    }

    /// True when no cell size is given: a route follows the charts' own scales (the
    /// portfolio's windows), as `plan route` without `--cell`; a grid alone (`/api/grid`,
    /// tiles, Table 1) has 50 m cells, as `plan grid`.
    pub fn follows_charts(&self) -> bool {
        self.cell_m.is_none() && self.cell_deg.is_none()
    }

    /// The vessel (with the default area policy, as `plan route`).
    pub fn vessel(&self) -> VesselProfile {
        let v = VesselProfile::new(self.draft)
            .with_ukc(self.ukc)
            .with_clearance(self.clearance)
            .with_turn_radius(self.turn_radius);
        match self.air_draft {
            Some(a) => v.with_air_draft(a),
            None => v,
        }
    }

    /// The grid spec over the charts' coverage, with `memory_limit` bytes at most.
    pub fn spec(&self, memory_limit: u64) -> GridSpec {
        let mut spec = match self.cell_deg {
            Some(d) => GridSpec::degrees(d),
            None => GridSpec::metres(self.cell_m.unwrap_or(encroute::facade::DEFAULT_CELL_M)),
        };
        spec.memory_limit = memory_limit;
        spec
    }

    /// The cache key.
    pub fn key(&self) -> GridKey {
        let opt = |v: Option<f64>| v.map_or(u64::MAX, f64::to_bits);
        [
            self.draft.to_bits(),
            self.ukc.to_bits(),
            self.clearance.to_bits(),
            opt(self.air_draft),
            opt(self.cell_m),
            opt(self.cell_deg),
            self.turn_radius.to_bits(),
        ]
    }
}

/// A position: `"38.99,-76.37"`, `"38°59.4'N 76°22.2'W"`, `{"lat": …, "lon": …}` or
/// `[lat, lon]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum PositionRequest {
    /// As `--from` takes it.
    Text(String),
    /// An object.
    Object {
        /// Latitude, degrees north.
        lat: f64,
        /// Longitude, degrees east.
        lon: f64,
    },
    /// `[lat, lon]`.
    Pair([f64; 2]),
}

impl PositionRequest {
    /// The position, checked (`which`: `from` or `to`, for the sentence).
    ///
    /// # Errors
    /// [`ApiError::bad`] naming the field.
    pub fn position(&self, which: &str) -> Result<LonLat, ApiError> {
        let (lat, lon) = match self {
            PositionRequest::Text(s) => {
                let p = position_arg(s).map_err(|e| ApiError::bad(format!("{which}: {e}")))?;
                (p.lat, p.lon)
            }
            PositionRequest::Object { lat, lon } => (*lat, *lon),
            PositionRequest::Pair([lat, lon]) => (*lat, *lon),
        };
        if !(lat.is_finite() && (-90.0..=90.0).contains(&lat)) {
            return Err(ApiError::bad(format!(
                "{which}: latitude {lat} is not between -90 and 90 degrees"
            )));
        }
        if !(lon.is_finite() && (-180.0..=180.0).contains(&lon)) {
            return Err(ApiError::bad(format!(
                "{which}: longitude {lon} is not between -180 and 180 degrees"
            )));
        }
        Ok(LonLat::new(lon, lat))
    }
}

/// A route to plan (`/api/plan`, `/api/compare`, `/api/export/…`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    /// The start.
    pub from: PositionRequest,
    /// The goal.
    pub to: PositionRequest,
    /// The vessel and its grid.
    pub vessel: GridRequest,
    /// The algorithm's name (default `improved-astar`).
    #[serde(default)]
    pub algorithm: Option<String>,
    /// Safety weights (default: the algorithm's).
    #[serde(default)]
    pub weights: Option<bool>,
    /// Smooth the path (default true).
    #[serde(default)]
    pub smooth: Option<bool>,
    /// Move a blocked endpoint at most this far, metres.
    #[serde(default)]
    pub snap: Option<f64>,
    /// The route's name in the files (default: from the endpoints).
    #[serde(default)]
    pub name: Option<String>,
    /// The download's file name without extension (default `route`; RTZ names its route
    /// after it, as `plan route --rtz FILE` does).
    #[serde(default)]
    pub file: Option<String>,
}

/// A [`PlanRequest`] checked: what the planner needs.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The start.
    pub from: LonLat,
    /// The goal.
    pub to: LonLat,
    /// The grid.
    pub grid: GridRequest,
    /// The planner's options.
    pub options: PlanOptions,
    /// The route's name, if given.
    pub name: Option<String>,
    /// The download's file stem.
    pub file: String,
}

impl PlanRequest {
    /// The request checked.
    ///
    /// # Errors
    /// [`ApiError::bad`] naming the field.
    pub fn checked(self) -> Result<Plan, ApiError> {
        let algorithm = match &self.algorithm {
            None => Algorithm::ImprovedAStar,
            Some(name) => name.parse::<Algorithm>().map_err(|e| {
                let names: Vec<&str> = Algorithm::ALL.iter().map(|a| a.name()).collect();
                ApiError::bad(format!("algorithm: {e} (give one of {})", names.join(", ")))
            })?,
        };
        if let Some(s) = self.snap {
            metres("snap", s)?;
        }
        let file = self.file.unwrap_or_else(|| "route".into());
        if file.is_empty()
            || file.chars().count() > 100
            || file.contains(['/', '\\', '"'])
            || file.chars().any(char::is_control)
        {
            return Err(ApiError::bad(
                "file: give a file name of 1 to 100 characters without '/', '\\', '\"' or control characters (line breaks, tabs)",
            ));
        }
        Ok(Plan {
            from: self.from.position("from")?,
            to: self.to.position("to")?,
            grid: self.vessel.checked()?,
            options: PlanOptions {
                algorithm,
                weights: self.weights.unwrap_or(algorithm.default_weights()),
                smooth: self.smooth.unwrap_or(true),
                snap: self.snap,
            },
            name: self.name,
            file,
        })
    }
}

/// Reads a JSON body into `T`.
///
/// # Errors
/// [`ApiError::bad`] saying where the body is not the JSON expected.
pub fn json_body<T: DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    serde_json::from_slice(body)
        .map_err(|e| ApiError::bad(format!("the request body is not the JSON expected: {e}")))
}

/// Reads a query string (`a=1&b=2`) into `T` through JSON: every value a number, `true`,
/// `false`, or else a string.
///
/// # Errors
/// [`ApiError::bad`] naming the parameter.
pub fn query<T: DeserializeOwned>(raw: Option<&str>) -> Result<T, ApiError> {
    let mut map = serde_json::Map::new();
    for pair in raw.unwrap_or("").split('&').filter(|p| !p.is_empty()) {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        let value = match v.parse::<f64>() {
            Ok(n) if n.is_finite() => serde_json::json!(n),
            _ if v == "true" || v == "false" => serde_json::json!(v == "true"),
            _ => serde_json::Value::String(v.to_owned()),
        };
        map.insert(k.to_owned(), value);
    }
    serde_json::from_value(serde_json::Value::Object(map))
        .map_err(|e| ApiError::bad(format!("the query is not the one expected: {e}")))
}

fn metres(field: &str, v: f64) -> Result<(), ApiError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ApiError::bad(format!(
            "{field}: {v} is not a length: give a number of metres ≥ 0"
        )))
    }
}

fn positive(field: &str, v: f64) -> Result<(), ApiError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ApiError::bad(format!(
            "{field}: {v} is not a cell size: give a number > 0"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_read_in_every_form() {
        let p: PositionRequest = serde_json::from_str("\"38°59.4'N 76°22.2'W\"").unwrap();
        let q: PositionRequest = serde_json::from_str("{\"lat\": 38.99, \"lon\": -76.37}").unwrap();
        let r: PositionRequest = serde_json::from_str("[38.99, -76.37]").unwrap();
        for x in [p, q, r] {
            let at = x.position("from").unwrap();
            assert!((at.lat - 38.99).abs() < 1e-9 && (at.lon + 76.37).abs() < 1e-9);
        }
        let bad: PositionRequest = serde_json::from_str("[95, 0]").unwrap();
        assert!(bad
            .position("to")
            .unwrap_err()
            .message
            .starts_with("to: latitude 95"));
    }

    #[test]
    fn queries_read_numbers_and_refuse_strangers() {
        let g: GridRequest = query(Some("draft=2.5&ukc=0.5&cell_m=50")).unwrap();
        assert_eq!((g.draft, g.ukc, g.cell_m), (2.5, 0.5, Some(50.0)));
        assert!(query::<GridRequest>(Some("draft=2&colour=red")).is_err());
        assert!(query::<GridRequest>(Some("draft=deep")).is_err());
        let e = GridRequest {
            cell_m: Some(-1.0),
            ..g
        }
        .checked()
        .unwrap_err();
        assert!(e.message.contains("cell_m"), "{}", e.message);
    }
}
