//! The `encroute._encroute` extension module: Python bindings over the encroute crates.
//!
//! Every binding does three things and nothing else: convert its arguments, run the work
//! (decode, rasterise, plan, export) with the GIL released, and map the error through the one
//! [`Error`] → `PyErr` conversion below. The Python package `encroute` re-exports what is
//! defined here.

use std::any::Any;
use std::fmt::Write as _;
use std::panic::{catch_unwind, AssertUnwindSafe};

use encroute::fault::{one_line, Classify, Fault};
use encroute::grid::GridError;
use encroute::output::OutputError;
use encroute::planner::PlanError;
use encroute::s57;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

mod chart;
mod convert;
mod field;
mod grid;
mod grid_state;
mod many;
mod portfolio;
mod ros2;
mod route;
mod zones;

/// Everything a binding can fail with, each mapped to one Python exception class.
#[derive(Debug)]
pub(crate) enum Error {
    /// A chart could not be read (`ChartError`).
    Chart(Box<s57::Error>),
    /// A grid could not be built or made from arrays (`GridError`).
    Grid(Box<GridError>),
    /// Planning failed (`EndpointError`, `NoRouteError`, `OptionError` or `GridError`).
    Plan(Box<PlanError>),
    /// A portfolio could not be opened or one of its cells decoded (`ChartError`).
    Portfolio(Box<encroute::portfolio::Error>),
    /// An endpoint lies outside every chart's coverage (`EndpointError`): the facade's
    /// sentence.
    OutsideCoverage(String),
    /// An output file could not be written (`ExportError`).
    Output(Box<OutputError>),
    /// A writer refused the route or failed in memory (`ExportError`).
    Export(std::io::Error),
    /// An argument has a value that cannot be used (`OptionError`).
    Option(String),
    /// Rust code panicked: a bug, reported as `InternalError` instead of crashing Python.
    Internal(String),
}

impl From<s57::Error> for Error {
    fn from(e: s57::Error) -> Self {
        Error::Chart(Box::new(e))
    }
}

impl From<GridError> for Error {
    fn from(e: GridError) -> Self {
        Error::Grid(Box::new(e))
    }
}

impl From<PlanError> for Error {
    fn from(e: PlanError) -> Self {
        Error::Plan(Box::new(e))
    }
}

impl From<encroute::portfolio::Error> for Error {
    fn from(e: encroute::portfolio::Error) -> Self {
        match e {
            encroute::portfolio::Error::Chart(c) => Error::Chart(Box::new(c)),
            other => Error::Portfolio(Box::new(other)),
        }
    }
}

/// The facade's error by stage: each to the variant of that stage.
impl From<encroute::Error> for Error {
    fn from(e: encroute::Error) -> Self {
        match e {
            encroute::Error::Chart(c) => Error::Chart(Box::new(c)),
            encroute::Error::Grid(g) => Error::Grid(Box::new(g)),
            encroute::Error::Plan(p) => Error::Plan(p),
            encroute::Error::Portfolio(p) => Error::from(p),
            e @ encroute::Error::OutsideCoverage { .. } => Error::OutsideCoverage(e.to_string()),
            e @ encroute::Error::NoCharts => Error::Option(e.to_string()),
            // A route file or a check that cannot be used is the caller's.
            other if other.fault() == Fault::Option => Error::Option(one_line(&other)),
            other => Error::Internal(one_line(&other)),
        }
    }
}

impl From<OutputError> for Error {
    fn from(e: OutputError) -> Self {
        Error::Output(Box::new(e))
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Export(e)
    }
}

impl Error {
    /// The kind of failure and the message the exception carries: one description of every
    /// error, for the exception `From<Error> for PyErr` raises and for the error records of
    /// `Grid.plan_many`.
    pub(crate) fn describe(&self) -> (Fault, String) {
        match self {
            // The command line's sentence: what is wrong with the path, and what to give.
            Error::Chart(e) => (e.fault(), encroute::describe_chart_error(e)),
            Error::Grid(e) => (e.fault(), one_line(e.as_ref())),
            Error::Plan(p) => (p.fault(), one_line(p.as_ref())),
            // As `plan info DIR` and `plan route DIR` print them.
            Error::Portfolio(e) => (e.fault(), e.to_string()),
            Error::OutsideCoverage(m) => (Fault::Endpoint, m.clone()),
            Error::Output(e) => (e.fault(), one_line(e.as_ref())),
            Error::Export(e) => (e.fault(), one_line(e)),
            Error::Option(m) => (Fault::Option, m.clone()),
            Error::Internal(m) => (
                Fault::Internal,
                format!("internal error (a bug in encroute, please report it): {m}"),
            ),
        }
    }
}

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        let (fault, message) = e.describe();
        let kind = Kind::of(fault);
        Python::attach(|py| match exception(py, kind) {
            Ok(ty) => {
                let err = PyErr::from_type(ty, message);
                match &e {
                    Error::Plan(p) => match p.as_ref() {
                        PlanError::Explained(why) => match explanation(py, &err, why) {
                            Ok(()) => err,
                            Err(failed) => failed,
                        },
                        _ => err,
                    },
                    _ => err,
                }
            }
            Err(err) => err,
        })
    }
}

