//! `Grid.plan_many`: the rows of a table planned at once on one grid, over all cores, each
//! pair's failure a value in its record rather than an exception.
//!
//! The rows are read with the GIL held (they are Python objects), checked by the facade's
//! [`ends_from`] (the same sentences as `plan batch`'s files), planned by the facade's
//! [`plan_each`] with the GIL released, and turned back into one dict per row whose keys are
//! always [`columns`].

use std::sync::Arc;

use encroute::batch::{ends_from, plan_each, Planned, Target, REQUIRED_COLUMNS};
use encroute::fault::Fault;
use encroute::planner::{LonLat, PlanOptions};
use encroute::report::METRIC_KEYS;
use pyo3::exceptions::{PyException, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyMapping, PyString};

use crate::convert::json_value;
use crate::grid::Grid;
use crate::{detached, exception_name, Error};

/// The columns of a row as given, in the order of a sequence row after its id: the facade's
/// columns of a pairs file.
const POSITION_KEYS: [&str; 4] = REQUIRED_COLUMNS;

/// The keys of every record of `plan_many`, in order (`encroute.PLAN_MANY_COLUMNS`): the row's
/// id and positions as given, the metrics of `Route.metrics`, then `waypoints`, `error`,
/// `kind` and `exit`.
pub(crate) fn columns() -> Vec<&'static str> {
    let mut c = vec!["id"];
    c.extend(POSITION_KEYS);
    c.extend(METRIC_KEYS);
    c.extend(["waypoints", "error", "kind", "exit"]);
    c
}

/// One row of `pairs`: its id, its positions as given (`None` where the row has none), and
/// its start and goal or why it cannot be planned.
struct Row<'py> {
    id: Bound<'py, PyAny>,
    given: [Option<Bound<'py, PyAny>>; 4],
    ends: Result<(LonLat, LonLat), String>,
}

/// The row `item` at position `index` of `pairs`.
fn row<'py>(py: Python<'py>, index: usize, item: &Bound<'py, PyAny>) -> PyResult<Row<'py>> {
    let position = || index.into_pyobject(py).map(|i| i.into_any());
    let unusable = |why: String| -> PyResult<Row<'py>> {
        Ok(Row {
            id: position()?,
            given: [None, None, None, None],
            ends: Err(why),
        })
    };
    let mut given = [None, None, None, None];
    // A mapping, or anything keyed like one (a pandas Series: `keys` and `in` by label).
    let keyed = item.cast::<PyMapping>().is_ok() || item.hasattr("keys")?;
    let id = if keyed {
        let get = |key: &str| -> PyResult<Option<Bound<'py, PyAny>>> {
            if item.contains(key)? {
                Ok(Some(item.get_item(key)?))
            } else {
                Ok(None)
            }
        };
        for (slot, key) in given.iter_mut().zip(POSITION_KEYS) {
            *slot = get(key)?;
        }
        match get("id")? {
            Some(id) => id,
            None => position()?,
        }
    } else if item.is_instance_of::<PyString>()
        || item.is_instance_of::<PyBytes>()
        || item.is_instance_of::<PyByteArray>()
        || !(item.hasattr("__len__")? && item.hasattr("__getitem__")?)
    {
        return unusable(format!(
            "a row must be a mapping with from_lat, from_lon, to_lat, to_lon and optionally \
             id, or a sequence (id, from_lat, from_lon, to_lat, to_lon), not {}",
            item.get_type().name()?
        ));
    } else {
        let len = item.len()?;
        if len != 5 {
            return unusable(format!(
                "a sequence row must have 5 items (id, from_lat, from_lon, to_lat, to_lon), \
                 not {len}"
            ));
        }
        for (i, slot) in given.iter_mut().enumerate() {
            *slot = Some(item.get_item(i + 1)?);
        }
        item.get_item(0)?
    };
    let ends = ends_from(|name| {
        let Some(k) = POSITION_KEYS.iter().position(|&p| p == name) else {
            return Ok(None);
        };
        match &given[k] {
            None => Ok(None),
            Some(v) if v.is_none() => Ok(None),
            Some(v) => v.extract::<f64>().map(Some).map_err(|_| {
                let shown = v
                    .repr()
                    .map_or_else(|_| "an object".to_string(), |r| r.to_string());
                format!("{name} must be a number, not {shown}")
            }),
        }
    });
    Ok(Row { id, given, ends })
}

