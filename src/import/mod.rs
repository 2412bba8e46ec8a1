//! Route imports, the mirror of [`crate::export`]: a route drawn in a chartplotter, received
//! from an ECDIS or planned by encroute earlier, read into an [`encroute_check::Route`] to be
//! checked against the charts. GeoJSON (RFC 7946, [`geojson`]), GPX 1.0 and 1.1 ([`gpx`]) and
//! RTZ 1.0 and 1.1 (IEC 61174, [`rtz`]). Keep-out and keep-in zones are read from GeoJSON by
//! [`zones`].
//!
//! [`read_route`] tells the format from the file's extension (`.geojson` or `.json`, `.gpx`,
//! `.rtz`, in any case) and, when the extension says nothing, from the content (JSON starts
//! with `{`, GPX's root element is `gpx`, RTZ's is `route`); [`read_route_bytes`] reads data
//! already in memory in a format the caller names. A route encroute wrote reads back to the
//! same positions (the writers write the shortest form that reads back to the same `f64`),
//! waypoint names and cross-track distances (RTZ rounds them down to 10⁻⁵ NM, 2 cm).
//!
//! Whatever the file holds, reading it never panics: an empty file, bytes that are not JSON
//! or XML, a wrong root element, a route of one point, a coordinate that is missing, not a
//! number or off the earth, a negative cross-track distance or an unknown leg geometry are each
//! an [`ImportError`] of one sentence naming the file and, where it can, the waypoint and the
//! line. Files larger than [`ImportOptions::max_bytes`] are refused before they are read.
//!
//! ```
//! use encroute::import::{read_route_bytes, RouteFormat};
//!
//! let gpx = br#"<gpx version="1.1" xmlns="http://www.topografix.com/GPX/1/1">
//!   <rte><name>Into Annapolis</name>
//!     <rtept lat="38.930" lon="-76.400"><name>Bay</name></rtept>
//!     <rtept lat="38.9762" lon="-76.4768"><name>Harbour</name></rtept>
//!   </rte></gpx>"#;
//! let route = read_route_bytes(gpx, RouteFormat::Gpx).unwrap();
//! assert_eq!(route.name.as_deref(), Some("Into Annapolis"));
//! assert_eq!(route.waypoints().len(), 2);
//! assert_eq!(route.waypoints()[1].name.as_deref(), Some("Harbour"));
//!
//! let e = read_route_bytes(b"", RouteFormat::Gpx).unwrap_err();
//! assert_eq!(e.to_string(), "<bytes> is empty: a route file holds at least two waypoints");
//! ```

use std::fmt;
use std::path::{Path, PathBuf};

use encroute_check::{Route, RouteError};

use crate::fault::{Classify, Fault};

pub mod geojson;
pub mod gpx;
pub mod rtz;
mod xml;
pub mod zones;

/// The formats a route is read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RouteFormat {
    /// GeoJSON: a `LineString`, a Feature with one, or a FeatureCollection with one ([`geojson`]).
    GeoJson,
    /// GPX 1.0 or 1.1: one `rte`, or one `trk` ([`gpx`]).
    Gpx,
    /// RTZ 1.0 or 1.1 ([`rtz`]).
    Rtz,
}

