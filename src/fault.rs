//! What kind of failure an error is, decided once for every front end.
//!
//! The `plan` command line turns a [`Fault`] into its exit code ([`Fault::exit_code`]) and the
//! Python package into its exception class; both print the error as [`one_line`] does. Before
//! this module each front end classified the workspace's errors on its own, and they
//! disagreed (a cell size the grid refuses was a usage error on the command line and a
//! `GridError` in Python).
//!
//! ```
//! use encroute::fault::{Classify, Fault};
//! use encroute::grid::GridError;
//!
//! let e = GridError::NoCoverage;
//! assert_eq!(e.fault(), Fault::Grid);
//! assert_eq!(e.fault().exit_code(), 4);
//! ```

use encroute_grid::{GridError, InputKind};
use encroute_planner::PlanError;

use crate::output::OutputError;

/// The kinds of failure, each with one exit code of `plan` and one Python exception class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Fault {
    /// An argument or option has a value that cannot be used (exit 2, `OptionError`).
    Option,
    /// A chart could not be read: a missing file, not S-57, malformed data (exit 3,
    /// `ChartError`).
    Chart,
    /// The grid could not be built: region outside the charts, no coverage, memory limit
    /// (exit 4, `GridError`).
    Grid,
    /// An endpoint lies outside the grid or the charts' coverage, or on a danger (exit 5,
    /// `EndpointError`).
    Endpoint,
    /// No navigable connection joins the endpoints (exit 5, `NoRouteError`).
    NoRoute,
    /// An output could not be written, or a writer refused the route (exit 6,
    /// `ExportError`).
    Output,
    /// A bug in encroute (exit 1, `InternalError`).
    Internal,
}

impl Fault {
    /// The exit code of `plan` for this kind of failure (documented in `plan --help` and the
    /// README): 1 internal, 2 usage, 3 chart, 4 grid, 5 no route, 6 output.
    pub const fn exit_code(self) -> i32 {
        match self {
            Fault::Internal => 1,
            Fault::Option => 2,
            Fault::Chart => 3,
            Fault::Grid => 4,
            Fault::Endpoint | Fault::NoRoute => 5,
            Fault::Output => 6,
        }
    }

    /// The kind's name in machine-readable answers (`plan serve`'s error bodies, `plan
    /// batch`'s lines): `option`, `chart`, `grid`, `endpoint`, `no_route`, `output` or
    /// `internal`.
    pub const fn name(self) -> &'static str {
        match self {
            Fault::Option => "option",
            Fault::Chart => "chart",
            Fault::Grid => "grid",
            Fault::Endpoint => "endpoint",
            Fault::NoRoute => "no_route",
            Fault::Output => "output",
            Fault::Internal => "internal",
        }
    }
}

/// An error that knows what kind of failure it is.
pub trait Classify {
    /// The kind of failure.
    fn fault(&self) -> Fault;
}

impl Classify for encroute_s57::Error {
    fn fault(&self) -> Fault {
        Fault::Chart
    }
}

impl Classify for GridError {
    /// A vessel, region or cell size that cannot make a grid is an option the user gave
    /// ([`Fault::Option`]); arrays that do not fit, weights below 1 and everything else the
    /// grid refuses is [`Fault::Grid`].
    fn fault(&self) -> Fault {
        match self {
            GridError::InvalidInput {
                kind:
                    InputKind::VesselLength { .. }
                    | InputKind::Region { .. }
                    | InputKind::CellDegrees { .. }
                    | InputKind::CellMetres { .. },
            } => Fault::Option,
            _ => Fault::Grid,
        }
    }
}

impl Classify for PlanError {
    fn fault(&self) -> Fault {
        match self {
            PlanError::OutsideGrid { .. } | PlanError::Blocked { .. } => Fault::Endpoint,
            PlanError::NoPath { .. }
            | PlanError::NoPathInZones { .. }
            | PlanError::Explained(_) => Fault::NoRoute,
            PlanError::InvalidOption { .. } => Fault::Option,
            _ => Fault::Grid,
        }
    }
}

