//! `Vessel` and `Grid`: the vessel profile and its navigability grid, with NumPy arrays.

use std::sync::Arc;

use encroute::grid::{
    AreaAction, AreaPolicy, AreaSelector, BlockCause, Cell, Frame, GridError, GridSpec,
    LocalProjection, NavGrid, RuleCosts, ShapeKind, TooLargeKind, VesselProfile,
};
use encroute::no_route;
use encroute::planner::{
    self, Algorithm, Landmarks, LonLat, PlanError, PlanOptions, Planner, SpacePool, MAX_CELLS,
};
use encroute::s57;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyDict};

use crate::field::Field;
use crate::grid_state::{
    reason_from_sentence, reason_from_state, reason_state, ReasonState, SentenceState,
};
use crate::route::{algorithm, metrics_dict, Route};
use crate::{detached, Error};
use encroute::comparison::Comparison;

/// The most landmarks `Grid.with_landmarks` computes: each costs two sweeps of the water and
/// 8 bytes per cell, and the bound gains little beyond a dozen or so.
const MAX_LANDMARKS: i64 = 16;

/// A vessel: draft, clearances and the rules it sails by. Lengths in metres.
#[pyclass(module = "encroute", frozen, eq, from_py_object)]
#[derive(Clone, PartialEq)]
pub(crate) struct Vessel {
    pub(crate) profile: VesselProfile,
}

/// The area policy of `avoid`, `allow` and `prefer` (class acronyms or `RESTRN=N`; `prefer`
/// also `"routes"`); a selector in two lists is refused.
fn area_policy(avoid: &[String], allow: &[String], prefer: &[String]) -> Result<AreaPolicy, Error> {
    let sel = |s: &String| {
        s.parse::<AreaSelector>()
            .map_err(|e| Error::Option(e.to_string()))
    };
    let mut seen: Vec<AreaSelector> = Vec::new();
    let mut once = |s: AreaSelector| {
        if seen.contains(&s) {
            return Err(Error::Option(format!(
                "{s} is given in two of avoid_areas, allow_areas and prefer_areas; give it once"
            )));
        }
        seen.push(s);
        Ok(s)
    };
    let mut p = AreaPolicy::new();
    for s in avoid {
        p = p.avoid(once(sel(s)?)?);
    }
    for s in allow {
        p = p.allow(once(sel(s)?)?);
    }
    for s in prefer {
        if s.trim().eq_ignore_ascii_case("routes") {
            p = p.prefer_routes();
            continue;
        }
        p = match once(sel(s)?)? {
            AreaSelector::Class(c) => p.prefer(c).map_err(|e| Error::Option(e.to_string()))?,
            other => {
                return Err(Error::Option(format!(
                    "{other} cannot be preferred: only the charted routes can"
                )))
            }
        };
    }
    Ok(p)
}

/// A list of strings as Python prints it: `['MARCUL', 'RESTRN=8']`.
fn py_list(items: &[String]) -> String {
    let quoted: Vec<String> = items.iter().map(|s| format!("'{s}'")).collect();
    format!("[{}]", quoted.join(", "))
}

/// The overrides of `p` that do `what` ("avoid", "allow" or "prefer"), as given.
fn overrides_of(p: &AreaPolicy, what: &str) -> Vec<String> {
    p.overrides()
        .iter()
        .filter(|(_, a)| match a {
            AreaAction::Block => what == "avoid",
            AreaAction::Factor(x) if *x == 1.0 => what == "allow",
            AreaAction::Factor(_) => what == "prefer",
        })
        .map(|(s, _)| s.to_string())
        .collect()
}

fn length(name: &str, v: f64) -> Result<f64, Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::Option(format!(
            "{name} must be a finite, non-negative number of metres, not {v}"
        )))
    }
}