/// The attributes [`explanation`] sets on a `NoRouteError`: `None` on the class, so that an
/// error the planner did not explain (a grid made from arrays) has them too.
const NO_ROUTE_ATTRIBUTES: [&str; 10] = [
    "blocked",
    "way",
    "draft",
    "clearance",
    "air_draft",
    "allow_areas",
    "leave_out",
    "opening",
    "planned",
    "distance_nm",
];

/// Sets why no route exists on the exception `err` (a `NoRouteError`): `blocked` (one dict
/// per blocked stretch of the way nearest to open: `at`, `from`, `to` as `(lat, lon)`,
/// `cells`, `cause`, `feature` `{class, rcid, cell}` or `None`, `opens`), `way` (its turning
/// points), the vessel values that open it (`draft`, `clearance`, `air_draft`, `allow_areas`,
/// `leave_out`; `None` or empty when unchanged), `opening` (all of them as a dict, with
/// `changes` in words), and whether a route planned with them (`planned`, `distance_nm`).
fn explanation(py: Python<'_>, err: &PyErr, why: &encroute::planner::Explanation) -> PyResult<()> {
    let value = err.value(py);
    let at = |p: s57::LonLat| (p.lat, p.lon);
    let doc = encroute::no_route::explanation_json(why);
    let blocked = pyo3::types::PyList::empty(py);
    for (s, j) in why
        .stretches
        .iter()
        .zip(doc["blocked"].as_array().into_iter().flatten())
    {
        let d = PyDict::new(py);
        d.set_item("at", at(s.at))?;
        d.set_item("from", at(s.from))?;
        d.set_item("to", at(s.to))?;
        d.set_item("cells", s.cells)?;
        d.set_item("cause", s.cause.to_string())?;
        d.set_item("feature", convert::json_value(py, &j["feature"])?)?;
        d.set_item("opens", convert::json_value(py, &j["opens"])?)?;
        blocked.append(d)?;
    }
    value.setattr("blocked", blocked)?;
    let way: Vec<(f64, f64)> = why.way.iter().map(|&p| at(p)).collect();
    value.setattr("way", way)?;
    let o = &why.opening;
    value.setattr("draft", o.draft)?;
    value.setattr("clearance", o.clearance)?;
    value.setattr("air_draft", o.air_draft)?;
    let allow: Vec<String> = o.allow.iter().map(ToString::to_string).collect();
    value.setattr("allow_areas", allow)?;
    value.setattr("leave_out", o.leave_out.clone())?;
    value.setattr("opening", convert::json_value(py, &doc["opening"])?)?;
    value.setattr("planned", convert::json_value(py, &doc["planned"])?)?;
    value.setattr("distance_nm", convert::json_value(py, &doc["distance_nm"])?)?;
    Ok(())
}

/// The Python exception classes, in the order they are created (a base before its subclasses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Encroute,
    Chart,
    Grid,
    NoRoute,
    Endpoint,
    Option,
    Export,
    Internal,
}

impl Kind {
    /// The class raised for a kind of failure (the facade's [`Fault`], which also gives the
    /// command line's exit code).
    fn of(fault: Fault) -> Self {
        match fault {
            Fault::Option => Kind::Option,
            Fault::Chart => Kind::Chart,
            Fault::Grid => Kind::Grid,
            Fault::Endpoint => Kind::Endpoint,
            Fault::NoRoute => Kind::NoRoute,
            Fault::Output => Kind::Export,
            _ => Kind::Internal,
        }
    }
}

/// The name of the exception class raised for a kind of failure (`"EndpointError"`).
pub(crate) fn exception_name(fault: Fault) -> &'static str {
    let kind = Kind::of(fault);
    EXCEPTIONS
        .iter()
        .find(|(k, ..)| *k == kind)
        .map_or("EncrouteError", |(_, name, ..)| name)
}

/// Name, base classes and doc of each exception class.
const EXCEPTIONS: [(Kind, &str, &[Base], &str); 8] = [
    (
        Kind::Encroute,
        "EncrouteError",
        &[Base::Exception],
        "Base class of every error encroute raises.",
    ),
    (
        Kind::Chart,
        "ChartError",
        &[Base::Kind(Kind::Encroute)],
        "A chart could not be read: a missing file, not S-57, malformed data, a refused limit.",
    ),
    (
        Kind::Grid,
        "GridError",
        &[Base::Kind(Kind::Encroute)],
        "A grid could not be built: region outside the charts, no coverage, memory limit, \
         arrays of the wrong shape.",
    ),
    (
        Kind::NoRoute,
        "NoRouteError",
        &[Base::Kind(Kind::Encroute)],
        "No route joins the endpoints (they are in separate waters). When the grid knows its \
         vessel, the message and the attributes say why: `blocked` (the stretches of the way \
         nearest to open, each with `at`, `from`, `to`, `cells`, `cause`, `feature`, `opens`), \
         `way`, the vessel values that open it (`draft`, `clearance`, `air_draft`, \
         `allow_areas`, `leave_out`, all in `opening`) and whether a route planned with them \
         (`planned`, `distance_nm`); otherwise these are None.",
    ),
    (
        Kind::Endpoint,
        "EndpointError",
        &[Base::Kind(Kind::NoRoute)],
        "An endpoint lies outside the grid or the charts' coverage, or on a non-navigable cell \
         (a NoRouteError).",
    ),
    (
        Kind::Option,
        "OptionError",
        &[Base::Kind(Kind::Encroute), Base::ValueError],
        "An argument has a value that cannot be used (also a ValueError).",
    ),
    (
        Kind::Export,
        "ExportError",
        &[Base::Kind(Kind::Encroute), Base::OSError],
        "A route could not be exported or its file written (also an OSError).",
    ),
    (
        Kind::Internal,
        "InternalError",
        &[Base::Kind(Kind::Encroute)],
        "A bug in encroute: Rust code panicked. Please report it with the input.",
    ),
];

