//! `Route.write_ros2_bag` and `Grid.write_ros2_bag`: a rosbag2 bag for ROS 2 stacks
//! (`encroute::export::ros2`), its options converted from Python.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use encroute::export::ros2::stamp::parse_stamp;
use encroute::export::ros2::{write_bag, BagSummary, Ros2Bag, Ros2Options};
use encroute::grid::NavGrid;
use encroute::planner;
use encroute::s57::LonLat;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::{detached, Error};

/// A stamp from Python: `None` (now), seconds since 1970 (`float` or `int`) or an RFC 3339
/// string.
fn stamp(value: Option<&Bound<'_, PyAny>>) -> Result<SystemTime, Error> {
    let Some(v) = value else {
        return Ok(SystemTime::now());
    };
    if let Ok(text) = v.extract::<String>() {
        return parse_stamp(&text).map_err(Error::Option);
    }
    let secs: f64 = v.extract().map_err(|_| {
        Error::Option("stamp must be seconds since 1970 or an RFC 3339 string".into())
    })?;
    if !(0.0..=f64::from(i32::MAX)).contains(&secs) {
        return Err(Error::Option(format!(
            "stamp {secs} is outside 1970 to 2038-01-19, what a ROS 2 time holds"
        )));
    }
    Ok(UNIX_EPOCH + Duration::from_secs_f64(secs))
}

/// The bag's options from the keyword arguments; `origin` is `(lat, lon)`.
pub(crate) fn options(
    frame_id: String,
    origin: Option<(f64, f64)>,
    stamp_value: Option<&Bound<'_, PyAny>>,
    tf_parent: Option<String>,
) -> Result<Ros2Options, Error> {
    Ok(Ros2Options {
        frame_id,
        origin: origin.map(|(lat, lon)| LonLat::new(lon, lat)),
        stamp: stamp(stamp_value)?,
        tf_parent,
    })
}

/// Writes the bag `dir` with the GIL released and returns its summary as a dict: `origin`
/// (`(lat, lon)`), `topics` (`[(topic, type, count)]`) and, with a grid, `grid_yaw_rad` and
/// `grid_max_error_m`.
pub(crate) fn write<'py>(
    py: Python<'py>,
    dir: PathBuf,
    route: Option<Arc<planner::Route>>,
    grid: Option<Arc<NavGrid>>,
    options: Ros2Options,
) -> PyResult<Bound<'py, PyDict>> {
    let summary = detached(py, move || {
        let bag = Ros2Bag {
            route: route.as_deref(),
            grid: grid.as_deref(),
            options: &options,
        };
        Ok(write_bag(&dir, &bag)?)
    })?;
    summary_dict(py, &summary)
}

fn summary_dict<'py>(py: Python<'py>, s: &BagSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("origin", (s.origin.lat, s.origin.lon))?;
    let topics = PyList::empty(py);
    for (name, ty, count) in &s.topics {
        topics.append((name, *ty, *count))?;
    }
    d.set_item("topics", topics)?;
    if let Some(p) = &s.grid {
        d.set_item("grid_yaw_rad", p.yaw)?;
        d.set_item("grid_max_error_m", p.max_error_m)?;
    }
    Ok(d)
}
