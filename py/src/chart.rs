//! `Chart`, `Feature`, `Geometry` and `Problem`: a decoded chart and views into it.

use std::path::PathBuf;
use std::sync::Arc;

use encroute::check;
use encroute::check_report::check_json;
use encroute::export::features_geojson::write_feature_collection;
use encroute::grid::{build, GridSpec};
use encroute::import::{read_route_with, ImportOptions};
use encroute::s57::{self, CellInfo, ObjectClass, OpenOptions, Polygon, Severity};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

use crate::grid::{Grid, Vessel};
use crate::{convert, detached, guarded, Error};

/// `Chart.check`'s `reconcile` default, 100 m in its Python signature, is the check's own.
const _: () = assert!(check::DEFAULT_RECONCILE_M as u32 == 100);

/// A decoded chart: one or more S-57 cells with their updates applied.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Chart {
    pub(crate) inner: Arc<s57::Chart>,
}

/// The object class named by `class_`: an acronym (any case) or a numeric code.
fn object_class(class: &Bound<'_, PyAny>) -> Result<ObjectClass, Error> {
    if let Ok(code) = class.extract::<u16>() {
        return Ok(ObjectClass(code));
    }
    let name: String = class
        .extract()
        .map_err(|_| Error::Option("class_ must be an object class acronym or code".into()))?;
    ObjectClass::from_acronym(&name.trim().to_ascii_uppercase()).ok_or_else(|| {
        Error::Option(format!(
            "unknown object class {name:?}; use an S-57 acronym such as DEPARE or LNDARE"
        ))
    })
}

fn cell_dict<'py>(py: Python<'py>, c: &CellInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &c.name)?;
    d.set_item("path", c.path.to_string_lossy())?;
    let updates: Vec<_> = c.updates.iter().map(|u| u.to_string_lossy()).collect();
    d.set_item("updates", updates)?;
    d.set_item("edition", c.edition)?;
    d.set_item("update", c.update)?;
    d.set_item("issue_date", &c.issue_date)?;
    d.set_item("update_date", &c.update_date)?;
    d.set_item("intended_usage", c.intended_usage)?;
    d.set_item("scale", c.scale)?;
    d.set_item("comf", c.comf)?;
    d.set_item("somf", c.somf)?;
    d.set_item("bbox", c.bbox.map(convert::bbox_tuple))?;
    let coverage = convert::geo_interface(py, &s57::Geometry::Area(c.coverage.clone()))?;
    d.set_item(
        "coverage",
        if c.coverage.is_empty() {
            py.None().into_bound(py)
        } else {
            coverage.into_any()
        },
    )?;
    Ok(d)
}

#[pymethods]
impl Chart {
    /// Opens S-57 base cells (`.000`, with the updates beside them), exchange-set catalogues
    /// (`CATALOG.031`) and directories holding either, given as one path or a list of paths.
    #[staticmethod]
    #[pyo3(signature = (paths, *, apply_updates = true))]
    fn open(py: Python<'_>, paths: &Bound<'_, PyAny>, apply_updates: bool) -> PyResult<Self> {
        let paths: Vec<PathBuf> = match paths.extract::<PathBuf>() {
            Ok(one) => vec![one],
            Err(_) => paths
                .extract()
                .map_err(|_| Error::Option("paths must be a path or a list of paths".into()))?,
        };
        if paths.is_empty() {
            return Err(Error::Option("no chart path given".into()).into());
        }
        let options = OpenOptions::new().apply_updates(apply_updates);
        let chart = detached(py, move || {
            Ok(encroute::portfolio::open_in_force(&paths, &options)?.chart)
        })?;
        Ok(Self {
            inner: Arc::new(chart),
        })
    }