/// A base of an exception class.
#[derive(Debug, Clone, Copy)]
enum Base {
    Exception,
    ValueError,
    OSError,
    Kind(Kind),
}

static TYPES: [PyOnceLock<Py<PyType>>; 8] = [
    PyOnceLock::new(),
    PyOnceLock::new(),
    PyOnceLock::new(),
    PyOnceLock::new(),
    PyOnceLock::new(),
    PyOnceLock::new(),
    PyOnceLock::new(),
    PyOnceLock::new(),
];

/// The Python class of `kind`, created on first use as `encroute.<Name>`.
fn exception(py: Python<'_>, kind: Kind) -> PyResult<Bound<'_, PyType>> {
    let slot = EXCEPTIONS
        .iter()
        .position(|(k, ..)| *k == kind)
        // cannot fail: EXCEPTIONS lists every Kind.
        .unwrap_or(0);
    let (_, name, bases, doc) = EXCEPTIONS[slot];
    let ty = TYPES[slot].get_or_try_init(py, || -> PyResult<Py<PyType>> {
        let mut base_types = Vec::with_capacity(bases.len());
        for base in bases {
            base_types.push(match base {
                Base::Exception => py.get_type::<pyo3::exceptions::PyException>(),
                Base::ValueError => py.get_type::<pyo3::exceptions::PyValueError>(),
                Base::OSError => py.get_type::<pyo3::exceptions::PyOSError>(),
                Base::Kind(k) => exception(py, *k)?,
            });
        }
        let namespace = PyDict::new(py);
        namespace.set_item("__module__", "encroute")?;
        namespace.set_item("__doc__", doc)?;
        if kind == Kind::NoRoute {
            for a in NO_ROUTE_ATTRIBUTES {
                namespace.set_item(a, py.None())?;
            }
        }
        let created =
            py.get_type::<PyType>()
                .call1((name, PyTuple::new(py, base_types)?, namespace))?;
        Ok(created.cast_into::<PyType>()?.unbind())
    })?;
    Ok(ty.bind(py).clone())
}

/// Runs `work` with the GIL released, turning a panic into [`Error::Internal`].
pub(crate) fn detached<T, F>(py: Python<'_>, work: F) -> Result<T, Error>
where
    T: Send,
    F: FnOnce() -> Result<T, Error> + Send,
{
    py.detach(|| catch_unwind(AssertUnwindSafe(work)))
        .unwrap_or_else(|panic| Err(Error::Internal(panic_message(panic.as_ref()))))
}

/// Runs `work` with the GIL held, turning a panic into [`Error::Internal`].
pub(crate) fn guarded<T>(work: impl FnOnce() -> Result<T, Error>) -> Result<T, Error> {
    catch_unwind(AssertUnwindSafe(work))
        .unwrap_or_else(|panic| Err(Error::Internal(panic_message(panic.as_ref()))))
}

fn panic_message(panic: &(dyn Any + Send)) -> String {
    let mut s = String::new();
    if let Some(m) = panic.downcast_ref::<&str>() {
        s.push_str(m);
    } else if let Some(m) = panic.downcast_ref::<String>() {
        s.push_str(m);
    } else {
        let _ = write!(s, "a panic without a message");
    }
    s
}

/// The extension module.
#[pymodule]
fn _encroute(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    for (kind, name, ..) in EXCEPTIONS {
        m.add(name, exception(py, kind)?)?;
    }
    m.add_class::<chart::Chart>()?;
    m.add_class::<chart::Feature>()?;
    m.add_class::<chart::FeatureIter>()?;
    m.add_class::<chart::Geometry>()?;
    m.add_class::<chart::Problem>()?;
    m.add_class::<grid::Vessel>()?;
    m.add_class::<grid::Grid>()?;
    m.add_class::<field::Field>()?;
    m.add_class::<route::Route>()?;
    m.add_class::<portfolio::Portfolio>()?;
    m.add_class::<portfolio::PortfolioRoute>()?;
    m.add("ALGORITHMS", route::algorithm_names())?;
    m.add("PLAN_MANY_COLUMNS", PyTuple::new(py, many::columns())?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