impl Classify for encroute_portfolio::Error {
    fn fault(&self) -> Fault {
        match self {
            encroute_portfolio::Error::NoPaths => Fault::Option,
            _ => Fault::Chart,
        }
    }
}

impl Classify for encroute_check::CheckError {
    /// A route, vessel or corridor the check cannot use is the caller's ([`Fault::Option`]);
    /// charts of too many scales to rank are the charts' ([`Fault::Chart`]).
    fn fault(&self) -> Fault {
        match self {
            encroute_check::CheckError::TooManyScales { .. } => Fault::Chart,
            _ => Fault::Option,
        }
    }
}

impl Classify for OutputError {
    fn fault(&self) -> Fault {
        Fault::Output
    }
}

impl Classify for std::io::Error {
    /// A writer refused the route or failed (the only I/O errors the library returns bare).
    fn fault(&self) -> Fault {
        Fault::Output
    }
}

impl Classify for crate::Error {
    fn fault(&self) -> Fault {
        match self {
            crate::Error::NoCharts => Fault::Option,
            crate::Error::Chart(e) => e.fault(),
            crate::Error::Grid(e) => e.fault(),
            crate::Error::Plan(e) => e.fault(),
            crate::Error::Portfolio(e) => e.fault(),
            crate::Error::OutsideCoverage { .. } => Fault::Endpoint,
            crate::Error::Import(e) => e.fault(),
            crate::Error::Zones(e) => e.fault(),
            crate::Error::Check(e) => e.fault(),
        }
    }
}

/// An error as one line: the error and its causes joined by ": " (a cause whose text the line
/// already holds is left out), line breaks folded to spaces. This is how `plan` prints an
/// error and the message of every Python exception.
///
/// ```
/// use encroute::fault::one_line;
/// use encroute::output::OutputError;
///
/// let e = OutputError {
///     path: "out/route.gpx".into(),
///     source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such directory"),
/// };
/// assert_eq!(one_line(&e), "cannot write out/route.gpx: no such directory");
/// ```
pub fn one_line(error: &(dyn std::error::Error + 'static)) -> String {
    let mut line = String::new();
    let mut cause = Some(error);
    while let Some(e) = cause {
        push_cause(&mut line, &e.to_string());
        cause = e.source();
    }
    line.replace(['\n', '\r'], " ")
}

/// Appends one cause's text to a line being built by [`one_line`], unless the line already
/// holds it. For front ends whose errors are not `std::error::Error` chains (e.g. `anyhow`).
pub fn push_cause(line: &mut String, text: &str) {
    if line.contains(text) {
        return;
    }
    if !line.is_empty() {
        line.push_str(": ");
    }
    line.push_str(text);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_are_the_documented_ones() {
        let codes: Vec<i32> = [
            Fault::Internal,
            Fault::Option,
            Fault::Chart,
            Fault::Grid,
            Fault::Endpoint,
            Fault::NoRoute,
            Fault::Output,
        ]
        .iter()
        .map(|f| f.exit_code())
        .collect();
        assert_eq!(codes, [1, 2, 3, 4, 5, 5, 6]);
    }

    #[test]
    fn facade_errors_take_the_fault_of_their_stage() {
        assert_eq!(crate::Error::NoCharts.fault(), Fault::Option);
        assert_eq!(
            crate::Error::Grid(GridError::NoCoverage).fault(),
            Fault::Grid
        );
        let no_path = PlanError::NoPath {
            start: encroute_s57::LonLat::new(0.0, 0.0),
            goal: encroute_s57::LonLat::new(1.0, 1.0),
        };
        assert_eq!(crate::Error::from(no_path).fault(), Fault::NoRoute);
    }

    #[test]
    fn one_line_leaves_out_a_cause_the_line_already_holds() {
        let mut line = String::new();
        push_cause(&mut line, "cannot build the grid");
        push_cause(&mut line, "no coverage");
        push_cause(&mut line, "no coverage");
        assert_eq!(line, "cannot build the grid: no coverage");
    }
}