/// The rows of `pairs`: its records when it is a DataFrame (an object with `to_dict` and
/// `columns`), else its items.
fn rows<'py>(py: Python<'py>, pairs: &Bound<'py, PyAny>) -> PyResult<Vec<Row<'py>>> {
    let records;
    let pairs = if pairs.hasattr("to_dict")? && pairs.hasattr("columns")? {
        records = pairs.call_method1("to_dict", ("records",))?;
        &records
    } else {
        pairs
    };
    let items = pairs.try_iter().map_err(|_| {
        let name = pairs
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        PyTypeError::new_err(format!(
            "pairs must be an iterable of rows (mappings or sequences) or a DataFrame, not {name}"
        ))
    })?;
    let mut out = Vec::new();
    for (i, item) in items.enumerate() {
        out.push(match row(py, i, &item?) {
            Ok(r) => r,
            // A row whose own methods raise (`in`, `[]`, `len`) is that row's error; an
            // interrupt (not an Exception) stops the call.
            Err(e) if e.is_instance_of::<PyException>(py) => Row {
                id: i.into_pyobject(py)?.into_any(),
                given: [None, None, None, None],
                ends: Err(format!("the row cannot be read: {e}")),
            },
            Err(e) => return Err(e),
        });
    }
    Ok(out)
}

/// The threads of `threads`: `None` for rayon's pool (all cores), else at least one.
fn thread_count(threads: Option<i64>) -> Result<Option<usize>, Error> {
    match threads {
        None => Ok(None),
        Some(n) if n >= 1 => usize::try_from(n)
            .map(Some)
            .map_err(|_| Error::Option(format!("threads {n} is too many"))),
        Some(n) => Err(Error::Option(format!(
            "threads must be at least 1, not {n} (None: all cores)"
        ))),
    }
}

/// `Grid.plan_many` (see its doc in `grid.rs`).
pub(crate) fn plan_many<'py>(
    grid: &Grid,
    py: Python<'py>,
    pairs: &Bound<'py, PyAny>,
    options: PlanOptions,
    threads: Option<i64>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let threads = thread_count(threads)?;
    let rows = rows(py, pairs)?;
    let ends: Vec<(LonLat, LonLat)> = rows
        .iter()
        .filter_map(|r| r.ends.as_ref().ok().copied())
        .collect();
    let nav = Arc::clone(&grid.grid);
    let chart = grid.chart.clone();
    let vessel = grid.vessel.clone();
    let landmarks = grid.landmarks.clone();
    let spec = grid.spec;
    let planned = detached(py, move || {
        let target = Target {
            grid: &nav,
            charts: chart.iter().map(|c| c.as_ref()).collect(),
            vessel: vessel.as_ref(),
            landmarks: landmarks.as_ref(),
            spec: spec.as_ref(),
        };
        let run = || plan_each(&target, &ends, &options, &|| ());
        Ok(match threads {
            None => run(),
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::Option(format!("cannot start {n} threads: {e}")))?
                .install(run),
        })
    })?;
    let mut planned = planned.into_iter();
    rows.into_iter()
        .map(|row| {
            let outcome = match row.ends {
                Ok(_) => match planned.next() {
                    Some(Ok(p)) => Ok(p),
                    Some(Err(e)) => Err(Error::from(e).describe()),
                    None => Err(Error::Internal("a pair was not planned".into()).describe()),
                },
                Err(why) => Err((Fault::Option, why)),
            };
            record(py, row.id, row.given, outcome)
        })
        .collect()
}

/// The record of one row: its id and positions, then its route's metrics and waypoints or
/// its failure, keyed by [`columns`].
fn record<'py>(
    py: Python<'py>,
    id: Bound<'py, PyAny>,
    given: [Option<Bound<'py, PyAny>>; 4],
    outcome: Result<Planned, (Fault, String)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("id", id)?;
    for (key, value) in POSITION_KEYS.iter().zip(given) {
        d.set_item(key, value)?;
    }
    match outcome {
        Ok(p) => {
            let metrics = p.report.metrics_map();
            for key in METRIC_KEYS {
                match metrics.get(key) {
                    Some(v) => d.set_item(key, json_value(py, v)?)?,
                    None => d.set_item(key, py.None())?,
                }
            }
            let waypoints: Vec<(f64, f64)> =
                p.route.waypoints.iter().map(|w| (w.lat, w.lon)).collect();
            d.set_item("waypoints", waypoints)?;
            for key in ["error", "kind", "exit"] {
                d.set_item(key, py.None())?;
            }
        }
        Err((fault, message)) => {
            for key in METRIC_KEYS.iter().chain(&["waypoints"]) {
                d.set_item(key, py.None())?;
            }
            d.set_item("error", message)?;
            d.set_item("kind", exception_name(fault))?;
            d.set_item("exit", fault.exit_code())?;
        }
    }
    Ok(d)
}