#[pymethods]
impl Vessel {
    /// A vessel of `draft` metres keeping `ukc` metres under the keel and `clearance` metres
    /// from every danger; with `air_draft`, bridges and overhead cables lower than that block.
    /// `unknown_depth_dangerous`: whether depths the chart does not give block.
    /// `avoid_areas`, `allow_areas`, `prefer_areas`: overrides of the area policy (S-57 class
    /// acronyms or `"RESTRN=N"`; `prefer_areas` also `"routes"`). `zoc_margin`: raise the
    /// safety depth by each zone of confidence's depth uncertainty. `comfort`: comfort
    /// distance in metres. `turn_radius`: the radius of the wheel-over arc at each waypoint of
    /// a smoothed route, metres, kept in free water (0: corners).
    #[new]
    #[pyo3(signature = (draft, ukc = 0.0, clearance = 0.0, air_draft = None, *,
                        unknown_depth_dangerous = true, avoid_areas = None,
                        allow_areas = None, prefer_areas = None,
                        zoc_margin = false, comfort = 0.0, turn_radius = 0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        draft: f64,
        ukc: f64,
        clearance: f64,
        air_draft: Option<f64>,
        unknown_depth_dangerous: bool,
        avoid_areas: Option<Vec<String>>,
        allow_areas: Option<Vec<String>>,
        prefer_areas: Option<Vec<String>>,
        zoc_margin: bool,
        comfort: f64,
        turn_radius: f64,
    ) -> PyResult<Self> {
        let areas = area_policy(
            &avoid_areas.unwrap_or_default(),
            &allow_areas.unwrap_or_default(),
            &prefer_areas.unwrap_or_default(),
        )?;
        let mut profile = VesselProfile::new(length("draft", draft)?)
            .with_ukc(length("ukc", ukc)?)
            .with_clearance(length("clearance", clearance)?);
        if let Some(a) = air_draft {
            profile = profile.with_air_draft(length("air_draft", a)?);
        }
        profile.unknown_depth_dangerous = unknown_depth_dangerous;
        profile.areas = areas;
        profile.zoc_margin = zoc_margin;
        profile.comfort = length("comfort", comfort)?;
        profile.turn_radius = length("turn_radius", turn_radius)?;
        Ok(Self { profile })
    }

    /// Maximum draft, metres.
    #[getter]
    fn draft(&self) -> f64 {
        self.profile.draft
    }

    /// Under-keel clearance, metres.
    #[getter]
    fn ukc(&self) -> f64 {
        self.profile.ukc
    }

    /// Hazard clearance, metres.
    #[getter]
    fn clearance(&self) -> f64 {
        self.profile.clearance
    }

    /// Air draft, metres, or `None`.
    #[getter]
    fn air_draft(&self) -> Option<f64> {
        self.profile.air_draft
    }

    /// Whether depths the chart does not give block.
    #[getter]
    fn unknown_depth_dangerous(&self) -> bool {
        self.profile.unknown_depth_dangerous
    }

    /// The area classes and RESTRN values kept out of beyond the defaults.
    #[getter]
    fn avoid_areas(&self) -> Vec<String> {
        overrides_of(&self.profile.areas, "avoid")
    }

    /// The area classes and RESTRN values let through as open water.
    #[getter]
    fn allow_areas(&self) -> Vec<String> {
        overrides_of(&self.profile.areas, "allow")
    }

    /// The charted route classes preferred.
    #[getter]
    fn prefer_areas(&self) -> Vec<String> {
        overrides_of(&self.profile.areas, "prefer")
    }

    /// Whether the zone-of-confidence margin is kept.
    #[getter]
    fn zoc_margin(&self) -> bool {
        self.profile.zoc_margin
    }

    /// Comfort distance, metres (0 = none).
    #[getter]
    fn comfort(&self) -> f64 {
        self.profile.comfort
    }

    /// Turn radius, metres (0 = none).
    #[getter]
    fn turn_radius(&self) -> f64 {
        self.profile.turn_radius
    }

    /// The safety depth: draft + under-keel clearance, metres.
    #[getter]
    fn safety_depth(&self) -> f64 {
        self.profile.safety_depth()
    }

    #[allow(clippy::type_complexity)]
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<((f64, f64, f64, Option<f64>), Bound<'py, PyDict>)> {
        let kw = PyDict::new(py);
        kw.set_item(
            "unknown_depth_dangerous",
            self.profile.unknown_depth_dangerous,
        )?;
        kw.set_item("avoid_areas", self.avoid_areas())?;
        kw.set_item("allow_areas", self.allow_areas())?;
        kw.set_item("prefer_areas", self.prefer_areas())?;
        kw.set_item("zoc_margin", self.profile.zoc_margin)?;
        kw.set_item("comfort", self.profile.comfort)?;
        kw.set_item("turn_radius", self.profile.turn_radius)?;
        Ok((
            (
                self.profile.draft,
                self.profile.ukc,
                self.profile.clearance,
                self.profile.air_draft,
            ),
            kw,
        ))
    }

    fn __repr__(&self) -> String {
        let p = &self.profile;
        let air = p
            .air_draft
            .map_or_else(|| "None".to_string(), |a| format!("{a}"));
        format!(
            "Vessel(draft={}, ukc={}, clearance={}, air_draft={air}, \
             unknown_depth_dangerous={}, avoid_areas={}, allow_areas={}, \
             prefer_areas={}, zoc_margin={}, comfort={}{turn})",
            p.draft,
            p.ukc,
            p.clearance,
            if p.unknown_depth_dangerous {
                "True"
            } else {
                "False"
            },
            py_list(&self.avoid_areas()),
            py_list(&self.allow_areas()),
            py_list(&self.prefer_areas()),
            if p.zoc_margin { "True" } else { "False" },
            p.comfort,
            turn = if p.turn_radius > 0.0 {
                format!(", turn_radius={}", p.turn_radius)
            } else {
                String::new()
            }
        )
    }
}

/// How many routes' search buffers a grid keeps for the next routes (one per thread planning
/// on it at once; a buffer holds 12–14 bytes per cell).
const SPACES: usize = 2;