impl RouteFormat {
    /// The format a file name's extension names: `.geojson` and `.json`, `.gpx`, `.rtz`, in
    /// any case; `None` for any other extension or none.
    pub fn from_extension(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "geojson" | "json" => Some(Self::GeoJson),
            "gpx" => Some(Self::Gpx),
            "rtz" => Some(Self::Rtz),
            _ => None,
        }
    }

    /// The format the content looks like: JSON when the first character (after a byte-order
    /// mark and white space) is `{`, GPX or RTZ when the root element of the XML is `gpx` or
    /// `route` (with or without a namespace prefix); `None` otherwise.
    pub fn sniff(bytes: &[u8]) -> Option<Self> {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let start = bytes.iter().position(|b| !b.is_ascii_whitespace())?;
        match bytes.get(start)? {
            b'{' => Some(Self::GeoJson),
            b'<' => match xml::root_name(bytes)?.as_str() {
                "gpx" => Some(Self::Gpx),
                "route" => Some(Self::Rtz),
                _ => None,
            },
            _ => None,
        }
    }

    /// The format's name as users write it: `GeoJSON`, `GPX`, `RTZ`.
    pub fn name(self) -> &'static str {
        match self {
            Self::GeoJson => "GeoJSON",
            Self::Gpx => "GPX",
            Self::Rtz => "RTZ",
        }
    }

    /// The syntax the format is written in: `JSON` or `XML`.
    pub fn syntax(self) -> &'static str {
        match self {
            Self::GeoJson => "JSON",
            Self::Gpx | Self::Rtz => "XML",
        }
    }
}

impl fmt::Display for RouteFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The largest route file [`ImportOptions::default`] reads, bytes (64 MiB: about a million
/// waypoints in any of the formats).
pub const DEFAULT_MAX_BYTES: u64 = 64 << 20;

/// How a route is read.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct ImportOptions {
    /// Files larger than this many bytes are refused ([`ImportError::TooLarge`]) before they
    /// are read.
    pub max_bytes: u64,
    /// Which route to read from a file that holds several: the one with this name (GPX `rte`
    /// or `trk` `name`, GeoJSON Feature property `name`). `None`: the file must hold exactly
    /// one ([`ImportError::SeveralRoutes`] otherwise). RTZ files hold one route each.
    pub route_name: Option<String>,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            max_bytes: DEFAULT_MAX_BYTES,
            route_name: None,
        }
    }
}

impl ImportOptions {
    /// The default options: files up to [`DEFAULT_MAX_BYTES`], exactly one route per file.
    pub fn new() -> Self {
        Self::default()
    }

    /// The same, reading the route named `name` from a file that holds several.
    #[must_use]
    pub fn route_name(mut self, name: impl Into<String>) -> Self {
        self.route_name = Some(name.into());
        self
    }

    /// The same with another size limit, bytes.
    #[must_use]
    pub fn max_bytes(mut self, max_bytes: u64) -> Self {
        self.max_bytes = max_bytes;
        self
    }
}

/// Reads the route in the file at `path`, with the default [`ImportOptions`].
///
/// The format comes from the extension (see [`RouteFormat::from_extension`]), or from the
/// content when the extension names none ([`RouteFormat::sniff`]).
///
/// # Errors
/// [`ImportError`] naming `path`: the file cannot be read, is too large, is in no format this
/// module reads, or does not hold exactly one usable route (see the variants).
pub fn read_route(path: impl AsRef<Path>) -> Result<Route, ImportError> {
    read_route_with(path, &ImportOptions::default())
}

/// Reads the route in the file at `path` with `options` (see [`read_route`]).
///
/// # Errors
/// As [`read_route`].
pub fn read_route_with(
    path: impl AsRef<Path>,
    options: &ImportOptions,
) -> Result<Route, ImportError> {
    let path = path.as_ref();
    let io = |source| ImportError::Io {
        path: path.to_path_buf(),
        source,
    };
    // Only a regular file, at most the limit (a device or a pipe is refused unread).
    let bytes = encroute_s57::files::read_regular(path, options.max_bytes).map_err(|e| {
        if encroute_s57::files::too_large(&e) {
            ImportError::TooLarge {
                path: path.to_path_buf(),
                size: std::fs::metadata(path)
                    .map_or(0, |m| m.len())
                    .max(options.max_bytes.saturating_add(1)),
                limit: options.max_bytes,
            }
        } else {
            io(e)
        }
    })?;
    let format = match RouteFormat::from_extension(path).or_else(|| RouteFormat::sniff(&bytes)) {
        Some(format) => format,
        None if is_blank(&bytes) => return Err(ImportError::Empty { path: path.into() }),
        None => return Err(ImportError::UnknownFormat { path: path.into() }),
    };
    read(&bytes, format, options).map_err(|e| e.with_path(path))
}