    /// What is known of each cell and the chart as a whole.
    #[getter]
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.inner;
        let d = PyDict::new(py);
        let cells = c
            .cells
            .iter()
            .map(|cell| cell_dict(py, cell))
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("cells", cells)?;
        d.set_item("bbox", c.bbox().map(convert::bbox_tuple))?;
        d.set_item("features", c.features.len())?;
        let classes = PyDict::new(py);
        for f in &c.features {
            let key = f.objl.to_string();
            let n: usize = match classes.get_item(&key)? {
                Some(v) => v.extract()?,
                None => 0,
            };
            classes.set_item(key, n + 1)?;
        }
        d.set_item("classes", classes)?;
        d.set_item("problems", c.problems.len())?;
        Ok(d)
    }

    /// The names of the cells, in the order they were opened.
    #[getter]
    fn cells(&self) -> Vec<String> {
        self.inner.cells.iter().map(|c| c.name.clone()).collect()
    }

    /// The problems met while decoding (the rest of the chart still loaded).
    #[getter]
    fn problems(&self) -> Vec<Problem> {
        self.inner
            .problems
            .iter()
            .map(|p| Problem { inner: p.clone() })
            .collect()
    }

    /// The features, all or those of one object class (acronym such as `"DEPARE"`, or code).
    #[pyo3(signature = (class_ = None))]
    fn features(&self, class_: Option<&Bound<'_, PyAny>>) -> PyResult<FeatureIter> {
        let class = class_.map(object_class).transpose()?;
        Ok(FeatureIter {
            chart: Arc::clone(&self.inner),
            class,
            next: std::sync::atomic::AtomicUsize::new(0),
        })
    }

    /// The features as a GeoJSON FeatureCollection (RFC 7946), all or those of one class.
    #[pyo3(signature = (class_ = None))]
    fn to_geojson(&self, py: Python<'_>, class_: Option<&Bound<'_, PyAny>>) -> PyResult<String> {
        let class = class_.map(object_class).transpose()?;
        let chart = Arc::clone(&self.inner);
        let bytes = detached(py, move || {
            let mut out = Vec::new();
            let features = chart
                .features
                .iter()
                .filter(|f| class.is_none_or(|c| f.objl == c));
            write_feature_collection(&mut out, &chart, features)?;
            Ok(out)
        })?;
        String::from_utf8(bytes)
            .map_err(|e| Error::Internal(format!("GeoJSON writer produced invalid UTF-8: {e}")))
            .map_err(PyErr::from)
    }

    /// Checks a route against the charts' vector geometry for `vessel`, as `plan check`
    /// does: `route` is a route file (GeoJSON, GPX, RTZ; `route_name` picks one of several)
    /// or a list of `(lat, lon)` waypoints. The corridor of a leg is its own XTDs (RTZ), else
    /// `corridor`, else the vessel's clearance; `overlap` is `"best-scale"` or `"union"`;
    /// under best scale, dangers of smaller-scale cells with no danger of their class within
    /// `reconcile` metres in the larger-scale cell over them are listed for review.
    /// `avoid` and `within` are keep-out and keep-in zones, as [`grid`](Self::grid) takes
    /// them: a leg that enters a keep-out zone or leaves the keep-in zones (within a zone's
    /// clearance) is a danger.
    /// Returns the report of `plan check --json` as a dict (each leg's `dangers`, `areas`,
    /// `overhead`, `review`, `coverage`, `zones`; `clean`, and `obeys_rules`: what
    /// `plan check --rules` passes); its `findings` are flat records for `pandas.DataFrame`.
    #[pyo3(signature = (route, vessel, *, corridor = None, overlap = "best-scale", route_name = None, reconcile = 100.0, avoid = None, within = None))]
    // The arguments are the Python method's keyword arguments, one each. `reconcile`'s default
    // is written out for Python's signature; the assertion beside the imports keeps it the
    // check's.
    #[allow(clippy::too_many_arguments)]
    fn check<'py>(
        &self,
        py: Python<'py>,
        route: &Bound<'py, PyAny>,
        vessel: &Vessel,
        corridor: Option<f64>,
        overlap: &str,
        route_name: Option<String>,
        reconcile: f64,
        avoid: Option<Vec<Bound<'py, PyAny>>>,
        within: Option<Vec<Bound<'py, PyAny>>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let legs = if let Ok(path) = route.extract::<PathBuf>() {
            let mut options = ImportOptions::default();
            options.route_name = route_name;
            read_route_with(&path, &options)
                .map_err(encroute::Error::from)
                .map_err(Error::from)?
        } else {
            let points: Vec<(f64, f64)> = route.extract().map_err(|_| {
                Error::Option("route must be a path or a list of (lat, lon) pairs".into())
            })?;
            check::Route::through(points.iter().map(|&(lat, lon)| s57::LonLat::new(lon, lat)))
                .map_err(|e| Error::Option(e.to_string()))?
        };
        let overlap = match overlap {
            "best-scale" => check::Overlap::BestScale,
            "union" => check::Overlap::Union,
            other => {
                return Err(Error::Option(format!(
                    "unknown overlap {other:?}: use \"best-scale\" or \"union\""
                ))
                .into())
            }
        };
        let profile = crate::zones::with_zones(py, vessel.profile.clone(), avoid, within)?;
        let mut options = check::CheckOptions::new(profile)
            .with_overlap(overlap)
            .with_reconcile(reconcile);
        if let Some(c) = corridor {
            options = options.with_corridor(c);
        }
        let chart = Arc::clone(&self.inner);
        let report = detached(py, move || {
            check::check(&[chart.as_ref()], &legs, &options)
                .map_err(|e| Error::from(encroute::Error::from(e)))
        })?;
        convert::json_value(py, &check_json(&report))
    }

    /// Builds the navigability grid of `vessel`: square cells of `cell` metres (default 50)
    /// or, with `cell_deg`, cells of that many degrees; over the charts' coverage or the box
    /// `bbox = (west, south, east, north)` in degrees. `avoid` and `within` are keep-out and
    /// keep-in zones: shapely polygons or multipolygons (anything with `__geo_interface__`)
    /// or GeoJSON dicts (a Feature with properties `name` and `clearance` in metres, or a bare
    /// Polygon or MultiPolygon geometry).
    #[pyo3(signature = (vessel, cell = None, *, cell_deg = None, bbox = None, memory_limit = None, avoid = None, within = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature: each keyword is an argument
    fn grid(
        &self,
        py: Python<'_>,
        vessel: &Vessel,
        cell: Option<f64>,
        cell_deg: Option<f64>,
        bbox: Option<(f64, f64, f64, f64)>,
        memory_limit: Option<u64>,
        avoid: Option<Vec<Bound<'_, PyAny>>>,
        within: Option<Vec<Bound<'_, PyAny>>>,
    ) -> PyResult<Grid> {
        let mut spec = match (cell, cell_deg) {
            (Some(_), Some(_)) => {
                return Err(Error::Option("give cell (metres) or cell_deg, not both".into()).into())
            }
            (_, Some(deg)) => GridSpec::degrees(deg),
            (m, None) => GridSpec::metres(m.unwrap_or(50.0)),
        };
        if let Some((w, s, e, n)) = bbox {
            spec = spec.with_region(s57::BBox::new(w, s, e, n));
        }
        if let Some(bytes) = memory_limit {
            spec = spec.with_memory_limit(bytes);
        }
        let profile = crate::zones::with_zones(py, vessel.profile.clone(), avoid, within)?;
        let chart = Arc::clone(&self.inner);
        let grid = detached(py, {
            let profile = profile.clone();
            move || Ok(build(&chart, &profile, &spec)?)
        })?;
        Ok(Grid::new(grid, Some(Arc::clone(&self.inner)), Some(profile)).with_spec(spec))
    }

    fn __len__(&self) -> usize {
        self.inner.features.len()
    }

    fn __iter__(&self) -> FeatureIter {
        FeatureIter {
            chart: Arc::clone(&self.inner),
            class: None,
            next: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    fn __repr__(&self) -> String {
        let names: Vec<&str> = self.inner.cells.iter().map(|c| c.name.as_str()).collect();
        format!(
            "<encroute.Chart {} ({} features, {} problems)>",
            names.join(", "),
            self.inner.features.len(),
            self.inner.problems.len()
        )
    }
}

/// An iterator over a chart's features.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct FeatureIter {
    chart: Arc<s57::Chart>,
    class: Option<ObjectClass>,
    next: std::sync::atomic::AtomicUsize,
}