/// A navigability grid for one vessel: NumPy arrays, the geo-transform and planning.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Grid {
    pub(crate) grid: Arc<NavGrid>,
    pub(crate) chart: Option<Arc<s57::Chart>>,
    pub(crate) vessel: Option<VesselProfile>,
    /// The spec the grid was built with from `chart` (`Chart.grid`): with it, why no route
    /// exists is checked on a grid built for the vessel values that open the way.
    pub(crate) spec: Option<GridSpec>,
    /// Landmark fields that speed up the `"fast"` search (`Grid.with_landmarks`).
    pub(crate) landmarks: Option<Arc<Landmarks>>,
    /// Search buffers of earlier routes, reused (see [`Grid::planner`]).
    spaces: Arc<SpacePool>,
    blocked: PyOnceLock<Py<PyArray2<bool>>>,
    weights: PyOnceLock<Py<PyArray2<f32>>>,
}

impl Grid {
    pub(crate) fn new(
        grid: NavGrid,
        chart: Option<Arc<s57::Chart>>,
        vessel: Option<VesselProfile>,
    ) -> Self {
        Self {
            grid: Arc::new(grid),
            chart,
            vessel,
            spec: None,
            landmarks: None,
            spaces: Arc::new(SpacePool::new(SPACES)),
            blocked: PyOnceLock::new(),
            weights: PyOnceLock::new(),
        }
    }

    /// The same grid, built from its chart with `spec`.
    pub(crate) fn with_spec(mut self, spec: GridSpec) -> Self {
        self.spec = Some(spec);
        self
    }

    /// `e` explained when it says the endpoints are in separate waters (for a grid that knows
    /// its vessel), and checked on grids built for the opening when the grid knows its chart
    /// and spec ([`encroute::no_route`]).
    fn explained(
        e: PlanError,
        grid: &NavGrid,
        chart: Option<&s57::Chart>,
        vessel: Option<&VesselProfile>,
        spec: Option<&GridSpec>,
        options: &PlanOptions,
    ) -> PlanError {
        let Some(vessel) = vessel else {
            return e;
        };
        match (chart, spec) {
            (Some(chart), Some(spec)) => {
                let charts = [chart];
                let rebuild = no_route::Rebuild {
                    charts: &charts,
                    spec,
                };
                no_route::explained(e, grid, vessel, Some(rebuild), options)
            }
            _ => no_route::explained(e, grid, vessel, None, options),
        }
    }

    fn shape(&self) -> [usize; 2] {
        [self.grid.height() as usize, self.grid.width() as usize]
    }

    /// A planner on `grid` (this grid's, moved into a GIL-free closure) with this grid's
    /// landmark fields, if any, and search buffers from `spaces` (give them back with
    /// [`SpacePool::give_back`]).
    fn planner<'g>(
        grid: &'g NavGrid,
        landmarks: Option<Arc<Landmarks>>,
        spaces: &SpacePool,
    ) -> Planner<'g> {
        let planner = spaces.planner(grid);
        match landmarks {
            Some(l) => planner.with_landmark_fields(l),
            None => planner,
        }
    }
}

/// A read-only 2-D array over `data` (moved, not copied) with the grid's shape.
fn readonly_2d<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: [usize; 2],
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let a = PyArray1::from_vec(py, data).reshape(shape)?;
    let kw = PyDict::new(py);
    kw.set_item("write", false)?;
    a.call_method("setflags", (), Some(&kw))?;
    Ok(a)
}

/// The options of `plan` and `plan_many`: the paper's settings for `algorithm`, with the
/// caller's `smooth`, `weights` and `snap`.
fn plan_options(
    algorithm: &str,
    smooth: Option<bool>,
    weights: Option<bool>,
    snap: Option<f64>,
) -> Result<PlanOptions, Error> {
    let mut options = PlanOptions::new(crate::route::algorithm(algorithm)?);
    if let Some(s) = smooth {
        options.smooth = s;
    }
    if let Some(w) = weights {
        options.weights = w;
    }
    options.snap = snap;
    Ok(options)
}

/// `(lat, lon)` → [`LonLat`].
pub(crate) fn lonlat(p: (f64, f64)) -> LonLat {
    LonLat::new(p.1, p.0)
}

/// The frame of a grid given by the caller: metric cells with the north-west corner at
/// `origin`, or degree cells.
fn user_frame(
    cell_size_m: Option<f64>,
    cell_deg: Option<f64>,
    origin: (f64, f64),
) -> Result<Frame, Error> {
    let (lat, lon) = origin;
    if !(lat.is_finite() && lon.is_finite() && (-90.0..=90.0).contains(&lat)) {
        return Err(Error::Option(format!(
            "origin must be a (lat, lon) position in degrees, not ({lat}, {lon})"
        )));
    }
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(Error::Option(format!(
                "{name} must be a positive number, not {v}"
            )))
        }
    };
    match (cell_size_m, cell_deg) {
        (Some(_), Some(_)) => Err(Error::Option(
            "give cell_size_m or cell_deg, not both".into(),
        )),
        (None, None) => Err(Error::Option(
            "give the cell size: cell_size_m (metres) or cell_deg (degrees)".into(),
        )),
        (Some(m), None) => Ok(Frame::Metric {
            projection: LocalProjection::new(lon, lat),
            x0: 0.0,
            y0: 0.0,
            size: positive("cell_size_m", m)?,
        }),
        (None, Some(d)) => {
            let d = positive("cell_deg", d)?;
            Ok(Frame::Degrees {
                west: lon,
                north: lat,
                dlon: d,
                dlat: d,
            })
        }
    }
}