/// Reads a route in `format` from `bytes`, with the default [`ImportOptions`] (its size
/// limit does not apply: the bytes are already in memory). Errors name the file `<bytes>`.
///
/// # Errors
/// As [`read_route`], except for I/O and size.
pub fn read_route_bytes(bytes: &[u8], format: RouteFormat) -> Result<Route, ImportError> {
    read(bytes, format, &ImportOptions::default())
}

/// Reads a route in `format` from `bytes` with `options` (see [`read_route_bytes`]).
///
/// # Errors
/// As [`read_route_bytes`].
pub fn read_route_bytes_with(
    bytes: &[u8],
    format: RouteFormat,
    options: &ImportOptions,
) -> Result<Route, ImportError> {
    read(bytes, format, options)
}

fn read(bytes: &[u8], format: RouteFormat, options: &ImportOptions) -> Result<Route, ImportError> {
    if is_blank(bytes) {
        return Err(ImportError::Empty {
            path: PathBuf::new(),
        });
    }
    let select = options.route_name.as_deref();
    match format {
        RouteFormat::GeoJson => geojson::read(bytes, select),
        RouteFormat::Gpx => gpx::read(bytes, select),
        RouteFormat::Rtz => rtz::read(bytes),
    }
}

/// True when the bytes hold nothing but white space (and perhaps a byte-order mark).
fn is_blank(bytes: &[u8]) -> bool {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    bytes.iter().all(u8::is_ascii_whitespace)
}

/// What is wrong with one waypoint ([`ImportError::Waypoint`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WaypointProblem {
    /// A coordinate or element the waypoint needs is missing.
    #[error("it has no {0}")]
    Missing(&'static str),
    /// A value that must be a number is not one (or is not finite).
    #[error("its {what} {text:?} is not a number")]
    NotANumber {
        /// Which value (`lat`, `lon`, `portsideXTD`, …).
        what: &'static str,
        /// The text found.
        text: String,
    },
    /// The latitude is outside −90° to 90°.
    #[error("its latitude {0} is outside -90 to 90")]
    Latitude(f64),
    /// The longitude is outside −180° to 180°.
    #[error("its longitude {0} is outside -180 to 180")]
    Longitude(f64),
    /// A cross-track distance is negative.
    #[error("its {what} is {value} NM: a cross-track distance is 0 or more")]
    NegativeXtd {
        /// Which one (`portsideXTD`, `starboardXTD`).
        what: &'static str,
        /// The value, nautical miles.
        value: f64,
    },
    /// A turn radius is negative.
    #[error("its radius is {value} NM: a turn radius is 0 or more")]
    NegativeRadius {
        /// The value, nautical miles.
        value: f64,
    },
    /// The leg's `geometryType` is neither `Loxodrome` nor `Orthodrome`.
    #[error("its leg geometryType {0:?} is neither Loxodrome nor Orthodrome")]
    Geometry(String),
    /// Two RTZ waypoints have the same `id`.
    #[error("its id {id:?} is also the id of waypoint {first}")]
    DuplicateId {
        /// The id.
        id: String,
        /// 1-based number of the first waypoint with it.
        first: usize,
    },
}