#[pymethods]
impl FeatureIter {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&self) -> Option<Feature> {
        use std::sync::atomic::Ordering;
        let features = &self.chart.features;
        loop {
            let i = self.next.fetch_add(1, Ordering::Relaxed);
            let f = features.get(i)?;
            if self.class.is_none_or(|c| f.objl == c) {
                return Some(Feature {
                    chart: Arc::clone(&self.chart),
                    index: i,
                });
            }
        }
    }
}

/// One chart feature: identity, class, attributes and geometry.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Feature {
    chart: Arc<s57::Chart>,
    index: usize,
}

impl Feature {
    fn get(&self) -> Result<&s57::Feature, Error> {
        self.chart
            .features
            .get(self.index)
            .ok_or_else(|| Error::Internal("feature index past the chart".into()))
    }
}

#[pymethods]
impl Feature {
    /// Record identification number (FRID RCID).
    #[getter]
    fn rcid(&self) -> PyResult<u32> {
        Ok(self.get()?.rcid)
    }

    /// Object class acronym, e.g. `"DEPARE"` (the code as text when the catalogue lacks it).
    #[getter]
    fn class_(&self) -> PyResult<String> {
        Ok(self.get()?.objl.to_string())
    }

    /// Object class code (FRID OBJL).
    #[getter]
    fn objl(&self) -> PyResult<u16> {
        Ok(self.get()?.objl.0)
    }