/// The frame as a tuple for pickling.
fn frame_state(frame: &Frame) -> (String, Vec<f64>) {
    match *frame {
        Frame::Degrees {
            west,
            north,
            dlon,
            dlat,
        } => ("degrees".into(), vec![west, north, dlon, dlat]),
        Frame::Metric {
            projection,
            x0,
            y0,
            size,
        } => {
            let (lon0, lat0) = projection.origin();
            ("metric".into(), vec![lon0, lat0, x0, y0, size])
        }
    }
}

fn frame_from_state(kind: &str, v: &[f64]) -> Result<Frame, Error> {
    match (kind, v) {
        ("degrees", &[west, north, dlon, dlat]) => Ok(Frame::Degrees {
            west,
            north,
            dlon,
            dlat,
        }),
        ("metric", &[lon0, lat0, x0, y0, size]) => Ok(Frame::Metric {
            projection: LocalProjection::new(lon0, lat0),
            x0,
            y0,
            size,
        }),
        _ => Err(Error::Option("not a pickled encroute.Grid frame".into())),
    }
}

/// The version of [`GridState`] that this encroute writes; it also reads version 2.
const GRID_STATE_VERSION: u32 = 3;

/// The pickled form of a grid (version 3): version, frame, `(width, height)`, mask (one byte
/// per cell), reason index per cell (`u32` little-endian, 0 = none), reasons (a list of
/// [`ReasonState`]; version 2: of [`SentenceState`]), vessel, and the caller's own weights
/// (`f32` little-endian per cell) or `None` for the paper's.
/// The rules' costs of a pickled grid (the second argument of `Grid._restore`, absent from
/// pickles of versions 2 and 3): cost factors and lane directions, `f32` little-endian per
/// cell (NaN outside lanes), each `None` when the grid has none.
type RulesState = (Option<Py<PyBytes>>, Option<Py<PyBytes>>);

type GridState = (
    u32,
    (String, Vec<f64>),
    (u32, u32),
    Py<PyBytes>,
    Py<PyBytes>,
    Py<PyAny>,
    Option<Vessel>,
    Option<Py<PyBytes>>,
);

#[pymethods]
impl Grid {
    /// A grid from a boolean mask (True = blocked), rows × columns with row 0 along the north
    /// edge: square cells of `cell_size_m` metres (a local transverse Mercator frame whose
    /// north-west corner is `origin = (lat, lon)`), or cells of `cell_deg` degrees with the
    /// north-west corner at `origin`. Without `weights` the cells get the paper's safety
    /// weights (eq. 1) computed from the mask; `weights`, an array of the mask's shape, gives
    /// the cells their own weights instead (e.g. a robot's cost map). The planners price a
    /// move by its length times the weight of the cell it enters, so every free cell needs a
    /// finite weight of at least 1 (a `GridError` names the row and column of the first that
    /// has not); blocked cells stay blocked whatever their weight (`weights` shows `inf`).
    #[staticmethod]
    #[pyo3(signature = (blocked, cell_size_m = None, *, cell_deg = None, origin = (0.0, 0.0), weights = None))]
    fn from_arrays(
        py: Python<'_>,
        blocked: &Bound<'_, PyAny>,
        cell_size_m: Option<f64>,
        cell_deg: Option<f64>,
        origin: (f64, f64),
        weights: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let frame = user_frame(cell_size_m, cell_deg, origin)?;
        let np = py.import("numpy")?;
        let kw = PyDict::new(py);
        kw.set_item("dtype", np.getattr("bool_")?)?;
        let mask = np
            .call_method("ascontiguousarray", (blocked,), Some(&kw))?
            .cast_into::<numpy::PyArrayDyn<bool>>()
            .map_err(PyErr::from)?;
        if mask.ndim() != 2 {
            return Err(Error::from(GridError::Shape {
                kind: ShapeKind::MaskDimensions { ndim: mask.ndim() },
            })
            .into());
        }
        let (h, w) = (mask.shape()[0], mask.shape()[1]);
        let (Ok(h32), Ok(w32)) = (u32::try_from(h), u32::try_from(w)) else {
            return Err(Error::from(GridError::TooLarge {
                kind: TooLargeKind::Mask { rows: h, cols: w },
            })
            .into());
        };
        let cells: Vec<bool> = mask.readonly().as_slice().map_err(PyErr::from)?.to_vec();
        let given: Option<Vec<f32>> = match weights {
            None => None,
            Some(wts) => {
                let kw = PyDict::new(py);
                kw.set_item("dtype", np.getattr("float32")?)?;
                let a = np
                    .call_method("ascontiguousarray", (wts,), Some(&kw))?
                    .cast_into::<numpy::PyArrayDyn<f32>>()
                    .map_err(PyErr::from)?;
                if a.shape() != [h, w] {
                    return Err(Error::from(GridError::Shape {
                        kind: ShapeKind::WeightsShape {
                            shape: a.shape().to_vec(),
                            mask: [h, w],
                        },
                    })
                    .into());
                }
                Some(a.readonly().as_slice().map_err(PyErr::from)?.to_vec())
            }
        };
        let grid = detached(py, move || {
            let grid = NavGrid::from_mask(frame, w32, h32, &cells)?;
            Ok(match given {
                Some(weights) => grid.with_weights(weights)?,
                None => grid,
            })
        })?;
        Ok(Self::new(grid, None, None))
    }