/// A route file that cannot be read, and why. Every message is one sentence naming the file
/// (`<bytes>` for data read with [`read_route_bytes`]).
///
/// The variants split by who is at fault, as the decoder's errors do: the system
/// ([`Io`](Self::Io)), a limit ([`TooLarge`](Self::TooLarge)), a valid but unsupported
/// construct ([`Unsupported`](Self::Unsupported)), the caller's choice of route
/// ([`SeveralRoutes`](Self::SeveralRoutes), [`NoSuchRoute`](Self::NoSuchRoute)), and the file's
/// content (every other variant). For the front ends, every one is a route argument that
/// cannot be used: [`Fault::Option`] ([`Classify`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ImportError {
    /// Reading the file failed (it does not exist, is a directory, cannot be read).
    #[error("cannot read {}: {source}", name(path))]
    Io {
        /// The file.
        path: PathBuf,
        /// The system error.
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`ImportOptions::max_bytes`].
    #[error(
        "{} is {size} bytes, more than the {limit} bytes a route file may have",
        name(path)
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size, bytes (for a stream, the bytes read before giving up).
        size: u64,
        /// The limit, bytes.
        limit: u64,
    },
    /// The file is empty or holds only white space.
    #[error("{} is empty: a route file holds at least two waypoints", name(path))]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// Neither the extension nor the content tells the format.
    #[error(
        "{} is not a route file: its name does not end in .geojson, .json, .gpx or .rtz and its \
         content is neither a JSON object nor XML with a gpx or route root element",
        name(path)
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The bytes are not well-formed JSON or XML (or not UTF-8 text).
    #[error("{} is not well-formed {}{}: {message}", name(path), format.syntax(), at(*line))]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The format it was read as.
        format: RouteFormat,
        /// 1-based line of the fault, when known.
        line: Option<u64>,
        /// What the parser found wrong.
        message: String,
    },
    /// Well-formed, but not a route in the format: wrong root element or geometry, no route.
    #[error("{} is not {} {format} route{}: {reason}", name(path), article(*format), at(*line))]
    NotARoute {
        /// The file.
        path: PathBuf,
        /// The format it was read as.
        format: RouteFormat,
        /// 1-based line, when known.
        line: Option<u64>,
        /// What it is instead.
        reason: String,
    },
    /// A valid construct this reader does not support.
    #[error("{} cannot be read{}: {what}", name(path), at(*line))]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The format it was read as.
        format: RouteFormat,
        /// 1-based line, when known.
        line: Option<u64>,
        /// What is not supported, as a clause (`… is not supported`).
        what: String,
    },
    /// The file holds several routes and no [`ImportOptions::route_name`] chose one.
    #[error(
        "{} holds {} {kind}s where one is expected; choose one by name ({})",
        name(path), names.len(), quoted(names)
    )]
    SeveralRoutes {
        /// The file.
        path: PathBuf,
        /// What the routes are (`rte`, `trk`, `LineString feature`).
        kind: &'static str,
        /// Their names, in file order (empty for one without a name).
        names: Vec<String>,
    },
    /// No route of the file has the name [`ImportOptions::route_name`] asked for.
    #[error(
        "{} has no route named {wanted:?} (its routes are {})",
        name(path),
        quoted(names)
    )]
    NoSuchRoute {
        /// The file.
        path: PathBuf,
        /// The name asked for.
        wanted: String,
        /// The names of its routes, in file order.
        names: Vec<String>,
    },
    /// One waypoint cannot be used.
    #[error("{}: waypoint {number}{}: {problem}", name(path), at(*line))]
    Waypoint {
        /// The file.
        path: PathBuf,
        /// The format it was read as.
        format: RouteFormat,
        /// 1-based number of the waypoint in the route.
        number: usize,
        /// 1-based line of the waypoint, when known (XML formats).
        line: Option<u64>,
        /// What is wrong with it.
        problem: WaypointProblem,
    },
    /// The waypoints read do not make a route (fewer than two).
    #[error("{} is not a usable route: {source}", name(path))]
    Route {
        /// The file.
        path: PathBuf,
        /// Why the route was refused.
        #[source]
        source: RouteError,
    },
}

impl Classify for ImportError {
    /// [`Fault::Option`]: the route given cannot be used, whatever the reason.
    fn fault(&self) -> Fault {
        Fault::Option
    }
}