    /// Geometric primitive: `"point"`, `"line"`, `"area"` or `"none"`.
    #[getter]
    fn prim(&self) -> PyResult<String> {
        Ok(match self.get()?.prim {
            s57::Primitive::Point => "point".into(),
            s57::Primitive::Line => "line".into(),
            s57::Primitive::Area => "area".into(),
            s57::Primitive::None => "none".into(),
            s57::Primitive::Other(c) => c.to_string(),
        })
    }

    /// Long name LNAM (AGEN, FIDN, FIDS as 16 hex digits).
    #[getter]
    fn lnam(&self) -> PyResult<String> {
        Ok(self.get()?.lnam())
    }

    /// Record version after updates (FRID RVER).
    #[getter]
    fn rver(&self) -> PyResult<u16> {
        Ok(self.get()?.rver)
    }

    /// Name of the chart cell the feature comes from.
    #[getter]
    fn cell(&self) -> PyResult<String> {
        let f = self.get()?;
        Ok(self
            .chart
            .cells
            .get(f.cell)
            .map_or_else(String::new, |c| c.name.clone()))
    }

    /// Attributes keyed by acronym: `int` for enumerations and integers, `list[int]` for
    /// lists, `float`, `str`, `None` for a value given as unknown.
    #[getter]
    fn attributes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::attributes(py, self.get()?)
    }

    /// The LNAMs of related features (FFPT).
    #[getter]
    fn related(&self) -> PyResult<Vec<String>> {
        Ok(self
            .get()?
            .related
            .iter()
            .map(|r| format!("{:04X}{:08X}{:04X}", r.agen, r.fidn, r.fids))
            .collect())
    }

    /// The geometry in WGS-84, or `None` for a feature without one.
    #[getter]
    fn geometry(&self) -> PyResult<Option<Geometry>> {
        Ok(match self.get()?.geometry {
            s57::Geometry::None => None,
            _ => Some(Geometry {
                chart: Arc::clone(&self.chart),
                index: self.index,
            }),
        })
    }

    /// The feature as a GeoJSON Feature mapping (for geopandas and friends).
    #[getter]
    fn __geo_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.get()?;
        let d = PyDict::new(py);
        d.set_item("type", "Feature")?;
        d.set_item("id", f.rcid)?;
        let props = convert::attributes(py, f)?;
        props.set_item("RCID", f.rcid)?;
        props.set_item("OBJL", f.objl.0)?;
        props.set_item("CLASS", f.objl.to_string())?;
        props.set_item("LNAM", f.lnam())?;
        d.set_item("properties", props)?;
        match f.geometry {
            s57::Geometry::None => d.set_item("geometry", py.None())?,
            ref g => d.set_item("geometry", convert::geo_interface(py, g)?)?,
        }
        Ok(d)
    }

    fn __repr__(&self) -> PyResult<String> {
        let f = self.get()?;
        Ok(format!(
            "<encroute.Feature {} RCID {} ({})>",
            f.objl,
            f.rcid,
            convert::geo_type(&f.geometry).unwrap_or("no geometry")
        ))
    }
}