    /// `(rows, cols)`.
    #[getter(shape)]
    fn py_shape(&self) -> (usize, usize) {
        let [h, w] = self.shape();
        (h, w)
    }

    /// Number of columns.
    #[getter]
    fn width(&self) -> u32 {
        self.grid.width()
    }

    /// Number of rows.
    #[getter]
    fn height(&self) -> u32 {
        self.grid.height()
    }

    /// The blocked mask, rows × columns, `True` = non-navigable (read-only, made once).
    #[getter]
    fn blocked<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        let a = self.blocked.get_or_try_init(py, || -> PyResult<_> {
            let grid = Arc::clone(&self.grid);
            let mask = detached(py, move || {
                Ok(grid.blocked_mask().into_iter().map(|b| b != 0).collect())
            })?;
            Ok(readonly_2d(py, mask, self.shape())?.unbind())
        })?;
        Ok(a.bind(py).clone())
    }

    /// The weights the planners price moves with, rows × columns, `inf` for blocked cells
    /// (read-only, made once): the paper's safety weights (eq. 1), or the weights given to
    /// `from_arrays`.
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let a = self.weights.get_or_try_init(py, || -> PyResult<_> {
            let grid = Arc::clone(&self.grid);
            let w = detached(py, move || Ok(grid.weights()))?;
            Ok(readonly_2d(py, w, self.shape())?.unbind())
        })?;
        Ok(a.bind(py).clone())
    }

    /// The number of blocked 8-neighbours of each cell (outside counts as blocked).
    #[getter]
    fn neighbour_counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let grid = Arc::clone(&self.grid);
        let n = detached(py, move || Ok(grid.neighbour_counts()))?;
        readonly_2d(py, n, self.shape())
    }

    /// Number of blocked cells.
    #[getter]
    fn blocked_count(&self) -> usize {
        self.grid.blocked_count()
    }

    /// The GDAL-style geo-transform `(x_west, dx, 0, y_north, 0, -dy)` in the grid's CRS.
    #[getter]
    fn geo_transform(&self) -> (f64, f64, f64, f64, f64, f64) {
        let t = self.grid.geo_transform();
        (t[0], t[1], t[2], t[3], t[4], t[5])
    }

    /// The CRS of the geo-transform as a PROJ string.
    #[getter]
    fn crs(&self) -> String {
        self.grid.crs_proj4()
    }

    /// Cell width and height in metres.
    #[getter]
    fn cell_size_m(&self) -> (f64, f64) {
        self.grid.cell_size_m()
    }

    /// How cells map to the earth: `{"kind": "degrees", "west", "north", "dlon", "dlat"}` or
    /// `{"kind": "metric", "lon0", "lat0", "x0", "y0", "size"}`.
    #[getter]
    fn frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (kind, v) = frame_state(self.grid.frame());
        let names: &[&str] = if kind == "degrees" {
            &["west", "north", "dlon", "dlat"]
        } else {
            &["lon0", "lat0", "x0", "y0", "size"]
        };
        let d = PyDict::new(py);
        d.set_item("kind", kind)?;
        for (n, x) in names.iter().zip(v) {
            d.set_item(n, x)?;
        }
        Ok(d)
    }

    /// The vessel the grid was built for, `None` for a grid from arrays.
    #[getter]
    fn vessel(&self) -> Option<Vessel> {
        self.vessel.clone().map(|profile| Vessel { profile })
    }

    /// Writes a rosbag2 bag (MCAP, CDR) to the directory `dir` (new or empty) with `/grid`
    /// (nav_msgs/msg/OccupancyGrid in a local ENU frame named `frame_id`, at `origin`
    /// `(lat, lon)`, default the centre of the grid's projection); with `tf_parent`,
    /// `/tf_static` from that frame to the ENU frame (identity). `stamp`: seconds since 1970 or
    /// RFC 3339 (default now). A grid in degrees is refused (`ExportError`).
    #[pyo3(signature = (dir, *, frame_id = "map", origin = None, stamp = None, tf_parent = None))]
    fn write_ros2_bag<'py>(
        &self,
        py: Python<'py>,
        dir: std::path::PathBuf,
        frame_id: &str,
        origin: Option<(f64, f64)>,
        stamp: Option<Bound<'py, PyAny>>,
        tf_parent: Option<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options =
            crate::ros2::options(frame_id.to_string(), origin, stamp.as_ref(), tf_parent)?;
        crate::ros2::write(py, dir, None, Some(Arc::clone(&self.grid)), options)
    }

    /// The `(row, col)` of the cell holding a position, or `None` outside the grid.
    fn cell_of(&self, lat: f64, lon: f64) -> Option<(u32, u32)> {
        self.grid
            .cell_of(LonLat::new(lon, lat))
            .map(|c| (c.row, c.col))
    }

    /// The `(lat, lon)` of a cell's centre.
    fn center_of(&self, row: u32, col: u32) -> PyResult<(f64, f64)> {
        let cell = Cell::new(row, col);
        self.grid.index(cell).ok_or_else(|| {
            PyIndexError::new_err(format!(
                "cell ({row}, {col}) is outside the grid of {} × {} cells",
                self.grid.height(),
                self.grid.width()
            ))
        })?;
        let p = self.grid.center_of(cell);
        Ok((p.lat, p.lon))
    }

    /// Why a cell is blocked (e.g. `"land (LNDARE, RCID 12 in US4MD81M)"`), or `None`.
    fn reason(&self, row: u32, col: u32) -> PyResult<Option<String>> {
        let i = self.grid.index(Cell::new(row, col)).ok_or_else(|| {
            PyIndexError::new_err(format!("cell ({row}, {col}) is outside the grid"))
        })?;
        Ok(self.grid.reason(i).map(ToString::to_string))
    }

    /// Plans a route from `start` to `goal`, both `(lat, lon)`. `algorithm`: one of
    /// `ALGORITHMS` (`"dijkstra"`, `"astar"`, `"improved-astar"`, `"theta-star"`, and
    /// `"fast"`: an exact search with the cost of a weighted Dijkstra in far fewer steps,
    /// fewer still on a grid from `with_landmarks`); `smooth` and `weights` default to the
    /// paper's settings for it (on for `"improved-astar"`, `"theta-star"` and `"fast"`);
    /// `snap` moves a blocked endpoint to navigable water at most that many metres away.
    #[pyo3(signature = (start, goal, algorithm = "improved-astar", *, smooth = None, weights = None, snap = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature: each keyword is an argument
    fn plan(
        &self,
        py: Python<'_>,
        start: (f64, f64),
        goal: (f64, f64),
        algorithm: &str,
        smooth: Option<bool>,
        weights: Option<bool>,
        snap: Option<f64>,
    ) -> PyResult<Route> {
        let options = plan_options(algorithm, smooth, weights, snap)?;
        let grid = Arc::clone(&self.grid);
        let landmarks = self.landmarks.clone();
        let spaces = Arc::clone(&self.spaces);
        let (chart, vessel, spec) = (self.chart.clone(), self.vessel.clone(), self.spec);
        let route = detached(py, move || {
            let mut planner = Self::planner(&grid, landmarks, &spaces);
            let route = planner.plan(lonlat(start), lonlat(goal), &options);
            spaces.give_back(planner);
            route.map_err(|e| {
                let why = Self::explained(
                    e,
                    &grid,
                    chart.as_deref(),
                    vessel.as_ref(),
                    spec.as_ref(),
                    &options,
                );
                Error::from(why)
            })
        })?;
        Ok(Route::new(
            route,
            Arc::clone(&self.grid),
            self.chart.clone(),
            self.vessel.clone(),
        ))
    }

    /// Plans a route for each row of `pairs` at once, with the GIL released, on all cores
    /// (rayon's pool) or on `threads` threads, and returns one record per row, in order: dicts
    /// with the keys of `PLAN_MANY_COLUMNS` (always all of them, in that order), ready for
    /// `pandas.DataFrame(records)`.
    ///
    /// `pairs`: an iterable of rows, each a mapping with `from_lat`, `from_lon`, `to_lat`,
    /// `to_lon` and optionally `id` (e.g. `df.to_dict("records")`), or a sequence
    /// `(id, from_lat, from_lon, to_lat, to_lon)`; a pandas DataFrame with those columns is
    /// read as its records. A row without an `id` gets its position (0 = the first).
    /// `algorithm`, `smooth`, `weights` and `snap` are those of `plan`.
    ///
    /// Errors are values, one per pair, not exceptions: the record of a pair that `plan`
    /// would refuse has `error` (the message `plan` would raise), `kind` (the name of the
    /// exception class, e.g. `"EndpointError"`) and `exit` (the command line's exit code for
    /// it), and `None` for the metrics and `waypoints`; a row that cannot be read (a key
    /// missing, not a number, a latitude beyond ±90°) is an `"OptionError"` record. A
    /// successful record has the metrics of `Route.metrics`, `waypoints` as `(lat, lon)`
    /// and `None` for `error`, `kind` and `exit`. Raises `TypeError` for a `pairs` that is not
    /// iterable and `OptionError` for an unknown algorithm or `threads` below 1.
    #[pyo3(signature = (pairs, algorithm = "improved-astar", *, smooth = None, weights = None, snap = None, threads = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature: each keyword is an argument
    fn plan_many<'py>(
        &self,
        py: Python<'py>,
        pairs: &Bound<'py, PyAny>,
        algorithm: &str,
        smooth: Option<bool>,
        weights: Option<bool>,
        snap: Option<f64>,
        threads: Option<i64>,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let options = plan_options(algorithm, smooth, weights, snap)?;
        crate::many::plan_many(self, py, pairs, options, threads)
    }

    /// The paper's Table 1: one row per algorithm (default: all of `ALGORITHMS`, each with
    /// the paper's settings) as a list of dicts, ready for `pandas.DataFrame`.
    #[pyo3(signature = (start, goal, algorithms = None, *, snap = None))]
    fn compare<'py>(
        &self,
        py: Python<'py>,
        start: (f64, f64),
        goal: (f64, f64),
        algorithms: Option<Vec<String>>,
        snap: Option<f64>,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let algorithms: Vec<Algorithm> = match algorithms {
            None => Algorithm::ALL.to_vec(),
            Some(names) => names
                .iter()
                .map(|n| algorithm(n))
                .collect::<Result<_, _>>()?,
        };
        let rows: Vec<PlanOptions> = algorithms
            .into_iter()
            .map(|a| PlanOptions {
                snap,
                ..PlanOptions::new(a)
            })
            .collect();
        let grid = Arc::clone(&self.grid);
        let landmarks = self.landmarks.clone();
        let spaces = Arc::clone(&self.spaces);
        let table = detached(py, move || {
            // Comparison::plan with this grid's landmarks: one planner, the rows in order.
            let mut planner = Self::planner(&grid, landmarks, &spaces);
            let rows = rows
                .iter()
                .map(|o| planner.plan(lonlat(start), lonlat(goal), o))
                .collect::<Result<_, PlanError>>();
            spaces.give_back(planner);
            Ok(Comparison { rows: rows? })
        })?;
        table
            .reports()
            .iter()
            .map(|report| metrics_dict(py, report))
            .collect()
    }

    /// The optimal cost to `goal` (`(lat, lon)`) from every cell that can reach it, computed
    /// once (one backward Dijkstra sweep of the water; 5 bytes per cell kept), from which
    /// `Field.route_from` reads the optimal route from any start: for a vessel put off its
    /// track, or many vessels bound for one harbour. `weights` (default on: the paper's
    /// safety weights) and `smooth` (default on) are those of `plan`; the routes report the
    /// algorithm `"dijkstra"`, whose cost they have. `snap` moves a blocked goal, and later
    /// each blocked start, to navigable water at most that many metres away. Raises as
    /// `plan` does for the goal: `EndpointError` outside the grid or on a non-navigable cell.
    #[pyo3(signature = (goal, *, weights = None, smooth = None, snap = None))]
    fn field_to(
        &self,
        py: Python<'_>,
        goal: (f64, f64),
        weights: Option<bool>,
        smooth: Option<bool>,
        snap: Option<f64>,
    ) -> PyResult<Field> {
        let options = PlanOptions {
            algorithm: Algorithm::Dijkstra,
            weights: weights.unwrap_or(true),
            smooth: smooth.unwrap_or(true),
            snap,
        };
        let grid = Arc::clone(&self.grid);
        let field = detached(py, move || {
            Ok(planner::Field::new(grid, lonlat(goal), &options)?)
        })?;
        Ok(Field::new(
            field,
            Arc::clone(&self.grid),
            self.chart.clone(),
            self.vessel.clone(),
        ))
    }

    /// This grid (the same cells, chart and vessel, shared, not copied) with `k` landmarks
    /// (1 to 16) and their cost fields, computed for the cost model with (`weights`, the
    /// default) or without the safety weights: every later `plan` and `compare` with
    /// `"fast"` and the same `weights` uses them as a lower bound, for the same optimal cost
    /// with fewer cells expanded. Costs 2 Dijkstra sweeps of the water and 8 bytes per cell
    /// per landmark, once; worth it for a grid that plans many routes. Landmarks are not
    /// pickled: a grid restored by pickle has none.
    #[pyo3(signature = (k, weights = true))]
    fn with_landmarks(&self, py: Python<'_>, k: i64, weights: bool) -> PyResult<Self> {
        if !(1..=MAX_LANDMARKS).contains(&k) {
            return Err(Error::Option(format!(
                "the number of landmarks must be between 1 and {MAX_LANDMARKS}, not {k}"
            ))
            .into());
        }
        if self.grid.len() > MAX_CELLS {
            return Err(Error::from(PlanError::TooLarge {
                cells: self.grid.len(),
                max: MAX_CELLS,
            })
            .into());
        }
        let k = k as usize; // 1 to MAX_LANDMARKS
        let grid = Arc::clone(&self.grid);
        let landmarks = detached(py, move || Ok(Landmarks::new(&grid, k, weights)))?;
        Ok(Self {
            grid: Arc::clone(&self.grid),
            chart: self.chart.clone(),
            vessel: self.vessel.clone(),
            spec: self.spec,
            landmarks: Some(Arc::new(landmarks)),
            spaces: Arc::new(SpacePool::new(SPACES)),
            blocked: PyOnceLock::new(),
            weights: PyOnceLock::new(),
        })
    }

    /// The landmarks of `with_landmarks` as the `(lat, lon)` of their cells' centres, or
    /// `None` for a grid without them.
    #[getter]
    fn landmarks(&self) -> Option<Vec<(f64, f64)>> {
        self.landmarks.as_ref().map(|l| {
            l.cells()
                .iter()
                .map(|&i| {
                    let p = self.grid.center_of(self.grid.cell(i));
                    (p.lat, p.lon)
                })
                .collect()
        })
    }

    /// Bytes the landmark fields keep (8 per cell per landmark), 0 without landmarks.
    #[getter]
    fn landmark_bytes(&self) -> usize {
        self.landmarks.as_ref().map_or(0, |l| l.memory_bytes())
    }

    /// The pickled form: frame, shape, mask, reasons, vessel and custom weights (not the
    /// chart, nor the landmarks of `with_landmarks`: a restored grid has none).
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (GridState, RulesState))> {
        let py = slf.py();
        let this = slf.get();
        let g = &this.grid;
        let mask = g.blocked_mask();
        let reason_of: Vec<u8> = g
            .reason_indices()
            .iter()
            .flat_map(|k| k.to_le_bytes())
            .collect();
        let reasons: Vec<ReasonState> = g
            .reasons()
            .iter()
            .map(reason_state)
            .collect::<Result<_, _>>()?;
        let custom = g.custom_weights().map(|w| {
            let bytes: Vec<u8> = w.iter().flat_map(|x| x.to_le_bytes()).collect();
            PyBytes::new(py, &bytes).unbind()
        });
        let state: GridState = (
            GRID_STATE_VERSION,
            frame_state(g.frame()),
            (g.width(), g.height()),
            PyBytes::new(py, &mask).unbind(),
            PyBytes::new(py, &reason_of).unbind(),
            reasons.into_pyobject(py)?.into_any().unbind(),
            this.vessel.clone().map(|profile| Vessel { profile }),
            custom,
        );
        let f32s = |v: &[f32]| {
            let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
            PyBytes::new(py, &bytes).unbind()
        };
        let costs = g.rule_costs();
        let rules: RulesState = (
            costs.factors().map(f32s),
            costs.lane_directions().as_deref().map(f32s),
        );
        let restore = slf.get_type().getattr("_restore")?;
        Ok((restore, (state, rules)))
    }

    /// Rebuilds a grid from its pickled form (used by pickle).
    #[staticmethod]
    #[pyo3(signature = (state, rules = None))]
    fn _restore(py: Python<'_>, state: GridState, rules: Option<RulesState>) -> PyResult<Self> {
        let (version, (kind, values), (w, h), mask, reason_of, reasons, vessel, custom) = state;
        let reasons: Vec<BlockCause> = match version {
            GRID_STATE_VERSION => reasons
                .extract::<Vec<ReasonState>>(py)?
                .into_iter()
                .map(reason_from_state)
                .collect::<Result<_, _>>()?,
            2 => {
                let air_draft = vessel.as_ref().and_then(|v| v.profile.air_draft);
                reasons
                    .extract::<Vec<SentenceState>>(py)?
                    .into_iter()
                    .map(|r| reason_from_sentence(r, air_draft))
                    .collect::<Result<_, _>>()?
            }
            _ => {
                return Err(Error::Option(format!(
                    "a pickled encroute.Grid of version {version}; this encroute reads versions \
                     2 and {GRID_STATE_VERSION}"
                ))
                .into())
            }
        };
        let f32s = |b: Py<PyBytes>| -> Vec<f32> {
            b.as_bytes(py)
                .chunks_exact(4)
                .map(|c| <[u8; 4]>::try_from(c).map_or(f32::NAN, f32::from_le_bytes))
                .collect()
        };
        let custom: Option<Vec<f32>> = custom.map(f32s);
        let (factors, lanes) = rules.unwrap_or((None, None));
        let (factors, lanes) = (factors.map(f32s), lanes.map(f32s));
        let frame = frame_from_state(&kind, &values)?;
        let mask: Vec<bool> = mask.as_bytes(py).iter().map(|&b| b != 0).collect();
        let reason_of: Vec<u32> = reason_of
            .as_bytes(py)
            .chunks_exact(4)
            .map(|c| <[u8; 4]>::try_from(c).map_or(0, u32::from_le_bytes))
            .collect();
        let turn_radius = vessel.as_ref().map_or(0.0, |v| v.profile.turn_radius);
        let grid = detached(py, move || {
            let grid = NavGrid::from_parts(frame, w, h, &mask, Some(&reason_of), reasons)?;
            let grid = match custom {
                Some(weights) => grid.with_weights(weights)?,
                None => grid,
            };
            let mut costs = RuleCosts::none();
            if let Some(f) = factors {
                costs = costs.with_factors(f, w, h)?;
            }
            if let Some(l) = lanes {
                costs = costs.with_lanes(&l, w, h)?;
            }
            Ok(grid.with_rule_costs(costs)?.with_turn_radius(turn_radius)?)
        })?;
        Ok(Self::new(grid, None, vessel.map(|v| v.profile)))
    }

    fn __len__(&self) -> usize {
        self.grid.len()
    }

    fn __repr__(&self) -> String {
        let (dx, dy) = self.grid.cell_size_m();
        let landmarks = match &self.landmarks {
            Some(l) => format!(", {} landmarks", l.cells().len()),
            None => String::new(),
        };
        format!(
            "<encroute.Grid {} × {} cells of {:.1} × {:.1} m, {} blocked{landmarks}>",
            self.grid.height(),
            self.grid.width(),
            dx,
            dy,
            self.grid.blocked_count()
        )
    }
}