impl ImportError {
    /// The file the error is about (empty for data read from memory).
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::TooLarge { path, .. }
            | Self::Empty { path }
            | Self::UnknownFormat { path }
            | Self::Syntax { path, .. }
            | Self::NotARoute { path, .. }
            | Self::Unsupported { path, .. }
            | Self::SeveralRoutes { path, .. }
            | Self::NoSuchRoute { path, .. }
            | Self::Waypoint { path, .. }
            | Self::Route { path, .. } => path,
        }
    }

    /// Sets the file of this error.
    #[must_use]
    fn with_path(mut self, file: &Path) -> Self {
        match &mut self {
            Self::Io { path, .. }
            | Self::TooLarge { path, .. }
            | Self::Empty { path }
            | Self::UnknownFormat { path }
            | Self::Syntax { path, .. }
            | Self::NotARoute { path, .. }
            | Self::Unsupported { path, .. }
            | Self::SeveralRoutes { path, .. }
            | Self::NoSuchRoute { path, .. }
            | Self::Waypoint { path, .. }
            | Self::Route { path, .. } => *path = file.to_path_buf(),
        }
        self
    }

    fn syntax(format: RouteFormat, line: Option<u64>, message: impl Into<String>) -> Self {
        Self::Syntax {
            path: PathBuf::new(),
            format,
            line,
            message: message.into(),
        }
    }

    fn not_a_route(format: RouteFormat, line: Option<u64>, reason: impl Into<String>) -> Self {
        Self::NotARoute {
            path: PathBuf::new(),
            format,
            line,
            reason: reason.into(),
        }
    }

    fn unsupported(format: RouteFormat, line: Option<u64>, what: impl Into<String>) -> Self {
        Self::Unsupported {
            path: PathBuf::new(),
            format,
            line,
            what: what.into(),
        }
    }

    fn waypoint(
        format: RouteFormat,
        number: usize,
        line: Option<u64>,
        problem: WaypointProblem,
    ) -> Self {
        Self::Waypoint {
            path: PathBuf::new(),
            format,
            number,
            line,
            problem,
        }
    }
}

/// The file's name as errors show it (`<bytes>` for data without one).
fn name(path: &Path) -> String {
    if path.as_os_str().is_empty() {
        "<bytes>".to_owned()
    } else {
        path.display().to_string()
    }
}

/// `a` or `an`, as the format's name is spoken.
fn article(format: RouteFormat) -> &'static str {
    match format {
        RouteFormat::Rtz => "an",
        RouteFormat::GeoJson | RouteFormat::Gpx => "a",
    }
}

/// ` (line N)`, or nothing.
fn at(line: Option<u64>) -> String {
    line.map_or_else(String::new, |l| format!(" (line {l})"))
}

/// `"a", "b", (unnamed)`.
fn quoted(names: &[String]) -> String {
    let list: Vec<String> = names
        .iter()
        .map(|n| {
            if n.is_empty() {
                "(unnamed)".to_owned()
            } else {
                format!("{n:?}")
            }
        })
        .collect();
    list.join(", ")
}

/// Picks the route to read among `candidates` (name, value) in file order: the one named
/// `wanted`, or the only one.
fn select<T>(
    candidates: Vec<(Option<String>, T)>,
    wanted: Option<&str>,
    kind: &'static str,
) -> Result<(Option<String>, T), ImportError> {
    let names = |c: &[(Option<String>, T)]| -> Vec<String> {
        c.iter()
            .map(|(n, _)| n.clone().unwrap_or_default())
            .collect()
    };
    match wanted {
        Some(wanted) => {
            let all = names(&candidates);
            candidates
                .into_iter()
                .find(|(n, _)| n.as_deref() == Some(wanted))
                .ok_or_else(|| ImportError::NoSuchRoute {
                    path: PathBuf::new(),
                    wanted: wanted.to_owned(),
                    names: all,
                })
        }
        None if candidates.len() > 1 => Err(ImportError::SeveralRoutes {
            path: PathBuf::new(),
            kind,
            names: names(&candidates),
        }),
        // The caller has checked there is at least one; cannot fail otherwise.
        None => candidates
            .into_iter()
            .next()
            .ok_or_else(|| ImportError::Route {
                path: PathBuf::new(),
                source: RouteError::TooFewWaypoints { count: 0 },
            }),
    }
}