/// The geometry of one feature: GeoJSON through `__geo_interface__`, or WKB.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Geometry {
    chart: Arc<s57::Chart>,
    index: usize,
}

impl Geometry {
    fn get(&self) -> Result<&s57::Geometry, Error> {
        self.chart
            .features
            .get(self.index)
            .map(|f| &f.geometry)
            .ok_or_else(|| Error::Internal("feature index past the chart".into()))
    }
}

#[pymethods]
impl Geometry {
    /// GeoJSON type: Point, MultiPoint (soundings, with depth as a third value), LineString,
    /// MultiLineString, Polygon or MultiPolygon.
    #[getter]
    #[pyo3(name = "type")]
    fn kind(&self) -> PyResult<Option<&'static str>> {
        Ok(convert::geo_type(self.get()?))
    }

    /// GeoJSON coordinates (lon, lat order).
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::coordinates(py, self.get()?)
    }

    /// The geometry as a GeoJSON mapping, so `shapely.geometry.shape(g)` works.
    #[getter]
    fn __geo_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::geo_interface(py, self.get()?)
    }

    /// ISO well-known binary (little endian), e.g. for `shapely.from_wkb`.
    #[getter]
    fn wkb<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let g = self.get()?;
        let bytes = guarded(|| Ok(convert::wkb(g)))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// `(west, south, east, north)` in degrees.
    #[getter]
    fn bounds(&self) -> PyResult<Option<(f64, f64, f64, f64)>> {
        Ok(convert::bounds(self.get()?))
    }

    /// Polygon rings as lists of `(lon, lat)`: exterior first, then holes, per polygon
    /// (empty for non-areas).
    #[getter]
    fn rings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let polys: &[Polygon] = match self.get()? {
            s57::Geometry::Area(p) => p,
            _ => &[],
        };
        let out = PyList::empty(py);
        for p in polys {
            let mut rings = vec![PyTuple::new(py, p.exterior.iter().map(|q| (q.lon, q.lat)))?];
            for h in &p.holes {
                rings.push(PyTuple::new(py, h.iter().map(|q| (q.lon, q.lat)))?);
            }
            out.append(PyList::new(py, rings)?)?;
        }
        Ok(out)
    }

    fn __repr__(&self) -> PyResult<String> {
        Ok(format!(
            "<encroute.Geometry {}>",
            convert::geo_type(self.get()?).unwrap_or("None")
        ))
    }
}

/// A problem met while decoding: where, and what was wrong.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Problem {
    inner: s57::Problem,
}

#[pymethods]
impl Problem {
    /// `"warning"` or `"error"`.
    #[getter]
    fn severity(&self) -> &'static str {
        match self.inner.severity {
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }

    /// The file it was met in.
    #[getter]
    fn file(&self) -> String {
        self.inner.file.to_string_lossy().into_owned()
    }

    /// The record, e.g. `"feature RCID 42"`, or empty.
    #[getter]
    fn record(&self) -> String {
        self.inner.record_name()
    }

    /// The field, e.g. `"FSPT"`, or empty.
    #[getter]
    fn field(&self) -> String {
        self.inner.field_name()
    }

    /// What was wrong, in one sentence.
    #[getter]
    fn message(&self) -> String {
        self.inner.message.clone()
    }

    fn __str__(&self) -> String {
        self.inner.to_string()
    }

    fn __repr__(&self) -> String {
        format!("<encroute.Problem {}: {}>", self.severity(), self.inner)
    }
}