/// The trimmed text, or `None` when nothing is left (names and other optional texts of
/// every format).
fn non_empty(text: &str) -> Option<String> {
    let t = text.trim();
    (!t.is_empty()).then(|| t.to_owned())
}

/// A coordinate given as text: a finite number.
fn number(text: &str, what: &'static str) -> Result<f64, WaypointProblem> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(WaypointProblem::NotANumber {
            what,
            text: text.to_owned(),
        }),
    }
}

/// Checks a position is on the earth: latitude −90° to 90°, longitude −180° to 180°.
fn check_position(lon: f64, lat: f64) -> Result<encroute_s57::LonLat, WaypointProblem> {
    if !(-90.0..=90.0).contains(&lat) {
        return Err(WaypointProblem::Latitude(lat));
    }
    if !(-180.0..=180.0).contains(&lon) {
        return Err(WaypointProblem::Longitude(lon));
    }
    Ok(encroute_s57::LonLat::new(lon, lat))
}

/// The route of these waypoints, refused (naming no file yet) when it has fewer than two.
fn route(
    name: Option<String>,
    waypoints: Vec<encroute_check::Waypoint>,
) -> Result<Route, ImportError> {
    Route::new(name, waypoints).map_err(|source| ImportError::Route {
        path: PathBuf::new(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_come_from_the_extension_in_any_case() {
        let f = |p: &str| RouteFormat::from_extension(Path::new(p));
        assert_eq!(f("a.GeoJSON"), Some(RouteFormat::GeoJson));
        assert_eq!(f("a.json"), Some(RouteFormat::GeoJson));
        assert_eq!(f("dir.x/a.GPX"), Some(RouteFormat::Gpx));
        assert_eq!(f("a.rtz"), Some(RouteFormat::Rtz));
        assert_eq!(f("a.xml"), None);
        assert_eq!(f("rtz"), None);
    }

    #[test]
    fn formats_come_from_the_content_otherwise() {
        let s = RouteFormat::sniff;
        assert_eq!(
            s(b"\xEF\xBB\xBF \n{\"type\":1}"),
            Some(RouteFormat::GeoJson)
        );
        assert_eq!(
            s(b"<?xml version=\"1.0\"?>\n<!-- a route -->\n<gpx version=\"1.1\">"),
            Some(RouteFormat::Gpx)
        );
        assert_eq!(
            s(b"<rtz:route xmlns:rtz=\"http://www.cirm.org/RTZ/1/1\">"),
            Some(RouteFormat::Rtz)
        );
        assert_eq!(s(b"<html><body/></html>"), None);
        assert_eq!(s(b"[1, 2]"), None);
        assert_eq!(s(b"<"), None);
        assert_eq!(s(b""), None);
    }

    #[test]
    fn errors_name_the_file_and_are_option_faults() {
        let e = ImportError::TooLarge {
            path: "r.gpx".into(),
            size: 10,
            limit: 5,
        };
        assert_eq!(e.fault(), Fault::Option);
        assert_eq!(
            e.to_string(),
            "r.gpx is 10 bytes, more than the 5 bytes a route file may have"
        );
        let e = ImportError::syntax(RouteFormat::Gpx, Some(3), "oops").with_path(Path::new("a"));
        assert_eq!(e.path(), Path::new("a"));
        assert_eq!(e.to_string(), "a is not well-formed XML (line 3): oops");
    }

    #[test]
    fn numbers_are_finite_and_positions_on_the_earth() {
        assert_eq!(number(" 38.5 ", "lat"), Ok(38.5));
        for bad in ["NaN", "inf", "-infinity", "", "38,5", "1e400"] {
            assert!(number(bad, "lat").is_err(), "{bad}");
        }
        assert_eq!(
            check_position(0.0, 90.5),
            Err(WaypointProblem::Latitude(90.5))
        );
        assert_eq!(
            check_position(-180.5, 0.0),
            Err(WaypointProblem::Longitude(-180.5))
        );
        assert!(check_position(180.0, -90.0).is_ok());
    }
}
